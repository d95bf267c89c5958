//! # railmodal-modal
//!
//! Modal analysis of a railmodal [`System`](railmodal_assembly::System):
//!
//! - [`undamped_modes`]: natural frequencies and mass-normalised shapes of
//!   `K φ = ω² M φ`, with a canonical basis where frequencies repeat;
//!   [`summarise`] says what each mode does (energy shares per DOF and body,
//!   modal masses, nodal lines, a description);
//! - [`damped_modes`]: the complex modes of `M λ² + B λ + K` for any
//!   damping, in closed form per mode where the damping is classical
//!   ([`classical_modal_damping`]: the undamped shapes diagonalise it);
//! - [`frequency_polynomial`]: the source's frequency polynomial by two
//!   independent routes (a tridiagonal recurrence on the matrices; Vieta on the
//!   eigenvalues), and its roots by Aberth–Ehrlich against the eigenvalues;
//! - [`frequency_response`]: H(iω) from a rail input to any output, and
//!   [`track_frequency_response`] from a harmonic track profile at a speed
//!   under every wheel ([`Track`]: in phase, antiphase, one rail);
//! - [`sweep`]: natural frequencies against a named parameter, modes
//!   tracked by shape, in slices that concatenate exactly;
//! - [`residues`]: the source's convolution coefficients by Cramer's rule
//!   against the modal route's `φ φᵀ D⁻¹`.
//!
//! Architecture invariant: depends on `railmodal-assembly` and
//! `railmodal-model` only; no I/O.

#![deny(missing_docs)]

mod analysis;
mod classical;
mod damped;
mod error;
mod frf;
mod jacobi;
mod matching;
mod polynomial;
mod quadratic;
mod residues;
mod schur;
mod sweep;
mod undamped;

pub use analysis::{ModeSummary, NodalLine, summarise};
pub use classical::{classical_modal_damping, classical_state_eigen, modal_roots};
pub use damped::{DampedMode, REAL_TOLERANCE, StateBlock, StateEigen, damped_modes};
pub use error::ModalError;
pub use frf::{
    Track, frequency_response, track_frequency_response, track_weights, unit_weight,
    weighted_frequency_response,
};
pub use matching::greedy_match;
pub use polynomial::{FrequencyPolynomial, aberth_roots, elementary_symmetric, frequency_polynomial};
pub use quadratic::ModalQuadratic;
pub use residues::{ModeResidue, residues};
pub use schur::{triangular_eigenvector_condition, triangular_growth};
pub use sweep::{BLOCK, SweepError, SweepRow, sweep, sweep_each, sweep_until, sweep_value, sweep_values};
pub use undamped::{ModeAccuracy, Modes, undamped_modes};
