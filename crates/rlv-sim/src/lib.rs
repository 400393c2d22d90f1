//! Closed-loop simulation of the aeroservoelastic RLV, and the `rlv-sim` command.
//!
//! One job: join the plant (`rlv-dynamics`), the observers (`sm-observers`), the filters
//! (`sm-filters`) and the controllers (`st-control`) into a run described by a scenario file,
//! measure it at the full sample rate, and write what it produced.
//!
//! - [`scenario`]: the RON scenario schema and its checked builder.
//! - [`blocks`]: enum dispatch over the blocks a scenario can choose.
//! - [`metrics`]: the summary computed inside the run.
//! - [`output`]: the CSV trajectory recorder and `summary.json`.
//! - [`audit`]: every gain condition of Theorems 1–4 for a scenario.
//!
//! What it does not do: no equations of motion and no control law of its own. It is the only
//! crate (with `xtask`) that knows all the others.
//!
//! Key design decision: the library reads no clock and no environment; the binary measures
//! wall time and fills it into the summary. The same scenario gives the same bits.

pub mod audit;
pub mod blocks;
pub mod claims;
pub mod metrics;
pub mod output;
pub mod run;
pub mod scenario;

pub use run::{metrics_for, run_scenario, RunReport, ScenarioSimulation};
pub use scenario::{Built, Scenario, ScenarioError};
