//! `railmodal static MODEL`: static equilibrium under gravity.

use railmodal_report::StaticReport;

use crate::cli::StaticArgs;
use crate::input::{self, Failure};

pub(crate) fn run(args: &StaticArgs) -> Result<String, Failure> {
    let loaded = input::model(&args.model)?;
    let report = StaticReport::new(&loaded.model).map_err(|error| loaded.report_failure(error))?;
    Ok(railmodal_output::render::statics(&report, args.format))
}
