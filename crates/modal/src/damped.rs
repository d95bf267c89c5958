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
    /// Per kept root: whether it is one of a group of close roots separated
    /// by Rayleigh–Ritz on their invariant subspace (its vector is not
    /// refined alone: inverse iteration would pull the group's vectors
    /// together).
    pub clustered: Vec<bool>,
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
/// group, judged by Rayleigh–Ritz on its invariant subspace: a `T` scalar
/// to rounding is one repeated root, its eigenspace orthonormal; a `T`
/// with well-conditioned eigenvectors (κ₂ ≤ 10⁴) gives distinct roots,
/// exactly, however close ([`StateEigen::clustered`]). Otherwise the
/// roots' own null vectors where those are well conditioned as a set, and
/// only a nearly defective group is merged: one root, the mean, whose
/// eigenspace is the p smallest singular vectors of `A − λ̄ I`. A merged
/// group's spread is reported ([`StateEigen::merged_spread`]). Every pair is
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
        clustered: Vec::new(),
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
        let own_vectors = || -> Result<Vec<(c64, Vec<c64>)>, ModalError> {
            members
                .iter()
                .map(|&m| Ok((upper[m].0, null_space(state, upper[m].0, 1, real)?.remove(0))))
                .collect()
        };
        let mut merging = false;
        let mut clustered = false;
        let pairs = if members.len() == 1 {
            own_vectors()?
        } else {
            // A group is judged on its invariant subspace, which is well
            // determined however close its roots are: the p smallest
            // singular vectors of A − λ̄I, sharpened, and Rayleigh–Ritz
            // on it. Deciding by the roots' own null vectors first let a
            // repeated root (the wagon's two bogies pitching, split by
            // 10⁻¹³) keep two vectors that rounding chose (κ 12.8 instead
            // of 2.9); merging close roots by a gap put their spread times
            // t into every phase (three bodies 6·10⁻¹² apart in mass:
            // 2.5·10⁻⁹ of the peak over 2 s).
            match ritz_pairs(state, mean, members.len(), real, norm)? {
                // Distinct roots, exactly.
                Ritz::Separated(ritz) if accepted(&ritz) => {
                    clustered = true;
                    ritz
                }
                // A repeated root (T scalar to rounding): one root, its
                // eigenspace orthonormal, so the basis stays as well
                // conditioned as the problem.
                Ritz::Repeated { pairs, spread: rounding } => {
                    merging = true;
                    decomposition.merged_spread = decomposition.merged_spread.max(rounding);
                    pairs
                }
                // Ritz vectors ill conditioned: the roots' own null
                // vectors where those are (close distinct roots), else a
                // nearly defective group: one root at the mean, its
                // eigenspace whole, the spread stated (each vector checked
                // below like any other).
                _ => {
                    let own = own_vectors()?;
                    if accepted(&own)
                        && set_condition(own.iter().map(|(_, column)| column))? <= DISTINCT_CONDITION
                    {
                        own
                    } else {
                        merging = true;
                        decomposition.merged_spread = decomposition.merged_spread.max(spread);
                        merged()?
                    }
                }
            }
        };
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
            decomposition.clustered.push(clustered);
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
                make_real(&mut column);
            }
            let length = column.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            column.iter_mut().for_each(|z| *z /= length);
            column
        })
        .collect())
}

/// What Rayleigh–Ritz makes of a close group ([`ritz_pairs`]).
enum Ritz {
    /// Distinct roots, each with its Ritz vector.
    Separated(Vec<(c64, Vec<c64>)>),
    /// One repeated root: `T` is scalar to rounding. The mean of the Ritz
    /// values with the subspace's orthonormal columns, and how far `T` is
    /// from scalar (‖T − μ̄I‖_F, which bounds every e^{λτ}'s drift rate).
    Repeated { pairs: Vec<(c64, Vec<c64>)>, spread: f64 },
    /// Ill-conditioned Ritz vectors (a nearly defective group), or Ritz
    /// values of a real group that are not real.
    Defective,
}

/// `T` within this many roundings of ‖A‖ per row of the state of a scalar
/// matrix is one repeated root: forming `QᴴAQ` alone rounds by about
/// size·ε‖A‖.
const SCALAR_ROUNDING: f64 = 64.0;

