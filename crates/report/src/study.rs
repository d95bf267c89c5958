//! What `study` reports: one row per configuration of a [`Study`] — the
//! factors' values, each wheel's smallest force, unloading and flights,
//! each sensor's extremes, and the scale of the track at which the first
//! wheel lifts — computed one configuration at a time, in any order and on
//! any thread, each row the same whatever else is computed.

use std::collections::{BTreeMap, HashMap};
use std::ops::ControlFlow;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError, mpsc};

use railmodal_duhamel::SmallestForce;
use railmodal_model::{Model, ModelErrors, Sampler, Scenario, Study, StudyContact, Target};
use railmodal_response::{ContactMode, Measure, Subject};

use crate::respond::{PreparedModel, RespondReport, RespondRequest, RunSummary, run_channels};
use crate::{ReportError, usable};

/// What a column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    /// A count or an index (`run`, `flights`).
    Integer,
    /// A real number in the column's unit.
    Number,
    /// Text (`status`, a wheel's name).
    Text,
    /// `true` or `false` (a limit met).
    Flag,
}

/// A column of a study's table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// Its header.
    pub name: String,
    /// What it holds.
    pub kind: ColumnKind,
    /// Its SI unit (empty for none).
    pub unit: &'static str,
}

/// One value of a row.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A count or index.
    Integer(u64),
    /// A real number.
    Number(f64),
    /// Text.
    Text(String),
    /// A limit met (`true`) or not.
    Flag(bool),
    /// No value: none exists (no lift-off, no rise), or the configuration
    /// failed.
    Empty,
}

/// What a configuration's run is judged by, in the table's terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CriticalCause {
    /// A wheel's force in the linear model falls to zero at this scale.
    Unloading,
    /// A drop of the rail under a damped rail link: its massless wheel
    /// leaves the rail at any height (the linear model pulls it down with
    /// an impulse), so the scale is 0.
    DampedDrop,
}

impl CriticalCause {
    /// The word in the `critical_cause` column.
    pub fn as_str(self) -> &'static str {
        match self {
            CriticalCause::Unloading => "unloading",
            CriticalCause::DampedDrop => "damped-drop",
        }
    }
}

/// The smallest common scale of every track height at which a wheel lifts.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalScale {
    /// The scale (0 for a [`CriticalCause::DampedDrop`]).
    pub scale: f64,
    /// The rail link whose wheel lifts first.
    pub wheel: String,
    /// When, s.
    pub time: f64,
    /// Why.
    pub cause: CriticalCause,
}

/// The first wheel to lift as the track's heights are scaled up, from the
/// linear model's contact (`linear`, one per rail link) of a run at scale 1:
/// before any lift-off the response is linear in the heights, so wheel j
/// lifts at the scale Q₀ⱼ / (Q₀ⱼ − min Fⱼ), where its smallest force min Fⱼ
/// (exact over continuous time) is below Q₀ⱼ. A drop of the rail under a
/// damped link comes first (scale 0) — after t = 0: a jump at t = 0 is in
/// the static start the run begins from. Ties go to the earlier instant,
/// then the first wheel. `None` if no wheel is ever unloaded.
pub fn critical_scale(model: &Model, scenario: &Scenario, linear: &[SmallestForce]) -> Option<CriticalScale> {
    let rail_links = model.rail_links();
    let signals = scenario.record_signals(model);
    let mut best: Option<CriticalScale> = None;
    let mut offer = |candidate: CriticalScale| {
        let better =
            best.as_ref().is_none_or(|best| (candidate.scale, candidate.time) < (best.scale, best.time));
        if better {
            best = Some(candidate);
        }
    };
    for (column, &link) in rail_links.iter().enumerate() {
        let link_name = &model.links[link].name;
        if model.links[link].damping.value > 0.0
            && let Some(knot) = signals[column]
                .knots()
                .iter()
                .find(|k| k.at > 0.0 && k.at <= scenario.duration && k.jump() < 0.0)
        {
            offer(CriticalScale {
                scale: 0.0,
                wheel: link_name.clone(),
                time: knot.at,
                cause: CriticalCause::DampedDrop,
            });
        }
        let Some(wheel) = linear.iter().find(|wheel| wheel.link == link) else { continue };
        let unloading = wheel.static_force - wheel.minimum_force;
        if wheel.static_force > 0.0 && unloading > 0.0 {
            offer(CriticalScale {
                scale: wheel.static_force / unloading,
                wheel: link_name.clone(),
                time: wheel.time_of_minimum,
                cause: CriticalCause::Unloading,
            });
        }
    }
    best
}

