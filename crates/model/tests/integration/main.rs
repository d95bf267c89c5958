//! The integration tests of `railmodal-model`: one test binary, one module per
//! concern (a binary per file would be linked once each).

mod fixtures;
mod inertia;
mod limits;
mod magnitudes;
mod names;
mod scenario_parameters;
mod strings_for_numbers;
mod unknown_fields;
