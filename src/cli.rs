//! The command line (the commands and their contract keys are listed in the
//! command reference, docs/commands.md).

use std::path::PathBuf;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use railmodal_modal::Track;
use railmodal_report::Stepper;
use railmodal_response::ContactMode;

pub(crate) use railmodal_output::Format;

/// Closed-form modal analysis of the vertical oscillation of asymmetric
/// rail and road vehicles modelled as rigid plates on springs and dampers.
#[derive(Debug, Parser)]
#[command(name = "railmodal", version, about, long_about = None, max_term_width = 100)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Validate a model (and a scenario) and summarise it: DOFs, bodies with
    /// their combined mass properties, links, inputs, sensors.
    Check(CheckArgs),
    /// Print a commented starting file: a model with every kind of field,
    /// or a scenario with every kind of track element (both pass `check`).
    Template(TemplateArgs),
    /// The natural-frequency table: undamped modes with their energy shares
    /// and a description, and the damped modes when the model has dampers.
    Modes(ModesArgs),
    /// The frequency polynomial det(Mλ + K), λ = p², in both normalisations
    /// and by two routes, and its roots against the eigenvalues.
    Polynomial(PolynomialArgs),
    /// Frequency response H(iω) from one rail link's height (--input) or
    /// from a harmonic track profile at a speed (--track, --speed) to one
    /// output: magnitude and phase over a frequency grid.
    Frf(FrfArgs),
    /// Natural frequencies against one named parameter, modes tracked by
    /// shape across steps. CSV columns: NAME, mode1_hz … modeN_hz.
    Sweep(SweepArgs),
    /// Many runs at once: one row per configuration of a study file's
    /// factors (model and scenario parameters on a grid or drawn at
    /// random), with every wheel's smallest force, unloading and flights,
    /// every sensor's extremes, and the exact scale of the track at which
    /// the first wheel lifts (`critical_scale`).
    Study(StudyArgs),
    /// The closed-form time response to the scenario's track: displacements,
    /// velocities and accelerations of every DOF and sensor, deflections and
    /// total forces of every link, exact at every jump; CSV columns `t`,
    /// then the channels (DOF displacements first, named as the DOFs). A
    /// summary with each wheel's smallest force and its flights (lift-off
    /// to touchdown, largest rise) goes to standard error.
    Respond(RespondArgs),
    /// The closed form against an independent numeric stepper (no modes),
    /// channel by channel on the scenario's grid: the largest absolute and
    /// relative (to the channel's peak) difference and when it occurs; exit
    /// status 1 when a difference is above --tolerance.
    Verify(VerifyArgs),
    /// The stepper's error against the closed form as its step (Newmark,
    /// halved at each level) or tolerance (RK45, divided by ten) is refined,
    /// with the observed order of convergence.
    Converge(ConvergeArgs),
    /// The model's response against a measured record (a CSV: `t`, then
    /// columns named as `respond`'s channels, SI units), evaluated exactly
    /// at the measured instants: per channel the rms and peak error, the
    /// rms error relative to the measurement's, and the correlation.
    Compare(CompareArgs),
    /// Least squares of the model's response on a measured record over the
    /// named parameters (Levenberg–Marquardt from the model file's values),
    /// with standard errors; each channel weighted by 1/rms of its
    /// measurement.
    Fit(FitArgs),
    /// Static equilibrium under gravity on level track: DOF displacements,
    /// each link's deflection and compressive force.
    Static(StaticArgs),
    /// The assembled matrices M, B, K, Ke, Be, the gravity vector and the
    /// source's normalised form (E+S, D·B, D·K, D·Ke, D·Be).
    Matrices(MatricesArgs),
}

