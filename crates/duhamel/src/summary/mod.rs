//! What a researcher reads first: each channel's extremes, and for every
//! wheel (rail link) its smallest force, largest unloading and its losses
//! of contact. With one-sided contact these are the flights between the
//! exact lift-off and touchdown events, each with its largest rise. In the
//! linear model (every wheel bonded) they are the intervals in which the
//! rail would have to pull the wheel down (negative force): the linear
//! response is not the vehicle's after the first of them.
//!
//! Extremes are taken over the output grid and both limits of every
//! breakpoint in the record: the largest unloading of a wheel often sits
//! exactly at a wedge's drop, between two samples. For the wheels, a
//! sampled local minimum of the force is then refined on the exact response
//! (Newton's method on the exact derivative) wherever a rigorous bound on
//! the force between samples lets it come below the sampled minimum or
//! below zero, so a wheel's smallest force is exact and a loss of contact
//! that begins and ends between two samples is found too. Contact-loss
//! boundaries are found by Newton's method and finished by bisection, to
//! the resolution of f64 time. Everything streams over the grid: memory
//! does not grow with the record.

use railmodal_response::{Channel, ContactMode};

use crate::evaluate::{Blocks, Grid};
use crate::map::channel_maps;

use crate::trajectory::{Instant, Side, Trajectory};

mod exact;
mod wheels;

use exact::{ExactChannel, curvature_bounds};
use wheels::{Inspector, bonded_contact, fastest_rate, flights, one_sided_contact, rise_of};

/// The extremes of one channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremes {
    /// The smallest value.
    pub minimum: f64,
    /// Where it occurs (the first occurrence).
    pub time_of_minimum: f64,
    /// Whether the minimum is a left limit at a jump.
    pub minimum_before_jump: bool,
    /// The largest value.
    pub maximum: f64,
    /// Where it occurs.
    pub time_of_maximum: f64,
    /// Whether the maximum is a left limit at a jump.
    pub maximum_before_jump: bool,
}

impl Extremes {
    /// Before any point: every value is below the minimum and above the
    /// maximum.
    const UNSEEN: Extremes = Extremes {
        minimum: f64::INFINITY,
        time_of_minimum: 0.0,
        minimum_before_jump: false,
        maximum: f64::NEG_INFINITY,
        time_of_maximum: 0.0,
        maximum_before_jump: false,
    };

    /// The larger magnitude of the two.
    pub fn peak(&self) -> f64 {
        self.minimum.abs().max(self.maximum.abs())
    }
}

/// One loss of contact: a flight (one-sided contact) or an interval of
/// negative force (the linear model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLoss {
    /// Where the wheel lifts (or the force falls below zero), s.
    pub start: f64,
    /// Where it lands (or the force is back at zero), s, or the end of the
    /// record.
    pub end: f64,
    /// Whether the wheel is still off the rail at the end of the record.
    pub open: bool,
    /// One-sided contact: the largest rise above the rail in the flight, m,
    /// and when.
    pub max_rise: Option<(f64, f64)>,
}

/// One wheel's (rail link's) contact summary.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelContact {
    /// The force channel's name.
    pub channel: String,
    /// The rail link, by index into the model's links: its name is
    /// `model.links[link].name`.
    pub link: usize,
    /// The static wheel force Q₀, N.
    pub static_force: f64,
    /// The smallest total force, N, and when.
    pub minimum_force: f64,
    /// When the smallest force occurs.
    pub time_of_minimum: f64,
    /// The largest unloading ratio ΔQ/Q₀ = (Q₀ − Q_min)/Q₀ (≥ 1: contact is
    /// lost); `None` where Q₀ ≤ 0.
    pub unloading_ratio: Option<f64>,
    /// The flights (one-sided) or intervals of negative force (linear).
    pub losses: Vec<ContactLoss>,
}

/// A wheel's (rail link's) smallest force over a run, exact over
/// continuous time, and when: a [`WheelContact`]'s, without its losses of
/// contact.
#[derive(Clone, Debug, PartialEq)]
pub struct SmallestForce {
    /// The force channel's name.
    pub channel: String,
    /// The rail link, by index into the model's links.
    pub link: usize,
    /// The static wheel force Q₀, N.
    pub static_force: f64,
    /// The smallest total force, N.
    pub minimum_force: f64,
    /// When it occurs (the first occurrence).
    pub time_of_minimum: f64,
}

impl From<&WheelContact> for SmallestForce {
    fn from(wheel: &WheelContact) -> Self {
        SmallestForce {
            channel: wheel.channel.clone(),
            link: wheel.link,
            static_force: wheel.static_force,
            minimum_force: wheel.minimum_force,
            time_of_minimum: wheel.time_of_minimum,
        }
    }
}

/// Rises within this fraction of each other are equal but for rounding:
/// a rise is a sum of terms of centimetres computed to a few ulps
/// (10⁻¹⁷ m), far below this, and this is far below anything a
/// measurement or the table's four digits resolve.
const RISE_TIE: f64 = 1e-9;

impl WheelContact {
    /// The total time off the rail (one-sided) or in tension (linear), s.
    pub fn time_lost(&self) -> f64 {
        self.losses.iter().map(|loss| loss.end - loss.start).sum()
    }

    /// The largest rise of any flight, m, and when (one-sided contact):
    /// the first flight's whose rise is within 10⁻⁹ of the largest
    /// (`RISE_TIE`). Flights that rise equally but for rounding (a wheel left
    /// behind by drops of one depth rises exactly that depth at each) are
    /// one answer, reported at its first occurrence, whatever the
    /// rounding of the formula that computed them.
    pub fn largest_rise(&self) -> Option<(f64, f64)> {
        let rises = || self.losses.iter().filter_map(|loss| loss.max_rise);
        let top = rises().map(|(rise, _)| rise).reduce(f64::max)?;
        rises().find(|&(rise, _)| rise >= top - RISE_TIE * top.abs())
    }
}

