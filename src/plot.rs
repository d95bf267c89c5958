//! SVG plots. plotters' SVG backend draws each panel's frame: captions,
//! grid, axes, tick marks and labels, as SVG `<text>` with a generic
//! `sans-serif` family laid out by plotters' built-in size estimate, so no
//! font file is read and the program draws the same picture on a machine
//! with no fonts installed. The data (curves, markers, reference lines and
//! legends) are written here as SVG elements with fractional pixel
//! coordinates: the backend rounds every coordinate to a whole pixel,
//! which draws a smooth curve as a staircase.
//!
//! One rule for the ticks of every figure:
//!
//! - A linear axis has 1, 2, 2.5 or 5·10ⁿ steps, at most 8 ticks along x and
//!   6 along y. Labels are plain decimals with one number of decimals per
//!   axis, zero written `0`, minus as `−`. When the largest tick is below
//!   0.01 or from 10⁴ on, the axis is in engineering units: its label
//!   carries the factor 10³ᵏ that brings the largest tick into [1, 1000),
//!   as `force [10³ N]` with ticks 0, 10, 20 for 0, 10 and 20 kN.
//! - A logarithmic axis has a tick per decade, and at 2 and 5 too when few
//!   decades show, labelled as plain decimals with the same engineering
//!   factor when they span at most six decades, as powers (`10⁻⁹`,
//!   `2·10⁻⁹`) otherwise.
//! - An axis in degrees steps by 15, 30, 45, 90, 180 or 360° and has no
//!   factor.
//!
//! Curves take the Okabe–Ito colours, which colour-blind readers tell
//! apart (without the yellow, too faint on white), and a dash pattern
//! cycling with another period: neighbouring curves, such as a repeated
//! pair of modes, differ in both, and solid curves are drawn first so that
//! a patterned curve on top of an identical solid one shows both. Every
//! curve is named in a legend beside the plot area, never over the data.

use std::fmt::Write as _;
use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, SegmentValue, ValueFormatter};
use plotters::prelude::*;
use railmodal_model::{Model, Role};

/// Pixels per panel of a line chart, without its legend.
const LINE_PANEL: (u32, u32) = (900, 420);

/// The most ticks along x and along y of a line chart.
const X_TICKS: usize = 8;
const Y_TICKS: usize = 6;

/// The Okabe–Ito palette without its yellow.
const PALETTE: [&str; 7] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"];

/// Dash patterns (SVG `stroke-dasharray`, empty for solid), cycled with a
/// period prime to the palette's: 28 curves before a style repeats.
const DASHES: [&str; 4] = ["", "7 4", "1.5 3", "10 3 2 3"];

const CURVE_WIDTH: f64 = 1.6;
const REFERENCE_COLOUR: &str = "#666666";
const REFERENCE_DASH: &str = "5 3";
const REFERENCE_WIDTH: f64 = 1.2;
const MARKER_RADIUS: f64 = 3.5;

/// Legend layout: font size, row height, sample line length, gaps.
const LEGEND_FONT: f64 = 12.0;
const LEGEND_ROW: f64 = 18.0;
const LEGEND_SAMPLE: f64 = 30.0;
const LEGEND_PAD: f64 = 8.0;
/// Between the plot area and the legend.
const LEGEND_GAP: f64 = 18.0;
/// Legend rows that fit beside one panel's plot area.
const LEGEND_ROWS: usize = 16;

/// An axis: the quantity, its unit (empty when dimensionless) and whether
/// the axis is logarithmic. The label reads `quantity [unit]`, with the
/// axis's engineering factor in the brackets when it has one.
pub(crate) struct Axis {
    pub(crate) quantity: String,
    pub(crate) unit: String,
    pub(crate) log: bool,
}

impl Axis {
    pub(crate) fn new(quantity: impl Into<String>, unit: impl Into<String>, log: bool) -> Axis {
        Axis { quantity: quantity.into(), unit: unit.into(), log }
    }

    pub(crate) fn linear(quantity: impl Into<String>, unit: impl Into<String>) -> Axis {
        Axis::new(quantity, unit, false)
    }

    pub(crate) fn log(quantity: impl Into<String>, unit: impl Into<String>) -> Axis {
        Axis::new(quantity, unit, true)
    }
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Style {
    /// A curve in the next colour and dash pattern.
    Line,
    /// A curve with a marker at each point (few, computed points).
    Markers,
    /// A thin grey dashed guide line (a slope, a bound), drawn beneath.
    Reference,
}

/// One curve, named in the legend.
pub(crate) struct Series {
    pub(crate) name: String,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) style: Style,
}

impl Series {
    pub(crate) fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series { name: name.into(), points, style: Style::Line }
    }

    pub(crate) fn markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series { name: name.into(), points, style: Style::Markers }
    }

    pub(crate) fn reference(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series { name: name.into(), points, style: Style::Reference }
    }
}

/// One panel of curves against a common x.
pub(crate) struct LinePanel {
    pub(crate) title: String,
    pub(crate) x: Axis,
    pub(crate) y: Axis,
    pub(crate) series: Vec<Series>,
}

/// One panel of horizontal bars, one per labelled value.
pub(crate) struct BarPanel {
    pub(crate) title: String,
    pub(crate) bars: Vec<(String, f64)>,
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn failed(error: impl std::fmt::Display) -> String {
    format!("the plot could not be drawn: {error}")
}

/// Phases in degrees made continuous: each step between neighbours is
/// taken as the one within ±180° (a step of exactly 180°, as an undamped
/// resonance gives, is kept), starting from the first value as given.
pub(crate) fn unwrapped_degrees(phases: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut offset = 0.0;
    let mut previous: Option<f64> = None;
    phases
        .into_iter()
        .map(|phase| {
            if !phase.is_finite() {
                return phase;
            }
            if let Some(last) = previous {
                let step = phase - last;
                if step.abs() > 180.0 {
                    offset -= 360.0 * (step / 360.0).round();
                }
            }
            previous = Some(phase);
            phase + offset
        })
        .collect()
}

/// A reference line `y = c·x^exponent` across the points' x, `factor`
/// times below the lowest of them, so that it runs beside the data
/// instead of over it. Empty without a point with x, y > 0.
pub(crate) fn power_law_below(points: &[(f64, f64)], exponent: f64, factor: f64) -> Vec<(f64, f64)> {
    let positive = || points.iter().filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite());
    let c = positive().map(|(x, y)| y / x.powf(exponent)).fold(f64::INFINITY, f64::min) / factor;
    let low = positive().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let high = positive().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    if !(c.is_finite() && low.is_finite()) {
        return Vec::new();
    }
    vec![(low, c * low.powf(exponent)), (high, c * high.powf(exponent))]
}