/// The arguments of `railmodal check`.
#[derive(Debug, Args)]
pub(crate) struct CheckArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// A scenario file (RON) to validate against the model.
    pub(crate) scenario: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::CHECK), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal modes`.
#[derive(Debug, Args)]
pub(crate) struct ModesArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// Also draw the mode shapes (mass-weighted components per DOF) to this SVG file (written whole or not at all).
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::TABLE), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal polynomial`.
#[derive(Debug, Args)]
pub(crate) struct PolynomialArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// Also compute the source's convolution coefficients L_ji,k by
    /// Cramer's rule (Laplace route) and compare them with the modal
    /// route's φ_k φ_kᵀ D⁻¹.
    #[arg(long)]
    pub(crate) residues: bool,
    /// The coefficients in closed form, as formulas of the parameters
    /// and the derived body quantities (`m_<body>`, `Jx_<body>`, …).
    #[arg(long)]
    pub(crate) symbolic: bool,
    /// With --symbolic: keep only these names symbolic (comma-separated);
    /// every other quantity becomes its number.
    #[arg(long, value_delimiter = ',', requires = "symbolic")]
    pub(crate) symbols: Option<Vec<String>>,
    /// With --symbolic: the most terms the expansion may hold at once.
    #[arg(long, default_value_t = railmodal_assembly::TERM_BUDGET, requires = "symbolic")]
    pub(crate) budget: usize,
    /// Output format (latex with --symbolic only).
    #[arg(long, value_parser = formats(offered::MATRIX), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal frf`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("source").required(true).args(["input", "track"])))]
pub(crate) struct FrfArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// The rail link whose height is the input (or give --track).
    #[arg(long, value_name = "LINK")]
    pub(crate) input: Option<String>,
    /// The input is a harmonic track profile of wavelength V/f under every
    /// rail link, each wheel meeting it at its own plan x; phase relative to
    /// the track under the vehicle origin (x = 0). Needs --speed.
    #[arg(long, value_parser = tracks(), requires = "speed")]
    pub(crate) track: Option<Track>,
    /// The vehicle's speed over the --track profile, m/s (> 0).
    #[arg(
        long,
        value_name = "V",
        requires = "track",
        conflicts_with = "input",
        allow_negative_numbers = true
    )]
    pub(crate) speed: Option<f64>,
    /// The output, named as `respond` names its channels: a DOF
    /// (`body.bounce`) or sensor, either with `:velocity` or
    /// `:acceleration`; a link with `:deflection` or `:force` (dynamic
    /// part; a link alone is its deflection).
    #[arg(long)]
    pub(crate) output: String,
    /// Lowest frequency, Hz.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) from: f64,
    /// Highest frequency, Hz.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub(crate) to: f64,
    /// Number of frequencies, both ends included.
    #[arg(long, default_value_t = 301)]
    pub(crate) points: usize,
    /// Space the frequencies logarithmically (then --from must be > 0).
    #[arg(long)]
    pub(crate) log: bool,
    /// Also draw magnitude and phase against frequency to this SVG file (written whole or not at all).
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
    /// Write the table to this file instead of standard output (needed by
    /// --format npz; `--output` names the channel): whole or not at all.
    #[arg(long, value_name = "FILE")]
    pub(crate) file: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::FRF), default_value = "text")]
    pub(crate) format: Format,
    /// With --format json: indented for reading (the default is compact,
    /// one line: series are long).
    #[arg(long)]
    pub(crate) pretty: bool,
}

/// The arguments of `railmodal sweep`.
#[derive(Debug, Args)]
pub(crate) struct SweepArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// The parameter to vary (a name in the model's `parameters`).
    #[arg(long)]
    pub(crate) parameter: String,
    /// First value.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) from: f64,
    /// Last value.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) to: f64,
    /// Number of values, both ends included.
    #[arg(long)]
    pub(crate) steps: usize,
    /// Compute only slice K of N equal slices (1-based, `K/N`); the
    /// slices' CSV outputs, concatenated in order, are the whole table.
    #[arg(long, value_parser = parse_shard)]
    pub(crate) shard: Option<Shard>,
    /// Also draw every mode's frequency against the parameter to this SVG file (written whole or not at all).
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
    /// Write the table to this file instead of standard output: whole or
    /// not at all.
    #[arg(long, value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::SWEEP), default_value = "csv")]
    pub(crate) format: Format,
    /// With --format json: indented for reading (the default is compact,
    /// one line: series are long).
    #[arg(long)]
    pub(crate) pretty: bool,
}

