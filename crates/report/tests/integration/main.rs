//! The integration tests of `railmodal-report`: one test binary, one module per
//! concern (a binary per file would be linked once each).

mod manifest;
mod reports;
mod study;
