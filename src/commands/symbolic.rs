//! `matrices --symbolic` and `polynomial --symbolic`: the equations of
//! motion and the frequency polynomial as formulas of the named parameters.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use railmodal_assembly::{AssemblyError, Expression, Keep, Matrix, SymbolicAssembly};
use railmodal_model::Model;
use serde_json::json;

use crate::cli::MatrixFormat;
use crate::commands::json_text;
use crate::format::{csv_field, significant};
use crate::input::{self, Failure};

/// What `--symbolic` was asked for.
pub(crate) struct Request {
    /// `--symbols`: keep only these symbolic.
    pub(crate) symbols: Option<Vec<String>>,
    /// `--normalised` (matrices only).
    pub(crate) normalised: bool,
    /// `--budget` (polynomial only).
    pub(crate) budget: usize,
}

impl Request {
    fn keep(&self) -> Keep {
        match &self.symbols {
            None => Keep::All,
            Some(names) => Keep::Only(names.iter().cloned().collect()),
        }
    }
}

fn failure(model: &Model, file: &str, error: AssemblyError) -> Failure {
    let parameters: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
    let help = match &error {
        AssemblyError::UnknownSymbol { known, .. } => Some(format!("the symbols are: {}", known.join(", "))),
        AssemblyError::SymbolClash { .. } => {
            Some("rename the parameter or the body so that the names differ".to_owned())
        }
        AssemblyError::TooManyDofs { .. } => {
            Some("`matrices --symbolic` still gives every entry as a formula".to_owned())
        }
        AssemblyError::OverBudget { .. } => Some(if parameters.is_empty() {
            "keep only some quantities symbolic with --symbols NAME,… (the derived body quantities), or raise --budget"
                .to_owned()
        } else {
            format!(
                "keep only some quantities symbolic, e.g. --symbols {} (the parameters are: {}), or raise --budget",
                parameters.iter().take(2).copied().collect::<Vec<_>>().join(","),
                parameters.join(", ")
            )
        }),
        _ => None,
    };
    Failure::Argument { message: format!("{file}: {error}"), help }
}

/// One matrix of the output.
struct Shown<'a> {
    /// Its JSON key and CSV `matrix` field.
    key: &'static str,
    /// Its heading in text and its LaTeX comment.
    title: &'static str,
    /// Its symbol in LaTeX.
    latex: &'static str,
    matrix: &'a Matrix<Expression>,
    /// Whether its columns are the rail inputs (else the DOFs).
    by_input: bool,
}

/// Every matrix with its JSON key, title and LaTeX symbol; the rows are the
/// DOFs, the columns the DOFs or the inputs.
fn matrices<'a>(assembly: &'a SymbolicAssembly, normalised: bool) -> Vec<Shown<'a>> {
    let shown = |key, title, latex, matrix, by_input| Shown { key, title, latex, matrix, by_input };
    let a = &assembly.assembled;
    let mut list = vec![
        shown("M", "M, mass matrix", "M", &a.mass, false),
        shown("B", "B, damping matrix", "B", &a.damping, false),
        shown("K", "K, stiffness matrix", "K", &a.stiffness, false),
        shown("Ke", "Ke, generalised force per unit rail height", "K_e", &a.input_stiffness, true),
        shown("Be", "Be, generalised force per unit rail height rate", "B_e", &a.input_damping, true),
    ];
    if normalised {
        let n = &assembly.normalised;
        list.extend([
            shown("E_plus_S", "E + S = D·M (D = diag(1/M_ii))", "E + S", &n.mass, false),
            shown("DB", "D·B", "D B", &n.damping, false),
            shown("DK", "D·K", "D K", &n.stiffness, false),
            shown("DKe", "D·Ke", "D K_e", &n.input_stiffness, true),
            shown("DBe", "D·Be", "D B_e", &n.input_damping, true),
        ]);
    }
    list
}

/// Every formula the output shows, for its definitions and values.
fn shown<'a>(assembly: &'a SymbolicAssembly, normalised: bool) -> Vec<&'a Expression> {
    let mut all: Vec<&Expression> = Vec::new();
    for Shown { matrix, .. } in matrices(assembly, normalised) {
        for i in 0..matrix.rows() {
            all.extend(matrix.row(i));
        }
    }
    all.extend(&assembly.assembled.gravity);
    all.extend(assembly.sensor_rows.iter().flatten());
    all.extend(assembly.link_rows.iter().flatten());
    if normalised {
        all.extend(&assembly.normalised.scale);
    }
    all
}

