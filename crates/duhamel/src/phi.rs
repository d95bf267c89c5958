//! The exponential-integrator functions
//! `φ₁(x) = (eˣ − 1)/x` and `φ₂(x) = (eˣ − 1 − x)/x²`, for complex x,
//! without the cancellation of their defining formulas near x = 0.
//!
//! A first-order mode `z' = λ z + g₀ + g₁ τ` has the exact solution
//! `z(τ) = e^{λτ} z(0) + τ φ₁(λτ) g₀ + τ² φ₂(λτ) g₁`: the convolution of a
//! linear input with the mode's impulse response.

use faer::c64;

/// Below this |x| the Taylor series is used: with |x| < 1 its terms fall
/// faster than 1/k!, so [`TERMS`] terms reach ε. At and above it the
/// defining formulas are used with eˣ computed once: `eˣ − 1` then has an
/// absolute error of a few ε·max(1, |eˣ|), which is a few ulps of φ₁'s own
/// scale max(1, |eˣ|)/|x| — the terms of `z(τ)` it enters are of that scale
/// (the quasi-static response `g/λ`), so nothing is lost that the response
/// could show.
const SERIES_RADIUS: f64 = 1.0;

/// Series terms: 1/20! ≈ 4·10⁻¹⁹ < ε/100.
const TERMS: usize = 20;

/// 1/(k+3) for the Horner steps of φ₂'s series.
const RECIPROCALS: [f64; TERMS] = {
    let mut table = [0.0; TERMS];
    let mut k = 0;
    while k < TERMS {
        table[k] = 1.0 / (k + 3) as f64;
        k += 1;
    }
    table
};

/// `(eˣ, φ₁(x), φ₂(x))`.
pub(crate) fn exp_phi(x: c64) -> (c64, c64, c64) {
    let norm_sqr = x.re * x.re + x.im * x.im;
    if norm_sqr < SERIES_RADIUS * SERIES_RADIUS {
        // φ₂ = Σ xᵏ/(k+2)! summed from the smallest term (Horner), then
        // φ₁ = 1 + x φ₂ and eˣ = 1 + x φ₁: one series, no exponential, each
        // a few ulps (|x φ| < 2 here). Only as many terms as |x| needs: the
        // first one left out, |x|ᴷ/(K+2)!, stays below 10⁻¹⁸.
        let terms = match norm_sqr {
            r if r < 1e-6 => 6,
            r if r < 1e-4 => 8,
            r if r < 1e-2 => 11,
            r if r < 0.25 => 15,
            _ => TERMS,
        };
        let mut phi2 = c64::new(0.0, 0.0);
        for k in (0..terms).rev() {
            phi2 = phi2 * x * RECIPROCALS[k] + 1.0;
        }
        let phi2 = phi2 * 0.5;
        let phi1 = x * phi2 + 1.0;
        (x * phi1 + 1.0, phi1, phi2)
    } else {
        // 1/x once (x ≠ 0 here), two products instead of two complex
        // divisions: the same rounding to a few ulps, a third of the cost.
        // An undamped mode's x is imaginary: e^{iθ} without the real
        // exponential (the same bits: num_complex multiplies by e⁰ = 1).
        let exp = if x.re == 0.0 {
            let (sin, cos) = x.im.sin_cos();
            c64::new(cos, sin)
        } else {
            x.exp()
        };
        let inverse = c64::new(x.re / norm_sqr, -x.im / norm_sqr);
        let phi1 = (exp - 1.0) * inverse;
        (exp, phi1, (phi1 - 1.0) * inverse)
    }
}

