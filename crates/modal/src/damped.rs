//! Damped modes of `M q'' + B q' + K q = 0` for any damping matrix, through
//! the first-order form `x' = A x`, `x = (q, q')`,
//! `A = [[0, I], [−M⁻¹K, −M⁻¹B]]`, whose eigenvalues are the roots λ of
//! `det(M λ² + B λ + K) = 0`.

use faer::{Mat, c64};
use railmodal_assembly::System;

use crate::error::ModalError;
use crate::quadratic::ModalQuadratic;

/// One damped mode: a complex-conjugate pair (reported once, Im λ > 0) or
/// a real root (overdamped, or a rigid-body motion).
#[derive(Clone, Debug, PartialEq)]
pub struct DampedMode {
    /// The eigenvalue λ (1/s).
    pub eigenvalue: c64,
    /// Whether λ is real: an overdamped motion, not an oscillation.
    pub real: bool,
    /// Undamped natural frequency |λ|, rad/s.
    pub natural_omega: f64,
    /// Damped frequency Im λ, rad/s (0 for a real root).
    pub damped_omega: f64,
    /// Damping ratio −Re λ / |λ| (1 for a real negative root).
    pub damping_ratio: f64,
    /// The DOF part of the eigenvector, scaled so that its largest-magnitude
    /// component is 1 (real, positive).
    pub shape: Vec<c64>,
    /// An a posteriori bound on the error of λ, 1/s ([`ModalQuadratic`]).
    pub eigenvalue_error: f64,
}

/// Imaginary parts below this fraction of |λ| are rounding: the root is
/// real. The one rule for `modes` and the closed form.
pub const REAL_TOLERANCE: f64 = 1e-10;

/// The damped modes, ascending by natural frequency |λ|, through the one
/// damped route ([`ModalQuadratic`]): the undamped modal coordinates, each
/// root refined on the quadratic and bounded
/// ([`DampedMode::eigenvalue_error`]). Where the damping is classical (the
/// undamped shapes diagonalise it: proportional or Rayleigh damping), each
/// mode's roots come in closed form from its ω and modal damping, with the
/// undamped shape.
pub fn damped_modes(system: &System) -> Result<Vec<DampedMode>, ModalError> {
    let modes = crate::undamped_modes(system)?;
    let n = modes.len();
    let quadratic = ModalQuadratic::new(&modes, &system.stiffness, &system.mass, &system.damping, 0);
    let eigen = quadratic.eigen()?;
    let mut damped = Vec::with_capacity(eigen.kept.len());
    for (slot, (&(lambda, weight), &column)) in eigen.kept.iter().zip(&eigen.kept_columns).enumerate() {
        let real = weight == 1.0;
        let magnitude = lambda.norm();
        // q = Φ u, u the modal part of the state vector.
        let modal = &eigen.columns[column][..n];
        let mut shape: Vec<c64> = (0..n)
            .map(|i| (0..n).fold(c64::new(0.0, 0.0), |sum, k| sum + modal[k] * modes.shapes[(i, k)]))
            .collect();
        let peak_index = (0..n)
            .fold(0, |best, i| if shape[i].norm() > shape[best].norm() * (1.0 + 1e-9) { i } else { best });
        let peak = shape[peak_index];
        if peak.norm() > 0.0 {
            shape.iter_mut().for_each(|z| *z /= peak);
        }
        damped.push(DampedMode {
            eigenvalue: lambda,
            real,
            natural_omega: magnitude,
            damped_omega: if real { 0.0 } else { lambda.im },
            damping_ratio: if magnitude > 0.0 { -lambda.re / magnitude } else { 0.0 },
            shape,
            eigenvalue_error: eigen.errors[slot],
        });
    }
    damped.sort_by(|a, b| {
        a.natural_omega.total_cmp(&b.natural_omega).then(a.eigenvalue.re.total_cmp(&b.eigenvalue.re))
    });
    Ok(damped)
}

/// Roots closer than this fraction of the largest |λ| are examined
/// together: they may share an eigenspace (a repeated root, which faer
/// separates by about 10⁻¹³ relative) or be distinct but close (the slow
/// roots of an overdamped plate, 10⁻⁷ apart).
const NEAR: f64 = 1e-6;

/// Close roots this near each other (relative to their own |λ|) are one
/// repeated root that the solver's rounding split: faer returns an exact
/// double root about 10⁻¹³ apart. They are merged first, their eigenspace
/// taken whole (orthonormal, so the basis stays as well conditioned as
/// the problem); the spread they are merged across is stated.
const ROUNDING_SPREAD: f64 = 1e-11;

/// Close roots keep their own eigenvalues and eigenvectors when those
/// vectors are this well conditioned as a set (κ₂ of the unit columns):
/// they are then distinct eigenvectors, and merging the roots would put an
/// error of their spread times t into every phase. Above it the vectors
/// are not determined one by one (a repeated root's eigenspace), and the
/// group's eigenspace is taken whole at the mean root.
const DISTINCT_CONDITION: f64 = 1e4;

