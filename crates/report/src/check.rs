//! What `check` reports: a valid model (and scenario) summarised.

use std::collections::BTreeMap;

use railmodal_assembly::System;
use railmodal_model::{Model, Quantity, Scenario};
use serde::Serialize;

use crate::{ReportError, lower_name};

/// A model that is valid and has a static equilibrium, summarised: DOFs,
/// bodies with their combined mass properties, links, inputs, sensors,
/// parameters, and a scenario when one is given. Serialised, this is
/// `check --format json` (fields in alphabetical order, the order the keys
/// always had).
#[derive(Clone, Debug, Serialize)]
pub struct CheckReport {
    /// Every body with its loads combined.
    pub bodies: Vec<CheckBody>,
    /// DOF names.
    pub dofs: Vec<String>,
    /// The rail links' names (the inputs).
    pub inputs: Vec<String>,
    /// Every link.
    pub links: Vec<CheckLink>,
    /// The model's name.
    pub model: String,
    /// The named parameters and their values, in the model's order (the
    /// JSON object's keys are sorted).
    #[serde(serialize_with = "sorted")]
    pub parameters: Vec<(String, f64)>,
    /// The scenario, when one was checked (`null` otherwise).
    pub scenario: Option<CheckScenario>,
    /// Every sensor.
    pub sensors: Vec<CheckSensor>,
    /// The total mass, kg.
    pub total_mass: f64,
    /// Always true: an invalid model has no report.
    pub valid: bool,
}

/// One body, its loads combined.
#[derive(Clone, Debug, Serialize)]
pub struct CheckBody {
    /// The combined centre of mass (X, Y, Z), m.
    pub centre_of_mass: [f64; 3],
    /// Its DOFs (`bounce`, `roll`, `pitch`).
    pub dofs: Vec<&'static str>,
    /// Product of inertia about the combined centre of mass, kg·m².
    pub dxy: f64,
    /// Roll inertia about the combined centre of mass, kg·m².
    pub jx: f64,
    /// Pitch inertia about the combined centre of mass, kg·m².
    pub jy: f64,
    /// The loads' names.
    pub loads: Vec<String>,
    /// The combined mass, kg.
    pub mass: f64,
    /// The body's name.
    pub name: String,
}

/// A number, with the parameter it comes from if any.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum CheckQuantity {
    /// A literal number.
    Literal(f64),
    /// A parameter's value.
    Parameter {
        /// The parameter.
        parameter: String,
        /// Its value.
        value: f64,
    },
}

fn sorted<S: serde::Serializer>(pairs: &[(String, f64)], serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_map(pairs.iter().map(|(name, value)| (name, value)).collect::<BTreeMap<_, _>>())
}

impl CheckQuantity {
    fn new(quantity: &Quantity) -> Self {
        match &quantity.parameter {
            Some(name) => CheckQuantity::Parameter { parameter: name.clone(), value: quantity.value },
            None => CheckQuantity::Literal(quantity.value),
        }
    }

    /// The number.
    pub fn value(&self) -> f64 {
        match *self {
            CheckQuantity::Literal(value) | CheckQuantity::Parameter { value, .. } => value,
        }
    }
}

/// One link.
#[derive(Clone, Debug, Serialize)]
pub struct CheckLink {
    /// Its plan position (x, y), m.
    pub at: [f64; 2],
    /// Damping, N·s/m.
    pub damping: CheckQuantity,
    /// What the lower end is attached to.
    pub lower: String,
    /// The link's name.
    pub name: String,
    /// Stiffness, N/m.
    pub stiffness: CheckQuantity,
    /// The upper body's name.
    pub upper: String,
}

/// One sensor.
#[derive(Clone, Debug, Serialize)]
pub struct CheckSensor {
    /// Its plan position (x, y), m.
    pub at: [f64; 2],
    /// The body it is on (a relative sensor's upper body).
    pub body: String,
    /// A relative sensor's lower end: a body's name or `left rail`; absent
    /// for a point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lower: Option<String>,
    /// The sensor's name.
    pub name: String,
}

