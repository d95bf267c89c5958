//! `railmodal polynomial MODEL`: the frequency polynomial, its two routes
//! and how well its roots reproduce the eigenvalues.

use railmodal_report::{PolynomialReport, SymbolicRequest};

use crate::cli::PolynomialArgs;
use crate::commands::numeric_format;
use crate::input::{self, Failure};

pub(crate) fn run(args: &PolynomialArgs) -> Result<String, Failure> {
    if args.symbolic {
        let request =
            SymbolicRequest { symbols: args.symbols.clone(), normalised: false, budget: args.budget };
        return crate::commands::symbolic::run_polynomial(&args.model, &request, args.format);
    }
    let format = numeric_format(args.format)?;
    let loaded = input::model(&args.model)?;
    let report =
        PolynomialReport::new(&loaded.model, args.residues).map_err(|error| loaded.report_failure(error))?;
    Ok(railmodal_output::render::polynomial(&report, format))
}
