//! The integration tests of the `rlv-sim` command, one binary: running and checking scenarios,
//! the trajectory formats, campaigns, and the command under faults.

mod campaign;
mod cli;
mod common;
mod faults;
mod formats;
mod set;
