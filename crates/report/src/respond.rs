//! What `respond` reports: the closed-form time response on the scenario's
//! grid or at chosen instants, and the run's summary.

use faer::{MatMut, MatRef};
use railmodal_assembly::{StaticEquilibrium, System, static_equilibrium};
use railmodal_duhamel::{
    BasisKind, DuhamelError, Extremes, Grid, Instant, ModalBasis, RegimeLibrary, Side, SmallestForce,
    Trajectory, WheelContact, extremes, extremes_and_contact, smallest_forces, wheel_contact,
};
use railmodal_model::{Model, Scenario, Signal};
use railmodal_response::{Channel, ContactMode, Measure, Response, Subject, channels, wheels};
use serde::ser::{SerializeMap, SerializeStruct};
use serde::{Serialize, Serializer};

use crate::ReportError;
use crate::request::{Field, wording};

/// The most values (samples × channels) one run holds in memory: 5·10⁷
/// doubles are 400 MB (and their CSV text about 1 GB).
pub const MAX_VALUES: usize = 50_000_000;

/// The channel groups `outputs` accepts besides channel names.
pub const GROUPS: [&str; 8] =
    ["all", "displacement", "velocity", "acceleration", "deflection", "force", "rise", "height"];

/// What to compute.
#[derive(Clone, Debug)]
pub struct RespondRequest {
    /// Channel names and groups ([`GROUPS`]), in the order wanted.
    pub outputs: Vec<String>,
    /// Whether wheels can lift.
    pub contact: ContactMode,
    /// Evaluate at these instants instead of the scenario's grid.
    pub at: Option<Vec<Instant>>,
    /// Add every chosen channel's extremes over the grid to the summary.
    pub extremes: bool,
    /// Displacements and link deflections from the unloaded geometry: each
    /// such channel gets its static value (its row applied to the static
    /// equilibrium) added, in flight too.
    pub absolute: bool,
    /// Compute the wheel-contact table (it costs refinements of the exact
    /// response; skip it when nothing shows it).
    pub wheel_contact: bool,
    /// Also sample these channels on the grid (for a plot): `Some(None)`
    /// for the default choice ([`default_plot_channels`]).
    pub plot: Option<Option<Vec<String>>>,
}

/// A computed response and its summary. Serialised, this is `respond
/// --format json`: `channels` (name, measure, unit, values), `limit` (with
/// instants), `model`, `scenario`, `summary`, `t`.
#[derive(Clone, Debug)]
pub struct RespondReport {
    /// The chosen channels at the grid's times or the instants asked for.
    pub response: Response,
    /// With instants: which limit each row is.
    pub limits: Option<Vec<Side>>,
    /// Whether the rows are the scenario's grid (not instants).
    pub on_grid: bool,
    /// The run's summary.
    pub summary: RunSummary,
    /// The channels sampled for a plot, when asked for.
    pub plotted: Option<Response>,
}

/// A run's summary: the modal basis, wheel contact, and on request every
/// channel's extremes. Serialised, this is `respond --summary --format
/// json` (fields in alphabetical order, the order the keys always had).
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// Breakpoints of the inputs and contact events within the grid.
    pub breakpoints: usize,
    /// `one-sided` or `linear`.
    pub contact: &'static str,
    /// Lift-offs and touchdowns within the grid.
    pub contact_events: usize,
    /// The contact regimes (sets of flying wheels, all on the rails
    /// included) the record met, each with its own modal basis: what a
    /// record's memory and time grow with.
    pub contact_regimes: usize,
    /// Each chosen channel's extremes over the grid, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extremes: Option<Vec<ChannelExtremes>>,
    /// Linear contact: the wheel the rail first pulls down (`null` if
    /// none); absent for one-sided contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_tension_wheel: Option<Option<String>>,
    /// Linear contact: the instant the rail first pulls a wheel down, after
    /// which the model describes no real vehicle (`null` if never); absent
    /// for one-sided contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear_model_valid_until: Option<Option<f64>>,
    /// `undamped real modes` or `damped complex modes`.
    pub modal_basis: &'static str,
    /// κ₂ of the modal basis.
    pub modal_condition_number: f64,
    /// The model's name.
    pub model: String,
    /// How far, in radians, a mode's phase in the record can have drifted
    /// from the exact response's by the grid's end: the eigenvalues' error
    /// times t ([`ModalBasis::phase_accuracy`]), the largest over the
    /// run's bases (one per contact regime). It grows with the record's
    /// length: an undamped record keeps every cycle.
    pub phase_accuracy_rad: f64,
    /// Samples of the grid.
    pub samples: usize,
    /// The scenario's name.
    pub scenario: String,
    /// The grid's step, s.
    pub step: f64,
    /// Each rail link's contact summary (empty when not computed).
    pub wheels: Vec<WheelSummary>,
}

