//! The integration tests of `railmodal-timestep`: one test binary, one module per
//! concern (a binary per file would be linked once each).

mod contact;
mod steppers;
