//! `verify`: the closed form against the numeric stepper, channel by
//! channel; `converge`: the stepper's error as its step or tolerance is
//! refined.

use std::fmt::Write as _;

use railmodal_report::{ConvergeReport, Field, VerifyReport};

use crate::Format;
use crate::number::significant;
use crate::table::{Cell, Table};

/// `report` as `format` (text, JSON or CSV) writes it, a request's field
/// named by `name` (a front end's flag or keyword).
///
/// # Panics
/// For the formats `verify` does not offer.
pub fn verify(report: &VerifyReport, format: Format, name: impl Fn(Field) -> String) -> String {
    match format {
        Format::Json => crate::json::pretty(report),
        Format::Csv => verify_csv(report),
        Format::Text => verify_text(report, &name),
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("verify", format),
    }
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
fn verify_text(report: &VerifyReport, name: &dyn Fn(Field) -> String) -> String {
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
             rerun with a tighter {} (e.g. 1e-12): the stepper's error falls with it, \
             a fault of the closed form would not",
            events.closed_form,
            name(Field::Rk45Tolerance)
        );
    }
    out
}

/// `report` as `format` (text, JSON or CSV) writes it.
///
/// # Panics
/// For the formats `converge` does not offer.
pub fn converge(report: &ConvergeReport, format: Format) -> String {
    let (parameter_name, order_name) = report.column_names();
    match format {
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
        Format::Json => crate::json::pretty(report),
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
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("converge", format),
    }
}
