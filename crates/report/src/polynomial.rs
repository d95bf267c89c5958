//! What `polynomial` reports: the frequency polynomial by two routes, its
//! roots against the eigenvalues, and optionally the source's convolution
//! coefficients by both routes.

use faer::Mat;
use railmodal_assembly::System;
use railmodal_modal::{frequency_polynomial, residues, undamped_modes};
use railmodal_model::Model;
use serde::Serialize;

use crate::ReportError;

/// The frequency polynomial `det(M λ + K)`, λ = p². Serialised, this is
/// `polynomial --format json` (fields in alphabetical order, the order the
/// keys always had). Coefficient vectors are lowest power first.
#[derive(Clone, Debug, Serialize)]
pub struct PolynomialReport {
    /// `det(M λ + K) / det M` from the matrices (no eigen solve).
    pub coefficients: Vec<f64>,
    /// The same from the eigenvalues (Vieta).
    pub coefficients_from_eigenvalues: Vec<f64>,
    /// The eigen solver's ω, rad/s.
    pub eigen_omega_rad_s: Vec<f64>,
    /// Aberth–Ehrlich iterations.
    pub iterations: usize,
    /// `det M`.
    pub mass_determinant: f64,
    /// The model's name.
    pub model: String,
    /// The source's normalisation `det((E+S) λ + D K)`.
    pub normalised_coefficients: Vec<f64>,
    /// `det(E+S)`, the source's C_A.
    pub normalised_mass_determinant: f64,
    /// With residues asked for: the convolution coefficients by both routes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residues: Option<ResiduesReport>,
    /// Each root's relative condition number (`null`: a repeated root).
    pub root_condition_numbers: Vec<Option<f64>>,
    /// Each root's relative error against the eigen solver's ω².
    pub root_relative_errors: Vec<f64>,
    /// The roots λ as `[re, im]`, ordered as the eigenvalues.
    pub roots: Vec<[f64; 2]>,
    /// `√(−Re λ)`, rad/s.
    pub roots_omega_rad_s: Vec<f64>,
    /// Relative difference of each coefficient between the routes.
    pub route_relative_differences: Vec<f64>,
    /// The worst relative root error.
    pub worst_root_relative_error: f64,
}

/// The source's convolution coefficients L_k by Cramer's rule against the
/// modal route's `φ_k φ_kᵀ D⁻¹`.
#[derive(Clone, Debug, Serialize)]
pub struct ResiduesReport {
    /// Per mode.
    pub modes: Vec<ResidueEntry>,
    /// The largest relative difference (`null` if no mode has both).
    pub worst_relative_difference: Option<f64>,
}

/// One mode's residue matrices, rows as arrays.
#[derive(Clone, Debug, Serialize)]
pub struct ResidueEntry {
    /// By Cramer's rule (`null` for a repeated root).
    pub laplace: Option<Vec<Vec<f64>>>,
    /// By the modal route.
    pub modal: Vec<Vec<f64>>,
    /// 1-based mode number.
    pub mode: usize,
    /// max |L_laplace − L_modal| / max |L_modal|, when both exist.
    pub relative_difference: Option<f64>,
}

fn rows(matrix: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..matrix.nrows()).map(|j| (0..matrix.ncols()).map(|i| matrix[(j, i)]).collect()).collect()
}

impl PolynomialReport {
    /// The frequency polynomial of `model`, with the residues when
    /// `with_residues`.
    pub fn new(model: &Model, with_residues: bool) -> Result<Self, ReportError> {
        let system = System::new(model);
        crate::usable(model, &system)?;
        let modes = undamped_modes(&system)?;
        let polynomial = frequency_polynomial(&system, &modes)?;
        let residues = with_residues.then(|| {
            let residues = residues(&system, &modes, &polynomial);
            ResiduesReport {
                worst_relative_difference: residues.iter().filter_map(|r| r.difference).reduce(f64::max),
                modes: residues
                    .iter()
                    .map(|r| ResidueEntry {
                        laplace: r.laplace.as_ref().map(rows),
                        modal: rows(&r.modal),
                        mode: r.mode,
                        relative_difference: r.difference,
                    })
                    .collect(),
            }
        });
        Ok(PolynomialReport {
            worst_root_relative_error: polynomial.worst_root_error(),
            coefficients: polynomial.monic,
            coefficients_from_eigenvalues: polynomial.monic_from_eigenvalues,
            eigen_omega_rad_s: modes.omega,
            iterations: polynomial.iterations,
            mass_determinant: polynomial.mass_determinant,
            model: model.name.clone(),
            normalised_coefficients: polynomial.normalised,
            normalised_mass_determinant: polynomial.normalised_mass_determinant,
            residues,
            root_condition_numbers: polynomial
                .root_conditions
                .iter()
                .map(|&kappa| kappa.is_finite().then_some(kappa))
                .collect(),
            root_relative_errors: polynomial.root_errors,
            roots: polynomial.roots.iter().map(|r| [r.re, r.im]).collect(),
            roots_omega_rad_s: polynomial.roots_omega,
            route_relative_differences: polynomial.route_differences,
        })
    }

    /// The worst relative coefficient difference between the routes.
    pub fn worst_route_difference(&self) -> f64 {
        self.route_relative_differences.iter().copied().fold(0.0, f64::max)
    }
}
