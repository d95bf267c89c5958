//! A study file: one model and one scenario, the parameters varied over
//! them (the factors) and the design that combines the factors' values into
//! configurations. The configurations are worked out here, one at a time
//! by index, so that a study of a million runs holds none of them and every
//! shard or worker computes the same values for the same index.

use serde::Deserialize;

use crate::error::{ModelErrors, Problem, Warning};
use crate::locate::Seg;
use crate::model::{Checker, Model, parse};
use crate::scenario::Scenario;

/// The most configurations a study may have: rows of a few hundred bytes
/// each, a terabyte of table at this many.
pub const MAX_CONFIGURATIONS: u64 = 1_000_000_000;

/// The most samples a Latin hypercube may draw: it holds one permutation
/// of the samples per factor (4 bytes a sample).
pub const MAX_LATIN_HYPERCUBE_SAMPLES: u64 = 10_000_000;

/// The most factors a Sobol design may have (the direction numbers held).
pub const MAX_SOBOL_FACTORS: usize = SOBOL_POLYNOMIALS.len() + 1;

/// `Study(name: …, model: "…", scenario: "…", contact: …, factors: […],
/// design: …, limits: (…))`, as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "Study", deny_unknown_fields)]
pub struct StudyFile {
    /// Free-text name.
    pub name: String,
    /// The model file, relative to the study file.
    pub model: String,
    /// The scenario file, relative to the study file.
    pub scenario: String,
    /// Whether wheels can lift (default `OneSided`).
    #[serde(default)]
    pub contact: StudyContact,
    /// The parameters varied, each with its values (none with a `Table`,
    /// whose header names them).
    #[serde(default)]
    pub factors: Vec<FactorFile>,
    /// How the factors' values combine (default `Grid`).
    #[serde(default)]
    pub design: Design,
    /// Limits each configuration is judged against (pass/fail columns).
    #[serde(default)]
    pub limits: Limits,
}

/// The wheel–rail contact of every run of a study.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum StudyContact {
    /// A wheel lifts when its force would become tensile.
    #[default]
    OneSided,
    /// Every wheel bonded to its rail.
    Linear,
}

/// `Factor(name: "…", values: …)`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "Factor", deny_unknown_fields)]
pub struct FactorFile {
    /// A parameter of the model or the scenario (or of both).
    pub name: String,
    /// Its values.
    pub values: Values,
}

/// A factor's values.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub enum Values {
    /// These values, in this order (a grid).
    List(Vec<f64>),
    /// `steps` evenly spaced values from `from` to `to`, both included (a grid).
    Linear {
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Number of values.
        steps: u64,
    },
    /// `steps` values evenly spaced in the logarithm (a grid; both ends > 0).
    Log {
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Number of values.
        steps: u64,
    },
    /// Uniformly distributed over `from`..`to` (random designs).
    Range {
        /// Lower end.
        from: f64,
        /// Upper end.
        to: f64,
    },
    /// Normally distributed, mean `mean` and standard deviation `sd`
    /// (random designs: a Latin hypercube or Sobol point is mapped through
    /// the normal quantile, so its strata hold equal probability).
    Normal {
        /// The mean.
        mean: f64,
        /// The standard deviation (> 0).
        sd: f64,
    },
}

/// How a study's factors combine into configurations.
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum Design {
    /// Every combination of the factors' values, the last factor varying
    /// fastest.
    #[default]
    Grid,
    /// `samples` joint draws of every factor (each a `Range` or a `Normal`).
    Random {
        /// Number of configurations.
        samples: u64,
        /// Seed of the draws: the same seed, the same configurations.
        #[serde(default)]
        seed: u64,
        /// How the draws fill the unit cube (default `Uniform`).
        #[serde(default)]
        method: Sampling,
    },
    /// The configurations of a CSV table: its header names the factors, and
    /// each row is one configuration's values, in the table's order.
    Table {
        /// The CSV, relative to the study file.
        path: String,
    },
}

/// How random configurations are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum Sampling {
    /// Independent uniform draws.
    #[default]
    Uniform,
    /// One draw in each of `samples` equal strata of every factor.
    LatinHypercube,
    /// A Sobol sequence (Joe–Kuo direction numbers), scrambled by a random
    /// linear matrix and digital shift from the seed.
    Sobol,
}

/// Limits of a study's pass/fail columns; each is optional.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(rename = "Limits", deny_unknown_fields)]
pub struct Limits {
    /// Largest unloading ΔQ/Q₀ allowed on any wheel (e.g. 0.6).
    #[serde(default)]
    pub unloading: Option<f64>,
    /// Largest rise of a wheel above its rail allowed, m (a flange height,
    /// e.g. 0.03).
    #[serde(default)]
    pub rise: Option<f64>,
    /// Largest magnitude of any sensor's acceleration allowed, m/s².
    #[serde(default)]
    pub acceleration: Option<f64>,
}

/// A validated study.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// Free-text name.
    pub name: String,
    /// The model file as written (relative to the study file).
    pub model: String,
    /// The scenario file as written (relative to the study file).
    pub scenario: String,
    /// Whether wheels can lift.
    pub contact: StudyContact,
    /// The factors, in the file's order (the columns' order).
    pub factors: Vec<Factor>,
    /// How they combine.
    pub design: Design,
    /// The pass/fail limits.
    pub limits: Limits,
    /// Where each factor's name is written (the file and the place), for
    /// errors found against the model and scenario.
    name_locations: Vec<(String, crate::Location)>,
    /// A `Table` design's rows of values (empty for the others).
    table: Vec<Vec<f64>>,
    file: String,
}