/// A study ready to run: its model and scenario read, its factors matched
/// to their parameters, its columns laid out.
#[derive(Debug)]
pub struct StudyPlan {
    study: Study,
    model: Model,
    scenario: Scenario,
    scenario_file: String,
    scenario_text: String,
    /// Every `ProfileFile` of the scenario, by its path as written: a
    /// configuration's scenario is parsed again from these.
    profiles: HashMap<String, (String, Arc<String>)>,
    targets: Vec<Target>,
    rail_links: Vec<String>,
    sensors: Vec<(String, String, String)>,
    columns: Vec<Column>,
    /// The models of the configurations run last, by the bits of their
    /// model factors' values, most recent last ([`PREPARED_MODELS`]).
    prepared: Mutex<Vec<(Vec<u64>, Arc<PreparedModel>)>>,
}

/// The prepared models a study keeps: configurations that share their
/// model (a grid whose scenario factors vary fastest, or a study of
/// scenario factors alone) find it made, on whichever thread they run.
const PREPARED_MODELS: usize = 4;

/// The scenario file a study reads its configurations from.
#[derive(Clone, Debug)]
pub struct ScenarioSource {
    /// Its name, for messages.
    pub file: String,
    /// Its text.
    pub text: String,
    /// Each `ProfileFile` it reads.
    pub profiles: Vec<crate::LinkedFile>,
}

impl StudyPlan {
    /// A study over `model` and the scenario `source` parsed as `scenario`
    /// (for `model`). A factor that names neither file's parameter is an
    /// error located in the study file.
    pub fn new(
        study: Study,
        model: Model,
        scenario: Scenario,
        source: ScenarioSource,
    ) -> Result<Self, StudyError> {
        let targets = study.targets(&model, &scenario).map_err(StudyError::File)?;
        let system = railmodal_assembly::System::new(&model);
        usable(&model, &system).map_err(StudyError::Report)?;
        let contact = contact_mode(study.contact);
        let all = run_channels(&model, contact).map_err(StudyError::Report)?;
        let sensors: Vec<(String, String, String)> = (0..model.sensors.len())
            .map(|index| {
                let of = |measure| {
                    all.iter()
                        .find(|c| c.subject == Subject::Sensor(index) && c.measure == measure)
                        .map(|c| c.name.clone())
                        .expect("every sensor has its displacement and acceleration")
                };
                (model.sensors[index].name.clone(), of(Measure::Displacement), of(Measure::Acceleration))
            })
            .collect();
        let rail_links: Vec<String> =
            model.rail_links().iter().map(|&l| model.links[l].name.clone()).collect();
        let columns = layout(&study, &model, &rail_links, &sensors);
        Ok(StudyPlan {
            study,
            model,
            scenario,
            scenario_file: source.file,
            scenario_text: source.text,
            profiles: source
                .profiles
                .into_iter()
                .map(|file| (file.written, (file.name, file.text)))
                .collect(),
            targets,
            rail_links,
            sensors,
            columns,
            prepared: Mutex::new(Vec::new()),
        })
    }

    /// The study.
    pub fn study(&self) -> &Study {
        &self.study
    }

    /// The table's columns, in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The number of configurations (rows).
    pub fn count(&self) -> u64 {
        self.study.count()
    }

    /// The row of configuration `index`, its factors' values drawn by
    /// `sampler` (this study's). A configuration that cannot be run (a
    /// value that makes the model non-physical, a wheel in tension at the
    /// start) is a row with its reason in `status` and no results.
    pub fn row(&self, sampler: &Sampler<'_>, index: u64) -> Vec<Cell> {
        let values = sampler.values(index);
        let mut row = Vec::with_capacity(self.columns.len());
        row.push(Cell::Integer(index));
        row.extend(values.iter().map(|&value| Cell::Number(value)));
        match self.results(&values) {
            Ok(results) => {
                row.push(Cell::Text("ok".to_owned()));
                row.extend(results);
            }
            Err(reason) => {
                row.push(Cell::Text(reason));
                row.resize(self.columns.len(), Cell::Empty);
            }
        }
        debug_assert_eq!(row.len(), self.columns.len());
        row
    }

