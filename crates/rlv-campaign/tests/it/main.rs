//! The integration tests of `rlv-campaign`, one binary.

mod common;
mod effects;
mod errors;
mod folder;
mod inputs;
mod limits;
mod progress;
mod retention;
mod sampling;
mod supplied;
mod tables;
