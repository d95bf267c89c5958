//! `railmodal study STUDY.ron`: one row per configuration of a study,
//! computed on a pool of threads and written in the design's order.

use std::io::{IsTerminal as _, Read as _, Seek, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use railmodal_report::{BoundaryPlan, Cell, Column, ColumnKind, StudyError, StudyPlan};

use crate::cli::{Format, Shard, StudyArgs};
use crate::input::{self, Failure, io_reason};
use crate::output::{self, Outcome};
use crate::plot;
use railmodal_output::number::push_exact;
use railmodal_output::table::csv_field;

/// A progress bar appears when a study has run this long.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

pub(crate) fn run(args: &StudyArgs) -> Result<Outcome, Failure> {
    let (study, study_sources) = input::study(&args.study)?;
    let directory = args.study.parent().map(Path::to_path_buf).unwrap_or_default();
    let loaded = input::model(&directory.join(&study.model))?;
    let (scenario, source) = input::scenario_with_source(&directory.join(&study.scenario), &loaded.model)?;
    let plan =
        StudyPlan::new(study, loaded.model.clone(), scenario, source).map_err(|error| match error {
            StudyError::File(errors) => Failure::InvalidFiles { sources: study_sources.clone(), errors },
            StudyError::Report(error) => loaded.report_failure(error),
            error @ StudyError::Threads(_) => Failure::Argument { message: error.to_string(), help: None },
        })?;
    let rows = match &args.boundary {
        None => Rows::Study(&plan),
        Some(name) => {
            let refuse = |message: String| Failure::Argument {
                message: format!("--boundary {name}: {message}"),
                help: Some("name a factor with at least two grid values".to_owned()),
            };
            if args.plot.is_some() || args.format == Format::Npz {
                return Err(Failure::Argument {
                    message: "--boundary writes its own table, in CSV or JSON lines, and draws none"
                        .to_owned(),
                    help: Some("leave out --plot and --format npz".to_owned()),
                });
            }
            Rows::Boundary(Box::new(BoundaryPlan::new(&plan, name).map_err(refuse)?))
        }
    };
    let count = rows.count();
    let shard = args.shard.unwrap_or(Shard { index: 1, count: 1 });
    let slice = shard_range(count, shard);
    if slice.is_empty() {
        return Err(Failure::Argument {
            message: format!(
                "--shard {}/{} of a study of {count} configurations holds none of them",
                shard.index, shard.count
            ),
            help: Some(format!("split it into at most {count} shards")),
        });
    }
    let jobs = match args.jobs {
        Some(0) => {
            return Err(Failure::Argument {
                message: "--jobs 0 runs nothing".to_owned(),
                help: Some("give at least 1 (the default is the machine's cores)".to_owned()),
            });
        }
        Some(jobs) => jobs,
        None => std::thread::available_parallelism().map_or(1, usize::from),
    };
    if let Some(path) = &args.output {
        railmodal_output::check_destination(path)?;
    }
    let mut drawing = match &args.plot {
        Some(path) => {
            railmodal_output::check_plot_destination(path)?;
            if args.resume {
                return Err(Failure::Argument {
                    message: "--plot with --resume would draw only the rows this run computes".to_owned(),
                    help: Some(
                        "resume without --plot, then draw the whole study in a run of its own".to_owned(),
                    ),
                });
            }
            Some(Drawing::new(&plan, &args.plot_column)?)
        }
        None => None,
    };
    let table = Table { columns: rows.columns(), format: args.format, header: shard.index == 1 };
    let mut sink = match (&args.output, args.resume) {
        (_, _) if args.format == Format::Npz => {
            let Some(path) = &args.output else {
                return Err(Failure::Argument {
                    message: "--format npz writes a binary archive: it needs --output FILE.npz".to_owned(),
                    help: Some(
                        "add --output FILE.npz, or choose --format csv or json for standard output"
                            .to_owned(),
                    ),
                });
            };
            if args.resume {
                return Err(Failure::Argument {
                    message: "--resume continues a CSV or JSON-lines table; an NPZ archive is laid out for all its rows at once".to_owned(),
                    help: Some("run the study into CSV or JSON lines to resume it".to_owned()),
                });
            }
            let staged = OwnedStaged(railmodal_output::Staged::create(path)?);
            let rows = (slice.end - slice.start) as usize;
            let names = plan.columns().iter().map(|column| column.name.as_str());
            let archive = railmodal_output::NpzWriter::new(staged, names, rows)
                .map_err(|error| railmodal_output::npz_error(path, &error))?;
            Sink::Npz(Box::new(StudyNpz::new(archive, plan.columns(), path)))
        }
        (None, _) => Sink::Stdout(std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock())),
        (Some(path), true) if path.exists() => Sink::Resumed(resume(path, &table, slice.clone())?),
        (Some(path), _) => Sink::Staged(railmodal_output::Staged::create(path)?),
    };
    let (next, has_header) = match &sink {
        Sink::Resumed(resumed) => (resumed.next, resumed.has_header),
        _ => (slice.start, false),
    };
    if table.header && table.format == Format::Csv && !has_header {
        let mut text = String::new();
        table.header(&mut text);
        sink.write(text.as_bytes())?;
    }
    let started = Instant::now();
    let interactive = !args.quiet && std::io::stderr().is_terminal();
    let mut bar: Option<indicatif::ProgressBar> = None;
    // An interrupt now finishes the rows in hand and keeps them.
    output::defer_signals();
    let mut stopped_by = None;
    let mut failure = None;
    let mut text = String::new();
    let mut done = next;
    rows.rows(next..slice.end, jobs, |first, rows| {
        text.clear();
        for row in &rows {
            if let Some(drawing) = &mut drawing {
                drawing.add(row);
            }
        }
        let written = match &mut sink {
            Sink::Npz(npz) => npz.rows(&rows).map(|()| true),
            sink => {
                for row in &rows {
                    table.row(&mut text, row);
                }
                sink.write(text.as_bytes())
            }
        };
        match written {
            Ok(true) => {}
            // A closed pipe: the reader has what it wanted.
            Ok(false) => return ControlFlow::Break(()),
            Err(error) => {
                failure = Some(error);
                return ControlFlow::Break(());
            }
        }
        done = first + rows.len() as u64;
        if interactive {
            if bar.is_none() && started.elapsed() > PROGRESS_AFTER {
                let style = indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} runs, {per_sec}, {eta} left",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
                bar = Some(indicatif::ProgressBar::new(slice.end - slice.start).with_style(style));
            }
            if let Some(bar) = &bar {
                bar.set_position(done - slice.start);
            }
        }
        match output::stop_requested() {
            Some(signal) => {
                stopped_by = Some(signal);
                ControlFlow::Break(())
            }
            None => ControlFlow::Continue(()),
        }
    })
    .map_err(|error| Failure::Argument { message: error.to_string(), help: None })?;
    if let Some(failure) = failure {
        return Err(failure);
    }
    let next = done;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let mut outcome = Outcome::default();
    if let (Some(drawing), Some(path)) = (drawing, &args.plot) {
        outcome.files.push((path.clone(), drawing.svg(&plan, &loaded.model)?.into_bytes()));
    }
    match sink {
        Sink::Stdout(mut stdout) => {
            if let Err(error) = stdout.flush()
                && let Some(failure) = output::stdout_failure(&error)
            {
                return Err(failure);
            }
        }
        Sink::Staged(staged) => outcome.written.push(staged.finish()?),
        Sink::Resumed(resumed) => resumed.finish()?,
        Sink::Npz(npz) => {
            let metadata = npz_metadata(&plan, [shard.index, shard.count], next - slice.start);
            outcome.written.push(npz.finish(&metadata)?.finish()?);
        }
    }
    if let Some(signal) = stopped_by {
        let done = next - slice.start;
        let total = slice.end - slice.start;
        outcome.interrupted = true;
        outcome.stderr = match &args.output {
            Some(path) if args.format == Format::Npz => format!(
                "railmodal: stopped by {signal} after {done} of {total} configurations; `{}` holds their rows \
                 (the rest NaN; `rows_computed` in its metadata), and an archive cannot be resumed: \
                 run into CSV or JSON lines for --resume\n",
                input::shown(path)
            ),
            Some(path) => format!(
                "railmodal: stopped by {signal} after {done} of {total} configurations; `{}` holds their rows, \
                 and `--resume` computes the rest\n",
                input::shown(path)
            ),
            None => format!("railmodal: stopped by {signal} after {done} of {total} configurations\n"),
        };
    }
    Ok(outcome)
}

