//! The integration tests of `rlv-sim`, one binary (the allocation test, which installs a
//! counting global allocator, is a binary of its own: `tests/alloc.rs`).

mod budget;
mod common;
mod direct;
mod metrics;
mod run;
mod settling;
mod summary;
