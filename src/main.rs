//! `railmodal`: the command-line program. Library crates know nothing of
//! it; it alone does I/O, formats output and turns errors into diagnostics
//! and exit codes (0 success, 2 bad input).

mod cli;
mod commands;
mod input;
mod output;
mod plot;

use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser as _;

use crate::cli::{Cli, Command};
use crate::output::Outcome;

/// Exit status for input the tool cannot accept.
const BAD_INPUT: u8 = 2;

/// Exit status of a check (`verify`) that ran and found a difference.
const CHECK_FAILED: u8 = 1;

/// Set by the panic hook when the panic was an allocation the machine
/// refused, not a bug.
static OUT_OF_MEMORY: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether a panic's message is a refused allocation: faer's matrices
/// unwrap their `AllocError`, and a collection's size can overflow.
/// (An allocation the standard library makes infallibly aborts the process
/// instead, with its own message: that cannot be caught.)
fn is_out_of_memory(message: &str) -> bool {
    message.contains("AllocError") || message.contains("capacity overflow")
}

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        // Regression: a record too large for the memory left was reported
        // as "railmodal has a bug" (a matrix's refused allocation, status 101).
        if is_out_of_memory(message) {
            OUT_OF_MEMORY.store(true, std::sync::atomic::Ordering::SeqCst);
            output::to_stderr(
                "error: not enough memory: the machine (or its limits, `ulimit -v`) refused an allocation \
                 the run needs\n  = help: a shorter record, fewer channels, a coarser profile, or more memory\n",
            );
            return;
        }
        output::to_stderr(&format!(
            "internal error: railmodal has a bug, please report it with the input that caused it: {info}\n"
        ));
    }));
    output::remove_temporaries_on_signals();
    // The matrices here are tiny: threads cost more than they give.
    faer::set_global_parallelism(faer::Par::Seq);

    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Help and version go to standard output as clap prints them; a
        // usage error quotes the argument, so it goes through `to_stderr`,
        // which shows its control characters.
        Err(error) if error.use_stderr() => {
            output::to_stderr(&error.render().to_string());
            return ExitCode::from(BAD_INPUT);
        }
        Err(error) => {
            let _ = error.print();
            return ExitCode::SUCCESS;
        }
    };
    // A refused allocation deep in a computation unwinds to here: its
    // staged files are dropped (removed) on the way, and it is bad input
    // for this machine, status 2; any other panic is a bug (status 101).
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(&cli))) {
        Ok(status) => status,
        Err(_) if OUT_OF_MEMORY.load(std::sync::atomic::Ordering::SeqCst) => ExitCode::from(BAD_INPUT),
        Err(_) => ExitCode::from(101),
    }
}

/// Runs the command line's command and prints its outcome.
fn run(cli: &Cli) -> ExitCode {
    let result = match &cli.command {
        Command::Check(args) => commands::check::run(args).map(Outcome::from),
        Command::Template(args) => Ok(Outcome::from(commands::template::run(args))),
        Command::Modes(args) => commands::modes::run(args),
        Command::Polynomial(args) => commands::polynomial::run(args).map(Outcome::from),
        Command::Frf(args) => commands::frf::run(args),
        Command::Respond(args) => commands::respond::run(args),
        Command::Verify(args) => commands::verify::verify(args).map(|(mut outcome, passed)| {
            outcome.check_failed = !passed;
            outcome
        }),
        Command::Converge(args) => commands::verify::converge(args),
        Command::Compare(args) => commands::compare::compare(args),
        Command::Fit(args) => commands::compare::fit(args),
        Command::Static(args) => commands::statics::run(args).map(Outcome::from),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Study(args) => commands::study::run(args),
        Command::Matrices(args) => commands::matrices::run(args).map(Outcome::from),
    };
    // Files first: a run whose file cannot be written prints no table that
    // would look like success.
    let result = result.and_then(|mut outcome| {
        railmodal_output::write_all_or_none(&outcome.files, std::mem::take(&mut outcome.written))?;
        Ok(outcome)
    });
    match result {
        Ok(outcome) => {
            let status = if outcome.interrupted {
                ExitCode::from(output::INTERRUPTED)
            } else if outcome.check_failed {
                ExitCode::from(CHECK_FAILED)
            } else {
                ExitCode::SUCCESS
            };
            output::to_stderr(&outcome.stderr);
            let mut stdout = std::io::stdout().lock();
            match stdout.write_all(outcome.stdout.as_bytes()).and_then(|()| stdout.flush()) {
                // A closed pipe (`railmodal … | head`) is the reader's choice, not an error.
                Ok(()) => status,
                Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => status,
                Err(error) => {
                    output::to_stderr(&format!("error: cannot write the output: {error}\n"));
                    ExitCode::from(BAD_INPUT)
                }
            }
        }
        Err(failure) => {
            output::to_stderr(&failure.render());
            ExitCode::from(BAD_INPUT)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refused_matrix_allocation_is_out_of_memory_and_a_bug_is_not() {
        assert!(is_out_of_memory(
            "called `Result::unwrap()` on an `Err` value: AllocError { layout: Layout { size: 13600000, align: 64 (1 << 6) } }"
        ));
        assert!(is_out_of_memory("capacity overflow"));
        assert!(!is_out_of_memory("index out of bounds: the len is 3 but the index is 7"));
    }
}
