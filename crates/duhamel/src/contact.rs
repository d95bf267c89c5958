//! One-sided wheel–rail contact: the exact response of the piecewise-linear
//! vehicle whose wheels can lift off the rail and land again.
//!
//! Between two events the set of wheels on the rail is fixed and the
//! vehicle is linear — a [`Regime`]: the flying wheels' links carry no
//! force, so their stiffness, damping and rail inputs leave the equations,
//! and the static preload they carried becomes a constant force
//! `f = −Σ N₀ a` (the weight they no longer hold). Each regime gets its own
//! [`ModalBasis`] (built when the run first enters it), with rigid
//! coordinates where nothing holds a motion (the vehicle in the air) and,
//! for every flying damped link, one more real coordinate: the relaxing
//! part `d = δ − N₀/k` of its spring's deflection, `d' = −(k/b) d`.
//!
//! A wheel's event function is exact in closed form: its force
//! `N = N₀ − k(a·q − h) − b(a·q' − h')` while on the rail (lift-off when it
//! falls through zero), its rise `a·q − h − N₀/k − d` in flight (touchdown
//! when that falls through zero). Events are found by marching with steps
//! that are safe by construction: from the exact value and derivatives of
//! each function at the current time and a rigorous bound on a higher
//! derivative over the rest of the interval (each modal term's derivative
//! is `z''(τ) e^{λ(t−τ)}`, so `|f''| ≤ Σ |c_k| |z_k''| e^{max(Re λ, 0)Δ}`
//! plus the polynomial terms), the step to the first root of the Taylor
//! lower bound `f + f' s − C s²/2` (or its cubic analogue) cannot pass a
//! zero. The march converges to the first root from the left; near it a
//! probe decides between a crossing (bisection then locates it to the
//! resolution of f64 time) and a touch. No event is missed, whatever the
//! output grid; a dip below zero shorter than [`PROBE`] (10⁻¹² s) is the
//! only thing the search may pass over, and its depth is rounding.
//!
//! At a jump of a rail height the rules are those of a massless wheel: a
//! damped wheel on the rail whose rail drops cannot follow (a damper cannot
//! pull) and flies; a rail rising under a damped wheel on the rail, or into
//! a flying damped wheel, passes the compressive impulse `b·Δ` (the
//! overlap) as in the linear model; an undamped wheel takes no impulse, and
//! lifts at once if its force after the jump is negative. The state is
//! otherwise continuous at every switch (positions and velocities), and is
//! re-expressed in the new regime's basis.

use std::borrow::Cow;
use std::collections::HashMap;

use faer::{Mat, c64};
use railmodal_assembly::System;
use railmodal_model::Signal;
use railmodal_response::{ChannelRow, Measure, Wheel};

use crate::basis::{EntryParts, Equations, ModalBasis};
use crate::cache::{self, RegimeCache};
use crate::error::DuhamelError;
use crate::map::{Feature, OutputMap, RegimeRow};
use crate::trajectory::{
    Anchor, Trajectory, breakpoints, heights_at, propagate, propagate_rigid, rates_at, state_at,
};

/// The shortest dip of an event function below zero the search resolves,
/// s (at times below 10⁴ s; beyond, 8 ulps of the time).
pub const PROBE: f64 = 1e-12;

/// The most contact events one run may have before it is declared
/// chattering.
pub const MAX_EVENTS: usize = 1_000_000;

/// Zeros of two event functions closer than this (relative to the time,
/// at least 1 s) are one instant: 64 ulps.
const TOGETHER: f64 = 64.0 * f64::EPSILON;

/// The most march steps between two events.
const MAX_STEPS: usize = 10_000_000;

/// A set of wheels on the rail and the linear equations that hold while it
/// lasts.
#[derive(Clone, Debug)]
pub struct Regime<'a> {
    /// Per wheel (input order): whether it is off the rail.
    pub flying: Vec<bool>,
    /// The regime's modal basis (its last coordinates are the flying damped
    /// wheels' relaxing deflections).
    pub basis: Cow<'a, ModalBasis>,
    /// Per wheel: the modal coordinate holding its relaxing deflection d
    /// (flying damped wheels only).
    pub relaxation: Vec<Option<usize>>,
}

impl<'a> Regime<'a> {
    /// Every wheel on the rail.
    pub(crate) fn bonded(basis: &'a ModalBasis, wheels: usize) -> Self {
        Regime { flying: vec![false; wheels], basis: Cow::Borrowed(basis), relaxation: vec![None; wheels] }
    }