/// The x axis of a sweep over parameter `name`: its role and unit from
/// where the model uses it (a stiffness N/m, a damping N·s/m, a mass kg,
/// an inertia kg·m², a length m); `value of NAME` without a unit when it
/// is used in fields of different units, or nowhere.
pub(crate) fn parameter_axis(model: &Model, name: &str) -> Axis {
    let mut roles: Vec<Role> = Vec::new();
    for used in model.parameter_uses(name) {
        if !roles.contains(&used.role) {
            roles.push(used.role);
        }
    }
    match roles.as_slice() {
        [role] => Axis::linear(format!("{} {name}", role.as_str()), role.unit()),
        _ => Axis::linear(format!("value of {name}"), ""),
    }
}

/// One labelled tick.
#[derive(Clone, Debug)]
struct Tick {
    value: f64,
    label: String,
}

/// A linear or logarithmic axis with its ticks chosen and labelled (the
/// module's rule), as a plotters coordinate: plotters draws its grid and
/// labels; [`Scale::position`] places the data between whole pixels.
#[derive(Clone, Debug)]
struct Scale {
    range: Range<f64>,
    log: bool,
    major: Vec<Tick>,
    minor: Vec<f64>,
    /// The engineering factor 10^exponent in the axis's unit (0: none).
    exponent: i32,
}

impl Scale {
    fn new(range: Range<f64>, axis: &Axis, most: usize) -> Scale {
        if axis.log { log_scale(range, most) } else { linear_scale(range, most, axis.unit == "°") }
    }

    /// Where `value` falls from 0 (start) to 1 (end).
    fn fraction(&self, value: f64) -> f64 {
        let fraction = if self.log {
            (value.ln() - self.range.start.ln()) / (self.range.end.ln() - self.range.start.ln())
        } else {
            (value - self.range.start) / (self.range.end - self.range.start)
        };
        if fraction.is_finite() { fraction } else { 0.0 }
    }

    /// The pixel coordinate of `value` between the pixels `limit`, unrounded.
    fn position(&self, value: f64, limit: (i32, i32)) -> f64 {
        f64::from(limit.0) + self.fraction(value) * f64::from(limit.1 - limit.0)
    }

    /// `quantity [factor unit]`.
    fn description(&self, axis: &Axis) -> String {
        let factor =
            if self.exponent == 0 { String::new() } else { format!("10{}", superscript(self.exponent)) };
        let unit = [factor.as_str(), axis.unit.as_str()]
            .iter()
            .filter(|s| !s.is_empty())
            .copied()
            .collect::<Vec<_>>();
        if unit.is_empty() {
            axis.quantity.clone()
        } else {
            format!("{} [{}]", axis.quantity, unit.join(" "))
        }
    }
}

impl Ranged for Scale {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.position(*value, limit).round() as i32
    }

    /// The labelled ticks for the bold grid, the others for the light one.
    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.iter().map(|tick| tick.value).collect()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

impl ValueFormatter<f64> for Scale {
    fn format_ext(&self, value: &f64) -> String {
        let distance = |tick: &&Tick| (self.fraction(tick.value) - self.fraction(*value)).abs();
        self.major
            .iter()
            .min_by(|a, b| distance(a).total_cmp(&distance(b)))
            .map_or_else(String::new, |tick| tick.label.clone())
    }
}

