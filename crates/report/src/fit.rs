//! What `fit` reports: the named parameters that bring the model's
//! response closest to a measured record, by Levenberg–Marquardt least
//! squares with central-difference derivatives, and their standard errors.
//!
//! The residuals are `(model − measured) / s_c` at every measured instant
//! of every channel c, with `s_c` the rms of the measured channel (1 where
//! it is 0): channels in different units then count alike, each by its
//! size relative to its own signal.

use faer::Mat;
use railmodal_model::{Model, Scenario};
use serde::Serialize;

use crate::compare::{CompareRequest, best_offset, check_record, model_at_record, offset_reach, shifted};
use crate::request::{Field, wording};
use crate::{Clock, MeasuredRecord, ReportError};

/// What to fit.
#[derive(Clone, Debug)]
pub struct FitRequest {
    /// The parameters to fit (names in the model's `parameters`), starting
    /// from the model's values, each with optional bounds `[lo, hi]` the
    /// fit stays within.
    pub parameters: Vec<String>,
    /// Per parameter, its bounds (or none): every trial step is clamped to
    /// them.
    pub bounds: Vec<Option<(f64, f64)>>,
    /// How the model is run.
    pub run: CompareRequest,
    /// The most Levenberg–Marquardt iterations.
    pub max_iterations: usize,
    /// The record's clock: as recorded, offset by a known τ, or aligned
    /// (τ scanned as `compare --align` does, then fitted with the
    /// parameters).
    pub clock: Clock,
}

/// A channel's residual against the record's noise: a fit far above the
/// noise does not explain the record (a clock offset, a wrong model).
#[derive(Clone, Debug, Serialize)]
pub struct FitChannel {
    /// The channel's name.
    pub name: String,
    /// The measurement's noise, estimated from its second differences
    /// (σ² = mean of (x₊ − 2x + x₋)² / 6, exact for white noise on a signal
    /// smooth over three samples; the signal's own curvature and jumps
    /// only raise it, in expectation), in the channel's unit; `null` below four
    /// samples.
    pub noise: Option<f64>,
    /// `rms_error / noise` (`null` without a noise estimate or with a
    /// noise of 0): far above 1 (`fit` warns above
    /// [`RESIDUAL_TO_NOISE_WARNING`]) the model does not explain the
    /// record to its noise.
    pub residual_to_noise: Option<f64>,
    /// rms of model − measured at the fit, in the channel's unit.
    pub rms_error: f64,
}

/// The ratio of a channel's residual to its noise above which `fit` warns.
pub const RESIDUAL_TO_NOISE_WARNING: f64 = 10.0;

/// The fitted parameters. Serialised, this is `fit --format json` (fields
/// in alphabetical order).
#[derive(Clone, Debug, Serialize)]
pub struct FitReport {
    /// Each measured channel's residual against its noise.
    pub channels: Vec<FitChannel>,
    /// Whether the iteration stopped because no step reduces the residual
    /// any more (not at the iteration limit).
    pub converged: bool,
    /// The estimates' correlation matrix, from the Jacobian at the optimum
    /// (`null` entries where a parameter is not identifiable).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
    /// The record's file.
    pub measured: String,
    /// The model's name.
    pub model: String,
    /// Parameters the record does not determine: together they span a
    /// direction in which the residual is flat (to 10⁻¹⁰ of the best
    /// determined one), so their values are not estimates; empty when every
    /// parameter is determined.
    pub non_identifiable: Vec<String>,
    /// Each fitted parameter.
    pub parameters: Vec<FittedParameter>,
    /// √(mean of the squared weighted residuals) at the fit: about the
    /// misfit relative to the signals' rms.
    pub rms_residual: f64,
    /// Measured values fitted (instants × channels).
    pub samples: usize,
    /// The scenario's name.
    pub scenario: String,
    /// The clock offset τ, s (the model evaluated at the record's t + τ):
    /// given (`--offset`) or fitted (`--align`); absent as recorded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_offset: Option<f64>,
    /// With `--align`: τ's standard error, as the parameters' (`null` if the
    /// record does not determine it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_offset_standard_error: Option<Option<f64>>,
    /// The model with the fitted values.
    #[serde(skip)]
    pub fitted: Model,
}

