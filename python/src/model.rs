//! `railmodal.Model`: a validated model file.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::{PyAny, PyDict};

use railmodal_duhamel::Instant;
use railmodal_model::Model;
use railmodal_report::{
    CheckReport, FrfReport, FrfSource, MatricesReport, ModesReport, PolynomialReport, RespondRequest,
    StaticReport, Stepper, SymbolicMatricesReport, SymbolicPolynomialReport, SymbolicRequest, VerifyReport,
    VerifyRequest,
};

use crate::compute;
use crate::errors;
use crate::scenario::PyScenario;

/// A validated vehicle model: rigid plates on vertical springs and dampers.
///
/// Made by :meth:`Model.load` or :meth:`Model.from_ron`, never directly.
/// Immutable: :meth:`with_parameters` returns a new model. Units are SI
/// throughout (kg, m, s, N/m, N·s/m, kg·m², rad).
#[pyclass(frozen, module = "railmodal", name = "Model")]
#[derive(Clone, Debug)]
pub struct PyModel {
    /// The validated model.
    pub(crate) model: Model,
    /// The file's text, for located diagnostics.
    pub(crate) text: Arc<str>,
    /// The file's name in messages.
    pub(crate) file: Arc<str>,
}

impl PyModel {
    /// A model already validated from `text`, named `file` in messages.
    pub(crate) fn from_parts(model: Model, text: &str, file: &str) -> Self {
        PyModel { model, text: text.into(), file: file.into() }
    }

    /// Validates `text`, named `file` in messages; warnings go to Python's
    /// `warnings` as `ModelWarning`s.
    fn parse(py: Python<'_>, text: String, file: String) -> PyResult<Self> {
        match Model::from_ron(&file, &text) {
            Ok((model, warnings)) => {
                errors::warn(py, &text, &warnings)?;
                Ok(PyModel { model, text: text.into(), file: file.into() })
            }
            Err(problems) => Err(errors::model_errors(py, &text, &problems)),
        }
    }
}