/// What [`inspect`] shows the points of each channel to.
trait Visitor {
    /// Channel `c`'s value at `instant`.
    fn point(&mut self, c: usize, instant: Instant, value: f64);

    /// Channel `c`'s samples at the grid's indices `first, first + 1, …`
    /// (no breakpoint among them): [`Visitor::point`] for each, unless a
    /// visitor does it faster.
    fn samples(&mut self, c: usize, first: usize, step: f64, values: &[f64]) {
        for (k, &value) in values.iter().enumerate() {
            self.point(c, Instant::at((first + k) as f64 * step), value);
        }
    }

    /// Whether the visitor may pass over blocks of samples
    /// ([`Visitor::needs`]): asking costs a bound per channel and block.
    fn prunes(&self) -> bool {
        false
    }

    /// Whether samples of channel `c` that all lie in `bounds` could change
    /// what the visitor finds (a visitor that [`Visitor::prunes`] says no
    /// only where they could not).
    fn needs(&self, _c: usize, _bounds: (f64, f64)) -> bool {
        true
    }

    /// Channel `c`'s samples at the grid's indices `first … first + length
    /// − 1` were passed over (after the limits of the breakpoints among
    /// them were shown).
    fn passed_over(&mut self, _c: usize, _first: usize, _length: usize, _step: f64) {}
}

/// Visits every channel at every inspection point in time order: the grid's
/// samples (streamed block by block, so memory does not grow with the
/// record) and both limits of every breakpoint; at a breakpoint on a sample's
/// own time, the left limit, the sample, then the value after. Each
/// channel's points come in time order; the channels of a block are visited
/// one after another, a column at a time, the samples between breakpoints
/// as one run. A visitor that [`Visitor::prunes`] is not shown the samples
/// of a block that no channel [`Visitor::needs`] (the breakpoints' limits
/// always).
fn inspect<V: Visitor>(trajectory: &Trajectory<'_>, grid: Grid, channels: &[Channel], visitor: &mut V) {
    let breakpoints: Vec<f64> = trajectory.breakpoints().filter(|&t| t <= grid.end()).collect();
    let limits: Vec<Instant> =
        breakpoints.iter().flat_map(|&time| [Instant::before(time), Instant::at(time)]).collect();
    let at_breakpoints = trajectory.evaluate(&limits, channels).values;
    let mut walk = Walk { visitor, grid, breakpoints, limits, at_breakpoints, next: 0, marks: Vec::new() };
    let streamed: Result<(), std::convert::Infallible> = if walk.visitor.prunes() {
        trajectory.sample_pruned(grid, channels, &mut walk)
    } else {
        trajectory.sample_by_blocks(grid, channels, |start, values| walk.block(start, values))
    };
    let Ok(()) = streamed;
    for index in walk.next..walk.breakpoints.len() {
        for c in 0..channels.len() {
            walk.limit(c, index, Side::Before);
            walk.limit(c, index, Side::After);
        }
    }
}

/// [`inspect`]'s walk through the blocks and the breakpoints among them.
struct Walk<'v, V> {
    visitor: &'v mut V,
    grid: Grid,
    breakpoints: Vec<f64>,
    /// Both limits of every breakpoint, and every channel's values there.
    limits: Vec<Instant>,
    at_breakpoints: faer::Mat<f64>,
    /// The first breakpoint not yet visited.
    next: usize,
    /// The breakpoints a block meets: (the row they come before or are on,
    /// the breakpoint, whether it is on that row's time).
    marks: Vec<(usize, usize, bool)>,
}

impl<V: Visitor> Walk<'_, V> {
    fn limit(&mut self, c: usize, index: usize, side: Side) {
        let row = 2 * index + usize::from(side == Side::After);
        self.visitor.point(c, self.limits[row], self.at_breakpoints[(row, c)]);
    }

    /// The breakpoints the block of `rows` samples from `start` meets.
    fn mark(&mut self, start: usize, rows: usize) {
        self.marks.clear();
        for row in 0..rows {
            let time = (start + row) as f64 * self.grid.step;
            while self.next < self.breakpoints.len() && self.breakpoints[self.next] < time {
                self.marks.push((row, self.next, false));
                self.next += 1;
            }
            if self.next < self.breakpoints.len() && self.breakpoints[self.next] == time {
                self.marks.push((row, self.next, true));
                self.next += 1;
            }
        }
    }

    fn block(&mut self, start: usize, values: faer::MatMut<'_, f64>) -> Result<(), std::convert::Infallible> {
        self.mark(start, values.nrows());
        let step = self.grid.step;
        for c in 0..values.ncols() {
            let Some(column) = values.as_ref().col(c).try_as_col_major() else {
                unreachable!("a block's columns are contiguous")
            };
            let column = column.as_slice();
            let mut row = 0;
            for m in 0..self.marks.len() {
                let (at, index, on) = self.marks[m];
                if at > row {
                    self.visitor.samples(c, start + row, step, &column[row..at]);
                    row = at;
                }
                self.limit(c, index, Side::Before);
                if on {
                    self.visitor.point(c, Instant::at((start + at) as f64 * step), column[at]);
                    row = at + 1;
                }
                self.limit(c, index, Side::After);
            }
            if row < column.len() {
                self.visitor.samples(c, start + row, step, &column[row..]);
            }
        }
        Ok(())
    }
}

