//! The analyses, as the command line computes them: each builds the
//! command's report from `railmodal-report` and hands it to Python — as the
//! command's own JSON (parsed by Python's `json`, so every number is the
//! CLI's to the last digit) or, for the long series of a response, as
//! numpy arrays.
//!
//! Short calls (modes, matrices, …) run with the interpreter released.
//! Long ones (respond, verify, sweep, frf) run on a worker thread while the
//! calling thread, between waits of 50 ms, checks for signals: Ctrl-C
//! raises `KeyboardInterrupt` at once (a sweep stops at its next step; a
//! response's worker finishes in the background and its result is dropped).

use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyAny;
use railmodal_model::{Model, Scenario};
use railmodal_report::ReportError;

use crate::errors;
use crate::model::PyModel;

/// How long the calling thread waits for a worker between signal checks.
const SIGNAL_CHECK: Duration = Duration::from_millis(50);

/// A worker's result (`None` until it has one) and whether the worker has
/// ended (a panic ends it without a result), with the condition variable
/// that wakes the waiting caller.
type Slot<T> = (Mutex<(Option<T>, bool)>, Condvar);

/// Runs `work` on a worker thread; returns its result, or the
/// `KeyboardInterrupt` (or other signal handler's exception) raised while
/// waiting, after setting `stop`.
pub(crate) fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    stop: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    // The worker's result, and whether the worker is gone (a panic drops
    // it without a result); a condition variable wakes the waiting caller.
    let slot: Arc<Slot<T>> = Arc::new((Mutex::new((None, false)), Condvar::new()));
    let worker = Arc::clone(&slot);
    std::thread::Builder::new()
        .name("railmodal".to_owned())
        .spawn(move || {
            /// Marks the slot finished however the worker ends.
            struct Done<T>(Arc<Slot<T>>);
            impl<T> Drop for Done<T> {
                fn drop(&mut self) {
                    let (lock, ready) = &*self.0;
                    if let Ok(mut state) = lock.lock() {
                        state.1 = true;
                    }
                    ready.notify_all();
                }
            }
            let done = Done(worker);
            let value = work();
            if let Ok(mut state) = done.0.0.lock() {
                state.0 = Some(value);
            }
        })
        .map_err(|error| {
            PyRuntimeError::new_err(format!("railmodal cannot start a worker thread: {error}"))
        })?;
    loop {
        let finished = py.detach(|| {
            let (lock, ready) = &*slot;
            let state = lock.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            let (mut state, _) = ready
                .wait_timeout_while(state, SIGNAL_CHECK, |state| !state.1)
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            state.1.then(|| state.0.take())
        });
        match finished {
            Some(Some(value)) => return Ok(value),
            Some(None) => {
                return Err(PyRuntimeError::new_err(
                    "internal error: railmodal's worker thread failed; please report it with the input",
                ));
            }
            None => {
                if let Err(interrupt) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    return Err(interrupt);
                }
            }
        }
    }
}

/// A report's refusal as the Python exception for it: a request fault is
/// a `RequestError` (a `ValueError`), anything else a `NumericalError`,
/// each with the command line's text.
pub(crate) fn failure(model: &PyModel, error: ReportError) -> PyErr {
    match error {
        ReportError::Request { message, help } => {
            errors::request_error(&message.render(keyword), help.map(|help| help.render(keyword)).as_deref())
        }
        error => errors::numerical_error(&railmodal_report::diagnostic::report_error(
            &model.file,
            &model.text,
            &error,
            &keyword,
        )),
    }
}

/// A request's field as this module's keyword is called (`outputs`,
/// `speed`); fields with no keyword in Python by their own names.
fn keyword(field: railmodal_report::Field) -> String {
    use railmodal_report::Field;
    match field {
        Field::Symbolic => "symbolic=True".to_owned(),
        Field::LinearContact => "contact=\"linear\"".to_owned(),
        Field::OneSidedContact => "contact=\"one-sided\"".to_owned(),
        Field::Rk45Tolerance => "rk45_tolerance".to_owned(),
        Field::MaxIterations => "max_iterations".to_owned(),
        Field::Parameter => "parameters".to_owned(),
        field => field.name().to_owned(),
    }
}

/// `value` as its JSON text parsed by Python's `json`.
pub(crate) fn to_python<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|error| {
        PyRuntimeError::new_err(format!("internal error: a report did not serialise: {error}"))
    })?;
    py.import("json")?.call_method1("loads", (text,))
}

/// One of `railmodal._results`' constructors applied to `arguments`.
pub(crate) fn result<'py>(
    py: Python<'py>,
    name: &str,
    arguments: impl pyo3::call::PyCallArgs<'py>,
) -> PyResult<Bound<'py, PyAny>> {
    py.import("railmodal._results")?.getattr(name)?.call1(arguments)
}

/// `one-sided` or `linear`.
pub(crate) fn contact_mode(text: &str) -> PyResult<railmodal_response::ContactMode> {
    choice("contact", text)
}

/// The value of keyword `keyword` named by `text` (the library's `FromStr`):
/// a `ValueError` naming the keyword and every choice otherwise.
pub(crate) fn choice<T>(keyword: &str, text: &str) -> PyResult<T>
where
    T: std::str::FromStr<Err = railmodal_model::UnknownChoice>,
{
    text.parse().map_err(|error: railmodal_model::UnknownChoice| {
        PyValueError::new_err(format!("{keyword}={text:?}: give {}", error.choices_text()))
    })
}

