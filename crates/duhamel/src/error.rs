//! Numerical failures of the closed-form response.

use railmodal_modal::ModalError;

/// What can stop the closed form for a valid model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DuhamelError {
    /// The modal analysis failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// A mode has (numerically) zero frequency: a rigid-body motion that
    /// no spring resists, whose response to a track input grows without
    /// bound and has no static equilibrium to start from.
    #[error(
        "mode {mode} has zero frequency (ω² = {omega_squared:e} rad²/s² against {largest:e} for the stiffest mode): \
         a free rigid-body motion, which the closed form does not integrate"
    )]
    ZeroFrequency {
        /// 1-based mode number, ascending in frequency.
        mode: usize,
        /// Its ω² as computed.
        omega_squared: f64,
        /// The largest ω².
        largest: f64,
    },
    /// The damped eigenvector matrix is (nearly) singular although nearly
    /// dependent vectors were kept as Schur blocks ([`crate::ModeBlock`]): a
    /// cluster of more nearly defective roots than a block may hold, or
    /// one whose invariant subspace could not be found to rounding, so that
    /// expanding the state in modes would lose about log₁₀ κ digits.
    #[error(
        "the damped modes are nearly defective: their eigenvector matrix has condition number {condition:.3e} \
         (limit {limit:.0e}), so the modal expansion would lose {digits:.0} of 16 digits{detail}"
    )]
    Defective {
        /// κ₂ of the (scaled, column-normalised) eigenvector matrix.
        condition: f64,
        /// The largest κ accepted.
        limit: f64,
        /// log₁₀ κ.
        digits: f64,
        /// Which eigenvalues come closest, if identified.
        detail: String,
    },
    /// A motion that no spring resists (the vehicle, or part of it, in the
    /// air) still deflects a damper: it would creep at a rate set by the
    /// damper, which the closed form's rigid coordinates do not represent.
    #[error(
        "rigid mode {mode} of a contact regime is damped (modal damping {damping:e} against {largest:e}): \
         a motion no spring resists deflects a damper, which the closed form does not integrate"
    )]
    DampedRigidMotion {
        /// 1-based rigid mode.
        mode: usize,
        /// Its largest modal damping entry.
        damping: f64,
        /// The largest modal damping.
        largest: f64,
    },
    /// The one-sided contact at t = 0 is not the linear static state: a
    /// wheel would pull the rail (negative force) in the linear static
    /// equilibrium on the track heights at t = 0.
    #[error(
        "wheel `{wheel}` carries {force:.6e} N at t = 0 (tension): the vehicle's static state on this track \
         is not the linear one, which the one-sided response starts from"
    )]
    TensileStart {
        /// The rail link.
        wheel: String,
        /// Its force in the linear static state, N.
        force: f64,
    },
    /// The event search found more contact switches than it allows, or
    /// could not decide the contact at an instant: the wheels chatter.
    #[error("{what} at t = {time} s: the contact chatters (the closed form stops here)")]
    Chattering {
        /// What went wrong.
        what: &'static str,
        /// Where.
        time: f64,
    },
    /// The wheels lift and land at a steady rate that would take the run
    /// past [`crate::MAX_EVENTS`] before its end: ordinary bouncing, too
    /// many events for one record, found early.
    #[error(
        "the wheels lift and land about {rate:.3e} times a second, so the record to t = {end} s would have about \
         {projected:.2e} contact events, more than the {limit} a run may hold"
    )]
    TooManyEvents {
        /// Events per second so far.
        rate: f64,
        /// The record's end, s.
        end: f64,
        /// The events the whole record would have at that rate.
        projected: f64,
        /// The limit.
        limit: usize,
    },
    /// A record to be held has more values than the memory at hand.
    #[error(
        "not enough memory to hold {samples} samples × {channels} channels ({} MB of doubles)",
        (*samples as f64 * (*channels + 1) as f64 * 8.0 / 1e6).ceil()
    )]
    OutOfMemory {
        /// The record's samples.
        samples: usize,
        /// Its channels.
        channels: usize,
    },
    /// An eigen or singular-value decomposition did not converge.
    #[error("the {what} did not converge")]
    NoConvergence {
        /// Which decomposition.
        what: &'static str,
    },
}
