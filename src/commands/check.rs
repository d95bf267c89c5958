//! `railmodal check MODEL [SCENARIO]`: validate and summarise.

use railmodal_report::CheckReport;

use crate::cli::CheckArgs;
use crate::input::{self, Failure};

pub(crate) fn run(args: &CheckArgs) -> Result<String, Failure> {
    let loaded = input::model(&args.model)?;
    let scenario = args.scenario.as_deref().map(|path| input::scenario(path, &loaded.model)).transpose()?;
    let report =
        CheckReport::new(&loaded.model, scenario.as_ref()).map_err(|error| loaded.report_failure(error))?;
    Ok(railmodal_output::render::check(&report, &loaded.file, args.format))
}