    /// The row of a flying wheel's force, deflection or rise.
    pub(crate) fn flying_row(
        &self,
        wheels: &[Wheel],
        wheel: usize,
        measure: Measure,
        inputs: usize,
    ) -> RegimeRow {
        let spec = &wheels[wheel];
        let mut row = ChannelRow::zero(spec.row.len(), inputs);
        let free = spec.free_deflection();
        let relax = |coefficient: f64| self.relaxation[wheel].map(|k| (k, coefficient)).into_iter().collect();
        match measure {
            Measure::Deflection => {
                row.constant = free;
                RegimeRow { row, relaxation: relax(1.0) }
            }
            Measure::Rise => {
                row.displacement.clone_from(&spec.row);
                row.input[spec.input] = -1.0;
                row.constant = -free;
                RegimeRow { row, relaxation: relax(-1.0) }
            }
            _ => RegimeRow { row, relaxation: Vec::new() },
        }
    }
}

/// What happened to a wheel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactEventKind {
    /// The wheel's force fell to zero (or a rail dropped away under it):
    /// it leaves the rail.
    LiftOff,
    /// Its rise fell to zero (or the rail rose into it): it is back on the
    /// rail.
    Touchdown,
}

/// One switch of one wheel's contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEvent {
    /// When, s.
    pub time: f64,
    /// The wheel, by index into [`Trajectory::wheels`].
    pub wheel: usize,
    /// Lift-off or touchdown.
    pub kind: ContactEventKind,
    /// Whether it happened at a jump of a rail height.
    pub at_jump: bool,
}

/// One wheel's event function in a regime, positive while the regime
/// holds for the wheel: `f = Σ Re(c_k z_k) + Σ α_j p_j + Σ β_j p'_j +
/// Σ γ_r h_r + Σ ρ_r h'_r + constant`.
#[derive(Clone, Debug)]
struct EventRow {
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
    fn bytes(&self) -> usize {
        16 * self.modal.len()
            + 8 * (self.modal_norm.len()
                + self.rigid.len()
                + self.rigid_rate.len()
                + self.heights.len()
                + self.rates.len())
    }

