//! The event search: each wheel's event function in a regime, exact in
//! closed form, and the march with steps safe by construction (a rigorous
//! bound on a higher derivative) to its first zero.

use faer::c64;
use railmodal_response::{ChannelRow, Measure, Wheel};

use crate::basis::ModalBasis;
use crate::error::DuhamelError;
use crate::map::{Feature, OutputMap, RegimeRow};
use crate::trajectory::{Anchor, propagate, propagate_into, propagate_rigid_one, propagate_uncoupled};

use super::{PROBE, Regime};

/// Zeros of two event functions closer than this (relative to the time,
/// at least 1 s) are one instant: 64 ulps.
const TOGETHER: f64 = 64.0 * f64::EPSILON;

/// The most march steps between two events.
const MAX_STEPS: usize = 10_000_000;

/// One wheel's event function in a regime, positive while the regime
/// holds for the wheel: `f = Σ Re(c_k z_k) + Σ α_j p_j + Σ β_j p'_j +
/// Σ γ_r h_r + Σ ρ_r h'_r + constant`.
#[derive(Clone, Debug)]
pub(super) struct EventRow {
    modal: Vec<c64>,
    /// |modal[k]|, for the bounds (a hypot each, kept rather than redone
    /// at every step of the search).
    modal_norm: Vec<f64>,
    rigid: Vec<f64>,
    rigid_rate: Vec<f64>,
    heights: Vec<f64>,
    rates: Vec<f64>,
    constant: f64,
}

impl EventRow {
    /// The bytes the row holds.
    pub(super) fn bytes(&self) -> usize {
        16 * self.modal.len()
            + 8 * (self.modal_norm.len()
                + self.rigid.len()
                + self.rigid_rate.len()
                + self.heights.len()
                + self.rates.len())
    }

    pub(super) fn new(map: &OutputMap, column: usize, basis: &ModalBasis) -> Self {
        let (m, p, r) = (basis.len(), basis.rigid_len(), basis.inputs());
        let mut row = EventRow {
            modal: vec![c64::new(0.0, 0.0); m],
            modal_norm: Vec::new(),
            rigid: vec![0.0; p],
            rigid_rate: vec![0.0; p],
            heights: vec![0.0; r],
            rates: vec![0.0; r],
            constant: map.constants[column],
        };
        for (f, feature) in map.features.iter().enumerate() {
            let value = map.coefficients[(f, column)];
            match *feature {
                Feature::Real(k) => row.modal[k].re += value,
                Feature::Imaginary(k) => row.modal[k].im -= value,
                Feature::Rigid(j) => row.rigid[j] = value,
                Feature::RigidRate(j) => row.rigid_rate[j] = value,
                Feature::Height(i) => row.heights[i] = value,
                Feature::Rate(i) => row.rates[i] = value,
            }
        }
        row.modal_norm = row.modal.iter().map(|c| c.norm()).collect();
        row
    }
}

/// The event functions of every wheel in one regime.
pub(super) fn event_rows(regime: &Regime, basis: &ModalBasis, wheels: &[Wheel]) -> Vec<EventRow> {
    let r = basis.inputs();
    let rows: Vec<RegimeRow> = (0..wheels.len())
        .map(|w| {
            if regime.flying[w] {
                regime.flying_row(wheels, w, Measure::Rise, r)
            } else {
                let spec = &wheels[w];
                let mut row = ChannelRow::zero(spec.row.len(), r);
                row.displacement = spec.row.iter().map(|a| -spec.stiffness * a).collect();
                row.velocity = spec.row.iter().map(|a| -spec.damping * a).collect();
                row.input[spec.input] = spec.stiffness;
                row.input_rate[spec.input] = spec.damping;
                row.constant = spec.static_force;
                RegimeRow { row, relaxation: Vec::new() }
            }
        })
        .collect();
    let map = OutputMap::of_rows(basis, &rows);
    (0..wheels.len()).map(|w| EventRow::new(&map, w, basis)).collect()
}

/// An event function's value, derivatives, bounds and rounding level at
/// one time.
#[derive(Clone, Copy, Debug)]
struct Local {
    value: f64,
    first: f64,
    second: f64,
    /// A bound on |f''| over the rest of the interval.
    second_bound: f64,
    /// A bound on |f'''| over the rest of the interval.
    third_bound: f64,
    /// The rounding level of value, first and second.
    noise: [f64; 3],
}

