//! First-order modal coordinates: every model, damped or not, becomes a set
//! of uncoupled scalar equations `z_k' = λ_k z_k + g_k(t)` with
//! `g = U h + U' h'` piecewise linear, and the physical response
//! `q = Re Σ_k w_k v_k z_k`.
//!
//! - Undamped: from the real mass-normalised modes (`K φ = ω² M φ`), each
//!   mode's coordinate η and its rate combine into one complex coordinate
//!   `z = η + i η'/ω`, which obeys `z' = −iω z + i f/ω` with `f = φᵀ Ke h`;
//!   so λ = −iω, `U = i Φᵀ Ke / ω`, weight 1, and η = Re z.
//! - Damped (any damping matrix): the complex modes of the first-order
//!   form in mass-normalised coordinates `y = Lᵀ q` (M = L Lᵀ), the
//!   velocity scaled by a reference frequency ω_ref so that displacement
//!   and velocity parts weigh alike: `s = (y, y'/ω_ref)`, `s' = A s + …`,
//!   `A W = W Λ`, `z = W⁻¹ s`. A complex pair is kept once with weight 2
//!   (its partner is the conjugate); a real root has weight 1.
//!
//! In both, `U' h'` is what a damper passes from the rail's rate, and a
//! jump Δh of the rail height moves z by `U' Δh` (the impulse rule: the
//! velocity jumps by `M⁻¹ Be Δh`).

use faer::linalg::solvers::{DenseSolveCore, Llt};
use faer::{Mat, Side, c64};
use railmodal_assembly::System;
use railmodal_modal::{Modes, undamped_modes};

use crate::error::DuhamelError;

/// The largest condition number of the damped eigenvector matrix accepted:
/// the modal expansion is then accurate to about κ·ε ≈ 2·10⁻⁸ relative,
/// still well inside what `verify` checks (10⁻⁷ of a channel's peak).
pub const CONDITION_LIMIT: f64 = 1e8;

/// ω² below this many `n·ε·ω²_max` is a zero frequency: a backward-stable
/// eigen solver returns an exact rigid-body mode at about `n·ε·ω²_max`.
const ZERO_FACTOR: f64 = 1e3;

/// Imaginary parts below this fraction of |λ| are rounding: the root is
/// real (the same rule as `railmodal-modal`'s damped modes).
const REAL_TOLERANCE: f64 = 1e-10;

/// Which route the basis came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BasisKind {
    /// Real mass-normalised modes of an undamped model.
    Undamped,
    /// Complex state-space modes of a damped model.
    Damped,
}

/// The modal form of a system's equations of motion.
#[derive(Clone, Debug)]
pub struct ModalBasis {
    /// Which route.
    pub kind: BasisKind,
    /// λ_k, 1/s.
    pub eigenvalues: Vec<c64>,
    /// w_k: 2 for a complex pair kept once, 1 otherwise.
    pub weights: Vec<f64>,
    /// v_k, one column per mode (n × m): `q = Re Σ w_k v_k z_k`.
    pub shapes: Mat<c64>,
    /// U (m × r): the rail heights' part of g.
    pub input: Mat<c64>,
    /// U' (m × r): the rail rates' part of g, and the jump of z per unit
    /// jump of a rail height.
    pub input_rate: Mat<c64>,
    /// M⁻¹ Ke (n × r): the rail heights' direct part of q''.
    pub mass_input: Mat<f64>,
    /// M⁻¹ Be (n × r): the rail rates' direct part of q''.
    pub mass_input_rate: Mat<f64>,
    /// κ₂ of the eigenvector matrix in the scaled state (1 for the
    /// undamped route, whose modes are M-orthonormal): the expansion loses
    /// about log₁₀ κ digits.
    pub condition: f64,
}

impl ModalBasis {
    /// The basis of `system`: the undamped route when it has no dampers,
    /// the damped route otherwise.
    pub fn new(system: &System) -> Result<Self, DuhamelError> {
        let modes = undamped_modes(system)?;
        check_frequencies(&modes)?;
        let factor =
            system.mass.llt(Side::Lower).map_err(|_| railmodal_modal::ModalError::MassNotPositiveDefinite)?;
        if system.is_damped() {
            damped(system, &modes, &factor)
        } else {
            Ok(undamped(system, &modes, &factor))
        }
    }

    /// The number of modal coordinates m.
    pub fn len(&self) -> usize {
        self.eigenvalues.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.eigenvalues.is_empty()
    }

    /// The number of DOFs n.
    pub fn dofs(&self) -> usize {
        self.shapes.nrows()
    }

    /// The number of rail inputs r.
    pub fn inputs(&self) -> usize {
        self.input.ncols()
    }