/// One fitted parameter.
#[derive(Clone, Debug, Serialize)]
pub struct FittedParameter {
    /// `"lower"` or `"upper"` when the fit ended on that bound (the bound
    /// is active: the residual would fall further beyond it, so the value is
    /// the bound's, not an estimate); `null` otherwise.
    pub at_bound: Option<&'static str>,
    /// The model file's value.
    pub initial: f64,
    /// The parameter's name.
    pub name: String,
    /// √(s² (JᵀJ)⁻¹) at the fit over the parameters not at a bound, s² the
    /// residual variance per degree of freedom (`null` with no degrees of
    /// freedom left, a parameter the record does not determine, or one at
    /// its bound).
    pub standard_error: Option<f64>,
    /// The fitted value.
    pub value: f64,
}

/// The weighted residuals at `values`, or `None` where the values make the
/// model invalid (a step outside the parameters' ranges).
struct Residuals<'a> {
    model: &'a Model,
    scenario: &'a Scenario,
    record: &'a MeasuredRecord,
    request: &'a FitRequest,
    scales: Vec<f64>,
}

impl Residuals<'_> {
    /// The residuals at `values`: the parameters, then τ if it is fitted
    /// (else the fixed offset applies).
    fn at(&self, values: &[f64]) -> Result<Option<Vec<f64>>, ReportError> {
        let mut model = self.model.clone();
        for (name, &value) in self.request.parameters.iter().zip(values) {
            if model.set_parameter(name, value).is_err() {
                return Ok(None);
            }
        }
        let offset = match self.request.clock {
            Clock::AsRecorded => 0.0,
            Clock::Offset(offset) => offset,
            Clock::Align => values[self.request.parameters.len()],
        };
        let moved;
        let record = if offset == 0.0 {
            self.record
        } else {
            moved = shifted(self.record, offset);
            &moved
        };
        let report = model_at_record(&model, self.scenario, record, &self.request.run)?;
        let mut residuals = Vec::with_capacity(self.record.times.len() * self.record.channels.len());
        for (c, (_, measured)) in self.record.channels.iter().enumerate() {
            let computed = report.response.channel(c);
            residuals.extend(computed.iter().zip(measured).map(|(m, x)| (m - x) / self.scales[c]));
        }
        Ok(Some(residuals))
    }

    /// ∂r/∂p by central differences (forward or backward where one side
    /// leaves the parameter's range), N × P.
    fn jacobian(&self, values: &[f64], at: &[f64]) -> Result<Mat<f64>, ReportError> {
        let mut jacobian = Mat::zeros(at.len(), values.len());
        let times = &self.record.times;
        let length = (times[times.len() - 1] - times[0]).max(self.scenario.step);
        for j in 0..values.len() {
            // τ's scale is the record's length, not its value (often 0), and
            // its step is small: the misfit has a kink wherever moving τ
            // carries a measured instant across a breakpoint of the track
            // (a deflection's slope jumps there), and a difference that
            // straddles one gives the wrong slope, stalling the fit near
            // (not at) the optimum. 10⁻⁹ of the length is far inside the
            // spacing of such crossings and still 10⁷ ulps of the times.
            let step = if j < self.request.parameters.len() {
                1e-6 * values[j].abs().max(1e-9)
            } else {
                1e-9 * length
            };
            let shifted = |delta: f64| {
                let mut moved = values.to_vec();
                moved[j] += delta;
                self.at(&moved)
            };
            let (plus, minus) = (shifted(step)?, shifted(-step)?);
            let column: Vec<f64> = match (plus, minus) {
                (Some(plus), Some(minus)) => {
                    plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * step)).collect()
                }
                (Some(plus), None) => plus.iter().zip(at).map(|(p, r)| (p - r) / step).collect(),
                (None, Some(minus)) => at.iter().zip(&minus).map(|(r, m)| (r - m) / step).collect(),
                (None, None) => vec![0.0; at.len()],
            };
            for (i, value) in column.into_iter().enumerate() {
                jacobian[(i, j)] = value;
            }
        }
        Ok(jacobian)
    }
}

fn squared(values: &[f64]) -> f64 {
    values.iter().map(|v| v * v).sum()
}

