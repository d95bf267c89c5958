//! The complex Schur form of a small matrix, `T = U R Uᴴ` with U unitary
//! and R upper triangular: what the damped route needs of a nearly
//! defective group of roots (a few of them), whose eigenvectors are not
//! determined but whose Schur vectors are.
//!
//! Shifted QR iteration on the whole (tiny, not Hessenberg) matrix:
//! `T − σI = QR`, `T ← RQ + σI = Qᴴ T Q`, the Wilkinson shift from the
//! trailing 2 × 2 of the active part, and deflation from the bottom once the
//! active part's last row is rounding of ‖T‖. Every step is a unitary
//! similarity, so R is the Schur form of a matrix within a few roundings of
//! ‖T‖ of T (backward stable), however close the eigenvalues are.

use faer::{Mat, MatRef, c64};

/// QR steps at most per eigenvalue (quadratic convergence needs a handful;
/// an exceptional shift is taken every [`EXCEPTIONAL`] steps without a
/// deflation).
const STEPS_PER_ROOT: usize = 60;

/// Steps without a deflation before an exceptional shift.
const EXCEPTIONAL: usize = 10;

/// κ₂ of the unit eigenvectors of an upper-triangular `triangular` (each by
/// back substitution from its diagonal entry), infinite where two diagonal
/// entries coincide or the vectors are dependent to rounding. With it,
/// `‖e^{Rs}‖ ≤ κ e^{αs}` (α the largest Re of the diagonal).
pub fn triangular_eigenvector_condition(triangular: MatRef<'_, c64>) -> f64 {
    let size = triangular.nrows();
    assert_eq!(size, triangular.ncols(), "a triangular block is square");
    if size == 0 {
        return 1.0;
    }
    let mut vectors = Mat::<c64>::zeros(size, size);
    for k in 0..size {
        let root = triangular[(k, k)];
        vectors[(k, k)] = c64::new(1.0, 0.0);
        for i in (0..k).rev() {
            let sum =
                (i + 1..=k).fold(c64::new(0.0, 0.0), |sum, j| sum + triangular[(i, j)] * vectors[(j, k)]);
            vectors[(i, k)] = -sum / (triangular[(i, i)] - root);
        }
        let length = (0..=k).map(|i| vectors[(i, k)].norm_sqr()).sum::<f64>().sqrt();
        if !length.is_finite() {
            return f64::INFINITY;
        }
        (0..=k).for_each(|i| vectors[(i, k)] /= length);
    }
    match vectors.singular_values() {
        Ok(singular) => {
            let condition = singular[0] / singular[size - 1];
            if condition.is_finite() && condition < 1.0 / f64::EPSILON { condition } else { f64::INFINITY }
        }
        Err(_) => f64::INFINITY,
    }
}

/// A bound on `sup_{0 ≤ s ≤ span} ‖e^{Rs}‖₂` for an upper-triangular R
/// whose own eigenvectors have condition `eigenvector_condition`
/// ([`triangular_eigenvector_condition`]): the smaller of Van Loan's
/// `e^{αs} Σ_{k<p} (‖N‖s)^k/k!` (α the largest Re of R's diagonal, N its
/// strictly upper part, each term bounded at its own maximum on the span)
/// and `κ(V_R) e^{αs}`; infinite for an unbounded span unless α < 0. Van
/// Loan's is the one for a defective block (the hump 1 + ν/(e|α|) of a
/// 2 × 2 one); it grows as (‖N‖s)^{p−1}/(p−1)!, which for 24 distinct
/// lightly damped roots 3·10⁻³ apart is 6·10¹⁸ where κ(V_R) is 10³.
pub fn triangular_growth(triangular: MatRef<'_, c64>, eigenvector_condition: f64, span: f64) -> f64 {
    let p = triangular.nrows();
    let alpha = (0..p).map(|i| triangular[(i, i)].re).fold(f64::NEG_INFINITY, f64::max);
    let nilpotent = (0..p)
        .flat_map(|i| (i + 1..p).map(move |j| (i, j)))
        .map(|(i, j)| triangular[(i, j)].norm_sqr())
        .sum::<f64>()
        .sqrt();
    let mut factorial = 1.0;
    let van_loan: f64 = (0..p)
        .map(|k| {
            if k > 0 {
                factorial *= k as f64;
            }
            // e^{αs} s^k peaks at s = k/|α| when α < 0.
            let at = if alpha < 0.0 { span.min(k as f64 / -alpha) } else { span };
            if !at.is_finite() {
                return f64::INFINITY;
            }
            (alpha * at).exp() * (nilpotent * at).powi(k as i32) / factorial
        })
        .sum();
    let diagonalised =
        if alpha <= 0.0 { eigenvector_condition } else { eigenvector_condition * (alpha * span).exp() };
    van_loan.min(diagonalised)
}