/// `[e^{Rs}, s φ₁(Rs), s² φ₂(Rs)]` of a small square matrix R (a nearly
/// defective block of modes: `railmodal_modal::StateBlock`), each p × p,
/// row-major: the block's coordinates under a linear input are
/// `z(s) = e^{Rs} z₀ + s φ₁(Rs) g₀ + s² φ₂(Rs) g₁`, the matrix form of
/// [`exp_phi`].
///
/// They are the first block row of the exponential of the augmented
/// `s·[[R, I, 0], [0, 0, I], [0, 0, 0]]` (3p × 3p: Al-Mohy and Higham's
/// form), computed by scaling and squaring of its Taylor series: scaled to
/// a 1-norm of at most 1/8, the series' first omitted term is below
/// 8⁻¹⁹/19! ≈ 10⁻³⁵ of the sum, and each squaring doubles the relative
/// rounding it inherits, so the result is within about ε‖Rs‖ of the
/// exponential's scale (4·10⁻¹⁴ at ‖Rs‖ = 35: the scalar route's [`exp_phi`]
/// is a few ulps; no cancellation of e^{Rs} − I either way, the φ's are
/// entries of the exponential, not differences).
pub(crate) fn block_phi(triangular: &[c64], p: usize, s: f64) -> [Vec<c64>; 3] {
    assert_eq!(triangular.len(), p * p, "a p × p matrix");
    let n = 3 * p;
    let zero = c64::new(0.0, 0.0);
    let mut augmented = vec![zero; n * n];
    for i in 0..p {
        for j in 0..p {
            augmented[i * n + j] = triangular[i * p + j] * s;
        }
        augmented[i * n + p + i] = c64::new(s, 0.0);
        augmented[(p + i) * n + 2 * p + i] = c64::new(s, 0.0);
    }
    let exponential = small_exp(augmented, n);
    let part = |offset: usize| -> Vec<c64> {
        (0..p)
            .flat_map(|i| (0..p).map(move |j| (i, j)))
            .map(|(i, j)| exponential[i * n + offset + j])
            .collect()
    };
    [part(0), part(p), part(2 * p)]
}

