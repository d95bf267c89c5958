//! `railmodal matrices MODEL`: the assembled equations of motion.

use railmodal_report::{MatricesReport, SymbolicRequest};

use crate::cli::MatricesArgs;
use crate::commands::numeric_format;
use crate::input::{self, Failure};

pub(crate) fn run(args: &MatricesArgs) -> Result<String, Failure> {
    if args.symbolic {
        let request = SymbolicRequest {
            symbols: args.symbols.clone(),
            normalised: args.normalised,
            budget: railmodal_assembly::TERM_BUDGET,
        };
        return crate::commands::symbolic::run_matrices(&args.model, &request, args.format);
    }
    let format = numeric_format(args.format)?;
    let loaded = input::model(&args.model)?;
    let report = MatricesReport::new(&loaded.model);
    Ok(railmodal_output::render::matrices(&report, format))
}