    fn new(map: &OutputMap, column: usize, basis: &ModalBasis) -> Self {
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
fn event_rows(regime: &Regime<'_>, wheels: &[Wheel]) -> Vec<EventRow> {
    let r = regime.basis.inputs();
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
    let map = OutputMap::of_rows(&regime.basis, &rows);
    (0..wheels.len()).map(|w| EventRow::new(&map, w, &regime.basis)).collect()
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

fn derivatives(basis: &ModalBasis, anchor: &Anchor, tau: f64) -> Derivatives {
    let z = propagate(basis, anchor, tau);
    let mut z1: Vec<c64> = (0..basis.len())
        .map(|k| basis.eigenvalues[k] * z[k] + anchor.forcing[k] + anchor.forcing_slope[k] * tau)
        .collect();
    // A block's rates couple its coordinates: R z in place of Λ z.
    for block in &basis.blocks {
        let range = block.range();
        for (k, rate) in range.clone().zip(block.apply(&z[range.clone()])) {
            z1[k] = rate + anchor.forcing[k] + anchor.forcing_slope[k] * tau;
        }
    }
    let mut z2: Vec<c64> =
        (0..basis.len()).map(|k| basis.eigenvalues[k] * z1[k] + anchor.forcing_slope[k]).collect();
    for block in &basis.blocks {
        let range = block.range();
        for (k, rate) in range.clone().zip(block.apply(&z1[range.clone()])) {
            z2[k] = rate + anchor.forcing_slope[k];
        }
    }
    let (p, p1) = propagate_rigid(anchor, tau);
    let p2 = (0..p.len()).map(|j| anchor.rigid_forcing[j] + anchor.rigid_forcing_slope[j] * tau).collect();
    let mut z2_norm: Vec<f64> = z2.iter().map(|z| z.norm()).collect();
    let mut lambda_norm: Vec<f64> = basis.eigenvalues.iter().map(|lambda| lambda.norm()).collect();
    // A block's z'' evolves as e^{Rs} z''(τ): each coordinate is bounded
    // by the block's norm of it (times the growth), and z''' = R z''.
    for block in &basis.blocks {
        let range = block.range();
        let norm = z2[range.clone()].iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        z2_norm[range.clone()].iter_mut().for_each(|value| *value = norm);
        lambda_norm[range].iter_mut().for_each(|value| *value = block.norm());
    }
    let heights = anchor.heights_at(tau);
    Derivatives { z, z1, z2, z2_norm, growth: Vec::new(), lambda_norm, p, p1, p2, heights }
}

impl Derivatives {
    /// Fills [`Derivatives::growth`] for the `remaining` time of the
    /// interval (a decaying mode's is 1: exp(0), without the call).
    fn with_growth(mut self, basis: &ModalBasis, remaining: f64) -> Self {
        self.growth = basis
            .eigenvalues
            .iter()
            .map(|lambda| {
                let rate = lambda.re.max(0.0);
                if rate == 0.0 { 1.0 } else { (rate * remaining).exp() }
            })
            .collect();
        for block in &basis.blocks {
            let growth = block.growth(remaining);
            self.growth[block.range()].iter_mut().for_each(|value| *value = growth);
        }
        self
    }
}

/// Rounding of a sum of terms of these magnitudes.
const NOISE: f64 = 64.0 * f64::EPSILON;

impl EventRow {
    /// The value alone at τ after the anchor (no derivatives).
    fn value_only(&self, basis: &ModalBasis, anchor: &Anchor, tau: f64) -> f64 {
        let z = propagate(basis, anchor, tau);
        let (p, p1) = propagate_rigid(anchor, tau);
        let heights = anchor.heights_at(tau);
        let mut sum = self.constant;
        for (c, z) in self.modal.iter().zip(&z) {
            sum += c.re * z.re - c.im * z.im;
        }
        for j in 0..self.rigid.len() {
            sum += self.rigid[j] * p[j] + self.rigid_rate[j] * p1[j];
        }
        for i in 0..self.heights.len() {
            sum += self.heights[i] * heights[i] + self.rates[i] * anchor.rates[i];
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

    /// A step over which the function certainly stays positive.
    fn safe_step(&self) -> f64 {
        let value = self.value.max(0.0);
        quadratic_step(value, self.first, self.second_bound).max(cubic_step(
            value,
            self.first,
            self.second,
            self.third_bound,
        ))
    }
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
            |middle| p(middle) <= 0.0,
        );
        return safe;
    }
    low
}

/// The probe length at time t.
fn probe(t: f64) -> f64 {
    PROBE.max(8.0 * f64::EPSILON * t.abs())
}

/// The first event of an interval: from the anchor to `until`, the first
/// time one of the event functions leaves its positive side, and which.
/// `fresh` wheels switched at the anchor's time and are not tested there.
/// Every wheel whose zero falls at the same instant (within rounding)
/// switches with the first.
fn march(
    basis: &ModalBasis,
    rows: &[EventRow],
    anchor: &Anchor,
    until: f64,
    fresh: &[usize],
) -> Result<Option<(f64, Vec<usize>)>, DuhamelError> {
    let mut t = anchor.time;
    // The last time every function was seen on its positive side.
    let mut safe = t;
    for _ in 0..MAX_STEPS {
        let tau = t - anchor.time;
        let remaining = (until - t).max(0.0);
        let state = derivatives(basis, anchor, tau).with_growth(basis, remaining);
        let locals: Vec<Local> = rows.iter().map(|row| row.local(&state, anchor, tau, remaining)).collect();
        // A function below zero beyond its rounding (or at zero and
        // falling): at the anchor the event is now, later it crossed since
        // the last safe time. Within rounding of zero is not a crossing:
        // a wheel that has just switched starts there.
        let mut roots: Vec<(f64, usize)> = Vec::new();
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
        let step = locals.iter().map(Local::safe_step).fold(f64::INFINITY, f64::min).max(probe(t));
        t = if step >= until - t { until } else { t + step };
    }
    Err(DuhamelError::Chattering { what: "the event search did not advance", time: t })
}

/// The regimes met so far, by flying set, with their event rows (rebuilt
/// for a regime the record returns to once they have left the bounded
/// cache: a record meeting a thousand regimes held a thousand sets).
struct Regimes<'a, 's> {
    system: &'s System,
    wheels: &'s [Wheel],
    /// B without the rail links' dampers is zero: only wheels damp.
    only_wheels_damp: bool,
    list: Vec<Regime<'a>>,
    rows: RegimeCache<Vec<EventRow>>,
    /// The entry parts of regimes left (rebuilt for one the run re-enters
    /// once they have left this cache; the bonded basis keeps its own).
    entry_parts: RegimeCache<EntryParts>,
    /// Per regime: whether its basis holds its entry parts now.
    entered: Vec<bool>,
    index: HashMap<Vec<bool>, usize>,
    /// The bytes the regimes' bases keep for the whole record (without
    /// their entry parts), and the budget for them.
    held: usize,
    budget: usize,
}

impl<'a, 's> Regimes<'a, 's> {
    /// [`march`] in `regime`, with its event rows from the cache.
    fn march(
        &mut self,
        regime: usize,
        anchor: &Anchor,
        until: f64,
        fresh: &[usize],
    ) -> Result<Option<(f64, Vec<usize>)>, DuhamelError> {
        let (list, wheels) = (&self.list, self.wheels);
        let rows = self.rows.get_or_insert_with(
            regime,
            || event_rows(&list[regime], wheels),
            |rows| rows.iter().map(EventRow::bytes).sum(),
        );
        march(&list[regime].basis, rows, anchor, until, fresh)
    }

    fn new(basis: &'a ModalBasis, system: &'s System, wheels: &'s [Wheel]) -> Self {
        let n = system.len();
        let largest = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| system.damping[(i, j)].abs())
            .fold(0.0, f64::max);
        let bodies = &system.body_links.1;
        let rest = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| bodies[(i, j)].abs())
            .fold(0.0, f64::max);
        let bonded = Regime::bonded(basis, wheels.len());
        let mut index = HashMap::new();
        index.insert(bonded.flying.clone(), 0);
        Regimes {
            system,
            wheels,
            only_wheels_damp: rest <= 1e-12 * largest,
            list: vec![bonded],
            rows: RegimeCache::new(cache::budget()),
            entry_parts: RegimeCache::new(cache::budget()),
            entered: vec![true],
            index,
            held: 0,
            budget: cache::bases_budget(),
        }
    }

    /// Makes regime `index`'s basis whole again for entering it: its entry
    /// parts from the cache, or from the basis built afresh (the same
    /// arithmetic on the same equations: the same bits).
    fn enter(&mut self, index: usize) -> Result<(), DuhamelError> {
        if self.entered[index] {
            return Ok(());
        }
        let parts = match self.entry_parts.take(index) {
            Some(parts) => parts,
            None => self.build(&self.list[index].flying.clone())?.0.take_entry_parts(),
        };
        self.list[index].basis.to_mut().restore_entry_parts(parts);
        self.entered[index] = true;
        Ok(())
    }

    /// Regime `index` is left: its entry parts go to the bounded cache.
    fn leave(&mut self, index: usize) {
        if index == 0 || !self.entered[index] {
            return;
        }
        let parts = self.list[index].basis.to_mut().take_entry_parts();
        self.entry_parts.insert(index, parts, EntryParts::bytes);
        self.entered[index] = false;
    }

    /// The regimes as a finished run keeps them: every basis but the bonded
    /// one without its entry parts.
    fn finish(mut self) -> Vec<Regime<'a>> {
        for index in 1..self.list.len() {
            if self.entered[index] {
                drop(self.list[index].basis.to_mut().take_entry_parts());
            }
        }
        self.list
    }

