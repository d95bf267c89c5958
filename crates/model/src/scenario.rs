//! The validated scenario: a run at constant speed over two rail profiles.

use crate::error::{ModelErrors, Problem, Warning};
use crate::file::{ProfileElement, Rail, ScenarioFile};
use crate::locate::Seg;
use crate::model::{Checker, Model, Parameter, parse};
use crate::number::Num;
use crate::signal::{RailProfile, Signal};

/// The most output samples a scenario may ask for: 10⁸ samples of one f64
/// channel are already 800 MB.
pub const MAX_SAMPLES: u64 = 100_000_000;

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Free-text name.
    pub name: String,
    /// Forward speed, m/s (> 0).
    pub speed: f64,
    /// Track coordinate of the vehicle-frame origin at t = 0, m.
    pub start: f64,
    /// Length of the record, s (> 0).
    pub duration: f64,
    /// Output sampling step, s (> 0).
    pub step: f64,
    /// The left rail's profile.
    pub left: RailProfile,
    /// The right rail's profile.
    pub right: RailProfile,
    /// The named numbers of the file (`parameters: { … }`), in its order,
    /// with their values; the fields above hold the values already.
    pub parameters: Vec<Parameter>,
}

impl Scenario {
    /// Parses and validates a scenario file for `model`. Warns where a rail
    /// has a profile but no link of the model stands on it.
    ///
    /// A `ProfileFile` cannot be read this way (an error at it says so):
    /// use [`Scenario::from_ron_reading`].
    pub fn from_ron(file: &str, text: &str, model: &Model) -> Result<(Scenario, Vec<Warning>), ModelErrors> {
        Scenario::from_ron_reading(file, text, model, &mut |_| {
            Err("this caller reads no other files: read the scenario with its directory".to_owned())
        })
    }

    /// [`Scenario::from_ron`], reading each `ProfileFile` with `read`: given
    /// the path as written, it returns the file's name for messages and its
    /// text, or why it cannot be read. Problems in a profile's CSV are
    /// located in it (their `file` is its name).
    pub fn from_ron_reading(
        file: &str,
        text: &str,
        model: &Model,
        read: &mut ReadProfile<'_>,
    ) -> Result<(Scenario, Vec<Warning>), ModelErrors> {
        let raw: ScenarioFile = parse(file, text)?;
        let mut checker = Checker::new(file, text);
        let scenario = scenario(&mut checker, &raw, model, read);
        checker.finish(scenario)
    }

    /// The number of output samples: times 0, step, 2·step, … ≤ duration.
    pub fn sample_count(&self) -> usize {
        sample_count(self.duration, self.step) as usize
    }

