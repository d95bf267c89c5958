//! `railmodal sweep MODEL --parameter NAME --from A --to B --steps N`.

use std::fmt::Write as _;
use std::io::IsTerminal as _;
use std::time::{Duration, Instant};

use railmodal_report::{StreamError, SweepReport, SweepRequest, SweepWriter};

use crate::cli::{Format, Shard, SweepArgs};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;
use railmodal_output::number::push_exact;
use railmodal_output::table::csv_field;

/// A progress bar appears when a sweep has run this long.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

pub(crate) fn run(args: &SweepArgs) -> Result<Outcome, Failure> {
    let (path, parameter, format) = (&args.model, args.parameter.as_str(), args.format);
    let (plot, table) = (args.plot.as_deref(), args.output.as_deref());
    let shard = args.shard.unwrap_or(Shard { index: 1, count: 1 });
    let request = SweepRequest {
        parameter,
        from: args.from,
        to: args.to,
        steps: args.steps,
        shard: (shard.index, shard.count),
    };
    // The request's own faults first, before any file is read.
    request.check().map_err(input::request_failure)?;
    if format == Format::Npz && table.is_none() {
        return Err(Failure::Argument {
            message: "--format npz writes a binary archive: it needs --output FILE.npz".to_owned(),
            help: Some(
                "add --output FILE.npz, or choose --format csv or json for standard output".to_owned(),
            ),
        });
    }
    let loaded = input::model(path)?;
    if let Some(plot) = plot {
        railmodal_output::check_plot_destination(plot)?;
    }
    if let Some(path) = table {
        railmodal_output::check_destination(path)?;
    }
    let started = Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    let total =
        (shard.index * args.steps / shard.count - (shard.index - 1) * args.steps / shard.count) as u64;
    let interactive = std::io::stderr().is_terminal();
    let mut progress = |done: usize| {
        if !interactive {
            return;
        }
        if bar.is_none() && started.elapsed() > PROGRESS_AFTER {
            bar = Some(indicatif::ProgressBar::new(total));
        }
        if let Some(bar) = &bar {
            bar.set_position(done as u64);
        }
    };
    // CSV and NPZ without a plot stream: each row is written as its step
    // is solved, whatever the number of steps.
    if plot.is_none() {
        let outcome = match (format, table) {
            (Format::Csv, _) => Some(stream_csv(&loaded, &request, table, &mut progress)),
            (Format::Npz, Some(path)) => Some(stream_npz(&loaded, &request, path, &mut progress)),
            _ => None,
        };
        if let Some(outcome) = outcome {
            if let Some(bar) = bar {
                bar.finish_and_clear();
            }
            return outcome;
        }
    }
    let report = SweepReport::new(&loaded.model, &loaded.file, &request, &mut progress)
        .map_err(|error| loaded.report_failure(error))?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let mut files = Vec::new();
    if let Some(path) = plot {
        let panel = plot::LinePanel {
            title: format!("{}: natural frequencies against {parameter}", loaded.model.name),
            x: plot::parameter_axis(&loaded.model, parameter),
            y: plot::Axis::linear("natural frequency f", "Hz"),
            series: report
                .frequencies_hz
                .iter()
                .enumerate()
                .map(|(c, curve)| {
                    let points = report.values.iter().copied().zip(curve.iter().copied()).collect();
                    plot::Series::line(format!("mode {}", c + 1), points)
                })
                .collect(),
        };
        let svg = plot::line_panels(&[panel]).map_err(|message| Failure::Argument { message, help: None })?;
        files.push((path.to_owned(), svg.into_bytes()));
    }
    let contents: Vec<u8> = match format {
        format @ (Format::Text | Format::Markdown | Format::Latex) => {
            unreachable!("sweep does not offer {format}")
        }
        Format::Csv => csv(&report).into_bytes(),
        Format::Json => railmodal_output::json::series(&report, args.pretty).into_bytes(),
        Format::Npz => archive(&report).map_err(|message| Failure::Argument { message, help: None })?,
    };
    match table {
        Some(path) => {
            files.push((path.to_owned(), contents));
            Ok(Outcome { stdout: String::new(), files, ..Outcome::default() })
        }
        // Standard output is text: NPZ was refused without --output.
        None => Ok(Outcome { stdout: output::into_text(contents), files, ..Outcome::default() }),
    }
}

