//! The integration tests of `rlv-campaign`, one binary.

mod errors;
mod sampling;
mod tables;
