//! Matching modes by shape: one greedy rule for `modes` (undamped against
//! damped modes) and for sweeps (each step's modes against the last).

/// For each of `left` items the `right` item matched to it (`usize::MAX`
/// where there are fewer right items), greedily from the highest `score`
/// (a MAC), ties to the lower indices, each right item used once.
pub fn greedy_match(left: usize, right: usize, score: impl Fn(usize, usize) -> f64) -> Vec<usize> {
    let mut candidates: Vec<(f64, usize, usize)> =
        (0..left).flat_map(|l| (0..right).map(move |r| (l, r))).map(|(l, r)| (score(l, r), l, r)).collect();
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut matched = vec![usize::MAX; left];
    let mut taken = vec![false; right];
    for (_, l, r) in candidates {
        if matched[l] == usize::MAX && !taken[r] {
            matched[l] = r;
            taken[r] = true;
        }
    }
    matched
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The best pair first, then the best of what is left, not each row's
    /// own best: row 1's best (column 0) goes to row 0, whose score there
    /// is higher.
    #[test]
    fn matches_greedily_from_the_best_pair() {
        let scores = [[0.9, 0.5, 0.1], [0.8, 0.7, 0.2], [0.1, 0.2, 0.3]];
        assert_eq!(greedy_match(3, 3, |l, r| scores[l][r]), vec![0, 1, 2]);
        let ties = greedy_match(2, 2, |_, _| 1.0);
        assert_eq!(ties, vec![0, 1], "ties go to the lower indices");
        assert_eq!(greedy_match(2, 1, |l, _| l as f64), vec![usize::MAX, 0]);
    }
}
