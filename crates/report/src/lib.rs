//! # railmodal-report
//!
//! What each railmodal analysis reports, as typed data built once from a
//! model: the command line renders these reports as text, Markdown, LaTeX
//! and CSV and serialises them as its JSON (so the JSON keys are a typed
//! contract), and the Python package hands the same values to Python.
//!
//! - [`CheckReport`]: a valid model and scenario summarised (`check`);
//! - [`StaticReport`]: static equilibrium (`static`);
//! - [`FrfReport`]: the frequency response to a rail or a track (`frf`);
//! - [`SweepReport`]: natural frequencies against a parameter (`sweep`);
//! - [`StudyPlan`]: one row per configuration of a study of many runs, with
//!   the exact lift-off threshold [`critical_scale`] (`study`);
//! - [`MatricesReport`]: the equations of motion as numbers (`matrices`);
//! - [`ModesReport`]: the natural-frequency table (`modes`);
//! - [`PolynomialReport`]: the frequency polynomial (`polynomial`);
//! - [`RespondReport`]: the closed-form time response and its
//!   [`RunSummary`] (`respond`);
//! - [`SymbolicMatricesReport`], [`SymbolicPolynomialReport`]: the same as
//!   formulas of the parameters (`--symbolic`);
//! - [`VerifyReport`], [`ConvergeReport`]: the closed form against the
//!   numeric stepper (`verify`, `converge`);
//! - [`CompareReport`], [`FitReport`]: the model against a
//!   [`MeasuredRecord`] (`compare`, `fit`);
//! - [`diagnostic`]: located error messages in rustc's style, the text
//!   every front end shows for a bad file; [`read_bounded`]: how every
//!   front end reads an input file, within its size limit.
//!
//! Architecture invariant: no front end's concerns here — no argument
//! parsing, no files written (inputs are read only by [`read_bounded`]), no
//! process exit codes. A numerical refusal
//! is a [`ReportError`], never a panic.

#![deny(missing_docs)]

mod boundary;
mod check;
mod compare;
pub mod diagnostic;
mod error;
mod fit;
mod frf;
mod matrices;
mod measured;
mod modes;
mod polynomial;
mod read;
mod request;
mod respond;
mod statics;
mod study;
mod sweep;
mod symbolic;
mod verify;

pub use boundary::{BOUNDARY_TOLERANCE, BoundaryPlan};
pub use check::{CheckBody, CheckInput, CheckLink, CheckQuantity, CheckReport, CheckScenario, CheckSensor};
pub use compare::{ChannelComparison, Clock, CompareReport, CompareRequest};
pub use error::{ReportError, usable};
pub use fit::{FitChannel, FitReport, FitRequest, FittedParameter, RESIDUAL_TO_NOISE_WARNING};
pub use frf::{FrequencyGrid, FrfReport, FrfSource, MAX_FREQUENCIES};
pub use matrices::{MatricesReport, MatrixColumns, NamedMatrix};
pub use measured::MeasuredRecord;
pub use modes::{DampedModeEntry, DominantDof, ModeEntry, ModesReport, NodalLineEntry};
pub use polynomial::{PolynomialReport, ResidueEntry, ResiduesReport};
pub use read::{LinkedFile, LinkedFiles, io_reason, read_bounded};
pub use request::{Field, Piece, Wording};
pub use respond::{
    ChannelExtremes, Flight, GROUPS, MAX_VALUES, PreparedModel, RespondReport, RespondRequest, RowWriter,
    RunSummary, StreamError, WheelSummary, default_plot_channels, example_channels, limit_name, run_channels,
    select,
};
pub use statics::{StaticLink, StaticReport, StaticUnits, lower_name};
pub use study::{
    Cell, Column, ColumnKind, CriticalCause, CriticalScale, ScenarioSource, StudyError, StudyPlan,
    critical_scale,
};
pub use sweep::{MAX_STEPS, SweepReport, SweepRequest, SweepWriter};
pub use symbolic::{
    SymbolicMatricesReport, SymbolicMatrix, SymbolicPolynomialReport, SymbolicRequest, plain_all,
};
pub use verify::{
    ChannelCheck, ConvergeLevel, ConvergeReport, ConvergeRequest, DEFAULT_RK45_TOLERANCE, EventsReport,
    MAX_NEWMARK_STEPS, MAX_SAMPLES, StatisticsReport, Stepper, VerifyReport, VerifyRequest,
};
