//! The integration tests of `sm-observers`, one binary.

mod config;
mod conformance;
mod theorem1;
