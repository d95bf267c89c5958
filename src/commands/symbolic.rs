//! `matrices --symbolic` and `polynomial --symbolic`: the equations of
//! motion and the frequency polynomial as formulas of the named parameters.

use std::path::Path;

use railmodal_report::{SymbolicMatricesReport, SymbolicPolynomialReport, SymbolicRequest};

use crate::cli::Format;
use crate::input::{self, Failure};

pub(crate) fn run_matrices(
    path: &Path,
    request: &SymbolicRequest,
    format: Format,
) -> Result<String, Failure> {
    let loaded = input::model(path)?;
    let report = SymbolicMatricesReport::new(&loaded.model, &loaded.file, request)
        .map_err(|error| loaded.report_failure(error))?;
    Ok(railmodal_output::render::symbolic_matrices(
        &loaded.model,
        &report,
        format,
        "railmodal matrices --symbolic --format latex",
    ))
}

pub(crate) fn run_polynomial(
    path: &Path,
    request: &SymbolicRequest,
    format: Format,
) -> Result<String, Failure> {
    let loaded = input::model(path)?;
    let report = SymbolicPolynomialReport::new(&loaded.model, &loaded.file, request)
        .map_err(|error| loaded.report_failure(error))?;
    Ok(railmodal_output::render::symbolic_polynomial(
        &loaded.model,
        &report,
        format,
        "railmodal polynomial --symbolic",
    ))
}
