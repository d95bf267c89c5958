//! Tables, typed once and printed in any of four formats.
//!
//! A [`Table`] holds its columns (a header, an alignment, and a LaTeX
//! header of its own where the plain one would not do) and its rows of
//! [`Cell`]s: text naming the user's things, text of railmodal's own, or a
//! number with its [`Precision`]. [`Table::print`] writes it as aligned
//! text, a Markdown table, a LaTeX `tabular` or CSV. Whatever of the user's
//! a cell holds passes [`escape`] for the format, the one place each format's
//! escaping is decided; railmodal's own headers and text are written as
//! they are (a header such as `f [Hz]` means what it says in Markdown too),
//! but CSV quotes every field that needs it.

use std::borrow::Cow;
use std::fmt::Write;

use crate::number::{exact, significant};

/// The formats railmodal writes, every command offering the ones that fit
/// it: the four a [`Table`] prints, JSON, and NumPy archives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Aligned, readable text.
    Text,
    /// A Markdown (GitHub) table.
    Markdown,
    /// A LaTeX `tabular`.
    Latex,
    /// Comma-separated values with a header row.
    Csv,
    /// JSON.
    Json,
    /// A NumPy `.npz` archive.
    Npz,
}

impl Format {
    /// Every format, in the order help lists them.
    pub const ALL: [Format; 6] =
        [Format::Text, Format::Markdown, Format::Latex, Format::Csv, Format::Json, Format::Npz];

    /// The name a command line and a file's extension give it.
    pub fn name(self) -> &'static str {
        match self {
            Format::Text => "text",
            Format::Markdown => "markdown",
            Format::Latex => "latex",
            Format::Csv => "csv",
            Format::Json => "json",
            Format::Npz => "npz",
        }
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// `text` of the user's (a model's name, a description) as `format` shows
/// it literally.
pub fn escape(format: Format, text: &str) -> Cow<'_, str> {
    match format {
        Format::Markdown => Cow::Owned(markdown_escape(text)),
        Format::Latex => Cow::Owned(latex_escape(text)),
        Format::Csv => Cow::Owned(csv_field(text)),
        Format::Text | Format::Json | Format::Npz => Cow::Borrowed(text),
    }
}

/// How a column is aligned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Padded on the right (names).
    Left,
    /// Padded on the left (numbers).
    Right,
}

/// How a number is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// This many significant digits ([`significant`]).
    Significant(usize),
    /// This many decimals, in fixed notation.
    Decimals(usize),
    /// This many decimals of the mantissa, in scientific notation (`1.5e-7`).
    Scientific(usize),
    /// The shortest text that reads back as the same f64 ([`exact`]).
    Exact,
}

/// One cell of a [`Table`].
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text naming the user's things (a body, a description): escaped for
    /// the format.
    Name(String),
    /// railmodal's own text (a unit, a count, `—`), written as it is (CSV
    /// quotes it where it must).
    Plain(String),
    /// A number and how it is written.
    Number(f64, Precision),
    /// Nothing.
    Empty,
}

impl Cell {
    /// A name of the user's.
    pub fn name(text: impl Into<String>) -> Self {
        Cell::Name(text.into())
    }

    /// Text of railmodal's own.
    pub fn plain(text: impl Into<String>) -> Self {
        Cell::Plain(text.into())
    }

    /// `value` to `digits` significant digits.
    pub fn significant(value: f64, digits: usize) -> Self {
        Cell::Number(value, Precision::Significant(digits))
    }

    /// `value` with `decimals` decimals.
    pub fn decimals(value: f64, decimals: usize) -> Self {
        Cell::Number(value, Precision::Decimals(decimals))
    }

    /// `value` in scientific notation, with `decimals` decimals.
    pub fn scientific(value: f64, decimals: usize) -> Self {
        Cell::Number(value, Precision::Scientific(decimals))
    }

    /// `value`, exactly.
    pub fn exact(value: f64) -> Self {
        Cell::Number(value, Precision::Exact)
    }

    /// The cell as `format` writes it.
    fn text(&self, format: Format) -> Cow<'_, str> {
        match self {
            Cell::Name(text) => escape(format, text),
            // Ours needs no escaping but CSV's quoting.
            Cell::Plain(text) if format == Format::Csv => escape(format, text),
            Cell::Plain(text) => Cow::Borrowed(text),
            Cell::Number(value, Precision::Significant(digits)) => Cow::Owned(significant(*value, *digits)),
            Cell::Number(value, Precision::Decimals(decimals)) => Cow::Owned(format!("{value:.decimals$}")),
            Cell::Number(value, Precision::Scientific(decimals)) => {
                Cow::Owned(format!("{value:.decimals$e}"))
            }
            Cell::Number(value, Precision::Exact) => Cow::Owned(exact(*value)),
            Cell::Empty => Cow::Borrowed(""),
        }
    }
}

impl From<usize> for Cell {
    /// A count or an index (a mode's number).
    fn from(value: usize) -> Self {
        Cell::Plain(value.to_string())
    }
}