/// A validated factor.
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    /// The parameter it sets.
    pub name: String,
    /// Its values.
    pub values: Values,
}

/// Which file's parameter a factor sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Target {
    /// The model defines the parameter.
    pub model: bool,
    /// The scenario defines the parameter.
    pub scenario: bool,
}

impl Values {
    /// The number of values of a grid factor (`None` for a random one).
    pub fn count(&self) -> Option<u64> {
        match self {
            Values::List(values) => Some(values.len() as u64),
            Values::Linear { steps, .. } | Values::Log { steps, .. } => Some(*steps),
            Values::Range { .. } | Values::Normal { .. } => None,
        }
    }

    /// Value `index` of a grid factor (`index` < [`Values::count`]); the
    /// ends are exact.
    ///
    /// # Panics
    /// For a `Range` or a `Normal`, or an index past the end.
    pub fn value(&self, index: u64) -> f64 {
        match *self {
            Values::List(ref values) => values[index as usize],
            Values::Linear { from, to, steps } => spaced(from, to, steps, index),
            Values::Log { from, to, steps } => {
                if index == 0 {
                    from
                } else if index + 1 == steps {
                    to
                } else {
                    spaced(from.ln(), to.ln(), steps, index).exp().clamp(from.min(to), from.max(to))
                }
            }
            Values::Range { .. } | Values::Normal { .. } => panic!("a random factor has no grid values"),
        }
    }

    /// The value at `u` ∈ [0, 1) of a `Range` or a `Normal` (its quantile
    /// at the middle of u's 2⁻⁵³ cell, so that u = 0 is no infinity).
    fn at(&self, u: f64) -> f64 {
        match *self {
            Values::Range { from, to } => (from + u * (to - from)).clamp(from, to),
            Values::Normal { mean, sd } => mean + sd * normal_quantile(u + 0.5 / (1u64 << 53) as f64),
            _ => panic!("only a Range or a Normal is drawn from"),
        }
    }
}

/// Value `index` of `steps` evenly spaced values from `from` to `to`, the
/// last exactly `to` (as `sweep` spaces its values).
fn spaced(from: f64, to: f64, steps: u64, index: u64) -> f64 {
    assert!(index < steps, "value {index} of {steps}");
    if steps == 1 {
        return from;
    }
    if index + 1 == steps {
        return to;
    }
    from + (to - from) * (index as f64 / (steps - 1) as f64)
}

impl Study {
    /// Parses and validates a study file. Its factors' names are checked
    /// against the model and scenario by [`Study::targets`].
    ///
    /// A `Table` design cannot be read this way (an error at it says so):
    /// use [`Study::from_ron_reading`].
    pub fn from_ron(file: &str, text: &str) -> Result<(Study, Vec<Warning>), ModelErrors> {
        Study::from_ron_reading(file, text, &mut |_| {
            Err("this caller reads no other files: read the study with its directory".to_owned())
        })
    }

    /// [`Study::from_ron`], reading a `Table` design's CSV with `read`
    /// (given the path as written, the file's name for messages and its
    /// text, or why it cannot be read). Problems in the table are located
    /// in it.
    pub fn from_ron_reading(
        file: &str,
        text: &str,
        read: &mut crate::ReadProfile<'_>,
    ) -> Result<(Study, Vec<Warning>), ModelErrors> {
        let raw: StudyFile = parse(file, text)?;
        let mut checker = Checker::new(file, text);
        let study = study(&mut checker, raw, read);
        checker.finish(study)
    }

    /// The file the study was read from, as named to [`Study::from_ron`].
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The number of configurations.
    pub fn count(&self) -> u64 {
        match self.design {
            Design::Grid => self.factors.iter().map(|f| f.values.count().unwrap_or(0)).product(),
            Design::Random { samples, .. } => samples,
            Design::Table { .. } => self.table.len() as u64,
        }
    }

    /// Which file defines each factor's parameter, in factor order; a name
    /// that neither defines is an error at the factor's name, with the
    /// names that both do.
    pub fn targets(&self, model: &Model, scenario: &Scenario) -> Result<Vec<Target>, ModelErrors> {
        let mut errors = Vec::new();
        let mut targets = Vec::new();
        for (factor, (file, location)) in self.factors.iter().zip(&self.name_locations) {
            let target = Target {
                model: model.parameter(&factor.name).is_some(),
                scenario: scenario.parameters.iter().any(|p| p.name == factor.name),
            };
            if !target.model && !target.scenario {
                let known = model.parameters.iter().chain(&scenario.parameters).map(|p| p.name.clone());
                errors.push(crate::ModelError {
                    file: file.clone(),
                    location: location.clone(),
                    problem: Problem::UnknownParameter { name: factor.name.clone(), known: known.collect() },
                });
            }
            targets.push(target);
        }
        if errors.is_empty() { Ok(targets) } else { Err(ModelErrors(errors)) }
    }