    /// The regime with these wheels flying, built when first met at `time`
    /// of a record to `end`. A record whose regimes would hold more than
    /// the budget is refused: when they do, or, at every doubling of their
    /// count past 64, when the rate they came at says the whole record
    /// would (a record meets most of its regimes early, so this is an
    /// overestimate only for one that revisits them later).
    fn get(&mut self, flying: &[bool], time: f64, end: f64) -> Result<usize, DuhamelError> {
        if let Some(&found) = self.index.get(flying) {
            return Ok(found);
        }
        let (basis, relaxation) = self.build(flying)?;
        self.held += basis.kept_bytes();
        let regimes = self.list.len() + 1;
        let projected = projected_bytes(self.held, regimes, time, end);
        if projected > self.budget as f64 {
            return Err(DuhamelError::TooManyRegimes {
                regimes,
                time,
                end,
                bytes_each: self.held / regimes,
                projected,
                limit: self.budget,
            });
        }
        let regime = Regime { flying: flying.to_vec(), basis: Cow::Owned(basis), relaxation };
        self.list.push(regime);
        self.entered.push(true);
        self.index.insert(flying.to_vec(), self.list.len() - 1);
        Ok(self.list.len() - 1)
    }

    /// The basis of the regime with these wheels flying, and where its
    /// relaxing coordinates are.
    fn build(&self, flying: &[bool]) -> Result<(ModalBasis, Vec<Option<usize>>), DuhamelError> {
        let system = self.system;
        let mut equations = Equations::of(system);
        // The links between bodies plus the wheels still on the rail: built
        // up, not by subtracting the flying wheels from K and B, so that a
        // stiff wheel's terms do not cancel to rounding when it flies.
        (equations.stiffness, equations.damping) = system.body_links.clone();
        for wheel in self.wheels.iter().filter(|wheel| !flying[wheel.input]) {
            add_outer(&mut equations.stiffness, wheel.stiffness, &wheel.row);
            add_outer(&mut equations.damping, wheel.damping, &wheel.row);
        }
        for wheel in self.wheels.iter().filter(|wheel| flying[wheel.input]) {
            for i in 0..system.len() {
                equations.input_stiffness[(i, wheel.input)] = 0.0;
                equations.input_damping[(i, wheel.input)] = 0.0;
                equations.load[i] -= wheel.static_force * wheel.row[i];
            }
        }
        let contact_damps = self.wheels.iter().enumerate().any(|(w, wheel)| !flying[w] && wheel.is_damped());
        equations.damped = system.is_damped() && (contact_damps || !self.only_wheels_damp);
        if !equations.damped {
            equations.damping = Mat::zeros(system.len(), system.len());
        }
        let vehicle = ModalBasis::for_equations(system, &equations)?;
        Ok(with_relaxations(vehicle, self.wheels, flying))
    }
}

