//! `railmodal respond MODEL SCENARIO`: the closed-form time response.

use faer::MatRef;
use railmodal_duhamel::{Grid, Instant, Side};
use railmodal_report::{RespondReport, RespondRequest, RowWriter, RunSummary, StreamError, limit_name};
use railmodal_response::{Channel, Measure, Response};

use crate::cli::{Format, RespondArgs};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;
use railmodal_output::CsvText;
use railmodal_output::JsonColumns;
use railmodal_output::number::{GridClock, significant};
use railmodal_output::table::csv_field;
use railmodal_output::{Behind, write_behind};

/// Points per curve beyond which a plot shows each pixel column's minimum
/// and maximum instead of every sample (peaks stay visible).
const PLOT_POINTS: usize = 4000;

/// `T` (the value at T, after a jump) or `T-` (just before T).
fn parse_instant(text: &str) -> Result<Instant, Failure> {
    text.parse::<Instant>().map_err(|error| Failure::Argument {
        message: format!("--at {error}"),
        help: Some("write times like 11.7, or 11.7- for the value just before 11.7 s".to_owned()),
    })
}

pub(crate) fn run(request: &RespondArgs) -> Result<Outcome, Failure> {
    let instants = match &request.at {
        Some(times) => Some(times.iter().map(|text| parse_instant(text)).collect::<Result<Vec<_>, _>>()?),
        None => None,
    };
    if request.format == Format::Npz && (request.output.is_none() || request.summary) {
        return Err(Failure::Argument {
            message: if request.summary {
                "--format npz writes the samples, not the summary".to_owned()
            } else {
                "--format npz writes a binary archive: it needs --output FILE.npz".to_owned()
            },
            help: Some(if request.summary {
                "drop --summary, or choose --format json or text for the summary".to_owned()
            } else {
                "add --output FILE.npz, or choose --format csv, json or text for standard output".to_owned()
            }),
        });
    }
    let loaded = input::model(&request.model)?;
    let scenario = input::scenario(&request.scenario, &loaded.model)?;
    if let Some(path) = &request.plot {
        railmodal_output::check_plot_destination(path)?;
    }
    if let Some(path) = &request.output {
        railmodal_output::check_destination(path)?;
    }
    let computation = RespondRequest {
        outputs: request.outputs.clone(),
        contact: request.contact,
        at: instants,
        extremes: request.summary,
        absolute: request.absolute,
        // The contact summary costs refinements on the exact response:
        // only when something shows it.
        wheel_contact: request.summary || !request.quiet || request.format == Format::Json,
        plot: request.plot.as_ref().map(|_| request.plot_channels.clone()),
    };
    // The summary alone streams the samples through its extremes.
    if request.summary && request.plot.is_none() {
        let summary = RespondReport::summary(&loaded.model, &scenario, &computation)
            .map_err(|error| loaded.report_failure(error))?;
        let text = match request.format {
            Format::Json => railmodal_output::json::pretty(&summary),
            _ => railmodal_output::render::respond_summary(&summary, crate::cli::flag),
        };
        return Ok(match &request.output {
            Some(path) => Outcome { files: vec![(path.clone(), text.into_bytes())], ..Outcome::default() },
            None => Outcome::from(text),
        });
    }
    // CSV and NPZ of the grid stream: rows are written block by block as
    // they are computed, with memory bounded whatever the record's length.
    // Instants, extremes, plots and the other formats hold the record.
    if !request.summary && request.at.is_none() && request.plot.is_none() {
        match (request.format, &request.output) {
            (Format::Csv, _) => return stream_csv(request, &loaded, &scenario, &computation),
            (Format::Json, _) if !request.pretty => {
                return stream_json(request, &loaded, &scenario, &computation);
            }
            (Format::Npz, Some(path)) => {
                return stream_npz(request, &loaded, &scenario, &computation, path);
            }
            _ => {}
        }
    }
    let report = RespondReport::new(&loaded.model, &scenario, &computation)
        .map_err(|error| loaded.report_failure(error))?;

    let mut files = Vec::new();
    if let (Some(path), Some(plotted)) = (&request.plot, &report.plotted) {
        let against = match &request.against {
            Some(other) => Some(against_run(request, other, plotted)?),
            None => None,
        };
        let svg = plot_response(plotted, &loaded.model.name, &scenario.name, against.as_ref())
            .map_err(|message| Failure::Argument { message, help: None })?;
        files.push((path.clone(), svg.into_bytes()));
    }

    let text: Vec<u8> = if request.summary {
        match request.format {
            Format::Json => railmodal_output::json::pretty(&report.summary),
            _ => railmodal_output::render::respond_summary(&report.summary, crate::cli::flag),
        }
        .into_bytes()
    } else {
        let limits = report.limits.as_deref().filter(|list| list.contains(&Side::Before));
        match request.format {
            format @ (Format::Markdown | Format::Latex) => unreachable!("respond does not offer {format}"),
            Format::Csv => {
                let clock = report.on_grid.then(|| GridClock::new(scenario.step));
                csv(&report.response, limits, clock.as_ref())
            }
            Format::Json => railmodal_output::json::series(&report, request.pretty).into_bytes(),
            Format::Text => table(&report.response, limits)?.into_bytes(),
            Format::Npz => archive(&report).map_err(|message| Failure::Argument { message, help: None })?,
        }
    };
    let stderr = if !request.summary && !request.quiet {
        railmodal_output::render::respond_summary(&report.summary, crate::cli::flag)
    } else {
        String::new()
    };
    match &request.output {
        Some(path) => {
            files.push((path.clone(), text));
            Ok(Outcome { stdout: String::new(), stderr, files, ..Outcome::default() })
        }
        // Standard output is text: NPZ was refused without --output.
        None => Ok(Outcome { stdout: output::into_text(text), stderr, files, ..Outcome::default() }),
    }
}

