//! What `matrices --symbolic` and `polynomial --symbolic` report: the
//! equations of motion and the frequency polynomial as formulas of the
//! named parameters and the derived body quantities.

use std::collections::BTreeMap;

use railmodal_assembly::{AssemblyError, Expression, Keep, Matrix, SymbolicAssembly};
use railmodal_model::Model;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use crate::ReportError;
use crate::request::{Field, Wording, wording};

/// What to keep symbolic, and how far to expand.
#[derive(Clone, Debug)]
pub struct SymbolicRequest {
    /// Keep only these names symbolic (every other quantity becomes its
    /// number); `None`: all of them.
    pub symbols: Option<Vec<String>>,
    /// Also the source's normalised matrices (matrices only).
    pub normalised: bool,
    /// The most terms the polynomial's expansion may hold at once.
    pub budget: usize,
}

impl SymbolicRequest {
    fn keep(&self) -> Keep {
        match &self.symbols {
            None => Keep::All,
            Some(names) => Keep::Only(names.iter().cloned().collect()),
        }
    }
}

/// A symbolic assembly's refusal, with what would help; `label` names the
/// model (its file).
fn refusal(model: &Model, label: &str, error: AssemblyError) -> ReportError {
    // A clash of names is located in the file, at the parameter (the
    // front end renders it: `diagnostic::report_error`).
    if let AssemblyError::SymbolClash { symbol, .. } = &error
        && model.parameters.iter().any(|parameter| &parameter.name == symbol)
    {
        return ReportError::Assembly(error);
    }
    let parameters: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
    let help: Option<Wording> = match &error {
        AssemblyError::UnknownSymbol { known, .. } => {
            Some(format!("the symbols are: {}", known.join(", ")).into())
        }
        AssemblyError::SymbolClash { .. } => {
            Some("rename the parameter or the body so that the names differ".into())
        }
        AssemblyError::TooManyDofs { .. } => {
            Some(wording!["`matrices ", Field::Symbolic, "` still gives every entry as a formula"])
        }
        AssemblyError::BudgetTooLarge { limit, .. } => Some(wording![
            format!("give a budget of at most {limit}, and keep fewer quantities symbolic ("),
            Field::Symbols,
            ") if that is not enough"
        ]),
        AssemblyError::OverBudget { .. } => Some(if parameters.is_empty() {
            wording![
                "keep only some quantities symbolic with ",
                Field::Symbols,
                " NAME,… (the derived body quantities), or raise ",
                Field::Budget
            ]
        } else {
            wording![
                "keep only some quantities symbolic, e.g. ",
                Field::Symbols,
                format!(
                    " {} (the parameters are: {}), or raise ",
                    parameters.iter().take(2).copied().collect::<Vec<_>>().join(","),
                    parameters.join(", ")
                ),
                Field::Budget
            ]
        }),
        _ => None,
    };
    ReportError::request(format!("{label}: {error}"), help)
}

/// The value of every symbol that `expressions` or their definitions use.
fn values<'e>(
    assembly: &SymbolicAssembly<'_>,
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

/// Formulas as plain text (`sympy.parse_expr` reads them).
pub fn plain_all(expressions: &[Expression]) -> Vec<String> {
    expressions.iter().map(Expression::to_plain).collect()
}

/// One matrix of the symbolic output.
#[derive(Clone, Copy, Debug)]
pub struct SymbolicMatrix<'a> {
    /// Its JSON key and CSV `matrix` field (`M`, `Ke`, `E_plus_S`, …).
    pub key: &'static str,
    /// Its heading in text and its LaTeX comment.
    pub title: &'static str,
    /// Its symbol in LaTeX.
    pub latex: &'static str,
    /// The formulas.
    pub matrix: &'a Matrix<Expression>,
    /// Whether its columns are the rail inputs (else the DOFs).
    pub by_input: bool,
}

/// The equations of motion as formulas. Serialised, this is `matrices
/// --symbolic --format json`.
#[derive(Debug)]
pub struct SymbolicMatricesReport<'a> {
    /// The model.
    pub model: &'a Model,
    /// DOF names: every matrix's rows.
    pub dofs: Vec<String>,
    /// The rail links' names: the input matrices' columns.
    pub inputs: Vec<String>,
    /// The formulas.
    pub assembly: SymbolicAssembly<'a>,
    /// Whether the normalised matrices are shown.
    pub normalised: bool,
    /// The derived body quantities the formulas use, by symbol.
    pub definitions: BTreeMap<String, Expression>,
    /// The value of every symbol used.
    pub values: BTreeMap<String, f64>,
}

