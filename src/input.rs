//! Reading model and scenario files, and the errors the CLI reports.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use railmodal_model::{Model, ModelErrors, Scenario};
use railmodal_report::{LinkedFiles, ReportError, Wording, diagnostic};

/// Why a command failed. Every variant is the user's input at fault and
/// exits with status 2.
#[derive(Debug)]
pub(crate) enum Failure {
    /// A file could not be read.
    Read { path: PathBuf, error: std::io::Error },
    /// A file is not a valid model or scenario.
    Invalid { text: String, errors: ModelErrors },
    /// A scenario or the profiles it reads are not valid: each error is in
    /// the file its `file` names, `sources` holding each file's text.
    InvalidFiles { sources: Vec<(String, Arc<String>)>, errors: ModelErrors },
    /// A valid model whose equations railmodal refuses to solve, or whose
    /// response cannot be computed (the file's name and text locate the
    /// body at fault).
    Report { file: String, text: String, error: ReportError },
    /// A command-line argument names something the model does not have,
    /// or is out of range.
    Argument { message: String, help: Option<String> },
    /// An output file could not be written.
    Write { path: PathBuf, reason: String },
    /// Standard output could not be written (other than a closed pipe).
    Output { reason: String },
}

impl Failure {
    /// The diagnostic text for standard error.
    pub(crate) fn render(&self) -> String {
        match self {
            Failure::Read { path, error } => {
                format!("error: cannot read `{}`: {}\n", shown(path), io_reason(error))
            }
            Failure::Invalid { text, errors } => diagnostic::model_errors(errors, text),
            Failure::InvalidFiles { sources, errors } => {
                let sources: Vec<(&str, &str)> =
                    sources.iter().map(|(name, text)| (name.as_str(), text.as_str())).collect();
                diagnostic::model_errors_in(errors, &sources)
            }
            Failure::Report { file, text, error } => {
                diagnostic::report_error(file, text, error, &crate::cli::flag)
            }
            Failure::Write { path, reason } => format!(
                "error: cannot write `{}`: {reason}\n  = help: name a file in an existing, writable directory\n",
                shown(path)
            ),
            Failure::Output { reason } => format!("error: cannot write the output: {reason}\n"),
            Failure::Argument { message, help } => match help {
                Some(help) => format!("error: {message}\n  = help: {help}\n"),
                None => format!("error: {message}\n"),
            },
        }
    }
}

impl From<railmodal_output::OutputError> for Failure {
    fn from(error: railmodal_output::OutputError) -> Self {
        use railmodal_output::OutputError;
        match error {
            OutputError::Write { path, reason } => Failure::Write { path, reason },
            // The data, not the file, is at fault: the model's names.
            error @ OutputError::Unrepresentable { help, .. } => {
                Failure::Argument { message: error.to_string(), help: Some(help.to_owned()) }
            }
        }
    }
}

/// A path as a message shows it: on one line, its control characters
/// visible (a file may be named `a⏎b` or hold an escape sequence).
pub(crate) fn shown(path: &Path) -> String {
    diagnostic::visible_line(&path.display().to_string()).into_owned()
}

/// A fault of the request found before any file is read (only
/// [`ReportError::Request`] can be).
pub(crate) fn request_failure(error: ReportError) -> Failure {
    match error {
        ReportError::Request { message, help } => request_argument(&message, help.as_ref()),
        error => Failure::Argument { message: error.to_string(), help: None },
    }
}

/// A request's refusal with its fields written as this command line's
/// flags.
fn request_argument(message: &Wording, help: Option<&Wording>) -> Failure {
    Failure::Argument {
        message: message.render(crate::cli::flag),
        help: help.map(|help| help.render(crate::cli::flag)),
    }
}

pub(crate) use railmodal_report::io_reason;

/// A model read from a file, with its text for diagnostics.
pub(crate) struct LoadedModel {
    pub(crate) file: String,
    pub(crate) text: String,
    pub(crate) model: Model,
}

impl LoadedModel {
    /// A report's failure on this model, as the diagnostic it calls for.
    pub(crate) fn report_failure(&self, error: ReportError) -> Failure {
        match error {
            ReportError::Request { message, help } => request_argument(&message, help.as_ref()),
            error => Failure::Report { file: self.file.clone(), text: self.text.clone(), error },
        }
    }
}

/// `path`'s text; `role` says what it is to the run ("the model file"),
/// for the refusal of an output written over it.
fn read(path: &Path, limit: u64, role: &'static str) -> Result<String, Failure> {
    railmodal_output::note_input(path, role);
    railmodal_report::read_bounded(path, limit)
        .map_err(|error| Failure::Read { path: path.to_owned(), error })
        .and_then(|bytes| {
            String::from_utf8(bytes).map(railmodal_model::without_byte_order_mark).map_err(|_| {
                Failure::Read {
                    path: path.to_owned(),
                    error: std::io::Error::new(std::io::ErrorKind::InvalidData, "the file is not UTF-8 text"),
                }
            })
        })
}