/// Streams the grid's CSV to `--output` (through its temporary, renamed
/// with the run's other outputs) or to standard output.
fn stream_csv(
    request: &RespondArgs,
    loaded: &input::LoadedModel,
    scenario: &railmodal_model::Scenario,
    computation: &RespondRequest,
) -> Result<Outcome, Failure> {
    match &request.output {
        Some(path) => {
            let mut staged = railmodal_output::Staged::create(path)?;
            // The file's write calls on a thread of their own, behind the
            // formatting of the next block.
            let (streamed, written) = write_behind(staged.writer(), |behind| {
                let mut writer =
                    CsvWriter { out: WrittenBehind(behind), text: CsvText::default(), clock: None };
                RespondReport::stream(&loaded.model, scenario, computation, &mut writer)
            });
            let summary = match (streamed, written) {
                (Err(StreamError::Report(error)), _) => return Err(loaded.report_failure(error)),
                // The write's own reason, not that the thread stopped.
                (_, Err(error)) | (Err(StreamError::Write(error)), Ok(())) => {
                    return Err(staged.failure(&error).into());
                }
                (Ok(summary), Ok(())) => summary,
            };
            let written = vec![staged.finish()?];
            Ok(Outcome { stderr: summary_unless_quiet(request, &summary), written, ..Outcome::default() })
        }
        None => {
            let mut stdout = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
            let mut writer = CsvWriter { out: Direct(&mut stdout), text: CsvText::default(), clock: None };
            let result = RespondReport::stream(&loaded.model, scenario, computation, &mut writer)
                .map_err(|error| match error {
                    StreamError::Report(error) => Some(loaded.report_failure(error)),
                    StreamError::Write(error) => output::stdout_failure(&error),
                })
                .and_then(|summary| {
                    use std::io::Write as _;
                    stdout.flush().map(|()| summary).map_err(|error| output::stdout_failure(&error))
                });
            match result {
                Ok(summary) => {
                    Ok(Outcome { stderr: summary_unless_quiet(request, &summary), ..Outcome::default() })
                }
                // A closed pipe (`railmodal … | head`) is the reader's
                // choice: the rows it took were whole.
                Err(None) => Ok(Outcome::default()),
                Err(Some(failure)) => Err(failure),
            }
        }
    }
}

