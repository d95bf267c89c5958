//! `railmodal compare MODEL SCENARIO MEASURED.csv` and `railmodal fit …
//! --parameter NAME`: the model against a measured record.

use std::fmt::Write as _;

use railmodal_report::diagnostic::visible_line;
use railmodal_report::{
    Clock, CompareReport, CompareRequest, FitReport, FitRequest, RESIDUAL_TO_NOISE_WARNING,
};

use crate::cli::{CompareArgs, FitArgs};
use crate::input::{self, Failure};
use crate::output::Outcome;
use crate::plot;
use railmodal_output::number::significant;

pub(crate) fn compare(args: &CompareArgs) -> Result<Outcome, Failure> {
    let loaded = input::model(&args.model)?;
    let scenario = input::scenario(&args.scenario, &loaded.model)?;
    let record = input::measured(&args.measured, &loaded, args.contact, &args.maps)?;
    if let Some(plot) = &args.plot {
        railmodal_output::check_plot_destination(plot)?;
    }
    let request = CompareRequest { contact: args.contact, absolute: args.absolute };
    let clock = clock(args.align, args.offset)?;
    let report = CompareReport::with_clock(&loaded.model, &scenario, &record, &request, clock)
        .map_err(|error| loaded.report_failure(error))?;
    let mut outcome = Outcome::from(railmodal_output::render::compare(&report, args.align, args.format));
    if let Some(path) = &args.plot {
        outcome.files.push((path.clone(), comparison_plot(&report)?.into_bytes()));
    }
    Ok(outcome)
}

/// One panel per channel: the measured values as markers, the model's as a
/// line, against the record's time.
fn comparison_plot(report: &CompareReport) -> Result<String, Failure> {
    let panels: Vec<plot::LinePanel> = report
        .channels
        .iter()
        .enumerate()
        .map(|(index, channel)| {
            let points = |values: &[f64]| report.times.iter().copied().zip(values.iter().copied()).collect();
            plot::LinePanel {
                title: if index == 0 {
                    format!("{} against `{}`: {}", report.model, visible_line(&report.measured), channel.name)
                } else {
                    channel.name.clone()
                },
                x: plot::Axis::linear("time t (as recorded)", "s"),
                y: plot::Axis::linear(&channel.name, channel.unit),
                series: vec![
                    // A line: thousands of measured points as markers were
                    // a pale blob.
                    plot::Series::line("measured", points(&channel.measured)),
                    plot::Series::line("model", points(&channel.modelled)),
                ],
            }
        })
        .collect();
    plot::line_panels(&panels).map_err(|message| Failure::Argument { message, help: None })
}

/// The record's clock from `--align` and `--offset T` (clap keeps them
/// apart).
fn clock(align: bool, offset: Option<f64>) -> Result<Clock, Failure> {
    match (align, offset) {
        (true, _) => Ok(Clock::Align),
        (false, Some(offset)) if offset.is_finite() => Ok(Clock::Offset(offset)),
        (false, Some(offset)) => Err(Failure::Argument {
            message: format!("--offset {offset} is not a time"),
            help: Some("give the record's clock offset in seconds, e.g. --offset 0.1".to_owned()),
        }),
        (false, None) => Ok(Clock::AsRecorded),
    }
}

pub(crate) fn fit(args: &FitArgs) -> Result<Outcome, Failure> {
    let loaded = input::model(&args.model)?;
    let scenario = input::scenario(&args.scenario, &loaded.model)?;
    let record = input::measured(&args.measured, &loaded, args.contact, &args.maps)?;
    if let Some(path) = &args.output {
        railmodal_output::check_destination(path)?;
    }
    let mut names = Vec::new();
    let mut bounds = Vec::new();
    for given in &args.parameters {
        let (name, bound) = parse_bounded(given)?;
        names.push(name);
        bounds.push(bound);
    }
    let request = FitRequest {
        parameters: names,
        bounds,
        run: CompareRequest { contact: args.contact, absolute: args.absolute },
        max_iterations: args.max_iterations,
        clock: clock(args.align, args.offset)?,
    };
    let report = FitReport::new(&loaded.model, &scenario, &record, &request)
        .map_err(|error| loaded.report_failure(error))?;
    let mut outcome =
        Outcome::from(railmodal_output::render::fit(&report, args.align, args.format, crate::cli::flag));
    if !report.converged {
        outcome.stderr = format!(
            "warning: the fit stopped after {} iterations without converging; the values are the best found\n",
            report.iterations
        );
    }
    // Regression: a record with a 0.1 s clock offset converged silently to
    // a wrong value, its residual forty times the record's noise.
    for channel in &report.channels {
        if let Some(ratio) = channel.residual_to_noise.filter(|&ratio| ratio > RESIDUAL_TO_NOISE_WARNING) {
            let _ = writeln!(
                outcome.stderr,
                "warning: `{}`'s rms residual {} is {}× the record's noise ({}, from its second differences): \
                 the model does not explain the record{}",
                visible_line(&channel.name),
                significant(channel.rms_error, 3),
                significant(ratio, 3),
                significant(channel.noise.unwrap_or(0.0), 3),
                if report.time_offset.is_none() { "; if its clock may be off, try --align" } else { "" }
            );
        }
    }
    if let Some(path) = &args.output {
        let values: Vec<(&str, f64)> = report.parameters.iter().map(|p| (p.name.as_str(), p.value)).collect();
        let text = railmodal_model::with_parameter_values(&loaded.text, &values).ok_or_else(|| {
            Failure::Argument {
                message: "the fitted parameters are not all keys of the model file's `parameters`".to_owned(),
                help: None,
            }
        })?;
        outcome.files.push((path.clone(), text.into_bytes()));
    }
    Ok(outcome)
}

/// `NAME` or `NAME=lo..hi`.
fn parse_bounded(text: &str) -> Result<(String, Option<(f64, f64)>), Failure> {
    let bad = || Failure::Argument {
        message: format!("--parameter `{text}` is neither NAME nor NAME=lo..hi"),
        help: Some("write the parameter's name, or its name and bounds such as k_s=1e5..5e6".to_owned()),
    };
    match text.split_once('=') {
        None => Ok((text.trim().to_owned(), None)),
        Some((name, range)) => {
            let (low, high) = range.split_once("..").ok_or_else(bad)?;
            let low: f64 = low.trim().parse().map_err(|_| bad())?;
            let high: f64 = high.trim().parse().map_err(|_| bad())?;
            Ok((name.trim().to_owned(), Some((low, high))))
        }
    }
}
