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

mod choice;
mod csv;
mod error;
mod file;
mod grid;
mod limits;
mod locate;
mod mass;
mod model;
mod number;
mod rules;
mod scenario;
mod signal;
mod study;
mod sweep;
mod uses;

pub use choice::{UnknownChoice, parse_choice};
pub use csv::{CsvRow, CsvRows, csv_rows};
pub use error::{
    Location, ModelError, ModelErrors, NameKind, Problem, Warning, closest_name, is_hidden_control,
};
pub use file::{
    BodyFile, DofKind, InertiaFile, LinkFile, LoadFile, LowerFile, ModelFile, Parameters, ProfileElement,
    Rail, ScenarioFile, SensorFile, TrackFile, to_ron,
};
pub use grid::GridInstants;
pub use limits::{
    MAX_BODIES, MAX_DATA_FILE_BYTES, MAX_DOFS, MAX_FILE_BYTES, MAX_LINKS, MAX_LOADS, MAX_OUTPUT_COEFFICIENTS,
    MAX_PARAMETERS, MAX_RAIL_LINKS, MAX_SENSORS,
};
pub use mass::MassProperties;
pub use model::{
    BaseBody, Body, DERIVED_SYMBOL_PREFIXES, Dof, DofSet, LARGEST_MAGNITUDE, Link, LinkEnd, Load, Model,
    Parameter, Quantity, SMALLEST_MAGNITUDE, Sensor, derived_symbol,
};
pub use number::Num;
pub use scenario::{MAX_SAMPLES, ReadProfile, Scenario};
pub use signal::{Knot, RailProfile, SIMULTANEOUS, Signal, merge_simultaneous};
pub use study::{
    Design, Factor, FactorFile, Limits, MAX_CONFIGURATIONS, MAX_LATIN_HYPERCUBE_SAMPLES, MAX_SOBOL_FACTORS,
    Sampler, Sampling, Study, StudyContact, StudyFile, Target, Values,
};
pub use uses::{Owner, QuantityUse, Role};

/// `text` without a leading UTF-8 byte-order mark, which some editors write
/// and RON does not read: front ends strip it as they read a file, so that
/// every location is in the text as an editor shows it.
pub fn without_byte_order_mark(text: String) -> String {
    match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    }
}

/// Where body `body` (an index into the model's bodies) is defined in the
/// model file's `text`: its `name` field. For errors found after
/// validation, such as a body that no spring holds.
pub fn locate_body(text: &str, body: usize) -> Location {
    let path = [locate::Seg::Field("bodies"), locate::Seg::Index(body), locate::Seg::Field("name")];
    Location::from_span(text, locate::SpanTree::new(text).span(&path))
}

/// Where parameter `name` is defined in the model file's `text`: its key in
/// the `parameters` map (`None` if the file defines no such parameter). For
/// errors about a value the parameter is given, such as a sweep's.
pub fn locate_parameter(text: &str, name: &str) -> Option<Location> {
    let tree = locate::SpanTree::new(text);
    let parameters = tree.span(&[locate::Seg::Field("parameters")]);
    (0..)
        .map(|index| tree.span(&[locate::Seg::Field("parameters"), locate::Seg::Key(index)]))
        // Past the last entry the path stops at the map itself.
        .take_while(|key| *key != parameters)
        .find(|key| text[key.clone()].trim_matches('"') == name)
        .map(|key| Location::from_span(text, key))
}

/// Where link `name` is defined in the model file's `text`: its `name`
/// field (`None` if the file has no such link). For errors found after
/// validation about one link, such as a wheel in tension at the start.
pub fn locate_link(text: &str, name: &str) -> Option<Location> {
    let tree = locate::SpanTree::new(text);
    let links = tree.span(&[locate::Seg::Field("links")]);
    (0..)
        .map(|index| {
            tree.span(&[locate::Seg::Field("links"), locate::Seg::Index(index), locate::Seg::Field("name")])
        })
        // Past the last link the path stops at the list itself.
        .take_while(|span| *span != links)
        .find(|span| text[span.clone()].trim_matches('"') == name)
        .map(|span| Location::from_span(text, span))
}

/// The model file's `text` with the named parameters' values replaced by
/// `values` (name, value), everything else — comments, layout, the other
/// numbers — as written; values print as the shortest text that reads back
/// to the same double. `None` if a name is not a key of the file's
/// `parameters` map.
pub fn with_parameter_values(text: &str, values: &[(&str, f64)]) -> Option<String> {
    let tree = locate::SpanTree::new(text);
    let parameters = tree.span(&[locate::Seg::Field("parameters")]);
    let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
    for &(name, value) in values {
        let entry = (0..).map_while(|index| {
            let key = tree.span(&[locate::Seg::Field("parameters"), locate::Seg::Key(index)]);
            // Past the last entry the path stops at the map itself.
            (key != parameters).then_some((index, key))
        });
        let (index, _) = entry.into_iter().find(|(_, key)| text[key.clone()].trim_matches('"') == name)?;
        let span = tree.span(&[locate::Seg::Field("parameters"), locate::Seg::Value(index)]);
        // `{:?}` keeps a decimal point (`1200000.0`), as RON writes a float.
        edits.push((span, format!("{value:?}")));
    }
    edits.sort_by_key(|(span, _)| std::cmp::Reverse(span.start));
    let mut out = text.to_owned();
    for (span, replacement) in edits {
        out.replace_range(span, &replacement);
    }
    Some(out)
}

impl ScenarioFile {
    /// Parses a scenario file without validating it.
    pub fn from_ron(file: &str, text: &str) -> Result<ScenarioFile, ModelErrors> {
        model::parse(file, text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_values_are_replaced_in_place_and_read_back() {
        let text = "// a comment\nModel(\n    name: \"m\",\n    parameters: { \"m\": 20.0, \"k\": 2e3 /* N/m */ },\n    bodies: [Body(name: \"p\", dofs: [Bounce], mass: \"m\", centre_of_mass: (0.0, 0.0, 0.0))],\n    links: [Link(name: \"s\", at: (0.0, 0.0), upper: \"p\", lower: Rail(Left), stiffness: \"k\")],\n)\n";
        let changed =
            with_parameter_values(text, &[("k", 2512.345678901234), ("m", 21.0)]).expect("known names");
        assert!(changed.starts_with("// a comment\n"), "{changed}");
        assert!(changed.contains("\"m\": 21.0, \"k\": 2512.345678901234 /* N/m */"), "{changed}");
        let (model, _) = Model::from_ron("m.ron", &changed).expect("still a valid model");
        assert_eq!(model.parameter("k"), Some(2512.345678901234));
        assert_eq!(with_parameter_values(text, &[("b", 1.0)]), None, "not a parameter of the file");
    }
}