/// The state and its derivatives at one time of an anchor's interval.
struct Derivatives {
    z: Vec<c64>,
    z1: Vec<c64>,
    z2: Vec<c64>,
    /// Per mode, |z2[k]|, its growth over the rest of the interval and
    /// |λ_k|: the modal parts of every wheel's curvature bounds, computed
    /// once a step for all the wheels (hypot and exp were most of a step).
    z2_norm: Vec<f64>,
    growth: Vec<f64>,
    lambda_norm: Vec<f64>,
    p: Vec<f64>,
    p1: Vec<f64>,
    p2: Vec<f64>,
    heights: Vec<f64>,
}

impl Derivatives {
    /// A workspace for a march in `basis`: |λ_k| (a block's norm for its
    /// coordinates) is the basis's, the rest is filled at each step.
    fn for_basis(basis: &ModalBasis) -> Self {
        let mut lambda_norm: Vec<f64> = basis.eigenvalues.iter().map(|lambda| lambda.norm()).collect();
        for block in &basis.blocks {
            lambda_norm[block.range()].iter_mut().for_each(|value| *value = block.norm());
        }
        Derivatives {
            z: Vec::new(),
            z1: Vec::new(),
            z2: Vec::new(),
            z2_norm: Vec::new(),
            growth: Vec::new(),
            lambda_norm,
            p: Vec::new(),
            p1: Vec::new(),
            p2: Vec::new(),
            heights: Vec::new(),
        }
    }

    /// The state and its derivatives at τ after the anchor, and the growth
    /// over the `remaining` time of the interval, in place of the last
    /// step's (the march fills it at every step: allocating each time was a
    /// tenth of the search).
    fn fill(&mut self, basis: &ModalBasis, anchor: &Anchor, tau: f64, remaining: f64) {
        let n = basis.len();
        propagate_into(basis, anchor, tau, &mut self.z);
        let z = &self.z;
        self.z1.clear();
        self.z1.extend(
            (0..n).map(|k| basis.eigenvalues[k] * z[k] + anchor.forcing[k] + anchor.forcing_slope[k] * tau),
        );
        // A block's rates couple its coordinates: R z in place of Λ z.
        for block in &basis.blocks {
            let range = block.range();
            for (k, rate) in range.clone().zip(block.apply(&z[range.clone()])) {
                self.z1[k] = rate + anchor.forcing[k] + anchor.forcing_slope[k] * tau;
            }
        }
        let z1 = &self.z1;
        self.z2.clear();
        self.z2.extend((0..n).map(|k| basis.eigenvalues[k] * z1[k] + anchor.forcing_slope[k]));
        for block in &basis.blocks {
            let range = block.range();
            for (k, rate) in range.clone().zip(block.apply(&z1[range.clone()])) {
                self.z2[k] = rate + anchor.forcing_slope[k];
            }
        }
        self.p.clear();
        self.p1.clear();
        for j in 0..anchor.rigid.len() {
            let (p, p1) = propagate_rigid_one(anchor, tau, j);
            self.p.push(p);
            self.p1.push(p1);
        }
        self.p2.clear();
        self.p2.extend(
            (0..anchor.rigid.len()).map(|j| anchor.rigid_forcing[j] + anchor.rigid_forcing_slope[j] * tau),
        );
        self.z2_norm.clear();
        self.z2_norm.extend(self.z2.iter().map(|z| z.norm()));
        // A block's z'' evolves as e^{Rs} z''(τ): each coordinate is bounded
        // by the block's norm of it (times the growth), and z''' = R z''.
        for block in &basis.blocks {
            let range = block.range();
            let norm = self.z2[range.clone()].iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            self.z2_norm[range].iter_mut().for_each(|value| *value = norm);
        }
        self.heights.clear();
        self.heights.extend((0..anchor.heights.len()).map(|r| anchor.height_at(r, tau)));
        // A decaying mode's growth is 1: exp(0), without the call.
        self.growth.clear();
        self.growth.extend(basis.eigenvalues.iter().map(|lambda| {
            let rate = lambda.re.max(0.0);
            if rate == 0.0 { 1.0 } else { (rate * remaining).exp() }
        }));
        for block in &basis.blocks {
            let growth = block.growth(remaining);
            self.growth[block.range()].iter_mut().for_each(|value| *value = growth);
        }
    }
}

/// Rounding of a sum of terms of these magnitudes.
pub(super) const NOISE: f64 = 64.0 * f64::EPSILON;

