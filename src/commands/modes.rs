//! `railmodal modes MODEL`: the natural-frequency table.

use railmodal_report::ModesReport;

use crate::cli::ModesArgs;
use crate::input::{self, Failure};
use crate::output::Outcome;
use crate::plot;
use railmodal_output::number::significant;

pub(crate) fn run(args: &ModesArgs) -> Result<Outcome, Failure> {
    let loaded = input::model(&args.model)?;
    if let Some(plot) = &args.plot {
        railmodal_output::check_plot_destination(plot)?;
    }
    let report = ModesReport::new(&loaded.model).map_err(|error| loaded.report_failure(error))?;
    let mut outcome = Outcome::from(railmodal_output::render::modes(&report, args.format));
    if let Some(path) = &args.plot {
        let svg = shape_plot(&report).map_err(|message| Failure::Argument { message, help: None })?;
        outcome.files.push((path.clone(), svg.into_bytes()));
    }
    Ok(outcome)
}

/// One bar panel per mode: each DOF's mass-weighted component `(M^½ φ)ᵢ`
/// (`ModeEntry::mass_weighted`), scaled so the largest magnitude is 1.
/// Unlike raw components these compare translations with rotations (their
/// squares are the DOFs' shares of kinetic energy, for any inertia), and
/// the sign shows which DOFs move in phase.
fn shape_plot(report: &ModesReport) -> Result<String, String> {
    let panels: Vec<plot::BarPanel> = report
        .modes
        .iter()
        .map(|mode| {
            let largest = mode.mass_weighted.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            plot::BarPanel {
                title: format!(
                    "mode {}: {} Hz, {}",
                    mode.mode,
                    significant(mode.frequency_hz, 4),
                    mode.description
                ),
                bars: report
                    .dofs
                    .iter()
                    .zip(&mode.mass_weighted)
                    .map(|(dof, value)| (dof.clone(), if largest > 0.0 { value / largest } else { 0.0 }))
                    .collect(),
            }
        })
        .collect();
    // √M, not `M^½`: the figure has no markup for a superscript.
    let title = format!("{}: undamped mode shapes, (√M φ)ᵢ scaled to the largest = 1", report.model);
    plot::bar_panels(&title, "(√M φ)ᵢ / largest", &panels, 3)
}
