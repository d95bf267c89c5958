//! A bounded cache of what the evaluators build per contact regime (its
//! output map, its mode tables): a record that meets thousands of regimes
//! (each event a new set of flying wheels) holds at most [`REGIME_CACHE_BYTES`]
//! of them, the least recently used rebuilt when it comes back.
//!
//! Regression: 100 bodies bouncing on their own rail links met 984
//! regimes in 2 s, and the summary held an output map of every channel for
//! every one (1.3 MB each): 2.5 GB beside the regimes' own bases.

/// The bytes the evaluators' per-regime caches hold at most, each.
pub const REGIME_CACHE_BYTES: usize = 64 << 20;

/// The bytes a one-sided record's contact-regime bases hold at most (each
/// regime's basis without its entry parts, which are cached apart): past
/// it, the least recently used is evicted and built again when the record
/// comes back to it — the same bits, at the cost of an eigensolution.
pub const REGIME_BASES_BYTES: usize = 1 << 30;

/// The budget the evaluators give their caches: [`REGIME_CACHE_BYTES`]
/// (a unit test may shrink it to make every regime change evict).
pub(crate) fn budget() -> usize {
    #[cfg(test)]
    if let Some(budget) = TEST_BUDGET.with(std::cell::Cell::get) {
        return budget;
    }
    REGIME_CACHE_BYTES
}

/// The budget of a one-sided record's regime bases: [`REGIME_BASES_BYTES`]
/// (a unit test may shrink it).
pub(crate) fn bases_budget() -> usize {
    #[cfg(test)]
    if let Some(budget) = TEST_BASES_BUDGET.with(std::cell::Cell::get) {
        return budget;
    }
    REGIME_BASES_BYTES
}

#[cfg(test)]
thread_local! {
    /// A unit test's budget for this thread's caches.
    pub(crate) static TEST_BUDGET: std::cell::Cell<Option<usize>> = const { std::cell::Cell::new(None) };
    /// A unit test's budget for this thread's regime bases.
    pub(crate) static TEST_BASES_BUDGET: std::cell::Cell<Option<usize>> = const { std::cell::Cell::new(None) };
}

/// Entries by key, evicted least recently used past a budget of bytes (the
/// entry in use is always kept, however large).
#[derive(Clone)]
pub(crate) struct RegimeCache<T> {
    budget: usize,
    held: usize,
    clock: u64,
    /// How many entries it has taken in (a test's measure of eviction).
    #[cfg(test)]
    made: usize,
    /// (key, entry, its bytes, when last used).
    entries: Vec<(usize, T, usize, u64)>,
    /// The index of the entry used last.
    last: Option<usize>,
}

impl<T> RegimeCache<T> {
    pub(crate) fn new(budget: usize) -> Self {
        RegimeCache {
            budget,
            held: 0,
            clock: 0,
            #[cfg(test)]
            made: 0,
            entries: Vec::new(),
            last: None,
        }
    }

    /// The entry of `key`, made by `make` (with its size from `bytes`) if
    /// it is not held.
    pub(crate) fn get_or_insert_with(
        &mut self,
        key: usize,
        make: impl FnOnce() -> T,
        bytes: impl Fn(&T) -> usize,
    ) -> &mut T {
        self.clock += 1;
        // Instants come in time order, so mostly from the regime just used:
        // look there first.
        let index = match self.last.filter(|&i| self.entries[i].0 == key) {
            Some(index) => index,
            None => self.find_or_insert(key, make, bytes),
        };
        self.last = Some(index);
        self.entries[index].3 = self.clock;
        &mut self.entries[index].1
    }

    /// Takes the entry of `key` out, if it is held.
    pub(crate) fn take(&mut self, key: usize) -> Option<T> {
        let index = self.entries.iter().position(|entry| entry.0 == key)?;
        self.last = None;
        let (_, entry, size, _) = self.entries.swap_remove(index);
        self.held -= size;
        Some(entry)
    }

    /// How many entries the cache has built (`get_or_insert_with`'s misses
    /// and `insert`s).
    #[cfg(test)]
    pub(crate) fn made(&self) -> usize {
        self.made
    }

    /// Holds `entry` for `key` (which must not be held), evicting the least
    /// recently used past the budget.
    pub(crate) fn insert(&mut self, key: usize, entry: T, bytes: impl Fn(&T) -> usize) {
        debug_assert!(self.entries.iter().all(|held| held.0 != key), "key {key} is held already");
        self.clock += 1;
        let index = self.find_or_insert(key, || entry, bytes);
        self.entries[index].3 = self.clock;
        self.last = Some(index);
    }

    fn find_or_insert(&mut self, key: usize, make: impl FnOnce() -> T, bytes: impl Fn(&T) -> usize) -> usize {
        match self.entries.iter().position(|entry| entry.0 == key) {
            Some(index) => index,
            None => {
                let entry = make();
                #[cfg(test)]
                {
                    self.made += 1;
                }
                let size = bytes(&entry);
                while self.held + size > self.budget && !self.entries.is_empty() {
                    let oldest = (0..self.entries.len())
                        .min_by_key(|&i| self.entries[i].3)
                        .unwrap_or_else(|| unreachable!("the cache is not empty"));
                    self.held -= self.entries.swap_remove(oldest).2;
                }
                self.held += size;
                self.entries.push((key, entry, size, 0));
                self.entries.len() - 1
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_least_recently_used_goes_first_and_comes_back_rebuilt() {
        let mut cache = RegimeCache::new(3);
        let mut built = Vec::new();
        for key in [0, 1, 2, 0, 3, 0, 1] {
            let value = *cache.get_or_insert_with(
                key,
                || {
                    built.push(key);
                    key * 10
                },
                |_| 1,
            );
            assert_eq!(value, key * 10);
        }
        // 3 evicts 1 (0 was used since); 1 evicts 2.
        assert_eq!(built, [0, 1, 2, 3, 1]);
        assert!(cache.held <= 3);
        // An entry larger than the budget is still held while in use.
        let mut small = RegimeCache::new(1);
        assert_eq!(*small.get_or_insert_with(7, || 70, |_| 5), 70);
        assert_eq!(*small.get_or_insert_with(8, || 80, |_| 5), 80);
        assert_eq!(small.entries.len(), 1);
    }
}
