//! Errors and warnings of reading a model or scenario file, each located in
//! the text it is about.

use std::fmt;
use std::ops::Range;

/// What a name in a model file names. Each kind is a namespace of its own
/// (a load's within its body) with its own rule of spelling.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NameKind {
    /// A named number, `parameters: {…}`: a symbol of formulas.
    Parameter,
    /// A body.
    Body,
    /// A load on a body.
    Load,
    /// A link (spring and damper).
    Link,
    /// A sensor point.
    Sensor,
}

impl NameKind {
    /// The lower-case word used in messages (`parameter`, `body`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            NameKind::Parameter => "parameter",
            NameKind::Body => "body",
            NameKind::Load => "load",
            NameKind::Link => "link",
            NameKind::Sensor => "sensor",
        }
    }

    /// Why `name` is not a valid name of this kind, or `None` if it is.
    ///
    /// A parameter is a symbol of formulas: a letter or `_`, then letters,
    /// digits or `_`. Every other name goes into DOF names, channel names
    /// and CSV headers (`body.bounce`, `link:force`): letters, digits, `_`
    /// and `-`.
    pub fn invalid_reason(self, name: &str) -> Option<&'static str> {
        if name.is_empty() {
            return Some("is empty");
        }
        match self {
            NameKind::Parameter => {
                let mut chars = name.chars();
                let first_ok = chars.next().is_some_and(|c| c.is_alphabetic() || c == '_');
                (!first_ok || !chars.all(|c| c.is_alphanumeric() || c == '_'))
                    .then_some("must start with a letter or `_` and go on with letters, digits or `_`")
            }
            NameKind::Body | NameKind::Load | NameKind::Link | NameKind::Sensor => {
                (!name.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-'))
                    .then_some("may hold only letters, digits, `_` and `-`")
            }
        }
    }
}

/// A character that text must not carry into a terminal, a heading or a
/// LaTeX comment: a control character (a line break, a tab, an escape) or a
/// bidirectional control (U+202A–U+202E, U+2066–U+2069), which makes a
/// terminal or an editor show the text after it reordered. Free-text names
/// refuse them; diagnostics show them visibly.
pub fn is_hidden_control(c: char) -> bool {
    c.is_control() || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
}

impl fmt::Display for NameKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A position in a file: 1-based line and column (in characters), and the
/// byte range of the offending text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, counted in characters.
    pub column: usize,
    /// Byte range of the text the message is about.
    pub span: Range<usize>,
}

impl Location {
    /// The location of the byte range `span` in `text`.
    pub fn from_span(text: &str, span: Range<usize>) -> Self {
        let start = floor_char_boundary(text, span.start.min(text.len()));
        let end = floor_char_boundary(text, span.end.clamp(start, text.len()));
        let before = &text[..start];
        let line = 1 + before.matches('\n').count();
        let line_start = before.rfind('\n').map_or(0, |newline| newline + 1);
        let column = 1 + text[line_start..start].chars().count();
        Location { line, column, span: start..end }
    }

    /// The location of a 1-based line and column, as `ron` reports them.
    pub fn from_line_column(text: &str, line: usize, column: usize) -> Self {
        let line_start = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum::<usize>();
        let offset = text[line_start..]
            .char_indices()
            .nth(column.saturating_sub(1))
            .map_or(text.len(), |(offset, _)| line_start + offset);
        let next = text[offset..].chars().next().map_or(0, char::len_utf8);
        Location::from_span(text, offset..offset + next)
    }
}

