//! What `modes` reports: the natural-frequency table.

use std::collections::BTreeMap;

use railmodal_assembly::System;
use railmodal_modal::{
    DampedMode, ModeAccuracy, Modes, damped_modes, greedy_match, summarise, undamped_modes,
};
use railmodal_model::Model;
use serde::Serialize;

use crate::ReportError;

/// The natural frequencies of a model: undamped modes with their energy
/// shares and descriptions, and the damped modes when the model has
/// dampers. Serialised, this is `modes --format json`.
///
/// Fields are in alphabetical order, so the JSON keys come out in the
/// order they always had.
#[derive(Clone, Debug, Serialize)]
pub struct ModesReport {
    /// Whether the damping is classical (the undamped shapes diagonalise
    /// it: proportional or Rayleigh damping), so that every damped mode is
    /// an undamped shape with its own roots, in closed form; absent for an
    /// undamped model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub classically_damped: Option<bool>,
    /// κ₂ of the damped modes' eigenvector matrix as the closed form uses
    /// it (the response loses about log₁₀ κ digits); absent for an undamped
    /// model, or when the closed form refuses the damped modes
    /// ([`ModesReport::closed_form_refusal`] says why).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damped_eigenvector_condition: Option<f64>,
    /// The damped modes ascending by natural frequency; absent for an
    /// undamped model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damped_modes: Option<Vec<DampedModeEntry>>,
    /// The DOF names, in the order of every shape's components.
    pub dofs: Vec<String>,
    /// The model's name.
    pub model: String,
    /// The undamped modes, ascending by frequency.
    pub modes: Vec<ModeEntry>,
    /// Why the closed-form response cannot use the damped modes, if it
    /// cannot.
    #[serde(skip)]
    pub closed_form_refusal: Option<String>,
}

/// One undamped mode.
#[derive(Clone, Debug, Serialize)]
pub struct ModeEntry {
    /// Share of the mode's kinetic energy in each body, by body name.
    pub body_shares: BTreeMap<String, f64>,
    /// ζ of the damped mode of the same shape (MAC), when every damped mode
    /// oscillates and they pair one to one; otherwise absent (`null`).
    pub damping_ratio: Option<f64>,
    /// A one-line description ("body bounce + pitch (in phase)").
    pub description: String,
    /// Share of the mode's kinetic energy in each DOF (non-negative, sum 1).
    pub dof_shares: Vec<f64>,
    /// The DOFs that carry most of the energy, largest first.
    pub dominant_dofs: Vec<DominantDof>,
    /// Effective mass in vertical translation, kg.
    pub effective_vertical_mass: f64,
    /// f = ω / 2π, Hz.
    pub frequency_hz: f64,
    /// Generalised mass of the shape scaled to a largest component of 1.
    pub modal_mass: f64,
    /// 1-based mode number.
    pub mode: usize,
    /// Nodal lines crossing the bodies.
    pub nodal_lines: Vec<NodalLineEntry>,
    /// ω, rad/s.
    pub omega_rad_s: f64,
    /// Estimated relative error of ω.
    pub omega_relative_error_estimate: f64,
    /// ω², 1/s².
    pub omega_squared: f64,
    /// Whether another mode has the same frequency (then the shape is a
    /// canonical basis vector of the shared eigenspace).
    pub repeated_frequency: bool,
    /// The mass-normalised shape φ (φᵀ M φ = 1), per DOF.
    pub shape: Vec<f64>,
    /// ω²_max / gap to the nearest other ω²; absent for a repeated
    /// frequency.
    pub shape_condition: Option<f64>,
    /// The shape in mass-weighted coordinates, `M^½ φ / |M^½ φ|` (signed
    /// square roots of the DOF shares): what the shape plot draws.
    #[serde(skip)]
    pub mass_weighted: Vec<f64>,
}

/// A DOF and its share of a mode's kinetic energy.
#[derive(Clone, Debug, Serialize)]
pub struct DominantDof {
    /// The DOF's name.
    pub dof: String,
    /// Its share, in [0, 1].
    pub share: f64,
}

/// A line in a body's plan where the body does not move vertically.
#[derive(Clone, Debug, Serialize)]
pub struct NodalLineEntry {
    /// The body's name.
    pub body: String,
    /// A unit vector along the line.
    pub direction: [f64; 2],
    /// Distance from the body's centre of mass, m.
    pub distance_from_centre_of_mass: f64,
    /// The line's point nearest the centre of mass (x, y), m.
    pub point: [f64; 2],
}

/// One damped mode (a conjugate pair reported once, or a real root).
#[derive(Clone, Debug, Serialize)]
pub struct DampedModeEntry {
    /// Im λ / 2π, Hz (0 for a real root).
    pub damped_frequency_hz: f64,
    /// ζ = −Re λ / |λ|.
    pub damping_ratio: f64,
    /// λ as `[re, im]`, 1/s.
    pub eigenvalue: [f64; 2],
    /// An a posteriori bound on |λ − λ*|, 1/s (first order, on the
    /// quadratic eigenproblem in undamped modal coordinates: see
    /// `railmodal_modal::ModalQuadratic`).
    pub eigenvalue_error: f64,
    /// 1-based number.
    pub mode: usize,
    /// |λ| / 2π, Hz.
    pub natural_frequency_hz: f64,
    /// Whether the root belongs to a nearly defective group (critical
    /// damping): its shape is then a Schur vector of the group, not an
    /// eigenvector, and the closed form keeps the group whole.
    pub nearly_defective: bool,
    /// Whether λ is real (overdamped).
    pub real: bool,
    /// Imaginary parts of the DOF part of the eigenvector (largest
    /// component 1).
    pub shape_im: Vec<f64>,
    /// Real parts of the same.
    pub shape_re: Vec<f64>,
}