/// A computed eigenpair is accepted when `‖A w − λ w‖ ≤ RESIDUAL·‖A‖_F` for
/// unit w (a backward-stable solve gives about n·ε).
const RESIDUAL: f64 = 1e-10;

/// The eigen decomposition of a real matrix as the damped routes use it.
#[derive(Clone, Debug, PartialEq)]
pub struct StateEigen {
    /// The kept eigenvalues (Im λ ≥ 0; a real root's rounding dropped) and
    /// their weights: 2 for a complex pair kept once, 1 for a real root.
    pub kept: Vec<(c64, f64)>,
    /// Every eigenvector, unit length: a pair's partner is the exact
    /// conjugate, a real root's vector is real.
    pub columns: Vec<Vec<c64>>,
    /// Where each kept eigenvalue's column is.
    pub kept_columns: Vec<usize>,
    /// The largest distance of a computed root from the mean it was merged
    /// into (0 when no roots were merged): every phase e^{λt} of a merged
    /// root may be off by this times t.
    pub merged_spread: f64,
    /// Per kept root: whether it is a merged repeated root (its eigenspace
    /// taken whole at the group's mean).
    pub merged: Vec<bool>,
    /// Per kept root: an a posteriori bound on |λ − λ*|, 1/s, filled by
    /// [`crate::ModalQuadratic::eigen`] (empty from the bare solvers).
    pub errors: Vec<f64>,
}

/// The eigenvalues and checked eigenvectors of a real (state) matrix: a pair's
/// partner as the exact conjugate, a real root's vector real, unit length.
///
/// faer's eigenvalues are used, but not its eigenvectors: for a repeated
/// complex pair (the wagon's two identical bogies pitching, in every load
/// variant) its
/// back-substitution can return a vector that is not an eigenvector at all
/// (residual 0.3 ‖A‖ on the damped wagon). Instead each eigenvector is the
/// null vector of `A − λ I` from an SVD (its smallest singular vector).
/// Roots within 10⁻⁶ of the largest |λ| of each other are examined as a
/// group. Copies of one repeated root, split by rounding (within 10⁻¹¹ of
/// their own size),
/// are merged: one root, the mean, whose eigenspace is the p smallest
/// singular vectors of `A − λ̄ I`. Any other group keeps each root with its
/// own null vector when those are well conditioned as a set (κ₂ ≤ 10⁴):
/// close but distinct roots stay distinct, exactly. A group whose own
/// vectors are not determined is merged after all. The spread of every
/// merged group is reported ([`StateEigen::merged_spread`]). Every pair is
/// checked by its residual; a group whose eigenspace is too small (a
/// defective eigenvalue) is refused.
pub(crate) fn state_eigen(state: &Mat<f64>) -> Result<StateEigen, ModalError> {
    let size = state.nrows();
    let eigen = state.eigen().map_err(|_| ModalError::NoConvergence { what: "state matrix" })?;
    let values: Vec<c64> = (0..size).map(|i| eigen.S()[i]).collect();
    let scale = values.iter().map(|v| v.norm()).fold(1.0, f64::max);
    let norm = state.norm_l2();
    // The roots with Im ≥ 0 (a real root has its imaginary rounding dropped).
    let upper: Vec<(c64, bool)> = values
        .iter()
        .filter_map(|&lambda| {
            if lambda.im.abs() <= REAL_TOLERANCE * lambda.norm() {
                Some((c64::new(lambda.re, 0.0), true))
            } else {
                (lambda.im > 0.0).then_some((lambda, false))
            }
        })
        .collect();
    let mut assigned = vec![false; upper.len()];
    let mut decomposition = StateEigen {
        kept: Vec::new(),
        columns: Vec::new(),
        kept_columns: Vec::new(),
        merged_spread: 0.0,
        merged: Vec::new(),
        errors: Vec::new(),
    };
    for first in 0..upper.len() {
        if assigned[first] {
            continue;
        }
        let real = upper[first].1;
        // The group: every unassigned root of the same kind within NEAR of
        // one already in it.
        let mut members = vec![first];
        assigned[first] = true;
        let mut grown = true;
        while grown {
            grown = false;
            for other in first + 1..upper.len() {
                if !assigned[other]
                    && upper[other].1 == real
                    && members.iter().any(|&m| (upper[other].0 - upper[m].0).norm() <= NEAR * scale)
                {
                    members.push(other);
                    assigned[other] = true;
                    grown = true;
                }
            }
        }
        let mean = members.iter().fold(c64::new(0.0, 0.0), |sum, &m| sum + upper[m].0) / members.len() as f64;
        let spread = members.iter().map(|&m| (upper[m].0 - mean).norm()).fold(0.0, f64::max);
        let accepted = |pairs: &[(c64, Vec<c64>)]| {
            pairs.iter().all(|(lambda, column)| residual(state, column, *lambda) <= RESIDUAL * norm)
        };
        let merged = || -> Result<Vec<(c64, Vec<c64>)>, ModalError> {
            Ok(null_space(state, mean, members.len(), real)?
                .into_iter()
                .map(|column| (mean, column))
                .collect())
        };
        // A repeated root as faer returns it (its copies a rounding apart):
        // one root, its eigenspace orthonormal. A rounding of the root's
        // own size, not of the largest root's: two heavily damped bodies
        // 10⁻¹⁰ apart in mass have slow roots 2.8·10⁻⁸ apart, which is
        // 10⁻¹¹ of their fast roots, and merging them put 2·10⁻⁹ of the
        // peak into the response. A repeated small root that faer splits by
        // more (its error is absolute) is merged below when its own vectors
        // are not determined, or kept as two copies that refinement makes
        // one value again.
        let rounding_apart = members.len() > 1 && spread <= ROUNDING_SPREAD * mean.norm();
        let mut pairs = if rounding_apart { merged()? } else { Vec::new() };
        let mut merging = rounding_apart && accepted(&pairs);
        if !merging {
            // Otherwise each root with its own vector, where those are
            // determined: close but distinct roots stay distinct, exactly.
            pairs = members
                .iter()
                .map(|&m| Ok((upper[m].0, null_space(state, upper[m].0, 1, real)?.remove(0))))
                .collect::<Result<_, ModalError>>()?;
            let distinct = members.len() == 1
                || (accepted(&pairs)
                    && set_condition(pairs.iter().map(|(_, column)| column))? <= DISTINCT_CONDITION);
            if !distinct {
                // A repeated root whose copies came out further apart: one
                // root at the mean (checked below like any other).
                pairs = merged()?;
                merging = true;
            }
        }
        if merging {
            decomposition.merged_spread = decomposition.merged_spread.max(spread);
        }
        for (lambda, column) in pairs {
            let residual = residual(state, &column, lambda);
            if residual > RESIDUAL * norm {
                return Err(ModalError::DefectiveEigenvalue {
                    eigenvalue: lambda,
                    multiplicity: members.len(),
                    residual: residual / norm,
                });
            }
            decomposition.kept_columns.push(decomposition.columns.len());
            decomposition.merged.push(merging);
            if real {
                decomposition.kept.push((lambda, 1.0));
                decomposition.columns.push(column);
            } else {
                decomposition.kept.push((lambda, 2.0));
                let conjugate = column.iter().map(|z| z.conj()).collect();
                decomposition.columns.push(column);
                decomposition.columns.push(conjugate);
            }
        }
    }
    if decomposition.columns.len() != size {
        return Err(ModalError::NoConvergence { what: "state matrix (unpaired roots)" });
    }
    Ok(decomposition)
}

