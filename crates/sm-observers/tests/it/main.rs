//! The integration tests of `sm-observers`, one binary.

mod conformance;
mod theorem1;