    /// The study of every factor but factor `index` (a `--boundary`
    /// search's outer configurations): its grid of the others.
    ///
    /// # Panics
    /// If the study is not a grid or has no factor `index`.
    pub fn without_factor(&self, index: usize) -> Study {
        assert!(self.design == Design::Grid && index < self.factors.len(), "factor {index} of a grid");
        let mut study = self.clone();
        study.factors.remove(index);
        study.name_locations.remove(index);
        study
    }

    /// What draws this study's configurations (the permutations of a Latin
    /// hypercube are made here, once).
    pub fn sampler(&self) -> Sampler<'_> {
        let permutations = match self.design {
            Design::Random { samples, seed, method: Sampling::LatinHypercube } => (0..self.factors.len())
                .map(|factor| {
                    let mut order: Vec<u32> = (0..samples as u32).collect();
                    let mut random = Xoshiro::new(mix(seed, u64::MAX - factor as u64));
                    for i in (1..order.len()).rev() {
                        order.swap(i, random.below(i as u64 + 1) as usize);
                    }
                    order
                })
                .collect(),
            _ => Vec::new(),
        };
        let sobol = match self.design {
            Design::Random { seed, method: Sampling::Sobol, .. } => {
                Some(Sobol::new(self.factors.len(), seed))
            }
            _ => None,
        };
        Sampler { study: self, permutations, sobol }
    }
}

/// Draws a study's configurations by index ([`Study::sampler`]).
#[derive(Debug)]
pub struct Sampler<'a> {
    study: &'a Study,
    permutations: Vec<Vec<u32>>,
    sobol: Option<Sobol>,
}

impl Sampler<'_> {
    /// The factors' values of configuration `index` (< [`Study::count`]), in
    /// factor order: the same for the same study and index, whatever else
    /// is computed.
    pub fn values(&self, index: u64) -> Vec<f64> {
        let study = self.study;
        assert!(index < study.count(), "configuration {index} of {}", study.count());
        match study.design {
            Design::Grid => {
                let mut rest = index;
                let mut values = vec![0.0; study.factors.len()];
                for (value, factor) in values.iter_mut().zip(&study.factors).rev() {
                    let count = factor.values.count().expect("a grid factor has values");
                    *value = factor.values.value(rest % count);
                    rest /= count;
                }
                values
            }
            Design::Table { .. } => study.table[index as usize].clone(),
            Design::Random { samples, seed, method } => {
                let mut random = Xoshiro::new(mix(seed, index));
                study
                    .factors
                    .iter()
                    .enumerate()
                    .map(|(f, factor)| {
                        let u = match method {
                            Sampling::Uniform => random.unit(),
                            Sampling::LatinHypercube => {
                                (f64::from(self.permutations[f][index as usize]) + random.unit())
                                    / samples as f64
                            }
                            Sampling::Sobol => self.sobol.as_ref().expect("made for Sobol").unit(index, f),
                        };
                        factor.values.at(u)
                    })
                    .collect()
            }
        }
    }
}

