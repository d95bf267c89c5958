//! `study --boundary FACTOR`: for each configuration of the other factors,
//! the value of one factor at which the track as given first lifts a
//! wheel — where `critical_scale` crosses 1, bracketed on the factor's own
//! values and bisected between them on the linear runs alone.

use std::ops::ControlFlow;

use railmodal_model::{Design, Study};

use crate::study::{Cell, Column, ColumnKind, CriticalScale, StudyError, StudyPlan, on_pool};

/// Bisection stops when the bracket is this small relative to its ends (or
/// after `MAX_BISECTIONS`, 80): far below what a factor is known to, and each
/// step costs one linear run.
pub const BOUNDARY_TOLERANCE: f64 = 1e-10;

/// The most bisection steps per configuration.
const MAX_BISECTIONS: usize = 80;

/// A study searched for the value of one factor at which a wheel first
/// lifts, per configuration of the others.
#[derive(Debug)]
pub struct BoundaryPlan<'a> {
    plan: &'a StudyPlan,
    factor: usize,
    others: Study,
    /// The factor's grid values, ascending.
    values: Vec<f64>,
    columns: Vec<Column>,
}

impl<'a> BoundaryPlan<'a> {
    /// The search over factor `name` of `plan`'s grid; `Err` says why it
    /// cannot be (not a factor, not a grid, fewer than two values).
    pub fn new(plan: &'a StudyPlan, name: &str) -> Result<Self, String> {
        let study = plan.study();
        let factor = study.factors.iter().position(|factor| factor.name == name).ok_or_else(|| {
            let names: Vec<&str> = study.factors.iter().map(|factor| factor.name.as_str()).collect();
            format!("`{name}` is not a factor of this study (its factors: {})", names.join(", "))
        })?;
        if study.design != Design::Grid {
            return Err(
                "a boundary is bracketed on the factor's grid values: the study needs `design: Grid`"
                    .to_owned(),
            );
        }
        let count = study.factors[factor].values.count().expect("a grid factor");
        if count < 2 {
            return Err(format!(
                "factor `{name}` has {count} value: a boundary needs at least two to bracket"
            ));
        }
        let mut values: Vec<f64> = (0..count).map(|k| study.factors[factor].values.value(k)).collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        let others = study.without_factor(factor);
        let column = |name: String, kind, unit| Column { name, kind, unit };
        let mut columns = vec![column("run".to_owned(), ColumnKind::Integer, "")];
        columns.extend(others.factors.iter().map(|f| column(f.name.clone(), ColumnKind::Number, "")));
        columns.extend([
            column("status".to_owned(), ColumnKind::Text, ""),
            column(format!("{name}:boundary"), ColumnKind::Number, ""),
            column("lifts".to_owned(), ColumnKind::Text, ""),
            column("crossings".to_owned(), ColumnKind::Integer, ""),
            column("critical_wheel".to_owned(), ColumnKind::Text, ""),
            column("critical_time".to_owned(), ColumnKind::Number, "s"),
        ]);
        Ok(BoundaryPlan { plan, factor, others, values, columns })
    }

    /// The table's columns.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The number of rows: the configurations of the other factors.
    pub fn count(&self) -> u64 {
        self.others.count()
    }

    /// The rows of `range` on `jobs` threads, as [`StudyPlan::rows`].
    pub fn rows(
        &self,
        range: std::ops::Range<u64>,
        jobs: usize,
        each: impl FnMut(u64, Vec<Vec<Cell>>) -> ControlFlow<()>,
    ) -> Result<(), StudyError> {
        assert!(range.end <= self.count(), "rows {range:?} of {}", self.count());
        let sampler = self.others.sampler();
        on_pool(range, jobs, |index| self.row(&sampler.values(index), index), each)
    }

    /// The row of the other factors' `values` (configuration `index`).
    fn row(&self, values: &[f64], index: u64) -> Vec<Cell> {
        let mut row = vec![Cell::Integer(index)];
        row.extend(values.iter().map(|&value| Cell::Number(value)));
        match self.search(values) {
            Ok(found) => {
                row.push(Cell::Text("ok".to_owned()));
                row.extend(found);
            }
            Err(reason) => {
                row.push(Cell::Text(reason));
                row.resize(self.columns.len(), Cell::Empty);
            }
        }
        row
    }

    /// Whether the track lifts a wheel with the factor at `value` (the
    /// others at `values`), and the threshold there.
    fn lifts(&self, values: &[f64], value: f64) -> Result<(bool, Option<CriticalScale>), String> {
        let mut all = values.to_vec();
        all.insert(self.factor, value);
        let critical = self.plan.critical(&all)?;
        Ok((critical.as_ref().is_some_and(|c| c.scale <= 1.0), critical))
    }

    /// The cells after `status`: the boundary, which side lifts, the
    /// crossings on the grid, and the wheel that lifts at the boundary.
    fn search(&self, values: &[f64]) -> Result<Vec<Cell>, String> {
        let states: Vec<(bool, Option<CriticalScale>)> =
            self.values.iter().map(|&value| self.lifts(values, value)).collect::<Result<_, _>>()?;
        let crossings = states.windows(2).filter(|pair| pair[0].0 != pair[1].0).count() as u64;
        let Some(first) = states.windows(2).position(|pair| pair[0].0 != pair[1].0) else {
            let lifts = if states[0].0 { "everywhere" } else { "nowhere" };
            return Ok(vec![
                Cell::Empty,
                Cell::Text(lifts.to_owned()),
                Cell::Integer(0),
                Cell::Empty,
                Cell::Empty,
            ]);
        };
        let low_lifts = states[first].0;
        let mut lifting = if low_lifts { states[first].1.clone() } else { states[first + 1].1.clone() };
        let (low, high) = railmodal_roots::try_bisect(
            self.values[first],
            self.values[first + 1],
            MAX_BISECTIONS,
            |low, high| high - low <= BOUNDARY_TOLERANCE * low.abs().max(high.abs()),
            |middle| {
                let (lifts, critical) = self.lifts(values, middle)?;
                if lifts {
                    lifting = critical;
                }
                Ok::<bool, String>(lifts != low_lifts)
            },
        )?;
        let side = if low_lifts { "below" } else { "above" };
        let (wheel, time) = match lifting {
            Some(critical) => (Cell::Text(critical.wheel), Cell::Number(critical.time)),
            None => (Cell::Empty, Cell::Empty),
        };
        Ok(vec![
            Cell::Number(low + (high - low) / 2.0),
            Cell::Text(side.to_owned()),
            Cell::Integer(crossings),
            wheel,
            time,
        ])
    }
}