/// The arguments of `railmodal study`.
#[derive(Debug, Args)]
pub(crate) struct StudyArgs {
    /// The study file (RON): the model, the scenario, the factors and the
    /// design (`railmodal template study`).
    pub(crate) study: PathBuf,
    /// Output format: CSV, JSON lines (one object per row, the same keys),
    /// or NPZ (needs --output).
    #[arg(long, value_parser = formats(offered::STUDY), default_value = "csv")]
    pub(crate) format: Format,
    /// Write the table to this file instead of standard output. Whole or
    /// not at all, but for an interrupt (SIGINT, SIGTERM): that leaves the
    /// rows finished so far, and --resume completes them.
    #[arg(long, value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
    /// Runs at once (default: the machine's cores); the table is the same
    /// bytes for every number.
    #[arg(long, value_name = "N")]
    pub(crate) jobs: Option<usize>,
    /// Compute only slice K of N equal slices of the configurations
    /// (1-based, `K/N`); the slices' outputs, concatenated in order, are
    /// the whole table (the CSV header is on the first).
    #[arg(long, value_parser = parse_shard)]
    pub(crate) shard: Option<Shard>,
    /// Continue the table an interrupted run left in --output: its whole
    /// rows are kept and the rest computed, to the same bytes as a run
    /// that was not interrupted.
    #[arg(long, requires = "output")]
    pub(crate) resume: bool,
    /// Instead of one row per configuration: for each configuration of the
    /// other factors, the value of this factor at which the track as given
    /// first lifts a wheel (critical_scale crossing 1), bracketed on its
    /// values and bisected between them.
    #[arg(long, value_name = "FACTOR")]
    pub(crate) boundary: Option<String>,
    /// Also draw the table to this SVG file: for one factor, --plot-column
    /// against it; for two on a grid, a map of it with the lift-off
    /// boundary (where `critical_scale` is 1) drawn over it.
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
    /// The column --plot draws.
    #[arg(long, value_name = "COLUMN", default_value = "critical_scale")]
    pub(crate) plot_column: String,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

/// The arguments of `railmodal respond`.
#[derive(Debug, Args)]
pub(crate) struct RespondArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// The scenario file (RON).
    pub(crate) scenario: PathBuf,
    /// Channels to write (comma-separated): groups `all`, `displacement`,
    /// `velocity`, `acceleration`, `deflection`, `force`, `rise` (one-sided
    /// contact), `height` (the rail under each wheel), or channel names
    /// (`body.bounce`, `3L:acceleration`, `primary-11L:force`,
    /// `primary-11L:rise`, …).
    #[arg(long, value_delimiter = ',', default_value = "all")]
    pub(crate) outputs: Vec<String>,
    /// How the wheels meet the rails: `one-sided` (a wheel lifts when
    /// its force reaches zero and lands again: the physical vehicle) or
    /// `linear` (every wheel bonded to its rail: the source's model).
    #[arg(long, value_parser = contact_modes(), default_value = "one-sided")]
    pub(crate) contact: ContactMode,
    /// Evaluate at these times (s, comma-separated) instead of the
    /// scenario's grid; `T-` is the value just before T.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub(crate) at: Option<Vec<String>>,
    /// Print the summary (every chosen channel's extremes, the wheels'
    /// forces and contact) instead of the samples.
    #[arg(long)]
    pub(crate) summary: bool,
    /// Displacements and link deflections from the unloaded geometry (the
    /// static equilibrium under gravity added) instead of from static
    /// equilibrium.
    #[arg(long)]
    pub(crate) absolute: bool,
    /// No summary on standard error.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Also draw channels against time to this SVG file (written whole or not at all).
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
    /// With --plot: the channels to draw (groups or names; default the
    /// DOF displacements among --outputs).
    #[arg(long, value_delimiter = ',', requires = "plot")]
    pub(crate) plot_channels: Option<Vec<String>>,
    /// With --plot: also run this second model over the same scenario and
    /// draw its channels beside the first's (a variant against the
    /// original: wheelsets against massless wheels, say).
    #[arg(long, value_name = "MODEL", requires = "plot")]
    pub(crate) against: Option<PathBuf>,
    /// With --against: the second model's channels, in the order of
    /// --plot-channels (default: the same names).
    #[arg(long, value_delimiter = ',', requires = "against")]
    pub(crate) against_channels: Option<Vec<String>>,
    /// Write the samples (or the summary) to this file instead of
    /// standard output: whole or not at all.
    #[arg(long, value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::RESPOND), default_value = "csv")]
    pub(crate) format: Format,
    /// With --format json: indented for reading (the default is compact,
    /// one line: series are long).
    #[arg(long)]
    pub(crate) pretty: bool,
}

