//! # railmodal-model
//!
//! The model and scenario files of railmodal (docs/format.md): vehicles as
//! rigid plates on vertical springs and dampers, and runs over rail
//! profiles.
//!
//! - [`Model::from_ron`] parses and validates a model file: every problem is
//!   reported with its line and column ([`ModelErrors`]), every number may be
//!   a parameter name ([`Num`]), and each body's loads are combined with it
//!   by the parallel-axis theorem ([`MassProperties`]).
//! - [`Scenario::from_ron`] does the same for a scenario file, and
//!   [`Scenario::signals`] turns the rail profiles into one piecewise-linear
//!   [`Signal`] in time per rail link: the one input type of every response
//!   path.
//!
//! Architecture invariant: this crate knows nothing of matrices, and does no
//! I/O: it is given the text of a file and its name.

#![deny(missing_docs)]

mod error;
mod file;
mod locate;
mod mass;
mod model;
mod number;
mod scenario;
mod signal;
mod sweep;

pub use error::{Location, ModelError, ModelErrors, NameKind, Problem, Warning};
pub use file::{
    BodyFile, DofKind, InertiaFile, LinkFile, LoadFile, LowerFile, ModelFile, Parameters, ProfileElement,
    Rail, ScenarioFile, SensorFile, TrackFile, to_ron,
};
pub use mass::MassProperties;
pub use model::{
    BaseBody, Body, Dof, DofSet, LARGEST_MAGNITUDE, Link, LinkEnd, Load, Model, Parameter, Quantity,
    SMALLEST_MAGNITUDE, Sensor,
};
pub use number::Num;
pub use scenario::{MAX_SAMPLES, Scenario};
pub use signal::{Knot, RailProfile, Signal};

/// Where body `body` (an index into the model's bodies) is defined in the
/// model file's `text`: its `name` field. For errors found after
/// validation, such as a body that no spring holds.
pub fn locate_body(text: &str, body: usize) -> Location {
    let path = [locate::Seg::Field("bodies"), locate::Seg::Index(body), locate::Seg::Field("name")];
    Location::from_span(text, locate::SpanTree::new(text).span(&path))
}

impl ScenarioFile {
    /// Parses a scenario file without validating it.
    pub fn from_ron(file: &str, text: &str) -> Result<ScenarioFile, ModelErrors> {
        model::parse(file, text)
    }
}