fn study(checker: &mut Checker<'_>, raw: StudyFile, read: &mut crate::ReadProfile<'_>) -> Study {
    checker.free_text(&[Seg::Field("name")], "the study's name", &raw.name);
    for (field, path) in [("model", &raw.model), ("scenario", &raw.scenario)] {
        if path.trim().is_empty() {
            checker.error(
                &[Seg::Field(field)],
                design_problem(
                    format!("`{field}` names no file"),
                    "write the file's path, relative to the study file",
                ),
            );
        }
    }
    let tabled = matches!(raw.design, Design::Table { .. });
    if tabled && !raw.factors.is_empty() {
        checker.error(
            &[Seg::Field("factors")],
            design_problem(
                "a `Table` design names its factors in its header row",
                "leave `factors` out, or draw the configurations by a `Grid` or `Random` design",
            ),
        );
    }
    if raw.factors.is_empty() && !tabled {
        checker.error(
            &[Seg::Field("factors")],
            design_problem(
                "a study needs at least one factor",
                "add `Factor(name: \"…\", values: …)` for a parameter of the model or scenario",
            ),
        );
    }
    let random = matches!(raw.design, Design::Random { .. });
    let mut seen: Vec<&str> = Vec::new();
    let mut name_locations = Vec::new();
    for (index, factor) in raw.factors.iter().enumerate() {
        let at = |field| [Seg::Field("factors"), Seg::Index(index), Seg::Field(field)];
        name_locations.push((checker.file().to_owned(), checker.location(&at("name"))));
        if let Some(reason) = crate::NameKind::Parameter.invalid_reason(&factor.name) {
            checker.error(
                &at("name"),
                Problem::InvalidName { kind: crate::NameKind::Parameter, name: factor.name.clone(), reason },
            );
        } else if seen.contains(&factor.name.as_str()) {
            checker.error(
                &at("name"),
                design_problem(
                    format!("the factor `{}` is named twice", factor.name),
                    "give each parameter one factor",
                ),
            );
        }
        seen.push(&factor.name);
        check_values(checker, &at("values"), &factor.name, &factor.values, random);
    }
    let grid_count = raw
        .factors
        .iter()
        .filter_map(|f| f.values.count())
        .try_fold(1u64, |product, count| product.checked_mul(count));
    match raw.design {
        Design::Grid if raw.factors.iter().all(|f| f.values.count().is_some()) => {
            if grid_count.is_none_or(|count| count > MAX_CONFIGURATIONS) {
                checker.error(
                    &[Seg::Field("factors")],
                    design_problem(
                        format!(
                            "the grid has {} configurations, more than a study runs ({MAX_CONFIGURATIONS})",
                            grid_count.map_or("over 2⁶⁴".to_owned(), |count| count.to_string())
                        ),
                        "use fewer values, or draw `Random(samples: …)` configurations",
                    ),
                );
            }
        }
        Design::Grid | Design::Table { .. } => {}
        Design::Random { samples, method, .. } => {
            let most = match method {
                Sampling::LatinHypercube => MAX_LATIN_HYPERCUBE_SAMPLES,
                _ => MAX_CONFIGURATIONS,
            };
            if samples == 0 || samples > most {
                checker.error(
                    &[Seg::Field("design")],
                    design_problem(
                        format!("{samples} samples: a study draws from 1 to {most} with this method"),
                        "write a number of samples in that range",
                    ),
                );
            }
            if method == Sampling::Sobol && raw.factors.len() > MAX_SOBOL_FACTORS {
                checker.error(
                    &[Seg::Field("design")],
                    design_problem(
                        format!(
                            "a Sobol design of {} factors: railmodal holds direction numbers for {MAX_SOBOL_FACTORS}",
                            raw.factors.len()
                        ),
                        "use `LatinHypercube` or `Uniform`, or fewer factors",
                    ),
                );
            }
        }
    }
    let limits = raw.limits;
    for (field, value) in
        [("unloading", limits.unloading), ("rise", limits.rise), ("acceleration", limits.acceleration)]
    {
        if let Some(value) = value {
            let path = [Seg::Field("limits"), Seg::Field(field)];
            let value = checker.finite(&path, value, || format!("the {field} limit"));
            checker.positive(&path, value, || format!("the {field} limit"), "");
        }
    }
    let mut factors: Vec<Factor> =
        raw.factors.into_iter().map(|f| Factor { name: f.name, values: f.values }).collect();
    let mut rows = Vec::new();
    if let Design::Table { path } = &raw.design {
        let table = table(checker, path, read);
        // Each factor's values: its column, as a list (the plots' axes).
        factors = table
            .names
            .iter()
            .enumerate()
            .map(|(column, name)| Factor {
                name: name.clone(),
                values: Values::List(table.rows.iter().map(|row| row[column]).collect()),
            })
            .collect();
        name_locations = table.locations;
        rows = table.rows;
    }
    Study {
        name: raw.name,
        model: raw.model,
        scenario: raw.scenario,
        contact: raw.contact,
        factors,
        design: raw.design,
        limits,
        name_locations,
        table: rows,
        file: checker.file().to_owned(),
    }
}

/// A `Table` design's CSV as read.
struct Table {
    names: Vec<String>,
    locations: Vec<(String, crate::Location)>,
    rows: Vec<Vec<f64>>,
}

/// Reads a `Table` design's CSV at `path` (relative to the study file):
/// a header of factor names (parameter names, each once), then one row of
/// finite values per configuration. Every problem is located in the CSV,
/// at most 20.
fn table(checker: &mut Checker<'_>, path: &str, read: &mut crate::ReadProfile<'_>) -> Table {
    let mut table = Table { names: Vec::new(), locations: Vec::new(), rows: Vec::new() };
    let here = [Seg::Field("design")];
    let (file, text) = match read(path) {
        Ok(read) => read,
        Err(reason) => {
            checker.error(
                &here,
                design_problem(
                    format!("cannot read the table `{path}`: {reason}"),
                    "give the CSV's path relative to the study file",
                ),
            );
            return table;
        }
    };
    let mut rows = crate::csv::csv_rows(&text);
    let Some(header) = rows.next() else {
        checker.error_in(
            &file,
            &text,
            0..text.len().min(1),
            design_problem(
                "the table is empty",
                "write a header of factor names, then one row per configuration",
            ),
        );
        return table;
    };
    let mut errors = 0;
    for (name, span) in &header.cells {
        if let Some(reason) = crate::NameKind::Parameter.invalid_reason(name) {
            checker.error_in(
                &file,
                &text,
                span.clone(),
                Problem::InvalidName { kind: crate::NameKind::Parameter, name: name.to_string(), reason },
            );
            errors += 1;
        } else if table.names.iter().any(|other| other == name) {
            checker.error_in(
                &file,
                &text,
                span.clone(),
                design_problem(
                    format!("the factor `{name}` is named twice"),
                    "give each parameter one column",
                ),
            );
            errors += 1;
        }
        table.names.push(name.to_string());
        table.locations.push((file.clone(), crate::Location::from_span(&text, span.clone())));
    }
    for row in rows {
        if errors >= 20 {
            break;
        }
        if row.cells.len() != table.names.len() {
            checker.error_in(
                &file,
                &text,
                row.span.clone(),
                design_problem(
                    format!("this row has {} cells, the header {}", row.cells.len(), table.names.len()),
                    "give every configuration a value for each factor",
                ),
            );
            errors += 1;
            continue;
        }
        let mut values = Vec::with_capacity(row.cells.len());
        for (cell, span) in &row.cells {
            match cell.parse::<f64>() {
                Ok(value) if value.is_finite() => values.push(value),
                _ => {
                    checker.error_in(
                        &file,
                        &text,
                        span.clone(),
                        design_problem(
                            format!("`{cell}` is not a finite number"),
                            "write every value as a number",
                        ),
                    );
                    errors += 1;
                }
            }
        }
        if values.len() == table.names.len() {
            table.rows.push(values);
        }
    }
    if table.rows.is_empty() && errors == 0 {
        checker.error_in(
            &file,
            &text,
            header.span.clone(),
            design_problem("the table has a header but no configurations", "add one row per configuration"),
        );
    }
    table
}

