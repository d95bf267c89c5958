//! The frequency polynomial of the source, `det(M λ + K)` with λ = p²
//! (docs/theory.md, "The frequency polynomial"), by two independent routes, and its roots.

use faer::Mat;
use faer::c64;
use railmodal_assembly::System;

use crate::error::ModalError;
use crate::undamped::{Modes, mass_factor, reduced_stiffness};

/// The frequency polynomial and how well its roots reproduce the
/// eigenvalues. All coefficient vectors are lowest power first.
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyPolynomial {
    /// `det(M λ + K) / det M = Π (λ + ωᵢ²)` from the matrices, without an
    /// eigen solve: `A = L⁻¹ K L⁻ᵀ` (M = L Lᵀ) is reduced to a symmetric
    /// tridiagonal T by Householder reflections (an orthogonal similarity,
    /// backward stable), and `det(λ I + T)` follows from the three-term
    /// recurrence of its leading minors. The last coefficient is 1.
    ///
    /// Berkowitz's division-free algorithm
    /// ([`railmodal_assembly::characteristic_polynomial`]) gives the same
    /// polynomial (a test cross-checks the two), but in floating point
    /// it loses up to `Π λ_max/λᵢ` in relative accuracy on the low
    /// coefficients; the tridiagonal route loses only what the problem's
    /// conditioning costs.
    pub monic: Vec<f64>,
    /// The same from the eigenvalues: coefficient k is the elementary
    /// symmetric function of degree n − k of the ωᵢ² (Vieta).
    pub monic_from_eigenvalues: Vec<f64>,
    /// The source's normalisation `det((E+S) λ + D K)`, D = diag(1/M_ii):
    /// `monic · det(E+S)`.
    pub normalised: Vec<f64>,
    /// `det(E+S)`: the product over bodies of `1 − s12 s21`, the source's C_A.
    pub normalised_mass_determinant: f64,
    /// `det M`.
    pub mass_determinant: f64,
    /// Relative difference of each coefficient between the two routes.
    pub route_differences: Vec<f64>,
    /// The roots λᵢ of `monic` found by the Aberth–Ehrlich iteration,
    /// ordered as the eigenvalues (−λ ascending).
    pub roots: Vec<c64>,
    /// `√(−Re λᵢ)`, rad/s: the natural frequencies the polynomial gives.
    pub roots_omega: Vec<f64>,
    /// `|λᵢ + ωᵢ²| / ωᵢ²` for each root against the eigen solver's ωᵢ².
    pub root_errors: Vec<f64>,
    /// The relative condition number of each root λᵢ = −ωᵢ² as a function
    /// of the coefficients, `Σ_k |c_k| |λᵢ|^k / (|λᵢ| |p'(λᵢ)|)`, with p' from
    /// the eigenvalues: a relative change δ in the coefficients moves the
    /// root by about κ·δ (relative), as long as κ·δ ≪ 1. Infinite for a
    /// repeated root.
    pub root_conditions: Vec<f64>,
    /// Aberth–Ehrlich iterations used.
    pub iterations: usize,
}

impl FrequencyPolynomial {
    /// The worst relative root error.
    pub fn worst_root_error(&self) -> f64 {
        self.root_errors.iter().copied().fold(0.0, f64::max)
    }

    /// The worst relative coefficient difference between the routes.
    pub fn worst_route_difference(&self) -> f64 {
        self.route_differences.iter().copied().fold(0.0, f64::max)
    }
}

/// The elementary symmetric functions e₀ = 1, e₁ = Σ xᵢ, e₂ = Σ xᵢxⱼ, …
pub fn elementary_symmetric(values: &[f64]) -> Vec<f64> {
    let mut e = vec![0.0; values.len() + 1];
    e[0] = 1.0;
    for (count, &x) in values.iter().enumerate() {
        for k in (1..=count + 1).rev() {
            e[k] += x * e[k - 1];
        }
    }
    e
}