impl ModesReport {
    /// The modes of `model`.
    pub fn new(model: &Model) -> Result<Self, ReportError> {
        let system = System::new(model);
        crate::usable(model, &system)?;
        let modes = undamped_modes(&system)?;
        let summaries = summarise(model, &system, &modes);
        let damped = if system.is_damped() { Some(damped_modes(&system)?) } else { None };
        let pairing = damped.as_ref().and_then(|damped| pair(&modes, damped));
        let accuracy: ModeAccuracy = modes.accuracy();
        let entries = summaries
            .into_iter()
            .enumerate()
            .map(|(k, summary)| {
                let condition = accuracy.shape_condition[k];
                ModeEntry {
                    body_shares: model
                        .bodies
                        .iter()
                        .zip(&summary.body_shares)
                        .map(|(body, &share)| (body.name.clone(), share))
                        .collect(),
                    damping_ratio: pairing
                        .as_ref()
                        .zip(damped.as_ref())
                        .map(|(pairing, damped)| damped[pairing[k]].damping_ratio),
                    description: summary.description,
                    dof_shares: summary.dof_shares,
                    dominant_dofs: summary
                        .dominant
                        .iter()
                        .map(|&(i, share)| DominantDof { dof: model.dof_name(model.dofs[i]), share })
                        .collect(),
                    effective_vertical_mass: summary.effective_vertical_mass,
                    frequency_hz: modes.frequency_hz(k),
                    modal_mass: summary.modal_mass,
                    mode: k + 1,
                    nodal_lines: summary
                        .nodal_lines
                        .iter()
                        .map(|line| NodalLineEntry {
                            body: model.bodies[line.body].name.clone(),
                            direction: line.direction,
                            distance_from_centre_of_mass: line.distance,
                            point: line.point,
                        })
                        .collect(),
                    omega_rad_s: modes.omega[k],
                    omega_relative_error_estimate: accuracy.omega_relative_error[k],
                    omega_squared: modes.omega_squared[k],
                    repeated_frequency: condition.is_infinite(),
                    shape: modes.shape(k),
                    shape_condition: condition.is_finite().then_some(condition),
                    mass_weighted: summary.mass_weighted,
                }
            })
            .collect();
        let (condition, classical, refusal) = match &damped {
            None => (None, None, None),
            Some(_) => match railmodal_duhamel::ModalBasis::new(&system) {
                Ok(basis) => (Some(basis.condition), Some(basis.classical), None),
                Err(error) => (None, None, Some(error.to_string())),
            },
        };
        Ok(ModesReport {
            damped_eigenvector_condition: condition,
            classically_damped: classical,
            damped_modes: damped.map(|damped| damped.iter().enumerate().map(damped_entry).collect()),
            dofs: model.dof_names(),
            model: model.name.clone(),
            modes: entries,
            closed_form_refusal: refusal,
        })
    }

    /// Whether each undamped mode has its damped counterpart's ζ (the
    /// damped modes then need no table of their own).
    pub fn paired(&self) -> bool {
        self.damped_modes.is_some() && self.modes.iter().all(|mode| mode.damping_ratio.is_some())
    }
}

fn damped_entry((index, mode): (usize, &DampedMode)) -> DampedModeEntry {
    DampedModeEntry {
        damped_frequency_hz: mode.damped_omega / std::f64::consts::TAU,
        damping_ratio: mode.damping_ratio,
        eigenvalue: [mode.eigenvalue.re, mode.eigenvalue.im],
        eigenvalue_error: mode.eigenvalue_error,
        mode: index + 1,
        natural_frequency_hz: mode.natural_omega / std::f64::consts::TAU,
        nearly_defective: mode.nearly_defective,
        real: mode.real,
        shape_im: mode.shape.iter().map(|z| z.im).collect(),
        shape_re: mode.shape.iter().map(|z| z.re).collect(),
    }
}

/// Pairs undamped with damped modes by the modal assurance criterion
/// `|φᵀψ|² / (|φ|²|ψ|²)`, greedily from the most alike pair. None when the
/// counts differ or a damped mode is real (an overdamped mode splits into
/// two real roots, and pairs with no one shape).
fn pair(modes: &Modes, damped: &[DampedMode]) -> Option<Vec<usize>> {
    let n = modes.len();
    if damped.len() != n || damped.iter().any(|mode| mode.real) {
        return None;
    }
    let mac = |k: usize, d: &DampedMode| {
        let phi = modes.shape(k);
        let (mut dot_re, mut dot_im, mut psi_norm) = (0.0, 0.0, 0.0);
        for i in 0..n {
            dot_re += phi[i] * d.shape[i].re;
            dot_im += phi[i] * d.shape[i].im;
            psi_norm += d.shape[i].norm_sqr();
        }
        let phi_norm: f64 = phi.iter().map(|v| v * v).sum();
        (dot_re * dot_re + dot_im * dot_im) / (phi_norm * psi_norm)
    };
    Some(greedy_match(n, damped.len(), |k, j| mac(k, &damped[j])))
}
