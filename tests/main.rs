//! The workspace-level tests, one binary: the reproduction snapshots and claims, the
//! determinism of whole runs, and the rules of the workspace (dependencies, documents, CI).

mod engine;
mod reproduction;
mod workspace;
