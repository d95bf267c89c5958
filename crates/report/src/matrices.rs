//! What `matrices` reports: the assembled equations of motion as numbers.

use railmodal_assembly::{Matrix, System};
use railmodal_model::Model;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// `M q'' + B q' + K q = Ke h + Be h' + g` as numbers, and the source's
/// normalisation by `D = diag(1/M_ii)`. Serialised, this is `matrices
/// --format json`: `model`, `dofs`, `inputs` and one key per matrix
/// ([`NamedMatrix::key`]), rows as arrays (a vector as one array).
#[derive(Clone, Debug)]
pub struct MatricesReport {
    /// The model's name.
    pub model: String,
    /// DOF names: every matrix's rows.
    pub dofs: Vec<String>,
    /// The rail links' names: the columns of the input matrices.
    pub inputs: Vec<String>,
    /// Every matrix, in the order the text shows them.
    pub matrices: Vec<NamedMatrix>,
}

/// What a matrix's columns are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatrixColumns {
    /// One per DOF (a square matrix).
    Dofs,
    /// One per rail link (an input matrix).
    Inputs,
    /// A single column: a vector.
    Vector,
}

/// One matrix with its JSON key and a title saying what it is.
#[derive(Clone, Debug)]
pub struct NamedMatrix {
    /// The JSON key (`mass`, `normalised_input_damping`, …).
    pub key: &'static str,
    /// The title, with units.
    pub title: &'static str,
    /// The entries, row by row.
    pub values: Matrix<f64>,
    /// What the columns are.
    pub columns: MatrixColumns,
}

impl NamedMatrix {
    /// Row `i` (for a vector, one value).
    pub fn row(&self, i: usize) -> Vec<f64> {
        self.values.row(i).to_vec()
    }
}

fn column(values: &[f64]) -> Matrix<f64> {
    let mut column = Matrix::zeros(values.len(), 1);
    for (i, &value) in values.iter().enumerate() {
        column[(i, 0)] = value;
    }
    column
}

impl MatricesReport {
    /// The matrices of `model`.
    pub fn new(model: &Model) -> Self {
        let system = System::new(model);
        let normalised = system.normalised();
        let assembled = &system.assembled;
        let named = |key, title, values, columns| NamedMatrix { key, title, values, columns };
        use MatrixColumns::{Dofs, Inputs, Vector};
        let matrices = vec![
            named("mass", "M, mass matrix [kg, kg·m²]", assembled.mass.clone(), Dofs),
            named("damping", "B, damping matrix [N·s/m, N·s, N·m·s/rad]", assembled.damping.clone(), Dofs),
            named(
                "stiffness",
                "K, stiffness matrix [N/m, N/rad, N·m/rad]",
                assembled.stiffness.clone(),
                Dofs,
            ),
            named(
                "input_stiffness",
                "Ke, stiffness input matrix: generalised force per m of rail height",
                assembled.input_stiffness.clone(),
                Inputs,
            ),
            named(
                "input_damping",
                "Be, damping input matrix: generalised force per m/s of rail height rate",
                assembled.input_damping.clone(),
                Inputs,
            ),
            named("gravity", "g, generalised force of gravity [N, N·m]", column(&system.gravity), Vector),
            named("normalised_scale", "D = diag(1/M_ii)", column(&normalised.scale), Vector),
            named("normalised_mass", "E + S = D·M", normalised.mass, Dofs),
            named("normalised_damping", "D·B", normalised.damping, Dofs),
            named("normalised_stiffness", "D·K", normalised.stiffness, Dofs),
            named("normalised_input_stiffness", "D·Ke", normalised.input_stiffness, Inputs),
            named("normalised_input_damping", "D·Be", normalised.input_damping, Inputs),
        ];
        MatricesReport { model: model.name.clone(), dofs: system.dofs, inputs: system.inputs, matrices }
    }

    /// The names of `matrix`'s columns (none for a vector).
    pub fn column_names(&self, matrix: &NamedMatrix) -> &[String] {
        match matrix.columns {
            MatrixColumns::Dofs => &self.dofs,
            MatrixColumns::Inputs => &self.inputs,
            MatrixColumns::Vector => &[],
        }
    }
}

/// A matrix's JSON value: an array of rows, or one array for a vector.
struct MatrixJson<'a>(&'a NamedMatrix);

impl Serialize for MatrixJson<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let matrix = self.0;
        let rows = 0..matrix.values.rows();
        match matrix.columns {
            MatrixColumns::Vector => serializer.collect_seq(rows.map(|i| matrix.values[(i, 0)])),
            MatrixColumns::Dofs | MatrixColumns::Inputs => {
                serializer.collect_seq(rows.map(|i| matrix.row(i)))
            }
        }
    }
}

/// A value of the report's JSON object.
enum Entry<'a> {
    Text(&'a str),
    Names(&'a [String]),
    Matrix(MatrixJson<'a>),
}

impl Serialize for Entry<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Entry::Text(text) => text.serialize(serializer),
            Entry::Names(names) => names.serialize(serializer),
            Entry::Matrix(matrix) => matrix.serialize(serializer),
        }
    }
}

impl Serialize for MatricesReport {
    /// Keys in alphabetical order, the order they always had.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut entries: Vec<(&str, Entry<'_>)> = vec![
            ("model", Entry::Text(&self.model)),
            ("dofs", Entry::Names(&self.dofs)),
            ("inputs", Entry::Names(&self.inputs)),
        ];
        entries.extend(self.matrices.iter().map(|matrix| (matrix.key, Entry::Matrix(MatrixJson(matrix)))));
        entries.sort_by_key(|(key, _)| *key);
        let mut map = serializer.serialize_map(Some(entries.len()))?;
        for (key, value) in &entries {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}