/// A channel's extremes over the grid and both limits of every breakpoint.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelExtremes {
    /// The largest value.
    pub maximum: f64,
    /// Whether it is a left limit at a jump.
    pub maximum_just_before: bool,
    /// The smallest value.
    pub minimum: f64,
    /// Whether it is a left limit at a jump.
    pub minimum_just_before: bool,
    /// The channel's name.
    pub name: String,
    /// When the maximum occurs, s.
    pub time_of_maximum: f64,
    /// When the minimum occurs, s.
    pub time_of_minimum: f64,
    /// The channel's unit.
    pub unit: &'static str,
}

/// One wheel's contact over the run.
#[derive(Clone, Debug, Serialize)]
pub struct WheelSummary {
    /// Flights (one-sided) or intervals of tension (linear).
    pub contact_lost: Vec<Flight>,
    /// One-sided contact: the largest rise of any flight, m (0 if none);
    /// of flights that rise equally but for rounding (within 10⁻⁹ of the
    /// largest), the first's, so it may be that much below the largest
    /// `contact_lost[].max_rise`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub largest_rise: Option<f64>,
    /// The rail link's name.
    pub link: String,
    /// The smallest total force, N.
    pub minimum_force: f64,
    /// The static force Q₀, N.
    pub static_force: f64,
    /// One-sided contact: the total time in the air, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_in_air: Option<f64>,
    /// When the smallest force occurs, s.
    pub time_of_minimum: f64,
    /// The largest ΔQ/Q₀ (`null` without static load).
    pub unloading_ratio: Option<f64>,
    /// When the largest rise occurs (the first of equal rises), s.
    #[serde(skip)]
    pub time_of_largest_rise: Option<f64>,
}

/// An interval in which a wheel is off the rail (or, linear, pulled).
#[derive(Clone, Debug, Serialize)]
pub struct Flight {
    /// When it ends, s (the end of the record if it does not).
    pub end: f64,
    /// One-sided: the largest rise in the flight, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_rise: Option<f64>,
    /// When it starts, s.
    pub start: f64,
    /// One-sided: when the largest rise occurs, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_of_max_rise: Option<f64>,
    /// Whether the record ends before the interval does.
    pub until_end_of_record: bool,
}

impl RunSummary {
    /// The grid's last time, s.
    pub fn end(&self) -> f64 {
        Grid { step: self.step, count: self.samples }.end()
    }
}

/// The channels named, in the order asked (a group's in catalogue order
/// where the group is named), each once; `Err` with the first name that is
/// neither a channel nor a group.
pub fn select(all: &[Channel], names: &[String]) -> Result<Vec<Channel>, String> {
    let mut chosen = vec![false; all.len()];
    let mut order: Vec<usize> = Vec::new();
    for name in names {
        let name = name.trim();
        let group = Measure::ALL.iter().find(|measure| measure.as_str() == name);
        let mut found = false;
        for (index, channel) in all.iter().enumerate() {
            if name == "all" || group == Some(&channel.measure) || channel.name == name {
                if !chosen[index] {
                    order.push(index);
                }
                chosen[index] = true;
                found = true;
            }
        }
        if !found && !GROUPS.contains(&name) {
            return Err(name.to_owned());
        }
    }
    Ok(order.into_iter().map(|index| all[index].clone()).collect())
}

/// Example channel names of a model, for messages.
pub fn example_channels(all: &[Channel]) -> Vec<String> {
    all.iter()
        .filter(|c| matches!(c.subject, Subject::Dof(0) | Subject::Sensor(0) | Subject::Link(0)))
        .map(|c| c.name.clone())
        .take(6)
        .collect()
}

/// Every channel a run in `contact` mode has: the linear model's wheels
/// never leave the rail, so it has no rise channels.
pub fn run_channels(model: &Model, contact: ContactMode) -> Result<Vec<Channel>, ReportError> {
    let system = System::new(model);
    let statics = static_equilibrium(model, &system)?;
    Ok(channels(model, &statics)
        .into_iter()
        .filter(|c| contact == ContactMode::OneSided || c.measure != Measure::Rise)
        .collect())
}

