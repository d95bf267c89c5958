//! `railmodal.Study`: a study file with its model and scenario, ready to run
//! here or, pickled, on the workers of a cluster.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyList, PyTuple};

use railmodal_model::{Model, Scenario, Study};
use railmodal_report::{Cell, ColumnKind, LinkedFile, LinkedFiles, ScenarioSource, StudyError, StudyPlan};

use crate::compute;
use crate::errors;
use crate::model::PyModel;
use crate::read::{PickledFiles, pickled, unpickled, with_linked};

/// The texts a study is made from: what a pickle carries, so that a worker
/// rebuilds the same study without reading a file.
#[derive(Clone, Debug)]
struct Sources {
    study: (String, String),
    model: (String, String),
    scenario: (String, String),
    /// Each `ProfileFile` of the scenario.
    profiles: Vec<LinkedFile>,
    /// A `Table` design's CSV (none for the other designs).
    tables: Vec<LinkedFile>,
}

/// A study: a model, a scenario and the factors varied over them (a study
/// file, ``railmodal template study``), with one row per configuration.
///
/// Made by :meth:`Study.load` or :meth:`Study.from_ron`. Immutable and
/// picklable: a pickle carries the texts of the study, model, scenario and
/// profile files, so a worker that unpickles it reads no file.
#[pyclass(frozen, module = "railmodal", name = "Study")]
#[derive(Debug)]
pub struct PyStudy {
    plan: Arc<StudyPlan>,
    sources: Sources,
}

impl PyStudy {
    fn build(py: Python<'_>, sources: Sources) -> PyResult<Self> {
        let (study_file, study_text) = &sources.study;
        let mut tables = LinkedFiles::recorded(sources.tables.clone());
        let study = match Study::from_ron_reading(study_file, study_text, &mut |written| {
            tables.read(written, |_| {})
        }) {
            Ok((study, warnings)) => {
                errors::warn(py, study_text, &warnings)?;
                study
            }
            Err(problems) => {
                return Err(errors::model_errors_in(
                    py,
                    &with_linked(&sources.study.0, &sources.study.1, &tables),
                    &problems,
                ));
            }
        };
        let (model_file, model_text) = &sources.model;
        let model = match Model::from_ron(model_file, model_text) {
            Ok((model, warnings)) => {
                errors::warn(py, model_text, &warnings)?;
                model
            }
            Err(problems) => return Err(errors::model_errors(py, model_text, &problems)),
        };
        let (scenario_file, scenario_text) = &sources.scenario;
        let mut profiles = LinkedFiles::recorded(sources.profiles.clone());
        let scenario =
            match Scenario::from_ron_reading(scenario_file, scenario_text, &model, &mut |written| {
                profiles.read(written, |_| {})
            }) {
                Ok((scenario, warnings)) => {
                    errors::warn(py, scenario_text, &warnings)?;
                    scenario
                }
                Err(problems) => {
                    return Err(errors::model_errors_in(
                        py,
                        &with_linked(&sources.scenario.0, &sources.scenario.1, &profiles),
                        &problems,
                    ));
                }
            };
        let source = ScenarioSource {
            file: scenario_file.clone(),
            text: scenario_text.clone(),
            profiles: sources.profiles.clone(),
        };
        let wrapper = PyModel::from_parts(model.clone(), model_text, model_file);
        let plan = StudyPlan::new(study, model, scenario, source).map_err(|error| match error {
            StudyError::File(problems) => errors::model_errors_in(
                py,
                &with_linked(&sources.study.0, &sources.study.1, &tables),
                &problems,
            ),
            StudyError::Report(error) => compute::failure(&wrapper, error),
            error => pyo3::exceptions::PyRuntimeError::new_err(error.to_string()),
        })?;
        Ok(PyStudy { plan: Arc::new(plan), sources })
    }

