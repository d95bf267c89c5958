//! Responses from a trajectory: at any list of instants (exact formula at
//! each), or on a uniform grid by the fast path.
//!
//! The fast path re-anchors every [`BLOCK`] samples: at a block's first
//! sample the modal state comes from the exact formula, and from there
//! `z(τₐ + jΔ) = E_j z(τₐ) + P_j g(τₐ) + Q_j g₁` with
//! `E_j = e^{λjΔ}`, `P_j = jΔ φ₁(λjΔ)`, `Q_j = (jΔ)² φ₂(λjΔ)` tabulated
//! once per mode. Each sample is thus a fixed handful of roundings away
//! from the exact formula, whatever the length of the record (no recurrence
//! carries error from sample to sample), and there is no cancellation for
//! small λjΔ. A breakpoint between samples starts a new block at the first
//! sample after it. The channels then come out of one small matrix product
//! per block (faer's kernel, single-threaded).

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, Par, c64};
use railmodal_model::GridInstants;
use railmodal_response::{Channel, Measure, Response, Subject, Wheel};

use std::sync::Arc;

use crate::basis::{ModalBasis, ModeBlock};
use crate::cache::{self, RegimeCache};
use crate::contact::BasisRef;
use crate::error::DuhamelError;
use crate::map::{Feature, OutputMap};
use crate::phi::{block_phi, exp_phi};
use crate::trajectory::{
    Anchor, Instant, Trajectory, propagate, propagate_mode, propagate_rigid, propagate_rigid_one,
};

/// Samples per block of the fast path: large enough that the per-block
/// anchor (one complex exponential per mode) and the matrix product's
/// overhead are small against the samples, small enough that a block's
/// features stay in cache (1024 × 18 doubles = 147 kB for the damped
/// wagon's displacements).
pub const BLOCK: usize = 1024;

/// A uniform time grid: sample s = 0 … count − 1 at s·step.
///
/// The instant a sample is reported at is [`Grid::instants`]' (s·step
/// rounded to 15 significant digits, the decimal a reader expects), one
/// definition for every output; the fast path evaluates the response at
/// s·step, which is that instant to within one unit in its last place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The sampling step, s (> 0).
    pub step: f64,
    /// The number of samples.
    pub count: usize,
}

impl Grid {
    /// The instants the samples are reported at ([`GridInstants`]).
    pub fn instants(&self) -> GridInstants {
        GridInstants::new(self.step)
    }

    /// The last time of the grid.
    pub fn end(&self) -> f64 {
        self.count.saturating_sub(1) as f64 * self.step
    }

    /// The index of the first sample at or after `time`.
    fn first_at_or_after(&self, time: f64) -> usize {
        let mut index = (time / self.step).ceil().max(0.0) as usize;
        while index > 0 && (index - 1) as f64 * self.step >= time {
            index -= 1;
        }
        while (index as f64) * self.step < time {
            index += 1;
        }
        index.min(self.count)
    }
}

