//! `railmodal modes MODEL`: the natural-frequency table.

use std::fmt::Write as _;
use std::path::Path;

use railmodal_assembly::System;
use railmodal_modal::{
    DampedMode, ModeAccuracy, ModeSummary, Modes, damped_modes, greedy_match, summarise, undamped_modes,
};
use railmodal_model::Model;
use serde_json::json;

use crate::cli::TableFormat;
use crate::commands::json_text;
use crate::format::{Table, csv_field, exact, significant};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;

/// Everything the table formats show.
struct Analysis {
    model: Model,
    system: System,
    modes: Modes,
    summaries: Vec<ModeSummary>,
    /// Damped modes, when the model has dampers.
    damped: Option<Vec<DampedMode>>,
    /// For each undamped mode, the damped mode that is most like it (MAC),
    /// when every damped mode oscillates and they pair one to one.
    pairing: Option<Vec<usize>>,
}

pub(crate) fn run(path: &Path, plot: Option<&Path>, format: TableFormat) -> Result<Outcome, Failure> {
    if let Some(plot) = plot {
        output::check_plot_destination(plot)?;
    }
    let loaded = input::model(path)?;
    let system = System::new(&loaded.model);
    let modes = undamped_modes(&system).map_err(|error| loaded.modal_failure(error))?;
    let summaries = summarise(&loaded.model, &system, &modes);
    let damped = if system.is_damped() {
        Some(damped_modes(&system).map_err(|error| loaded.modal_failure(error))?)
    } else {
        None
    };
    let pairing = damped.as_ref().and_then(|damped| pair(&system, &modes, damped));
    let analysis = Analysis { model: loaded.model, system, modes, summaries, damped, pairing };
    let stdout = match format {
        TableFormat::Text => text(&analysis),
        TableFormat::Markdown => markdown(&analysis),
        TableFormat::Csv => csv(&analysis),
        TableFormat::Json => json_text(&json(&analysis)),
        TableFormat::Latex => latex(&analysis),
    };
    let mut outcome = Outcome::from(stdout);
    if let Some(path) = plot {
        let svg = shape_plot(&analysis).map_err(|message| Failure::Argument { message, help: None })?;
        outcome.files.push((path.to_owned(), svg));
    }
    Ok(outcome)
}

/// One bar panel per mode: each DOF's mass-weighted component `(M^½ φ)ᵢ`
/// (`ModeSummary::mass_weighted`), scaled so the largest magnitude is 1.
/// Unlike raw components these compare translations with rotations (their
/// squares are the DOFs' shares of kinetic energy, for any inertia), and
/// the sign shows which DOFs move in phase.
fn shape_plot(analysis: &Analysis) -> Result<String, String> {
    let n = analysis.modes.len();
    let panels: Vec<plot::BarPanel> = (0..n)
        .map(|k| {
            let weighted = &analysis.summaries[k].mass_weighted;
            let largest = weighted.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            plot::BarPanel {
                title: format!(
                    "mode {}: {} Hz, {}",
                    k + 1,
                    significant(analysis.modes.frequency_hz(k), 4),
                    analysis.summaries[k].description
                ),
                bars: analysis
                    .system
                    .dofs
                    .iter()
                    .zip(weighted)
                    .map(|(dof, value)| (dof.clone(), if largest > 0.0 { value / largest } else { 0.0 }))
                    .collect(),
            }
        })
        .collect();
    let title = format!("{}: undamped mode shapes, (M^½ φ)ᵢ scaled to the largest = 1", analysis.model.name);
    plot::bar_panels(&title, "(M^½ φ)ᵢ / largest", &panels, 3)
}

/// Pairs undamped with damped modes by the modal assurance criterion
/// `|φᵀψ|² / (|φ|²|ψ|²)`, greedily from the most alike pair. None when the
/// counts differ (an overdamped mode splits into two real roots).
fn pair(system: &System, modes: &Modes, damped: &[DampedMode]) -> Option<Vec<usize>> {
    let n = system.len();
    if damped.len() != n || damped.iter().any(|mode| mode.real) {
        return None;
    }
    let mac = |k: usize, d: &DampedMode| {
        let phi = modes.shape(k);
        let (mut dot_re, mut dot_im, mut psi_norm) = (0.0, 0.0, 0.0);
        for i in 0..n {
            dot_re += phi[i] * d.shape[i].re;
            dot_im += phi[i] * d.shape[i].im;
            psi_norm += d.shape[i].norm_sqr();
        }
        let phi_norm: f64 = phi.iter().map(|v| v * v).sum();
        (dot_re * dot_re + dot_im * dot_im) / (phi_norm * psi_norm)
    };
    Some(greedy_match(n, damped.len(), |k, j| mac(k, &damped[j])))
}

