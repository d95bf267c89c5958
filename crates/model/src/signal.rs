//! Piecewise-linear track inputs: the height profile of a rail along the
//! track, and the signal in time it gives under one wheel.
//!
//! A [`Signal`] is the single input type of both response paths (closed form
//! and numeric stepper): a list of knots, each with the values just before
//! and just after it and the slope after it. Between knots the signal is
//! exactly linear; before the first knot it is 0. Knot values are computed
//! from the profile itself at each knot, not accumulated from slopes, so no
//! rounding builds up along a long record.

use crate::file::ProfileElement;

/// One breakpoint of a piecewise-linear signal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knot {
    /// The time (or track coordinate, for a [`RailProfile`]).
    pub at: f64,
    /// The value just before `at` (the left limit).
    pub before: f64,
    /// The value at and just after `at`.
    pub after: f64,
    /// The slope on the interval that starts at `at`.
    pub slope_after: f64,
}

impl Knot {
    /// The size of the jump at the knot (0 where the signal is continuous).
    pub fn jump(&self) -> f64 {
        self.after - self.before
    }
}

/// A piecewise-linear function, 0 before its first knot, right-continuous
/// at jumps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Signal {
    knots: Vec<Knot>,
}

/// Knot times of different signals closer than this, relative to the
/// larger time (and to 1 s near zero), are one instant.
pub const SIMULTANEOUS: f64 = 1e-12;

/// Merges the knots of `signals` that are one instant written twice: two
/// wheels reaching track features at the same time compute it by different
/// roundings (`(s − start − x)/v` for different s and x), and two
/// breakpoints a few ulps apart would make a numeric stepper step between
/// them (its step collapsing to 10⁻¹⁴ s) and the closed form solve a
/// regime that lasts no time. Each cluster of times within [`SIMULTANEOUS`]
/// of its earliest takes the earliest; the inputs move by at most that,
/// far below anything the model or a measurement resolves.
pub fn merge_simultaneous(signals: &mut [Signal]) {
    let mut times: Vec<f64> = signals.iter().flat_map(|s| s.knots.iter().map(|k| k.at)).collect();
    times.sort_by(f64::total_cmp);
    let close = |first: f64, t: f64| t - first <= SIMULTANEOUS * first.abs().max(t.abs()).max(1.0);
    let mut instants: Vec<f64> = Vec::new();
    for t in times {
        if instants.last().is_none_or(|&first| !close(first, t)) {
            instants.push(t);
        }
    }
    for signal in signals {
        signal.move_knots(|at| {
            let next = instants.partition_point(|&first| first <= at);
            match next.checked_sub(1) {
                Some(index) if close(instants[index], at) => instants[index],
                _ => at,
            }
        });
    }
}

impl Signal {
    /// A signal from knots in strictly increasing `at`.
    ///
    /// # Panics
    /// If the knots are not in strictly increasing order or a value is not
    /// finite (a programming error: validated input never produces them).
    pub fn from_knots(knots: Vec<Knot>) -> Self {
        assert!(knots.windows(2).all(|pair| pair[0].at < pair[1].at), "knots out of order");
        assert!(
            knots.iter().all(|k| k.at.is_finite()
                && k.before.is_finite()
                && k.after.is_finite()
                && k.slope_after.is_finite()),
            "non-finite knot"
        );
        Signal { knots }
    }

    /// The knots, in increasing time.
    pub fn knots(&self) -> &[Knot] {
        &self.knots
    }

    /// Moves each knot to `instant(at)` where that keeps the knots in
    /// strictly increasing order (see [`merge_simultaneous`]).
    fn move_knots(&mut self, instant: impl Fn(f64) -> f64) {
        for k in 0..self.knots.len() {
            let moved = instant(self.knots[k].at);
            let after_previous = k == 0 || self.knots[k - 1].at < moved;
            let before_next = k + 1 == self.knots.len() || moved < self.knots[k + 1].at;
            if after_previous && before_next {
                self.knots[k].at = moved;
            }
        }
    }

    /// Whether the signal is 0 everywhere.
    pub fn is_zero(&self) -> bool {
        self.knots.iter().all(|k| k.after == 0.0 && k.slope_after == 0.0)
    }

    /// The index of the last knot at or before `t`.
    fn segment(&self, t: f64) -> Option<usize> {
        self.knots.partition_point(|k| k.at <= t).checked_sub(1)
    }

