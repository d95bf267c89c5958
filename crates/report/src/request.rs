//! What a request's refusal says, with the request's fields typed: the
//! library names a field ([`Field`]) and each front end writes it its own
//! way (the command line as its flag, `--steps`; Python as its keyword,
//! `steps=`). The library's crates know no command line (a test holds
//! their string literals to that).

use std::fmt;

/// A field of a request, as the reports know it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Field {
    /// The channels asked for (`respond`).
    Outputs,
    /// The channels drawn (`respond`'s plot).
    PlotChannels,
    /// A model parameter named (`sweep`, `fit`).
    Parameter,
    /// The first value or frequency (`sweep`, `frf`).
    From,
    /// The last value or frequency (`sweep`, `frf`).
    To,
    /// The number of sweep steps.
    Steps,
    /// The number of frequencies (`frf`).
    Points,
    /// Logarithmic spacing of the frequencies (`frf`).
    Log,
    /// The speed over the track (`frf`).
    Speed,
    /// The output channel (`frf`).
    Output,
    /// The file a table is written to (`frf`).
    File,
    /// The rail link driven (`frf`).
    Input,
    /// The quantities kept symbolic.
    Symbols,
    /// The closed form's term budget.
    Budget,
    /// Every entry as a formula (`matrices`).
    Symbolic,
    /// The agreement asked of two routes (`verify`).
    Tolerance,
    /// The number of step halvings (`converge`).
    Levels,
    /// The first step (`converge`).
    Start,
    /// A measured column read as a channel (`compare`, `fit`).
    Map,
    /// The linear contact model chosen (wheels bonded to the rails).
    LinearContact,
    /// The one-sided contact model chosen (a wheel may lift).
    OneSidedContact,
    /// The numeric stepper's relative tolerance (`verify`).
    Rk45Tolerance,
    /// The fit's iteration limit.
    MaxIterations,
}

impl Field {
    /// The field's own name, as a front end without flags or keywords
    /// writes it (`plot channels`).
    pub fn name(self) -> &'static str {
        match self {
            Field::Outputs => "outputs",
            Field::PlotChannels => "plot channels",
            Field::Parameter => "parameter",
            Field::From => "from",
            Field::To => "to",
            Field::Steps => "steps",
            Field::Points => "points",
            Field::Log => "log",
            Field::Speed => "speed",
            Field::Output => "output",
            Field::File => "file",
            Field::Input => "input",
            Field::Symbols => "symbols",
            Field::Budget => "budget",
            Field::Symbolic => "symbolic",
            Field::Tolerance => "tolerance",
            Field::Levels => "levels",
            Field::Start => "start",
            Field::Map => "map",
            Field::LinearContact => "linear contact",
            Field::OneSidedContact => "one-sided contact",
            Field::Rk45Tolerance => "rk45 tolerance",
            Field::MaxIterations => "max iterations",
        }
    }
}

/// One piece of a [`Wording`].
#[derive(Clone, Debug, PartialEq)]
pub enum Piece {
    /// Words as they are.
    Text(String),
    /// A field, written as the front end writes it.
    Field(Field),
}

impl From<&str> for Piece {
    fn from(text: &str) -> Self {
        Piece::Text(text.to_owned())
    }
}

impl From<String> for Piece {
    fn from(text: String) -> Self {
        Piece::Text(text)
    }
}

impl From<Field> for Piece {
    fn from(field: Field) -> Self {
        Piece::Field(field)
    }
}

/// A sentence that may name request fields.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Wording(pub Vec<Piece>);

impl Wording {
    /// The sentence with each field written by `name`.
    pub fn render(&self, name: impl Fn(Field) -> String) -> String {
        let mut out = String::new();
        for piece in &self.0 {
            match piece {
                Piece::Text(text) => out.push_str(text),
                Piece::Field(field) => out.push_str(&name(*field)),
            }
        }
        out
    }

    /// Whether a piece names `field`.
    pub fn names(&self, field: Field) -> bool {
        self.0.contains(&Piece::Field(field))
    }
}

/// Each field by its own name ([`Field::name`]).
impl fmt::Display for Wording {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(|field| field.name().to_owned()))
    }
}

impl From<&str> for Wording {
    fn from(text: &str) -> Self {
        Wording(vec![text.into()])
    }
}

impl From<String> for Wording {
    fn from(text: String) -> Self {
        Wording(vec![text.into()])
    }
}

/// A [`Wording`] from pieces: text (`&str`, `String`) and [`Field`]s.
macro_rules! wording {
    ($($piece:expr),* $(,)?) => {
        $crate::request::Wording(vec![$($crate::request::Piece::from($piece)),*])
    };
}
pub(crate) use wording;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_front_end_writes_the_fields_its_own_way() {
        let said = wording![Field::Steps, " 0 is out of range; give ", Field::From, format!(" < {}", 2)];
        assert_eq!(
            said.render(|field| format!("--{}", field.name())),
            "--steps 0 is out of range; give --from < 2"
        );
        assert_eq!(
            said.render(|field| format!("{}=", field.name())),
            "steps= 0 is out of range; give from= < 2"
        );
        assert_eq!(said.to_string(), "steps 0 is out of range; give from < 2");
        assert!(said.names(Field::From) && !said.names(Field::To));
    }
}