#[pymethods]
impl PyModel {
    /// Reads and validates the model file at ``path`` (str or path-like).
    ///
    /// Messages name the file by ``path`` as given. Raises
    /// :class:`ModelError` if the file is not a valid model, ``OSError`` if
    /// it cannot be read, ``UnicodeDecodeError`` if it is not UTF-8;
    /// warnings are issued as :class:`ModelWarning`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let (text, file) = crate::read::read(py, &path, railmodal_model::MAX_FILE_BYTES)?;
        Self::parse(py, text, file)
    }

    /// Validates the model file text ``text``; ``name`` is the file name
    /// used in messages.
    ///
    /// Raises :class:`ModelError` if the text is not a valid model;
    /// warnings are issued as :class:`ModelWarning`.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_ron(py: Python<'_>, text: String, name: &str) -> PyResult<Self> {
        Self::parse(py, text, name.to_owned())
    }

    /// A pickle carries the model's text with its current parameter
    /// values (those of :meth:`with_parameters` included) and its name in
    /// messages, so a worker rebuilds the same model without reading a file.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let values: Vec<(&str, f64)> =
            self.model.parameters.iter().map(|p| (p.name.as_str(), p.value)).collect();
        let text = railmodal_model::with_parameter_values(&self.text, &values)
            .unwrap_or_else(|| self.text.to_string());
        let rebuild = py.get_type::<PyModel>().getattr("from_ron")?;
        let arguments = (text, self.file.to_string()).into_pyobject(py)?;
        pyo3::types::PyTuple::new(py, [rebuild.into_any(), arguments.into_any()])
    }

    /// The model's free-text name (its ``name:`` field).
    #[getter]
    fn name(&self) -> &str {
        &self.model.name
    }

    /// The name of the file the model was read from, as used in messages
    /// (the path given to :meth:`load`, or the ``name`` given to
    /// :meth:`from_ron`).
    #[getter]
    fn file(&self) -> &str {
        &self.file
    }

    /// The named parameters, name → value in SI units (a new dict, in file
    /// order; changing it does not change the model: use
    /// :meth:`with_parameters`).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for parameter in &self.model.parameters {
            dict.set_item(&parameter.name, parameter.value)?;
        }
        Ok(dict)
    }

    /// The degrees of freedom, ``"<body>.<dof>"`` (``"body.bounce"``,
    /// ``"bogie-1.roll"``), in the order of every vector and matrix: by
    /// body in file order, then bounce (m), roll (rad), pitch (rad).
    #[getter]
    fn dofs(&self) -> Vec<String> {
        self.model.dof_names()
    }

    /// A copy of the model with the named parameters set to new values
    /// (SI units), e.g. ``model.with_parameters(k_s=1.5e6, m_b=12000.0)``;
    /// the model itself is unchanged.
    ///
    /// Every use of a parameter takes the new value, the bodies' combined
    /// mass properties are recomputed, and the numbers are checked as
    /// loading checks them. Raises :class:`ModelError` (``line`` and
    /// ``column`` ``None``) if a name is not a parameter of the model —
    /// every unknown name is one problem in ``errors``, with a suggestion
    /// of the closest name in ``help`` — or if a value is not finite, is
    /// out of range, or makes the model invalid (a negative stiffness, a
    /// mass that is not positive, …). A ``ModelError`` rather than a
    /// ``KeyError``: the names are the model's, not the keys of a mapping
    /// the caller holds, and one ``except ModelError`` then catches every
    /// way a model can be invalid.
    #[pyo3(signature = (**values))]
    fn with_parameters(&self, py: Python<'_>, values: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut changes = Vec::new();
        if let Some(values) = values {
            for (name, value) in values.iter() {
                changes.push((name.extract::<String>()?, value.extract::<f64>()?));
            }
        }
        // Every unknown name at once, before any value is judged.
        let unknown: Vec<(String, Option<String>)> = changes
            .iter()
            .filter_map(|(name, _)| self.model.known_parameter(name).err())
            .map(|problem| (problem.to_string(), problem.help()))
            .collect();
        if !unknown.is_empty() {
            return Err(errors::unlocated_errors(py, &self.file, &unknown));
        }
        let mut model = self.model.clone();
        for (name, value) in &changes {
            if let Err(problem) = model.set_parameter(name, *value) {
                let message = format!("with {name} = {value}: {problem}");
                return Err(errors::unlocated_errors(py, &self.file, &[(message, problem.help())]));
            }
        }
        Ok(PyModel { model, text: Arc::clone(&self.text), file: Arc::clone(&self.file) })
    }

    /// Checks that the model (and ``scenario``, a :class:`Scenario` for
    /// this model) can be used — its static equilibrium exists — and
    /// summarises it: DOFs, bodies with their combined mass properties,
    /// links, inputs, sensors, parameters. The dict of ``railmodal check
    /// --format json``. Raises :class:`NumericalError` if no static
    /// equilibrium exists (a motion no spring holds).
    #[pyo3(signature = (scenario = None))]
    fn check<'py>(
        &self,
        py: Python<'py>,
        scenario: Option<PyRef<'_, PyScenario>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let scenario = scenario.map(|scenario| scenario.scenario.clone());
        let report = py.detach(|| CheckReport::new(&self.model, scenario.as_ref()));
        compute::to_python(py, &report.map_err(|error| compute::failure(self, error))?)
    }

    /// The static equilibrium under gravity on level track: DOF
    /// displacements (m, rad), each link's deflection (m) and force (N,
    /// positive in compression). The dict of ``railmodal static --format
    /// json``, with ``displacement`` a numpy array.
    #[pyo3(name = "static")]
    fn static_equilibrium<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let report =
            py.detach(|| StaticReport::new(&self.model)).map_err(|error| compute::failure(self, error))?;
        compute::result(py, "static_equilibrium", (compute::to_python(py, &report)?,))
    }

    /// The assembled equations ``M q'' + B q' + K q = Ke h + Be h' + g``:
    /// a dict of ``railmodal matrices --format json``'s keys, each matrix a
    /// numpy array (rows the DOFs; the input matrices' columns the rail
    /// links, ``inputs``). With ``symbolic=True``, every entry as a formula
    /// (a string ``sympy.parse_expr`` reads) of the parameters and the
    /// derived body quantities, with their ``definitions`` and ``values``
    /// (the keys of ``--symbolic --format json``); ``normalised`` adds the
    /// source's normalised form, ``symbols`` keeps only those names
    /// symbolic.
    #[pyo3(signature = (symbolic = false, normalised = false, symbols = None))]
    fn matrices<'py>(
        &self,
        py: Python<'py>,
        symbolic: bool,
        normalised: bool,
        symbols: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if symbolic {
            let request = SymbolicRequest { symbols, normalised, budget: railmodal_assembly::TERM_BUDGET };
            let report = SymbolicMatricesReport::new(&self.model, &self.file, &request)
                .map_err(|error| compute::failure(self, error))?;
            return compute::to_python(py, &report);
        }
        if normalised || symbols.is_some() {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "normalised= and symbols= shape the symbolic matrices: give symbolic=True (the numeric                  result always has the normalised matrices)",
            ));
        }
        let report = py.detach(|| MatricesReport::new(&self.model));
        compute::result(py, "matrices", (compute::to_python(py, &report)?,))
    }

    /// The natural frequencies and mode shapes (a :class:`Modes`), as
    /// ``railmodal modes`` computes them: undamped modes ascending, mass
    /// normalised (ΦᵀMΦ = I), with energy shares and descriptions, and the
    /// damped modes when the model has dampers. Raises
    /// :class:`NumericalError` if the eigenproblem cannot be solved.
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let report =
            py.detach(|| ModesReport::new(&self.model)).map_err(|error| compute::failure(self, error))?;
        compute::modes(py, report)
    }

    /// The frequency polynomial ``det(M λ + K)``, λ = p², by two routes,
    /// and its roots against the eigenvalues: the dict of ``railmodal
    /// polynomial --format json`` (coefficient lists lowest power first,
    /// as numpy arrays); ``residues=True`` adds the convolution
    /// coefficients by both routes. With ``symbolic=True`` the coefficients
    /// as formulas (the keys of ``--symbolic --format json``), expanding at
    /// most ``budget`` terms.
    #[pyo3(signature = (residues = false, symbolic = false, symbols = None, budget = railmodal_assembly::TERM_BUDGET))]
    fn polynomial<'py>(
        &self,
        py: Python<'py>,
        residues: bool,
        symbolic: bool,
        symbols: Option<Vec<String>>,
        budget: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        if symbolic {
            let request = SymbolicRequest { symbols, normalised: false, budget };
            let model = &self.model;
            let file = &self.file;
            let report = py
                .detach(|| {
                    SymbolicPolynomialReport::new(model, file, &request)
                        .map(|report| serde_json::to_string(&report))
                })
                .map_err(|error| compute::failure(self, error))?
                .map_err(|error| pyo3::exceptions::PyRuntimeError::new_err(error.to_string()))?;
            return py.import("json")?.call_method1("loads", (report,));
        }
        let report = py
            .detach(|| PolynomialReport::new(&self.model, residues))
            .map_err(|error| compute::failure(self, error))?;
        compute::result(py, "polynomial", (compute::to_python(py, &report)?,))
    }

    /// The frequency response H(iω) of ``output`` (a channel named as
    /// :meth:`respond` names them: ``"body.bounce"``,
    /// ``"3L:acceleration"``, ``"primary-11L:force"``; a link alone is its
    /// deflection) at ``frequencies`` (Hz, any array), to the rail height
    /// under one rail link (``input="primary-11L"``) or to a harmonic track
    /// profile at a speed (``track="in-phase"|"antiphase"|"left"|"right"``,
    /// ``speed`` in m/s). A :class:`FrequencyResponse`.
    #[pyo3(signature = (output, frequencies, input = None, track = None, speed = None))]
    fn frf<'py>(
        &self,
        py: Python<'py>,
        output: String,
        frequencies: Vec<f64>,
        input: Option<String>,
        track: Option<String>,
        speed: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let source = match (input, track, speed) {
            (Some(input), None, None) => FrfSource::Link(input),
            (None, Some(track), Some(speed)) => {
                FrfSource::Track { track: compute::choice("track", &track)?, speed }
            }
            _ => {
                return Err(pyo3::exceptions::PyTypeError::new_err(
                    "frf() takes either input=LINK, or track=KIND and speed=V (m/s)",
                ));
            }
        };
        source.check().map_err(|error| compute::failure(self, error))?;
        let model = self.model.clone();
        let file = self.file.to_string();
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let report = compute::interruptible(py, &stop, move || {
            FrfReport::at(&model, &file, source, &output, frequencies)
        })?
        .map_err(|error| compute::failure(self, error))?;
        compute::result(py, "FrequencyResponse", (compute::to_python(py, &report)?,))
    }

    /// The natural frequencies against the parameter ``parameter`` over
    /// ``values`` (any finite numbers, in any order), modes tracked by
    /// shape from step to step as ``railmodal sweep`` tracks them: a
    /// :class:`Sweep`. Ctrl-C stops it at the next step.
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        parameter: String,
        values: Vec<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        compute::sweep(py, self, parameter, values)
    }

    /// The closed-form time response to ``scenario`` (a :class:`Scenario`
    /// for this model), as ``railmodal respond`` computes it: a
    /// :class:`Response` with the times ``t`` (s) and one numpy array per
    /// channel.
    ///
    /// ``outputs``: channel groups (``"all"``, ``"displacement"``,
    /// ``"velocity"``, ``"acceleration"``, ``"deflection"``, ``"force"``,
    /// ``"rise"``, ``"height"``) or channel names, a string or a list. ``contact``:
    /// ``"one-sided"`` (wheels lift and land: the physical vehicle) or
    /// ``"linear"`` (every wheel bonded). ``at``: times (s) to evaluate at
    /// instead of the scenario's grid, each a number or a string ``"T-"``
    /// for the value just before T. ``extremes``: add each channel's
    /// extremes to the summary. ``absolute``: displacements and link
    /// deflections from the unloaded geometry (the static equilibrium
    /// added). ``wheels``: compute the wheel-contact summary (it costs
    /// refinements of the exact response).
    #[pyo3(signature = (scenario, outputs = None, contact = "one-sided", at = None, extremes = false, absolute = false, wheels = true))]
    #[allow(clippy::too_many_arguments)]
    fn respond<'py>(
        &self,
        py: Python<'py>,
        scenario: PyRef<'_, PyScenario>,
        outputs: Option<&Bound<'py, PyAny>>,
        contact: &str,
        at: Option<Vec<Bound<'py, PyAny>>>,
        extremes: bool,
        absolute: bool,
        wheels: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let outputs = match outputs {
            None => vec!["all".to_owned()],
            Some(outputs) => match outputs.extract::<String>() {
                Ok(one) => one.split(',').map(str::to_owned).collect(),
                Err(_) => outputs.extract::<Vec<String>>()?,
            },
        };
        let at = at.map(|times| times.iter().map(instant).collect::<PyResult<Vec<_>>>()).transpose()?;
        let request = RespondRequest {
            outputs,
            contact: compute::contact_mode(contact)?,
            at,
            extremes,
            absolute,
            wheel_contact: wheels,
            plot: None,
        };
        compute::respond(py, self, scenario.scenario.clone(), request)
    }

    /// The closed form against an independent numeric stepper on the
    /// scenario's grid, as ``railmodal verify`` compares them: the dict of
    /// ``verify --format json`` (``passed``, per channel the largest
    /// differences, the contact events of both routes). ``method``:
    /// ``"rk45"`` or ``"newmark"``; ``tolerance``: the largest difference
    /// accepted relative to each channel's peak; ``step``: Newmark's step,
    /// s (default the output step / 40).
    #[pyo3(signature = (scenario, method = "rk45", contact = "one-sided", tolerance = 1e-6, rk45_tolerance = railmodal_report::DEFAULT_RK45_TOLERANCE, step = None))]
    #[allow(clippy::too_many_arguments)]
    fn verify<'py>(
        &self,
        py: Python<'py>,
        scenario: PyRef<'_, PyScenario>,
        method: &str,
        contact: &str,
        tolerance: f64,
        rk45_tolerance: f64,
        step: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let method: Stepper = compute::choice("method", method)?;
        let request = VerifyRequest {
            method,
            contact: compute::contact_mode(contact)?,
            tolerance,
            rk45_tolerance,
            step,
        };
        let model = self.model.clone();
        let scenario = scenario.scenario.clone();
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let report =
            compute::interruptible(py, &stop, move || VerifyReport::new(&model, &scenario, &request))?
                .map_err(|error| compute::failure(self, error))?;
        compute::to_python(py, &report)
    }

    /// The response against a measured record, evaluated exactly at its
    /// instants, as ``railmodal compare`` computes it: the dict of
    /// ``compare --format json`` (per channel ``rms_error``,
    /// ``normalised_rms_error``, ``peak_error``, ``correlation``).
    /// ``measured``: a CSV path (``t`` then channels named as
    /// :meth:`respond` names them, SI units), or a mapping (a dict, a
    /// DataFrame) with ``"t"`` and one array per channel.
    /// ``align=True`` first estimates the time offset τ at which the model
    /// (at the record's t + τ) matches best (``time_offset``);
    /// ``offset=τ`` gives a known one.
    #[pyo3(signature = (scenario, measured, contact = "one-sided", absolute = false, align = false, offset = None, map = None))]
    #[allow(clippy::too_many_arguments)]
    fn compare<'py>(
        &self,
        py: Python<'py>,
        scenario: PyRef<'_, PyScenario>,
        measured: &Bound<'py, PyAny>,
        contact: &str,
        absolute: bool,
        align: bool,
        offset: Option<f64>,
        map: Option<Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let record = mapped(measured_record(py, measured)?, map, self)?;
        let request = railmodal_report::CompareRequest { contact: compute::contact_mode(contact)?, absolute };
        let clock = clock(align, offset)?;
        let (model, scenario) = (self.model.clone(), scenario.scenario.clone());
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let report = compute::interruptible(py, &stop, move || {
            railmodal_report::CompareReport::with_clock(&model, &scenario, &record, &request, clock)
        })?
        .map_err(|error| compute::failure(self, error))?;
        compute::to_python(py, &report)
    }

    /// Least squares of the response on a measured record over the named
    /// parameters, as ``railmodal fit`` computes it (Levenberg–Marquardt
    /// from this model's values, each channel weighted by 1/rms of its
    /// measurement): the dict of ``fit --format json`` (``parameters`` with
    /// ``value`` and ``standard_error``, ``correlation``,
    /// ``non_identifiable``, ``rms_residual``, ``converged``).
    /// ``parameters``: names, or a dict name → ``(lo, hi)`` bounds or
    /// ``None``. ``model.with_parameters(**{p["name"]: p["value"] for p in
    /// fit["parameters"]})`` is the fitted model. ``align=True`` fits the
    /// record's clock offset τ too (``time_offset`` and its
    /// ``time_offset_standard_error``); ``offset=τ`` gives a known one.
    /// ``channels`` holds each channel's ``rms_error`` against the record's
    /// ``noise``: a ``residual_to_noise`` far above 1 is a fit that does not
    /// explain the record.
    #[pyo3(signature = (scenario, measured, parameters, contact = "one-sided", absolute = false, max_iterations = 50, align = false, offset = None, map = None))]
    #[allow(clippy::too_many_arguments)]
    fn fit<'py>(
        &self,
        py: Python<'py>,
        scenario: PyRef<'_, PyScenario>,
        measured: &Bound<'py, PyAny>,
        parameters: &Bound<'py, PyAny>,
        contact: &str,
        absolute: bool,
        max_iterations: usize,
        align: bool,
        offset: Option<f64>,
        map: Option<Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let record = mapped(measured_record(py, measured)?, map, self)?;
        let (names, bounds): (Vec<String>, Vec<Option<(f64, f64)>>) = match parameters.cast::<PyDict>() {
            Ok(dict) => dict
                .iter()
                .map(|(name, bound)| Ok((name.extract::<String>()?, bound.extract::<Option<(f64, f64)>>()?)))
                .collect::<PyResult<Vec<_>>>()?
                .into_iter()
                .unzip(),
            Err(_) => parameters.extract::<Vec<String>>()?.into_iter().map(|name| (name, None)).unzip(),
        };
        let request = railmodal_report::FitRequest {
            parameters: names,
            bounds,
            run: railmodal_report::CompareRequest { contact: compute::contact_mode(contact)?, absolute },
            max_iterations,
            clock: clock(align, offset)?,
        };
        let (model, scenario) = (self.model.clone(), scenario.scenario.clone());
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let report = compute::interruptible(py, &stop, move || {
            railmodal_report::FitReport::new(&model, &scenario, &record, &request)
        })?
        .map_err(|error| compute::failure(self, error))?;
        compute::to_python(py, &report)
    }

    fn __repr__(&self) -> String {
        format!("<railmodal.Model {:?} from {:?}>", self.model.name, &*self.file)
    }
}