/// e^X of a small n × n complex matrix (row-major), by scaling and squaring
/// of its Taylor series ([`block_phi`]).
fn small_exp(mut matrix: Vec<c64>, n: usize) -> Vec<c64> {
    let zero = c64::new(0.0, 0.0);
    let norm = (0..n).map(|j| (0..n).map(|i| matrix[i * n + j].norm()).sum::<f64>()).fold(0.0, f64::max);
    let squarings = if norm > 0.125 { (norm / 0.125).log2().ceil() as i32 } else { 0 };
    let scale = 0.5f64.powi(squarings);
    matrix.iter_mut().for_each(|entry| *entry *= scale);
    let product = |a: &[c64], b: &[c64]| -> Vec<c64> {
        let mut out = vec![zero; n * n];
        for i in 0..n {
            for k in 0..n {
                let left = a[i * n + k];
                if left == zero {
                    continue;
                }
                for j in 0..n {
                    out[i * n + j] += left * b[k * n + j];
                }
            }
        }
        out
    };
    let mut sum: Vec<c64> =
        (0..n * n).map(|e| if e / n == e % n { c64::new(1.0, 0.0) } else { zero }).collect();
    let mut term = sum.clone();
    for k in 1..=18 {
        term = product(&term, &matrix);
        let reciprocal = 1.0 / k as f64;
        term.iter_mut().for_each(|entry| *entry *= reciprocal);
        let size = term.iter().map(|entry| entry.norm()).fold(0.0, f64::max);
        sum.iter_mut().zip(&term).for_each(|(entry, add)| *entry += add);
        if size <= 1e-18 {
            break;
        }
    }
    for _ in 0..squarings {
        sum = product(&sum, &sum);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ₁ and φ₂ at points where the closed formulas are well conditioned,
    /// and the series agrees with them at the switch-over radius.
    #[test]
    fn series_and_closed_formulas_agree() {
        for &(re, im) in &[(0.3, 0.4), (-0.5, 0.8), (0.0, 0.99), (-0.999, 0.0), (0.1, -0.7)] {
            let x = c64::new(re, im);
            let (_, phi1, phi2) = exp_phi(x);
            let direct1 = (x.exp() - 1.0) / x;
            let direct2 = (x.exp() - 1.0 - x) / (x * x);
            // The direct formulas lose about ε/|x|² to cancellation here.
            let tolerance = 1e-14 / (x.norm() * x.norm());
            assert!((phi1 - direct1).norm() <= tolerance * direct1.norm(), "φ₁({x})");
            assert!((phi2 - direct2).norm() <= tolerance * direct2.norm(), "φ₂({x})");
        }
        for &(re, im) in &[(0.0, 0.999_999), (0.0, 1.000_001), (-0.707, 0.707_2), (-0.707, 0.707_01)] {
            let below = exp_phi(c64::new(re, im));
            let above = exp_phi(c64::new(re * (1.0 + 1e-12), im * (1.0 + 1e-12)));
            assert!((below.1 - above.1).norm() < 1e-11 && (below.2 - above.2).norm() < 1e-11);
        }
    }

    /// Near 0, φ₁ ≈ 1 + x/2 + x²/6 and φ₂ ≈ 1/2 + x/6 + x²/24, which the
    /// defining formulas cannot deliver in floating point.
    #[test]
    fn tiny_arguments_keep_full_precision() {
        let x = c64::new(-1e-9, 3e-9);
        let (_, phi1, phi2) = exp_phi(x);
        let expected1 = c64::new(1.0, 0.0) + x / 2.0 + x * x / 6.0;
        let expected2 = c64::new(0.5, 0.0) + x / 6.0 + x * x / 24.0;
        assert!((phi1 - expected1).norm() <= 2.0 * f64::EPSILON);
        assert!((phi2 - expected2).norm() <= 2.0 * f64::EPSILON);
        let (_, zero1, zero2) = exp_phi(c64::new(0.0, 0.0));
        assert_eq!((zero1, zero2), (c64::new(1.0, 0.0), c64::new(0.5, 0.0)));
    }

    /// Large arguments: the undamped oscillator's x = iωτ with ωτ ≫ 1, and
    /// strong decay.
    #[test]
    fn large_arguments() {
        let x = c64::new(0.0, 2000.0);
        let (_, phi1, phi2) = exp_phi(x);
        let expected1 = c64::new(2000f64.sin(), 1.0 - 2000f64.cos()) / 2000.0;
        assert!((phi1 - expected1).norm() < 1e-15);
        assert!((phi2 - (phi1 - 1.0) / x).norm() < 1e-18);
        let (_, decayed1, decayed2) = exp_phi(c64::new(-800.0, 0.0));
        // φ₁(−800) = (1 − e⁻⁸⁰⁰)/800, φ₂(−800) = (800 − 1 + e⁻⁸⁰⁰)/800².
        assert!((decayed1.re - 1.0 / 800.0).abs() <= f64::EPSILON / 800.0);
        assert!((decayed2.re - 799.0 / 640_000.0).abs() <= f64::EPSILON / 800.0);
    }

    /// A 1 × 1 block is the scalar functions, and a 2 × 2 Jordan block
    /// `[[μ, ν], [0, μ]]` has, written out, `e^{Rs} = e^{μs} [[1, νs], [0, 1]]`
    /// and off-diagonal φ's the derivatives of the scalar ones:
    /// `(sφ₁)' = ν s² φ₁'(μs)`, with `φ₁'(x) = (x eˣ − eˣ + 1)/x²`;
    /// both to 16ε‖Rs‖ over arguments from 10⁻³ to 40.
    #[test]
    fn block_functions_are_the_scalar_ones_and_their_derivatives() {
        for &(re, im, s) in &[(-3.0, 2.0, 0.4), (-0.5, 0.0, 1e-3), (-40.0, 0.0, 1.0), (0.0, -7.0, 5.0)] {
            let mu = c64::new(re, im);
            let [e, p, q] = block_phi(&[mu], 1, s);
            let (exp, phi1, phi2) = exp_phi(mu * s);
            // Squaring doubles the rounding each time: about ε‖Rs‖ in all.
            let tolerance = 16.0 * f64::EPSILON * (mu.norm() * s).max(1.0);
            let close = |a: c64, b: c64| (a - b).norm() <= tolerance * b.norm().max(1.0);
            assert!(
                close(e[0], exp) && close(p[0], phi1 * s) && close(q[0], phi2 * (s * s)),
                "{mu} {s}: {:e} {:e} {:e}",
                (e[0] - exp).norm(),
                (p[0] - phi1 * s).norm(),
                (q[0] - phi2 * (s * s)).norm()
            );
            let nu = 3.5;
            let [e, p, _] = block_phi(&[mu, c64::new(nu, 0.0), c64::new(0.0, 0.0), mu], 2, s);
            let x = mu * s;
            assert!(close(e[0], exp) && close(e[3], exp) && e[2].norm() == 0.0, "{mu} {s}");
            assert!(close(e[1], exp * (nu * s)), "e^Rs off-diagonal {} vs {}", e[1], exp * (nu * s));
            // sφ₁(Rs) off-diagonal: d/dμ [sφ₁(μs)]·ν = ν s² φ₁'(μs).
            let derivative = if x.norm() < 1e-2 {
                c64::new(0.5, 0.0) + x / 3.0 + x * x / 8.0
            } else {
                (x * x.exp() - x.exp() + 1.0) / (x * x)
            };
            assert!(
                close(p[1], derivative * (nu * s * s)),
                "φ₁ off-diagonal {} vs {}",
                p[1],
                derivative * (nu * s * s)
            );
        }
    }
}