/// The arguments of `railmodal verify`.
#[derive(Debug, Args)]
pub(crate) struct VerifyArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// The scenario file (RON).
    pub(crate) scenario: PathBuf,
    /// The stepper.
    #[arg(long, value_parser = steppers(), default_value = "rk45")]
    pub(crate) method: Stepper,
    /// How the wheels meet the rails, on both routes: `one-sided`
    /// (wheels lift and land; the event instants are compared too) or
    /// `linear` (every wheel bonded).
    #[arg(long, value_parser = contact_modes(), default_value = "one-sided")]
    pub(crate) contact: ContactMode,
    /// The largest accepted difference, relative to each channel's peak.
    #[arg(long, default_value_t = 1e-6, allow_negative_numbers = true)]
    pub(crate) tolerance: f64,
    /// RK45's own error tolerance per step.
    #[arg(long, default_value_t = railmodal_report::DEFAULT_RK45_TOLERANCE, allow_negative_numbers = true)]
    pub(crate) rk45_tolerance: f64,
    /// Newmark's step, s (default a fortieth of the scenario's step).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) step: Option<f64>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::REPORT), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal converge`.
#[derive(Debug, Args)]
pub(crate) struct ConvergeArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// The scenario file (RON).
    pub(crate) scenario: PathBuf,
    /// The stepper.
    #[arg(long, value_parser = steppers(), default_value = "newmark")]
    pub(crate) method: Stepper,
    /// How the wheels meet the rails, on both routes.
    #[arg(long, value_parser = contact_modes(), default_value = "one-sided")]
    pub(crate) contact: ContactMode,
    /// Number of refinement levels.
    #[arg(long, default_value_t = 5)]
    pub(crate) levels: usize,
    /// The first level's step (Newmark, s; default a fifth of the scenario's
    /// step) or tolerance (RK45; default 1e-4).
    #[arg(long)]
    pub(crate) start: Option<f64>,
    /// Also draw the error against the step or tolerance to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::REPORT), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal template`.
#[derive(Debug, Args)]
pub(crate) struct TemplateArgs {
    /// Which file to start.
    #[arg(value_enum)]
    pub(crate) kind: TemplateKind,
}

/// The files `template` starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum TemplateKind {
    /// A model file.
    Model,
    /// A scenario file.
    Scenario,
    /// A study file (many runs of a model and a scenario).
    Study,
}

