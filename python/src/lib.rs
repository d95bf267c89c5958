//! # railmodal-python
//!
//! The compiled part of the Python package `railmodal`: the module
//! `railmodal._native`, which `railmodal/__init__.py` re-exports. It wraps
//! the library crates and adds nothing of its own but the conversions: a
//! model is validated by `railmodal-model` exactly as the command line
//! validates it, and its errors read exactly as the command line prints them
//! (`diagnostic.rs`).
//!
//! Every wrapper owns its Rust value (`Model`, `Scenario`: `Clone`, `Send`,
//! `Sync`) and is a frozen class, so that long computations can borrow it
//! with the interpreter released (`Python::detach`).

#![forbid(unsafe_code)]

mod compute;
mod diagnostic;
mod errors;
mod model;
mod read;
mod scenario;
mod study;

/// railmodal's compiled core (import `railmodal`, not this module).
#[pyo3::pymodule]
mod _native {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::compute::LazyReport;
    #[pymodule_export]
    use crate::errors::{ModelError, ModelWarning, NumericalError, Problem, RequestError};
    #[pymodule_export]
    use crate::model::PyModel;
    #[pymodule_export]
    use crate::scenario::PyScenario;
    #[pymodule_export]
    use crate::study::PyStudy;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        crate::errors::set_class_defaults(m.py())?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