/// The digits of `value` in superscript (`-3` → `⁻³`).
fn superscript(value: i32) -> String {
    value
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// `n·10^power` written out exactly, with `−power` decimals when negative
/// (zero as `0`, minus as `−`).
fn decimal(n: i64, power: i32) -> String {
    if n == 0 {
        return "0".to_owned();
    }
    let sign = if n < 0 { "−" } else { "" };
    let digits = n.unsigned_abs().to_string();
    if power >= 0 {
        return format!("{sign}{digits}{}", "0".repeat(power as usize));
    }
    let places = power.unsigned_abs() as usize;
    let padded = format!("{digits:0>width$}", width = places + 1);
    let (whole, fraction) = padded.split_at(padded.len() - places);
    format!("{sign}{whole}.{fraction}")
}

/// The factor 10³ᵏ of an axis whose largest tick has the decimal
/// exponent (floor of log₁₀) `exponent`: none from 0.01 to below 10⁴,
/// else the engineering one, bringing the largest tick into [1, 1000).
fn engineering(exponent: i32) -> i32 {
    if (-2..4).contains(&exponent) { 0 } else { 3 * exponent.div_euclid(3) }
}

fn digits(n: u64) -> i32 {
    n.checked_ilog10().map_or(0, |d| d as i32)
}

fn linear_scale(range: Range<f64>, most: usize, degrees: bool) -> Scale {
    let span = range.end - range.start;
    let indices = |step: f64| {
        let first = (range.start / step - 1e-9).ceil();
        let last = (range.end / step + 1e-9).floor();
        (first as i64, last as i64)
    };
    let count = |step: f64| {
        let (first, last) = indices(step);
        (last - first + 1).max(0) as usize
    };
    // Steps n·10^k, smallest first; the first with at most `most` ticks.
    let base = (span / most.max(1) as f64).log10().floor() as i32;
    let mut candidates: Vec<(i64, i32)> = Vec::new();
    if degrees && span >= 10.0 {
        candidates.extend([15, 30, 45, 90, 180, 360, 720, 1440, 2880, 5760].map(|n| (n, 0)));
    }
    for power in base - 1..=base + 2 {
        candidates.extend([(1, power), (2, power), (25, power - 1), (5, power)]);
    }
    let step_of = |(n, k): (i64, i32)| n as f64 * 10f64.powi(k);
    let (n, k) = candidates
        .iter()
        .copied()
        .find(|&c| count(step_of(c)) <= most)
        .unwrap_or(*candidates.last().unwrap_or(&(1, base + 2)));
    let step = step_of((n, k));
    let (first, last) = indices(step);
    let largest = first.unsigned_abs().max(last.unsigned_abs()) * n.unsigned_abs();
    let exponent = if degrees || largest == 0 { 0 } else { engineering(digits(largest) + k) };
    let major = (first..=last)
        .map(|i| Tick { value: i as f64 * step, label: decimal(i * n, k - exponent) })
        .collect();
    let parts = if n % 3 == 0 {
        3
    } else if n == 2 {
        4
    } else {
        5
    };
    let minor_step = step / parts as f64;
    let (first, last) = indices(minor_step);
    let minor = (first..=last).filter(|j| j % parts != 0).map(|j| j as f64 * minor_step).collect();
    Scale { range, log: false, major, minor, exponent }
}

/// A tick of a logarithmic axis, `m·10^d` as (m, d).
type Decade = (i64, i32);

fn log_scale(range: Range<f64>, most: usize) -> Scale {
    let (low, high) = (range.start, range.end);
    let inside = |&(m, d): &Decade| {
        let value = m as f64 * 10f64.powi(d);
        value >= low * (1.0 - 1e-9) && value <= high * (1.0 + 1e-9)
    };
    let decades = low.log10().floor() as i32 - 1..=high.log10().ceil() as i32 + 1;
    let ticks = |mantissas: &[i64]| -> Vec<Decade> {
        decades.clone().flat_map(|d| mantissas.iter().map(move |&m| (m, d))).filter(inside).collect()
    };
    let powers = ticks(&[1]);
    let one_two_five = ticks(&[1, 2, 5]);
    let (major, minor): (Vec<Decade>, Vec<Decade>) = if (2..=most).contains(&one_two_five.len()) {
        (one_two_five, ticks(&[3, 4, 6, 7, 8, 9]))
    } else if one_two_five.len() > most {
        let every = powers.len().div_ceil(most.max(1)).max(1) as i32;
        let (major, other): (Vec<_>, Vec<_>) = powers.iter().partition(|(_, d)| d.rem_euclid(every) == 0);
        if every == 1 { (major, ticks(&[2, 3, 4, 5, 6, 7, 8, 9])) } else { (major, other) }
    } else {
        (ticks(&[1, 2, 3, 4, 5, 6, 7, 8, 9]), Vec::new())
    };
    let value = |(m, d): Decade| m as f64 * 10f64.powi(d);
    let largest = major.last().map_or(0, |&(_, d)| d);
    let smallest = major.first().map_or(0, |&(_, d)| d);
    let mut exponent = engineering(largest);
    let plain = smallest - exponent >= -3;
    if !plain {
        exponent = 0;
    }
    let label = |(m, d): Decade| {
        if plain {
            decimal(m, d - exponent)
        } else if m == 1 {
            format!("10{}", superscript(d))
        } else {
            format!("{m}·10{}", superscript(d))
        }
    };
    Scale {
        range,
        log: true,
        major: major.iter().map(|&t| Tick { value: value(t), label: label(t) }).collect(),
        minor: minor.into_iter().map(value).collect(),
        exponent,
    }
}

/// The range of the values, widened by `pad` of its span (by a decade on
/// a log axis when it is a single value) and never empty.
fn padded_range(values: impl Iterator<Item = f64>, log: bool, pad: f64) -> Range<f64> {
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    if !(low.is_finite() && high.is_finite()) {
        return if log { 0.1..10.0 } else { 0.0..1.0 };
    }
    if log {
        let (low, high) = if high > low { (low, high) } else { (low / 10.0, high * 10.0) };
        let factor = (high / low).powf(pad);
        return low / factor..high * factor;
    }
    if high > low {
        let margin = pad * (high - low);
        low - margin..high + margin
    } else {
        let half = if low == 0.0 { 1.0 } else { 0.1 * low.abs() };
        low - half..high + half
    }
}

/// Text for SVG character data and attribute values.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A pixel coordinate to two decimals, without trailing zeros.
fn pixel(value: f64) -> String {
    let text = format!("{value:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".to_owned() } else { text.to_owned() }
}

/// How one series is stroked.
#[derive(Clone, Copy)]
struct Stroke {
    colour: &'static str,
    dash: &'static str,
    width: f64,
    markers: bool,
}

impl Stroke {
    fn attributes(self) -> String {
        let dash =
            if self.dash.is_empty() { String::new() } else { format!(" stroke-dasharray=\"{}\"", self.dash) };
        format!("stroke=\"{}\" stroke-width=\"{}\"{dash}", self.colour, self.width)
    }
}

/// The strokes of a panel's series: palette colours and dashes in order,
/// references grey.
fn strokes(series: &[Series]) -> Vec<Stroke> {
    let mut next = 0;
    series
        .iter()
        .map(|s| {
            if s.style == Style::Reference {
                return Stroke {
                    colour: REFERENCE_COLOUR,
                    dash: REFERENCE_DASH,
                    width: REFERENCE_WIDTH,
                    markers: false,
                };
            }
            let index = next;
            next += 1;
            Stroke {
                colour: PALETTE[index % PALETTE.len()],
                dash: DASHES[index % DASHES.len()],
                width: CURVE_WIDTH,
                markers: s.style == Style::Markers,
            }
        })
        .collect()
}

/// A rough width of `text` in the legend's font (no font is read).
fn text_width(text: &str) -> f64 {
    0.6 * LEGEND_FONT * text.chars().count() as f64
}

/// The legend's width for a panel's series (columns of `LEGEND_ROWS`).
fn legend_width(panel: &LinePanel) -> f64 {
    if panel.series.is_empty() {
        return 0.0;
    }
    let widest = panel.series.iter().map(|s| text_width(&s.name)).fold(0.0, f64::max);
    let columns = panel.series.len().div_ceil(LEGEND_ROWS) as f64;
    2.0 * LEGEND_PAD + columns * (LEGEND_SAMPLE + 6.0 + widest) + (columns - 1.0) * LEGEND_PAD
}

/// Line-chart panels stacked vertically, as one SVG document, each with
/// its legend to the right of its plot area.
pub(crate) fn line_panels(panels: &[LinePanel]) -> Result<String, String> {
    let legend = panels.iter().map(legend_width).fold(0.0, f64::max);
    let beside = if legend > 0.0 { (LEGEND_GAP + legend + 8.0).ceil() as u32 } else { 40 };
    let mut svg = String::new();
    let mut data = String::new();
    {
        let size = (LINE_PANEL.0 - 40 + beside, LINE_PANEL.1 * panels.len().max(1) as u32);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(failed)?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (panel, area) in panels.iter().zip(&areas) {
            data.push_str(&line_panel(area, panel, beside, legend)?);
        }
        root.present().map_err(failed)?;
    }
    Ok(with_data(svg, &data))
}

/// `svg` with `data` drawn last, over plotters' frame.
fn with_data(mut svg: String, data: &str) -> String {
    if let Some(end) = svg.rfind("</svg>") {
        svg.insert_str(end, data);
    }
    svg
}

/// Draws the frame of one panel and returns its data as SVG elements.
fn line_panel(area: &Area, panel: &LinePanel, beside: u32, legend: f64) -> Result<String, String> {
    // Non-finite points, and points at or below zero on a log axis, cannot
    // be drawn: the curve is broken there, not a failure.
    let visible = |point: &(f64, f64)| {
        point.0.is_finite()
            && point.1.is_finite()
            && (!panel.x.log || point.0 > 0.0)
            && (!panel.y.log || point.1 > 0.0)
    };
    let pieces: Vec<Vec<&[(f64, f64)]>> = panel
        .series
        .iter()
        .map(|series| series.points.split(|p| !visible(p)).filter(|piece| !piece.is_empty()).collect())
        .collect();
    let points = || pieces.iter().flatten().flat_map(|piece| piece.iter());
    // x spans the data exactly, unless markers at its ends need room.
    let markers = panel.series.iter().any(|s| s.style == Style::Markers);
    let x_pad = if markers { 0.03 } else { 0.0 };
    let x = Scale::new(padded_range(points().map(|p| p.0), panel.x.log, x_pad), &panel.x, X_TICKS);
    let y = Scale::new(padded_range(points().map(|p| p.1), panel.y.log, 0.05), &panel.y, Y_TICKS);
    let limits = frame(area, &panel.title, (&x, &panel.x), (&y, &panel.y), beside, true)?;
    let at = |p: &(f64, f64)| (x.position(p.0, limits.0), y.position(p.1, limits.1));

    let strokes = strokes(&panel.series);
    // References beneath, then solid curves, then patterned ones.
    let rank = |i: usize| match panel.series[i].style {
        Style::Reference => 0,
        _ => 1 + DASHES.iter().position(|d| *d == strokes[i].dash).unwrap_or(0),
    };
    let mut order: Vec<usize> = (0..panel.series.len()).collect();
    order.sort_by_key(|&i| rank(i));
    let mut out = String::new();
    for i in order {
        let (series, stroke) = (&panel.series[i], strokes[i]);
        let name = escape(&series.name);
        let class = if series.style == Style::Reference { "reference" } else { "curve" };
        let _ = write!(out, "<g class=\"{class}\"><title>{name}</title>");
        for piece in &pieces[i] {
            if piece.len() > 1 {
                let coordinates: Vec<String> = piece
                    .iter()
                    .map(|p| {
                        let (px, py) = at(p);
                        format!("{},{}", pixel(px), pixel(py))
                    })
                    .collect();
                let _ = write!(
                    out,
                    "\n<polyline fill=\"none\" {} stroke-linejoin=\"round\" points=\"{}\"/>",
                    stroke.attributes(),
                    coordinates.join(" ")
                );
            }
            if stroke.markers || piece.len() == 1 {
                for p in piece.iter() {
                    let (px, py) = at(p);
                    out.push_str(&marker(px, py, stroke.colour));
                }
            }
        }
        out.push_str("\n</g>\n");
    }
    if !panel.series.is_empty() {
        out.push_str(&legend_svg(
            &panel.series,
            &strokes,
            f64::from(limits.0.1) + LEGEND_GAP,
            f64::from(limits.1.1),
            legend,
        ));
    }
    Ok(out)
}

/// A plot area's pixel limits: (left, right) and (bottom, top).
type PixelLimits = ((i32, i32), (i32, i32));

/// Draws a panel's frame on `area` — caption, axes with their ticks and
/// labels, and (with `grid`) the grid lines — leaving `right` pixels beside
/// it; returns the plot area's pixel limits ((left, right), (bottom, top)).
fn frame(
    area: &Area,
    title: &str,
    (x, x_axis): (&Scale, &Axis),
    (y, y_axis): (&Scale, &Axis),
    right: u32,
    grid: bool,
) -> Result<PixelLimits, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .margin_right(right)
        .x_label_area_size(48)
        .y_label_area_size(68)
        .build_cartesian_2d(x.clone(), y.clone())
        .map_err(failed)?;
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x.description(x_axis)).y_desc(y.description(y_axis)).label_style(("sans-serif", 14));
    if grid {
        mesh.bold_line_style(BLACK.mix(0.16)).light_line_style(BLACK.mix(0.06));
    } else {
        mesh.disable_mesh();
    }
    mesh.draw().map_err(failed)?;
    let (columns, rows) = chart.plotting_area().get_pixel_range();
    Ok(((columns.start, columns.end - 1), (rows.end - 1, rows.start)))
}

