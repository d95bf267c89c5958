//! What a command produced and how it reaches the user: standard output,
//! standard error, and the signals that end a run. The output files
//! themselves are staged by `railmodal_output` (whole or untouched).

use std::io::Write as _;
use std::path::PathBuf;

use railmodal_output::Ready;

use crate::input::{Failure, io_reason};

/// What a command produced: standard output and named files.
#[derive(Default)]
pub(crate) struct Outcome {
    pub(crate) stdout: String,
    /// What goes to standard error on success (a summary), after the files
    /// and before standard output.
    pub(crate) stderr: String,
    pub(crate) files: Vec<(PathBuf, Vec<u8>)>,
    /// Files already written to their temporaries (streamed output),
    /// renamed with the others.
    pub(crate) written: Vec<Ready>,
    /// A check ran and failed (`verify` over its tolerance): exit status 1.
    pub(crate) check_failed: bool,
    /// A signal stopped the run, which kept what it had finished (`study`):
    /// exit status 130.
    pub(crate) interrupted: bool,
}

impl From<String> for Outcome {
    fn from(stdout: String) -> Self {
        Outcome { stdout, ..Outcome::default() }
    }
}

/// Writes to standard error, whatever it is: a closed or full standard
/// error (`2>/dev/full`) loses the text but must not abort the run, as
/// `eprint!` would (it panics, and the panic hook's own `eprint!` aborts).
/// Control characters other than line breaks and tabs are made visible
/// ([`diagnostic::visible`]): whatever a message quotes (a path, an
/// argument, a line of a file) cannot drive the terminal.
///
/// [`diagnostic::visible`]: railmodal_report::diagnostic::visible
pub(crate) fn to_stderr(text: &str) {
    let text = railmodal_report::diagnostic::visible(text);
    let mut stderr = std::io::stderr().lock();
    let _ = stderr.write_all(text.as_bytes()).and_then(|()| stderr.flush());
}

/// A failure writing standard output; `None` for a closed pipe
/// (`railmodal … | head`), the reader's choice.
pub(crate) fn stdout_failure(error: &std::io::Error) -> Option<Failure> {
    (error.kind() != std::io::ErrorKind::BrokenPipe).then(|| Failure::Output { reason: io_reason(error) })
}

/// Bytes for standard output as text, without copying them (a held record's
/// text may be hundreds of megabytes); anything not UTF-8, which the
/// formats never write, shown lossily.
pub(crate) fn into_text(bytes: Vec<u8>) -> String {
    String::from_utf8(bytes).unwrap_or_else(|error| String::from_utf8_lossy(error.as_bytes()).into_owned())
}

/// The exit status of a run ended by a signal: the shell's status for an
/// interrupt, whichever signal it was.
pub(crate) const INTERRUPTED: u8 = 130;

/// Whether a run has asked to finish what it is doing when a signal comes
/// ([`defer_signals`]), and the first such signal's name once one has.
static DEFERRING: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
static DEFERRED: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// From now on the first ending signal only asks the run to stop
/// ([`stop_requested`]): a study finishes its rows in hand and leaves them
/// as a whole table. A second signal ends the process as usual.
pub(crate) fn defer_signals() {
    DEFERRING.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// The signal that asked a deferring run to stop, if one has.
pub(crate) fn stop_requested() -> Option<String> {
    DEFERRED.lock().ok().and_then(|signal| signal.clone())
}

/// A signal for a deferring run: noted, if it is the first.
fn defer(signal: &str) -> bool {
    if !DEFERRING.load(std::sync::atomic::Ordering::SeqCst) {
        return false;
    }
    match DEFERRED.lock() {
        Ok(mut deferred) if deferred.is_none() => {
            *deferred = Some(signal.to_owned());
            true
        }
        _ => false,
    }
}

fn clean_up_and_exit(signal: &str) -> ! {
    railmodal_output::remove_temporaries();
    to_stderr(&format!("railmodal: stopped by {signal}; no output file was changed\n"));
    std::process::exit(i32::from(INTERRUPTED));
}

/// On every signal whose default action ends the process and that a
/// program may catch (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2,
/// SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGIO, SIGPWR and the real-time
/// signals on Linux), every named temporary is removed and the process
/// exits with 130, leaving every destination as it was. SIGXFSZ (past
/// `ulimit -f`) is caught and ignored, so that the write that crossed the
/// limit fails with EFBIG and is reported like a full disk. A temporary
/// kept without a name ([`railmodal_output::Staged`], Linux) needs none of
/// this: whatever ends the run, SIGKILL and an abort included, the kernel
/// frees it.
/// Regression: SIGUSR1, SIGALRM and SIGXFSZ left a hidden multi-megabyte
/// temporary beside the target.
#[cfg(unix)]
pub(crate) fn remove_temporaries_on_signals() {
    let mut caught: Vec<i32> = NAMED_SIGNALS.iter().map(|&(signal, _)| signal).collect();
    #[cfg(target_os = "linux")]
    {
        caught.extend([libc::SIGIO, libc::SIGPWR]);
        caught.extend(libc::SIGRTMIN()..=libc::SIGRTMAX());
    }
    // Without the handler (no signals here) the run goes on; only the
    // clean-up is lost.
    let Ok(mut signals) = signal_hook::iterator::Signals::new(&caught) else { return };
    let _ = std::thread::Builder::new().name("signals".to_owned()).stack_size(64 << 10).spawn(move || {
        for signal in signals.forever() {
            if signal != libc::SIGXFSZ {
                let name = NAMED_SIGNALS.iter().find(|&&(number, _)| number == signal);
                let name = name.map_or_else(|| format!("signal {signal}"), |(_, name)| (*name).to_owned());
                if !defer(&name) {
                    clean_up_and_exit(&name);
                }
            }
        }
    });
}

/// The signals caught everywhere on Unix, with the names a message gives
/// them (the others are given by number).
#[cfg(unix)]
const NAMED_SIGNALS: [(i32, &str); 11] = [
    (libc::SIGINT, "SIGINT"),
    (libc::SIGTERM, "SIGTERM"),
    (libc::SIGHUP, "SIGHUP"),
    (libc::SIGQUIT, "SIGQUIT"),
    (libc::SIGUSR1, "SIGUSR1"),
    (libc::SIGUSR2, "SIGUSR2"),
    (libc::SIGALRM, "SIGALRM"),
    (libc::SIGVTALRM, "SIGVTALRM"),
    (libc::SIGPROF, "SIGPROF"),
    (libc::SIGXCPU, "SIGXCPU"),
    (libc::SIGXFSZ, "SIGXFSZ"),
];

/// Ctrl-C (and the console's close) where there are no Unix signals.
#[cfg(not(unix))]
pub(crate) fn remove_temporaries_on_signals() {
    let _ = ctrlc::set_handler(|| {
        if !defer("an interrupt") {
            clean_up_and_exit("an interrupt")
        }
    });
}
