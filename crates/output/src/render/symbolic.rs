//! `matrices --symbolic` and `polynomial --symbolic`: the equations of
//! motion and the frequency polynomial as formulas of the named parameters.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use railmodal_assembly::{Expression, SymbolicAssembly};
use railmodal_model::Model;
use railmodal_report::{SymbolicMatricesReport, SymbolicMatrix, SymbolicPolynomialReport};

use crate::Format;
use crate::number::significant;
use crate::table::csv_field;

/// `report` on `model` as `format` (text, JSON, CSV or LaTeX) writes it;
/// the LaTeX's first comment says it was `produced_by` this (a command
/// line, a call).
///
/// # Panics
/// For Markdown and `.npz`, which the formulas are not offered in.
pub fn symbolic_matrices(
    model: &Model,
    report: &SymbolicMatricesReport,
    format: Format,
    produced_by: &str,
) -> String {
    let (dofs, inputs) = (&report.dofs, &report.inputs);
    let (assembly, definitions, values) = (&report.assembly, &report.definitions, &report.values);
    let list = report.matrices();
    match format {
        Format::Markdown | Format::Npz => super::not_offered("the symbolic matrices", format),
        Format::Text => {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "Equations of motion of `{}` as formulas: M q'' + B q' + K q = Ke h + Be h' + g\n\
                 q = ({}); h = heights under the rail links ({}). Entries not listed are zero.",
                model.name,
                dofs.join(", "),
                if inputs.is_empty() { "none".to_owned() } else { inputs.join(", ") }
            );
            for shown in &list {
                let SymbolicMatrix { title, matrix, .. } = shown;
                let columns = report.columns(shown);
                let _ = writeln!(out, "\n{title}");
                let mut any = false;
                for i in 0..matrix.rows() {
                    for j in 0..matrix.cols() {
                        let entry = &matrix[(i, j)];
                        if !entry.is_empty() {
                            any = true;
                            let _ = writeln!(out, "  [{}, {}] = {entry}", dofs[i], columns[j]);
                        }
                    }
                }
                if !any {
                    let _ = writeln!(out, "  (all zero)");
                }
            }
            let _ = writeln!(out, "\ng, generalised force of gravity");
            for (dof, entry) in dofs.iter().zip(&assembly.assembled.gravity) {
                if !entry.is_empty() {
                    let _ = writeln!(out, "  [{dof}] = {entry}");
                }
            }
            rows_text(&mut out, model, assembly);
            definitions_text(&mut out, definitions, values);
            out
        }
        Format::Json => crate::json::pretty(report),
        Format::Csv => {
            let mut out = String::from("matrix,row,column,value\n");
            for shown in &list {
                let SymbolicMatrix { key, matrix, .. } = shown;
                let columns = report.columns(shown);
                for i in 0..matrix.rows() {
                    for j in 0..matrix.cols() {
                        let _ = writeln!(
                            out,
                            "{key},{},{},{}",
                            csv_field(&dofs[i]),
                            csv_field(&columns[j]),
                            csv_field(&matrix[(i, j)].to_plain())
                        );
                    }
                }
            }
            for (symbol, definition) in definitions {
                let _ =
                    writeln!(out, "definition,{},,{}", csv_field(symbol), csv_field(&definition.to_plain()));
            }
            out
        }
        Format::Latex => {
            let name = |symbol: &str| assembly.quantities.latex_name(symbol);
            let mut out = String::new();
            let _ = writeln!(
                out,
                "% Equations of motion of `{}` ({produced_by}); needs amsmath.\n\
                 % q = ({}); h = ({}).",
                model.name,
                dofs.join(", "),
                inputs.join(", ")
            );
            for SymbolicMatrix { title, latex, matrix, .. } in &list {
                let _ = writeln!(out, "% {title}\n\\begin{{equation}}\n{latex} = \\begin{{pmatrix}}");
                for i in 0..matrix.rows() {
                    let cells: Vec<String> =
                        matrix.row(i).iter().map(|entry| entry.to_latex(&name)).collect();
                    let end = if i + 1 < matrix.rows() { " \\\\" } else { "" };
                    let _ = writeln!(out, "{}{end}", cells.join(" & "));
                }
                let _ = writeln!(out, "\\end{{pmatrix}}\n\\end{{equation}}");
            }
            latex_definitions(&mut out, definitions, &name);
            out
        }
    }
}