#[derive(Debug, Clone)]
struct Column {
    header: String,
    latex: Option<String>,
    align: Align,
}

/// A table: columns and rows of [`Cell`]s, printed by [`Table::print`].
#[derive(Debug, Clone)]
pub struct Table {
    columns: Vec<Column>,
    rows: Vec<Vec<Cell>>,
}

impl Table {
    /// A table with these column headers (railmodal's own text); the first
    /// column is left-aligned (names), the others right-aligned (numbers).
    pub fn new<S: Into<String>>(headers: impl IntoIterator<Item = S>) -> Self {
        let columns = headers
            .into_iter()
            .enumerate()
            .map(|(i, header)| Column {
                header: header.into(),
                latex: None,
                align: if i == 0 { Align::Left } else { Align::Right },
            })
            .collect();
        Table { columns, rows: Vec::new() }
    }

    /// Sets the alignment of column `column`.
    pub fn align(mut self, column: usize, align: Align) -> Self {
        self.columns[column].align = align;
        self
    }

    /// Gives column `column` a LaTeX header (`$\omega$ [rad/s]`), written
    /// as it is; without one, the plain header is escaped.
    pub fn latex_header(mut self, column: usize, header: impl Into<String>) -> Self {
        self.columns[column].latex = Some(header.into());
        self
    }

    /// Appends a row: one cell per column.
    ///
    /// # Panics
    /// If the row's width is not the table's.
    pub fn row(&mut self, cells: Vec<Cell>) {
        assert_eq!(cells.len(), self.columns.len(), "row width");
        self.rows.push(cells);
    }

    /// Appends the table as `format` writes it to `out`:
    ///
    /// - text: the headers, a rule of dashes, the rows, columns padded to a
    ///   common width and two spaces apart, no trailing spaces;
    /// - Markdown: `| a | b |` lines, the rule giving each column's
    ///   alignment (`---:` right);
    /// - LaTeX: a `tabular` with a rule above and below the header and one
    ///   at the end;
    /// - CSV: a header row, then the rows.
    ///
    /// # Panics
    /// For JSON and `.npz`, which are not tables of text.
    pub fn print(&self, format: Format, out: &mut String) {
        let cells: Vec<Vec<Cow<'_, str>>> =
            self.rows.iter().map(|row| row.iter().map(|cell| cell.text(format)).collect()).collect();
        match format {
            Format::Text => self.print_text(&cells, out),
            Format::Markdown => {
                let line = |out: &mut String, cells: &mut dyn Iterator<Item = &str>| {
                    out.push('|');
                    for cell in cells {
                        let _ = write!(out, " {cell} |");
                    }
                    out.push('\n');
                };
                line(out, &mut self.columns.iter().map(|column| column.header.as_str()));
                out.push('|');
                for column in &self.columns {
                    out.push_str(if column.align == Align::Right { "---:|" } else { "---|" });
                }
                out.push('\n');
                for row in &cells {
                    line(out, &mut row.iter().map(|cell| cell.as_ref()));
                }
            }
            Format::Latex => {
                let spec: Vec<&str> = self
                    .columns
                    .iter()
                    .map(|column| if column.align == Align::Right { "r" } else { "l" })
                    .collect();
                let _ = writeln!(out, "\\begin{{tabular}}{{{}}}\n\\hline", spec.join(" "));
                let headers: Vec<Cow<'_, str>> = self
                    .columns
                    .iter()
                    .map(|column| match &column.latex {
                        Some(header) => Cow::Borrowed(header.as_str()),
                        None => escape(Format::Latex, &column.header),
                    })
                    .collect();
                let _ = writeln!(out, "{} \\\\\n\\hline", headers.join(" & "));
                for row in &cells {
                    let _ = writeln!(out, "{} \\\\", row.join(" & "));
                }
                out.push_str("\\hline\n\\end{tabular}\n");
            }
            Format::Csv => {
                let headers: Vec<String> =
                    self.columns.iter().map(|column| csv_field(&column.header)).collect();
                let _ = writeln!(out, "{}", headers.join(","));
                for row in &cells {
                    let _ = writeln!(out, "{}", row.join(","));
                }
            }
            Format::Json | Format::Npz => panic!("a table has no {format} form"),
        }
    }