/// The inverse of the normal matrix `JᵀJ` on the directions the record
/// determines, and which parameters take part in a flat one: in the
/// scaled matrix `C = D⁻¹ JᵀJ D⁻¹` (D² its diagonal, so that units do not
/// matter) an eigenvalue below 10⁻¹⁰ of the largest is a direction the
/// residual does not feel; a parameter with a component above 0.1 in such
/// a direction is not identifiable. The pseudo-inverse leaves those
/// directions out.
fn covariance(normal: &Mat<f64>) -> (Mat<f64>, Vec<bool>) {
    let p = normal.nrows();
    let scale: Vec<f64> = (0..p).map(|j| normal[(j, j)].sqrt()).collect();
    let mut flat = vec![false; p];
    let usable: Vec<bool> = scale.iter().map(|s| *s > 0.0 && s.is_finite()).collect();
    for j in 0..p {
        flat[j] = !usable[j];
    }
    let scaled = Mat::from_fn(p, p, |i, j| {
        if usable[i] && usable[j] {
            normal[(i, j)] / (scale[i] * scale[j])
        } else {
            f64::from(u8::from(i == j))
        }
    });
    let Ok(eigen) = scaled.self_adjoint_eigen(faer::Side::Lower) else {
        return (Mat::from_fn(p, p, |_, _| f64::NAN), vec![true; p]);
    };
    let values: Vec<f64> = (0..p).map(|k| eigen.S()[k]).collect();
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let vectors = eigen.U();
    let mut inverse = Mat::<f64>::zeros(p, p);
    for k in 0..p {
        if values[k] <= 1e-10 * largest {
            for j in 0..p {
                if vectors[(j, k)].abs() > 0.1 {
                    flat[j] = true;
                }
            }
            continue;
        }
        for i in 0..p {
            for j in 0..p {
                inverse[(i, j)] += vectors[(i, k)] * vectors[(j, k)] / values[k];
            }
        }
    }
    let covariance = Mat::from_fn(p, p, |i, j| {
        if usable[i] && usable[j] { inverse[(i, j)] / (scale[i] * scale[j]) } else { f64::NAN }
    });
    (covariance, flat)
}

/// Solves the small symmetric system `a x = b` (partial-pivot LU).
fn solve(a: &Mat<f64>, b: &[f64]) -> Vec<f64> {
    let rhs = Mat::from_fn(b.len(), 1, |i, _| b[i]);
    let x = faer::linalg::solvers::Solve::solve(&a.partial_piv_lu(), &rhs);
    (0..b.len()).map(|i| x[(i, 0)]).collect()
}

