//! `railmodal polynomial MODEL`: the frequency polynomial, its two routes
//! and how well its roots reproduce the eigenvalues.

use std::fmt::Write as _;
use std::path::Path;

use railmodal_assembly::System;
use railmodal_modal::{
    FrequencyPolynomial, ModeResidue, Modes, frequency_polynomial, residues, undamped_modes,
};
use serde_json::json;

use crate::cli::Format;
use crate::commands::json_text;
use crate::format::{Table, exact, significant};
use crate::input::{self, Failure};

pub(crate) fn run(path: &Path, with_residues: bool, format: Format) -> Result<String, Failure> {
    let loaded = input::model(path)?;
    let system = System::new(&loaded.model);
    let modes = undamped_modes(&system).map_err(|error| loaded.modal_failure(error))?;
    let polynomial = frequency_polynomial(&system, &modes).map_err(|error| loaded.modal_failure(error))?;
    let residues = with_residues.then(|| residues(&system, &modes, &polynomial));
    Ok(match format {
        Format::Text => {
            let mut out = text(&loaded.model.name, &modes, &polynomial);
            if let Some(residues) = &residues {
                residues_text(&mut out, residues);
            }
            out
        }
        Format::Json => {
            let mut value = json(&loaded.model.name, &modes, &polynomial);
            if let (Some(residues), Some(object)) = (&residues, value.as_object_mut()) {
                object.insert("residues".to_owned(), residues_json(residues));
            }
            json_text(&value)
        }
        Format::Csv => csv(&modes, &polynomial, residues.as_deref()),
    })
}

fn worst(residues: &[ModeResidue]) -> Option<f64> {
    residues.iter().filter_map(|r| r.difference).reduce(f64::max)
}

fn residues_text(out: &mut String, residues: &[ModeResidue]) {
    let _ = writeln!(
        out,
        "\nConvolution coefficients L_k (docs/theory.md): Cramer's rule, adj(Nλ_k + K_n) / (det N · p'(λ_k)) at\n\
         the polynomial's roots, against the modal route's φ_k φ_kᵀ D⁻¹:\n"
    );
    let mut table = Table::new(["mode", "max |L_k|", "largest difference (relative)"]);
    for residue in residues {
        let scale = (0..residue.modal.nrows())
            .flat_map(|j| (0..residue.modal.ncols()).map(move |i| (j, i)))
            .map(|(j, i)| residue.modal[(j, i)].abs())
            .fold(0.0, f64::max);
        table.row(vec![
            residue.mode.to_string(),
            significant(scale, 5),
            residue
                .difference
                .map_or_else(|| "repeated root: not by Cramer's rule".to_owned(), |d| format!("{d:.1e}")),
        ]);
    }
    table.render(out);
    if let Some(worst) = worst(residues) {
        let _ = writeln!(out, "\nLargest difference between the routes: {worst:.1e}.");
    }
}

