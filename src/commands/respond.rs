//! `railmodal respond MODEL SCENARIO`: the closed-form time response.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use railmodal_assembly::{System, static_equilibrium};
use railmodal_duhamel::{
    BasisKind, Extremes, Grid, Instant, ModalBasis, Side, Trajectory, WheelContact, extremes, wheel_contact,
};
use railmodal_model::Model;
use railmodal_response::{Channel, ContactMode, Measure, Response, Subject, channels, wheels};
use serde_json::{Value, json};

use crate::cli::RespondFormat;
use crate::commands::json_text;
use crate::format::{Table, csv_field, exact, grid_time, significant};
use crate::input::{self, Failure};
use crate::output::{self, Outcome};
use crate::plot;

/// The most values (samples × channels) one run holds in memory: 5·10⁷
/// doubles are 400 MB, and their CSV text about 1 GB.
const MAX_VALUES: usize = 50_000_000;

/// Points per curve beyond which a plot shows each pixel column's minimum
/// and maximum instead of every sample (peaks stay visible).
const PLOT_POINTS: usize = 4000;

/// What the user asked for.
pub(crate) struct Request {
    pub(crate) outputs: Vec<String>,
    pub(crate) contact: ContactMode,
    pub(crate) at: Option<Vec<String>>,
    pub(crate) summary: bool,
    pub(crate) quiet: bool,
    pub(crate) plot: Option<PathBuf>,
    pub(crate) plot_channels: Option<Vec<String>>,
    pub(crate) output: Option<PathBuf>,
    pub(crate) format: RespondFormat,
}

/// The channel groups `--outputs` accepts besides channel names.
const GROUPS: [&str; 7] = ["all", "displacement", "velocity", "acceleration", "deflection", "force", "rise"];

/// The channels named, in the order asked (a group's in catalogue order
/// where the group is named), each once.
fn select(all: &[Channel], names: &[String], option: &str) -> Result<Vec<Channel>, Failure> {
    let mut chosen = vec![false; all.len()];
    let mut order: Vec<usize> = Vec::new();
    for name in names {
        let name = name.trim();
        let group = Measure::ALL.iter().find(|measure| measure.as_str() == name);
        let mut found = false;
        for (index, channel) in all.iter().enumerate() {
            if name == "all" || group == Some(&channel.measure) || channel.name == name {
                if !chosen[index] {
                    order.push(index);
                }
                chosen[index] = true;
                found = true;
            }
        }
        if !found && !GROUPS.contains(&name) {
            let examples: Vec<&str> = all
                .iter()
                .filter(|c| matches!(c.subject, Subject::Dof(0) | Subject::Sensor(0) | Subject::Link(0)))
                .map(|c| c.name.as_str())
                .take(6)
                .collect();
            return Err(Failure::Argument {
                message: format!("{option} `{name}` is neither a channel group nor a channel"),
                help: Some(format!(
                    "groups: {}; channels are named like {}",
                    GROUPS.join(", "),
                    examples.join(", ")
                )),
            });
        }
    }
    Ok(order.into_iter().map(|index| all[index].clone()).collect())
}

/// `T` (the value at T, after a jump) or `T-` (just before T).
fn parse_instant(text: &str) -> Result<Instant, Failure> {
    let text = text.trim();
    let (number, side) = match text.strip_suffix('-') {
        Some(number) => (number, Side::Before),
        None => (text, Side::After),
    };
    match number.parse::<f64>() {
        Ok(time) if time.is_finite() && time >= 0.0 => Ok(Instant { time, side }),
        _ => Err(Failure::Argument {
            message: format!("--at `{text}` is not a time ≥ 0 in seconds"),
            help: Some("write times like 11.7, or 11.7- for the value just before 11.7 s".to_owned()),
        }),
    }
}