/// The `count` smallest right singular vectors of `A − λ I`, unit length;
/// for a real root, made real (the phase of each vector's largest entry
/// removed).
fn null_space(state: &Mat<f64>, lambda: c64, count: usize, real: bool) -> Result<Vec<Vec<c64>>, ModalError> {
    let size = state.nrows();
    let shifted = Mat::from_fn(size, size, |i, j| {
        c64::new(state[(i, j)], 0.0) - if i == j { lambda } else { c64::new(0.0, 0.0) }
    });
    let svd = shifted.svd().map_err(|_| ModalError::NoConvergence { what: "null space of A − λI" })?;
    let right = svd.V();
    // Singular values come in nonincreasing order: the null space is last.
    Ok((0..count)
        .map(|slot| {
            let index = size - 1 - slot;
            let mut column: Vec<c64> = (0..size).map(|i| right[(i, index)]).collect();
            if real {
                let peak = column
                    .iter()
                    .copied()
                    .fold(c64::new(0.0, 0.0), |best, z| if z.norm() > best.norm() { z } else { best });
                let phase = peak.conj() / peak.norm();
                column.iter_mut().for_each(|z| *z = c64::new((*z * phase).re, 0.0));
            }
            let length = column.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            column.iter_mut().for_each(|z| *z /= length);
            column
        })
        .collect())
}

/// ‖A w − λ w‖.
fn residual(state: &Mat<f64>, column: &[c64], lambda: c64) -> f64 {
    let size = state.nrows();
    (0..size)
        .map(|i| {
            let image = (0..size).fold(c64::new(0.0, 0.0), |sum, j| sum + column[j] * state[(i, j)]);
            (image - column[i] * lambda).norm_sqr()
        })
        .sum::<f64>()
        .sqrt()
}

/// κ₂ of unit columns taken together (∞ where they are dependent).
fn set_condition<'a>(columns: impl Iterator<Item = &'a Vec<c64>>) -> Result<f64, ModalError> {
    let columns: Vec<&Vec<c64>> = columns.collect();
    let matrix = Mat::from_fn(columns[0].len(), columns.len(), |i, j| columns[j][i]);
    let singular = matrix
        .singular_values()
        .map_err(|_| ModalError::NoConvergence { what: "singular values of close eigenvectors" })?;
    let smallest = singular[columns.len() - 1];
    Ok(if smallest > 0.0 { singular[0] / smallest } else { f64::INFINITY })
}
