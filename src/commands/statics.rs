//! `railmodal static MODEL`: static equilibrium under gravity.

use std::fmt::Write as _;
use std::path::Path;

use railmodal_assembly::{StaticEquilibrium, System, static_equilibrium};
use railmodal_model::Model;
use serde_json::json;

use crate::cli::Format;
use crate::commands::{json_text, lower_name, readable_unit};
use crate::format::{Table, csv_field, exact, significant};
use crate::input::{self, Failure};

pub(crate) fn run(path: &Path, format: Format) -> Result<String, Failure> {
    let loaded = input::model(path)?;
    let model = &loaded.model;
    let system = System::new(model);
    let equilibrium = static_equilibrium(model, &system).map_err(|error| loaded.failure(error))?;
    Ok(match format {
        Format::Text => text(model, &system, &equilibrium),
        Format::Json => json_text(&json(model, &system, &equilibrium)),
        Format::Csv => csv(model, &system, &equilibrium),
    })
}

fn rail_force_sum(model: &Model, equilibrium: &StaticEquilibrium) -> f64 {
    model
        .links
        .iter()
        .zip(&equilibrium.links)
        .filter(|(link, _)| link.rail().is_some())
        .map(|(_, load)| load.force)
        .sum()
}

fn text(model: &Model, system: &System, equilibrium: &StaticEquilibrium) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Static equilibrium of `{}` under gravity (g = {} m/s²) on level track\n",
        model.name, model.gravity
    );
    let mut dofs = Table::new(["DOF", "displacement", "unit"]).align(2, crate::format::Align::Left);
    for ((name, dof), &value) in system.dofs.iter().zip(&model.dofs).zip(&equilibrium.displacement) {
        let (unit, factor) = readable_unit(dof.kind);
        dofs.row(vec![name.clone(), significant(value * factor, 5), unit]);
    }
    dofs.render(&mut out);
    out.push('\n');
    let mut links = Table::new(["link", "upper", "lower", "k [kN/m]", "deflection [mm]", "force [kN]"])
        .align(1, crate::format::Align::Left)
        .align(2, crate::format::Align::Left);
    for (link, load) in model.links.iter().zip(&equilibrium.links) {
        links.row(vec![
            link.name.clone(),
            model.bodies[link.upper].name.clone(),
            lower_name(model, link.lower),
            significant(link.stiffness.value / 1e3, 5),
            significant(load.deflection * 1e3, 5),
            significant(load.force / 1e3, 5),
        ]);
    }
    links.render(&mut out);
    let weight = model.total_mass() * model.gravity;
    let _ = writeln!(
        out,
        "\nRail links carry {} kN in all; the vehicle weighs {} kN ({} kg).",
        significant(rail_force_sum(model, equilibrium) / 1e3, 6),
        significant(weight / 1e3, 6),
        significant(model.total_mass(), 6),
    );
    let _ = writeln!(
        out,
        "Condition number of the scaled stiffness matrix: {}",
        significant(equilibrium.condition, 3)
    );
    out
}

fn json(model: &Model, system: &System, equilibrium: &StaticEquilibrium) -> serde_json::Value {
    let links: Vec<_> = model
        .links
        .iter()
        .zip(&equilibrium.links)
        .map(|(link, load)| {
            json!({
                "name": load.name,
                "upper": model.bodies[link.upper].name,
                "lower": lower_name(model, link.lower),
                "deflection": load.deflection,
                "force": load.force,
            })
        })
        .collect();
    json!({
        "model": model.name,
        "gravity": model.gravity,
        "dofs": system.dofs,
        "displacement": equilibrium.displacement,
        "links": links,
        "total_weight": model.total_mass() * model.gravity,
        "rail_force_sum": rail_force_sum(model, equilibrium),
        "stiffness_condition": equilibrium.condition,
        "units": { "displacement": "m (bounce) or rad (roll, pitch)", "deflection": "m", "force": "N, positive in compression" },
    })
}

fn csv(model: &Model, system: &System, equilibrium: &StaticEquilibrium) -> String {
    let mut out = String::from("quantity,name,value,unit\n");
    for ((name, dof), &value) in system.dofs.iter().zip(&model.dofs).zip(&equilibrium.displacement) {
        let _ = writeln!(out, "displacement,{},{},{}", csv_field(name), exact(value), dof.kind.unit());
    }
    for load in &equilibrium.links {
        let _ = writeln!(out, "deflection,{},{},m", csv_field(&load.name), exact(load.deflection));
        let _ = writeln!(out, "force,{},{},N", csv_field(&load.name), exact(load.force));
    }
    let _ = writeln!(out, "total_weight,,{},N", exact(model.total_mass() * model.gravity));
    out
}
