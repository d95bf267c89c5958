//! Natural frequencies against one named parameter, with modes tracked by
//! shape so that a curve stays one mode where two frequencies cross.
//!
//! Tracking is by the mass-weighted modal assurance criterion
//! `MAC = (ψᵀ M φ)²` between mass-normalised shapes, matched greedily from
//! the most alike pair. Each step is matched against a *checkpoint*, the
//! step at the start of its block of [`BLOCK`] steps, and each checkpoint
//! against the one before. So the labels of a step depend only on the
//! checkpoints before it: a slice of the sweep (a shard) computes those
//! checkpoints, then its own steps, and gets exactly the labels the whole
//! sweep would give. A crossing is followed as long as the shapes change
//! little over one block.

use std::ops::{ControlFlow, Range};
use std::rc::Rc;

use faer::Mat;
use railmodal_assembly::{Numeric, System, assemble};
use railmodal_model::{Model, Problem};

use crate::error::ModalError;
use crate::jacobi::LinearPencil;
use crate::undamped::{Modes, modes_of_pencil, undamped_modes};

/// Steps per tracking block.
pub const BLOCK: usize = 32;

/// Why a sweep step failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The caller's progress callback asked to stop (an interrupt).
    #[error("the sweep was stopped after {done} of {total} steps")]
    Stopped {
        /// Steps done.
        done: usize,
        /// Steps asked for.
        total: usize,
    },
    /// The parameter value makes the model invalid.
    #[error("at step {step} ({parameter} = {value}): {problem}")]
    Invalid {
        /// The step, by index in the whole sweep (from 0).
        step: usize,
        /// The parameter.
        parameter: String,
        /// Its value at the failing step.
        value: f64,
        /// What is wrong.
        problem: Problem,
    },
    /// The modal solve failed.
    #[error("at step {step} ({parameter} = {value}): {error}")]
    Modal {
        /// The step, by index in the whole sweep (from 0).
        step: usize,
        /// The parameter.
        parameter: String,
        /// Its value at the failing step.
        value: f64,
        /// The failure.
        error: ModalError,
    },
}

/// One step of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    /// Index of the step in the whole sweep.
    pub step: usize,
    /// The parameter's value.
    pub value: f64,
    /// Natural frequencies in Hz, one per tracked curve (curve c starts as
    /// the c-th lowest mode at the first step).
    pub frequencies_hz: Vec<f64>,
}

/// `count` values from `from` to `to`, both included (just `from` when
/// `count` is 1).
pub fn sweep_values(from: f64, to: f64, count: usize) -> Vec<f64> {
    (0..count.max(1)).map(|i| sweep_value(from, to, count, i)).collect()
}

/// Value `i` of [`sweep_values`], without the list.
pub fn sweep_value(from: f64, to: f64, count: usize, i: usize) -> f64 {
    if count <= 1 {
        return from;
    }
    let last = (count - 1) as f64;
    if i + 1 == count { to } else { from + (to - from) * (i as f64 / last) }
}

/// Modes of one step with the curve each belongs to.
struct Labelled {
    modes: Modes,
    /// `labels[c]` = the mode index that curve c is at this step.
    labels: Vec<usize>,
}

/// Sweeps `parameter` of `model` over `values`, computing only the steps in
/// `range` (plus the checkpoints before it). `progress` is called with the
/// number of steps of `range` done.
pub fn sweep(
    model: &Model,
    parameter: &str,
    values: &[f64],
    range: Range<usize>,
    mut progress: impl FnMut(usize),
) -> Result<Vec<SweepRow>, SweepError> {
    sweep_until(model, parameter, values, range, |done| {
        progress(done);
        ControlFlow::Continue(())
    })
}

/// [`sweep`], stopping with [`SweepError::Stopped`] as soon as `progress`
/// returns [`ControlFlow::Break`] (it is called after every step).
pub fn sweep_until(
    model: &Model,
    parameter: &str,
    values: &[f64],
    range: Range<usize>,
    progress: impl FnMut(usize) -> ControlFlow<()>,
) -> Result<Vec<SweepRow>, SweepError> {
    let mut rows = Vec::with_capacity(range.len());
    sweep_each(model, parameter, &|step| values[step], range, progress, |row| rows.push(row))?;
    Ok(rows)
}

