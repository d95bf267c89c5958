//! # railmodal-roots
//!
//! The one-dimensional searches railmodal makes, written once: where a
//! function of one variable changes sign, and where it is smallest, inside
//! a bracket, to the resolution the caller asks for (often the last bit of
//! an f64 time).
//!
//! - [`bisect`] and [`try_bisect`] (a fallible test, such as a study run):
//!   halving a bracket until it is narrow enough, for the stepper's events,
//!   the closed form's safe steps and the lift-off boundary of a study;
//! - [`illinois`]: the first point where a function is negative, by the
//!   Illinois variant of regula falsi, never slower than bisection (the
//!   closed form's contact events);
//! - [`newton_crossing`]: a sign change with the exact derivative at hand,
//!   to the first f64 with the new sign (the summary's lift-offs);
//! - [`newton_minimum`] and [`golden_minimum`]: a minimum with or without
//!   the exact derivatives (the summary's extremes, the clock offset of a
//!   measured record).
//!
//! Architecture invariant: depends on nothing and knows no physics; every
//! railmodal crate that searches in one variable uses this one.

#![deny(missing_docs)]

use std::convert::Infallible;

/// Halving a bracket of f64 to adjacent numbers takes at most about 64
/// steps within one binade (more only across many binades): a bisection
/// never runs more than this.
pub const MAX_HALVINGS: usize = 200;

/// The bracket `(low, high)` halved, at most `steps` times, until `done`
/// says it is narrow enough or its midpoint is one of its ends (adjacent
/// f64): `high_side(x)` tells whether x is on `high`'s side of the change.
/// The caller keeps whichever end it needs (the last point on the old side,
/// or the first on the new).
pub fn bisect(
    low: f64,
    high: f64,
    steps: usize,
    done: impl Fn(f64, f64) -> bool,
    mut high_side: impl FnMut(f64) -> bool,
) -> (f64, f64) {
    match try_bisect(low, high, steps, done, |x| Ok::<bool, Infallible>(high_side(x))) {
        Ok(bracket) => bracket,
        Err(never) => match never {},
    }
}

/// [`bisect`] with a test that may fail (its first error ends the search).
pub fn try_bisect<E>(
    mut low: f64,
    mut high: f64,
    steps: usize,
    done: impl Fn(f64, f64) -> bool,
    mut high_side: impl FnMut(f64) -> Result<bool, E>,
) -> Result<(f64, f64), E> {
    for _ in 0..steps {
        if done(low, high) {
            break;
        }
        let middle = 0.5 * (low + high);
        if middle <= low || middle >= high {
            break;
        }
        if high_side(middle)? {
            high = middle;
        } else {
            low = middle;
        }
    }
    Ok((low, high))
}

/// The first point in (low, high] at which `value` is negative, given
/// `value(low) ≥ 0` and a crossing by `high`, to the resolution of f64: the
/// Illinois variant of regula falsi (superlinear on a simple zero) with a
/// bisection whenever it fails to halve the bracket, so that the bracket
/// at least halves every two evaluations. `high` itself where `value(high)`
/// is not negative (a crossing within rounding of `high`).
///
/// The secant reaches the zero from one side in a few steps, but the
/// bracket's other end then closes by the bisections alone (∛2 from
/// [1, 2]: 21 evaluations to the root, 63 to adjacent f64).
pub fn illinois(value: impl Fn(f64) -> f64, mut low: f64, mut high: f64) -> f64 {
    let (mut f_low, mut f_high) = (value(low).max(0.0), value(high));
    if f_high >= 0.0 {
        return high;
    }
    let mut side = 0i8;
    for _ in 0..MAX_HALVINGS {
        let width = high - low;
        let secant = low + width * f_low / (f_low - f_high);
        let mut middle = if secant > low && secant < high { secant } else { 0.5 * (low + high) };
        if middle <= low || middle >= high {
            middle = 0.5 * (low + high);
            if middle <= low || middle >= high {
                break;
            }
        }
        let f = value(middle);
        if f < 0.0 {
            (high, f_high) = (middle, f);
            if side == -1 {
                f_low *= 0.5;
            }
            side = -1;
        } else {
            (low, f_low) = (middle, f);
            if side == 1 {
                f_high *= 0.5;
            }
            side = 1;
        }
        // A bracket that did not halve gets a bisection step next.
        if high - low > 0.5 * width {
            let middle = 0.5 * (low + high);
            if middle <= low || middle >= high {
                break;
            }
            let f = value(middle);
            if f < 0.0 {
                (high, f_high) = (middle, f);
            } else {
                (low, f_low) = (middle, f);
            }
        }
    }
    high
}