    /// The instants the grid's samples are evaluated at: s·step, as the
    /// fast path evaluates them. (Outputs report them as [`GridInstants`](crate::GridInstants),
    /// within an ulp: at a jump of the response the two can lie on its two
    /// sides, so a check of computed values evaluates here.)
    pub fn times(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.sample_count()).map(|index| index as f64 * self.step)
    }

    /// The same run over a track whose every height is `factor` times this
    /// one's (positions unchanged): before any wheel lifts, the response
    /// scales with it (a study's `critical_scale` is such a factor).
    pub fn with_heights_scaled(&self, factor: f64) -> Scenario {
        let scaled = |profile: &RailProfile| {
            RailProfile::new(
                profile
                    .elements()
                    .iter()
                    .map(|element| match element.clone() {
                        ProfileElement::Wedge { start, length, height } => {
                            ProfileElement::Wedge { start, length, height: height * factor }
                        }
                        ProfileElement::Ramp { start, length, height } => {
                            ProfileElement::Ramp { start, length, height: height * factor }
                        }
                        ProfileElement::Step { at, height } => {
                            ProfileElement::Step { at, height: height * factor }
                        }
                        ProfileElement::Profile(points) => ProfileElement::Profile(
                            points.into_iter().map(|(s, h)| (s, h * factor)).collect(),
                        ),
                        ProfileElement::ProfileFile { .. } => {
                            unreachable!("read into a Profile by validation")
                        }
                    })
                    .collect(),
            )
        };
        Scenario { left: scaled(&self.left), right: scaled(&self.right), ..self.clone() }
    }

    /// The profile of one rail.
    pub fn profile(&self, rail: Rail) -> &RailProfile {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }

    /// One input signal per rail link of `model`, in the order of
    /// [`Model::rail_links`] (the columns of Ke and Be). Breakpoints of
    /// different wheels within a relative 10⁻¹² of each other are one
    /// instant ([`crate::signal::merge_simultaneous`]), so that every route
    /// sees the same breakpoints.
    pub fn signals(&self, model: &Model) -> Vec<Signal> {
        self.signals_over(model, (f64::NEG_INFINITY, f64::INFINITY))
    }

    /// [`Scenario::signals`] over the record only (0 ≤ t ≤ `duration`):
    /// the knots after its end left out, and of those before t = 0 the
    /// last. A run over a long measured line then holds the knots it meets,
    /// not the line's, under every wheel; the values over the record are
    /// the whole signals'.
    pub fn record_signals(&self, model: &Model) -> Vec<Signal> {
        self.signals_over(model, (0.0, self.duration))
    }

    fn signals_over(&self, model: &Model, span: (f64, f64)) -> Vec<Signal> {
        let links = model.rail_links();
        let mut signals: Vec<Option<Signal>> = vec![None; links.len()];
        // Per rail, its profile's knots once for all its wheels.
        for rail in [Rail::Left, Rail::Right] {
            let on_rail: Vec<usize> = (0..links.len())
                .filter(|&i| model.links[links[i]].rail().unwrap_or(Rail::Left) == rail)
                .collect();
            if on_rail.is_empty() {
                continue;
            }
            let xs: Vec<f64> = on_rail.iter().map(|&i| model.links[links[i]].at[0].value).collect();
            let rail_signals = self.profile(rail).signals(self.speed, self.start, &xs, span);
            for (i, signal) in on_rail.into_iter().zip(rail_signals) {
                signals[i] = Some(signal);
            }
        }
        let mut signals: Vec<Signal> =
            signals.into_iter().map(|signal| signal.expect("every rail link stands on a rail")).collect();
        crate::signal::merge_simultaneous(&mut signals);
        signals
    }
}

/// Reads a `ProfileFile`: given the path as written, the file's name for
/// messages and its text, or why it cannot be read. The text is shared, so
/// that a caller which keeps it for its messages (and hands out the same
/// text for two rails of one file) holds it once.
pub type ReadProfile<'a> = dyn FnMut(&str) -> Result<(String, std::sync::Arc<String>), String> + 'a;

/// duration / step + 1, rounded down, allowing for the rounding of a
/// duration that is a whole number of steps (30 s / 1 ms).
fn sample_count(duration: f64, step: f64) -> f64 {
    (duration / step * (1.0 + 4.0 * f64::EPSILON)).floor() + 1.0
}

