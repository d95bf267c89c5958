//! Files written besides standard output (`--plot`), all or nothing.
//!
//! Architecture invariant: an output file is either the complete result of
//! a successful run or untouched. The destination is checked before any
//! work is done, the contents are built in memory, written to a temporary
//! file in the same directory and renamed over the destination, so an
//! interrupted or failed run never leaves half a file or clobbers an
//! existing one.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::input::{Failure, io_reason};

/// What a command produced: standard output and named files.
#[derive(Default)]
pub(crate) struct Outcome {
    pub(crate) stdout: String,
    pub(crate) files: Vec<(PathBuf, String)>,
    /// A check ran and failed (`verify` over its tolerance): exit status 1.
    pub(crate) check_failed: bool,
}

impl From<String> for Outcome {
    fn from(stdout: String) -> Self {
        Outcome { stdout, ..Outcome::default() }
    }
}

/// Fails early, before any computation, if `path` cannot be the name of a
/// new or replaced file: its directory is missing, or it is a directory.
pub(crate) fn check_destination(path: &Path) -> Result<(), Failure> {
    let failure = |reason: &str| Failure::Write { path: path.to_owned(), reason: reason.to_owned() };
    if path.file_name().is_none() || path.is_dir() {
        return Err(failure("it is a directory, not a file name"));
    }
    let directory = directory_of(path);
    if !directory.is_dir() {
        return Err(failure(&format!("the directory `{}` does not exist", directory.display())));
    }
    Ok(())
}

fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

/// Writes `contents` to `path` through a temporary file and a rename.
pub(crate) fn write_atomically(path: &Path, contents: &str) -> Result<(), Failure> {
    let failure = |error: std::io::Error| Failure::Write { path: path.to_owned(), reason: io_reason(&error) };
    let name = path.file_name().map(|name| name.to_string_lossy().into_owned()).unwrap_or_default();
    let temporary = directory_of(path).join(format!(".{name}.{}.partial", std::process::id()));
    let result = std::fs::File::create(&temporary)
        .and_then(|mut file| file.write_all(contents.as_bytes()).and_then(|()| file.sync_all()))
        .and_then(|()| std::fs::rename(&temporary, path));
    if let Err(error) = result {
        let _ = std::fs::remove_file(&temporary);
        return Err(failure(error));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_replaced_whole_and_no_temporary_is_left() {
        let directory = std::env::temp_dir().join(format!("railmodal-output-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let path = directory.join("plot.svg");
        std::fs::write(&path, "old").expect("seed");
        write_atomically(&path, "new contents").expect("write");
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "new contents");
        let leftovers: Vec<_> =
            std::fs::read_dir(&directory).expect("list").map(|e| e.expect("entry").file_name()).collect();
        assert_eq!(leftovers.len(), 1, "{leftovers:?}");
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    #[test]
    fn a_missing_directory_is_refused_before_any_work() {
        let missing = std::env::temp_dir().join("railmodal-no-such-directory-4711").join("plot.svg");
        let Err(Failure::Write { reason, .. }) = check_destination(&missing) else { panic!("accepted") };
        assert!(reason.contains("does not exist"), "{reason}");
        assert!(check_destination(&std::env::temp_dir()).is_err());
        assert!(check_destination(Path::new("plot.svg")).is_ok());
    }
}
