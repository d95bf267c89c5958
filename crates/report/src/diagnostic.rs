//! Located diagnostics: the text a front end shows for a bad file.
//!
//! The format follows rustc's: the message, the file:line:column, the line
//! of the file with the offending text underlined, and a help line saying
//! what would be right. No colours, so that the text is the same in a
//! terminal, a log and a test.

use std::borrow::Cow;
use std::fmt::Write as _;

use railmodal_assembly::AssemblyError;
use railmodal_duhamel::DuhamelError;
use railmodal_modal::SweepError;
use railmodal_model::{Location, ModelError, ModelErrors, Warning};

use crate::ReportError;
use crate::request::{Field, wording};

/// The most characters of a line a diagnostic shows: a longer line is cut
/// to this many around the column, starting [`SHOWN_BEFORE`] before it.
const SHOWN: usize = 120;
const SHOWN_BEFORE: usize = 40;

/// `text` as it may be shown on a terminal: every control character
/// except the line break and the tab made visible, so that a name or a
/// file's line holding an escape sequence (ESC `[2J`), a carriage return or
/// a bell is printed as what it is instead of driving the terminal.
/// C0 controls and DEL become their Unicode control pictures (ESC is `␛`),
/// C1 controls and the bidirectional overrides (which reorder what
/// follows them, "Trojan source") `�`; each stays one character wide, so an
/// underline below a shown line keeps its column.
pub fn visible(text: &str) -> Cow<'_, str> {
    shown_with(text, &['\n', '\t'])
}

/// [`visible`] for text that must stay on one line (a file name in a
/// `-->` line, a path in a message): line breaks are made visible too.
pub fn visible_line(text: &str) -> Cow<'_, str> {
    shown_with(text, &['\t'])
}

fn shown_with<'a>(text: &'a str, kept: &[char]) -> Cow<'a, str> {
    let hidden = |c: char| !kept.contains(&c) && railmodal_model::is_hidden_control(c);
    if !text.chars().any(hidden) {
        return Cow::Borrowed(text);
    }
    Cow::Owned(
        text.chars()
            .map(|c| match c {
                c if !hidden(c) => c,
                '\0'..='\u{1F}' => char::from_u32(0x2400 + u32::from(c)).unwrap_or('\u{FFFD}'),
                '\u{7F}' => '\u{2421}',
                _ => '\u{FFFD}',
            })
            .collect(),
    )
}

