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
//!
//! One-sided contact: the flying links' linear force, which depends on the
//! new state, is subtracted from the right-hand side, so the step's
//! equation becomes `(S − Σ_flying cᵢ aᵢ aᵢᵀ) a₁ = R` with S the effective
//! mass above and `cᵢ = βΔt² kᵢ + γΔt bᵢ`. It is solved from S's factor by
//! the Woodbury identity (S⁻¹ aᵢ kept with each factor, then a small system
//! in the flying wheels), from the wheels' rows, never from a matrix of the
//! contact regime. A flying damped spring's deflection follows its exact
//! exponential, `δ(t + τ) = N₀/k + (δ − N₀/k) e^{−kτ/b}`. After each step
//! the wheels' event functions are checked on the Hermite interpolant at
//! the step's end and at interior points; the first root is located on the
//! interpolant by bisection (the search in `contact`, shared with RK45),
//! the step is taken again to end there (with its own factor), the wheel
//! switches, the acceleration is evaluated anew from the equations of
//! motion, and the stepping goes on to the next grid point. A wheel that has just switched counts as ≥ 0 at that instant.

use faer::linalg::solvers::{Llt, Solve};
use faer::{Mat, Side};

use crate::contact::{Span, StepStates, Wheels};
use crate::dynamics::{Dynamics, Interval};
use crate::error::TimestepError;
use crate::record::Recorder;
use crate::{ContactEvent, Statistics};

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

/// The effective mass's factor for one step length, with S⁻¹ aᵢ for every
/// wheel and the wheels' products `aⱼ·S⁻¹aᵢ`.
struct Factor {
    llt: Llt<f64>,
    /// S⁻¹ aᵢ, one column per wheel.
    pushed: Mat<f64>,
    /// `aⱼ·S⁻¹aᵢ` at (j, i).
    gram: Mat<f64>,
}

fn factorise(
    dynamics: &Dynamics,
    wheels: &Wheels,
    h: f64,
    statistics: &mut Statistics,
) -> Result<Factor, TimestepError> {
    let n = dynamics.n;
    let effective = Mat::from_fn(n, n, |i, j| {
        dynamics.mass[(i, j)]
            + GAMMA * h * dynamics.damping[(i, j)]
            + BETA * h * h * dynamics.stiffness[(i, j)]
    });
    let llt = effective.llt(Side::Lower).map_err(|_| TimestepError::EffectiveStiffness { step: h })?;
    statistics.factorisations += 1;
    let w = wheels.len();
    let rows = Mat::from_fn(n, w, |i, j| wheels.list[j].row[i]);
    let pushed = llt.solve(&rows);
    let gram = Mat::from_fn(w, w, |j, i| (0..n).map(|d| wheels.list[j].row[d] * pushed[(d, i)]).sum::<f64>());
    Ok(Factor { llt, pushed, gram })
}

/// The scheme's state at a step's end: q, v, a and the flying springs'
/// deflections.
#[derive(Clone, Debug)]
struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    deflection: Vec<f64>,
}

impl State {
    fn zeros(n: usize, w: usize) -> Self {
        State { q: vec![0.0; n], v: vec![0.0; n], a: vec![0.0; n], deflection: vec![0.0; w] }
    }
}

/// What every step of one interval shares.
struct Stepper<'a> {
    dynamics: &'a Dynamics,
    wheels: &'a Wheels,
    interval: &'a Interval,
}

/// Buffers of one step.
struct Buffers {
    rhs: Mat<f64>,
    q_predicted: Vec<f64>,
    v_predicted: Vec<f64>,
    heights: Vec<f64>,
}