/// Rayleigh–Ritz on the invariant subspace of a group of `count` roots
/// around `mean`: the subspace from the smallest singular vectors of
/// `A − λ̄ I`, sharpened by two steps of subspace inverse iteration (each
/// shrinks what it holds of the other roots' vectors by the group's spread
/// over their distance), then `T = Qᴴ A Q` (count × count): scalar to
/// rounding (a repeated root), or diagonalised where its eigenvectors are
/// well conditioned (κ₂ ≤ [`DISTINCT_CONDITION`]). `norm` is ‖A‖₂.
fn ritz_pairs(state: &Mat<f64>, mean: c64, count: usize, real: bool, norm: f64) -> Result<Ritz, ModalError> {
    let size = state.nrows();
    let mut basis = if real {
        // A real group's subspace from the real SVD: taking each complex
        // singular vector's phase out one by one need not keep a cluster
        // of nearly equal singular values' span.
        let shifted = Mat::from_fn(size, size, |i, j| state[(i, j)] - if i == j { mean.re } else { 0.0 });
        let svd = shifted.svd().map_err(|_| ModalError::NoConvergence { what: "null space of A − λI" })?;
        Mat::from_fn(size, count, |i, j| c64::new(svd.V()[(i, size - count + j)], 0.0))
    } else {
        let start = null_space(state, mean, count, real)?;
        Mat::from_fn(size, count, |i, j| start[j][i])
    };
    let shifted = Mat::from_fn(size, size, |i, j| {
        c64::new(state[(i, j)], 0.0) - if i == j { mean } else { c64::new(0.0, 0.0) }
    });
    let factor = shifted.partial_piv_lu();
    for _ in 0..2 {
        let next = faer::linalg::solvers::Solve::solve(&factor, &basis);
        // A shift exact to the last bit makes the solve overflow: the
        // subspace is then as good as it gets.
        if !next.as_ref().is_all_finite() {
            break;
        }
        let next = if real { Mat::from_fn(size, count, |i, j| c64::new(next[(i, j)].re, 0.0)) } else { next };
        basis = next.qr().compute_thin_Q();
    }
    let image = Mat::from_fn(size, count, |i, j| {
        (0..size).fold(c64::new(0.0, 0.0), |sum, k| sum + basis[(k, j)] * state[(i, k)])
    });
    let projected = basis.adjoint() * &image;
    let trace = (0..count).fold(c64::new(0.0, 0.0), |sum, i| sum + projected[(i, i)]);
    let centre = trace / count as f64;
    let centre = if real { c64::new(centre.re, 0.0) } else { centre };
    let off_scalar = (0..count)
        .flat_map(|i| (0..count).map(move |j| (i, j)))
        .map(|(i, j)| (projected[(i, j)] - if i == j { centre } else { c64::new(0.0, 0.0) }).norm_sqr())
        .sum::<f64>()
        .sqrt();
    let column = |j: usize| -> Vec<c64> { (0..size).map(|i| basis[(i, j)]).collect() };
    if off_scalar <= SCALAR_ROUNDING * size as f64 * f64::EPSILON * norm {
        let pairs = (0..count).map(|j| (centre, column(j))).collect();
        return Ok(Ritz::Repeated { pairs, spread: off_scalar });
    }
    let eigen =
        projected.eigen().map_err(|_| ModalError::NoConvergence { what: "Ritz values of a close group" })?;
    let mut pairs = Vec::with_capacity(count);
    for slot in 0..count {
        let mut lambda = eigen.S()[slot];
        if real {
            if lambda.im.abs() > REAL_TOLERANCE * lambda.norm() {
                return Ok(Ritz::Defective);
            }
            lambda = c64::new(lambda.re, 0.0);
        }
        let mut column: Vec<c64> = (0..size)
            .map(|i| (0..count).fold(c64::new(0.0, 0.0), |sum, k| sum + basis[(i, k)] * eigen.U()[(k, slot)]))
            .collect();
        if real {
            make_real(&mut column);
        }
        let length = column.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        column.iter_mut().for_each(|z| *z /= length);
        pairs.push((lambda, column));
    }
    let condition = set_condition(pairs.iter().map(|(_, column)| column))?;
    Ok(if condition <= DISTINCT_CONDITION { Ritz::Separated(pairs) } else { Ritz::Defective })
}

/// Removes the phase of a real vector's largest entry, keeping the real
/// parts.
fn make_real(column: &mut [c64]) {
    let peak = column
        .iter()
        .copied()
        .fold(c64::new(0.0, 0.0), |best, z| if z.norm() > best.norm() { z } else { best });
    if peak.norm() > 0.0 {
        let phase = peak.conj() / peak.norm();
        column.iter_mut().for_each(|z| *z = c64::new((*z * phase).re, 0.0));
    }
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