/// `(U, R)` with `T = U R Uᴴ`, or `None` if the iteration did not converge.
///
/// # Panics
/// If T is not square.
pub(crate) fn small_schur(matrix: &Mat<c64>) -> Option<(Mat<c64>, Mat<c64>)> {
    let size = matrix.nrows();
    assert_eq!(size, matrix.ncols(), "a square matrix");
    let zero = c64::new(0.0, 0.0);
    let mut schur = matrix.clone();
    let mut unitary = Mat::from_fn(size, size, |i, j| if i == j { c64::new(1.0, 0.0) } else { zero });
    let scale = matrix.norm_l2().max(f64::MIN_POSITIVE);
    let mut active = size;
    let mut since_deflation = 0;
    for step in 0..STEPS_PER_ROOT * size.max(1) {
        if active <= 1 {
            break;
        }
        let last = active - 1;
        let below = (0..last).map(|j| schur[(last, j)].norm_sqr()).sum::<f64>().sqrt();
        if below <= f64::EPSILON * scale {
            (0..last).for_each(|j| schur[(last, j)] = zero);
            active -= 1;
            since_deflation = 0;
            continue;
        }
        since_deflation += 1;
        let shift = if since_deflation % EXCEPTIONAL == 0 {
            // A shift off the eigenvalues' symmetry breaks a cycle.
            schur[(last, last)] + c64::new(0.75 * below, 0.4375 * below) * (1.0 + step as f64 * 1e-3)
        } else {
            wilkinson_shift(&schur, last)
        };
        let shifted = Mat::from_fn(active, active, |i, j| schur[(i, j)] - if i == j { shift } else { zero });
        let qr = shifted.qr();
        let q = qr.compute_Q();
        // The active block becomes Qᴴ T Q; the columns to its right (the
        // deflated part's coupling) Qᴴ times them; U's active columns U Q.
        let active_block = Mat::from_fn(active, active, |i, j| schur[(i, j)]);
        let rotated = q.adjoint() * &active_block * &q;
        let right = Mat::from_fn(active, size - active, |i, j| schur[(i, active + j)]);
        let right = q.adjoint() * &right;
        for i in 0..active {
            for j in 0..active {
                schur[(i, j)] = rotated[(i, j)];
            }
            for j in active..size {
                schur[(i, j)] = right[(i, j - active)];
            }
        }
        let columns = Mat::from_fn(size, active, |i, j| unitary[(i, j)]);
        let columns = &columns * &q;
        for i in 0..size {
            for j in 0..active {
                unitary[(i, j)] = columns[(i, j)];
            }
        }
    }
    if active > 1 {
        return None;
    }
    for i in 0..size {
        for j in 0..i {
            schur[(i, j)] = zero;
        }
    }
    Some((unitary, schur))
}

