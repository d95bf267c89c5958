//! The damped problem in undamped modal coordinates, the one route of
//! [`crate::damped_modes`] and the closed form's damped basis.
//!
//! With the mass-normalised undamped shapes Φ, `η = Φᵀ M q` obeys
//! `η'' + C η' + Ω² η = Φᵀ f`, `C = Φᵀ B Φ`: the quadratic eigenproblem
//! `Q(λ) u = (λ² I + λ C + Ω²) u = 0`, whose roots are those of
//! `det(M λ² + B λ + K)`. Its first-order form is taken in
//! `s = (η, η'/ω_ref)`, `A = [[0, ω_ref I], [−Ω²/ω_ref, −C]]`, with ω_ref
//! the geometric mean of the extreme frequencies, so that displacement and
//! velocity parts weigh alike. The raw form `[[0, I], [−M⁻¹K, −M⁻¹B]]`
//! has eigenvectors `(v, λ v)` of condition about |λ|: a plate on 10¹⁵ N/m
//! links lost 0.8 % of its damped frequencies to it, while its undamped
//! table was right to 10⁻¹⁵.
//!
//! Each root from the eigen solver is then refined on the quadratic
//! itself, and given an a posteriori error bound of its own
//! ([`StateEigen::errors`]):
//!
//! - the Rayleigh-functional Newton step `λ ← λ − uᵀQ(λ)u / uᵀQ′(λ)u`
//!   (Q is complex symmetric, so `uᵀ` is the left eigenvector's
//!   conjugate), and, where the bound below is still wider than a few
//!   roundings of λ, inverse iteration `Q(λ) x = Q′(λ) u` for the vector:
//!   a graded model (a wheel on a 10¹⁵ N/m contact under a body on
//!   10³ N/m) has stiff components that the state matrix's SVD gets only to
//!   its absolute rounding, which `Ω²` then magnifies;
//! - the bound, to first order (Tisseur's condition number with the
//!   residual as the backward error, Cauchy–Schwarz for its direction, and
//!   the coefficients' own errors):
//!   `|Δλ| ≤ (‖r‖ ‖u‖ + Σ δω²ᵢ |uᵢ|² + |λ| Σ δCᵢⱼ |uᵢ||uⱼ|) / |uᵀQ′(λ)u| + ε|λ|`,
//!   r = Q(λ)u widened row by row by the rounding of its own terms, δω²
//!   the undamped solver's a posteriori bounds
//!   ([`Modes::eigenvalue_bounds`]), δC the rounding of `Φᵀ B Φ`. It is
//!   graded (a soft mode's bound is its own size's rounding) and it grows
//!   without limit as a root nears a defective one (`uᵀQ′u → 0` at critical
//!   damping), so the closed form's phase rule refuses what it cannot keep.

use faer::{Mat, MatRef, c64};

use crate::classical::{classical_modal_damping, classical_state_eigen};
use crate::damped::{StateEigen, state_eigen};
use crate::error::ModalError;
use crate::undamped::Modes;

/// A root is refined by inverse iteration only while its bound is above
/// this many roundings of |λ|; below it the bound is already what the
/// problem's coefficients allow.
const REFINE_ABOVE: f64 = 64.0;

/// Inverse-iteration steps at most per root (each at least halves the
/// bound, or the last good pair is kept).
const REFINE_STEPS: usize = 3;

/// `η'' + C η' + Ω² η = …` for a set of modes (the elastic ones: a rigid
/// motion is the caller's), with what is known of its coefficients' errors.
#[derive(Clone, Debug)]
pub struct ModalQuadratic {
    omega: Vec<f64>,
    omega_squared_errors: Vec<f64>,
    damping: Mat<f64>,
    damping_errors: Mat<f64>,
    reference: f64,
}