    /// The rows of configurations `range`, computed `jobs` at a time on a
    /// pool of that many threads and handed to `each` in order, a few per
    /// job at a time (the first's index and the rows), until `each`
    /// breaks. Memory holds only the rows in hand; the rows are the same
    /// for every `jobs`.
    pub fn rows(
        &self,
        range: std::ops::Range<u64>,
        jobs: usize,
        each: impl FnMut(u64, Vec<Vec<Cell>>) -> ControlFlow<()>,
    ) -> Result<(), StudyError> {
        assert!(range.end <= self.count(), "rows {range:?} of {}", self.count());
        let sampler = self.study.sampler();
        on_pool(range, jobs, |index| self.row(&sampler, index), each)
    }

    /// The model and scenario of a configuration whose factors take
    /// `values`, or why it cannot be run.
    fn configure(&self, values: &[f64]) -> Result<(Model, Option<Scenario>), String> {
        let mut model = self.model.clone();
        let mut scenario_values = Vec::new();
        for ((factor, target), &value) in self.study.factors.iter().zip(&self.targets).zip(values) {
            if target.model {
                model
                    .set_parameter(&factor.name, value)
                    .map_err(|problem| format!("{} = {value}: {problem}", factor.name))?;
            }
            if target.scenario {
                scenario_values.push((factor.name.as_str(), value));
            }
        }
        if scenario_values.is_empty() {
            return Ok((model, None));
        }
        let text = railmodal_model::with_parameter_values(&self.scenario_text, &scenario_values)
            .expect("a scenario factor is a key of the scenario's parameters");
        let mut read = |path: &str| {
            self.profiles.get(path).cloned().ok_or_else(|| format!("`{path}` was not read with the study"))
        };
        let scenario = Scenario::from_ron_reading(&self.scenario_file, &text, &model, &mut read)
            .map_err(|errors| first_problem(&errors))?
            .0;
        Ok((model, Some(scenario)))
    }

    /// Everything after `status`, or why the configuration cannot be run.
    fn results(&self, values: &[f64]) -> Result<Vec<Cell>, String> {
        let (model, changed) = self.configure(values)?;
        let scenario = changed.as_ref().unwrap_or(&self.scenario);
        // Without sensors no channel needs extremes, but a run needs a
        // channel: the forces (the wheels' are among them) stand in.
        let outputs = if self.sensors.is_empty() {
            vec!["force".to_owned()]
        } else {
            self.sensors.iter().flat_map(|(_, d, a)| [d.clone(), a.clone()]).collect()
        };
        let request = RespondRequest {
            outputs,
            contact: contact_mode(self.study.contact),
            at: None,
            extremes: !self.sensors.is_empty(),
            absolute: false,
            wheel_contact: true,
            plot: None,
        };
        let prepared = self.prepared(&model, values).map_err(|error| error.to_string())?;
        let (summary, linear) =
            RespondReport::summary_and_linear_contact_in(&model, &prepared, scenario, &request)
                .map_err(|error| error.to_string())?;
        Ok(self.cells(&model, scenario, &summary, &linear))
    }

    /// The prepared model of the configuration whose factors take `values`
    /// (`model` is its model): kept from an earlier configuration with the
    /// same model factors, else made (outside the lock: two threads may
    /// make the same, to the same bits) and kept in place of the least
    /// recently used.
    fn prepared(&self, model: &Model, values: &[f64]) -> Result<Arc<PreparedModel>, ReportError> {
        let key: Vec<u64> = self
            .targets
            .iter()
            .zip(values)
            .filter(|(target, _)| target.model)
            .map(|(_, v)| v.to_bits())
            .collect();
        let lock = || self.prepared.lock().unwrap_or_else(PoisonError::into_inner);
        {
            let mut kept = lock();
            if let Some(position) = kept.iter().position(|(known, _)| *known == key) {
                let entry = kept.remove(position);
                let prepared = Arc::clone(&entry.1);
                kept.push(entry);
                return Ok(prepared);
            }
        }
        let prepared = Arc::new(PreparedModel::new(model)?);
        let mut kept = lock();
        if !kept.iter().any(|(known, _)| *known == key) {
            if kept.len() == PREPARED_MODELS {
                kept.remove(0);
            }
            kept.push((key, Arc::clone(&prepared)));
        }
        Ok(prepared)
    }

