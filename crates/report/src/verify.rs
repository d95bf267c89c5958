//! What `verify` and `converge` report: the closed form against the
//! numeric stepper, channel by channel and event by event, and the
//! stepper's error as its step or tolerance is refined.

use railmodal_assembly::{System, static_equilibrium};
use railmodal_duhamel::{ContactEventKind, Grid, ModalBasis, Trajectory};
use railmodal_model::{Model, Scenario, Signal};
use railmodal_response::{Channel, ContactMode, Measure, Response, Wheel, channels, wheels};
use railmodal_timestep::{EventKind, Method, Statistics, integrate_contact};
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use crate::ReportError;
use crate::request::{Field, wording};

/// The most samples a `verify` or `converge` run integrates (each stepper
/// run holds every channel at every sample).
pub const MAX_SAMPLES: usize = 2_000_000;

/// The RK45 tolerance `verify` uses unless told: on every fixture the
/// routes then agree to about 10⁻⁷ of a channel's peak or better (the
/// undamped wagon's 30 s of free oscillation is the hardest), ten times
/// inside the default tolerance 10⁻⁶.
pub const DEFAULT_RK45_TOLERANCE: f64 = 1e-10;

/// The numeric stepper to check against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stepper {
    /// Dormand–Prince 5(4), adaptive, with dense output.
    Rk45,
    /// Newmark average acceleration, fixed step.
    Newmark,
}

impl Stepper {
    /// Every stepper.
    pub const ALL: [Stepper; 2] = [Stepper::Rk45, Stepper::Newmark];

    /// `rk45` or `newmark`, as the command line and JSON name it.
    pub fn name(self) -> &'static str {
        match self {
            Stepper::Rk45 => "rk45",
            Stepper::Newmark => "newmark",
        }
    }

    /// What the stepper is, in a phrase (a front end's help for its name).
    pub fn description(self) -> &'static str {
        match self {
            Stepper::Rk45 => "Dormand–Prince 5(4), adaptive, with dense output",
            Stepper::Newmark => "Newmark average acceleration, fixed step",
        }
    }
}

impl std::str::FromStr for Stepper {
    type Err = railmodal_model::UnknownChoice;

    /// `rk45` or `newmark` ([`Stepper::name`]).
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        railmodal_model::parse_choice(text, &Stepper::ALL, Stepper::name)
    }
}

/// What `verify` is asked.
#[derive(Clone, Copy, Debug)]
pub struct VerifyRequest {
    /// The stepper.
    pub method: Stepper,
    /// Whether wheels can lift.
    pub contact: ContactMode,
    /// The largest difference to accept, relative to each channel's peak.
    pub tolerance: f64,
    /// RK45's relative tolerance.
    pub rk45_tolerance: f64,
    /// Newmark's step, s (default: the output step / 40).
    pub step: Option<f64>,
}

/// A model and scenario ready for both routes.
struct Case<'a> {
    scenario: &'a Scenario,
    system: System,
    contact: ContactMode,
    wheels: Vec<Wheel>,
    channels: Vec<Channel>,
    signals: Vec<Signal>,
    times: Vec<f64>,
}

/// One contact switch as either route reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Switch {
    time: f64,
    wheel: usize,
    lift: bool,
}

/// What the closed form gives a comparison.
struct ClosedForm {
    response: Response,
    /// κ of the modal basis.
    condition: f64,
    /// The largest |λ|, 1/s.
    fastest: f64,
    switches: Vec<Switch>,
}

impl<'a> Case<'a> {
    fn new(model: &'a Model, scenario: &'a Scenario, contact: ContactMode) -> Result<Self, ReportError> {
        if scenario.sample_count() > MAX_SAMPLES {
            return Err(ReportError::request(
                format!(
                    "the scenario has {} samples; verify integrates at most {MAX_SAMPLES}",
                    scenario.sample_count()
                ),
                Some("verify on a shorter or coarser scenario: the check does not need every sample".into()),
            ));
        }
        let system = System::new(model);
        let statics = static_equilibrium(model, &system)?;
        // The linear model's wheels never rise: no rise channels to compare.
        let channels = channels(model, &statics)
            .into_iter()
            .filter(|c| contact == ContactMode::OneSided || c.measure != Measure::Rise)
            .collect();
        let wheels = wheels(model, &statics);
        let signals = scenario.record_signals(model);
        let times = scenario.times().collect();
        Ok(Case { scenario, system, contact, wheels, channels, signals, times })
    }

