//! `railmodal matrices MODEL`: the assembled equations of motion.

use std::fmt::Write as _;

use railmodal_report::{MatricesReport, SymbolicRequest};

use crate::cli::{Format, MatricesArgs};
use crate::commands::{json_text, numeric_format};
use crate::input::{self, Failure};
use railmodal_output::table::{Cell, Table};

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
    Ok(match format {
        Format::Text => text(&report),
        Format::Json => json_text(&report),
        Format::Csv => csv(&report),
        format => unreachable!("matrices does not offer {format}"),
    })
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
