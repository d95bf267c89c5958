//! Numerical failures of the closed-form response.

use railmodal_modal::ModalError;

/// What can stop the closed form for a valid model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DuhamelError {
    /// The modal analysis failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// A mode has (numerically) zero frequency: a rigid-body motion that
    /// no spring resists, whose response to a track input grows without
    /// bound and has no static equilibrium to start from.
    #[error(
        "mode {mode} has zero frequency (ω² = {omega_squared:e} rad²/s² against {largest:e} for the stiffest mode): \
         a free rigid-body motion, which the closed form does not integrate"
    )]
    ZeroFrequency {
        /// 1-based mode number, ascending in frequency.
        mode: usize,
        /// Its ω² as computed.
        omega_squared: f64,
        /// The largest ω².
        largest: f64,
    },
    /// The damped eigenvector matrix is (nearly) singular: the state matrix
    /// is close to defective (a mode near critical damping, or two nearly
    /// equal eigenvalues with nearly parallel vectors), so that expanding the
    /// state in modes would lose about log₁₀ κ digits.
    #[error(
        "the damped modes are nearly defective: their eigenvector matrix has condition number {condition:.3e} \
         (limit {limit:.0e}), so the modal expansion would lose {digits:.0} of 16 digits{detail}"
    )]
    Defective {
        /// κ₂ of the (scaled, column-normalised) eigenvector matrix.
        condition: f64,
        /// The largest κ accepted.
        limit: f64,
        /// log₁₀ κ.
        digits: f64,
        /// Which eigenvalues come closest, if identified.
        detail: String,
    },
    /// An eigen or singular-value decomposition did not converge.
    #[error("the {what} did not converge")]
    NoConvergence {
        /// Which decomposition.
        what: &'static str,
    },
}