impl Trajectory<'_> {
    /// The channels at each instant, each by the exact formula.
    ///
    /// # Panics
    /// If an instant lies outside the run.
    pub fn evaluate(&self, instants: &[Instant], channels: &[Channel]) -> Response {
        // Per regime met, its map and the modes some channel reads (only
        // their exponentials are evaluated: a channel of a symmetric vehicle
        // may read few), built when the instants first enter it and held
        // in a bounded cache.
        let mut maps = RegimeCache::new(cache::budget());
        let floors = never_negative(channels, &self.wheels);
        let mut values = Mat::<f64>::zeros(instants.len(), channels.len());
        let (mut modal, mut features) = (Vec::new(), Vec::new());
        // The basis read last, by regime: instants mostly come in time order,
        // so the store is asked once per change of regime, not per instant.
        let mut held: Option<(usize, BasisRef<'_>)> = None;
        for (row, &instant) in instants.iter().enumerate() {
            let anchor = self.anchor_of(instant);
            let basis = match held {
                Some((regime, ref basis)) if regime == anchor.regime => basis,
                _ => &held.insert((anchor.regime, self.basis_of(anchor))).1,
            };
            let (map, modes) = &*maps.get_or_insert_with(
                anchor.regime,
                || {
                    let map = OutputMap::new(&self.regimes[anchor.regime], basis, &self.wheels, channels);
                    let modes = map.modes();
                    (map, modes)
                },
                |(map, modes)| map.bytes() + 8 * modes.len(),
            );
            let tau = instant.time - anchor.time;
            modal.resize(basis.len(), c64::new(0.0, 0.0));
            for &k in modes {
                modal[k] = propagate_mode(basis, anchor, tau, k);
            }
            // The values `Trajectory::state` gives, feature by feature.
            features.clear();
            features.extend(map.features.iter().map(|feature| match *feature {
                Feature::Real(k) => modal[k].re,
                Feature::Imaginary(k) => modal[k].im,
                Feature::Rigid(j) => propagate_rigid_one(anchor, tau, j).0,
                Feature::RigidRate(j) => propagate_rigid_one(anchor, tau, j).1,
                Feature::Height(r) => anchor.height_at(r, tau),
                Feature::Rate(r) => anchor.rates[r],
            }));
            for c in 0..channels.len() {
                values[(row, c)] = map.combine(c, &features);
            }
            clamp_at_zero(&floors, values.as_mut().subrows_mut(row, 1));
        }
        Response {
            times: instants.iter().map(|instant| instant.time).collect(),
            channels: channels.to_vec(),
            values,
        }
    }

    /// The channels on a uniform grid, by the fast path.
    ///
    /// # Panics
    /// If the grid extends beyond the run or its step is not positive, or
    /// the record does not fit in memory ([`try_sample`](Self::try_sample)
    /// says so instead).
    pub fn sample(&self, grid: Grid, channels: &[Channel]) -> Response {
        self.try_sample(grid, channels).unwrap_or_else(|error| panic!("{error}"))
    }

    /// [`sample`](Self::sample), with the record's memory asked for before
    /// it is filled: [`DuhamelError::OutOfMemory`] where the machine cannot
    /// hold it, rather than an allocation that fails inside the matrix.
    ///
    /// # Panics
    /// If the grid extends beyond the run or its step is not positive.
    pub fn try_sample(&self, grid: Grid, channels: &[Channel]) -> Result<Response, DuhamelError> {
        let (samples, columns) = (grid.count, channels.len());
        let (mut values, mut times) = (Mat::<f64>::new(), Vec::new());
        if values.try_reserve(samples, columns).is_err() || times.try_reserve_exact(samples).is_err() {
            return Err(DuhamelError::OutOfMemory { samples, channels: columns });
        }
        values.resize_with(samples, columns, |_, _| 0.0);
        self.sample_into(grid, channels, values.as_mut());
        let instants = grid.instants();
        times.extend((0..samples).map(|s| instants.time(s)));
        Ok(Response { times, channels: channels.to_vec(), values })
    }

    /// [`sample`](Self::sample) into a caller's matrix (grid.count ×
    /// channels), which may be reused from run to run.
    ///
    /// # Panics
    /// If the grid extends beyond the run, its step is not positive, or
    /// `values` has the wrong shape.
    pub fn sample_into(&self, grid: Grid, channels: &[Channel], values: MatMut<'_, f64>) {
        assert_eq!(
            (values.nrows(), values.ncols()),
            (grid.count, channels.len()),
            "one row per sample, one column per channel"
        );
        let result: Result<(), std::convert::Infallible> =
            self.sample_to(grid, channels, &mut IntoMatrix(values));
        let Ok(()) = result;
    }

    /// The samples block by block, for output that streams: `each` gets
    /// the index of a block's first sample and its rows (at most
    /// [`BLOCK`], samples × channels, in ascending order, every sample
    /// once), and may change them (the buffer is reused). The first error
    /// `each` returns stops the run and is returned. Memory is one block,
    /// whatever the length of the grid.
    ///
    /// # Panics
    /// If the grid extends beyond the run or its step is not positive.
    pub fn sample_by_blocks<E>(
        &self,
        grid: Grid,
        channels: &[Channel],
        each: impl FnMut(usize, MatMut<'_, f64>) -> Result<(), E>,
    ) -> Result<(), E> {
        let buffer = Mat::<f64>::zeros(BLOCK.min(grid.count), channels.len());
        self.sample_to(grid, channels, &mut ThroughBuffer { buffer, each })
    }

    /// [`Trajectory::sample_by_blocks`] that may pass over blocks: before
    /// computing one, `blocks` is shown a rigorous interval of each
    /// channel over it ([`all_unneeded`]: every sample the fast path would
    /// compute lies in it, rounding included), and a block no channel
    /// needs is passed over.
    pub(crate) fn sample_pruned<E>(
        &self,
        grid: Grid,
        channels: &[Channel],
        blocks: &mut impl Blocks<E>,
    ) -> Result<(), E> {
        let buffer = Mat::<f64>::zeros(BLOCK.min(grid.count), channels.len());
        self.sample_to(grid, channels, &mut Pruned { buffer, blocks })
    }

    fn sample_to<E>(&self, grid: Grid, channels: &[Channel], sink: &mut impl BlockSink<E>) -> Result<(), E> {
        assert!(grid.step > 0.0, "the grid step must be positive");
        assert!(
            grid.end() <= self.end(),
            "the grid ends at {} after the run's end {}",
            grid.end(),
            self.end()
        );
        // Each regime's map, mode tables and block buffer, built when the
        // run first enters it.
        let mut prepared = RegimeCache::new(cache::budget());
        let floors = never_negative(channels, &self.wheels);
        let powers = PowerTable::new(grid.step);
        let mut block = Mat::<f64>::zeros(BLOCK, 0);
        let ranges: Vec<(usize, usize)> = (0..self.anchors.len())
            .map(|index| {
                let first = if index == 0 { 0 } else { grid.first_at_or_after(self.anchors[index].time) };
                let last = match self.anchors.get(index + 1) {
                    Some(next) => grid.first_at_or_after(next.time),
                    None => grid.count,
                };
                (first, last)
            })
            .collect();
        // A regime's tables need only be as long as its longest block: the
        // short regimes of brief flights tabulate a few samples, not BLOCK.
        let mut longest = vec![0usize; self.regimes.len()];
        for (anchor, &(first, last)) in self.anchors.iter().zip(&ranges) {
            longest[anchor.regime] = longest[anchor.regime].max(last.saturating_sub(first).min(BLOCK));
        }
        for (anchor, &(first, last)) in self.anchors.iter().zip(&ranges) {
            if first >= last {
                continue;
            }
            let regime = &self.regimes[anchor.regime];
            let basis = &*self.basis_of(anchor);
            let Prepared { map, tables } = prepared.get_or_insert_with(
                anchor.regime,
                || {
                    let map = OutputMap::new(regime, basis, &self.wheels, channels);
                    let lengths = (longest[anchor.regime], BLOCK.min(grid.count));
                    let tables = self.bases.tables(&self.regimes, anchor.regime, basis, grid.step, lengths);
                    Prepared { map, tables }
                },
                |prepared| prepared.map.bytes() + prepared.tables.bytes(),
            );
            let SamplingTables { modes: tables, blocks: block_tables, .. } = &**tables;
            // One block buffer for every regime, as wide as the widest.
            if block.ncols() < map.features.len() {
                block = Mat::<f64>::zeros(BLOCK, map.features.len());
            }
            let mut start = first;
            while start < last {
                let length = BLOCK.min(last - start);
                let tau = start as f64 * grid.step - anchor.time;
                let state = propagate(basis, anchor, tau);
                if sink.asks_bounds()
                    && all_unneeded(
                        basis,
                        map,
                        anchor,
                        (tau, &state),
                        (length, grid.step),
                        &floors,
                        |c, bounds| !sink.needs(c, bounds),
                    )
                {
                    sink.skipped(start, length);
                    start += length;
                    continue;
                }
                let (rigid, rigid_rate) = propagate_rigid(anchor, tau);
                for (column, feature) in map.features.iter().enumerate() {
                    let target = &mut block
                        .col_mut(column)
                        .try_as_col_major_mut()
                        .unwrap_or_else(|| unreachable!())
                        .as_slice_mut()[..length];
                    match *feature {
                        Feature::Real(k) | Feature::Imaginary(k) => {
                            let real = matches!(feature, Feature::Real(_));
                            if let Some((index, row)) = basis.block_index(k) {
                                let range = basis.blocks[index].range();
                                let forcing: Vec<c64> = range
                                    .clone()
                                    .map(|k| anchor.forcing[k] + anchor.forcing_slope[k] * tau)
                                    .collect();
                                block_tables[index].fill(
                                    target,
                                    real,
                                    row,
                                    &state[range.clone()],
                                    &forcing,
                                    &anchor.forcing_slope[range],
                                );
                                continue;
                            }
                            let forcing = anchor.forcing[k] + anchor.forcing_slope[k] * tau;
                            tables[k].fill(target, real, state[k], forcing, anchor.forcing_slope[k]);
                        }
                        Feature::Rigid(j) => {
                            let forcing = anchor.rigid_forcing[j] + anchor.rigid_forcing_slope[j] * tau;
                            let slope = anchor.rigid_forcing_slope[j];
                            powers.position(target, rigid[j], rigid_rate[j], forcing, slope);
                        }
                        Feature::RigidRate(j) => {
                            let forcing = anchor.rigid_forcing[j] + anchor.rigid_forcing_slope[j] * tau;
                            powers.rate(target, rigid_rate[j], forcing, anchor.rigid_forcing_slope[j]);
                        }
                        Feature::Height(r) => {
                            let (height, rate) = (anchor.height_at(r, tau), anchor.rates[r]);
                            for (j, value) in target.iter_mut().enumerate() {
                                *value = height + rate * (j as f64 * grid.step);
                            }
                        }
                        Feature::Rate(r) => target.fill(anchor.rates[r]),
                    }
                }
                let mut rows = sink.rows(start, length);
                matmul(
                    rows.as_mut(),
                    Accum::Replace,
                    block.as_ref().subrows(0, length).subcols(0, map.features.len()),
                    map.coefficients.as_ref(),
                    1.0,
                    Par::Seq,
                );
                // The rows are formatted next, in scalar code.
                railmodal_assembly::clear_upper_vector_state();
                for (c, &constant) in map.constants.iter().enumerate() {
                    if constant != 0.0 {
                        rows.as_mut().col_mut(c).iter_mut().for_each(|value| *value += constant);
                    }
                }
                clamp_at_zero(&floors, rows.as_mut());
                sink.filled(start, length)?;
                start += length;
            }
        }
        Ok(())
    }
}

/// The columns of `channels` that are never below zero in a run with
/// `wheels` (one-sided contact; none for the linear model): every wheel's
/// rise, and the force of every rail link that can lift. In flight the
/// event search keeps a rise positive, in contact a force; a negative value
/// there is rounding at an event, of a difference near touchdown
/// (−5.5·10⁻¹⁶ m was seen) or of the event's instant itself (an ulp of
/// t = 2.76 s times the 2.8·10¹⁴ N/s at which a 10¹⁵ N/m contact unloads:
/// −0.24 N), and is written as the 0 it is.
pub(crate) fn never_negative(channels: &[Channel], wheels: &[Wheel]) -> Vec<usize> {
    (0..channels.len())
        .filter(|&c| match (channels[c].measure, channels[c].subject) {
            (Measure::Rise, _) => true,
            (Measure::Force, Subject::Link(link)) => wheels.iter().any(|wheel| wheel.link == link),
            _ => false,
        })
        .collect()
}

/// Writes the rounding below zero of the `columns` ([`never_negative`]) as 0.
fn clamp_at_zero(columns: &[usize], mut rows: MatMut<'_, f64>) {
    for &c in columns {
        rows.as_mut().col_mut(c).iter_mut().filter(|value| **value <= 0.0).for_each(|value| *value = 0.0);
    }
}

/// Where the fast path puts a block of samples.
trait BlockSink<E> {
    /// The rows `start .. start + length` to fill.
    fn rows(&mut self, start: usize, length: usize) -> MatMut<'_, f64>;
    /// Those rows are complete.
    fn filled(&mut self, start: usize, length: usize) -> Result<(), E>;
    /// Whether [`BlockSink::needs`] is to be asked (the bounds cost a
    /// little at every block).
    fn asks_bounds(&self) -> bool {
        false
    }
    /// Whether a block's samples of channel `c`, all within `bounds`, are
    /// needed.
    fn needs(&self, _c: usize, _bounds: (f64, f64)) -> bool {
        true
    }
    /// The rows `start .. start + length` are passed over: no channel
    /// needs them.
    fn skipped(&mut self, _start: usize, _length: usize) {}
}

/// What [`Trajectory::sample_pruned`] hands its blocks to.
pub(crate) trait Blocks<E> {
    /// Whether a block's samples of channel `c`, all within `bounds`, are
    /// needed: a block none needs is passed over.
    fn needs(&self, c: usize, bounds: (f64, f64)) -> bool;
    /// The block of `length` samples from index `start` is passed over.
    fn skipped(&mut self, start: usize, length: usize);
    /// A block computed: its first sample's index and its rows.
    fn block(&mut self, start: usize, values: MatMut<'_, f64>) -> Result<(), E>;
}

/// Into one reused block, as [`ThroughBuffer`], asking before each.
struct Pruned<'b, B> {
    buffer: Mat<f64>,
    blocks: &'b mut B,
}

impl<E, B: Blocks<E>> BlockSink<E> for Pruned<'_, B> {
    fn rows(&mut self, _: usize, length: usize) -> MatMut<'_, f64> {
        self.buffer.as_mut().subrows_mut(0, length)
    }

    fn filled(&mut self, start: usize, length: usize) -> Result<(), E> {
        self.blocks.block(start, self.buffer.as_mut().subrows_mut(0, length))
    }

    fn asks_bounds(&self) -> bool {
        true
    }

    fn needs(&self, c: usize, bounds: (f64, f64)) -> bool {
        self.blocks.needs(c, bounds)
    }

    fn skipped(&mut self, start: usize, length: usize) {
        self.blocks.skipped(start, length);
    }
}

