//! The integration tests of `rlv-reproduce`, one binary.

mod claims;
mod common;
