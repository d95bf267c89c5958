//! The contact regimes a one-sided run meets, by set of flying wheels:
//! each regime's basis built when first met (its flying damped wheels'
//! relaxing deflections as extra coordinates), its event rows and entry
//! parts in bounded caches, and the budget on the bases' bytes.

use std::borrow::Cow;
use std::collections::HashMap;

use faer::{Mat, c64};
use railmodal_assembly::System;
use railmodal_response::Wheel;

use crate::basis::{EntryParts, Equations, ModalBasis};
use crate::cache::{self, RegimeCache};
use crate::error::DuhamelError;
use crate::trajectory::Anchor;

use super::Regime;
use super::events::{EventRow, event_rows, march};

/// The regimes met so far, by flying set, with their event rows (rebuilt
/// for a regime the record returns to once they have left the bounded
/// cache: a record meeting a thousand regimes held a thousand sets).
pub(super) struct Regimes<'a, 's> {
    system: &'s System,
    wheels: &'s [Wheel],
    /// B without the rail links' dampers is zero: only wheels damp.
    only_wheels_damp: bool,
    pub(super) list: Vec<Regime<'a>>,
    rows: RegimeCache<Vec<EventRow>>,
    /// The entry parts of regimes left (rebuilt for one the run re-enters
    /// once they have left this cache; the bonded basis keeps its own).
    entry_parts: RegimeCache<EntryParts>,
    /// Per regime: whether its basis holds its entry parts now.
    entered: Vec<bool>,
    index: HashMap<Vec<bool>, usize>,
    /// The bytes the regimes' bases keep for the whole record (without
    /// their entry parts), and the budget for them.
    held: usize,
    budget: usize,
}

impl<'a, 's> Regimes<'a, 's> {
    /// [`march`] in `regime`, with its event rows from the cache.
    pub(super) fn march(
        &mut self,
        regime: usize,
        anchor: &Anchor,
        until: f64,
        fresh: &[usize],
    ) -> Result<Option<(f64, Vec<usize>)>, DuhamelError> {
        let (list, wheels) = (&self.list, self.wheels);
        let rows = self.rows.get_or_insert_with(
            regime,
            || event_rows(&list[regime], wheels),
            |rows| rows.iter().map(EventRow::bytes).sum(),
        );
        march(&list[regime].basis, rows, anchor, until, fresh)
    }

    pub(super) fn new(basis: &'a ModalBasis, system: &'s System, wheels: &'s [Wheel]) -> Self {
        let n = system.len();
        let largest = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| system.damping[(i, j)].abs())
            .fold(0.0, f64::max);
        let bodies = &system.body_links.1;
        let rest = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| bodies[(i, j)].abs())
            .fold(0.0, f64::max);
        let bonded = Regime::bonded(basis, wheels.len());
        let mut index = HashMap::new();
        index.insert(bonded.flying.clone(), 0);
        Regimes {
            system,
            wheels,
            only_wheels_damp: rest <= 1e-12 * largest,
            list: vec![bonded],
            rows: RegimeCache::new(cache::budget()),
            entry_parts: RegimeCache::new(cache::budget()),
            entered: vec![true],
            index,
            held: 0,
            budget: cache::bases_budget(),
        }
    }

    /// Makes regime `index`'s basis whole again for entering it: its entry
    /// parts from the cache, or from the basis built afresh (the same
    /// arithmetic on the same equations: the same bits).
    pub(super) fn enter(&mut self, index: usize) -> Result<(), DuhamelError> {
        if self.entered[index] {
            return Ok(());
        }
        let parts = match self.entry_parts.take(index) {
            Some(parts) => parts,
            None => self.build(&self.list[index].flying.clone())?.0.take_entry_parts(),
        };
        self.list[index].basis.to_mut().restore_entry_parts(parts);
        self.entered[index] = true;
        Ok(())
    }

    /// Regime `index` is left: its entry parts go to the bounded cache.
    pub(super) fn leave(&mut self, index: usize) {
        if index == 0 || !self.entered[index] {
            return;
        }
        let parts = self.list[index].basis.to_mut().take_entry_parts();
        self.entry_parts.insert(index, parts, EntryParts::bytes);
        self.entered[index] = false;
    }

    /// The regimes as a finished run keeps them: every basis but the bonded
    /// one without its entry parts.
    pub(super) fn finish(mut self) -> Vec<Regime<'a>> {
        for index in 1..self.list.len() {
            if self.entered[index] {
                drop(self.list[index].basis.to_mut().take_entry_parts());
            }
        }
        self.list
    }

    /// The regime with these wheels flying, built when first met at `time`
    /// of a record to `end`. A record whose regimes would hold more than
    /// the budget is refused: when they do, or, at every doubling of their
    /// count past 64, when the rate they came at says the whole record
    /// would (a record meets most of its regimes early, so this is an
    /// overestimate only for one that revisits them later).
    pub(super) fn get(&mut self, flying: &[bool], time: f64, end: f64) -> Result<usize, DuhamelError> {
        if let Some(&found) = self.index.get(flying) {
            return Ok(found);
        }
        let (basis, relaxation) = self.build(flying)?;
        self.held += basis.kept_bytes();
        let regimes = self.list.len() + 1;
        let projected = projected_bytes(self.held, regimes, time, end);
        if projected > self.budget as f64 {
            return Err(DuhamelError::TooManyRegimes {
                regimes,
                time,
                end,
                bytes_each: self.held / regimes,
                projected,
                limit: self.budget,
            });
        }
        let regime = Regime { flying: flying.to_vec(), basis: Cow::Owned(basis), relaxation };
        self.list.push(regime);
        self.entered.push(true);
        self.index.insert(flying.to_vec(), self.list.len() - 1);
        Ok(self.list.len() - 1)
    }

    /// The basis of the regime with these wheels flying, and where its
    /// relaxing coordinates are.
    fn build(&self, flying: &[bool]) -> Result<(ModalBasis, Vec<Option<usize>>), DuhamelError> {
        let system = self.system;
        let mut equations = Equations::of(system);
        // The links between bodies plus the wheels still on the rail: built
        // up, not by subtracting the flying wheels from K and B, so that a
        // stiff wheel's terms do not cancel to rounding when it flies.
        (equations.stiffness, equations.damping) = system.body_links.clone();
        for wheel in self.wheels.iter().filter(|wheel| !flying[wheel.input]) {
            add_outer(&mut equations.stiffness, wheel.stiffness, &wheel.row);
            add_outer(&mut equations.damping, wheel.damping, &wheel.row);
        }
        for wheel in self.wheels.iter().filter(|wheel| flying[wheel.input]) {
            for i in 0..system.len() {
                equations.input_stiffness[(i, wheel.input)] = 0.0;
                equations.input_damping[(i, wheel.input)] = 0.0;
                equations.load[i] -= wheel.static_force * wheel.row[i];
            }
        }
        let contact_damps = self.wheels.iter().enumerate().any(|(w, wheel)| !flying[w] && wheel.is_damped());
        equations.damped = system.is_damped() && (contact_damps || !self.only_wheels_damp);
        if !equations.damped {
            equations.damping = Mat::zeros(system.len(), system.len());
        }
        let vehicle = ModalBasis::for_equations(system, &equations)?;
        Ok(with_relaxations(vehicle, self.wheels, flying))
    }
}

