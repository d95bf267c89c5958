//! `check`: a valid model (and scenario) summarised.

use std::fmt::Write as _;

use railmodal_report::{CheckQuantity, CheckReport};

use crate::Format;
use crate::number::significant;
use crate::table::{Align, Cell, Table};

/// `report` on the model file `file` as `format` (text or JSON) writes it.
///
/// # Panics
/// For the formats `check` does not offer.
pub fn check(report: &CheckReport, file: &str, format: Format) -> String {
    match format {
        Format::Text => text(file, report),
        Format::Json => crate::json::pretty(report),
        Format::Markdown | Format::Latex | Format::Csv | Format::Npz => super::not_offered("check", format),
    }
}

fn quantity(q: &CheckQuantity) -> String {
    match q {
        CheckQuantity::Parameter { parameter, value } => format!("{} ({parameter})", significant(*value, 6)),
        CheckQuantity::Literal(value) => significant(*value, 6),
    }
}

fn text(file: &str, report: &CheckReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: model `{}` is valid",
        railmodal_report::diagnostic::visible_line(file),
        report.model
    );
    let _ = writeln!(out, "\n{}: {}", counted(report.dofs.len(), "DOF", "DOFs"), report.dofs.join(", "));

    let _ = writeln!(out, "\nBodies, with their loads combined (centre of mass and inertia about it):");
    let mut bodies = Table::new([
        "body",
        "DOFs",
        "m [kg]",
        "X [m]",
        "Y [m]",
        "Z [m]",
        "Jx [kg·m²]",
        "Jy [kg·m²]",
        "Dxy [kg·m²]",
        "loads",
    ])
    .align(1, Align::Left);
    for body in &report.bodies {
        bodies.row(vec![
            Cell::name(&body.name),
            Cell::name(body.dofs.join("+")),
            Cell::significant(body.mass, 6),
            Cell::significant(body.centre_of_mass[0], 4),
            Cell::significant(body.centre_of_mass[1], 4),
            Cell::significant(body.centre_of_mass[2], 4),
            Cell::significant(body.jx, 6),
            Cell::significant(body.jy, 6),
            Cell::significant(body.dxy, 6),
            Cell::from(body.loads.len()),
        ]);
    }
    bodies.print(Format::Text, &mut out);

    let springs = report.links.iter().filter(|link| link.stiffness.value() > 0.0).count();
    let dampers = report.links.iter().filter(|link| link.damping.value() > 0.0).count();
    let _ = writeln!(
        out,
        "\n{} ({springs} with springs, {dampers} with dampers):",
        counted(report.links.len(), "link", "links")
    );
    let mut links = Table::new(["link", "x [m]", "y [m]", "upper", "lower", "k [N/m]", "b [N·s/m]"])
        .align(3, Align::Left)
        .align(4, Align::Left);
    for link in &report.links {
        links.row(vec![
            Cell::name(&link.name),
            Cell::significant(link.at[0], 4),
            Cell::significant(link.at[1], 4),
            Cell::name(&link.upper),
            Cell::name(&link.lower),
            Cell::name(quantity(&link.stiffness)),
            Cell::name(quantity(&link.damping)),
        ]);
    }
    links.print(Format::Text, &mut out);

    let _ = writeln!(
        out,
        "\n{} (rail links, the columns of Ke and Be): {}",
        counted(report.inputs.len(), "input", "inputs"),
        if report.inputs.is_empty() { "none".to_owned() } else { report.inputs.join(", ") }
    );
    if !report.sensors.is_empty() {
        let names: Vec<String> = report
            .sensors
            .iter()
            .map(|s| match &s.lower {
                None => format!("{} on {} at ({}, {})", s.name, s.body, s.at[0], s.at[1]),
                Some(lower) => format!("{} from {lower} to {} at ({}, {})", s.name, s.body, s.at[0], s.at[1]),
            })
            .collect();
        let _ = writeln!(out, "{} sensors: {}", report.sensors.len(), names.join("; "));
    }
    if !report.parameters.is_empty() {
        let _ = writeln!(out, "Parameters: {}", parameter_list(&report.parameters));
    }
    let _ = writeln!(
        out,
        "Total mass {} kg; the static equilibrium under gravity exists.",
        significant(report.total_mass, 6)
    );

    if let Some(scenario) = &report.scenario {
        let _ = writeln!(
            out,
            "\nScenario `{}` is valid: {} m/s from s = {} m, {} s sampled every {} s ({} samples).",
            scenario.name, scenario.speed, scenario.start, scenario.duration, scenario.step, scenario.samples
        );
        if !scenario.parameters.is_empty() {
            let _ = writeln!(out, "Parameters of the scenario: {}", parameter_list(&scenario.parameters));
        }
        let mut inputs =
            Table::new(["input", "rail", "breakpoints", "first [s]", "last [s]", "largest |h| [mm]"])
                .align(1, Align::Left);
        for input in &scenario.inputs {
            let time = |t: Option<&f64>| t.map_or_else(|| Cell::plain("-"), |&t| Cell::significant(t, 5));
            inputs.row(vec![
                Cell::name(&input.link),
                Cell::name(&input.rail),
                Cell::from(input.breakpoints.len()),
                time(input.breakpoints.first()),
                time(input.breakpoints.last()),
                Cell::significant(input.largest_height * 1e3, 4),
            ]);
        }
        inputs.print(Format::Text, &mut out);
        let late = scenario
            .inputs
            .iter()
            .flat_map(|input| &input.breakpoints)
            .filter(|&&t| t > scenario.duration)
            .count();
        if late > 0 {
            let _ = writeln!(
                out,
                "Note: {late} breakpoints fall after the end of the record ({} s).",
                scenario.duration
            );
        }
    }
    out
}

/// "k_s = 1.2e6, m_b = 9000": a file's parameters and their values.
fn parameter_list(parameters: &[(String, f64)]) -> String {
    let names: Vec<String> =
        parameters.iter().map(|(name, value)| format!("{name} = {}", significant(*value, 6))).collect();
    names.join(", ")
}

/// "1 input", "4 inputs".
fn counted(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}