/// The sweep over the values `value(step)` (steps `range`), each row handed
/// to `each` as it is computed, in order: memory does not grow with the
/// number of steps (a sweep of 10⁸ steps streams). `progress` as in
/// [`sweep_until`].
pub fn sweep_each(
    model: &Model,
    parameter: &str,
    value: &dyn Fn(usize) -> f64,
    range: Range<usize>,
    mut progress: impl FnMut(usize) -> ControlFlow<()>,
    mut each: impl FnMut(SweepRow),
) -> Result<(), SweepError> {
    let total = range.len();
    let mut model = model.clone();
    let mut linear = LinearStiffness::of(&model, parameter);
    let mut solve = |step: usize| -> Result<(Modes, Rc<Mat<f64>>), SweepError> {
        let value_here = value(step);
        // The one judgement of validity, whichever path solves.
        model.set_parameter(parameter, value_here).map_err(|problem| SweepError::Invalid {
            step,
            parameter: parameter.to_owned(),
            value: value_here,
            problem,
        })?;
        let modal =
            |error| SweepError::Modal { step, parameter: parameter.to_owned(), value: value_here, error };
        if let Some(linear) = &mut linear
            && let Some(modes) = linear.modes(value, step)
        {
            return Ok((modes.map_err(modal)?, Rc::clone(&linear.mass)));
        }
        let system = System::from_assembled(&model, assemble(&model, &Numeric::new(&model)));
        let modes = undamped_modes(&system).map_err(modal)?;
        Ok((modes, Rc::new(system.mass)))
    };
    let (modes, _) = solve(0)?;
    let n = modes.len();
    let mut tracker = Tracker::new(Labelled { modes, labels: (0..n).collect() });
    let mut reference_step = 0;
    // The checkpoint that step `range.start` is matched against.
    let first_reference = range.start.saturating_sub(1) / BLOCK * BLOCK;
    while reference_step < first_reference {
        reference_step += BLOCK;
        let (modes, mass) = solve(reference_step)?;
        let labels = tracker.track(&modes, &mass);
        tracker.set_reference(Labelled { modes, labels });
    }
    for (done, step) in range.enumerate() {
        let labelled = if step == 0 {
            None
        } else {
            let (modes, mass) = solve(step)?;
            let labels = tracker.track(&modes, &mass);
            Some(Labelled { modes, labels })
        };
        let current = labelled.as_ref().unwrap_or(&tracker.reference);
        each(SweepRow {
            step,
            value: value(step),
            frequencies_hz: current.labels.iter().map(|&k| current.modes.frequency_hz(k)).collect(),
        });
        if let Some(labelled) = labelled
            && step % BLOCK == 0
        {
            tracker.set_reference(labelled);
        }
        if progress(done + 1).is_break() {
            return Err(SweepError::Stopped { done: done + 1, total });
        }
    }
    Ok(())
}

/// A parameter that is only ever a link's stiffness (or damping): then M is
/// fixed and `K = K₀ + k K₁`, assembled once — K₀ with those links'
/// stiffness zero, K₁ with only those links, of unit stiffness, so that
/// neither part is a difference of large numbers — and each step's modes
/// continue from the previous step's ([`LinearPencil`]). Any other use of
/// the parameter (a mass, a position) changes M or enters K nonlinearly:
/// such sweeps assemble every step.
struct LinearStiffness {
    pencil: LinearPencil,
    mass: Rc<Mat<f64>>,
    /// The step the pencil last solved.
    last: Option<usize>,
}

impl LinearStiffness {
    fn of(model: &Model, parameter: &str) -> Option<Self> {
        let named = |q: &railmodal_model::Quantity| q.parameter.as_deref() == Some(parameter);
        // A damping enters neither K nor M; anything but a stiffness or a
        // damping enters M, or K nonlinearly.
        let elsewhere = model.parameter_uses(parameter).iter().any(|used| {
            !matches!(used.role, railmodal_model::Role::Stiffness | railmodal_model::Role::Damping)
        });
        let n = model.dofs.len();
        if elsewhere || n > crate::jacobi::CAPACITY {
            return None;
        }
        let with_stiffness = |stiffness: &dyn Fn(&railmodal_model::Link) -> f64| {
            let mut part = model.clone();
            for link in &mut part.links {
                link.stiffness.value = stiffness(link);
            }
            assemble(&part, &Numeric::new(&part))
        };
        let base = with_stiffness(&|link| if named(&link.stiffness) { 0.0 } else { link.stiffness.value });
        let slope = with_stiffness(&|link| if named(&link.stiffness) { 1.0 } else { 0.0 });
        let (mass, base, slope) = (base.mass.to_faer(), base.stiffness.to_faer(), slope.stiffness.to_faer());
        let pencil = LinearPencil::new(n, |i, j| mass[(i, j)], |i, j| base[(i, j)], |i, j| slope[(i, j)])?;
        Some(LinearStiffness { pencil, mass: Rc::new(mass), last: None })
    }

