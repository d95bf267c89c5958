//! # railmodal-timestep
//!
//! Numeric time integration of `M q'' + B q' + K q = Ke h(t) + Be h'(t)`,
//! directly on the assembled matrices — no eigen decomposition — so that the
//! closed form (`railmodal-duhamel`) can be checked against something that
//! shares nothing with it but the assembled system and the input signals.
//!
//! - [`Method::Rk45`]: Dormand–Prince 5(4), adaptive (PI control), with
//!   dense output for the samples; each step ends exactly at the next input
//!   breakpoint.
//! - [`Method::Newmark`]: Newmark average acceleration (β = 1/4, γ = 1/2),
//!   fixed step, unconditionally stable, second order.
//!
//! Both start at rest in static equilibrium on the heights at t = 0
//! (`K q = Ke h(0)`), apply the impulse rule at every jump of a rail height
//! (the velocities jump by `M⁻¹ Be Δh`, design.md §7), and return the same
//! `railmodal_assembly::Response` as the closed form, with
//! [`Statistics`].
//!
//! Architecture invariant: depends on `railmodal-assembly` and
//! `railmodal-model` only — never on `railmodal-modal` or
//! `railmodal-duhamel` (a test reads the manifest) — and does no I/O.

#![deny(missing_docs)]

mod dynamics;
mod error;
mod newmark;
mod record;
mod rk45;

use railmodal_assembly::{Channel, Response, System};
use railmodal_model::Signal;

pub use error::TimestepError;

/// The integration scheme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Dormand–Prince 5(4) with relative tolerance `tolerance` (and
    /// absolute tolerances of `tolerance` times the inputs' scale for
    /// displacements, times that and the largest frequency for velocities).
    Rk45 {
        /// Relative tolerance per step, e.g. 1e-10.
        tolerance: f64,
    },
    /// Newmark average acceleration with steps of at most `step` seconds.
    Newmark {
        /// The nominal step, s.
        step: f64,
    },
}

/// What the integration cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Statistics {
    /// Steps accepted.
    pub accepted: u64,
    /// Steps rejected by the error control (RK45).
    pub rejected: u64,
    /// Evaluations of the right-hand side (RK45) or linear solves (Newmark).
    pub evaluations: u64,
    /// Factorisations of Newmark's effective mass.
    pub factorisations: u64,
}

/// A numeric response and its cost.
#[derive(Clone, Debug)]
pub struct Stepped {
    /// The channels at the requested times.
    pub response: Response,
    /// Steps and evaluations.
    pub statistics: Statistics,
}

/// Integrates `system` under `signals` (one per rail link) and records
/// `channels` at `times` (ascending, ≥ 0; the value after a jump at a
/// breakpoint).
///
/// # Panics
/// If the times are not ascending and non-negative, or the number of
/// signals is not the number of rail inputs.
pub fn integrate(
    system: &System,
    signals: &[Signal],
    times: &[f64],
    channels: &[Channel],
    method: Method,
) -> Result<Stepped, TimestepError> {
    assert_eq!(signals.len(), system.inputs.len(), "one signal per rail link");
    assert!(times.windows(2).all(|pair| pair[0] <= pair[1]), "times must be ascending");
    assert!(times.first().is_none_or(|&t| t >= 0.0), "times must be ≥ 0");
    match method {
        Method::Rk45 { tolerance } if !(tolerance > 0.0 && tolerance < 1.0) => {
            return Err(TimestepError::InvalidParameter {
                what: format!("the RK45 tolerance {tolerance:e} must be in (0, 1)"),
            });
        }
        Method::Newmark { step } if !(step > 0.0 && step.is_finite()) => {
            return Err(TimestepError::InvalidParameter {
                what: format!("the Newmark step {step:e} s must be positive"),
            });
        }
        _ => {}
    }
    let dynamics = dynamics::Dynamics::new(system)?;
    let end = times.last().copied().unwrap_or(0.0);
    let intervals = dynamics::intervals(signals, end);
    let mut recorder = record::Recorder::new(times, channels);
    let mut statistics = Statistics::default();
    match method {
        Method::Rk45 { tolerance } => {
            // The displacements' scale: the largest rail height (1 mm if the
            // track is level, where every response is zero anyway).
            let scale = signals
                .iter()
                .flat_map(|signal| {
                    signal.knots().iter().flat_map(|knot| [knot.before.abs(), knot.after.abs()])
                })
                .fold(1e-3, f64::max);
            rk45::integrate(&dynamics, &intervals, &mut recorder, tolerance, scale, &mut statistics)?;
        }
        Method::Newmark { step } => {
            newmark::integrate(&dynamics, &intervals, &mut recorder, step, &mut statistics)?
        }
    }
    Ok(Stepped { response: recorder.finish(), statistics })
}