fn check_values(checker: &mut Checker<'_>, path: &[Seg], name: &str, values: &Values, random: bool) {
    let what = |end: &str| format!("factor `{name}`'s {end}");
    match values {
        Values::Range { .. } | Values::Normal { .. } if !random => checker.error(
            path,
            design_problem(
                format!("factor `{name}` gives a random distribution, which only a random design draws from"),
                "give a grid `List([…])`, `Linear(from:, to:, steps:)` or `Log(…)`, or draw `design: Random(samples: …)`",
            ),
        ),
        Values::List(_) | Values::Linear { .. } | Values::Log { .. } if random => checker.error(
            path,
            design_problem(
                format!("factor `{name}` gives grid values, and a random design draws each factor from a range"),
                "write `Range(from: …, to: …)` or `Normal(mean: …, sd: …)`, or use `design: Grid`",
            ),
        ),
        Values::List(list) => {
            if list.is_empty() {
                checker.error(path, design_problem(format!("factor `{name}` has no values"), "list at least one"));
            }
            for (index, &value) in list.iter().enumerate() {
                let mut at = path.to_vec();
                at.push(Seg::Index(index));
                checker.finite(&at, value, || what("value"));
            }
        }
        &Values::Linear { from, to, steps } | &Values::Log { from, to, steps } => {
            let log = matches!(values, Values::Log { .. });
            for (field, value) in [("from", from), ("to", to)] {
                let mut at = path.to_vec();
                at.push(Seg::Field(field));
                let value = checker.finite(&at, value, || what(field));
                if log {
                    checker.positive(&at, value, || what(field), "");
                }
            }
            if steps == 0 {
                let mut at = path.to_vec();
                at.push(Seg::Field("steps"));
                checker.error(&at, design_problem(format!("factor `{name}` has 0 steps"), "give at least 1"));
            }
        }
        &Values::Normal { mean, sd } => {
            for (field, value) in [("mean", mean), ("sd", sd)] {
                let mut at = path.to_vec();
                at.push(Seg::Field(field));
                let value = checker.finite(&at, value, || what(field));
                if field == "sd" {
                    checker.positive(&at, value, || what("standard deviation"), "");
                }
            }
        }
        &Values::Range { from, to } => {
            for (field, value) in [("from", from), ("to", to)] {
                let mut at = path.to_vec();
                at.push(Seg::Field(field));
                checker.finite(&at, value, || what(field));
            }
            if from.is_finite() && to.is_finite() && from >= to {
                checker.error(
                    path,
                    design_problem(
                        format!("factor `{name}`'s range runs from {from} to {to}"),
                        "write `from` below `to`",
                    ),
                );
            }
        }
    }
}

fn design_problem(message: impl Into<String>, help: &str) -> Problem {
    Problem::Design { message: message.into(), help: help.to_owned() }
}

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1: Wichura's AS 241
/// (PPND16), rational approximations good to about 10⁻¹⁶ relative.
fn normal_quantile(p: f64) -> f64 {
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        let a = [
            3.387_132_872_796_366_5,
            1.331_416_678_917_843_8e2,
            1.971_590_950_306_551_3e3,
            1.373_169_376_550_946e4,
            4.592_195_393_154_987e4,
            6.726_577_092_700_87e4,
            3.343_057_558_358_813e4,
            2.509_080_928_730_122_7e3,
        ];
        let b = [
            1.0,
            4.231_333_070_160_091e1,
            6.871_870_074_920_579e2,
            5.394_196_021_424_751e3,
            2.121_379_430_158_659_7e4,
            3.930_789_580_009_271e4,
            2.872_908_573_572_194_3e4,
            5.226_495_278_852_545e3,
        ];
        return q * polynomial(&a, r) / polynomial(&b, r);
    }
    let tail = if q < 0.0 { p } else { 1.0 - p };
    let r = (-tail.ln()).sqrt();
    let value = if r <= 5.0 {
        let r = r - 1.6;
        let c = [
            1.423_437_110_749_683_5,
            4.630_337_846_156_546,
            5.769_497_221_460_691,
            3.647_848_324_763_204_5,
            1.270_458_252_452_368_4,
            2.417_807_251_774_506e-1,
            2.272_384_498_926_918_4e-2,
            7.745_450_142_783_414e-4,
        ];
        let d = [
            1.0,
            2.053_191_626_637_759,
            1.676_384_830_183_803_8,
            6.897_673_349_851e-1,
            1.481_039_764_274_800_8e-1,
            1.519_866_656_361_645_7e-2,
            5.475_938_084_995_345e-4,
            1.050_750_071_644_416_9e-9,
        ];
        polynomial(&c, r) / polynomial(&d, r)
    } else {
        let r = r - 5.0;
        let e = [
            6.657_904_643_501_103,
            5.463_784_911_164_114,
            1.784_826_539_917_291_3,
            2.965_605_718_285_048_7e-1,
            2.653_218_952_657_612_4e-2,
            1.242_660_947_388_078_4e-3,
            2.711_555_568_743_487_6e-5,
            2.010_334_399_292_288_1e-7,
        ];
        let f = [
            1.0,
            5.998_322_065_558_88e-1,
            1.369_298_809_227_358e-1,
            1.487_536_129_085_061_5e-2,
            7.868_691_311_456_133e-4,
            1.846_318_317_510_054_8e-5,
            1.421_511_758_316_446e-7,
            2.044_263_103_389_939_7e-15,
        ];
        polynomial(&e, r) / polynomial(&f, r)
    };
    if q < 0.0 { -value } else { value }
}

