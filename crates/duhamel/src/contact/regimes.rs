//! The contact regimes a one-sided run meets, by set of flying wheels:
//! each regime's basis built when first met (its flying damped wheels'
//! relaxing deflections as extra coordinates), whole while the run is in
//! it; once left, its entry parts, the rest of its basis and its event rows
//! in bounded caches, rebuilt when the run comes back to it.

use std::collections::HashMap;
use std::sync::Arc;

use crate::basis::{EntryParts, ModalBasis};
use crate::cache::{self, RegimeCache};
use crate::error::DuhamelError;
use crate::trajectory::Anchor;

use super::Regime;
use super::bases::{RegimeBases, RegimeBuilder};
use super::events::{EventRow, event_rows, march};

/// The regimes met so far, by flying set.
pub(super) struct Regimes<'a> {
    bonded: &'a ModalBasis,
    builder: RegimeBuilder,
    pub(super) list: Vec<Regime>,
    index: HashMap<Vec<bool>, usize>,
    /// The regime the run is in (unless it is the bonded one), whole.
    current: Option<(usize, ModalBasis)>,
    /// The regimes left: their bases without entry parts ...
    kept: RegimeCache<Arc<ModalBasis>>,
    /// ... their entry parts (read only on entering a regime) ...
    entry_parts: RegimeCache<EntryParts>,
    /// ... and every regime's event rows. Regression: a record meeting a
    /// thousand regimes held a thousand sets.
    rows: RegimeCache<Vec<EventRow>>,
}

impl<'a> Regimes<'a> {
    pub(super) fn new(bonded: &'a ModalBasis, builder: RegimeBuilder) -> Self {
        let first = Regime::bonded(builder.wheels().len());
        let mut index = HashMap::new();
        index.insert(first.flying.clone(), 0);
        Regimes {
            bonded,
            builder,
            list: vec![first],
            index,
            current: None,
            kept: RegimeCache::new(cache::bases_budget()),
            entry_parts: RegimeCache::new(cache::budget()),
            rows: RegimeCache::new(cache::budget()),
        }
    }

    /// The basis of `regime`, which must be the one the run is in.
    pub(super) fn basis(&self, regime: usize) -> &ModalBasis {
        in_force(self.bonded, &self.current, regime)
    }

    /// [`march`] in `regime` (the one the run is in), with its event rows
    /// from the cache.
    pub(super) fn march(
        &mut self,
        regime: usize,
        anchor: &Anchor,
        until: f64,
        fresh: &[usize],
    ) -> Result<Option<(f64, Vec<usize>)>, DuhamelError> {
        let basis = in_force(self.bonded, &self.current, regime);
        let (list, wheels) = (&self.list, self.builder.wheels());
        let rows = self.rows.get_or_insert_with(
            regime,
            || event_rows(&list[regime], basis, wheels),
            |rows| rows.iter().map(EventRow::bytes).sum(),
        );
        march(basis, rows, anchor, until, fresh)
    }

    /// Leaves regime `from` (the one the run is in) for the one with these
    /// wheels flying, built when first met; returns its index.
    pub(super) fn switch(&mut self, from: usize, flying: &[bool]) -> Result<usize, DuhamelError> {
        let (to, built) = match self.index.get(flying) {
            Some(&to) => (to, None),
            None => {
                let (basis, relaxation) = self.builder.build(flying)?;
                self.list.push(Regime { flying: flying.to_vec(), relaxation });
                self.index.insert(flying.to_vec(), self.list.len() - 1);
                (self.list.len() - 1, Some(basis))
            }
        };
        if to == from {
            return Ok(to);
        }
        self.leave();
        if to != 0 {
            let basis = match built {
                Some(basis) => basis,
                None => self.whole(to)?,
            };
            self.current = Some((to, basis));
        }
        Ok(to)
    }

    /// The bases as a finished run leaves them, with what rebuilds the
    /// others.
    pub(super) fn finish(mut self) -> (Vec<Regime>, RegimeBases<'a>) {
        self.leave();
        (self.list, RegimeBases::one_sided(self.bonded, self.builder, self.kept))
    }

    /// The run leaves the regime it is in: its basis goes to the caches,
    /// split.
    fn leave(&mut self) {
        if let Some((index, mut basis)) = self.current.take() {
            let parts = basis.take_entry_parts();
            self.entry_parts.insert(index, parts, EntryParts::bytes);
            self.kept.insert(index, Arc::new(basis), |basis| basis.kept_bytes());
        }
    }

    /// Regime `index`'s basis whole again for entering it: from the caches,
    /// or built afresh (the same arithmetic on the same equations: the same
    /// bits).
    fn whole(&mut self, index: usize) -> Result<ModalBasis, DuhamelError> {
        let parts = self.entry_parts.take(index);
        let kept = self.kept.take(index).map(|kept| {
            Arc::try_unwrap(kept).unwrap_or_else(|_| unreachable!("a run's regime bases are its own"))
        });
        Ok(match (kept, parts) {
            (Some(mut basis), Some(parts)) => {
                basis.restore_entry_parts(parts);
                basis
            }
            (Some(mut basis), None) => {
                let (mut built, _) = self.builder.build(&self.list[index].flying)?;
                basis.restore_entry_parts(built.take_entry_parts());
                basis
            }
            (None, _) => self.builder.build(&self.list[index].flying)?.0,
        })
    }
}

/// The basis of `regime`, the one the run is in: the bonded one, or the
/// whole basis held as `current`.
fn in_force<'b>(
    bonded: &'b ModalBasis,
    current: &'b Option<(usize, ModalBasis)>,
    regime: usize,
) -> &'b ModalBasis {
    match current {
        _ if regime == 0 => bonded,
        Some((index, basis)) if *index == regime => basis,
        _ => unreachable!("regime {regime} is not the one the run is in"),
    }
}
