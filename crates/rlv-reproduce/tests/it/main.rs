//! The integration tests of `rlv-reproduce`, one binary.

mod cases;
mod claims;
mod common;
mod comparison;