    /// The lift-off threshold of the configuration whose factors take
    /// `values`, from its linear run alone (no one-sided run, no extremes).
    pub fn critical(&self, values: &[f64]) -> Result<Option<CriticalScale>, String> {
        let (model, changed) = self.configure(values)?;
        let scenario = changed.as_ref().unwrap_or(&self.scenario);
        let request = RespondRequest {
            outputs: vec!["force".to_owned()],
            contact: ContactMode::Linear,
            at: None,
            extremes: false,
            absolute: false,
            wheel_contact: true,
            plot: None,
        };
        let prepared = self.prepared(&model, values).map_err(|error| error.to_string())?;
        let linear = RespondReport::linear_smallest_forces_in(&model, &prepared, scenario, &request)
            .map_err(|error| error.to_string())?;
        Ok(critical_scale(&model, scenario, &linear))
    }

    fn cells(
        &self,
        model: &Model,
        scenario: &Scenario,
        summary: &RunSummary,
        linear: &[SmallestForce],
    ) -> Vec<Cell> {
        let number = |value: Option<f64>| value.map_or(Cell::Empty, Cell::Number);
        let mut cells = Vec::new();
        let one_sided = self.study.contact == StudyContact::OneSided;
        let mut worst: Option<(f64, &str)> = None;
        let mut largest_rise: f64 = 0.0;
        for name in &self.rail_links {
            let wheel = summary.wheels.iter().find(|w| &w.link == name).expect("a summary row per rail link");
            let lost = wheel.contact_lost.iter().fold(0.0, |sum, flight| sum + (flight.end - flight.start));
            cells.extend([
                Cell::Number(wheel.static_force),
                Cell::Number(wheel.minimum_force),
                Cell::Number(wheel.time_of_minimum),
                number(wheel.unloading_ratio),
                Cell::Integer(wheel.contact_lost.len() as u64),
                Cell::Number(lost),
                number(wheel.contact_lost.first().map(|flight| flight.start)),
                if one_sided { Cell::Number(wheel.largest_rise.unwrap_or(0.0)) } else { Cell::Empty },
            ]);
            if let Some(ratio) = wheel.unloading_ratio
                && worst.is_none_or(|(top, _)| ratio > top)
            {
                worst = Some((ratio, name));
            }
            largest_rise = largest_rise.max(wheel.largest_rise.unwrap_or(0.0));
        }
        let mut largest_acceleration: f64 = 0.0;
        let extremes = summary.extremes.as_deref().unwrap_or_default();
        for (_, displacement, acceleration) in &self.sensors {
            let of = |channel: &str| extremes.iter().find(|e| e.name == channel).expect("a chosen channel");
            let (d, a) = (of(displacement), of(acceleration));
            cells.extend([
                Cell::Number(d.minimum),
                Cell::Number(d.maximum),
                Cell::Number(a.minimum),
                Cell::Number(a.maximum),
            ]);
            largest_acceleration = largest_acceleration.max(a.minimum.abs()).max(a.maximum.abs());
        }
        match critical_scale(model, scenario, linear) {
            Some(critical) => cells.extend([
                Cell::Number(critical.scale),
                Cell::Text(critical.wheel),
                Cell::Number(critical.time),
                Cell::Text(critical.cause.as_str().to_owned()),
            ]),
            None => cells.extend([Cell::Empty, Cell::Empty, Cell::Empty, Cell::Empty]),
        }
        match worst {
            Some((ratio, name)) => cells.extend([Cell::Text(name.to_owned()), Cell::Number(ratio)]),
            None => cells.extend([Cell::Empty, Cell::Empty]),
        }
        let limits = self.study.limits;
        if let Some(limit) = limits.unloading {
            cells.push(Cell::Flag(worst.is_none_or(|(ratio, _)| ratio <= limit)));
        }
        if let Some(limit) = limits.rise {
            cells.push(if one_sided { Cell::Flag(largest_rise <= limit) } else { Cell::Empty });
        }
        if let Some(limit) = limits.acceleration {
            cells.push(Cell::Flag(largest_acceleration <= limit));
        }
        cells
    }
}