/// Without named plot channels: the chosen DOF displacements, or else the
/// first four chosen channels.
pub fn default_plot_channels(chosen: &[Channel]) -> Vec<Channel> {
    let displacements: Vec<Channel> = chosen
        .iter()
        .filter(|c| c.measure == Measure::Displacement && matches!(c.subject, Subject::Dof(_)))
        .cloned()
        .collect();
    if displacements.is_empty() { chosen.iter().take(4).cloned().collect() } else { displacements }
}

fn unknown_channel(all: &[Channel], name: String, list: Field) -> ReportError {
    ReportError::request(
        wording![list, format!(" `{name}` is neither a channel group nor a channel")],
        Some(
            format!(
                "groups: {}; channels are named like {}",
                GROUPS.join(", "),
                example_channels(all).join(", ")
            )
            .into(),
        ),
    )
}

impl RespondReport {
    /// The response of `model` to `scenario`.
    ///
    /// The whole record is held: at most [`MAX_VALUES`] values
    /// ([`RespondReport::stream`] has no such limit).
    pub fn new(model: &Model, scenario: &Scenario, request: &RespondRequest) -> Result<Self, ReportError> {
        prepare(model, scenario, request, |run| {
            let rows = request.at.as_ref().map_or(run.grid.count, Vec::len);
            if rows.saturating_mul(run.chosen.len()) > MAX_VALUES {
                return Err(ReportError::request(
                    format!(
                        "{rows} samples × {} channels = {} values is more than one run holds in memory \
                         ({MAX_VALUES})",
                        run.chosen.len(),
                        rows.saturating_mul(run.chosen.len())
                    ),
                    Some(wording![
                        "write CSV to a file or to standard output (it streams, with no limit), or choose fewer \
                         channels with ",
                        Field::Outputs,
                        ", or a larger `step` in the scenario"
                    ]),
                ));
            }
            let grid = run.grid;
            let trajectory = &run.trajectory;
            let held = |channels: &[Channel]| held_samples(trajectory, grid, channels);
            let mut response = match &request.at {
                Some(instants) => trajectory.evaluate(instants, &run.chosen),
                None => held(&run.chosen)?,
            };
            // Extremes over the grid whatever instants were asked for: they
            // describe the run.
            let summary = run.summary_with_extremes();
            let mut plotted = run.plotted_channels.as_deref().map(held).transpose()?;
            if request.absolute {
                let offsets = static_offsets(&run.chosen, &run.statics.displacement);
                add_offsets(response.values.as_mut(), &offsets);
                if let Some(plotted) = &mut plotted {
                    let offsets = static_offsets(&plotted.channels, &run.statics.displacement);
                    add_offsets(plotted.values.as_mut(), &offsets);
                }
            }
            Ok(RespondReport {
                response,
                limits: request.at.as_ref().map(|instants| instants.iter().map(|i| i.side).collect()),
                on_grid: request.at.is_none(),
                summary,
                plotted,
            })
        })
    }

    /// The run's summary alone (`respond --summary`), with the chosen
    /// channels' extremes if the request asks for them: the samples are
    /// streamed through, never held, so there is no [`MAX_VALUES`] limit.
    ///
    /// # Panics
    /// If the request asks for a plot (it needs the whole record).
    pub fn summary(
        model: &Model,
        scenario: &Scenario,
        request: &RespondRequest,
    ) -> Result<RunSummary, ReportError> {
        assert!(request.plot.is_none(), "a plot needs the whole record");
        prepare(model, scenario, request, |run| Ok(run.summary_with_extremes()))
    }

    /// [`RespondReport::summary`], and from the same modal basis each
    /// wheel's contact in the linear model (every wheel bonded), in the
    /// order of the summary's wheels: before the first lift-off the
    /// one-sided response is the linear one, which is linear in the track's
    /// heights, so its smallest forces give the scale of the track at which
    /// a wheel first lifts (a study's `critical_scale`). For a linear
    /// request the two are one run.
    ///
    /// # Panics
    /// If the request asks for a plot or leaves out the wheel contact.
    pub fn summary_and_linear_contact(
        model: &Model,
        scenario: &Scenario,
        request: &RespondRequest,
    ) -> Result<(RunSummary, Vec<SmallestForce>), ReportError> {
        prepare(model, scenario, request, |run| Ok(run.summary_and_linear_contact()))
    }