/// Blocks shorter than this are computed without asking: a bound costs
/// about what a few samples do, and the short blocks between a run's
/// breakpoints are where the response is busy.
const BOUNDED_BLOCK: usize = 64;

/// Whether every channel of `map` in a block of `length` samples `step`
/// apart, from τ after the anchor where the modal state is `state`, lies in
/// an interval `unneeded` accepts (asked channel by channel, stopping at the
/// first it does not); false where the basis has blocks of modes or a zero
/// root (no bound is made for them).
///
/// In the block a coordinate driven by `g + g₁s` is
/// `z(s) = e^{λs} w − (g + g₁s)/λ − g₁/λ²`, `w = z(0) + g/λ + g₁/λ²`: an
/// affine part and one of modulus at most `|w| e^{max(Re λ, 0) S}`
/// (S the block's span). A channel is a real combination of such parts,
/// the rigid coordinates' polynomials (bounded by their terms beyond the
/// linear ones) and the heights (affine) and rates (constant): its
/// interval is its affine part's range over the block, widened by the
/// other parts' bounds and by 10⁻¹² of the sum of every term's magnitude,
/// far above the rounding of the samples and of the bound itself (tens of
/// ε of that sum). A channel that can never be negative is clamped at zero
/// as its samples are.
fn all_unneeded(
    basis: &ModalBasis,
    map: &OutputMap,
    anchor: &Anchor,
    (tau, state): (f64, &[c64]),
    (length, step): (usize, f64),
    floors: &[usize],
    mut unneeded: impl FnMut(usize, (f64, f64)) -> bool,
) -> bool {
    if !basis.blocks.is_empty() || length < BOUNDED_BLOCK {
        return false;
    }
    let span = (length - 1) as f64 * step;
    // Per mode, what every channel's bound reads: g/λ + g₁/λ², g₁/λ, and
    // the magnitudes (the part's bound and the terms' sum).
    struct Mode {
        shift: c64,
        slope: c64,
        homogeneous: f64,
        size: f64,
    }
    let mut modes = Vec::with_capacity(basis.len());
    for k in 0..basis.len() {
        let lambda = basis.eigenvalues[k];
        if lambda.norm_sqr() == 0.0 {
            return false;
        }
        let (g, g1) = (anchor.forcing[k] + anchor.forcing_slope[k] * tau, anchor.forcing_slope[k]);
        let inverse = lambda.inv();
        let (by_rate, by_slope, slope) = (g * inverse, g1 * inverse * inverse, g1 * inverse);
        let growth = (lambda.re.max(0.0) * span).exp();
        let z = state[k].norm();
        modes.push(Mode {
            shift: by_rate + by_slope,
            slope,
            homogeneous: (state[k] + by_rate + by_slope).norm() * growth,
            size: z
                + by_rate.norm()
                + by_slope.norm()
                + slope.norm() * span
                + (z + g.norm() * span + g1.norm() * span * span) * growth,
        });
    }
    for (c, &constant) in map.constants.iter().enumerate() {
        let (mut alpha, mut beta, mut radius, mut size) = (constant, 0.0, 0.0, constant.abs());
        for (f, feature) in map.features.iter().enumerate() {
            let coefficient = map.coefficients[(f, c)];
            if coefficient == 0.0 {
                continue;
            }
            let weight = coefficient.abs();
            match *feature {
                Feature::Real(k) | Feature::Imaginary(k) => {
                    // Re z = Re(1·z), Im z = Re(−i·z).
                    let part = if matches!(feature, Feature::Real(_)) {
                        c64::new(coefficient, 0.0)
                    } else {
                        c64::new(0.0, -coefficient)
                    };
                    let mode = &modes[k];
                    alpha -= (part * mode.shift).re;
                    beta -= (part * mode.slope).re;
                    radius += weight * mode.homogeneous;
                    size += weight * mode.size;
                }
                Feature::Rigid(j) | Feature::RigidRate(j) => {
                    let (p, p1) = propagate_rigid_one(anchor, tau, j);
                    let (f0, f1) = (
                        anchor.rigid_forcing[j] + anchor.rigid_forcing_slope[j] * tau,
                        anchor.rigid_forcing_slope[j],
                    );
                    // p + p′s + f₀s²/2 + f₁s³/6 and its rate p′ + f₀s + f₁s²/2.
                    let (value, rate, rest) = if matches!(feature, Feature::Rigid(_)) {
                        (p, p1, f0.abs() * span * span / 2.0 + f1.abs() * span * span * span / 6.0)
                    } else {
                        (p1, f0, f1.abs() * span * span / 2.0)
                    };
                    alpha += coefficient * value;
                    beta += coefficient * rate;
                    radius += weight * rest;
                    size += weight * (value.abs() + rate.abs() * span + rest);
                }
                Feature::Height(r) => {
                    let height = anchor.height_at(r, tau);
                    alpha += coefficient * height;
                    beta += coefficient * anchor.rates[r];
                    size += weight * (height.abs() + anchor.rates[r].abs() * span);
                }
                Feature::Rate(r) => {
                    alpha += coefficient * anchor.rates[r];
                    size += weight * anchor.rates[r].abs();
                }
            }
        }
        let end = alpha + beta * span;
        let margin = 1e-12 * (size + radius + alpha.abs() + beta.abs() * span);
        let (mut low, mut high) = (alpha.min(end) - radius - margin, alpha.max(end) + radius + margin);
        if floors.contains(&c) {
            (low, high) = (low.max(0.0), high.max(0.0));
        }
        if !unneeded(c, (low, high)) {
            return false;
        }
    }
    true
}

