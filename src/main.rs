//! `railmodal`: the command-line program. Library crates know nothing of
//! it; it alone does I/O, formats output and turns errors into diagnostics
//! and exit codes (0 success, 2 bad input).

mod cli;
mod commands;
mod format;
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

/// The numeric counterpart of a `matrices`/`polynomial` format: LaTeX is
/// for formulas only.
fn numeric_format(format: cli::MatrixFormat) -> Result<cli::Format, input::Failure> {
    format.numeric().ok_or_else(|| input::Failure::Argument {
        message: "--format latex writes formulas: it needs --symbolic".to_owned(),
        help: Some("add --symbolic, or choose --format text, json or csv".to_owned()),
    })
}

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        output::to_stderr(&format!(
            "internal error: railmodal has a bug, please report it with the input that caused it: {info}\n"
        ));
    }));
    // The matrices here are tiny: threads cost more than they give.
    faer::set_global_parallelism(faer::Par::Seq);

    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check { model, scenario, format } => {
            commands::check::run(model, scenario.as_deref(), *format).map(Outcome::from)
        }
        Command::Modes { model, plot, format } => commands::modes::run(model, plot.as_deref(), *format),
        Command::Polynomial { model, residues, symbolic, symbols, budget, format } => if *symbolic {
            let request = railmodal_report::SymbolicRequest {
                symbols: symbols.clone(),
                normalised: false,
                budget: *budget,
            };
            commands::symbolic::run_polynomial(model, &request, *format)
        } else {
            numeric_format(*format).and_then(|format| commands::polynomial::run(model, *residues, format))
        }
        .map(Outcome::from),
        Command::Frf { model, input, track, speed, output, from, to, points, log, plot, format } => {
            let grid = railmodal_report::FrequencyGrid { from: *from, to: *to, points: *points, log: *log };
            // clap requires exactly one of --input and --track, and --speed
            // with --track.
            match (input, track, speed) {
                (Some(input), None, None) => Ok(railmodal_report::FrfSource::Link(input.clone())),
                (None, Some(track), Some(speed)) => {
                    Ok(railmodal_report::FrfSource::Track { track: track.input(), speed: *speed })
                }
                _ => Err(input::Failure::Argument {
                    message: "frf needs either --input LINK or --track MODE --speed V".to_owned(),
                    help: Some("see `railmodal frf --help`".to_owned()),
                }),
            }
            .and_then(|source| commands::frf::run(model, source, output, &grid, plot.as_deref(), *format))
        }
        Command::Respond {
            model,
            scenario,
            outputs,
            contact,
            at,
            summary,
            quiet,
            plot,
            plot_channels,
            output,
            format,
        } => {
            let request = commands::respond::Request {
                outputs: outputs.clone(),
                contact: contact.mode(),
                at: at.clone(),
                summary: *summary,
                quiet: *quiet,
                plot: plot.clone(),
                plot_channels: plot_channels.clone(),
                output: output.clone(),
                format: *format,
            };
            commands::respond::run(model, scenario, &request)
        }
        Command::Verify { model, scenario, method, contact, tolerance, rk45_tolerance, step, format } => {
            let request = commands::verify::VerifyRequest {
                method: *method,
                contact: contact.mode(),
                tolerance: *tolerance,
                rk45_tolerance: *rk45_tolerance,
                step: *step,
                format: *format,
            };
            commands::verify::verify(model, scenario, &request).map(|(mut outcome, passed)| {
                outcome.check_failed = !passed;
                outcome
            })
        }
        Command::Converge { model, scenario, method, contact, levels, start, plot, format } => {
            let request = commands::verify::ConvergeRequest {
                method: *method,
                contact: contact.mode(),
                levels: *levels,
                start: *start,
                plot: plot.clone(),
                format: *format,
            };
            commands::verify::converge(model, scenario, &request)
        }
        Command::Static { model, format } => commands::statics::run(model, *format).map(Outcome::from),
        Command::Sweep { model, parameter, from, to, steps, shard, plot, output, format } => {
            let range = commands::sweep::Range { from: *from, to: *to, steps: *steps };
            let files = commands::sweep::Files { plot: plot.as_deref(), output: output.as_deref() };
            commands::sweep::run(model, parameter, &range, *shard, files, *format)
        }
        Command::Matrices { model, symbolic, normalised, symbols, format } => if *symbolic {
            let request = railmodal_report::SymbolicRequest {
                symbols: symbols.clone(),
                normalised: *normalised,
                budget: railmodal_assembly::TERM_BUDGET,
            };
            commands::symbolic::run_matrices(model, &request, *format)
        } else {
            numeric_format(*format).and_then(|format| commands::matrices::run(model, format))
        }
        .map(Outcome::from),
    };
    // Files first: a run whose file cannot be written prints no table that
    // would look like success.
    let result = result.and_then(|outcome| {
        for (path, contents) in &outcome.files {
            output::write_atomically(path, contents)?;
        }
        Ok(outcome)
    });
    match result {
        Ok(outcome) => {
            let status = if outcome.check_failed { ExitCode::from(CHECK_FAILED) } else { ExitCode::SUCCESS };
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