    /// [`RespondReport::summary_and_linear_contact`] on a model made ready
    /// once for every run of it ([`PreparedModel`], of this `model`): the
    /// same values, without its equations, static solve and the contact
    /// regimes' bases made again.
    ///
    /// # Panics
    /// As [`RespondReport::summary_and_linear_contact`].
    pub fn summary_and_linear_contact_in(
        model: &Model,
        prepared: &PreparedModel,
        scenario: &Scenario,
        request: &RespondRequest,
    ) -> Result<(RunSummary, Vec<SmallestForce>), ReportError> {
        let channels = checked_channels(model, request)?;
        let one_sided = |signals: &[Signal], end| Trajectory::one_sided_in(&prepared.library, signals, end);
        let statics = prepared.statics.clone();
        let bonded = Bonded::Library(&prepared.library);
        run_on(model, scenario, request, statics, channels, bonded, one_sided, |run| {
            Ok(run.summary_and_linear_contact())
        })
    }

    /// Each wheel's smallest force in the linear model (every wheel bonded)
    /// on a prepared model, in the order of the model's rail links: the
    /// values [`RespondReport::summary_and_linear_contact_in`] gives a
    /// linear request, without the rest of its summary (what a study's
    /// boundary search reads at every step).
    ///
    /// # Panics
    /// If the request is not for the linear model, or asks for a plot.
    pub fn linear_smallest_forces_in(
        model: &Model,
        prepared: &PreparedModel,
        scenario: &Scenario,
        request: &RespondRequest,
    ) -> Result<Vec<SmallestForce>, ReportError> {
        assert!(request.contact == ContactMode::Linear && request.plot.is_none(), "a linear run, no plot");
        let channels = checked_channels(model, request)?;
        let one_sided = |_: &[Signal], _| unreachable!("a linear run");
        let bonded = Bonded::Library(&prepared.library);
        run_on(model, scenario, request, prepared.statics.clone(), channels, bonded, one_sided, |run| {
            Ok(smallest_forces(&run.trajectory, run.grid, &run.wheel_forces()))
        })
    }

    /// The response on the scenario's grid, block by block, for output
    /// that streams: `writer` gets the chosen channels, then each block's
    /// times and values (at most [`railmodal_duhamel::BLOCK`] rows, in
    /// order), and the run's summary comes back. Memory is one block
    /// whatever the grid's length: no [`MAX_VALUES`] limit. The writer's
    /// first error stops the run.
    ///
    /// # Panics
    /// If the request asks for instants, extremes or a plot (each needs the
    /// whole record: use [`RespondReport::new`]).
    pub fn stream<W: RowWriter>(
        model: &Model,
        scenario: &Scenario,
        request: &RespondRequest,
        writer: &mut W,
    ) -> Result<RunSummary, StreamError<W::Error>> {
        assert!(
            request.at.is_none() && !request.extremes && request.plot.is_none(),
            "instants, extremes and plots need the whole record"
        );
        prepare(model, scenario, request, |run| {
            Ok((|| {
                writer.header(&run.chosen, run.grid)?;
                let offsets = if request.absolute {
                    static_offsets(&run.chosen, &run.statics.displacement)
                } else {
                    vec![0.0; run.chosen.len()]
                };
                let instants = run.grid.instants();
                let mut times = Vec::with_capacity(railmodal_duhamel::BLOCK);
                run.trajectory.sample_by_blocks(run.grid, &run.chosen, |start, mut values| {
                    add_offsets(values.as_mut(), &offsets);
                    times.clear();
                    times.extend((start..start + values.nrows()).map(|s| instants.time(s)));
                    writer.rows(start, &times, values.as_ref())
                })?;
                Ok(run.summary(None))
            })())
        })
        .map_err(StreamError::Report)?
        .map_err(StreamError::Write)
    }
}

/// Where [`RespondReport::stream`] puts a run's samples.
pub trait RowWriter {
    /// Why writing failed.
    type Error;
    /// Before any row: the channels, in column order, and the grid (a
    /// writer that lays out its file first needs the number of rows; one
    /// that prints times, the step).
    fn header(&mut self, channels: &[Channel], grid: railmodal_duhamel::Grid) -> Result<(), Self::Error>;
    /// A block of rows: the grid index of its first, the grid's times and
    /// samples × channels values.
    fn rows(&mut self, start: usize, times: &[f64], values: MatRef<'_, f64>) -> Result<(), Self::Error>;
}

/// Why a streamed run stopped.
#[derive(Debug)]
pub enum StreamError<E> {
    /// The run could not be computed (nothing was written).
    Report(ReportError),
    /// The writer failed.
    Write(E),
}

/// A run ready to be sampled: what the whole-record and the streamed paths
/// share.
struct Run<'a> {
    model: &'a Model,
    scenario: &'a Scenario,
    request: &'a RespondRequest,
    statics: StaticEquilibrium,
    all: Vec<Channel>,
    chosen: Vec<Channel>,
    plotted_channels: Option<Vec<Channel>>,
    grid: Grid,
    bonded: Bonded<'a>,
    trajectory: Trajectory<'a>,
}