    /// The value at `t` (the value just after, at a jump).
    pub fn value(&self, t: f64) -> f64 {
        match self.segment(t) {
            Some(index) => {
                let knot = &self.knots[index];
                knot.after + knot.slope_after * (t - knot.at)
            }
            None => 0.0,
        }
    }

    /// The value just before `t` (the left limit; at a knot, its `before`).
    pub fn value_before(&self, t: f64) -> f64 {
        let count = self.knots.partition_point(|k| k.at < t);
        if let Some(knot) = self.knots.get(count).filter(|knot| knot.at == t) {
            return knot.before;
        }
        match count.checked_sub(1) {
            Some(index) => {
                let knot = &self.knots[index];
                knot.after + knot.slope_after * (t - knot.at)
            }
            None => 0.0,
        }
    }

    /// The slope just after `t`.
    pub fn slope(&self, t: f64) -> f64 {
        self.segment(t).map_or(0.0, |index| self.knots[index].slope_after)
    }
}

/// The height profile h(s) of one rail: its elements added up.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RailProfile {
    elements: Vec<ProfileElement>,
}

impl RailProfile {
    /// A profile from validated elements (non-negative lengths, profile
    /// points in non-decreasing s), every `ProfileFile` already read into
    /// its `Profile` (validation does so).
    pub fn new(elements: Vec<ProfileElement>) -> Self {
        assert!(
            !elements.iter().any(|element| matches!(element, ProfileElement::ProfileFile { .. })),
            "a ProfileFile is read into a Profile before its rail's profile is built"
        );
        RailProfile { elements }
    }

    /// The elements.
    pub fn elements(&self) -> &[ProfileElement] {
        &self.elements
    }

    /// All breakpoints in s, sorted, without repeats.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut points: Vec<f64> = self
            .elements
            .iter()
            .flat_map(|element| match element {
                ProfileElement::Wedge { start, length, .. } | ProfileElement::Ramp { start, length, .. } => {
                    vec![*start, start + length]
                }
                ProfileElement::Step { at, .. } => vec![*at],
                ProfileElement::Profile(points) => points.iter().map(|&(s, _)| s).collect(),
                ProfileElement::ProfileFile { .. } => unreachable!("RailProfile::new refuses a ProfileFile"),
            })
            .collect();
        points.sort_by(f64::total_cmp);
        points.dedup();
        points
    }

    /// h at `s`, the value just after where there is a jump.
    pub fn height(&self, s: f64) -> f64 {
        self.elements.iter().map(|element| element_value(element, s, Side::After)).sum()
    }

    /// h just before `s`.
    pub fn height_before(&self, s: f64) -> f64 {
        self.elements.iter().map(|element| element_value(element, s, Side::Before)).sum()
    }

    /// dh/ds just after `s`.
    pub fn slope(&self, s: f64) -> f64 {
        self.elements.iter().map(|element| element_slope(element, s)).sum()
    }

    /// The knots of the profile in s.
    pub fn knots(&self) -> Vec<Knot> {
        self.breakpoints()
            .into_iter()
            .map(|s| Knot {
                at: s,
                before: self.height_before(s),
                after: self.height(s),
                slope_after: self.slope(s),
            })
            .collect()
    }

    /// The signal in time under a wheel at plan position `x` of a vehicle
    /// moving at `speed` (> 0) whose origin is at track coordinate `start` at
    /// t = 0: `h(start + speed·t + x)`.
    pub fn signal(&self, speed: f64, start: f64, x: f64) -> Signal {
        signal_of(&self.knots(), speed, start, x, (f64::NEG_INFINITY, f64::INFINITY))
    }

    /// [`RailProfile::signal`] under a wheel at each of `xs`, over
    /// `from ≤ t ≤ end` only: the knots after `end` are left out, and of
    /// those at or before `from` only the last (which carries the value at
    /// `from` and on). A measured profile of a whole line under a short run
    /// then costs the run's knots, not the line's, per wheel; the profile's
    /// knots are worked out once for all the wheels.
    pub fn signals(&self, speed: f64, start: f64, xs: &[f64], (from, end): (f64, f64)) -> Vec<Signal> {
        let knots = self.knots();
        xs.iter().map(|&x| signal_of(&knots, speed, start, x, (from, end))).collect()
    }
}