/// Straight into a caller's matrix: no copy.
struct IntoMatrix<'a>(MatMut<'a, f64>);

impl BlockSink<std::convert::Infallible> for IntoMatrix<'_> {
    fn rows(&mut self, start: usize, length: usize) -> MatMut<'_, f64> {
        self.0.as_mut().subrows_mut(start, length)
    }

    fn filled(&mut self, _: usize, _: usize) -> Result<(), std::convert::Infallible> {
        Ok(())
    }
}

/// Into one reused block, handed on as each is complete.
struct ThroughBuffer<F> {
    buffer: Mat<f64>,
    each: F,
}

impl<E, F: FnMut(usize, MatMut<'_, f64>) -> Result<(), E>> BlockSink<E> for ThroughBuffer<F> {
    fn rows(&mut self, _: usize, length: usize) -> MatMut<'_, f64> {
        self.buffer.as_mut().subrows_mut(0, length)
    }

    fn filled(&mut self, start: usize, length: usize) -> Result<(), E> {
        (self.each)(start, self.buffer.as_mut().subrows_mut(0, length))
    }
}

/// What the fast path keeps per regime.
struct Prepared {
    map: OutputMap,
    tables: Arc<SamplingTables>,
}

/// A regime's tables for the fast path at one grid step: per mode `E_j,
/// P_j, Q_j` ([`ModeTable`]), per block of modes its matrices
/// ([`BlockTable`]), for j below a length. Entry j depends on the basis,
/// the step and j alone, so tables of any length serve every shorter block
/// with the same bits, and a [`crate::RegimeLibrary`] keeps them for every
/// run on it at that step.
pub(crate) struct SamplingTables {
    step: f64,
    length: usize,
    modes: Vec<ModeTable>,
    blocks: Vec<BlockTable>,
}

