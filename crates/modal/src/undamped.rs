//! Undamped modes: `K φ = ω² M φ`, reduced to a symmetric standard problem
//! with the Cholesky factor of M (`M = L Lᵀ`, `A = L⁻¹ K L⁻ᵀ`, `φ = L⁻ᵀ u`).

use faer::{Mat, Side};
use railmodal_assembly::System;

use crate::error::ModalError;
use crate::jacobi;

/// Models up to this many DOFs go through the small-matrix Jacobi kernel;
/// larger ones through faer's blocked self-adjoint solver.
const SMALL: usize = jacobi::CAPACITY;

/// The undamped modes of a system, ascending in frequency.
#[derive(Clone, Debug)]
pub struct Modes {
    /// The eigenvalues ω² as computed (rad²/s²), ascending. A rigid-body
    /// mode may come out a rounding error below zero.
    pub omega_squared: Vec<f64>,
    /// ω = √max(ω², 0), rad/s.
    pub omega: Vec<f64>,
    /// Mass-normalised shapes, one column per mode (Φᵀ M Φ = I), each with
    /// its largest-magnitude component positive. Within a repeated
    /// frequency the basis is canonical (see [`undamped_modes`]).
    pub shapes: Mat<f64>,
}

impl Modes {
    /// The number of modes (= DOFs).
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Whether there are no modes.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// The natural frequency of mode `k` (0-based) in Hz.
    pub fn frequency_hz(&self, k: usize) -> f64 {
        self.omega[k] / std::f64::consts::TAU
    }

    /// The shape of mode `k` as a vector.
    pub fn shape(&self, k: usize) -> Vec<f64> {
        (0..self.shapes.nrows()).map(|i| self.shapes[(i, k)]).collect()
    }

    /// A bound on each computed ω²'s distance from an exact eigenvalue of
    /// the pencil `(stiffness, mass)`, from the mode itself rather than the
    /// spectrum alone: the distance from ω² to the shape's Rayleigh
    /// quotient ρ = φᵀKφ/φᵀMφ, plus the residual bound on ρ. With
    /// `r = Kφ − ρMφ` widened by its own rounding (each entry by
    /// (n+2)·ε times the sum of its terms' magnitudes), β = ‖r‖_{M⁻¹}/‖φ‖_M
    /// bounds |ρ − μ| for some eigenvalue μ, and β²/gap does (Kato–Temple)
    /// where ρ is farther than β from every other computed ω². A graded
    /// model's soft mode (a body on 10³ N/m above a wheel on 10¹⁵ N/m) gets
    /// a bound of its own size's rounding, where `n·ε·ω²_max` would call it
    /// unknown; a backward-stable solver's ω² can still be only that good,
    /// and then the bound says so.
    pub fn eigenvalue_bounds(&self, stiffness: &Mat<f64>, mass: &Mat<f64>) -> Vec<f64> {
        let n = self.len();
        let gamma = (n + 2) as f64 * f64::EPSILON;
        let factor = mass.llt(Side::Lower).ok();
        (0..n)
            .map(|k| {
                let shape = self.shapes.col(k);
                // (Row i of matrix · φ, the sum of its terms' magnitudes.)
                let image = |matrix: &Mat<f64>| -> Vec<(f64, f64)> {
                    (0..n)
                        .map(|i| {
                            (0..n).fold((0.0, 0.0), |(sum, size), j| {
                                let term = matrix[(i, j)] * shape[j];
                                (sum + term, size + term.abs())
                            })
                        })
                        .collect()
                };
                let (stiff, mass_image) = (image(stiffness), image(mass));
                let energy: f64 = (0..n).map(|i| shape[i] * stiff[i].0).sum();
                let energy_size: f64 = (0..n).map(|i| (shape[i] * stiff[i].1).abs()).sum();
                let norm_squared: f64 = (0..n).map(|i| shape[i] * mass_image[i].0).sum();
                if norm_squared.is_nan() || norm_squared <= 0.0 {
                    return f64::INFINITY;
                }
                let rho = energy / norm_squared;
                let mut widened: Mat<f64> = Mat::from_fn(n, 1, |i, _| {
                    let residual = stiff[i].0 - rho * mass_image[i].0;
                    residual.abs() + gamma * (stiff[i].1 + rho.abs() * mass_image[i].1)
                });
                let Some(factor) = &factor else { return f64::INFINITY };
                factor.L().solve_lower_triangular_in_place(widened.as_mut());
                let beta = (0..n).map(|i| widened[(i, 0)] * widened[(i, 0)]).sum::<f64>().sqrt()
                    / norm_squared.sqrt()
                    * (1.0 + gamma);
                let gap = (0..n)
                    .filter(|&j| j != k)
                    .map(|j| (rho - self.omega_squared[j]).abs())
                    .fold(f64::INFINITY, f64::min)
                    - beta;
                let residual_bound = if gap > beta { beta.min(beta * beta / gap) } else { beta };
                let rounding_of_rho = gamma * energy_size / norm_squared;
                (self.omega_squared[k] - rho).abs() + residual_bound + rounding_of_rho
            })
            .collect()
    }