/// The signal of profile `knots` under a wheel at `x` over `(from, end)`:
/// knots after `end` and all but the last at or before `from` left out.
fn signal_of(knots: &[Knot], speed: f64, start: f64, x: f64, (from, end): (f64, f64)) -> Signal {
    assert!(speed > 0.0, "speed must be positive");
    let time = |knot: &Knot| (knot.at - start - x) / speed;
    // The first knot kept: the last at or before `from`, else the first.
    let first = knots.partition_point(|knot| time(knot) <= from).saturating_sub(1);
    let mut signal: Vec<Knot> = Vec::new();
    for knot in &knots[first..] {
        let at = time(knot);
        if at > end {
            break;
        }
        let knot = Knot { at, slope_after: knot.slope_after * speed, ..*knot };
        match signal.last_mut() {
            // Two breakpoints closer than the time resolution: one knot
            // with the value before the first and after the second.
            Some(last) if last.at >= at => {
                last.after = knot.after;
                last.slope_after = knot.slope_after;
            }
            _ => signal.push(knot),
        }
    }
    Signal::from_knots(signal)
}

#[derive(Clone, Copy, PartialEq)]
enum Side {
    Before,
    After,
}

/// A ramp from 0 at `start` to `height` at `start + length`, 0 before it.
fn ramp(start: f64, length: f64, height: f64, s: f64, side: Side) -> f64 {
    let end = start + length;
    let past = |point: f64| match side {
        Side::After => s >= point,
        Side::Before => s > point,
    };
    if !past(start) {
        0.0
    } else if past(end) || s == end {
        // At its end the ramp is `height` from both sides exactly: the
        // interpolation could miss it by an ulp, a jump of rounding size
        // that a damped wheel would take for a drop.
        height
    } else {
        height * (s - start) / length
    }
}

fn element_value(element: &ProfileElement, s: f64, side: Side) -> f64 {
    match *element {
        ProfileElement::Ramp { start, length, height } => ramp(start, length, height, s, side),
        ProfileElement::Wedge { start, length, height } => {
            // The ramp minus a step of the full height at its end.
            ramp(start, length, height, s, side) - ramp(start + length, 0.0, height, s, side)
        }
        ProfileElement::Step { at, height } => ramp(at, 0.0, height, s, side),
        ProfileElement::Profile(ref points) => profile_value(points, s, side),
        ProfileElement::ProfileFile { .. } => unreachable!("RailProfile::new refuses a ProfileFile"),
    }
}

fn profile_value(points: &[(f64, f64)], s: f64, side: Side) -> f64 {
    // The last point at or before s (strictly before, for the left limit).
    let count = match side {
        Side::After => points.partition_point(|&(point, _)| point <= s),
        Side::Before => points.partition_point(|&(point, _)| point < s),
    };
    let Some(index) = count.checked_sub(1) else {
        return 0.0;
    };
    let (s0, h0) = points[index];
    match points.get(index + 1) {
        None => h0,
        // At the next point (the left limit there) exactly its height, for
        // the same reason.
        Some(&(s1, h1)) if s1 > s0 && s == s1 => h1,
        Some(&(s1, h1)) if s1 > s0 => h0 + (h1 - h0) * (s - s0) / (s1 - s0),
        // s1 == s0 cannot follow the last point at or before s unless s1 is
        // exactly at s on the left-limit side: the value there is h0.
        Some(_) => h0,
    }
}

fn element_slope(element: &ProfileElement, s: f64) -> f64 {
    match *element {
        ProfileElement::Ramp { start, length, height } | ProfileElement::Wedge { start, length, height } => {
            if length > 0.0 && s >= start && s < start + length {
                height / length
            } else {
                0.0
            }
        }
        ProfileElement::ProfileFile { .. } => unreachable!("RailProfile::new refuses a ProfileFile"),
        ProfileElement::Step { .. } => 0.0,
        ProfileElement::Profile(ref points) => {
            let count = points.partition_point(|&(point, _)| point <= s);
            match (count.checked_sub(1), points.get(count)) {
                (Some(index), Some(&(s1, h1))) => {
                    let (s0, h0) = points[index];
                    (h1 - h0) / (s1 - s0)
                }
                _ => 0.0,
            }
        }
    }
}

#[cfg(test)]
mod tests {

    fn steps_at(times: &[f64]) -> Signal {
        Signal::from_knots(
            times.iter().map(|&at| Knot { at, before: 0.0, after: 0.01, slope_after: 0.0 }).collect(),
        )
    }

