//! `railmodal verify MODEL SCENARIO`: the closed form against the numeric
//! stepper, channel by channel; and `railmodal converge`: the stepper's error
//! against the closed form as its step or tolerance is refined.

use railmodal_report::{ConvergeReport, Stepper, VerifyReport};

use crate::cli::{ConvergeArgs, VerifyArgs};
use crate::input::{self, Failure};
use crate::output::Outcome;
use crate::plot;

/// The outcome and whether every channel is within the tolerance.
pub(crate) fn verify(request: &VerifyArgs) -> Result<(Outcome, bool), Failure> {
    let loaded = input::model(&request.model)?;
    let scenario = input::scenario(&request.scenario, &loaded.model)?;
    let computation = railmodal_report::VerifyRequest {
        method: request.method,
        contact: request.contact,
        tolerance: request.tolerance,
        rk45_tolerance: request.rk45_tolerance,
        step: request.step,
    };
    let report = VerifyReport::new(&loaded.model, &scenario, &computation)
        .map_err(|error| loaded.report_failure(error))?;
    let stdout = railmodal_output::render::verify(&report, request.format, crate::cli::flag);
    Ok((Outcome::from(stdout), report.passed))
}

pub(crate) fn converge(request: &ConvergeArgs) -> Result<Outcome, Failure> {
    let loaded = input::model(&request.model)?;
    let scenario = input::scenario(&request.scenario, &loaded.model)?;
    if let Some(plot) = &request.plot {
        railmodal_output::check_plot_destination(plot)?;
    }
    let computation = railmodal_report::ConvergeRequest {
        method: request.method,
        contact: request.contact,
        levels: request.levels,
        start: request.start,
    };
    let report = ConvergeReport::new(&loaded.model, &scenario, &computation)
        .map_err(|error| loaded.report_failure(error))?;
    let mut files = Vec::new();
    if let Some(path) = &request.plot {
        files.push((path.clone(), convergence_plot(&report)?.into_bytes()));
    }
    let stdout = railmodal_output::render::converge(&report, request.format);
    Ok(Outcome { stdout, files, ..Outcome::default() })
}

/// The error against the step or tolerance on log axes, with the slope the
/// method should show.
fn convergence_plot(report: &ConvergeReport) -> Result<String, Failure> {
    let name = report.method.name();
    let points: Vec<(f64, f64)> =
        report.levels.iter().map(|level| (level.parameter, level.max_relative_difference)).collect();
    // Error ∝ Δt² for Newmark's average acceleration; ∝ the tolerance for an
    // ideally tuned RK45.
    let (x, slope, reference_name) = match report.method {
        Stepper::Newmark => (plot::Axis::log("step Δt", "s"), 2.0, "slope 2 (error ∝ Δt²)"),
        Stepper::Rk45 => (plot::Axis::log("relative tolerance", ""), 1.0, "slope 1 (error ∝ tolerance)"),
    };
    let reference = plot::power_law_below(&points, slope, 3.0);
    let panel = plot::LinePanel {
        title: format!("{}: error of {name} against the closed form", report.model),
        x,
        y: plot::Axis::log("max |Δ| / peak", ""),
        series: vec![plot::Series::markers(name, points), plot::Series::reference(reference_name, reference)],
    };
    plot::line_panels(&[panel]).map_err(|message| Failure::Argument { message, help: None })
}