fn floor_char_boundary(text: &str, mut index: usize) -> usize {
    while !text.is_char_boundary(index) {
        index -= 1;
    }
    index
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// What is wrong with a model or scenario file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Problem {
    /// The text is not valid RON for this file type (also: missing fields,
    /// unknown variants, wrong types), as reported by `ron`.
    #[error("{message}")]
    Syntax {
        /// `ron`'s description of the problem.
        message: String,
    },
    /// A model file where a scenario file is expected, or the other way
    /// round.
    #[error("this is a {} file (`{found}(…)`), where a {} file is expected", found.to_lowercase(), expected.to_lowercase())]
    WrongFileKind {
        /// `Model` or `Scenario`: what was expected.
        expected: &'static str,
        /// What the file holds.
        found: String,
    },
    /// A number written as a string (`"20.0"`).
    #[error("the number {text} is written as a string")]
    QuotedNumber {
        /// The text between the quotes.
        text: String,
    },
    /// A name where only a number is allowed: `gravity`, a parameter's
    /// value, every number of a scenario.
    #[error("{}", name_where_number(.name, .key.as_deref()))]
    NameWhereNumber {
        /// The name as written.
        name: String,
        /// The key it is the value of (`gravity`, `"k"` for a parameter), if
        /// one is written before it.
        key: Option<String>,
    },
    /// A struct or struct variant has a field its type does not have (every
    /// file type rejects unknown fields, so a misspelt optional field is
    /// not silently left at its default).
    #[error("unknown field `{field}`{}", unknown_field_tail(.field, .container.as_deref(), .expected))]
    UnknownField {
        /// The field as written.
        field: String,
        /// The struct or variant it was written in (`Wedge`, `Body`, …), as
        /// `ron` names it.
        container: Option<String>,
        /// The fields the type does have, in declaration order.
        expected: &'static [&'static str],
    },
    /// The file ends in the middle of a value.
    #[error("the file ends before it is complete ({message})")]
    Truncated {
        /// `ron`'s description of what it expected.
        message: String,
    },
    /// Two things of one kind share a name.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName {
        /// What is being named.
        kind: NameKind,
        /// The repeated name.
        name: String,
    },
    /// Two things of different kinds share a name: every name is unique in
    /// the model, since channels, CSV columns and formulas are named by it.
    #[error("the {kind} name `{name}` is already the name of a {other}")]
    NameClash {
        /// What is being named.
        kind: NameKind,
        /// The name.
        name: String,
        /// What already has it.
        other: NameKind,
    },
    /// A body's derived symbol (`m_<body>`, `Jx_<body>`, …: the symbolic
    /// formulas' name for its combined mass properties) is also a
    /// parameter's name, or another body's symbol.
    #[error("{}", match other {
        None => format!("the parameter `{symbol}` has the name of a derived quantity of body `{body}`: the symbolic formulas call that body's combined mass properties `{symbol}`"),
        Some(other) => format!("body `{body}` and body `{other}` both give the symbol `{symbol}` (each character that cannot be in a symbol becomes `_`)"),
    })]
    DerivedSymbolClash {
        /// The symbol.
        symbol: String,
        /// The body whose quantity it names.
        body: String,
        /// The other body that gives the same symbol; `None`: a parameter
        /// has the name.
        other: Option<String>,
    },
    /// A free-text name holding a control character, or a bidirectional
    /// control (U+202A–U+202E, U+2066–U+2069), which reorders the text
    /// shown after it.
    #[error("{what} holds the control character U+{code:04X}")]
    ControlCharacter {
        /// Whose name.
        what: &'static str,
        /// The character's code point.
        code: u32,
    },
    /// A name that output columns reserve (`t`, the time).
    #[error("the {kind} name `{name}` is reserved: it is the time column of every response")]
    ReservedName {
        /// What is being named.
        kind: NameKind,
        /// The name.
        name: String,
    },
    /// A name has characters that would make DOF names, CSV headers or
    /// formulas ambiguous.
    #[error("{kind} name `{name}` {reason}")]
    InvalidName {
        /// What is being named.
        kind: NameKind,
        /// The name as written.
        name: String,
        /// Why it is not accepted.
        reason: &'static str,
    },
    /// A name refers to a body that does not exist.
    #[error("unknown body `{name}` ({role})")]
    UnknownBody {
        /// The name as written.
        name: String,
        /// Where it was used, e.g. "upper body of link `k1`".
        role: String,
        /// The bodies that do exist.
        known: Vec<String>,
    },
    /// A number field names a parameter that does not exist.
    #[error("unknown parameter `{name}`")]
    UnknownParameter {
        /// The name as written.
        name: String,
        /// The parameters that do exist.
        known: Vec<String>,
    },
    /// A body's DOF list is empty.
    #[error("body `{body}` has no degrees of freedom")]
    EmptyDofs {
        /// The body.
        body: String,
    },
    /// A body lists one DOF twice.
    #[error("body `{body}` lists the DOF {dof} twice")]
    DuplicateDof {
        /// The body.
        body: String,
        /// The repeated DOF.
        dof: &'static str,
    },
    /// A number is NaN or infinite.
    #[error("{what} is {value}, not a finite number")]
    NonFinite {
        /// The quantity, e.g. "mass of body `body`".
        what: String,
        /// The value as read.
        value: f64,
    },
    /// A number so large or so small (but not zero) that products of model
    /// numbers would overflow or vanish in f64.
    #[error(
        "{what} is {value:e}, outside the magnitudes railmodal computes with ({min:e} to {max:e} in SI units, or 0)",
        min = crate::model::SMALLEST_MAGNITUDE,
        max = crate::model::LARGEST_MAGNITUDE
    )]
    OutOfRange {
        /// The quantity.
        what: String,
        /// The value as read.
        value: f64,
    },
    /// A quantity that must be positive is not.
    #[error("{what} must be positive, found {value}{unit}")]
    NotPositive {
        /// The quantity.
        what: String,
        /// Its value.
        value: f64,
        /// Its unit, with a leading space, or "".
        unit: &'static str,
    },
    /// A quantity that must not be negative is.
    #[error("{what} must not be negative, found {value}{unit}")]
    Negative {
        /// The quantity.
        what: String,
        /// Its value.
        value: f64,
        /// Its unit, with a leading space, or "".
        unit: &'static str,
    },
    /// The roll–pitch inertia matrix [[Jx, −Dxy], [−Dxy, Jy]] of a body that
    /// rolls and pitches is not positive definite.
    #[error(
        "inertia of body `{body}` is not positive definite: Jx·Jy = {product} kg²·m⁴ \
         must exceed Dxy² = {dxy_squared} kg²·m⁴ (Jx = {jx}, Jy = {jy}, Dxy = {dxy})"
    )]
    InertiaNotPositiveDefinite {
        /// The body.
        body: String,
        /// Combined Jx, kg·m².
        jx: f64,
        /// Combined Jy, kg·m².
        jy: f64,
        /// Combined Dxy, kg·m².
        dxy: f64,
        /// Jx·Jy.
        product: f64,
        /// Dxy².
        dxy_squared: f64,
    },
    /// A link has neither a spring nor a damper.
    #[error("link `{link}` has neither stiffness nor damping")]
    EmptyLink {
        /// The link.
        link: String,
    },
    /// A link connects a body to itself.
    #[error("link `{link}` connects body `{body}` to itself")]
    SelfLink {
        /// The link.
        link: String,
        /// The body.
        body: String,
    },
    /// A relative sensor whose two ends are one body.
    #[error("sensor `{sensor}` measures body `{body}` against itself")]
    SelfSensor {
        /// The sensor.
        sensor: String,
        /// The body.
        body: String,
    },
    /// A sensor relative to a rail at an x where no rail link of that rail
    /// stands: the rail's height is known only under its links.
    #[error(
        "sensor `{sensor}` is relative to the {rail} rail at x = {x} m, where no link of that rail stands"
    )]
    SensorOffRailLinks {
        /// The sensor.
        sensor: String,
        /// The rail.
        rail: crate::Rail,
        /// Its x, m.
        x: f64,
        /// The x of each link on that rail, m.
        link_xs: Vec<f64>,
    },
    /// A model larger than railmodal computes with (docs/format.md,
    /// "Limits"): refused before anything of its size is allocated.
    #[error("the model has {count} {what}, more than the limit of {limit}")]
    TooLarge {
        /// What is counted: `bodies`, `DOFs`, `links`, …
        what: &'static str,
        /// How many the file has.
        count: usize,
        /// The most railmodal takes.
        limit: usize,
    },
    /// The scenario asks for more output samples than the tool will allocate.
    #[error(
        "the scenario asks for {samples} output samples (duration / step + 1), more than the limit of {limit}"
    )]
    TooManySamples {
        /// duration / step + 1.
        samples: f64,
        /// The limit.
        limit: u64,
    },
    /// The points of a `Profile` go backwards in s.
    #[error("profile point {index} has s = {s} m, before the previous point's s = {previous} m")]
    DecreasingProfile {
        /// 0-based index of the point.
        index: usize,
        /// Its s.
        s: f64,
        /// The previous point's s.
        previous: f64,
    },
    /// A profile's segment rises or falls more steeply than railmodal
    /// computes with: its slope times a speed could overflow.
    #[error(
        "{what} rises {gradient:e} m per m from the point before, steeper than {max:e}",
        max = crate::model::LARGEST_MAGNITUDE
    )]
    SteepProfile {
        /// The point at the segment's end.
        what: String,
        /// Δh/Δs.
        gradient: f64,
    },
    /// A measured file that cannot be used as it is: a record of times and
    /// channels (`compare`, `fit`), or a profile of a `ProfileFile`.
    #[error("{message}")]
    Measured {
        /// What is wrong, naming the offending cell.
        message: String,
        /// What would be right.
        help: String,
    },
    /// A study's factors or design cannot be run as written.
    #[error("{message}")]
    Design {
        /// What is wrong.
        message: String,
        /// What would be right.
        help: String,
    },
    /// More than two profile points share one s: a jump has one value on each side.
    #[error("profile points {first}–{last} all have s = {s} m; a jump takes exactly two points")]
    AmbiguousJump {
        /// 0-based index of the first of them.
        first: usize,
        /// 0-based index of the last of them.
        last: usize,
        /// Their common s.
        s: f64,
    },
}