fn marker(x: f64, y: f64, colour: &str) -> String {
    format!(
        "\n<circle class=\"marker\" cx=\"{}\" cy=\"{}\" r=\"{MARKER_RADIUS}\" fill=\"{colour}\" stroke=\"#FFFFFF\" stroke-width=\"0.8\"/>",
        pixel(x),
        pixel(y)
    )
}

/// A framed legend with its top left corner at (`left`, `top`).
fn legend_svg(series: &[Series], strokes: &[Stroke], left: f64, top: f64, width: f64) -> String {
    let rows = series.len().min(LEGEND_ROWS);
    let widest = series.iter().map(|s| text_width(&s.name)).fold(0.0, f64::max);
    let column = LEGEND_SAMPLE + 6.0 + widest + LEGEND_PAD;
    let height = 2.0 * LEGEND_PAD + rows as f64 * LEGEND_ROW - 6.0;
    let mut out = format!(
        "<g class=\"legend\">\n<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#FFFFFF\" stroke=\"#BBBBBB\" stroke-width=\"1\"/>",
        pixel(left),
        pixel(top),
        pixel(width),
        pixel(height)
    );
    for (index, (series, stroke)) in series.iter().zip(strokes).enumerate() {
        let x = left + LEGEND_PAD + (index / LEGEND_ROWS) as f64 * column;
        let y = top + LEGEND_PAD - 3.0 + ((index % LEGEND_ROWS) as f64 + 0.5) * LEGEND_ROW;
        let _ = write!(
            out,
            "\n<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {}/>",
            pixel(x),
            pixel(y),
            pixel(x + LEGEND_SAMPLE),
            pixel(y),
            stroke.attributes()
        );
        if stroke.markers {
            out.push_str(&marker(x + LEGEND_SAMPLE / 2.0, y, stroke.colour));
        }
        let _ = write!(
            out,
            "\n<text x=\"{}\" y=\"{}\" dy=\"0.35em\" font-family=\"sans-serif\" font-size=\"{LEGEND_FONT}\" fill=\"#000000\">{}</text>",
            pixel(x + LEGEND_SAMPLE + 6.0),
            pixel(y),
            escape(&series.name)
        );
    }
    out.push_str("\n</g>\n");
    out
}