    fn print_text(&self, cells: &[Vec<Cow<'_, str>>], out: &mut String) {
        let widths: Vec<usize> = (0..self.columns.len())
            .map(|column| {
                std::iter::once(self.columns[column].header.as_str())
                    .chain(cells.iter().map(|row| row[column].as_ref()))
                    .map(|cell| cell.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |out: &mut String, cells: &mut dyn Iterator<Item = &str>| {
            let mut text = String::new();
            for (column, cell) in cells.enumerate() {
                let pad = " ".repeat(widths[column] - cell.chars().count());
                if column > 0 {
                    text.push_str("  ");
                }
                match self.columns[column].align {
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
        line(out, &mut self.columns.iter().map(|column| column.header.as_str()));
        let rule: Vec<String> = widths.iter().map(|&width| "-".repeat(width)).collect();
        line(out, &mut rule.iter().map(String::as_str));
        for row in cells {
            line(out, &mut row.iter().map(|cell| cell.as_ref()));
        }
    }
}

/// A CSV field: quoted when it holds a comma, a quote or a line break
/// ([`escape`] for CSV, for the writers that stream CSV rows).
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// `text` for LaTeX's text mode: its special characters escaped.
fn latex_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            _ => out.push(c),
        }
    }
    out
}

/// `text` as Markdown's inline text shows it literally: every ASCII
/// punctuation character with an inline meaning in CommonMark or GitHub's
/// tables (emphasis, code spans, links, raw HTML and entities, strike-out,
/// a table cell's `|`) behind a backslash. Regression: a model named with a
/// backtick closed the heading's code span, and `<img onerror=…>` after it
/// became raw HTML.
fn markdown_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if matches!(
            c,
            '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '|' | '&' | '~' | '!' | '(' | ')' | '$'
        ) {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table with a hostile name, a number of each precision, an empty
    /// cell and a unit, printed four ways.
    fn sample() -> Table {
        let mut table = Table::new(["name", "f [Hz]", "ζ", "x", "unit"])
            .align(4, Align::Left)
            .latex_header(1, "$f$ [Hz]");
        table.row(vec![
            Cell::name("a_b|`c`, \"d\""),
            Cell::significant(1.234_567, 3),
            Cell::decimals(0.05, 4),
            Cell::exact(0.1),
            Cell::plain("m/s²"),
        ]);
        table.row(vec![
            Cell::from(12),
            Cell::scientific(1.5e-7, 1),
            Cell::Empty,
            Cell::exact(2e20),
            Cell::plain("rad"),
        ]);
        table
    }

    fn printed(format: Format) -> String {
        let mut out = String::new();
        sample().print(format, &mut out);
        out
    }

    #[test]
    fn text_pads_each_column_to_its_widest_cell_without_trailing_spaces() {
        assert_eq!(
            printed(Format::Text),
            "name          f [Hz]       ζ     x  unit\n\
             ------------  ------  ------  ----  ----\n\
             a_b|`c`, \"d\"    1.23  0.0500   0.1  m/s²\n\
             12            1.5e-7          2e20  rad\n"
        );
    }

    #[test]
    fn markdown_escapes_the_users_text_and_marks_the_alignment() {
        assert_eq!(
            printed(Format::Markdown),
            "| name | f [Hz] | ζ | x | unit |\n\
             |---|---:|---:|---:|---|\n\
             | a\\_b\\|\\`c\\`, \"d\" | 1.23 | 0.0500 | 0.1 | m/s² |\n\
             | 12 | 1.5e-7 |  | 2e20 | rad |\n"
        );
    }

    #[test]
    fn latex_escapes_the_users_text_and_keeps_its_own_headers() {
        assert_eq!(
            printed(Format::Latex),
            "\\begin{tabular}{l r r r l}\n\\hline\n\
             name & $f$ [Hz] & ζ & x & unit \\\\\n\\hline\n\
             a\\_b|`c`, \"d\" & 1.23 & 0.0500 & 0.1 & m/s² \\\\\n\
             12 & 1.5e-7 &  & 2e20 & rad \\\\\n\
             \\hline\n\\end{tabular}\n"
        );
    }

    #[test]
    fn csv_quotes_what_needs_it_and_writes_numbers_as_their_cells_say() {
        assert_eq!(
            printed(Format::Csv),
            "name,f [Hz],ζ,x,unit\n\"a_b|`c`, \"\"d\"\"\",1.23,0.0500,0.1,m/s²\n12,1.5e-7,,2e20,rad\n"
        );
    }

    #[test]
    #[should_panic(expected = "a table has no json form")]
    fn a_table_is_not_json() {
        printed(Format::Json);
    }

    #[test]
    fn every_format_is_named_once() {
        let names: std::collections::BTreeSet<&str> =
            Format::ALL.iter().map(|format| format.name()).collect();
        assert_eq!(names.len(), Format::ALL.len());
    }

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        assert_eq!(csv_field("body.bounce"), "body.bounce");
        assert_eq!(csv_field("flat wagon, load B"), "\"flat wagon, load B\"");
        assert_eq!(csv_field("a\"b"), "\"a\"\"b\"");
    }

    #[test]
    fn a_name_cannot_open_raw_html_or_close_a_span_in_markdown() {
        assert_eq!(
            markdown_escape("x`<img src=x onerror=alert(1)>"),
            "x\\`\\<img src=x onerror=alert\\(1\\)\\>"
        );
        assert_eq!(markdown_escape("a|b *c* _d_ &amp;"), "a\\|b \\*c\\* \\_d\\_ \\&amp;");
        assert_eq!(markdown_escape("wagon B, load 1"), "wagon B, load 1");
    }
}