/// The bytes `regimes` regime bases holding `held` at `time` project to by
/// `end`: `held` itself, but at every doubling of the count past 64, `held`
/// scaled by the time still to come (the rate so far held to the end).
fn projected_bytes(held: usize, regimes: usize, time: f64, end: f64) -> f64 {
    let held = held as f64;
    if regimes >= 64 && regimes.is_power_of_two() && time > 0.0 { held * (end / time).max(1.0) } else { held }
}

/// X −= s a aᵀ.
fn add_outer(matrix: &mut Mat<f64>, scale: f64, row: &[f64]) {
    if scale == 0.0 {
        return;
    }
    for i in 0..row.len() {
        for j in 0..row.len() {
            matrix[(i, j)] += scale * row[i] * row[j];
        }
    }
}

/// The vehicle's basis with one real coordinate more per flying damped
/// wheel: its relaxing deflection, `d' = −(k/b) d`, which no input drives
/// and no DOF sees.
fn with_relaxations(
    basis: ModalBasis,
    wheels: &[Wheel],
    flying: &[bool],
) -> (ModalBasis, Vec<Option<usize>>) {
    let relaxing: Vec<usize> = (0..wheels.len()).filter(|&w| flying[w] && wheels[w].is_damped()).collect();
    let mut relaxation = vec![None; wheels.len()];
    if relaxing.is_empty() {
        return (basis, relaxation);
    }
    let (m, n) = (basis.len(), basis.dofs());
    let extra = relaxing.len();
    let zero = c64::new(0.0, 0.0);
    let grow = |matrix: &Mat<c64>| {
        Mat::from_fn(m + extra, matrix.ncols(), |k, j| if k < m { matrix[(k, j)] } else { zero })
    };
    let mut eigenvalues = basis.eigenvalues.clone();
    let mut eigenvalue_errors = basis.eigenvalue_errors.clone();
    for (offset, &w) in relaxing.iter().enumerate() {
        let lambda = -wheels[w].stiffness / wheels[w].damping;
        eigenvalues.push(c64::new(lambda, 0.0));
        // One division: correctly rounded.
        eigenvalue_errors.push(0.5 * f64::EPSILON * lambda.abs());
        relaxation[w] = Some(m + offset);
    }
    let mut weights = basis.weights.clone();
    weights.extend(std::iter::repeat_n(1.0, extra));
    let mut load = basis.load.clone();
    load.extend(std::iter::repeat_n(zero, extra));
    let grown = ModalBasis {
        eigenvalues,
        eigenvalue_errors,
        weights,
        shapes: Mat::from_fn(n, m + extra, |i, k| if k < m { basis.shapes[(i, k)] } else { zero }),
        input: grow(&basis.input),
        input_rate: grow(&basis.input_rate),
        load,
        projection: grow(&basis.projection),
        ..basis
    };
    (grown, relaxation)
}

