//! Why a report could not be built.

use railmodal_assembly::AssemblyError;
use railmodal_duhamel::DuhamelError;
use railmodal_modal::ModalError;
use railmodal_timestep::TimestepError;

/// Why a report could not be built: a numerical refusal of the model (from
/// the crate that found it), or a request that names something the model
/// does not have or asks for something out of range.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The equations cannot be assembled or solved (a free motion, an
    /// ill-conditioned stiffness); [`AssemblyError::body`] says which body.
    #[error(transparent)]
    Assembly(#[from] AssemblyError),
    /// A modal solve failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// The closed-form response cannot be computed.
    #[error(transparent)]
    Response(#[from] DuhamelError),
    /// The numeric stepper failed.
    #[error("the numeric stepper failed: {0}")]
    Stepper(#[from] TimestepError),
    /// A sweep's step made the model invalid or could not be solved: which
    /// step, the parameter's value there, and why (located at the
    /// parameter's definition).
    /// (Boxed: a `Problem` inside would make every `Result` of a report
    /// as large.)
    #[error(transparent)]
    Sweep(Box<railmodal_modal::SweepError>),
    /// The request itself is at fault: it names a channel, link or
    /// parameter the model does not have, or a value out of range.
    /// Its fields are typed ([`crate::Field`]): a front end writes them
    /// as its flags or keywords ([`crate::Wording::render`]).
    #[error("{message}")]
    Request {
        /// What is wrong, naming the offending value.
        message: crate::Wording,
        /// What would be right, when there is something to say.
        help: Option<crate::Wording>,
    },
}

/// Whether `model` describes a vehicle the analyses can serve: its static
/// equilibrium under gravity exists, so every motion is held by a spring.
/// The one judgement of validity every command makes (a motion nothing
/// holds would otherwise show as a 0 Hz mode), with the located error
/// `check` and `static` give.
pub fn usable(
    model: &railmodal_model::Model,
    system: &railmodal_assembly::System,
) -> Result<(), ReportError> {
    railmodal_assembly::static_equilibrium(model, system).map(|_| ()).map_err(ReportError::from)
}

impl From<railmodal_modal::SweepError> for ReportError {
    fn from(error: railmodal_modal::SweepError) -> Self {
        ReportError::Sweep(Box::new(error))
    }
}

impl ReportError {
    /// A [`ReportError::Request`].
    pub fn request(message: impl Into<crate::Wording>, help: Option<crate::Wording>) -> Self {
        ReportError::Request { message: message.into(), help }
    }
}