/// `record` with its columns renamed by `map` (measured name → channel),
/// all at once as `--map` renames them.
fn mapped(
    mut record: railmodal_report::MeasuredRecord,
    map: Option<Bound<'_, PyDict>>,
    model: &PyModel,
) -> PyResult<railmodal_report::MeasuredRecord> {
    let map: Vec<(String, String)> = match map {
        Some(map) => {
            map.iter().map(|(from, to)| Ok((from.extract()?, to.extract()?))).collect::<PyResult<_>>()?
        }
        None => Vec::new(),
    };
    let renames: Vec<(&str, &str)> = map.iter().map(|(from, to)| (from.as_str(), to.as_str())).collect();
    record.rename_columns(&renames).map_err(|error| compute::failure(model, error))?;
    Ok(record)
}

/// The record's clock from ``align`` and ``offset``.
fn clock(align: bool, offset: Option<f64>) -> PyResult<railmodal_report::Clock> {
    use railmodal_report::Clock;
    match (align, offset) {
        (true, Some(_)) => Err(pyo3::exceptions::PyValueError::new_err(
            "give align=True (τ fitted) or offset=τ (τ known), not both",
        )),
        (true, None) => Ok(Clock::Align),
        (false, Some(offset)) if offset.is_finite() => Ok(Clock::Offset(offset)),
        (false, Some(offset)) => {
            Err(pyo3::exceptions::PyValueError::new_err(format!("offset={offset} is not a time in seconds")))
        }
        (false, None) => Ok(Clock::AsRecorded),
    }
}