/// The frequency polynomial of `system`, checked against `modes`.
pub fn frequency_polynomial(system: &System, modes: &Modes) -> Result<FrequencyPolynomial, ModalError> {
    let n = system.len();
    let factor = mass_factor(system)?;
    let reduced = reduced_stiffness(&factor, &system.stiffness);
    let monic = tridiagonal_polynomial(&reduced);
    let e = elementary_symmetric(&modes.omega_squared);
    let monic_from_eigenvalues: Vec<f64> = (0..=n).map(|k| e[n - k]).collect();
    let route_differences = monic
        .iter()
        .zip(&monic_from_eigenvalues)
        .map(|(a, b)| if *b == 0.0 { a.abs() } else { ((a - b) / b).abs() })
        .collect();

    let mass_determinant: f64 = (0..n).map(|i| factor[(i, i)] * factor[(i, i)]).product();
    let diagonal: f64 = (0..n).map(|i| system.mass[(i, i)]).product();
    let normalised_mass_determinant = mass_determinant / diagonal;
    let normalised = monic.iter().map(|c| c * normalised_mass_determinant).collect();

    let (mut roots, iterations) = aberth_roots(&monic)?;
    roots.sort_by(|a, b| (-a.re).total_cmp(&(-b.re)));
    let roots_omega: Vec<f64> = roots.iter().map(|r| (-r.re).max(0.0).sqrt()).collect();
    let root_errors = roots
        .iter()
        .zip(&modes.omega_squared)
        .map(|(root, &w2)| {
            let scale = if w2.abs() > 0.0 { w2.abs() } else { 1.0 };
            (*root + w2).norm() / scale
        })
        .collect();
    let root_conditions = root_conditions(&monic, &modes.omega_squared);
    Ok(FrequencyPolynomial {
        root_conditions,
        monic,
        monic_from_eigenvalues,
        normalised,
        normalised_mass_determinant,
        mass_determinant,
        route_differences,
        roots,
        roots_omega,
        root_errors,
        iterations,
    })
}

/// The relative condition numbers of the roots −ωᵢ² of `monic`.
fn root_conditions(monic: &[f64], omega_squared: &[f64]) -> Vec<f64> {
    omega_squared
        .iter()
        .enumerate()
        .map(|(i, &w2)| {
            let root = -w2;
            let size: f64 = monic.iter().enumerate().map(|(k, c)| c.abs() * root.abs().powi(k as i32)).sum();
            let derivative: f64 = omega_squared
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, &other)| other - w2)
                .product();
            if derivative == 0.0 || root == 0.0 {
                f64::INFINITY
            } else {
                size / (root.abs() * derivative.abs())
            }
        })
        .collect()
}

/// `det(λ I + A)` for a symmetric A, lowest power first: Householder
/// tridiagonalisation, then `p_k = (λ + a_k) p_{k−1} − b_k² p_{k−2}` on the
/// diagonal a and the off-diagonal b.
fn tridiagonal_polynomial(symmetric: &Mat<f64>) -> Vec<f64> {
    let n = symmetric.nrows();
    let mut a: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| symmetric[(i, j)]).collect()).collect();
    for k in 0..n.saturating_sub(2) {
        // Reflect a[k+1.., k] onto a multiple of e₁.
        let x: Vec<f64> = (k + 1..n).map(|i| a[i][k]).collect();
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = if x[0] > 0.0 { -norm } else { norm };
        let mut v = x;
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|t| t * t).sum();
        if vv == 0.0 {
            continue;
        }
        // A ← H A H on rows and columns k+1.., H = I − 2 v vᵀ / vᵀv.
        let m = n - k - 1;
        let idx = |i: usize| k + 1 + i;
        // p = A v, w = p − (vᵀp / vᵀv) v, A ← A − (2/vᵀv)(v wᵀ + w vᵀ).
        let mut p = vec![0.0; n];
        for (row, value) in p.iter_mut().enumerate() {
            *value = (0..m).map(|j| a[row][idx(j)] * v[j]).sum();
        }
        let vp: f64 = (0..m).map(|i| v[i] * p[idx(i)]).sum();
        let scale = 2.0 / vv;
        // Column k and row k: only the reflected vector changes.
        for i in 0..m {
            let value = if i == 0 { alpha } else { 0.0 };
            a[idx(i)][k] = value;
            a[k][idx(i)] = value;
        }
        let w: Vec<f64> = (0..m).map(|i| p[idx(i)] - 0.5 * scale * vp * v[i]).collect();
        for i in 0..m {
            for j in 0..m {
                a[idx(i)][idx(j)] -= scale * (v[i] * w[j] + w[i] * v[j]);
            }
        }
    }
    // The recurrence subtracts nearly equal coefficients (the monomial
    // basis is badly conditioned for it, and the loss grows with n), so it
    // runs in double-double arithmetic: the tridiagonal entries are exact
    // inputs to it, and the result is as good as the reduction's backward
    // error allows.
    let mut previous = vec![DoubleDouble::from(1.0)];
    if n == 0 {
        return vec![1.0];
    }
    let mut current = vec![DoubleDouble::from(a[0][0]), DoubleDouble::from(1.0)];
    for k in 1..n {
        let b2 = DoubleDouble::product(a[k][k - 1], a[k][k - 1]);
        let diagonal = DoubleDouble::from(a[k][k]);
        let mut next = vec![DoubleDouble::from(0.0); k + 2];
        for (power, &c) in current.iter().enumerate() {
            next[power] = next[power] + diagonal * c;
            next[power + 1] = next[power + 1] + c;
        }
        for (power, &c) in previous.iter().enumerate() {
            next[power] = next[power] - b2 * c;
        }
        previous = current;
        current = next;
    }
    current.into_iter().map(|c| c.hi).collect()
}

