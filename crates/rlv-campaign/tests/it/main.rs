//! The integration tests of `rlv-campaign`, one binary.

mod common;
mod effects;
mod errors;
mod folder;
mod limits;
mod sampling;
mod tables;