impl SamplingTables {
    /// The tables of `basis` for blocks of at most `length` samples `step`
    /// apart.
    pub(crate) fn new(basis: &ModalBasis, step: f64, length: usize) -> Self {
        SamplingTables {
            step,
            length,
            modes: basis.eigenvalues.iter().map(|&lambda| ModeTable::new(lambda, step, length)).collect(),
            blocks: basis.blocks.iter().map(|block| BlockTable::new(block, step, length)).collect(),
        }
    }

    /// Whether they serve blocks of `length` samples `step` apart.
    pub(crate) fn serve(&self, step: f64, length: usize) -> bool {
        self.step.to_bits() == step.to_bits() && self.length >= length
    }

    pub(crate) fn bytes(&self) -> usize {
        self.modes.iter().map(|table| 48 * table.exp[0].len()).sum::<usize>()
            + self.blocks.iter().map(BlockTable::bytes).sum::<usize>()
    }
}

/// A [`ModeBlock`]'s `e^{Rs}, s φ₁(Rs), s² φ₂(Rs)` for s = jΔ, j = 0 … length − 1
/// ([`crate::phi::block_phi`]), p × p each, row-major, one after another.
struct BlockTable {
    size: usize,
    matrices: [Vec<c64>; 3],
}

impl BlockTable {
    fn new(block: &ModeBlock, step: f64, length: usize) -> Self {
        let size = block.len();
        let mut matrices = [Vec::new(), Vec::new(), Vec::new()];
        for j in 0..length {
            for (table, part) in matrices.iter_mut().zip(block_phi(&block.triangular, size, j as f64 * step))
            {
                table.extend(part);
            }
        }
        BlockTable { size, matrices }
    }

