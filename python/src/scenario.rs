//! `railmodal.Scenario`: a validated scenario file.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pyo3::prelude::*;

use railmodal_model::Scenario;
use railmodal_report::{LinkedFile, LinkedFiles};

use crate::errors;
use crate::model::PyModel;
use crate::read::{PickledFiles, pickled, unpickled, with_linked};

/// A validated scenario: a run at constant speed over two rail profiles.
///
/// Made by :meth:`Scenario.load` or :meth:`Scenario.from_ron` for a model
/// (a scenario is checked against the model's rails), never directly.
/// Immutable. Units are SI (m, s, m/s).
#[pyclass(frozen, module = "railmodal", name = "Scenario")]
#[derive(Clone, Debug)]
pub struct PyScenario {
    /// The validated scenario.
    pub(crate) scenario: Scenario,
    /// The file's name in messages.
    pub(crate) file: Arc<str>,
    /// What a pickle carries to rebuild it without reading a file: the
    /// text, the model it was validated for, and each `ProfileFile` it read.
    text: Arc<str>,
    model: PyModel,
    profiles: Vec<LinkedFile>,
}

impl PyScenario {
    /// Validates `text` for `model`, named `file` in messages, each
    /// `ProfileFile` read by `files`; warnings go to Python's `warnings` as
    /// `ModelWarning`s.
    fn parse(
        py: Python<'_>,
        text: String,
        file: String,
        model: &PyModel,
        mut files: LinkedFiles,
    ) -> PyResult<Self> {
        let result = Scenario::from_ron_reading(&file, &text, &model.model, &mut |written| {
            files.read(written, |_| {})
        });
        match result {
            Ok((scenario, warnings)) => {
                errors::warn(py, &text, &warnings)?;
                Ok(PyScenario {
                    scenario,
                    file: file.into(),
                    text: text.into(),
                    model: model.clone(),
                    profiles: files.into_files(),
                })
            }
            Err(problems) => Err(errors::model_errors_in(py, &with_linked(&file, &text, &files), &problems)),
        }
    }
}

#[pymethods]
impl PyScenario {
    /// Reads and validates the scenario file at ``path`` (str or
    /// path-like) for ``model``.
    ///
    /// Messages name the file by ``path`` as given. Raises
    /// :class:`ModelError` if the file is not a valid scenario, ``OSError``
    /// if it cannot be read, ``UnicodeDecodeError`` if it is not UTF-8;
    /// warnings (such as a profile under a rail no link stands on) are
    /// issued as :class:`ModelWarning`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf, model: PyRef<'_, PyModel>) -> PyResult<Self> {
        let (text, file) = crate::read::read(py, &path, railmodal_model::MAX_FILE_BYTES)?;
        Self::parse(py, text, file, &model, LinkedFiles::named_by(&path))
    }

    /// Validates the scenario file text ``text`` for ``model``; ``name`` is
    /// the file name used in messages. A ``ProfileFile``'s path is relative
    /// to the current directory.
    ///
    /// Raises :class:`ModelError` if the text is not a valid scenario;
    /// warnings are issued as :class:`ModelWarning`.
    #[staticmethod]
    #[pyo3(signature = (text, model, name = "<string>"))]
    fn from_ron(py: Python<'_>, text: String, model: PyRef<'_, PyModel>, name: &str) -> PyResult<Self> {
        Self::parse(py, text, name.to_owned(), &model, LinkedFiles::in_directory(Path::new(".")))
    }

    /// Rebuilds a pickled scenario from its texts and model (no file is
    /// read).
    #[staticmethod]
    fn _from_texts(
        py: Python<'_>,
        text: String,
        file: String,
        model: PyRef<'_, PyModel>,
        profiles: PickledFiles,
    ) -> PyResult<Self> {
        Self::parse(py, text, file, &model, LinkedFiles::recorded(unpickled(profiles)))
    }

    /// A pickle carries the scenario's text, its model and the profiles it
    /// read, so a worker rebuilds it without reading a file.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let rebuild = py.get_type::<PyScenario>().getattr("_from_texts")?;
        let profiles = pickled(&self.profiles);
        let model = Bound::new(py, self.model.clone())?;
        let arguments = (self.text.to_string(), self.file.to_string(), model, profiles).into_pyobject(py)?;
        pyo3::types::PyTuple::new(py, [rebuild.into_any(), arguments.into_any()])
    }

    /// The scenario's free-text name (its ``name:`` field).
    #[getter]
    fn name(&self) -> &str {
        &self.scenario.name
    }

    /// The scenario's named parameters (its ``parameters:`` block), name →
    /// value in SI units (a new dict, in file order).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let dict = pyo3::types::PyDict::new(py);
        for parameter in &self.scenario.parameters {
            dict.set_item(&parameter.name, parameter.value)?;
        }
        Ok(dict)
    }

    /// The name of the file the scenario was read from, as used in
    /// messages (the path given to :meth:`load`, or the ``name`` given to
    /// :meth:`from_ron`).
    #[getter]
    fn file(&self) -> &str {
        &self.file
    }

    fn __repr__(&self) -> String {
        format!("<railmodal.Scenario {:?} from {:?}>", self.scenario.name, &*self.file)
    }
}