/// The arguments of `railmodal compare`.
#[derive(Debug, Args)]
pub(crate) struct CompareArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// The scenario file (RON) of the measured run.
    pub(crate) scenario: PathBuf,
    /// The measured record (CSV: header `t,<channel>,…`, one row per instant).
    pub(crate) measured: PathBuf,
    /// How the wheels meet the rails.
    #[arg(long, value_parser = contact_modes(), default_value = "one-sided")]
    pub(crate) contact: ContactMode,
    /// Compare displacements and deflections from the unloaded geometry
    /// (for traces that include the static seating).
    #[arg(long)]
    pub(crate) absolute: bool,
    /// A measured column that is a channel of another name:
    /// `MEASURED=CHANNEL` (e.g. `LVDT-3=primary-11L:deflection`); repeat for
    /// several.
    #[arg(long = "map", value_name = "MEASURED=CHANNEL")]
    pub(crate) maps: Vec<String>,
    /// Estimate the time offset τ that best aligns the model with the
    /// record (the model at t + τ, within a tenth of the record's length),
    /// and compare there.
    #[arg(long, conflicts_with = "offset")]
    pub(crate) align: bool,
    /// The record's clock is off by a known τ: compare the model at t + τ.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub(crate) offset: Option<f64>,
    /// Also draw measured and modelled values of each channel against the
    /// record's time to this SVG file (written whole or not at all).
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) plot: Option<std::path::PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::REPORT), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal fit`.
#[derive(Debug, Args)]
pub(crate) struct FitArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// The scenario file (RON) of the measured run.
    pub(crate) scenario: PathBuf,
    /// The measured record (CSV: header `t,<channel>,…`, one row per instant).
    pub(crate) measured: PathBuf,
    /// A parameter to fit (a name in the model's `parameters`), optionally
    /// with bounds the fit stays within (`k_s=1e5..5e6`); repeat for
    /// several.
    #[arg(long = "parameter", value_name = "NAME", required = true)]
    pub(crate) parameters: Vec<String>,
    /// How the wheels meet the rails.
    #[arg(long, value_parser = contact_modes(), default_value = "one-sided")]
    pub(crate) contact: ContactMode,
    /// Fit displacements and deflections from the unloaded geometry.
    #[arg(long)]
    pub(crate) absolute: bool,
    /// A measured column that is a channel of another name:
    /// `MEASURED=CHANNEL`; repeat for several.
    #[arg(long = "map", value_name = "MEASURED=CHANNEL")]
    pub(crate) maps: Vec<String>,
    /// Fit the record's clock offset τ too (the model at t + τ): scanned
    /// over a tenth of the record's length either way, as `compare --align`
    /// does, then refined with the parameters.
    #[arg(long, conflicts_with = "offset")]
    pub(crate) align: bool,
    /// The record's clock is off by a known τ: fit the model at t + τ.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub(crate) offset: Option<f64>,
    /// The most Levenberg–Marquardt iterations.
    #[arg(long, default_value_t = 50)]
    pub(crate) max_iterations: usize,
    /// Also write the model with the fitted values to this RON file (the
    /// model file's text with only those values changed; written whole or
    /// not at all).
    #[arg(long, value_name = "FITTED.ron")]
    pub(crate) output: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = formats(offered::REPORT), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal static`.
#[derive(Debug, Args)]
pub(crate) struct StaticArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// Output format.
    #[arg(long, value_parser = formats(offered::REPORT), default_value = "text")]
    pub(crate) format: Format,
}

/// The arguments of `railmodal matrices`.
#[derive(Debug, Args)]
pub(crate) struct MatricesArgs {
    /// The model file (RON).
    pub(crate) model: PathBuf,
    /// Every entry as a formula of the parameters and the derived body
    /// quantities (`m_<body>`, `Jx_<body>`, `Jy_<body>`, `Dxy_<body>`, `X_<body>`, …),
    /// with their definitions.
    #[arg(long)]
    pub(crate) symbolic: bool,
    /// With --symbolic: also the source's normalised form E+S, D·B, D·K, D·Ke, D·Be.
    #[arg(long, requires = "symbolic")]
    pub(crate) normalised: bool,
    /// With --symbolic: keep only these names symbolic (comma-separated);
    /// every other quantity becomes its number.
    #[arg(long, value_delimiter = ',', requires = "symbolic")]
    pub(crate) symbols: Option<Vec<String>>,
    /// Output format (latex with --symbolic only).
    #[arg(long, value_parser = formats(offered::MATRIX), default_value = "text")]
    pub(crate) format: Format,
}

