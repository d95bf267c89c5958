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
//! exactly at a wedge's drop, between two samples. For the wheels, each
//! sampled local minimum of the force is then refined on the exact response
//! (golden section), so a wheel's smallest force is exact and a loss of
//! contact that begins and ends between two samples is found too.
//! Contact-loss boundaries are refined by bisection on the exact response to
//! the resolution of f64 time.

use railmodal_response::{Channel, ChannelRow, ContactMode, Measure, Response, Subject};

use crate::contact::ContactEventKind;
use crate::evaluate::Grid;
use crate::map::maps;
use crate::trajectory::{Instant, Side, Trajectory};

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

impl WheelContact {
    /// The total time off the rail (one-sided) or in tension (linear), s.
    pub fn time_lost(&self) -> f64 {
        self.losses.iter().map(|loss| loss.end - loss.start).sum()
    }

    /// The largest rise of any flight, m, and when (one-sided contact).
    pub fn largest_rise(&self) -> Option<(f64, f64)> {
        self.losses.iter().filter_map(|loss| loss.max_rise).fold(None, |best, (rise, time)| match best {
            Some((top, _)) if top >= rise => best,
            _ => Some((rise, time)),
        })
    }
}

/// The points at which a channel is inspected: the grid, and both limits of
/// each breakpoint, in time order (a left limit before the value at the
/// same time).
fn inspection_points(trajectory: &Trajectory<'_>, grid: Grid) -> Vec<(Instant, Option<usize>)> {
    let mut points: Vec<(Instant, Option<usize>)> =
        (0..grid.count).map(|s| (Instant::at(s as f64 * grid.step), Some(s))).collect();
    for time in trajectory.breakpoints().filter(|&t| t <= grid.end()) {
        points.push((Instant::before(time), None));
        points.push((Instant::at(time), None));
    }
    let order = |side: Side| u8::from(side == Side::After);
    points.sort_by(|a, b| a.0.time.total_cmp(&b.0.time).then(order(a.0.side).cmp(&order(b.0.side))));
    points
}

/// Each channel's values at the inspection points.
fn inspected(trajectory: &Trajectory<'_>, grid: Grid, response: &Response) -> (Vec<Instant>, Vec<Vec<f64>>) {
    let points = inspection_points(trajectory, grid);
    let extra: Vec<Instant> =
        points.iter().filter(|(_, sample)| sample.is_none()).map(|(instant, _)| *instant).collect();
    let at_breakpoints = trajectory.evaluate(&extra, &response.channels);
    let mut series = vec![Vec::with_capacity(points.len()); response.channels.len()];
    let mut next_extra = 0;
    for (_, sample) in &points {
        for (c, values) in series.iter_mut().enumerate() {
            values.push(match sample {
                Some(s) => response.channel(c)[*s],
                None => at_breakpoints.values[(next_extra, c)],
            });
        }
        if sample.is_none() {
            next_extra += 1;
        }
    }
    (points.into_iter().map(|(instant, _)| instant).collect(), series)
}

/// The extremes of every channel of `response` (sampled on `grid` from
/// `trajectory`), including both limits at every breakpoint.
pub fn extremes(trajectory: &Trajectory<'_>, grid: Grid, response: &Response) -> Vec<Extremes> {
    let (instants, series) = inspected(trajectory, grid, response);
    extremes_of(&instants, &series)
}