    fn bytes(&self) -> usize {
        self.matrices.iter().map(|table| 16 * table.len()).sum()
    }

    /// `Re` (or `Im`) of row `row` of `E_j z + P_j g + Q_j g₁` into `target`.
    fn fill(&self, target: &mut [f64], real: bool, row: usize, z: &[c64], g: &[c64], g1: &[c64]) {
        let p = self.size;
        let [exp, first, second] = &self.matrices;
        for (j, value) in target.iter_mut().enumerate() {
            let at = j * p * p + row * p;
            let sum = (0..p).fold(c64::new(0.0, 0.0), |sum, l| {
                sum + exp[at + l] * z[l] + first[at + l] * g[l] + second[at + l] * g1[l]
            });
            *value = if real { sum.re } else { sum.im };
        }
    }
}

/// `s, s²/2, s³/6` for s = jΔ, j = 0 … BLOCK − 1: the rigid coordinates'
/// polynomials on a block.
struct PowerTable {
    first: Vec<f64>,
    second: Vec<f64>,
    third: Vec<f64>,
}

impl PowerTable {
    fn new(step: f64) -> Self {
        let s = |j: usize| j as f64 * step;
        PowerTable {
            first: (0..BLOCK).map(s).collect(),
            second: (0..BLOCK).map(|j| 0.5 * s(j) * s(j)).collect(),
            third: (0..BLOCK).map(|j| s(j) * s(j) * s(j) / 6.0).collect(),
        }
    }

    /// `p + p' s + f s²/2 + f₁ s³/6` into `target`.
    fn position(&self, target: &mut [f64], p: f64, rate: f64, force: f64, slope: f64) {
        for (j, value) in target.iter_mut().enumerate() {
            *value = p + rate * self.first[j] + force * self.second[j] + slope * self.third[j];
        }
    }

    /// `p' + f s + f₁ s²/2` into `target`.
    fn rate(&self, target: &mut [f64], rate: f64, force: f64, slope: f64) {
        for (j, value) in target.iter_mut().enumerate() {
            *value = rate + force * self.first[j] + slope * self.second[j];
        }
    }
}

