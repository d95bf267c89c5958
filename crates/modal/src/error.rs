//! Numerical failures of modal analysis.

/// What can go wrong in a modal solve of a valid model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModalError {
    /// The mass matrix has no Cholesky factor (cannot happen for a
    /// validated model; kept so that hand-built systems fail cleanly).
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// An eigenvalue ω² came out clearly negative: the stiffness matrix is
    /// not positive semi-definite.
    #[error("mode {mode} has ω² = {value:e} rad²/s² < 0: the stiffness matrix is indefinite")]
    IndefiniteStiffness {
        /// 1-based mode number.
        mode: usize,
        /// The eigenvalue.
        value: f64,
    },
    /// An eigen decomposition did not converge.
    #[error("the eigen solver did not converge on the {what}")]
    NoConvergence {
        /// Which problem.
        what: &'static str,
    },
    /// A repeated eigenvalue of a state matrix has fewer independent
    /// eigenvectors than its multiplicity (a defective matrix: critical
    /// damping, or coalescing modes).
    #[error(
        "λ = {eigenvalue}, {multiplicity} times a root, has fewer independent eigenvectors \
         (residual {residual:.1e} of ‖A‖): the damped modes are defective"
    )]
    DefectiveEigenvalue {
        /// The eigenvalue.
        eigenvalue: faer::c64,
        /// How many times it is a root.
        multiplicity: usize,
        /// The eigenvector residual relative to ‖A‖.
        residual: f64,
    },
    /// The polynomial root-finder did not converge.
    #[error("the polynomial root-finder did not converge in {iterations} iterations (largest step {step:e})")]
    RootsDidNotConverge {
        /// Iterations run.
        iterations: usize,
        /// The last largest relative step.
        step: f64,
    },
}