/// The formats each command offers, with what each gives there: every
/// command's `--format` takes one [`Format`], the one list of formats.
mod offered {
    use railmodal_output::Format;

    pub(super) type Offer = &'static [(Format, &'static str)];

    pub(super) const CHECK: Offer =
        &[(Format::Text, "A readable summary"), (Format::Json, "JSON on standard output, SI units")];

    /// `static`, `verify`, `converge`, `compare` and `fit`.
    pub(super) const REPORT: Offer = &[
        (Format::Text, "Aligned, readable tables with units"),
        (Format::Json, "JSON on standard output, SI units"),
        (Format::Csv, "CSV with a header row, SI units, one row per item the table lists"),
    ];

    /// `matrices` and `polynomial`.
    pub(super) const MATRIX: Offer = &[
        (Format::Text, "Aligned, readable text"),
        (Format::Json, "JSON on standard output"),
        (Format::Csv, "CSV: one matrix entry or coefficient per row"),
        (Format::Latex, "LaTeX (`pmatrix` and `align*`, with --symbolic)"),
    ];

    /// `modes`: tables meant for papers.
    pub(super) const TABLE: Offer = &[
        (Format::Text, "Aligned, readable tables with units"),
        (Format::Markdown, "A Markdown table"),
        (Format::Csv, "CSV, one row per mode, SI units"),
        (Format::Json, "JSON on standard output, SI units"),
        (Format::Latex, "A LaTeX `tabular` to include in a paper as is"),
    ];

    pub(super) const FRF: Offer = &[
        (Format::Text, "Aligned, readable tables with units"),
        (Format::Json, "JSON on standard output, SI units"),
        (Format::Csv, "CSV with a header row: frequency_hz, magnitude, phase_deg, real, imaginary"),
        (
            Format::Npz,
            "A NumPy `.npz` archive (needs --file): one float64 array per CSV column and `metadata.json` with the model, the input, the output and the unit",
        ),
    ];

    pub(super) const SWEEP: Offer = &[
        (Format::Csv, "CSV: a header (first shard only), then one row per step"),
        (Format::Json, "JSON on standard output"),
        (
            Format::Npz,
            "A NumPy `.npz` archive (needs --output): one float64 array per CSV column (the parameter, `mode1_hz`, …) and `metadata.json`",
        ),
    ];

    pub(super) const STUDY: Offer = &[
        (Format::Csv, "CSV: a header, then one row per configuration"),
        (Format::Json, "JSON lines: one object per configuration"),
        (
            Format::Npz,
            "A NumPy archive (needs --output): one float64 array per column, text as codes into the categories of metadata.json",
        ),
    ];

    pub(super) const RESPOND: Offer = &[
        (Format::Csv, "CSV: a header row, then one row per sample, SI units"),
        (Format::Json, "JSON on standard output, SI units"),
        (Format::Text, "An aligned, readable table"),
        (
            Format::Npz,
            "A NumPy `.npz` archive (needs --output): one float64 array per CSV column, `t` included, and `metadata.json` with units and names",
        ),
    ];
}

/// `--format`'s values for a command: the formats it offers, by their
/// names, each with what it gives there.
fn formats(offer: offered::Offer) -> impl TypedValueParser<Value = Format> {
    PossibleValuesParser::new(
        offer.iter().map(|&(format, help)| PossibleValue::new(format.name()).help(help)),
    )
    .map(|text| {
        Format::ALL
            .into_iter()
            .find(|format| format.name() == text)
            .unwrap_or_else(|| unreachable!("clap passes only the offered names"))
    })
}

/// A flag whose values are a library enum's: the library's names, each
/// with its description in the help, read by the enum's `FromStr` (so the
/// command line keeps no second list of them).
fn library_choice<T>(
    all: &'static [T],
    name: fn(T) -> &'static str,
    description: fn(T) -> &'static str,
) -> impl TypedValueParser<Value = T>
where
    T: Copy + Send + Sync + 'static + std::str::FromStr,
{
    PossibleValuesParser::new(
        all.iter().map(move |&value| PossibleValue::new(name(value)).help(description(value))),
    )
    .map(|text| text.parse::<T>().unwrap_or_else(|_| unreachable!("clap passes only the library's names")))
}

