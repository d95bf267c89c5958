//! Named outputs: a DOF, a sensor or a link (its deflection), as the CLI
//! and the response paths name them.

use railmodal_model::Model;

use crate::assemble::{OutputRow, link_deflection_row, sensor_rail_column, sensor_row};
use crate::quantities::Numeric;

/// What a named output measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    /// A generalised coordinate (m or rad).
    Dof,
    /// The vertical displacement of a sensor point (m).
    Sensor,
    /// The deflection of a link, `u_upper − u_lower` (m).
    LinkDeflection,
}

/// A numeric output row with what it is.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedOutput {
    /// The name it was found by.
    pub name: String,
    /// What it measures.
    pub kind: OutputKind,
    /// `y = dofs · q + inputs · h`.
    pub row: OutputRow<f64>,
}

/// The output called `name`: a DOF name (`body.bounce`), then a sensor
/// name, then a link name. (Names are unique within each kind; a DOF name
/// holds a dot, which sensor and link names cannot.)
pub fn named_output(model: &Model, name: &str) -> Option<NamedOutput> {
    let quantities = Numeric::new(model);
    let inputs = model.inputs.len();
    if let Some(index) = model.dof_names().iter().position(|dof| dof == name) {
        let mut dofs = vec![0.0; model.dofs.len()];
        dofs[index] = 1.0;
        let row = OutputRow { dofs, inputs: vec![0.0; inputs] };
        return Some(NamedOutput { name: name.to_owned(), kind: OutputKind::Dof, row });
    }
    if let Some(index) = model.sensors.iter().position(|sensor| sensor.name == name) {
        let mut row = OutputRow { dofs: sensor_row(model, &quantities, index), inputs: vec![0.0; inputs] };
        // Relative to a rail: minus the rail's height under it.
        if let Some(column) = sensor_rail_column(model, index) {
            row.inputs[column] = -1.0;
        }
        return Some(NamedOutput { name: name.to_owned(), kind: OutputKind::Sensor, row });
    }
    let index = model.links.iter().position(|link| link.name == name)?;
    Some(NamedOutput {
        name: name.to_owned(),
        kind: OutputKind::LinkDeflection,
        row: link_deflection_row(model, &quantities, index),
    })
}

/// Every output name of the model, DOFs first, then sensors, then links.
pub fn output_names(model: &Model) -> Vec<String> {
    let mut names = model.dof_names();
    names.extend(model.sensors.iter().map(|sensor| sensor.name.clone()));
    names.extend(model.links.iter().map(|link| link.name.clone()));
    names
}
