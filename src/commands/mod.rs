//! One module per subcommand; each returns the text for standard output.

pub(crate) mod check;
pub(crate) mod compare;
pub(crate) mod frf;
pub(crate) mod matrices;
pub(crate) mod modes;
pub(crate) mod polynomial;
pub(crate) mod respond;
pub(crate) mod statics;
pub(crate) mod study;
pub(crate) mod sweep;
pub(crate) mod symbolic;
pub(crate) mod template;
pub(crate) mod verify;

use railmodal_model::DofKind;

/// The unit to show a displacement in the DOF kind `kind` in, and the
/// factor from its SI unit ([`DofKind::unit`]): thousandths of it (mm,
/// mrad).
pub(crate) fn readable_unit(kind: DofKind) -> (String, f64) {
    (format!("m{}", kind.unit()), 1e3)
}

/// The numeric counterpart of a `matrices`/`polynomial` format: LaTeX is
/// for formulas only.
pub(crate) fn numeric_format(
    format: crate::cli::Format,
) -> Result<crate::cli::Format, crate::input::Failure> {
    match format {
        crate::cli::Format::Latex => Err(crate::input::Failure::Argument {
            message: "--format latex writes formulas: it needs --symbolic".to_owned(),
            help: Some("add --symbolic, or choose --format text, json or csv".to_owned()),
        }),
        format => Ok(format),
    }
}

/// Pretty JSON with a final newline.
/// A series as JSON (`respond`, `sweep`, `frf`): compact, one line, unless
/// `--pretty` asks for the indented form.
pub(crate) fn json_series(value: &impl serde::Serialize, pretty: bool) -> String {
    if pretty {
        return json_text(value);
    }
    let mut text = serde_json::to_string(value).unwrap_or_else(|error| panic!("JSON output: {error}"));
    text.push('\n');
    text
}

pub(crate) fn json_text(value: &impl serde::Serialize) -> String {
    let mut text = serde_json::to_string_pretty(value).unwrap_or_else(|error| panic!("JSON output: {error}"));
    text.push('\n');
    text
}