/// `--contact`'s values: [`ContactMode`]'s.
fn contact_modes() -> impl TypedValueParser<Value = ContactMode> {
    library_choice(&ContactMode::ALL, ContactMode::as_str, ContactMode::description)
}

/// `--method`'s values: [`Stepper`]'s.
fn steppers() -> impl TypedValueParser<Value = Stepper> {
    library_choice(&Stepper::ALL, Stepper::name, Stepper::description)
}

/// `frf --track`'s values: [`Track`]'s.
fn tracks() -> impl TypedValueParser<Value = Track> {
    library_choice(&Track::ALL, Track::as_str, Track::description)
}

/// Slice `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shard {
    pub(crate) index: usize,
    pub(crate) count: usize,
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    let (index, count) =
        text.split_once('/').ok_or_else(|| "write the shard as K/N, e.g. 3/16".to_owned())?;
    let index: usize = index.trim().parse().map_err(|_| format!("`{index}` is not a whole number"))?;
    let count: usize = count.trim().parse().map_err(|_| format!("`{count}` is not a whole number"))?;
    if count == 0 || index == 0 || index > count {
        return Err(format!("shard {index}/{count}: K must be from 1 to N"));
    }
    Ok(Shard { index, count })
}

/// A request's field as this command line's flag: the one place the
/// library's fields meet the flags (`--steps`).
pub(crate) fn flag(field: railmodal_report::Field) -> String {
    use railmodal_report::Field;
    let flag = match field {
        Field::Outputs => "--outputs",
        Field::PlotChannels => "--plot-channels",
        Field::Parameter => "--parameter",
        Field::From => "--from",
        Field::To => "--to",
        Field::Steps => "--steps",
        Field::Points => "--points",
        Field::Log => "--log",
        Field::Speed => "--speed",
        Field::Output => "--output",
        Field::File => "--file",
        Field::Input => "--input",
        Field::Symbols => "--symbols",
        Field::Budget => "--budget",
        Field::Symbolic => "--symbolic",
        Field::Tolerance => "--tolerance",
        Field::Levels => "--levels",
        Field::Start => "--start",
        Field::Map => "--map",
        Field::LinearContact => "--contact linear",
        Field::OneSidedContact => "--contact one-sided",
        _ => return format!("--{}", field.name().replace(' ', "-")),
    };
    flag.to_owned()
}

#[cfg(test)]
mod tests {
    use clap::Parser as _;

    use super::*;

    /// Every value of a library enum is offered by the library's own name
    /// and read back as itself; the defaults are the library's.
    #[test]
    fn library_enums_are_read_by_their_own_names() {
        let parse = |words: &[&str]| Cli::try_parse_from(words).expect("valid arguments").command;
        for mode in ContactMode::ALL {
            let Command::Respond(args) =
                parse(&["railmodal", "respond", "m", "s", "--contact", mode.as_str()])
            else {
                unreachable!()
            };
            assert_eq!(args.contact, mode);
        }
        let Command::Respond(args) = parse(&["railmodal", "respond", "m", "s"]) else { unreachable!() };
        assert_eq!(args.contact, ContactMode::default());
        for stepper in Stepper::ALL {
            let Command::Verify(args) = parse(&["railmodal", "verify", "m", "s", "--method", stepper.name()])
            else {
                unreachable!()
            };
            assert_eq!(args.method, stepper);
        }
        for track in Track::ALL {
            let words =
                ["railmodal", "frf", "m", "--track", track.as_str(), "--speed", "10", "--output", "o.svg"];
            let Command::Frf(args) = parse(&words) else { unreachable!() };
            assert_eq!(args.track, Some(track));
        }
        assert!(Cli::try_parse_from(["railmodal", "respond", "m", "s", "--contact", "Linear"]).is_err());
    }
}