impl<'a> SymbolicMatricesReport<'a> {
    /// The formulas of `model`; `label` names it in messages (its file).
    pub fn new(model: &'a Model, label: &str, request: &SymbolicRequest) -> Result<Self, ReportError> {
        let assembly =
            SymbolicAssembly::new(model, &request.keep()).map_err(|error| refusal(model, label, error))?;
        let mut report = SymbolicMatricesReport {
            model,
            dofs: model.dof_names(),
            inputs: model.rail_links().iter().map(|&l| model.links[l].name.clone()).collect(),
            assembly,
            normalised: request.normalised,
            definitions: BTreeMap::new(),
            values: BTreeMap::new(),
        };
        let shown = report.shown();
        let definitions = report.assembly.quantities.definitions(shown.iter().copied());
        let values = values(&report.assembly, shown.iter().copied(), &definitions);
        report.definitions = definitions;
        report.values = values;
        Ok(report)
    }

    /// Every matrix shown; the rows are the DOFs, the columns the DOFs or
    /// the inputs.
    pub fn matrices(&self) -> Vec<SymbolicMatrix<'_>> {
        let shown =
            |key, title, latex, matrix, by_input| SymbolicMatrix { key, title, latex, matrix, by_input };
        let a = &self.assembly.assembled;
        let mut list = vec![
            shown("M", "M, mass matrix", "M", &a.mass, false),
            shown("B", "B, damping matrix", "B", &a.damping, false),
            shown("K", "K, stiffness matrix", "K", &a.stiffness, false),
            shown("Ke", "Ke, generalised force per unit rail height", "K_e", &a.input_stiffness, true),
            shown("Be", "Be, generalised force per unit rail height rate", "B_e", &a.input_damping, true),
        ];
        if self.normalised {
            let n = &self.assembly.normalised;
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
    fn shown(&self) -> Vec<&Expression> {
        let mut all: Vec<&Expression> = Vec::new();
        for SymbolicMatrix { matrix, .. } in self.matrices() {
            for i in 0..matrix.rows() {
                all.extend(matrix.row(i));
            }
        }
        all.extend(&self.assembly.assembled.gravity);
        all.extend(self.assembly.sensor_rows.iter().flatten());
        all.extend(self.assembly.link_rows.iter().flatten());
        if self.normalised {
            all.extend(&self.assembly.normalised.scale);
        }
        all
    }

    /// The column names of `matrix`.
    pub fn columns(&self, matrix: &SymbolicMatrix<'_>) -> &[String] {
        if matrix.by_input { &self.inputs } else { &self.dofs }
    }
}

/// A value of a symbolic report's JSON object.
enum Entry<'a> {
    Text(&'a str),
    Strings(Vec<String>),
    Rows(Vec<Vec<String>>),
    Named(BTreeMap<String, Vec<String>>),
    Formulas(BTreeMap<String, String>),
    Values(&'a BTreeMap<String, f64>),
}

impl Serialize for Entry<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Entry::Text(text) => text.serialize(serializer),
            Entry::Strings(list) => list.serialize(serializer),
            Entry::Rows(rows) => rows.serialize(serializer),
            Entry::Named(map) => map.serialize(serializer),
            Entry::Formulas(map) => map.serialize(serializer),
            Entry::Values(map) => map.serialize(serializer),
        }
    }
}

fn formulas(definitions: &BTreeMap<String, Expression>) -> BTreeMap<String, String> {
    definitions.iter().map(|(symbol, definition)| (symbol.clone(), definition.to_plain())).collect()
}

