//! The modal bases of a record's contact regimes: how one is built from
//! its set of flying wheels, and the bounded store a finished record reads
//! them from, the least recently used evicted past
//! [`REGIME_BASES_BYTES`](crate::REGIME_BASES_BYTES) and rebuilt when the
//! record's evaluation comes back to it.
//!
//! Regression: 200 light bodies bouncing on their own rail links met a new
//! regime at nearly every event, and the bases (kept whole for the record)
//! reached 3.7 GB.

use std::collections::HashMap;
use std::ops::Deref;
use std::sync::{Arc, Mutex, PoisonError};

use faer::{Mat, c64};
use railmodal_assembly::System;
use railmodal_response::Wheel;

use crate::basis::{Equations, ModalBasis};
use crate::cache::RegimeCache;
use crate::error::DuhamelError;
use crate::evaluate::SamplingTables;

use super::Regime;

/// A regime's basis as a record reads it: the bonded basis borrowed, any
/// other shared with the store (an evicted one stays alive while read).
#[derive(Debug)]
pub enum BasisRef<'t> {
    /// Every wheel on the rail: the record's own basis.
    Borrowed(&'t ModalBasis),
    /// A regime with flying wheels, from the store.
    Shared(Arc<ModalBasis>),
}

impl Deref for BasisRef<'_> {
    type Target = ModalBasis;

    fn deref(&self) -> &ModalBasis {
        match self {
            BasisRef::Borrowed(basis) => basis,
            BasisRef::Shared(basis) => basis,
        }
    }
}

/// Builds a regime's basis from its flying set: the same arithmetic on the
/// same equations every time, so a rebuilt basis is the same bits as the
/// one the run built. A builder of a [`RegimeLibrary`] keeps what it built
/// for every run of the library's.
#[derive(Clone, Debug)]
pub(crate) struct RegimeBuilder {
    system: System,
    wheels: Vec<Wheel>,
    /// B without the rail links' dampers is zero: only wheels damp.
    only_wheels_damp: bool,
    shelf: Option<Arc<Mutex<Shelf>>>,
}

/// A regime's basis, whole, and where its relaxing coordinates are.
type Built = (ModalBasis, Vec<Option<usize>>);

/// The bases a [`RegimeLibrary`] has built, by flying set, and their bytes;
/// the sampling tables of the regimes, by flying set (the bonded regime's
/// under the empty set), and theirs.
#[derive(Default)]
pub(crate) struct Shelf {
    built: HashMap<Vec<bool>, Arc<Built>>,
    bytes: usize,
    tables: HashMap<Vec<bool>, Arc<SamplingTables>>,
    table_bytes: usize,
}

impl std::fmt::Debug for Shelf {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter
            .debug_struct("Shelf")
            .field("bases", &self.built.len())
            .field("bytes", &self.bytes)
            .field("tables", &self.tables.len())
            .field("table_bytes", &self.table_bytes)
            .finish()
    }
}

/// The bytes of bases a [`RegimeLibrary`] keeps at most, and as many of
/// sampling tables: past them it builds what it is asked for without
/// keeping it (a study holds a few libraries).
const LIBRARY_BYTES: usize = 16 << 20;

/// The modal bases of a system's contact regimes, built once for every
/// one-sided run on the same system and wheels
/// ([`Trajectory::one_sided_in`](crate::Trajectory::one_sided_in)): the
/// runs of a study whose configurations differ only in their scenario meet
/// the same regimes, and each would otherwise solve the same eigenproblems
/// again. A basis from the library is the same bits as one built afresh
/// (the same arithmetic on the same equations), so a run's values do not
/// depend on what ran before it. It keeps the regimes' sampling tables
/// (the fast path's `e^{λjΔ}` and its companions for each grid step's
/// blocks) too, for every record on it, one-sided
/// ([`Trajectory::one_sided_in`](crate::Trajectory::one_sided_in)) or
/// linear ([`Trajectory::linear_in`](crate::Trajectory::linear_in)). Safe
/// to share between threads; it keeps at most 16 MB of bases and 16 MB of
/// tables, and builds the rest for each run.
#[derive(Debug)]
pub struct RegimeLibrary {
    basis: ModalBasis,
    builder: RegimeBuilder,
}

