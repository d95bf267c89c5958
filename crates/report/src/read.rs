//! The one rule by which both front ends read an input file.

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The bytes of `path`, refused past `limit` bytes (a file larger than
/// railmodal reads, or a device that never ends, such as `/dev/zero`) after
/// reading at most one byte more; the limits are
/// [`railmodal_model::MAX_FILE_BYTES`] and
/// [`railmodal_model::MAX_DATA_FILE_BYTES`]. The refusal is an
/// [`std::io::ErrorKind::InvalidData`] error saying so.
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "it is larger than {} MiB, the most railmodal reads for a file of this kind \
                 (docs/format.md, \"Limits\")",
                limit >> 20
            ),
        ));
    }
    Ok(bytes)
}

/// An I/O error's reason as every front end words it: the OS's message
/// without Rust's " (os error 2)" suffix.
pub fn io_reason(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(end) => text[..end].to_owned(),
        None => text,
    }
}

/// One file another file names, as read.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkedFile {
    /// Its path as the naming file writes it (relative to that file).
    pub written: String,
    /// Its name in messages: the path it was read from.
    pub name: String,
    /// Its text.
    pub text: Arc<String>,
}

/// The data files a model input names (a scenario's `ProfileFile`s, a
/// study's `Table` design), read relative to the naming file's directory
/// as its parser asks for them: each file once (a profile under both rails
/// is one text, shared; a path written two ways is two files), at most [`railmodal_model::MAX_DATA_FILE_BYTES`],
/// UTF-8; a file that cannot be read is refused with [`io_reason`]'s words,
/// located by the parser at the path in the naming file. Or, for a naming
/// file rebuilt from a pickle, the files it read then ([`LinkedFiles::recorded`]),
/// none read again. Every front end reads them through this.
#[derive(Clone, Debug, Default)]
pub struct LinkedFiles {
    /// None: only the recorded files are there.
    directory: Option<PathBuf>,
    /// One per path the naming file wrote, in the order first asked for.
    files: Vec<LinkedFile>,
}

impl LinkedFiles {
    /// The files named by the file at `path`, read relative to its
    /// directory.
    pub fn named_by(path: &Path) -> Self {
        Self::in_directory(path.parent().unwrap_or(Path::new("")))
    }

    /// The files named by a text whose paths are relative to `directory`.
    pub fn in_directory(directory: &Path) -> Self {
        LinkedFiles { directory: Some(directory.to_owned()), files: Vec::new() }
    }

    /// The files a naming file read before, found by the path it wrote;
    /// nothing is read.
    pub fn recorded(files: Vec<LinkedFile>) -> Self {
        LinkedFiles { directory: None, files }
    }

    /// The file the naming file writes as `written`: its name in messages
    /// and its text. `note` is told the path before it is read (the command
    /// line keeps its inputs from being written over).
    ///
    /// # Errors
    /// Why the file cannot be read, in words for the parser's located
    /// message.
    pub fn read(&mut self, written: &str, note: impl FnOnce(&Path)) -> Result<(String, Arc<String>), String> {
        if let Some(file) = self.files.iter().find(|file| file.written == written) {
            return Ok((file.name.clone(), Arc::clone(&file.text)));
        }
        let Some(directory) = &self.directory else {
            return Err(format!("`{written}` was not recorded with the file that names it"));
        };
        let path = directory.join(written);
        let name = path.display().to_string();
        note(&path);
        let bytes =
            read_bounded(&path, railmodal_model::MAX_DATA_FILE_BYTES).map_err(|error| io_reason(&error))?;
        let text = Arc::new(String::from_utf8(bytes).map_err(|_| "the file is not UTF-8 text".to_owned())?);
        self.files.push(LinkedFile {
            written: written.to_owned(),
            name: name.clone(),
            text: Arc::clone(&text),
        });
        Ok((name, text))
    }

    /// The files read, one per spelling.
    pub fn files(&self) -> &[LinkedFile] {
        &self.files
    }

    /// The files read, one per spelling, given up.
    pub fn into_files(self) -> Vec<LinkedFile> {
        self.files
    }

    /// Each file's name and text (for messages located in any).
    pub fn texts(&self) -> Vec<(&str, &Arc<String>)> {
        self.files.iter().map(|file| (file.name.as_str(), &file.text)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let directory = std::env::temp_dir().join(format!("railmodal-linked-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("a scratch directory");
        directory
    }

    /// A profile under both rails is read once and its text shared; a
    /// pickle's record of the files finds it again and reads nothing.
    #[test]
    fn a_file_named_twice_is_read_once() {
        let directory = scratch("twice");
        std::fs::write(directory.join("track.csv"), "x,z\n0,0\n").expect("write");
        let mut files = LinkedFiles::named_by(&directory.join("scenario.ron"));
        let mut noted = Vec::new();
        let (name, first) = files.read("track.csv", |path| noted.push(path.to_owned())).expect("read");
        let (again, second) = files.read("track.csv", |path| noted.push(path.to_owned())).expect("read");
        assert_eq!(noted, [directory.join("track.csv")], "read once");
        assert!(Arc::ptr_eq(&first, &second));
        assert_eq!((&name, &again), (&directory.join("track.csv").display().to_string(), &name));
        assert_eq!(files.files().len(), 1);
        std::fs::remove_dir_all(&directory).expect("clean up");
        let mut recorded = LinkedFiles::recorded(files.into_files());
        let (_, text) = recorded.read("track.csv", |_| panic!("a recorded file is not read")).expect("found");
        assert_eq!(*text, "x,z\n0,0\n");
        let missing = recorded.read("other.csv", |_| panic!("nothing is read")).expect_err("not recorded");
        assert!(missing.contains("`other.csv` was not recorded"), "{missing}");
    }

    /// A file that cannot be read is refused in the OS's words without
    /// Rust's "(os error N)", as every front end words it; one that is not
    /// UTF-8 says so.
    #[test]
    fn an_unreadable_file_is_refused_in_the_same_words_everywhere() {
        let directory = scratch("unreadable");
        let mut files = LinkedFiles::in_directory(&directory);
        let reason = files.read("absent.csv", |_| {}).expect_err("absent");
        assert_eq!(reason, "No such file or directory");
        std::fs::write(directory.join("latin1.csv"), b"x\n\xe9\n").expect("write");
        assert_eq!(files.read("latin1.csv", |_| {}).expect_err("not UTF-8"), "the file is not UTF-8 text");
        assert!(files.files().is_empty(), "nothing refused is recorded");
        std::fs::remove_dir_all(&directory).expect("clean up");
        let error = std::io::Error::from_raw_os_error(13);
        assert_eq!(io_reason(&error), "Permission denied");
    }
}
