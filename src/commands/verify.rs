//! `railmodal verify MODEL SCENARIO`: the closed form against the numeric
//! stepper, channel by channel; and `railmodal converge`: the stepper's error
//! against the closed form as its step or tolerance is refined.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use railmodal_assembly::{System, static_equilibrium};
use railmodal_duhamel::{ContactEventKind, Grid, ModalBasis, Trajectory};
use railmodal_model::{Model, Scenario, Signal};
use railmodal_response::{
    Channel, ChannelDifference, ContactMode, Measure, Response, Wheel, channels, wheels,
};
use railmodal_timestep::{EventKind, Method, Statistics, integrate_contact};
use serde::Serialize;
use serde_json::json;

use crate::cli::{Format, StepperMethod};
use crate::commands::json_text;
use crate::format::{Table, exact, significant};
use crate::input::{self, Failure, LoadedModel};
use crate::output::{self, Outcome};
use crate::plot;

/// The most samples a `verify` or `converge` run integrates (each stepper
/// run holds every channel at every sample).
const MAX_SAMPLES: usize = 2_000_000;

/// The RK45 tolerance `verify` uses unless told: on every fixture the
/// routes then agree to about 10⁻⁷ of a channel's peak or better (the
/// undamped wagon's 30 s of free oscillation is the hardest), ten times
/// inside the default `--tolerance` 10⁻⁶.
pub(crate) const DEFAULT_RK45_TOLERANCE: f64 = 1e-10;

/// A model and scenario ready for both paths.
struct Case {
    loaded: LoadedModel,
    scenario: Scenario,
    system: System,
    contact: ContactMode,
    wheels: Vec<Wheel>,
    channels: Vec<Channel>,
    signals: Vec<Signal>,
    times: Vec<f64>,
}

fn prepare(model_path: &Path, scenario_path: &Path, contact: ContactMode) -> Result<Case, Failure> {
    let loaded = input::model(model_path)?;
    let scenario = input::scenario(scenario_path, &loaded.model)?;
    if scenario.sample_count() > MAX_SAMPLES {
        return Err(Failure::Argument {
            message: format!(
                "the scenario has {} samples; verify integrates at most {MAX_SAMPLES}",
                scenario.sample_count()
            ),
            help: Some(
                "verify on a shorter or coarser scenario: the check does not need every sample".to_owned(),
            ),
        });
    }
    let system = System::new(&loaded.model);
    let statics = static_equilibrium(&loaded.model, &system).map_err(|error| loaded.failure(error))?;
    // The linear model's wheels never rise: no rise channels to compare.
    let channels = channels(&loaded.model, &statics)
        .into_iter()
        .filter(|c| contact == ContactMode::OneSided || c.measure != Measure::Rise)
        .collect();
    let wheels = wheels(&loaded.model, &statics);
    let signals = scenario.signals(&loaded.model);
    let times = scenario.times().collect();
    Ok(Case { loaded, scenario, system, contact, wheels, channels, signals, times })
}

impl Case {
    fn model(&self) -> &Model {
        &self.loaded.model
    }

    /// The closed form's response, its basis's condition number and its
    /// contact events (time, wheel, lift-off?) within the grid.
    fn closed_form(&self) -> Result<(Response, f64, Vec<Switch>), Failure> {
        let failure = |error| Failure::Response { file: self.loaded.file.clone(), error };
        let basis = ModalBasis::new(&self.system).map_err(failure)?;
        let grid = Grid { step: self.scenario.step, count: self.scenario.sample_count() };
        let trajectory = match self.contact {
            ContactMode::Linear => Trajectory::new(&basis, &self.signals, grid.end()),
            ContactMode::OneSided => {
                Trajectory::one_sided(&basis, &self.system, &self.wheels, &self.signals, grid.end())
                    .map_err(failure)?
            }
        };
        let switches = trajectory
            .events()
            .iter()
            .filter(|event| event.time <= grid.end())
            .map(|event| Switch {
                time: event.time,
                wheel: event.wheel,
                lift: event.kind == ContactEventKind::LiftOff,
            })
            .collect();
        Ok((trajectory.sample(grid, &self.channels), basis.condition, switches))
    }