    /// The modal state of the vehicle at rest in static equilibrium on the
    /// rail heights `h`: `z = −Λ⁻¹ U h` (the fixed point of
    /// `z' = Λ z + U h`, which is `q = K⁻¹ Ke h`, `q' = 0`).
    pub fn rest(&self, heights: &[f64]) -> Vec<c64> {
        (0..self.len()).map(|k| -self.project(&self.input, k, heights) / self.eigenvalues[k]).collect()
    }

    /// Row k of `matrix` (m × r) times the real vector `values`.
    pub(crate) fn project(&self, matrix: &Mat<c64>, k: usize, values: &[f64]) -> c64 {
        values.iter().enumerate().fold(c64::new(0.0, 0.0), |sum, (r, &value)| sum + matrix[(k, r)] * value)
    }
}

fn check_frequencies(modes: &Modes) -> Result<(), DuhamelError> {
    let n = modes.len();
    let largest = modes.omega_squared.iter().fold(0.0f64, |m, &v| m.max(v));
    let floor = ZERO_FACTOR * n as f64 * f64::EPSILON * largest;
    match modes.omega_squared.iter().position(|&value| value <= floor) {
        Some(mode) => Err(DuhamelError::ZeroFrequency {
            mode: mode + 1,
            omega_squared: modes.omega_squared[mode],
            largest,
        }),
        None => Ok(()),
    }
}

fn mass_inverse_times(factor: &Llt<f64>, matrix: &Mat<f64>) -> Mat<f64> {
    faer::linalg::solvers::Solve::solve(factor, matrix)
}

fn undamped(system: &System, modes: &Modes, factor: &Llt<f64>) -> ModalBasis {
    let n = system.len();
    let r = system.inputs.len();
    let modal_input = modes.shapes.transpose() * &system.input_stiffness; // Φᵀ Ke
    let modal_rate = modes.shapes.transpose() * &system.input_damping; // Φᵀ Be (0 here)
    let scaled =
        |matrix: &Mat<f64>| Mat::from_fn(n, r, |k, j| c64::new(0.0, matrix[(k, j)] / modes.omega[k]));
    ModalBasis {
        kind: BasisKind::Undamped,
        eigenvalues: modes.omega.iter().map(|&omega| c64::new(0.0, -omega)).collect(),
        weights: vec![1.0; n],
        shapes: Mat::from_fn(n, n, |i, k| c64::new(modes.shapes[(i, k)], 0.0)),
        input: scaled(&modal_input),
        input_rate: scaled(&modal_rate),
        mass_input: mass_inverse_times(factor, &system.input_stiffness),
        mass_input_rate: mass_inverse_times(factor, &system.input_damping),
        condition: 1.0,
    }
}