/// `E_j, P_j, Q_j` of one mode for j = 0 … BLOCK − 1, as separate real and
/// imaginary arrays so that the loop over samples vectorises.
struct ModeTable {
    exp: [Vec<f64>; 2],
    first: [Vec<f64>; 2],
    second: [Vec<f64>; 2],
}

impl ModeTable {
    /// The table for blocks of at most `length` (≤ BLOCK) samples.
    fn new(lambda: c64, step: f64, length: usize) -> Self {
        let mut table = ModeTable {
            exp: [vec![0.0; length], vec![0.0; length]],
            first: [vec![0.0; length], vec![0.0; length]],
            second: [vec![0.0; length], vec![0.0; length]],
        };
        for j in 0..length {
            let s = j as f64 * step;
            let x = lambda * s;
            let (exp, phi1, phi2) = exp_phi(x);
            let (e, p, q) = (exp, phi1 * s, phi2 * (s * s));
            for (slot, value) in [(&mut table.exp, e), (&mut table.first, p), (&mut table.second, q)] {
                slot[0][j] = value.re;
                slot[1][j] = value.im;
            }
        }
        table
    }

    /// `Re` (or `Im`) of `E_j z + P_j g + Q_j g₁` into `target`.
    fn fill(&self, target: &mut [f64], real: bool, z: c64, g: c64, g1: c64) {
        let [er, ei] = &self.exp;
        let [pr, pi] = &self.first;
        let [qr, qi] = &self.second;
        let length = target.len();
        let (er, ei, pr, pi, qr, qi) =
            (&er[..length], &ei[..length], &pr[..length], &pi[..length], &qr[..length], &qi[..length]);
        // Compiled for the CPU's widest vectors, chosen at run time.
        pulp::Arch::new().dispatch(FillRow { target, real, z, g, g1, tables: [er, ei, pr, pi, qr, qi] });
    }
}

/// [`ModeTable::fill`]'s loop, as pulp compiles it once per instruction
/// set (the same bits on every one: Rust fuses no multiply-adds).
struct FillRow<'a> {
    target: &'a mut [f64],
    real: bool,
    z: c64,
    g: c64,
    g1: c64,
    /// Re and Im of e^{λjΔ}, jΔ φ₁, (jΔ)² φ₂, cut to the target's length.
    tables: [&'a [f64]; 6],
}

