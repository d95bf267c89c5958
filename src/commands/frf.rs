//! `railmodal frf MODEL --input LINK --output NAME`: frequency response.

use std::fmt::Write as _;
use std::path::Path;

use railmodal_assembly::{OutputKind, System, named_output, output_names};
use railmodal_modal::frequency_response;
use serde_json::json;

use crate::cli::Format;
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

pub(crate) fn run(
    path: &Path,
    input: &str,
    output: &str,
    grid: &Grid,
    plot: Option<&Path>,
    format: Format,
) -> Result<Outcome, Failure> {
    let frequencies = grid.frequencies()?;
    if let Some(plot) = plot {
        output::check_destination(plot)?;
    }
    let loaded = input::model(path)?;
    let model = &loaded.model;
    let system = System::new(model);
    let Some(column) = system.inputs.iter().position(|name| name == input) else {
        return Err(Failure::Argument {
            message: format!("--input `{input}` is not a rail link of `{}`", loaded.file),
            help: Some(format!("the rail links are: {}", system.inputs.join(", "))),
        });
    };
    let Some(named) = named_output(model, output) else {
        return Err(Failure::Argument {
            message: format!("--output `{output}` is not a DOF, sensor or link of `{}`", loaded.file),
            help: Some(format!("the outputs are: {}", output_names(model).join(", "))),
        });
    };
    let omegas: Vec<f64> = frequencies.iter().map(|f| f * std::f64::consts::TAU).collect();
    let response = frequency_response(&system, column, &named.row, &omegas);
    let unit = match named.kind {
        OutputKind::Dof if output.ends_with(".bounce") => "m/m",
        OutputKind::Dof => "rad/m",
        _ => "m/m",
    };
    let phase = |z: &faer::c64| z.im.atan2(z.re).to_degrees();
    let mut files = Vec::new();
    if let Some(path) = plot {
        let series = |name: &str, value: &dyn Fn(&faer::c64) -> f64| {
            vec![plot::Series {
                name: name.to_owned(),
                points: frequencies.iter().zip(&response).map(|(f, z)| (*f, value(z))).collect(),
            }]
        };
        let frequency = || plot::Axis { label: "f [Hz]".to_owned(), log: grid.log };
        let panels = [
            plot::LinePanel {
                title: format!("|H| of `{output}` to the rail under `{input}` ({})", model.name),
                x: frequency(),
                y: plot::Axis { label: format!("|H| [{unit}]"), log: true },
                series: series("|H|", &|z| z.norm()),
            },
            plot::LinePanel {
                title: "phase".to_owned(),
                x: frequency(),
                y: plot::Axis { label: "phase [°]".to_owned(), log: false },
                series: series("phase", &phase),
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
                "Frequency response of `{output}` to the rail height under `{input}` ({}), unit {unit}\n",
                model.name
            );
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
            "input": input,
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