/// Bar panels in a grid of `columns`, as one SVG document: positive bars
/// blue, negative vermillion (Okabe–Ito), the value axis, labelled
/// `value`, symmetric about zero.
pub(crate) fn bar_panels(
    title: &str,
    value: &str,
    panels: &[BarPanel],
    columns: usize,
) -> Result<String, String> {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let bars = panels.iter().map(|panel| panel.bars.len()).max().unwrap_or(1);
    let panel_height = 106 + 22 * bars as u32;
    let mut svg = String::new();
    {
        // Wide enough for the title at ~9 px per character.
        let width = (420 * columns as u32).max(40 + 9 * title.chars().count() as u32);
        let root =
            SVGBackend::with_string(&mut svg, (width, 40 + panel_height * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(failed)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(failed)?;
        let areas = root.split_evenly((rows, columns));
        for (panel, area) in panels.iter().zip(&areas) {
            bar_panel(area, panel, value)?;
        }
        root.present().map_err(failed)?;
    }
    Ok(svg)
}

fn bar_panel(area: &Area, panel: &BarPanel, value: &str) -> Result<(), String> {
    let n = panel.bars.len();
    let largest = panel.bars.iter().fold(0.0f64, |m, (_, v)| if v.is_finite() { m.max(v.abs()) } else { m });
    let extent = if largest > 0.0 { 1.1 * largest } else { 1.0 };
    let axis = Axis::linear(value, "");
    let x = Scale::new(-extent..extent, &axis, 5);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 13))
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(110)
        .build_cartesian_2d(x.clone(), (0..n).into_segmented())
        .map_err(failed)?;
    let names: Vec<&str> = panel.bars.iter().map(|(name, _)| name.as_str()).collect();
    let label = |value: &SegmentValue<usize>| match value {
        SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
            names.get(*i).map_or(String::new(), |s| (*s).to_owned())
        }
        SegmentValue::Last => String::new(),
    };
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n)
        .y_label_formatter(&label)
        .x_desc(x.description(&axis))
        .label_style(("sans-serif", 11))
        .bold_line_style(BLACK.mix(0.16))
        .light_line_style(BLACK.mix(0.06))
        .draw()
        .map_err(failed)?;
    chart
        // A component at rounding level would draw a hairline of the wrong
        // sign where the shape has none.
        .draw_series(panel.bars.iter().enumerate().filter(|(_, (_, v))| v.is_finite() && v.abs() > 1e-9).map(
            |(i, (_, value))| {
                let color =
                    if *value >= 0.0 { RGBColor(0x00, 0x72, 0xB2) } else { RGBColor(0xD5, 0x5E, 0x00) };
                let mut bar = Rectangle::new(
                    [(0.0, SegmentValue::Exact(i)), (*value, SegmentValue::Exact(i + 1))],
                    color.filled(),
                );
                bar.set_margin(3, 3, 0, 0);
                bar
            },
        ))
        .map_err(failed)?;
    Ok(())
}

/// A filled map of one value over two factors: a grid's cells, each
/// coloured by its value (viridis), with a colour bar, and contour
/// segments drawn over them (a lift-off boundary).
pub(crate) struct MapPanel {
    pub(crate) title: String,
    pub(crate) x: Axis,
    pub(crate) y: Axis,
    /// The colour bar's label.
    pub(crate) value: Axis,
    /// The grid's coordinates along x and along y, ascending.
    pub(crate) xs: Vec<f64>,
    pub(crate) ys: Vec<f64>,
    /// `values[i][j]` at (`xs[i]`, `ys[j]`); NaN is a cell left white (no value).
    pub(crate) values: Vec<Vec<f64>>,
    /// Contour segments in data coordinates, and what they are.
    pub(crate) contour: Vec<((f64, f64), (f64, f64))>,
    pub(crate) contour_name: String,
}

/// Viridis at nine stops: perceptually uniform and legible in grey and to
/// colour-blind readers.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x47, 0x2d, 0x7b),
    (0x3b, 0x52, 0x8b),
    (0x2c, 0x72, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x28, 0xae, 0x80),
    (0x5e, 0xc9, 0x62),
    (0xad, 0xdc, 0x30),
    (0xfd, 0xe7, 0x25),
];

