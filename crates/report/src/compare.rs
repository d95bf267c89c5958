//! What `compare` and `fit` report: the model's response held against a
//! measured record, evaluated exactly at the measured instants; and the
//! named parameters that bring it closest (least squares).

use railmodal_duhamel::Instant;
use railmodal_model::{Model, Scenario};
use railmodal_response::ContactMode;
use serde::Serialize;

use crate::{MeasuredRecord, ReportError, RespondReport, RespondRequest};

/// How the model is run against the record.
#[derive(Clone, Copy, Debug)]
pub struct CompareRequest {
    /// Whether wheels can lift.
    pub contact: ContactMode,
    /// Displacements and deflections from the unloaded geometry (a
    /// transducer's trace that includes the static seating).
    pub absolute: bool,
}

/// How `compare` and `fit` treat the record's clock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Clock {
    /// The record's t is the scenario's t.
    AsRecorded,
    /// The record's t + τ is the scenario's t, τ known (s).
    Offset(f64),
    /// Estimate the time offset τ that best aligns the model with the
    /// record (the model evaluated at t + τ), within a tenth of the
    /// record's length either way: a recording started at an unknown
    /// instant. `fit` refines τ with the parameters.
    Align,
}

/// The model against a measured record, channel by channel. Serialised,
/// this is `compare --format json` (fields in alphabetical order).
#[derive(Clone, Debug, Serialize)]
pub struct CompareReport {
    /// Per measured channel.
    pub channels: Vec<ChannelComparison>,
    /// The record's file.
    pub measured: String,
    /// The model's name.
    pub model: String,
    /// The measured instants.
    pub samples: usize,
    /// The scenario's name.
    pub scenario: String,
    /// With `--align`: the offset τ, s, at which the model (evaluated at
    /// the record's t + τ) matches the record best; with `--offset`, the
    /// one given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_offset: Option<f64>,
    /// The record's times, s (as recorded, before any offset).
    #[serde(skip)]
    pub times: Vec<f64>,
}

/// One channel of the model against its measurement (e = model − measured).
#[derive(Clone, Debug, Serialize)]
pub struct ChannelComparison {
    /// Pearson's correlation of model and measurement (`null` if either is
    /// constant).
    pub correlation: Option<f64>,
    /// The channel's name.
    pub name: String,
    /// `rms_error` / rms of the measured channel (`null` if that is 0).
    pub normalised_rms_error: Option<f64>,
    /// max |e|.
    pub peak_error: f64,
    /// √(mean e²), in the channel's unit.
    pub rms_error: f64,
    /// The channel's unit.
    pub unit: &'static str,
    /// The model's values at the record's instants (for a plot).
    #[serde(skip)]
    pub modelled: Vec<f64>,
    /// The measured values.
    #[serde(skip)]
    pub measured: Vec<f64>,
}

/// Whether every channel of `record` is a channel of `model` (a column
/// named as a channel group, `force` say, would otherwise expand to many).
/// Checked once per report: a fit's or an alignment's evaluations change
/// values, never names.
pub(crate) fn check_record(
    model: &Model,
    record: &MeasuredRecord,
    contact: ContactMode,
) -> Result<(), ReportError> {
    let known = crate::run_channels(model, contact)?;
    match record.channels.iter().find(|(name, _)| !known.iter().any(|c| &c.name == name)) {
        Some((name, _)) => Err(ReportError::request(
            format!("the measured channel `{name}` is not a channel of the model"),
            Some("name the column as `respond` names its channels".into()),
        )),
        None => Ok(()),
    }
}

/// The model's values of the record's channels at its instants (the
/// channels checked by [`check_record`]).
pub(crate) fn model_at_record(
    model: &Model,
    scenario: &Scenario,
    record: &MeasuredRecord,
    request: &CompareRequest,
) -> Result<RespondReport, ReportError> {
    let respond = RespondRequest {
        outputs: record.channels.iter().map(|(name, _)| name.clone()).collect(),
        contact: request.contact,
        at: Some(record.times.iter().map(|&time| Instant::at(time)).collect()),
        extremes: false,
        absolute: request.absolute,
        wheel_contact: false,
        plot: None,
    };
    RespondReport::new(model, scenario, &respond)
}

/// The largest magnitude of `values` (NaN if one is NaN).
fn largest(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |most: f64, value| if value.is_nan() { f64::NAN } else { most.max(value.abs()) })
}

/// √(Σ v²/n), computed on the values divided by the largest, so that
/// finite data near f64::MAX (a measured file's 1e308) gives a finite
/// answer instead of overflowing in the squares. Regression: `compare`
/// printed `inf` and `NaN` (JSON `null`) for such a record.
fn root_mean_square(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let scale = largest(values.clone());
    if !(scale > 0.0 && scale.is_finite()) {
        return scale;
    }
    let (sum, count) =
        values.fold((0.0, 0usize), |(sum, count), value| (sum + (value / scale).powi(2), count + 1));
    scale * (sum / count.max(1) as f64).sqrt()
}

