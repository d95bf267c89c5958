//! Numbers as text: the shortest exact text of an f64 (CSV, machine use),
//! significant digits (tables), and a grid's instants as their decimal
//! multiples.

use std::fmt::Write;

/// `value` with `digits` significant digits, in fixed notation for
/// magnitudes from 10⁻³ to 10⁶ and in scientific notation beyond.
pub fn significant(value: f64, digits: usize) -> String {
    if value == 0.0 {
        return "0".to_owned();
    }
    if !value.is_finite() {
        return value.to_string();
    }
    // The exponent after rounding to `digits` (9.99996 to 4 digits is
    // 1.000e1, 999 999.7 to 5 is 1.0000e6): it decides fixed or
    // scientific and the decimals, so that rounding up across a power of
    // ten neither gains a digit ("10.0000" for "10.000") nor leaves the
    // fixed range unnoticed ("1000000").
    let scientific = format!("{value:.*e}", digits.saturating_sub(1));
    let exponent: i32 = scientific.rsplit('e').next().and_then(|e| e.parse().ok()).unwrap_or(0);
    if (-3..6).contains(&exponent) {
        let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
        format!("{value:.decimals$}")
    } else {
        scientific
    }
}

/// A number for CSV and machine use: the shortest text that reads back as
/// the same f64, in decimal notation for magnitudes from 10⁻⁵ to 10¹⁵ and
/// in scientific notation (`1.5e-7`, `2e20`) beyond.
pub fn exact(value: f64) -> String {
    let mut out = String::new();
    push_exact(&mut out, value);
    out
}

/// [`exact`], appended to `out` without allocating.
pub fn push_exact(out: &mut String, value: f64) {
    let mut room = [0; NUMBER_ROOM];
    let length = write_exact(&mut room, value);
    out.push_str(ascii(&room[..length]));
}

/// The room a number's text is written into: the longest text
/// [`write_exact`] and [`GridClock::write`] write is 24 bytes (a sign, 17
/// digits, a point and `e-324`; or `-0.0000` and 17 digits), and the rest
/// lets a text be moved in whole 8-byte pieces.
pub const NUMBER_ROOM: usize = 32;

/// [`exact`]'s text at the start of `room`; returns its length. The digits
/// come from zmij's shortest round-trip conversion (the one serde_json
/// uses), laid out as Rust's `{}`/`{:e}` would lay out the same digits, so
/// the text is what `format!` gave before, byte for byte, at a fraction of
/// the cost.
pub fn write_exact(room: &mut [u8; NUMBER_ROOM], value: f64) -> usize {
    if !value.is_finite() {
        let text: &[u8] = if value.is_nan() {
            b"NaN"
        } else if value > 0.0 {
            b"inf"
        } else {
            b"-inf"
        };
        return copy_short(room, text);
    }
    if value == 0.0 {
        return copy_short(room, if value.is_sign_negative() { b"-0" } else { b"0" });
    }
    let decimal_notation = (1e-5..1e15).contains(&value.abs());
    if may_be_a_tie(value) {
        let mut writer = RoomWriter { room, length: 0 };
        let written = if decimal_notation { write!(writer, "{value}") } else { write!(writer, "{value:e}") };
        debug_assert!(written.is_ok(), "{value:e} outgrew its room");
        return writer.length;
    }
    let whole = value == value.trunc();
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(value);
    if decimal_notation {
        // zmij writes the decimal notation Rust's `{}` writes for decimal
        // exponents −5 to 15, except that it marks whole numbers with `.0`.
        // Whether a double is below 10⁻⁵ or 10¹⁵ and whether its shortest
        // decimal is, agree (each boundary is its own shortest decimal).
        // Whole is judged on the value, not by reading the text's last two
        // bytes back (a load that waits for zmij's wide stores: an eighth
        // of a CSV's time).
        let text = text.as_bytes();
        copy_short(room, if whole { &text[..text.len() - 2] } else { text })
    } else {
        let mut writer = RoomWriter { room, length: 0 };
        let written = Decimal::parse(text).write(&mut writer);
        debug_assert!(written.is_ok(), "{value:e} outgrew its room");
        writer.length
    }
}