/// The grid's compact JSON to `--output` (through its temporary) or to
/// standard output, its columns gathered as the blocks are computed
/// ([`JsonColumns`]): no limit on the record's length.
fn stream_json(
    request: &RespondArgs,
    loaded: &input::LoadedModel,
    scenario: &railmodal_model::Scenario,
    computation: &RespondRequest,
) -> Result<Outcome, Failure> {
    // A long record's columns wait in a scratch file until they are whole.
    let scratch_failure = |directory: &std::path::Path, error: &std::io::Error| Failure::Argument {
        message: format!(
            "cannot keep the JSON's columns in a scratch file in `{}`: {}",
            input::shown(directory),
            input::io_reason(error)
        ),
        help: Some(if request.output.is_some() {
            "free room beside the output (the scratch file grows to the output's size), or write CSV, which needs none"
                .to_owned()
        } else {
            "set TMPDIR to a writable folder with room for the record's text, or write CSV, which needs none"
                .to_owned()
        }),
    };
    let gathered = |directory: &std::path::Path| -> Result<(JsonColumns, RunSummary), Failure> {
        let mut columns = JsonColumns::new(directory, railmodal_output::SPILL_BUDGET);
        let summary =
            RespondReport::stream(&loaded.model, scenario, computation, &mut columns).map_err(|error| {
                match error {
                    StreamError::Report(error) => loaded.report_failure(error),
                    StreamError::Write(error) => scratch_failure(directory, &error),
                }
            })?;
        Ok((columns, summary))
    };
    match &request.output {
        Some(path) => {
            let mut staged = railmodal_output::Staged::create(path)?;
            let (columns, summary) = gathered(&staged.scratch_directory())?;
            columns.finish(&summary, staged.writer()).map_err(|error| staged.failure(&error))?;
            let written = vec![staged.finish()?];
            Ok(Outcome { stderr: summary_unless_quiet(request, &summary), written, ..Outcome::default() })
        }
        None => {
            let (columns, summary) = gathered(&std::env::temp_dir())?;
            let mut stdout = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
            match columns.finish(&summary, &mut stdout).map_err(|error| output::stdout_failure(&error)) {
                Ok(()) => {
                    Ok(Outcome { stderr: summary_unless_quiet(request, &summary), ..Outcome::default() })
                }
                // A closed pipe is the reader's choice.
                Err(None) => Ok(Outcome::default()),
                Err(Some(failure)) => Err(failure),
            }
        }
    }
}

/// The summary for standard error, unless `--quiet`.
fn summary_unless_quiet(request: &RespondArgs, summary: &RunSummary) -> String {
    if request.quiet {
        String::new()
    } else {
        railmodal_output::render::respond_summary(summary, crate::cli::flag)
    }
}

/// Streams the grid's `.npz` into `--output`'s temporary (renamed with
/// the run's other outputs): laid out before the first row, each block's
/// slice of every column written at its place ([`railmodal_output::NpzWriter`]).
fn stream_npz(
    request: &RespondArgs,
    loaded: &input::LoadedModel,
    scenario: &railmodal_model::Scenario,
    computation: &RespondRequest,
    path: &std::path::Path,
) -> Result<Outcome, Failure> {
    let mut staged = railmodal_output::Staged::create(path)?;
    let failure = |error: std::io::Error| railmodal_output::npz_error(path, &error);
    let mut writer = NpzRows { out: Some(staged.writer()), archive: None, channels: Vec::new() };
    let result = RespondReport::stream(&loaded.model, scenario, computation, &mut writer);
    let NpzRows { archive, channels, .. } = writer;
    let summary = result.map_err(|error| match error {
        StreamError::Report(error) => loaded.report_failure(error),
        StreamError::Write(error) => failure(error).into(),
    })?;
    let metadata = npz_metadata(&channels, None, &summary)?;
    let archive = archive.expect("the stream writes its header before it ends");
    archive.finish(&metadata).map_err(failure)?;
    Ok(Outcome {
        stderr: summary_unless_quiet(request, &summary),
        written: vec![staged.finish()?],
        ..Outcome::default()
    })
}