    /// The modes at `values[step]`; None if the kernel did not converge
    /// (the full path then decides).
    ///
    /// A step's solve continues from the step before it within its block
    /// of [`BLOCK`] steps and starts afresh at the block's first step, so
    /// that its result (to the last bit) depends only on its block: a shard
    /// starting inside a block replays the block's steps before it, and the
    /// rounding a warm start adds cannot accumulate over a long sweep.
    fn modes(&mut self, value: &dyn Fn(usize) -> f64, step: usize) -> Option<Result<Modes, ModalError>> {
        let block_start = step - step % BLOCK;
        if step == block_start {
            self.pencil.restart();
        } else if self.last != Some(step - 1) {
            self.pencil.restart();
            for earlier in block_start..step {
                self.pencil.solve(value(earlier))?;
            }
        }
        self.last = Some(step);
        let n = self.mass.nrows();
        let pencil = self.pencil.solve(value(step))?;
        let shapes = Mat::from_fn(n, n, |i, k| pencil.vectors[k][i]);
        Some(modes_of_pencil(pencil.values[..n].to_vec(), shapes, &self.mass))
    }
}

/// MAC tracking against one reference, with what a block's steps share.
struct Tracker {
    reference: Labelled,
    /// M ψ of each curve's reference shape, a row per curve, and the mass
    /// they were computed with: kept while the reference and the mass are
    /// the same (a whole block of a stiffness sweep, whose M is fixed).
    mass_shapes: Vec<f64>,
    mass: Option<Rc<Mat<f64>>>,
    /// The MACs, a row per curve (reused from step to step).
    macs: Vec<f64>,
}

impl Tracker {
    fn new(reference: Labelled) -> Self {
        Tracker { reference, mass_shapes: Vec::new(), mass: None, macs: Vec::new() }
    }

    /// A new reference: M ψ is computed again at the next step.
    fn set_reference(&mut self, reference: Labelled) {
        self.reference = reference;
        self.mass = None;
    }

    /// The labels of `modes` by greedy MAC matching against the reference's
    /// labelled shapes.
    ///
    /// Where every curve has exactly one MAC above ½ and those pick distinct
    /// modes (no crossing under way: nearly every step), they are the labels:
    /// such a pair is the largest of its row and of its column, so greedy
    /// matching takes it whatever it takes before. Only otherwise are the n²
    /// pairs sorted.
    fn track(&mut self, modes: &Modes, mass: &Rc<Mat<f64>>) -> Vec<usize> {
        let reference = &self.reference;
        let n = modes.len();
        let shapes = &modes.shapes;
        // Columns as slices (faer stores them contiguously), and M's rows as
        // its columns (M is symmetric): dot products of slices, which the
        // compiler unrolls, instead of indexing entry by entry.
        fn column(matrix: &Mat<f64>, k: usize) -> &[f64] {
            match matrix.col(k).try_as_col_major() {
                Some(column) => column.as_slice(),
                None => unreachable!("faer stores the columns of an owned matrix contiguously"),
            }
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        if !self.mass.as_ref().is_some_and(|kept| Rc::ptr_eq(kept, mass)) {
            self.mass_shapes.clear();
            for curve in 0..n {
                let psi = column(&reference.modes.shapes, reference.labels[curve]);
                self.mass_shapes.extend((0..n).map(|i| dot(column(mass, i), psi)));
            }
            self.mass = Some(Rc::clone(mass));
        }
        self.macs.clear();
        for curve in 0..n {
            for k in 0..n {
                let product = dot(&self.mass_shapes[curve * n..(curve + 1) * n], column(shapes, k));
                self.macs.push(product * product);
            }
        }
        let macs = &self.macs[..];
        let mut labels = Vec::with_capacity(n);
        let mut taken = vec![false; n];
        for row in macs.chunks_exact(n) {
            let mut above = (0..n).filter(|&k| row[k] > 0.5);
            match (above.next(), above.next()) {
                (Some(k), None) if !taken[k] => {
                    taken[k] = true;
                    labels.push(k);
                }
                _ => return crate::matching::greedy_match(n, n, |curve, k| macs[curve * n + k]),
            }
        }
        labels
    }
}