impl EventRow {
    /// The value alone at τ after the anchor (no derivatives).
    ///
    /// The root search calls it about ten times an event: it allocates
    /// nothing where the basis has no blocks, and sums as
    /// [`EventRow::local`] does.
    fn value_only(&self, basis: &ModalBasis, anchor: &Anchor, tau: f64) -> f64 {
        let mut sum = self.constant;
        if basis.blocks.is_empty() {
            for (k, c) in self.modal.iter().enumerate() {
                let z = propagate_uncoupled(basis, anchor, tau, k);
                sum += c.re * z.re - c.im * z.im;
            }
        } else {
            for (c, z) in self.modal.iter().zip(&propagate(basis, anchor, tau)) {
                sum += c.re * z.re - c.im * z.im;
            }
        }
        for j in 0..self.rigid.len() {
            let (p, p1) = propagate_rigid_one(anchor, tau, j);
            sum += self.rigid[j] * p + self.rigid_rate[j] * p1;
        }
        for i in 0..self.heights.len() {
            sum += self.heights[i] * anchor.height_at(i, tau) + self.rates[i] * anchor.rates[i];
        }
        sum
    }

    fn local(&self, state: &Derivatives, anchor: &Anchor, tau: f64, remaining: f64) -> Local {
        let (mut value, mut first, mut second) = (self.constant, 0.0, 0.0);
        let mut size = [self.constant.abs(), 0.0, 0.0];
        let (mut second_bound, mut third_bound) = (0.0, 0.0);
        for k in 0..self.modal.len() {
            let c = self.modal[k];
            let term = |z: c64| c.re * z.re - c.im * z.im;
            let (a, b, d) = (term(state.z[k]), term(state.z1[k]), term(state.z2[k]));
            value += a;
            first += b;
            second += d;
            // The rounding of the two products actually summed (an
            // undamped mode's Im z = η'/ω is large for a soft mode but
            // enters no real channel).
            let terms = |z: c64| (c.re * z.re).abs() + (c.im * z.im).abs();
            size[0] += terms(state.z[k]);
            size[1] += terms(state.z1[k]);
            size[2] += terms(state.z2[k]);
            let curvature = self.modal_norm[k] * state.z2_norm[k] * state.growth[k];
            second_bound += curvature;
            third_bound += curvature * state.lambda_norm[k];
        }
        let (mut rigid_now, mut rigid_end, mut rigid_third) = (0.0, 0.0, 0.0);
        for j in 0..self.rigid.len() {
            let (alpha, beta) = (self.rigid[j], self.rigid_rate[j]);
            let slope = anchor.rigid_forcing_slope[j];
            value += alpha * state.p[j] + beta * state.p1[j];
            first += alpha * state.p1[j] + beta * state.p2[j];
            second += alpha * state.p2[j] + beta * slope;
            size[0] += (alpha * state.p[j]).abs() + (beta * state.p1[j]).abs();
            size[1] += (alpha * state.p1[j]).abs() + (beta * state.p2[j]).abs();
            size[2] += (alpha * state.p2[j]).abs() + (beta * slope).abs();
            rigid_now += alpha * state.p2[j] + beta * slope;
            rigid_end += alpha * (anchor.rigid_forcing[j] + slope * (tau + remaining)) + beta * slope;
            rigid_third += alpha * slope;
        }
        second_bound += rigid_now.abs().max(rigid_end.abs());
        third_bound += rigid_third.abs();
        for i in 0..self.heights.len() {
            let (gamma, rho) = (self.heights[i], self.rates[i]);
            value += gamma * state.heights[i] + rho * anchor.rates[i];
            first += gamma * anchor.rates[i];
            size[0] += (gamma * state.heights[i]).abs() + (rho * anchor.rates[i]).abs();
            size[1] += (gamma * anchor.rates[i]).abs();
        }
        Local {
            value,
            first,
            second,
            second_bound,
            third_bound,
            noise: [NOISE * size[0], NOISE * size[1], NOISE * size[2]],
        }
    }
}

impl Local {
    /// Whether the function is leaving its positive side right now: below
    /// zero beyond rounding, or at zero (within rounding) and falling.
    fn leaving(&self) -> bool {
        if self.value < -self.noise[0] {
            return true;
        }
        if self.value > self.noise[0] {
            return false;
        }
        if self.first < -self.noise[1] {
            return true;
        }
        if self.first > self.noise[1] {
            return false;
        }
        self.second < -self.noise[2]
    }

