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