/// Each series' extremes over its inspection points.
fn extremes_of(instants: &[Instant], series: &[Vec<f64>]) -> Vec<Extremes> {
    series
        .iter()
        .map(|values| {
            let mut result = Extremes {
                minimum: f64::INFINITY,
                time_of_minimum: 0.0,
                minimum_before_jump: false,
                maximum: f64::NEG_INFINITY,
                time_of_maximum: 0.0,
                maximum_before_jump: false,
            };
            for (instant, &value) in instants.iter().zip(values) {
                if value < result.minimum {
                    (result.minimum, result.time_of_minimum) = (value, instant.time);
                    result.minimum_before_jump = instant.side == Side::Before;
                }
                if value > result.maximum {
                    (result.maximum, result.time_of_maximum) = (value, instant.time);
                    result.maximum_before_jump = instant.side == Side::Before;
                }
            }
            result
        })
        .collect()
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
    if trajectory.contact() == ContactMode::OneSided {
        let flown: Vec<Vec<(f64, f64, bool)>> =
            forces.iter().map(|channel| flights(trajectory, channel, grid)).collect();
        if flown.iter().any(|list| !list.is_empty()) {
            let grounded: Vec<Channel> = forces
                .iter()
                .zip(&flown)
                .filter(|(_, list)| list.is_empty())
                .map(|(c, _)| c.clone())
                .collect();
            let mut grounded = bonded_contact(trajectory, grid, &grounded).into_iter();
            return forces
                .iter()
                .zip(flown)
                .map(|(channel, list)| {
                    if list.is_empty() {
                        grounded.next().unwrap_or_else(|| unreachable!("one summary per grounded wheel"))
                    } else {
                        one_sided_contact(trajectory, channel, list)
                    }
                })
                .collect();
        }
    }
    bonded_contact(trajectory, grid, forces)
}

/// The link whose force `channel` is.
fn force_link(channel: &Channel) -> usize {
    match (channel.measure, channel.subject) {
        (Measure::Force, Subject::Link(link)) => link,
        _ => panic!("wheel_contact: `{}` is not a link's force", channel.name),
    }
}