impl<'a> Trajectory<'a> {
    /// The run over `signals` with one-sided wheel–rail contact: every
    /// wheel (`wheels`, in input order, from
    /// [`railmodal_response::wheels`]) lifts when its force reaches zero
    /// and lands when its rise does. `basis` is the system's own (every
    /// wheel on the rail); a run on which no wheel lifts is then the linear
    /// one, value for value.
    ///
    /// # Errors
    /// A regime's basis that cannot be built (a damped free motion, a
    /// defective damped regime), a wheel in tension at t = 0, or chattering
    /// contact.
    ///
    /// # Panics
    /// If the numbers of signals, wheels and rail inputs differ, or `end`
    /// is negative or not finite.
    pub fn one_sided(
        basis: &'a ModalBasis,
        system: &System,
        wheels: &[Wheel],
        signals: &[Signal],
        end: f64,
    ) -> Result<Self, DuhamelError> {
        assert_eq!(signals.len(), basis.inputs(), "one signal per rail link");
        assert_eq!(wheels.len(), basis.inputs(), "one wheel per rail link");
        assert!(end.is_finite() && end >= 0.0, "the run must end at a finite time ≥ 0");
        let times = breakpoints(signals, end);
        let mut regimes = Regimes::new(basis, system, wheels);
        let start = heights_at(signals, 0.0);
        let rest = basis.rest(&start);
        let (q, _) = basis.physical(&rest, &[], &[]);
        // Tension is judged against the rounding of the static solve, whose
        // scale is the weight the rails carry (every wheel's static force),
        // and of the deflection's terms. Regression: a wheel whose static
        // load is exactly zero, rounded to −5·10⁻¹³ N, was refused on level
        // track.
        let weight: f64 = wheels.iter().map(|wheel| wheel.static_force.abs()).sum();
        for wheel in wheels {
            let force =
                wheel.static_force - wheel.stiffness * wheel.contact_deflection(&q, start[wheel.input]);
            let terms: f64 =
                wheel.row.iter().zip(&q).map(|(a, q)| (a * q).abs()).sum::<f64>() + start[wheel.input].abs();
            if force < -NOISE * (weight + wheel.stiffness * terms) {
                return Err(DuhamelError::TensileStart { wheel: wheel.name.clone(), force });
            }
        }
        let mut anchors =
            vec![Anchor::new(basis, 0, 0.0, rest, (Vec::new(), Vec::new()), start, rates_at(signals, 0.0))];
        let mut events: Vec<ContactEvent> = Vec::new();
        let mut fresh: Vec<usize> = Vec::new();
        let mut next = 0;
        // The last breakpoint at which a rail jumped: a wheel that switches
        // there switches because of the jump.
        let mut last_jump = f64::NAN;
        loop {
            let anchor = anchors.last().unwrap_or_else(|| unreachable!("the first anchor is pushed above"));
            let until = times.get(next).copied().unwrap_or(end);
            let regime = anchor.regime;
            let found = regimes.march(regime, anchor, until, &fresh)?;
            let (time, flying, mut physical, switched, at_jump, heights, rates) = match found {
                Some((time, ref switching)) => {
                    let physical = Physical::at(&regimes.list[regime], anchor, time);
                    let mut flying = regimes.list[regime].flying.clone();
                    for &wheel in switching {
                        flying[wheel] = !flying[wheel];
                    }
                    let heights = anchor.heights_at(time - anchor.time);
                    (
                        time,
                        flying,
                        physical,
                        switching.clone(),
                        time == last_jump,
                        heights,
                        anchor.rates.clone(),
                    )
                }
                None if next < times.len() => {
                    next += 1;
                    let time = until;
                    let mut physical = Physical::at(&regimes.list[regime], anchor, time);
                    let before = anchor.heights_at(time - anchor.time);
                    let mut flying = regimes.list[regime].flying.clone();
                    let mut switched = Vec::new();
                    for (w, wheel) in wheels.iter().enumerate() {
                        let jump = signals[w].value(time) - signals[w].value_before(time);
                        if jump == 0.0 {
                            continue;
                        }
                        last_jump = time;
                        if !flying[w] {
                            if wheel.is_damped() && jump < 0.0 {
                                // The damper cannot pull: the wheel stays where it was.
                                physical.relaxing[w] = wheel.contact_deflection(&physical.q, before[w])
                                    - wheel.free_deflection();
                                flying[w] = true;
                                switched.push(w);
                            } else if wheel.is_damped() {
                                physical.impulse(basis, w, jump);
                            }
                        } else {
                            let rise = physical.rise(wheel, w, before[w]) - jump;
                            if rise < 0.0 {
                                if wheel.is_damped() {
                                    physical.impulse(basis, w, -rise);
                                }
                                flying[w] = false;
                                switched.push(w);
                            }
                        }
                    }
                    (
                        time,
                        flying,
                        physical,
                        switched,
                        true,
                        heights_at(signals, time),
                        rates_at(signals, time),
                    )
                }
                None => break,
            };
            for &w in &switched {
                let kind = if flying[w] { ContactEventKind::LiftOff } else { ContactEventKind::Touchdown };
                if kind == ContactEventKind::LiftOff && found.is_some() && wheels[w].is_damped() {
                    physical.relaxing[w] =
                        wheels[w].contact_deflection(&physical.q, heights[w]) - wheels[w].free_deflection();
                }
                events.push(ContactEvent { time, wheel: w, kind, at_jump });
            }
            // At every doubling of the count past 4096, the rate so far
            // tells whether the whole record fits: ordinary bouncing that
            // would pass the limit is refused early, with its rate, rather
            // than called chattering when the limit is reached. Regression:
            // 28 events/s over 10⁵ s ran 50 s, then said "chattering".
            if events.len() >= 4096 && events.len().is_power_of_two() && time > 0.0 {
                let rate = events.len() as f64 / time;
                let projected = rate * end;
                if projected > MAX_EVENTS as f64 {
                    return Err(DuhamelError::TooManyEvents { rate, end, projected, limit: MAX_EVENTS });
                }
            }
            if events.len() > MAX_EVENTS {
                return Err(DuhamelError::Chattering { what: "more than a million contact events", time });
            }
            let index = regimes.get(&flying, time, end)?;
            regimes.enter(index)?;
            let target = &regimes.list[index];
            let (modal, rigid) = if index == regime {
                // The same regime across a breakpoint: carried as the linear
                // trajectory carries it (the impulse U' Δh in modal
                // coordinates), so that a run on which nothing lifts is the
                // linear run, value for value.
                carry(&target.basis, anchor, time, signals)
            } else {
                let (mut modal, rigid, rigid_rate) =
                    target.basis.coordinates(&physical.q, &physical.velocity);
                for (w, slot) in target.relaxation.iter().enumerate() {
                    if let Some(k) = *slot {
                        modal[k] = c64::new(physical.relaxing[w], 0.0);
                    }
                }
                (modal, (rigid, rigid_rate))
            };
            let anchor = Anchor::new(&target.basis, index, time, modal, rigid, heights, rates);
            let previous_time = anchors.last().map_or(f64::NAN, |last| last.time);
            let from_march = found.is_some();
            if previous_time == time && from_march {
                // A second switch at the same instant replaces the anchor.
                fresh.extend(switched);
                if fresh.len() > 4 * wheels.len() + 4 {
                    return Err(DuhamelError::Chattering { what: "the contact cannot be decided", time });
                }
                anchors.pop();
            } else if from_march {
                fresh = switched;
            } else {
                // Wheels switched by a jump's rules are tested at once: a
                // damper's impulse can throw a landing wheel off again.
                fresh = Vec::new();
            }
            anchors.push(anchor);
            if index != regime {
                regimes.leave(regime);
            }
        }
        let list = regimes.finish();
        Ok(Trajectory::from_parts(list, anchors, wheels.to_vec(), events, end))
    }
}