pub(crate) fn run(model_path: &Path, scenario_path: &Path, request: &Request) -> Result<Outcome, Failure> {
    let instants = match &request.at {
        Some(times) => Some(times.iter().map(|text| parse_instant(text)).collect::<Result<Vec<_>, _>>()?),
        None => None,
    };
    if let Some(path) = &request.plot {
        output::check_plot_destination(path)?;
    }
    if let Some(path) = &request.output {
        output::check_destination(path)?;
    }
    let loaded = input::model(model_path)?;
    let model = &loaded.model;
    let scenario = input::scenario(scenario_path, model)?;
    let system = System::new(model);
    let statics = static_equilibrium(model, &system).map_err(|error| loaded.failure(error))?;
    // The linear model's wheels never leave the rail: no rise channels.
    let all: Vec<Channel> = channels(model, &statics)
        .into_iter()
        .filter(|c| request.contact == ContactMode::OneSided || c.measure != Measure::Rise)
        .collect();
    let chosen = select(&all, &request.outputs, "--outputs")?;
    if chosen.is_empty() {
        return Err(Failure::Argument {
            message: "--outputs selects no channel".to_owned(),
            help: Some("this model has no sensors or links of the kind asked for".to_owned()),
        });
    }
    let grid = Grid { step: scenario.step, count: scenario.sample_count() };
    let rows = instants.as_ref().map_or(grid.count, Vec::len);
    if rows.saturating_mul(chosen.len()) > MAX_VALUES {
        return Err(Failure::Argument {
            message: format!(
                "{rows} samples × {} channels = {} values is more than one run holds ({MAX_VALUES})",
                chosen.len(),
                rows.saturating_mul(chosen.len())
            ),
            help: Some("choose fewer channels with --outputs, or a larger `step` in the scenario".to_owned()),
        });
    }

    let basis =
        ModalBasis::new(&system).map_err(|error| Failure::Response { file: loaded.file.clone(), error })?;
    let end = instants.iter().flatten().map(|instant| instant.time).fold(grid.end(), f64::max);
    let signals = scenario.signals(model);
    let trajectory = match request.contact {
        ContactMode::Linear => Trajectory::new(&basis, &signals, end),
        ContactMode::OneSided => {
            Trajectory::one_sided(&basis, &system, &wheels(model, &statics), &signals, end)
                .map_err(|error| Failure::Response { file: loaded.file.clone(), error })?
        }
    };
    let response = match &instants {
        Some(instants) => trajectory.evaluate(instants, &chosen),
        None => trajectory.sample(grid, &chosen),
    };
    let wheel_forces: Vec<Channel> = all
        .iter()
        .filter(|c| {
            c.measure == Measure::Force
                && matches!(c.subject, Subject::Link(link) if model.links[link].rail().is_some())
        })
        .cloned()
        .collect();
    // The contact summary costs refinements on the exact response: only
    // when something shows it.
    let shown = request.summary || !request.quiet || request.format == RespondFormat::Json;
    let contact = if shown { wheel_contact(&trajectory, grid, &wheel_forces) } else { Vec::new() };
    let summary = Summary {
        contact_mode: request.contact,
        events: trajectory.events().iter().filter(|event| event.time <= grid.end()).count(),
        model,
        scenario: &scenario.name,
        grid,
        basis: &basis,
        breakpoints: trajectory.breakpoints().filter(|&t| t <= grid.end()).count(),
        contact: &contact,
    };

    let mut files = Vec::new();
    if let Some(path) = &request.plot {
        let plotted = match &request.plot_channels {
            Some(names) => select(&all, names, "--plot-channels")?,
            None => default_plot_channels(&chosen),
        };
        let plotted_response = trajectory.sample(grid, &plotted);
        let svg = plot_response(&plotted_response, &model.name, &scenario.name)
            .map_err(|message| Failure::Argument { message, help: None })?;
        files.push((path.clone(), svg));
    }

    let text = if request.summary {
        // Extremes over the grid whatever --at asked for: they describe the run.
        let peaks = match &instants {
            Some(_) => extremes(&trajectory, grid, &trajectory.sample(grid, &chosen)),
            None => extremes(&trajectory, grid, &response),
        };
        match request.format {
            RespondFormat::Json => json_text(&summary.json(&chosen, Some(&peaks))),
            _ => summary.text(&chosen, Some(&peaks)),
        }
    } else {
        let limits = instants.as_ref().filter(|list| list.iter().any(|i| i.side == Side::Before));
        match request.format {
            RespondFormat::Csv => csv(&response, limits.map(Vec::as_slice), instants.is_none()),
            RespondFormat::Json => json_text(&json_response(&response, instants.as_deref(), &summary)),
            RespondFormat::Text => table(&response, limits.map(Vec::as_slice)),
        }
    };
    let stderr = if !request.summary && !request.quiet { summary.text(&chosen, None) } else { String::new() };
    match &request.output {
        Some(path) => {
            files.push((path.clone(), text));
            Ok(Outcome { stdout: String::new(), stderr, files, ..Outcome::default() })
        }
        None => Ok(Outcome { stdout: text, stderr, files, ..Outcome::default() }),
    }
}