/// Pearson's correlation, on each series divided by its largest magnitude
/// (the correlation does not change; the sums cannot overflow).
fn correlation(a: &[f64], b: &[f64]) -> Option<f64> {
    let (scale_a, scale_b) = (largest(a.iter().copied()), largest(b.iter().copied()));
    if !(scale_a > 0.0 && scale_a.is_finite() && scale_b > 0.0 && scale_b.is_finite()) {
        return None;
    }
    let n = a.len() as f64;
    let (mean_a, mean_b) =
        (a.iter().map(|x| x / scale_a).sum::<f64>() / n, b.iter().map(|y| y / scale_b).sum::<f64>() / n);
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (dx, dy) = (x / scale_a - mean_a, y / scale_b - mean_b);
        ab += dx * dy;
        aa += dx * dx;
        bb += dy * dy;
    }
    (aa > 0.0 && bb > 0.0).then(|| (ab / (aa * bb).sqrt()).clamp(-1.0, 1.0))
}

/// `record` with every time moved by `offset`.
pub(crate) fn shifted(record: &MeasuredRecord, offset: f64) -> MeasuredRecord {
    let mut moved = record.clone();
    for time in &mut moved.times {
        *time += offset;
    }
    moved
}

/// The residual of the model against `record` at offset τ: Σ over channels
/// of Σ (model − measured)² / (rms of the measurement)².
fn misfit(
    model: &Model,
    scenario: &Scenario,
    record: &MeasuredRecord,
    request: &CompareRequest,
    offset: f64,
) -> Result<f64, ReportError> {
    let report = model_at_record(model, scenario, &shifted(record, offset), request)?;
    Ok(record
        .channels
        .iter()
        .enumerate()
        .map(|(c, (_, measured))| {
            let scale = root_mean_square(measured.iter().copied()).max(f64::MIN_POSITIVE);
            report
                .response
                .channel(c)
                .iter()
                .zip(measured)
                .map(|(m, x)| ((m - x) / scale).powi(2))
                .sum::<f64>()
        })
        .sum())
}

/// The offsets `--align` searches: ± a tenth of the record's length, never
/// before t = 0.
pub(crate) fn offset_reach(scenario: &Scenario, record: &MeasuredRecord) -> (f64, f64) {
    let (first, last) = (record.times[0], record.times[record.times.len() - 1]);
    let reach = 0.1 * (last - first).max(scenario.step);
    ((-reach).max(-first), reach)
}

/// The most rows the scan of [`best_offset`] evaluates: a longer record is
/// scanned on evenly spaced rows of it.
const SCAN_ROWS: usize = 4096;

/// Every k-th row of `record`, k chosen so that at most [`SCAN_ROWS`]
/// remain (the last row kept), or `None` if it is short already.
fn decimated(record: &MeasuredRecord) -> Option<MeasuredRecord> {
    let rows = record.times.len();
    if rows <= SCAN_ROWS {
        return None;
    }
    let stride = rows.div_ceil(SCAN_ROWS - 1);
    let kept: Vec<usize> =
        (0..rows).step_by(stride).chain((!(rows - 1).is_multiple_of(stride)).then_some(rows - 1)).collect();
    let mut thin = record.clone();
    thin.times = kept.iter().map(|&row| record.times[row]).collect();
    for (channel, (_, values)) in thin.channels.iter_mut().zip(&record.channels) {
        channel.1 = kept.iter().map(|&row| values[row]).collect();
    }
    Some(thin)
}

/// The offset τ minimising [`misfit`]: a scan of 201 offsets over
/// [`offset_reach`], then golden-section search in the best one's bracket,
/// to 10⁻⁹ of the record's length. A record of more than [`SCAN_ROWS`] rows
/// is scanned and searched on evenly spaced rows of it, and the search then
/// finished on every row within a tenth of the scan's spacing of that
/// optimum. Regression: a record of 10⁷ rows took over ten minutes, every
/// one of some 250 trial offsets evaluating the whole record.
pub(crate) fn best_offset(
    model: &Model,
    scenario: &Scenario,
    record: &MeasuredRecord,
    request: &CompareRequest,
) -> Result<f64, ReportError> {
    let (first, last) = (record.times[0], record.times[record.times.len() - 1]);
    let tolerance = 1e-9 * (last - first).max(scenario.step);
    let (low, high) = offset_reach(scenario, record);
    let count = 200;
    let thin = decimated(record);
    let scanned = thin.as_ref().unwrap_or(record);
    let offsets: Vec<f64> = (0..=count).map(|i| low + (high - low) * i as f64 / count as f64).collect();
    let mut best = (0, f64::INFINITY);
    for (index, &offset) in offsets.iter().enumerate() {
        let value = misfit(model, scenario, scanned, request, offset)?;
        if value < best.1 {
            best = (index, value);
        }
    }
    let bracket = (offsets[best.0.saturating_sub(1)], offsets[(best.0 + 1).min(count)]);
    let estimate =
        least_misfit(bracket, tolerance, |offset| misfit(model, scenario, scanned, request, offset))?;
    if thin.is_none() {
        return Ok(estimate);
    }
    let reach = 0.1 * (high - low) / count as f64;
    let bracket = ((estimate - reach).max(low), (estimate + reach).min(high));
    least_misfit(bracket, tolerance, |offset| misfit(model, scenario, record, request, offset))
}

