//! Static equilibrium under gravity on level track: `K q = g`.

use faer::{Mat, Side};
use railmodal_model::Model;

use crate::assemble::link_deflection_row;
use crate::error::AssemblyError;
use crate::quantities::Numeric;
use crate::system::System;

/// One link's static state.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkLoad {
    /// The link name.
    pub name: String,
    /// Static deflection δ = u_upper − u_lower, m (negative: compressed).
    pub deflection: f64,
    /// Static force, N, positive in compression: `−k δ`.
    pub force: f64,
}

/// The static equilibrium of a model under gravity on level track.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticEquilibrium {
    /// DOF displacements from the unloaded position (m or rad), in DOF order.
    pub displacement: Vec<f64>,
    /// Every link, in file order.
    pub links: Vec<LinkLoad>,
    /// Condition number of the Jacobi-scaled stiffness matrix
    /// `D^{-1/2} K D^{-1/2}`, D = diag K: how much the solve amplifies
    /// relative errors.
    pub condition: f64,
}

/// A scaled eigenvalue within this many `n·ε·λ_max` of zero is zero: the
/// solver's own rounding (a motion no spring resists comes out near
/// `n·ε·λ_max`).
const SINGULAR_FACTOR: f64 = 10.0;

/// Solves `K q = g` and reports every link's deflection and force.
///
/// Fails with [`AssemblyError::UnheldDof`] when a DOF has no stiffness,
/// with [`AssemblyError::SingularStiffness`] when some combination of DOFs
/// moves without deflecting a spring (naming the body with the largest share
/// of that motion), and with [`AssemblyError::IllConditionedStiffness`] (no
/// body) if the factorisation fails all the same.
pub fn static_equilibrium(model: &Model, system: &System) -> Result<StaticEquilibrium, AssemblyError> {
    let n = system.len();
    let k = &system.stiffness;
    for i in 0..n {
        if k[(i, i)] <= 0.0 {
            return Err(AssemblyError::UnheldDof { dof: system.dofs[i].clone(), body: model.dofs[i].body });
        }
    }
    // Scaling by the diagonal makes the test independent of units (N/m
    // against N·m/rad) and of the overall stiffness level.
    let scale: Vec<f64> = (0..n).map(|i| 1.0 / k[(i, i)].sqrt()).collect();
    let scaled = Mat::from_fn(n, n, |i, j| scale[i] * k[(i, j)] * scale[j]);
    let eigen = scaled
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| AssemblyError::NoConvergence { what: "stiffness matrix" })?;
    let values: Vec<f64> = (0..n).map(|i| eigen.S()[i]).collect();
    let smallest = values[0];
    let largest = values[n - 1];
    // The Jacobi-scaled stiffness is singular when its smallest eigenvalue
    // is rounding of the largest: a motion that deflects no spring. Between
    // that and the noise floor the motion is held, but by a stiffness so
    // small against the rest (a ratio near 10¹²) that a solve would lose
    // all but a few digits: refused as what it is, ill-conditioned.
    if smallest > SINGULAR_FACTOR * n as f64 * f64::EPSILON * largest
        && smallest <= crate::noise::eigen_noise_floor(n, largest)
    {
        return Err(AssemblyError::IllConditionedStiffness { smallest, largest });
    }
    if smallest <= crate::noise::eigen_noise_floor(n, largest) {
        let vectors = eigen.U();
        // The free motion in physical units, largest components first.
        let mut components: Vec<(usize, f64)> = (0..n).map(|i| (i, vectors[(i, 0)] * scale[i])).collect();
        let peak = components.iter().map(|(_, c)| c.abs()).fold(0.0, f64::max);
        components.retain(|(_, c)| c.abs() >= 0.05 * peak);
        components.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        let motion = components
            .iter()
            .take(4)
            .map(|&(i, c)| format!("{:+.3}·{}", c / peak, system.dofs[i]))
            .collect::<Vec<_>>()
            .join(" ");
        let body = model.dofs[components[0].0].body;
        return Err(AssemblyError::SingularStiffness { motion, body, smallest, largest });
    }

    // q = S (S K S)⁻¹ S g.
    let rhs = Mat::from_fn(n, 1, |i, _| scale[i] * system.gravity[i]);
    let factor =
        scaled.llt(Side::Lower).map_err(|_| AssemblyError::IllConditionedStiffness { smallest, largest })?;
    let solution = faer::linalg::solvers::Solve::solve(&factor, &rhs);
    let displacement: Vec<f64> = (0..n).map(|i| scale[i] * solution[(i, 0)]).collect();

    let quantities = Numeric::new(model);
    let links = (0..model.links.len())
        .map(|index| {
            let row = link_deflection_row(model, &quantities, index);
            let deflection: f64 = row.dofs.iter().zip(&displacement).map(|(a, q)| a * q).sum();
            let stiffness = model.links[index].stiffness.value;
            LinkLoad { name: model.links[index].name.clone(), deflection, force: -stiffness * deflection }
        })
        .collect();
    Ok(StaticEquilibrium { displacement, links, condition: largest / smallest })
}