    /// How far the computed modes can be trusted, from the spectrum alone.
    pub fn accuracy(&self) -> ModeAccuracy {
        let n = self.len();
        let largest = self.omega_squared.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let floor = railmodal_assembly::eigen_noise_floor(n, largest);
        let omega_relative_error = self
            .omega_squared
            .iter()
            .map(|&w2| 0.5 * n as f64 * f64::EPSILON * largest / w2.abs().max(f64::MIN_POSITIVE))
            .collect();
        let shape_condition = (0..n)
            .map(|k| {
                let gap = (0..n)
                    .filter(|&j| j != k)
                    .map(|j| (self.omega_squared[k] - self.omega_squared[j]).abs())
                    .fold(f64::INFINITY, f64::min);
                if gap <= floor {
                    f64::INFINITY
                } else if gap.is_finite() {
                    largest / gap
                } else {
                    1.0
                }
            })
            .collect();
        ModeAccuracy { omega_relative_error, shape_condition }
    }
}

/// How far computed modes can be trusted: a backward-stable symmetric
/// solver gets each ω² to about `n·ε·ω²_max` absolutely, and a shape to
/// about ε divided by its eigenvalue's relative gap to the nearest other.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeAccuracy {
    /// Per mode: the relative error estimate of ω (half that of ω²).
    pub omega_relative_error: Vec<f64>,
    /// Per mode: ω²_max / min_j |ω²_k − ω²_j| (∞ for a repeated frequency,
    /// whose shapes are a canonical basis of the eigenspace instead).
    pub shape_condition: Vec<f64>,
}

/// The lower Cholesky factor of the mass matrix.
pub(crate) fn mass_factor(system: &System) -> Result<Mat<f64>, ModalError> {
    let factor = system.mass.llt(Side::Lower).map_err(|_| ModalError::MassNotPositiveDefinite)?;
    Ok(factor.L().to_owned())
}

/// `L⁻¹ K L⁻ᵀ`, symmetrised.
pub(crate) fn reduced_stiffness(factor: &Mat<f64>, stiffness: &Mat<f64>) -> Mat<f64> {
    let mut left = stiffness.clone();
    factor.solve_lower_triangular_in_place(&mut left); // L⁻¹ K
    let mut reduced = left.transpose().to_owned(); // K L⁻ᵀ … transposed: (L⁻¹K)ᵀ = K L⁻ᵀ
    factor.solve_lower_triangular_in_place(&mut reduced); // L⁻¹ K L⁻ᵀ
    let n = reduced.nrows();
    Mat::from_fn(n, n, |i, j| 0.5 * (reduced[(i, j)] + reduced[(j, i)]))
}

/// The undamped natural frequencies and mass-normalised mode shapes.
///
/// Up to 16 DOFs: Cholesky `M = L Lᵀ`, `A = L⁻¹ K L⁻ᵀ` and cyclic Jacobi
/// on plain arrays; beyond, the same reduction with faer's self-adjoint
/// eigensolver.
///
/// The sign of each mode is fixed so that its largest-magnitude component
/// is positive (the first of equal ones, within 10⁻⁹). Where frequencies
/// repeat (a symmetric vehicle's two bogies pitching), any basis of the
/// repeated eigenspace is an answer; railmodal picks one that depends only
/// on the eigenspace, not on the solver's rounding: greedily, the
/// projection of the unit motion of the DOF with the most of its motion in
/// the eigenspace, M-orthogonalised against those already picked. So a
/// symmetric wagon's bogie pitch modes come out as "bogie 1 pitches" and
/// "bogie 2 pitches", the same on every run.
pub fn undamped_modes(system: &System) -> Result<Modes, ModalError> {
    let n = system.len();
    // Should the kernel fail (no convergence, or a mass matrix its plain
    // Cholesky rejects), faer's path decides, and reports which it was.
    let (omega_squared, shapes) = if n <= SMALL {
        small_pencil(system).or_else(|_| large_pencil(system))?
    } else {
        large_pencil(system)?
    };
    modes_of_pencil(omega_squared, shapes, &system.mass)
}

