//! Damped modes of `M q'' + B q' + K q = 0` for any damping matrix, through
//! the first-order form `x' = A x`, `x = (q, q')`,
//! `A = [[0, I], [−M⁻¹K, −M⁻¹B]]`, whose eigenvalues are the roots λ of
//! `det(M λ² + B λ + K) = 0`.

use faer::{Mat, Side, c64};
use railmodal_assembly::System;

use crate::error::ModalError;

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
}

/// Imaginary parts below this fraction of |λ| are rounding: the root is
/// real. The one rule for `modes` and the closed form.
pub const REAL_TOLERANCE: f64 = 1e-10;

/// The damped modes, ascending by natural frequency |λ|.
pub fn damped_modes(system: &System) -> Result<Vec<DampedMode>, ModalError> {
    let n = system.len();
    let factor = system.mass.llt(Side::Lower).map_err(|_| ModalError::MassNotPositiveDefinite)?;
    let solve = |matrix: &Mat<f64>| faer::linalg::solvers::Solve::solve(&factor, matrix);
    let m_k = solve(&system.stiffness);
    let m_b = solve(&system.damping);
    let state = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -m_k[(i - n, j)],
        (false, false) => -m_b[(i - n, j - n)],
    });
    // The checked eigenvectors (the closed form uses the same routine):
    // faer's own can be wrong for a repeated complex pair.
    let eigen = state_eigen(&state)?;
    let mut modes = Vec::new();
    for (&(lambda, weight), &column) in eigen.kept.iter().zip(&eigen.kept_columns) {
        let real = weight == 1.0;
        let magnitude = lambda.norm();
        let mut shape: Vec<c64> = eigen.columns[column][..n].to_vec();
        let peak_index = (0..n)
            .fold(0, |best, i| if shape[i].norm() > shape[best].norm() * (1.0 + 1e-9) { i } else { best });
        let peak = shape[peak_index];
        if peak.norm() > 0.0 {
            shape.iter_mut().for_each(|z| *z /= peak);
        }
        modes.push(DampedMode {
            eigenvalue: lambda,
            real,
            natural_omega: magnitude,
            damped_omega: if real { 0.0 } else { lambda.im },
            damping_ratio: if magnitude > 0.0 { -lambda.re / magnitude } else { 0.0 },
            shape,
        });
    }
    modes.sort_by(|a, b| {
        a.natural_omega.total_cmp(&b.natural_omega).then(a.eigenvalue.re.total_cmp(&b.eigenvalue.re))
    });
    Ok(modes)
}

/// Eigenvalues closer than this fraction of the largest |λ| are one
/// (repeated) eigenvalue: faer separates an exactly double root by about
/// 10⁻¹³ relative.
const CLUSTER: f64 = 1e-8;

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
}

/// The eigenvalues and checked eigenvectors of a real (state) matrix: a pair's
/// partner as the exact conjugate, a real root's vector real, unit length.
///
/// faer's eigenvalues are used, but not its eigenvectors: for a repeated
/// complex pair (the two identical bogies of a symmetric wagon pitching) its
/// back-substitution can return a vector that is not an eigenvector at all
/// (residual 0.3 ‖A‖ on the damped wagon). Instead each cluster of equal
/// eigenvalues gets the null space of `A − λ I` from an SVD (its p smallest
/// singular vectors), which is the eigenspace whatever its multiplicity.
/// Every pair is then checked by its residual, and a cluster whose null
/// space is too small (a defective eigenvalue) is refused.
pub fn state_eigen(state: &Mat<f64>) -> Result<StateEigen, ModalError> {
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
    let mut kept: Vec<(c64, f64)> = Vec::new();
    let mut columns: Vec<Vec<c64>> = Vec::new();
    let mut kept_columns: Vec<usize> = Vec::new();
    for first in 0..upper.len() {
        if assigned[first] {
            continue;
        }
        let (lambda, real) = upper[first];
        let members: Vec<usize> = (first..upper.len())
            .filter(|&other| {
                !assigned[other]
                    && upper[other].1 == real
                    && (upper[other].0 - lambda).norm() <= CLUSTER * scale
            })
            .collect();
        members.iter().for_each(|&member| assigned[member] = true);
        let mean = members.iter().fold(c64::new(0.0, 0.0), |sum, &m| sum + upper[m].0) / members.len() as f64;
        let shifted = Mat::from_fn(size, size, |i, j| {
            c64::new(state[(i, j)], 0.0) - if i == j { mean } else { c64::new(0.0, 0.0) }
        });
        let svd = shifted.svd().map_err(|_| ModalError::NoConvergence { what: "null space of A − λI" })?;
        let right = svd.V();
        for slot in 0..members.len() {
            // Singular values come in nonincreasing order: the null space is last.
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
            let residual = (0..size)
                .map(|i| {
                    let image = (0..size).fold(c64::new(0.0, 0.0), |sum, j| sum + column[j] * state[(i, j)]);
                    (image - column[i] * mean).norm_sqr()
                })
                .sum::<f64>()
                .sqrt();
            if residual > RESIDUAL * norm {
                return Err(ModalError::DefectiveEigenvalue {
                    eigenvalue: mean,
                    multiplicity: members.len(),
                    residual: residual / norm,
                });
            }
            kept_columns.push(columns.len());
            if real {
                kept.push((mean, 1.0));
                columns.push(column);
            } else {
                kept.push((mean, 2.0));
                let conjugate = column.iter().map(|z| z.conj()).collect();
                columns.push(column);
                columns.push(conjugate);
            }
        }
    }
    if columns.len() != size {
        return Err(ModalError::NoConvergence { what: "state matrix (unpaired roots)" });
    }
    Ok(StateEigen { kept, columns, kept_columns })
}