/// Σ coefficients[k] xᵏ (Horner).
fn polynomial(coefficients: &[f64], x: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |sum, &c| sum * x + c)
}

/// SplitMix64's finaliser of `seed` and `stream`: independent streams for
/// every configuration from one seed.
fn mix(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    for _ in 0..2 {
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
    }
    z
}

/// xoshiro256** (Blackman and Vigna): a small, fast generator whose
/// sequence is the same on every platform (the designs are reproducible).
struct Xoshiro([u64; 4]);

impl Xoshiro {
    fn new(seed: u64) -> Self {
        // SplitMix64 fills the state (never all zero).
        let mut state = [0; 4];
        let mut z = seed;
        for word in &mut state {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            *word = x ^ (x >> 31);
        }
        Xoshiro(state)
    }

    fn next(&mut self) -> u64 {
        let s = &mut self.0;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1), 53 random bits.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..bound (Lemire's multiply-and-reject).
    fn below(&mut self, bound: u64) -> u64 {
        loop {
            let product = u128::from(self.next()) * u128::from(bound);
            let low = product as u64;
            if low >= bound.wrapping_neg() % bound {
                return (product >> 64) as u64;
            }
        }
    }
}

/// Primitive polynomials and initial direction numbers of Sobol dimensions
/// 2 to 21 (Joe and Kuo, "new-joe-kuo-6.21201"): degree s, the polynomial's
/// inner coefficients a, and m₁…m_s (odd, mₖ < 2ᵏ).
const SOBOL_POLYNOMIALS: [(u32, u32, &[u32]); 20] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
    (5, 11, &[1, 1, 5, 1, 1]),
    (5, 13, &[1, 1, 1, 3, 11]),
    (5, 14, &[1, 3, 5, 5, 31]),
    (6, 1, &[1, 3, 3, 9, 7, 49]),
    (6, 13, &[1, 1, 1, 15, 21, 21]),
    (6, 16, &[1, 3, 1, 13, 27, 49]),
    (6, 19, &[1, 1, 1, 15, 7, 5]),
    (6, 22, &[1, 3, 1, 15, 13, 25]),
    (6, 25, &[1, 1, 5, 5, 19, 61]),
    (7, 1, &[1, 3, 7, 11, 23, 15, 103]),
    (7, 4, &[1, 3, 7, 13, 13, 15, 69]),
];

/// Bits of a Sobol coordinate: 2³² points per dimension before they repeat.
const SOBOL_BITS: usize = 32;

/// A scrambled Sobol sequence: each dimension's direction numbers
/// multiplied by a random lower-triangular bit matrix with unit diagonal
/// (Matoušek's linear scramble) and its points XORed with a random shift.
/// Both keep every (t, m, s)-net property of the sequence.
#[derive(Debug)]
struct Sobol {
    directions: Vec<[u32; SOBOL_BITS]>,
    shifts: Vec<u32>,
}

impl Sobol {
    fn new(dimensions: usize, seed: u64) -> Self {
        let mut random = Xoshiro::new(mix(seed, 0x50B0_1000));
        let mut directions = Vec::with_capacity(dimensions);
        let mut shifts = Vec::with_capacity(dimensions);
        for dimension in 0..dimensions {
            let mut v = [0u32; SOBOL_BITS];
            if dimension == 0 {
                for (k, word) in v.iter_mut().enumerate() {
                    *word = 1 << (31 - k);
                }
            } else {
                let (s, a, m) = SOBOL_POLYNOMIALS[dimension - 1];
                let s = s as usize;
                for k in 0..SOBOL_BITS {
                    v[k] = if k < s {
                        m[k] << (31 - k)
                    } else {
                        let mut word = v[k - s] ^ (v[k - s] >> s);
                        for j in 1..s {
                            if (a >> (s - 1 - j)) & 1 == 1 {
                                word ^= v[k - j];
                            }
                        }
                        word
                    };
                }
            }
            // Row i of the scramble has its diagonal bit and random bits
            // left of it (the more significant bits).
            let rows: Vec<u32> = (0..SOBOL_BITS)
                .map(|i| {
                    let diagonal = 1u32 << (31 - i);
                    let above = if i == 0 { 0 } else { (random.next() as u32) & !((1u32 << (32 - i)) - 1) };
                    diagonal | above
                })
                .collect();
            for word in &mut v {
                let mut scrambled = 0u32;
                for (i, row) in rows.iter().enumerate() {
                    if (row & *word).count_ones() % 2 == 1 {
                        scrambled |= 1 << (31 - i);
                    }
                }
                *word = scrambled;
            }
            directions.push(v);
            shifts.push(random.next() as u32);
        }
        Sobol { directions, shifts }
    }

