//! `railmodal static MODEL`: static equilibrium under gravity.

use std::fmt::Write as _;
use std::path::Path;

use railmodal_assembly::{StaticEquilibrium, System, static_equilibrium};
use railmodal_model::{DofKind, Model};
use serde::Serialize;

use crate::cli::Format;
use crate::commands::{json_text, lower_name, readable_unit};
use crate::format::{Table, csv_field, exact, significant};
use crate::input::{self, Failure};

pub(crate) fn run(path: &Path, format: Format) -> Result<String, Failure> {
    let loaded = input::model(path)?;
    let model = &loaded.model;
    let system = System::new(model);
    let equilibrium = static_equilibrium(model, &system).map_err(|error| loaded.failure(error))?;
    let report = Report::new(model, &system, &equilibrium);
    Ok(match format {
        Format::Text => report.text(),
        Format::Json => json_text(&report),
        Format::Csv => report.csv(),
    })
}

/// What `static` reports, once: JSON is its serialisation, text and CSV
/// are renderings of it. Fields are in alphabetical order, the order the
/// JSON had before it was typed (the keys are a contract, the order kept
/// so that the output is unchanged byte for byte).
#[derive(Serialize)]
struct Report<'a> {
    /// Per DOF, m or rad.
    displacement: &'a [f64],
    /// DOF names.
    dofs: &'a [String],
    gravity: f64,
    links: Vec<LinkReport<'a>>,
    model: &'a str,
    /// The rail links' forces summed, N.
    rail_force_sum: f64,
    stiffness_condition: f64,
    /// The vehicle's weight, N.
    total_weight: f64,
    units: Units,
    /// Each DOF's kind (for the units of the renderings).
    #[serde(skip)]
    kinds: Vec<DofKind>,
    /// The total mass, kg.
    #[serde(skip)]
    mass: f64,
}

#[derive(Serialize)]
struct LinkReport<'a> {
    deflection: f64,
    force: f64,
    lower: String,
    name: &'a str,
    upper: &'a str,
    #[serde(skip)]
    stiffness: f64,
}

#[derive(Serialize)]
struct Units {
    deflection: &'static str,
    displacement: &'static str,
    force: &'static str,
}

impl<'a> Report<'a> {
    fn new(model: &'a Model, system: &'a System, equilibrium: &'a StaticEquilibrium) -> Self {
        let links = model
            .links
            .iter()
            .zip(&equilibrium.links)
            .map(|(link, load)| LinkReport {
                deflection: load.deflection,
                force: load.force,
                lower: lower_name(model, link.lower),
                name: &load.name,
                upper: &model.bodies[link.upper].name,
                stiffness: link.stiffness.value,
            })
            .collect();
        let rail_force_sum = model
            .links
            .iter()
            .zip(&equilibrium.links)
            .filter(|(link, _)| link.rail().is_some())
            .map(|(_, load)| load.force)
            .sum();
        Report {
            displacement: &equilibrium.displacement,
            dofs: &system.dofs,
            gravity: model.gravity,
            links,
            model: &model.name,
            rail_force_sum,
            stiffness_condition: equilibrium.condition,
            total_weight: model.total_mass() * model.gravity,
            units: Units {
                deflection: "m",
                displacement: "m (bounce) or rad (roll, pitch)",
                force: "N, positive in compression",
            },
            kinds: model.dofs.iter().map(|dof| dof.kind).collect(),
            mass: model.total_mass(),
        }
    }

    fn text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Static equilibrium of `{}` under gravity (g = {} m/s²) on level track\n",
            self.model, self.gravity
        );
        let mut dofs = Table::new(["DOF", "displacement", "unit"]).align(2, crate::format::Align::Left);
        for ((name, &kind), &value) in self.dofs.iter().zip(&self.kinds).zip(self.displacement) {
            let (unit, factor) = readable_unit(kind);
            dofs.row(vec![name.clone(), significant(value * factor, 5), unit]);
        }
        dofs.render(&mut out);
        out.push('\n');
        let mut links = Table::new(["link", "upper", "lower", "k [kN/m]", "deflection [mm]", "force [kN]"])
            .align(1, crate::format::Align::Left)
            .align(2, crate::format::Align::Left);
        for link in &self.links {
            links.row(vec![
                link.name.to_owned(),
                link.upper.to_owned(),
                link.lower.clone(),
                significant(link.stiffness / 1e3, 5),
                significant(link.deflection * 1e3, 5),
                significant(link.force / 1e3, 5),
            ]);
        }
        links.render(&mut out);
        let _ = writeln!(
            out,
            "\nRail links carry {} kN in all; the vehicle weighs {} kN ({} kg).",
            significant(self.rail_force_sum / 1e3, 6),
            significant(self.total_weight / 1e3, 6),
            significant(self.mass, 6),
        );
        let _ = writeln!(
            out,
            "Condition number of the scaled stiffness matrix: {}",
            significant(self.stiffness_condition, 3)
        );
        out
    }

    fn csv(&self) -> String {
        let mut out = String::from("quantity,name,value,unit\n");
        for ((name, kind), &value) in self.dofs.iter().zip(&self.kinds).zip(self.displacement) {
            let _ = writeln!(out, "displacement,{},{},{}", csv_field(name), exact(value), kind.unit());
        }
        for link in &self.links {
            let _ = writeln!(out, "deflection,{},{},m", csv_field(link.name), exact(link.deflection));
            let _ = writeln!(out, "force,{},{},N", csv_field(link.name), exact(link.force));
        }
        let _ = writeln!(out, "total_weight,,{},N", exact(self.total_weight));
        out
    }
}