/// The `.npz` of [`archive`], a block of rows at a time.
struct NpzRows<W: std::io::Write + std::io::Seek> {
    /// The destination, until the header lays the archive out in it.
    out: Option<W>,
    archive: Option<railmodal_output::NpzWriter<W>>,
    channels: Vec<Channel>,
}

impl<W: std::io::Write + std::io::Seek> RowWriter for NpzRows<W> {
    type Error = std::io::Error;

    fn header(&mut self, channels: &[Channel], grid: Grid) -> Result<(), std::io::Error> {
        let out = self.out.take().expect("one header");
        let names = std::iter::once("t").chain(channels.iter().map(|channel| channel.name.as_str()));
        self.archive = Some(railmodal_output::NpzWriter::new(out, names, grid.count)?);
        self.channels = channels.to_vec();
        Ok(())
    }

    fn rows(&mut self, _: usize, times: &[f64], values: MatRef<'_, f64>) -> Result<(), std::io::Error> {
        let archive = self.archive.as_mut().expect("rows after the header");
        archive.rows(times.len(), |c| match c {
            0 => times,
            _ => match values.col(c - 1).try_as_col_major() {
                Some(column) => column.as_slice(),
                None => unreachable!("a block's columns are contiguous"),
            },
        })
    }
}

/// The CSV of [`csv`], a block of rows at a time, into `out`.
struct CsvWriter<S> {
    out: S,
    /// One block's text, reused.
    text: CsvText,
    /// The grid's times, from the header.
    clock: Option<GridClock>,
}

/// Where a CSV's blocks go.
trait BlockSink {
    /// `text`'s bytes written (or handed on), `text` left empty.
    fn take(&mut self, text: &mut CsvText) -> std::io::Result<()>;
}

/// Into a writer, there and then.
struct Direct<'a, W>(&'a mut W);

impl<W: std::io::Write> BlockSink for Direct<'_, W> {
    fn take(&mut self, text: &mut CsvText) -> std::io::Result<()> {
        self.0.write_all(text.as_bytes())?;
        text.clear();
        Ok(())
    }
}

/// To the thread of [`write_behind`], the text's bytes themselves (a
/// written buffer comes back in their place).
struct WrittenBehind<'a>(&'a Behind);

impl BlockSink for WrittenBehind<'_> {
    fn take(&mut self, text: &mut CsvText) -> std::io::Result<()> {
        let bytes = text.take_bytes(self.0.buffer());
        // Stopped: the thread's own error is what the caller reports.
        self.0.send(bytes).map_err(|_| std::io::Error::other("the file's writing stopped"))
    }
}

impl<S: BlockSink> RowWriter for CsvWriter<S> {
    type Error = std::io::Error;

    fn header(&mut self, channels: &[Channel], grid: Grid) -> Result<(), std::io::Error> {
        self.clock = Some(GridClock::new(grid.step));
        csv_header(&mut self.text, channels, false);
        self.out.take(&mut self.text)
    }

    fn rows(&mut self, start: usize, times: &[f64], values: MatRef<'_, f64>) -> Result<(), std::io::Error> {
        let clock = self.clock.as_ref().expect("rows after the header");
        debug_assert_eq!(times.len(), values.nrows());
        self.text.rows(values, |text, row| text.grid_time(clock, start + row));
        self.out.take(&mut self.text)
    }
}

/// The response as an `.npz`: `t` and one array per channel, named as the
/// CSV columns; `metadata.json` has the model, the scenario, each
/// channel's unit and measure, the limits of `--at` instants (`at` or
/// `before` per row) and the run's summary.
fn archive(report: &RespondReport) -> Result<Vec<u8>, String> {
    let response = &report.response;
    let metadata = npz_metadata(&response.channels, report.limits.as_deref(), &report.summary)
        .map_err(|failure| failure.render())?;
    let columns = std::iter::once(("t", response.times.as_slice())).chain(
        response.channels.iter().enumerate().map(|(c, channel)| (channel.name.as_str(), response.channel(c))),
    );
    railmodal_output::npz(columns, &metadata)
}

