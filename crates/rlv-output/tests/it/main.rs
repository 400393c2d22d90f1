//! The integration tests of `rlv-output`, one binary.

mod output;