/// The first f64 in (low, high] at which `value_at` has the new sign
/// (`falling`: from ≥ 0 to < 0; otherwise from < 0 to ≥ 0), given the old
/// sign at `low` and the new at `high`, by bisection to adjacent f64.
pub fn first_new_sign(value_at: &dyn Fn(f64) -> f64, low: f64, high: f64, falling: bool) -> f64 {
    if low == high {
        return high;
    }
    bisect(low, high, MAX_HALVINGS, |_, _| false, |x| (value_at(x) < 0.0) == falling).1
}

/// Where a function changes sign between `(low, value_low)` (old sign) and
/// `(high, value_high)` (new sign), as [`first_new_sign`] gives it (the
/// first f64 with the new sign), found by Newton's method on the exact
/// derivative (`at(t)` gives value, slope and curvature) inside the bracket
/// and finished by stepping the few ulps left; where Newton does not
/// settle, the whole bracket is bisected.
pub fn newton_crossing(
    at: &dyn Fn(f64) -> [f64; 3],
    (low, value_low): (f64, f64),
    (high, value_high): (f64, f64),
    falling: bool,
) -> f64 {
    if low == high {
        return high;
    }
    let new_sign = |value: f64| (value < 0.0) == falling;
    let (mut low, mut high) = (low, high);
    // Start from the chord through the ends' values.
    let mut time = if value_low != value_high {
        (low + (high - low) * (value_low / (value_low - value_high))).clamp(low, high)
    } else {
        0.5 * (low + high)
    };
    for _ in 0..12 {
        if !(time > low && time < high) {
            break;
        }
        let [value, slope, _] = at(time);
        if new_sign(value) {
            high = time;
        } else {
            low = time;
        }
        if slope == 0.0 {
            break;
        }
        let step = value / slope;
        let next = time - step;
        // Within a few ulps of the root: step ulp by ulp to where the sign
        // changes, two or three evaluations where bisecting a bracket of a
        // few steps' width took eight.
        if step.abs() <= 16.0 * f64::EPSILON * time.abs().max(1.0) {
            if let Some(first) = first_with_new_sign(&|t| at(t)[0], next, low, high, &new_sign) {
                return first;
            }
            break;
        }
        time = next;
    }
    first_new_sign(&|t| at(t)[0], low, high, falling)
}

/// The first f64 after `low` (old sign) and up to `high` (new sign) at
/// which `value_at` has the new sign while the f64 before it does not,
/// found by stepping ulps from `guess`; `None` if that is more than a few
/// ulps from `guess`. Where rounding makes the sign change more than once
/// between ulps, either change may be found.
fn first_with_new_sign(
    value_at: &dyn Fn(f64) -> f64,
    guess: f64,
    low: f64,
    high: f64,
    new_sign: &dyn Fn(f64) -> bool,
) -> Option<f64> {
    const ULPS: usize = 8;
    let mut time = guess.clamp(low.next_up(), high);
    if new_sign(value_at(time)) {
        for _ in 0..ULPS {
            let before = time.next_down();
            if before <= low || !new_sign(value_at(before)) {
                return Some(time);
            }
            time = before;
        }
    } else {
        for _ in 0..ULPS {
            let after = time.next_up();
            if after >= high || new_sign(value_at(after)) {
                return Some(after.min(high));
            }
            time = after;
        }
    }
    None
}

