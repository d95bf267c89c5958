//! `railmodal modes MODEL`: the natural-frequency table.

use std::fmt::Write as _;

use railmodal_report::{DampedModeEntry, ModeEntry, ModesReport};

use crate::cli::{ModesArgs, TableFormat};
use crate::commands::json_text;
use crate::input::{self, Failure};
use crate::output::Outcome;
use crate::plot;
use railmodal_output::number::{exact, significant};
use railmodal_output::table::{Table, csv_field, latex_escape, markdown_escape};

pub(crate) fn run(args: &ModesArgs) -> Result<Outcome, Failure> {
    let loaded = input::model(&args.model)?;
    if let Some(plot) = &args.plot {
        railmodal_output::check_plot_destination(plot)?;
    }
    let report = ModesReport::new(&loaded.model).map_err(|error| loaded.report_failure(error))?;
    let stdout = match args.format {
        TableFormat::Text => text(&report),
        TableFormat::Markdown => markdown(&report),
        TableFormat::Csv => csv(&report),
        TableFormat::Json => json_text(&report),
        TableFormat::Latex => latex(&report),
    };
    let mut outcome = Outcome::from(stdout);
    if let Some(path) = &args.plot {
        let svg = shape_plot(&report).map_err(|message| Failure::Argument { message, help: None })?;
        outcome.files.push((path.clone(), svg.into_bytes()));
    }
    Ok(outcome)
}

/// One bar panel per mode: each DOF's mass-weighted component `(M^½ φ)ᵢ`
/// (`ModeEntry::mass_weighted`), scaled so the largest magnitude is 1.
/// Unlike raw components these compare translations with rotations (their
/// squares are the DOFs' shares of kinetic energy, for any inertia), and
/// the sign shows which DOFs move in phase.
fn shape_plot(report: &ModesReport) -> Result<String, String> {
    let panels: Vec<plot::BarPanel> = report
        .modes
        .iter()
        .map(|mode| {
            let largest = mode.mass_weighted.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            plot::BarPanel {
                title: format!(
                    "mode {}: {} Hz, {}",
                    mode.mode,
                    significant(mode.frequency_hz, 4),
                    mode.description
                ),
                bars: report
                    .dofs
                    .iter()
                    .zip(&mode.mass_weighted)
                    .map(|(dof, value)| (dof.clone(), if largest > 0.0 { value / largest } else { 0.0 }))
                    .collect(),
            }
        })
        .collect();
    // √M, not `M^½`: the figure has no markup for a superscript.
    let title = format!("{}: undamped mode shapes, (√M φ)ᵢ scaled to the largest = 1", report.model);
    plot::bar_panels(&title, "(√M φ)ᵢ / largest", &panels, 3)
}

/// The accuracy estimate as the text under the tables.
/// A damped root's error bound relative to |λ|.
fn relative_error(mode: &DampedModeEntry) -> f64 {
    let [re, im] = mode.eigenvalue;
    let size = re.hypot(im);
    if size > 0.0 { mode.eigenvalue_error / size } else { mode.eigenvalue_error }
}