impl pulp::WithSimd for FillRow<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let FillRow { target, real, z, g, g1, tables: [er, ei, pr, pi, qr, qi] } = self;
        if real {
            for j in 0..target.len() {
                target[j] =
                    er[j] * z.re - ei[j] * z.im + pr[j] * g.re - pi[j] * g.im + qr[j] * g1.re - qi[j] * g1.im;
            }
        } else {
            for j in 0..target.len() {
                target[j] =
                    er[j] * z.im + ei[j] * z.re + pr[j] * g.im + pi[j] * g.re + qr[j] * g1.im + qi[j] * g1.re;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The per-regime caches change nothing but memory: with budgets so
    /// small that every change of regime evicts (and a return rebuilds),
    /// the one-sided wagon's events, its record, its values at the events'
    /// limits and its summary are the same bits as with the default
    /// budgets.
    #[test]
    fn an_evicted_regime_rebuilt_gives_the_same_bits() {
        let case = crate::test_case::Case::new("wagon-B", "wedges-III");
        let all = &case.channels;
        let end = 10.0;
        let one_sided = || {
            Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &case.signals(), end)
                .expect("one-sided")
        };
        let trajectory = one_sided();
        assert!(trajectory.regimes.len() > 3, "the wagon's wheels fly in several sets");
        let instants: Vec<Instant> = trajectory
            .anchors
            .iter()
            .flat_map(|anchor| [Instant::before(anchor.time.max(1e-9)), Instant::at(anchor.time)])
            .collect();
        let grid = Grid { step: 0.001, count: 10_001 };
        let run = || (trajectory.sample(grid, all).values, trajectory.evaluate(&instants, all).values);
        let (sampled, evaluated) = run();
        cache::TEST_BUDGET.with(|budget| budget.set(Some(1)));
        let (sampled_evicting, evaluated_evicting) = run();
        // The event search's rows and the regimes' bases are cached the
        // same way: a regime the run re-enters has its basis rebuilt, and
        // so has every regime the evaluation reads after the run.
        cache::TEST_BASES_BUDGET.with(|budget| budget.set(Some(1)));
        let evicting = one_sided();
        let sampled_rebuilt = evicting.sample(grid, all).values;
        let evaluated_rebuilt = evicting.evaluate(&instants, all).values;
        let forces: Vec<Channel> = all.iter().filter(|c| c.measure == Measure::Force).cloned().collect();
        let summary =
            |trajectory: &Trajectory<'_>| crate::extremes_and_contact(trajectory, grid, all, &forces);
        let summary_rebuilt = summary(&evicting);
        cache::TEST_BUDGET.with(|budget| budget.set(None));
        cache::TEST_BASES_BUDGET.with(|budget| budget.set(None));
        assert_eq!(summary_rebuilt, summary(&trajectory), "the same summary, bit for bit");
        assert!(
            evicting.bases.rebuilt() > 2 * trajectory.regimes.len(),
            "the evaluation rebuilt the evicted bases"
        );
        assert_eq!(evicting.events(), trajectory.events(), "the same events, bit for bit");
        let reentered = (1..trajectory.anchors.len())
            .filter(|&a| {
                let regime = trajectory.anchors[a].regime;
                regime != trajectory.anchors[a - 1].regime
                    && trajectory.anchors[..a - 1].iter().any(|earlier| earlier.regime == regime)
            })
            .count();
        assert!(reentered > 0, "the run re-enters a regime");
        assert_eq!(evicting.anchors.len(), trajectory.anchors.len());
        for (a, b) in evicting.anchors.iter().zip(&trajectory.anchors) {
            assert_eq!((a.time.to_bits(), a.regime), (b.time.to_bits(), b.regime));
            let bits = |anchor: &crate::trajectory::Anchor| -> Vec<(u64, u64)> {
                anchor
                    .state
                    .iter()
                    .chain(&anchor.forcing)
                    .chain(&anchor.forcing_slope)
                    .map(|z| (z.re.to_bits(), z.im.to_bits()))
                    .collect()
            };
            assert_eq!(bits(a), bits(b), "the state at {}", a.time);
        }
        // A finished run keeps no entry parts but the bonded basis's.
        for (index, regime) in trajectory.regimes.iter().enumerate().skip(1) {
            assert_eq!(trajectory.regime_basis(index).projection.nrows(), 0, "regime {:?}", regime.flying);
        }
        for (a, b) in [
            (&sampled, &sampled_evicting),
            (&evaluated, &evaluated_evicting),
            (&sampled, &sampled_rebuilt),
            (&evaluated, &evaluated_rebuilt),
        ] {
            assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
            for i in 0..a.nrows() {
                for j in 0..a.ncols() {
                    assert_eq!(a[(i, j)].to_bits(), b[(i, j)].to_bits(), "{} at row {i}", all[j].name);
                }
            }
        }
    }

    /// `evaluate`, which propagates only the features its channels read,
    /// gives bit for bit what the whole state and its map give, at random
    /// instants and at both limits of every breakpoint and contact event:
    /// the undamped and damped wagon and the plane plate, linear and
    /// one-sided (flying wheels' relaxation coordinates and free motions).
    #[test]
    fn evaluating_features_is_applying_the_map_to_the_state() {
        let mut free_motions = 0;
        for (stem, scenario) in
            [("wagon-B", "wedges-III"), ("wagon-B-damped", "wedges-III"), ("planar", "plate-wedge")]
        {
            let case = crate::test_case::Case::new(stem, scenario);
            let (basis, all) = (&case.basis, &case.channels);
            let signals = case.signals();
            let end = case.scenario.duration.min(8.0);
            let linear = Trajectory::new(basis, &signals, end);
            let one_sided =
                Trajectory::one_sided(basis, &case.system, &case.wheels, &signals, end).expect("one-sided");
            for trajectory in [&linear, &one_sided] {
                free_motions += (0..trajectory.regimes.len())
                    .filter(|&index| trajectory.regime_basis(index).rigid_len() > 0)
                    .count();
                let mut instants: Vec<Instant> =
                    (0..500).map(|i| Instant::at(end * (i as f64 * 0.618_034).fract())).collect();
                for &time in
                    trajectory.anchors.iter().map(|anchor| &anchor.time).filter(|&&t| t > 0.0 && t <= end)
                {
                    instants.extend([Instant::before(time), Instant::at(time)]);
                }
                let response = trajectory.evaluate(&instants, all);
                let maps: Vec<OutputMap> = (0..trajectory.regimes.len())
                    .map(|index| {
                        let basis = trajectory.regime_basis(index);
                        OutputMap::new(&trajectory.regimes[index], &basis, &trajectory.wheels, all)
                    })
                    .collect();
                let floors = never_negative(all, &trajectory.wheels);
                for (row, &instant) in instants.iter().enumerate() {
                    let state = trajectory.state(instant);
                    let expected = maps[state.regime].apply(&state);
                    for (c, value) in expected.into_iter().enumerate() {
                        // The rounding below zero of a rise or a lifting
                        // wheel's force is written as 0.
                        let value = if floors.contains(&c) && value <= 0.0 { 0.0 } else { value };
                        assert_eq!(
                            response.values[(row, c)].to_bits(),
                            value.to_bits(),
                            "{stem} {} at {instant:?}",
                            all[c].name
                        );
                    }
                }
            }
        }
        assert!(free_motions > 0, "some regime has a free motion");
    }
}