/// The smallest value of a function on [low, high] near a sampled minimum
/// at `here` (`at(t)` gives value, slope and curvature), and where: Newton
/// on f' = 0 with the exact f'' from `here`, kept inside the bracket; where
/// f'' ≤ 0, a step leaves the bracket (two minima between samples) or
/// Newton does not settle (a kink inside, where f' jumps), golden section
/// on the value. Never above the sampled value.
pub fn newton_minimum(at: &dyn Fn(f64) -> [f64; 3], low: f64, here: f64, high: f64) -> (f64, f64) {
    let mut time = here;
    let [mut value, mut slope, mut curvature] = at(time);
    let (best_sampled_time, best_sampled) = (here, value);
    for _ in 0..30 {
        if curvature <= 0.0 {
            break;
        }
        let next = time - slope / curvature;
        if !(next > low && next < high) {
            break;
        }
        let settled = (next - time).abs() <= 4.0 * f64::EPSILON * time.abs().max(1.0);
        time = next;
        [value, slope, curvature] = at(time);
        if settled {
            return if value <= best_sampled { (time, value) } else { (best_sampled_time, best_sampled) };
        }
    }
    let minimum = golden_minimum(
        |t| Ok::<f64, Infallible>(at(t)[0]),
        low,
        high,
        GOLDEN_STEPS,
        |low, high| high - low <= 1e-10 * high.abs().max(1.0),
    );
    let (time, value) = match minimum {
        Ok(minimum) => minimum.best,
        Err(never) => match never {},
    };
    if value <= best_sampled { (time, value) } else { (best_sampled_time, best_sampled) }
}

/// Golden-section steps at most in [`newton_minimum`]'s fallback (each
/// narrows the bracket by 0.618: 80 take a second's bracket to 10⁻¹⁷).
const GOLDEN_STEPS: usize = 80;

/// What a golden-section search ends with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoldenMinimum {
    /// The better of the last two interior points, and its value.
    pub best: (f64, f64),
    /// The last bracket.
    pub bracket: (f64, f64),
}

