//! Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §II.4–5): explicit, embedded error estimate, FSAL,
//! 4th-order dense output (Shampine's coefficients as in Hairer's DOPRI5),
//! PI step-size control (Gustafsson; α = 0.7/5 − 0.75 β … here the DOPRI5
//! defaults β = 0.04, α = 1/5 − 0.75 β).
//!
//! The integration runs interval by interval: every step ends exactly at
//! the next input breakpoint, where the damper impulse is applied and the
//! method restarts, so the error control never sees a kink or a jump.
//!
//! One-sided contact: the state carries each wheel's spring deflection δ
//! (used in flight) after (q, v). After each accepted step every wheel's
//! event function (its force in contact, its rise in flight) is checked at
//! the step's end and at interior points of the dense output; the first
//! sign change from ≥ 0 to < 0 is located on it by bisection to 10⁻¹⁴ s
//! (the search in `contact`, shared with Newmark), the step is taken again
//! to end there, the wheel switches and the method restarts, as at a
//! breakpoint. A wheel that has just switched starts with
//! its new event function at zero: it counts as ≥ 0 there, so rounding
//! cannot switch it back at the same instant.

use crate::contact::{Span, StepStates, Wheels};
use crate::dynamics::{Dynamics, Interval};
use crate::error::TimestepError;
use crate::record::Recorder;
use crate::{ContactEvent, Statistics};

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// The 5th-order solution minus the embedded 4th-order one.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense output (Hairer's `contd5`).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;
const SAFETY: f64 = 0.9;
const MAX_STEPS: u64 = 50_000_000;
/// The absolute tolerance as a fraction of the inputs' scale (see
/// `integrate`), the same as `railmodal_response::PEAK_FLOOR`.
const ABSOLUTE_FRACTION: f64 = railmodal_response::PEAK_FLOOR;

/// The error control's settings.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Settings {
    /// Relative tolerance per step.
    pub tolerance: f64,
    /// The displacements' scale for the absolute tolerance.
    pub scale: f64,
}

/// What every step of one interval shares.
struct Problem<'a> {
    dynamics: &'a Dynamics,
    wheels: &'a Wheels,
    interval: &'a Interval,
}

impl Problem<'_> {
    /// `y' = f(t, y)`, `y = (q, v, δ)`; `heights` is scratch (r).
    fn derivative(&self, flying: &[bool], t: f64, y: &[f64], heights: &mut [f64], out: &mut [f64]) {
        let n = self.dynamics.n;
        out[..n].copy_from_slice(&y[n..2 * n]);
        self.interval.heights_into(t, heights);
        let (q, rest) = y.split_at(n);
        let (v, deflection) = rest.split_at(n);
        let (acceleration, rates) = out[n..].split_at_mut(n);
        self.acceleration(flying, q, v, heights, acceleration);
        for (i, wheel) in self.wheels.list.iter().enumerate() {
            rates[i] = if flying[i] { wheel.deflection_rate(deflection[i]) } else { 0.0 };
        }
    }

    /// The one-sided acceleration: the linear one less the flying links'
    /// force.
    fn acceleration(&self, flying: &[bool], q: &[f64], v: &[f64], heights: &[f64], out: &mut [f64]) {
        self.dynamics.acceleration(q, v, heights, &self.interval.rates, out);
        self.wheels.correct(flying, q, v, heights, &self.interval.rates, out);
    }
}

/// The stages, the step's end and its dense output.
struct Work {
    k: Vec<Vec<f64>>,
    stage: Vec<f64>,
    next: Vec<f64>,
    dense: Vec<Vec<f64>>,
    heights: Vec<f64>,
}

impl Work {
    /// The stages k[1..7] of a step of `length` from (t, y), k[0] = f(t, y)
    /// given, and the 5th-order solution `next` (FSAL: k[6] = f(next)).
    fn attempt(&mut self, problem: &Problem<'_>, flying: &[bool], t: f64, length: f64, y: &[f64]) {
        let size = y.len();
        for s in 1..7 {
            for i in 0..size {
                self.stage[i] = y[i] + length * (0..s).map(|j| A[s][j] * self.k[j][i]).sum::<f64>();
            }
            problem.derivative(flying, t + C[s] * length, &self.stage, &mut self.heights, &mut self.k[s]);
        }
        for i in 0..size {
            self.next[i] = y[i] + length * (0..6).map(|j| A[6][j] * self.k[j][i]).sum::<f64>();
        }
    }

    /// The dense output's coefficients over the step of `length` from y to
    /// `next`.
    fn fill_dense(&mut self, length: f64, y: &[f64]) {
        for i in 0..y.len() {
            let difference = self.next[i] - y[i];
            self.dense[0][i] = y[i];
            self.dense[1][i] = difference;
            self.dense[2][i] = length * self.k[0][i] - difference;
            self.dense[3][i] = difference - length * self.k[6][i] - self.dense[2][i];
            self.dense[4][i] = length * (0..7).map(|j| D[j] * self.k[j][i]).sum::<f64>();
        }
    }
}

