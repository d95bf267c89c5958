//! The instants of a uniform sampling grid: one definition for every
//! output (CSV, JSON, NPZ, Python) and every evaluation.
//!
//! Sample s is at s·step rounded to 15 significant digits, as a double:
//! `0.009` for 9 × 0.001, not the product's `0.009000000000000001`. The
//! rounding moves an instant by less than 5·10⁻¹⁶ of itself, far below any
//! step, and makes the instant the decimal a reader expects; a text output
//! prints it in at most 15 digits and reads back to the same double.
//! Regression: the CSV printed the rounded decimal while NPZ held the
//! product, an ulp apart in 4140 of 30 001 rows.

/// The instants of a grid of step `step`, worked out once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridInstants {
    step: f64,
    /// The step as `mantissa · 10^-decimals` when its shortest decimal has
    /// at most nine digits and it is below 1 (0.0003 is 3·10⁻⁴): then
    /// sample s is the integer s·mantissa over a power of ten, and one
    /// correctly rounded division gives the double nearest the decimal.
    short: Option<(u64, u32)>,
}

/// While s·mantissa is below this, the decimal (s·mantissa)·10⁻ᵈ has at
/// most 15 digits, so it is the product rounded to 15 digits (the product
/// and the step's binary rounding move it by under 4·10⁻¹⁶ of itself, less
/// than half a unit in its 15th digit).
const SHORT_LIMIT: u64 = 1_000_000_000_000_000;

impl GridInstants {
    /// The instants of a grid of step `step` (> 0).
    pub fn new(step: f64) -> Self {
        let short = (step.is_finite() && step > 0.0 && step < 1.0).then(|| short_decimal(step)).flatten();
        GridInstants { step, short }
    }

    /// The step.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Sample `s`'s instant.
    pub fn time(&self, s: usize) -> f64 {
        if let Some((mantissa, decimals)) = self.short
            && let Some(n) = (s as u64).checked_mul(mantissa).filter(|&n| n < SHORT_LIMIT)
        {
            // n < 10¹⁵ and 10^decimals (decimals ≤ 20) are exact doubles;
            // the division is correctly rounded.
            return n as f64 / 10f64.powi(decimals as i32);
        }
        round_to_15_digits(s as f64 * self.step)
    }
}

/// `step` as `mantissa · 10^-decimals` if its shortest decimal has at most
/// nine significant digits and at most 20 decimals.
fn short_decimal(step: f64) -> Option<(u64, u32)> {
    // `{:e}` is the shortest text that reads back to `step`: `2.5e-4`.
    let text = format!("{step:e}");
    let (digits, exponent) = text.split_once('e')?;
    let exponent: i32 = exponent.parse().ok()?;
    let digits: String = digits.chars().filter(char::is_ascii_digit).collect();
    let digits = digits.trim_end_matches('0');
    let digits = if digits.is_empty() { "0" } else { digits };
    if digits.len() > 9 {
        return None;
    }
    let mantissa: u64 = digits.parse().ok()?;
    // value = d₁.d₂…dₙ × 10^exponent = mantissa × 10^(exponent − n + 1)
    let decimals = digits.len() as i32 - 1 - exponent;
    (1..=20).contains(&decimals).then_some((mantissa, decimals as u32))
}

/// `value` rounded to 15 significant digits, as the nearest double.
fn round_to_15_digits(value: f64) -> f64 {
    if !value.is_finite() || value == 0.0 {
        return value;
    }
    format!("{value:.14e}").parse().unwrap_or(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instants_are_the_decimal_multiples_of_the_step() {
        let grid = GridInstants::new(0.001);
        assert_eq!(grid.time(9), 0.009);
        assert_ne!(9.0 * 0.001, 0.009, "the product is an ulp off");
        assert_eq!(grid.time(29_999), 29.999);
        assert_eq!(grid.time(0), 0.0);
        assert_eq!(GridInstants::new(0.00025).time(7), 0.00175);
        assert_eq!(GridInstants::new(0.0003).time(3), 0.0009);
        assert_eq!(GridInstants::new(2.5).time(3), 7.5);
        assert_eq!(GridInstants::new(1.0 / 3.0).time(1), 0.333333333333333);
    }

    /// Both routes (the integer one and the rounding of the product) give
    /// the same instant wherever both apply.
    #[test]
    fn the_integer_route_is_the_rounded_product() {
        for step in [0.001, 0.0003, 0.0001, 0.00025, 0.002, 0.005, 0.01, 1e-5, 1e-6, 3e-7, 0.1, 0.0007] {
            let grid = GridInstants::new(step);
            assert!(grid.short.is_some(), "{step}");
            for s in (0..400_000).step_by(3).chain([10usize.pow(9), 10usize.pow(12) + 7]) {
                let product = round_to_15_digits(s as f64 * step);
                assert_eq!(grid.time(s).to_bits(), product.to_bits(), "{s} × {step}");
            }
        }
    }
}