/// The contract's CSV: `NAME,mode1_hz,…`, the header on the first shard
/// only, so that shards concatenate to the whole table.
fn csv(report: &SweepReport) -> String {
    let mut out = String::new();
    if report.shard[0] == 1 {
        csv_header(&mut out, &report.parameter, report.frequencies_hz.len());
    }
    for (row, value) in report.values.iter().enumerate() {
        push_exact(&mut out, *value);
        for curve in &report.frequencies_hz {
            out.push(',');
            push_exact(&mut out, curve[row]);
        }
        out.push('\n');
    }
    out
}

fn csv_header(out: &mut String, parameter: &str, curves: usize) {
    out.push_str(&csv_field(parameter));
    for mode in 1..=curves {
        let _ = write!(out, ",mode{mode}_hz");
    }
    out.push('\n');
}

/// [`csv`], streamed: a row at a time into a buffered writer.
struct CsvWriter<'a, W> {
    out: &'a mut W,
    text: String,
}

impl<W: std::io::Write> SweepWriter for CsvWriter<'_, W> {
    type Error = std::io::Error;

    fn header(&mut self, parameter: &str, curves: usize, shard: [usize; 2], _: usize) -> std::io::Result<()> {
        if shard[0] != 1 {
            return Ok(());
        }
        self.text.clear();
        csv_header(&mut self.text, parameter, curves);
        self.out.write_all(self.text.as_bytes())
    }

    fn row(&mut self, value: f64, frequencies_hz: &[f64]) -> Result<(), std::io::Error> {
        self.text.clear();
        push_exact(&mut self.text, value);
        for &frequency in frequencies_hz {
            self.text.push(',');
            push_exact(&mut self.text, frequency);
        }
        self.text.push('\n');
        self.out.write_all(self.text.as_bytes())
    }
}

/// Streams the CSV to `--output` (through its temporary) or to standard
/// output.
fn stream_csv(
    loaded: &input::LoadedModel,
    request: &SweepRequest<'_>,
    table: Option<&std::path::Path>,
    progress: &mut dyn FnMut(usize),
) -> Result<Outcome, Failure> {
    use std::io::Write as _;
    match table {
        Some(path) => {
            let mut staged = railmodal_output::Staged::create(path)?;
            let mut writer = CsvWriter { out: staged.writer(), text: String::new() };
            SweepReport::stream(&loaded.model, &loaded.file, request, &mut writer, progress).map_err(
                |error| match error {
                    StreamError::Report(error) => loaded.report_failure(error),
                    StreamError::Write(error) => staged.failure(&error).into(),
                },
            )?;
            Ok(Outcome { written: vec![staged.finish()?], ..Outcome::default() })
        }
        None => {
            let mut stdout = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
            let mut writer = CsvWriter { out: &mut stdout, text: String::new() };
            let result = SweepReport::stream(&loaded.model, &loaded.file, request, &mut writer, progress)
                .map_err(|error| match error {
                    StreamError::Report(error) => Some(loaded.report_failure(error)),
                    StreamError::Write(error) => output::stdout_failure(&error),
                })
                .and_then(|()| stdout.flush().map_err(|error| output::stdout_failure(&error)));
            match result {
                // A closed pipe is the reader's choice.
                Ok(()) | Err(None) => Ok(Outcome::default()),
                Err(Some(failure)) => Err(failure),
            }
        }
    }
}

/// The sweep as an `.npz`: the CSV's columns (the parameter's values, then
/// `mode1_hz` …) as float64 arrays, and `metadata.json` with the model,
/// the parameter and the shard.
fn archive(report: &SweepReport) -> Result<Vec<u8>, String> {
    let metadata = npz_metadata(&report.model, &report.parameter, report.shard)?;
    let names = curve_names(report.frequencies_hz.len());
    let columns = std::iter::once((report.parameter.as_str(), report.values.as_slice()))
        .chain(names.iter().map(String::as_str).zip(report.frequencies_hz.iter().map(Vec::as_slice)));
    railmodal_output::npz(columns, &metadata)
}