/// `text` (at most 24 bytes) at the start of `room`, in overlapping 8- or
/// 4-byte moves rather than a copy of variable length (a call into the C
/// library's `memmove` for every number). Returns its length.
#[inline(always)]
fn copy_short(room: &mut [u8; NUMBER_ROOM], text: &[u8]) -> usize {
    let length = text.len();
    debug_assert!(length <= 24, "a number's text of {length} bytes");
    if length >= 8 {
        room[..8].copy_from_slice(&text[..8]);
        if length > 16 {
            room[8..16].copy_from_slice(&text[8..16]);
        }
        room[length - 8..length].copy_from_slice(&text[length - 8..]);
    } else if length >= 4 {
        room[..4].copy_from_slice(&text[..4]);
        room[length - 4..length].copy_from_slice(&text[length - 4..]);
    } else {
        for (to, &from) in room.iter_mut().zip(text) {
            *to = from;
        }
    }
    length
}

/// A number's text as `&str`: every byte this module writes is ASCII.
fn ascii(bytes: &[u8]) -> &str {
    std::str::from_utf8(bytes).expect("a number's text is ASCII")
}

/// `write!` into a number's room. A text longer than the room is a bug
/// here (none is longer than 24 bytes), reported as `fmt::Error`.
struct RoomWriter<'a> {
    room: &'a mut [u8; NUMBER_ROOM],
    length: usize,
}

impl std::fmt::Write for RoomWriter<'_> {
    fn write_str(&mut self, text: &str) -> std::fmt::Result {
        let end = self.length + text.len();
        self.room.get_mut(self.length..end).ok_or(std::fmt::Error)?.copy_from_slice(text.as_bytes());
        self.length = end;
        Ok(())
    }
}

/// Whether two shortest decimals may lie equally close to `value`: zmij
/// then picks the even one and Rust's `format!` the one away from zero,
/// so `format!` decides. A tie needs the exact binary value to have at
/// most 18 significant decimal digits (a shortest candidate of ≤ 17 and a
/// final 5), which only numbers with few significant bits, or few bits
/// after the binary point, have (0.5, 3.0, 7.9e14…); a computed response
/// almost never. The digit count of odd·2^(−f) is bounded below from its
/// bit length: log₁₀(odd·5^f) ≥ (bits − 1)·log₁₀2 + f·log₁₀5.
fn may_be_a_tie(value: f64) -> bool {
    let bits = value.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, exponent) =
        if biased == 0 { (fraction, -1074) } else { (fraction | (1 << 52), biased - 1075) };
    if mantissa == 0 {
        return true;
    }
    let zeros = i64::from(mantissa.trailing_zeros());
    let odd_bits = 64 - i64::from(mantissa.leading_zeros()) - zeros;
    // value = odd · 2^(exponent + zeros)
    let power = exponent + zeros;
    // A lower bound on log₁₀ of the exact value's significand; the margin
    // of 0.01 is far above the rounding of these products.
    use std::f64::consts::LOG10_2;
    let digits = if power >= 0 {
        (odd_bits - 1 + power) as f64 * LOG10_2
    } else {
        (odd_bits - 1) as f64 * LOG10_2 + (-power) as f64 * (1.0 - LOG10_2)
    };
    digits < 18.01
}

/// [`write_grid_time`] into a new string.
#[cfg(test)]
pub fn grid_time(value: f64) -> String {
    let mut room = [0; NUMBER_ROOM];
    let length = write_grid_time(&mut room, value);
    ascii(&room[..length]).to_owned()
}

/// A time of a uniform grid, `s·step`, at the start of `room` (its length
/// returned): to 15 significant digits, so that 9 × 0.001 reads 0.009
/// rather than 0.009000000000000001 (the two differ by less than one part
/// in 10¹⁵, far below any step), then laid out as [`write_exact`] lays out
/// numbers.
///
/// The rounding to 15 digits is done on the shortest digits, which is
/// exact except at one case: rounding the exact binary value and rounding
/// its shortest decimal S agree unless a 15-digit midpoint B lies between
/// them, and B cannot, because a 16-digit B inside the value's rounding
/// interval would be a shorter (or, with 16 digits, a closer) candidate
/// than S. Only when S is itself that midpoint (16 digits ending in 5) is
/// the binary value rounded directly.
pub fn write_grid_time(room: &mut [u8; NUMBER_ROOM], value: f64) -> usize {
    if !value.is_finite() || value == 0.0 {
        return write_exact(room, value);
    }
    let mut buffer = zmij::Buffer::new();
    let mut decimal = Decimal::parse(buffer.format_finite(value));
    if decimal.len > 15 {
        if may_be_a_tie(value) || (decimal.len == 16 && decimal.digits[15] == b'5') {
            let mut writer = RoomWriter { room, length: 0 };
            let written = write!(writer, "{value:.14e}");
            debug_assert!(written.is_ok(), "{value:e} outgrew its room");
            let rounded: f64 = ascii(&writer.room[..writer.length]).parse().unwrap_or(value);
            return write_exact(room, rounded);
        }
        decimal.round_to_15();
    }
    let mut writer = RoomWriter { room, length: 0 };
    let written = decimal.write(&mut writer);
    debug_assert!(written.is_ok(), "{value:e} outgrew its room");
    writer.length
}

