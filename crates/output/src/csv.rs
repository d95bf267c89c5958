//! CSV rows of numbers, written at the speed of the formatter.
//!
//! A response's CSV is millions of numbers, and what surrounded each one's
//! formatting cost as much as the formatting: a call into the C library
//! to copy a text of some length, and a hash of the value to find an
//! earlier copy of its text in the row. [`CsvText`] writes each number in
//! place, moving it in a few fixed-size pieces, and finds the columns that
//! repeat an earlier column once per block, not once per number.

use faer::MatRef;

use crate::number::{GridClock, NUMBER_ROOM, write_exact};

/// CSV text as bytes. A number is written into [`NUMBER_ROOM`] bytes
/// appended to the text (one vector store: they are in cache, unlike a
/// zeroed reserve ahead of the text) and cut back to its length.
///
/// A block's column that repeats an earlier column throughout the block,
/// bit for bit, copies that column's text in each row instead of formatting
/// it again: a symmetric wagon's left and right wheels, the rails' heights
/// under them, a sensor on a body's centre and the body's own bounce, about
/// half the numbers of the wagon's channels. The same bits are the same
/// text, so the bytes are those of [`crate::number::push_exact`] by
/// construction.
#[derive(Debug, Default)]
pub struct CsvText {
    bytes: Vec<u8>,
    /// Per column of the current block: the earlier column it repeats.
    sources: Vec<Option<usize>>,
    /// Per column of the current block: a key of its bits.
    keys: Vec<(u64, u64)>,
    /// Per column: where its text in the current row starts, and its length.
    spans: Vec<(usize, usize)>,
}

impl CsvText {
    /// Empty text with room for `bytes` of it.
    pub fn with_capacity(bytes: usize) -> Self {
        CsvText { bytes: Vec::with_capacity(bytes), ..CsvText::default() }
    }

    /// Empties the text, keeping its memory.
    pub fn clear(&mut self) {
        self.bytes.clear();
    }

    /// The text's bytes.
    pub fn as_bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// The text's bytes, the text gone.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }

    /// The text's bytes, `empty` taking their place (the text then empty).
    pub fn take_bytes(&mut self, mut empty: Vec<u8>) -> Vec<u8> {
        empty.clear();
        std::mem::replace(&mut self.bytes, empty)
    }

    /// Appends `text` as it is (a header, a quoted name).
    pub fn push_str(&mut self, text: &str) {
        self.bytes.extend_from_slice(text.as_bytes());
    }

    /// Appends one byte (a separator, a line break).
    pub fn push_byte(&mut self, byte: u8) {
        self.bytes.push(byte);
    }

    /// `value` as [`crate::number::push_exact`] writes it.
    pub fn number(&mut self, value: f64) {
        let start = self.bytes.len();
        let length = write_exact(self.room(), value);
        self.bytes.truncate(start + length);
    }

    /// Sample `s`'s time on `clock`'s grid.
    pub fn grid_time(&mut self, clock: &GridClock, s: usize) {
        let start = self.bytes.len();
        let length = clock.write(self.room(), s);
        self.bytes.truncate(start + length);
    }

    /// One CSV line per row of `values`: `lead(self, row)` writes what
    /// comes before the numbers (the time, a limit), then each number after
    /// a comma, then a line break.
    pub fn rows(&mut self, values: MatRef<'_, f64>, mut lead: impl FnMut(&mut CsvText, usize)) {
        self.find_repeated_columns(values);
        for row in 0..values.nrows() {
            lead(self, row);
            for c in 0..values.ncols() {
                self.bytes.push(b',');
                let start = self.bytes.len();
                match self.sources[c] {
                    Some(source) => {
                        // The earlier text and the room after it move in
                        // one piece of fixed size; the text's length counts.
                        let (from, length) = self.spans[source];
                        self.room();
                        self.bytes.copy_within(from..from + NUMBER_ROOM, start);
                        self.bytes.truncate(start + length);
                    }
                    None => self.number(values[(row, c)]),
                }
                self.spans[c] = (start, self.bytes.len() - start);
            }
            self.bytes.push(b'\n');
        }
    }