impl FitReport {
    /// The least-squares fit of `request.parameters` of `model` over
    /// `scenario` to `record`.
    pub fn new(
        model: &Model,
        scenario: &Scenario,
        record: &MeasuredRecord,
        request: &FitRequest,
    ) -> Result<Self, ReportError> {
        check_record(model, record, request.run.contact)?;
        if request.parameters.is_empty() {
            return Err(ReportError::request("fit needs at least one parameter to fit", None));
        }
        assert_eq!(request.bounds.len(), request.parameters.len(), "one bound (or none) per parameter");
        let mut initial = Vec::new();
        for (index, name) in request.parameters.iter().enumerate() {
            if request.parameters[..index].contains(name) {
                return Err(ReportError::request(
                    wording![Field::Parameter, format!(" `{name}` is given twice")],
                    None,
                ));
            }
            match model.known_parameter(name) {
                Ok(value) => initial.push(value),
                Err(problem) => {
                    return Err(ReportError::request(
                        wording![Field::Parameter, format!(" `{name}` is not a parameter of the model")],
                        problem.help().map(Into::into),
                    ));
                }
            }
        }
        let scales = record
            .channels
            .iter()
            .map(|(_, values)| {
                let rms = (squared(values) / values.len() as f64).sqrt();
                if rms > 0.0 { rms } else { 1.0 }
            })
            .collect();
        for ((name, bound), &value) in request.parameters.iter().zip(&request.bounds).zip(&initial) {
            if let Some((low, high)) = *bound
                && !(low.is_finite() && high.is_finite() && low < high && (low..=high).contains(&value))
            {
                return Err(ReportError::request(
                    format!(
                        "the bounds {low}..{high} of `{name}` do not hold its value {value} with lo < hi"
                    ),
                    Some("write NAME=lo..hi around the model file's value".into()),
                ));
            }
        }
        // Aligned, τ is one more unknown, started where the scan of
        // `compare --align` puts it and kept within the same reach.
        let named = request.parameters.len();
        let mut bounds = request.bounds.clone();
        if request.clock == Clock::Align {
            initial.push(best_offset(model, scenario, record, &request.run)?);
            bounds.push(Some(offset_reach(scenario, record)));
        }
        let clamp = |values: Vec<f64>| -> Vec<f64> {
            values
                .into_iter()
                .zip(&bounds)
                .map(|(value, bound)| bound.map_or(value, |(low, high)| value.clamp(low, high)))
                .collect()
        };
        let residuals = Residuals { model, scenario, record, request, scales };
        let Some(mut current) = residuals.at(&initial)? else {
            return Err(ReportError::request("the model's own parameter values are not valid", None));
        };
        let (n, p) = (current.len(), initial.len());
        let mut values = initial.clone();
        let mut sum = squared(&current);
        let mut lambda = 1e-3;
        let (mut iterations, mut converged) = (0, false);
        while iterations < request.max_iterations && !converged {
            iterations += 1;
            let jacobian = residuals.jacobian(&values, &current)?;
            let normal = jacobian.transpose() * &jacobian;
            let gradient: Vec<f64> =
                (0..p).map(|j| (0..n).map(|i| jacobian[(i, j)] * current[i]).sum()).collect();
            let largest = (0..p).map(|j| normal[(j, j)]).fold(0.0f64, f64::max).max(f64::MIN_POSITIVE);
            loop {
                let damped = Mat::from_fn(p, p, |i, j| {
                    normal[(i, j)] + if i == j { lambda * normal[(j, j)].max(1e-12 * largest) } else { 0.0 }
                });
                let step = solve(&damped, &gradient.iter().map(|g| -g).collect::<Vec<_>>());
                let trial: Vec<f64> = clamp(values.iter().zip(&step).map(|(v, d)| v + d).collect());
                let step: Vec<f64> = trial.iter().zip(&values).map(|(t, v)| t - v).collect();
                let tried = if step.iter().all(|d| d.is_finite()) { residuals.at(&trial)? } else { None };
                match tried {
                    Some(next) if squared(&next) < sum => {
                        let next_sum = squared(&next);
                        let small_step =
                            step.iter().zip(&values).all(|(d, v)| d.abs() <= 1e-10 * v.abs().max(1e-300));
                        converged = small_step || (sum - next_sum) <= 1e-14 * sum;
                        values = trial;
                        current = next;
                        sum = next_sum;
                        lambda = (lambda / 10.0).max(1e-12);
                        break;
                    }
                    _ => {
                        lambda *= 10.0;
                        // No step in any direction lowers the residual: a
                        // minimum, to the precision of the derivatives.
                        if lambda > 1e12 {
                            converged = true;
                            break;
                        }
                    }
                }
            }
        }
        // A parameter the fit left on a bound is pinned there, not
        // estimated: the statistics are those of the others with it fixed.
        // Regression: a parameter pinned at its bound was reported
        // "converged" with a standard error as if it were free.
        let at_bound: Vec<Option<&'static str>> = values
            .iter()
            .zip(&bounds)
            .map(|(&value, bound)| match *bound {
                Some((low, _)) if value == low => Some("lower"),
                Some((_, high)) if value == high => Some("upper"),
                _ => None,
            })
            .collect();
        let jacobian = residuals.jacobian(&values, &current)?;
        let free: Vec<usize> = (0..p).filter(|&j| at_bound[j].is_none()).collect();
        let free_jacobian = Mat::from_fn(n, free.len(), |i, f| jacobian[(i, free[f])]);
        let normal = free_jacobian.transpose() * &free_jacobian;
        let variance = (n > free.len()).then(|| sum / (n - free.len()) as f64);
        let (free_covariance, free_flat) = covariance(&normal);
        let position = |j: usize| free.iter().position(|&f| f == j);
        let flat: Vec<bool> = (0..p).map(|j| position(j).is_none_or(|f| free_flat[f])).collect();
        let covariance = Mat::from_fn(p, p, |i, j| match (position(i), position(j)) {
            (Some(a), Some(b)) => free_covariance[(a, b)],
            _ => f64::NAN,
        });
        let standard_errors: Vec<Option<f64>> = (0..p)
            .map(|j| {
                let determined = !flat[j];
                variance
                    .filter(|_| determined)
                    .map(|s2| (s2 * covariance[(j, j)]).sqrt())
                    .filter(|e| e.is_finite())
            })
            .collect();
        let correlation = (0..named)
            .map(|i| {
                (0..named)
                    .map(|j| {
                        (!flat[i] && !flat[j])
                            .then(|| covariance[(i, j)] / (covariance[(i, i)] * covariance[(j, j)]).sqrt())
                            .filter(|r| r.is_finite())
                    })
                    .collect()
            })
            .collect();
        let mut fitted = model.clone();
        for (name, &value) in request.parameters.iter().zip(&values) {
            // Every accepted step was a valid model.
            let _ = fitted.set_parameter(name, value);
        }
        let (time_offset, time_offset_standard_error) = match request.clock {
            Clock::AsRecorded => (None, None),
            Clock::Offset(offset) => (Some(offset), None),
            Clock::Align => (Some(values[named]), Some(standard_errors[named])),
        };
        let channels = fit_channels(record, &current, &residuals.scales);
        Ok(FitReport {
            channels,
            converged,
            correlation,
            iterations,
            measured: record.file.clone(),
            model: model.name.clone(),
            non_identifiable: request
                .parameters
                .iter()
                .zip(flat.iter().zip(&at_bound))
                .filter(|(_, (flat, at_bound))| **flat && at_bound.is_none())
                .map(|(name, _)| name.clone())
                .collect(),
            parameters: request
                .parameters
                .iter()
                .zip(initial.iter().zip(&values).zip(standard_errors.iter().copied()))
                .zip(&at_bound)
                .map(|((name, ((&initial, &value), standard_error)), &at_bound)| FittedParameter {
                    at_bound,
                    initial,
                    name: name.clone(),
                    standard_error,
                    value,
                })
                .collect(),
            rms_residual: (sum / n as f64).sqrt(),
            samples: n,
            scenario: scenario.name.clone(),
            time_offset,
            time_offset_standard_error,
            fitted,
        })
    }
}