    #[test]
    fn breakpoints_of_two_wheels_within_rounding_become_one_instant() {
        // 11R reaches s = 1.8 and 12L s = 0 "at 2.8 s", computed as
        // 1.8 + 6.6 − 5.6 = 2.8000000000000007 and 0 + 6.6 − 3.8 = 2.8.
        let (late, early) = (1.8 - -6.6 - 5.6, 0.0 - -6.6 - 3.8);
        assert!(late > early && late - early < 1e-15);
        let mut signals = vec![steps_at(&[1.0, late]), steps_at(&[early, 5.0]), steps_at(&[2.8 + 1e-9])];
        merge_simultaneous(&mut signals);
        assert_eq!(signals[0].knots()[1].at, early);
        assert_eq!(signals[1].knots()[0].at, early);
        // 10⁻⁹ s apart is two instants; other knots do not move.
        assert_eq!(signals[2].knots()[0].at, 2.8 + 1e-9);
        assert_eq!((signals[0].knots()[0].at, signals[1].knots()[1].at), (1.0, 5.0));
    }

    #[test]
    fn a_signal_keeps_its_own_knots_apart() {
        // Two knots of one signal within the tolerance stay two: merging
        // them would leave the signal's knots out of order.
        let mut signals = vec![steps_at(&[3.0, 3.0 + 1e-14])];
        merge_simultaneous(&mut signals);
        let knots = signals[0].knots();
        assert!(knots[0].at < knots[1].at);
    }

    use super::*;

    fn wedge(start: f64, length: f64, height: f64) -> ProfileElement {
        ProfileElement::Wedge { start, length, height }
    }

    #[test]
    fn a_wedge_rises_then_drops() {
        let profile = RailProfile::new(vec![wedge(0.0, 0.5, 0.03)]);
        assert_eq!(profile.height(-0.1), 0.0);
        assert_eq!(profile.height(0.0), 0.0);
        assert!((profile.height(0.25) - 0.015).abs() < 1e-15);
        assert_eq!(profile.height_before(0.5), 0.03);
        assert_eq!(profile.height(0.5), 0.0);
        assert_eq!(profile.slope(0.1), 0.06);
        assert_eq!(profile.slope(0.5), 0.0);
        let knots = profile.knots();
        assert_eq!(knots.len(), 2);
        assert_eq!(knots[1].jump(), -0.03);
    }

    #[test]
    fn connected_wedges_drop_at_each_joint() {
        let profile =
            RailProfile::new(vec![wedge(0.0, 0.5, 0.03), wedge(0.5, 0.5, 0.03), wedge(1.0, 0.5, 0.03)]);
        let knots = profile.knots();
        assert_eq!(knots.iter().map(|k| k.at).collect::<Vec<_>>(), vec![0.0, 0.5, 1.0, 1.5]);
        for knot in &knots[1..] {
            assert_eq!((knot.before, knot.after), (0.03, 0.0));
        }
        assert_eq!(knots[1].slope_after, 0.06);
        assert_eq!(knots[3].slope_after, 0.0);
    }

    #[test]
    fn profile_points_with_a_repeated_s_make_a_jump() {
        let profile = RailProfile::new(vec![ProfileElement::Profile(vec![
            (1.0, 0.0),
            (2.0, 0.01),
            (2.0, -0.01),
            (3.0, 0.0),
        ])]);
        assert_eq!(profile.height(1.5), 0.005);
        assert_eq!(profile.height_before(2.0), 0.01);
        assert_eq!(profile.height(2.0), -0.01);
        assert_eq!(profile.slope(2.0), 0.01);
        assert_eq!(profile.height(10.0), 0.0);
        let single = RailProfile::new(vec![ProfileElement::Profile(vec![(1.0, 0.2)])]);
        assert_eq!((single.height_before(1.0), single.height(1.0)), (0.0, 0.2));
    }

    #[test]
    fn ramps_and_steps_stay_up_and_elements_add() {
        let profile = RailProfile::new(vec![
            ProfileElement::Ramp { start: 0.0, length: 2.0, height: 0.02 },
            ProfileElement::Step { at: 1.0, height: 0.01 },
            ProfileElement::Ramp { start: 5.0, length: 0.0, height: -0.01 },
        ]);
        // Sums of a few decimal fractions: equal to within a few ulps.
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs();
        assert!(close(profile.height(0.5), 0.005));
        assert!(close(profile.height_before(1.0), 0.01));
        assert!(close(profile.height(1.0), 0.02));
        assert!(close(profile.height(4.0), 0.03));
        assert!(close(profile.height_before(5.0), 0.03));
        assert!(close(profile.height(5.0), 0.02));
    }

