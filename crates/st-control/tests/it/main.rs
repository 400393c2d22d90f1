//! The integration tests of `st-control`, one binary.

mod closed_loop;
mod ndi;
mod smc_design;
mod theorems;