fn accuracy_text(report: &ModesReport) -> String {
    // The mode with the largest finite value, and the value (0 if none).
    let worst = |values: &mut dyn Iterator<Item = Option<f64>>| {
        values
            .enumerate()
            .filter_map(|(k, v)| v.filter(|v| v.is_finite()).map(|v| (k, v)))
            .fold((0, 0.0f64), |best, (k, v)| if v > best.1 { (k, v) } else { best })
    };
    let (k, error) = worst(&mut report.modes.iter().map(|mode| Some(mode.omega_relative_error_estimate)));
    let (j, condition) = worst(&mut report.modes.iter().map(|mode| mode.shape_condition));
    let repeated: Vec<String> = report
        .modes
        .iter()
        .filter(|mode| mode.repeated_frequency)
        .map(|mode| mode.mode.to_string())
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

/// "body.bounce 60%, body.pitch 38%".
fn dominant(mode: &ModeEntry) -> String {
    mode.dominant_dofs
        .iter()
        .map(|dominant| format!("{} {:.0}%", dominant.dof, 100.0 * dominant.share))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The table's title, with the model's name as `name` shows it.
fn heading(report: &ModesReport, name: impl Fn(&str) -> String) -> String {
    let damping = match (&report.damped_modes, report.paired(), report.classically_damped) {
        (None, _, _) => "undamped",
        (Some(_), true, Some(true)) => "classically damped: ζ of each mode",
        (Some(_), false, Some(true)) => "classically damped: damped modes listed separately",
        (Some(_), true, _) => "ζ from the damped mode of the same shape",
        (Some(_), false, _) => "damped modes listed separately",
    };
    format!("Natural frequencies of {} ({} DOFs; {damping})", name(&report.model), report.dofs.len())
}

fn text(report: &ModesReport) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}\n", heading(report, |name| format!("`{name}`")));
    let damped = report.paired();
    let mut headers = vec!["mode", "f [Hz]", "ω [rad/s]"];
    if damped {
        headers.push("ζ");
    }
    headers.extend(["dominant DOFs (share of kinetic energy)", "description"]);
    let mut table = Table::new(headers.clone())
        .align(headers.len() - 2, railmodal_output::table::Align::Left)
        .align(headers.len() - 1, railmodal_output::table::Align::Left)
        .align(0, railmodal_output::table::Align::Right);
    for mode in &report.modes {
        let mut cells =
            vec![mode.mode.to_string(), significant(mode.frequency_hz, 5), significant(mode.omega_rad_s, 5)];
        if let Some(zeta) = mode.damping_ratio {
            cells.push(format!("{zeta:.4}"));
        }
        cells.push(dominant(mode));
        cells.push(mode.description.clone());
        table.row(cells);
    }
    table.render(&mut out);
    out.push_str(&accuracy_text(report));
    let nodal: Vec<String> = report
        .modes
        .iter()
        .flat_map(|mode| {
            mode.nodal_lines.iter().map(move |line| {
                let [x, y, dx, dy] =
                    [line.point[0], line.point[1], line.direction[0], line.direction[1]].map(fixed3);
                format!("mode {}: {} through ({x}, {y}) m along ({dx}, {dy})", mode.mode, line.body)
            })
        })
        .collect();
    if !nodal.is_empty() {
        let _ = writeln!(out, "\nNodal lines (where a body does not move vertically) crossing the bodies:");
        for line in nodal {
            let _ = writeln!(out, "  {line}");
        }
    }
    if let Some(damped) = &report.damped_modes {
        let _ = writeln!(out, "\nDamped modes (state space, any damping):");
        let mut table = Table::new(["mode", "f_n [Hz]", "f_d [Hz]", "ζ", "kind"])
            .align(0, railmodal_output::table::Align::Right);
        for mode in damped {
            table.row(vec![
                mode.mode.to_string(),
                significant(mode.natural_frequency_hz, 5),
                significant(mode.damped_frequency_hz, 5),
                format!("{:.4}", mode.damping_ratio),
                match (mode.nearly_defective, mode.real) {
                    (true, _) => "nearly defective (Schur block)",
                    (false, true) => "overdamped (real root)",
                    (false, false) => "oscillatory",
                }
                .to_owned(),
            ]);
        }
        table.render(&mut out);
        let defective: Vec<String> =
            damped.iter().filter(|mode| mode.nearly_defective).map(|mode| mode.mode.to_string()).collect();
        if !defective.is_empty() {
            let _ = writeln!(
                out,
                "Modes {} are nearly defective (at or near critical damping: no separate eigenvectors); their shapes \
                 are Schur vectors, and the time response keeps them whole as a block",
                defective.join(", ")
            );
        }
        if let Some(worst) = damped.iter().max_by(|a, b| relative_error(a).total_cmp(&relative_error(b))) {
            let _ = writeln!(
                out,
                "Accuracy: λ to about {} relative (worst: mode {}; a posteriori, per root, on the quadratic eigenproblem)",
                significant(relative_error(worst), 2),
                worst.mode
            );
        }
        // What the closed form will make of the damped modes: the response
        // loses about log₁₀ κ digits, or it refuses them.
        match (report.damped_eigenvector_condition, &report.closed_form_refusal) {
            (Some(condition), _) => {
                let _ = writeln!(
                    out,
                    "Eigenvector matrix of the damped modes: condition κ = {} (time responses keep about {:.0} of 16 digits)",
                    significant(condition, 3),
                    16.0 - condition.log10().max(0.0)
                );
            }
            (None, Some(refusal)) => {
                let _ = writeln!(out, "The closed-form response cannot use these modes: {refusal}");
            }
            (None, None) => {}
        }
    }
    out
}