/// The minimum of `f` in `(a, b)` by golden-section search, to
/// `tolerance`: the middle of the last bracket.
fn least_misfit(
    (a, b): (f64, f64),
    tolerance: f64,
    f: impl FnMut(f64) -> Result<f64, ReportError>,
) -> Result<f64, ReportError> {
    let minimum = railmodal_roots::golden_minimum(f, a, b, usize::MAX, |a, b| b - a <= tolerance)?;
    let (a, b) = minimum.bracket;
    Ok(0.5 * (a + b))
}

impl CompareReport {
    /// `model` over `scenario` against `record`.
    pub fn new(
        model: &Model,
        scenario: &Scenario,
        record: &MeasuredRecord,
        request: &CompareRequest,
    ) -> Result<Self, ReportError> {
        Self::with_clock(model, scenario, record, request, Clock::AsRecorded)
    }

    /// [`CompareReport::new`], aligning the clocks first if asked.
    pub fn with_clock(
        model: &Model,
        scenario: &Scenario,
        record: &MeasuredRecord,
        request: &CompareRequest,
        clock: Clock,
    ) -> Result<Self, ReportError> {
        check_record(model, record, request.contact)?;
        let time_offset = match clock {
            Clock::AsRecorded => None,
            Clock::Offset(offset) => Some(offset),
            Clock::Align => Some(best_offset(model, scenario, record, request)?),
        };
        let evaluated = shifted(record, time_offset.unwrap_or(0.0));
        let report = model_at_record(model, scenario, &evaluated, request)?;
        let response = &report.response;
        let channels = record
            .channels
            .iter()
            .enumerate()
            .map(|(c, (name, measured))| {
                let computed = response.channel(c);
                // Halves first: m − x of two values near ±f64::MAX would
                // overflow; halving and doubling are exact.
                let errors = computed.iter().zip(measured).map(|(m, x)| 2.0 * (0.5 * m - 0.5 * x));
                let rms_error = root_mean_square(errors.clone());
                let scale = root_mean_square(measured.iter().copied());
                ChannelComparison {
                    correlation: correlation(computed, measured),
                    name: name.clone(),
                    normalised_rms_error: (scale > 0.0).then(|| rms_error / scale),
                    peak_error: errors.map(f64::abs).fold(0.0, f64::max),
                    rms_error,
                    unit: response.channels[c].unit,
                    modelled: computed.to_vec(),
                    measured: measured.clone(),
                }
            })
            .collect();
        Ok(CompareReport {
            channels,
            measured: record.file.clone(),
            model: model.name.clone(),
            samples: record.times.len(),
            scenario: scenario.name.clone(),
            time_offset,
            times: record.times.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(rows: usize) -> MeasuredRecord {
        let times: Vec<f64> = (0..rows).map(|row| row as f64 * 0.001).collect();
        let values: Vec<f64> = times.iter().map(|t| t * t).collect();
        let mut text = String::from("t,a\n");
        for t in &times {
            text.push_str(&format!("{t},{}\n", t * t));
        }
        let record = MeasuredRecord::from_csv("r.csv", &text).expect("a record");
        assert_eq!(record.channels[0].1, values);
        record
    }

    /// A long record is scanned on at most SCAN_ROWS evenly spaced rows,
    /// its first and last among them; a short one is scanned whole.
    #[test]
    fn a_long_record_is_scanned_on_evenly_spaced_rows() {
        assert!(decimated(&record(SCAN_ROWS)).is_none());
        for rows in [SCAN_ROWS + 1, 3 * SCAN_ROWS + 7, 10 * SCAN_ROWS] {
            let full = record(rows);
            let thin = decimated(&full).expect("decimated");
            assert!(
                thin.times.len() <= SCAN_ROWS && thin.times.len() > SCAN_ROWS / 2,
                "{rows}: {}",
                thin.times.len()
            );
            assert_eq!((thin.times[0], thin.times.last()), (full.times[0], full.times.last()), "{rows}");
            for (time, value) in thin.times.iter().zip(&thin.channels[0].1) {
                assert_eq!(*value, time * time, "{rows}: the values stay with their times");
            }
            let gaps: Vec<f64> = thin.times.windows(2).map(|pair| pair[1] - pair[0]).collect();
            let widest = gaps.iter().fold(0.0f64, |most, gap| most.max(*gap));
            assert!(widest <= (rows.div_ceil(SCAN_ROWS - 1) as f64 + 0.5) * 0.001, "{rows}: {widest}");
        }
    }
}
