//! Running the `railmodal` binary on files written for the test.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What one run of the binary gave.
#[derive(Debug)]
pub(crate) struct Run {
    pub(crate) status: Option<i32>,
    pub(crate) stdout: String,
    pub(crate) stderr: String,
}

/// Runs `railmodal` with `args`.
pub(crate) fn railmodal<S: AsRef<std::ffi::OsStr>>(args: impl IntoIterator<Item = S>) -> Run {
    let output = Command::new(env!("CARGO_BIN_EXE_railmodal"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("the railmodal binary runs");
    Run::of(&output)
}

impl Run {
    pub(crate) fn of(output: &std::process::Output) -> Self {
        Run {
            status: output.status.code(),
            stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
        }
    }
}

/// Runs `railmodal` with `args` under an address-space limit (`ulimit
/// -v`, in KiB), so that a run which holds more than it should fails
/// instead of passing on a large machine.
#[cfg(unix)]
pub(crate) fn railmodal_within(kib: u64, args: &[&str]) -> Run {
    let output = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_railmodal"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        // One malloc arena: a second thread's first allocation (the
        // interrupt handler's) would otherwise reserve 64–128 MiB of
        // address space at a moment of its own, and the limit would judge
        // glibc's timing instead of railmodal's memory (a JSON run in CI
        // failed so).
        .env("MALLOC_ARENA_MAX", "1")
        .output()
        .expect("sh runs");
    Run::of(&output)
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// Writes `text` to a fresh file named after `stem` and returns its path.
pub(crate) fn write_temp(stem: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("railmodal-tests");
    std::fs::create_dir_all(&dir).expect("temporary folder");
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    let path = dir.join(format!("{stem}-{}-{unique}.ron", std::process::id()));
    std::fs::write(&path, text).expect("write temporary file");
    path
}

/// The path of a fixture, as a string for command lines.
pub(crate) fn model_fixture(stem: &str) -> String {
    railmodal_catalogue::model_path(stem).display().to_string()
}

/// The path of a scenario fixture.
pub(crate) fn scenario_fixture(stem: &str) -> String {
    railmodal_catalogue::scenario_path(stem).display().to_string()
}

/// Parses JSON standard output.
pub(crate) fn json(run: &Run) -> serde_json::Value {
    assert_eq!(run.status, Some(0), "stderr: {}", run.stderr);
    serde_json::from_str(&run.stdout).unwrap_or_else(|error| panic!("not JSON ({error}): {}", run.stdout))
}

/// A fresh, empty directory for one test's files, removed with everything
/// in it when the test ends (passed or panicked): the suite's outputs run
/// to gigabytes, and left behind they filled the disk CI links on.
pub(crate) struct TestDirectory(PathBuf);

impl std::ops::Deref for TestDirectory {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TestDirectory {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for TestDirectory {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.as_os_str()
    }
}

impl Drop for TestDirectory {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Makes a [`TestDirectory`] named after `name` (and the process, so that two
/// runs of the suite do not share one).
pub(crate) fn fresh_directory(name: &str) -> TestDirectory {
    let directory =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).expect("test directory");
    TestDirectory(directory)
}

/// A child process killed when the test lets go of it, so that a failed
/// assertion does not leave a run writing on to the end of its record (one
/// such run left 28 GB).
#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
pub(crate) struct KilledOnDrop(pub(crate) std::process::Child);

impl KilledOnDrop {
    /// Waits at most `seconds` for the child to end (failing the test if it
    /// does not) and returns its status and standard error (piped).
    pub(crate) fn end_within(&mut self, seconds: u64, what: &str) -> (std::process::ExitStatus, String) {
        let started = std::time::Instant::now();
        let status = loop {
            if let Some(status) = self.0.try_wait().expect("poll") {
                break status;
            }
            assert!(started.elapsed().as_secs() < seconds, "{what}: the run went on");
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        let mut stderr = String::new();
        if let Some(mut pipe) = self.0.stderr.take() {
            std::io::Read::read_to_string(&mut pipe, &mut stderr).expect("stderr");
        }
        (status, stderr)
    }
}

impl Drop for KilledOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Reads an `.npz` written by `respond`, `sweep` or `frf`: every `.npy` member as
/// its name and float64 values (header checked), and `metadata.json`.
pub(crate) fn read_npz(path: &std::path::Path) -> (Vec<(String, Vec<f64>)>, serde_json::Value) {
    use std::io::Read as _;
    let mut archive = zip::ZipArchive::new(std::fs::File::open(path).expect("npz")).expect("a zip archive");
    let mut arrays = Vec::new();
    let mut metadata = serde_json::Value::Null;
    for index in 0..archive.len() {
        let mut member = archive.by_index(index).expect("member");
        let name = member.name().expect("a UTF-8 member name").to_string();
        let mut bytes = Vec::new();
        member.read_to_end(&mut bytes).expect("read");
        if name == "metadata.json" {
            metadata = serde_json::from_slice(&bytes).expect("metadata JSON");
            continue;
        }
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00", "{name}");
        let length = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let header = std::str::from_utf8(&bytes[10..10 + length]).expect("header");
        assert!(header.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': ("), "{header}");
        let values: Vec<f64> = bytes[10 + length..]
            .chunks_exact(8)
            .map(|chunk| f64::from_le_bytes(chunk.try_into().expect("8 bytes")))
            .collect();
        assert!(header.contains(&format!("({},)", values.len())), "{header}");
        arrays.push((name.strip_suffix(".npy").expect(".npy member").to_owned(), values));
    }
    (arrays, metadata)
}

/// A CSV's header and its rows as numbers (every cell must be one).
pub(crate) fn csv_table(text: &str) -> (Vec<&str>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().expect("a header").split(',').collect();
    let rows =
        lines.map(|line| line.split(',').map(|cell| cell.parse().expect("a number")).collect()).collect();
    (header, rows)
}
