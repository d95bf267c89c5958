//! The command line's located diagnostics (`railmodal-report`'s
//! `diagnostic` module), so that `str(ModelError)` is what `railmodal check`
//! prints, and the one form of a problem without a place in a file.

use railmodal_model::{ModelErrors, Warning};

/// Every problem of a file that is not valid (`text`, the file's contents),
/// each located, then the line counting them (`error: `FILE` is not valid:
/// N problems`): exactly what the command line writes to standard error.
pub(crate) fn render_model_errors(text: &str, errors: &ModelErrors) -> String {
    railmodal_report::diagnostic::model_errors(errors, text)
}

/// A warning about `text` as the command line writes it to standard error.
pub(crate) fn render_warning(text: &str, warning: &Warning) -> String {
    railmodal_report::diagnostic::warning(warning, text)
}

/// A problem without a place in a file (a value given from Python), in the
/// command line's form for such errors: `error: FILE: MESSAGE`, then the
/// help line if there is one.
pub(crate) fn unlocated(file: &str, message: &str, help: Option<&str>) -> String {
    match help {
        Some(help) => format!("error: {file}: {message}\n  = help: {help}\n"),
        None => format!("error: {file}: {message}\n"),
    }
}