/// `mode1_hz`, `mode2_hz`, …: the curves' columns.
fn curve_names(curves: usize) -> Vec<String> {
    (1..=curves).map(|mode| format!("mode{mode}_hz")).collect()
}

/// The sweep's `.npz` `metadata.json`.
fn npz_metadata(model: &str, parameter: &str, shard: [usize; 2]) -> Result<String, String> {
    #[derive(serde::Serialize)]
    struct Metadata<'a> {
        model: &'a str,
        parameter: &'a str,
        shard: [usize; 2],
        unit: &'static str,
    }
    serde_json::to_string(&Metadata { model, parameter, shard, unit: "Hz" })
        .map_err(|error| format!("internal error: {error}"))
}

/// [`archive`], streamed: rows gather into blocks of every column, each
/// block written at its place in an archive laid out at the header.
struct NpzWriter<W: std::io::Write + std::io::Seek> {
    /// The destination, until the header lays the archive out in it.
    out: Option<W>,
    archive: Option<railmodal_output::NpzWriter<W>>,
    /// This block's rows, a column each: the parameter, then the curves.
    columns: Vec<Vec<f64>>,
}

impl<W: std::io::Write + std::io::Seek> NpzWriter<W> {
    const BLOCK: usize = 1024;

    fn flush(&mut self) -> std::io::Result<()> {
        let archive = self.archive.as_mut().expect("rows after the header");
        let count = self.columns[0].len();
        if count > 0 {
            archive.rows(count, |c| &self.columns[c])?;
            self.columns.iter_mut().for_each(Vec::clear);
        }
        Ok(())
    }
}

impl<W: std::io::Write + std::io::Seek> SweepWriter for NpzWriter<W> {
    type Error = std::io::Error;

    fn header(&mut self, parameter: &str, curves: usize, _: [usize; 2], rows: usize) -> std::io::Result<()> {
        let out = self.out.take().expect("one header");
        let names = curve_names(curves);
        let columns = std::iter::once(parameter).chain(names.iter().map(String::as_str));
        self.archive = Some(railmodal_output::NpzWriter::new(out, columns, rows)?);
        self.columns = vec![Vec::with_capacity(Self::BLOCK); curves + 1];
        Ok(())
    }

    fn row(&mut self, value: f64, frequencies_hz: &[f64]) -> std::io::Result<()> {
        self.columns[0].push(value);
        for (column, &frequency) in self.columns[1..].iter_mut().zip(frequencies_hz) {
            column.push(frequency);
        }
        if self.columns[0].len() == Self::BLOCK { self.flush() } else { Ok(()) }
    }
}

/// Streams the `.npz` into `--output`'s temporary: the archive laid out
/// before the first row, each block of rows written at its place.
fn stream_npz(
    loaded: &input::LoadedModel,
    request: &SweepRequest<'_>,
    path: &std::path::Path,
    progress: &mut dyn FnMut(usize),
) -> Result<Outcome, Failure> {
    let mut staged = railmodal_output::Staged::create(path)?;
    let failure = |error: std::io::Error| railmodal_output::npz_error(path, &error);
    let mut writer = NpzWriter { out: Some(staged.writer()), archive: None, columns: Vec::new() };
    let streamed = SweepReport::stream(&loaded.model, &loaded.file, request, &mut writer, progress);
    streamed.map_err(|error| match error {
        StreamError::Report(error) => loaded.report_failure(error),
        StreamError::Write(error) => failure(error).into(),
    })?;
    writer.flush().map_err(failure)?;
    let metadata = npz_metadata(&loaded.model.name, request.parameter, [request.shard.0, request.shard.1])
        .map_err(|message| Failure::Argument { message, help: None })?;
    let archive = writer.archive.expect("the stream writes its header before it ends");
    archive.finish(&metadata).map_err(failure)?;
    Ok(Outcome { written: vec![staged.finish()?], ..Outcome::default() })
}