/// What the table's rows are: the study's configurations, or a boundary
/// per configuration of the other factors.
enum Rows<'a> {
    Study(&'a StudyPlan),
    Boundary(Box<BoundaryPlan<'a>>),
}

impl Rows<'_> {
    fn count(&self) -> u64 {
        match self {
            Rows::Study(plan) => plan.count(),
            Rows::Boundary(boundary) => boundary.count(),
        }
    }

    fn columns(&self) -> &[Column] {
        match self {
            Rows::Study(plan) => plan.columns(),
            Rows::Boundary(boundary) => boundary.columns(),
        }
    }

    fn rows(
        &self,
        range: std::ops::Range<u64>,
        jobs: usize,
        each: impl FnMut(u64, Vec<Vec<Cell>>) -> ControlFlow<()>,
    ) -> Result<(), StudyError> {
        match self {
            Rows::Study(plan) => plan.rows(range, jobs, each),
            Rows::Boundary(boundary) => boundary.rows(range, jobs, each),
        }
    }
}

/// Slice K of N equal slices of `count` configurations.
fn shard_range(count: u64, shard: Shard) -> std::ops::Range<u64> {
    let at = |k: usize| (u128::from(count) * k as u128 / shard.count as u128) as u64;
    at(shard.index - 1)..at(shard.index)
}