/// The eigenvalue of the trailing 2 × 2 of the active part `0..=last`
/// closer to its last diagonal entry.
fn wilkinson_shift(schur: &Mat<c64>, last: usize) -> c64 {
    let (a, b, c, d) =
        (schur[(last - 1, last - 1)], schur[(last - 1, last)], schur[(last, last - 1)], schur[(last, last)]);
    let half = (a - d) * 0.5;
    let root = (half * half + b * c).sqrt();
    // d − bc/(half ± root), the sign that avoids cancellation.
    let denominator = if (half + root).norm() >= (half - root).norm() { half + root } else { half - root };
    if denominator.norm() == 0.0 { d } else { d - b * c / denominator }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn upper(entries: [[f64; 2]; 2]) -> Mat<c64> {
        Mat::from_fn(2, 2, |i, j| if j < i { c64::new(0.0, 0.0) } else { c64::new(entries[i][j], 0.0) })
    }

    /// R = [[a, ν], [0, b]] has the unit eigenvectors (1, 0) and
    /// (x, 1)/√(1 + x²), x = ν/(b − a); two unit columns with |cos| = c
    /// have singular values √(1 ± c), so κ = √((1 + c)/(1 − c)).
    #[test]
    fn a_two_by_two_block_has_its_eigenvectors_condition_written_out() {
        let (a, b, nu) = (-1.0, -2.0, 3.0);
        let x: f64 = nu / (b - a);
        let cosine = x.abs() / (1.0 + x * x).sqrt();
        let expected = ((1.0 + cosine) / (1.0 - cosine)).sqrt();
        let condition = triangular_eigenvector_condition(upper([[a, nu], [0.0, b]]).as_ref());
        assert!((condition - expected).abs() <= 1e-14 * expected, "{condition} against {expected}");
        // Its growth is the smaller bound: κ (α < 0, so e^{αs} ≤ 1) beside
        // Van Loan's 1 + ν/(e|α|) = 1 + 3/e.
        let growth = triangular_growth(upper([[a, nu], [0.0, b]]).as_ref(), condition, f64::INFINITY);
        assert_eq!(growth, expected.min(1.0 + nu / std::f64::consts::E));
    }

    #[test]
    fn a_defective_block_has_no_eigenvector_condition_and_van_loans_growth() {
        let jordan = upper([[-1.0, 3.0], [0.0, -1.0]]);
        let condition = triangular_eigenvector_condition(jordan.as_ref());
        assert_eq!(condition, f64::INFINITY);
        // sup_s e^{−s}(1 + 3s) is at s = 2/3: e^{−2/3}·3; Van Loan bounds
        // each term at its own peak, 1 + 3/e.
        let growth = triangular_growth(jordan.as_ref(), condition, f64::INFINITY);
        assert_eq!(growth, 1.0 + 3.0 / std::f64::consts::E);
        assert!(growth >= 3.0 * (-2.0f64 / 3.0).exp());
        // A diagonal block is its own eigenvector basis: growth 1.
        let diagonal = upper([[-1.0, 0.0], [0.0, -2.0]]);
        let condition = triangular_eigenvector_condition(diagonal.as_ref());
        assert!((condition - 1.0).abs() <= 4.0 * f64::EPSILON);
        assert!((triangular_growth(diagonal.as_ref(), condition, 10.0) - 1.0).abs() <= 4.0 * f64::EPSILON);
    }

    fn residual(matrix: &Mat<c64>, unitary: &Mat<c64>, schur: &Mat<c64>) -> (f64, f64) {
        let n = matrix.nrows();
        let back = unitary * schur * unitary.adjoint();
        let identity =
            Mat::from_fn(n, n, |i, j| if i == j { c64::new(1.0, 0.0) } else { c64::new(0.0, 0.0) });
        ((&back - matrix).norm_l2() / matrix.norm_l2(), (unitary.adjoint() * unitary - identity).norm_l2())
    }

    /// A Jordan block hidden by a unitary similarity, a pair of equal
    /// roots with one vector, a well-separated triple and a defective
    /// real 3-block: each Schur form reproduces its matrix to a few
    /// roundings, U is unitary to rounding, and R is upper triangular with
    /// the eigenvalues on its diagonal (within what a defective root's
    /// perturbation allows: ε^{1/p}).
    #[test]
    fn schur_forms_reproduce_their_matrices() {
        let c = |re: f64, im: f64| c64::new(re, im);
        // A unitary from the QR of a fixed complex matrix.
        let rotation = |n: usize| {
            Mat::from_fn(n, n, |i, j| c(((i * 7 + j * 3) as f64).sin(), ((i + 2 * j) as f64).cos()))
                .qr()
                .compute_Q()
        };
        let cases: Vec<(Mat<c64>, Vec<c64>, f64)> = vec![
            // −3 + 2i twice, one eigenvector.
            (
                Mat::from_fn(2, 2, |i, j| match (i, j) {
                    (0, 0) | (1, 1) => c(-3.0, 2.0),
                    (0, 1) => c(5.0, 0.0),
                    _ => c(0.0, 0.0),
                }),
                vec![c(-3.0, 2.0); 2],
                1e-7,
            ),
            // Distinct, well separated.
            (
                Mat::from_fn(3, 3, |i, j| {
                    if i == j {
                        c(-(i as f64) - 1.0, i as f64)
                    } else if j > i {
                        c(0.5, 0.25)
                    } else {
                        c(0.0, 0.0)
                    }
                }),
                vec![c(-1.0, 0.0), c(-2.0, 1.0), c(-3.0, 2.0)],
                1e-13,
            ),
            // −40 three times in one real Jordan chain.
            (
                Mat::from_fn(3, 3, |i, j| {
                    if i == j {
                        c(-40.0, 0.0)
                    } else if j == i + 1 {
                        c(80.0, 0.0)
                    } else {
                        c(0.0, 0.0)
                    }
                }),
                vec![c(-40.0, 0.0); 3],
                1e-3,
            ),
        ];
        for (triangular, roots, root_tolerance) in cases {
            let n = triangular.nrows();
            let q = rotation(n);
            let matrix = &q * &triangular * q.adjoint();
            let (unitary, schur) = small_schur(&matrix).expect("converges");
            let (back, orthogonality) = residual(&matrix, &unitary, &schur);
            assert!(back <= 64.0 * f64::EPSILON, "‖URUᴴ − T‖ = {back:e}");
            assert!(orthogonality <= 64.0 * f64::EPSILON, "‖UᴴU − I‖ = {orthogonality:e}");
            for i in 0..n {
                for j in 0..i {
                    assert_eq!(schur[(i, j)], c(0.0, 0.0));
                }
            }
            let mut found: Vec<c64> = (0..n).map(|i| schur[(i, i)]).collect();
            for root in roots {
                let (index, distance) = found
                    .iter()
                    .enumerate()
                    .map(|(i, z)| (i, (z - root).norm()))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("a root");
                assert!(distance <= root_tolerance * root.norm(), "{root} found as {}", found[index]);
                found.remove(index);
            }
        }
    }
}