/// The `.npz`'s `metadata.json`: the model, the scenario, each channel's
/// unit and measure, the limits of `--at` instants and the run's summary.
fn npz_metadata(
    channels: &[Channel],
    limits: Option<&[Side]>,
    summary: &RunSummary,
) -> Result<String, Failure> {
    #[derive(serde::Serialize)]
    struct Metadata<'a> {
        channels: Vec<ChannelMetadata<'a>>,
        limit: Option<Vec<&'static str>>,
        model: &'a str,
        scenario: &'a str,
        summary: &'a RunSummary,
    }
    #[derive(serde::Serialize)]
    struct ChannelMetadata<'a> {
        measure: &'static str,
        name: &'a str,
        unit: &'static str,
    }
    let metadata = Metadata {
        channels: channels
            .iter()
            .map(|channel| ChannelMetadata {
                measure: channel.measure.as_str(),
                name: &channel.name,
                unit: channel.unit,
            })
            .collect(),
        limit: limits.map(|limits| limits.iter().map(|&side| limit_name(side)).collect()),
        model: &summary.model,
        scenario: &summary.scenario,
        summary,
    };
    serde_json::to_string(&metadata)
        .map_err(|error| Failure::Argument { message: format!("internal error: {error}"), help: None })
}

/// The contract's CSV: `t`, then one column per channel (with `--at` and a
/// left limit among the instants, a `limit` column after `t`). Times of the
/// grid (`clock`, whose row r is sample r) as the streamed CSV prints them,
/// `--at` times exactly.
fn csv(response: &Response, limits: Option<&[Side]>, clock: Option<&GridClock>) -> Vec<u8> {
    let mut text = CsvText::with_capacity((response.times.len() + 1) * (response.channels.len() + 1) * 22);
    csv_header(&mut text, &response.channels, limits.is_some());
    let times = &response.times;
    text.rows(response.values.as_ref(), |text, row| {
        match clock {
            Some(clock) => text.grid_time(clock, row),
            None => text.number(times[row]),
        }
        if let Some(limits) = limits {
            text.push_byte(b',');
            text.push_str(limit_name(limits[row]));
        }
    });
    text.into_bytes()
}

/// The CSV's header row.
fn csv_header(out: &mut CsvText, channels: &[Channel], with_limits: bool) {
    out.push_byte(b't');
    if with_limits {
        out.push_str(",limit");
    }
    for channel in channels {
        out.push_byte(b',');
        out.push_str(&csv_field(&channel.name));
    }
    out.push_byte(b'\n');
}

