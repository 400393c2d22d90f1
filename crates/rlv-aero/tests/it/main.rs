//! The integration tests of `rlv-aero`, one binary: control effectiveness and allocation, the
//! inputs the public functions refuse, the default database and its errors, and evaluation at a
//! precomputed point.

mod allocation;
mod bad_inputs;
mod common;
mod database;
mod point;