/// A time to evaluate at: a number (the value at T, after any jump) or a
/// string ``"T"`` / ``"T-"`` (just before T).
fn instant(value: &Bound<'_, PyAny>) -> PyResult<Instant> {
    let help = Some("give times like 11.7, or \"11.7-\" for the value just before 11.7 s");
    let time = match value.extract::<f64>() {
        Ok(time) => time,
        // A string is read by the command line's rule (`T` or `T-`).
        Err(_) => {
            let text: String = value.extract()?;
            return text
                .parse::<Instant>()
                .map_err(|error| errors::request_error(&format!("at={error}"), help));
        }
    };
    if !(time.is_finite() && time >= 0.0) {
        return Err(errors::request_error(&format!("at={time}: not a time ≥ 0 in seconds"), help));
    }
    Ok(Instant::at(time))
}

/// A measured record from Python: a CSV path, or a mapping with `"t"` and
/// one array per channel.
fn measured_record(
    py: Python<'_>,
    measured: &Bound<'_, PyAny>,
) -> PyResult<railmodal_report::MeasuredRecord> {
    use pyo3::types::{PyDict, PyMapping};
    // A pandas DataFrame is not a Mapping: its columns are taken one by one,
    // and an index named `t` (as `Response.to_pandas()` makes it) is the
    // times. Regression: a DataFrame was refused, though the docs offered it.
    if !measured.is_instance_of::<PyMapping>() && measured.hasattr("columns")? && measured.hasattr("index")? {
        let columns = PyDict::new(py);
        let index = measured.getattr("index")?;
        if index.getattr("name")?.extract::<Option<String>>().ok().flatten().as_deref() == Some("t") {
            columns.set_item("t", index.call_method0("to_numpy")?)?;
        }
        for name in measured.getattr("columns")?.try_iter()? {
            let name = name?;
            columns.set_item(&name, measured.get_item(&name)?.call_method0("to_numpy")?)?;
        }
        return measured_record(py, columns.as_any());
    }
    if let Ok(mapping) = measured.cast::<PyMapping>() {
        let mut times = None;
        let mut channels = Vec::new();
        for key in mapping.keys()?.iter() {
            let name: String = key.extract()?;
            let values: Vec<f64> = py
                .import("numpy")?
                .call_method1("asarray", (mapping.get_item(&key)?, "float64"))?
                .call_method0("tolist")?
                .extract()?;
            if name == "t" {
                times = Some(values);
            } else {
                channels.push((name, values));
            }
        }
        let Some(times) = times else {
            return Err(errors::request_error("a measured mapping needs the times under \"t\"", None));
        };
        return railmodal_report::MeasuredRecord::from_columns("<measured>", times, channels)
            .map_err(|error| errors::request_error(&error.to_string(), None));
    }
    let path: PathBuf = measured.extract()?;
    let (text, file) = crate::read::read(py, &path, railmodal_model::MAX_DATA_FILE_BYTES)?;
    railmodal_report::MeasuredRecord::from_csv(&file, &text)
        .map_err(|problems| errors::model_errors(py, &text, &problems))
}