/// The colour of `fraction` ∈ [0, 1] of the colour bar.
fn viridis(fraction: f64) -> String {
    let position = fraction.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let low = (position.floor() as usize).min(VIRIDIS.len() - 2);
    let t = position - low as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (VIRIDIS[low], VIRIDIS[low + 1]);
    format!("#{:02X}{:02X}{:02X}", mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The edges of the cells around grid coordinates `centres`: midway
/// between neighbours (geometrically on a log axis), half a spacing
/// beyond the ends.
fn cell_edges(centres: &[f64], log: bool) -> Vec<f64> {
    let to = |v: f64| if log { v.ln() } else { v };
    let from = |v: f64| if log { v.exp() } else { v };
    let c: Vec<f64> = centres.iter().map(|&v| to(v)).collect();
    if c.len() == 1 {
        let half = if c[0] == 0.0 { 0.5 } else { 0.05 * c[0].abs() };
        return vec![from(c[0] - half), from(c[0] + half)];
    }
    let mut edges = vec![from(c[0] - (c[1] - c[0]) / 2.0)];
    edges.extend(c.windows(2).map(|w| from((w[0] + w[1]) / 2.0)));
    edges.push(from(c[c.len() - 1] + (c[c.len() - 1] - c[c.len() - 2]) / 2.0));
    edges
}

/// The segments where the grid's `values` cross `level` (marching
/// squares, linear along each edge); squares with a NaN corner have none.
pub(crate) fn contour(
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<f64>],
    level: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let mut segments = Vec::new();
    for i in 0..xs.len().saturating_sub(1) {
        for j in 0..ys.len().saturating_sub(1) {
            // Corners counter-clockwise from (i, j).
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v: Vec<f64> = corners.iter().map(|&(a, b)| values[a][b]).collect();
            if v.iter().any(|value| !value.is_finite()) {
                continue;
            }
            let mut crossings = Vec::new();
            for edge in 0..4 {
                let (p, q) = (edge, (edge + 1) % 4);
                if (v[p] < level) != (v[q] < level) {
                    let t = (level - v[p]) / (v[q] - v[p]);
                    let (a, b) = (corners[p], corners[q]);
                    crossings.push((xs[a.0] + t * (xs[b.0] - xs[a.0]), ys[a.1] + t * (ys[b.1] - ys[a.1])));
                }
            }
            // Two crossings: one segment; four (a saddle): two, paired by
            // the side of the square's mean.
            match crossings.as_slice() {
                [a, b] => segments.push((*a, *b)),
                [a, b, c, d] => {
                    let mean = v.iter().sum::<f64>() / 4.0;
                    if (mean < level) == (v[0] < level) {
                        segments.extend([(*a, *d), (*b, *c)]);
                    } else {
                        segments.extend([(*a, *b), (*c, *d)]);
                    }
                }
                _ => {}
            }
        }
    }
    segments
}

/// One map panel as an SVG document.
pub(crate) fn map_panel(panel: &MapPanel) -> Result<String, String> {
    const BAR: f64 = 18.0;
    let finite: Vec<f64> = panel.values.iter().flatten().copied().filter(|v| v.is_finite()).collect();
    let (low, high) =
        finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let (low, high) = if finite.is_empty() {
        (0.0, 1.0)
    } else if low == high {
        (low - 0.5, high + 0.5)
    } else {
        (low, high)
    };
    let x_edges = cell_edges(&panel.xs, panel.x.log);
    let y_edges = cell_edges(&panel.ys, panel.y.log);
    let x = Scale::new(x_edges[0]..x_edges[x_edges.len() - 1], &panel.x, X_TICKS);
    let y = Scale::new(y_edges[0]..y_edges[y_edges.len() - 1], &panel.y, Y_TICKS);
    let bar_scale = Scale::new(low..high, &panel.value, Y_TICKS);
    let mut svg = String::new();
    let mut data = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(failed)?;
        let limits = frame(&root, &panel.title, (&x, &panel.x), (&y, &panel.y), 170, false)?;
        let px = |value: f64| x.position(value, limits.0);
        let py = |value: f64| y.position(value, limits.1);
        data.push_str("<g class=\"cells\">");
        for (i, column) in panel.values.iter().enumerate() {
            for (j, &value) in column.iter().enumerate() {
                if !value.is_finite() {
                    continue;
                }
                let (left, right) = (px(x_edges[i]), px(x_edges[i + 1]));
                let (top, bottom) = (py(y_edges[j + 1]), py(y_edges[j]));
                let _ = write!(
                    data,
                    "\n<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{}</title></rect>",
                    pixel(left),
                    pixel(top),
                    pixel(right - left + 0.3),
                    pixel(bottom - top + 0.3),
                    viridis((value - low) / (high - low)),
                    value
                );
            }
        }
        data.push_str("\n</g>\n");
        if !panel.contour.is_empty() {
            let _ = write!(data, "<g class=\"contour\"><title>{}</title>", escape(&panel.contour_name));
            for &((x0, y0), (x1, y1)) in &panel.contour {
                let _ = write!(
                    data,
                    "\n<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#FFFFFF\" stroke-width=\"4\" stroke-linecap=\"round\"/>\
                     <line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000000\" stroke-width=\"2\" stroke-linecap=\"round\"/>",
                    pixel(px(x0)),
                    pixel(py(y0)),
                    pixel(px(x1)),
                    pixel(py(y1)),
                    pixel(px(x0)),
                    pixel(py(y0)),
                    pixel(px(x1)),
                    pixel(py(y1))
                );
            }
            data.push_str("\n</g>\n");
        }
        // The colour bar beside the plot area, its ticks on the bar's scale.
        let left = f64::from(limits.0.1) + 28.0;
        let (bottom, top) = (f64::from(limits.1.0), f64::from(limits.1.1));
        data.push_str("<g class=\"colour-bar\">");
        let steps = 64;
        for step in 0..steps {
            let (a, b) = (step as f64 / steps as f64, (step + 1) as f64 / steps as f64);
            let _ = write!(
                data,
                "\n<rect x=\"{}\" y=\"{}\" width=\"{BAR}\" height=\"{}\" fill=\"{}\"/>",
                pixel(left),
                pixel(bottom - b * (bottom - top)),
                pixel((b - a) * (bottom - top) + 0.3),
                viridis((a + b) / 2.0)
            );
        }
        for tick in &bar_scale.major {
            let at = bottom - bar_scale.fraction(tick.value) * (bottom - top);
            let _ = write!(
                data,
                "\n<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000000\" stroke-width=\"1\"/>\
                 <text x=\"{}\" y=\"{}\" dy=\"0.35em\" font-family=\"sans-serif\" font-size=\"13\" fill=\"#000000\">{}</text>",
                pixel(left + BAR),
                pixel(at),
                pixel(left + BAR + 4.0),
                pixel(at),
                pixel(left + BAR + 7.0),
                pixel(at),
                escape(&tick.label)
            );
        }
        let _ = write!(
            data,
            "\n<text x=\"{}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"14\" fill=\"#000000\" transform=\"rotate(-90 {} {})\" text-anchor=\"middle\">{}</text>",
            pixel(left + BAR + 62.0),
            pixel((top + bottom) / 2.0),
            pixel(left + BAR + 62.0),
            pixel((top + bottom) / 2.0),
            escape(&bar_scale.description(&panel.value))
        );
        if !panel.contour.is_empty() {
            let _ = write!(
                data,
                "\n<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000000\" stroke-width=\"2\"/>\
                 <text x=\"{}\" y=\"{}\" dy=\"0.35em\" font-family=\"sans-serif\" font-size=\"12\" fill=\"#000000\">{}</text>",
                pixel(left - 4.0),
                pixel(top - 16.0),
                pixel(left + 22.0),
                pixel(top - 16.0),
                pixel(left + 28.0),
                pixel(top - 16.0),
                escape(&panel.contour_name)
            );
        }
        data.push_str("\n</g>\n");
        root.present().map_err(failed)?;
    }
    Ok(with_data(svg, &data))
}