fn name_where_number(name: &str, key: Option<&str>) -> String {
    match key {
        Some(key) if key.starts_with('"') => {
            format!(
                "parameter {key} is given the name `{name}`: a parameter's value is a number, not another parameter"
            )
        }
        Some(key) => format!("`{key}` takes a number, not the name `{name}`"),
        None => format!("a number goes here, not the name `{name}`"),
    }
}

impl Problem {
    /// A sentence saying what would be right, where there is one to say.
    pub fn help(&self) -> Option<String> {
        Some(match self {
            Problem::Syntax { .. } => return None,
            Problem::WrongFileKind { .. } => {
                "the model file comes first and the scenario file second: are they the other way round?".to_owned()
            }
            Problem::QuotedNumber { text } => format!("write it without the quotes: {}", text.trim()),
            Problem::NameWhereNumber { .. } => "only the quantities of bodies, loads and links (masses, inertias, \
                positions, stiffnesses, dampings) may name a parameter; a parameter's value, `gravity` and \
                every number of a scenario are written as numbers"
                .to_owned(),
            Problem::UnknownField { container, expected, .. } => {
                let fields = expected.iter().map(|field| format!("`{field}`")).collect::<Vec<_>>();
                let fields = match fields.split_last() {
                    None => "no fields".to_owned(),
                    Some((last, [])) => format!("only the field {last}"),
                    Some((last, rest)) => format!("the fields {} and {last}", rest.join(", ")),
                };
                match container {
                    Some(container) => format!("`{container}` takes {fields}"),
                    None => format!("this value takes {fields}"),
                }
            }
            Problem::Truncated { .. } => {
                "the text stops inside an unfinished value: was the file cut short? Close every `(` and `[`".to_owned()
            }
            Problem::DuplicateName { kind, .. } => format!("give every {kind} a name of its own"),
            Problem::InvalidName { kind: NameKind::Parameter, .. } => {
                "use a letter or `_`, then letters, digits or `_` (a parameter is a symbol of formulas)".to_owned()
            }
            Problem::InvalidName { .. } => "use letters, digits, `_` and `-`".to_owned(),
            Problem::ControlCharacter { .. } => {
                "write the name on one line, without control characters (it goes into headings, LaTeX and terminals)"
                    .to_owned()
            }
            Problem::DerivedSymbolClash { other: None, body, .. } => format!(
                "rename the parameter: a body's derived symbols are m_, X_, Y_, Z_, Jx_, Jy_ and Dxy_ followed by its name (for body `{body}`, a parameter such as `{}`)",
                derived_symbol_suggestion(body)
            ),
            Problem::DerivedSymbolClash { other: Some(_), .. } => {
                "rename one of the bodies so that their names differ in more than punctuation".to_owned()
            }
            Problem::NameClash { .. } | Problem::ReservedName { .. } => {
                "give it a name of its own: every name (body, load, link, sensor, parameter) is unique in the model"
                    .to_owned()
            }
            Problem::UnknownBody { name, known, .. } => suggestion(name, known, "bodies"),
            Problem::UnknownParameter { name, known } => {
                if known.is_empty() {
                    "the file defines no parameters: add it to `parameters: { … }` or write a number".to_owned()
                } else {
                    suggestion(name, known, "parameters")
                }
            }
            Problem::EmptyDofs { .. } => {
                "list at least one of Bounce, Roll, Pitch, e.g. `dofs: [Bounce, Roll, Pitch]`".to_owned()
            }
            Problem::DuplicateDof { .. } => "list each DOF at most once".to_owned(),
            Problem::NonFinite { .. } => "write a finite number".to_owned(),
            Problem::OutOfRange { .. } => {
                "check the unit: railmodal works in SI (kg, m, s, N/m, N·s/m, kg·m²); products of numbers this far from 1 overflow or vanish in floating point".to_owned()
            }
            Problem::NotPositive { .. } => "write a number greater than zero".to_owned(),
            Problem::Negative { .. } => "write zero or a positive number".to_owned(),
            Problem::InertiaNotPositiveDefinite { .. } => {
                "a real mass distribution has Dxy² < Jx·Jy: check the signs and magnitudes of jx, jy and dxy".to_owned()
            }
            Problem::EmptyLink { .. } => {
                "give it `stiffness: …` (N/m) and/or `damping: …` (N·s/m) greater than zero, or remove it".to_owned()
            }
            Problem::SelfSensor { .. } => {
                "a relative sensor joins two different bodies, or a body and `Rail(Left)` / `Rail(Right)`".to_owned()
            }
            Problem::SensorOffRailLinks { link_xs, .. } => {
                if link_xs.is_empty() {
                    "no link stands on that rail: measure relative to a body, or use a `Point` sensor".to_owned()
                } else {
                    format!(
                        "put it at the x of a wheel on that rail ({} m), where the rail's height is the wheel's input",
                        link_xs.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
                    )
                }
            }
            Problem::SelfLink { .. } => {
                "a link joins two different bodies, or a body and `Rail(Left)` / `Rail(Right)`".to_owned()
            }
            Problem::TooLarge { .. } => {
                "the matrices are dense (memory grows with the square of the DOFs, the eigen solution \
                 with their cube): split the model, or reduce what it lists"
                    .to_owned()
            }
            Problem::TooManySamples { .. } => {
                "use a larger `step` or a shorter `duration`".to_owned()
            }
            Problem::DecreasingProfile { .. } => {
                "list profile points in increasing s; repeat an s to make a jump".to_owned()
            }
            Problem::SteepProfile { .. } => {
                "write a jump as two points at the same s (the value before, then the value after)".to_owned()
            }
            Problem::Measured { help, .. } | Problem::Design { help, .. } => help.clone(),
            Problem::AmbiguousJump { .. } => {
                "keep only the value just before and the value just after the jump".to_owned()
            }
        })
    }
}

