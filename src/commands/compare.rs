//! `railmodal compare MODEL SCENARIO MEASURED.csv` and `railmodal fit …
//! --parameter NAME`: the model against a measured record.

use std::fmt::Write as _;

use railmodal_report::{CompareReport, CompareRequest, FitReport, FitRequest};

use crate::cli::{CompareArgs, FitArgs, Format};
use crate::commands::json_text;
use crate::format::{Table, csv_field, exact, significant};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};

/// An optional figure, or a dash.
fn maybe(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "—".to_owned(), |value| significant(value, digits))
}

pub(crate) fn compare(args: &CompareArgs) -> Result<String, Failure> {
    let loaded = input::model(&args.model)?;
    let scenario = input::scenario(&args.scenario, &loaded.model)?;
    let record = input::measured(&args.measured, &loaded, args.contact.mode())?;
    let request = CompareRequest { contact: args.contact.mode(), absolute: args.absolute };
    let report = CompareReport::new(&loaded.model, &scenario, &record, &request)
        .map_err(|error| loaded.report_failure(error))?;
    Ok(match args.format {
        Format::Json => json_text(&report),
        Format::Csv => {
            let mut out =
                String::from("channel,unit,rms_error,normalised_rms_error,peak_error,correlation\n");
            for c in &report.channels {
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{}",
                    csv_field(&c.name),
                    c.unit,
                    exact(c.rms_error),
                    c.normalised_rms_error.map_or(String::new(), exact),
                    exact(c.peak_error),
                    c.correlation.map_or(String::new(), exact)
                );
            }
            out
        }
        Format::Text => {
            let mut out = format!(
                "compare: `{}` over `{}` against `{}` ({} instants; error = model − measured)\n\n",
                report.model, report.scenario, report.measured, report.samples
            );
            let mut table = Table::new([
                "channel",
                "unit",
                "rms error",
                "rms error / rms measured",
                "peak error",
                "correlation",
            ]);
            for c in &report.channels {
                table.row(vec![
                    c.name.clone(),
                    c.unit.to_owned(),
                    significant(c.rms_error, 4),
                    maybe(c.normalised_rms_error, 3),
                    significant(c.peak_error, 4),
                    c.correlation.map_or_else(|| "—".to_owned(), |r| format!("{r:.4}")),
                ]);
            }
            table.render(&mut out);
            out
        }
    })
}

pub(crate) fn fit(args: &FitArgs) -> Result<Outcome, Failure> {
    if let Some(path) = &args.output {
        output::check_destination(path)?;
    }
    let loaded = input::model(&args.model)?;
    let scenario = input::scenario(&args.scenario, &loaded.model)?;
    let record = input::measured(&args.measured, &loaded, args.contact.mode())?;
    let request = FitRequest {
        parameters: args.parameters.clone(),
        run: CompareRequest { contact: args.contact.mode(), absolute: args.absolute },
        max_iterations: args.max_iterations,
    };
    let report = FitReport::new(&loaded.model, &scenario, &record, &request)
        .map_err(|error| loaded.report_failure(error))?;
    let mut outcome = Outcome::from(match args.format {
        Format::Json => json_text(&report),
        Format::Csv => {
            let mut out = String::from("parameter,initial,value,standard_error\n");
            for p in &report.parameters {
                let _ = writeln!(
                    out,
                    "{},{},{},{}",
                    csv_field(&p.name),
                    exact(p.initial),
                    exact(p.value),
                    p.standard_error.map_or(String::new(), exact)
                );
            }
            out
        }
        Format::Text => {
            let mut out = format!(
                "fit: `{}` over `{}` to `{}` ({} measured values, each channel weighted by 1/rms of its measurement)\n\n",
                report.model, report.scenario, report.measured, report.samples
            );
            let mut table = Table::new(["parameter", "initial", "fitted", "standard error"]);
            for p in &report.parameters {
                table.row(vec![
                    p.name.clone(),
                    significant(p.initial, 6),
                    significant(p.value, 8),
                    maybe(p.standard_error, 3),
                ]);
            }
            table.render(&mut out);
            let _ = writeln!(
                out,
                "\nrms residual {} (relative to the signals); {} iterations; {}",
                significant(report.rms_residual, 3),
                report.iterations,
                if report.converged { "converged" } else { "NOT converged: raise --max-iterations" }
            );
            out
        }
    });
    if !report.converged {
        outcome.stderr = format!(
            "warning: the fit stopped after {} iterations without converging; the values are the best found\n",
            report.iterations
        );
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