fn scenario(
    checker: &mut Checker<'_>,
    raw: &ScenarioFile,
    model: &Model,
    read: &mut ReadProfile<'_>,
) -> Scenario {
    let field = |name: &'static str| [Seg::Field(name)];
    checker.free_text(&field("name"), "the scenario's name", &raw.name);
    checker.read_parameters(&raw.parameters);
    let number = |checker: &mut Checker<'_>, name: &'static str, value: &Num, positive: bool| {
        let value = checker.number(&field(name), value, || format!("`{name}`"));
        if positive {
            let unit = if name == "speed" { " m/s" } else { " s" };
            checker.positive(&field(name), value, || format!("`{name}`"), unit);
        }
        value
    };
    let speed = number(checker, "speed", &raw.speed, true);
    let start = number(checker, "start", &raw.start, false);
    let duration = number(checker, "duration", &raw.duration, true);
    let step = number(checker, "step", &raw.step, true);
    if duration > 0.0 && step > 0.0 {
        let samples = sample_count(duration, step);
        if samples > MAX_SAMPLES as f64 {
            checker.error(&field("step"), Problem::TooManySamples { samples, limit: MAX_SAMPLES });
        }
    }

    let mut rail = |checker: &mut Checker<'_>, rail: Rail, elements: &[ProfileElement<Num>]| {
        let path = [Seg::Field("track"), Seg::Field(rail.as_str())];
        let mut resolved = Vec::with_capacity(elements.len());
        for (index, element) in elements.iter().enumerate() {
            let mut here = path.to_vec();
            here.push(Seg::Index(index));
            match element {
                ProfileElement::ProfileFile { path: csv } => {
                    here.push(Seg::Field("path"));
                    let points = match read(csv) {
                        Ok((name, csv_text)) => profile_points(checker, &name, &csv_text),
                        Err(reason) => {
                            checker.error(
                                &here,
                                Problem::Measured {
                                    message: format!("cannot read the profile `{csv}`: {reason}"),
                                    help: "give the CSV's path relative to the scenario file".to_owned(),
                                },
                            );
                            Vec::new()
                        }
                    };
                    resolved.push(ProfileElement::Profile(points));
                }
                element => {
                    // An element with an unknown name is left out: the
                    // error at the name makes the scenario invalid.
                    if let Some(element) = resolve(checker, &here, element, rail, index) {
                        self::element(checker, &here, &element, rail, index);
                        resolved.push(element);
                    }
                }
            }
        }
        let used = model.links.iter().any(|link| link.rail() == Some(rail));
        if !elements.is_empty() && !used {
            checker.warn(
                &path,
                format!("the {rail} rail has a profile but no link of model `{}` stands on it", model.name),
            );
        }
        RailProfile::new(resolved)
    };
    let left = rail(checker, Rail::Left, &raw.track.left);
    let right = rail(checker, Rail::Right, &raw.track.right);
    checker.warn_unused_parameters(&raw.parameters);
    let parameters = checker.parameters().to_vec();
    Scenario { name: raw.name.clone(), speed, start, duration, step, left, right, parameters }
}

/// A track element with each number as written or named resolved to its
/// value; `None` where a `Profile` point names an unknown parameter
/// (reported at the name). A field's errors leave it NaN, which the checks
/// that follow skip.
fn resolve(
    checker: &mut Checker<'_>,
    path: &[Seg],
    element: &ProfileElement<Num>,
    rail: Rail,
    index: usize,
) -> Option<ProfileElement> {
    let kind = element.kind();
    let number = |checker: &mut Checker<'_>, field: &'static str, num: &Num| {
        let mut here = path.to_vec();
        here.push(Seg::Field(field));
        checker.number(&here, num, || format!("`{field}` of {kind} {index} on the {rail} rail"))
    };
    Some(match element {
        ProfileElement::Wedge { start, length, height } => ProfileElement::Wedge {
            start: number(checker, "start", start),
            length: number(checker, "length", length),
            height: number(checker, "height", height),
        },
        ProfileElement::Ramp { start, length, height } => ProfileElement::Ramp {
            start: number(checker, "start", start),
            length: number(checker, "length", length),
            height: number(checker, "height", height),
        },
        ProfileElement::Step { at, height } => {
            ProfileElement::Step { at: number(checker, "at", at), height: number(checker, "height", height) }
        }
        // A point's numbers are checked with the point (`element`), as a
        // `ProfileFile`'s are: here only a name is resolved.
        ProfileElement::Profile(points) => {
            let mut resolved = Vec::with_capacity(points.len());
            let mut known = true;
            for (point, (s, h)) in points.iter().enumerate() {
                let mut at = |coordinate: usize, num: &Num| {
                    let mut here = path.to_vec();
                    here.extend([Seg::Index(0), Seg::Index(point), Seg::Index(coordinate)]);
                    checker.named(&here, num)
                };
                match (at(0, s), at(1, h)) {
                    (Some(s), Some(h)) => resolved.push((s, h)),
                    _ => known = false,
                }
            }
            if !known {
                return None;
            }
            ProfileElement::Profile(resolved)
        }
        ProfileElement::ProfileFile { path } => ProfileElement::ProfileFile { path: path.clone() },
    })
}

