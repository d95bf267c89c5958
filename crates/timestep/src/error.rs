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
    /// A method parameter is outside its valid range
    /// ([`MethodParameter::valid_range`]).
    #[error("the {parameter} {value:e}{unit} must be {range}", unit = parameter.unit(), range = parameter.range_text())]
    InvalidParameter {
        /// Which parameter.
        parameter: MethodParameter,
        /// The value given.
        value: f64,
    },
}

/// A parameter of an integration [`Method`](crate::Method).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MethodParameter {
    /// RK45's relative tolerance per step.
    Rk45Tolerance,
    /// Newmark's nominal step, s.
    NewmarkStep,
}

impl MethodParameter {
    /// The open interval `(low, high)` the parameter must lie in: (0, 1)
    /// for the tolerance, (0, ∞) for the step (so never infinite or NaN).
    pub fn valid_range(self) -> (f64, f64) {
        match self {
            MethodParameter::Rk45Tolerance => (0.0, 1.0),
            MethodParameter::NewmarkStep => (0.0, f64::INFINITY),
        }
    }

    /// Whether `value` lies in [`MethodParameter::valid_range`].
    pub fn admits(self, value: f64) -> bool {
        let (low, high) = self.valid_range();
        value > low && value < high
    }

    /// The unit after the value in messages (` s`, or nothing).
    fn unit(self) -> &'static str {
        match self {
            MethodParameter::Rk45Tolerance => "",
            MethodParameter::NewmarkStep => " s",
        }
    }

    /// The valid range in words.
    fn range_text(self) -> &'static str {
        match self {
            MethodParameter::Rk45Tolerance => "in (0, 1)",
            MethodParameter::NewmarkStep => "positive and finite",
        }
    }
}

impl std::fmt::Display for MethodParameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            MethodParameter::Rk45Tolerance => "RK45 tolerance",
            MethodParameter::NewmarkStep => "Newmark step",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_parameter_admits_exactly_its_open_range() {
        let tolerance = MethodParameter::Rk45Tolerance;
        for value in [1e-300, 1e-10, 0.5, 1.0 - f64::EPSILON] {
            assert!(tolerance.admits(value), "{value:e}");
        }
        for value in [0.0, -0.0, -1e-10, 1.0, 2.0, f64::INFINITY, f64::NAN] {
            assert!(!tolerance.admits(value), "{value:e}");
        }
        let step = MethodParameter::NewmarkStep;
        for value in [f64::MIN_POSITIVE, 1e-3, 1e300] {
            assert!(step.admits(value), "{value:e}");
        }
        for value in [0.0, -1e-3, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            assert!(!step.admits(value), "{value:e}");
        }
    }

    #[test]
    fn the_message_names_the_parameter_its_value_and_its_range() {
        let error = TimestepError::InvalidParameter { parameter: MethodParameter::Rk45Tolerance, value: 0.0 };
        assert_eq!(error.to_string(), "the RK45 tolerance 0e0 must be in (0, 1)");
        let error = TimestepError::InvalidParameter { parameter: MethodParameter::NewmarkStep, value: -1e-3 };
        assert_eq!(error.to_string(), "the Newmark step -1e-3 s must be positive and finite");
    }
}
