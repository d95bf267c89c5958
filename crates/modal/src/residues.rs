//! The source's Laplace route to the convolution coefficients (the
//! source's step 4, docs/theory.md): `q_j(t) = Σ_i Σ_k L_ji,k / ω_k ∫ F_i(τ) sin ω_k (t − τ) dτ`
//! with F = D Q the normalised force. By Cramer's rule the transfer matrix
//! is `adj(N λ + K_n) / det(N λ + K_n)`, N = E + S, K_n = D K, λ = p²; its
//! partial fractions over the simple poles λ_k = −ω_k² give
//! `L_k = adj(N λ_k + K_n) / (det N · p'(λ_k))`, p the monic frequency
//! polynomial. The modal route gives the same matrix as `φ_k φ_kᵀ D⁻¹`.

use faer::Mat;
use railmodal_assembly::System;

use crate::polynomial::FrequencyPolynomial;
use crate::undamped::Modes;

/// The residue matrices of both routes for one mode.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeResidue {
    /// 1-based mode number.
    pub mode: usize,
    /// L_k by Cramer's rule (adjugate at the polynomial's root), or None for
    /// a repeated root, where the adjugate and p' both vanish and the
    /// residue of the multiple pole belongs to all its modes together.
    pub laplace: Option<Mat<f64>>,
    /// `φ_k φ_kᵀ D⁻¹` from the mass-normalised shape.
    pub modal: Mat<f64>,
    /// max |L_laplace − L_modal| / max |L_modal|, when both exist.
    pub difference: Option<f64>,
}

/// Roots closer than this (relative) are treated as one repeated root: the
/// root-finder splits a double root by about √ε·κ ≈ 10⁻⁶…10⁻⁵, and closer
/// simple poles make Cramer's rule as ill-conditioned as a double one.
const REPEATED: f64 = 1e-4;

/// The residues of every mode by both routes.
pub fn residues(system: &System, modes: &Modes, polynomial: &FrequencyPolynomial) -> Vec<ModeResidue> {
    let n = system.len();
    let normalised = system.normalised();
    let pencil = |lambda: f64| {
        Mat::from_fn(n, n, |i, j| normalised.mass[(i, j)] * lambda + normalised.stiffness[(i, j)])
    };
    let derivative = |lambda: f64| {
        // p'(λ) by Horner on the monic coefficients.
        let c = &polynomial.monic;
        let mut value = 0.0;
        for power in (1..c.len()).rev() {
            value = value * lambda + power as f64 * c[power];
        }
        value
    };
    let roots: Vec<f64> = polynomial.roots.iter().map(|r| r.re).collect();
    (0..n)
        .map(|k| {
            let phi = modes.shape(k);
            let modal = Mat::from_fn(n, n, |j, i| phi[j] * phi[i] * system.mass[(i, i)]);
            let lambda = roots[k];
            let repeated = roots
                .iter()
                .enumerate()
                .any(|(m, &other)| m != k && (other - lambda).abs() <= REPEATED * lambda.abs());
            let laplace = (!repeated).then(|| {
                let adjugate = adjugate(&pencil(lambda));
                let denominator = polynomial.normalised_mass_determinant * derivative(lambda);
                Mat::from_fn(n, n, |j, i| adjugate[(j, i)] / denominator)
            });
            let difference = laplace.as_ref().map(|l| {
                let mut worst: f64 = 0.0;
                let mut scale: f64 = 0.0;
                for j in 0..n {
                    for i in 0..n {
                        worst = worst.max((l[(j, i)] - modal[(j, i)]).abs());
                        scale = scale.max(modal[(j, i)].abs());
                    }
                }
                worst / scale
            });
            ModeResidue { mode: k + 1, laplace, modal, difference }
        })
        .collect()
}

/// The adjugate by cofactors: `adj(A)_ji = (−1)^{i+j} det(A without row i,
/// column j)`, each minor's determinant by LU with partial pivoting. Unlike
/// `det(A) A⁻¹` it stays defined where A is singular, which is where the
/// residues are wanted.
fn adjugate(matrix: &Mat<f64>) -> Mat<f64> {
    let n = matrix.nrows();
    if n == 1 {
        return Mat::from_fn(1, 1, |_, _| 1.0);
    }
    Mat::from_fn(n, n, |j, i| {
        let minor = Mat::from_fn(n - 1, n - 1, |r, c| {
            let row = if r < i { r } else { r + 1 };
            let col = if c < j { c } else { c + 1 };
            matrix[(row, col)]
        });
        let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
        sign * minor.determinant()
    })
}