impl Stepper<'_> {
    /// The one-sided acceleration from the equations of motion.
    fn acceleration(&self, flying: &[bool], q: &[f64], v: &[f64], heights: &[f64], out: &mut [f64]) {
        self.dynamics.acceleration(q, v, heights, &self.interval.rates, out);
        self.wheels.correct(flying, q, v, heights, &self.interval.rates, out);
    }

    /// One step of length `h` from `from` to `to`, ending at `t1`.
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &self,
        flying: &[bool],
        from: &State,
        t1: f64,
        h: f64,
        factor: &Factor,
        to: &mut State,
        buffers: &mut Buffers,
    ) {
        let (dynamics, interval) = (self.dynamics, self.interval);
        let n = dynamics.n;
        let Buffers { rhs, q_predicted, v_predicted, heights } = buffers;
        interval.heights_into(t1, heights);
        for i in 0..n {
            q_predicted[i] = from.q[i] + h * from.v[i] + (0.5 - BETA) * h * h * from.a[i];
            v_predicted[i] = from.v[i] + (1.0 - GAMMA) * h * from.a[i];
        }
        for i in 0..n {
            let mut value = 0.0;
            for k in 0..dynamics.r {
                value += dynamics.input_stiffness[(i, k)] * heights[k]
                    + dynamics.input_damping[(i, k)] * interval.rates[k];
            }
            for j in 0..n {
                value -=
                    dynamics.damping[(i, j)] * v_predicted[j] + dynamics.stiffness[(i, j)] * q_predicted[j];
            }
            rhs[(i, 0)] = value;
        }
        let flights: Vec<usize> = (0..flying.len()).filter(|&i| flying[i]).collect();
        for &w in &flights {
            let wheel = &self.wheels.list[w];
            let force = wheel.force(q_predicted, v_predicted, heights, &interval.rates);
            for i in 0..n {
                rhs[(i, 0)] -= wheel.row[i] * force;
            }
        }
        factor.llt.solve_in_place(rhs.as_mut());
        if !flights.is_empty() {
            // (S − A C Aᵀ) a₁ = R: with y = Aᵀ a₁, (I − Aᵀ S⁻¹ A C) y = Aᵀ S⁻¹ R
            // and a₁ = S⁻¹ R + S⁻¹ A C y.
            let weight: Vec<f64> = flights
                .iter()
                .map(|&w| {
                    let wheel = &self.wheels.list[w];
                    BETA * h * h * wheel.stiffness + GAMMA * h * wheel.damping
                })
                .collect();
            let m = flights.len();
            let system = Mat::from_fn(m, m, |p, s| {
                f64::from(u8::from(p == s)) - factor.gram[(flights[p], flights[s])] * weight[s]
            });
            let projected = Mat::from_fn(m, 1, |p, _| {
                (0..n).map(|i| self.wheels.list[flights[p]].row[i] * rhs[(i, 0)]).sum::<f64>()
            });
            let y = system.partial_piv_lu().solve(&projected);
            for (s, &w) in flights.iter().enumerate() {
                let amount = weight[s] * y[(s, 0)];
                for i in 0..n {
                    rhs[(i, 0)] += factor.pushed[(i, w)] * amount;
                }
            }
        }
        for i in 0..n {
            to.a[i] = rhs[(i, 0)];
            to.q[i] = q_predicted[i] + BETA * h * h * to.a[i];
            to.v[i] = v_predicted[i] + GAMMA * h * to.a[i];
        }
        for (w, wheel) in self.wheels.list.iter().enumerate() {
            to.deflection[w] =
                if flying[w] { wheel.relaxed(from.deflection[w], h) } else { from.deflection[w] };
        }
    }

    /// The Hermite interpolant of the step of length `h` from `from` to
    /// `to` at θ into `out`.
    fn interpolate(&self, flying: &[bool], theta: f64, h: f64, from: &State, to: &State, out: &mut State) {
        for i in 0..from.q.len() {
            out.q[i] = hermite(theta, h, from.q[i], from.v[i], to.q[i], to.v[i]);
            out.v[i] = hermite(theta, h, from.v[i], from.a[i], to.v[i], to.a[i]);
            out.a[i] = from.a[i] + theta * (to.a[i] - from.a[i]);
        }
        for (w, wheel) in self.wheels.list.iter().enumerate() {
            out.deflection[w] =
                if flying[w] { wheel.relaxed(from.deflection[w], theta * h) } else { from.deflection[w] };
        }
    }

    /// Records the samples in [t0, t1) (and at t1 when `inclusive`) on the
    /// step of length `h` from `from` to `to`.
    #[allow(clippy::too_many_arguments)]
    fn record(
        &self,
        flying: &[bool],
        recorder: &mut Recorder<'_>,
        (t0, t1, h): (f64, f64, f64),
        inclusive: bool,
        from: &State,
        to: &State,
        sample: &mut State,
        heights: &mut [f64],
    ) {
        while let Some(time) = recorder.next_time() {
            if time > t1 || (time == t1 && !inclusive) {
                break;
            }
            let theta = ((time - t0) / (t1 - t0)).clamp(0.0, 1.0);
            self.interpolate(flying, theta, h, from, to, sample);
            self.interval.heights_into(time, heights);
            recorder.record(
                &sample.q,
                &sample.v,
                &sample.a,
                heights,
                &self.interval.rates,
                flying,
                &sample.deflection,
            );
        }
    }
}