/// Where a run's basis (every wheel on the rail) comes from.
#[derive(Clone, Copy)]
enum Bonded<'a> {
    /// Its own.
    Own(&'a ModalBasis),
    /// A [`PreparedModel`]'s library, whose sampling tables every linear
    /// run on it shares.
    Library(&'a RegimeLibrary),
}

impl<'a> Bonded<'a> {
    fn basis(self) -> &'a ModalBasis {
        match self {
            Bonded::Own(basis) => basis,
            Bonded::Library(library) => library.basis(),
        }
    }

    /// The linear model's trajectory over `signals` to `end`.
    fn linear(self, signals: &[Signal], end: f64) -> Trajectory<'a> {
        match self {
            Bonded::Own(basis) => Trajectory::new(basis, signals, end),
            Bonded::Library(library) => Trajectory::linear_in(library, signals, end),
        }
    }
}

/// Checks the request, builds the modal basis and the trajectory, and
/// hands the run to `body` (the basis lives here, the trajectory borrows
/// it).
fn prepare<R>(
    model: &Model,
    scenario: &Scenario,
    request: &RespondRequest,
    body: impl FnOnce(Run<'_>) -> Result<R, ReportError>,
) -> Result<R, ReportError> {
    // Not through a `PreparedModel`: a request's channels are judged before
    // the basis is built (a bad `outputs` is told before a defective basis).
    let system = System::new(model);
    let statics = static_equilibrium(model, &system)?;
    let channels = checked_channels(model, request)?;
    let basis = ModalBasis::new(&system)?;
    let wheels = wheels(model, &statics);
    let one_sided = |signals: &[Signal], end| Trajectory::one_sided(&basis, &system, &wheels, signals, end);
    run_on(model, scenario, request, statics, channels, Bonded::Own(&basis), one_sided, body)
}

/// A model made ready once for every run of it: its equations, static
/// equilibrium and modal basis, and the bases of the contact regimes its
/// one-sided runs meet, built when first met
/// ([`railmodal_duhamel::RegimeLibrary`]). A study whose configurations
/// share a model (its factors of the scenario alone, or a grid whose
/// scenario factors vary fastest) makes it once; each run on it gives the
/// values of a run of its own, bit for bit. Safe to share between threads.
#[derive(Debug)]
pub struct PreparedModel {
    statics: StaticEquilibrium,
    library: RegimeLibrary,
}

impl PreparedModel {
    /// `model` made ready.
    ///
    /// # Errors
    /// As a run of the model: no static equilibrium, or a modal basis that
    /// cannot be built.
    pub fn new(model: &Model) -> Result<Self, ReportError> {
        let system = System::new(model);
        let statics = static_equilibrium(model, &system)?;
        let basis = ModalBasis::new(&system)?;
        let library = RegimeLibrary::new(basis, &system, &wheels(model, &statics));
        Ok(PreparedModel { statics, library })
    }
}

/// The request's channels against the model: every channel of a run, the
/// chosen ones and those to plot.
struct Channels {
    all: Vec<Channel>,
    chosen: Vec<Channel>,
    plotted: Option<Vec<Channel>>,
}

fn checked_channels(model: &Model, request: &RespondRequest) -> Result<Channels, ReportError> {
    let all = run_channels(model, request.contact)?;
    let chosen =
        select(&all, &request.outputs).map_err(|name| unknown_channel(&all, name, Field::Outputs))?;
    if chosen.is_empty() {
        let asks_rise = request.outputs.iter().any(|name| name == "rise" || name.ends_with(":rise"));
        return Err(ReportError::request(
            wording![Field::Outputs, " selects no channel"],
            Some(if asks_rise && request.contact == ContactMode::Linear {
                // Regression: said "no sensors or links of the kind asked
                // for", though the model has wheels.
                "a wheel's rise exists only with one-sided contact, where a wheel can leave its rail".into()
            } else {
                "this model has no sensors or links of the kind asked for".into()
            }),
        ));
    }
    let plotted = match &request.plot {
        None => None,
        Some(None) => Some(default_plot_channels(&chosen)),
        Some(Some(names)) => {
            Some(select(&all, names).map_err(|name| unknown_channel(&all, name, Field::PlotChannels))?)
        }
    };
    Ok(Channels { all, chosen, plotted })
}

/// The run on `bonded` (the model's basis), its one-sided trajectory from
/// `one_sided`, handed to `body`.
#[allow(clippy::too_many_arguments)]
fn run_on<'a, R>(
    model: &'a Model,
    scenario: &'a Scenario,
    request: &'a RespondRequest,
    statics: StaticEquilibrium,
    channels: Channels,
    bonded: Bonded<'a>,
    one_sided: impl FnOnce(&[Signal], f64) -> Result<Trajectory<'a>, DuhamelError>,
    body: impl FnOnce(Run<'a>) -> Result<R, ReportError>,
) -> Result<R, ReportError> {
    let Channels { all, chosen, plotted: plotted_channels } = channels;
    let grid = Grid { step: scenario.step, count: scenario.sample_count() };
    let end = request.at.iter().flatten().map(|instant| instant.time).fold(grid.end(), f64::max);
    // The closed form evaluates e^{λt}: its phase is known to the
    // basis's phase accuracy (the solver's error in λ and the rounding of
    // λ·t, times t). Past 10⁻⁶ rad the values are no longer the
    // response's, so say so rather than print them: first for the basis
    // with every wheel on its rail, before any work, then, for a one-sided
    // run, over the regimes it met, each over its own spans.
    phase_within_reach(bonded.basis().phase_accuracy(end), end)?;
    let signals = scenario.record_signals(model);
    let trajectory = match request.contact {
        ContactMode::Linear => bonded.linear(&signals, end),
        ContactMode::OneSided => one_sided(&signals, end)?,
    };
    phase_within_reach(trajectory.phase_accuracy(end), end)?;
    body(Run { model, scenario, request, statics, all, chosen, plotted_channels, grid, bonded, trajectory })
}

impl Run<'_> {
    /// The summary, and the wheels' contact in the linear model (every
    /// wheel bonded) from the same basis.
    fn summary_and_linear_contact(&self) -> (RunSummary, Vec<SmallestForce>) {
        assert!(
            self.request.plot.is_none() && self.request.wheel_contact,
            "a study's runs: no plot, the wheels' contact"
        );
        let (summary, contact) = self.summary_and_contact();
        let linear = match self.request.contact {
            ContactMode::Linear => contact.iter().map(SmallestForce::from).collect(),
            // No wheel left its rail: the one-sided run is the linear
            // one, and so is its wheels' contact.
            ContactMode::OneSided if self.trajectory.events().is_empty() => {
                contact.iter().map(SmallestForce::from).collect()
            }
            ContactMode::OneSided => {
                let signals = self.scenario.record_signals(self.model);
                let trajectory = self.bonded.linear(&signals, self.grid.end());
                smallest_forces(&trajectory, self.grid, &self.wheel_forces())
            }
        };
        (summary, linear)
    }

    /// The summary with the extremes the request asks for, from the
    /// unloaded geometry with `absolute`.
    fn summary_with_extremes(&self) -> RunSummary {
        self.summary_and_contact().0
    }

    /// [`Run::summary_with_extremes`] and the wheels' contact it holds
    /// (empty unless the request wants it).
    fn summary_and_contact(&self) -> (RunSummary, Vec<WheelContact>) {
        let (mut summary, contact) = match (self.request.extremes, self.request.wheel_contact) {
            // Both from one pass over the grid.
            (true, true) => {
                let (peaks, contact) =
                    extremes_and_contact(&self.trajectory, self.grid, &self.chosen, &self.wheel_forces());
                (self.summary_of(Some(&peaks), &contact), contact)
            }
            (true, false) => {
                let peaks = extremes(&self.trajectory, self.grid, &self.chosen);
                (self.summary_of(Some(&peaks), &[]), Vec::new())
            }
            (false, _) => {
                let contact = self.contact();
                (self.summary_of(None, &contact), contact)
            }
        };
        if self.request.absolute
            && let Some(extremes) = &mut summary.extremes
        {
            let offsets = static_offsets(&self.chosen, &self.statics.displacement);
            for (entry, offset) in extremes.iter_mut().zip(&offsets) {
                entry.minimum += offset;
                entry.maximum += offset;
            }
        }
        (summary, contact)
    }

    /// The run's summary, with the wheel contact if the request wants it
    /// and these extremes of the chosen channels.
    fn summary(&self, peaks: Option<&[Extremes]>) -> RunSummary {
        self.summary_of(peaks, &self.contact())
    }

    /// The wheels' contact, if the request wants it.
    fn contact(&self) -> Vec<WheelContact> {
        if self.request.wheel_contact {
            wheel_contact(&self.trajectory, self.grid, &self.wheel_forces())
        } else {
            Vec::new()
        }
    }

    /// The rail links' total-force channels.
    fn wheel_forces(&self) -> Vec<Channel> {
        self.all
            .iter()
            .filter(|c| {
                c.measure == Measure::Force
                    && matches!(c.subject, Subject::Link(link) if self.model.links[link].rail().is_some())
            })
            .cloned()
            .collect()
    }

    /// The summary of these extremes and this wheel contact.
    fn summary_of(&self, peaks: Option<&[Extremes]>, contact: &[WheelContact]) -> RunSummary {
        let model = self.model;
        let trajectory = &self.trajectory;
        let end = self.grid.end();
        RunSummary::new(RunFacts {
            model,
            scenario: &self.scenario.name,
            contact_mode: self.request.contact,
            grid: self.grid,
            basis: self.bonded.basis(),
            events: trajectory.events().iter().filter(|event| event.time <= end).count(),
            regimes: trajectory.regimes().len(),
            breakpoints: trajectory.breakpoints().filter(|&t| t <= end).count(),
            phase_accuracy: trajectory.phase_accuracy(end),
            contact,
            peaks: peaks.map(|peaks| (self.chosen.as_slice(), peaks)),
        })
    }
}

