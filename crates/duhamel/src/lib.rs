//! # railmodal-duhamel
//!
//! The closed-form time response of a railmodal model to piecewise-linear
//! rail inputs: the source's Duhamel convolution
//! `q_j(t) = Σ_i Σ_k L_ji,k / ω_k ∫ F_i(τ) sin ω_k (t − τ) dτ`, evaluated
//! exactly, for undamped and damped (any damping matrix) models.
//!
//! 1. [`ModalBasis::new`] writes the equations of motion as uncoupled
//!    first-order modal coordinates `z_k' = λ_k z_k + g_k(t)` (real
//!    mass-normalised modes for an undamped model, complex state-space
//!    modes for a damped one; a nearly defective group of roots, such as
//!    a critically damped mode, as a small coupled block
//!    `z' = R z + g`, [`ModeBlock`]), refusing a free rigid-body motion
//!    ([`DuhamelError::ZeroFrequency`]) and a damped system whose basis
//!    is still ill-conditioned ([`DuhamelError::Defective`]) instead of
//!    returning garbage.
//! 2. [`Trajectory::new`] carries the modal state from one breakpoint of
//!    the inputs to the next by the exact solution of a mode under a linear
//!    input, `z(τ) = e^{λτ} z₀ + τ φ₁(λτ) g₀ + τ² φ₂(λτ) g₁`, adding the
//!    damper impulse at every jump.
//! 3. [`Trajectory::evaluate`] gives any channel (displacement, velocity,
//!    acceleration of a DOF or sensor; deflection and total force of a
//!    link: [`railmodal_response::channels`]) at any instants, either limit
//!    at a jump; [`Trajectory::sample`] does the same on a uniform grid by a
//!    fast path with the same accuracy.
//! 4. [`extremes`] and [`wheel_contact`] summarise: peaks, and each wheel's
//!    minimum force, unloading ratio ΔQ/Q₀ and intervals of lost contact.
//!
//! ## Why carry the state rather than superpose ramp responses
//!
//! The response is equally the superposition of one closed-form ramp
//! response (and, at a jump, one step response) per breakpoint. That costs
//! O(breakpoints) per sample and per mode and sums terms that grow with t
//! (a ramp's response grows linearly and is cancelled by a later opposite
//! ramp), losing relative accuracy along a long record. Carrying the modal
//! state across breakpoints costs O(modes · inputs) per breakpoint once,
//! O(modes) per sample, and each value is a bounded number of roundings
//! from the exact formula on its own interval.
//!
//! ## Accuracy
//!
//! Every value is the exact solution of the assembled equations up to
//! rounding: a few ulps of the modal state per breakpoint and per sample,
//! times the condition number of the modal basis ([`ModalBasis::condition`],
//! 1 for the undamped route, whose modes are M-orthonormal). The cancellation
//! in `(e^{λτ} − 1)/λ` and `(e^{λτ} − 1 − λτ)/λ²` for small λτ is avoided by
//! series (`phi.rs`).
//!
//! Architecture invariant: depends on `railmodal-modal`, `railmodal-assembly`
//! and `railmodal-model`, never on `railmodal-timestep`; no I/O.

#![deny(missing_docs)]

mod basis;
mod cache;
mod contact;
mod error;
mod evaluate;
mod map;
mod phi;
mod summary;
#[cfg(test)]
mod test_case;
mod trajectory;

pub use basis::{BasisKind, CONDITION_LIMIT, Equations, ModalBasis, ModeBlock};
pub use cache::{REGIME_BASES_BYTES, REGIME_CACHE_BYTES};
pub use contact::{BasisRef, ContactEvent, ContactEventKind, MAX_EVENTS, PROBE, Regime, RegimeLibrary};
pub use error::DuhamelError;
pub use evaluate::{BLOCK, Grid};
pub use summary::{
    ContactLoss, Extremes, SmallestForce, WheelContact, extremes, extremes_and_contact, smallest_forces,
    wheel_contact,
};
pub use trajectory::{Instant, NotAnInstant, Side, State, Trajectory};
