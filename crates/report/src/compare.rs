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
}

/// The model's values of the record's channels at its instants.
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
    let known = crate::run_channels(model, request.contact)?;
    if let Some((name, _)) = record.channels.iter().find(|(name, _)| !known.iter().any(|c| &c.name == name)) {
        return Err(ReportError::request(
            format!("the measured channel `{name}` is not a channel of the model"),
            Some("name the column as `respond` names its channels".to_owned()),
        ));
    }
    RespondReport::new(model, scenario, &respond)
}

fn root_mean_square(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(sum, count), value| (sum + value * value, count + 1));
    (sum / count.max(1) as f64).sqrt()
}

fn correlation(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len() as f64;
    let (mean_a, mean_b) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (dx, dy) = (x - mean_a, y - mean_b);
        ab += dx * dy;
        aa += dx * dx;
        bb += dy * dy;
    }
    (aa > 0.0 && bb > 0.0).then(|| (ab / (aa * bb).sqrt()).clamp(-1.0, 1.0))
}

impl CompareReport {
    /// `model` over `scenario` against `record`.
    pub fn new(
        model: &Model,
        scenario: &Scenario,
        record: &MeasuredRecord,
        request: &CompareRequest,
    ) -> Result<Self, ReportError> {
        let report = model_at_record(model, scenario, record, request)?;
        let response = &report.response;
        let channels = record
            .channels
            .iter()
            .enumerate()
            .map(|(c, (name, measured))| {
                let computed = response.channel(c);
                let errors = computed.iter().zip(measured).map(|(m, x)| m - x);
                let rms_error = root_mean_square(errors.clone());
                let scale = root_mean_square(measured.iter().copied());
                ChannelComparison {
                    correlation: correlation(computed, measured),
                    name: name.clone(),
                    normalised_rms_error: (scale > 0.0).then(|| rms_error / scale),
                    peak_error: errors.map(f64::abs).fold(0.0, f64::max),
                    rms_error,
                    unit: response.channels[c].unit,
                }
            })
            .collect();
        Ok(CompareReport {
            channels,
            measured: record.file.clone(),
            model: model.name.clone(),
            samples: record.times.len(),
            scenario: scenario.name.clone(),
        })
    }
}