/// The dense output at θ ∈ [0, 1] into `out`.
fn dense_at(dense: &[Vec<f64>], theta: f64, out: &mut [f64]) {
    let rest = 1.0 - theta;
    for i in 0..out.len() {
        out[i] = dense[0][i]
            + theta * (dense[1][i] + rest * (dense[2][i] + theta * (dense[3][i] + rest * dense[4][i])));
    }
}

/// Scratch for recording samples: the state, the acceleration, the heights.
struct Scratch {
    state: Vec<f64>,
    acceleration: Vec<f64>,
    heights: Vec<f64>,
}

/// Records every requested time up to `until` (and at it when `inclusive`)
/// from `state`, which fills the state (q, v, δ) at a time.
#[allow(clippy::too_many_arguments)]
fn record_until(
    problem: &Problem<'_>,
    flying: &[bool],
    recorder: &mut Recorder<'_>,
    scratch: &mut Scratch,
    until: f64,
    inclusive: bool,
    state: &dyn Fn(f64, &mut [f64]),
) {
    let n = problem.dynamics.n;
    while let Some(time) = recorder.next_time() {
        if time > until || (!inclusive && time == until) {
            break;
        }
        state(time, &mut scratch.state);
        problem.interval.heights_into(time, &mut scratch.heights);
        let (q, rest) = scratch.state.split_at(n);
        let (v, deflection) = rest.split_at(n);
        problem.acceleration(flying, q, v, &scratch.heights, &mut scratch.acceleration);
        recorder.record(
            q,
            v,
            &scratch.acceleration,
            &scratch.heights,
            &problem.interval.rates,
            flying,
            deflection,
        );
    }
}

/// An accepted step's states for the event search: its dense output
/// inside, `next` at its end, loaded into `state` (q, v, δ).
struct DenseStep<'a> {
    n: usize,
    dense: &'a [Vec<f64>],
    next: &'a [f64],
    state: &'a mut [f64],
}

impl StepStates for DenseStep<'_> {
    fn load(&mut self, theta: Option<f64>) {
        match theta {
            Some(theta) => dense_at(self.dense, theta, self.state),
            None => self.state.copy_from_slice(self.next),
        }
    }

    fn current(&self) -> (&[f64], &[f64], &[f64]) {
        let (q, rest) = self.state.split_at(self.n);
        let (v, deflection) = rest.split_at(self.n);
        (q, v, deflection)
    }
}

