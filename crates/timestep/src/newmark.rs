//! Newmark-β with β = 1/4, γ = 1/2 (average acceleration, the trapezoidal
//! rule): implicit, unconditionally stable, second order, no numerical
//! damping — the structural-dynamics workhorse (Newmark 1959; Hughes, *The
//! Finite Element Method*, §9.1).
//!
//! Fixed step: each input interval is cut into the fewest equal steps no
//! longer than the nominal step, so that steps end exactly at breakpoints
//! (where the impulse rule applies). Each step solves for the new
//! acceleration, `(M + γΔt B + βΔt² K) a₁ = F₁ − B ṽ − K q̃` with the
//! predictors `q̃ = q₀ + Δt v₀ + (½ − β)Δt² a₀`, `ṽ = v₀ + (1 − γ)Δt a₀`,
//! then `q₁ = q̃ + βΔt² a₁`, `v₁ = ṽ + γΔt a₁`. (The textbook displacement
//! form, `(K + γ/(βΔt) B + M/(βΔt²)) q₁ = …`, carries terms M q/Δt² that
//! swamp the load in rounding once the step is far below the slowest
//! period: a stiff model's small steps then freeze the motion.) The matrix
//! is factorised once per distinct step.
//! Between steps, q is interpolated by the cubic Hermite polynomial through
//! (q, v) at both ends, v by the one through (v, a), a linearly: all at
//! least as accurate as the scheme itself.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::Statistics;
use crate::dynamics::{Dynamics, Interval};
use crate::error::TimestepError;
use crate::record::Recorder;

const BETA: f64 = 0.25;
const GAMMA: f64 = 0.5;
const MAX_STEPS: u64 = 100_000_000;

/// Cubic Hermite interpolation at θ ∈ [0, 1] of a function with values
/// (f0, f1) and derivatives (d0, d1) over a step of length h.
fn hermite(theta: f64, h: f64, f0: f64, d0: f64, f1: f64, d1: f64) -> f64 {
    let t2 = theta * theta;
    let t3 = t2 * theta;
    (2.0 * t3 - 3.0 * t2 + 1.0) * f0
        + (t3 - 2.0 * t2 + theta) * h * d0
        + (-2.0 * t3 + 3.0 * t2) * f1
        + (t3 - t2) * h * d1
}

pub(crate) fn integrate(
    dynamics: &Dynamics,
    intervals: &[Interval],
    recorder: &mut Recorder<'_>,
    nominal: f64,
    statistics: &mut Statistics,
) -> Result<(), TimestepError> {
    let n = dynamics.n;
    let mut q = dynamics.rest(&intervals[0].heights)?;
    let mut v = vec![0.0; n];
    let mut a = vec![0.0; n];
    let mut factors: Vec<(f64, faer::linalg::solvers::Llt<f64>)> = Vec::new();
    let last_interval = intervals.len() - 1;
    for (index, interval) in intervals.iter().enumerate() {
        dynamics.impulse(&interval.jumps, &mut v);
        dynamics.acceleration(&q, &v, &interval.heights, &interval.rates, &mut a);
        let length = interval.end - interval.start;
        let last = index == last_interval;
        if length <= 0.0 {
            while recorder.next_time().is_some_and(|time| time <= interval.start) {
                recorder.record(&q, &v, &a, &interval.heights, &interval.rates);
            }
            continue;
        }
        let steps = (length / nominal * (1.0 - 1e-12)).ceil().max(1.0);
        if statistics.accepted as f64 + steps > MAX_STEPS as f64 {
            return Err(TimestepError::TooManySteps { limit: MAX_STEPS, time: interval.start });
        }
        let h = length / steps;
        let factor = match factors.iter().position(|(step, _)| *step == h) {
            Some(found) => found,
            None => {
                let effective = Mat::from_fn(n, n, |i, j| {
                    dynamics.mass[(i, j)]
                        + GAMMA * h * dynamics.damping[(i, j)]
                        + BETA * h * h * dynamics.stiffness[(i, j)]
                });
                let llt =
                    effective.llt(Side::Lower).map_err(|_| TimestepError::EffectiveStiffness { step: h })?;
                statistics.factorisations += 1;
                factors.push((h, llt));
                factors.len() - 1
            }
        };
        let steps = steps as u64;
        let mut rhs = Mat::<f64>::zeros(n, 1);
        let (mut q_new, mut v_new, mut a_new) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut q_predicted, mut v_predicted) = (vec![0.0; n], vec![0.0; n]);
        let (mut heights, mut sample_heights) = (vec![0.0; dynamics.r], vec![0.0; dynamics.r]);
        let (mut qs, mut vs, mut accelerations) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for step in 0..steps {
            let t0 = interval.start + step as f64 * h;
            let t1 = if step + 1 == steps { interval.end } else { interval.start + (step + 1) as f64 * h };
            interval.heights_into(t1, &mut heights);
            for i in 0..n {
                q_predicted[i] = q[i] + h * v[i] + (0.5 - BETA) * h * h * a[i];
                v_predicted[i] = v[i] + (1.0 - GAMMA) * h * a[i];
            }
            for i in 0..n {
                let mut value = 0.0;
                for k in 0..dynamics.r {
                    value += dynamics.input_stiffness[(i, k)] * heights[k]
                        + dynamics.input_damping[(i, k)] * interval.rates[k];
                }
                for j in 0..n {
                    value -= dynamics.damping[(i, j)] * v_predicted[j]
                        + dynamics.stiffness[(i, j)] * q_predicted[j];
                }
                rhs[(i, 0)] = value;
            }
            factors[factor].1.solve_in_place(rhs.as_mut());
            for i in 0..n {
                a_new[i] = rhs[(i, 0)];
                q_new[i] = q_predicted[i] + BETA * h * h * a_new[i];
                v_new[i] = v_predicted[i] + GAMMA * h * a_new[i];
            }
            statistics.accepted += 1;
            statistics.evaluations += 1;
            // Samples in [t0, t1) (and t1 itself at the very end).
            let inclusive = last && step + 1 == steps;
            while let Some(time) = recorder.next_time() {
                if time > t1 || (time == t1 && !inclusive) {
                    break;
                }
                let theta = ((time - t0) / (t1 - t0)).clamp(0.0, 1.0);
                for i in 0..n {
                    qs[i] = hermite(theta, h, q[i], v[i], q_new[i], v_new[i]);
                    vs[i] = hermite(theta, h, v[i], a[i], v_new[i], a_new[i]);
                    accelerations[i] = a[i] + theta * (a_new[i] - a[i]);
                }
                interval.heights_into(time, &mut sample_heights);
                recorder.record(&qs, &vs, &accelerations, &sample_heights, &interval.rates);
            }
            std::mem::swap(&mut q, &mut q_new);
            std::mem::swap(&mut v, &mut v_new);
            std::mem::swap(&mut a, &mut a_new);
        }
    }
    Ok(())
}
