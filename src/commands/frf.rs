//! `railmodal frf MODEL --input LINK --output NAME` and `railmodal frf MODEL
//! --track in-phase|antiphase|left|right --speed V --output NAME`: frequency
//! response to one rail link's height or to a harmonic track profile.

use railmodal_report::{FrequencyGrid, FrfReport, FrfSource};

use crate::cli::{Format, FrfArgs};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;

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
        Format::Npz => railmodal_output::render::frf_archive(&report)
            .map_err(|message| Failure::Argument { message, help: None })?,
        format => railmodal_output::render::frf(&report, format, args.pretty).into_bytes(),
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
