//! `compare` and `fit`: the model against a measured record.

use std::fmt::Write as _;

use railmodal_report::diagnostic::visible_line;
use railmodal_report::{CompareReport, Field, FitReport};

use crate::Format;
use crate::number::significant;
use crate::table::{Cell, Table};

/// An optional figure, or a dash.
fn maybe(value: Option<f64>, digits: usize) -> Cell {
    value.map_or_else(|| Cell::plain("—"), |value| Cell::significant(value, digits))
}

/// A value CSV may lack: an empty field.
fn exact_or_empty(value: Option<f64>) -> Cell {
    value.map_or(Cell::Empty, Cell::exact)
}

/// `report` as `format` (text, JSON or CSV) writes it; `aligned`: its
/// clock offset was found, not given.
///
/// # Panics
/// For the formats `compare` does not offer.
pub fn compare(report: &CompareReport, aligned: bool, format: Format) -> String {
    match format {
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("compare", format),
        Format::Json => crate::json::pretty(report),
        Format::Csv => {
            let mut table = Table::new([
                "channel",
                "unit",
                "rms_error",
                "normalised_rms_error",
                "peak_error",
                "correlation",
            ]);
            for c in &report.channels {
                table.row(vec![
                    Cell::name(&c.name),
                    Cell::plain(c.unit),
                    Cell::exact(c.rms_error),
                    exact_or_empty(c.normalised_rms_error),
                    Cell::exact(c.peak_error),
                    exact_or_empty(c.correlation),
                ]);
            }
            let mut out = String::new();
            table.print(Format::Csv, &mut out);
            out
        }
        Format::Text => {
            let mut out = format!(
                "compare: `{}` over `{}` against `{}` ({} instants; error = model − measured)\n",
                report.model,
                report.scenario,
                visible_line(&report.measured),
                report.samples
            );
            if let Some(offset) = report.time_offset {
                let how = if aligned { "aligned" } else { "offset" };
                let _ = writeln!(out, "{how}: the model at t + τ, τ = {} s", significant(offset, 6));
            }
            out.push('\n');
            let mut table = Table::new([
                "channel",
                "unit",
                "rms error",
                "rms error / rms measured",
                "peak error",
                "correlation",
            ]);
            for c in &report.channels {
                table.row(vec![
                    Cell::name(&c.name),
                    Cell::plain(c.unit),
                    Cell::significant(c.rms_error, 4),
                    maybe(c.normalised_rms_error, 3),
                    Cell::significant(c.peak_error, 4),
                    c.correlation.map_or_else(|| Cell::plain("—"), |r| Cell::decimals(r, 4)),
                ]);
            }
            table.print(Format::Text, &mut out);
            out
        }
    }
}

/// `report` as `format` (text, JSON or CSV) writes it, a request's field
/// named by `name` (a front end's flag or keyword); `aligned`: its clock
/// offset was fitted, not given.
///
/// # Panics
/// For the formats `fit` does not offer.
pub fn fit(report: &FitReport, aligned: bool, format: Format, name: impl Fn(Field) -> String) -> String {
    match format {
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("fit", format),
        Format::Json => crate::json::pretty(report),
        Format::Csv => {
            let mut table = Table::new(["parameter", "initial", "value", "standard_error", "at_bound"]);
            for p in &report.parameters {
                table.row(vec![
                    Cell::name(&p.name),
                    Cell::exact(p.initial),
                    Cell::exact(p.value),
                    exact_or_empty(p.standard_error),
                    Cell::plain(p.at_bound.unwrap_or("")),
                ]);
            }
            let mut out = String::new();
            table.print(Format::Csv, &mut out);
            out
        }
        Format::Text => {
            let mut out = format!(
                "fit: `{}` over `{}` to `{}` ({} measured values, each channel weighted by 1/rms of its measurement)\n\n",
                report.model,
                report.scenario,
                visible_line(&report.measured),
                report.samples
            );
            let mut table = Table::new(["parameter", "initial", "fitted", "standard error"]);
            for p in &report.parameters {
                table.row(vec![
                    Cell::name(&p.name),
                    Cell::significant(p.initial, 6),
                    match p.at_bound {
                        Some(side) => {
                            Cell::plain(format!("{} (at its {side} bound)", significant(p.value, 8)))
                        }
                        None => Cell::significant(p.value, 8),
                    },
                    maybe(p.standard_error, 3),
                ]);
            }
            if let Some(offset) = report.time_offset {
                let error = report.time_offset_standard_error.flatten();
                table.row(vec![
                    Cell::plain("τ (clock offset, s)"),
                    Cell::plain(if aligned { "aligned" } else { "given" }),
                    Cell::significant(offset, 8),
                    if aligned { maybe(error, 3) } else { Cell::plain("fixed") },
                ]);
            }
            table.print(Format::Text, &mut out);
            if report.parameters.len() > 1 {
                let _ = writeln!(out, "\nCorrelation of the estimates:");
                let mut headers = vec![String::new()];
                headers.extend(report.parameters.iter().map(|p| p.name.clone()));
                let mut matrix = Table::new(headers);
                for (p, row) in report.parameters.iter().zip(&report.correlation) {
                    let mut cells = vec![Cell::name(&p.name)];
                    cells.extend(
                        row.iter().map(|r| r.map_or_else(|| Cell::plain("—"), |r| Cell::decimals(r, 3))),
                    );
                    matrix.row(cells);
                }
                matrix.print(Format::Text, &mut out);
            }
            if !report.non_identifiable.is_empty() {
                let _ = writeln!(
                    out,
                    "\nNot identifiable from this record (the residual is flat along a combination of them; \
                     their values are not estimates): {}",
                    report.non_identifiable.join(", ")
                );
            }
            let pinned: Vec<&str> =
                report.parameters.iter().filter(|p| p.at_bound.is_some()).map(|p| p.name.as_str()).collect();
            if !pinned.is_empty() {
                let _ = writeln!(
                    out,
                    "\nAt a bound (active: the residual falls further beyond it; the value is the bound's, \
                     not an estimate, and has no standard error): {}",
                    pinned.join(", ")
                );
            }
            let _ = writeln!(
                out,
                "\nrms residual {} (relative to the signals); {} iterations; {}",
                significant(report.rms_residual, 3),
                report.iterations,
                if report.converged {
                    "converged".to_owned()
                } else {
                    format!("NOT converged: raise {}", name(Field::MaxIterations))
                }
            );
            out
        }
    }
}
