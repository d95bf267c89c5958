//! The one CSV reader of railmodal's inputs (a `ProfileFile`'s points, a
//! measured record): rows of cells, each with its byte range in the text,
//! so that every problem is located at its cell.
//!
//! The dialect is RFC 4180's with what spreadsheets write: `,` between
//! cells; `\n` or `\r\n` ending a row; a UTF-8 byte-order mark skipped; blank
//! rows skipped; an unquoted cell trimmed of spaces and tabs; a quoted cell
//! (`"…"`, leading and trailing spaces around the quotes allowed) may hold
//! commas, line breaks and quotes written twice (`""`), and is taken as
//! written between its quotes. A quote left open runs to the end of the
//! text (the cell then reads as what it holds, and its range says where it
//! began).
//!
//! Not the `csv` crate: its field positions are offsets into the unquoted
//! record it builds, not into the file, and located messages need the
//! file's.

use std::borrow::Cow;
use std::ops::Range;

/// One row: its cells, each with its byte range in the text (a quoted
/// cell's range includes its quotes), and the row's range (without its
/// line end).
#[derive(Clone, Debug, PartialEq)]
pub struct CsvRow<'a> {
    /// The row's bytes, its line end excluded.
    pub span: Range<usize>,
    /// The cells, in order.
    pub cells: Vec<(Cow<'a, str>, Range<usize>)>,
}

/// The rows of `text`, blank ones skipped (a row of one empty cell).
pub fn csv_rows(text: &str) -> CsvRows<'_> {
    let start = if text.starts_with('\u{feff}') { '\u{feff}'.len_utf8() } else { 0 };
    CsvRows { text, at: start }
}

/// The iterator of [`csv_rows`].
#[derive(Clone, Debug)]
pub struct CsvRows<'a> {
    text: &'a str,
    at: usize,
}

impl<'a> Iterator for CsvRows<'a> {
    type Item = CsvRow<'a>;

    fn next(&mut self) -> Option<CsvRow<'a>> {
        let bytes = self.text.as_bytes();
        while self.at < bytes.len() {
            let start = self.at;
            let mut cells = Vec::new();
            let mut at = start;
            // One cell per pass; the row ends at a line end outside quotes.
            let end = loop {
                let (cell, span, next) = cell(self.text, at);
                cells.push((cell, span));
                match bytes.get(next) {
                    Some(b',') => at = next + 1,
                    _ => break next,
                }
            };
            // `end` is at `\n`, at `\r\n`, or at the end of the text.
            let content_end = if bytes.get(end) == Some(&b'\n') && end > start && bytes[end - 1] == b'\r' {
                end - 1
            } else {
                end
            };
            self.at = if end < bytes.len() { end + 1 } else { end };
            let blank =
                cells.len() == 1 && cells[0].0.is_empty() && !bytes[cells[0].1.clone()].contains(&b'"');
            if !blank {
                return Some(CsvRow { span: start..content_end, cells });
            }
        }
        None
    }
}

/// The cell starting at byte `at`: its text, its range, and where it ends
/// (at `,`, at the line end, or at the end of the text).
fn cell(text: &str, at: usize) -> (Cow<'_, str>, Range<usize>, usize) {
    let bytes = text.as_bytes();
    let blank = |b: u8| b == b' ' || b == b'\t';
    let mut begin = at;
    while begin < bytes.len() && blank(bytes[begin]) {
        begin += 1;
    }
    if bytes.get(begin) == Some(&b'"') {
        // Quoted: up to the closing quote, `""` standing for one.
        let mut close = begin + 1;
        let mut doubled = false;
        loop {
            match bytes[close..].iter().position(|&b| b == b'"') {
                Some(offset) if bytes.get(close + offset + 1) == Some(&b'"') => {
                    close += offset + 2;
                    doubled = true;
                }
                Some(offset) => {
                    close += offset;
                    break;
                }
                None => {
                    close = bytes.len();
                    break;
                }
            }
        }
        let inner = &text[begin + 1..close];
        let value = if doubled { Cow::Owned(inner.replace("\"\"", "\"")) } else { Cow::Borrowed(inner) };
        let after = (close + 1).min(bytes.len());
        // Spaces may follow the closing quote; anything else up to the
        // next separator belongs to the cell as written.
        let mut next = after;
        while next < bytes.len() && blank(bytes[next]) {
            next += 1;
        }
        if next < bytes.len() && !matches!(bytes[next], b',' | b'\n' | b'\r') {
            let end = separator(bytes, next);
            return (Cow::Borrowed(text[begin..end].trim_end_matches('\r').trim()), begin..end, end);
        }
        let next = if bytes.get(next) == Some(&b'\r') && bytes.get(next + 1) == Some(&b'\n') {
            next + 1
        } else {
            next
        };
        return (value, begin..after, next);
    }
    let end = separator(bytes, begin);
    let raw = &text[begin..end];
    let trimmed = raw.trim_end_matches('\r').trim_end_matches([' ', '\t']);
    (Cow::Borrowed(trimmed), begin..begin + trimmed.len(), end)
}