#[cfg(test)]
mod tests {

    /// Marching squares on f = x + 2y crossing 1: every segment's ends lie
    /// on the line (f is linear, so its interpolation is exact), each
    /// square the line passes holds one segment, and a square with a NaN
    /// corner none.
    #[test]
    fn contours_follow_a_linear_field_exactly() {
        let xs = [0.0, 0.25, 0.5, 0.75, 1.0];
        let ys = [0.0, 0.5, 1.0];
        let mut values: Vec<Vec<f64>> = xs.iter().map(|x| ys.iter().map(|y| x + 2.0 * y).collect()).collect();
        let segments = contour(&xs, &ys, &values, 1.0);
        assert_eq!(segments.len(), 4, "the four squares of the lower row");
        for ((x0, y0), (x1, y1)) in &segments {
            assert!((x0 + 2.0 * y0 - 1.0).abs() < 1e-15 && (x1 + 2.0 * y1 - 1.0).abs() < 1e-15);
        }
        values[0][0] = f64::NAN;
        assert_eq!(contour(&xs, &ys, &values, 1.0).len(), 3);
        assert_eq!(cell_edges(&[1.0, 2.0, 4.0], false), [0.5, 1.5, 3.0, 5.0]);
    }

    use super::*;

    fn labels(scale: &Scale) -> Vec<&str> {
        scale.major.iter().map(|tick| tick.label.as_str()).collect()
    }

    #[test]
    fn a_log_range_of_one_value_spans_two_decades() {
        let range = padded_range([5.0].into_iter(), true, 0.0);
        assert!((range.start - 0.5).abs() < 1e-12 && (range.end - 50.0).abs() < 1e-9, "{range:?}");
    }

    #[test]
    fn a_linear_range_is_padded_and_never_empty() {
        let range = padded_range([1.0, 3.0].into_iter(), false, 0.05);
        assert!((range.start - 0.9).abs() < 1e-12 && (range.end - 3.1).abs() < 1e-12);
        let flat = padded_range([0.0, 0.0].into_iter(), false, 0.05);
        assert!(flat.start < flat.end);
        let none = padded_range(std::iter::empty(), false, 0.05);
        assert!(none.start < none.end);
    }

    #[test]
    fn decimals_are_written_exactly() {
        assert_eq!(decimal(3, -1), "0.3");
        assert_eq!(decimal(-25, -1), "−2.5");
        assert_eq!(decimal(10, -1), "1.0");
        assert_eq!(decimal(5, 2), "500");
        assert_eq!(decimal(1, -3), "0.001");
        assert_eq!(decimal(0, -2), "0");
        assert_eq!(superscript(-12), "⁻¹²");
        assert_eq!(engineering(4), 3);
        assert_eq!(engineering(3), 0);
        assert_eq!(engineering(-2), 0);
        assert_eq!(engineering(-3), -3);
        assert_eq!(engineering(-4), -6);
        assert_eq!(engineering(6), 6);
    }

    #[test]
    fn zero_is_a_tick_of_its_own_whatever_the_float_steps() {
        // 0.1·k steps from −0.3: 3 × 0.1 is not 0.3 in binary, and the
        // zero tick once read 1.73472·10^-18.
        let axis = Axis::linear("displacement", "m");
        let scale = Scale::new(-0.0042..0.0081, &axis, 6);
        assert_eq!(labels(&scale), ["−2.5", "0", "2.5", "5.0", "7.5"]);
        assert_eq!(scale.exponent, -3);
        assert_eq!(scale.description(&axis), "displacement [10⁻³ m]");
        let span = Scale::new(-0.3..0.7, &Axis::linear("x", ""), 8);
        assert_eq!(labels(&span), ["−0.2", "0", "0.2", "0.4", "0.6"]);
    }

    #[test]
    fn linear_ticks_are_few_round_and_engineering() {
        let force = Axis::linear("force", "N");
        let scale = Scale::new(-2200.0..47000.0, &force, 6);
        assert_eq!(labels(&scale), ["0", "10", "20", "30", "40"]);
        assert_eq!(scale.description(&force), "force [10³ N]");
        let stiffness = Axis::linear("stiffness k_s", "N/m");
        let scale = Scale::new(6e5..2.4e6, &stiffness, 8);
        assert_eq!(labels(&scale), ["0.75", "1.00", "1.25", "1.50", "1.75", "2.00", "2.25"]);
        assert_eq!(scale.description(&stiffness), "stiffness k_s [10⁶ N/m]");
        let time = Axis::linear("time t", "s");
        let scale = Scale::new(0.0..30.0, &time, 8);
        assert_eq!(labels(&scale), ["0", "5", "10", "15", "20", "25", "30"]);
        assert_eq!(scale.description(&time), "time t [s]");
        // Major ticks never outnumber the limit, and minor ones fall between.
        for (low, high) in [(0.0, 1.0), (-7.3, 1234.5), (1e-9, 3e-9), (0.999, 1.001)] {
            let scale = Scale::new(low..high, &time, 6);
            assert!((2..=6).contains(&scale.major.len()), "{low}..{high}: {:?}", labels(&scale));
            assert!(
                scale
                    .minor
                    .iter()
                    .all(|m| scale.major.iter().all(|t| (t.value - m).abs() > 1e-12 * (high - low)))
            );
        }
    }