    /// Which columns of `values` repeat an earlier one in every row, bit for
    /// bit: a column is compared in full only with the earlier columns of
    /// its key (the wrapping sum and the exclusive or of its bits, which
    /// have no chain of multiplications from row to row, unlike a hash,
    /// and so cost a fraction of the rows' formatting).
    fn find_repeated_columns(&mut self, values: MatRef<'_, f64>) {
        let columns = values.ncols();
        self.sources.clear();
        self.keys.clear();
        self.spans.clear();
        self.spans.resize(columns, (0, 0));
        for c in 0..columns {
            let key = values.col(c).iter().fold((0u64, 0u64), |(sum, xor), value| {
                (sum.wrapping_add(value.to_bits()), xor ^ value.to_bits())
            });
            let same = |d: usize| {
                values.col(c).iter().zip(values.col(d).iter()).all(|(a, b)| a.to_bits() == b.to_bits())
            };
            // The earliest equal column has no source of its own.
            let source = (0..c).find(|&d| self.sources[d].is_none() && self.keys[d] == key && same(d));
            self.keys.push(key);
            self.sources.push(source);
        }
    }

    /// [`NUMBER_ROOM`] bytes appended to the text, to be cut back.
    fn room(&mut self) -> &mut [u8; NUMBER_ROOM] {
        let start = self.bytes.len();
        self.bytes.extend_from_slice(&[0; NUMBER_ROOM]);
        (&mut self.bytes[start..]).try_into().expect("the room is NUMBER_ROOM long")
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::Strategy as _;

    use super::*;
    use crate::number::push_exact;

    proptest::proptest! {
        /// Rows through `CsvText` are the rows `push_exact` writes, one
        /// number after another: numbers drawn from few, so that columns
        /// repeat one another in every row, in some rows or in none, zeros
        /// of both signs, NaN and infinities among them; each row after a
        /// lead of its own (a time), and the text growing from nothing
        /// across blocks written one after another.
        #[test]
        fn rows_are_the_rows_push_exact_writes(
            blocks in proptest::collection::vec(
                (1usize..6).prop_flat_map(|rows| proptest::collection::vec(
                    proptest::collection::vec(
                        proptest::sample::select(vec![
                            0.1, -0.1, 1.0 / 3.0, 1e-7, 2.5e20, 0.0, -0.0, f64::NAN, f64::INFINITY,
                            16854.214277098887, -1.2345678901234567e-300,
                        ]),
                        rows,
                    ),
                    0..9,
                )),
                1..4,
            ),
            repeats in proptest::collection::vec((0usize..9, 0usize..9), 0..6),
        ) {
            let mut text = CsvText::default();
            let mut direct = String::new();
            for (b, mut columns) in blocks.into_iter().enumerate() {
                // Whole columns repeating earlier ones.
                for &(to, from) in &repeats {
                    if from < to && to < columns.len() {
                        columns[to] = columns[from].clone();
                    }
                }
                let rows = columns.first().map_or(1, Vec::len);
                let values = faer::Mat::from_fn(rows, columns.len(), |r, c| columns[c][r]);
                text.rows(values.as_ref(), |text, row| text.push_str(&format!("t{b}.{row}")));
                for row in 0..rows {
                    direct.push_str(&format!("t{b}.{row}"));
                    for column in &columns {
                        direct.push(',');
                        push_exact(&mut direct, column[row]);
                    }
                    direct.push('\n');
                }
            }
            proptest::prop_assert_eq!(String::from_utf8(text.into_bytes()).ok(), Some(direct));
        }
    }

    #[test]
    fn a_cleared_text_is_written_over_and_grows_again() {
        let mut text = CsvText::with_capacity(8);
        text.push_str("a long line that outgrows the room");
        text.clear();
        text.number(0.5);
        text.push_byte(b',');
        text.number(-1e-300);
        assert_eq!(text.as_bytes(), b"0.5,-1e-300");
    }
}
