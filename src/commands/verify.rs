//! `railmodal verify MODEL SCENARIO`: the closed form against the numeric
//! stepper, channel by channel; and `railmodal converge`: the stepper's error
//! against the closed form as its step or tolerance is refined.

use std::fmt::Write as _;

use railmodal_report::{ConvergeReport, Stepper, VerifyReport};

use crate::cli::{ConvergeArgs, Format, VerifyArgs};
use crate::commands::json_text;
use crate::input::{self, Failure};
use crate::output::Outcome;
use crate::plot;
use railmodal_output::number::significant;
use railmodal_output::table::{Cell, Table};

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
    let stdout = match request.format {
        Format::Json => json_text(&report),
        Format::Csv => verify_csv(&report),
        Format::Text => verify_text(&report),
        format => unreachable!("verify does not offer {format}"),
    };
    Ok((Outcome::from(stdout), report.passed))
}

/// A [`VerifyReport`]'s CSV: one row per channel.
fn verify_csv(report: &VerifyReport) -> String {
    let mut table =
        Table::new(["channel", "unit", "peak", "max_abs_difference", "max_relative_difference", "time"]);
    for c in &report.channels {
        let numbers = [c.peak, c.max_abs_difference, c.max_relative_difference, c.time].map(Cell::exact);
        table.row([Cell::name(&c.name), Cell::plain(c.unit)].into_iter().chain(numbers).collect());
    }
    let mut out = String::new();
    table.print(Format::Csv, &mut out);
    out
}

/// A [`VerifyReport`] as text: what was run, the table, the verdict.
fn verify_text(report: &VerifyReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "verify: `{}` over `{}`, {} samples, {} contact: closed form against {}",
        report.model, report.scenario, report.samples, report.contact, report.method
    );
    let events = &report.events;
    if report.one_sided {
        let _ = match events.first_difference {
            None => writeln!(
                out,
                "contact events: {} on both routes, instants within {} s",
                events.closed_form,
                significant(events.max_time_difference, 3)
            ),
            Some(time) => writeln!(
                out,
                "contact events DIFFER: {} in the closed form, {} in the stepper; they part at t = {} s",
                events.closed_form,
                events.stepper,
                significant(time, 9)
            ),
        };
    }
    let statistics = &report.statistics;
    let _ = writeln!(
        out,
        "stepper: {} steps accepted, {} rejected, {} evaluations, {} factorisations, {} s\n",
        statistics.accepted_steps,
        statistics.rejected_steps,
        statistics.evaluations,
        statistics.factorisations,
        significant(statistics.seconds, 3)
    );
    let mut table = Table::new(["channel", "unit", "peak", "max |Δ|", "max |Δ|/peak", "at t [s]"]);
    for c in &report.channels {
        table.row(vec![
            Cell::name(&c.name),
            Cell::plain(c.unit),
            Cell::significant(c.peak, 4),
            Cell::significant(c.max_abs_difference, 3),
            Cell::significant(c.max_relative_difference, 3),
            Cell::significant(c.time, 6),
        ]);
    }
    table.print(Format::Text, &mut out);
    let _ = writeln!(
        out,
        "\nlargest relative difference {} ({}) {} the tolerance {}: {}",
        significant(report.max_relative_difference, 3),
        report.worst_channel.as_deref().unwrap_or("—"),
        if report.passed { "within" } else { "ABOVE" },
        significant(report.tolerance, 3),
        if report.passed { "the two routes agree" } else { "the two routes DISAGREE" }
    );
    if !report.passed && report.one_sided && events.closed_form > 100 {
        let _ = writeln!(
            out,
            "note: with {} contact events the stepper carries its local error from impact to impact; \
             rerun with a tighter --rk45-tolerance (e.g. 1e-12): the stepper's error falls with it, \
             a fault of the closed form would not",
            events.closed_form
        );
    }
    out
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
    let (parameter_name, order_name) = report.column_names();
    let mut files = Vec::new();
    if let Some(path) = &request.plot {
        files.push((path.clone(), convergence_plot(&report)?.into_bytes()));
    }
    let stdout = match request.format {
        Format::Csv => {
            let mut table = Table::new([
                parameter_name,
                "max_relative_difference",
                order_name,
                "accepted_steps",
                "rejected_steps",
                "evaluations",
            ]);
            for level in &report.levels {
                table.row(vec![
                    Cell::exact(level.parameter),
                    Cell::exact(level.max_relative_difference),
                    level.order.map_or(Cell::Empty, Cell::exact),
                    Cell::plain(level.statistics.accepted.to_string()),
                    Cell::plain(level.statistics.rejected.to_string()),
                    Cell::plain(level.statistics.evaluations.to_string()),
                ]);
            }
            let mut out = String::new();
            table.print(Format::Csv, &mut out);
            out
        }
        Format::Json => json_text(&report),
        Format::Text => {
            let mut out = format!(
                "converge: `{}` over `{}`, {} contact: {} against the closed form (largest difference over all channels, relative to each channel's peak)\n\n",
                report.model,
                report.scenario,
                report.contact,
                report.method.name()
            );
            let mut table = Table::new([parameter_name, "max |Δ|/peak", order_name, "steps", "evaluations"]);
            for level in &report.levels {
                table.row(vec![
                    Cell::significant(level.parameter, 4),
                    Cell::significant(level.max_relative_difference, 3),
                    level.order.map_or(Cell::plain("—"), |o| Cell::decimals(o, 2)),
                    Cell::plain(level.statistics.accepted.to_string()),
                    Cell::plain(level.statistics.evaluations.to_string()),
                ]);
            }
            table.print(Format::Text, &mut out);
            out
        }
        format => unreachable!("converge does not offer {format}"),
    };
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