/// How rows become text.
struct Table<'a> {
    columns: &'a [Column],
    format: Format,
    /// Whether this output starts with the CSV header (the first shard's).
    header: bool,
}

impl Table<'_> {
    fn header(&self, out: &mut String) {
        for (index, column) in self.columns.iter().enumerate() {
            if index > 0 {
                out.push(',');
            }
            out.push_str(&csv_field(&column.name));
        }
        out.push('\n');
    }

    fn row(&self, out: &mut String, row: &[Cell]) {
        match self.format {
            Format::Npz => unreachable!("an archive takes cells, not text"),
            format @ (Format::Text | Format::Markdown | Format::Latex) => {
                unreachable!("study does not offer {format}")
            }
            Format::Csv => {
                for (index, cell) in row.iter().enumerate() {
                    if index > 0 {
                        out.push(',');
                    }
                    match cell {
                        Cell::Integer(value) => out.push_str(&value.to_string()),
                        Cell::Number(value) if value.is_finite() => push_exact(out, *value),
                        Cell::Number(_) | Cell::Empty => {}
                        Cell::Text(text) => out.push_str(&csv_field(text)),
                        Cell::Flag(flag) => out.push_str(if *flag { "true" } else { "false" }),
                    }
                }
            }
            Format::Json => {
                out.push('{');
                for (index, (cell, column)) in row.iter().zip(self.columns).enumerate() {
                    if index > 0 {
                        out.push(',');
                    }
                    out.push_str(&json_string(&column.name));
                    out.push(':');
                    match cell {
                        Cell::Integer(value) => out.push_str(&value.to_string()),
                        Cell::Number(value) if value.is_finite() => push_exact(out, *value),
                        Cell::Number(_) | Cell::Empty => out.push_str("null"),
                        Cell::Text(text) => out.push_str(&json_string(text)),
                        Cell::Flag(flag) => out.push_str(if *flag { "true" } else { "false" }),
                    }
                }
                out.push('}');
            }
        }
        out.push('\n');
    }
}

