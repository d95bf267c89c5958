//! `railmodal frf MODEL --input LINK --output NAME` and `railmodal frf MODEL
//! --track in-phase|antiphase|left|right --speed V --output NAME`: frequency
//! response to one rail link's height or to a harmonic track profile.

use std::fmt::Write as _;

use railmodal_report::{FrequencyGrid, FrfReport, FrfSource};

use crate::cli::{Format, FrfArgs};
use crate::commands::json_series;
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;
use railmodal_output::table::{Cell, Table};

pub(crate) fn run(args: &FrfArgs) -> Result<Outcome, Failure> {
    let grid = FrequencyGrid { from: args.from, to: args.to, points: args.points, log: args.log };
    let (output, plot, format) = (args.output.as_str(), args.plot.as_deref(), args.format);
    // clap requires exactly one of --input and --track, and --speed with
    // --track.
    let source = match (&args.input, args.track, args.speed) {
        (Some(input), None, None) => FrfSource::Link(input.clone()),
        (None, Some(track), Some(speed)) => FrfSource::Track { track, speed },
        _ => {
            return Err(Failure::Argument {
                message: "frf needs either --input LINK or --track MODE --speed V".to_owned(),
                help: Some("see `railmodal frf --help`".to_owned()),
            });
        }
    };
    // The request's own faults first, before any file is read.
    source.check().map_err(input::request_failure)?;
    let frequencies = grid.frequencies().map_err(input::request_failure)?;
    if format == Format::Npz && args.file.is_none() {
        return Err(Failure::Argument {
            message: "--format npz writes a binary archive: it needs --file FILE.npz".to_owned(),
            help: Some(
                "add --file FILE.npz, or choose --format csv, json or text for standard output".to_owned(),
            ),
        });
    }
    let loaded = input::model(&args.model)?;
    if let Some(plot) = plot {
        railmodal_output::check_plot_destination(plot)?;
    }
    if let Some(file) = &args.file {
        railmodal_output::check_destination(file)?;
    }
    let report = FrfReport::at(&loaded.model, &loaded.file, source, output, frequencies)
        .map_err(|error| loaded.report_failure(error))?;
    let unit = report.unit.as_str();
    let mut files = Vec::new();
    if let Some(path) = plot {
        // The curves are named after the output; the phase is unwrapped.
        let series = |values: Vec<f64>| {
            vec![plot::Series::line(output, report.frequency_hz.iter().copied().zip(values).collect())]
        };
        let frequency = || plot::Axis::new("frequency f", "Hz", grid.log);
        let panels = [
            plot::LinePanel {
                title: format!("|H| of `{output}` to {} ({})", report.source.describe(), report.model),
                x: frequency(),
                y: plot::Axis::log("|H|", unit),
                series: series(report.magnitude.clone()),
            },
            plot::LinePanel {
                title: "phase (unwrapped)".to_owned(),
                x: frequency(),
                y: plot::Axis::linear("phase", "°"),
                series: series(plot::unwrapped_degrees(report.phase_deg.iter().copied())),
            },
        ];
        let svg = plot::line_panels(&panels).map_err(|message| Failure::Argument { message, help: None })?;
        files.push((path.to_owned(), svg.into_bytes()));
    }
    let contents: Vec<u8> = match format {
        Format::Text => text(&report).into_bytes(),
        Format::Npz => archive(&report).map_err(|message| Failure::Argument { message, help: None })?,
        Format::Csv => {
            let mut table = Table::new(["frequency_hz", "magnitude", "phase_deg", "real", "imaginary"]);
            for i in 0..report.frequency_hz.len() {
                table.row(
                    [
                        report.frequency_hz[i],
                        report.magnitude[i],
                        report.phase_deg[i],
                        report.real[i],
                        report.imaginary[i],
                    ]
                    .map(Cell::exact)
                    .to_vec(),
                );
            }
            let mut out = String::new();
            table.print(Format::Csv, &mut out);
            out.into_bytes()
        }
        Format::Json => json_series(&report, args.pretty).into_bytes(),
        Format::Markdown | Format::Latex => unreachable!("frf does not offer {format}"),
    };
    match &args.file {
        Some(path) => {
            files.push((path.clone(), contents));
            Ok(Outcome { files, ..Outcome::default() })
        }
        // Standard output is text: NPZ was refused without --file.
        None => Ok(Outcome { stdout: output::into_text(contents), files, ..Outcome::default() }),
    }
}

/// The response as an `.npz`: the CSV's columns as float64 arrays, and
/// `metadata.json` with the model, the input, the output and its unit.
fn archive(report: &FrfReport) -> Result<Vec<u8>, String> {
    #[derive(serde::Serialize)]
    struct Metadata<'a> {
        input: String,
        model: &'a str,
        output: &'a str,
        unit: &'a str,
    }
    let metadata = Metadata {
        input: report.source.describe(),
        model: &report.model,
        output: &report.output,
        unit: report.unit.as_str(),
    };
    let metadata = serde_json::to_string(&metadata).map_err(|error| format!("internal error: {error}"))?;
    let columns = [
        ("frequency_hz", report.frequency_hz.as_slice()),
        ("magnitude", report.magnitude.as_slice()),
        ("phase_deg", report.phase_deg.as_slice()),
        ("real", report.real.as_slice()),
        ("imaginary", report.imaginary.as_slice()),
    ];
    railmodal_output::npz(columns, &metadata)
}

fn text(report: &FrfReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Frequency response of `{}` to {} ({}), unit {}",
        report.output,
        report.source.describe(),
        report.model,
        report.unit
    );
    let rows = report.frequency_hz.iter().zip(&report.magnitude).zip(&report.phase_deg);
    if let FrfSource::Track { speed, .. } = report.source {
        let _ = writeln!(
            out,
            "wavelength λ = V/f; phase relative to the track height under the vehicle origin (x = 0)"
        );
        let _ = writeln!(out);
        let mut table = Table::new(["f [Hz]", "λ [m]", "|H|", "phase [°]"]);
        for ((f, magnitude), phase) in rows {
            let wavelength = if *f > 0.0 { Cell::significant(speed / f, 5) } else { Cell::plain("∞") };
            table.row(vec![
                Cell::significant(*f, 5),
                wavelength,
                Cell::significant(*magnitude, 5),
                Cell::decimals(*phase, 2),
            ]);
        }
        table.print(Format::Text, &mut out);
        return out;
    }
    let _ = writeln!(out);
    let mut table = Table::new(["f [Hz]", "|H|", "phase [°]"]);
    for ((f, magnitude), phase) in rows {
        table.row(vec![
            Cell::significant(*f, 5),
            Cell::significant(*magnitude, 5),
            Cell::decimals(*phase, 2),
        ]);
    }
    table.print(Format::Text, &mut out);
    out
}