/// The minimum of `value_at` on [low, high] by golden-section search (the
/// bracket holds one local minimum), at most `steps` narrowings, until
/// `done` says the bracket is narrow enough; the first error of
/// `value_at` ends it.
pub fn golden_minimum<E>(
    mut value_at: impl FnMut(f64) -> Result<f64, E>,
    mut low: f64,
    mut high: f64,
    steps: usize,
    done: impl Fn(f64, f64) -> bool,
) -> Result<GoldenMinimum, E> {
    const RATIO: f64 = 0.618_033_988_749_894_8; // (√5 − 1)/2
    let mut left = high - RATIO * (high - low);
    let mut right = low + RATIO * (high - low);
    let (mut f_left, mut f_right) = (value_at(left)?, value_at(right)?);
    for _ in 0..steps {
        if done(low, high) {
            break;
        }
        if f_left <= f_right {
            (high, right, f_right) = (right, left, f_left);
            left = high - RATIO * (high - low);
            f_left = value_at(left)?;
        } else {
            (low, left, f_left) = (left, right, f_right);
            right = low + RATIO * (high - low);
            f_right = value_at(right)?;
        }
    }
    let best = if f_left <= f_right { (left, f_left) } else { (right, f_right) };
    Ok(GoldenMinimum { best, bracket: (low, high) })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQRT_2: f64 = std::f64::consts::SQRT_2;

    /// x² − 2 changes sign at √2: bisection to adjacent f64 brackets the
    /// correctly rounded √2 (x² − 2 is monotone there and its rounding
    /// keeps the sign of the exact value this far from the root).
    #[test]
    fn bisection_brackets_the_root_to_adjacent_numbers() {
        let (low, high) = bisect(1.0, 2.0, MAX_HALVINGS, |_, _| false, |x| x * x - 2.0 >= 0.0);
        assert_eq!(low.next_up(), high);
        assert!(low <= SQRT_2 && SQRT_2 <= high, "[{low}, {high}]");
        // Stopped early by width, and by steps.
        let (low, high) = bisect(1.0, 2.0, MAX_HALVINGS, |l, h| h - l <= 1e-3, |x| x * x >= 2.0);
        assert!(high - low <= 1e-3 && high - low > 2.5e-4 && low <= SQRT_2 && SQRT_2 <= high);
        assert_eq!(bisect(1.0, 2.0, 3, |_, _| false, |x| x * x >= 2.0), (1.375, 1.5));
    }

    #[test]
    fn a_failing_test_ends_the_bisection_with_its_error() {
        let mut calls = 0;
        let result = try_bisect(
            0.0,
            1.0,
            MAX_HALVINGS,
            |_, _| false,
            |x| {
                calls += 1;
                if x < 0.3 { Err(x) } else { Ok(true) }
            },
        );
        // 0.5, 0.25: the second fails.
        assert_eq!(result, Err(0.25));
        assert_eq!(calls, 2);
    }

    /// The first negative point of 2 − x³ is the f64 just above ∛2 (or ∛2
    /// itself, rounded up), within two evaluations per halving of [1, 2]
    /// to adjacent f64 (52 halvings).
    #[test]
    fn illinois_finds_the_first_negative_point_quickly() {
        let calls = std::cell::Cell::new(0);
        let value = |x: f64| {
            calls.set(calls.get() + 1);
            2.0 - x * x * x
        };
        let root = illinois(value, 1.0, 2.0);
        assert!(2.0 - root * root * root < 0.0);
        assert!(2.0 - root.next_down().powi(3) >= 0.0, "the first negative f64: {root}");
        assert!((root - 2f64.cbrt()).abs() <= 2.0 * f64::EPSILON * root);
        assert!(calls.get() <= 2 * 52 + 2, "{} evaluations", calls.get());
        // No crossing before `high` within rounding: `high`.
        assert_eq!(illinois(|x| 1.0 - x, 0.0, 1.0), 1.0);
    }

    /// cos t changes sign at π/2; Newton on the exact derivative returns the
    /// first f64 at which cos is negative, as bisection does.
    #[test]
    fn newton_crossing_returns_the_first_number_with_the_new_sign() {
        let at = |t: f64| [t.cos(), -t.sin(), -t.cos()];
        let falling = newton_crossing(&at, (1.0, 1f64.cos()), (2.0, 2f64.cos()), true);
        let bisected = first_new_sign(&|t| t.cos(), 1.0, 2.0, true);
        assert_eq!(falling, bisected);
        assert!(falling.cos() < 0.0 && falling.next_down().cos() >= 0.0);
        // Rising through 3π/2.
        let rising = newton_crossing(&at, (4.0, 4f64.cos()), (5.0, 5f64.cos()), false);
        assert!(rising.cos() >= 0.0 && rising.next_down().cos() < 0.0);
        assert!((rising - 1.5 * std::f64::consts::PI).abs() <= 4.0 * f64::EPSILON * rising);
    }

    /// (t − 0.3)² + 1 has its minimum 1 at 0.3: Newton from a sample finds
    /// it; a kink |t − 0.3| + 1 (f'' = 0) falls back to golden section,
    /// within its 10⁻¹⁰ bracket.
    #[test]
    fn minima_by_newton_and_by_golden_section() {
        let smooth = |t: f64| [(t - 0.3).powi(2) + 1.0, 2.0 * (t - 0.3), 2.0];
        let (time, value) = newton_minimum(&smooth, 0.0, 0.25, 1.0);
        assert!((time - 0.3).abs() <= 1e-15 && value == 1.0, "{time} {value}");
        let kink = |t: f64| [(t - 0.3).abs() + 1.0, (t - 0.3).signum(), 0.0];
        let (time, value) = newton_minimum(&kink, 0.0, 0.25, 1.0);
        assert!((time - 0.3).abs() <= 1e-10 && (value - 1.0).abs() <= 1e-10, "{time} {value}");
        // Never above the sample: a bracket whose minimum is the sample.
        assert_eq!(newton_minimum(&kink, 0.3, 0.3, 1.0).1, 1.0);
        let golden =
            golden_minimum(|t| Ok::<f64, ()>((t - 2.0).powi(2)), 0.0, 5.0, 1000, |l, h| h - l <= 1e-6)
                .expect("no error");
        assert!(golden.bracket.1 - golden.bracket.0 <= 1e-6);
        assert!((golden.best.0 - 2.0).abs() <= 1e-6);
    }
}