    fn stepped(&self, method: Method) -> Result<(Response, Statistics, Vec<Switch>), Failure> {
        let stepped = integrate_contact(
            &self.system,
            &self.wheels,
            &self.signals,
            &self.times,
            &self.channels,
            method,
            self.contact,
        )
        .map_err(|error| Failure::Stepper { file: self.loaded.file.clone(), error })?;
        let switches = stepped
            .events
            .iter()
            .map(|event| Switch { time: event.time, wheel: event.wheel, lift: event.kind == EventKind::Lift })
            .collect();
        Ok((stepped.response, stepped.statistics, switches))
    }
}

/// One contact switch as either route reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Switch {
    time: f64,
    wheel: usize,
    lift: bool,
}

/// How the two routes' contact events compare: both lists the same wheels
/// and kinds in the same order, and then the largest difference of their
/// instants; otherwise the first event where they part.
struct Events {
    closed_form: usize,
    stepper: usize,
    matched: bool,
    max_time_difference: f64,
    first_difference: Option<f64>,
}

impl Events {
    fn compare(closed: &[Switch], stepped: &[Switch]) -> Self {
        // Events at one instant may come in either order: sort by wheel
        // within ties of 10⁻⁹ s.
        let order = |list: &[Switch]| {
            let mut sorted = list.to_vec();
            sorted.sort_by(|a, b| {
                if (a.time - b.time).abs() <= 1e-9 {
                    a.wheel.cmp(&b.wheel)
                } else {
                    a.time.total_cmp(&b.time)
                }
            });
            sorted
        };
        let (a, b) = (order(closed), order(stepped));
        let parted = a.iter().zip(&b).position(|(x, y)| x.wheel != y.wheel || x.lift != y.lift);
        let common = parted.unwrap_or(a.len().min(b.len()));
        let max_time_difference =
            a[..common].iter().zip(&b[..common]).map(|(x, y)| (x.time - y.time).abs()).fold(0.0, f64::max);
        let first_difference = match parted {
            Some(index) => Some(a[index].time.min(b[index].time)),
            None if a.len() != b.len() => a.get(common).or(b.get(common)).map(|event| event.time),
            None => None,
        };
        Events {
            closed_form: a.len(),
            stepper: b.len(),
            matched: first_difference.is_none(),
            max_time_difference,
            first_difference,
        }
    }
}

fn method_of(method: StepperMethod, tolerance: f64, step: Option<f64>, scenario: &Scenario) -> Method {
    match method {
        StepperMethod::Rk45 => Method::Rk45 { tolerance },
        // A fortieth of the output step: Newmark's phase error, (ωΔt)²/12
        // per radian, then stays under the default tolerance 10⁻⁶ on every
        // fixture (a tenth left the plates at 2–4·10⁻⁶).
        StepperMethod::Newmark => Method::Newmark { step: step.unwrap_or(scenario.step / 40.0) },
    }
}

/// What `verify` was asked.
pub(crate) struct VerifyRequest {
    pub(crate) method: StepperMethod,
    pub(crate) contact: ContactMode,
    pub(crate) tolerance: f64,
    pub(crate) rk45_tolerance: f64,
    pub(crate) step: Option<f64>,
    pub(crate) format: Format,
}