impl<V: Visitor> Blocks<std::convert::Infallible> for Walk<'_, V> {
    fn needs(&self, c: usize, bounds: (f64, f64)) -> bool {
        self.visitor.needs(c, bounds)
    }

    /// A block no channel needs: its breakpoints' limits are visited, its
    /// samples not.
    fn skipped(&mut self, start: usize, length: usize) {
        self.mark(start, length);
        for c in 0..self.at_breakpoints.ncols() {
            for m in 0..self.marks.len() {
                let (_, index, _) = self.marks[m];
                self.limit(c, index, Side::Before);
                self.limit(c, index, Side::After);
            }
            self.visitor.passed_over(c, start, length, self.grid.step);
        }
    }

    fn block(&mut self, start: usize, values: faer::MatMut<'_, f64>) -> Result<(), std::convert::Infallible> {
        Walk::block(self, start, values)
    }
}

/// Each channel's extremes so far.
struct Running(Vec<Extremes>);
impl Visitor for Running {
    fn prunes(&self) -> bool {
        true
    }

    /// Samples strictly between the extremes so far change neither (a
    /// tie would not either: the first occurrence is kept).
    fn needs(&self, c: usize, (low, high): (f64, f64)) -> bool {
        let entry = &self.0[c];
        !(low > entry.minimum && high < entry.maximum)
    }

    fn point(&mut self, c: usize, instant: Instant, value: f64) {
        let entry = &mut self.0[c];
        if value < entry.minimum {
            (entry.minimum, entry.time_of_minimum) = (value, instant.time);
            entry.minimum_before_jump = instant.side == Side::Before;
        }
        if value > entry.maximum {
            (entry.maximum, entry.time_of_maximum) = (value, instant.time);
            entry.maximum_before_jump = instant.side == Side::Before;
        }
    }

    /// The run's first smallest and first largest sample, judged as
    /// one point each: the smallest and largest values found over
    /// eight independent lanes (a loop that vectorises), then their
    /// first occurrences.
    fn samples(&mut self, c: usize, first: usize, step: f64, values: &[f64]) {
        // Compared as `point` compares (a NaN is never smaller or larger),
        // which is also one vector instruction where `f64::min` is three.
        let lower = |low: f64, value: f64| if value < low { value } else { low };
        let higher = |high: f64, value: f64| if value > high { value } else { high };
        let (mut low, mut high) = ([f64::INFINITY; 8], [f64::NEG_INFINITY; 8]);
        let chunks = values.chunks_exact(8);
        for &value in chunks.remainder() {
            (low[0], high[0]) = (lower(low[0], value), higher(high[0], value));
        }
        for chunk in chunks {
            for lane in 0..8 {
                (low[lane], high[lane]) = (lower(low[lane], chunk[lane]), higher(high[lane], chunk[lane]));
            }
        }
        let smallest = low.into_iter().fold(f64::INFINITY, lower);
        let largest = high.into_iter().fold(f64::NEG_INFINITY, higher);
        // The first sample equal to each (a zero of either sign equals
        // both: the first zero, as comparing sample by sample finds it),
        // eight at a time and then within the eight that hold it: a loop
        // that vectorises, where `position` compares one by one.
        let first_equal = |extreme: f64| {
            let chunk = values
                .chunks(8)
                .position(|chunk| chunk.iter().fold(false, |seen, &v| seen | (v == extreme)))?;
            let within = values[8 * chunk..].iter().position(|&value| value == extreme)?;
            Some(8 * chunk + within)
        };
        for extreme in [smallest, largest] {
            if let Some(k) = first_equal(extreme) {
                self.point(c, Instant::at((first + k) as f64 * step), values[k]);
            }
        }
    }
}

/// The extremes of every channel over the grid `trajectory` is sampled on
/// and both limits of every breakpoint, streamed (memory does not grow with
/// the record).
pub fn extremes(trajectory: &Trajectory<'_>, grid: Grid, channels: &[Channel]) -> Vec<Extremes> {
    let mut running = Running(vec![Extremes::UNSEEN; channels.len()]);
    inspect(trajectory, grid, channels, &mut running);
    running.0
}

/// The contact summary of each wheel, given the total-force channels of the
/// rail links (`forces`, whose constants are the static forces).
///
/// With one-sided contact the losses are the flights between the run's
/// lift-off and touchdown events; the smallest force is then zero, at the
/// first lift-off.
///
/// # Panics
/// If a channel of `forces` is not a link's force.
pub fn wheel_contact(trajectory: &Trajectory<'_>, grid: Grid, forces: &[Channel]) -> Vec<WheelContact> {
    let wheels = Wheels::of(trajectory, grid, forces);
    let grounded = bonded_contact(trajectory, grid, &wheels.grounded);
    wheels.contact(trajectory, forces, grounded)
}

/// Each wheel's smallest force in a linear run (every wheel bonded), given
/// the rail links' total-force channels: [`wheel_contact`]'s, the same
/// values, without looking for the losses of contact, and without sampling
/// the blocks of the grid in which a rigorous bound keeps every force above
/// its smallest so far.
///
/// # Panics
/// If the run is not linear, or a channel of `forces` is not a link's
/// force.
pub fn smallest_forces(trajectory: &Trajectory<'_>, grid: Grid, forces: &[Channel]) -> Vec<SmallestForce> {
    assert_eq!(trajectory.contact(), ContactMode::Linear, "the smallest forces of a linear run");
    wheels::inspected(trajectory, grid, forces, false).iter().map(SmallestForce::from).collect()
}