    #[test]
    fn degrees_step_by_right_angles() {
        let phase = Axis::linear("phase", "°");
        let scale = Scale::new(-560.0..20.0, &phase, 6);
        assert_eq!(labels(&scale), ["−540", "−360", "−180", "0"]);
        assert_eq!(scale.description(&phase), "phase [°]");
        assert_eq!(scale.exponent, 0);
    }

    #[test]
    fn log_ticks_are_decades_or_one_two_five() {
        let frequency = Axis::log("frequency f", "Hz");
        let scale = Scale::new(0.1..20.0, &frequency, 8);
        assert_eq!(labels(&scale), ["0.1", "0.2", "0.5", "1", "2", "5", "10", "20"]);
        let magnitude = Axis::log("|H|", "m/m");
        let scale = Scale::new(4e-4..12.0, &magnitude, 6);
        assert_eq!(labels(&scale), ["0.001", "0.01", "0.1", "1", "10"]);
        let step = Axis::log("step Δt", "s");
        let scale = Scale::new(1.25e-5..2e-4, &step, 8);
        assert_eq!(labels(&scale), ["20", "50", "100", "200"]);
        assert_eq!(scale.description(&step), "step Δt [10⁻⁶ s]");
        let wide = Scale::new(1e-14..1.0, &magnitude, 6);
        assert_eq!(labels(&wide), ["10⁻¹²", "10⁻⁹", "10⁻⁶", "10⁻³", "10⁰"]);
        assert_eq!(wide.exponent, 0);
    }

    #[test]
    fn phase_unwraps_across_the_branch_cut_but_keeps_an_undamped_half_turn() {
        let wrapped = [10.0, -90.0, -170.0, 170.0, 90.0, 10.0, -80.0, 179.0];
        assert_eq!(unwrapped_degrees(wrapped), [10.0, -90.0, -170.0, -190.0, -270.0, -350.0, -440.0, -541.0]);
        assert_eq!(unwrapped_degrees([0.0, 180.0, 0.0]), [0.0, 180.0, 0.0]);
        let steps =
            unwrapped_degrees((0..400).map(|i| ((i as f64) * -7.3 + 180.0).rem_euclid(360.0) - 180.0));
        assert!(steps.windows(2).all(|w| (w[1] - w[0] + 7.3).abs() < 1e-9));
    }

    #[test]
    fn a_power_law_reference_runs_below_the_points() {
        let points = [(1e-4, 4e-6), (2e-4, 1.7e-5), (4e-4, 6.4e-5)];
        let line = power_law_below(&points, 2.0, 3.0);
        assert_eq!(line.len(), 2);
        assert!((line[1].1 / line[0].1 - 16.0).abs() < 1e-12, "slope 2 over a factor 4");
        for (x, y) in points {
            assert!(y >= 3.0 * (line[0].1 * (x / line[0].0).powi(2)) * (1.0 - 1e-12));
        }
        assert!(power_law_below(&[(0.0, 1.0)], 2.0, 3.0).is_empty());
    }

    fn panel(series: Vec<Series>) -> LinePanel {
        LinePanel { title: "Two lines".to_owned(), x: Axis::linear("x", "m"), y: Axis::log("y", "N"), series }
    }

    #[test]
    fn curves_become_fractional_svg_paths_with_their_legend() {
        let svg = line_panels(&[panel(vec![
            Series::line("first", vec![(0.0, 1.0), (0.33, 3.3), (1.0, 10.0)]),
            // A zero cannot be drawn on a log axis: the curve is broken there.
            Series::line("second & third", vec![(0.0, 0.5), (0.5, 0.0), (1.0, 2.0)]),
        ])])
        .expect("plot");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(
            svg.contains("Two lines")
                && svg.contains(">first</text>")
                && svg.contains(">second &amp; third</text>")
        );
        let curves = svg.matches("stroke-linejoin=\"round\" points").count();
        assert_eq!(curves, 1, "the second curve is two single points: {svg}");
        assert_eq!(svg.matches("class=\"marker\"").count(), 2, "single points are drawn as markers");
        assert!(
            svg.contains("#0072B2") && svg.contains("#D55E00") && svg.contains("stroke-dasharray=\"7 4\"")
        );
        let curve = svg.split("class=\"curve\"").nth(1).expect("a curve");
        let points = curve.split("points=\"").nth(1).and_then(|s| s.split('"').next()).expect("points");
        assert!(points.split([' ', ',']).any(|c| c.contains('.')), "{points}");
    }

    #[test]
    fn a_reference_is_grey_dashed_and_drawn_beneath() {
        let svg = line_panels(&[panel(vec![
            Series::markers("computed", vec![(0.1, 1.0), (0.2, 4.0)]),
            Series::reference("slope 2", vec![(0.1, 0.3), (0.2, 1.2)]),
        ])])
        .expect("plot");
        let reference = svg.find("class=\"reference\"").expect("reference");
        let curve = svg.find("class=\"curve\"").expect("curve");
        assert!(reference < curve, "the reference is beneath");
        assert!(svg.contains(&format!("stroke=\"{REFERENCE_COLOUR}\"")) && svg.contains(">slope 2</text>"));
        // Two points and one legend sample.
        assert_eq!(svg.matches("class=\"marker\"").count(), 3);
    }

    #[test]
    fn bars_are_rectangles_coloured_by_sign() {
        let panel = BarPanel {
            title: "Mode 1".to_owned(),
            bars: vec![("a.bounce".to_owned(), 1.0), ("a.pitch".to_owned(), -0.5)],
        };
        let svg = bar_panels("Shapes", "scaled value", &[panel], 3).expect("plot");
        assert!(svg.contains("a.bounce") && svg.contains("a.pitch") && svg.contains("Shapes"));
        assert!(svg.contains("scaled value") && svg.contains("−0.5"));
        assert!(svg.contains("#0072B2") && svg.contains("#D55E00"), "{svg}");
    }
}
