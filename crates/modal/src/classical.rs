//! Classical damping: a damping matrix that the undamped mode shapes
//! diagonalise (`Φᵀ B Φ` diagonal: proportional damping `B = βK`, Rayleigh
//! damping `B = αM + βK`, modal damping). Each mode then obeys its own
//! `η'' + cᵢ η' + ωᵢ² η = …`, whose roots and state-space eigenvectors are
//! written out in closed form: no eigen solver, no clustering of close
//! roots, however close the roots of different modes come (the slow roots
//! of `B = K` all crowd near −1), and however many modes share a frequency.

use faer::{Mat, MatRef, c64};

use crate::damped::{SET_CONDITION, StateBlock, StateEigen};
use crate::schur::small_schur;

/// The diagonal of a modal damping matrix `C = Φᵀ B Φ` (mass-normalised
/// shapes), when every off-diagonal entry is rounding: at most
/// `64·m·ε·max|Cᵢᵢ|` for m modes. Each entry of C is a sum of m² products
/// whose terms are bounded by the largest modal damping, so a classically
/// damped model's off-diagonal entries come out at a few m·ε of it;
/// dropping them changes the roots by no more than that rounding already
/// does. `None`: the damping couples the modes.
pub fn classical_modal_damping(modal_damping: MatRef<'_, f64>) -> Option<Vec<f64>> {
    let m = modal_damping.nrows();
    assert_eq!(m, modal_damping.ncols(), "a square modal damping matrix");
    let diagonal: Vec<f64> = (0..m).map(|i| modal_damping[(i, i)]).collect();
    let largest = diagonal.iter().fold(0.0f64, |most, c| most.max(c.abs()));
    let tolerance = 64.0 * m as f64 * f64::EPSILON * largest;
    let coupled = (0..m).any(|i| {
        (0..m).any(|j| i != j && (modal_damping[(i, j)].is_nan() || modal_damping[(i, j)].abs() > tolerance))
    });
    (!coupled && diagonal.iter().all(|c| c.is_finite())).then_some(diagonal)
}

/// The roots of `λ² + c λ + ω² = 0`, without cancellation: a complex pair
/// (the one with Im λ > 0, and `true`) or two real roots (`false`), the
/// larger in magnitude first and the other as `ω²/λ₁` (their product),
/// so a slow root of a heavily damped mode keeps its digits.
pub fn modal_roots(omega: f64, damping: f64) -> (c64, c64, bool) {
    let half = damping / 2.0;
    // c² − 4ω² = 4 (c/2 − ω)(c/2 + ω), without the cancellation of the squares.
    let quarter_discriminant = (half - omega) * (half + omega);
    if quarter_discriminant < 0.0 {
        let lambda = c64::new(-half, (-quarter_discriminant).sqrt());
        (lambda, lambda.conj(), true)
    } else {
        let fast = -(half + quarter_discriminant.sqrt());
        let slow = if fast != 0.0 { omega * omega / fast } else { 0.0 };
        (c64::new(fast, 0.0), c64::new(slow, 0.0), false)
    }
}