/// The outcome and whether every channel is within the tolerance.
pub(crate) fn verify(
    model_path: &Path,
    scenario_path: &Path,
    request: &VerifyRequest,
) -> Result<(Outcome, bool), Failure> {
    if !(request.tolerance > 0.0 && request.tolerance.is_finite()) {
        return Err(Failure::Argument {
            message: format!("--tolerance {} must be a positive number", request.tolerance),
            help: Some(
                "give the largest difference to accept, relative to each channel's peak, e.g. 1e-6"
                    .to_owned(),
            ),
        });
    }
    let case = prepare(model_path, scenario_path, request.contact)?;
    let method = method_of(request.method, request.rk45_tolerance, request.step, &case.scenario);
    let (closed, condition, closed_events) = case.closed_form()?;
    let clock = std::time::Instant::now();
    let (stepped, statistics, stepped_events) = case.stepped(method)?;
    let seconds = clock.elapsed().as_secs_f64();
    let events = Events::compare(&closed_events, &stepped_events);
    let differences = closed.compare(&stepped);
    let channel = |d: &ChannelDifference| &closed.channels[d.channel];
    let worst = differences.iter().max_by(|a, b| a.max_relative.total_cmp(&b.max_relative));
    let max_relative = worst.map_or(0.0, |d| d.max_relative);
    let max_abs = differences.iter().fold(0.0f64, |m, d| m.max(d.max_abs));
    // A different sequence of lift-offs and touchdowns is a disagreement
    // whatever the channels say.
    let passed = max_relative <= request.tolerance && events.matched;
    let method_text = match method {
        Method::Rk45 { tolerance } => format!("rk45 (Dormand–Prince 5(4), tolerance {tolerance:e})"),
        Method::Newmark { step } => format!("newmark (average acceleration, step ≤ {step:e} s)"),
    };
    let report = VerifyReport {
        channels: differences
            .iter()
            .map(|d| ChannelReport {
                max_abs_difference: d.max_abs,
                max_relative_difference: d.max_relative,
                name: &channel(d).name,
                peak: d.peak,
                time: d.time,
                unit: channel(d).unit,
            })
            .collect(),
        contact: case.contact.as_str(),
        events: EventsReport {
            closed_form: events.closed_form,
            first_difference: events.first_difference,
            matched: events.matched,
            max_time_difference: events.max_time_difference,
            stepper: events.stepper,
        },
        max_abs_difference: max_abs,
        max_relative_difference: max_relative,
        method: method_text,
        modal_condition_number: condition,
        model: &case.model().name,
        passed,
        samples: case.times.len(),
        scenario: &case.scenario.name,
        statistics: StatisticsReport {
            accepted_steps: statistics.accepted,
            evaluations: statistics.evaluations,
            factorisations: statistics.factorisations,
            rejected_steps: statistics.rejected,
            seconds,
        },
        tolerance: request.tolerance,
        worst_channel: worst.map(|d| channel(d).name.as_str()),
        one_sided: case.contact == ContactMode::OneSided,
    };
    let stdout = match request.format {
        Format::Json => json_text(&report),
        Format::Csv => report.csv(),
        Format::Text => report.text(),
    };
    Ok((Outcome::from(stdout), passed))
}

/// What `verify` reports, once: JSON is its serialisation, text and CSV
/// are renderings of it. Fields in alphabetical order: the order of the
/// JSON before it was typed, kept byte for byte.
#[derive(Serialize)]
struct VerifyReport<'a> {
    channels: Vec<ChannelReport<'a>>,
    contact: &'static str,
    events: EventsReport,
    max_abs_difference: f64,
    max_relative_difference: f64,
    method: String,
    modal_condition_number: f64,
    model: &'a str,
    passed: bool,
    samples: usize,
    scenario: &'a str,
    statistics: StatisticsReport,
    tolerance: f64,
    worst_channel: Option<&'a str>,
    /// Whether contact events were compared (one-sided contact).
    #[serde(skip)]
    one_sided: bool,
}

#[derive(Serialize)]
struct ChannelReport<'a> {
    max_abs_difference: f64,
    max_relative_difference: f64,
    name: &'a str,
    peak: f64,
    time: f64,
    unit: &'static str,
}

#[derive(Serialize)]
struct EventsReport {
    closed_form: usize,
    first_difference: Option<f64>,
    matched: bool,
    max_time_difference: f64,
    stepper: usize,
}

#[derive(Serialize)]
struct StatisticsReport {
    accepted_steps: u64,
    evaluations: u64,
    factorisations: u64,
    rejected_steps: u64,
    seconds: f64,
}

