//! The integration tests of `rlv-files`, one binary.

mod files;
