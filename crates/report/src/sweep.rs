//! What `sweep` reports: natural frequencies against one parameter, modes
//! tracked by shape across steps.

use std::ops::{ControlFlow, Range};

use railmodal_modal::{SweepError, sweep_each, sweep_value};
use railmodal_model::Model;
use serde::Serialize;

use crate::request::{Field, wording};
use crate::{MAX_VALUES, ReportError, StreamError};

/// The most steps one sweep may have (each row is a few hundred bytes).
pub const MAX_STEPS: usize = 100_000_000;

/// The swept values and the slice of them to compute.
#[derive(Clone, Copy, Debug)]
pub struct SweepRequest<'a> {
    /// The parameter to vary (a name in the model's `parameters`).
    pub parameter: &'a str,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values, both ends included.
    pub steps: usize,
    /// Compute only slice `index` of `count` equal slices (1-based).
    pub shard: (usize, usize),
}

/// Natural frequencies against a parameter. Serialised, this is `sweep
/// --format json` (fields in alphabetical order, as the keys always were).
#[derive(Clone, Debug, Serialize)]
pub struct SweepReport {
    /// Per tracked mode (curve c starts as the c-th lowest mode at the
    /// first step): its frequency at each value, Hz.
    pub frequencies_hz: Vec<Vec<f64>>,
    /// The model's name.
    pub model: String,
    /// The swept parameter.
    pub parameter: String,
    /// The slice computed, `[index, count]`.
    pub shard: [usize; 2],
    /// The parameter's values in this slice.
    pub values: Vec<f64>,
}

impl SweepReport {
    /// The sweep of `model`; `label` names the model in messages (its
    /// file); `progress` is called with the number of steps done.
    pub fn new(
        model: &Model,
        label: &str,
        request: &SweepRequest<'_>,
        mut progress: impl FnMut(usize),
    ) -> Result<Self, ReportError> {
        request.check()?;
        let SweepRequest { parameter, steps, shard: (index, count), .. } = *request;
        assert!(index >= 1 && index <= count, "shard {index}/{count}");
        let slice = (index - 1) * steps / count..index * steps / count;
        held_values(slice.len(), model)?;
        // Each value computed when its step is: a shard of a long sweep
        // holds its own rows only, not the whole sweep's values.
        let (from, to) = (request.from, request.to);
        let value = |step| sweep_value(from, to, steps, step);
        Self::build(model, label, parameter, &value, slice, [index, count], |done| {
            progress(done);
            ControlFlow::Continue(())
        })
    }

    /// The sweep of `model` over any finite `values` (in any order); stops
    /// with [`ReportError::Request`] when `progress` (called with the steps
    /// done) breaks.
    pub fn over(
        model: &Model,
        label: &str,
        parameter: &str,
        values: &[f64],
        progress: impl FnMut(usize) -> ControlFlow<()>,
    ) -> Result<Self, ReportError> {
        if values.is_empty() {
            return Err(ReportError::request("a sweep needs at least one value", None));
        }
        held_values(values.len(), model)?;
        if let Some(value) = values.iter().find(|value| !value.is_finite()) {
            return Err(ReportError::request(
                format!("the swept value {value} is not a finite number"),
                None,
            ));
        }
        Self::build(model, label, parameter, &|step| values[step], 0..values.len(), [1, 1], progress)
    }

    fn build(
        model: &Model,
        label: &str,
        parameter: &str,
        value: &dyn Fn(usize) -> f64,
        slice: Range<usize>,
        shard: [usize; 2],
        progress: impl FnMut(usize) -> ControlFlow<()>,
    ) -> Result<Self, ReportError> {
        sweepable(model, label, parameter)?;
        let mut rows = Vec::with_capacity(slice.len());
        sweep_each(model, parameter, value, slice, progress, |row| rows.push(row))
            .map_err(ReportError::from)?;
        // One curve per mode even for a slice with no steps (a shard beyond
        // the values), so that the shards' headers agree.
        let modes = rows.first().map_or(model.dofs.len(), |row| row.frequencies_hz.len());
        Ok(SweepReport {
            frequencies_hz: (0..modes)
                .map(|c| rows.iter().map(|row| row.frequencies_hz[c]).collect())
                .collect(),
            model: model.name.clone(),
            parameter: parameter.to_owned(),
            shard,
            values: rows.iter().map(|row| row.value).collect(),
        })
    }

