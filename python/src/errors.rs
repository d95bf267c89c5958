//! The exceptions and the warning category of the package, and turning the
//! model crate's errors and warnings into them.
//!
//! The exception classes are made by `create_exception!` (plain subclasses
//! of the built-in ones): with the stable ABI before Python 3.12 a
//! `#[pyclass]` cannot extend a built-in exception. Their attributes are
//! set on each instance when it is raised, with class-level defaults of
//! `None` (and no problems) for instances made in Python.

use pyo3::exceptions::{PyArithmeticError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use railmodal_model::{ModelErrors, Warning};

use crate::diagnostic;

pyo3::create_exception!(
    railmodal,
    ModelError,
    PyValueError,
    "A model or scenario that is not valid, or a value that would make it invalid.\n\n\
     ``str(error)`` is the text ``railmodal check`` prints for the same input:\n\
     every problem, located and underlined in the file with a help line, then\n\
     the line ``error: `FILE` is not valid: N problems`` (for a problem of a value\n\
     given from Python, which has no place in a file: ``error: FILE: MESSAGE``\n\
     and the help line).\n\n\
     Attributes, of the first problem: ``file`` (str, the file name as given),\n\
     ``line`` and ``column`` (int, 1-based, the column in characters; ``None``\n\
     for a value given from Python), ``help`` (str or ``None``: what would be\n\
     right). ``errors``: every problem, a list of :class:`Problem`."
);

pyo3::create_exception!(
    railmodal,
    NumericalError,
    PyArithmeticError,
    "A valid model whose equations railmodal refuses to solve: a motion that\n\
     no spring holds, an ill-conditioned stiffness matrix, a defective damped\n\
     eigenproblem, and the like. ``str(error)`` says what and why."
);

pyo3::create_exception!(
    railmodal,
    RequestError,
    PyValueError,
    "A request the model cannot serve: a channel, link or parameter it does not\n\
     have, or a value out of range (a negative speed, an empty frequency\n\
     range). ``str(error)`` is the command line's message and help line;\n\
     ``help`` (str or ``None``) is what would be right."
);

pyo3::create_exception!(
    railmodal,
    ModelWarning,
    PyUserWarning,
    "Something in a model or scenario file that is allowed but probably not\n\
     meant (an unused parameter, a track profile under no wheel). The message\n\
     is the command line's warning, located and underlined in the file."
);

/// One problem of a model or scenario: what is wrong, where, and what
/// would be right.
#[pyclass(frozen, get_all, eq, module = "railmodal", name = "Problem")]
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The file name as given (a path, or the `name` given to `from_ron`).
    file: String,
    /// What is wrong, one line.
    message: String,
    /// 1-based line in the file; `None` for a value given from Python.
    line: Option<usize>,
    /// 1-based column in the file, in characters; `None` for a value given
    /// from Python.
    column: Option<usize>,
    /// What would be right, if there is something to say.
    help: Option<String>,
}

#[pymethods]
impl Problem {
    fn __repr__(&self) -> String {
        let place = match (self.line, self.column) {
            (Some(line), Some(column)) => format!("{}:{line}:{column}", self.file),
            _ => self.file.clone(),
        };
        format!("<railmodal.Problem {place}: {}>", self.message)
    }
}

/// A `RequestError` with the command line's text (`error: MESSAGE`, then
/// the help line) and `help`.
pub(crate) fn request_error(message: &str, help: Option<&str>) -> PyErr {
    let text = match help {
        Some(help) => format!("{message}\n  = help: {help}"),
        None => message.to_owned(),
    };
    let error = RequestError::new_err(text);
    Python::attach(|py| match error.value(py).setattr("help", help) {
        Ok(()) => error,
        Err(failed) => failed,
    })
}

/// A `NumericalError` whose text is `rendered`, the command line's
/// diagnostic (located at the body at fault where there is one).
pub(crate) fn numerical_error(rendered: &str) -> PyErr {
    NumericalError::new_err(rendered.trim_end().to_owned())
}

/// Gives the exception classes their attributes, so that instances made in
/// Python (`ModelError("…")`) have them too.
pub(crate) fn set_class_defaults(py: Python<'_>) -> PyResult<()> {
    let class = py.get_type::<ModelError>();
    for name in ["file", "line", "column", "help"] {
        class.setattr(name, py.None())?;
    }
    class.setattr("errors", PyTuple::empty(py))?;
    py.get_type::<RequestError>().setattr("help", py.None())
}

/// A `ModelError` for every problem of a scenario and the profiles it
/// reads (`sources`: each file's name and text, the scenario first).
pub(crate) fn model_errors_in(py: Python<'_>, sources: &[(&str, &str)], errors: &ModelErrors) -> PyErr {
    model_error(py, railmodal_report::diagnostic::model_errors_in(errors, sources), problems_of(errors))
}

/// Every problem as a `Problem`.
fn problems_of(errors: &ModelErrors) -> Vec<Problem> {
    errors
        .0
        .iter()
        .map(|error| Problem {
            file: error.file.clone(),
            message: error.problem.to_string(),
            line: Some(error.location.line),
            column: Some(error.location.column),
            help: error.problem.help(),
        })
        .collect()
}

/// A `ModelError` for every problem of a file that is not valid.
pub(crate) fn model_errors(py: Python<'_>, text: &str, errors: &ModelErrors) -> PyErr {
    model_error(py, diagnostic::render_model_errors(text, errors), problems_of(errors))
}

/// A `ModelError` for problems of values given from Python: `problems`,
/// each its message and help, about the model read from `file`.
pub(crate) fn unlocated_errors(py: Python<'_>, file: &str, problems: &[(String, Option<String>)]) -> PyErr {
    let rendered = problems
        .iter()
        .map(|(message, help)| diagnostic::unlocated(file, message, help.as_deref()))
        .collect::<Vec<_>>()
        .join("\n");
    let problems = problems
        .iter()
        .map(|(message, help)| Problem {
            file: file.to_owned(),
            message: message.clone(),
            line: None,
            column: None,
            help: help.clone(),
        })
        .collect();
    model_error(py, rendered, problems)
}

/// A `ModelError` with text `rendered` and the attributes of `problems`
/// (never empty).
fn model_error(py: Python<'_>, rendered: String, problems: Vec<Problem>) -> PyErr {
    let error = ModelError::new_err(rendered);
    if let Err(failed) = set_attributes(py, &error, problems) {
        return failed;
    }
    error
}

fn set_attributes(py: Python<'_>, error: &PyErr, problems: Vec<Problem>) -> PyResult<()> {
    let value = error.value(py);
    if let Some(first) = problems.first() {
        value.setattr("file", &first.file)?;
        value.setattr("line", first.line)?;
        value.setattr("column", first.column)?;
        value.setattr("help", &first.help)?;
    }
    let list = PyList::empty(py);
    for problem in problems {
        list.append(Bound::new(py, problem)?)?;
    }
    value.setattr("errors", list)
}

/// Issues every warning of reading `text` as a `ModelWarning` pointing at
/// the caller's line. Fails if a warning filter turns warnings into errors.
pub(crate) fn warn(py: Python<'_>, text: &str, warnings: &[Warning]) -> PyResult<()> {
    let category = py.get_type::<ModelWarning>();
    for warning in warnings {
        let message = diagnostic::render_warning(text, warning);
        let message = std::ffi::CString::new(message.trim_end().replace('\0', "\u{FFFD}"))
            .map_err(|error| PyValueError::new_err(error.to_string()))?;
        PyErr::warn(py, category.as_any(), &message, 1)?;
    }
    Ok(())
}