/// A parameter name for a body's mass that clashes with none of its
/// derived symbols.
fn derived_symbol_suggestion(body: &str) -> String {
    format!("{}_mass", crate::model::derived_symbol("m", body))
}

/// The known name closest to `name`, if one is close enough to be what was
/// meant: at most a third of its characters (at least one) edited. The one
/// "did you mean" rule of every message (fields, names, measured columns).
pub fn closest_name<'a, S: AsRef<str>>(name: &str, known: &'a [S]) -> Option<&'a str> {
    known
        .iter()
        .map(|candidate| (edit_distance(name, candidate.as_ref()), candidate.as_ref()))
        .filter(|(distance, candidate)| *distance <= (candidate.chars().count() / 3).max(1))
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, candidate)| candidate)
}

/// "did you mean `x`?", or the list of the known names.
fn suggestion<S: AsRef<str>>(name: &str, known: &[S], plural: &str) -> String {
    match closest_name(name, known) {
        Some(candidate) => format!("did you mean `{candidate}`?"),
        None => format!(
            "the {plural} are: {}",
            known.iter().map(|k| format!("`{}`", k.as_ref())).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// The end of an unknown field's message: the suggestion where one is close,
/// else where the field was written.
fn unknown_field_tail(field: &str, container: Option<&str>, expected: &[&str]) -> String {
    match (closest_name(field, expected), container) {
        (Some(candidate), _) => format!(", did you mean `{candidate}`?"),
        (None, Some(container)) => format!(" in `{container}`"),
        (None, None) => String::new(),
    }
}

/// The optimal-string-alignment distance: insertions, deletions,
/// substitutions and transpositions of neighbours each count one (so
/// `heigth` is one edit from `height`).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Three rows of the table: i − 2, i − 1 and i.
    let mut before: Vec<usize> = vec![0; b.len() + 1];
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut row: Vec<usize> = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        row[0] = i;
        for j in 1..=b.len() {
            let substitution = previous[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            let mut best = substitution.min(previous[j] + 1).min(row[j - 1] + 1);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(before[j - 2] + 1);
            }
            row[j] = best;
        }
        std::mem::swap(&mut before, &mut previous);
        std::mem::swap(&mut previous, &mut row);
    }
    previous[b.len()]
}

/// One problem in a file, with where it is.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{location}: {problem}")]
pub struct ModelError {
    /// The file name as given by the caller.
    pub file: String,
    /// Where in the file.
    pub location: Location,
    /// What is wrong.
    pub problem: Problem,
}

/// Everything wrong with one file (never empty).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelErrors(pub Vec<ModelError>);

impl fmt::Display for ModelErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (index, error) in self.0.iter().enumerate() {
            if index > 0 {
                writeln!(f)?;
            }
            write!(f, "{error}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ModelErrors {}

/// Something in a file that is allowed but probably not meant.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// The file name as given by the caller.
    pub file: String,
    /// Where in the file.
    pub location: Location,
    /// What looks wrong.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.location, self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_count_lines_and_characters() {
        let text = "ab\nçd ef\n";
        let location = Location::from_span(text, 7..9);
        // "ç" is two bytes but one column: "e" is the 4th character of line 2.
        assert_eq!((location.line, location.column), (2, 4));
        let again = Location::from_line_column(text, 2, 4);
        assert_eq!(again.span.start, 7);
    }

    #[test]
    fn suggestions_pick_the_closest_name() {
        let known = vec!["bogie-1".to_owned(), "bogie-2".to_owned(), "body".to_owned()];
        assert_eq!(suggestion("bogey-1", &known, "bodies"), "did you mean `bogie-1`?");
        assert_eq!(suggestion("wheel", &known, "bodies"), "the bodies are: `bogie-1`, `bogie-2`, `body`");
    }

    #[test]
    fn edit_distances_count_a_swap_of_neighbours_as_one_edit() {
        assert_eq!(edit_distance("heigth", "height"), 1);
        assert_eq!(edit_distance("strat", "start"), 1);
        assert_eq!(edit_distance("lenght", "length"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
        // A swap is one edit only between neighbours.
        assert_eq!(edit_distance("abc", "cba"), 2);
    }

    #[test]
    fn each_name_kind_has_its_own_rule() {
        let kinds = [NameKind::Parameter, NameKind::Body, NameKind::Load, NameKind::Link, NameKind::Sensor];
        for kind in kinds {
            assert_eq!(kind.invalid_reason(""), Some("is empty"), "{kind}");
            assert_eq!(kind.invalid_reason("k_2"), None, "{kind}");
            assert!(kind.invalid_reason("a.b").is_some(), "{kind}: `.` separates a DOF name");
            assert!(kind.invalid_reason("a:b").is_some(), "{kind}: `:` separates a channel name");
        }
        // A parameter is a symbol: no `-`, no leading digit.
        assert!(NameKind::Parameter.invalid_reason("k-1").is_some());
        assert!(NameKind::Parameter.invalid_reason("2b").is_some());
        for kind in [NameKind::Body, NameKind::Load, NameKind::Link, NameKind::Sensor] {
            assert_eq!(kind.invalid_reason("primary-11L"), None, "{kind}");
            assert_eq!(kind.invalid_reason("3L"), None, "{kind}");
        }
        let invalid = |kind| Problem::InvalidName { kind, name: "2b".to_owned(), reason: "r" };
        assert_eq!(invalid(NameKind::Parameter).to_string(), "parameter name `2b` r");
        assert_eq!(invalid(NameKind::Sensor).to_string(), "sensor name `2b` r");
        // The help states the rule of the kind at fault.
        assert!(invalid(NameKind::Parameter).help().is_some_and(|help| !help.contains('-')));
        assert_eq!(invalid(NameKind::Link).help().as_deref(), Some("use letters, digits, `_` and `-`"));
        let duplicate = Problem::DuplicateName { kind: NameKind::Load, name: "z1".to_owned() };
        assert_eq!(duplicate.to_string(), "duplicate load name `z1`");
        assert_eq!(duplicate.help().as_deref(), Some("give every load a name of its own"));
    }

    const WEDGE: &[&str] = &["start", "length", "height"];

    #[test]
    fn an_unknown_field_suggests_the_closest_and_lists_the_fields() {
        let problem = Problem::UnknownField {
            field: "heigth".to_owned(),
            container: Some("Wedge".to_owned()),
            expected: WEDGE,
        };
        assert_eq!(problem.to_string(), "unknown field `heigth`, did you mean `height`?");
        assert_eq!(
            problem.help().as_deref(),
            Some("`Wedge` takes the fields `start`, `length` and `height`")
        );
    }

    #[test]
    fn an_unknown_field_far_from_every_field_names_its_container() {
        let problem = Problem::UnknownField {
            field: "z".to_owned(),
            container: Some("Point".to_owned()),
            expected: &["name", "body", "at"],
        };
        assert_eq!(problem.to_string(), "unknown field `z` in `Point`");
        assert_eq!(problem.help().as_deref(), Some("`Point` takes the fields `name`, `body` and `at`"));
        let problem = Problem::UnknownField { field: "x".to_owned(), container: None, expected: &["only"] };
        assert_eq!(problem.to_string(), "unknown field `x`");
        assert_eq!(problem.help().as_deref(), Some("this value takes only the field `only`"));
    }
}