/// The response as a text table, laid out as
/// [`railmodal_output::table::Table`] lays one out, but without holding its
/// cells: a first pass finds each column's width, a second writes the rows
/// (a record near [`railmodal_report::MAX_VALUES`] would otherwise hold
/// that many strings, several GB).
fn table(response: &Response, limits: Option<&[Side]>) -> Result<String, Failure> {
    let mut headers = vec!["t [s]".to_owned()];
    if limits.is_some() {
        headers.push("limit".to_owned());
    }
    headers.extend(response.channels.iter().map(|c| format!("{} [{}]", c.name, c.unit)));
    let first_channel = headers.len() - response.channels.len();
    let cell = |row: usize, column: usize| -> String {
        match (column, limits) {
            (0, _) => significant(response.times[row], 6),
            (1, Some(limits)) => limit_name(limits[row]).to_owned(),
            _ => significant(response.values[(row, column - first_channel)], 6),
        }
    };
    let rows = response.times.len();
    let mut widths: Vec<usize> = headers.iter().map(|header| header.chars().count()).collect();
    for row in 0..rows {
        for (column, width) in widths.iter_mut().enumerate() {
            *width = (*width).max(cell(row, column).chars().count());
        }
    }
    // The first column left-aligned, the others right-aligned; each line
    // without trailing blanks.
    let line = |out: &mut String, cells: &mut dyn Iterator<Item = String>| {
        let start = out.len();
        for (column, text) in cells.enumerate() {
            let pad = widths[column] - text.chars().count();
            if column > 0 {
                out.push_str("  ");
                out.extend(std::iter::repeat_n(' ', pad));
                out.push_str(&text);
            } else {
                out.push_str(&text);
                out.extend(std::iter::repeat_n(' ', pad));
            }
        }
        let kept = out[start..].trim_end().len();
        out.truncate(start + kept);
        out.push('\n');
    };
    // The whole text asked for at once (a line of cells, which are ASCII,
    // at most its widths and separators; the headers' line at most that
    // and their own bytes): a table the machine cannot hold is refused
    // here, and the lines never reallocate.
    let line_bytes = widths.iter().map(|width| width + 2).sum::<usize>() + 1;
    let header_bytes = line_bytes + headers.iter().map(String::len).sum::<usize>();
    let total = line_bytes.saturating_mul(rows + 1).saturating_add(header_bytes);
    let mut out = String::new();
    if out.try_reserve_exact(total).is_err() {
        return Err(Failure::Argument {
            message: format!(
                "not enough memory for the text table of {rows} rows × {} columns ({:.0} MB)",
                headers.len(),
                (total as f64 / 1e6).ceil()
            ),
            help: Some("write CSV, NPZ or compact JSON, which stream in bounded memory".to_owned()),
        });
    }
    line(&mut out, &mut headers.iter().cloned());
    line(&mut out, &mut widths.iter().map(|&width| "-".repeat(width)));
    for row in 0..rows {
        line(&mut out, &mut (0..headers.len()).map(|column| cell(row, column)));
    }
    Ok(out)
}

/// What a panel of `measure` in `unit` shows: a rotation is not a
/// displacement. Regression: roll and pitch panels were labelled
/// "displacement [10⁻³ rad]".
fn quantity(measure: Measure, unit: &str) -> &'static str {
    match (measure, unit) {
        (Measure::Displacement, "rad") => "rotation",
        (Measure::Velocity, "rad/s") => "angular velocity",
        (Measure::Acceleration, "rad/s²") => "angular acceleration",
        (measure, _) => measure.as_str(),
    }
}

/// The second model of `--against` over the same scenario, contact and
/// reference, its channels (`--against-channels`, or the first's names) one
/// for one with the first's: its name and its plotted response.
fn against_run(
    request: &RespondArgs,
    path: &std::path::Path,
    first: &Response,
) -> Result<(String, Response), Failure> {
    let loaded = input::model(path)?;
    let scenario = input::scenario(&request.scenario, &loaded.model)?;
    let names: Vec<String> = match &request.against_channels {
        Some(names) => names.clone(),
        None => first.channels.iter().map(|c| c.name.clone()).collect(),
    };
    if names.len() != first.channels.len() {
        return Err(Failure::Argument {
            message: format!(
                "--against-channels names {} channels for the {} drawn of the first model",
                names.len(),
                first.channels.len()
            ),
            help: Some(
                "name one channel of the second model for each of --plot-channels, in order".to_owned(),
            ),
        });
    }
    let computation = RespondRequest {
        outputs: names.clone(),
        contact: request.contact,
        at: None,
        extremes: false,
        absolute: request.absolute,
        wheel_contact: false,
        plot: Some(Some(names)),
    };
    let report = RespondReport::new(&loaded.model, &scenario, &computation)
        .map_err(|error| loaded.report_failure(error))?;
    let plotted = report.plotted.expect("a plot was asked for");
    for (a, b) in first.channels.iter().zip(&plotted.channels) {
        if (a.measure, a.unit) != (b.measure, b.unit) {
            return Err(Failure::Argument {
                message: format!(
                    "--against-channels: `{}` is a {} in {}, and `{}` beside it a {} in {}",
                    b.name,
                    b.measure.as_str(),
                    b.unit,
                    a.name,
                    a.measure.as_str(),
                    a.unit
                ),
                help: Some("pair channels of one measure and unit".to_owned()),
            });
        }
    }
    Ok((loaded.model.name.clone(), plotted))
}

