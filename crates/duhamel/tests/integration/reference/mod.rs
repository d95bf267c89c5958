//! An independent reference for linear responses: the state equation
//! `x' = A x + F h + G h'`, `x = (q, q')`, propagated from breakpoint to
//! breakpoint by the exponential of an augmented matrix (Van Loan's
//! construction for a piecewise-linear input), the exponential by scaling
//! and squaring of a Taylor series, all in double-double arithmetic
//! ([`Double`], about 32 digits). It shares no code with railmodal's modal
//! route (no eigenvectors, no faer, no f64 rounding of its own), so an
//! agreement is evidence, not a tautology.
//!
//! Why double-double: the inputs are the very doubles railmodal reads, but
//! an f64 propagation of a stiff, heavily damped system (B = 0.7 K on a
//! 1 kg body on 10⁶ N/m: roots at −7·10⁵/s beside slow ones near −1.4/s)
//! loses digits to the exponential's hump, to M⁻¹K's rounding and to the
//! velocity a damper's jump leaves: such a reference was up to 10⁻⁸ of the
//! peak off where a 45-digit mpmath `expm` of the same matrices put the
//! closed form within 4·10⁻¹⁵. In double-double those losses (κ·10⁻³²)
//! stay far below what is checked (10⁻⁹ of the peak).
//!
//! Accuracy: the Taylor series of `e^{X}` for ‖X‖₁ ≤ 1/2, to degree 22, is
//! exact to about 10⁻²⁸; each squaring adds a few double-double roundings
//! times the hump; the result is rounded to f64 at the end.

use std::ops::{Add, Div, Mul, Neg, Sub};

use railmodal_assembly::System;
use railmodal_model::Signal;

/// A double-double number `hi + lo`, |lo| ≤ ulp(hi)/2 (Dekker; Hida, Li
/// and Bailey's QD algorithms, the products exact through `mul_add`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Double {
    hi: f64,
    lo: f64,
}

impl Double {
    const ZERO: Double = Double { hi: 0.0, lo: 0.0 };
    const ONE: Double = Double { hi: 1.0, lo: 0.0 };

    fn from(value: f64) -> Self {
        Double { hi: value, lo: 0.0 }
    }

    fn abs(self) -> f64 {
        self.hi.abs()
    }

    /// `a + b` exactly as `s + e` for |a| ≥ |b|.
    fn quick_two_sum(a: f64, b: f64) -> Self {
        let s = a + b;
        Double { hi: s, lo: b - (s - a) }
    }

    /// `a + b` exactly as `s + e`.
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let v = s - a;
        (s, (a - (s - v)) + (b - v))
    }
}

impl Add for Double {
    type Output = Double;
    fn add(self, other: Double) -> Double {
        let (s, e) = Double::two_sum(self.hi, other.hi);
        let (t, f) = Double::two_sum(self.lo, other.lo);
        let sum = Double::quick_two_sum(s, e + t);
        Double::quick_two_sum(sum.hi, sum.lo + f)
    }
}

impl Neg for Double {
    type Output = Double;
    fn neg(self) -> Double {
        Double { hi: -self.hi, lo: -self.lo }
    }
}

impl Sub for Double {
    type Output = Double;
    fn sub(self, other: Double) -> Double {
        self + -other
    }
}

impl Mul for Double {
    type Output = Double;
    fn mul(self, other: Double) -> Double {
        let product = self.hi * other.hi;
        let error = self.hi.mul_add(other.hi, -product);
        Double::quick_two_sum(product, error + (self.hi * other.lo + self.lo * other.hi))
    }
}

impl Div for Double {
    type Output = Double;
    fn div(self, other: Double) -> Double {
        // Two corrections of the f64 quotient by the exact remainder.
        let first = self.hi / other.hi;
        let remainder = self - other * Double::from(first);
        let second = remainder.hi / other.hi;
        let remainder = remainder - other * Double::from(second);
        let third = remainder.hi / other.hi;
        let quotient = Double::quick_two_sum(first, second);
        quotient + Double::from(third)
    }
}

/// A dense square matrix, row-major.
#[derive(Clone, Debug)]
struct Dense {
    size: usize,
    values: Vec<Double>,
}

impl Dense {
    fn zeros(size: usize) -> Self {
        Dense { size, values: vec![Double::ZERO; size * size] }
    }

    fn identity(size: usize) -> Self {
        let mut identity = Dense::zeros(size);
        for i in 0..size {
            identity.values[i * size + i] = Double::ONE;
        }
        identity
    }

    fn set(&mut self, i: usize, j: usize, value: Double) {
        self.values[i * self.size + j] = value;
    }