/// The state at a breakpoint carried within one regime: propagated to
/// it, plus the damper impulse `U' Δh` of the jumps there (the rigid rates
/// take `Φ₀ᵀ Be Δh`).
fn carry(
    basis: &ModalBasis,
    anchor: &Anchor,
    time: f64,
    signals: &[Signal],
) -> (Vec<c64>, (Vec<f64>, Vec<f64>)) {
    let tau = time - anchor.time;
    let mut modal = propagate(basis, anchor, tau);
    let (rigid, mut rigid_rate) = propagate_rigid(anchor, tau);
    let jumps: Vec<f64> =
        signals.iter().map(|signal| signal.value(time) - signal.value_before(time)).collect();
    if jumps.iter().any(|&jump| jump != 0.0) {
        for (k, z) in modal.iter_mut().enumerate() {
            *z += basis.project(&basis.input_rate, k, &jumps);
        }
        for (j, rate) in rigid_rate.iter_mut().enumerate() {
            *rate +=
                jumps.iter().enumerate().map(|(r, jump)| basis.rigid_input_rate[(j, r)] * jump).sum::<f64>();
        }
    }
    (modal, (rigid, rigid_rate))
}

/// The physical state at one instant: q, q', and each flying damped
/// wheel's relaxing deflection d.
struct Physical {
    q: Vec<f64>,
    velocity: Vec<f64>,
    relaxing: Vec<f64>,
}

