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
//! (the velocities jump by `M⁻¹ Be Δh`, docs/theory.md), and return the same
//! `railmodal_response::Response` as the closed form, with
//! [`Statistics`].
//!
//! [`integrate_contact`] lets the wheels (the rail links) leave their
//! rails: a rail can only push, so a wheel whose force would turn tensile
//! lifts off, flies with no force while its spring relaxes, and lands when
//! its rise above the rail returns to zero. Both steppers locate these
//! events between steps (RK45 on its dense output, Newmark on its Hermite
//! interpolant), end the step there and restart, and apply one-sided rules
//! at the rails' jumps (a damper cannot pull a wheel down a step). The
//! flying links are handled from the wheels' rows — the linear equations
//! minus the flying links' linear force — not from matrices of each
//! contact regime, so that the check stays independent of the closed form.
//!
//! Architecture invariant: depends on `railmodal-assembly` and
//! `railmodal-model` only — never on `railmodal-modal` or
//! `railmodal-duhamel` (a test reads the manifest) — and does no I/O.

#![deny(missing_docs)]

mod contact;
mod dynamics;
mod error;
mod newmark;
mod record;
mod rk45;

use railmodal_assembly::System;
use railmodal_model::Signal;
use railmodal_response::{Channel, ContactMode, Response, Wheel};

pub use error::{MethodParameter, TimestepError};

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

impl Method {
    /// The method's one parameter and its value: the RK45 tolerance or the
    /// Newmark step.
    pub fn parameter(self) -> (MethodParameter, f64) {
        match self {
            Method::Rk45 { tolerance } => (MethodParameter::Rk45Tolerance, tolerance),
            Method::Newmark { step } => (MethodParameter::NewmarkStep, step),
        }
    }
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

/// What a wheel did at a [`ContactEvent`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// It left its rail: its force reached zero going negative (or, at a
    /// drop of the rail, its damper could not pull it down).
    Lift,
    /// It landed on its rail again: its rise reached zero going negative
    /// (or the rail rose past it at a jump).
    Touchdown,
}

/// A lift-off or touchdown of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEvent {
    /// When, s.
    pub time: f64,
    /// The wheel, by index into the wheels given to [`integrate_contact`].
    pub wheel: usize,
    /// Lift-off or touchdown.
    pub kind: EventKind,
    /// Whether it happened at an input breakpoint by the jump rules (a
    /// jump of a rail height, or the start), rather than located between
    /// steps.
    pub at_jump: bool,
}

/// A numeric response and its cost.
#[derive(Clone, Debug)]
pub struct Stepped {
    /// The channels at the requested times.
    pub response: Response,
    /// Steps and evaluations.
    pub statistics: Statistics,
    /// Every lift-off and touchdown, in time order (wheels switching at the
    /// same instant in wheel order): empty in the linear model.
    pub events: Vec<ContactEvent>,
}

/// Integrates `system` under `signals` (one per rail link) and records
/// `channels` at `times` (ascending, ≥ 0; the value after a jump at a
/// breakpoint): the linear model, every wheel bonded to its rail.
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
    integrate_contact(system, &[], signals, times, channels, method, ContactMode::Linear)
}

/// Integrates `system` under `signals` as [`integrate`] does, with the
/// `wheels` (`railmodal_response::wheels`: rail links, by input) in
/// contact as `contact` says: [`ContactMode::Linear`] is [`integrate`]
/// (the wheels are ignored); [`ContactMode::OneSided`] lets them lift off
/// their rails and land again (see the crate documentation), lists the
/// events in [`Stepped::events`], and records a flying wheel's link with
/// force 0, deflection the spring's own (body end minus wheel) and rise
/// `a·q − h − δ` (every other channel, and the link in contact, by its
/// row; accelerations are the one-sided ones).
///
/// The start is the linear static state on the heights at t = 0; a wheel
/// whose static force there is negative is refused
/// ([`TimestepError::TensileStaticForce`]). More than 10⁶ events are
/// [`TimestepError::TooManyEvents`].
///
/// # Panics
/// As [`integrate`], and if a wheel's row is not one entry per DOF or its
/// input is not a rail input.
pub fn integrate_contact(
    system: &System,
    wheels: &[Wheel],
    signals: &[Signal],
    times: &[f64],
    channels: &[Channel],
    method: Method,
    contact: ContactMode,
) -> Result<Stepped, TimestepError> {
    assert_eq!(signals.len(), system.inputs.len(), "one signal per rail link");
    assert!(times.windows(2).all(|pair| pair[0] <= pair[1]), "times must be ascending");
    assert!(times.first().is_none_or(|&t| t >= 0.0), "times must be ≥ 0");
    let (parameter, value) = method.parameter();
    if !parameter.admits(value) {
        return Err(TimestepError::InvalidParameter { parameter, value });
    }
    let dynamics = dynamics::Dynamics::new(system)?;
    let wheels = match contact {
        ContactMode::Linear => contact::Wheels::default(),
        ContactMode::OneSided => contact::Wheels::new(system, wheels)?,
    };
    let end = times.last().copied().unwrap_or(0.0);
    let intervals = dynamics::intervals(signals, end);
    let mut recorder = record::Recorder::new(times, channels, &wheels);
    let mut statistics = Statistics::default();
    let mut events = Vec::new();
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
            let settings = rk45::Settings { tolerance, scale };
            rk45::integrate(
                &dynamics,
                &wheels,
                &intervals,
                &mut recorder,
                settings,
                &mut statistics,
                &mut events,
            )?;
        }
        Method::Newmark { step } => newmark::integrate(
            &dynamics,
            &wheels,
            &intervals,
            &mut recorder,
            step,
            &mut statistics,
            &mut events,
        )?,
    }
    Ok(Stepped { response: recorder.finish(), statistics, events })
}
