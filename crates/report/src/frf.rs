//! What `frf` reports: the frequency response from one rail link's height
//! or from a harmonic track profile to one output channel.

use railmodal_assembly::System;
use railmodal_modal::{Track, track_frequency_response, unit_weight, weighted_frequency_response};
use railmodal_model::Model;
use railmodal_response::{Channel, Measure, Subject, dynamic_channels};
use serde::Serialize;

use crate::ReportError;
use crate::request::{Field, Wording, wording};

/// The most frequencies one call computes.
pub const MAX_FREQUENCIES: usize = 1_000_000;

/// The frequency grid, Hz.
#[derive(Clone, Copy, Debug)]
pub struct FrequencyGrid {
    /// Lowest frequency, Hz (≥ 0; > 0 with `log`).
    pub from: f64,
    /// Highest frequency, Hz.
    pub to: f64,
    /// Number of frequencies, both ends included (2 to [`MAX_FREQUENCIES`]).
    pub points: usize,
    /// Logarithmic spacing.
    pub log: bool,
}

impl FrequencyGrid {
    /// The frequencies, Hz, or why the grid is not one.
    pub fn frequencies(&self) -> Result<Vec<f64>, ReportError> {
        let bad = |message: Wording, help: Wording| ReportError::request(message, Some(help));
        if !(self.from.is_finite() && self.to.is_finite()) || self.from < 0.0 || self.to <= self.from {
            return Err(bad(
                wording![
                    "the frequency range ",
                    Field::From,
                    format!(" {} ", self.from),
                    Field::To,
                    format!(" {} is empty or negative", self.to)
                ],
                wording!["give 0 ≤ ", Field::From, " < ", Field::To, ", in Hz"],
            ));
        }
        if self.points < 2 || self.points > MAX_FREQUENCIES {
            return Err(bad(
                wording![Field::Points, format!(" {} is out of range", self.points)],
                "give 2 to 1000000 frequencies".into(),
            ));
        }
        if self.log && self.from <= 0.0 {
            return Err(bad(
                wording![Field::Log, " needs ", Field::From, " > 0"],
                wording!["give the lowest frequency, e.g. ", Field::From, " 0.1"],
            ));
        }
        let last = (self.points - 1) as f64;
        Ok((0..self.points)
            .map(|i| {
                let t = i as f64 / last;
                if self.log {
                    self.from * (self.to / self.from).powf(t)
                } else {
                    self.from + (self.to - self.from) * t
                }
            })
            .collect())
    }
}

/// What drives the response.
#[derive(Clone, Debug)]
pub enum FrfSource {
    /// One rail link's height, by the link's name.
    Link(String),
    /// A harmonic track profile of wavelength V/f under every rail link,
    /// each at its own plan x.
    Track {
        /// How the two rails' profiles relate.
        track: Track,
        /// The vehicle's speed, m/s (> 0).
        speed: f64,
    },
}

impl FrfSource {
    /// Whether the source can drive a vehicle: a track input's speed must
    /// be positive and finite.
    pub fn check(&self) -> Result<(), ReportError> {
        match *self {
            FrfSource::Track { speed, .. } if !(speed.is_finite() && speed > 0.0) => {
                Err(ReportError::request(
                    wording![Field::Speed, format!(" {speed} is not a speed the vehicle can run at")],
                    Some(wording!["give the speed over the track in m/s, > 0, e.g. ", Field::Speed, " 20"]),
                ))
            }
            _ => Ok(()),
        }
    }

    /// How a title names the input.
    pub fn describe(&self) -> String {
        match self {
            FrfSource::Link(link) => format!("the rail height under `{link}`"),
            FrfSource::Track { track, speed } => {
                let rails = match track {
                    Track::InPhase => "both rails in phase",
                    Track::Antiphase => "the rails in antiphase (left +, right −)",
                    Track::Left => "the left rail only",
                    Track::Right => "the right rail only",
                };
                format!("a harmonic track profile at {speed} m/s, {rails}")
            }
        }
    }
}

/// H(iω) over a frequency grid. Serialised, this is `frf --format json`
/// (fields in alphabetical order, the order the keys always had).
#[derive(Clone, Debug, Serialize)]
pub struct FrfReport {
    /// The frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Im H.
    pub imaginary: Vec<f64>,
    /// The input rail link (`null` for a track input).
    pub input: Option<String>,
    /// |H|.
    pub magnitude: Vec<f64>,
    /// The model's name.
    pub model: String,
    /// The output channel, as asked.
    pub output: String,
    /// arg H, degrees in (−180, 180].
    pub phase_deg: Vec<f64>,
    /// Re H.
    pub real: Vec<f64>,
    /// The speed of a track input, m/s (`null` for a link input).
    pub speed: Option<f64>,
    /// The track input's kind (`null` for a link input).
    pub track: Option<&'static str>,
    /// H's unit: the output's per metre of rail height.
    pub unit: String,
    /// What drives the response.
    #[serde(skip)]
    pub source: FrfSource,
}

