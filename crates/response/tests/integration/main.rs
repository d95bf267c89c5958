//! The integration tests of `railmodal-response`: one test binary, one module per
//! concern (a binary per file would be linked once each).

mod manifest;