fn json_string(text: &str) -> String {
    serde_json::to_string(text).unwrap_or_else(|_| unreachable!("a string serialises"))
}

/// Where the rows go.
enum Sink {
    Stdout(std::io::BufWriter<std::io::StdoutLock<'static>>),
    Staged(railmodal_output::Staged),
    Resumed(Resumed),
    Npz(Box<StudyNpz>),
}

/// A staged output owned by the archive written into it.
struct OwnedStaged(railmodal_output::Staged);

impl Write for OwnedStaged {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.0.writer().write(bytes)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.0.writer().flush()
    }
}

impl Seek for OwnedStaged {
    fn seek(&mut self, position: std::io::SeekFrom) -> std::io::Result<u64> {
        self.0.writer().seek(position)
    }
}

/// A study's `.npz`: one float64 array per column — integers as they are,
/// a flag 1 or 0, a text column as codes into its categories (listed in
/// `metadata.json`), NaN where the CSV cell is empty — laid out for the
/// slice's rows and written a block at a time.
struct StudyNpz {
    archive: railmodal_output::NpzWriter<OwnedStaged>,
    path: PathBuf,
    kinds: Vec<ColumnKind>,
    /// This block's values, a column each.
    block: Vec<Vec<f64>>,
    /// Each text column's distinct values, in order of first appearance.
    categories: Vec<Vec<String>>,
    rows: usize,
    written: usize,
}

impl StudyNpz {
    const BLOCK: usize = 1024;

    fn new(archive: railmodal_output::NpzWriter<OwnedStaged>, columns: &[Column], path: &Path) -> Self {
        let rows = archive.rows_laid_out();
        StudyNpz {
            archive,
            path: path.to_owned(),
            kinds: columns.iter().map(|column| column.kind).collect(),
            block: vec![Vec::with_capacity(Self::BLOCK); columns.len()],
            categories: vec![Vec::new(); columns.len()],
            rows,
            written: 0,
        }
    }

    fn rows(&mut self, rows: &[Vec<Cell>]) -> Result<(), Failure> {
        for row in rows {
            for (c, cell) in row.iter().enumerate() {
                let value = match cell {
                    Cell::Integer(value) => *value as f64,
                    Cell::Number(value) => *value,
                    Cell::Flag(flag) => f64::from(u8::from(*flag)),
                    Cell::Text(text) => {
                        let categories = &mut self.categories[c];
                        let code = categories.iter().position(|known| known == text).unwrap_or_else(|| {
                            categories.push(text.clone());
                            categories.len() - 1
                        });
                        code as f64
                    }
                    Cell::Empty => f64::NAN,
                };
                self.block[c].push(value);
            }
            if self.block[0].len() == Self::BLOCK {
                self.flush()?;
            }
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), Failure> {
        let count = self.block[0].len();
        if count > 0 {
            let block = &self.block;
            self.archive
                .rows(count, |c| &block[c])
                .map_err(|error| railmodal_output::npz_error(&self.path, &error))?;
            self.written += count;
            self.block.iter_mut().for_each(Vec::clear);
        }
        Ok(())
    }

    /// The rows not computed (an interrupted run's) as NaN, then the
    /// metadata; the staged file.
    fn finish(
        mut self,
        metadata: &impl Fn(&[Vec<String>], &[ColumnKind]) -> String,
    ) -> Result<railmodal_output::Staged, Failure> {
        self.flush()?;
        while self.written < self.rows {
            let count = (self.rows - self.written).min(Self::BLOCK);
            self.block.iter_mut().for_each(|column| column.resize(count, f64::NAN));
            self.flush()?;
        }
        let text = metadata(&self.categories, &self.kinds);
        let staged =
            self.archive.finish(&text).map_err(|error| railmodal_output::npz_error(&self.path, &error))?;
        Ok(staged.0)
    }
}

/// The `metadata.json` of a study's archive.
fn npz_metadata(
    plan: &StudyPlan,
    shard: [usize; 2],
    computed: u64,
) -> impl Fn(&[Vec<String>], &[ColumnKind]) -> String + '_ {
    move |categories, kinds| {
        let columns: Vec<serde_json::Value> = plan
            .columns()
            .iter()
            .zip(kinds)
            .zip(categories)
            .map(|((column, kind), categories)| {
                let kind = match kind {
                    ColumnKind::Integer => "integer",
                    ColumnKind::Number => "number",
                    ColumnKind::Text => "text",
                    ColumnKind::Flag => "flag",
                };
                let mut entry = serde_json::json!({ "name": column.name, "kind": kind, "unit": column.unit });
                if kind == "text" {
                    entry["categories"] = serde_json::json!(categories);
                }
                entry
            })
            .collect();
        serde_json::json!({
            "columns": columns,
            "rows_computed": computed,
            "shard": shard,
            "study": plan.study().name,
        })
        .to_string()
    }
}

