//! The integration tests of `railmodal-assembly`: one test binary, one module per
//! concern (a binary per file would be linked once each).

mod fixtures;
mod properties;
mod symbolic;
