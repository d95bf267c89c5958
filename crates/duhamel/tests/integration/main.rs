//! The integration tests of `railmodal-duhamel`: one test binary, one module per
//! concern (a binary per file would be linked once each).

mod basis;
mod contact;
mod exact;
mod oscillator;
mod reference;
mod responses;