/// An unevaluated sum hi + lo with |lo| ≤ ulp(hi)/2: about 106 bits of
/// precision from f64 operations (Dekker; Hida, Li & Bailey's QD library).
#[derive(Clone, Copy, Debug)]
struct DoubleDouble {
    hi: f64,
    lo: f64,
}

impl DoubleDouble {
    fn from(value: f64) -> Self {
        DoubleDouble { hi: value, lo: 0.0 }
    }

    /// a·b exactly, as a double-double (with a fused multiply-add).
    fn product(a: f64, b: f64) -> Self {
        let hi = a * b;
        DoubleDouble { hi, lo: a.mul_add(b, -hi) }
    }

    /// s + e = a + b exactly.
    fn two_sum(a: f64, b: f64) -> Self {
        let s = a + b;
        let v = s - a;
        DoubleDouble { hi: s, lo: (a - (s - v)) + (b - v) }
    }

    fn normalised(hi: f64, lo: f64) -> Self {
        let s = hi + lo;
        DoubleDouble { hi: s, lo: lo - (s - hi) }
    }
}

impl std::ops::Add for DoubleDouble {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        let s = DoubleDouble::two_sum(self.hi, other.hi);
        let t = DoubleDouble::two_sum(self.lo, other.lo);
        let high = DoubleDouble::normalised(s.hi, s.lo + t.hi);
        DoubleDouble::normalised(high.hi, high.lo + t.lo)
    }
}

impl std::ops::Neg for DoubleDouble {
    type Output = Self;
    fn neg(self) -> Self {
        DoubleDouble { hi: -self.hi, lo: -self.lo }
    }
}

impl std::ops::Sub for DoubleDouble {
    type Output = Self;
    fn sub(self, other: Self) -> Self {
        self + (-other)
    }
}

impl std::ops::Mul for DoubleDouble {
    type Output = Self;
    fn mul(self, other: Self) -> Self {
        let p = DoubleDouble::product(self.hi, other.hi);
        DoubleDouble::normalised(p.hi, p.lo + (self.hi * other.lo + self.lo * other.hi))
    }
}