fn limit_name(side: Side) -> &'static str {
    match side {
        Side::Before => "before",
        Side::After => "at",
    }
}

/// The contract's CSV: `t`, then one column per channel (with `--at` and a
/// left limit among the instants, a `limit` column after `t`).
/// Grid times are printed as their decimal multiples of the step, times
/// given with `--at` exactly.
fn csv(response: &Response, limits: Option<&[Instant]>, on_grid: bool) -> String {
    let mut out = String::with_capacity(response.times.len() * response.channels.len() * 22);
    out.push('t');
    if limits.is_some() {
        out.push_str(",limit");
    }
    for channel in &response.channels {
        out.push(',');
        out.push_str(&csv_field(&channel.name));
    }
    out.push('\n');
    for (row, &t) in response.times.iter().enumerate() {
        out.push_str(&if on_grid { grid_time(t) } else { exact(t) });
        if let Some(limits) = limits {
            out.push(',');
            out.push_str(limit_name(limits[row].side));
        }
        for c in 0..response.channels.len() {
            out.push(',');
            out.push_str(&exact(response.values[(row, c)]));
        }
        out.push('\n');
    }
    out
}

fn table(response: &Response, limits: Option<&[Instant]>) -> String {
    let mut headers = vec!["t [s]".to_owned()];
    if limits.is_some() {
        headers.push("limit".to_owned());
    }
    headers.extend(response.channels.iter().map(|c| format!("{} [{}]", c.name, c.unit)));
    let mut table = Table::new(headers);
    for (row, &t) in response.times.iter().enumerate() {
        let mut cells = vec![significant(t, 6)];
        if let Some(limits) = limits {
            cells.push(limit_name(limits[row].side).to_owned());
        }
        cells.extend((0..response.channels.len()).map(|c| significant(response.values[(row, c)], 6)));
        table.row(cells);
    }
    let mut out = String::new();
    table.render(&mut out);
    out
}

fn json_response(response: &Response, instants: Option<&[Instant]>, summary: &Summary<'_>) -> Value {
    let channels: Vec<Value> = (0..response.channels.len())
        .map(|c| {
            let channel = &response.channels[c];
            json!({
                "name": channel.name,
                "measure": channel.measure.as_str(),
                "unit": channel.unit,
                "values": response.channel(c),
            })
        })
        .collect();
    let mut value = json!({
        "model": summary.model.name,
        "scenario": summary.scenario,
        "t": response.times,
        "channels": channels,
        "summary": summary.json(&response.channels, None),
    });
    if let Some(instants) = instants {
        value["limit"] = json!(instants.iter().map(|i| limit_name(i.side)).collect::<Vec<_>>());
    }
    value
}

/// The run's summary: the modal basis, wheel contact, and (with --summary)
/// every channel's extremes.
struct Summary<'a> {
    contact_mode: ContactMode,
    /// Lift-offs and touchdowns within the grid.
    events: usize,
    model: &'a Model,
    scenario: &'a str,
    grid: Grid,
    basis: &'a ModalBasis,
    breakpoints: usize,
    contact: &'a [WheelContact],
}

