//! Located diagnostics: the text a front end shows for a bad file.
//!
//! The format follows rustc's: the message, the file:line:column, the line
//! of the file with the offending text underlined, and a help line saying
//! what would be right. No colours, so that the text is the same in a
//! terminal, a log and a test.

use std::fmt::Write as _;

use railmodal_model::{Location, ModelError, ModelErrors, Warning};

/// One located message about `text` (the file's contents).
pub fn located(
    severity: &str,
    message: &str,
    file: &str,
    location: &Location,
    text: &str,
    help: Option<&str>,
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{severity}: {message}");
    let line_number = location.line.to_string();
    let gutter = " ".repeat(line_number.len());
    let _ = writeln!(out, "{gutter}--> {file}:{}:{}", location.line, location.column);
    if let Some(line) = text.lines().nth(location.line.saturating_sub(1)) {
        let line = line.trim_end_matches('\r');
        let _ = writeln!(out, "{gutter} |");
        let _ = writeln!(out, "{line_number} | {line}");
        // Underline the span's part on this line, at least one column (a
        // span may end the line, or sit on its line break).
        let line_start = text[..location.span.start].rfind('\n').map_or(0, |newline| newline + 1);
        let line_end = line_start + line.len();
        let start = location.span.start.min(line_end);
        let end = location.span.end.clamp(start, line_end);
        let width = text[start..end].chars().count().max(1);
        let indent: String = line
            .chars()
            .take(location.column.saturating_sub(1))
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let _ = writeln!(out, "{gutter} | {indent}{}", "^".repeat(width));
    }
    if let Some(help) = help {
        let _ = writeln!(out, "{gutter} = help: {help}");
    }
    out
}

/// A model-crate error as a diagnostic.
pub fn model_error(error: &ModelError, text: &str) -> String {
    let help = error.problem.help();
    located("error", &error.problem.to_string(), &error.file, &error.location, text, help.as_deref())
}

/// A model-crate warning as a diagnostic.
pub fn warning(warning: &Warning, text: &str) -> String {
    located("warning", &warning.message, &warning.file, &warning.location, text, None)
}

/// Every problem of a file that is not valid, each located, then one line
/// counting them: what the command line prints and a Python `ModelError`
/// says.
pub fn model_errors(errors: &ModelErrors, text: &str) -> String {
    let mut out = String::new();
    for error in &errors.0 {
        out.push_str(&model_error(error, text));
        out.push('\n');
    }
    let file = errors.0.first().map_or("", |error| error.file.as_str());
    let count = errors.0.len();
    let _ =
        writeln!(out, "error: `{file}` is not valid: {count} problem{}", if count == 1 { "" } else { "s" });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagnostic_underlines_the_span_under_the_line() {
        let text = "Model(\n    mass: -5.0,\n)\n";
        let location = Location::from_span(text, 17..21);
        let out = located(
            "error",
            "mass must be positive",
            "m.ron",
            &location,
            text,
            Some("write a positive number"),
        );
        assert_eq!(
            out,
            "error: mass must be positive\n --> m.ron:2:11\n  |\n2 |     mass: -5.0,\n  |           ^^^^\n  = help: write a positive number\n"
        );
    }

    #[test]
    fn spans_on_line_breaks_and_past_the_end_still_render() {
        let text = "a\r\nbc\r\n";
        for span in [1..2, 2..3, 5..6, 7..7, 0..100] {
            let location = Location::from_span(text, span);
            let out = located("error", "x", "f", &location, text, None);
            assert!(out.contains("--> f:"), "{out}");
        }
    }
}
