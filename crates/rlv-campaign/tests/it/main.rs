//! The integration tests of `rlv-campaign`, one binary.

mod effects;
mod errors;
mod sampling;
mod tables;