/// The accuracy estimate (`ModeAccuracy`) as the text under the tables.
fn accuracy_text(accuracy: &ModeAccuracy) -> String {
    let worst = |values: &[f64]| {
        values
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .fold((0, 0.0f64), |best, (k, &v)| if v > best.1 { (k, v) } else { best })
    };
    let (k, error) = worst(&accuracy.omega_relative_error);
    let (j, condition) = worst(&accuracy.shape_condition);
    let repeated: Vec<String> = (0..accuracy.shape_condition.len())
        .filter(|&k| accuracy.shape_condition[k].is_infinite())
        .map(|k| (k + 1).to_string())
        .collect();
    let mut out = format!(
        "\nAccuracy: ω to about {} relative (worst: mode {}); shapes to about ε·κ with κ = ω²_max/gap, largest κ = {} (mode {})",
        significant(error, 2),
        k + 1,
        significant(condition, 3),
        j + 1
    );
    if !repeated.is_empty() {
        out.push_str(&format!(
            "; modes {} share a frequency: their shapes are a canonical basis of its eigenspace",
            repeated.join(", ")
        ));
    }
    out.push('\n');
    out
}

impl Analysis {
    fn zeta(&self, k: usize) -> Option<f64> {
        let pairing = self.pairing.as_ref()?;
        Some(self.damped.as_ref()?[pairing[k]].damping_ratio)
    }

    fn dominant(&self, k: usize) -> String {
        let names = self.model.dof_names();
        self.summaries[k]
            .dominant
            .iter()
            .map(|&(i, share)| format!("{} {:.0}%", names[i], 100.0 * share))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn heading(&self) -> String {
        let damping = match (&self.damped, &self.pairing) {
            (None, _) => "undamped".to_owned(),
            (Some(_), Some(_)) => "ζ from the damped mode of the same shape".to_owned(),
            (Some(_), None) => "damped modes listed separately".to_owned(),
        };
        format!("Natural frequencies of `{}` ({} DOFs; {damping})", self.model.name, self.system.len())
    }
}

fn text(analysis: &Analysis) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}\n", analysis.heading());
    let damped = analysis.pairing.is_some();
    let mut headers = vec!["mode", "f [Hz]", "ω [rad/s]"];
    if damped {
        headers.push("ζ");
    }
    headers.extend(["dominant DOFs (share of kinetic energy)", "description"]);
    let mut table = Table::new(headers.clone())
        .align(headers.len() - 2, crate::format::Align::Left)
        .align(headers.len() - 1, crate::format::Align::Left)
        .align(0, crate::format::Align::Right);
    for k in 0..analysis.modes.len() {
        let mut cells = vec![
            (k + 1).to_string(),
            significant(analysis.modes.frequency_hz(k), 5),
            significant(analysis.modes.omega[k], 5),
        ];
        if let Some(zeta) = analysis.zeta(k) {
            cells.push(format!("{zeta:.4}"));
        }
        cells.push(analysis.dominant(k));
        cells.push(analysis.summaries[k].description.clone());
        table.row(cells);
    }
    table.render(&mut out);
    out.push_str(&accuracy_text(&analysis.modes.accuracy()));
    let nodal: Vec<String> = (0..analysis.modes.len())
        .flat_map(|k| {
            analysis.summaries[k].nodal_lines.iter().map(move |line| {
                let [x, y, dx, dy] =
                    [line.point[0], line.point[1], line.direction[0], line.direction[1]].map(fixed3);
                format!(
                    "mode {}: {} through ({x}, {y}) m along ({dx}, {dy})",
                    k + 1,
                    analysis.model.bodies[line.body].name
                )
            })
        })
        .collect();
    if !nodal.is_empty() {
        let _ = writeln!(out, "\nNodal lines (where a body does not move vertically) crossing the bodies:");
        for line in nodal {
            let _ = writeln!(out, "  {line}");
        }
    }
    if let Some(damped) = &analysis.damped {
        let _ = writeln!(out, "\nDamped modes (state space, any damping):");
        let mut table =
            Table::new(["mode", "f_n [Hz]", "f_d [Hz]", "ζ", "kind"]).align(0, crate::format::Align::Right);
        for (index, mode) in damped.iter().enumerate() {
            table.row(vec![
                (index + 1).to_string(),
                significant(mode.natural_omega / std::f64::consts::TAU, 5),
                significant(mode.damped_omega / std::f64::consts::TAU, 5),
                format!("{:.4}", mode.damping_ratio),
                if mode.real { "overdamped (real root)" } else { "oscillatory" }.to_owned(),
            ]);
        }
        table.render(&mut out);
        let _ = writeln!(out, "{}", damped_conditioning(&analysis.system));
    }
    out
}

