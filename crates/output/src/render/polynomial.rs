//! `polynomial`: the frequency polynomial, its two routes and how well its
//! roots reproduce the eigenvalues.

use std::fmt::Write as _;

use railmodal_report::{PolynomialReport, ResiduesReport};

use crate::Format;
use crate::number::significant;
use crate::table::{Cell, Table};

/// `report` as `format` (text, JSON or CSV) writes it.
///
/// # Panics
/// For the formats the numeric polynomial is not offered in (LaTeX is for
/// the symbolic one).
pub fn polynomial(report: &PolynomialReport, format: Format) -> String {
    match format {
        Format::Text => {
            let mut out = text(report);
            if let Some(residues) = &report.residues {
                residues_text(&mut out, residues);
            }
            out
        }
        Format::Json => crate::json::pretty(report),
        Format::Csv => csv(report),
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("polynomial", format),
    }
}

fn residues_text(out: &mut String, residues: &ResiduesReport) {
    let _ = writeln!(
        out,
        "\nConvolution coefficients L_k (docs/theory.md): Cramer's rule, adj(Nλ_k + K_n) / (det N · p'(λ_k)) at\n\
         the polynomial's roots, against the modal route's φ_k φ_kᵀ D⁻¹:\n"
    );
    let mut table = Table::new(["mode", "max |L_k|", "largest difference (relative)"]);
    for residue in &residues.modes {
        let scale = residue.modal.iter().flatten().map(|value| value.abs()).fold(0.0, f64::max);
        table.row(vec![
            Cell::from(residue.mode),
            Cell::significant(scale, 5),
            residue.relative_difference.map_or_else(
                || Cell::plain("repeated root: not by Cramer's rule"),
                |d| Cell::scientific(d, 1),
            ),
        ]);
    }
    table.print(Format::Text, out);
    if let Some(worst) = residues.worst_relative_difference {
        let _ = writeln!(out, "\nLargest difference between the routes: {worst:.1e}.");
    }
}

fn text(report: &PolynomialReport) -> String {
    let mut out = String::new();
    let n = report.eigen_omega_rad_s.len();
    let name = &report.model;
    let _ = writeln!(
        out,
        "Frequency polynomial of `{name}`: det(M λ + K) with λ = p² (a root λ = −ω² is a natural frequency)\n\
         monic: det(M λ + K) / det M = Π (λ + ωᵢ²); source's normalisation: det((E+S) λ + D K) = monic · det(E+S),\n\
         det(E+S) = {} (the source's C_A), det M = {}\n",
        significant(report.normalised_mass_determinant, 10),
        significant(report.mass_determinant, 6),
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
            Cell::from(k),
            Cell::scientific(report.coefficients[k], 12),
            Cell::scientific(report.coefficients_from_eigenvalues[k], 12),
            Cell::scientific(report.route_relative_differences[k], 1),
            Cell::scientific(report.normalised_coefficients[k], 12),
        ]);
    }
    table.print(Format::Text, &mut out);
    let _ = writeln!(
        out,
        "\n\"matrices\": L⁻¹KL⁻ᵀ (M = LLᵀ) made tridiagonal by Householder reflections, then the recurrence of its\n\
         leading minors, no eigen solve; \"eigenvalues\": Vieta from ωᵢ².\n\
         Roots of the matrix-route polynomial by Aberth–Ehrlich ({} iterations) against the eigen solver:\n",
        report.iterations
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
        let [re, im] = report.roots[k];
        roots.row(vec![
            Cell::from(k + 1),
            Cell::decimals(report.roots_omega_rad_s[k], 12),
            Cell::decimals(report.eigen_omega_rad_s[k], 12),
            Cell::scientific(report.root_relative_errors[k], 1),
            Cell::plain(condition_text(report.root_condition_numbers[k])),
            Cell::scientific(im.abs() / re.hypot(im).max(f64::MIN_POSITIVE), 1),
        ]);
    }
    roots.print(Format::Text, &mut out);
    let _ = writeln!(
        out,
        "\nκ is the root's relative condition number: relative changes δ in the coefficients move it by about κ·δ,\n\
         so rounding alone (δ ≈ 10⁻¹⁶) can cost it κ·10⁻¹⁶; ∞ marks a repeated root."
    );
    let _ = writeln!(
        out,
        "\nWorst relative root error {:.1e}; worst coefficient difference between the routes {:.1e}.",
        report.worst_root_relative_error,
        report.worst_route_difference()
    );
    if report.worst_root_relative_error > 1e-8 {
        let _ = writeln!(
            out,
            "Repeated or nearly repeated frequencies make their roots ill-conditioned: a double root moves by √δ for a\n\
             relative change δ in the coefficients. The eigen solver does not suffer from this; use its values."
        );
    }
    out
}

/// κ, or ∞ for a repeated root.
fn condition_text(kappa: Option<f64>) -> String {
    kappa.map_or_else(|| "∞".to_owned(), |kappa| format!("{kappa:.1e}"))
}

/// Long form, one value per row: `quantity,index,value`, the index being
/// the power of λ for coefficients and the 1-based mode for roots.
fn csv(report: &PolynomialReport) -> String {
    let mut table = Table::new(["quantity", "index", "value"]);
    let mut rows = |quantity: &str, first: usize, values: &[f64]| {
        for (index, value) in values.iter().enumerate() {
            table.row(vec![Cell::plain(quantity), Cell::from(index + first), Cell::exact(*value)]);
        }
    };
    rows("monic", 0, &report.coefficients);
    rows("monic_from_eigenvalues", 0, &report.coefficients_from_eigenvalues);
    rows("normalised", 0, &report.normalised_coefficients);
    rows("root_omega_rad_s", 1, &report.roots_omega_rad_s);
    rows("eigen_omega_rad_s", 1, &report.eigen_omega_rad_s);
    rows("root_relative_error", 1, &report.root_relative_errors);
    // A repeated root's κ is infinite.
    let conditions: Vec<f64> =
        report.root_condition_numbers.iter().map(|kappa| kappa.unwrap_or(f64::INFINITY)).collect();
    rows("root_condition_number", 1, &conditions);
    if let Some(residues) = &report.residues {
        for residue in &residues.modes {
            table.row(vec![
                Cell::plain("residue_relative_difference"),
                Cell::from(residue.mode),
                residue.relative_difference.map_or(Cell::Empty, Cell::exact),
            ]);
        }
    }
    let mut out = String::new();
    table.print(Format::Csv, &mut out);
    out
}
