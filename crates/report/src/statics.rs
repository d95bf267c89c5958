//! What `static` reports: the static equilibrium under gravity.

use railmodal_assembly::{System, static_equilibrium};
use railmodal_model::{DofKind, LinkEnd, Model};
use serde::Serialize;

use crate::ReportError;

/// The static equilibrium of a model under gravity on level track.
/// Serialised, this is `static --format json`; fields are in alphabetical
/// order, the order the keys always had.
#[derive(Clone, Debug, Serialize)]
pub struct StaticReport {
    /// Per DOF, m or rad.
    pub displacement: Vec<f64>,
    /// DOF names.
    pub dofs: Vec<String>,
    /// g, m/s².
    pub gravity: f64,
    /// Every link's static deflection and force.
    pub links: Vec<StaticLink>,
    /// The model's name.
    pub model: String,
    /// The rail links' forces summed, N.
    pub rail_force_sum: f64,
    /// Condition number of the scaled stiffness matrix.
    pub stiffness_condition: f64,
    /// The vehicle's weight, N.
    pub total_weight: f64,
    /// The units of the figures.
    pub units: StaticUnits,
    /// Each DOF's kind (for the units of the renderings).
    #[serde(skip)]
    pub kinds: Vec<DofKind>,
    /// The total mass, kg.
    #[serde(skip)]
    pub mass: f64,
}

/// One link at rest.
#[derive(Clone, Debug, Serialize)]
pub struct StaticLink {
    /// Compression, m.
    pub deflection: f64,
    /// Force, N, positive in compression.
    pub force: f64,
    /// What the lower end is attached to: a body's name or `left rail`.
    pub lower: String,
    /// The link's name.
    pub name: String,
    /// The upper body's name.
    pub upper: String,
    /// Stiffness, N/m.
    #[serde(skip)]
    pub stiffness: f64,
}

/// The units [`StaticReport`]'s figures are in.
#[derive(Clone, Debug, Serialize)]
pub struct StaticUnits {
    /// Of deflections.
    pub deflection: &'static str,
    /// Of displacements.
    pub displacement: &'static str,
    /// Of forces.
    pub force: &'static str,
}

/// What a link's lower end is attached to, for tables and JSON.
pub fn lower_name(model: &Model, lower: LinkEnd) -> String {
    match lower {
        LinkEnd::Body(body) => model.bodies[body].name.clone(),
        LinkEnd::Rail(rail) => format!("{rail} rail"),
    }
}

impl StaticReport {
    /// The static equilibrium of `model`.
    pub fn new(model: &Model) -> Result<Self, ReportError> {
        let system = System::new(model);
        let equilibrium = static_equilibrium(model, &system)?;
        let links = model
            .links
            .iter()
            .zip(&equilibrium.links)
            .map(|(link, load)| StaticLink {
                deflection: load.deflection,
                force: load.force,
                lower: lower_name(model, link.lower),
                name: load.name.clone(),
                upper: model.bodies[link.upper].name.clone(),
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
        Ok(StaticReport {
            displacement: equilibrium.displacement,
            dofs: system.dofs,
            gravity: model.gravity,
            links,
            model: model.name.clone(),
            rail_force_sum,
            stiffness_condition: equilibrium.condition,
            total_weight: model.total_mass() * model.gravity,
            units: StaticUnits {
                deflection: "m",
                displacement: "m (bounce) or rad (roll, pitch)",
                force: "N, positive in compression",
            },
            kinds: model.dofs.iter().map(|dof| dof.kind).collect(),
            mass: model.total_mass(),
        })
    }
}