impl RegimeLibrary {
    /// The library of `system` with these wheels (in input order, from
    /// [`railmodal_response::wheels`]) and `basis`, the system's own (every
    /// wheel on the rail).
    ///
    /// # Panics
    /// If the numbers of wheels and of the basis's rail inputs differ.
    pub fn new(basis: ModalBasis, system: &System, wheels: &[Wheel]) -> Self {
        assert_eq!(wheels.len(), basis.inputs(), "one wheel per rail link");
        let mut builder = RegimeBuilder::new(system, wheels);
        builder.shelf = Some(Arc::default());
        RegimeLibrary { basis, builder }
    }

    /// The system's own basis, every wheel on the rail.
    pub fn basis(&self) -> &ModalBasis {
        &self.basis
    }

    /// Where the library keeps what it built, for a record on it.
    pub(crate) fn shelf(&self) -> Arc<Mutex<Shelf>> {
        let shelf =
            self.builder.shelf.as_ref().unwrap_or_else(|| unreachable!("a library's builder has a shelf"));
        Arc::clone(shelf)
    }

    pub(crate) fn builder(&self) -> RegimeBuilder {
        self.builder.clone()
    }

    /// How many regimes' bases it holds (a test's measure of sharing).
    #[cfg(test)]
    pub(crate) fn held(&self) -> usize {
        self.shelf().lock().unwrap_or_else(PoisonError::into_inner).built.len()
    }

    /// How many regimes' sampling tables it holds (a test's measure of
    /// sharing).
    #[cfg(test)]
    pub(crate) fn tables_held(&self) -> usize {
        self.shelf().lock().unwrap_or_else(PoisonError::into_inner).tables.len()
    }
}

impl RegimeBuilder {
    pub(crate) fn new(system: &System, wheels: &[Wheel]) -> Self {
        let n = system.len();
        let largest_entry = |matrix: &Mat<f64>| {
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| matrix[(i, j)].abs())
                .fold(0.0, f64::max)
        };
        let only_wheels_damp = largest_entry(&system.body_links.1) <= 1e-12 * largest_entry(&system.damping);
        RegimeBuilder { system: system.clone(), wheels: wheels.to_vec(), only_wheels_damp, shelf: None }
    }

    /// The wheels, in input order.
    pub(crate) fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// The basis of the regime with these wheels flying, and where its
    /// relaxing coordinates are: the library's, if it has one, else built.
    pub(crate) fn build(&self, flying: &[bool]) -> Result<Built, DuhamelError> {
        let Some(shelf) = &self.shelf else { return self.build_afresh(flying) };
        let held = shelf.lock().unwrap_or_else(PoisonError::into_inner).built.get(flying).cloned();
        if let Some(built) = held {
            return Ok((*built).clone());
        }
        // Built without the lock: another thread may build the same regime
        // meanwhile, to the same bits.
        let built = self.build_afresh(flying)?;
        let bytes = built.0.whole_bytes() + 8 * flying.len();
        let mut shelf = shelf.lock().unwrap_or_else(PoisonError::into_inner);
        if shelf.bytes + bytes <= LIBRARY_BYTES && !shelf.built.contains_key(flying) {
            shelf.bytes += bytes;
            shelf.built.insert(flying.to_vec(), Arc::new(built.clone()));
        }
        Ok(built)
    }

    fn build_afresh(&self, flying: &[bool]) -> Result<Built, DuhamelError> {
        let system = &self.system;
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
        Ok(with_relaxations(vehicle, &self.wheels, flying))
    }

    /// The basis a finished record keeps of a regime: built, without its
    /// entry parts.
    fn kept(&self, regime: &Regime, index: usize) -> ModalBasis {
        let (mut basis, _) = self.build(&regime.flying).unwrap_or_else(|error| {
            unreachable!("regime {index} was built from the same equations during the run: {error}")
        });
        drop(basis.take_entry_parts());
        basis
    }
}

/// The bases of a finished record's regimes: the bonded one borrowed, the
/// others (without their entry parts) in a cache of at most a budget of
/// bytes, rebuilt on a miss.
pub(crate) struct RegimeBases<'a> {
    bonded: &'a ModalBasis,
    /// None for the linear model, which has only the bonded regime.
    builder: Option<RegimeBuilder>,
    held: Mutex<RegimeCache<Arc<ModalBasis>>>,
    /// A record on a [`RegimeLibrary`]: the library's shelf, which keeps the
    /// regimes' sampling tables for every record on it.
    shelf: Option<Arc<Mutex<Shelf>>>,
}

