//! The equations of motion `M q'' + B q' + K q = Ke h(t) + Be h'(t) + g`,
//! assembled once for any [`Scalar`].
//!
//! Lagrange's equations with the kinetic energy of docs/format.md ("Conventions") give M; each
//! link contributes `½ k δ²` to the potential energy and `½ b δ'²` to the
//! dissipation function, where `δ = G q − h` is its deflection and G the row
//! that maps the DOFs to the relative vertical motion of its two ends. So
//! `K = Σ k GᵀG`, `B = Σ b GᵀG`, and a rail link r adds `k Gᵀ` as column r of
//! Ke and `b Gᵀ` as column r of Be.

use railmodal_model::{DofKind, LinkEnd, Model};

use crate::matrix::Matrix;
use crate::quantities::Quantities;
use crate::scalar::Scalar;

/// The assembled equations of motion of a model, in any scalar type.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembled<T> {
    /// Mass matrix M (n × n).
    pub mass: Matrix<T>,
    /// Damping matrix B (n × n).
    pub damping: Matrix<T>,
    /// Stiffness matrix K (n × n).
    pub stiffness: Matrix<T>,
    /// Ke (n × r): the generalised force of the rail heights h.
    pub input_stiffness: Matrix<T>,
    /// Be (n × r): the generalised force of the rail height rates h'.
    pub input_damping: Matrix<T>,
    /// The generalised force of gravity (n): `−m g` on each bounce DOF.
    pub gravity: Vec<T>,
}

/// A linear output `y = dofs · q + inputs · h`.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputRow<T> {
    /// Coefficients of the DOFs (n).
    pub dofs: Vec<T>,
    /// Coefficients of the rail heights (r); all zero for a point of a body.
    pub inputs: Vec<T>,
}

/// The index in q of each DOF of each body.
fn dof_index(model: &Model, body: usize, kind: DofKind) -> Option<usize> {
    model.dofs.iter().position(|dof| dof.body == body && dof.kind == kind)
}

/// The row that maps q to the vertical displacement of plan point (x, y) of
/// body `body`: `u = w + (y − Y) φx − (x − X) φy` (docs/format.md, "Conventions").
pub fn point_row<Q: Quantities>(
    model: &Model,
    quantities: &Q,
    body: usize,
    x: Q::Scalar,
    y: Q::Scalar,
) -> Vec<Q::Scalar> {
    let mut row = vec![Q::Scalar::zero(); model.dofs.len()];
    if let Some(index) = dof_index(model, body, DofKind::Bounce) {
        row[index] = Q::Scalar::from_f64(1.0);
    }
    if let Some(index) = dof_index(model, body, DofKind::Roll) {
        row[index] = y - quantities.body_centre(body, 1);
    }
    if let Some(index) = dof_index(model, body, DofKind::Pitch) {
        row[index] = quantities.body_centre(body, 0) - x;
    }
    row
}

/// The deflection of link `link`, `δ = u_upper − u_lower` with u_lower the
/// rail height for a rail link.
pub fn link_deflection_row<Q: Quantities>(
    model: &Model,
    quantities: &Q,
    link: usize,
) -> OutputRow<Q::Scalar> {
    let spec = &model.links[link];
    let x = || quantities.link_position(link, 0);
    let y = || quantities.link_position(link, 1);
    let mut dofs = point_row(model, quantities, spec.upper, x(), y());
    let mut inputs = vec![Q::Scalar::zero(); model.inputs.len()];
    match spec.lower {
        LinkEnd::Body(lower) => {
            let lower_row = point_row(model, quantities, lower, x(), y());
            for (entry, lower_entry) in dofs.iter_mut().zip(lower_row) {
                if !lower_entry.is_zero() {
                    *entry = entry.clone() - lower_entry;
                }
            }
        }
        LinkEnd::Rail(_) => {
            let column = rail_column(model, link);
            inputs[column] = Q::Scalar::from_f64(-1.0);
        }
    }
    OutputRow { dofs, inputs }
}

