//! One wheel over the grid: its smallest force, refined on the exact
//! response wherever a rigorous bound lets the force between samples come
//! below the sampled minimum or below zero; its losses of contact (in the
//! linear model) or flights (one-sided), with their largest rise.

use railmodal_response::{Channel, ChannelRow, Measure, Subject};
use railmodal_roots::newton_minimum;

use crate::contact::ContactEventKind;
use crate::evaluate::Grid;
use crate::map::{OutputMap, channel_maps};
use crate::trajectory::{Instant, Trajectory};

use super::*;

/// The link whose force `channel` is.
fn force_link(channel: &Channel) -> usize {
    match (channel.measure, channel.subject) {
        (Measure::Force, Subject::Link(link)) => link,
        _ => panic!("wheel_contact: `{}` is not a link's force", channel.name),
    }
}

/// A wheel's flights within the grid, from the run's events: (lift-off,
/// touchdown or the grid's end, open).
pub(super) fn flights(trajectory: &Trajectory<'_>, channel: &Channel, grid: Grid) -> Vec<(f64, f64, bool)> {
    let Subject::Link(link) = channel.subject else { return Vec::new() };
    let Some(wheel) = trajectory.wheels().iter().position(|wheel| wheel.link == link) else {
        return Vec::new();
    };
    let mut list = Vec::new();
    let mut start: Option<f64> = None;
    for event in trajectory.events().iter().filter(|event| event.wheel == wheel) {
        if event.time > grid.end() {
            break;
        }
        match (event.kind, start) {
            (ContactEventKind::LiftOff, None) => start = Some(event.time),
            (ContactEventKind::Touchdown, Some(begin)) => {
                list.push((begin, event.time, false));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(begin) = start {
        list.push((begin, grid.end(), true));
    }
    list
}

/// The rise channel (the wheel's height above its rail) of a rail link's
/// force channel.
pub(super) fn rise_of(force: &Channel) -> Channel {
    Channel {
        name: String::new(),
        measure: Measure::Rise,
        subject: force.subject,
        unit: "m",
        row: ChannelRow::zero(force.row.displacement.len(), force.row.input.len()),
    }
}

/// The scan of a flight `span` seconds long: pieces shorter than a tenth of
/// the trajectory's fastest period (`fastest`, the largest |λ| of any
/// regime), at least 8.
pub(super) fn scan_pieces(span: f64, fastest: f64) -> usize {
    ((span * fastest / 0.6).ceil() as usize).clamp(8, 100_000)
}

/// The largest |λ| of any regime of `trajectory`.
pub(super) fn fastest_rate(trajectory: &Trajectory<'_>) -> f64 {
    (0..trajectory.regimes().len()).fold(1e-9, |fastest, index| {
        trajectory.regime_basis(index).eigenvalues.iter().map(|lambda| lambda.norm()).fold(fastest, f64::max)
    })
}

/// The summary of a wheel that flies: its flights, each with its largest
/// rise. `rise_maps` are its rise's map in every regime; `fastest` is
/// [`fastest_rate`].
pub(super) fn one_sided_contact(
    trajectory: &Trajectory<'_>,
    channel: &Channel,
    rise_maps: &[OutputMap],
    fastest: f64,
    flights: Vec<(f64, f64, bool)>,
) -> WheelContact {
    let rise = ExactChannel::new(trajectory, rise_maps);
    // A scan finer than a tenth of the fastest period, then Newton's method
    // on the exact derivative about the highest sample (golden section
    // where Newton cannot settle: a kink or two maxima in the bracket).
    let fall = |time: f64| rise.at(time).map(|derivative| -derivative);
    let losses: Vec<ContactLoss> = flights
        .into_iter()
        .map(|(start, end, open)| {
            let pieces = scan_pieces(end - start, fastest);
            let spacing = (end - start) / pieces as f64;
            let (mut best_time, mut best) = (start, rise.at(start)[0]);
            for i in 1..=pieces {
                let time = if i == pieces { end } else { start + i as f64 * spacing };
                let value = rise.at(time)[0];
                if value > best {
                    (best_time, best) = (time, value);
                }
            }
            let low = (best_time - spacing).max(start);
            let high = (best_time + spacing).min(end);
            let (time, negative) = newton_minimum(&fall, low, best_time, high);
            let max_rise = if -negative > best { (-negative, time) } else { (best, best_time) };
            ContactLoss { start, end, open, max_rise: Some((max_rise.0.max(0.0), max_rise.1)) }
        })
        .collect();
    let static_force = channel.row.constant;
    WheelContact {
        channel: channel.name.clone(),
        link: force_link(channel),
        static_force,
        minimum_force: 0.0,
        time_of_minimum: losses.first().map_or(0.0, |loss| loss.start),
        unloading_ratio: (static_force > 0.0).then_some(1.0),
        losses,
    }
}

/// The linear model's contact summary (and that of wheels that never lift
/// in a one-sided run): the smallest force refined between samples, and the
/// intervals of negative force.
///
/// The forces are streamed over the grid block by block (memory does not
/// grow with the record) and inspected at every sample and both limits of
/// every breakpoint. A sampled local minimum is refined on the exact
/// response only if it can matter: between two inspection points a, b of
/// one interval of the trajectory the force is at least
/// `min(f_a, f_b) − F″·(b − a)²/8`, with F″ a rigorous bound on |f''|
/// there ([`curvature_bounds`]); a local minimum whose bound is neither
/// below the sampled minimum nor below zero can change neither the
/// smallest force nor the losses of contact, and is skipped.
pub(super) fn bonded_contact(
    trajectory: &Trajectory<'_>,
    grid: Grid,
    forces: &[Channel],
) -> Vec<WheelContact> {
    inspected(trajectory, grid, forces, true)
}

/// The inspections of `forces` over the grid, finished: [`bonded_contact`]
/// if `losses_wanted`, else its smallest forces and their times alone, the
/// same values (their losses are not looked for, and the blocks of the grid
/// in which every force lies above its smallest so far are not sampled).
pub(super) fn inspected(
    trajectory: &Trajectory<'_>,
    grid: Grid,
    forces: &[Channel],
    losses_wanted: bool,
) -> Vec<WheelContact> {
    if forces.is_empty() {
        return Vec::new();
    }
    let mut inspectors = Inspector::all(trajectory, forces);
    inspectors.iter_mut().for_each(|inspector| inspector.losses_wanted = losses_wanted);
    inspect(trajectory, grid, forces, &mut Each(&mut inspectors));
    inspectors.into_iter().map(|inspector| inspector.finish(grid)).collect()
}

/// Every force's inspection shown its points.
pub(super) struct Each<'i, 't, 'a>(pub(super) &'i mut [Inspector<'t, 'a>]);

impl Visitor for Each<'_, '_, '_> {
    fn point(&mut self, c: usize, instant: Instant, value: f64) {
        self.0[c].visit(instant, value);
    }

    fn samples(&mut self, c: usize, first: usize, step: f64, values: &[f64]) {
        self.0[c].visit_run(first, step, values);
    }

    /// Inspections of the smallest force alone may pass over blocks.
    fn prunes(&self) -> bool {
        self.0.iter().all(|inspector| !inspector.losses_wanted)
    }

    /// The samples are needed unless all of them, and the exact force
    /// between them (the bounds hold over continuous time), lie above the
    /// smallest force so far: then neither they nor a refinement of a
    /// local minimum among them can lower it.
    fn needs(&self, c: usize, (low, _): (f64, f64)) -> bool {
        // Not above (NaN included) is needed.
        low.partial_cmp(&self.0[c].minimum.0) != Some(std::cmp::Ordering::Greater)
    }

    /// The block's last two samples, from the exact formula, are the last
    /// two points: a local minimum on the block's edge is still seen.
    fn passed_over(&mut self, c: usize, first: usize, length: usize, step: f64) {
        let inspector = &mut self.0[c];
        let point = |k: usize| {
            let time = (first + k) as f64 * step;
            (Instant::at(time), inspector.at(time)[0])
        };
        let (before, last) = (point(length - 2), point(length - 1));
        (inspector.before_previous, inspector.previous) = (Some(before), Some(last));
    }
}

/// One wheel force's inspection, point by point in time order.
pub(super) struct Inspector<'t, 'a> {
    pub(super) trajectory: &'t Trajectory<'a>,
    pub(super) channel: &'t Channel,
    /// The channel's exact values and derivatives: the refinements
    /// evaluate it thousands of times.
    pub(super) exact: ExactChannel<'t, 'a>,
    /// Per anchor of the trajectory: a bound on |f''| over its interval.
    pub(super) curvature: Vec<f64>,
    /// The last two points.
    pub(super) previous: Option<(Instant, f64)>,
    pub(super) before_previous: Option<(Instant, f64)>,
    /// The smallest sampled value and when (the first occurrence).
    pub(super) minimum: (f64, f64),
    pub(super) loss_start: Option<f64>,
    pub(super) losses: Vec<ContactLoss>,
    /// Sampled local minima: (before, here, after) with their values.
    pub(super) local_minima: Vec<[(Instant, f64); 3]>,
    /// Whether the losses of contact are looked for (else the smallest
    /// force alone).
    pub(super) losses_wanted: bool,
}

impl<'t, 'a> Inspector<'t, 'a> {
    /// The inspections of `channels`, their maps and bounds built in one
    /// pass over the regimes and one over the anchors.
    pub(super) fn all(trajectory: &'t Trajectory<'a>, channels: &'t [Channel]) -> Vec<Self> {
        let maps = channel_maps(trajectory, channels);
        let curvature = curvature_bounds(trajectory, &maps);
        channels
            .iter()
            .zip(maps.iter().zip(curvature))
            .map(|(channel, (maps, curvature))| Inspector {
                trajectory,
                channel,
                exact: ExactChannel::new(trajectory, maps),
                curvature,
                previous: None,
                before_previous: None,
                minimum: (f64::INFINITY, 0.0),
                loss_start: None,
                losses: Vec::new(),
                local_minima: Vec::new(),
                losses_wanted: true,
            })
            .collect()
    }

    /// One channel's inspection.
    #[cfg(test)]
    pub(super) fn new(trajectory: &'t Trajectory<'a>, channel: &'t Channel) -> Self {
        let mut all = Self::all(trajectory, std::slice::from_ref(channel));
        all.pop().unwrap_or_else(|| unreachable!("one inspection per channel"))
    }

    /// The force and its first two derivatives at `time` (just after it
    /// at a breakpoint).
    pub(super) fn at(&self, time: f64) -> [f64; 3] {
        self.exact.at(time)
    }

    pub(super) fn visit(&mut self, here: Instant, value: f64) {
        if value < self.minimum.0 {
            self.minimum = (value, here.time);
        }
        // A force below zero starts a loss only where losses are looked for.
        let negative = self.losses_wanted && value < 0.0;
        match (self.loss_start, negative, self.previous) {
            (None, true, None) => self.loss_start = Some(here.time),
            (None, true, Some(before)) => {
                self.loss_start = Some(crossing(&|t| self.at(t), before, (here, value), true));
            }
            (Some(begin), false, Some(before)) => {
                let end = crossing(&|t| self.at(t), before, (here, value), false);
                self.losses.push(ContactLoss { start: begin, end, open: false, max_rise: None });
                self.loss_start = None;
            }
            _ => {}
        }
        if let (Some(before), Some(middle)) = (self.before_previous, self.previous)
            && middle.1 < before.1
            && middle.1 <= value
            && before.0.time < middle.0.time
            && middle.0.time < here.time
        {
            self.local_minima.push([before, middle, (here, value)]);
        }
        self.before_previous = self.previous;
        self.previous = Some((here, value));
    }

    /// [`Inspector::visit`] for the samples at the grid's indices `first,
    /// first + 1, …` (no breakpoint among them), in a loop that stays out
    /// of `visit` until a sample is one it would act on: a new smallest
    /// value, a change of sign, or a sampled local minimum. The first two
    /// samples may follow a breakpoint's limits and take `visit` itself.
    pub(super) fn visit_run(&mut self, first: usize, step: f64, values: &[f64]) {
        let instant = |k: usize| Instant::at((first + k) as f64 * step);
        let head = values.len().min(2);
        for (k, &value) in values[..head].iter().enumerate() {
            self.visit(instant(k), value);
        }
        // From here on the last two points are samples of this run, so
        // their times increase strictly, as `visit`'s local minimum asks.
        let acts = |minimum: f64, (before, middle, value): (f64, f64, f64)| {
            (value < minimum) | ((value < 0.0) != (middle < 0.0)) | ((middle < before) & (middle <= value))
        };
        let mut acted_at = head;
        let mut k = head;
        while k < values.len() {
            let end = (k + 8).min(values.len());
            // Eight samples judged at once, without branches (a loop that
            // vectorises): most are none `visit` would act on, and the
            // smallest value, the only state the test reads, changes only
            // where it acts.
            if end - k == 8 {
                let (minimum, window) = (self.minimum.0, &values[k - 2..end]);
                let mut any = false;
                for lane in 0..8 {
                    any |= acts(minimum, (window[lane], window[lane + 1], window[lane + 2]));
                }
                if !any {
                    k = end;
                    continue;
                }
            }
            for j in k..end {
                let (before, middle, value) = (values[j - 2], values[j - 1], values[j]);
                if acts(self.minimum.0, (before, middle, value)) {
                    if acted_at < j {
                        self.before_previous = Some((instant(j - 2), before));
                        self.previous = Some((instant(j - 1), middle));
                    }
                    self.visit(instant(j), value);
                    acted_at = j + 1;
                }
            }
            k = end;
        }
        let n = values.len();
        if acted_at < n {
            self.before_previous = Some((instant(n - 2), values[n - 2]));
            self.previous = Some((instant(n - 1), values[n - 1]));
        }
    }

    /// The lower bound of the force between two inspection points of one
    /// interval of the trajectory.
    fn lower_bound(&self, (a, f_a): (Instant, f64), (b, f_b): (Instant, f64)) -> f64 {
        let anchor = self.trajectory.interval(Instant::at(0.5 * (a.time + b.time)));
        let span = b.time - a.time;
        f_a.min(f_b) - self.curvature[anchor] * span * span / 8.0
    }

    pub(super) fn finish(mut self, grid: Grid) -> WheelContact {
        if let Some(begin) = self.loss_start {
            self.losses.push(ContactLoss { start: begin, end: grid.end(), open: true, max_rise: None });
        }
        let (sampled_minimum, sampled_time) = self.minimum;
        let (mut minimum_force, mut time_of_minimum) = (sampled_minimum, sampled_time);
        // Rounding in the exact formula: a candidate within this of the
        // sampled minimum is refined anyway.
        let allowance = 1e-9 * sampled_minimum.abs().max(self.channel.row.constant.abs());
        // Below this a local minimum could hold the smallest force or a dip
        // below zero.
        let threshold = sampled_minimum.max(0.0) + allowance;
        let mut extra = Vec::new();
        for &[before, here, after] in &self.local_minima {
            let bound = self.lower_bound(before, here).min(self.lower_bound(here, after));
            if bound >= threshold {
                continue;
            }
            let (time, force) = newton_minimum(&|t| self.at(t), before.0.time, here.0.time, after.0.time);
            if force < minimum_force {
                (minimum_force, time_of_minimum) = (force, time);
            }
            if self.losses_wanted && force < 0.0 && before.1 >= 0.0 && here.1 >= 0.0 && after.1 >= 0.0 {
                let bottom = (Instant::at(time), force);
                extra.push(ContactLoss {
                    start: crossing(&|t| self.at(t), before, bottom, true),
                    end: crossing(&|t| self.at(t), bottom, after, false),
                    open: false,
                    max_rise: None,
                });
            }
        }
        let mut losses = self.losses;
        losses.extend(extra);
        losses.sort_by(|a, b| a.start.total_cmp(&b.start));
        let static_force = self.channel.row.constant;
        WheelContact {
            channel: self.channel.name.clone(),
            link: force_link(self.channel),
            static_force,
            minimum_force,
            time_of_minimum,
            unloading_ratio: (static_force > 0.0).then(|| (static_force - minimum_force) / static_force),
            losses,
        }
    }
}

/// Where a force changes sign between two inspection points: at the jump
/// if both are limits of the same breakpoint, otherwise the first f64 time
/// with the new sign ([`railmodal_roots::newton_crossing`] on the exact
/// response; `falling`: from ≥ 0 to < 0).
fn crossing(at: &dyn Fn(f64) -> [f64; 3], from: (Instant, f64), to: (Instant, f64), falling: bool) -> f64 {
    railmodal_roots::newton_crossing(at, (from.0.time, from.1), (to.0.time, to.1), falling)
}