fn element(checker: &mut Checker<'_>, path: &[Seg], element: &ProfileElement, rail: Rail, index: usize) {
    let kind = element.kind();
    let what = |field: &str| format!("`{field}` of {kind} {index} on the {rail} rail");
    let at = |field: &'static str| {
        let mut path = path.to_vec();
        path.push(Seg::Field(field));
        path
    };
    match element {
        // Each number is finite and in range already (`resolve`), or NaN
        // after its error.
        ProfileElement::Wedge { length, .. } | ProfileElement::Ramp { length, .. } => {
            checker.non_negative(&at("length"), *length, || what("length"), " m");
        }
        ProfileElement::Step { .. } => {}
        // Read and checked by `profile_points` where the file is read.
        ProfileElement::ProfileFile { .. } => {}
        ProfileElement::Profile(points) => {
            let point = |point: usize, coordinate: usize| {
                let mut path = path.to_vec();
                path.extend([Seg::Index(0), Seg::Index(point), Seg::Index(coordinate)]);
                path
            };
            let mut finite = true;
            for (number, &(s, h)) in points.iter().enumerate() {
                let problems = profile_point_problems(points[..number].last().copied(), (s, h), || {
                    format!("point {number} of Profile {index} on the {rail} rail")
                });
                for (coordinate, problem) in problems {
                    checker.error(&point(number, coordinate), problem);
                    finite = false;
                }
            }
            if !finite {
                return;
            }
            let mut run_start = 0;
            for number in 1..=points.len() {
                if number < points.len() && points[number].0 < points[number - 1].0 {
                    let problem = Problem::DecreasingProfile {
                        index: number,
                        s: points[number].0,
                        previous: points[number - 1].0,
                    };
                    checker.error(&point(number, 0), problem);
                }
                if number == points.len() || points[number].0 != points[run_start].0 {
                    if number - run_start > 2 {
                        let problem = Problem::AmbiguousJump {
                            first: run_start,
                            last: number - 1,
                            s: points[run_start].0,
                        };
                        checker.error(&point(run_start + 2, 0), problem);
                    }
                    run_start = number;
                }
            }
        }
    }
}

/// What is wrong with a profile's point `(s, h)` after `previous`, by
/// coordinate (0 for s, 1 for h): the one rule for an inline `Profile` and
/// a `ProfileFile`. Each number finite and no larger than
/// [`LARGEST_MAGNITUDE`](crate::LARGEST_MAGNITUDE) (a smaller one is taken
/// as written, as a coordinate is: a measured profile's 10⁻¹³ m is zero
/// with rounding); the segment from `previous` no steeper than that
/// magnitude, so that its slope times a speed cannot overflow (a steeper
/// one is a jump: two points at one s). The order of s is checked apart.
fn profile_point_problems(
    previous: Option<(f64, f64)>,
    (s, h): (f64, f64),
    what: impl Fn() -> String,
) -> Vec<(usize, Problem)> {
    let largest = crate::model::LARGEST_MAGNITUDE;
    let mut problems = Vec::new();
    for (coordinate, (name, value)) in [("s", s), ("h", h)].into_iter().enumerate() {
        let what = || format!("{name} of {}", what());
        if !value.is_finite() {
            problems.push((coordinate, Problem::NonFinite { what: what(), value }));
        } else if value.abs() > largest {
            problems.push((coordinate, Problem::OutOfRange { what: what(), value }));
        }
    }
    if let (true, Some((previous_s, previous_h))) = (problems.is_empty(), previous)
        && s > previous_s
    {
        let gradient = (h - previous_h) / (s - previous_s);
        if gradient.is_nan() || gradient.abs() > largest {
            problems.push((1, Problem::SteepProfile { what: what(), gradient }));
        }
    }
    problems
}

