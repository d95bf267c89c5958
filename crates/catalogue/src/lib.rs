//! # railmodal-catalogue
//!
//! One catalogue of the canonical problems in `fixtures/` (their provenance
//! is in `fixtures/README.md`), so that tests, benchmarks and docs use the
//! same files and none spells out a path of its own.

#![deny(missing_docs)]

mod case;
pub mod random;

pub use case::Case;

use std::path::PathBuf;

use railmodal_model::{Model, Scenario};

/// The folder holding the fixtures.
pub fn fixtures_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// Every model fixture, by file stem (`models/<stem>.ron`).
pub const MODELS: &[&str] = &[
    "quarter",
    "planar",
    "spatial",
    "wagon",
    "wagon-damped",
    "wagon-A",
    "wagon-A-damped",
    "wagon-B",
    "wagon-B-damped",
    "wagon-C",
    "wagon-C-damped",
    "wagon-D",
    "wagon-D-damped",
    "published/barton-fieldhouse-quarter-car",
    "published/edwards-penney-two-axle-car",
    "graded/stiff-plate",
    "graded/stiff-plate-1e13",
    "graded/wheel-on-contact",
];

/// The wagon with its wheelsets as bodies on Hertzian contacts
/// (`models/wagon-B*-wheelsets.ron`): 17 DOFs with 190 Hz wheelset modes,
/// kept out of [`MODELS`], whose every fixture also takes the closed-form
/// polynomial (at most 16 DOFs) and the validation report's runs.
pub const WHEELSETS: &[&str] = &["wagon-B-wheelsets", "wagon-B-damped-wheelsets"];

/// The graded models (`models/graded/`), whose damped roots are known to
/// 25 digits (`reference/damped-roots.json`).
pub const GRADED: &[&str] = &["graded/stiff-plate", "graded/stiff-plate-1e13", "graded/wheel-on-contact"];

/// The high-precision damped roots of a [`GRADED`] model, Im λ ≥ 0,
/// ascending by |λ|: `(re, im)` in 1/s, to about 25 digits
/// (`fixtures/reference/damped_roots.py`).
///
/// # Panics
/// If the reference file or the model's entry is missing.
pub fn damped_roots(stem: &str) -> Vec<(f64, f64)> {
    let path = fixtures_dir().join("reference/damped-roots.json");
    let text = read(&path);
    let value: serde_json::Value = serde_json::from_str(&text).expect("valid reference JSON");
    let roots = value[stem].as_array().unwrap_or_else(|| panic!("no reference roots for {stem}"));
    let number = |root: &serde_json::Value, key: &str| -> f64 {
        root[key].as_str().and_then(|text| text.parse().ok()).expect("a decimal string")
    };
    roots.iter().map(|root| (number(root, "re"), number(root, "im"))).collect()
}

/// The wagon's load variants (`wagon-<variant>.ron`).
pub const WAGON_LOADS: &[&str] = &["A", "B", "C", "D"];

/// Every scenario fixture, by file stem (`scenarios/<stem>.ron`), with the
/// model fixtures it is meant for.
pub const SCENARIOS: &[(&str, &[&str])] = &[
    ("wedges-I", &["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"]),
    ("wedges-II", &["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"]),
    ("wedges-III", &["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"]),
    ("wedges-IV", &["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"]),
    ("plate-wedge", &["quarter", "planar", "spatial"]),
    ("wedge-drop", &["wagon-B-damped", "wagon-B-damped-wheelsets"]),
];

/// The path of model fixture `stem`.
pub fn model_path(stem: &str) -> PathBuf {
    fixtures_dir().join("models").join(format!("{stem}.ron"))
}

/// The path of scenario fixture `stem`.
pub fn scenario_path(stem: &str) -> PathBuf {
    fixtures_dir().join("scenarios").join(format!("{stem}.ron"))
}

fn read(path: &PathBuf) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|error| panic!("reading {}: {error}", path.display()))
}

/// The text of model fixture `stem`.
pub fn model_text(stem: &str) -> String {
    read(&model_path(stem))
}

/// Model fixture `stem`, parsed and validated.
///
/// # Panics
/// If the fixture is missing or invalid: fixtures are part of the tests.
pub fn model(stem: &str) -> Model {
    let path = model_path(stem);
    match Model::from_ron(&path.display().to_string(), &read(&path)) {
        Ok((model, _)) => model,
        Err(errors) => panic!("fixture {stem} is invalid:\n{errors}"),
    }
}

/// Scenario fixture `stem` for `model`, parsed and validated.
///
/// # Panics
/// If the fixture is missing or invalid.
pub fn scenario(stem: &str, model: &Model) -> Scenario {
    let path = scenario_path(stem);
    match Scenario::from_ron(&path.display().to_string(), &read(&path), model) {
        Ok((scenario, _)) => scenario,
        Err(errors) => panic!("fixture {stem} is invalid:\n{errors}"),
    }
}