impl Summary<'_> {
    /// A wheel's rail link name.
    fn wheel_name(&self, wheel: &WheelContact) -> &str {
        &self.model.links[wheel.link].name
    }

    fn basis_name(&self) -> &'static str {
        match self.basis.kind {
            BasisKind::Undamped => "undamped real modes",
            BasisKind::Damped => "damped complex modes",
        }
    }

    fn text(&self, chosen: &[Channel], peaks: Option<&[Extremes]>) -> String {
        let mut out = String::new();
        let contact = match self.contact_mode {
            ContactMode::OneSided => format!("one-sided contact ({} lift-offs and touchdowns)", self.events),
            ContactMode::Linear => "linear contact (every wheel bonded)".to_owned(),
        };
        let _ = writeln!(
            out,
            "respond: `{}` over `{}`: {} samples, t = 0 … {} s, {} breakpoints and events; {}; {} (κ = {})",
            self.model.name,
            self.scenario,
            self.grid.count,
            significant(self.grid.end(), 6),
            self.breakpoints,
            contact,
            self.basis_name(),
            significant(self.basis.condition, 3)
        );
        if self.breakpoints == 0 {
            let _ = writeln!(
                out,
                "note: no track feature reaches a wheel between t = 0 and {} s: the vehicle stays at rest \
                 (check the scenario's `start`, `speed` and `duration` against the profiles' positions)",
                significant(self.grid.end(), 6)
            );
        }
        if let Some(peaks) = peaks {
            let _ = writeln!(
                out,
                "\nExtremes over the grid and both limits of every breakpoint (`-`: just before):"
            );
            let mut table = Table::new(["channel", "unit", "min", "at t [s]", "max", "at t [s]"]);
            for (channel, peak) in chosen.iter().zip(peaks) {
                let time =
                    |t: f64, before: bool| format!("{}{}", significant(t, 6), if before { "-" } else { "" });
                table.row(vec![
                    channel.name.clone(),
                    channel.unit.to_owned(),
                    significant(peak.minimum, 5),
                    time(peak.time_of_minimum, peak.minimum_before_jump),
                    significant(peak.maximum, 5),
                    time(peak.time_of_maximum, peak.maximum_before_jump),
                ]);
            }
            table.render(&mut out);
        }
        if !self.contact.is_empty() {
            self.wheel_table(&mut out);
        }
        out
    }

    /// The wheel table: the same first columns in both modes, then the
    /// flights (one-sided) or the intervals of tension (linear).
    fn wheel_table(&self, out: &mut String) {
        let one_sided = self.contact_mode == ContactMode::OneSided;
        let _ = writeln!(
            out,
            "{}",
            if one_sided {
                "\nWheel–rail contact (one-sided: static + dynamic force, compression positive):"
            } else {
                "\nWheel–rail forces (static + dynamic, compression positive; linear: wheels bonded):"
            }
        );
        let mut headers = vec!["wheel", "Q₀ [kN]", "Q_min [kN]", "at t [s]", "ΔQ/Q₀"];
        if one_sided {
            headers.extend(["flights", "in air [s]", "max rise [mm]", "at t [s]"]);
        } else {
            headers.push("rail in tension");
        }
        let mut table = Table::new(headers);
        for wheel in self.contact {
            let mut cells = vec![
                self.wheel_name(wheel).to_owned(),
                significant(wheel.static_force / 1e3, 5),
                significant(wheel.minimum_force / 1e3, 5),
                significant(wheel.time_of_minimum, 6),
                wheel.unloading_ratio.map_or("—".to_owned(), |ratio| format!("{ratio:.3}")),
                losses_text(wheel),
            ];
            if one_sided {
                let rise = wheel.largest_rise();
                cells.extend([
                    if wheel.losses.is_empty() { "0".to_owned() } else { significant(wheel.time_lost(), 4) },
                    rise.map_or("—".to_owned(), |(rise, _)| significant(rise * 1e3, 4)),
                    rise.map_or("—".to_owned(), |(_, time)| significant(time, 6)),
                ]);
            }
            table.row(cells);
        }
        table.render(out);
        if let (false, Some((wheel, start))) = (one_sided, self.first_tension()) {
            let _ = writeln!(
                out,
                "\nwarning: the rail pulls wheel `{wheel}` down from t = {} s: a real wheel lifts there, and the \
                 linear model describes no real vehicle after that instant; rerun with --contact one-sided",
                significant(start, 9)
            );
        }
    }

    /// The earliest interval of negative force of the linear model.
    fn first_tension(&self) -> Option<(&str, f64)> {
        self.contact
            .iter()
            .filter_map(|wheel| wheel.losses.first().map(|loss| (self.wheel_name(wheel), loss.start)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    fn json(&self, chosen: &[Channel], peaks: Option<&[Extremes]>) -> Value {
        let contact: Vec<Value> = self
            .contact
            .iter()
            .map(|wheel| {
                let mut value = json!({
                    "link": self.wheel_name(wheel),
                    "static_force": wheel.static_force,
                    "minimum_force": wheel.minimum_force,
                    "time_of_minimum": wheel.time_of_minimum,
                    "unloading_ratio": wheel.unloading_ratio,
                    "contact_lost": wheel.losses.iter().map(|loss| {
                        let mut value = json!({
                            "start": loss.start, "end": loss.end, "until_end_of_record": loss.open,
                        });
                        if let Some((rise, time)) = loss.max_rise {
                            value["max_rise"] = json!(rise);
                            value["time_of_max_rise"] = json!(time);
                        }
                        value
                    }).collect::<Vec<_>>(),
                });
                if self.contact_mode == ContactMode::OneSided {
                    value["time_in_air"] = json!(wheel.time_lost());
                    value["largest_rise"] = json!(wheel.largest_rise().map_or(0.0, |(rise, _)| rise));
                }
                value
            })
            .collect();
        let mut value = json!({
            "model": self.model.name,
            "scenario": self.scenario,
            "samples": self.grid.count,
            "step": self.grid.step,
            "breakpoints": self.breakpoints,
            "modal_basis": self.basis_name(),
            "modal_condition_number": self.basis.condition,
            "contact": self.contact_mode.as_str(),
            "contact_events": self.events,
            "wheels": contact,
        });
        // The linear model's validity, plainly: the first instant at which
        // the rail would pull a wheel down, after which it is no vehicle's.
        if self.contact_mode == ContactMode::Linear {
            value["linear_model_valid_until"] = json!(self.first_tension().map(|(_, start)| start));
            value["first_tension_wheel"] = json!(self.first_tension().map(|(wheel, _)| wheel));
        }
        if let Some(peaks) = peaks {
            value["extremes"] = json!(
                chosen
                    .iter()
                    .zip(peaks)
                    .map(|(channel, peak)| json!({
                        "name": channel.name,
                        "unit": channel.unit,
                        "minimum": peak.minimum,
                        "time_of_minimum": peak.time_of_minimum,
                        "minimum_just_before": peak.minimum_before_jump,
                        "maximum": peak.maximum,
                        "time_of_maximum": peak.time_of_maximum,
                        "maximum_just_before": peak.maximum_before_jump,
                    }))
                    .collect::<Vec<_>>()
            );
        }
        value
    }
}

fn losses_text(wheel: &WheelContact) -> String {
    if wheel.losses.is_empty() {
        return "no".to_owned();
    }
    let intervals: Vec<String> = wheel
        .losses
        .iter()
        .take(3)
        .map(|loss| {
            let end = if loss.open { "end".to_owned() } else { significant(loss.end, 6) };
            format!("{}–{end} s", significant(loss.start, 6))
        })
        .collect();
    let more = wheel.losses.len().saturating_sub(3);
    // Shown as `start–end s` each: lift-off to touchdown (one-sided) or the
    // interval of tension (linear).
    if more > 0 { format!("{} (+{more} more)", intervals.join(", ")) } else { intervals.join(", ") }
}

/// Without --plot-channels: the chosen DOF displacements, or else the first
/// four chosen channels.
fn default_plot_channels(chosen: &[Channel]) -> Vec<Channel> {
    let displacements: Vec<Channel> = chosen
        .iter()
        .filter(|c| c.measure == Measure::Displacement && matches!(c.subject, Subject::Dof(_)))
        .cloned()
        .collect();
    if displacements.is_empty() { chosen.iter().take(4).cloned().collect() } else { displacements }
}

/// One panel per measure and unit, channels against time.
fn plot_response(response: &Response, model: &str, scenario: &str) -> Result<String, String> {
    let mut keys: Vec<(Measure, &str)> = Vec::new();
    for channel in &response.channels {
        if !keys.contains(&(channel.measure, channel.unit)) {
            keys.push((channel.measure, channel.unit));
        }
    }
    let panels: Vec<plot::LinePanel> = keys
        .iter()
        .enumerate()
        .map(|(index, &(measure, unit))| plot::LinePanel {
            title: if index == 0 {
                format!("{model} over {scenario}: {}", measure.as_str())
            } else {
                measure.as_str().to_owned()
            },
            x: plot::Axis::linear("time t", "s"),
            y: plot::Axis::linear(measure.as_str(), unit),
            series: (0..response.channels.len())
                .filter(|&c| response.channels[c].measure == measure && response.channels[c].unit == unit)
                .map(|c| {
                    plot::Series::line(
                        &response.channels[c].name,
                        thinned(&response.times, response.channel(c)),
                    )
                })
                .collect(),
        })
        .collect();
    plot::line_panels(&panels)
}

/// Every sample, or each bucket's minimum and maximum in time order.
fn thinned(times: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    if values.len() <= PLOT_POINTS {
        return times.iter().copied().zip(values.iter().copied()).collect();
    }
    let buckets = PLOT_POINTS / 2;
    let size = values.len().div_ceil(buckets);
    let mut points = Vec::with_capacity(PLOT_POINTS);
    for start in (0..values.len()).step_by(size) {
        let end = (start + size).min(values.len());
        let (mut low, mut high) = (start, start);
        for i in start..end {
            if values[i] < values[low] {
                low = i;
            }
            if values[i] > values[high] {
                high = i;
            }
        }
        for i in if low <= high { [low, high] } else { [high, low] } {
            points.push((times[i], values[i]));
        }
    }
    points
}