/// The DOF part of sensor `sensor`'s output: a point's vertical
/// displacement, or a relative sensor's `u_upper − u_lower` (a rail below
/// adds `−h` under the rail link at its x: [`sensor_rail_column`]).
pub fn sensor_row<Q: Quantities>(model: &Model, quantities: &Q, sensor: usize) -> Vec<Q::Scalar> {
    let spec = &model.sensors[sensor];
    let (x, y) = (quantities.sensor_position(sensor, 0), quantities.sensor_position(sensor, 1));
    let mut row = point_row(model, quantities, spec.body, x.clone(), y.clone());
    if let Some(LinkEnd::Body(lower)) = spec.lower {
        let lower_row = point_row(model, quantities, lower, x, y);
        for (entry, lower_entry) in row.iter_mut().zip(lower_row) {
            if !lower_entry.is_zero() {
                *entry = entry.clone() - lower_entry;
            }
        }
    }
    row
}

/// The input column (index into [`Model::rail_links`]) whose height a
/// sensor relative to a rail subtracts: the rail link of that rail at the
/// sensor's x (validation guarantees one). `None` for any other sensor.
pub fn sensor_rail_column(model: &Model, sensor: usize) -> Option<usize> {
    let spec = &model.sensors[sensor];
    let Some(LinkEnd::Rail(rail)) = spec.lower else { return None };
    let x = spec.at[0].value;
    let link = model.rail_links().into_iter().filter(|&link| model.links[link].rail() == Some(rail)).min_by(
        |&a, &b| (model.links[a].at[0].value - x).abs().total_cmp(&(model.links[b].at[0].value - x).abs()),
    )?;
    Some(rail_column(model, link))
}

/// The input column (index into [`Model::rail_links`]) of rail link `link`.
///
/// # Panics
/// If the link does not stand on a rail.
pub fn rail_column(model: &Model, link: usize) -> usize {
    model.links[link]
        .input
        .unwrap_or_else(|| panic!("link `{}` does not stand on a rail", model.links[link].name))
}

/// Assembles M, B, K, Ke, Be and the gravity vector of `model`.
pub fn assemble<Q: Quantities>(model: &Model, quantities: &Q) -> Assembled<Q::Scalar> {
    let n = model.dofs.len();
    let inputs = model.inputs.len();
    let mut mass = Matrix::zeros(n, n);
    let mut gravity = vec![Q::Scalar::zero(); n];
    for body in 0..model.bodies.len() {
        let bounce = dof_index(model, body, DofKind::Bounce);
        let roll = dof_index(model, body, DofKind::Roll);
        let pitch = dof_index(model, body, DofKind::Pitch);
        if let Some(i) = bounce {
            mass.add_to(i, i, quantities.body_mass(body));
            gravity[i] = -(quantities.body_mass(body) * quantities.gravity());
        }
        if let Some(i) = roll {
            mass.add_to(i, i, quantities.body_jx(body));
        }
        if let Some(i) = pitch {
            mass.add_to(i, i, quantities.body_jy(body));
        }
        if let (Some(i), Some(j)) = (roll, pitch) {
            // T = ½(Jx φx'² + Jy φy'² − 2 Dxy φx' φy').
            mass.add_to(i, j, -quantities.body_dxy(body));
            mass.add_to(j, i, -quantities.body_dxy(body));
        }
    }

    let mut stiffness = Matrix::zeros(n, n);
    let mut damping = Matrix::zeros(n, n);
    let mut input_stiffness = Matrix::zeros(n, inputs);
    let mut input_damping = Matrix::zeros(n, inputs);
    for link in 0..model.links.len() {
        let geometry = link_deflection_row(model, quantities, link).dofs;
        let k = quantities.link_stiffness(link);
        let b = quantities.link_damping(link);
        for i in 0..n {
            if geometry[i].is_zero() {
                continue;
            }
            for j in 0..n {
                if geometry[j].is_zero() {
                    continue;
                }
                let product = geometry[i].clone() * geometry[j].clone();
                if !k.is_zero() {
                    stiffness.add_to(i, j, k.clone() * product.clone());
                }
                if !b.is_zero() {
                    damping.add_to(i, j, b.clone() * product);
                }
            }
        }
        if model.links[link].rail().is_some() {
            let column = rail_column(model, link);
            for i in 0..n {
                if geometry[i].is_zero() {
                    continue;
                }
                if !k.is_zero() {
                    input_stiffness.add_to(i, column, k.clone() * geometry[i].clone());
                }
                if !b.is_zero() {
                    input_damping.add_to(i, column, b.clone() * geometry[i].clone());
                }
            }
        }
    }
    Assembled { mass, damping, stiffness, input_stiffness, input_damping, gravity }
}
