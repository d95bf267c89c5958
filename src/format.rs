//! Number formatting and aligned text tables.

use std::fmt::Write as _;

/// `value` with `digits` significant digits, in fixed notation for
/// magnitudes from 10⁻³ to 10⁶ and in scientific notation beyond.
pub(crate) fn significant(value: f64, digits: usize) -> String {
    if value == 0.0 {
        return "0".to_owned();
    }
    if !value.is_finite() {
        return value.to_string();
    }
    let exponent = value.abs().log10().floor() as i32;
    if (-3..6).contains(&exponent) {
        let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
        format!("{value:.decimals$}")
    } else {
        format!("{value:.*e}", digits.saturating_sub(1))
    }
}

/// How a column is aligned.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Align {
    Left,
    Right,
}

/// A text table whose columns are padded to a common width.
pub(crate) struct Table {
    headers: Vec<String>,
    align: Vec<Align>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headers; the first column is left-aligned
    /// (names), the others right-aligned (numbers).
    pub(crate) fn new<S: Into<String>>(headers: impl IntoIterator<Item = S>) -> Self {
        let headers: Vec<String> = headers.into_iter().map(Into::into).collect();
        let align = (0..headers.len()).map(|i| if i == 0 { Align::Left } else { Align::Right }).collect();
        Table { headers, align, rows: Vec::new() }
    }

    /// Sets the alignment of column `column`.
    pub(crate) fn align(mut self, column: usize, align: Align) -> Self {
        self.align[column] = align;
        self
    }

    pub(crate) fn row(&mut self, cells: Vec<String>) {
        assert_eq!(cells.len(), self.headers.len(), "row width");
        self.rows.push(cells);
    }

    pub(crate) fn render(&self, out: &mut String) {
        let widths: Vec<usize> = (0..self.headers.len())
            .map(|column| {
                std::iter::once(&self.headers[column])
                    .chain(self.rows.iter().map(|row| &row[column]))
                    .map(|cell| cell.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |out: &mut String, cells: &[String]| {
            let mut text = String::new();
            for (column, cell) in cells.iter().enumerate() {
                let pad = " ".repeat(widths[column] - cell.chars().count());
                if column > 0 {
                    text.push_str("  ");
                }
                match self.align[column] {
                    Align::Left => {
                        text.push_str(cell);
                        text.push_str(&pad);
                    }
                    Align::Right => {
                        text.push_str(&pad);
                        text.push_str(cell);
                    }
                }
            }
            let _ = writeln!(out, "{}", text.trim_end());
        };
        line(out, &self.headers);
        let rule: Vec<String> = widths.iter().map(|&width| "-".repeat(width)).collect();
        line(out, &rule);
        for row in &self.rows {
            line(out, row);
        }
    }
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
pub(crate) fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// A number for CSV and machine use: the shortest text that reads back as
/// the same f64.
pub(crate) fn exact(value: f64) -> String {
    if value == 0.0 || (1e-5..1e15).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// A time of a uniform grid, `s·step`: to 15 significant digits, so that
/// 9 × 0.001 reads 0.009 rather than 0.009000000000000001 (the two differ
/// by less than one part in 10¹⁵, far below any step).
pub(crate) fn grid_time(value: f64) -> String {
    let rounded: f64 = format!("{value:.14e}").parse().unwrap_or(value);
    exact(rounded)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_switch_to_scientific_outside_the_readable_range() {
        assert_eq!(significant(12.3456, 4), "12.35");
        assert_eq!(significant(-0.0123456, 3), "-0.0123");
        assert_eq!(significant(1.2e6, 3), "1.20e6");
        assert_eq!(significant(3.0e-5, 2), "3.0e-5");
        assert_eq!(significant(0.0, 5), "0");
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

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        assert_eq!(csv_field("body.bounce"), "body.bounce");
        assert_eq!(csv_field("flat wagon, load B"), "\"flat wagon, load B\"");
        assert_eq!(csv_field("a\"b"), "\"a\"\"b\"");
    }
}