/// The bytes `regimes` regime bases holding `held` at `time` project to by
/// `end`: `held` itself, but at every doubling of the count past 64, `held`
/// scaled by the time still to come (the rate so far held to the end).
pub(super) fn projected_bytes(held: usize, regimes: usize, time: f64, end: f64) -> f64 {
    let held = held as f64;
    if regimes >= 64 && regimes.is_power_of_two() && time > 0.0 { held * (end / time).max(1.0) } else { held }
}

/// X −= s a aᵀ.
fn add_outer(matrix: &mut Mat<f64>, scale: f64, row: &[f64]) {
    if scale == 0.0 {
        return;
    }
    for i in 0..row.len() {
        for j in 0..row.len() {
            matrix[(i, j)] += scale * row[i] * row[j];
        }
    }
}

/// The vehicle's basis with one real coordinate more per flying damped
/// wheel: its relaxing deflection, `d' = −(k/b) d`, which no input drives
/// and no DOF sees.
fn with_relaxations(
    basis: ModalBasis,
    wheels: &[Wheel],
    flying: &[bool],
) -> (ModalBasis, Vec<Option<usize>>) {
    let relaxing: Vec<usize> = (0..wheels.len()).filter(|&w| flying[w] && wheels[w].is_damped()).collect();
    let mut relaxation = vec![None; wheels.len()];
    if relaxing.is_empty() {
        return (basis, relaxation);
    }
    let (m, n) = (basis.len(), basis.dofs());
    let extra = relaxing.len();
    let zero = c64::new(0.0, 0.0);
    let grow = |matrix: &Mat<c64>| {
        Mat::from_fn(m + extra, matrix.ncols(), |k, j| if k < m { matrix[(k, j)] } else { zero })
    };
    let mut eigenvalues = basis.eigenvalues.clone();
    let mut eigenvalue_errors = basis.eigenvalue_errors.clone();
    for (offset, &w) in relaxing.iter().enumerate() {
        let lambda = -wheels[w].stiffness / wheels[w].damping;
        eigenvalues.push(c64::new(lambda, 0.0));
        // One division: correctly rounded.
        eigenvalue_errors.push(0.5 * f64::EPSILON * lambda.abs());
        relaxation[w] = Some(m + offset);
    }
    let mut weights = basis.weights.clone();
    weights.extend(std::iter::repeat_n(1.0, extra));
    let mut load = basis.load.clone();
    load.extend(std::iter::repeat_n(zero, extra));
    let grown = ModalBasis {
        eigenvalues,
        eigenvalue_errors,
        weights,
        shapes: Mat::from_fn(n, m + extra, |i, k| if k < m { basis.shapes[(i, k)] } else { zero }),
        input: grow(&basis.input),
        input_rate: grow(&basis.input_rate),
        load,
        projection: grow(&basis.projection),
        ..basis
    };
    (grown, relaxation)
}
