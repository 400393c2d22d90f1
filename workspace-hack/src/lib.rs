//! No code: this crate only turns on, in one place, the features that the workspace's builds
//! turn on in shared dependencies, so that each dependency is compiled once for `cargo xtask
//! ci` (see its `Cargo.toml`).