    /// Coordinate `dimension` of point `index`, in [0, 1).
    fn unit(&self, index: u64, dimension: usize) -> f64 {
        let v = &self.directions[dimension];
        let mut x = self.shifts[dimension];
        let mut bits = index;
        let mut k = 0;
        while bits != 0 {
            if bits & 1 == 1 {
                x ^= v[k % SOBOL_BITS];
            }
            bits >>= 1;
            k += 1;
        }
        // The middle of the point's 2⁻³² cell, never 0 or 1.
        (f64::from(x) + 0.5) / 4_294_967_296.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(text: &str) -> Study {
        Study::from_ron("s.ron", text).unwrap_or_else(|e| panic!("{e}")).0
    }

    fn errors(text: &str) -> String {
        Study::from_ron("s.ron", text).map(|_| ()).expect_err("refused").to_string()
    }

    const HEAD: &str = r#"Study(name: "s", model: "m.ron", scenario: "s.ron", "#;

    #[test]
    fn a_grid_runs_the_last_factor_fastest_with_exact_ends() {
        let s = study(&format!(
            "{HEAD} factors: [Factor(name: \"a\", values: List([1.0, 2.0])), \
             Factor(name: \"b\", values: Linear(from: 0.1, to: 0.7, steps: 3))])"
        ));
        assert_eq!(s.count(), 6);
        let sampler = s.sampler();
        let rows: Vec<Vec<f64>> = (0..6).map(|i| sampler.values(i)).collect();
        assert_eq!(rows[0], [1.0, 0.1]);
        assert_eq!(rows[1], [1.0, 0.1 + 0.6 * 0.5]);
        assert_eq!(rows[2], [1.0, 0.7]);
        assert_eq!(rows[5], [2.0, 0.7]);
    }

    #[test]
    fn log_values_are_geometric_with_exact_ends() {
        let values = Values::Log { from: 1e-3, to: 1e3, steps: 7 };
        let got: Vec<f64> = (0..7).map(|i| values.value(i)).collect();
        assert_eq!((got[0], got[6]), (1e-3, 1e3));
        for (i, value) in got.iter().enumerate() {
            let expected = 10f64.powi(i as i32 - 3);
            // exp(ln) of a sum: a few ulps of the logarithm, relative.
            assert!((value - expected).abs() <= 1e-14 * expected, "{i}: {value}");
        }
    }

    #[test]
    fn uniform_draws_repeat_for_a_seed_and_differ_for_another() {
        let text = |seed| {
            format!(
                "{HEAD} factors: [Factor(name: \"a\", values: Range(from: 2.0, to: 3.0))], \
                 design: Random(samples: 1000, seed: {seed}))"
            )
        };
        let (one, again, other) = (study(&text(1)), study(&text(1)), study(&text(2)));
        let draw = |s: &Study| (0..1000).map(|i| s.sampler().values(i)[0]).collect::<Vec<_>>();
        let (a, b, c) = (draw(&one), draw(&again), draw(&other));
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().all(|v| (2.0..3.0).contains(v)));
        // The mean of 1000 uniform draws is within 4.5 σ (σ = 1/√12000) of 2.5.
        let mean = a.iter().sum::<f64>() / 1000.0;
        assert!((mean - 2.5).abs() < 4.5 / 12000f64.sqrt(), "{mean}");
    }