/// The value of every symbol that `expressions` or their definitions use.
fn values<'e>(
    assembly: &SymbolicAssembly,
    expressions: impl IntoIterator<Item = &'e Expression>,
    definitions: &'e BTreeMap<String, Expression>,
) -> BTreeMap<String, f64> {
    let mut symbols: BTreeMap<String, f64> = BTreeMap::new();
    for expression in expressions.into_iter().chain(definitions.values()) {
        for symbol in expression.symbols() {
            symbols.insert(symbol.to_owned(), assembly.quantities.value(symbol));
        }
    }
    for symbol in definitions.keys() {
        symbols.insert(symbol.clone(), assembly.quantities.value(symbol));
    }
    symbols
}

pub(crate) fn run_matrices(path: &Path, request: &Request, format: MatrixFormat) -> Result<String, Failure> {
    let loaded = input::model(path)?;
    let model = &loaded.model;
    let assembly =
        SymbolicAssembly::new(model, &request.keep()).map_err(|error| failure(model, &loaded.file, error))?;
    let shown = shown(&assembly, request.normalised);
    let definitions = assembly.quantities.definitions(shown.iter().copied());
    let values = values(&assembly, shown.iter().copied(), &definitions);
    let dofs = model.dof_names();
    let inputs: Vec<String> = model.rail_links().iter().map(|&l| model.links[l].name.clone()).collect();
    let list = matrices(&assembly, request.normalised);
    Ok(match format {
        MatrixFormat::Text => {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "Equations of motion of `{}` as formulas: M q'' + B q' + K q = Ke h + Be h' + g\n\
                 q = ({}); h = heights under the rail links ({}). Entries not listed are zero.",
                model.name,
                dofs.join(", "),
                if inputs.is_empty() { "none".to_owned() } else { inputs.join(", ") }
            );
            for Shown { title, matrix, by_input, .. } in &list {
                let columns = if *by_input { &inputs } else { &dofs };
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
            rows_text(&mut out, model, &assembly);
            definitions_text(&mut out, &definitions, &values);
            out
        }
        MatrixFormat::Json => {
            let mut object = serde_json::Map::new();
            object.insert("model".to_owned(), json!(model.name));
            object.insert("dofs".to_owned(), json!(dofs));
            object.insert("inputs".to_owned(), json!(inputs));
            for Shown { key, matrix, .. } in &list {
                object.insert((*key).to_owned(), matrix_json(matrix));
            }
            object.insert("gravity".to_owned(), json!(plain_all(&assembly.assembled.gravity)));
            if request.normalised {
                object.insert("D".to_owned(), json!(plain_all(&assembly.normalised.scale)));
            }
            let sensors: serde_json::Map<String, serde_json::Value> = model
                .sensors
                .iter()
                .zip(&assembly.sensor_rows)
                .map(|(sensor, row)| (sensor.name.clone(), json!(plain_all(row))))
                .collect();
            let links: serde_json::Map<String, serde_json::Value> = model
                .links
                .iter()
                .zip(&assembly.link_rows)
                .map(|(link, row)| (link.name.clone(), json!(plain_all(row))))
                .collect();
            object.insert("sensor_rows".to_owned(), serde_json::Value::Object(sensors));
            object.insert("link_deflection_rows".to_owned(), serde_json::Value::Object(links));
            object.insert("definitions".to_owned(), definitions_json(&definitions));
            object.insert("values".to_owned(), json!(values));
            json_text(&serde_json::Value::Object(object))
        }
        MatrixFormat::Csv => {
            let mut out = String::from("matrix,row,column,value\n");
            for Shown { key, matrix, by_input, .. } in &list {
                let columns = if *by_input { &inputs } else { &dofs };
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
            for (symbol, definition) in &definitions {
                let _ =
                    writeln!(out, "definition,{},,{}", csv_field(symbol), csv_field(&definition.to_plain()));
            }
            out
        }
        MatrixFormat::Latex => {
            let name = |symbol: &str| assembly.quantities.latex_name(symbol);
            let mut out = String::new();
            let _ = writeln!(
                out,
                "% Equations of motion of `{}` (railmodal matrices --symbolic --format latex); needs amsmath.\n\
                 % q = ({}); h = ({}).",
                model.name,
                dofs.join(", "),
                inputs.join(", ")
            );
            for Shown { title, latex, matrix, .. } in &list {
                let _ = writeln!(out, "% {title}\n\\begin{{equation}}\n{latex} = \\begin{{pmatrix}}");
                for i in 0..matrix.rows() {
                    let cells: Vec<String> =
                        matrix.row(i).iter().map(|entry| entry.to_latex(&name)).collect();
                    let end = if i + 1 < matrix.rows() { " \\\\" } else { "" };
                    let _ = writeln!(out, "{}{end}", cells.join(" & "));
                }
                let _ = writeln!(out, "\\end{{pmatrix}}\n\\end{{equation}}");
            }
            latex_definitions(&mut out, &definitions, &name);
            out
        }
    })
}

pub(crate) fn run_polynomial(
    path: &Path,
    request: &Request,
    format: MatrixFormat,
) -> Result<String, Failure> {
    let loaded = input::model(path)?;
    let model = &loaded.model;
    let assembly =
        SymbolicAssembly::new(model, &request.keep()).map_err(|error| failure(model, &loaded.file, error))?;
    let polynomial =
        assembly.frequency_polynomial(request.budget).map_err(|error| failure(model, &loaded.file, error))?;
    let all: Vec<&Expression> = polynomial.coefficients.iter().chain(&polynomial.normalised).collect();
    let definitions = assembly.quantities.definitions(all.iter().copied());
    let values = values(&assembly, all.iter().copied(), &definitions);
    let terms: usize = polynomial.coefficients.iter().map(Expression::len).sum();
    let evaluated: Vec<f64> = polynomial.coefficients.iter().map(|c| assembly.evaluate(c)).collect();
    let diagonal: Vec<String> =
        (0..model.dofs.len()).map(|i| assembly.assembled.mass[(i, i)].to_string()).collect();
    Ok(match format {
        MatrixFormat::Text => {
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
            definitions_text(&mut out, &definitions, &values);
            out
        }
        MatrixFormat::Json => json_text(&json!({
            "model": model.name,
            // Not `coefficients`: that key of `polynomial` is the monic
            // det(Mλ + K)/det M (the contract's normalisation, README), which is not a polynomial
            // in the symbols.
            "determinant_coefficients": plain_all(&polynomial.coefficients),
            "normalised_coefficients": plain_all(&polynomial.normalised),
            "coefficient_values": evaluated,
            "terms": terms,
            "budget": request.budget,
            "definitions": definitions_json(&definitions),
            "values": values,
        })),
        MatrixFormat::Csv => {
            let mut out = String::from("polynomial,power,expression\n");
            for (label, list) in
                [("det(M λ + K)", &polynomial.coefficients), ("normalised", &polynomial.normalised)]
            {
                for (k, coefficient) in list.iter().enumerate() {
                    let _ = writeln!(out, "{},{k},{}", csv_field(label), csv_field(&coefficient.to_plain()));
                }
            }
            for (symbol, definition) in &definitions {
                let _ =
                    writeln!(out, "definition,{},{}", csv_field(symbol), csv_field(&definition.to_plain()));
            }
            out
        }
        MatrixFormat::Latex => {
            let name = |symbol: &str| assembly.quantities.latex_name(symbol);
            let mut out = format!(
                "% Frequency polynomial of `{}`: det(M λ + K) = Σ c_k λ^k (railmodal polynomial --symbolic); needs amsmath.\n",
                model.name
            );
            let rows = polynomial
                .coefficients
                .iter()
                .enumerate()
                .map(|(k, c)| (format!("c_{{{k}}}"), c.to_latex(&name)));
            latex_align(&mut out, rows);
            latex_definitions(&mut out, &definitions, &name);
            out
        }
    })
}

fn plain_all(expressions: &[Expression]) -> Vec<String> {
    expressions.iter().map(Expression::to_plain).collect()
}

fn matrix_json(matrix: &Matrix<Expression>) -> serde_json::Value {
    json!((0..matrix.rows()).map(|i| plain_all(matrix.row(i))).collect::<Vec<_>>())
}

fn definitions_json(definitions: &BTreeMap<String, Expression>) -> serde_json::Value {
    json!(definitions.iter().map(|(s, d)| (s.clone(), d.to_plain())).collect::<BTreeMap<_, _>>())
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