/// The most a record's phases may drift, rad: beyond it the closed form's
/// values are no longer the response's, and a record is refused.
const PHASE_LIMIT: f64 = 1e-6;

/// Refuses a record whose phases can drift by more than [`PHASE_LIMIT`]
/// by `end` (NaN, from an infinite time, too), saying up to when they hold.
fn phase_within_reach(phase: f64, end: f64) -> Result<(), ReportError> {
    if phase <= PHASE_LIMIT {
        return Ok(());
    }
    Err(ReportError::request(
        format!(
            "t = {end:e} s is beyond what the closed form keeps: its phases are known to only about \
             {phase:.1e} rad there"
        ),
        Some(
            format!(
                "evaluate at times up to about {:.3e} s ({PHASE_LIMIT:e} rad of phase)",
                end * PHASE_LIMIT / phase
            )
            .into(),
        ),
    ))
}

/// What a summary is made from.
struct RunFacts<'a> {
    model: &'a Model,
    scenario: &'a str,
    contact_mode: ContactMode,
    grid: Grid,
    basis: &'a ModalBasis,
    events: usize,
    regimes: usize,
    breakpoints: usize,
    /// The largest [`ModalBasis::phase_accuracy`] at the grid's end over
    /// the run's bases (each contact regime has its own).
    phase_accuracy: f64,
    contact: &'a [WheelContact],
    peaks: Option<(&'a [Channel], &'a [Extremes])>,
}

