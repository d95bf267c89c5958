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

use crate::compare::{CompareRequest, model_at_record};
use crate::{MeasuredRecord, ReportError};

/// What to fit.
#[derive(Clone, Debug)]
pub struct FitRequest {
    /// The parameters to fit (names in the model's `parameters`), starting
    /// from the model's values.
    pub parameters: Vec<String>,
    /// How the model is run.
    pub run: CompareRequest,
    /// The most Levenberg–Marquardt iterations.
    pub max_iterations: usize,
}

/// The fitted parameters. Serialised, this is `fit --format json` (fields
/// in alphabetical order).
#[derive(Clone, Debug, Serialize)]
pub struct FitReport {
    /// Whether the iteration stopped because no step reduces the residual
    /// any more (not at the iteration limit).
    pub converged: bool,
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
    /// The record's file.
    pub measured: String,
    /// The model's name.
    pub model: String,
    /// Each fitted parameter.
    pub parameters: Vec<FittedParameter>,
    /// √(mean of the squared weighted residuals) at the fit: about the
    /// misfit relative to the signals' rms.
    pub rms_residual: f64,
    /// Measured values fitted (instants × channels).
    pub samples: usize,
    /// The scenario's name.
    pub scenario: String,
    /// The model with the fitted values.
    #[serde(skip)]
    pub fitted: Model,
}

/// One fitted parameter.
#[derive(Clone, Debug, Serialize)]
pub struct FittedParameter {
    /// The model file's value.
    pub initial: f64,
    /// The parameter's name.
    pub name: String,
    /// √(s² (JᵀJ)⁻¹) at the fit, s² the residual variance per degree of
    /// freedom (`null` with no degrees of freedom left, or a parameter the
    /// record does not determine).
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
    fn at(&self, values: &[f64]) -> Result<Option<Vec<f64>>, ReportError> {
        let mut model = self.model.clone();
        for (name, &value) in self.request.parameters.iter().zip(values) {
            if model.set_parameter(name, value).is_err() {
                return Ok(None);
            }
        }
        let report = model_at_record(&model, self.scenario, self.record, &self.request.run)?;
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
        for j in 0..values.len() {
            let step = 1e-6 * values[j].abs().max(1e-9);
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
        if request.parameters.is_empty() {
            return Err(ReportError::request("fit needs at least one parameter to fit", None));
        }
        let known: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
        let mut initial = Vec::new();
        for (index, name) in request.parameters.iter().enumerate() {
            if request.parameters[..index].contains(name) {
                return Err(ReportError::request(format!("--parameter `{name}` is given twice"), None));
            }
            match model.parameter(name) {
                Some(value) => initial.push(value),
                None => {
                    return Err(ReportError::request(
                        format!("--parameter `{name}` is not a parameter of the model"),
                        Some(format!("the parameters are: {}", known.join(", "))),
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
                let trial: Vec<f64> = values.iter().zip(&step).map(|(v, d)| v + d).collect();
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
        let jacobian = residuals.jacobian(&values, &current)?;
        let normal = jacobian.transpose() * &jacobian;
        let variance = (n > p).then(|| sum / (n - p) as f64);
        let standard_errors: Vec<Option<f64>> = (0..p)
            .map(|j| {
                let unit: Vec<f64> = (0..p).map(|i| f64::from(u8::from(i == j))).collect();
                let column = solve(&normal, &unit);
                variance.map(|s2| (s2 * column[j]).sqrt()).filter(|e| e.is_finite())
            })
            .collect();
        let mut fitted = model.clone();
        for (name, &value) in request.parameters.iter().zip(&values) {
            // Every accepted step was a valid model.
            let _ = fitted.set_parameter(name, value);
        }
        Ok(FitReport {
            converged,
            iterations,
            measured: record.file.clone(),
            model: model.name.clone(),
            parameters: request
                .parameters
                .iter()
                .zip(initial.iter().zip(&values).zip(standard_errors))
                .map(|(name, ((&initial, &value), standard_error))| FittedParameter {
                    initial,
                    name: name.clone(),
                    standard_error,
                    value,
                })
                .collect(),
            rms_residual: (sum / n as f64).sqrt(),
            samples: n,
            scenario: scenario.name.clone(),
            fitted,
        })
    }
}