    fn times(&self, other: &Dense) -> Dense {
        let n = self.size;
        let mut product = Dense::zeros(n);
        for i in 0..n {
            for k in 0..n {
                let a = self.values[i * n + k];
                if a.hi != 0.0 {
                    for j in 0..n {
                        product.values[i * n + j] = product.values[i * n + j] + a * other.values[k * n + j];
                    }
                }
            }
        }
        product
    }

    fn scaled(&self, factor: Double) -> Dense {
        Dense { size: self.size, values: self.values.iter().map(|&v| v * factor).collect() }
    }

    fn norm_1(&self) -> f64 {
        (0..self.size)
            .map(|j| (0..self.size).map(|i| self.values[i * self.size + j].abs()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    fn apply(&self, x: &[Double]) -> Vec<Double> {
        (0..self.size)
            .map(|i| (0..self.size).fold(Double::ZERO, |sum, j| sum + self.values[i * self.size + j] * x[j]))
            .collect()
    }
}

/// e^X by scaling and squaring of its Taylor series (no hump worth a
/// digit at 32 of them: one exponential per stretch).
fn exponential(x: &Dense) -> Dense {
    let norm = x.norm_1();
    let squarings = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let scaled = x.scaled(Double::from(0.5f64.powi(squarings)));
    let mut sum = Dense::identity(x.size);
    let mut term = Dense::identity(x.size);
    for k in 1..=22 {
        term = term.times(&scaled).scaled(Double::ONE / Double::from(f64::from(k)));
        for (s, &t) in sum.values.iter_mut().zip(&term.values) {
            *s = *s + t;
        }
    }
    for _ in 0..squarings {
        sum = sum.times(&sum);
    }
    sum
}

/// Solves `a x = b` for many right-hand sides (columns of `b`, n × r,
/// row-major) by Gaussian elimination with partial pivoting.
fn solve(a: &[Double], n: usize, b: &[Double], r: usize) -> Vec<Double> {
    let mut a = a.to_vec();
    let mut b = b.to_vec();
    for column in 0..n {
        let pivot = (column..n).max_by(|&i, &j| a[i * n + column].abs().total_cmp(&a[j * n + column].abs()));
        let pivot = pivot.expect("a row");
        for j in 0..n {
            a.swap(column * n + j, pivot * n + j);
        }
        for j in 0..r {
            b.swap(column * r + j, pivot * r + j);
        }
        for row in column + 1..n {
            let factor = a[row * n + column] / a[column * n + column];
            for j in column..n {
                a[row * n + j] = a[row * n + j] - factor * a[column * n + j];
            }
            for j in 0..r {
                b[row * r + j] = b[row * r + j] - factor * b[column * r + j];
            }
        }
    }
    let mut x = vec![Double::ZERO; n * r];
    for row in (0..n).rev() {
        for j in 0..r {
            let mut value = b[row * r + j];
            for k in row + 1..n {
                value = value - a[row * n + k] * x[k * r + j];
            }
            x[row * r + j] = value / a[row * n + row];
        }
    }
    x
}

fn row_major(matrix: &faer::Mat<f64>) -> Vec<Double> {
    (0..matrix.nrows()).flat_map(|i| (0..matrix.ncols()).map(move |j| Double::from(matrix[(i, j)]))).collect()
}

/// A rail signal's value, left limit and slope, from its knots in
/// double-double (`after + slope·(t − at)` rounded once in f64 would be a
/// different input from the one railmodal rounds its own way).
struct Rail<'a>(&'a Signal);

impl Rail<'_> {
    fn segment(&self, t: f64) -> Option<usize> {
        self.0.knots().partition_point(|k| k.at <= t).checked_sub(1)
    }

    fn along(&self, index: usize, t: f64) -> Double {
        let knot = &self.0.knots()[index];
        Double::from(knot.after) + Double::from(knot.slope_after) * (Double::from(t) - Double::from(knot.at))
    }

    fn value(&self, t: f64) -> Double {
        self.segment(t).map_or(Double::ZERO, |index| self.along(index, t))
    }

    fn value_before(&self, t: f64) -> Double {
        let knots = self.0.knots();
        let count = knots.partition_point(|k| k.at < t);
        if let Some(knot) = knots.get(count).filter(|knot| knot.at == t) {
            return Double::from(knot.before);
        }
        count.checked_sub(1).map_or(Double::ZERO, |index| self.along(index, t))
    }

    fn slope(&self, t: f64) -> Double {
        self.segment(t).map_or(Double::ZERO, |index| Double::from(self.0.knots()[index].slope_after))
    }
}

/// The linear response of `system` to the rail `signals`, from rest in
/// static equilibrium on the heights at t = 0: the displacements q (from
/// the static equilibrium on level track, as railmodal's channels) at each
/// of `times` (ascending, ≥ 0), one row per time. A jump Δh of a rail
/// moves the velocities by M⁻¹ Be Δh (the impulse of its dampers).
pub(crate) fn displacements(system: &System, signals: &[Signal], times: &[f64]) -> Vec<Vec<f64>> {
    let n = system.mass.nrows();
    let r = signals.len();
    let rails: Vec<Rail<'_>> = signals.iter().map(Rail).collect();
    let mass = row_major(&system.mass);
    let m_k = solve(&mass, n, &row_major(&system.stiffness), n);
    let m_b = solve(&mass, n, &row_major(&system.damping), n);
    let m_ke = solve(&mass, n, &row_major(&system.input_stiffness), r);
    let m_be = solve(&mass, n, &row_major(&system.input_damping), r);
    // x = (q, q'), augmented by (τ, 1).
    let size = 2 * n + 2;
    let augmented = |heights: &[Double], rates: &[Double]| {
        let mut a = Dense::zeros(size);
        for i in 0..n {
            a.set(i, n + i, Double::ONE);
            for j in 0..n {
                a.set(n + i, j, -m_k[i * n + j]);
                a.set(n + i, n + j, -m_b[i * n + j]);
            }
            let slope = (0..r).fold(Double::ZERO, |sum, k| sum + m_ke[i * r + k] * rates[k]);
            let constant = (0..r)
                .fold(Double::ZERO, |sum, k| sum + m_ke[i * r + k] * heights[k] + m_be[i * r + k] * rates[k]);
            a.set(n + i, 2 * n, slope);
            a.set(n + i, 2 * n + 1, constant);
        }
        a.set(2 * n, 2 * n + 1, Double::ONE);
        a
    };
    let propagate = |state: &[Double], from: f64, to: f64| -> Vec<Double> {
        if to == from {
            return state.to_vec();
        }
        let heights: Vec<Double> = rails.iter().map(|rail| rail.value(from)).collect();
        let rates: Vec<Double> = rails.iter().map(|rail| rail.slope(from)).collect();
        let duration = Double::from(to) - Double::from(from);
        let transition = exponential(&augmented(&heights, &rates).scaled(duration));
        let extended: Vec<Double> = state.iter().copied().chain([Double::ZERO, Double::ONE]).collect();
        transition.apply(&extended)[..2 * n].to_vec()
    };
    let start: Vec<Double> = rails.iter().map(|rail| rail.value(0.0)).collect();
    let ke = row_major(&system.input_stiffness);
    let ke_start: Vec<Double> =
        (0..n).map(|i| (0..r).fold(Double::ZERO, |sum, k| sum + ke[i * r + k] * start[k])).collect();
    let rest = solve(&row_major(&system.stiffness), n, &ke_start, 1);
    let mut state: Vec<Double> = rest.iter().copied().chain(std::iter::repeat_n(Double::ZERO, n)).collect();
    let mut breaks: Vec<f64> = signals
        .iter()
        .flat_map(|signal| signal.knots().iter().map(|knot| knot.at))
        .filter(|&at| at > 0.0)
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let mut now = 0.0;
    let mut next_break = 0;
    let mut rows = Vec::with_capacity(times.len());
    for &time in times {
        // Cross every breakpoint before `time`, jumps and all.
        while next_break < breaks.len() && breaks[next_break] <= time {
            let at = breaks[next_break];
            state = propagate(&state, now, at);
            for (k, rail) in rails.iter().enumerate() {
                let jump = rail.value(at) - rail.value_before(at);
                if jump.hi != 0.0 {
                    for i in 0..n {
                        state[n + i] = state[n + i] + m_be[i * r + k] * jump;
                    }
                }
            }
            now = at;
            next_break += 1;
        }
        state = propagate(&state, now, time);
        now = time;
        rows.push(state[..n].iter().map(|value| value.hi + value.lo).collect());
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::Double;

    /// Double-double carries what f64 drops: (1 + 2⁻⁶⁰)·3 − 3 = 3·2⁻⁶⁰,
    /// and 1/3·3 is 1 to 10⁻³².
    #[test]
    fn double_double_keeps_the_digits_f64_drops() {
        let tiny = 2f64.powi(-60);
        let x = (Double::ONE + Double::from(tiny)) * Double::from(3.0) - Double::from(3.0);
        assert_eq!(x.hi + x.lo, 3.0 * tiny);
        let third = Double::ONE / Double::from(3.0);
        let one = third * Double::from(3.0) - Double::ONE;
        assert!((one.hi + one.lo).abs() <= 1e-31, "{one:?}");
    }
}