    /// Reads the study at `file` (named so in messages) with text `text`:
    /// its model and scenario paths relative to `directory`, and every
    /// profile the scenario reads relative to the scenario's.
    fn read_all(py: Python<'_>, file: String, text: String, directory: &Path) -> PyResult<Self> {
        // A `Table` design's CSV, read relative to the study file.
        let mut tables = LinkedFiles::in_directory(directory);
        let study = match Study::from_ron_reading(&file, &text, &mut |written| tables.read(written, |_| {})) {
            Ok((study, _)) => study,
            Err(problems) => {
                return Err(errors::model_errors_in(py, &with_linked(&file, &text, &tables), &problems));
            }
        };
        let limit = railmodal_model::MAX_FILE_BYTES;
        let model = crate::read::read(py, &directory.join(&study.model), limit)?;
        let scenario_path = directory.join(&study.scenario);
        let (scenario_text, scenario_file) = crate::read::read(py, &scenario_path, limit)?;
        // The profiles the scenario names, read once: parsing the scenario
        // (with the model) finds them.
        let mut profiles = LinkedFiles::named_by(&scenario_path);
        if let Ok((model_value, _)) = Model::from_ron(&model.1, &model.0) {
            // Its errors are reported by `build`, which parses it again.
            let _ =
                Scenario::from_ron_reading(&scenario_file, &scenario_text, &model_value, &mut |written| {
                    profiles.read(written, |_| {})
                });
        }
        Self::build(
            py,
            Sources {
                study: (file, text),
                model: (model.1, model.0),
                scenario: (scenario_file, scenario_text),
                profiles: profiles.into_files(),
                tables: tables.into_files(),
            },
        )
    }
}