/// One located message about `text` (the file's contents). Every part is
/// shown [`visible`]: the file's own line may hold anything.
pub fn located(
    severity: &str,
    message: &str,
    file: &str,
    location: &Location,
    text: &str,
    help: Option<&str>,
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{severity}: {}", visible(message));
    let line_number = location.line.to_string();
    let gutter = " ".repeat(line_number.len());
    let _ = writeln!(out, "{gutter}--> {}:{}:{}", visible_line(file), location.line, location.column);
    if let Some(line) = text.lines().nth(location.line.saturating_sub(1)) {
        let line = line.trim_end_matches('\r');
        // Underline the span's part on this line, at least one column (a
        // span may end the line, or sit on its line break).
        let line_start = text[..location.span.start].rfind('\n').map_or(0, |newline| newline + 1);
        let line_end = line_start + line.len();
        let start = location.span.start.min(line_end);
        let end = location.span.end.clamp(start, line_end);
        let column = location.column.saturating_sub(1);
        let width = text[start..end].chars().count().max(1);
        // A long line (a whole file on one line, a 4 MB profile) is shown
        // as a window around the column, its cut ends marked with `…`.
        let length = line.chars().count();
        let (from, to) = if length <= SHOWN {
            (0, length)
        } else {
            let from = column.saturating_sub(SHOWN_BEFORE);
            (from, (from + SHOWN).min(length))
        };
        let byte = |chars: usize| line.char_indices().nth(chars).map_or(line.len(), |(index, _)| index);
        let (cut_before, cut_after) = (from > 0, to < length);
        let shown = visible(&line[byte(from)..byte(to)]);
        let _ = writeln!(out, "{gutter} |");
        let _ = writeln!(
            out,
            "{line_number} | {}{shown}{}",
            if cut_before { "…" } else { "" },
            if cut_after { "…" } else { "" }
        );
        let indent: String = std::iter::repeat_n(' ', usize::from(cut_before))
            .chain(
                line[byte(from)..]
                    .chars()
                    .take(column.saturating_sub(from))
                    .map(|c| if c == '\t' { '\t' } else { ' ' }),
            )
            .collect();
        let width = width.min(to.saturating_sub(column)).max(1);
        let _ = writeln!(out, "{gutter} | {indent}{}", "^".repeat(width));
    }
    if let Some(help) = help {
        let _ = writeln!(out, "{gutter} = help: {}", visible(help));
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

/// [`model_errors`] for problems in several files (a scenario and the
/// profiles it reads): each located in the text `sources` holds for its
/// file (the first source's where none matches), the count naming the
/// first source.
pub fn model_errors_in(errors: &ModelErrors, sources: &[(&str, &str)]) -> String {
    let text_of = |file: &str| {
        sources.iter().find(|(name, _)| *name == file).or(sources.first()).map_or("", |(_, text)| *text)
    };
    let mut out = String::new();
    for error in &errors.0 {
        out.push_str(&model_error(error, text_of(&error.file)));
        out.push('\n');
    }
    let file = visible_line(sources.first().map_or("", |(name, _)| *name));
    let count = errors.0.len();
    let _ =
        writeln!(out, "error: `{file}` is not valid: {count} problem{}", if count == 1 { "" } else { "s" });
    out
}

/// Every problem of a file that is not valid, each located, then one line
/// counting them: what the command line prints and a Python `ModelError`
/// says.
pub fn model_errors(errors: &ModelErrors, text: &str) -> String {
    let file = errors.0.first().map_or("", |error| error.file.as_str());
    model_errors_in(errors, &[(file, text)])
}

/// A report's refusal of a model read from `file` (its contents `text`), as
/// the command line prints it: an assembly failure about one body is
/// located at that body; each kind of refusal says what would help, naming
/// a request's fields as `name` writes them (a front end's flags or
/// keywords).
pub fn report_error(file: &str, text: &str, error: &ReportError, name: &dyn Fn(Field) -> String) -> String {
    let file = &*visible_line(file);
    match error {
        ReportError::Assembly(error) => {
            let help = match error {
                AssemblyError::UnheldDof { .. } | AssemblyError::SingularStiffness { .. } => Some(
                    "attach a spring that this motion deflects, or remove the DOF from the body's `dofs`",
                ),
                AssemblyError::IllConditionedStiffness { .. } => Some(
                    "no one body is at fault: look for stiffnesses many orders of magnitude apart, or a \
                     spring placed almost where another already acts",
                ),
                _ => None,
            };
            if let AssemblyError::SymbolClash { symbol, .. } = error
                && let Some(location) = railmodal_model::locate_parameter(text, symbol)
            {
                let help = "rename the parameter or the body so that the names differ";
                return located("error", &error.to_string(), file, &location, text, Some(help));
            }
            match error.body() {
                Some(body) => {
                    let location = railmodal_model::locate_body(text, body);
                    located("error", &error.to_string(), file, &location, text, help)
                }
                None => match help {
                    Some(help) => format!("error: {file}: {error}\n  = help: {help}\n"),
                    None => format!("error: {file}: {error}\n"),
                },
            }
        }
        ReportError::Modal(error) => format!("error: {file}: {error}\n"),
        ReportError::Response(error) => {
            let linear = name(Field::LinearContact);
            let help = match error {
                DuhamelError::ZeroFrequency { .. } => {
                    "\n  = help: hold every motion with a spring (see `railmodal static`)".to_owned()
                }
                DuhamelError::Defective { .. } => {
                    "\n  = help: the nearly defective roots form too large a cluster for the closed form; \
                     make the damping less uniform across the coupled bodies, or integrate numerically (`railmodal verify`)"
                        .to_owned()
                }
                DuhamelError::TensileStart { .. } => format!(
                    "\n  = help: start the run (the scenario's `start`) where the track under the vehicle lets \
                     every wheel carry load, or compute the linear model with {linear}"
                ),
                DuhamelError::DampedRigidMotion { .. } => {
                    format!(
                        "\n  = help: give the rail link's damper a spring, or compute the linear model with {linear}"
                    )
                }
                DuhamelError::TooManyEvents { .. } => format!(
                    "\n  = help: compute a shorter record (the events grow with its length), or the linear \
                     model with {linear}"
                ),
                DuhamelError::Chattering { .. } => format!(
                    "\n  = help: the wheels switch faster than the response can follow; compute the linear \
                     model with {linear}, or check the track for a wheel resting at zero force"
                ),
                _ => String::new(),
            };
            // A wheel in tension is located at its link: the model's
            // loads, or the track under it at the start, put it there.
            if let DuhamelError::TensileStart { wheel, .. } = error
                && let Some(location) = railmodal_model::locate_link(text, wheel)
            {
                let help = help.trim_start_matches("\n  = help: ");
                return located("error", &error.to_string(), file, &location, text, Some(help));
            }
            format!("error: {file}: {error}{help}\n")
        }
        ReportError::Stepper(error) => format!("error: {file}: the numeric stepper failed: {error}\n"),
        ReportError::Sweep(error) => {
            let (parameter, help) = match &**error {
                SweepError::Invalid { parameter, .. } => (
                    parameter,
                    Some(
                        wording![
                            "choose ",
                            Field::From,
                            " and ",
                            Field::To,
                            " so that every value of the sweep leaves the model valid"
                        ]
                        .render(name),
                    ),
                ),
                SweepError::Modal { parameter, .. } => (parameter, None),
                SweepError::Stopped { .. } => return format!("error: {file}: {error}\n"),
            };
            match railmodal_model::locate_parameter(text, parameter) {
                Some(location) => {
                    located("error", &error.to_string(), file, &location, text, help.as_deref())
                }
                None => format!("error: {file}: {error}\n"),
            }
        }
        ReportError::Request { message, help } => match help {
            Some(help) => format!("error: {}\n  = help: {}\n", message.render(name), help.render(name)),
            None => format!("error: {}\n", message.render(name)),
        },
    }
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
    fn a_long_line_is_shown_as_a_window_around_the_column() {
        // A 4 MB line with the fault in the middle.
        let filler = "1.0, ".repeat(400_000);
        let text = format!("Model([{filler}-5.0, {filler}])\n");
        let start = 7 + filler.len();
        let location = Location::from_span(&text, start..start + 4);
        let out = located("error", "negative", "m.ron", &location, &text, None);
        assert!(out.len() < 400, "{} bytes", out.len());
        let lines: Vec<&str> = out.lines().collect();
        let shown = lines[3].strip_prefix("1 | ").expect("the line");
        assert!(shown.starts_with('…') && shown.ends_with('…'), "{shown}");
        assert_eq!(shown.chars().count(), SHOWN + 2);
        // The carets stand under the fault in the window.
        let carets = lines[4].strip_prefix("  | ").expect("the underline");
        let at = carets.find('^').expect("carets");
        assert_eq!(carets.trim_start().len(), 4, "{carets}");
        assert_eq!(shown.chars().skip(at).take(4).collect::<String>(), "-5.0");
        // A short line is shown whole.
        let out = located("error", "x", "f", &Location::from_span("ab -5.0\n", 3..7), "ab -5.0\n", None);
        assert!(out.contains("1 | ab -5.0\n  |    ^^^^\n"), "{out}");
    }

    /// Regression: a file whose line held a raw ESC `[2J` had it echoed
    /// under the message, clearing the user's terminal.
    #[test]
    fn control_characters_are_shown_not_obeyed() {
        assert_eq!(visible("a\u{1b}[2Jb\n\tc\u{7}\u{7f}"), "a␛[2Jb\n\tc␇␡");
        assert_eq!(visible("\u{9b}x\u{202e}y\u{2066}"), "\u{FFFD}x\u{FFFD}y\u{FFFD}");
        assert_eq!(visible_line("a\nb\rc\td"), "a␊b␍c\td");
        assert!(matches!(visible("plain ψ text"), Cow::Borrowed(_)));
        let text = "name: \"a\u{1b}[2Jb\",\n";
        let start = text.find('"').expect("quote");
        let out = located(
            "error",
            "bad \u{1b}]0;title\u{7}",
            "m\u{1b}.ron",
            &Location::from_span(text, start..start + 9),
            text,
            None,
        );
        assert!(!out.chars().any(|c| c.is_control() && c != '\n'), "{out:?}");
        // One character for one: the underline keeps its column.
        assert!(out.contains("1 | name: \"a␛[2Jb\",\n  |       ^^^^^^^^^\n"), "{out}");
        assert!(out.contains("--> m␛.ron:1:7"), "{out}");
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