impl Serialize for SymbolicMatricesReport<'_> {
    /// Keys in byte order (capitals first), the order they always had.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let model = self.model;
        let mut entries: Vec<(&str, Entry<'_>)> = vec![
            ("model", Entry::Text(&model.name)),
            ("dofs", Entry::Strings(self.dofs.clone())),
            ("inputs", Entry::Strings(self.inputs.clone())),
            ("gravity", Entry::Strings(plain_all(&self.assembly.assembled.gravity))),
            (
                "sensor_rows",
                Entry::Named(
                    model
                        .sensors
                        .iter()
                        .zip(&self.assembly.sensor_rows)
                        .map(|(sensor, row)| (sensor.name.clone(), plain_all(row)))
                        .collect(),
                ),
            ),
            (
                "link_deflection_rows",
                Entry::Named(
                    model
                        .links
                        .iter()
                        .zip(&self.assembly.link_rows)
                        .map(|(link, row)| (link.name.clone(), plain_all(row)))
                        .collect(),
                ),
            ),
            ("definitions", Entry::Formulas(formulas(&self.definitions))),
            ("values", Entry::Values(&self.values)),
        ];
        if self.normalised {
            entries.push(("D", Entry::Strings(plain_all(&self.assembly.normalised.scale))));
        }
        for SymbolicMatrix { key, matrix, .. } in self.matrices() {
            entries.push((key, Entry::Rows((0..matrix.rows()).map(|i| plain_all(matrix.row(i))).collect())));
        }
        entries.sort_by_key(|(key, _)| *key);
        let mut map = serializer.serialize_map(Some(entries.len()))?;
        for (key, value) in &entries {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

/// The frequency polynomial in closed form. Serialised, this is
/// `polynomial --symbolic --format json`.
#[derive(Debug)]
pub struct SymbolicPolynomialReport<'a> {
    /// The model.
    pub model: &'a Model,
    /// The formulas' symbols.
    pub assembly: SymbolicAssembly<'a>,
    /// The coefficients of `det(M λ + K)`, lowest power first.
    pub coefficients: Vec<Expression>,
    /// The coefficients of the normalised `det((E+S) λ + D K)`.
    pub normalised: Vec<Expression>,
    /// Each coefficient's value.
    pub evaluated: Vec<f64>,
    /// Terms in all the coefficients.
    pub terms: usize,
    /// The expansion's budget.
    pub budget: usize,
    /// The derived body quantities the formulas use.
    pub definitions: BTreeMap<String, Expression>,
    /// The value of every symbol used.
    pub values: BTreeMap<String, f64>,
    /// The diagonal of M, whose product divides out in the normalisation.
    pub diagonal: Vec<String>,
}

impl<'a> SymbolicPolynomialReport<'a> {
    /// The closed-form polynomial of `model`; `label` names it in messages.
    pub fn new(model: &'a Model, label: &str, request: &SymbolicRequest) -> Result<Self, ReportError> {
        let assembly =
            SymbolicAssembly::new(model, &request.keep()).map_err(|error| refusal(model, label, error))?;
        let polynomial =
            assembly.frequency_polynomial(request.budget).map_err(|error| refusal(model, label, error))?;
        let all: Vec<&Expression> = polynomial.coefficients.iter().chain(&polynomial.normalised).collect();
        let definitions = assembly.quantities.definitions(all.iter().copied());
        let values = values(&assembly, all.iter().copied(), &definitions);
        let terms: usize = polynomial.coefficients.iter().map(Expression::len).sum();
        let evaluated: Vec<f64> = polynomial.coefficients.iter().map(|c| assembly.evaluate(c)).collect();
        let diagonal: Vec<String> =
            (0..model.dofs.len()).map(|i| assembly.assembled.mass[(i, i)].to_string()).collect();
        Ok(SymbolicPolynomialReport {
            model,
            coefficients: polynomial.coefficients,
            normalised: polynomial.normalised,
            assembly,
            evaluated,
            terms,
            budget: request.budget,
            definitions,
            values,
            diagonal,
        })
    }
}

/// The JSON of [`SymbolicPolynomialReport`], fields in alphabetical order.
#[derive(Serialize)]
struct PolynomialJson<'a> {
    budget: usize,
    coefficient_values: &'a [f64],
    definitions: BTreeMap<String, String>,
    // Not `coefficients`: that key of `polynomial` is the monic
    // det(Mλ + K)/det M, which is not a polynomial in the symbols.
    determinant_coefficients: Vec<String>,
    model: &'a str,
    normalised_coefficients: Vec<String>,
    terms: usize,
    values: &'a BTreeMap<String, f64>,
}

impl Serialize for SymbolicPolynomialReport<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        PolynomialJson {
            budget: self.budget,
            coefficient_values: &self.evaluated,
            definitions: formulas(&self.definitions),
            determinant_coefficients: plain_all(&self.coefficients),
            model: &self.model.name,
            normalised_coefficients: plain_all(&self.normalised),
            terms: self.terms,
            values: &self.values,
        }
        .serialize(serializer)
    }
}