/// The response of `model` to `scenario` as the `Response` of
/// `railmodal._results`: times, a Fortran-ordered samples × channels array
/// (each channel a contiguous column, copied once from the report), the
/// channels' names, measures and units, and the summary.
pub(crate) fn respond<'py>(
    py: Python<'py>,
    wrapper: &PyModel,
    scenario: Scenario,
    request: railmodal_report::RespondRequest,
) -> PyResult<Bound<'py, PyAny>> {
    let model: Model = wrapper.model.clone();
    let stop = Arc::new(AtomicBool::new(false));
    let report =
        interruptible(py, &stop, move || railmodal_report::RespondReport::new(&model, &scenario, &request))?
            .map_err(|error| failure(wrapper, error))?;
    let response = &report.response;
    let (rows, columns) = (response.times.len(), response.channels.len());
    let values = PyArray2::<f64>::zeros(py, [rows, columns], true);
    {
        let mut writable = values.readwrite();
        let slice = writable
            .as_slice_mut()
            .map_err(|error| PyRuntimeError::new_err(format!("internal error: {error}")))?;
        for c in 0..columns {
            slice[c * rows..(c + 1) * rows].copy_from_slice(response.channel(c));
        }
    }
    let channels: Vec<(String, &str, &str)> = response
        .channels
        .iter()
        .map(|channel| (channel.name.clone(), channel.measure.as_str(), channel.unit))
        .collect();
    let limits: Option<Vec<&str>> = report
        .limits
        .as_ref()
        .map(|limits| limits.iter().map(|&side| railmodal_report::limit_name(side)).collect());
    let summary = to_python(py, &report.summary)?;
    let times = PyArray1::from_vec(py, report.response.times.clone());
    result(py, "Response", (times, values, channels, limits, summary))
}

/// A sweep over `values` that stops at the next step after an interrupt.
pub(crate) fn sweep<'py>(
    py: Python<'py>,
    wrapper: &PyModel,
    parameter: String,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let model: Model = wrapper.model.clone();
    let file = wrapper.file.to_string();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let report = interruptible(py, &stop, move || {
        railmodal_report::SweepReport::over(&model, &file, &parameter, &values, |_| {
            if flag.load(Ordering::Relaxed) { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        })
    })?
    .map_err(|error| failure(wrapper, error))?;
    let frequencies = PyArray2::from_vec2(py, &report.frequencies_hz)
        .map_err(|error| PyRuntimeError::new_err(format!("internal error: {error}")))?;
    let values = PyArray1::from_vec(py, report.values);
    result(py, "Sweep", (report.model, report.parameter, values, frequencies))
}

/// A report's JSON, made only when Python asks for it (`text()`): the
/// figures a user computes with travel as arrays, and the whole report,
/// dozens of nested objects, costs its serialisation and parsing only when
/// it is read.
#[pyclass(frozen, module = "railmodal._native", name = "LazyReport")]
pub(crate) struct LazyReport {
    text: Box<dyn Fn() -> Result<String, serde_json::Error> + Send + Sync>,
}

impl LazyReport {
    /// The report `value`, serialised on demand.
    pub(crate) fn new(value: impl serde::Serialize + Send + Sync + 'static) -> Self {
        LazyReport { text: Box::new(move || serde_json::to_string(&value)) }
    }
}

impl std::fmt::Debug for LazyReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("LazyReport")
    }
}

#[pymethods]
impl LazyReport {
    /// The report parsed by Python's `json`: the command's JSON, every
    /// number to the last digit.
    fn load<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = (self.text)().map_err(|error| {
            PyRuntimeError::new_err(format!("internal error: a report did not serialise: {error}"))
        })?;
        py.import("json")?.call_method1("loads", (text,))
    }
}

/// An n × m row-major array from its rows.
fn rows_array<'py>(
    py: Python<'py>,
    rows: usize,
    columns: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, data).reshape([rows, columns])?.into_any())
}

/// The modes as `railmodal._results.Modes`: the arrays a user computes
/// with built here, the whole report on demand.
pub(crate) fn modes<'py>(
    py: Python<'py>,
    report: railmodal_report::ModesReport,
) -> PyResult<Bound<'py, PyAny>> {
    let n = report.dofs.len();
    let count = report.modes.len();
    // Row i is DOF i, column k mode k: `shapes[:, k]` is mode k's shape.
    let by_dof = |value: &dyn Fn(&railmodal_report::ModeEntry, usize) -> f64| {
        (0..n).flat_map(|i| report.modes.iter().map(move |mode| value(mode, i))).collect::<Vec<f64>>()
    };
    let shapes = rows_array(py, n, count, by_dof(&|mode, i| mode.shape[i]))?;
    let shares = rows_array(py, n, count, by_dof(&|mode, i| mode.dof_shares[i]))?;
    let frequencies = PyArray1::from_vec(py, report.modes.iter().map(|mode| mode.frequency_hz).collect());
    let omega = PyArray1::from_vec(py, report.modes.iter().map(|mode| mode.omega_rad_s).collect());
    let zeta = PyArray1::from_vec(
        py,
        report.modes.iter().map(|mode| mode.damping_ratio.unwrap_or(f64::NAN)).collect(),
    );
    let descriptions: Vec<String> = report.modes.iter().map(|mode| mode.description.clone()).collect();
    let (model, dofs) = (report.model.clone(), report.dofs.clone());
    let lazy = Bound::new(py, LazyReport::new(report))?;
    result(py, "Modes", (model, dofs, frequencies, omega, shapes, shares, zeta, descriptions, lazy))
}
