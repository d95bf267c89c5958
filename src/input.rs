//! Reading model and scenario files, and the errors the CLI reports.

use std::path::{Path, PathBuf};

use railmodal_assembly::AssemblyError;
use railmodal_model::{Model, ModelErrors, Scenario};
use railmodal_report::{ReportError, diagnostic};

/// Why a command failed. Every variant is the user's input at fault and
/// exits with status 2.
#[derive(Debug)]
pub(crate) enum Failure {
    /// A file could not be read.
    Read { path: PathBuf, error: std::io::Error },
    /// A file is not a valid model or scenario.
    Invalid { text: String, errors: ModelErrors },
    /// A valid model whose equations cannot be solved.
    Numerical { file: String, text: String, error: AssemblyError },
    /// A command-line argument names something the model does not have,
    /// or is out of range.
    Argument { message: String, help: Option<String> },
    /// A modal solve failed.
    Modal { file: String, error: railmodal_modal::ModalError },
    /// The closed-form response cannot be computed.
    Response { file: String, error: railmodal_duhamel::DuhamelError },
    /// The numeric stepper failed.
    Stepper { file: String, error: railmodal_timestep::TimestepError },
    /// An output file could not be written.
    Write { path: PathBuf, reason: String },
}

impl Failure {
    /// The diagnostic text for standard error.
    pub(crate) fn render(&self) -> String {
        match self {
            Failure::Read { path, error } => {
                format!("error: cannot read `{}`: {}\n", path.display(), io_reason(error))
            }
            Failure::Invalid { text, errors } => diagnostic::model_errors(errors, text),
            Failure::Numerical { file, text, error } => {
                let help = match error {
                    AssemblyError::UnheldDof { .. } | AssemblyError::SingularStiffness { .. } => Some(
                        "attach a spring that this motion deflects, or remove the DOF from the body's `dofs`",
                    ),
                    AssemblyError::IllConditionedStiffness { .. } => Some(
                        "no one body is at fault: look for stiffnesses many orders of magnitude apart, or a \
                         spring placed almost where another already acts",
                    ),
                    _ => None,
                };
                match error.body() {
                    Some(body) => {
                        let location = railmodal_model::locate_body(text, body);
                        diagnostic::located("error", &error.to_string(), file, &location, text, help)
                    }
                    None => match help {
                        Some(help) => format!("error: {file}: {error}\n  = help: {help}\n"),
                        None => format!("error: {file}: {error}\n"),
                    },
                }
            }
            Failure::Modal { file, error } => format!("error: {file}: {error}\n"),
            Failure::Response { file, error } => {
                let help = match error {
                    railmodal_duhamel::DuhamelError::ZeroFrequency { .. } => {
                        "\n  = help: hold every motion with a spring (see `railmodal static`)"
                    }
                    railmodal_duhamel::DuhamelError::Defective { .. } => {
                        "\n  = help: move the damping away from critical, or integrate numerically"
                    }
                    railmodal_duhamel::DuhamelError::TensileStart { .. } => {
                        "\n  = help: start the run (the scenario's `start`) where the track under the vehicle lets \
                         every wheel carry load, or compute the linear model with --contact linear"
                    }
                    railmodal_duhamel::DuhamelError::DampedRigidMotion { .. } => {
                        "\n  = help: give the rail link's damper a spring, or compute the linear model with \
                         --contact linear"
                    }
                    railmodal_duhamel::DuhamelError::Chattering { .. } => {
                        "\n  = help: the wheels switch faster than the response can follow; compute the linear \
                         model with --contact linear, or check the track for a wheel resting at zero force"
                    }
                    _ => "",
                };
                format!("error: {file}: {error}{help}\n")
            }
            Failure::Stepper { file, error } => {
                format!("error: {file}: the numeric stepper failed: {error}\n")
            }
            Failure::Write { path, reason } => format!(
                "error: cannot write `{}`: {reason}\n  = help: name a file in an existing, writable directory\n",
                path.display()
            ),
            Failure::Argument { message, help } => match help {
                Some(help) => format!("error: {message}\n  = help: {help}\n"),
                None => format!("error: {message}\n"),
            },
        }
    }
}

/// A fault of the request found before any file is read (only
/// [`ReportError::Request`] can be).
pub(crate) fn request_failure(error: ReportError) -> Failure {
    match error {
        ReportError::Request { message, help } => Failure::Argument { message, help },
        error => Failure::Argument { message: error.to_string(), help: None },
    }
}

