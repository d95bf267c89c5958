//! The equations of motion as the steppers see them, and the input's
//! intervals: `M q'' + B q' + K q = Ke h(t) + Be h'(t)` with h linear on each
//! interval between breakpoints, and the impulse rule at jumps.
//!
//! Nothing here decomposes a matrix into modes: M and K are factorised by
//! Cholesky, that is all.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use railmodal_assembly::System;
use railmodal_model::Signal;

use crate::error::TimestepError;

/// The matrices of the first-order form, `q' = v`,
/// `v' = M⁻¹ (Ke h + Be h' − B v − K q)`.
#[derive(Clone, Debug)]
pub(crate) struct Dynamics {
    pub n: usize,
    pub r: usize,
    pub mass: Mat<f64>,
    pub damping: Mat<f64>,
    pub stiffness: Mat<f64>,
    pub input_stiffness: Mat<f64>,
    pub input_damping: Mat<f64>,
    /// M⁻¹ K, M⁻¹ B, M⁻¹ Ke, M⁻¹ Be.
    pub mass_stiffness: Mat<f64>,
    pub mass_damping: Mat<f64>,
    pub mass_input: Mat<f64>,
    pub mass_input_rate: Mat<f64>,
}

impl Dynamics {
    pub(crate) fn new(system: &System) -> Result<Self, TimestepError> {
        let factor = system.mass.llt(Side::Lower).map_err(|_| TimestepError::MassNotPositiveDefinite)?;
        Ok(Dynamics {
            n: system.len(),
            r: system.inputs.len(),
            mass: system.mass.clone(),
            damping: system.damping.clone(),
            stiffness: system.stiffness.clone(),
            input_stiffness: system.input_stiffness.clone(),
            input_damping: system.input_damping.clone(),
            mass_stiffness: factor.solve(&system.stiffness),
            mass_damping: factor.solve(&system.damping),
            mass_input: factor.solve(&system.input_stiffness),
            mass_input_rate: factor.solve(&system.input_damping),
        })
    }

    /// `q'' = M⁻¹ (Ke h + Be h' − B v − K q)` into `out`.
    pub(crate) fn acceleration(&self, q: &[f64], v: &[f64], h: &[f64], rate: &[f64], out: &mut [f64]) {
        for i in 0..self.n {
            let mut sum = 0.0;
            for j in 0..self.n {
                sum -= self.mass_stiffness[(i, j)] * q[j] + self.mass_damping[(i, j)] * v[j];
            }
            for k in 0..self.r {
                sum += self.mass_input[(i, k)] * h[k] + self.mass_input_rate[(i, k)] * rate[k];
            }
            out[i] = sum;
        }
    }

    /// The velocity jump `M⁻¹ Be Δh` a jump of the rail heights causes.
    pub(crate) fn impulse(&self, jumps: &[f64], v: &mut [f64]) {
        for i in 0..self.n {
            v[i] += (0..self.r).map(|k| self.mass_input_rate[(i, k)] * jumps[k]).sum::<f64>();
        }
    }

    /// The static equilibrium on heights h: `K q = Ke h`.
    pub(crate) fn rest(&self, heights: &[f64]) -> Result<Vec<f64>, TimestepError> {
        let factor = self.stiffness.llt(Side::Lower).map_err(|_| TimestepError::SingularStiffness)?;
        let rhs = Mat::from_fn(self.n, 1, |i, _| {
            (0..self.r).map(|k| self.input_stiffness[(i, k)] * heights[k]).sum()
        });
        let solution = factor.solve(&rhs);
        let q: Vec<f64> = (0..self.n).map(|i| solution[(i, 0)]).collect();
        if q.iter().all(|value| value.is_finite()) { Ok(q) } else { Err(TimestepError::SingularStiffness) }
    }

    /// A rough largest natural frequency, `‖M⁻¹ K‖_∞^{1/2}` (an upper bound
    /// of the spectral radius, no eigen solve), for step-size guesses.
    pub(crate) fn frequency_bound(&self) -> f64 {
        (0..self.n)
            .map(|i| (0..self.n).map(|j| self.mass_stiffness[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max)
            .sqrt()
    }
}

/// One interval on which every input is linear: `h(t) = heights + rates (t − start)`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Interval {
    pub start: f64,
    pub end: f64,
    /// h just after `start`.
    pub heights: Vec<f64>,
    /// h' on the interval.
    pub rates: Vec<f64>,
    /// The jump of h at `start` (0 for the first interval, which starts at rest).
    pub jumps: Vec<f64>,
}

impl Interval {
    /// h(t) into `out` (r): the steppers call this several times a step, so
    /// it writes into their buffer rather than allocating.
    pub(crate) fn heights_into(&self, t: f64, out: &mut [f64]) {
        for ((value, h), rate) in out.iter_mut().zip(&self.heights).zip(&self.rates) {
            *value = h + rate * (t - self.start);
        }
    }
}

/// The intervals of `[0, end]` between the signals' breakpoints (a
/// breakpoint at `end` itself starts a last interval of length zero, so that
/// a sample there sees the value after the jump).
pub(crate) fn intervals(signals: &[Signal], end: f64) -> Vec<Interval> {
    let mut times: Vec<f64> = signals
        .iter()
        .flat_map(|signal| signal.knots().iter().map(|knot| knot.at))
        .filter(|&at| at > 0.0 && at <= end)
        .collect();
    times.push(0.0);
    times.sort_by(f64::total_cmp);
    times.dedup();
    let mut list = Vec::with_capacity(times.len());
    for (index, &start) in times.iter().enumerate() {
        let stop = times.get(index + 1).copied().unwrap_or(end);
        list.push(Interval {
            start,
            end: stop,
            heights: signals.iter().map(|signal| signal.value(start)).collect(),
            rates: signals.iter().map(|signal| signal.slope(start)).collect(),
            jumps: if index == 0 {
                vec![0.0; signals.len()]
            } else {
                signals.iter().map(|signal| signal.value(start) - signal.value_before(start)).collect()
            },
        });
    }
    list
}
