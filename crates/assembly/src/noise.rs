//! The one rule for "zero" in an eigenvalue computed by a backward-stable
//! solver: statics (a singular stiffness), the undamped modes (repeated
//! frequencies), the closed form (rigid-body modes) and the CLI's accuracy
//! report all use it.

/// An eigenvalue within this many `n·ε·λ_max` of another (or of zero) is
/// the same one: a backward-stable symmetric solver returns an exact
/// double or zero eigenvalue at about `n·ε·λ_max`, while a stiffness ratio
/// of 10⁸ between a tyre and a suspension still leaves the smallest
/// eigenvalue near 10⁻⁸ λ_max.
pub const EIGEN_NOISE_FACTOR: f64 = 1e3;

/// `EIGEN_NOISE_FACTOR · n · ε · largest`: eigenvalue differences (or
/// values) below it are rounding.
pub fn eigen_noise_floor(n: usize, largest: f64) -> f64 {
    EIGEN_NOISE_FACTOR * n as f64 * f64::EPSILON * largest
}