impl Sink {
    /// Writes `bytes`; `false` if standard output's reader has gone.
    fn write(&mut self, bytes: &[u8]) -> Result<bool, Failure> {
        match self {
            Sink::Stdout(stdout) => match stdout.write_all(bytes) {
                Ok(()) => Ok(true),
                Err(error) => output::stdout_failure(&error).map_or(Ok(false), Err),
            },
            Sink::Staged(staged) => Ok(staged.write_all(bytes).map(|()| true)?),
            Sink::Resumed(resumed) => resumed.write(bytes).map(|()| true),
            Sink::Npz(_) => unreachable!("an archive takes rows, not text"),
        }
    }
}

/// An interrupted table, continued in place.
struct Resumed {
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    /// The first configuration not in the file.
    next: u64,
    /// Whether the file has its header already.
    has_header: bool,
}

impl Resumed {
    fn write(&mut self, bytes: &[u8]) -> Result<(), Failure> {
        self.file.write_all(bytes).map_err(|error| self.failure(&error))
    }

    fn finish(mut self) -> Result<(), Failure> {
        self.file.flush().and_then(|()| self.file.get_ref().sync_all()).map_err(|error| self.failure(&error))
    }

    fn failure(&self, error: &std::io::Error) -> Failure {
        Failure::Write { path: self.path.clone(), reason: io_reason(error) }
    }
}

/// Opens the table an interrupted run left at `path` to continue it: its
/// header (if this output has one) must be this study's, and its rows the
/// slice's first configurations in order; a last row cut short is dropped.
fn resume(path: &Path, table: &Table<'_>, slice: std::ops::Range<u64>) -> Result<Resumed, Failure> {
    let failure = |reason: String| Failure::Argument {
        message: format!("--resume: `{}` {reason}", input::shown(path)),
        help: Some(
            "resume the same study with the same --format and --shard, or leave out --resume to start again"
                .to_owned(),
        ),
    };
    let write_failure =
        |error: std::io::Error| Failure::Write { path: path.to_owned(), reason: io_reason(&error) };
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(|error| Failure::Read { path: path.to_owned(), error })?;
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).map_err(|error| Failure::Read { path: path.to_owned(), error })?;
    let mut records = whole_records(&bytes, table.format).into_iter();
    let (mut kept, mut has_header) = (0, false);
    if table.header && table.format == Format::Csv {
        let mut expected = String::new();
        table.header(&mut expected);
        match records.next() {
            Some(range) if bytes[range.clone()] == *expected.as_bytes() => {
                (kept, has_header) = (range.end, true)
            }
            Some(_) => {
                return Err(failure(
                    "has another study's header (other factors, wheels or limits)".to_owned(),
                ));
            }
            // Nothing, or a header cut short: it is written again.
            None => {}
        }
    }
    let mut next = slice.start;
    for range in records {
        let text = String::from_utf8_lossy(&bytes[range.clone()]);
        let run = match table.format {
            Format::Csv => text.split(',').next().and_then(|field| field.trim().parse::<u64>().ok()),
            Format::Npz => unreachable!("an archive is not resumed"),
            format @ (Format::Text | Format::Markdown | Format::Latex) => {
                unreachable!("study does not offer {format}")
            }
            Format::Json => serde_json::from_str::<serde_json::Value>(&text)
                .ok()
                .and_then(|row| row.get("run").and_then(serde_json::Value::as_u64)),
        };
        if run != Some(next) || next >= slice.end {
            return Err(failure(format!(
                "is not this study's table: where run {next} should be, it has `{}`",
                text.trim_end().chars().take(60).collect::<String>()
            )));
        }
        next += 1;
        kept = range.end;
    }
    file.set_len(kept as u64).and_then(|()| file.seek(std::io::SeekFrom::End(0))).map_err(write_failure)?;
    Ok(Resumed {
        path: path.to_owned(),
        file: std::io::BufWriter::with_capacity(1 << 16, file),
        next,
        has_header,
    })
}