impl<'a> RegimeBases<'a> {
    /// The linear model's: every wheel bonded.
    pub(crate) fn bonded(bonded: &'a ModalBasis) -> Self {
        RegimeBases { bonded, builder: None, held: Mutex::new(RegimeCache::new(0)), shelf: None }
    }

    /// The linear model's on a library's basis.
    pub(crate) fn bonded_in(library: &'a RegimeLibrary) -> Self {
        RegimeBases { shelf: Some(library.shelf()), ..Self::bonded(library.basis()) }
    }

    /// A one-sided record's: the bases its run left in `held`, the others
    /// rebuilt by `builder` when read (its library's shelf keeps their
    /// sampling tables, if it has one).
    pub(crate) fn one_sided(
        bonded: &'a ModalBasis,
        builder: RegimeBuilder,
        held: RegimeCache<Arc<ModalBasis>>,
    ) -> Self {
        let shelf = builder.shelf.clone();
        RegimeBases { bonded, builder: Some(builder), held: Mutex::new(held), shelf }
    }

    /// Regime `index`'s sampling tables (its basis is `basis`) for blocks
    /// of `length` samples `step` apart: the library's, if the record is on
    /// one and it has them, else made (and kept by the library, within its
    /// bytes, in place of any shorter ones). A library makes the bonded
    /// regime's `full` long (the grid's longest block): a linear record's
    /// blocks are, where a one-sided record's may all be shorter.
    pub(crate) fn tables(
        &self,
        regimes: &[Regime],
        index: usize,
        basis: &ModalBasis,
        step: f64,
        (length, full): (usize, usize),
    ) -> Arc<SamplingTables> {
        let Some(shelf) = &self.shelf else { return Arc::new(SamplingTables::new(basis, step, length)) };
        // The bonded regime under the empty set: a linear record's has no
        // wheels, a one-sided record's none flying.
        let key: &[bool] = if index == 0 { &[] } else { &regimes[index].flying };
        let lock = || shelf.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(tables) = lock().tables.get(key).filter(|tables| tables.serve(step, length)) {
            return Arc::clone(tables);
        }
        // Made without the lock: another thread may make the same tables
        // meanwhile, to the same bits.
        let made =
            Arc::new(SamplingTables::new(basis, step, if index == 0 { full.max(length) } else { length }));
        let mut shelf = lock();
        let replaced = shelf.tables.get(key).map_or(0, |tables| tables.bytes());
        if shelf.table_bytes - replaced + made.bytes() <= LIBRARY_BYTES {
            shelf.table_bytes = shelf.table_bytes - replaced + made.bytes();
            shelf.tables.insert(key.to_vec(), Arc::clone(&made));
        }
        made
    }

    /// The bonded regime's basis.
    pub(crate) fn bonded_basis(&self) -> &'a ModalBasis {
        self.bonded
    }

    /// Regime `index`'s basis (one of `regimes`), rebuilt if it was evicted.
    pub(crate) fn get(&self, regimes: &[Regime], index: usize) -> BasisRef<'a> {
        if index == 0 {
            return BasisRef::Borrowed(self.bonded);
        }
        let Some(builder) = &self.builder else { unreachable!("the linear model has one regime") };
        let mut held = self.held.lock().unwrap_or_else(PoisonError::into_inner);
        let basis = held.get_or_insert_with(
            index,
            || Arc::new(builder.kept(&regimes[index], index)),
            |basis| basis.kept_bytes(),
        );
        BasisRef::Shared(Arc::clone(basis))
    }

    /// How many bases have been built again since the run (a test's
    /// measure of eviction).
    #[cfg(test)]
    pub(crate) fn rebuilt(&self) -> usize {
        self.held.lock().unwrap_or_else(PoisonError::into_inner).made()
    }
}

impl Clone for RegimeBases<'_> {
    fn clone(&self) -> Self {
        let held = self.held.lock().unwrap_or_else(PoisonError::into_inner).clone();
        RegimeBases {
            bonded: self.bonded,
            builder: self.builder.clone(),
            held: Mutex::new(held),
            shelf: self.shelf.clone(),
        }
    }
}

impl std::fmt::Debug for RegimeBases<'_> {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter
            .debug_struct("RegimeBases")
            .field("bonded", &self.bonded.kind)
            .field("one_sided", &self.builder.is_some())
            .finish_non_exhaustive()
    }
}

/// X += s a aᵀ.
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
