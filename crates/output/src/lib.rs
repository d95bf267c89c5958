//! # railmodal-output
//!
//! What railmodal writes, for every front end: the bytes of its formats and
//! the way they reach a file.
//!
//! - [`number`]: the shortest exact text of an f64 ([`number::exact`]),
//!   significant digits for tables, a grid's instants as their decimal
//!   multiples ([`number::GridClock`]);
//! - [`table`]: [`Format`], the one list of formats, and tables of typed
//!   cells printed as text, Markdown, LaTeX or CSV, the user's text escaped
//!   for each by [`table::escape`];
//! - [`CsvText`]: CSV rows of numbers written in place, at the speed of the
//!   formatter;
//! - [`json`]: a report's JSON ([`json::pretty`]) and [`JsonColumns`], a
//!   response's columnar JSON streamed in bounded memory (a spill file
//!   beside the output);
//! - [`render`]: each report in the formats its command offers, text and
//!   tables through [`table`];
//! - [`NpzWriter`] and [`npz()`]: NumPy `.npz` archives, streamed or in
//!   memory, ZIP64 past 4 GiB;
//! - [`Staged`], [`Ready`], [`write_all_or_none`]: output files staged in
//!   temporaries and renamed into place together, with [`write_behind`]
//!   sending a large file's pages to the disk while the run goes on.
//!
//! Architecture invariant: an output file is the complete result of a
//! successful run or untouched (see [`Staged`]); no front end's concerns
//! here — no argument names, no exit codes, no signal handling (a front end
//! that catches signals calls [`remove_temporaries`] before it exits). A
//! failure is an [`OutputError`] naming the file.

#![deny(missing_docs)]

mod csv;
pub mod json;
mod npz;
pub mod number;
pub mod render;
mod staging;
pub mod table;
mod writeback;

use std::path::{Path, PathBuf};

pub use csv::CsvText;
pub use json::{JsonColumns, SPILL_BUDGET};
pub use npz::{NpzWriter, npz, npz_error};
pub use staging::{
    Ready, Staged, check_destination, check_plot_destination, note_input, remove_temporaries,
    write_all_or_none,
};
pub use table::Format;
pub use writeback::{Behind, Stopped, write_behind};

/// Why an output could not be written. Either way the destination is as it
/// was (but for a device or FIFO written into directly, see [`Staged`]).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The file at `path` cannot be written, or may not be: `reason` says
    /// why (a missing directory, one of the run's inputs, a full disk).
    #[error("cannot write `{}`: {reason}", shown(path))]
    Write {
        /// The destination as the user named it.
        path: PathBuf,
        /// Why, in words.
        reason: String,
    },
    /// The data cannot be written in the format asked for at `path` (a
    /// name longer than an archive member's name may be).
    #[error("cannot write `{}` as {format}: {reason}", shown(path))]
    Unrepresentable {
        /// The destination as the user named it.
        path: PathBuf,
        /// The format (`.npz`).
        format: &'static str,
        /// What the format cannot hold.
        reason: String,
        /// What the user can do instead.
        help: &'static str,
    },
}

/// A path as a message shows it: on one line, its control characters
/// visible (a file may be named `a⏎b` or hold an escape sequence).
fn shown(path: &Path) -> String {
    railmodal_report::diagnostic::visible_line(&path.display().to_string()).into_owned()
}
