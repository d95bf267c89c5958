//! Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §II.4–5): explicit, embedded error estimate, FSAL,
//! 4th-order dense output (Shampine's coefficients as in Hairer's DOPRI5),
//! PI step-size control (Gustafsson; α = 0.7/5 − 0.75 β … here the DOPRI5
//! defaults β = 0.04, α = 1/5 − 0.75 β).
//!
//! The integration runs interval by interval: every step ends exactly at
//! the next input breakpoint, where the damper impulse is applied and the
//! method restarts, so the error control never sees a kink or a jump.

use crate::Statistics;
use crate::dynamics::{Dynamics, Interval};
use crate::error::TimestepError;
use crate::record::Recorder;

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
/// `integrate`), the same as `railmodal_assembly::PEAK_FLOOR`.
const ABSOLUTE_FRACTION: f64 = railmodal_assembly::PEAK_FLOOR;

/// `y' = f(t, y)` on one interval, `y = (q, v)`; `heights` is scratch (r).
fn derivative(
    dynamics: &Dynamics,
    interval: &Interval,
    t: f64,
    y: &[f64],
    heights: &mut [f64],
    out: &mut [f64],
) {
    let n = dynamics.n;
    out[..n].copy_from_slice(&y[n..]);
    interval.heights_into(t, heights);
    let (q, v) = y.split_at(n);
    dynamics.acceleration(q, v, heights, &interval.rates, &mut out[n..]);
}

/// Scratch for recording samples: the state, the acceleration, the heights.
struct Scratch {
    state: Vec<f64>,
    acceleration: Vec<f64>,
    heights: Vec<f64>,
}

/// Records every requested time up to `until` (and at it when `inclusive`)
/// from `state`, which fills the state (q, v) at a time.
fn record_until(
    dynamics: &Dynamics,
    interval: &Interval,
    recorder: &mut Recorder<'_>,
    scratch: &mut Scratch,
    until: f64,
    inclusive: bool,
    state: &dyn Fn(f64, &mut [f64]),
) {
    let n = dynamics.n;
    while let Some(time) = recorder.next_time() {
        if time > until || (!inclusive && time == until) {
            break;
        }
        state(time, &mut scratch.state);
        interval.heights_into(time, &mut scratch.heights);
        let (q, v) = scratch.state.split_at(n);
        dynamics.acceleration(q, v, &scratch.heights, &interval.rates, &mut scratch.acceleration);
        recorder.record(q, v, &scratch.acceleration, &scratch.heights, &interval.rates);
    }
}

/// Integrates over every interval and records the response.
pub(crate) fn integrate(
    dynamics: &Dynamics,
    intervals: &[Interval],
    recorder: &mut Recorder<'_>,
    tolerance: f64,
    scale: f64,
    statistics: &mut Statistics,
) -> Result<(), TimestepError> {
    let n = dynamics.n;
    let size = 2 * n;
    // Absolute tolerances: a thousandth of the inputs' scale for
    // displacements, that times the largest frequency for velocities — so
    // that a motion a thousand times smaller than the track's (a small
    // body's pitch) is still held to the tolerance relative to its own size,
    // as `Response::compare` judges it.
    let omega = dynamics.frequency_bound().max(1e-6);
    let absolute: Vec<f64> =
        (0..size).map(|i| tolerance * scale * ABSOLUTE_FRACTION * if i < n { 1.0 } else { omega }).collect();
    let mut y = vec![0.0; size];
    y[..n].copy_from_slice(&dynamics.rest(&intervals[0].heights)?);
    let mut step = (tolerance.powf(0.2) / omega).max(1e-12);
    let mut k = vec![vec![0.0; size]; 7];
    let mut stage = vec![0.0; size];
    let mut next = vec![0.0; size];
    let mut dense = vec![vec![0.0; size]; 5];
    let mut heights = vec![0.0; dynamics.r];
    let mut scratch =
        Scratch { state: vec![0.0; size], acceleration: vec![0.0; n], heights: vec![0.0; dynamics.r] };
    let last_interval = intervals.len() - 1;
    for (index, interval) in intervals.iter().enumerate() {
        dynamics.impulse(&interval.jumps, &mut y[n..]);
        let last = index == last_interval;
        let mut t = interval.start;
        if interval.end <= interval.start {
            let state = &y;
            record_until(dynamics, interval, recorder, &mut scratch, interval.start, true, &|_, out| {
                out.copy_from_slice(state)
            });
            continue;
        }
        derivative(dynamics, interval, t, &y, &mut heights, &mut k[0]);
        statistics.evaluations += 1;
        let mut previous_error: f64 = 1e-4;
        let mut rejected_last = false;
        while t < interval.end {
            if statistics.accepted + statistics.rejected >= MAX_STEPS {
                return Err(TimestepError::TooManySteps { limit: MAX_STEPS, time: t });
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
            for s in 1..7 {
                for i in 0..size {
                    stage[i] = y[i] + this * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
                }
                derivative(dynamics, interval, t + C[s] * this, &stage, &mut heights, &mut k[s]);
            }
            statistics.evaluations += 6;
            // The 5th-order solution is the last stage's argument (FSAL).
            for i in 0..size {
                next[i] = y[i] + this * (0..6).map(|j| A[6][j] * k[j][i]).sum::<f64>();
            }
            // The largest component's error, not the RMS: every DOF, fast
            // or slow, is held to the tolerance.
            let mut error = 0.0f64;
            for i in 0..size {
                let estimate = this * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
                let bound = absolute[i] + tolerance * y[i].abs().max(next[i].abs());
                error = error.max((estimate / bound).abs());
            }
            if error <= 1.0 {
                statistics.accepted += 1;
                let end_time = if reaches_end { interval.end } else { t + this };
                // Dense output over [t, end_time].
                for i in 0..size {
                    let difference = next[i] - y[i];
                    dense[0][i] = y[i];
                    dense[1][i] = difference;
                    dense[2][i] = this * k[0][i] - difference;
                    dense[3][i] = difference - this * k[6][i] - dense[2][i];
                    dense[4][i] = this * (0..7).map(|j| D[j] * k[j][i]).sum::<f64>();
                }
                let start_time = t;
                let dense_ref = &dense;
                record_until(
                    dynamics,
                    interval,
                    recorder,
                    &mut scratch,
                    end_time,
                    reaches_end && last,
                    &|time, out| {
                        let theta = ((time - start_time) / this).clamp(0.0, 1.0);
                        let rest = 1.0 - theta;
                        for i in 0..size {
                            out[i] = dense_ref[0][i]
                                + theta
                                    * (dense_ref[1][i]
                                        + rest
                                            * (dense_ref[2][i]
                                                + theta * (dense_ref[3][i] + rest * dense_ref[4][i])));
                        }
                    },
                );
                y.copy_from_slice(&next);
                let (first, rest) = k.split_at_mut(6);
                first[0].copy_from_slice(&rest[0]);
                t = end_time;
                let factor = SAFETY * error.max(1e-10).powf(-ALPHA) * previous_error.powf(BETA);
                let factor = if rejected_last { factor.min(1.0) } else { factor };
                step = this * factor.clamp(0.2, 10.0);
                previous_error = error.max(1e-4);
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
    }
    Ok(())
}
