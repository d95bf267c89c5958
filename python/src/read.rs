//! Reading a model or scenario file, with Python's errors for a file that
//! cannot be read.

use std::path::Path;

use std::sync::Arc;

use pyo3::exceptions::{PyOSError, PyUnicodeDecodeError};
use pyo3::prelude::*;
use railmodal_report::{LinkedFile, LinkedFiles};

/// The text of the file at `path` (at most `limit` bytes) and its name for
/// messages (the path as given, as the command line names it).
///
/// A file that cannot be read raises the `OSError` subclass of its errno
/// (`FileNotFoundError`, `PermissionError`, `IsADirectoryError`, …) with the
/// path as `filename`; a file that is not UTF-8 raises `UnicodeDecodeError`.
pub(crate) fn read(py: Python<'_>, path: &Path, limit: u64) -> PyResult<(String, String)> {
    let file = path.display().to_string();
    // Read with the interpreter released: a file on a slow disk or network
    // share should not hold up other threads.
    let bytes = py.detach(|| railmodal_report::read_bounded(path, limit)).map_err(|error| {
        match error.raw_os_error() {
            Some(errno) => PyOSError::new_err((errno, railmodal_report::io_reason(&error), file.clone())),
            None => PyErr::from(error),
        }
    })?;
    let text = String::from_utf8(bytes).map_err(|error| {
        match PyUnicodeDecodeError::new_utf8(py, error.as_bytes(), error.utf8_error()) {
            Ok(exception) => PyErr::from_value(exception.into_any()),
            Err(failed) => failed,
        }
    })?;
    Ok((railmodal_model::without_byte_order_mark(text), file))
}

/// The data files an input named, as a pickle carries them: `(path as
/// written, name in messages, text)` each.
pub(crate) type PickledFiles = Vec<(String, String, String)>;

/// [`PickledFiles`] of the files read.
pub(crate) fn pickled(files: &[LinkedFile]) -> PickledFiles {
    files.iter().map(|file| (file.written.clone(), file.name.clone(), (*file.text).clone())).collect()
}

/// The files a pickle carried.
pub(crate) fn unpickled(files: PickledFiles) -> Vec<LinkedFile> {
    files
        .into_iter()
        .map(|(written, name, text)| LinkedFile { written, name, text: Arc::new(text) })
        .collect()
}

/// A file's name and text, then those of the data files it named (for
/// errors located in any).
pub(crate) fn with_linked<'s>(
    file: &'s str,
    text: &'s str,
    linked: &'s LinkedFiles,
) -> Vec<(&'s str, &'s str)> {
    std::iter::once((file, text))
        .chain(linked.texts().into_iter().map(|(name, text)| (name, text.as_str())))
        .collect()
}
