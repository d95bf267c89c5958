//! `matrices`: the assembled equations of motion, as numbers.

use std::fmt::Write as _;

use railmodal_report::MatricesReport;

use crate::Format;
use crate::table::{Cell, Table};

/// `report` as `format` (text, JSON or CSV) writes it.
///
/// # Panics
/// For the formats the numeric matrices are not offered in (LaTeX is for
/// the symbolic ones).
pub fn matrices(report: &MatricesReport, format: Format) -> String {
    match format {
        Format::Text => text(report),
        Format::Json => crate::json::pretty(report),
        Format::Csv => csv(report),
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("matrices", format),
    }
}

fn text(report: &MatricesReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Equations of motion of `{}`: M q'' + B q' + K q = Ke h + Be h' + g\n\
         q = ({}); h = heights under the rail links ({}).\n\
         Entry (i, j) has the unit of force or moment i per unit of displacement or angle j.",
        report.model,
        report.dofs.join(", "),
        if report.inputs.is_empty() { "none".to_owned() } else { report.inputs.join(", ") },
    );
    for matrix in &report.matrices {
        if matrix.values.cols() == 0 {
            continue;
        }
        let _ = writeln!(out, "\n{}", matrix.title);
        let columns = report.column_names(matrix);
        let headers: Vec<String> = if columns.is_empty() {
            vec![String::new(), String::new()]
        } else {
            std::iter::once(String::new()).chain(columns.iter().cloned()).collect()
        };
        let mut table = Table::new(headers);
        for i in 0..matrix.values.rows() {
            let mut cells = vec![Cell::name(&report.dofs[i])];
            cells.extend(matrix.values.row(i).iter().map(|&value| Cell::significant(value, 6)));
            table.row(cells);
        }
        table.print(Format::Text, &mut out);
    }
    out
}

fn csv(report: &MatricesReport) -> String {
    let mut table = Table::new(["matrix", "row", "column", "value"]);
    for matrix in &report.matrices {
        let columns = report.column_names(matrix);
        for i in 0..matrix.values.rows() {
            for j in 0..matrix.values.cols() {
                table.row(vec![
                    Cell::plain(matrix.key),
                    Cell::name(&report.dofs[i]),
                    Cell::name(columns.get(j).map_or("", String::as_str)),
                    Cell::exact(matrix.values[(i, j)]),
                ]);
            }
        }
    }
    let mut out = String::new();
    table.print(Format::Csv, &mut out);
    out
}