    /// The signals of a run keep only the run's knots: none after its end,
    /// and of those before t = 0 the last, so the values over the record
    /// are the whole signal's, and the left limit at 0 too.
    #[test]
    fn a_runs_signals_hold_only_the_runs_knots() {
        let points: Vec<(f64, f64)> =
            (0..1000).map(|i| (f64::from(i) * 0.1, (f64::from(i) * 0.37).sin())).collect();
        let profile = RailProfile::new(vec![ProfileElement::Profile(points)]);
        let (speed, start, end) = (2.0, 30.0, 4.0);
        let xs = [5.0, -5.0, 0.05];
        let signals = profile.signals(speed, start, &xs, (0.0, end));
        for (signal, &x) in signals.iter().zip(&xs) {
            let whole = profile.signal(speed, start, x);
            let knots = signal.knots();
            assert!(knots.last().is_some_and(|knot| knot.at <= end), "x = {x}");
            assert!(knots[0].at <= 0.0 && knots[1].at > 0.0, "x = {x}: one knot before 0");
            assert!(
                knots.len() < 100 && whole.knots().len() > 900,
                "x = {x}: {} of {}",
                knots.len(),
                whole.knots().len()
            );
            for i in 0..=400 {
                let t = f64::from(i) * end / 400.0;
                assert_eq!(signal.value(t).to_bits(), whole.value(t).to_bits(), "x = {x}, t = {t}");
                assert_eq!(
                    signal.value_before(t).to_bits(),
                    whole.value_before(t).to_bits(),
                    "x = {x}, t = {t}"
                );
                assert_eq!(signal.slope(t).to_bits(), whole.slope(t).to_bits(), "x = {x}, t = {t}");
            }
        }
    }

    #[test]
    fn the_signal_is_the_profile_seen_from_a_moving_wheel() {
        // Wheel at x = 5.35, vehicle origin at s = −6.35 at t = 0, 1 m/s: the
        // wheel reaches s = 0 at t = 1 s.
        let profile = RailProfile::new(vec![wedge(0.0, 0.5, 0.03)]);
        let signal = profile.signal(1.0, -6.35, 5.35);
        let knots = signal.knots();
        assert!((knots[0].at - 1.0).abs() < 1e-12 && (knots[1].at - 1.5).abs() < 1e-12);
        assert_eq!(knots[0].slope_after, 0.06);
        assert!((signal.value(1.25) - 0.015).abs() < 1e-12);
        assert_eq!(signal.value_before(knots[1].at), 0.03);
        assert_eq!(signal.value(knots[1].at), 0.0);
        assert_eq!(signal.value(0.5), 0.0);
        // At 2 m/s every time halves and every slope doubles.
        let fast = profile.signal(2.0, -6.35, 5.35);
        assert!((fast.knots()[1].at - 0.75).abs() < 1e-12);
        assert_eq!(fast.knots()[0].slope_after, 0.12);
    }

    /// Regression: a ramp's or a profile segment's value at its end was
    /// interpolated, `h (s − s₀)/(s₁ − s₀)`, which can miss h by an ulp, so
    /// a continuous profile showed jumps of rounding size; the one-sided
    /// response took them for drops under damped wheels.
    #[test]
    fn continuous_profiles_have_no_rounding_jumps() {
        let profile = RailProfile::new(vec![
            ProfileElement::Ramp {
                start: -1.237_215_148_178_442_4,
                length: 0.902_131_696_236_144,
                height: 3.1e-4,
            },
            ProfileElement::Wedge { start: 0.1, length: 0.3, height: 0.07 },
            ProfileElement::Profile(vec![
                (-1.7407904219673944, 0.0),
                (0.797721920955886, -0.015),
                (1.3, 0.02),
            ]),
        ]);
        for knot in profile.knots() {
            let wedge_drop = knot.at == 0.1 + 0.3;
            if !wedge_drop {
                assert_eq!(
                    knot.before,
                    knot.after,
                    "a jump of {:e} at s = {}",
                    knot.after - knot.before,
                    knot.at
                );
            }
        }
    }
}
