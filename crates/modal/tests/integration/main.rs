//! The integration tests of `railmodal-modal`: one test binary, one module per
//! concern (a binary per file would be linked once each).

mod frf;
mod modes;
mod properties;
mod sweeps;