    /// [`quadratic_step`] of the function's value, slope and bound on |f''|.
    fn quadratic_step(&self) -> f64 {
        quadratic_step(self.value.max(0.0), self.first, self.second_bound)
    }

    /// [`cubic_step`] of the function's value, slopes and bound on |f'''|.
    fn cubic_step(&self) -> f64 {
        cubic_step(self.value.max(0.0), self.first, self.second, self.third_bound)
    }
}

/// The smallest of the functions' safe steps (steps over which each
/// certainly stays positive), or, if none is below `reach` (the rest of the
/// interval), a value not below it: the march goes to the interval's end
/// either way. Each safe step is the larger of a quadratic and a cubic
/// bound's, so a function whose quadratic step already reaches the
/// smallest so far (or `reach`) cannot lower it, and its cubic step (a
/// bisection, most of a step's cost) is not computed: the same step as the
/// smallest of them all.
fn smallest_safe_step(locals: &[Local], reach: f64) -> f64 {
    let mut smallest = f64::INFINITY;
    for local in locals {
        let quadratic = local.quadratic_step();
        if quadratic >= smallest.min(reach) {
            continue;
        }
        smallest = smallest.min(quadratic.max(local.cubic_step()));
    }
    smallest
}

/// The first positive root of `f + f₁ s − c s²/2` (f ≥ 0, c ≥ 0): where
/// the lower bound from a bound c on |f''| first reaches zero.
fn quadratic_step(f: f64, f1: f64, c: f64) -> f64 {
    if c <= 0.0 {
        return if f1 >= 0.0 { f64::INFINITY } else { f / -f1 };
    }
    let root = (f1 * f1 + 2.0 * c * f).sqrt();
    // Both forms are the same root; each avoids cancellation on its side.
    if f1 < 0.0 { 2.0 * f / (root - f1) } else { (f1 + root) / c }
}

/// The first positive root of `P(s) = f + f₁ s + f₂ s²/2 − c s³/6`
/// (f ≥ 0, c ≥ 0): where the lower bound from a bound c on |f'''| first
/// reaches zero. P is cut at its critical points into monotone pieces; the
/// first piece that ends below zero holds the root, found by bisection (the
/// value returned is on the safe side).
fn cubic_step(f: f64, f1: f64, f2: f64, c: f64) -> f64 {
    if c <= 0.0 || !c.is_finite() {
        return 0.0;
    }
    let p = |s: f64| f + s * (f1 + s * (0.5 * f2 - s * c / 6.0));
    // P'(s) = f₁ + f₂ s − c s²/2.
    let discriminant = f2 * f2 + 2.0 * c * f1;
    // The positive critical points, ascending (at most two: no list to
    // allocate, at every step of every wheel's search).
    let ends = if discriminant >= 0.0 {
        let root = discriminant.sqrt();
        let (mut first, mut second) = ((f2 - root) / c, (f2 + root) / c);
        if first.total_cmp(&second).is_gt() {
            (first, second) = (second, first);
        }
        [first, second]
    } else {
        [f64::NAN; 2]
    };
    let mut low = 0.0;
    for end in ends.into_iter().filter(|&s| s > 0.0).map(Some).chain(std::iter::once(None)) {
        let high = match end {
            Some(end) if p(end) > 0.0 => {
                low = end;
                continue;
            }
            Some(end) => end,
            None => {
                // P → −∞: from the scale where the cubic term overtakes
                // the others, double until P is negative.
                let scale = (6.0 * f / c).cbrt().max((6.0 * f1.abs() / c).sqrt()).max(3.0 * f2.abs() / c);
                let mut high = (2.0 * low).max(scale).max(f64::MIN_POSITIVE);
                while p(high) > 0.0 && high.is_finite() {
                    high *= 2.0;
                }
                high
            }
        };
        // A safe step need not be the root to the last digit: a part in 10⁴
        // below it keeps the march's convergence to a zero fast.
        let (safe, _) = railmodal_roots::bisect(
            low,
            high,
            railmodal_roots::MAX_HALVINGS,
            |a, b| b - a <= 1e-4 * b,
            // Not above zero (NaN included) is the far side.
            |middle| p(middle).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater),
        );
        return safe;
    }
    low
}

/// The probe length at time t.
pub(super) fn probe(t: f64) -> f64 {
    PROBE.max(8.0 * f64::EPSILON * t.abs())
}

