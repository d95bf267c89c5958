//! An independent reference for linear responses: the state equation
//! `x' = A x + F h + G h'`, `x = (q, q')`, propagated from breakpoint to
//! breakpoint by the exponential of an augmented matrix (Van Loan's
//! construction for a piecewise-linear input), the exponential by scaling
//! and squaring of a Taylor series. Plain `Vec<f64>` arithmetic: it shares
//! no code with railmodal's modal route (no eigenvectors, no faer), so an
//! agreement is evidence, not a tautology.
//!
//! Accuracy: the Taylor series of `e^{X}` for ‖X‖₁ ≤ 1/2, to degree 24, is
//! exact to below 10⁻³⁰. Each stretch is propagated in pieces that short
//! (no squaring), the piece's exponential applied again and again, so
//! each piece adds only its own rounding: about 10⁻¹⁴ of the state per
//! thousand pieces for these stable systems.

use railmodal_assembly::System;
use railmodal_model::Signal;

/// A dense square matrix, row-major.
#[derive(Clone, Debug)]
pub(crate) struct Dense {
    pub(crate) size: usize,
    pub(crate) values: Vec<f64>,
}

impl Dense {
    pub(crate) fn zeros(size: usize) -> Self {
        Dense { size, values: vec![0.0; size * size] }
    }

    pub(crate) fn identity(size: usize) -> Self {
        let mut identity = Dense::zeros(size);
        for i in 0..size {
            identity.values[i * size + i] = 1.0;
        }
        identity
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.size + j]
    }

    fn set(&mut self, i: usize, j: usize, value: f64) {
        self.values[i * self.size + j] = value;
    }

    fn times(&self, other: &Dense) -> Dense {
        let n = self.size;
        let mut product = Dense::zeros(n);
        for i in 0..n {
            for k in 0..n {
                let a = self.at(i, k);
                if a != 0.0 {
                    for j in 0..n {
                        product.values[i * n + j] += a * other.values[k * n + j];
                    }
                }
            }
        }
        product
    }

    fn scaled(&self, factor: f64) -> Dense {
        Dense { size: self.size, values: self.values.iter().map(|v| v * factor).collect() }
    }

    fn norm_1(&self) -> f64 {
        (0..self.size).map(|j| (0..self.size).map(|i| self.at(i, j).abs()).sum::<f64>()).fold(0.0, f64::max)
    }

    fn apply(&self, x: &[f64]) -> Vec<f64> {
        (0..self.size).map(|i| (0..self.size).map(|j| self.at(i, j) * x[j]).sum()).collect()
    }
}

/// e^X by scaling and squaring of its Taylor series.
pub(crate) fn exponential(x: &Dense) -> Dense {
    let norm = x.norm_1();
    let squarings = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let scaled = x.scaled(0.5f64.powi(squarings));
    let mut sum = Dense::identity(x.size);
    let mut term = Dense::identity(x.size);
    for k in 1..=24 {
        term = term.times(&scaled).scaled(1.0 / f64::from(k));
        for (s, t) in sum.values.iter_mut().zip(&term.values) {
            *s += t;
        }
    }
    for _ in 0..squarings {
        sum = sum.times(&sum);
    }
    sum
}

/// Solves `a x = b` for many right-hand sides (columns of `b`, n × r,
/// row-major) by Gaussian elimination with partial pivoting.
fn solve(a: &[f64], n: usize, b: &[f64], r: usize) -> Vec<f64> {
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
                a[row * n + j] -= factor * a[column * n + j];
            }
            for j in 0..r {
                b[row * r + j] -= factor * b[column * r + j];
            }
        }
    }
    let mut x = vec![0.0; n * r];
    for row in (0..n).rev() {
        for j in 0..r {
            let mut value = b[row * r + j];
            for k in row + 1..n {
                value -= a[row * n + k] * x[k * r + j];
            }
            x[row * r + j] = value / a[row * n + row];
        }
    }
    x
}

fn row_major(matrix: &faer::Mat<f64>) -> Vec<f64> {
    (0..matrix.nrows()).flat_map(|i| (0..matrix.ncols()).map(move |j| matrix[(i, j)])).collect()
}

