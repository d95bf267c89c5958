//! `railmodal frf MODEL --input LINK --output NAME` and `railmodal frf MODEL
//! --track in-phase|antiphase|left|right --speed V --output NAME`: frequency
//! response to one rail link's height or to a harmonic track profile.

use std::fmt::Write as _;
use std::path::Path;

use railmodal_assembly::System;
use railmodal_modal::{track_frequency_response, unit_weight, weighted_frequency_response};
use railmodal_model::Model;
use railmodal_response::{Channel, Measure, Subject, dynamic_channels};
use serde_json::json;

use crate::cli::{Format, Track};
use crate::commands::json_text;
use crate::format::{Table, exact, significant};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;

/// The frequency grid, Hz.
pub(crate) struct Grid {
    pub(crate) from: f64,
    pub(crate) to: f64,
    pub(crate) points: usize,
    pub(crate) log: bool,
}

/// The most frequencies one call computes.
const MAX_POINTS: usize = 1_000_000;

impl Grid {
    fn frequencies(&self) -> Result<Vec<f64>, Failure> {
        let bad = |message: String, help: &str| Failure::Argument { message, help: Some(help.to_owned()) };
        if !(self.from.is_finite() && self.to.is_finite()) || self.from < 0.0 || self.to <= self.from {
            return Err(bad(
                format!("the frequency range --from {} --to {} is empty or negative", self.from, self.to),
                "give 0 ≤ --from < --to, in Hz",
            ));
        }
        if self.points < 2 || self.points > MAX_POINTS {
            return Err(bad(
                format!("--points {} is out of range", self.points),
                "give 2 to 1000000 frequencies",
            ));
        }
        if self.log && self.from <= 0.0 {
            return Err(bad(
                "--log needs --from > 0".to_owned(),
                "give the lowest frequency, e.g. --from 0.1",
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
#[derive(Clone, Copy, Debug)]
pub(crate) enum Source<'a> {
    /// One rail link's height (`--input LINK`).
    Link(&'a str),
    /// A harmonic track profile under every rail link (`--track`, `--speed`).
    Track { track: Track, speed: f64 },
}

impl Source<'_> {
    /// How the text and the plot name the input.
    fn describe(&self) -> String {
        match self {
            Source::Link(link) => format!("the rail height under `{link}`"),
            Source::Track { track, speed } => {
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

/// The channel `--output` names: one of `respond`'s (without the rise, zero
/// in the linear model), or a link by its name alone (its deflection).
fn find_output(model: &Model, file: &str, output: &str) -> Result<Channel, Failure> {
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
        Failure::Argument {
            message: format!("--output `{output}` is not a DOF, sensor or link of `{file}`"),
            help: Some(format!(
                "name a DOF or sensor ({}), optionally with :velocity or :acceleration, or a link with \
                 :deflection or :force ({})",
                points.join(", "),
                links.join(", ")
            )),
        }
    })
}

/// The response's unit: the channel's per metre of rail height.
fn per_metre(unit: &str) -> String {
    if unit.contains('/') { format!("({unit})/m") } else { format!("{unit}/m") }
}

pub(crate) fn run(
    path: &Path,
    source: Source<'_>,
    output: &str,
    grid: &Grid,
    plot: Option<&Path>,
    format: Format,
) -> Result<Outcome, Failure> {
    if let Source::Track { speed, .. } = source
        && !(speed.is_finite() && speed > 0.0)
    {
        return Err(Failure::Argument {
            message: format!("--speed {speed} is not a speed the vehicle can run at"),
            help: Some("give the speed over the track in m/s, > 0, e.g. --speed 20".to_owned()),
        });
    }
    let frequencies = grid.frequencies()?;
    if let Some(plot) = plot {
        output::check_plot_destination(plot)?;
    }
    let loaded = input::model(path)?;
    let model = &loaded.model;
    let system = System::new(model);
    let channel = find_output(model, &loaded.file, output)?;
    let omegas: Vec<f64> = frequencies.iter().map(|f| f * std::f64::consts::TAU).collect();
    let response = match source {
        Source::Link(link) => {
            let Some(column) = system.inputs.iter().position(|name| name == link) else {
                return Err(Failure::Argument {
                    message: format!("--input `{link}` is not a rail link of `{}`", loaded.file),
                    help: Some(format!("the rail links are: {}", system.inputs.join(", "))),
                });
            };
            let weight = unit_weight(&system, column);
            weighted_frequency_response(&system, &channel.row, &omegas, |_| weight.clone())
        }
        Source::Track { track, speed } => {
            track_frequency_response(model, &system, track.input(), speed, &channel.row, &omegas)
        }
    };
    let unit = per_metre(channel.unit);
    let unit = unit.as_str();
    let phase = |z: &faer::c64| z.im.atan2(z.re).to_degrees();
    let mut files = Vec::new();
    if let Some(path) = plot {
        // The curves are named after the output; the phase is unwrapped.
        let series = |values: Vec<f64>| {
            vec![plot::Series::line(output, frequencies.iter().copied().zip(values).collect())]
        };
        let frequency = || plot::Axis::new("frequency f", "Hz", grid.log);
        let panels = [
            plot::LinePanel {
                title: format!("|H| of `{output}` to {} ({})", source.describe(), model.name),
                x: frequency(),
                y: plot::Axis::log("|H|", unit),
                series: series(response.iter().map(|z| z.norm()).collect()),
            },
            plot::LinePanel {
                title: "phase (unwrapped)".to_owned(),
                x: frequency(),
                y: plot::Axis::linear("phase", "°"),
                series: series(plot::unwrapped_degrees(response.iter().map(phase))),
            },
        ];
        let svg = plot::line_panels(&panels).map_err(|message| Failure::Argument { message, help: None })?;
        files.push((path.to_owned(), svg));
    }
    let stdout = match format {
        Format::Text => {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "Frequency response of `{output}` to {} ({}), unit {unit}",
                source.describe(),
                model.name
            );
            if let Source::Track { speed, .. } = source {
                let _ = writeln!(
                    out,
                    "wavelength λ = V/f; phase relative to the track height under the vehicle origin (x = 0)"
                );
                let _ = writeln!(out);
                let mut table = Table::new(["f [Hz]", "λ [m]", "|H|", "phase [°]"]);
                for (f, z) in frequencies.iter().zip(&response) {
                    let wavelength = if *f > 0.0 { significant(speed / f, 5) } else { "∞".to_owned() };
                    table.row(vec![
                        significant(*f, 5),
                        wavelength,
                        significant(z.norm(), 5),
                        format!("{:.2}", phase(z)),
                    ]);
                }
                table.render(&mut out);
                return Ok(Outcome { stdout: out, files, ..Outcome::default() });
            }
            let _ = writeln!(out);
            let mut table = Table::new(["f [Hz]", "|H|", "phase [°]"]);
            for (f, z) in frequencies.iter().zip(&response) {
                table.row(vec![significant(*f, 5), significant(z.norm(), 5), format!("{:.2}", phase(z))]);
            }
            table.render(&mut out);
            out
        }
        Format::Csv => {
            let mut out = String::from("frequency_hz,magnitude,phase_deg,real,imaginary\n");
            for (f, z) in frequencies.iter().zip(&response) {
                let _ = writeln!(
                    out,
                    "{},{},{},{},{}",
                    exact(*f),
                    exact(z.norm()),
                    exact(phase(z)),
                    exact(z.re),
                    exact(z.im)
                );
            }
            out
        }
        Format::Json => json_text(&json!({
            "model": model.name,
            "input": match source { Source::Link(link) => Some(link), Source::Track { .. } => None },
            "track": match source { Source::Track { track, .. } => Some(track.input().as_str()), Source::Link(_) => None },
            "speed": match source { Source::Track { speed, .. } => Some(speed), Source::Link(_) => None },
            "output": output,
            "unit": unit,
            "frequency_hz": frequencies,
            "magnitude": response.iter().map(|z| z.norm()).collect::<Vec<_>>(),
            "phase_deg": response.iter().map(phase).collect::<Vec<_>>(),
            "real": response.iter().map(|z| z.re).collect::<Vec<_>>(),
            "imaginary": response.iter().map(|z| z.im).collect::<Vec<_>>(),
        })),
    };
    Ok(Outcome { stdout, files, ..Outcome::default() })
}