/// The roots of a monic polynomial (coefficients lowest power first) by the
/// Aberth–Ehrlich simultaneous iteration, on λ scaled by the largest
/// `|c_k|^{1/(n−k)}` so that every root lies within |μ| ≤ 2 (Fujiwara's
/// bound) and the coefficients are O(1) where it matters.
pub fn aberth_roots(monic: &[f64]) -> Result<(Vec<c64>, usize), ModalError> {
    let n = monic.len() - 1;
    if n == 0 {
        return Ok((Vec::new(), 0));
    }
    let scale = (0..n)
        .map(|k| monic[k].abs().powf(1.0 / (n - k) as f64))
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let scaled: Vec<f64> = (0..=n).map(|k| monic[k] / scale.powi((n - k) as i32)).collect();
    // p(z), p'(z), and a bound on the rounding error of p(z) by Horner's
    // rule (Higham, Accuracy and Stability, §5.1): below it, |p(z)| is noise
    // and z is a root as far as the coefficients can tell. A repeated root
    // is only found to about √ε this way, and the relative step would never
    // settle below ε.
    let evaluate = |z: c64| {
        let mut value = c64::new(scaled[n], 0.0);
        let mut derivative = c64::new(0.0, 0.0);
        let mut magnitude = scaled[n].abs();
        for k in (0..n).rev() {
            derivative = derivative * z + value;
            value = value * z + scaled[k];
            magnitude = magnitude * z.norm() + scaled[k].abs();
        }
        (value, derivative, 4.0 * (n as f64 + 1.0) * f64::EPSILON * magnitude)
    };
    // Start on a circle of the roots' geometric-mean radius, off the real
    // axis (the roots are real: a symmetric start would stall).
    let radius = (scaled[0].abs()).powf(1.0 / n as f64).clamp(1e-3, 2.0);
    let mut z: Vec<c64> =
        (0..n).map(|k| c64::from_polar(radius, std::f64::consts::TAU * k as f64 / n as f64 + 0.4)).collect();
    let mut converged = vec![false; n];
    let mut step = f64::INFINITY;
    for iteration in 1..=1000 {
        step = 0.0;
        for k in 0..n {
            if converged[k] {
                continue;
            }
            let (value, derivative, noise) = evaluate(z[k]);
            if value.norm() <= noise {
                converged[k] = true;
                continue;
            }
            let ratio = value / derivative;
            let repulsion: c64 = (0..n).filter(|&j| j != k).map(|j| c64::new(1.0, 0.0) / (z[k] - z[j])).sum();
            let correction = ratio / (c64::new(1.0, 0.0) - ratio * repulsion);
            z[k] -= correction;
            let relative = correction.norm() / z[k].norm().max(f64::MIN_POSITIVE);
            step = step.max(relative);
            if relative <= 4.0 * f64::EPSILON {
                converged[k] = true;
            }
        }
        if converged.iter().all(|&c| c) {
            return Ok((z.into_iter().map(|r| r * scale).collect(), iteration));
        }
    }
    Err(ModalError::RootsDidNotConverge { iterations: 1000, step })
}

#[cfg(test)]
mod tests {
    use super::*;
    use railmodal_assembly::{Matrix, characteristic_polynomial};

    #[test]
    fn the_tridiagonal_route_matches_berkowitz_on_a_full_symmetric_matrix() {
        let entries = [
            [4.0, 1.0, -2.0, 0.5, 0.3],
            [1.0, 3.0, 0.7, -1.0, 0.2],
            [-2.0, 0.7, 5.0, 1.5, -0.4],
            [0.5, -1.0, 1.5, 2.0, 0.9],
            [0.3, 0.2, -0.4, 0.9, 6.0],
        ];
        let a = Mat::from_fn(5, 5, |i, j| entries[i][j]);
        let mut negated = Matrix::zeros(5, 5);
        for i in 0..5 {
            for j in 0..5 {
                negated[(i, j)] = -entries[i][j];
            }
        }
        let berkowitz = characteristic_polynomial(&negated);
        let tridiagonal = tridiagonal_polynomial(&a);
        for (x, y) in berkowitz.iter().zip(&tridiagonal) {
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{berkowitz:?} vs {tridiagonal:?}");
        }
    }

    #[test]
    fn elementary_symmetric_functions_of_one_two_three() {
        assert_eq!(elementary_symmetric(&[1.0, 2.0, 3.0]), vec![1.0, 6.0, 11.0, 6.0]);
    }

    #[test]
    fn aberth_finds_well_separated_and_repeated_roots() {
        // (λ + 1)(λ + 100)(λ + 10⁴) and (λ + 2)²(λ + 5).
        let (roots, _) = aberth_roots(&[1e6, 1.0101e6, 10101.0, 1.0]).expect("roots");
        let mut re: Vec<f64> = roots.iter().map(|r| r.re).collect();
        re.sort_by(f64::total_cmp);
        for (root, expected) in re.iter().zip([-1e4, -100.0, -1.0]) {
            assert!((root - expected).abs() < 1e-12 * expected.abs(), "{re:?}");
        }
        let (roots, _) = aberth_roots(&[20.0, 24.0, 9.0, 1.0]).expect("roots");
        let close_to_two = roots.iter().filter(|r| (r.re + 2.0).abs() < 1e-6).count();
        assert_eq!(close_to_two, 2, "{roots:?}");
    }
}