fn matrix_json(matrix: &faer::Mat<f64>) -> serde_json::Value {
    json!(
        (0..matrix.nrows())
            .map(|j| (0..matrix.ncols()).map(|i| matrix[(j, i)]).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

fn residues_json(residues: &[ModeResidue]) -> serde_json::Value {
    json!({
        "worst_relative_difference": worst(residues),
        "modes": residues.iter().map(|r| json!({
            "mode": r.mode,
            "relative_difference": r.difference,
            "laplace": r.laplace.as_ref().map(matrix_json),
            "modal": matrix_json(&r.modal),
        })).collect::<Vec<_>>(),
    })
}

fn text(name: &str, modes: &Modes, polynomial: &FrequencyPolynomial) -> String {
    let mut out = String::new();
    let n = modes.len();
    let _ = writeln!(
        out,
        "Frequency polynomial of `{name}`: det(M λ + K) with λ = p² (a root λ = −ω² is a natural frequency)\n\
         monic: det(M λ + K) / det M = Π (λ + ωᵢ²); source's normalisation: det((E+S) λ + D K) = monic · det(E+S),\n\
         det(E+S) = {} (the source's C_A), det M = {}\n",
        significant(polynomial.normalised_mass_determinant, 10),
        significant(polynomial.mass_determinant, 6),
    );
    let mut table = Table::new([
        "power of λ",
        "monic (matrices)",
        "monic (eigenvalues)",
        "relative difference",
        "normalised",
    ]);
    for k in (0..=n).rev() {
        table.row(vec![
            k.to_string(),
            format!("{:.12e}", polynomial.monic[k]),
            format!("{:.12e}", polynomial.monic_from_eigenvalues[k]),
            format!("{:.1e}", polynomial.route_differences[k]),
            format!("{:.12e}", polynomial.normalised[k]),
        ]);
    }
    table.render(&mut out);
    let _ = writeln!(
        out,
        "\n\"matrices\": L⁻¹KL⁻ᵀ (M = LLᵀ) made tridiagonal by Householder reflections, then the recurrence of its\n\
         leading minors, no eigen solve; \"eigenvalues\": Vieta from ωᵢ².\n\
         Roots of the matrix-route polynomial by Aberth–Ehrlich ({} iterations) against the eigen solver:\n",
        polynomial.iterations
    );
    let mut roots = Table::new([
        "mode",
        "ω polynomial [rad/s]",
        "ω eigen [rad/s]",
        "relative error of λ",
        "condition κ",
        "Im λ / |λ|",
    ]);
    for k in 0..n {
        let root = polynomial.roots[k];
        roots.row(vec![
            (k + 1).to_string(),
            format!("{:.12}", polynomial.roots_omega[k]),
            format!("{:.12}", modes.omega[k]),
            format!("{:.1e}", polynomial.root_errors[k]),
            condition_text(polynomial.root_conditions[k]),
            format!("{:.1e}", root.im.abs() / root.norm().max(f64::MIN_POSITIVE)),
        ]);
    }
    roots.render(&mut out);
    let _ = writeln!(
        out,
        "\nκ is the root's relative condition number: relative changes δ in the coefficients move it by about κ·δ,\n\
         so rounding alone (δ ≈ 10⁻¹⁶) can cost it κ·10⁻¹⁶; ∞ marks a repeated root."
    );
    let _ = writeln!(
        out,
        "\nWorst relative root error {:.1e}; worst coefficient difference between the routes {:.1e}.",
        polynomial.worst_root_error(),
        polynomial.worst_route_difference()
    );
    if polynomial.worst_root_error() > 1e-8 {
        let _ = writeln!(
            out,
            "Repeated or nearly repeated frequencies make their roots ill-conditioned: a double root moves by √δ for a\n\
             relative change δ in the coefficients. The eigen solver does not suffer from this; use its values."
        );
    }
    out
}

fn condition_text(kappa: f64) -> String {
    if kappa.is_finite() { format!("{kappa:.1e}") } else { "∞".to_owned() }
}

fn json(name: &str, modes: &Modes, polynomial: &FrequencyPolynomial) -> serde_json::Value {
    json!({
        "model": name,
        "coefficients": polynomial.monic,
        "coefficients_from_eigenvalues": polynomial.monic_from_eigenvalues,
        "route_relative_differences": polynomial.route_differences,
        "normalised_coefficients": polynomial.normalised,
        "normalised_mass_determinant": polynomial.normalised_mass_determinant,
        "mass_determinant": polynomial.mass_determinant,
        "roots": polynomial.roots.iter().map(|r| [r.re, r.im]).collect::<Vec<_>>(),
        "roots_omega_rad_s": polynomial.roots_omega,
        "eigen_omega_rad_s": modes.omega,
        "root_relative_errors": polynomial.root_errors,
        // A repeated root's κ is infinite: null in JSON.
        "root_condition_numbers": polynomial.root_conditions.iter().map(|&kappa| kappa.is_finite().then_some(kappa)).collect::<Vec<_>>(),
        "worst_root_relative_error": polynomial.worst_root_error(),
        "iterations": polynomial.iterations,
    })
}

/// Long form, one value per row: `quantity,index,value`, the index being
/// the power of λ for coefficients and the 1-based mode for roots.
fn csv(modes: &Modes, polynomial: &FrequencyPolynomial, residues: Option<&[ModeResidue]>) -> String {
    let mut out = String::from("quantity,index,value\n");
    let mut rows = |quantity: &str, first: usize, values: &[f64]| {
        for (index, value) in values.iter().enumerate() {
            let _ = writeln!(out, "{quantity},{},{}", index + first, exact(*value));
        }
    };
    rows("monic", 0, &polynomial.monic);
    rows("monic_from_eigenvalues", 0, &polynomial.monic_from_eigenvalues);
    rows("normalised", 0, &polynomial.normalised);
    rows("root_omega_rad_s", 1, &polynomial.roots_omega);
    rows("eigen_omega_rad_s", 1, &modes.omega);
    rows("root_relative_error", 1, &polynomial.root_errors);
    rows("root_condition_number", 1, &polynomial.root_conditions);
    if let Some(residues) = residues {
        for residue in residues {
            let value = residue.difference.map_or_else(String::new, exact);
            let _ = writeln!(out, "residue_relative_difference,{},{value}", residue.mode);
        }
    }
    out
}