/// The byte ranges of `bytes`' whole records, each with its line break:
/// CSV records may hold line breaks inside quotes; JSON lines never do.
fn whole_records(bytes: &[u8], format: Format) -> Vec<std::ops::Range<usize>> {
    let mut records = Vec::new();
    let (mut start, mut quoted) = (0, false);
    for (index, &byte) in bytes.iter().enumerate() {
        match byte {
            b'"' if format == Format::Csv => quoted = !quoted,
            b'\n' if !quoted => {
                records.push(start..index + 1);
                start = index + 1;
            }
            _ => {}
        }
    }
    records
}

/// The rows `--plot` draws: each configuration's index, factor values,
/// the drawn column's value and its `critical_scale`.
struct Drawing {
    factors: usize,
    column: usize,
    critical: usize,
    points: Vec<(usize, Vec<f64>, f64, f64)>,
}

/// The most rows `--plot` holds (three doubles and the factors each).
const MAX_DRAWN_ROWS: u64 = 10_000_000;

impl Drawing {
    fn new(plan: &StudyPlan, name: &str) -> Result<Self, Failure> {
        let study = plan.study();
        let factors = study.factors.len();
        let refuse = |message: String, help: &str| Failure::Argument { message, help: Some(help.to_owned()) };
        if factors > 2 {
            return Err(refuse(
                format!("--plot draws a study of one or two factors; this one has {factors}"),
                "make a study of the one or two factors to draw",
            ));
        }
        if factors == 2 && study.design != railmodal_model::Design::Grid {
            return Err(refuse(
                "--plot draws a map of two factors on a grid; this study draws them at random".to_owned(),
                "use `design: Grid` for a map",
            ));
        }
        if plan.count() > MAX_DRAWN_ROWS {
            return Err(refuse(
                format!("--plot holds every row: {} is more than {MAX_DRAWN_ROWS}", plan.count()),
                "draw a smaller study",
            ));
        }
        let columns = plan.columns();
        let column = columns.iter().position(|c| c.name == name).ok_or_else(|| {
            refuse(
                format!("--plot-column `{name}` is not a column of this study"),
                "name a numeric column, such as critical_scale, worst_unloading or <wheel>:min_force",
            )
        })?;
        if !matches!(columns[column].kind, ColumnKind::Number | ColumnKind::Integer) {
            return Err(refuse(
                format!("--plot-column `{name}` holds text, which a plot cannot draw"),
                "name a numeric column, such as critical_scale or worst_unloading",
            ));
        }
        let critical = columns.iter().position(|c| c.name == "critical_scale").expect("every study has it");
        Ok(Drawing { factors, column, critical, points: Vec::new() })
    }

    fn add(&mut self, row: &[Cell]) {
        let number = |cell: &Cell| match cell {
            Cell::Number(value) => *value,
            Cell::Integer(value) => *value as f64,
            _ => f64::NAN,
        };
        let run = match row[0] {
            Cell::Integer(run) => run as usize,
            _ => unreachable!("a row starts with its index"),
        };
        let values = row[1..=self.factors].iter().map(number).collect();
        self.points.push((run, values, number(&row[self.column]), number(&row[self.critical])));
    }

