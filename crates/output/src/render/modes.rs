//! `modes`: the natural-frequency table, for reading and for papers.

use std::fmt::Write as _;

use railmodal_report::{DampedModeEntry, ModeEntry, ModesReport};

use crate::Format;
use crate::number::significant;
use crate::table::{Align, Cell, Table, escape};

/// `report` as `format` (text, Markdown, CSV, JSON or LaTeX) writes it.
///
/// # Panics
/// For `.npz`, which `modes` does not offer.
pub fn modes(report: &ModesReport, format: Format) -> String {
    match format {
        Format::Text => text(report),
        Format::Markdown => markdown(report),
        Format::Csv => csv(report),
        Format::Json => crate::json::pretty(report),
        Format::Latex => latex(report),
        Format::Npz => super::not_offered("modes", format),
    }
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
    mode_table(report, headers, true).print(Format::Text, &mut out);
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
        let kind = |mode: &DampedModeEntry| match (mode.nearly_defective, mode.real) {
            (true, _) => "nearly defective (Schur block)",
            (false, true) => "overdamped (real root)",
            (false, false) => "oscillatory",
        };
        damped_table(damped, "mode", kind).print(Format::Text, &mut out);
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
    let _ = writeln!(out, "{}\n", heading(report, |name| format!("*{}*", escape(Format::Markdown, name))));
    let mut headers = vec!["mode", "f [Hz]", "ω [rad/s]"];
    if report.paired() {
        headers.push("ζ");
    }
    headers.extend(["dominant DOFs (energy share)", "description"]);
    mode_table(report, headers, true).print(Format::Markdown, &mut out);
    if let (Some(damped), false) = (&report.damped_modes, report.paired()) {
        out.push('\n');
        let kind = |mode: &DampedModeEntry| if mode.real { "overdamped" } else { "oscillatory" };
        // The kind left-aligned here, as a text column.
        damped_table(damped, "damped mode", kind).align(4, Align::Left).print(Format::Markdown, &mut out);
    }
    out
}

/// The modes, one row each: number, frequency, ω, ζ where the modes are
/// paired with damped ones, then (`dominant`) the DOFs that dominate the
/// kinetic energy, and the description.
fn mode_table(report: &ModesReport, headers: Vec<&str>, dominant_column: bool) -> Table {
    let last = headers.len() - 1;
    let mut table = Table::new(headers).align(0, Align::Right).align(last, Align::Left);
    if dominant_column {
        table = table.align(last - 1, Align::Left);
    }
    for mode in &report.modes {
        let mut cells = vec![
            Cell::from(mode.mode),
            Cell::significant(mode.frequency_hz, 5),
            Cell::significant(mode.omega_rad_s, 5),
        ];
        if let Some(zeta) = mode.damping_ratio {
            cells.push(Cell::decimals(zeta, 4));
        }
        if dominant_column {
            cells.push(Cell::name(dominant(mode)));
        }
        cells.push(Cell::name(&mode.description));
        table.row(cells);
    }
    table
}

/// The damped modes of the state space, one row each, `kind` naming what
/// each is.
fn damped_table(
    damped: &[DampedModeEntry],
    first: &str,
    kind: impl Fn(&DampedModeEntry) -> &'static str,
) -> Table {
    let mut table = Table::new([first, "f_n [Hz]", "f_d [Hz]", "ζ", "kind"]).align(0, Align::Right);
    for mode in damped {
        table.row(vec![
            Cell::from(mode.mode),
            Cell::significant(mode.natural_frequency_hz, 5),
            Cell::significant(mode.damped_frequency_hz, 5),
            Cell::decimals(mode.damping_ratio, 4),
            Cell::plain(kind(mode)),
        ]);
    }
    table
}

fn latex(report: &ModesReport) -> String {
    let mut out = String::new();
    let damped = report.paired();
    let _ = writeln!(out, "% {}", escape(Format::Latex, &heading(report, |name| format!("`{name}`"))));
    let mut headers = vec!["Mode", "f [Hz]", "ω [rad/s]"];
    if damped {
        headers.push("ζ");
    }
    headers.push("Description");
    let mut table =
        mode_table(report, headers, false).latex_header(1, "$f$ [Hz]").latex_header(2, "$\\omega$ [rad/s]");
    if damped {
        table = table.latex_header(3, "$\\zeta$");
    }
    table.print(Format::Latex, &mut out);
    out
}

fn csv(report: &ModesReport) -> String {
    let mut headers: Vec<String> =
        ["mode", "frequency_hz", "omega_rad_s", "damping_ratio", "description"].map(String::from).to_vec();
    headers.extend(report.dofs.iter().map(|name| format!("share_{name}")));
    headers.extend(report.dofs.iter().map(|name| format!("shape_{name}")));
    let mut table = Table::new(headers);
    for mode in &report.modes {
        let mut cells = vec![
            Cell::from(mode.mode),
            Cell::exact(mode.frequency_hz),
            Cell::exact(mode.omega_rad_s),
            mode.damping_ratio.map_or(Cell::Empty, Cell::exact),
            Cell::name(&mode.description),
        ];
        cells.extend(mode.dof_shares.iter().chain(&mode.shape).map(|&value| Cell::exact(value)));
        table.row(cells);
    }
    let mut out = String::new();
    table.print(Format::Csv, &mut out);
    out
}