/// The modes from a pencil's eigenvalues and M-orthonormal eigenvectors
/// (columns): refused if K is indefinite; a basis of every repeated
/// eigenspace chosen canonically and every sign fixed, as
/// [`undamped_modes`] says.
pub(crate) fn modes_of_pencil(
    omega_squared: Vec<f64>,
    mut shapes: Mat<f64>,
    mass: &Mat<f64>,
) -> Result<Modes, ModalError> {
    let n = omega_squared.len();
    let largest = omega_squared.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Eigenvalues closer than rounding are one repeated eigenvalue.
    let tolerance = railmodal_assembly::eigen_noise_floor(n, largest);
    if let Some(mode) = omega_squared.iter().position(|&value| value < -tolerance) {
        return Err(ModalError::IndefiniteStiffness { mode: mode + 1, value: omega_squared[mode] });
    }

    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && omega_squared[end] - omega_squared[end - 1] <= tolerance {
            end += 1;
        }
        if end - start > 1 {
            canonical_basis(&mut shapes, mass, start, end);
        }
        start = end;
    }
    for k in 0..n {
        fix_sign(&mut shapes, k);
    }
    let omega = omega_squared.iter().map(|&value| value.max(0.0).sqrt()).collect();
    Ok(Modes { omega_squared, omega, shapes })
}

/// Eigenvalues and M-orthonormal eigenvectors by the small-matrix kernel.
fn small_pencil(system: &System) -> Result<(Vec<f64>, Mat<f64>), ModalError> {
    let n = system.len();
    let pencil = jacobi::generalised_eigen(n, |i, j| system.mass[(i, j)], |i, j| system.stiffness[(i, j)])
        .ok_or(ModalError::NoConvergence { what: "pencil (K, M) by Cholesky and Jacobi" })?;
    Ok((pencil.values[..n].to_vec(), Mat::from_fn(n, n, |i, k| pencil.vectors[k][i])))
}

/// Eigenvalues and M-orthonormal eigenvectors by faer.
fn large_pencil(system: &System) -> Result<(Vec<f64>, Mat<f64>), ModalError> {
    let n = system.len();
    let factor = mass_factor(system)?;
    let reduced = reduced_stiffness(&factor, &system.stiffness);
    let eigen = reduced
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| ModalError::NoConvergence { what: "reduced stiffness matrix L⁻¹KL⁻ᵀ" })?;
    let mut shapes = eigen.U().to_owned();
    factor.transpose().solve_upper_triangular_in_place(&mut shapes); // Φ = L⁻ᵀ U
    Ok(((0..n).map(|i| eigen.S()[i]).collect(), shapes))
}

/// Makes the largest-magnitude component of column `k` positive.
pub(crate) fn fix_sign(shapes: &mut Mat<f64>, k: usize) {
    let n = shapes.nrows();
    let peak = (0..n).map(|i| shapes[(i, k)].abs()).fold(0.0, f64::max);
    if let Some(first) = (0..n).find(|&i| shapes[(i, k)].abs() >= peak * (1.0 - 1e-9))
        && shapes[(first, k)] < 0.0
    {
        for i in 0..n {
            shapes[(i, k)] = -shapes[(i, k)];
        }
    }
}