/// The eigen decomposition of the first-order form of uncoupled modes,
/// `s = (η, η'/ω_ref)`, `A = [[0, ω_ref I], [−Ω²/ω_ref, −diag(c)]]`, as
/// the checked eigen solver (`state_eigen`) gives it for any A: mode i's eigenvectors are
/// `(ω_ref, λ)` at rows i and m + i, unit length; a pair is kept once
/// (weight 2, its partner the exact conjugate), each real root with weight 1.
/// A critically damped mode has one eigenvector for its double root, and a
/// nearly critical one two nearly parallel ones: where the two columns'
/// condition (in the mode's own scale) passes 10³, the mode is kept as a
/// 2 × 2 block of its Schur form instead ([`StateEigen::blocks`]).
pub fn classical_state_eigen(omega: &[f64], damping: &[f64], reference: f64) -> StateEigen {
    let m = omega.len();
    assert_eq!(m, damping.len(), "one damping per mode");
    let column = |mode: usize, lambda: c64| {
        let mut column = vec![c64::new(0.0, 0.0); 2 * m];
        let length = (reference * reference + lambda.norm_sqr()).sqrt();
        column[mode] = c64::new(reference / length, 0.0);
        column[m + mode] = lambda / length;
        column
    };
    let mut kept = Vec::with_capacity(2 * m);
    let mut columns = Vec::with_capacity(2 * m);
    let mut kept_columns = Vec::with_capacity(2 * m);
    let mut blocks = Vec::new();
    for mode in 0..m {
        let (first, second, pair) = modal_roots(omega[mode], damping[mode]);
        // κ₂ of the mode's two eigenvectors in its own scale, (ω, λ) (the
        // shared ω_ref would make a soft mode's pair look parallel: a 1.6
        // rad/s mode under ω_ref = 2800): unit columns a, b have
        // κ₂ = √((1 + |aᴴb|)/(1 − |aᴴb|)).
        let own = |lambda: c64| {
            let length = (omega[mode] * omega[mode] + lambda.norm_sqr()).sqrt();
            [c64::new(omega[mode] / length, 0.0), lambda / length]
        };
        let (a, b) = (own(first), own(second));
        let overlap = (a[0].conj() * b[0] + a[1].conj() * b[1]).norm();
        let condition = ((1.0 + overlap) / (1.0 - overlap)).sqrt();
        if condition.is_nan() || condition > SET_CONDITION {
            // Critical damping, or within about a part in 10⁶ of it: the
            // two roots' vectors are (nearly) one, and an expansion on them
            // would lose κ²ε (10⁻⁹ of the peak at ζ = 1 − 4·10⁻⁸, κ ≈ 7000). The mode's 2 × 2 state block
            // in its Schur form instead (`StateBlock`).
            let state = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 0) => c64::new(0.0, 0.0),
                (0, 1) => c64::new(reference, 0.0),
                (1, 0) => c64::new(-omega[mode] * omega[mode] / reference, 0.0),
                _ => c64::new(-damping[mode], 0.0),
            });
            let (unitary, triangular) = small_schur(&state).expect("a 2 × 2 Schur form converges");
            let residual = (&state * &unitary - &unitary * &triangular).norm_l2();
            blocks.push(StateBlock::new(kept.len(), triangular.clone(), residual));
            for j in 0..2 {
                let mut vector = vec![c64::new(0.0, 0.0); 2 * m];
                vector[mode] = unitary[(0, j)];
                vector[m + mode] = unitary[(1, j)];
                kept_columns.push(columns.len());
                kept.push((triangular[(j, j)], 1.0));
                columns.push(vector);
            }
            continue;
        }
        kept_columns.push(columns.len());
        columns.push(column(mode, first));
        if pair {
            kept.push((first, 2.0));
            columns.push(column(mode, second));
        } else {
            kept.push((first, 1.0));
            kept_columns.push(columns.len());
            kept.push((second, 1.0));
            columns.push(column(mode, second));
        }
    }
    // Each mode's roots in closed form: none merged, none from a group.
    let (merged, clustered) = (vec![false; kept.len()], vec![false; kept.len()]);
    StateEigen {
        kept,
        columns,
        kept_columns,
        merged_spread: 0.0,
        merged,
        clustered,
        errors: Vec::new(),
        blocks,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each root satisfies its quadratic to rounding of its terms, the pair
    /// and the real roots alike, and the roots' sum and product are −c and
    /// ω² (Vieta), including a slow root 10⁹ times smaller than the fast.
    #[test]
    fn modal_roots_solve_their_quadratic_to_rounding() {
        for (omega, damping) in [(10.0, 1.0), (10.0, 19.9), (10.0, 20.1), (2.0, 1e5), (3.0, 3e9), (1.0, 0.0)]
        {
            let (first, second, pair) = modal_roots(omega, damping);
            assert_eq!(pair, damping < 2.0 * omega, "ω {omega}, c {damping}");
            for lambda in [first, second] {
                let value = lambda * lambda + lambda * damping + omega * omega;
                let scale = lambda.norm_sqr() + damping * lambda.norm() + omega * omega;
                assert!(value.norm() <= 4.0 * f64::EPSILON * scale, "ω {omega}, c {damping}: {lambda}");
            }
            let product = first * second;
            assert!((product.re - omega * omega).abs() <= 4.0 * f64::EPSILON * omega * omega);
            let sum = first + second;
            assert!((sum.re + damping).abs() <= 4.0 * f64::EPSILON * damping.max(omega));
        }
        // c = 3·10⁹, ω = 3: the slow root is −ω²/c (1 + ω²/c² + …) = −3·10⁻⁹.
        let (_, slow, _) = modal_roots(3.0, 3e9);
        assert!((slow.re + 3e-9).abs() <= 1e-24, "{slow}");
    }

    /// A(v) = λ v for every column, the matrix written out; the critically
    /// damped mode (ω = 5, c = 10) is one 2 × 2 block whose columns are
    /// its Schur vectors, `A Q = Q R`.
    #[test]
    fn the_columns_are_eigenvectors_of_the_modal_state_matrix() {
        let (omega, damping, reference) = ([2.0, 2.0, 5.0, 7.0], [0.4, 9.0, 10.0, 1e-7], 4.0);
        let eigen = classical_state_eigen(&omega, &damping, reference);
        assert_eq!(eigen.columns.len(), 8);
        let m = omega.len();
        let apply = |v: &[c64]| -> Vec<c64> {
            (0..2 * m)
                .map(|i| {
                    if i < m {
                        v[m + i] * reference
                    } else {
                        v[i - m] * (-omega[i - m] * omega[i - m] / reference) - v[i] * damping[i - m]
                    }
                })
                .collect()
        };
        assert_eq!(eigen.blocks.len(), 1, "the critically damped mode");
        let block = &eigen.blocks[0];
        assert_eq!(block.len(), 2);
        for j in 0..2 {
            let image = apply(&eigen.columns[eigen.kept_columns[block.first + j]]);
            for (i, value) in image.iter().enumerate() {
                let expected = (0..2).fold(c64::new(0.0, 0.0), |sum, l| {
                    sum + eigen.columns[eigen.kept_columns[block.first + l]][i] * block.triangular[(l, j)]
                });
                assert!(
                    (value - expected).norm() <= 1e-13,
                    "Schur column {j}, row {i}: {value} vs {expected}"
                );
            }
            assert!((block.triangular[(j, j)] + 5.0).norm() <= 1e-7, "the double root −5");
        }
        for (slot, (&(lambda, weight), &index)) in eigen.kept.iter().zip(&eigen.kept_columns).enumerate() {
            if eigen.block_of(slot).is_some() {
                continue;
            }
            let mut pairs = vec![(lambda, index)];
            if weight == 2.0 {
                pairs.push((lambda.conj(), index + 1));
            }
            for (lambda, index) in pairs {
                let v = &eigen.columns[index];
                let residual: f64 =
                    apply(v).iter().zip(v).map(|(av, v)| (av - v * lambda).norm_sqr()).sum::<f64>().sqrt();
                assert!(residual <= 1e-14 * (1.0 + lambda.norm()) * 10.0, "λ {lambda}: {residual}");
            }
        }
    }

    #[test]
    fn coupling_beyond_rounding_is_not_classical() {
        let diagonal = faer::Mat::from_fn(3, 3, |i, j| if i == j { [1.0, 5.0, 9.0][i] } else { 0.0 });
        assert_eq!(classical_modal_damping(diagonal.as_ref()), Some(vec![1.0, 5.0, 9.0]));
        let mut rounded = diagonal.clone();
        rounded[(0, 2)] = 1e-15;
        rounded[(2, 0)] = 1e-15;
        assert!(classical_modal_damping(rounded.as_ref()).is_some(), "rounding of 9 is dropped");
        rounded[(0, 2)] = 1e-12;
        assert!(classical_modal_damping(rounded.as_ref()).is_none(), "a coupling of 1e-12 is kept");
    }
}