/// Three decimals, without a sign on a rounded zero.
fn fixed3(value: f64) -> String {
    let text = format!("{value:.3}");
    if text == "-0.000" { "0.000".to_owned() } else { text }
}

fn markdown(report: &ModesReport) -> String {
    let mut out = String::new();
    // Names are the user's: escaped, so that a backtick or `<` in one
    // cannot close a span or open raw HTML (no code span: it would show
    // the escapes).
    let _ = writeln!(out, "{}\n", heading(report, |name| format!("*{}*", markdown_escape(name))));
    let damped = report.paired();
    let zeta_header = if damped { " ζ |" } else { "" };
    let zeta_rule = if damped { "---:|" } else { "" };
    let _ = writeln!(
        out,
        "| mode | f [Hz] | ω [rad/s] |{zeta_header} dominant DOFs (energy share) | description |"
    );
    let _ = writeln!(out, "|---:|---:|---:|{zeta_rule}---|---|");
    for mode in &report.modes {
        let zeta = mode.damping_ratio.map_or_else(String::new, |z| format!(" {z:.4} |"));
        let _ = writeln!(
            out,
            "| {} | {} | {} |{zeta} {} | {} |",
            mode.mode,
            significant(mode.frequency_hz, 5),
            significant(mode.omega_rad_s, 5),
            markdown_escape(&dominant(mode)),
            markdown_escape(&mode.description)
        );
    }
    if let (Some(damped), false) = (&report.damped_modes, report.paired()) {
        let _ =
            writeln!(out, "\n| damped mode | f_n [Hz] | f_d [Hz] | ζ | kind |\n|---:|---:|---:|---:|---|");
        for mode in damped {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {:.4} | {} |",
                mode.mode,
                significant(mode.natural_frequency_hz, 5),
                significant(mode.damped_frequency_hz, 5),
                mode.damping_ratio,
                if mode.real { "overdamped" } else { "oscillatory" }
            );
        }
    }
    out
}

fn latex(report: &ModesReport) -> String {
    let mut out = String::new();
    let damped = report.paired();
    let _ = writeln!(out, "% {}", latex_escape(&heading(report, |name| format!("`{name}`"))));
    let _ = writeln!(out, "\\begin{{tabular}}{{r r r{} l}}", if damped { " r" } else { "" });
    let _ = writeln!(out, "\\hline");
    let _ = writeln!(
        out,
        "Mode & $f$ [Hz] & $\\omega$ [rad/s]{} & Description \\\\",
        if damped { " & $\\zeta$" } else { "" }
    );
    let _ = writeln!(out, "\\hline");
    for mode in &report.modes {
        let zeta = mode.damping_ratio.map_or_else(String::new, |z| format!(" & {z:.4}"));
        let _ = writeln!(
            out,
            "{} & {} & {}{zeta} & {} \\\\",
            mode.mode,
            significant(mode.frequency_hz, 5),
            significant(mode.omega_rad_s, 5),
            latex_escape(&mode.description)
        );
    }
    let _ = writeln!(out, "\\hline");
    let _ = writeln!(out, "\\end{{tabular}}");
    out
}

fn csv(report: &ModesReport) -> String {
    let mut out = String::from("mode,frequency_hz,omega_rad_s,damping_ratio,description");
    for name in &report.dofs {
        let _ = write!(out, ",share_{}", csv_field(name));
    }
    for name in &report.dofs {
        let _ = write!(out, ",shape_{}", csv_field(name));
    }
    out.push('\n');
    for mode in &report.modes {
        let zeta = mode.damping_ratio.map_or_else(String::new, exact);
        let _ = write!(
            out,
            "{},{},{},{zeta},{}",
            mode.mode,
            exact(mode.frequency_hz),
            exact(mode.omega_rad_s),
            csv_field(&mode.description)
        );
        for share in &mode.dof_shares {
            let _ = write!(out, ",{}", exact(*share));
        }
        for value in &mode.shape {
            let _ = write!(out, ",{}", exact(*value));
        }
        out.push('\n');
    }
    out
}