    /// The closed form's response, its basis's condition number and
    /// fastest |λ|, and its contact events within the grid.
    fn closed_form(&self) -> Result<ClosedForm, ReportError> {
        let basis = ModalBasis::new(&self.system)?;
        let fastest = basis.eigenvalues.iter().map(|lambda| lambda.norm()).fold(0.0, f64::max);
        let grid = Grid { step: self.scenario.step, count: self.scenario.sample_count() };
        let trajectory = match self.contact {
            ContactMode::Linear => Trajectory::new(&basis, &self.signals, grid.end()),
            ContactMode::OneSided => {
                Trajectory::one_sided(&basis, &self.system, &self.wheels, &self.signals, grid.end())?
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
        Ok(ClosedForm {
            response: trajectory.sample(grid, &self.channels),
            condition: basis.condition,
            fastest,
            switches,
        })
    }

    fn stepped(&self, method: Method) -> Result<(Response, Statistics, Vec<Switch>), ReportError> {
        let stepped = integrate_contact(
            &self.system,
            &self.wheels,
            &self.signals,
            &self.times,
            &self.channels,
            method,
            self.contact,
        )?;
        let switches = stepped
            .events
            .iter()
            .map(|event| Switch { time: event.time, wheel: event.wheel, lift: event.kind == EventKind::Lift })
            .collect();
        Ok((stepped.response, stepped.statistics, switches))
    }
}

/// How the two routes' contact events compare: both list the same wheels
/// and kinds in the same order, and then the largest difference of their
/// instants; otherwise the first event where they part.
fn compare_events(closed: &[Switch], stepped: &[Switch]) -> EventsReport {
    // Events at one instant may come in either order: sort by wheel within
    // ties of 10⁻⁹ s.
    let order = |list: &[Switch]| {
        let mut sorted = list.to_vec();
        sorted.sort_by(|a, b| {
            if (a.time - b.time).abs() <= 1e-9 { a.wheel.cmp(&b.wheel) } else { a.time.total_cmp(&b.time) }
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
    EventsReport {
        closed_form: a.len(),
        first_difference,
        matched: first_difference.is_none(),
        max_time_difference,
        stepper: b.len(),
    }
}

/// The closed form against a stepper. Serialised, this is `verify --format
/// json` (fields in alphabetical order, the order the keys always had).
#[derive(Clone, Debug, Serialize)]
pub struct VerifyReport {
    /// Per channel: the largest differences and where.
    pub channels: Vec<ChannelCheck>,
    /// `one-sided` or `linear`.
    pub contact: &'static str,
    /// How the contact events compare.
    pub events: EventsReport,
    /// The largest absolute difference of any channel.
    pub max_abs_difference: f64,
    /// The largest difference relative to its channel's peak.
    pub max_relative_difference: f64,
    /// The stepper and its setting, in words.
    pub method: String,
    /// κ₂ of the closed form's modal basis.
    pub modal_condition_number: f64,
    /// The model's name.
    pub model: String,
    /// Whether every channel is within the tolerance and the events match.
    pub passed: bool,
    /// Samples compared.
    pub samples: usize,
    /// The scenario's name.
    pub scenario: String,
    /// The stepper's work.
    pub statistics: StatisticsReport,
    /// The tolerance asked for.
    pub tolerance: f64,
    /// The channel with the largest relative difference.
    pub worst_channel: Option<String>,
    /// Whether contact events were compared (one-sided contact).
    #[serde(skip)]
    pub one_sided: bool,
}

/// One channel's largest difference between the routes.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelCheck {
    /// The largest absolute difference.
    pub max_abs_difference: f64,
    /// The same relative to the channel's peak.
    pub max_relative_difference: f64,
    /// The channel's name.
    pub name: String,
    /// The channel's peak magnitude (the scale of the relative difference).
    pub peak: f64,
    /// When the largest difference occurs, s.
    pub time: f64,
    /// The channel's unit.
    pub unit: &'static str,
}

/// The two routes' lift-offs and touchdowns compared.
#[derive(Clone, Debug, Serialize)]
pub struct EventsReport {
    /// Events of the closed form within the grid.
    pub closed_form: usize,
    /// Where the lists part, s (`null` if they match).
    pub first_difference: Option<f64>,
    /// Whether both list the same wheels and kinds in the same order.
    pub matched: bool,
    /// The largest difference of matched instants, s.
    pub max_time_difference: f64,
    /// Events of the stepper.
    pub stepper: usize,
}

/// A stepper run's work.
#[derive(Clone, Debug, Serialize)]
pub struct StatisticsReport {
    /// Steps accepted.
    pub accepted_steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Matrix factorisations.
    pub factorisations: u64,
    /// Steps rejected.
    pub rejected_steps: u64,
    /// Wall time of the stepper, s.
    pub seconds: f64,
}

fn method_of(method: Stepper, tolerance: f64, step: Option<f64>, scenario: &Scenario) -> Method {
    match method {
        Stepper::Rk45 => Method::Rk45 { tolerance },
        // A fortieth of the output step: Newmark's phase error, (ωΔt)²/12
        // per radian, then stays under the default tolerance 10⁻⁶ on every
        // fixture (a tenth left the plates at 2–4·10⁻⁶).
        Stepper::Newmark => Method::Newmark { step: step.unwrap_or(scenario.step / 40.0) },
    }
}

impl VerifyReport {
    /// The closed form of `model` over `scenario` against the stepper.
    pub fn new(model: &Model, scenario: &Scenario, request: &VerifyRequest) -> Result<Self, ReportError> {
        if !(request.tolerance > 0.0 && request.tolerance.is_finite()) {
            return Err(ReportError::request(
                wording![Field::Tolerance, format!(" {} must be a positive number", request.tolerance)],
                Some(
                    "give the largest difference to accept, relative to each channel's peak, e.g. 1e-6"
                        .into(),
                ),
            ));
        }
        let case = Case::new(model, scenario, request.contact)?;
        let method = method_of(request.method, request.rk45_tolerance, request.step, scenario);
        let ClosedForm { response: closed, condition, fastest, switches: closed_events } =
            case.closed_form()?;
        let clock = std::time::Instant::now();
        let (stepped, statistics, stepped_events) = case.stepped(method)?;
        let seconds = clock.elapsed().as_secs_f64();
        let events = compare_events(&closed_events, &stepped_events);
        let differences = closed.compare_within(&stepped, fastest);
        let worst = differences.iter().max_by(|a, b| a.max_relative.total_cmp(&b.max_relative));
        let max_relative = worst.map_or(0.0, |d| d.max_relative);
        let max_abs = differences.iter().fold(0.0f64, |m, d| m.max(d.max_abs));
        // A different sequence of lift-offs and touchdowns is a
        // disagreement whatever the channels say.
        let passed = max_relative <= request.tolerance && events.matched;
        let method_text = match method {
            Method::Rk45 { tolerance } => format!("rk45 (Dormand–Prince 5(4), tolerance {tolerance:e})"),
            Method::Newmark { step } => format!("newmark (average acceleration, step ≤ {step:e} s)"),
        };
        Ok(VerifyReport {
            channels: differences
                .iter()
                .map(|d| ChannelCheck {
                    max_abs_difference: d.max_abs,
                    max_relative_difference: d.max_relative,
                    name: closed.channels[d.channel].name.clone(),
                    peak: d.peak,
                    time: d.time,
                    unit: closed.channels[d.channel].unit,
                })
                .collect(),
            contact: case.contact.as_str(),
            events,
            max_abs_difference: max_abs,
            max_relative_difference: max_relative,
            method: method_text,
            modal_condition_number: condition,
            model: model.name.clone(),
            passed,
            samples: case.times.len(),
            scenario: scenario.name.clone(),
            statistics: StatisticsReport {
                accepted_steps: statistics.accepted,
                evaluations: statistics.evaluations,
                factorisations: statistics.factorisations,
                rejected_steps: statistics.rejected,
                seconds,
            },
            tolerance: request.tolerance,
            worst_channel: worst.map(|d| closed.channels[d.channel].name.clone()),
            one_sided: case.contact == ContactMode::OneSided,
        })
    }
}

/// The most Newmark steps `converge` takes over all its levels, estimated
/// before it starts (10⁸: about a minute on the 9-DOF wagon).
pub const MAX_NEWMARK_STEPS: f64 = 1e8;

/// What `converge` is asked.
#[derive(Clone, Copy, Debug)]
pub struct ConvergeRequest {
    /// The stepper.
    pub method: Stepper,
    /// Whether wheels can lift.
    pub contact: ContactMode,
    /// Refinement levels, 2 to 12.
    pub levels: usize,
    /// The first level's step (Newmark, s) or tolerance (RK45).
    pub start: Option<f64>,
}

/// The stepper's error against the closed form, level by level.
/// Serialised, this is `converge --format json`.
#[derive(Clone, Debug)]
pub struct ConvergeReport {
    /// `one-sided` or `linear`.
    pub contact: &'static str,
    /// One row per level, coarsest first.
    pub levels: Vec<ConvergeLevel>,
    /// The stepper.
    pub method: Stepper,
    /// The model's name.
    pub model: String,
    /// The scenario's name.
    pub scenario: String,
}

/// One refinement level.
#[derive(Clone, Debug)]
pub struct ConvergeLevel {
    /// The step, s (Newmark), or the relative tolerance (RK45).
    pub parameter: f64,
    /// The largest difference over all channels relative to each peak.
    pub max_relative_difference: f64,
    /// Against the level before: log(e₁/e₂)/log(p₁/p₂), the observed order
    /// (Newmark) or the error's slope against the tolerance (RK45).
    pub order: Option<f64>,
    /// The stepper's work.
    pub statistics: Statistics,
}

impl ConvergeReport {
    /// The JSON and CSV names of the level's parameter and order.
    pub fn column_names(&self) -> (&'static str, &'static str) {
        match self.method {
            Stepper::Newmark => ("step_s", "observed_order"),
            Stepper::Rk45 => ("tolerance", "error_slope"),
        }
    }

    /// The stepper's convergence on `model` over `scenario`.
    pub fn new(model: &Model, scenario: &Scenario, request: &ConvergeRequest) -> Result<Self, ReportError> {
        if !(2..=12).contains(&request.levels) {
            return Err(ReportError::request(
                wording![Field::Levels, format!(" {} is out of range", request.levels)],
                Some("give 2 to 12 refinement levels".into()),
            ));
        }
        if request.method == Stepper::Newmark {
            // The work, estimated before any of it is done: the step halves
            // at each level, so the steps double.
            let first = request.start.unwrap_or(scenario.step / 5.0);
            let steps: f64 =
                (0..request.levels).map(|level| scenario.duration / first * 2f64.powi(level as i32)).sum();
            if steps.is_nan() || steps > MAX_NEWMARK_STEPS {
                return Err(ReportError::request(
                    wording![
                        Field::Levels,
                        format!(
                            " {} from a step of {first:e} s would take {steps:.2e} Newmark steps over the {} s \
                             record, more than {MAX_NEWMARK_STEPS:e} (about half a microsecond each for the 9-DOF \
                             wagon)",
                            request.levels, scenario.duration
                        )
                    ],
                    Some(wording!["give fewer ", Field::Levels, " or a larger ", Field::Start, " step"]),
                ));
            }
        }
        let case = Case::new(model, scenario, request.contact)?;
        let closed = case.closed_form()?.response;
        // Newmark: the step halves from a fifth of the output step; RK45:
        // the tolerance falls tenfold from 10⁻⁴.
        let mut levels: Vec<ConvergeLevel> = Vec::new();
        for level in 0..request.levels {
            let (parameter, method) = match request.method {
                Stepper::Newmark => {
                    let step = request.start.unwrap_or(scenario.step / 5.0) / 2f64.powi(level as i32);
                    (step, Method::Newmark { step })
                }
                Stepper::Rk45 => {
                    let tolerance = request.start.unwrap_or(1e-4) / 10f64.powi(level as i32);
                    (tolerance, Method::Rk45 { tolerance })
                }
            };
            let (stepped, statistics, _) = case.stepped(method)?;
            let error = closed.compare(&stepped).iter().fold(0.0f64, |m, d| m.max(d.max_relative));
            // Observed order between consecutive levels: error ∝ pᵒʳᵈᵉʳ.
            let order = levels.last().and_then(|previous| {
                (error > 0.0 && previous.max_relative_difference > 0.0).then(|| {
                    (previous.max_relative_difference / error).ln() / (previous.parameter / parameter).ln()
                })
            });
            levels.push(ConvergeLevel { parameter, max_relative_difference: error, order, statistics });
        }
        Ok(ConvergeReport {
            contact: request.contact.as_str(),
            levels,
            method: request.method,
            model: model.name.clone(),
            scenario: scenario.name.clone(),
        })
    }
}

/// A level's JSON object: its keys depend on the stepper, in alphabetical
/// order as they always were.
struct LevelJson<'a> {
    level: &'a ConvergeLevel,
    names: (&'static str, &'static str),
}

/// A value of a level's JSON object.
#[derive(Serialize)]
#[serde(untagged)]
enum LevelValue {
    Number(f64),
    Count(u64),
    Maybe(Option<f64>),
}

impl Serialize for LevelJson<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let level = self.level;
        let mut entries = [
            (self.names.0, LevelValue::Number(level.parameter)),
            ("max_relative_difference", LevelValue::Number(level.max_relative_difference)),
            (self.names.1, LevelValue::Maybe(level.order)),
            ("accepted_steps", LevelValue::Count(level.statistics.accepted)),
            ("rejected_steps", LevelValue::Count(level.statistics.rejected)),
            ("evaluations", LevelValue::Count(level.statistics.evaluations)),
        ];
        entries.sort_by_key(|(key, _)| *key);
        let mut map = serializer.serialize_map(Some(entries.len()))?;
        for (key, value) in &entries {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

impl Serialize for ConvergeReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let names = self.column_names();
        let levels: Vec<LevelJson<'_>> = self.levels.iter().map(|level| LevelJson { level, names }).collect();
        let mut map = serializer.serialize_map(Some(5))?;
        map.serialize_entry("contact", self.contact)?;
        map.serialize_entry("levels", &levels)?;
        map.serialize_entry("method", self.method.name())?;
        map.serialize_entry("model", &self.model)?;
        map.serialize_entry("scenario", &self.scenario)?;
        map.end()
    }
}
