//! Monte Carlo campaigns of RLV reentry attitude scenarios: designs run on the same dispersed cases, in parallel and in order,
//! with portable seeds, results as tables, requirements with confidence intervals, and the
//! rerun of any run bit for bit.
//!
//! - [`spec`]: the campaign file ([`Campaign`]) and its checked preparation ([`Prepared`]):
//!   every dispersion's field path is resolved in every design and tried at both ends of its
//!   distribution, every requirement's metric pattern matched, before anything runs.
//! - [`sample`]: the distributions (uniform, normal, truncated normal, log-uniform, choice,
//!   seed) by their inverse CDF, one portable uniform number per (master seed, run,
//!   dispersion), and Latin-hypercube strata.
//! - [`table`]: the summary flattened into named metrics, the `runs` (CSV and Parquet) and
//!   `series` (Parquet) writers, and the one reader of the runs table ([`table::RunsTable`]),
//!   which merge, rerun and the report all read through.
//! - [`run`](mod@run): the runner ([`run_campaign`]), what it tells of its progress
//!   ([`Watch`]), the manifest, and [`rerun`].
//! - [`shard`]: a campaign split into shards (Slurm array tasks), their [`merge`] into the
//!   single-process results byte for byte, and the [`resume`] of missing runs.
//! - [`error`]: [`CampaignError`] and the typed problems its variants carry.
//! - [`check`]: what checking a campaign reports ([`CampaignCheck`]), as text and as JSON.
//! - [`supplied`]: controllers the caller supplies for some designs ([`Controllers`]), in
//!   place of their scenarios' own: a Rust [`Controller`](cascade_core::Controller) or a Python
//!   function, run on the design's plant, devices, dispersions and metrics
//!   ([`Prepared::load_with`], then [`run_campaign`]; [`rerun_with`]).
//! - [`effect`]: whether a dispersion acts on a design ([`Effect`]): the design run at the
//!   ends of the distribution and compared bit for bit, so that a dispersion nothing reads is
//!   refused before anything runs.
//!
//! Determinism: run *i* is a function of the campaign file, the scenario files and *i*
//! alone. The runs are computed on `jobs` threads in chunks of [`CHUNK_RUNS`] and written in
//! run order, so the tables are the same bytes whatever the thread count.

pub mod check;
pub mod effect;
pub mod error;
pub mod run;
pub mod sample;
pub mod shard;
pub mod spec;
pub mod supplied;
pub mod table;

pub use cascade_core::fmt::chain;
pub use check::CampaignCheck;
pub use effect::Effect;
pub use error::CampaignError;
pub use run::{
    add_files, read_manifest, rerun, rerun_with, run_campaign, verify, Halt, Manifest, Options,
    Outcome, OwnFile, Progress, Rerun, ShardEntry, Stop, Tally, Watch, Writing, CHUNK_RUNS,
    HALT_EVERY, MAX_JOBS,
};
pub use sample::{Distribution, Sampling};
pub use shard::{merge, resume, Merged, Shard};
pub use spec::{is_campaign_text, Campaign, Dispersion, Prepared, Requirement, Retention};
pub use supplied::{Controllers, SuppliedEntry, Supply};