impl VerifyReport<'_> {
    fn csv(&self) -> String {
        let mut out = String::from("channel,unit,peak,max_abs_difference,max_relative_difference,time\n");
        for c in &self.channels {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{}",
                crate::format::csv_field(c.name),
                c.unit,
                exact(c.peak),
                exact(c.max_abs_difference),
                exact(c.max_relative_difference),
                exact(c.time)
            );
        }
        out
    }

    fn text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "verify: `{}` over `{}`, {} samples, {} contact: closed form against {}",
            self.model, self.scenario, self.samples, self.contact, self.method
        );
        let events = &self.events;
        if self.one_sided {
            let _ = match events.first_difference {
                None => writeln!(
                    out,
                    "contact events: {} on both routes, instants within {} s",
                    events.closed_form,
                    significant(events.max_time_difference, 3)
                ),
                Some(time) => writeln!(
                    out,
                    "contact events DIFFER: {} in the closed form, {} in the stepper; they part at t = {} s",
                    events.closed_form,
                    events.stepper,
                    significant(time, 9)
                ),
            };
        }
        let statistics = &self.statistics;
        let _ = writeln!(
            out,
            "stepper: {} steps accepted, {} rejected, {} evaluations, {} factorisations, {} s\n",
            statistics.accepted_steps,
            statistics.rejected_steps,
            statistics.evaluations,
            statistics.factorisations,
            significant(statistics.seconds, 3)
        );
        let mut table = Table::new(["channel", "unit", "peak", "max |Δ|", "max |Δ|/peak", "at t [s]"]);
        for c in &self.channels {
            table.row(vec![
                c.name.to_owned(),
                c.unit.to_owned(),
                significant(c.peak, 4),
                significant(c.max_abs_difference, 3),
                significant(c.max_relative_difference, 3),
                significant(c.time, 6),
            ]);
        }
        table.render(&mut out);
        let _ = writeln!(
            out,
            "\nlargest relative difference {} ({}) {} the tolerance {}: {}",
            significant(self.max_relative_difference, 3),
            self.worst_channel.unwrap_or("—"),
            if self.passed { "within" } else { "ABOVE" },
            significant(self.tolerance, 3),
            if self.passed { "the two routes agree" } else { "the two routes DISAGREE" }
        );
        if !self.passed && self.one_sided && events.closed_form > 100 {
            let _ = writeln!(
                out,
                "note: with {} contact events the stepper carries its local error from impact to impact; \
                 rerun with a tighter --rk45-tolerance (e.g. 1e-12): the stepper's error falls with it, \
                 a fault of the closed form would not",
                events.closed_form
            );
        }
        out
    }
}

/// What `converge` was asked.
pub(crate) struct ConvergeRequest {
    pub(crate) method: StepperMethod,
    pub(crate) contact: ContactMode,
    pub(crate) levels: usize,
    pub(crate) start: Option<f64>,
    pub(crate) plot: Option<PathBuf>,
    pub(crate) format: Format,
}