/// Each channel's rms error at the fit (from the weighted residuals, one
/// block of `times` per channel) against its measurement's noise.
fn fit_channels(record: &MeasuredRecord, residuals: &[f64], scales: &[f64]) -> Vec<FitChannel> {
    let samples = record.times.len();
    record
        .channels
        .iter()
        .enumerate()
        .map(|(c, (name, measured))| {
            let weighted = &residuals[c * samples..(c + 1) * samples];
            let rms_error = scales[c] * (squared(weighted) / samples as f64).sqrt();
            let noise = noise(measured);
            FitChannel {
                name: name.clone(),
                noise,
                rms_error,
                residual_to_noise: noise.filter(|&noise| noise > 0.0).map(|noise| rms_error / noise),
            }
        })
        .collect()
}

/// The noise of a measured series from its second differences (see
/// [`FitChannel::noise`]); scaled by the largest value so that squares of
/// large data cannot overflow.
fn noise(values: &[f64]) -> Option<f64> {
    if values.len() < 4 {
        return None;
    }
    let scale = values.iter().fold(0.0f64, |most, v| most.max(v.abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return Some(0.0);
    }
    let sum: f64 = values
        .windows(3)
        .map(|w| ((w[2] / scale - w[1] / scale) - (w[1] / scale - w[0] / scale)).powi(2))
        .sum();
    Some(scale * (sum / (6.0 * (values.len() - 2) as f64)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The noise estimate against noise of known size: σ = 10⁻³ of
    /// uniform white noise (σ = w/√3 for half-width w) on a slow sine
    /// sampled finely, from a fixed sequence. 20 000 samples give the
    /// estimate to about 1 % (its relative spread is about 1/√n times a
    /// few); 5 % leaves room. A straight line has no noise at all, and a
    /// record too short for a second difference has no estimate.
    #[test]
    fn the_noise_is_the_white_noise_on_a_smooth_signal() {
        let sigma = 1e-3;
        let half_width = sigma * 3f64.sqrt();
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let values: Vec<f64> =
            (0..20_000).map(|i| (f64::from(i) * 1e-3).sin() + half_width * uniform()).collect();
        let estimate = noise(&values).expect("an estimate");
        assert!((estimate / sigma - 1.0).abs() < 0.05, "{estimate:e} for σ = {sigma:e}");
        let line: Vec<f64> = (0..100).map(|i| 2.0 + 0.5 * f64::from(i)).collect();
        assert!(noise(&line).expect("an estimate") < 1e-12);
        assert_eq!(noise(&[1.0, 2.0, 3.0]), None);
    }
}