/// Rows `range` made by `row`, `jobs` at a time on a pool of that many
/// threads, handed to `each` in order, as soon as they and every row before
/// them are done, until it breaks.
///
/// No thread waits for another's row: at most [`ROWS_PER_JOB`] rows per
/// job are in hand or in progress ahead of the first not yet handed on, and
/// a thread that finishes starts the next configuration at once. (Batches
/// of that many rows, each finished before the next began, left a thread
/// idle at every batch's end while the other ran its slowest
/// configuration: two jobs ran the undamped wagon's study 1.79× faster
/// than one, 1.88× now.)
pub(crate) fn on_pool(
    range: std::ops::Range<u64>,
    jobs: usize,
    row: impl Fn(u64) -> Vec<Cell> + Sync,
    mut each: impl FnMut(u64, Vec<Vec<Cell>>) -> ControlFlow<()>,
) -> Result<(), StudyError> {
    assert!(jobs >= 1, "rows on {jobs} threads");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|index| format!("study-{index}"))
        .build()
        .map_err(|error| StudyError::Threads(error.to_string()))?;
    let window = ROWS_PER_JOB * jobs as u64;
    let stopped = AtomicBool::new(false);
    let (row, stopped) = (&row, &stopped);
    // The scope's own work runs here, not on a pool thread: this thread
    // only waits for rows and hands them on, and every pool thread computes.
    pool.in_place_scope(|scope| {
        let (sender, finished) = mpsc::channel();
        let mut submitted = range.start;
        let mut submit_up_to = |limit: u64| {
            while submitted < range.end && submitted < limit {
                let (index, sender) = (submitted, sender.clone());
                scope.spawn(move |_| {
                    if stopped.load(Ordering::Relaxed) {
                        return;
                    }
                    // A panic reaches the waiting thread as its row, and is
                    // resumed there: otherwise it would wait forever.
                    let cells = panic::catch_unwind(AssertUnwindSafe(|| row(index)));
                    let _ = sender.send((index, cells));
                });
                submitted += 1;
            }
        };
        let mut next = range.start;
        submit_up_to(next + window);
        let mut done: BTreeMap<u64, Vec<Cell>> = BTreeMap::new();
        while next < range.end {
            let (index, cells) = finished.recv().expect("a row from every configuration submitted");
            done.insert(index, cells.unwrap_or_else(|payload| panic::resume_unwind(payload)));
            let first = next;
            let mut rows = Vec::new();
            while let Some(cells) = done.remove(&next) {
                rows.push(cells);
                next += 1;
            }
            if !rows.is_empty() && each(first, rows).is_break() {
                stopped.store(true, Ordering::Relaxed);
                break;
            }
            submit_up_to(next + window);
        }
    });
    Ok(())
}

/// Why a study cannot start.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study file is at fault (located in it).
    #[error("{0}")]
    File(ModelErrors),
    /// The model cannot be run.
    #[error(transparent)]
    Report(ReportError),
    /// The threads to run on cannot be started.
    #[error("cannot start the threads to run on: {0}")]
    Threads(String),
}

/// Configurations in progress or done ahead of the first not yet handed
/// on, per job: enough to keep every thread busy past a slow
/// configuration, few enough that a caller that stops is answered within a
/// few runs.
const ROWS_PER_JOB: u64 = 4;

fn contact_mode(contact: StudyContact) -> ContactMode {
    match contact {
        StudyContact::OneSided => ContactMode::OneSided,
        StudyContact::Linear => ContactMode::Linear,
    }
}

/// The first problem of a configuration's scenario, as its `status`.
fn first_problem(errors: &ModelErrors) -> String {
    errors.0.first().map_or_else(|| "the scenario is invalid".to_owned(), |error| error.problem.to_string())
}

/// A factor's unit: that of the one role the model's parameter of its name
/// plays (a stiffness N/m, a mass kg, a length m); none for a scenario's
/// parameter or one used in fields of different units.
fn factor_unit(model: &Model, name: &str) -> &'static str {
    let uses = model.parameter_uses(name);
    match uses.split_first() {
        Some((first, rest)) if rest.iter().all(|used| used.role == first.role) => first.role.unit(),
        _ => "",
    }
}

