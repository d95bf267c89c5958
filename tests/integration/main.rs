//! End-to-end and cross-crate tests: one test binary, one module per concern.

mod architecture;
mod bad_input;
mod campaign;
mod commands;
mod cross_checks;
mod docs;
mod fixtures;
mod frf;
mod hostile;
mod limits;
mod measured;
mod plots;
mod properties;
mod respond;
mod robustness;
mod study;
mod support;
mod symbolic;
mod validation;