impl Physical {
    fn at(regime: &Regime<'_>, anchor: &Anchor, time: f64) -> Self {
        let state = state_at(&regime.basis, anchor, time - anchor.time);
        let (q, velocity) = regime.basis.physical(&state.modal, &state.rigid, &state.rigid_rate);
        let relaxing = regime.relaxation.iter().map(|slot| slot.map_or(0.0, |k| state.modal[k].re)).collect();
        Physical { q, velocity, relaxing }
    }

    /// A flying wheel's rise above a rail at `height`.
    fn rise(&self, wheel: &Wheel, w: usize, height: f64) -> f64 {
        wheel.contact_deflection(&self.q, height) - wheel.free_deflection() - self.relaxing[w]
    }

    /// The damper impulse of wheel w compressed by `amount` at once: q' jumps
    /// by `M⁻¹ b a · amount` (the column of M⁻¹ Be).
    fn impulse(&mut self, basis: &ModalBasis, w: usize, amount: f64) {
        for i in 0..self.velocity.len() {
            self.velocity[i] += basis.mass_input_rate[(i, w)] * amount;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::projected_bytes;
    use crate::cache::TEST_BASES_BUDGET;
    use crate::error::DuhamelError;
    use crate::test_case::Case;
    use crate::trajectory::Trajectory;

    /// A record whose regime bases would pass the budget is refused with
    /// how many it met and how much the record would hold, at the regime
    /// that crossed it, long before the record's end: the undamped wagon
    /// over B-III meets 27 regimes in 30 s, its second within 1.6 s.
    #[test]
    fn a_record_whose_regimes_cannot_be_afforded_is_refused_early() {
        let case = Case::new("wagon-B", "wedges-III");
        let end = case.scenario.duration;
        let run = || Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &case.signals(), end);
        let whole = run().expect("the record fits the budget");
        assert_eq!(whole.regimes().len(), 27);
        let one = whole.regimes()[1].basis.kept_bytes();
        // Room for a few regimes' bases, not for 26.
        TEST_BASES_BUDGET.with(|budget| budget.set(Some(3 * one)));
        let refused = run();
        TEST_BASES_BUDGET.with(|budget| budget.set(None));
        match refused {
            Err(error @ DuhamelError::TooManyRegimes { regimes, time, projected, limit, .. }) => {
                assert!(error.to_string().contains(&format!("has met {regimes} contact regimes")), "{error}");
                assert_eq!(
                    regimes, 5,
                    "the fourth built regime (the bonded one is the run's own) crosses 3 bases"
                );
                assert!(time < 0.25 * end, "refused at t = {time} of {end} s");
                assert!(projected > limit as f64);
            }
            other => {
                panic!("expected a refusal, got {:?}", other.map(|trajectory| trajectory.regimes().len()))
            }
        }
    }

    /// The projection written out: only at a doubling of the count past 64,
    /// and then the bytes so far times end / time (never below them).
    #[test]
    fn regime_bytes_are_projected_at_doublings_past_sixty_four() {
        assert_eq!(projected_bytes(1000, 64, 1.0, 30.0), 30_000.0);
        assert_eq!(projected_bytes(1000, 128, 10.0, 30.0), 3000.0);
        assert_eq!(projected_bytes(1000, 65, 1.0, 30.0), 1000.0);
        assert_eq!(projected_bytes(1000, 32, 1.0, 30.0), 1000.0);
        assert_eq!(projected_bytes(1000, 64, 0.0, 30.0), 1000.0);
        assert_eq!(projected_bytes(1000, 64, 40.0, 30.0), 1000.0);
    }
}