/// A wheel's flights within the grid, from the run's events: (lift-off,
/// touchdown or the grid's end, open).
fn flights(trajectory: &Trajectory<'_>, channel: &Channel, grid: Grid) -> Vec<(f64, f64, bool)> {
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

/// The summary of a wheel that flies: its flights, each with its largest
/// rise.
fn one_sided_contact(
    trajectory: &Trajectory<'_>,
    channel: &Channel,
    flights: Vec<(f64, f64, bool)>,
) -> WheelContact {
    let rise = Channel {
        name: String::new(),
        measure: Measure::Rise,
        subject: channel.subject,
        unit: "m",
        row: ChannelRow::zero(channel.row.displacement.len(), channel.row.input.len()),
    };
    let rise_maps = maps(trajectory.regimes(), trajectory.wheels(), std::slice::from_ref(&rise));
    let rise_at = |time: f64| {
        let state = trajectory.state(Instant::at(time));
        rise_maps[state.regime].apply(&state)[0]
    };
    // A scan finer than a tenth of the fastest period, then golden section.
    let fastest = trajectory
        .regimes()
        .iter()
        .flat_map(|regime| regime.basis.eigenvalues.iter().map(|lambda| lambda.norm()))
        .fold(1e-9, f64::max);
    let losses: Vec<ContactLoss> = flights
        .into_iter()
        .map(|(start, end, open)| {
            let pieces = (((end - start) * fastest / 0.6).ceil() as usize).clamp(8, 100_000);
            let spacing = (end - start) / pieces as f64;
            let (mut best_time, mut best) = (start, rise_at(start));
            for i in 1..=pieces {
                let time = if i == pieces { end } else { start + i as f64 * spacing };
                let value = rise_at(time);
                if value > best {
                    (best_time, best) = (time, value);
                }
            }
            let low = (best_time - spacing).max(start);
            let high = (best_time + spacing).min(end);
            let (time, negative) = golden_minimum(&|time| -rise_at(time), low, high);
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
fn bonded_contact(trajectory: &Trajectory<'_>, grid: Grid, forces: &[Channel]) -> Vec<WheelContact> {
    if forces.is_empty() {
        return Vec::new();
    }
    let response = trajectory.sample(grid, forces);
    let (instants, series) = inspected(trajectory, grid, &response);
    let extremes = extremes_of(&instants, &series);
    forces
        .iter()
        .enumerate()
        .map(|(c, channel)| {
            let values = &series[c];
            // The channel's maps are built once: the refinements below
            // evaluate them thousands of times.
            let channel_maps = maps(trajectory.regimes(), trajectory.wheels(), std::slice::from_ref(channel));
            let value_at = |time: f64| {
                let state = trajectory.state(Instant::at(time));
                channel_maps[state.regime].apply(&state)[0]
            };
            let mut losses = Vec::new();
            let mut start: Option<f64> = None;
            for i in 0..values.len() {
                let negative = values[i] < 0.0;
                match (start, negative) {
                    (None, true) => {
                        start = Some(if i == 0 {
                            instants[0].time
                        } else {
                            crossing(&value_at, instants[i - 1], instants[i], true)
                        });
                    }
                    (Some(begin), false) => {
                        losses.push(ContactLoss {
                            start: begin,
                            end: crossing(&value_at, instants[i - 1], instants[i], false),
                            open: false,
                            max_rise: None,
                        });
                        start = None;
                    }
                    _ => {}
                }
            }
            if let Some(begin) = start {
                losses.push(ContactLoss { start: begin, end: grid.end(), open: true, max_rise: None });
            }
            // Between samples: each sampled local minimum is refined on the
            // exact response, so the smallest force is not the grid's, and a
            // dip below zero that falls between two samples is found.
            let (mut minimum_force, mut time_of_minimum) = (extremes[c].minimum, extremes[c].time_of_minimum);
            for i in 1..values.len().saturating_sub(1) {
                let (before, here, after) = (instants[i - 1], instants[i], instants[i + 1]);
                let local = values[i] < values[i - 1] && values[i] <= values[i + 1];
                if !local || before.time >= here.time || here.time >= after.time {
                    continue;
                }
                let (time, force) = golden_minimum(&value_at, before.time, after.time);
                if force < minimum_force {
                    (minimum_force, time_of_minimum) = (force, time);
                }
                if force < 0.0 && values[i - 1] >= 0.0 && values[i] >= 0.0 && values[i + 1] >= 0.0 {
                    let bottom = Instant::at(time);
                    losses.push(ContactLoss {
                        start: crossing(&value_at, before, bottom, true),
                        end: crossing(&value_at, bottom, after, false),
                        open: false,
                        max_rise: None,
                    });
                }
            }
            losses.sort_by(|a, b| a.start.total_cmp(&b.start));
            let static_force = channel.row.constant;
            WheelContact {
                channel: channel.name.clone(),
                link: force_link(channel),
                static_force,
                minimum_force,
                time_of_minimum,
                unloading_ratio: (static_force > 0.0).then(|| (static_force - minimum_force) / static_force),
                losses,
            }
        })
        .collect()
}

/// The minimum of `value_at` on [low, high] by golden-section search (the
/// bracket holds one sampled local minimum and no breakpoint), to 10⁻¹⁰ s:
/// near a smooth minimum the value is then exact to far below rounding.
fn golden_minimum(value_at: &dyn Fn(f64) -> f64, mut low: f64, mut high: f64) -> (f64, f64) {
    const RATIO: f64 = 0.618_033_988_749_894_8; // (√5 − 1)/2
    let mut left = high - RATIO * (high - low);
    let mut right = low + RATIO * (high - low);
    let (mut f_left, mut f_right) = (value_at(left), value_at(right));
    for _ in 0..80 {
        if high - low <= 1e-10 * high.abs().max(1.0) {
            break;
        }
        if f_left <= f_right {
            (high, right, f_right) = (right, left, f_left);
            left = high - RATIO * (high - low);
            f_left = value_at(left);
        } else {
            (low, left, f_left) = (left, right, f_right);
            right = low + RATIO * (high - low);
            f_right = value_at(right);
        }
    }
    if f_left <= f_right { (left, f_left) } else { (right, f_right) }
}

/// Where the force changes sign between two inspection points: at the jump
/// if both are limits of the same breakpoint, otherwise by bisection on the
/// exact response (`falling`: from ≥ 0 to < 0).
fn crossing(value_at: &dyn Fn(f64) -> f64, from: Instant, to: Instant, falling: bool) -> f64 {
    if from.time == to.time {
        return to.time;
    }
    // The signs at the ends as inspected; a jump at `to` (inspected as a left
    // limit then the value) is a separate pair of points, so the open
    // interval (from, to) holds no jump of its own.
    let (mut low, mut high) = (from.time, to.time);
    for _ in 0..200 {
        let middle = 0.5 * (low + high);
        if middle <= low || middle >= high {
            break;
        }
        let negative = value_at(middle) < 0.0;
        if negative == falling {
            high = middle;
        } else {
            low = middle;
        }
    }
    // The first time with the new sign.
    high
}