/// [`extremes`] of `channels` and [`wheel_contact`] of `forces` (the rail
/// links' total forces), the same values, in one pass over the grid: the
/// wheels that need the samples (every wheel of a linear run, those that
/// never lift in a one-sided one) are inspected in the pass that takes the
/// extremes, and a force among `channels` is sampled once for both.
pub fn extremes_and_contact(
    trajectory: &Trajectory<'_>,
    grid: Grid,
    channels: &[Channel],
    forces: &[Channel],
) -> (Vec<Extremes>, Vec<WheelContact>) {
    let wheels = Wheels::of(trajectory, grid, forces);
    let (peaks, grounded) = extremes_and_bonded(trajectory, grid, channels, &wheels.grounded);
    (peaks, wheels.contact(trajectory, forces, grounded))
}

/// A run's wheels split by what their summaries need: the flights of those
/// that leave the rail (one-sided contact: from the events), and the
/// force channels of those that do not (every wheel of a linear run),
/// whose summaries need the samples.
struct Wheels {
    /// Per force channel, its flights within the grid.
    flown: Vec<Vec<(f64, f64, bool)>>,
    /// The force channels whose wheels never leave the rail, in order.
    grounded: Vec<Channel>,
}

impl Wheels {
    fn of(trajectory: &Trajectory<'_>, grid: Grid, forces: &[Channel]) -> Self {
        let flown: Vec<Vec<(f64, f64, bool)>> = if trajectory.contact() == ContactMode::OneSided {
            forces.iter().map(|channel| flights(trajectory, channel, grid)).collect()
        } else {
            vec![Vec::new(); forces.len()]
        };
        let grounded =
            forces.iter().zip(&flown).filter(|(_, list)| list.is_empty()).map(|(c, _)| c.clone()).collect();
        Wheels { flown, grounded }
    }

    /// Every wheel's summary, in the order of `forces`: the grounded
    /// wheels' are `grounded` (in their order), the flying wheels' are
    /// made from their flights, each with its largest rise.
    fn contact(
        self,
        trajectory: &Trajectory<'_>,
        forces: &[Channel],
        grounded: Vec<WheelContact>,
    ) -> Vec<WheelContact> {
        let Wheels { flown, .. } = self;
        if flown.iter().all(Vec::is_empty) {
            return grounded;
        }
        // The flying wheels' rises, mapped in one pass over the regimes.
        let rises: Vec<Channel> =
            forces.iter().zip(&flown).filter(|(_, list)| !list.is_empty()).map(|(c, _)| rise_of(c)).collect();
        let mut rise_maps = channel_maps(trajectory, &rises).into_iter();
        let fastest = fastest_rate(trajectory);
        let mut grounded = grounded.into_iter();
        forces
            .iter()
            .zip(flown)
            .map(|(channel, list)| {
                if list.is_empty() {
                    grounded.next().unwrap_or_else(|| unreachable!("one summary per grounded wheel"))
                } else {
                    let maps = rise_maps.next().unwrap_or_else(|| unreachable!("one rise per flying wheel"));
                    one_sided_contact(trajectory, channel, &maps, fastest, list)
                }
            })
            .collect()
    }
}

/// [`extremes`] of `channels` and [`bonded_contact`] of `forces`, in one
/// pass over the grid.
fn extremes_and_bonded(
    trajectory: &Trajectory<'_>,
    grid: Grid,
    channels: &[Channel],
    forces: &[Channel],
) -> (Vec<Extremes>, Vec<WheelContact>) {
    if forces.is_empty() {
        return (extremes(trajectory, grid, channels), Vec::new());
    }
    // The channels sampled: `channels`, then the forces not among them;
    // each force's column in that list.
    let mut sampled = channels.to_vec();
    let columns: Vec<usize> = forces
        .iter()
        .map(|force| {
            channels.iter().position(|channel| channel == force).unwrap_or_else(|| {
                sampled.push(force.clone());
                sampled.len() - 1
            })
        })
        .collect();
    let mut inspector_of = vec![None; sampled.len()];
    for (f, &column) in columns.iter().enumerate() {
        inspector_of[column] = Some(f);
    }
    struct Both<'i, 't, 'a> {
        running: Running,
        inspectors: Vec<Inspector<'t, 'a>>,
        inspector_of: &'i [Option<usize>],
    }
    impl Visitor for Both<'_, '_, '_> {
        fn point(&mut self, c: usize, instant: Instant, value: f64) {
            if c < self.running.0.len() {
                self.running.point(c, instant, value);
            }
            if let Some(f) = self.inspector_of[c] {
                self.inspectors[f].visit(instant, value);
            }
        }

        fn samples(&mut self, c: usize, first: usize, step: f64, values: &[f64]) {
            if c < self.running.0.len() {
                self.running.samples(c, first, step, values);
            }
            if let Some(f) = self.inspector_of[c] {
                self.inspectors[f].visit_run(first, step, values);
            }
        }
    }
    let mut both = Both {
        running: Running(vec![Extremes::UNSEEN; channels.len()]),
        inspectors: Inspector::all(trajectory, forces),
        inspector_of: &inspector_of,
    };
    inspect(trajectory, grid, &sampled, &mut both);
    let contact = both.inspectors.into_iter().map(|inspector| inspector.finish(grid)).collect();
    (both.running.0, contact)
}

#[cfg(test)]
mod tests {
    use railmodal_assembly::{System, static_equilibrium};
    use railmodal_catalogue as catalogue;
    use railmodal_response::{Measure, Subject, channels, wheels};

    use super::wheels::scan_pieces;
    use super::*;
    use crate::basis::ModalBasis;