    /// The request's sweep, row by row into `writer` as each step is
    /// solved: memory does not grow with the number of steps (no list of
    /// values or rows is held), unlike [`SweepReport::new`]. The writer's
    /// first error stops the sweep.
    pub fn stream<W: SweepWriter>(
        model: &Model,
        label: &str,
        request: &SweepRequest<'_>,
        writer: &mut W,
        mut progress: impl FnMut(usize),
    ) -> Result<(), StreamError<W::Error>> {
        request.check().map_err(StreamError::Report)?;
        let SweepRequest { parameter, from, to, steps, shard: (index, count) } = *request;
        assert!(index >= 1 && index <= count, "shard {index}/{count}");
        sweepable(model, label, parameter).map_err(StreamError::Report)?;
        let slice = (index - 1) * steps / count..index * steps / count;
        // Every value the sweep will set is judged before the first row is
        // written, so that a value that breaks the model is refused with
        // nothing on standard output (rows already printed cannot be taken
        // back): the slice's steps and the checkpoints it is tracked from.
        let checkpoints = (0..slice.start).step_by(railmodal_modal::BLOCK);
        let mut probe = model.clone();
        for step in checkpoints.chain(slice.clone()) {
            let value = sweep_value(from, to, steps, step);
            if let Err(problem) = probe.set_parameter(parameter, value) {
                let error = SweepError::Invalid { step, parameter: parameter.to_owned(), value, problem };
                return Err(StreamError::Report(ReportError::from(error)));
            }
        }
        writer
            .header(parameter, model.dofs.len(), [index, count], slice.len())
            .map_err(StreamError::Write)?;
        let failed = std::cell::RefCell::new(None);
        let result = railmodal_modal::sweep_each(
            model,
            parameter,
            &|step| sweep_value(from, to, steps, step),
            slice,
            |done| {
                progress(done);
                if failed.borrow().is_some() { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
            },
            |row| {
                if failed.borrow().is_none()
                    && let Err(error) = writer.row(row.value, &row.frequencies_hz)
                {
                    *failed.borrow_mut() = Some(error);
                }
            },
        );
        if let Some(error) = failed.into_inner() {
            return Err(StreamError::Write(error));
        }
        result.map_err(|error| StreamError::Report(ReportError::from(error)))
    }
}

/// Where [`SweepReport::stream`] puts a sweep's rows.
pub trait SweepWriter {
    /// Why writing failed.
    type Error;
    /// Before any row: the parameter, the number of curves, the shard
    /// (`[index, count]`) and how many rows will follow (a writer that
    /// lays out its file first needs it).
    fn header(
        &mut self,
        parameter: &str,
        curves: usize,
        shard: [usize; 2],
        rows: usize,
    ) -> Result<(), Self::Error>;
    /// One step: the parameter's value and each curve's frequency, Hz.
    fn row(&mut self, value: f64, frequencies_hz: &[f64]) -> Result<(), Self::Error>;
}

/// Whether `parameter` can be swept on `model`: a parameter of it, on a
/// model that is a vehicle as written.
fn sweepable(model: &Model, label: &str, parameter: &str) -> Result<(), ReportError> {
    {
        if let Err(problem) = model.known_parameter(parameter) {
            return Err(ReportError::request(
                wording![Field::Parameter, format!(" `{parameter}` is not a parameter of `{label}`")],
                Some(if model.parameters.is_empty() {
                    "the model defines no parameters: name the number to sweep in `parameters: { … }`".into()
                } else {
                    problem.help().unwrap_or_default().into()
                }),
            ));
        }
        // The model as written must be a vehicle; each step's value is
        // checked by the sweep's own validation and modal solve.
        crate::usable(model, &railmodal_assembly::System::new(model))?;
        Ok(())
    }
}

/// Whether `steps` rows of `model`'s frequencies (and the values) fit in
/// [`MAX_VALUES`], checked before any of them is allocated.
fn held_values(steps: usize, model: &Model) -> Result<(), ReportError> {
    let values = steps.saturating_mul(model.dofs.len() + 1);
    if values > MAX_VALUES {
        return Err(ReportError::request(
            format!(
                "{steps} steps × {} columns = {values} values is more than a sweep holds in memory ({MAX_VALUES})",
                model.dofs.len() + 1
            ),
            Some(
                "write CSV to a file or to standard output (it streams, with no limit), or sweep fewer steps"
                    .into(),
            ),
        ));
    }
    Ok(())
}

impl SweepRequest<'_> {
    /// Whether the range is one: finite ends, 1 to [`MAX_STEPS`] steps, one
    /// step only from a value to itself.
    pub fn check(&self) -> Result<(), ReportError> {
        let SweepRequest { from, to, steps, .. } = *self;
        if !(from.is_finite() && to.is_finite()) {
            return Err(ReportError::request(
                wording![Field::From, " and ", Field::To, " must be finite numbers"],
                None,
            ));
        }
        if steps == 0 || steps > MAX_STEPS {
            return Err(ReportError::request(
                wording![Field::Steps, format!(" {steps} is out of range")],
                Some(format!("give 1 to {MAX_STEPS} values").into()),
            ));
        }
        if steps == 1 && from != to {
            return Err(ReportError::request(
                wording![
                    Field::Steps,
                    " 1 gives one value, but ",
                    Field::From,
                    format!(" {from} and "),
                    Field::To,
                    format!(" {to} differ")
                ],
                Some(wording![
                    "give 2 or more steps to sweep from ",
                    Field::From,
                    " to ",
                    Field::To,
                    ", or ",
                    Field::To,
                    " equal to ",
                    Field::From
                ]),
            ));
        }
        Ok(())
    }
}
