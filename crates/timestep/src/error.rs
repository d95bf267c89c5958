//! Numerical failures of the stepper.

/// What can stop a numeric integration of a valid model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TimestepError {
    /// The mass matrix has no Cholesky factor.
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// The stiffness matrix is singular: there is no static equilibrium to
    /// start from.
    #[error("the stiffness matrix is singular: no static equilibrium on the track heights at t = 0")]
    SingularStiffness,
    /// Newmark's effective mass has no Cholesky factor.
    #[error("Newmark's effective mass M + Δt B/2 + Δt² K/4 is not positive definite (Δt = {step:e} s)")]
    EffectiveStiffness {
        /// The step.
        step: f64,
    },
    /// The adaptive step fell below what f64 time can resolve.
    #[error(
        "the step size fell to {step:e} s at t = {time} s: the requested tolerance {tolerance:e} cannot be met"
    )]
    StepTooSmall {
        /// Where.
        time: f64,
        /// The step.
        step: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The integration would take more steps than allowed.
    #[error(
        "more than {limit} steps would be needed (at t = {time} s): loosen the tolerance or enlarge the step"
    )]
    TooManySteps {
        /// The limit.
        limit: u64,
        /// Where it was reached.
        time: f64,
    },
    /// A wheel would start with a tensile force: on the heights at t = 0 the
    /// linear static state `K q = Ke h(0)` pulls it onto the rail, and the
    /// one-sided static state (with that wheel off the rail) is not
    /// computed.
    #[error(
        "wheel {wheel} (rail link {index}) would carry {force:e} N at t = 0: the one-sided model cannot start from the linear static state with a wheel pulled onto the rail"
    )]
    TensileStaticForce {
        /// The link's name.
        wheel: String,
        /// The wheel, by index into the wheels given.
        index: usize,
        /// Its static force, N (negative: tension).
        force: f64,
    },
    /// More lift-offs and touchdowns than allowed: a wheel chatters.
    #[error("more than {limit} lift-offs and touchdowns (at t = {time} s): a wheel chatters on its rail")]
    TooManyEvents {
        /// The limit.
        limit: usize,
        /// Where it was reached.
        time: f64,
    },
    /// A method parameter is out of range.
    #[error("{what}")]
    InvalidParameter {
        /// What is wrong.
        what: String,
    },
}