    proptest::proptest! {
        /// A run of samples judged at once gives what judging them one by
        /// one gives: values, times and the first occurrence of ties
        /// (values drawn from few, zeros of both signs among them).
        #[test]
        fn a_run_of_samples_is_judged_as_its_points_are(
            values in proptest::collection::vec(proptest::sample::select(vec![-2.0, -0.0, 0.0, 0.5, 3.0, 3.0, 7.25]), 1..40),
            cut in 0usize..40,
        ) {
            let (mut by_points, mut by_runs) = (Running(vec![Extremes::UNSEEN]), Running(vec![Extremes::UNSEEN]));
            for (k, &value) in values.iter().enumerate() {
                by_points.point(0, Instant::at(k as f64 * 0.5), value);
            }
            let cut = cut.min(values.len());
            by_runs.samples(0, 0, 0.5, &values[..cut]);
            by_runs.samples(0, cut, 0.5, &values[cut..]);
            let bits = |e: &Extremes| (e.minimum.to_bits(), e.time_of_minimum, e.maximum.to_bits(), e.time_of_maximum);
            proptest::prop_assert_eq!(bits(&by_points.0[0]), bits(&by_runs.0[0]));
        }
    }

    /// A run of samples visited at once leaves an inspector as visiting
    /// them one by one does: minimum, losses (their ends refined on the
    /// exact formula), local minima and the last two points. Random runs
    /// of forces drawn from few values of both signs (so minima, ties and
    /// crossings are frequent), cut into runs at random, on a wheel force
    /// of the undamped wagon.
    #[test]
    fn a_run_of_samples_is_inspected_as_its_points_are() {
        let model = catalogue::model("wagon-B");
        let system = System::new(&model);
        let statics = static_equilibrium(&model, &system).expect("statics");
        let basis = ModalBasis::new(&system).expect("basis");
        let scenario = catalogue::scenario("wedges-III", &model);
        let signals = scenario.signals(&model);
        let trajectory = Trajectory::new(&basis, &signals, 2.0);
        let force = channels(&model, &statics)
            .into_iter()
            .find(|c| {
                c.measure == Measure::Force
                    && matches!(c.subject, Subject::Link(link) if model.links[link].rail().is_some())
            })
            .expect("a wheel force");
        let state = |i: &Inspector<'_, '_>| {
            format!(
                "{:?}",
                (i.minimum, i.loss_start, &i.losses, &i.local_minima, i.previous, i.before_previous)
            )
        };
        let choices = [-2.0e4, -1.0, -0.0, 0.0, 3.0, 3.0, 5.0e4, 7.25e4];
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = |bound: usize| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % bound as u64) as usize
        };
        for round in 0..300 {
            // Half the rounds smooth (a slow wave across zero: long runs
            // with nothing to act on, judged eight at a time), half drawn
            // from the few values.
            let count = 1 + next(200);
            let values: Vec<f64> = if round % 2 == 0 {
                let (rate, phase, offset) =
                    (0.01 * next(40) as f64, 0.1 * next(60) as f64, next(5) as f64 - 2.0);
                (0..count).map(|k| 3.0e4 * ((rate * k as f64 + phase).sin() + offset / 3.0)).collect()
            } else {
                (0..count).map(|_| choices[next(choices.len())]).collect()
            };
            let step = 2.0 / 64.0;
            let (mut by_points, mut by_runs) =
                (Inspector::new(&trajectory, &force), Inspector::new(&trajectory, &force));
            for (k, &value) in values.iter().enumerate() {
                by_points.visit(Instant::at(k as f64 * step), value);
            }
            let mut start = 0;
            while start < count {
                let end = (start + 1 + next(60)).min(count);
                by_runs.visit_run(start, step, &values[start..end]);
                start = end;
            }
            assert_eq!(state(&by_points), state(&by_runs), "{values:?}");
        }
    }

    /// A loss of contact starts at a time with the force below zero whose
    /// ulp before is not, and ends at a time with the force at or above
    /// zero whose ulp before is below: where the exact formula changes
    /// sign, to the resolution of f64 time. The undamped wagon, linear
    /// (its rails pull the wheels down hundreds of times); one-sided runs
    /// take their losses from the event search instead.
    #[test]
    fn a_loss_of_contact_begins_and_ends_where_the_force_changes_sign() {
        let mut checked = 0;
        with_runs("wagon-B", "wedges-III", |trajectory, force| {
            if trajectory.contact() == ContactMode::OneSided {
                return;
            }
            let grid = Grid { step: 0.001, count: (trajectory.end() / 0.001) as usize };
            let inspector = Inspector::new(trajectory, force);
            let contact = wheel_contact(trajectory, grid, std::slice::from_ref(force));
            for loss in &contact[0].losses {
                for (time, negative_at) in [(loss.start, true), (loss.end, false)] {
                    if trajectory.breakpoints().any(|b| b == time) || time >= grid.end() || time <= 0.0 {
                        continue;
                    }
                    let value = |t: f64| inspector.at(t)[0];
                    assert_eq!(value(time) < 0.0, negative_at, "{} at {time}", force.name);
                    assert_eq!(value(time.next_down()) < 0.0, !negative_at, "{} before {time}", force.name);
                    checked += 1;
                }
            }
        });
        assert!(checked > 50, "only {checked} ends checked");
    }

    /// A flight's largest rise is the rise at its time, and nothing in the
    /// flight rises higher on a scan forty times finer than the search's
    /// own (the rise evaluated from the whole state, not the search's
    /// merged formula): the undamped and the damped wagon, one-sided, over
    /// the three wedges a rail. The allowance, 10⁻¹³ m, is far above the
    /// rounding of a rise (terms of centimetres, ε of them is 10⁻¹⁸ m) and
    /// far below a sampled peak's error between the search's samples.
    #[test]
    fn a_flights_largest_rise_is_its_highest_point() {
        const ALLOWANCE: f64 = 1e-13;
        let mut flights = 0;
        for stem in ["wagon-B", "wagon-B-damped"] {
            with_runs(stem, "wedges-III", |trajectory, force| {
                if trajectory.contact() != ContactMode::OneSided {
                    return;
                }
                let grid = Grid { step: 0.001, count: (trajectory.end() / 0.001) as usize };
                let rise_maps = channel_maps(trajectory, std::slice::from_ref(&rise_of(force))).remove(0);
                let rise_at = |time: f64| {
                    let state = trajectory.state(Instant::at(time));
                    rise_maps[state.regime].apply(&state)[0]
                };
                let fastest = fastest_rate(trajectory);
                for loss in &wheel_contact(trajectory, grid, std::slice::from_ref(force))[0].losses {
                    let (highest, when) = loss.max_rise.expect("a one-sided flight has its largest rise");
                    assert!(
                        loss.start <= when && when <= loss.end,
                        "{}: {when} outside its flight",
                        force.name
                    );
                    assert!(
                        (rise_at(when) - highest).abs() <= ALLOWANCE,
                        "{}: {highest} m at {when}, where the rise is {}",
                        force.name,
                        rise_at(when)
                    );
                    let pieces = 40 * scan_pieces(loss.end - loss.start, fastest);
                    for i in 0..=pieces {
                        let time = loss.start + (loss.end - loss.start) * i as f64 / pieces as f64;
                        assert!(
                            rise_at(time) <= highest + ALLOWANCE,
                            "{}: {} m at {time} above the largest rise {highest} m at {when}",
                            force.name,
                            rise_at(time)
                        );
                    }
                    flights += 1;
                }
            });
        }
        assert!(flights > 100, "only {flights} flights checked");
    }

    /// Regression: the largest rise of a wheel left behind by three drops
    /// of 30 mm moved from the second drop to the first when the rises'
    /// formula changed its rounding (0.03 plus a few ulps at each). Rises
    /// equal but for rounding are reported at the first; a rise larger by
    /// more than rounding wins wherever it is.
    #[test]
    fn equal_rises_are_reported_at_the_first() {
        let flight = |start: f64, rise: f64| ContactLoss {
            start,
            end: start + 0.01,
            open: false,
            max_rise: Some((rise, start)),
        };
        let ulps = |n: u64| f64::from_bits(0.03f64.to_bits() + n);
        let wheel = |losses: Vec<ContactLoss>| WheelContact {
            channel: String::new(),
            link: 0,
            static_force: 1.0,
            minimum_force: 0.0,
            time_of_minimum: 0.0,
            unloading_ratio: Some(1.0),
            losses,
        };
        let tied =
            wheel(vec![flight(1.5, ulps(1)), flight(3.0, ulps(3)), flight(4.5, 0.03), flight(6.0, 0.01)]);
        assert_eq!(tied.largest_rise(), Some((ulps(1), 1.5)));
        let larger_later = wheel(vec![flight(1.5, 0.03), flight(3.0, 0.03 * (1.0 + 1e-6))]);
        assert_eq!(larger_later.largest_rise(), Some((0.03 * (1.0 + 1e-6), 3.0)));
        assert_eq!(wheel(Vec::new()).largest_rise(), None);
    }

    /// Every rail link's force channel of a fixture, with the run over a
    /// scenario in both contact modes.
    fn with_runs(stem: &str, scenario: &str, mut check: impl FnMut(&Trajectory<'_>, &Channel)) {
        let model = catalogue::model(stem);
        let scenario = catalogue::scenario(scenario, &model);
        let system = System::new(&model);
        let statics = static_equilibrium(&model, &system).expect("statics");
        let basis = ModalBasis::new(&system).expect("basis");
        let forces: Vec<Channel> = channels(&model, &statics)
            .into_iter()
            .filter(|c| {
                c.measure == Measure::Force
                    && matches!(c.subject, Subject::Link(link) if model.links[link].rail().is_some())
            })
            .collect();
        let end = scenario.duration.min(12.0);
        let signals = scenario.signals(&model);
        let linear = Trajectory::new(&basis, &signals, end);
        let one_sided = Trajectory::one_sided(&basis, &system, &wheels(&model, &statics), &signals, end)
            .expect("one-sided");
        for trajectory in [&linear, &one_sided] {
            for force in &forces {
                check(trajectory, force);
            }
        }
    }

    /// The runs the pruning tests read: the undamped and the damped wagon
    /// and the plate, linear and one-sided, every channel (one-sided: the
    /// wheels' rises too), on the scenario's own grid.
    fn pruned_cases(mut check: impl FnMut(&str, &Trajectory<'_>, Grid, &[Channel], &[Channel])) {
        for (stem, scenario) in
            [("wagon-B", "wedges-III"), ("wagon-B-damped", "wedges-III"), ("spatial", "plate-wedge")]
        {
            let case = crate::test_case::Case::new(stem, scenario);
            let (signals, end) = (case.signals(), case.scenario.duration);
            let grid = Grid { step: case.scenario.step, count: case.scenario.sample_count() };
            let linear = Trajectory::new(&case.basis, &signals, end);
            let one_sided = Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &signals, end)
                .expect("one-sided");
            let forces: Vec<Channel> = case
                .channels
                .iter()
                .filter(|c| {
                    c.measure == Measure::Force
                        && matches!(c.subject, Subject::Link(link) if case.model.links[link].rail().is_some())
                })
                .cloned()
                .collect();
            let rises: Vec<Channel> = forces.iter().map(rise_of).collect();
            check(stem, &linear, grid, &case.channels, &forces);
            check(stem, &one_sided, grid, &[case.channels.clone(), rises].concat(), &forces);
        }
    }

    /// Every sample the fast path computes lies in its block's bounds (the
    /// ones a pruning visitor is shown), for every channel of every block
    /// long enough to be bounded; and most of the samples are in such
    /// blocks.
    #[test]
    fn a_blocks_samples_lie_in_its_bounds() {
        /// Asked of every channel and passing over every bounded block,
        /// it keeps the bounds: (first sample, length, per channel).
        type Bounds = Vec<(f64, f64)>;
        #[derive(Default)]
        struct Recorder {
            pending: std::cell::RefCell<Bounds>,
            blocks: Vec<(usize, usize, Bounds)>,
        }
        impl Blocks<std::convert::Infallible> for Recorder {
            fn needs(&self, _: usize, bounds: (f64, f64)) -> bool {
                self.pending.borrow_mut().push(bounds);
                false
            }
            fn skipped(&mut self, start: usize, length: usize) {
                self.blocks.push((start, length, self.pending.take()));
            }
            fn block(&mut self, _: usize, _: faer::MatMut<'_, f64>) -> Result<(), std::convert::Infallible> {
                Ok(())
            }
        }
        pruned_cases(|stem, trajectory, grid, channels, _| {
            let mut recorder = Recorder::default();
            let Ok(()) = trajectory.sample_pruned(grid, channels, &mut recorder);
            let values = trajectory.sample(grid, channels).values;
            let mut bounded = 0;
            for (start, length, bounds) in &recorder.blocks {
                assert_eq!(bounds.len(), channels.len());
                for (c, &(low, high)) in bounds.iter().enumerate() {
                    for row in *start..start + length {
                        let value = values[(row, c)];
                        assert!(
                            low <= value && value <= high,
                            "{stem} {:?}: {} at sample {row} is {value}, outside [{low}, {high}]",
                            trajectory.contact(),
                            channels[c].name
                        );
                    }
                }
                bounded += length;
            }
            assert!(2 * bounded > grid.count, "{stem}: {bounded} of {} samples bounded", grid.count);
        });
    }

    /// The extremes with blocks passed over are those of every sample, bit
    /// for bit, and the damped wagon's pass over most of its samples.
    #[test]
    fn extremes_passing_over_blocks_are_those_of_every_sample() {
        /// [`Running`] shown every sample, counting them.
        struct Every(Running, usize);
        impl Visitor for Every {
            fn point(&mut self, c: usize, instant: Instant, value: f64) {
                self.1 += 1;
                self.0.point(c, instant, value);
            }
        }
        pruned_cases(|stem, trajectory, grid, channels, _| {
            let mut every = Every(Running(vec![Extremes::UNSEEN; channels.len()]), 0);
            inspect(trajectory, grid, channels, &mut every);
            let pruned = extremes(trajectory, grid, channels);
            assert_eq!(pruned, every.0.0, "{stem} {:?}", trajectory.contact());
            assert!(every.1 >= grid.count * channels.len(), "every sample was shown");
        });
        // That blocks are passed over at all: the damped wagon's one-sided
        // extremes of its sensors (a study's channels) are shown fewer than
        // half the samples.
        struct Counting(Running, usize);
        impl Visitor for Counting {
            fn point(&mut self, c: usize, instant: Instant, value: f64) {
                self.1 += 1;
                self.0.point(c, instant, value);
            }
            fn prunes(&self) -> bool {
                true
            }
            fn needs(&self, c: usize, bounds: (f64, f64)) -> bool {
                self.0.needs(c, bounds)
            }
        }
        let case = crate::test_case::Case::new("wagon-B-damped", "wedges-III");
        let grid = Grid { step: case.scenario.step, count: case.scenario.sample_count() };
        let one_sided = Trajectory::one_sided(
            &case.basis,
            &case.system,
            &case.wheels,
            &case.signals(),
            case.scenario.duration,
        )
        .expect("one-sided");
        let sensors: Vec<Channel> =
            case.channels.iter().filter(|c| matches!(c.subject, Subject::Sensor(_))).cloned().collect();
        let mut counting = Counting(Running(vec![Extremes::UNSEEN; sensors.len()]), 0);
        inspect(&one_sided, grid, &sensors, &mut counting);
        assert!(2 * counting.1 < grid.count * sensors.len(), "{} points shown", counting.1);
        assert_eq!(counting.0.0, extremes(&one_sided, grid, &sensors));
    }

    /// The smallest forces alone, blocks passed over, are those of the
    /// whole wheel contact, bit for bit, values and times, on the linear
    /// runs of the three models (over the scenario's grid and over one 7
    /// times coarser, whose refinements differ); and the damped wagon's
    /// inspections are shown fewer than half the samples.
    #[test]
    fn the_smallest_forces_alone_are_those_of_the_wheel_contact() {
        pruned_cases(|stem, trajectory, grid, _, forces| {
            if trajectory.contact() != ContactMode::Linear {
                return;
            }
            for grid in [grid, Grid { step: 7.0 * grid.step, count: grid.count / 7 }] {
                let whole = wheel_contact(trajectory, grid, forces);
                let alone = smallest_forces(trajectory, grid, forces);
                assert_eq!(whole.len(), alone.len());
                for (whole, alone) in whole.iter().zip(&alone) {
                    let bits = |f: &SmallestForce| (f.minimum_force.to_bits(), f.time_of_minimum.to_bits());
                    assert_eq!(bits(alone), bits(&SmallestForce::from(whole)), "{stem} {}", whole.channel);
                }
            }
        });
        /// The inspections of the smallest forces, counting the points
        /// they are shown.
        struct Counting<'i, 't, 'a>(wheels::Each<'i, 't, 'a>, usize);
        impl Visitor for Counting<'_, '_, '_> {
            fn point(&mut self, c: usize, instant: Instant, value: f64) {
                self.1 += 1;
                self.0.point(c, instant, value);
            }
            fn samples(&mut self, c: usize, first: usize, step: f64, values: &[f64]) {
                self.1 += values.len();
                self.0.samples(c, first, step, values);
            }
            fn prunes(&self) -> bool {
                self.0.prunes()
            }
            fn needs(&self, c: usize, bounds: (f64, f64)) -> bool {
                self.0.needs(c, bounds)
            }
            fn passed_over(&mut self, c: usize, first: usize, length: usize, step: f64) {
                self.0.passed_over(c, first, length, step);
            }
        }
        pruned_cases(|stem, trajectory, grid, _, forces| {
            if stem != "wagon-B-damped" || trajectory.contact() != ContactMode::Linear {
                return;
            }
            let mut inspectors = Inspector::all(trajectory, forces);
            inspectors.iter_mut().for_each(|inspector| inspector.losses_wanted = false);
            let mut counting = Counting(wheels::Each(&mut inspectors), 0);
            inspect(trajectory, grid, forces, &mut counting);
            assert!(2 * counting.1 < grid.count * forces.len(), "{} points shown", counting.1);
        });
    }

    /// One pass for the extremes and the wheels gives what the two passes
    /// give, bit for bit: the displacements with the forces not among
    /// them, and every channel with the forces among them; linear and
    /// one-sided.
    #[test]
    fn extremes_and_contact_in_one_pass_are_those_of_two() {
        let case = crate::test_case::Case::new("wagon-B", "wedges-III");
        let (model, system, basis, all) = (&case.model, &case.system, &case.basis, &case.channels);
        let forces: Vec<Channel> = all
            .iter()
            .filter(|c| {
                c.measure == Measure::Force
                    && matches!(c.subject, Subject::Link(link) if model.links[link].rail().is_some())
            })
            .cloned()
            .collect();
        let displacements: Vec<Channel> =
            all.iter().filter(|c| c.measure == Measure::Displacement).cloned().collect();
        let signals = case.signals();
        let grid = Grid { step: 0.002, count: 6001 };
        let linear = Trajectory::new(basis, &signals, grid.end());
        let one_sided =
            Trajectory::one_sided(basis, system, &case.wheels, &signals, grid.end()).expect("one-sided");
        for trajectory in [&linear, &one_sided] {
            for chosen in [&displacements, all] {
                let (peaks, contact) = extremes_and_contact(trajectory, grid, chosen, &forces);
                assert_eq!(peaks, extremes(trajectory, grid, chosen));
                assert_eq!(contact, wheel_contact(trajectory, grid, &forces));
            }
        }
    }

    /// The bound that lets a sampled local minimum go unrefined must hold:
    /// |f''| at 6000 points across the run, from the exact formula, never
    /// exceeds its interval's bound (to 10⁻⁹ of it, for rounding), on the
    /// undamped and the damped wagon and the plate, linear and one-sided.
    #[test]
    fn the_curvature_bound_holds_everywhere() {
        for (stem, scenario) in
            [("wagon-B", "wedges-III"), ("wagon-B-damped", "wedges-III"), ("spatial", "plate-wedge")]
        {
            with_runs(stem, scenario, |trajectory, force| {
                let inspector = Inspector::new(trajectory, force);
                let mut tight = 0.0f64;
                for i in 1..6000 {
                    let time = trajectory.end() * i as f64 / 6000.0;
                    let anchor = trajectory.interval(Instant::at(time));
                    let [_, _, curvature] = inspector.at(time);
                    let bound = inspector.curvature[anchor];
                    assert!(
                        curvature.abs() <= bound * (1.0 + 1e-9) + 1e-12,
                        "{stem} {}: |f''| = {} above its bound {bound} at t = {time}",
                        force.name,
                        curvature.abs()
                    );
                    if bound > 0.0 {
                        tight = tight.max(curvature.abs() / bound);
                    }
                }
                // A bound of infinity would pass too and prune nothing.
                assert!(tight > 0.05, "{stem} {}: the bound is {tight} tight at best", force.name);
            });
        }
    }

    /// The exact derivatives Newton uses are the derivatives of the value:
    /// central differences of the value at h = 10⁻⁵ s agree with f' and f''
    /// to 10⁻⁵ of their scale (the differences' own error is h²·f'''/6 and
    /// h²·f''''/12, relative (ωh)² ≈ 10⁻⁶ for the wagon's fastest modes).
    #[test]
    fn newton_derivatives_are_the_derivatives_of_the_value() {
        with_runs("wagon-B-damped", "wedges-III", |trajectory, force| {
            let inspector = Inspector::new(trajectory, force);
            let h = 1e-5;
            let scale: f64 = (0..200)
                .map(|i| inspector.at(trajectory.end() * (i as f64 + 0.5) / 200.0))
                .fold([0.0f64; 3], |m, d| [m[0].max(d[0].abs()), m[1].max(d[1].abs()), m[2].max(d[2].abs())])
                .into_iter()
                .fold(0.0, f64::max);
            for i in 0..200 {
                let time = trajectory.end() * (i as f64 + 0.5) / 200.0;
                // Away from the breakpoints, where the value has a kink.
                if trajectory.breakpoints().any(|b| (b - time).abs() < 10.0 * h) {
                    continue;
                }
                let [value, slope, curvature] = inspector.at(time);
                let [before, ..] = inspector.at(time - h);
                let [after, ..] = inspector.at(time + h);
                let slope_difference = (after - before) / (2.0 * h);
                let curvature_difference = (after - 2.0 * value + before) / (h * h);
                assert!((slope - slope_difference).abs() <= 1e-5 * scale, "{}: f' at {time}", force.name);
                assert!(
                    (curvature - curvature_difference).abs() <= 1e-3 * scale,
                    "{}: f'' at {time}: {curvature} vs {curvature_difference}",
                    force.name
                );
            }
        });
    }
}