/// The columns of `study`'s table.
fn layout(
    study: &Study,
    model: &Model,
    rail_links: &[String],
    sensors: &[(String, String, String)],
) -> Vec<Column> {
    let column = |name: String, kind, unit| Column { name, kind, unit };
    let mut columns = vec![column("run".to_owned(), ColumnKind::Integer, "")];
    for factor in &study.factors {
        columns.push(column(factor.name.clone(), ColumnKind::Number, factor_unit(model, &factor.name)));
    }
    columns.push(column("status".to_owned(), ColumnKind::Text, ""));
    for link in rail_links {
        for (suffix, kind, unit) in [
            ("static_force", ColumnKind::Number, "N"),
            ("min_force", ColumnKind::Number, "N"),
            ("min_force_t", ColumnKind::Number, "s"),
            ("unloading", ColumnKind::Number, ""),
            ("flights", ColumnKind::Integer, ""),
            ("time_in_air", ColumnKind::Number, "s"),
            ("first_lift_off", ColumnKind::Number, "s"),
            ("max_rise", ColumnKind::Number, "m"),
        ] {
            columns.push(column(format!("{link}:{suffix}"), kind, unit));
        }
    }
    for (sensor, _, _) in sensors {
        for (suffix, unit) in
            [("min", "m"), ("max", "m"), ("acceleration_min", "m/s²"), ("acceleration_max", "m/s²")]
        {
            columns.push(column(format!("{sensor}:{suffix}"), ColumnKind::Number, unit));
        }
    }
    columns.extend([
        column("critical_scale".to_owned(), ColumnKind::Number, ""),
        column("critical_wheel".to_owned(), ColumnKind::Text, ""),
        column("critical_time".to_owned(), ColumnKind::Number, "s"),
        column("critical_cause".to_owned(), ColumnKind::Text, ""),
        column("worst_wheel".to_owned(), ColumnKind::Text, ""),
        column("worst_unloading".to_owned(), ColumnKind::Number, ""),
    ]);
    let limits = study.limits;
    for (limit, name) in [
        (limits.unloading, "unloading_ok"),
        (limits.rise, "rise_ok"),
        (limits.acceleration, "acceleration_ok"),
    ] {
        if limit.is_some() {
            columns.push(column(name.to_owned(), ColumnKind::Flag, ""));
        }
    }
    columns
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    /// A row that takes longer for some configurations than others, as one
    /// that lifts a wheel more often does.
    fn uneven(index: u64) -> Vec<Cell> {
        std::thread::sleep(std::time::Duration::from_micros(if index.is_multiple_of(5) {
            3000
        } else {
            200
        }));
        vec![Cell::Integer(index)]
    }

    #[test]
    fn the_pool_hands_every_row_on_in_order_for_any_number_of_jobs() {
        for jobs in 1..=3 {
            let mut seen = Vec::new();
            on_pool(7..60, jobs, uneven, |first, rows| {
                assert_eq!(first, 7 + seen.len() as u64, "the next row after those handed on");
                seen.extend(rows.into_iter().map(|cells| cells[0].clone()));
                ControlFlow::Continue(())
            })
            .expect("a pool");
            assert_eq!(seen, (7..60).map(Cell::Integer).collect::<Vec<_>>(), "{jobs} jobs");
        }
    }

    #[test]
    fn the_pool_starts_no_row_past_its_window_once_the_caller_stops() {
        let started = AtomicU64::new(0);
        let mut calls = 0;
        on_pool(
            0..1000,
            2,
            |index| {
                started.fetch_add(1, Ordering::Relaxed);
                uneven(index)
            },
            |_, _| {
                calls += 1;
                ControlFlow::Break(())
            },
        )
        .expect("a pool");
        assert_eq!(calls, 1);
        // Nothing is submitted past the window before the first row is
        // handed on, and nothing after the caller stops.
        let started = started.load(Ordering::Relaxed);
        assert!(started <= 2 * ROWS_PER_JOB, "{started} rows started");
    }

    #[test]
    #[should_panic(expected = "configuration 13 failed")]
    fn a_row_that_panics_panics_the_caller_instead_of_hanging_it() {
        let _ = on_pool(
            0..40,
            2,
            |index| {
                assert!(index != 13, "configuration 13 failed");
                uneven(index)
            },
            |_, _| ControlFlow::Continue(()),
        );
    }
}