/// A step's states for the event search: its Hermite interpolant inside,
/// loaded into `probe`, and `to` itself at its end.
struct Interpolant<'a> {
    stepper: &'a Stepper<'a>,
    flying: &'a [bool],
    h: f64,
    from: &'a State,
    to: &'a State,
    probe: &'a mut State,
    at_end: bool,
}

impl StepStates for Interpolant<'_> {
    fn load(&mut self, theta: Option<f64>) {
        self.at_end = theta.is_none();
        if let Some(theta) = theta {
            self.stepper.interpolate(self.flying, theta, self.h, self.from, self.to, self.probe);
        }
    }

    fn current(&self) -> (&[f64], &[f64], &[f64]) {
        let state = if self.at_end { self.to } else { &*self.probe };
        (&state.q, &state.v, &state.deflection)
    }
}

pub(crate) fn integrate(
    dynamics: &Dynamics,
    wheels: &Wheels,
    intervals: &[Interval],
    recorder: &mut Recorder<'_>,
    nominal: f64,
    statistics: &mut Statistics,
    events: &mut Vec<ContactEvent>,
) -> Result<(), TimestepError> {
    let n = dynamics.n;
    let w = wheels.len();
    let mut state = State::zeros(n, w);
    state.q = dynamics.rest(&intervals[0].heights)?;
    wheels.check_start(&state.q, &intervals[0].heights)?;
    let mut next = State::zeros(n, w);
    let mut probe = State::zeros(n, w);
    let mut flying = vec![false; w];
    let mut fresh = vec![false; w];
    let mut factors: Vec<(f64, Factor)> = Vec::new();
    let mut buffers = Buffers {
        rhs: Mat::zeros(n, 1),
        q_predicted: vec![0.0; n],
        v_predicted: vec![0.0; n],
        heights: vec![0.0; dynamics.r],
    };
    let mut heights = vec![0.0; dynamics.r];
    let last_interval = intervals.len() - 1;
    for (index, interval) in intervals.iter().enumerate() {
        let stepper = Stepper { dynamics, wheels, interval };
        wheels.at_breakpoint(
            dynamics,
            interval,
            &state.q,
            &mut state.v,
            &mut flying,
            &mut state.deflection,
            &mut fresh,
            events,
        )?;
        stepper.acceleration(&flying, &state.q, &state.v, &interval.heights, &mut state.a);
        let length = interval.end - interval.start;
        let last = index == last_interval;
        if length <= 0.0 {
            while recorder.next_time().is_some_and(|time| time <= interval.start) {
                recorder.record(
                    &state.q,
                    &state.v,
                    &state.a,
                    &interval.heights,
                    &interval.rates,
                    &flying,
                    &state.deflection,
                );
            }
            continue;
        }
        let steps = (length / nominal * (1.0 - 1e-12)).ceil().max(1.0);
        if statistics.accepted as f64 + steps > MAX_STEPS as f64 {
            return Err(TimestepError::TooManySteps { limit: MAX_STEPS, time: interval.start });
        }
        let h = length / steps;
        let grid = match factors.iter().position(|(step, _)| *step == h) {
            Some(found) => found,
            None => {
                factors.push((h, factorise(dynamics, wheels, h, statistics)?));
                factors.len() - 1
            }
        };
        let steps = steps as u64;
        // Grid point j, the next is j + 1; t is j's time or, after an
        // event, between j and j + 1.
        let mut j = 0u64;
        let mut t = interval.start;
        let mut on_grid = true;
        while j < steps {
            if w > 0 {
                interval.heights_into(t, &mut heights);
                let switched = wheels.switch_negative(
                    t,
                    &state.q,
                    &state.v,
                    &heights,
                    &interval.rates,
                    &mut flying,
                    &mut state.deflection,
                    &mut fresh,
                    events,
                )?;
                if switched {
                    stepper.acceleration(&flying, &state.q, &state.v, &heights, &mut state.a);
                }
            }
            let t1 = if j + 1 == steps { interval.end } else { interval.start + (j + 1) as f64 * h };
            let one_off;
            let (this, factor) = if on_grid {
                (h, &factors[grid].1)
            } else {
                let this = t1 - t;
                one_off = factorise(dynamics, wheels, this, statistics)?;
                (this, &one_off)
            };
            stepper.advance(&flying, &state, t1, this, factor, &mut next, &mut buffers);
            statistics.accepted += 1;
            statistics.evaluations += 1;
            let event = if w > 0 {
                let mut states = Interpolant {
                    stepper: &stepper,
                    flying: &flying,
                    h: this,
                    from: &state,
                    to: &next,
                    probe: &mut probe,
                    at_end: false,
                };
                let span = Span { start: t, end: t1, length: t1 - t };
                wheels.first_event(&flying, interval, span, &mut states, &mut heights)
            } else {
                None
            };
            match event {
                None => {
                    // Samples in [t, t1) (and t1 itself at the very end).
                    let inclusive = last && j + 1 == steps;
                    stepper.record(
                        &flying,
                        recorder,
                        (t, t1, this),
                        inclusive,
                        &state,
                        &next,
                        &mut probe,
                        &mut heights,
                    );
                    std::mem::swap(&mut state, &mut next);
                    t = t1;
                    j += 1;
                    on_grid = true;
                    fresh.fill(false);
                }
                Some((time, group)) => {
                    let length = time - t;
                    if time < t1 {
                        let factor = factorise(dynamics, wheels, length, statistics)?;
                        stepper.advance(&flying, &state, time, length, &factor, &mut next, &mut buffers);
                        statistics.evaluations += 1;
                    }
                    stepper.record(
                        &flying,
                        recorder,
                        (t, time, length),
                        false,
                        &state,
                        &next,
                        &mut probe,
                        &mut heights,
                    );
                    std::mem::swap(&mut state, &mut next);
                    interval.heights_into(time, &mut heights);
                    fresh.fill(false);
                    for i in group {
                        wheels.switch(
                            i,
                            time,
                            &state.q,
                            &heights,
                            &mut flying,
                            &mut state.deflection,
                            events,
                            false,
                        )?;
                        fresh[i] = true;
                    }
                    stepper.acceleration(&flying, &state.q, &state.v, &heights, &mut state.a);
                    t = time;
                    on_grid = time == t1;
                    if on_grid {
                        j += 1;
                    }
                }
            }
        }
        if last {
            // Samples at the very end after an event located there.
            while recorder.next_time().is_some_and(|time| time <= interval.end) {
                interval.heights_into(interval.end, &mut heights);
                recorder.record(
                    &state.q,
                    &state.v,
                    &state.a,
                    &heights,
                    &interval.rates,
                    &flying,
                    &state.deflection,
                );
            }
        }
    }
    Ok(())
}
