//! `railmodal sweep MODEL --parameter NAME --from A --to B --steps N`.

use std::fmt::Write as _;
use std::io::IsTerminal as _;
use std::path::Path;
use std::time::{Duration, Instant};

use railmodal_modal::{SweepRow, sweep, sweep_values};
use serde_json::json;

use crate::cli::{Shard, SweepFormat};
use crate::commands::json_text;
use crate::format::{csv_field, exact};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;

/// The swept values.
pub(crate) struct Range {
    pub(crate) from: f64,
    pub(crate) to: f64,
    pub(crate) steps: usize,
}

/// The most steps one sweep may have (each row is a few hundred bytes).
const MAX_STEPS: usize = 100_000_000;

/// A progress bar appears when a sweep has run this long.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

/// The files a sweep may write besides standard output.
pub(crate) struct Files<'a> {
    /// `--plot FILE.svg`.
    pub(crate) plot: Option<&'a Path>,
    /// `--output FILE`: the table, instead of standard output.
    pub(crate) output: Option<&'a Path>,
}

pub(crate) fn run(
    path: &Path,
    parameter: &str,
    range: &Range,
    shard: Option<Shard>,
    files: Files<'_>,
    format: SweepFormat,
) -> Result<Outcome, Failure> {
    let Files { plot, output: table } = files;
    if !(range.from.is_finite() && range.to.is_finite()) {
        return Err(Failure::Argument {
            message: "--from and --to must be finite numbers".to_owned(),
            help: None,
        });
    }
    if range.steps == 0 || range.steps > MAX_STEPS {
        return Err(Failure::Argument {
            message: format!("--steps {} is out of range", range.steps),
            help: Some(format!("give 1 to {MAX_STEPS} values")),
        });
    }
    if range.steps == 1 && range.from != range.to {
        return Err(Failure::Argument {
            message: format!(
                "--steps 1 gives one value, but --from {} and --to {} differ",
                range.from, range.to
            ),
            help: Some(
                "give 2 or more steps to sweep from --from to --to, or --to equal to --from".to_owned(),
            ),
        });
    }
    if let Some(plot) = plot {
        output::check_plot_destination(plot)?;
    }
    if let Some(path) = table {
        output::check_destination(path)?;
    }
    let loaded = input::model(path)?;
    if loaded.model.parameter(parameter).is_none() {
        let known: Vec<&str> = loaded.model.parameters.iter().map(|p| p.name.as_str()).collect();
        return Err(Failure::Argument {
            message: format!("--parameter `{parameter}` is not a parameter of `{}`", loaded.file),
            help: Some(if known.is_empty() {
                "the model defines no parameters: name the number to sweep in `parameters: { … }`".to_owned()
            } else {
                format!("the parameters are: {}", known.join(", "))
            }),
        });
    }
    let values = sweep_values(range.from, range.to, range.steps);
    let shard = shard.unwrap_or(Shard { index: 1, count: 1 });
    let slice = (shard.index - 1) * values.len() / shard.count..shard.index * values.len() / shard.count;

    let started = Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    let total = slice.len() as u64;
    let interactive = std::io::stderr().is_terminal();
    let rows = sweep(&loaded.model, parameter, &values, slice, |done| {
        if !interactive {
            return;
        }
        if bar.is_none() && started.elapsed() > PROGRESS_AFTER {
            bar = Some(indicatif::ProgressBar::new(total));
        }
        if let Some(bar) = &bar {
            bar.set_position(done as u64);
        }
    })
    .map_err(|error| Failure::Argument { message: format!("{}: {error}", loaded.file), help: None })?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let modes = rows.first().map_or(0, |row| row.frequencies_hz.len());
    let mut files = Vec::new();
    if let Some(path) = plot {
        let panel = plot::LinePanel {
            title: format!("{}: natural frequencies against {parameter}", loaded.model.name),
            x: plot::parameter_axis(&loaded.model, parameter),
            y: plot::Axis::linear("natural frequency f", "Hz"),
            series: (0..modes)
                .map(|c| {
                    let points = rows.iter().map(|row| (row.value, row.frequencies_hz[c])).collect();
                    plot::Series::line(format!("mode {}", c + 1), points)
                })
                .collect(),
        };
        let svg = plot::line_panels(&[panel]).map_err(|message| Failure::Argument { message, help: None })?;
        files.push((path.to_owned(), svg));
    }
    let stdout = match format {
        SweepFormat::Csv => csv(parameter, modes, shard.index == 1, &rows),
        SweepFormat::Json => json_text(&json!({
            "model": loaded.model.name,
            "parameter": parameter,
            "shard": [shard.index, shard.count],
            "values": rows.iter().map(|row| row.value).collect::<Vec<_>>(),
            "frequencies_hz": (0..modes).map(|c| rows.iter().map(|row| row.frequencies_hz[c]).collect::<Vec<_>>()).collect::<Vec<_>>(),
        })),
    };
    match table {
        Some(path) => {
            files.push((path.to_owned(), stdout));
            Ok(Outcome { stdout: String::new(), files, ..Outcome::default() })
        }
        None => Ok(Outcome { stdout, files, ..Outcome::default() }),
    }
}

fn csv(parameter: &str, modes: usize, header: bool, rows: &[SweepRow]) -> String {
    let mut out = String::new();
    if header {
        out.push_str(&csv_field(parameter));
        for mode in 1..=modes {
            let _ = write!(out, ",mode{mode}_hz");
        }
        out.push('\n');
    }
    for row in rows {
        out.push_str(&exact(row.value));
        for f in &row.frequencies_hz {
            let _ = write!(out, ",{}", exact(*f));
        }
        out.push('\n');
    }
    out
}