/// Reads and validates a model file; warnings go to standard error.
pub(crate) fn model(path: &Path) -> Result<LoadedModel, Failure> {
    let text = read(path, railmodal_model::MAX_FILE_BYTES, "the model file")?;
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

/// Reads a measured record (CSV) and checks that its channels are
/// `model`'s in `contact` mode; every problem located in the file.
pub(crate) fn measured(
    path: &Path,
    loaded: &LoadedModel,
    contact: railmodal_response::ContactMode,
    maps: &[String],
) -> Result<railmodal_report::MeasuredRecord, Failure> {
    let text = read(path, railmodal_model::MAX_DATA_FILE_BYTES, "the measured record")?;
    let mut record = railmodal_report::MeasuredRecord::from_csv(&path.display().to_string(), &text)
        .map_err(|errors| Failure::Invalid { text: text.clone(), errors })?;
    let mut renames = Vec::with_capacity(maps.len());
    for map in maps {
        let Some((from, to)) = map.split_once('=') else {
            return Err(Failure::Argument {
                message: format!("--map `{map}` is not MEASURED=CHANNEL"),
                help: Some("write the measured column's name, `=`, and the channel it is".to_owned()),
            });
        };
        renames.push((from.trim(), to.trim()));
    }
    // All at once: `--map A=B --map B=A` swaps the two columns.
    record.rename_columns(&renames).map_err(|error| match request_failure(error) {
        Failure::Argument { message, help } => {
            Failure::Argument { message: format!("--map: {message}"), help }
        }
        failure => failure,
    })?;
    let known = railmodal_report::run_channels(&loaded.model, contact)
        .map_err(|error| loaded.report_failure(error))?;
    record.check_channels(&text, &known).map_err(|mut errors| {
        // The library's help knows no flags; the way to read a column named
        // otherwise is this command's.
        for error in &mut errors.0 {
            if let railmodal_model::Problem::Measured { message, help } = &mut error.problem
                && message.ends_with("is not a channel of the model")
            {
                help.push_str("; or read the column as a channel with --map COLUMN=CHANNEL");
            }
        }
        Failure::Invalid { text, errors }
    })?;
    Ok(record)
}

/// Reads and validates a scenario file for `model`; warnings go to
/// standard error.
pub(crate) fn scenario(path: &Path, model: &Model) -> Result<Scenario, Failure> {
    scenario_with_source(path, model).map(|(scenario, _)| scenario)
}

/// The data files another input file names, read relative to it, each
/// noted as an input (`role`) so that no output replaces it.
fn linked_read<'l>(
    files: &'l mut LinkedFiles,
    role: &'static str,
) -> impl FnMut(&str) -> Result<(String, Arc<String>), String> + 'l {
    move |written| files.read(written, |path| railmodal_output::note_input(path, role))
}

/// The texts of a file and the data files it named (for errors located in
/// any).
fn with_linked(file: &str, text: &str, files: &LinkedFiles) -> Sources {
    std::iter::once((file.to_owned(), Arc::new(text.to_owned())))
        .chain(files.texts().into_iter().map(|(name, text)| (name.to_owned(), Arc::clone(text))))
        .collect()
}

/// Files read, by name, with their texts (for errors located in any).
pub(crate) type Sources = Vec<(String, Arc<String>)>;

/// Reads a study file (and a `Table` design's CSV, relative to it), with
/// the texts read (for a later error located in either).
pub(crate) fn study(path: &Path) -> Result<(railmodal_model::Study, Sources), Failure> {
    let text = read(path, railmodal_model::MAX_FILE_BYTES, "the study file")?;
    let file = path.display().to_string();
    let mut tables = LinkedFiles::named_by(path);
    let result = railmodal_model::Study::from_ron_reading(
        &file,
        &text,
        &mut linked_read(&mut tables, "the study's table of configurations"),
    );
    match result {
        Ok((study, warnings)) => {
            for warning in &warnings {
                crate::output::to_stderr(&diagnostic::warning(warning, &text));
            }
            Ok((study, with_linked(&file, &text, &tables)))
        }
        Err(errors) => Err(Failure::InvalidFiles { sources: with_linked(&file, &text, &tables), errors }),
    }
}

/// [`scenario`], with the texts it was read from (a study parses it again
/// for each configuration).
pub(crate) fn scenario_with_source(
    path: &Path,
    model: &Model,
) -> Result<(Scenario, railmodal_report::ScenarioSource), Failure> {
    let text = read(path, railmodal_model::MAX_FILE_BYTES, "the scenario file")?;
    let file = path.display().to_string();
    // A `ProfileFile`'s path is relative to the scenario file's directory.
    // Each text is held once, shared with the parser; a file named twice
    // (both rails of one measured profile) is read once. Regression: every
    // profile was held twice per mention, and the copy's allocation, which
    // cannot fail softly, aborted a run short of memory.
    let mut profiles = LinkedFiles::named_by(path);
    let result = Scenario::from_ron_reading(
        &file,
        &text,
        model,
        &mut linked_read(&mut profiles, "a track profile of the scenario"),
    );
    match result {
        Ok((scenario, warnings)) => {
            for warning in &warnings {
                crate::output::to_stderr(&diagnostic::warning(warning, &text));
            }
            Ok((scenario, railmodal_report::ScenarioSource { file, text, profiles: profiles.into_files() }))
        }
        Err(errors) => Err(Failure::InvalidFiles { sources: with_linked(&file, &text, &profiles), errors }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use railmodal_assembly::AssemblyError;

    const TWO_BODIES: &str = "Model(name: \"m\", bodies: [\n    Body(name: \"first\", dofs: [Bounce], mass: 1.0, centre_of_mass: (0.0, 0.0, 0.0)),\n    Body(name: \"second\", dofs: [Bounce], mass: 1.0, centre_of_mass: (0.0, 0.0, 0.0)),\n])\n";

    fn numerical(error: AssemblyError) -> String {
        Failure::Report { file: "m.ron".to_owned(), text: TWO_BODIES.to_owned(), error: error.into() }
            .render()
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