impl RunSummary {
    fn new(facts: RunFacts<'_>) -> Self {
        let one_sided = facts.contact_mode == ContactMode::OneSided;
        let wheels: Vec<WheelSummary> = facts
            .contact
            .iter()
            .map(|wheel| {
                let rise = wheel.largest_rise();
                WheelSummary {
                    contact_lost: wheel
                        .losses
                        .iter()
                        .map(|loss| Flight {
                            end: loss.end,
                            max_rise: loss.max_rise.map(|(rise, _)| rise),
                            start: loss.start,
                            time_of_max_rise: loss.max_rise.map(|(_, time)| time),
                            until_end_of_record: loss.open,
                        })
                        .collect(),
                    largest_rise: one_sided.then(|| rise.map_or(0.0, |(rise, _)| rise)),
                    link: facts.model.links[wheel.link].name.clone(),
                    minimum_force: wheel.minimum_force,
                    static_force: wheel.static_force,
                    time_in_air: one_sided.then(|| wheel.time_lost()),
                    time_of_minimum: wheel.time_of_minimum,
                    unloading_ratio: wheel.unloading_ratio,
                    time_of_largest_rise: rise.map(|(_, time)| time),
                }
            })
            .collect();
        // The linear model's validity, plainly: the first instant at which
        // the rail would pull a wheel down, after which it is no vehicle's.
        let first_tension = wheels
            .iter()
            .filter_map(|wheel| wheel.contact_lost.first().map(|loss| (wheel.link.clone(), loss.start)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let (first_tension_wheel, linear_model_valid_until) = if one_sided {
            (None, None)
        } else {
            (
                Some(first_tension.as_ref().map(|(wheel, _)| wheel.clone())),
                Some(first_tension.map(|(_, t)| t)),
            )
        };
        RunSummary {
            breakpoints: facts.breakpoints,
            contact: facts.contact_mode.as_str(),
            contact_events: facts.events,
            contact_regimes: facts.regimes,
            extremes: facts.peaks.map(|(chosen, peaks)| {
                chosen
                    .iter()
                    .zip(peaks)
                    .map(|(channel, peak)| ChannelExtremes {
                        maximum: peak.maximum,
                        maximum_just_before: peak.maximum_before_jump,
                        minimum: peak.minimum,
                        minimum_just_before: peak.minimum_before_jump,
                        name: channel.name.clone(),
                        time_of_maximum: peak.time_of_maximum,
                        time_of_minimum: peak.time_of_minimum,
                        unit: channel.unit,
                    })
                    .collect()
            }),
            first_tension_wheel,
            linear_model_valid_until,
            modal_basis: match facts.basis.kind {
                BasisKind::Undamped => "undamped real modes",
                BasisKind::Damped => "damped complex modes",
            },
            modal_condition_number: facts.basis.condition,
            phase_accuracy_rad: facts.phase_accuracy,
            model: facts.model.name.clone(),
            samples: facts.grid.count,
            scenario: facts.scenario.to_owned(),
            step: facts.grid.step,
            wheels,
        }
    }
}

/// `before` (the left limit) or `at`.
pub fn limit_name(side: Side) -> &'static str {
    match side {
        Side::Before => "before",
        Side::After => "at",
    }
}

/// One channel's samples in the JSON.
struct ChannelSeries<'a> {
    channel: &'a Channel,
    values: &'a [f64],
}