impl ModalQuadratic {
    /// The quadratic of modes `first..` of `modes`, the undamped modes of
    /// `(stiffness, mass)`, with damping matrix `damping`. The velocity
    /// scale ω_ref is √(ω_first ω_last) (1 where either is zero).
    pub fn new(
        modes: &Modes,
        stiffness: &Mat<f64>,
        mass: &Mat<f64>,
        damping: &Mat<f64>,
        first: usize,
    ) -> Self {
        let n = modes.len();
        assert!(first <= n, "first mode {first} of {n}");
        let count = n - first;
        let shapes = modes.shapes.subcols(first, count);
        let modal = shapes.transpose() * damping * shapes;
        // Each entry is a sum of n² products: γ_{2n} times their magnitudes.
        let magnitudes = |matrix: MatRef<'_, f64>| {
            Mat::from_fn(matrix.nrows(), matrix.ncols(), |i, j| matrix[(i, j)].abs())
        };
        let (absolute_shapes, absolute_damping) = (magnitudes(shapes), magnitudes(damping.as_ref()));
        let gamma = (2 * n + 2) as f64 * f64::EPSILON;
        let sizes = absolute_shapes.transpose() * &absolute_damping * &absolute_shapes;
        let damping_errors = Mat::from_fn(count, count, |i, j| gamma * sizes[(i, j)]);
        let omega = modes.omega[first..].to_vec();
        let bounds = modes.eigenvalue_bounds(stiffness, mass);
        let reference = match (omega.first(), omega.last()) {
            (Some(&low), Some(&high)) if low > 0.0 && high > 0.0 => (low * high).sqrt(),
            _ => 1.0,
        };
        ModalQuadratic {
            omega,
            omega_squared_errors: bounds[first..].to_vec(),
            damping: modal,
            damping_errors,
            reference,
        }
    }

    /// The number of modes m.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// ω_ref, rad/s: the velocity part of the state is η'/ω_ref.
    pub fn reference(&self) -> f64 {
        self.reference
    }

    /// The modal damping's diagonal when the damping is classical
    /// ([`classical_modal_damping`]).
    pub fn classical(&self) -> Option<Vec<f64>> {
        classical_modal_damping(self.damping.as_ref())
    }

    /// `A = [[0, ω_ref I], [−Ω²/ω_ref, −C]]` (2m × 2m).
    pub fn state_matrix(&self) -> Mat<f64> {
        let m = self.len();
        let reference = self.reference;
        Mat::from_fn(2 * m, 2 * m, |i, j| match (i < m, j < m) {
            (true, true) => 0.0,
            (true, false) => {
                if j - m == i {
                    reference
                } else {
                    0.0
                }
            }
            (false, true) => {
                if i - m == j {
                    -self.omega[j] * self.omega[j] / reference
                } else {
                    0.0
                }
            }
            (false, false) => -self.damping[(i - m, j - m)],
        })
    }

    /// The eigen decomposition of [`ModalQuadratic::state_matrix`], each
    /// root refined and bounded on the quadratic (module docs): classical
    /// damping in closed form per mode ([`classical_state_eigen`]), any
    /// other through `state_eigen` (checked eigenvectors). A merged repeated
    /// root keeps its value and eigenspace as found (its spread is in
    /// [`StateEigen::merged_spread`]); a Ritz-separated close group's roots
    /// take the Newton step but keep their vectors (inverse iteration would
    /// pull them together).
    pub fn eigen(&self) -> Result<StateEigen, ModalError> {
        let (mut eigen, refine) = match self.classical() {
            Some(damping) => (classical_state_eigen(&self.omega, &damping, self.reference), false),
            None => (state_eigen(&self.state_matrix(), self.reference)?, true),
        };
        let m = self.len();
        eigen.errors = Vec::with_capacity(eigen.kept.len());
        for slot in 0..eigen.kept.len() {
            let (lambda, weight) = eigen.kept[slot];
            let column = eigen.kept_columns[slot];
            let real = weight == 1.0;
            let vector: Vec<c64> = eigen.columns[column][..m].to_vec();
            // A root with its own eigenvector takes the Newton step; only a
            // lone root's vector is refined by inverse iteration, which
            // would pull a group's vectors together. A merged root's
            // vectors span its group's eigenspace but are not eigenvectors
            // one by one, so the functional of each is no root: it keeps
            // the state matrix's mean (to about ε‖A‖, which the closed
            // form's accuracy rule charges a slow root as δ/|λ|).
            // A block's roots are R's diagonal, and its columns Schur
            // vectors, not eigenvectors: neither is refined, and the
            // roots' bound is the block's (`StateBlock::root_error`).
            if let Some(block) = eigen.block_of(slot) {
                let error = block.root_error() + f64::EPSILON * lambda.norm();
                eigen.errors.push(error);
                continue;
            }
            let refine = refine && !eigen.merged[slot];
            let (lambda, vector, error) = if refine {
                self.refined(lambda, vector, real, !eigen.clustered[slot])
            } else {
                let error = self.error_bound(lambda, &vector);
                (lambda, vector, error)
            };
            eigen.errors.push(error);
            if refine {
                eigen.kept[slot].0 = lambda;
                let state = self.state_vector(lambda, &vector);
                if !real {
                    eigen.columns[column + 1] = state.iter().map(|z| z.conj()).collect();
                }
                eigen.columns[column] = state;
            }
        }
        Ok(eigen)
    }

    /// The unit state vector `(u, λ u/ω_ref)`.
    fn state_vector(&self, lambda: c64, vector: &[c64]) -> Vec<c64> {
        let mut state: Vec<c64> =
            vector.iter().copied().chain(vector.iter().map(|&u| u * lambda / self.reference)).collect();
        let length = state.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        state.iter_mut().for_each(|z| *z /= length);
        state
    }

    /// The root after a Rayleigh-functional step, and (when `iterate`)
    /// inverse iteration while that narrows its bound; the best pair seen
    /// and its bound.
    fn refined(&self, lambda: c64, vector: Vec<c64>, real: bool, iterate: bool) -> (c64, Vec<c64>, f64) {
        let newton = |lambda: c64, vector: &[c64]| {
            let (value, slope) = self.functional(lambda, vector);
            let step = value / slope;
            let next = if step.re.is_finite() && step.im.is_finite() { lambda - step } else { lambda };
            if real { c64::new(next.re, 0.0) } else { next }
        };
        let mut best_lambda = newton(lambda, &vector);
        let mut best_error = self.error_bound(best_lambda, &vector);
        let mut best_vector = vector;
        for _ in 0..if iterate { REFINE_STEPS } else { 0 } {
            if best_error <= REFINE_ABOVE * f64::EPSILON * best_lambda.norm() {
                break;
            }
            let Some(next_vector) = self.inverse_iteration(best_lambda, &best_vector, real) else { break };
            let next_lambda = newton(best_lambda, &next_vector);
            let next_error = self.error_bound(next_lambda, &next_vector);
            // (Bounds are never NaN: `error_bound` makes one infinite.)
            if next_error >= 0.5 * best_error {
                if next_error < best_error {
                    (best_lambda, best_vector, best_error) = (next_lambda, next_vector, next_error);
                }
                break;
            }
            (best_lambda, best_vector, best_error) = (next_lambda, next_vector, next_error);
        }
        (best_lambda, best_vector, best_error)
    }

    /// `(uᵀQ(λ)u, uᵀQ′(λ)u)`.
    fn functional(&self, lambda: c64, vector: &[c64]) -> (c64, c64) {
        let m = self.len();
        let zero = c64::new(0.0, 0.0);
        let (mut squares, mut stiffness, mut damping) = (zero, zero, zero);
        for i in 0..m {
            squares += vector[i] * vector[i];
            stiffness += vector[i] * vector[i] * (self.omega[i] * self.omega[i]);
            for j in 0..m {
                damping += vector[i] * vector[j] * self.damping[(i, j)];
            }
        }
        (lambda * lambda * squares + lambda * damping + stiffness, lambda * squares * 2.0 + damping)
    }

    /// One step of inverse iteration: `Q(λ) x = Q′(λ) u`, x scaled to unit
    /// length (and made real for a real root); `None` where the solve
    /// breaks down (λ exact to the last bit: Q(λ) singular).
    fn inverse_iteration(&self, lambda: c64, vector: &[c64], real: bool) -> Option<Vec<c64>> {
        let m = self.len();
        let quadratic = Mat::from_fn(m, m, |i, j| {
            let diagonal =
                if i == j { lambda * lambda + self.omega[i] * self.omega[i] } else { c64::new(0.0, 0.0) };
            diagonal + lambda * self.damping[(i, j)]
        });
        let right = Mat::from_fn(m, 1, |i, _| {
            (0..m).fold(vector[i] * lambda * 2.0, |sum, j| sum + vector[j] * self.damping[(i, j)])
        });
        let solution = faer::linalg::solvers::Solve::solve(&quadratic.partial_piv_lu(), &right);
        let mut next: Vec<c64> = (0..m).map(|i| solution[(i, 0)]).collect();
        if real {
            next.iter_mut().for_each(|z| *z = c64::new(z.re, 0.0));
        }
        let length = next.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if !(length.is_finite() && length > 0.0) {
            return None;
        }
        next.iter_mut().for_each(|z| *z /= length);
        Some(next)
    }

    /// The first-order bound on |λ − λ*| (module docs).
    fn error_bound(&self, lambda: c64, vector: &[c64]) -> f64 {
        let m = self.len();
        let gamma = (m + 4) as f64 * f64::EPSILON;
        let size = lambda.norm();
        let (mut residual, mut length, mut coefficients) = (0.0, 0.0, 0.0);
        // |v_j| once each, not once per entry of the damping matrix (a
        // hypot each: most of the bound's cost).
        let norms: Vec<f64> = vector.iter().map(|v| v.norm()).collect();
        for i in 0..m {
            let square = self.omega[i] * self.omega[i];
            let mut row = vector[i] * (lambda * lambda + square);
            let mut magnitude = norms[i] * (size * size + square);
            for j in 0..m {
                let term = vector[j] * lambda * self.damping[(i, j)];
                row += term;
                magnitude += term.norm();
                coefficients += size * self.damping_errors[(i, j)] * norms[i] * norms[j];
            }
            let widened = row.norm() + gamma * magnitude;
            residual += widened * widened;
            length += vector[i].norm_sqr();
            coefficients += self.omega_squared_errors[i] * vector[i].norm_sqr();
        }
        let (_, slope) = self.functional(lambda, vector);
        let bound = (residual.sqrt() * length.sqrt() + coefficients) / slope.norm() + f64::EPSILON * size;
        if bound.is_nan() { f64::INFINITY } else { bound }
    }
}