    /// Each factor of a Latin hypercube has exactly one draw in each of the
    /// `samples` equal strata of its range.
    #[test]
    fn a_latin_hypercube_fills_every_stratum_of_every_factor_once() {
        let s = study(&format!(
            "{HEAD} factors: [Factor(name: \"a\", values: Range(from: 0.0, to: 1.0)), \
             Factor(name: \"b\", values: Range(from: -5.0, to: 5.0))], \
             design: Random(samples: 97, seed: 3, method: LatinHypercube))"
        ));
        let sampler = s.sampler();
        for (factor, (from, width)) in [(0.0, 1.0), (-5.0, 10.0)].into_iter().enumerate() {
            let mut strata: Vec<usize> =
                (0..97).map(|i| ((sampler.values(i)[factor] - from) / width * 97.0) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..97).collect::<Vec<_>>(), "factor {factor}");
        }
    }

    /// Φ⁻¹ at points whose quantiles are known (reference: bisection on
    /// `erfc`, itself good to an ulp there), to 2·10⁻¹⁵ relative in the
    /// centre and the lower tail (10⁻³⁰⁰ included), and to what p's own
    /// rounding allows near 1 (1 − p has 11 digits at p = 0.999999).
    #[test]
    fn the_normal_quantile_is_right_to_rounding() {
        for (p, expected, tolerance) in [
            (0.5, 0.0, 0.0),
            (0.975, 1.959_963_984_540_053_2, 2e-15),
            (0.3, -0.524_400_512_708_040_9, 2e-15),
            (0.022_750_131_948_179_21, -2.0, 2e-15),
            (1e-10, -6.361_340_902_404_057_5, 2e-15),
            (1e-300, -37.047_096_299_361_2, 2e-15),
            (0.999_999, 4.753_424_308_805_870_5, 1e-10),
        ] {
            let got = normal_quantile(p);
            assert!((got - expected).abs() <= tolerance * expected.abs(), "Φ⁻¹({p}) = {got}, not {expected}");
        }
        // Symmetric, to the rounding of 1 − 0.8 (0.19999999999999996).
        assert!((normal_quantile(0.2) + normal_quantile(0.8)).abs() <= 4.0 * f64::EPSILON);
    }

    /// A `Normal` factor of a Latin hypercube has one draw in each of the
    /// `samples` strata of equal probability (between the quantiles k/N and
    /// (k+1)/N), so its sample mean and deviation are close to the given
    /// ones; a grid design refuses it.
    #[test]
    fn normal_draws_fill_strata_of_equal_probability() {
        let s = study(&format!(
            "{HEAD} factors: [Factor(name: \"a\", values: Normal(mean: 2.0, sd: 0.5))], \
             design: Random(samples: 1000, seed: 9, method: LatinHypercube))"
        ));
        let sampler = s.sampler();
        let mut values: Vec<f64> = (0..1000).map(|i| sampler.values(i)[0]).collect();
        values.sort_by(f64::total_cmp);
        for (k, &value) in values.iter().enumerate() {
            let quantile = |p: f64| {
                if p <= 0.0 {
                    f64::NEG_INFINITY
                } else if p >= 1.0 {
                    f64::INFINITY
                } else {
                    2.0 + 0.5 * normal_quantile(p)
                }
            };
            let (low, high) = (quantile(k as f64 / 1000.0), quantile((k + 1) as f64 / 1000.0));
            assert!(low <= value && value <= high, "draw {k}: {value} outside [{low}, {high}]");
        }
        let mean = values.iter().sum::<f64>() / 1000.0;
        let sd = (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / 999.0).sqrt();
        assert!((mean - 2.0).abs() < 0.01 && (sd - 0.5).abs() < 0.01, "mean {mean}, sd {sd}");
        let message =
            errors(&format!("{HEAD} factors: [Factor(name: \"a\", values: Normal(mean: 2.0, sd: 0.5))])"));
        assert!(message.contains("only a random design draws from"), "{message}");
        let message = errors(&format!(
            "{HEAD} factors: [Factor(name: \"a\", values: Normal(mean: 2.0, sd: 0.0))], design: Random(samples: 5))"
        ));
        assert!(message.contains("standard deviation"), "{message}");
    }

    /// The first 2ᵐ points of a (scrambled) Sobol sequence put one point in
    /// each of the 2ᵐ equal intervals of every coordinate, and its first two
    /// coordinates form a (0, m, 2)-net: one point in every elementary box
    /// of area 2⁻ᵐ. Both properties fail for independent draws.
    #[test]
    fn sobol_points_are_nets() {
        let factors: Vec<String> = (0..MAX_SOBOL_FACTORS)
            .map(|i| format!("Factor(name: \"f{i}\", values: Range(from: 0.0, to: 1.0))"))
            .collect();
        let s = study(&format!(
            "{HEAD} factors: [{}], design: Random(samples: 1024, seed: 7, method: Sobol))",
            factors.join(", ")
        ));
        let sampler = s.sampler();
        let points: Vec<Vec<f64>> = (0..1024).map(|i| sampler.values(i)).collect();
        for dimension in 0..MAX_SOBOL_FACTORS {
            let mut cells: Vec<usize> = points.iter().map(|p| (p[dimension] * 1024.0) as usize).collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..1024).collect::<Vec<_>>(), "dimension {dimension}");
        }
        for split in 0..=10 {
            let (columns, rows) = (1usize << split, 1usize << (10 - split));
            let mut cells: Vec<usize> = points
                .iter()
                .map(|p| (p[0] * columns as f64) as usize * rows + (p[1] * rows as f64) as usize)
                .collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..1024).collect::<Vec<_>>(), "boxes {columns} × {rows}");
        }
    }

    #[test]
    fn bad_designs_are_located_with_what_would_be_right() {
        let message = errors(&format!(
            "{HEAD} factors: [Factor(name: \"a\", values: Range(from: 1.0, to: 2.0)), \
             Factor(name: \"a\", values: Linear(from: 1.0, to: 2.0, steps: 0))])"
        ));
        assert!(message.contains("only a random design draws from"), "{message}");
        assert!(message.contains("named twice"), "{message}");
        assert!(message.contains("0 steps"), "{message}");
        assert!(message.contains("s.ron:1:"), "{message}");
        let message = errors(&format!("{HEAD} factors: [])"));
        assert!(message.contains("at least one factor"), "{message}");
        let message = errors(&format!(
            "{HEAD} factors: [Factor(name: \"a\", values: Range(from: 2.0, to: 1.0))], \
             design: Random(samples: 0))"
        ));
        assert!(message.contains("from 2 to 1") && message.contains("0 samples"), "{message}");
        let message = errors(&format!(
            "{HEAD} factors: [Factor(name: \"a\", values: Log(from: 0.0, to: 1.0, steps: 3))], \
             limits: (rise: -0.03))"
        ));
        assert!(message.contains("greater than zero") || message.contains("positive"), "{message}");
        let huge: Vec<String> = (0..4)
            .map(|i| format!("Factor(name: \"f{i}\", values: Linear(from: 0.0, to: 1.0, steps: 1000))"))
            .collect();
        let message = errors(&format!("{HEAD} factors: [{}])", huge.join(", ")));
        assert!(message.contains("1000000000000 configurations"), "{message}");
    }
}