/// The OS error without the "(os error 2)" suffix.
pub(crate) fn io_reason(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(end) => text[..end].to_owned(),
        None => text,
    }
}

/// A model read from a file, with its text for diagnostics.
pub(crate) struct LoadedModel {
    pub(crate) file: String,
    pub(crate) text: String,
    pub(crate) model: Model,
}

impl LoadedModel {
    /// A modal failure of this model.
    pub(crate) fn modal_failure(&self, error: railmodal_modal::ModalError) -> Failure {
        Failure::Modal { file: self.file.clone(), error }
    }

    /// A report's failure on this model, as the diagnostic it calls for.
    pub(crate) fn report_failure(&self, error: ReportError) -> Failure {
        match error {
            ReportError::Assembly(error) => self.failure(error),
            ReportError::Modal(error) => self.modal_failure(error),
            ReportError::Response(error) => Failure::Response { file: self.file.clone(), error },
            ReportError::Stepper(error) => Failure::Stepper { file: self.file.clone(), error },
            ReportError::Request { message, help } => Failure::Argument { message, help },
            // `ReportError` is non-exhaustive: a new variant is reported
            // plainly until it has a diagnostic of its own.
            error => Failure::Argument { message: error.to_string(), help: None },
        }
    }

    /// A numerical failure of this model, located at the body it is about.
    pub(crate) fn failure(&self, error: AssemblyError) -> Failure {
        Failure::Numerical { file: self.file.clone(), text: self.text.clone(), error }
    }
}

fn read(path: &Path) -> Result<String, Failure> {
    std::fs::read(path).map_err(|error| Failure::Read { path: path.to_owned(), error }).and_then(|bytes| {
        String::from_utf8(bytes).map_err(|_| Failure::Read {
            path: path.to_owned(),
            error: std::io::Error::new(std::io::ErrorKind::InvalidData, "the file is not UTF-8 text"),
        })
    })
}

/// Reads and validates a model file; warnings go to standard error.
pub(crate) fn model(path: &Path) -> Result<LoadedModel, Failure> {
    let text = read(path)?;
    let file = path.display().to_string();
    match Model::from_ron(&file, &text) {
        Ok((model, warnings)) => {
            for warning in &warnings {
                crate::output::to_stderr(&diagnostic::warning(warning, &text));
            }
            Ok(LoadedModel { file, text, model })
        }
        Err(errors) => Err(Failure::Invalid { text, errors }),
    }
}

/// Reads and validates a scenario file for `model`; warnings go to
/// standard error.
pub(crate) fn scenario(path: &Path, model: &Model) -> Result<Scenario, Failure> {
    let text = read(path)?;
    match Scenario::from_ron(&path.display().to_string(), &text, model) {
        Ok((scenario, warnings)) => {
            for warning in &warnings {
                crate::output::to_stderr(&diagnostic::warning(warning, &text));
            }
            Ok(scenario)
        }
        Err(errors) => Err(Failure::Invalid { text, errors }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_BODIES: &str = "Model(name: \"m\", bodies: [\n    Body(name: \"first\", dofs: [Bounce], mass: 1.0, centre_of_mass: (0.0, 0.0, 0.0)),\n    Body(name: \"second\", dofs: [Bounce], mass: 1.0, centre_of_mass: (0.0, 0.0, 0.0)),\n])\n";

    fn numerical(error: AssemblyError) -> String {
        Failure::Numerical { file: "m.ron".to_owned(), text: TWO_BODIES.to_owned(), error }.render()
    }

    #[test]
    fn a_free_motion_is_underlined_at_the_body_that_moves_most() {
        let out = numerical(AssemblyError::SingularStiffness {
            motion: "+1.000·second.bounce".to_owned(),
            body: 1,
            smallest: 0.0,
            largest: 1.0,
        });
        assert!(out.contains("--> m.ron:3:"), "{out}");
        assert!(!out.contains("m.ron:2:"), "{out}");
        assert!(out.contains("help: attach a spring"), "{out}");
    }

    #[test]
    fn a_failed_factorisation_points_at_no_body_and_says_why() {
        let error = AssemblyError::IllConditionedStiffness { smallest: 1e-11, largest: 2.0 };
        assert_eq!(error.body(), None);
        let out = numerical(error);
        assert!(
            out.starts_with("error: m.ron: the stiffness matrix is too ill-conditioned to solve"),
            "{out}"
        );
        assert!(!out.contains("-->") && !out.contains('^'), "no body is underlined:\n{out}");
        assert!(out.contains("help: no one body is at fault"), "{out}");
    }
}