/// Integrates over every interval and records the response.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate(
    dynamics: &Dynamics,
    wheels: &Wheels,
    intervals: &[Interval],
    recorder: &mut Recorder<'_>,
    settings: Settings,
    statistics: &mut Statistics,
    events: &mut Vec<ContactEvent>,
) -> Result<(), TimestepError> {
    let Settings { tolerance, scale } = settings;
    let n = dynamics.n;
    let w = wheels.len();
    let size = 2 * n + w;
    // Absolute tolerances: a thousandth of the inputs' scale for
    // displacements (and the springs' deflections in flight), that times
    // the largest frequency for velocities — so that a motion a thousand
    // times smaller than the track's (a small body's pitch) is still held
    // to the tolerance relative to its own size, as `Response::compare`
    // judges it.
    let omega = dynamics.frequency_bound().max(1e-6);
    let absolute: Vec<f64> = (0..size)
        .map(|i| tolerance * scale * ABSOLUTE_FRACTION * if (n..2 * n).contains(&i) { omega } else { 1.0 })
        .collect();
    let mut y = vec![0.0; size];
    y[..n].copy_from_slice(&dynamics.rest(&intervals[0].heights)?);
    wheels.check_start(&y[..n], &intervals[0].heights)?;
    let mut flying = vec![false; w];
    let mut fresh = vec![false; w];
    let mut step = (tolerance.powf(0.2) / omega).max(1e-12);
    let mut work = Work {
        k: vec![vec![0.0; size]; 7],
        stage: vec![0.0; size],
        next: vec![0.0; size],
        dense: vec![vec![0.0; size]; 5],
        heights: vec![0.0; dynamics.r],
    };
    let mut heights = vec![0.0; dynamics.r];
    let mut probe = vec![0.0; size];
    let mut scratch =
        Scratch { state: vec![0.0; size], acceleration: vec![0.0; n], heights: vec![0.0; dynamics.r] };
    let last_interval = intervals.len() - 1;
    for (index, interval) in intervals.iter().enumerate() {
        let problem = Problem { dynamics, wheels, interval };
        {
            let (q, rest) = y.split_at_mut(n);
            let (v, deflection) = rest.split_at_mut(n);
            wheels.at_breakpoint(dynamics, interval, q, v, &mut flying, deflection, &mut fresh, events)?;
        }
        let last = index == last_interval;
        let mut t = interval.start;
        if interval.end <= interval.start {
            let state = &y;
            record_until(&problem, &flying, recorder, &mut scratch, interval.start, true, &|_, out| {
                out.copy_from_slice(state)
            });
            continue;
        }
        problem.derivative(&flying, t, &y, &mut heights, &mut work.k[0]);
        statistics.evaluations += 1;
        let mut previous_error: f64 = 1e-4;
        let mut rejected_last = false;
        while t < interval.end {
            if statistics.accepted + statistics.rejected >= MAX_STEPS {
                return Err(TimestepError::TooManySteps { limit: MAX_STEPS, time: t });
            }
            if w > 0 {
                interval.heights_into(t, &mut heights);
                let (q, rest) = y.split_at_mut(n);
                let (v, deflection) = rest.split_at_mut(n);
                let switched = wheels.switch_negative(
                    t,
                    q,
                    v,
                    &heights,
                    &interval.rates,
                    &mut flying,
                    deflection,
                    &mut fresh,
                    events,
                )?;
                if switched {
                    problem.derivative(&flying, t, &y, &mut heights, &mut work.k[0]);
                    statistics.evaluations += 1;
                    previous_error = 1e-4;
                    rejected_last = false;
                }
            }
            let remaining = interval.end - t;
            // End exactly at the breakpoint; rather than leave a sliver
            // before it, take two halves.
            let this = if step >= remaining * (1.0 - 1e-9) {
                remaining
            } else if 2.0 * step > remaining {
                0.5 * remaining
            } else {
                step
            };
            let reaches_end = this == remaining;
            work.attempt(&problem, &flying, t, this, &y);
            statistics.evaluations += 6;
            // The largest component's error, not the RMS: every DOF, fast
            // or slow, is held to the tolerance.
            let mut error = 0.0f64;
            for i in 0..size {
                let estimate = this * (0..7).map(|j| E[j] * work.k[j][i]).sum::<f64>();
                let bound = absolute[i] + tolerance * y[i].abs().max(work.next[i].abs());
                error = error.max((estimate / bound).abs());
            }
            if error <= 1.0 {
                statistics.accepted += 1;
                let end_time = if reaches_end { interval.end } else { t + this };
                work.fill_dense(this, &y);
                let event = if w > 0 {
                    let mut states = DenseStep { n, dense: &work.dense, next: &work.next, state: &mut probe };
                    let span = Span { start: t, end: end_time, length: this };
                    wheels.first_event(&flying, interval, span, &mut states, &mut heights)
                } else {
                    None
                };
                let start_time = t;
                let located = event.is_some();
                match event {
                    None => {
                        let dense = &work.dense;
                        record_until(
                            &problem,
                            &flying,
                            recorder,
                            &mut scratch,
                            end_time,
                            reaches_end && last,
                            &|time, out| dense_at(dense, ((time - start_time) / this).clamp(0.0, 1.0), out),
                        );
                        y.copy_from_slice(&work.next);
                        let (first, rest) = work.k.split_at_mut(6);
                        first[0].copy_from_slice(&rest[0]);
                        t = end_time;
                        fresh.fill(false);
                    }
                    Some((time, group)) => {
                        // The step again, to end at the event.
                        let length = time - start_time;
                        if time < end_time {
                            work.attempt(&problem, &flying, start_time, length, &y);
                            statistics.evaluations += 6;
                            work.fill_dense(length, &y);
                        }
                        let dense = &work.dense;
                        record_until(&problem, &flying, recorder, &mut scratch, time, false, &|at, out| {
                            dense_at(dense, ((at - start_time) / length).clamp(0.0, 1.0), out)
                        });
                        y.copy_from_slice(&work.next);
                        interval.heights_into(time, &mut heights);
                        fresh.fill(false);
                        for i in group {
                            let (q, rest) = y.split_at_mut(n);
                            let deflection = &mut rest[n..];
                            wheels.switch(i, time, q, &heights, &mut flying, deflection, events, false)?;
                            fresh[i] = true;
                        }
                        t = time;
                        problem.derivative(&flying, t, &y, &mut heights, &mut work.k[0]);
                        statistics.evaluations += 1;
                    }
                }
                let factor = SAFETY * error.max(1e-10).powf(-ALPHA) * previous_error.powf(BETA);
                let factor = if rejected_last { factor.min(1.0) } else { factor };
                step = this * factor.clamp(0.2, 10.0);
                previous_error = if located { 1e-4 } else { error.max(1e-4) };
                rejected_last = false;
            } else {
                statistics.rejected += 1;
                step = this * (SAFETY * error.powf(-0.2)).max(0.2);
                rejected_last = true;
            }
            if step < 16.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(TimestepError::StepTooSmall { time: t, step, tolerance });
            }
        }
        if last {
            // Samples at the very end after an event located there.
            let state = &y;
            record_until(&problem, &flying, recorder, &mut scratch, interval.end, true, &|_, out| {
                out.copy_from_slice(state)
            });
        }
    }
    Ok(())
}