/// One panel per measure and unit, channels against time; with a second
/// model's response (`--against`), each channel beside its counterpart,
/// both named by their model.
fn plot_response(
    response: &Response,
    model: &str,
    scenario: &str,
    against: Option<&(String, Response)>,
) -> Result<String, String> {
    let mut keys: Vec<(Measure, &str)> = Vec::new();
    for channel in &response.channels {
        if !keys.contains(&(channel.measure, channel.unit)) {
            keys.push((channel.measure, channel.unit));
        }
    }
    // With two models the legends name them; the title names the run.
    let title = match against {
        Some(_) => scenario.to_owned(),
        None => format!("{model} over {scenario}"),
    };
    let panels: Vec<plot::LinePanel> = keys
        .iter()
        .enumerate()
        .map(|(index, &(measure, unit))| plot::LinePanel {
            title: if index == 0 {
                format!("{title}: {}", quantity(measure, unit))
            } else {
                quantity(measure, unit).to_owned()
            },
            x: plot::Axis::linear("time t", "s"),
            y: plot::Axis::linear(quantity(measure, unit), unit),
            series: (0..response.channels.len())
                .filter(|&c| response.channels[c].measure == measure && response.channels[c].unit == unit)
                .flat_map(|c| {
                    let first = &response.channels[c].name;
                    match against {
                        None => {
                            vec![plot::Series::line(first, thinned(&response.times, response.channel(c)))]
                        }
                        Some((other, second)) => vec![
                            plot::Series::line(
                                format!("{first} ({model})"),
                                thinned(&response.times, response.channel(c)),
                            ),
                            plot::Series::line(
                                format!("{} ({other})", second.channels[c].name),
                                thinned(&second.times, second.channel(c)),
                            ),
                        ],
                    }
                })
                .collect(),
        })
        .collect();
    plot::line_panels(&panels)
}

/// Every sample, or each bucket's minimum and maximum in time order, with
/// the first and the last sample.
fn thinned(times: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    if values.len() <= PLOT_POINTS {
        return times.iter().copied().zip(values.iter().copied()).collect();
    }
    let buckets = PLOT_POINTS / 2;
    let size = values.len().div_ceil(buckets);
    let mut points = Vec::with_capacity(PLOT_POINTS);
    for start in (0..values.len()).step_by(size) {
        let end = (start + size).min(values.len());
        let (mut low, mut high) = (start, start);
        for i in start..end {
            if values[i] < values[low] {
                low = i;
            }
            if values[i] > values[high] {
                high = i;
            }
        }
        for i in if low <= high { [low, high] } else { [high, low] } {
            points.push((times[i], values[i]));
        }
    }
    // The record's first and last samples always, so that the time axis
    // spans the whole record. Regression: a 5 s record's axis ended at the
    // last bucket's extreme, before 5 s, and its last tick was missing.
    let last = values.len() - 1;
    if points.first().is_some_and(|&(t, _)| t != times[0]) {
        points.insert(0, (times[0], values[0]));
    }
    if points.last().is_some_and(|&(t, _)| t != times[last]) {
        points.push((times[last], values[last]));
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: a thinned record could end before the record did (its
    /// last bucket's extremes earlier than its last sample), so the figure's
    /// time axis stopped short and lost its last tick.
    #[test]
    fn a_thinned_record_spans_the_whole_record_in_time_order() {
        let count = 10 * PLOT_POINTS + 7;
        let times: Vec<f64> = (0..count).map(|s| s as f64 * 1e-3).collect();
        let values: Vec<f64> = times.iter().map(|t| (7.0 * t).sin() * (1.0 + t)).collect();
        let points = thinned(&times, &values);
        assert!(points.len() <= PLOT_POINTS + 2, "{}", points.len());
        assert_eq!(points.first(), Some(&(times[0], values[0])));
        assert_eq!(points.last(), Some(&(times[count - 1], values[count - 1])));
        assert!(points.windows(2).all(|pair| pair[0].0 <= pair[1].0), "in time order");
    }
}
