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

use faer::Mat;
use railmodal_assembly::{Numeric, System, assemble};
use railmodal_model::{Model, Problem};

use crate::error::ModalError;
use crate::undamped::{Modes, undamped_modes};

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
    #[error("at {parameter} = {value}: {problem}")]
    Invalid {
        /// The parameter.
        parameter: String,
        /// Its value at the failing step.
        value: f64,
        /// What is wrong.
        problem: Problem,
    },
    /// The modal solve failed.
    #[error("at {parameter} = {value}: {error}")]
    Modal {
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
    if count <= 1 {
        return vec![from];
    }
    let last = (count - 1) as f64;
    (0..count).map(|i| if i + 1 == count { to } else { from + (to - from) * (i as f64 / last) }).collect()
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
    mut progress: impl FnMut(usize) -> ControlFlow<()>,
) -> Result<Vec<SweepRow>, SweepError> {
    let total = range.len();
    let mut model = model.clone();
    let mut solve = |value: f64| -> Result<(Modes, Mat<f64>), SweepError> {
        model.set_parameter(parameter, value).map_err(|problem| SweepError::Invalid {
            parameter: parameter.to_owned(),
            value,
            problem,
        })?;
        let system = System::from_assembled(&model, assemble(&model, &Numeric::new(&model)));
        let modes = undamped_modes(&system).map_err(|error| SweepError::Modal {
            parameter: parameter.to_owned(),
            value,
            error,
        })?;
        Ok((modes, system.mass))
    };
    let (modes, _) = solve(values[0])?;
    let n = modes.len();
    let mut reference = Labelled { modes, labels: (0..n).collect() };
    let mut reference_step = 0;
    // The checkpoint that step `range.start` is matched against.
    let first_reference = range.start.saturating_sub(1) / BLOCK * BLOCK;
    while reference_step < first_reference {
        reference_step += BLOCK;
        let (modes, mass) = solve(values[reference_step])?;
        let labels = track(&reference, &modes, &mass);
        reference = Labelled { modes, labels };
    }
    let mut rows = Vec::with_capacity(range.len());
    for (done, step) in range.enumerate() {
        let labelled = if step == 0 {
            None
        } else {
            let (modes, mass) = solve(values[step])?;
            let labels = track(&reference, &modes, &mass);
            Some(Labelled { modes, labels })
        };
        let current = labelled.as_ref().unwrap_or(&reference);
        rows.push(SweepRow {
            step,
            value: values[step],
            frequencies_hz: current.labels.iter().map(|&k| current.modes.frequency_hz(k)).collect(),
        });
        if let Some(labelled) = labelled
            && step % BLOCK == 0
        {
            reference = labelled;
        }
        if progress(done + 1).is_break() {
            return Err(SweepError::Stopped { done: done + 1, total });
        }
    }
    Ok(rows)
}

/// The labels of `modes` by greedy MAC matching against `reference`'s
/// labelled shapes.
fn track(reference: &Labelled, modes: &Modes, mass: &Mat<f64>) -> Vec<usize> {
    let n = modes.len();
    let shapes = &modes.shapes;
    let m_phi = mass * shapes; // columns M φ_k
    crate::matching::greedy_match(n, n, |curve, k| {
        let psi = reference.labels[curve];
        let dot: f64 = (0..n).map(|i| reference.modes.shapes[(i, psi)] * m_phi[(i, k)]).sum();
        dot * dot
    })
}