/// The times of one uniform grid as [`write_grid_time`] writes them, from
/// integers: where the step's shortest decimal is m·10⁻ᵈ (0.0003 is 3·10⁻⁴)
/// with m of at most nine digits, sample s is at the decimal (s·m)·10⁻ᵈ,
/// and while s·m has at most 15 digits, rounding s·step to 15 significant
/// digits gives exactly that decimal (the product and the step's binary
/// rounding move it by under 4·10⁻¹⁶ of itself, less than half a unit in
/// its 15th digit): the text is s·m's digits with the point put in. Other
/// steps and times (scientific notation, more digits) are
/// [`write_grid_time`]'s.
#[derive(Debug, Clone, Copy)]
pub struct GridClock {
    step: f64,
    /// The step as `mantissa · 10^-decimals`, if it is short.
    short: Option<(u64, u32)>,
}

impl GridClock {
    /// The clock of a grid of instants `s · step`.
    pub fn new(step: f64) -> Self {
        let mut buffer = zmij::Buffer::new();
        let short = (step.is_finite() && step > 0.0)
            .then(|| Decimal::parse(buffer.format_finite(step)))
            .filter(|decimal| decimal.len <= 9 && decimal.exponent < 0 && decimal.exponent > -12)
            .map(|decimal| {
                let digits = &decimal.digits[..decimal.len];
                let mantissa = digits.iter().fold(0u64, |n, &digit| 10 * n + u64::from(digit - b'0'));
                // value = 0.d₁…dₙ × 10^(exponent + 1) = mantissa × 10^(exponent + 1 − n)
                (mantissa, (decimal.len as i32 - 1 - decimal.exponent) as u32)
            });
        GridClock { step, short }
    }

    /// Sample `s`'s time at the start of `room`; returns its length.
    pub fn write(&self, room: &mut [u8; NUMBER_ROOM], s: usize) -> usize {
        const LARGEST: u64 = 1_000_000_000_000_000;
        if let Some((mantissa, decimals)) = self.short
            && let Some(n) = (s as u64).checked_mul(mantissa).filter(|&n| n < LARGEST)
            // At least 10⁻⁵, below which the layout is scientific.
            && (decimals <= 5 || n >= 10u64.pow(decimals - 5) || n == 0)
        {
            // n's digits, right-aligned, zero-padded to one before the point.
            let decimals = decimals as usize;
            let mut digits = [b'0'; 24];
            let (mut rest, mut first) = (n, digits.len());
            while rest > 0 {
                first -= 1;
                digits[first] = b'0' + (rest % 10) as u8;
                rest /= 10;
            }
            let first = first.min(digits.len() - decimals - 1);
            let (whole, fraction) = digits[first..].split_at(digits.len() - first - decimals);
            let length = copy_short(room, whole);
            let fraction =
                &fraction[..fraction.iter().rposition(|&digit| digit != b'0').map_or(0, |last| last + 1)];
            if fraction.is_empty() {
                return length;
            }
            room[length] = b'.';
            room[length + 1..length + 1 + fraction.len()].copy_from_slice(fraction);
            return length + 1 + fraction.len();
        }
        write_grid_time(room, s as f64 * self.step)
    }
}

/// A finite number as ±0.d₁d₂…dₙ × 10^(exponent + 1): significant digits
/// without leading or trailing zeros (none for zero).
struct Decimal {
    negative: bool,
    digits: [u8; 20],
    len: usize,
    /// The power of ten of the first digit.
    exponent: i32,
}

impl Decimal {
    /// Reads zmij's text (`-0.00123`, `1.5e+16`, `123.0`).
    fn parse(text: &str) -> Self {
        let bytes = text.as_bytes();
        let negative = bytes.first() == Some(&b'-');
        let mut decimal = Decimal { negative, digits: [0; 20], len: 0, exponent: 0 };
        let mut before_point: i32 = 0;
        let mut seen_point = false;
        let mut leading_zeros: i32 = 0;
        let mut scientific: i32 = 0;
        let mut index = usize::from(negative);
        while index < bytes.len() {
            match bytes[index] {
                b'.' => seen_point = true,
                b'e' => {
                    scientific = text[index + 1..].parse().unwrap_or(0);
                    break;
                }
                digit => {
                    if !seen_point {
                        before_point += 1;
                    }
                    if decimal.len == 0 && digit == b'0' {
                        leading_zeros += 1;
                    } else {
                        decimal.digits[decimal.len] = digit;
                        decimal.len += 1;
                    }
                }
            }
            index += 1;
        }
        while decimal.len > 0 && decimal.digits[decimal.len - 1] == b'0' {
            decimal.len -= 1;
        }
        decimal.exponent = before_point - 1 - leading_zeros + scientific;
        decimal
    }