/// Replaces columns `start..end` (one repeated eigenvalue) by the canonical
/// basis of their span described at [`undamped_modes`].
///
/// Works in the coordinates of the span's M-orthonormal basis Φ_c, where
/// the M-inner product is the Euclidean one: the projection of the unit
/// motion of DOF j has coordinates `(Φ_cᵀ M)_{·j}`.
fn canonical_basis(shapes: &mut Mat<f64>, mass: &Mat<f64>, start: usize, end: usize) {
    let n = shapes.nrows();
    let m = end - start;
    // coordinates[j·m + c] = (M φ_c)_j. Flat buffers, a few per call: a
    // sweep over a symmetric vehicle calls this at every step.
    let mut coordinates = Vec::with_capacity(n * m);
    for j in 0..n {
        coordinates.extend((start..end).map(|c| (0..n).map(|i| mass[(j, i)] * shapes[(i, c)]).sum::<f64>()));
    }
    // What is left of DOF `dof`'s unit motion once the picked directions
    // are taken out of it, into `a`.
    let project = |a: &mut Vec<f64>, picked: &[f64], dof: usize| {
        a.clear();
        a.extend_from_slice(&coordinates[dof * m..(dof + 1) * m]);
        for p in picked.chunks_exact(m) {
            let c: f64 = p.iter().zip(a.iter()).map(|(x, y)| x * y).sum();
            a.iter_mut().zip(p).for_each(|(x, y)| *x -= c * y);
        }
    };
    let mut picked: Vec<f64> = Vec::with_capacity(m * m);
    let mut a = Vec::with_capacity(m);
    while picked.len() < m * m {
        let mut best: Option<(f64, usize)> = None;
        for dof in 0..n {
            project(&mut a, &picked, dof);
            // The fraction of the DOF's unit motion (its kinetic energy)
            // that lies in what is left of the eigenspace.
            let fraction = a.iter().map(|x| x * x).sum::<f64>() / mass[(dof, dof)];
            // Ties (within 10⁻⁶) go to the lower DOF index.
            if best.is_none_or(|(f, _)| fraction > f * (1.0 + 1e-6)) {
                best = Some((fraction, dof));
            }
        }
        let Some((_, dof)) = best else { break };
        project(&mut a, &picked, dof);
        let norm = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        picked.extend(a.iter().map(|x| x / norm));
    }
    let old: Vec<f64> =
        (start..end).flat_map(|c| (0..n).map(move |i| (i, c))).map(|(i, c)| shapes[(i, c)]).collect();
    for (offset, a) in picked.chunks_exact(m).enumerate() {
        for i in 0..n {
            shapes[(i, start + offset)] = (0..m).map(|c| a[c] * old[c * n + i]).sum();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mass_matrix_that_is_not_positive_definite_is_reported_as_such() {
        // Validation keeps this from files; the kernel's failure must not
        // turn it into "did not converge".
        let mut system = System::new(&railmodal_catalogue::model("planar"));
        system.mass[(1, 1)] = -1.0;
        assert!(matches!(undamped_modes(&system), Err(ModalError::MassNotPositiveDefinite)));
    }

    #[test]
    fn the_small_kernel_and_faer_agree_on_every_fixture() {
        for &stem in railmodal_catalogue::MODELS {
            let system = System::new(&railmodal_catalogue::model(stem));
            let (small_values, small_vectors) = small_pencil(&system).expect("small");
            let (large_values, large_vectors) = large_pencil(&system).expect("large");
            let n = system.len();
            let largest = large_values[n - 1];
            for k in 0..n {
                // Both are backward stable: eigenvalues agree to ~n ε λ_max.
                assert!(
                    (small_values[k] - large_values[k]).abs()
                        < railmodal_assembly::eigen_noise_floor(n, largest),
                    "{stem}"
                );
            }
            // Shapes agree up to sign where the eigenvalue is simple.
            for k in 0..n {
                let simple = (k == 0 || large_values[k] - large_values[k - 1] > 1e-6 * largest)
                    && (k + 1 == n || large_values[k + 1] - large_values[k] > 1e-6 * largest);
                if !simple {
                    continue;
                }
                let dot: f64 = (0..n).map(|i| small_vectors[(i, k)] * large_vectors[(i, k)]).sum();
                let sign = dot.signum();
                for i in 0..n {
                    let (a, b) = (small_vectors[(i, k)], sign * large_vectors[(i, k)]);
                    assert!((a - b).abs() < 1e-8 * (1.0 + b.abs()), "{stem} mode {k}: {a} vs {b}");
                }
            }
        }
    }
}
