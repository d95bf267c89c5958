//! Each report as the formats its command offers: text for reading,
//! Markdown and LaTeX for papers, CSV and JSON for programs. One function
//! per report, `(report, format) -> text`; the tables go through
//! [`crate::table`], so every format escapes the user's names one way.
//!
//! A format the command does not offer is a programming error (an
//! assert): the front ends offer each command's formats and no other.

mod check;
mod compare;
mod frf;
mod matrices;
mod modes;
mod polynomial;
mod respond;
mod statics;
mod symbolic;
mod verify;

pub use check::check;
pub use compare::{compare, fit};
pub use frf::{frf, frf_archive};
pub use matrices::matrices;
pub use modes::modes;
pub use polynomial::polynomial;
pub use respond::respond_summary;
pub use statics::statics;
pub use symbolic::{symbolic_matrices, symbolic_polynomial};
pub use verify::{converge, verify};

use crate::Format;

/// The panic for a format a report is not offered in.
fn not_offered(report: &str, format: Format) -> ! {
    panic!("{report} is not offered as {format}")
}