/// What the closed form will make of the damped modes: the condition number
/// of their eigenvector matrix (the response loses about log₁₀ κ digits), or
/// why it refuses them.
fn damped_conditioning(system: &System) -> String {
    match railmodal_duhamel::ModalBasis::new(system) {
        Ok(basis) => format!(
            "Eigenvector matrix of the damped modes: condition κ = {} (time responses keep about {:.0} of 16 digits)",
            significant(basis.condition, 3),
            16.0 - basis.condition.log10().max(0.0)
        ),
        Err(error) => format!("The closed-form response cannot use these modes: {error}"),
    }
}

/// Three decimals, without a sign on a rounded zero.
fn fixed3(value: f64) -> String {
    let text = format!("{value:.3}");
    if text == "-0.000" { "0.000".to_owned() } else { text }
}

fn markdown(analysis: &Analysis) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}\n", analysis.heading());
    let damped = analysis.pairing.is_some();
    let zeta_header = if damped { " ζ |" } else { "" };
    let zeta_rule = if damped { "---:|" } else { "" };
    let _ = writeln!(
        out,
        "| mode | f [Hz] | ω [rad/s] |{zeta_header} dominant DOFs (energy share) | description |"
    );
    let _ = writeln!(out, "|---:|---:|---:|{zeta_rule}---|---|");
    for k in 0..analysis.modes.len() {
        let zeta = analysis.zeta(k).map_or_else(String::new, |z| format!(" {z:.4} |"));
        let _ = writeln!(
            out,
            "| {} | {} | {} |{zeta} {} | {} |",
            k + 1,
            significant(analysis.modes.frequency_hz(k), 5),
            significant(analysis.modes.omega[k], 5),
            analysis.dominant(k),
            analysis.summaries[k].description
        );
    }
    if let (Some(damped), None) = (&analysis.damped, &analysis.pairing) {
        let _ =
            writeln!(out, "\n| damped mode | f_n [Hz] | f_d [Hz] | ζ | kind |\n|---:|---:|---:|---:|---|");
        for (index, mode) in damped.iter().enumerate() {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {:.4} | {} |",
                index + 1,
                significant(mode.natural_omega / std::f64::consts::TAU, 5),
                significant(mode.damped_omega / std::f64::consts::TAU, 5),
                mode.damping_ratio,
                if mode.real { "overdamped" } else { "oscillatory" }
            );
        }
    }
    out
}

fn latex_escape(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            _ => out.push(c),
        }
    }
    out
}

fn latex(analysis: &Analysis) -> String {
    let mut out = String::new();
    let damped = analysis.pairing.is_some();
    let _ = writeln!(out, "% {}", latex_escape(&analysis.heading()));
    let _ = writeln!(out, "\\begin{{tabular}}{{r r r{} l}}", if damped { " r" } else { "" });
    let _ = writeln!(out, "\\hline");
    let _ = writeln!(
        out,
        "Mode & $f$ [Hz] & $\\omega$ [rad/s]{} & Description \\\\",
        if damped { " & $\\zeta$" } else { "" }
    );
    let _ = writeln!(out, "\\hline");
    for k in 0..analysis.modes.len() {
        let zeta = analysis.zeta(k).map_or_else(String::new, |z| format!(" & {z:.4}"));
        let _ = writeln!(
            out,
            "{} & {} & {}{zeta} & {} \\\\",
            k + 1,
            significant(analysis.modes.frequency_hz(k), 5),
            significant(analysis.modes.omega[k], 5),
            latex_escape(&analysis.summaries[k].description)
        );
    }
    let _ = writeln!(out, "\\hline");
    let _ = writeln!(out, "\\end{{tabular}}");
    out
}