    /// Rounds to 15 significant digits, half up (the midpoint itself is
    /// left to the caller), and drops the trailing zeros.
    fn round_to_15(&mut self) {
        let up = self.digits[15] >= b'5';
        self.len = 15;
        if up {
            let mut position = 15;
            loop {
                if position == 0 {
                    self.digits[0] = b'1';
                    self.len = 1;
                    self.exponent += 1;
                    return;
                }
                position -= 1;
                if self.digits[position] == b'9' {
                    self.digits[position] = b'0';
                } else {
                    self.digits[position] += 1;
                    break;
                }
            }
        }
        while self.len > 0 && self.digits[self.len - 1] == b'0' {
            self.len -= 1;
        }
    }

    /// `{}` between 10⁻⁵ and 10¹⁵, `{:e}` beyond, as [`exact`] lays out.
    /// (A [`RoomWriter`] never fails: no text is longer than its room.)
    fn write(&self, out: &mut impl Write) -> std::fmt::Result {
        // Every byte is an ASCII digit.
        let text = |range: std::ops::Range<usize>| ascii(&self.digits[range]);
        if self.negative {
            out.write_char('-')?;
        }
        if self.len == 0 {
            out.write_char('0')
        } else if (-5..15).contains(&self.exponent) {
            if self.exponent >= 0 {
                let whole = self.exponent as usize + 1;
                if self.len <= whole {
                    out.write_str(text(0..self.len))?;
                    (self.len..whole).try_for_each(|_| out.write_char('0'))
                } else {
                    out.write_str(text(0..whole))?;
                    out.write_char('.')?;
                    out.write_str(text(whole..self.len))
                }
            } else {
                out.write_str("0.")?;
                (1..-self.exponent).try_for_each(|_| out.write_char('0'))?;
                out.write_str(text(0..self.len))
            }
        } else {
            out.write_str(text(0..1))?;
            if self.len > 1 {
                out.write_char('.')?;
                out.write_str(text(1..self.len))?;
            }
            write!(out, "e{}", self.exponent)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_up_to_a_power_of_ten_keeps_the_significant_digits() {
        // 10 mm of rise computed as 9.999999999999998 or 10.000000000000002
        // prints the same.
        assert_eq!(significant(9.999999999999998, 5), "10.000");
        assert_eq!(significant(10.000000000000002, 5), "10.000");
        assert_eq!(significant(-9.99996, 5), "-10.000");
        assert_eq!(significant(0.0099999999, 4), "0.01000");
        assert_eq!(significant(9.9994, 5), "9.9994");
    }

    #[test]
    fn significant_digits_switch_to_scientific_outside_the_readable_range() {
        assert_eq!(significant(12.3456, 4), "12.35");
        assert_eq!(significant(-0.0123456, 3), "-0.0123");
        assert_eq!(significant(1.2e6, 3), "1.20e6");
        assert_eq!(significant(3.0e-5, 2), "3.0e-5");
        assert_eq!(significant(0.0, 5), "0");
        // Rounding up across a power of ten keeps the digits and the range.
        assert_eq!(significant(9.99996, 5), "10.000");
        assert_eq!(significant(10.00002, 5), "10.000");
        assert_eq!(significant(0.00099996, 3), "0.00100");
        assert_eq!(significant(999_999.7, 5), "1.0000e6");
        assert_eq!(significant(99_999.7, 5), "100000");
    }

    #[test]
    fn exact_numbers_read_back_bit_for_bit() {
        for value in [0.1, -1.0 / 3.0, 1.2e6, 5e-324, 9000.0] {
            assert_eq!(exact(value).parse::<f64>().ok(), Some(value));
        }
    }

    #[test]
    fn grid_times_read_as_their_decimal_multiples() {
        assert_eq!(grid_time(9.0 * 0.001), "0.009");
        assert_eq!(grid_time(13.0 * 0.001), "0.013");
        assert_eq!(grid_time(29_999.0 * 0.001), "29.999");
        assert_eq!(grid_time(0.0), "0");
        assert_eq!(grid_time(1.0 / 3.0), "0.333333333333333");
    }

    /// What `exact` was before it wrote zmij's digits itself: the text
    /// every CSV and record printed, which must not change.
    fn exact_by_format(value: f64) -> String {
        if value == 0.0 || (1e-5..1e15).contains(&value.abs()) {
            format!("{value}")
        } else {
            format!("{value:e}")
        }
    }

    fn grid_time_by_format(value: f64) -> String {
        exact_by_format(format!("{value:.14e}").parse().unwrap_or(value))
    }

    #[test]
    fn exact_text_is_the_text_format_gave_at_the_edges() {
        let edges = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-5,
            9.999999999999999e-6,
            1e15,
            999999999999999.9,
            1e16,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            0.1 + 0.2,
            123.0,
            1e14,
            1.5e-7,
            100.0,
            1e21,
            1e22,
            1e23,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for value in edges {
            assert_eq!(exact(value), exact_by_format(value), "{value:e}");
            assert_eq!(exact(-value), exact_by_format(-value), "{:e}", -value);
        }
        // Whole numbers of every size in the decimal range, and their
        // neighbours (whole is judged on the value, not the text).
        for exponent in 0..15 {
            let whole = 10f64.powi(exponent) * 7.0;
            for value in [
                whole,
                whole + 1.0,
                whole - 1.0,
                f64::from_bits(whole.to_bits() + 1),
                2f64.powi(exponent * 3),
            ] {
                assert_eq!(exact(value), exact_by_format(value), "{value:e}");
                assert_eq!(exact(-value), exact_by_format(-value), "{:e}", -value);
            }
        }
    }

    #[test]
    fn grid_times_are_the_text_format_gave_on_every_grid_of_common_steps() {
        // The fixtures' and users' steps, over long grids: every kind of
        // 16- and 17-digit product occurs.
        for step in [0.001, 0.0003, 0.0001, 0.00025, 0.002, 0.005, 0.01, 1e-5, 0.1, 1.0 / 3.0, 0.0007] {
            for s in (0..200_000).step_by(7) {
                let t = s as f64 * step;
                assert_eq!(grid_time(t), grid_time_by_format(t), "{s} × {step}");
            }
        }
        // The clock's integer path gives the same text.
        for step in [
            0.001,
            0.0003,
            0.0001,
            0.00025,
            0.002,
            0.005,
            0.01,
            1e-5,
            1e-6,
            3e-7,
            0.1,
            1.0 / 3.0,
            0.0007,
            2.5,
            1.0,
            10.0,
        ] {
            let clock = GridClock::new(step);
            let instants = railmodal_model::GridInstants::new(step);
            for s in (0..400_000).step_by(3).chain([10usize.pow(9), 10usize.pow(12) + 7, 10usize.pow(15) / 3])
            {
                let mut room = [0; NUMBER_ROOM];
                let length = clock.write(&mut room, s);
                assert_eq!(ascii(&room[..length]), grid_time(s as f64 * step), "{s} × {step}");
                // The text reads back to the instant every other output holds.
                let read: f64 = ascii(&room[..length]).parse().expect("a number");
                assert_eq!(read.to_bits(), instants.time(s).to_bits(), "{s} × {step}");
            }
        }
        // Midpoints: 16 significant digits ending in 5.
        for value in [1234567890123455.0, 0.1000000000000005, 2.000000000000005, 8.000000000000005e-3] {
            assert_eq!(grid_time(value), grid_time_by_format(value), "{value:e}");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(20_000))]
        /// Any bit pattern at all (subnormals, huge, tiny, negative).
        #[test]
        fn exact_text_is_the_text_format_gave_for_any_double(bits in proptest::prelude::any::<u64>()) {
            let value = f64::from_bits(bits);
            proptest::prop_assert_eq!(exact(value), exact_by_format(value));
            proptest::prop_assert_eq!(grid_time(value), grid_time_by_format(value));
        }

        /// Values of the sizes responses have, where the decimal layout
        /// and its switch to scientific notation are decided.
        #[test]
        fn exact_text_is_the_text_format_gave_for_response_sized_values(
            mantissa in 1.0f64..10.0, exponent in -22i32..22, negative in proptest::prelude::any::<bool>()
        ) {
            let value = mantissa * 10f64.powi(exponent) * if negative { -1.0 } else { 1.0 };
            proptest::prop_assert_eq!(exact(value), exact_by_format(value));
            proptest::prop_assert_eq!(grid_time(value), grid_time_by_format(value));
        }
    }
}