/// A valid scenario, summarised.
#[derive(Clone, Debug, Serialize)]
pub struct CheckScenario {
    /// The record's length, s.
    pub duration: f64,
    /// Each rail link's input.
    pub inputs: Vec<CheckInput>,
    /// The scenario's name.
    pub name: String,
    /// Its named numbers and their values, in the file's order.
    pub parameters: Vec<(String, f64)>,
    /// Samples of the grid.
    pub samples: usize,
    /// The speed, m/s.
    pub speed: f64,
    /// The track position of the vehicle origin at t = 0, m.
    pub start: f64,
    /// The sampling step, s.
    pub step: f64,
}

/// The input under one rail link.
#[derive(Clone, Debug, Serialize)]
pub struct CheckInput {
    /// The times of its breakpoints in the record (0 ≤ t ≤ duration), s.
    pub breakpoints: Vec<f64>,
    /// The rail link's name.
    pub link: String,
    /// `left` or `right`.
    #[serde(skip)]
    pub rail: String,
    /// The largest |h| either side of any breakpoint, m.
    #[serde(skip)]
    pub largest_height: f64,
}

impl CheckReport {
    /// `model` (and `scenario`) summarised, once the static equilibrium is
    /// known to exist (a model is only usable if it does).
    pub fn new(model: &Model, scenario: Option<&Scenario>) -> Result<Self, ReportError> {
        let system = System::new(model);
        crate::usable(model, &system)?;
        let scenario = scenario.map(|scenario| {
            let signals = scenario.record_signals(model);
            CheckScenario {
                parameters: scenario.parameters.iter().map(|p| (p.name.clone(), p.value)).collect(),
                duration: scenario.duration,
                inputs: model
                    .rail_links()
                    .into_iter()
                    .zip(&signals)
                    .map(|(index, signal)| {
                        let link = &model.links[index];
                        let knots = signal.knots();
                        CheckInput {
                            breakpoints: knots.iter().map(|k| k.at).filter(|&t| t >= 0.0).collect(),
                            link: link.name.clone(),
                            rail: link.rail().map_or_else(String::new, |rail| rail.to_string()),
                            largest_height: knots
                                .iter()
                                .map(|k| k.before.abs().max(k.after.abs()))
                                .fold(0.0, f64::max),
                        }
                    })
                    .collect(),
                name: scenario.name.clone(),
                samples: scenario.sample_count(),
                speed: scenario.speed,
                start: scenario.start,
                step: scenario.step,
            }
        });
        Ok(CheckReport {
            bodies: model
                .bodies
                .iter()
                .map(|body| {
                    let p = &body.mass_properties;
                    CheckBody {
                        centre_of_mass: p.centre_of_mass,
                        dofs: body.dofs.kinds().map(|kind| kind.as_str()).collect(),
                        dxy: p.dxy,
                        jx: p.jx,
                        jy: p.jy,
                        loads: body.loads.iter().map(|load| load.name.clone()).collect(),
                        mass: p.mass,
                        name: body.name.clone(),
                    }
                })
                .collect(),
            dofs: system.dofs,
            inputs: system.inputs,
            links: model
                .links
                .iter()
                .map(|link| CheckLink {
                    at: [link.at[0].value, link.at[1].value],
                    damping: CheckQuantity::new(&link.damping),
                    lower: lower_name(model, link.lower),
                    name: link.name.clone(),
                    stiffness: CheckQuantity::new(&link.stiffness),
                    upper: model.bodies[link.upper].name.clone(),
                })
                .collect(),
            model: model.name.clone(),
            parameters: model.parameters.iter().map(|p| (p.name.clone(), p.value)).collect(),
            scenario,
            sensors: model
                .sensors
                .iter()
                .map(|s| CheckSensor {
                    at: [s.at[0].value, s.at[1].value],
                    body: model.bodies[s.body].name.clone(),
                    lower: s.lower.map(|lower| lower_name(model, lower)),
                    name: s.name.clone(),
                })
                .collect(),
            total_mass: model.total_mass(),
            valid: true,
        })
    }
}