/// The linear response of `system` to the rail `signals`, from rest in
/// static equilibrium on the heights at t = 0: the displacements q (from
/// the static equilibrium on level track, as railmodal's channels) at each
/// of `times` (ascending, ≥ 0), one row per time. A jump Δh of a rail
/// moves the velocities by M⁻¹ Be Δh (the impulse of its dampers).
pub(crate) fn displacements(system: &System, signals: &[Signal], times: &[f64]) -> Vec<Vec<f64>> {
    let n = system.mass.nrows();
    let r = signals.len();
    let mass = row_major(&system.mass);
    let m_k = solve(&mass, n, &row_major(&system.stiffness), n);
    let m_b = solve(&mass, n, &row_major(&system.damping), n);
    let m_ke = solve(&mass, n, &row_major(&system.input_stiffness), r);
    let m_be = solve(&mass, n, &row_major(&system.input_damping), r);
    let stiffness = row_major(&system.stiffness);
    // x = (q, q'), augmented by (τ, 1).
    let size = 2 * n + 2;
    let augmented = |heights: &[f64], rates: &[f64]| {
        let mut a = Dense::zeros(size);
        for i in 0..n {
            a.set(i, n + i, 1.0);
            for j in 0..n {
                a.set(n + i, j, -m_k[i * n + j]);
                a.set(n + i, n + j, -m_b[i * n + j]);
            }
            let slope: f64 = (0..r).map(|k| m_ke[i * r + k] * rates[k]).sum();
            let constant: f64 =
                (0..r).map(|k| m_ke[i * r + k] * heights[k] + m_be[i * r + k] * rates[k]).sum();
            a.set(n + i, 2 * n, slope);
            a.set(n + i, 2 * n + 1, constant);
        }
        a.set(2 * n, 2 * n + 1, 1.0);
        a
    };
    let start: Vec<f64> = signals.iter().map(|signal| signal.value(0.0)).collect();
    let ke_start: Vec<f64> =
        (0..n).map(|i| (0..r).map(|k| system.input_stiffness[(i, k)] * start[k]).sum()).collect();
    let rest = solve(&stiffness, n, &ke_start, 1);
    let mut state: Vec<f64> = rest.iter().copied().chain(std::iter::repeat_n(0.0, n)).collect();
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
            state = propagate(&state, &augmented, signals, now, at, n);
            for (k, signal) in signals.iter().enumerate() {
                let jump = signal.value(at) - signal.value_before(at);
                if jump != 0.0 {
                    for i in 0..n {
                        state[n + i] += m_be[i * r + k] * jump;
                    }
                }
            }
            now = at;
            next_break += 1;
        }
        // Carried from sample to sample: each step's exponential needs few
        // squarings, and the steps' roundings add up linearly.
        state = propagate(&state, &augmented, signals, now, time, n);
        now = time;
        rows.push(state[..n].to_vec());
    }
    rows
}

fn propagate(
    state: &[f64],
    augmented: &impl Fn(&[f64], &[f64]) -> Dense,
    signals: &[Signal],
    from: f64,
    to: f64,
    n: usize,
) -> Vec<f64> {
    if to == from {
        return state.to_vec();
    }
    let heights: Vec<f64> = signals.iter().map(|signal| signal.value(from)).collect();
    let rates: Vec<f64> = signals.iter().map(|signal| signal.slope(from)).collect();
    let generator = augmented(&heights, &rates);
    // In pieces short enough that each exponential needs no squaring
    // (‖Â‖·Δ ≤ 1/2): a stiff, heavily damped A's powers have a large hump,
    // and squaring an approximation of e^{ÂΔ} amplifies its rounding by
    // it, while applying the short step's exponential again and again
    // only adds each step's rounding.
    let duration = to - from;
    // (At most 4096 pieces: a stiffer stretch squares each piece's
    // exponential a few times instead, which bounds the cost.)
    let pieces = (generator.norm_1() * duration / 0.5).ceil().clamp(1.0, 4096.0);
    let transition = exponential(&generator.scaled(duration / pieces));
    let mut extended: Vec<f64> = state.iter().copied().chain([0.0, 1.0]).collect();
    for _ in 0..pieces as usize {
        extended = transition.apply(&extended);
    }
    extended[..2 * n].to_vec()
}
