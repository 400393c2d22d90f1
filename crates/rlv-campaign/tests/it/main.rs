//! The integration tests of `rlv-campaign`, one binary.

mod sampling;