#[pymethods]
impl PyStudy {
    /// Reads the study file at ``path`` (str or path-like), its model and
    /// scenario (relative to it) and their profiles.
    ///
    /// Raises :class:`ModelError` if a file is not valid (a factor that
    /// names no parameter is located in the study file), ``OSError`` if one
    /// cannot be read.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let (text, file) = crate::read::read(py, &path, railmodal_model::MAX_FILE_BYTES)?;
        let directory = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::read_all(py, file, text, &directory)
    }

    /// The study file text ``text`` (named ``name`` in messages), its model
    /// and scenario paths relative to ``directory`` (default: the current
    /// directory).
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", directory = None))]
    fn from_ron(py: Python<'_>, text: String, name: &str, directory: Option<PathBuf>) -> PyResult<Self> {
        Self::read_all(py, name.to_owned(), text, &directory.unwrap_or_else(|| PathBuf::from(".")))
    }

    /// Rebuilds a pickled study from its texts (no file is read).
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (study, model, scenario, profiles, tables = Vec::new()))]
    fn _from_texts(
        py: Python<'_>,
        study: (String, String),
        model: (String, String),
        scenario: (String, String),
        profiles: PickledFiles,
        tables: PickledFiles,
    ) -> PyResult<Self> {
        Self::build(
            py,
            Sources { study, model, scenario, profiles: unpickled(profiles), tables: unpickled(tables) },
        )
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py.get_type::<PyStudy>().getattr("_from_texts")?;
        let s = &self.sources;
        let arguments =
            (s.study.clone(), s.model.clone(), s.scenario.clone(), pickled(&s.profiles), pickled(&s.tables));
        PyTuple::new(py, [rebuild.into_any(), arguments.into_pyobject(py)?.into_any()])
    }

    /// The study's free-text name.
    #[getter]
    fn name(&self) -> &str {
        &self.plan.study().name
    }

    /// The table's column names, in order (those of ``railmodal study``).
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.plan.columns().iter().map(|column| column.name.clone()).collect()
    }

    /// The number of configurations.
    fn __len__(&self) -> usize {
        self.plan.count() as usize
    }

    /// ``n`` slices ``(start, end)`` of the configurations, in order, as
    /// ``railmodal study --shard K/n`` cuts them (empty slices left out):
    /// ``[study.run(start=a, end=b) for a, b in study.partitions(n)]``
    /// concatenated is ``study.run()``.
    fn partitions(&self, n: usize) -> PyResult<Vec<(u64, u64)>> {
        if n == 0 {
            return Err(PyValueError::new_err("partitions(0): give at least 1"));
        }
        let count = u128::from(self.plan.count());
        let at = |k: usize| (count * k as u128 / n as u128) as u64;
        Ok((1..=n).map(|k| (at(k - 1), at(k))).filter(|(a, b)| a < b).collect())
    }

    /// The rows of configurations ``start`` to ``end`` (default: all) as a
    /// pandas DataFrame with ``railmodal study``'s columns and values (an
    /// empty CSV cell is NaN or None), computed ``jobs`` at a time
    /// (default: the machine's cores) with the interpreter released.
    /// Ctrl-C stops it within a few runs.
    #[pyo3(signature = (jobs = None, start = 0, end = None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        jobs: Option<usize>,
        start: u64,
        end: Option<u64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let count = self.plan.count();
        let end = end.unwrap_or(count);
        if start > end || end > count {
            return Err(PyValueError::new_err(format!(
                "start={start}, end={end}: give 0 <= start <= end <= {count}"
            )));
        }
        let jobs = match jobs {
            Some(0) => return Err(PyValueError::new_err("jobs=0 runs nothing: give at least 1")),
            Some(jobs) => jobs,
            None => std::thread::available_parallelism().map_or(1, usize::from),
        };
        let plan = Arc::clone(&self.plan);
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let rows = compute::interruptible(py, &stop, move || {
            let mut rows: Vec<Vec<Cell>> = Vec::with_capacity((end - start) as usize);
            plan.rows(start..end, jobs, |_, chunk| {
                rows.extend(chunk);
                if flag.load(Ordering::Relaxed) { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
            })
            .map(|()| rows)
        })?
        .map_err(|error| pyo3::exceptions::PyRuntimeError::new_err(error.to_string()))?;
        let columns = PyList::empty(py);
        for (index, column) in self.plan.columns().iter().enumerate() {
            let cells = || rows.iter().map(|row| &row[index]);
            // Numbers and counts go over as numpy arrays, made here: a
            // Python float per cell and numpy's conversion of the list were
            // most of a small run's time outside railmodal.
            let numbers: Option<Vec<f64>> = (column.kind == ColumnKind::Number).then(|| {
                cells().map(|cell| if let Cell::Number(value) = cell { *value } else { f64::NAN }).collect()
            });
            let counts: Option<Vec<i64>> = (column.kind == ColumnKind::Integer)
                .then(|| {
                    cells()
                        .map(|cell| match cell {
                            Cell::Integer(value) => i64::try_from(*value).ok(),
                            _ => None,
                        })
                        .collect()
                })
                .flatten();
            let values = match (numbers, counts) {
                (Some(numbers), _) => numpy::PyArray1::from_vec(py, numbers).into_any(),
                (_, Some(counts)) => numpy::PyArray1::from_vec(py, counts).into_any(),
                _ => {
                    let values = PyList::empty(py);
                    for cell in cells() {
                        match cell {
                            Cell::Integer(value) => values.append(value)?,
                            Cell::Number(value) => values.append(value)?,
                            Cell::Text(text) => values.append(text)?,
                            Cell::Flag(flag) => values.append(flag)?,
                            Cell::Empty => values.append(py.None())?,
                        }
                    }
                    values.into_any()
                }
            };
            let kind = match column.kind {
                ColumnKind::Integer => "integer",
                ColumnKind::Number => "number",
                ColumnKind::Text => "text",
                ColumnKind::Flag => "flag",
            };
            columns.append((column.name.as_str(), kind, values))?;
        }
        compute::result(py, "study_table", (columns,))
    }

    fn __repr__(&self) -> String {
        format!(
            "<railmodal.Study {:?} from {:?}: {} configurations>",
            self.plan.study().name,
            self.sources.study.0,
            self.plan.count()
        )
    }
}