/// The points of a `ProfileFile`'s CSV `text` (named `file`): two columns,
/// s and h in m, an optional header row, s non-decreasing and at most two
/// points at one s (a jump). Every problem is reported at its cell; the
/// points are read in one pass (a million are no burden).
fn profile_points(checker: &mut Checker<'_>, file: &str, text: &str) -> Vec<(f64, f64)> {
    let problem = |message: String, help: &str| Problem::Measured { message, help: help.to_owned() };
    // One point per line at most: asked for once, not grown by doubling
    // (which held up to twice the points' bytes), and refused with the
    // reason where the machine cannot hold them.
    let lines = text.bytes().filter(|&b| b == b'\n').count() + 1;
    let mut points: Vec<(f64, f64)> = Vec::new();
    if points.try_reserve_exact(lines).is_err() {
        checker.error_in(
            file,
            text,
            0..text.len().min(1),
            problem(
                format!("not enough memory to hold its {lines} points"),
                "split the profile, or run on a machine with more memory",
            ),
        );
        return points;
    }
    let mut errors = 0;
    let mut first = true;
    for row in crate::csv::csv_rows(text) {
        let cells = row.cells;
        let header = first && cells.iter().any(|(cell, _)| cell.parse::<f64>().is_err());
        first = false;
        if header {
            continue;
        }
        if errors >= 20 {
            break;
        }
        if cells.len() != 2 {
            checker.error_in(
                file,
                text,
                row.span.clone(),
                problem(
                    format!("this row has {} cells; a profile has two, s and h", cells.len()),
                    "write `s,h` in m on every row",
                ),
            );
            errors += 1;
            continue;
        }
        let mut values = [0.0; 2];
        let mut good = true;
        for (index, (cell, span)) in cells.iter().enumerate() {
            match cell.parse::<f64>() {
                Ok(value) => values[index] = value,
                Err(_) => {
                    checker.error_in(
                        file,
                        text,
                        span.clone(),
                        problem(format!("`{cell}` is not a finite number"), "write s and h as numbers in m"),
                    );
                    errors += 1;
                    good = false;
                }
            }
        }
        if !good {
            continue;
        }
        let [s, h] = values;
        // The rule an inline `Profile` has: magnitudes and gradients.
        let row = points.len();
        let problems =
            profile_point_problems(points.last().copied(), (s, h), || format!("the point on row {row}"));
        if !problems.is_empty() {
            for (coordinate, problem) in problems {
                checker.error_in(file, text, cells[coordinate].1.clone(), problem);
                errors += 1;
            }
            continue;
        }
        let span = cells[0].1.clone();
        match points.last() {
            Some(&(previous, _)) if s < previous => {
                checker.error_in(
                    file,
                    text,
                    span,
                    problem(
                        format!("s = {s} m comes after s = {previous} m"),
                        "list the points in increasing s; repeat an s to make a jump",
                    ),
                );
                errors += 1;
                continue;
            }
            _ => {}
        }
        let same = points.iter().rev().take_while(|&&(other, _)| other == s).count();
        if same >= 2 {
            checker.error_in(
                file,
                text,
                span,
                problem(
                    format!("a third point at s = {s} m; a jump takes exactly two"),
                    "keep only the value just before and the value just after the jump",
                ),
            );
            errors += 1;
            continue;
        }
        points.push((s, h));
    }
    if points.is_empty() && errors == 0 {
        checker.error_in(
            file,
            text,
            0..text.len().min(1),
            problem("the profile has no points".to_owned(), "write one `s,h` row per point"),
        );
    }
    points
}