/// The first event of an interval: from the anchor to `until`, the first
/// time one of the event functions leaves its positive side, and which.
/// `fresh` wheels switched at the anchor's time and are not tested there.
/// Every wheel whose zero falls at the same instant (within rounding)
/// switches with the first.
pub(super) fn march(
    basis: &ModalBasis,
    rows: &[EventRow],
    anchor: &Anchor,
    until: f64,
    fresh: &[usize],
) -> Result<Option<(f64, Vec<usize>)>, DuhamelError> {
    let mut t = anchor.time;
    // The last time every function was seen on its positive side.
    let mut safe = t;
    let mut state = Derivatives::for_basis(basis);
    let mut locals: Vec<Local> = Vec::with_capacity(rows.len());
    let mut roots: Vec<(f64, usize)> = Vec::new();
    for _ in 0..MAX_STEPS {
        let tau = t - anchor.time;
        let remaining = (until - t).max(0.0);
        state.fill(basis, anchor, tau, remaining);
        locals.clear();
        locals.extend(rows.iter().map(|row| row.local(&state, anchor, tau, remaining)));
        // A function below zero beyond its rounding (or at zero and
        // falling): at the anchor the event is now, later it crossed since
        // the last safe time. Within rounding of zero is not a crossing:
        // a wheel that has just switched starts there.
        roots.clear();
        for (w, local) in locals.iter().enumerate() {
            if !local.leaving() || (t == anchor.time && fresh.contains(&w)) {
                continue;
            }
            let time = if t == anchor.time {
                t
            } else {
                railmodal_roots::illinois(
                    |time| rows[w].value_only(basis, anchor, time - anchor.time),
                    safe,
                    t,
                )
            };
            roots.push((time, w));
        }
        if let Some(first) = roots.iter().map(|&(time, _)| time).reduce(f64::min) {
            // Wheels whose zeros lie within rounding of the first switch
            // with it (a symmetric pair lifting together), rather than
            // through a regime that lasts no time.
            let together = first + TOGETHER * first.abs().max(1.0);
            let wheels = roots.iter().filter(|&&(time, _)| time <= together).map(|&(_, w)| w).collect();
            return Ok(Some((first, wheels)));
        }
        if t >= until {
            return Ok(None);
        }
        safe = t;
        // The safe step, or past a touch of zero by the probe length (a dip
        // shorter than that is not resolved).
        let step = smallest_safe_step(&locals, until - t).max(probe(t));
        t = if step >= until - t { until } else { t + step };
    }
    Err(DuhamelError::Chattering { what: "the event search did not advance", time: t })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A function's whole safe step: the larger of its quadratic and cubic
    /// bounds' steps.
    fn safe_step(local: &Local) -> f64 {
        local.quadratic_step().max(local.cubic_step())
    }

    proptest::proptest! {
        /// The march's step, which skips the cubic bound of functions whose
        /// quadratic step cannot be the smallest, is the smallest of every
        /// function's whole safe step, bit for bit, wherever that is below
        /// the rest of the interval; where it is not, neither is the
        /// march's (the march then goes to the interval's end). Values of
        /// both signs and bounds across many scales, zeros among them.
        #[test]
        fn the_march_step_is_the_smallest_safe_step(
            functions in proptest::collection::vec(
                (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0, -4.0f64..4.0, -4.0f64..4.0, proptest::bool::ANY),
                1..9,
            ),
            reach in -3.0f64..3.0,
        ) {
            let scaled = |exponent: f64| if exponent < -3.5 { 0.0 } else { 10f64.powf(exponent) };
            let locals: Vec<Local> = functions
                .iter()
                .map(|&(value, first, second, second_bound, third_bound, negative)| Local {
                    value: if negative { -scaled(value) } else { scaled(value) },
                    first: first.signum() * scaled(first.abs() - 1.0),
                    second: second.signum() * scaled(second.abs() - 1.0),
                    second_bound: scaled(second_bound),
                    third_bound: scaled(third_bound),
                    noise: [0.0; 3],
                })
                .collect();
            let reach = scaled(reach);
            let every = locals.iter().map(safe_step).fold(f64::INFINITY, f64::min);
            let march = smallest_safe_step(&locals, reach);
            if every < reach {
                proptest::prop_assert_eq!(march.to_bits(), every.to_bits());
            } else {
                proptest::prop_assert!(march >= reach, "{march} below the reach {reach}, every {every}");
            }
        }
    }
}