    fn svg(&self, plan: &StudyPlan, model: &railmodal_model::Model) -> Result<String, Failure> {
        let study = plan.study();
        let column = &plan.columns()[self.column];
        let axis_of = |index: usize| {
            let factor = &study.factors[index];
            let base = if model.parameter(&factor.name).is_some() {
                plot::parameter_axis(model, &factor.name)
            } else {
                plot::Axis::linear(format!("value of {}", factor.name), "")
            };
            let log = matches!(factor.values, railmodal_model::Values::Log { .. });
            plot::Axis::new(base.quantity.clone(), base.unit.clone(), log)
        };
        let value_axis = plot::Axis::linear(column.name.clone(), column.unit);
        let failure = |message: String| Failure::Argument { message, help: None };
        if study.factors.len() == 1 {
            let mut points: Vec<(f64, f64)> =
                self.points.iter().map(|(_, x, value, _)| (x[0], *value)).collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut series = vec![plot::Series::line(column.name.clone(), points)];
            if column.name == "critical_scale"
                && let (Some(first), Some(last)) = (self.points.first(), self.points.last())
            {
                let (low, high) = (first.1[0].min(last.1[0]), first.1[0].max(last.1[0]));
                series.push(plot::Series::reference(
                    "the track as given (scale 1)",
                    vec![(low, 1.0), (high, 1.0)],
                ));
            }
            let panel = plot::LinePanel { title: study.name.clone(), x: axis_of(0), y: value_axis, series };
            return plot::line_panels(&[panel]).map_err(failure);
        }
        let count = |index: usize| study.factors[index].values.count().expect("a grid") as usize;
        let (nx, ny) = (count(0), count(1));
        let mut values = vec![vec![f64::NAN; ny]; nx];
        let mut critical = vec![vec![f64::NAN; ny]; nx];
        for &(run, _, value, scale) in &self.points {
            let (i, j) = (run / ny, run % ny);
            values[i][j] = value;
            critical[i][j] = scale;
        }
        let grid = |index: usize, n: usize| -> Vec<f64> {
            (0..n as u64).map(|k| study.factors[index].values.value(k)).collect()
        };
        let (mut xs, mut ys) = (grid(0, nx), grid(1, ny));
        // Ascending coordinates: a descending factor's rows turned round.
        if xs.first() > xs.last() {
            xs.reverse();
            values.reverse();
            critical.reverse();
        }
        if ys.first() > ys.last() {
            ys.reverse();
            values.iter_mut().chain(critical.iter_mut()).for_each(|column| column.reverse());
        }
        let contour = plot::contour(&xs, &ys, &critical, 1.0);
        let panel = plot::MapPanel {
            title: study.name.clone(),
            x: axis_of(0),
            y: axis_of(1),
            value: value_axis,
            xs,
            ys,
            values,
            contour,
            contour_name: "critical_scale = 1".to_owned(),
        };
        plot::map_panel(&panel).map_err(failure)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_the_configurations_once_in_order() {
        for count in [1u64, 7, 100, 101] {
            for n in 1..=9 {
                let mut covered = Vec::new();
                for k in 1..=n {
                    covered.extend(shard_range(count, Shard { index: k, count: n }));
                }
                assert_eq!(covered, (0..count).collect::<Vec<_>>(), "{count} in {n}");
            }
        }
    }

    #[test]
    fn a_record_ends_at_a_line_break_outside_quotes() {
        let text = b"run,status\n0,\"two\nlines\"\n1,ok\n2,o";
        assert_eq!(whole_records(text, Format::Csv), [0..11, 11..25, 25..30]);
        assert_eq!(whole_records(b"{\"a\":\"\\\"\"}\n{", Format::Json), vec![(0..11)]);
    }
}