/// The first `,` or `\n` at or after `from` (or the end).
fn separator(bytes: &[u8], from: usize) -> usize {
    bytes[from..].iter().position(|&b| b == b',' || b == b'\n').map_or(bytes.len(), |offset| from + offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells<'a>(rows: &[CsvRow<'a>]) -> Vec<Vec<String>> {
        rows.iter().map(|row| row.cells.iter().map(|(cell, _)| cell.to_string()).collect()).collect()
    }

    /// Unquoted cells trimmed, with their ranges; CRLF and LF; a BOM and
    /// blank rows skipped.
    #[test]
    fn plain_rows_and_their_cells_are_located() {
        let text = "\u{feff}t, a.b\r\n\r\n0.5 ,1e-3\n\n  \n1,2";
        let rows: Vec<CsvRow<'_>> = csv_rows(text).collect();
        assert_eq!(cells(&rows), [vec!["t", "a.b"], vec!["0.5", "1e-3"], vec!["1", "2"]]);
        let at = |row: usize, cell: usize| &text[rows[row].cells[cell].1.clone()];
        assert_eq!((at(0, 0), at(0, 1), at(1, 0), at(1, 1), at(2, 1)), ("t", "a.b", "0.5", "1e-3", "2"));
        assert_eq!(&text[rows[1].span.clone()], "0.5 ,1e-3");
        assert_eq!(&text[rows[0].span.clone()], "t, a.b");
    }

    /// Quoted cells hold commas, doubled quotes and line breaks; their
    /// ranges include the quotes; an empty cell stays a cell.
    #[test]
    fn quoted_cells_hold_separators() {
        let text = "\"t\",\"body.bounce, left\"\n\"say \"\"hi\"\"\",x\n\"two\nlines\" , 3\n,\n";
        let rows: Vec<CsvRow<'_>> = csv_rows(text).collect();
        assert_eq!(
            cells(&rows),
            [vec!["t", "body.bounce, left"], vec!["say \"hi\"", "x"], vec!["two\nlines", "3"], vec!["", ""]]
        );
        assert_eq!(&text[rows[0].cells[1].1.clone()], "\"body.bounce, left\"");
        assert_eq!(&text[rows[2].cells[0].1.clone()], "\"two\nlines\"");
        assert_eq!(&text[rows[2].span.clone()], "\"two\nlines\" , 3");
    }

    /// A quote left open runs to the end; text after a closing quote is
    /// kept as written; nothing panics on odd input.
    #[test]
    fn odd_quoting_is_read_as_written() {
        let rows: Vec<CsvRow<'_>> = csv_rows("a,\"open\n1,2").collect();
        assert_eq!(cells(&rows), [vec!["a", "open\n1,2"]]);
        let rows: Vec<CsvRow<'_>> = csv_rows("\"1\"2,3\n").collect();
        assert_eq!(cells(&rows), [vec!["\"1\"2", "3"]]);
        for text in ["", "\"", ",", "\r\n", "\"\"", "a\r", "\u{feff}", "\"a\"\r\n"] {
            let _: Vec<CsvRow<'_>> = csv_rows(text).collect();
        }
        assert_eq!(cells(&csv_rows("\"a\"\r\nb").collect::<Vec<_>>()), [vec!["a"], vec!["b"]]);
    }
}