/// `report` on `model` as `format` (text, JSON, CSV or LaTeX) writes it;
/// the LaTeX's first comment says it was `produced_by` this.
///
/// # Panics
/// For Markdown and `.npz`, which the formulas are not offered in.
pub fn symbolic_polynomial(
    model: &Model,
    report: &SymbolicPolynomialReport,
    format: Format,
    produced_by: &str,
) -> String {
    let SymbolicPolynomialReport { assembly, terms, evaluated, diagonal, definitions, values, .. } = report;
    let polynomial = report;
    match format {
        Format::Markdown | Format::Npz => super::not_offered("the symbolic polynomial", format),
        Format::Text => {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "Frequency polynomial of `{}` in closed form: det(M λ + K) = Σ c_k λ^k, λ = p² ({terms} terms)\n",
                model.name
            );
            for (k, coefficient) in polynomial.coefficients.iter().enumerate() {
                let _ = writeln!(out, "c_{k} = {coefficient}\n    (= {})", significant(evaluated[k], 10));
            }
            let _ = writeln!(
                out,
                "\nNormalised, det((E+S) λ + D·K) = det(M λ + K) / ({}):\n",
                diagonal.join(" · ")
            );
            for (k, coefficient) in polynomial.normalised.iter().enumerate() {
                let _ = writeln!(out, "c_{k} = {coefficient}");
            }
            definitions_text(&mut out, definitions, values);
            out
        }
        Format::Json => crate::json::pretty(report),
        Format::Csv => {
            let mut out = String::from("polynomial,power,expression\n");
            for (label, list) in
                [("det(M λ + K)", &polynomial.coefficients), ("normalised", &polynomial.normalised)]
            {
                for (k, coefficient) in list.iter().enumerate() {
                    let _ = writeln!(out, "{},{k},{}", csv_field(label), csv_field(&coefficient.to_plain()));
                }
            }
            for (symbol, definition) in definitions {
                let _ =
                    writeln!(out, "definition,{},{}", csv_field(symbol), csv_field(&definition.to_plain()));
            }
            out
        }
        Format::Latex => {
            let name = |symbol: &str| assembly.quantities.latex_name(symbol);
            let mut out = format!(
                "% Frequency polynomial of `{}`: det(M λ + K) = Σ c_k λ^k ({produced_by}); needs amsmath.\n",
                model.name
            );
            let rows = polynomial
                .coefficients
                .iter()
                .enumerate()
                .map(|(k, c)| (format!("c_{{{k}}}"), c.to_latex(&name)));
            latex_align(&mut out, rows);
            latex_definitions(&mut out, definitions, &name);
            out
        }
    }
}

fn rows_text(out: &mut String, model: &Model, assembly: &SymbolicAssembly) {
    let dofs = model.dof_names();
    let row_text = |row: &[Expression]| {
        let terms: Vec<String> = row
            .iter()
            .zip(&dofs)
            .filter(|(entry, _)| !entry.is_empty())
            .map(|(entry, dof)| format!("({entry})·{dof}"))
            .collect();
        if terms.is_empty() { "0".to_owned() } else { terms.join(" + ") }
    };
    if !model.sensors.is_empty() {
        let _ = writeln!(out, "\nSensor displacements");
        for (sensor, row) in model.sensors.iter().zip(&assembly.sensor_rows) {
            let _ = writeln!(out, "  {} = {}", sensor.name, row_text(row));
        }
    }
    let _ = writeln!(out, "\nLink deflections (the DOF part; a rail link also has −h)");
    for (link, row) in model.links.iter().zip(&assembly.link_rows) {
        let _ = writeln!(out, "  {} = {}", link.name, row_text(row));
    }
}

fn definitions_text(
    out: &mut String,
    definitions: &BTreeMap<String, Expression>,
    values: &BTreeMap<String, f64>,
) {
    if !definitions.is_empty() {
        let _ = writeln!(out, "\nDerived body quantities (combined base body and loads)");
        for (symbol, definition) in definitions {
            let _ = writeln!(out, "  {symbol} = {definition}");
        }
    }
    if !values.is_empty() {
        let _ = writeln!(out, "\nValues");
        for (symbol, value) in values {
            let _ = writeln!(out, "  {symbol} = {}", significant(*value, 10));
        }
    }
}

fn latex_definitions(
    out: &mut String,
    definitions: &BTreeMap<String, Expression>,
    name: &dyn Fn(&str) -> String,
) {
    if definitions.is_empty() {
        return;
    }
    out.push_str("% Derived body quantities\n");
    latex_align(
        out,
        definitions.iter().map(|(symbol, definition)| (name(symbol), definition.to_latex(name))),
    );
}

/// An `align*` block of `left &= right` lines.
fn latex_align(out: &mut String, rows: impl Iterator<Item = (String, String)>) {
    let lines: Vec<String> = rows.map(|(left, right)| format!("{left} &= {right}")).collect();
    let _ = writeln!(out, "\\begin{{align*}}\n{}\n\\end{{align*}}", lines.join(" \\\\\n"));
}