impl Serialize for ChannelSeries<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_struct("Channel", 4)?;
        map.serialize_field("measure", self.channel.measure.as_str())?;
        map.serialize_field("name", &self.channel.name)?;
        map.serialize_field("unit", self.channel.unit)?;
        map.serialize_field("values", self.values)?;
        map.end()
    }
}

/// The channels as a sequence, without copying their values.
struct Series<'a>(&'a Response);

impl Serialize for Series<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(
            self.0
                .channels
                .iter()
                .enumerate()
                .map(|(c, channel)| ChannelSeries { channel, values: self.0.channel(c) }),
        )
    }
}

impl Serialize for RespondReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("channels", &Series(&self.response))?;
        if let Some(limits) = &self.limits {
            map.serialize_entry("limit", &limits.iter().map(|&side| limit_name(side)).collect::<Vec<_>>())?;
        }
        map.serialize_entry("model", &self.summary.model)?;
        map.serialize_entry("scenario", &self.summary.scenario)?;
        map.serialize_entry("summary", &self.summary)?;
        map.serialize_entry("t", &self.response.times)?;
        map.end()
    }
}

/// The channels on the grid, held ([`Trajectory::try_sample`]): a record
/// the machine cannot hold is a refusal with what to do. `outputs` is the
/// front end's name for the channel list.
fn held_samples(
    trajectory: &Trajectory<'_>,
    grid: Grid,
    channels: &[Channel],
) -> Result<Response, ReportError> {
    trajectory.try_sample(grid, channels).map_err(|error| {
        ReportError::request(
            error.to_string(),
            Some(wording![
                "without a plot or instants, CSV, NPZ and compact JSON stream in bounded memory; or choose fewer \
                 channels with ",
                Field::Outputs,
                ", or a larger `step` in the scenario"
            ]),
        )
    })
}

/// Each channel's static value, for `absolute`: a displacement's or a link
/// deflection's row applied to the static displacement (every rail at
/// height zero); zero for the other measures (velocities and accelerations
/// vanish at rest, a force is total already, a rise and a height are
/// absolute).
fn static_offsets(channels: &[Channel], static_displacement: &[f64]) -> Vec<f64> {
    channels
        .iter()
        .map(|channel| match channel.measure {
            Measure::Displacement | Measure::Deflection => {
                channel.row.displacement.iter().zip(static_displacement).map(|(a, q)| a * q).sum()
            }
            _ => 0.0,
        })
        .collect()
}

fn add_offsets(mut values: MatMut<'_, f64>, offsets: &[f64]) {
    for (c, &offset) in offsets.iter().enumerate() {
        if offset != 0.0 {
            for value in values.as_mut().col_mut(c).iter_mut() {
                *value += offset;
            }
        }
    }
}