fn damped(system: &System, modes: &Modes, factor: &Llt<f64>) -> Result<ModalBasis, DuhamelError> {
    let n = system.len();
    let r = system.inputs.len();
    let lower = factor.L().to_owned();
    // L⁻¹ X L⁻ᵀ for symmetric X, and L⁻¹ X.
    let left = |matrix: &Mat<f64>| {
        let mut result = matrix.clone();
        lower.solve_lower_triangular_in_place(&mut result);
        result
    };
    let congruent = |matrix: &Mat<f64>| {
        let once = left(matrix);
        left(&once.transpose().to_owned())
    };
    let stiffness = congruent(&system.stiffness);
    let damping = congruent(&system.damping);
    let omega_min = modes.omega[0];
    let omega_max = modes.omega[n - 1];
    let reference = (omega_min * omega_max).sqrt();

    let state = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => {
            if j - n == i {
                reference
            } else {
                0.0
            }
        }
        (false, true) => -stiffness[(i - n, j)] / reference,
        (false, false) => -damping[(i - n, j - n)],
    });
    let eigen = state
        .eigen()
        .map_err(|_| DuhamelError::NoConvergence { what: "damped state matrix's eigen decomposition" })?;
    let values: Vec<c64> = (0..2 * n).map(|i| eigen.S()[i]).collect();
    let (kept, columns, kept_columns) = eigenvectors(&state, &values)?;
    if columns.len() != 2 * n {
        return Err(DuhamelError::NoConvergence {
            what: "damped state matrix's eigen decomposition (unpaired roots)",
        });
    }
    let full = Mat::from_fn(2 * n, 2 * n, |i, j| columns[j][i]);
    let singular = full
        .singular_values()
        .map_err(|_| DuhamelError::NoConvergence { what: "singular values of the eigenvector matrix" })?;
    let condition = singular[0] / singular[2 * n - 1];
    if condition.is_nan() || condition > CONDITION_LIMIT {
        return Err(DuhamelError::Defective {
            condition,
            limit: CONDITION_LIMIT,
            digits: condition.log10(),
            detail: closest_pair(&kept),
        });
    }
    let inverse = full.partial_piv_lu().inverse();

    // g = W⁻¹ (0; L⁻¹ Ke h / ω_ref + L⁻¹ Be h' / ω_ref).
    let forcing = |matrix: &Mat<f64>| {
        let reduced = left(matrix);
        Mat::from_fn(kept.len(), r, |k, j| {
            let row = kept_columns[k];
            (0..n).fold(c64::new(0.0, 0.0), |sum, i| {
                sum + inverse[(row, n + i)] * (reduced[(i, j)] / reference)
            })
        })
    };
    // q = L⁻ᵀ y, y = the top half of s.
    let top = Mat::from_fn(n, kept.len(), |i, k| columns[kept_columns[k]][i]);
    let mut shapes_re = Mat::from_fn(n, kept.len(), |i, k| top[(i, k)].re);
    let mut shapes_im = Mat::from_fn(n, kept.len(), |i, k| top[(i, k)].im);
    lower.transpose().solve_upper_triangular_in_place(&mut shapes_re);
    lower.transpose().solve_upper_triangular_in_place(&mut shapes_im);
    Ok(ModalBasis {
        kind: BasisKind::Damped,
        eigenvalues: kept.iter().map(|&(lambda, _)| lambda).collect(),
        weights: kept.iter().map(|&(_, weight)| weight).collect(),
        shapes: Mat::from_fn(n, kept.len(), |i, k| c64::new(shapes_re[(i, k)], shapes_im[(i, k)])),
        input: forcing(&system.input_stiffness),
        input_rate: forcing(&system.input_damping),
        mass_input: mass_inverse_times(factor, &system.input_stiffness),
        mass_input_rate: mass_inverse_times(factor, &system.input_damping),
        condition,
    })
}

/// Eigenvalues closer than this fraction of the largest |λ| are one
/// (repeated) eigenvalue: faer separates an exactly double root by about
/// 10⁻¹³ relative.
const CLUSTER: f64 = 1e-8;

/// A computed eigenpair is accepted when `‖A w − λ w‖ ≤ RESIDUAL·‖A‖_F` for
/// unit w (a backward-stable solve gives about n·ε).
const RESIDUAL: f64 = 1e-10;

/// The kept modes (λ with Im λ ≥ 0, and weight), the full eigenvector
/// matrix's columns, and where each kept mode's column is.
type Eigenvectors = (Vec<(c64, f64)>, Vec<Vec<c64>>, Vec<usize>);

/// The eigenvectors of the state matrix for faer's eigenvalues: a pair's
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
fn eigenvectors(state: &Mat<f64>, values: &[c64]) -> Result<Eigenvectors, DuhamelError> {
    let size = state.nrows();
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
        let svd =
            shifted.svd().map_err(|_| DuhamelError::NoConvergence { what: "null space of A − λI" })?;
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
                return Err(DuhamelError::Defective {
                    condition: f64::INFINITY,
                    limit: CONDITION_LIMIT,
                    digits: 16.0,
                    detail: format!(
                        "; λ = {:.6e}{:+.6e}i, {} times a root, has fewer independent eigenvectors \
                         (residual {:.1e} of ‖A‖)",
                        mean.re,
                        mean.im,
                        members.len(),
                        residual / norm
                    ),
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
    Ok((kept, columns, kept_columns))
}

/// The two kept eigenvalues closest to each other, for the error message.
fn closest_pair(kept: &[(c64, f64)]) -> String {
    // Every eigenvalue of the state matrix: a pair's partner is its conjugate.
    let all: Vec<c64> = kept
        .iter()
        .flat_map(|&(lambda, weight)| if weight == 2.0 { vec![lambda, lambda.conj()] } else { vec![lambda] })
        .collect();
    let mut best: Option<(f64, c64, c64)> = None;
    for (i, &a) in all.iter().enumerate() {
        for &b in &all[i + 1..] {
            let distance = (a - b).norm() / a.norm().max(b.norm());
            if best.is_none_or(|(d, _, _)| distance < d) {
                best = Some((distance, a, b));
            }
        }
    }
    match best {
        Some((_, a, b)) => format!(
            "; closest eigenvalues λ = {:.6e}{:+.6e}i and {:.6e}{:+.6e}i (damping ratios {:.6}, {:.6})",
            a.re,
            a.im,
            b.re,
            b.im,
            -a.re / a.norm(),
            -b.re / b.norm()
        ),
        None => String::new(),
    }
}
