//! The integration tests of `cascade-sim`, one binary (the allocation test, which installs a
//! counting global allocator, is a binary of its own: `tests/alloc.rs`).

mod devices;
mod engine;
