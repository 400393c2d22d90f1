//! The integration tests of `rlv-campaign-report`, one binary.

mod report;