pub(crate) fn converge(
    model_path: &Path,
    scenario_path: &Path,
    request: &ConvergeRequest,
) -> Result<Outcome, Failure> {
    if !(2..=12).contains(&request.levels) {
        return Err(Failure::Argument {
            message: format!("--levels {} is out of range", request.levels),
            help: Some("give 2 to 12 refinement levels".to_owned()),
        });
    }
    if let Some(plot) = &request.plot {
        output::check_plot_destination(plot)?;
    }
    let case = prepare(model_path, scenario_path, request.contact)?;
    let (closed, _, _) = case.closed_form()?;
    // Newmark: the step halves from half the output step; RK45: the
    // tolerance falls tenfold from 10⁻⁴.
    let parameters: Vec<f64> = (0..request.levels)
        .map(|level| match request.method {
            StepperMethod::Newmark => {
                request.start.unwrap_or(case.scenario.step / 5.0) / 2f64.powi(level as i32)
            }
            StepperMethod::Rk45 => request.start.unwrap_or(1e-4) / 10f64.powi(level as i32),
        })
        .collect();
    let mut rows = Vec::new();
    for &parameter in &parameters {
        let method = match request.method {
            StepperMethod::Newmark => Method::Newmark { step: parameter },
            StepperMethod::Rk45 => Method::Rk45 { tolerance: parameter },
        };
        let (stepped, statistics, _) = case.stepped(method)?;
        let error = closed.compare(&stepped).iter().fold(0.0f64, |m, d| m.max(d.max_relative));
        rows.push((parameter, error, statistics));
    }
    // Observed order between consecutive levels: log(e₁/e₂)/log(p₁/p₂) for
    // Newmark (error ∝ Δtᵖ); for RK45 the slope against the tolerance.
    let orders: Vec<Option<f64>> = (0..rows.len())
        .map(|i| {
            (i > 0 && rows[i].1 > 0.0 && rows[i - 1].1 > 0.0)
                .then(|| (rows[i - 1].1 / rows[i].1).ln() / (rows[i - 1].0 / rows[i].0).ln())
        })
        .collect();
    let (parameter_name, order_name) = match request.method {
        StepperMethod::Newmark => ("step_s", "observed_order"),
        StepperMethod::Rk45 => ("tolerance", "error_slope"),
    };
    let mut files = Vec::new();
    if let Some(path) = &request.plot {
        let panel = plot::LinePanel {
            title: format!(
                "{}: error of {} against the closed form",
                case.model().name,
                request.method.name()
            ),
            x: match request.method {
                StepperMethod::Newmark => plot::Axis::log("step Δt", "s"),
                StepperMethod::Rk45 => plot::Axis::log("relative tolerance", ""),
            },
            y: plot::Axis::log("max |Δ| / peak", ""),
            series: {
                // Error ∝ Δt² for Newmark's average acceleration; ∝ the
                // tolerance for an ideally tuned RK45.
                let points: Vec<(f64, f64)> = rows.iter().map(|(p, e, _)| (*p, *e)).collect();
                let (slope, name) = match request.method {
                    StepperMethod::Newmark => (2.0, "slope 2 (error ∝ Δt²)"),
                    StepperMethod::Rk45 => (1.0, "slope 1 (error ∝ tolerance)"),
                };
                let reference = plot::power_law_below(&points, slope, 3.0);
                vec![
                    plot::Series::markers(request.method.name(), points),
                    plot::Series::reference(name, reference),
                ]
            },
        };
        let svg = plot::line_panels(&[panel]).map_err(|message| Failure::Argument { message, help: None })?;
        files.push((path.clone(), svg));
    }
    let stdout = match request.format {
        Format::Csv => {
            let mut out = format!(
                "{parameter_name},max_relative_difference,{order_name},accepted_steps,rejected_steps,evaluations\n"
            );
            for ((parameter, error, statistics), order) in rows.iter().zip(&orders) {
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{}",
                    exact(*parameter),
                    exact(*error),
                    order.map_or(String::new(), exact),
                    statistics.accepted,
                    statistics.rejected,
                    statistics.evaluations
                );
            }
            out
        }
        Format::Json => json_text(&json!({
            "model": case.model().name,
            "scenario": case.scenario.name,
            "method": request.method.name(),
            "contact": case.contact.as_str(),
            "levels": rows.iter().zip(&orders).map(|((parameter, error, statistics), order)| json!({
                parameter_name: parameter,
                "max_relative_difference": error,
                order_name: order,
                "accepted_steps": statistics.accepted,
                "rejected_steps": statistics.rejected,
                "evaluations": statistics.evaluations,
            })).collect::<Vec<_>>(),
        })),
        Format::Text => {
            let mut out = format!(
                "converge: `{}` over `{}`, {} contact: {} against the closed form (largest difference over all channels, relative to each channel's peak)\n\n",
                case.model().name,
                case.scenario.name,
                case.contact.as_str(),
                request.method.name()
            );
            let mut table = Table::new([parameter_name, "max |Δ|/peak", order_name, "steps", "evaluations"]);
            for ((parameter, error, statistics), order) in rows.iter().zip(&orders) {
                table.row(vec![
                    significant(*parameter, 4),
                    significant(*error, 3),
                    order.map_or("—".to_owned(), |o| format!("{o:.2}")),
                    statistics.accepted.to_string(),
                    statistics.evaluations.to_string(),
                ]);
            }
            table.render(&mut out);
            out
        }
    };
    Ok(Outcome { stdout, files, ..Outcome::default() })
}