/// The channel `output` names: one of `respond`'s (without the rise, zero
/// in the linear model), or a link by its name alone (its deflection).
fn find_output(model: &Model, label: &str, output: &str) -> Result<Channel, ReportError> {
    let all: Vec<Channel> =
        dynamic_channels(model).into_iter().filter(|c| c.measure != Measure::Rise).collect();
    let found = all.iter().find(|c| c.name == output).or_else(|| {
        let link = model.links.iter().position(|link| link.name == output)?;
        all.iter().find(|c| c.measure == Measure::Deflection && c.subject == Subject::Link(link))
    });
    found.cloned().ok_or_else(|| {
        let mut points = model.dof_names();
        points.extend(model.sensors.iter().map(|sensor| sensor.name.clone()));
        let links: Vec<&str> = model.links.iter().map(|link| link.name.as_str()).collect();
        // A front end's other outputs may be files, while frf's output is
        // the channel (a published contract). Regression: an output named
        // `out.csv` was answered as an unknown channel only.
        let looks_like_a_file = output.contains('/')
            || [".csv", ".json", ".npz", ".txt", ".md", ".tex"].iter().any(|ext| output.ends_with(ext));
        let mut help = wording![format!(
            "name a DOF or sensor ({}), optionally with :velocity or :acceleration, or a link with \
             :deflection or :force ({})",
            points.join(", "),
            links.join(", ")
        )];
        if looks_like_a_file {
            help.0.extend(
                wording![
                    "; frf's ",
                    Field::Output,
                    " names the channel: to write the table to a file, give ",
                    Field::File,
                    " FILE"
                ]
                .0,
            );
        }
        ReportError::request(
            wording![Field::Output, format!(" `{output}` is not a DOF, sensor or link of `{label}`")],
            Some(help),
        )
    })
}

/// The response's unit: the channel's per metre of rail height.
fn per_metre(unit: &str) -> String {
    if unit.contains('/') { format!("({unit})/m") } else { format!("{unit}/m") }
}

impl FrfReport {
    /// The frequency response of `output` to `source` over `grid`; `label`
    /// names the model in messages (its file).
    pub fn new(
        model: &Model,
        label: &str,
        source: FrfSource,
        output: &str,
        grid: &FrequencyGrid,
    ) -> Result<Self, ReportError> {
        source.check()?;
        let frequencies = grid.frequencies()?;
        Self::at(model, label, source, output, frequencies)
    }

    /// [`FrfReport::new`] at the frequencies given (Hz, any order).
    pub fn at(
        model: &Model,
        label: &str,
        source: FrfSource,
        output: &str,
        frequencies: Vec<f64>,
    ) -> Result<Self, ReportError> {
        // The request's own rule, for every front end (Python passes any
        // list): a frequency is finite and not negative.
        if let Some(bad) = frequencies.iter().find(|f| !(f.is_finite() && **f >= 0.0)) {
            return Err(ReportError::request(
                format!("the frequency {bad} Hz is not finite and ≥ 0"),
                Some("give frequencies in Hz, from 0 up".into()),
            ));
        }
        let system = System::new(model);
        crate::usable(model, &system)?;
        let channel = find_output(model, label, output)?;
        let omegas: Vec<f64> = frequencies.iter().map(|f| f * std::f64::consts::TAU).collect();
        let response = match &source {
            FrfSource::Link(link) => {
                let Some(column) = system.inputs.iter().position(|name| name == link) else {
                    return Err(ReportError::request(
                        wording![Field::Input, format!(" `{link}` is not a rail link of `{label}`")],
                        Some(format!("the rail links are: {}", system.inputs.join(", ")).into()),
                    ));
                };
                let weight = unit_weight(&system, column);
                weighted_frequency_response(&system, &channel.row, &omegas, |_| weight.clone())
            }
            FrfSource::Track { track, speed } => {
                track_frequency_response(model, &system, *track, *speed, &channel.row, &omegas)
            }
        };
        Ok(FrfReport {
            imaginary: response.iter().map(|z| z.im).collect(),
            input: match &source {
                FrfSource::Link(link) => Some(link.clone()),
                FrfSource::Track { .. } => None,
            },
            magnitude: response.iter().map(|z| z.norm()).collect(),
            model: model.name.clone(),
            output: output.to_owned(),
            phase_deg: response.iter().map(|z| z.im.atan2(z.re).to_degrees()).collect(),
            real: response.iter().map(|z| z.re).collect(),
            speed: match &source {
                FrfSource::Track { speed, .. } => Some(*speed),
                FrfSource::Link(_) => None,
            },
            track: match &source {
                FrfSource::Track { track, .. } => Some(track.as_str()),
                FrfSource::Link(_) => None,
            },
            unit: per_metre(channel.unit),
            frequency_hz: frequencies,
            source,
        })
    }
}