fn csv(analysis: &Analysis) -> String {
    let names = analysis.model.dof_names();
    let mut out = String::from("mode,frequency_hz,omega_rad_s,damping_ratio,description");
    for name in &names {
        let _ = write!(out, ",share_{}", csv_field(name));
    }
    for name in &names {
        let _ = write!(out, ",shape_{}", csv_field(name));
    }
    out.push('\n');
    for k in 0..analysis.modes.len() {
        let zeta = analysis.zeta(k).map_or_else(String::new, exact);
        let _ = write!(
            out,
            "{},{},{},{zeta},{}",
            k + 1,
            exact(analysis.modes.frequency_hz(k)),
            exact(analysis.modes.omega[k]),
            csv_field(&analysis.summaries[k].description)
        );
        for share in &analysis.summaries[k].dof_shares {
            let _ = write!(out, ",{}", exact(*share));
        }
        for value in analysis.modes.shape(k) {
            let _ = write!(out, ",{}", exact(value));
        }
        out.push('\n');
    }
    out
}

fn json(analysis: &Analysis) -> serde_json::Value {
    let model = &analysis.model;
    let accuracy = analysis.modes.accuracy();
    let modes: Vec<_> = (0..analysis.modes.len())
        .map(|k| {
            let summary = &analysis.summaries[k];
            let condition = accuracy.shape_condition[k];
            json!({
                "omega_relative_error_estimate": accuracy.omega_relative_error[k],
                "shape_condition": condition.is_finite().then_some(condition),
                "repeated_frequency": condition.is_infinite(),
                "mode": k + 1,
                "omega_rad_s": analysis.modes.omega[k],
                "frequency_hz": analysis.modes.frequency_hz(k),
                "omega_squared": analysis.modes.omega_squared[k],
                "shape": analysis.modes.shape(k),
                "dof_shares": summary.dof_shares,
                "body_shares": model.bodies.iter().zip(&summary.body_shares)
                    .map(|(body, share)| (body.name.clone(), json!(share)))
                    .collect::<serde_json::Map<_, _>>(),
                "dominant_dofs": summary.dominant.iter().map(|&(i, share)| json!({ "dof": model.dof_name(model.dofs[i]), "share": share })).collect::<Vec<_>>(),
                "description": summary.description,
                "modal_mass": summary.modal_mass,
                "effective_vertical_mass": summary.effective_vertical_mass,
                "damping_ratio": analysis.zeta(k),
                "nodal_lines": summary.nodal_lines.iter().map(|line| json!({
                    "body": model.bodies[line.body].name,
                    "point": line.point,
                    "direction": line.direction,
                    "distance_from_centre_of_mass": line.distance,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let mut object = serde_json::Map::new();
    object.insert("model".to_owned(), json!(model.name));
    object.insert("dofs".to_owned(), json!(model.dof_names()));
    object.insert("modes".to_owned(), json!(modes));
    if let Some(damped) = &analysis.damped {
        let damped: Vec<_> = damped
            .iter()
            .enumerate()
            .map(|(index, mode)| {
                json!({
                    "mode": index + 1,
                    "natural_frequency_hz": mode.natural_omega / std::f64::consts::TAU,
                    "damped_frequency_hz": mode.damped_omega / std::f64::consts::TAU,
                    "damping_ratio": mode.damping_ratio,
                    "eigenvalue": [mode.eigenvalue.re, mode.eigenvalue.im],
                    "real": mode.real,
                    "shape_re": mode.shape.iter().map(|z| z.re).collect::<Vec<_>>(),
                    "shape_im": mode.shape.iter().map(|z| z.im).collect::<Vec<_>>(),
                })
            })
            .collect();
        object.insert("damped_modes".to_owned(), json!(damped));
        if let Ok(basis) = railmodal_duhamel::ModalBasis::new(&analysis.system) {
            object.insert("damped_eigenvector_condition".to_owned(), json!(basis.condition));
        }
    }
    serde_json::Value::Object(object)
}
