//! The reproduction of Yang et al. (IJCAS 2022), Section 4, as a library: run the reproduction
//! scenarios of a checkout's `scenarios/`, evaluate the paper's claims, write the figures, the
//! data and the report, or compare a new run with what is committed. `cargo xtask reproduce
//! [--check]` is a thin wrapper of [`run`], [`Reproduction::write`] and [`check`]; the
//! library prints nothing (it tells a [`Progress`] callback what it has done) and reads no
//! command line.
//!
//! - [`claims`] evaluates each of the paper's claims on the runs, with a verdict.
//! - `runs` loads the scenarios and runs each one once; `cases` resolves the scenarios the
//!   report reads by name ([`Case`]) once, before anything runs, so that a missing one is one
//!   error at the start.
//! - `ablation` runs every combination of the literal readings of the printed laws.
//! - `allocation` runs the paper's scenarios again with the allocator's other moment model.
//! - `realistic` runs the sample-time study, the equal-effort tuning and the surface-mode
//!   study, and compares the realistic runs with their ideal counterparts.
//! - `report` writes `docs/reproduction.md`, the template filled with computed values (by
//!   `template`), one module per section of the report.
//! - `figures` draws `docs/figures/`.
//! - `comparison` writes `docs/data/` and lists the [`Finding`]s of a fresh run against it.
//!
//! Key design decision: one run of each scenario gives everything (summary, decimated log,
//! full-rate start, per-column envelopes), and the comparison is the data's, by the rules of
//! `result-compare`, so that [`data_differences`] can test the comparison's sensitivity on the
//! scenarios alone, without the studies or the report.

use std::path::{Path, PathBuf};

/// The [`Column`](crate::runs::Column) of a trajectory column name, checked when the crate is
/// compiled: a name that is not a column fails the build.
macro_rules! column {
    ($name:literal) => {{
        const C: $crate::runs::Column = $crate::runs::Column::named($name);
        C
    }};
}

mod ablation;
mod allocation;
mod cases;
pub mod claims;
mod comparison;
mod envelopes;
mod error;
mod figures;
mod files;
mod progress;
mod realistic;
mod report;
mod runs;
mod template;

pub use cases::Case;
pub use comparison::Finding;
pub use error::{DataProblem, ReproduceError};
pub use figures::README_PNG;
pub use progress::{Progress, StudyKind};
pub use runs::{scenario_files, Perturbation, PerturbedInputs};
pub use template::TemplateError;

use cases::Runs;
use runs::RunSettings;

/// How to run the reproduction.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Scale every scenario's disturbance inputs (the sensitivity probe); `None` for the
    /// reproduction itself.
    pub perturbation: Option<Perturbation>,
    /// Where to write each run's `<name>/trajectory.csv` and `<name>/summary.json`
    /// (`out/reproduction` for `cargo xtask reproduce`); `None` writes none.
    pub trajectories: Option<PathBuf>,
}

/// A finished reproduction: every run, the studies and the report, in memory until
/// [`write`](Reproduction::write) puts them in `docs/`.
pub struct Reproduction {
    runs: Runs,
    realistic: realistic::Section,
    report: String,
}

/// The files [`Reproduction::write`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Written {
    /// `docs/reproduction.md`.
    pub report: PathBuf,
    /// `docs/data/<name>.json`, one per scenario.
    pub data: Vec<PathBuf>,
    /// `docs/figures/<stem>.svg`.
    pub figures: Vec<PathBuf>,
}

/// Runs the reproduction of the checkout at `root`: every scenario of [`scenario_files`] once
/// (writing their trajectories where `options` asks), the ablation, the studies, and the
/// report, telling `progress` of each step. Writes nothing in `docs/`.
pub fn run(
    root: &Path,
    options: &Options,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Reproduction, ReproduceError> {
    let settings = RunSettings {
        perturbation: options.perturbation,
        trajectories: options.trajectories.as_deref(),
    };
    let loaded = runs::load_all(root, &scenario_files(root)?, &settings)?;
    cases::resolve(
        loaded
            .iter()
            .map(|l| (l.scenario.name.as_str(), l.file.as_str())),
    )?;
    let runs = Runs::new(runs::run_all(loaded, &settings, progress)?)?;
    let ablation = ablation::run(&runs)?;
    let allocation = allocation::run(&runs)?;
    let realistic = realistic::run(&runs, root, progress)?;
    let report = report::render(&runs, &ablation, &allocation, &realistic)?;
    Ok(Reproduction {
        runs,
        realistic,
        report,
    })
}

impl Reproduction {
    /// The report, `docs/reproduction.md` as this run would write it.
    pub fn report(&self) -> &str {
        &self.report
    }

    /// The names of the scenarios run, in order.
    pub fn scenarios(&self) -> impl Iterator<Item = &str> {
        self.runs.iter().map(|r| r.scenario.name.as_str())
    }

    /// Every difference from what is committed in the checkout at `root`: each run's data
    /// against `docs/data/<name>.json` (by the rules of `result-compare` for its
    /// `sensitivity`), the data files of scenarios no longer run, and the lines of
    /// `docs/reproduction.md` that would read differently. Empty when the reproduction holds.
    pub fn differences(&self, root: &Path) -> Result<Vec<Finding>, ReproduceError> {
        comparison::differences(root, &self.runs, &self.report)
    }

    /// Writes `docs/data/`, `docs/reproduction.md` and `docs/figures/` (SVG) under `root`.
    pub fn write(&self, root: &Path) -> Result<Written, ReproduceError> {
        let data = comparison::write_data(root, &self.runs)?;
        let report = root.join("docs/reproduction.md");
        files::write(&report, &self.report)?;
        let mut figures = figures::write(root, &self.runs)?;
        figures.extend(realistic::write_figures(root, &self.runs, &self.realistic)?);
        Ok(Written {
            report,
            data,
            figures,
        })
    }
}

/// Runs the reproduction of the checkout at `root` without writing anything, and returns its
/// differences from what is committed ([`Reproduction::differences`]): what
/// `cargo xtask reproduce --check` fails on.
pub fn check(
    root: &Path,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<Finding>, ReproduceError> {
    run(root, &Options::default(), progress)?.differences(root)
}

/// Runs the scenario files `files` of the checkout at `root` once each, their disturbance
/// inputs scaled as `perturbation` says, and returns the differences of their data from the
/// committed `docs/data/<name>.json` (no ablation, no studies, no report): the probe of the
/// comparison's sensitivity (a last-bit change must leave no difference, a real one must).
pub fn data_differences(
    root: &Path,
    files: &[PathBuf],
    perturbation: Option<Perturbation>,
) -> Result<Vec<Finding>, ReproduceError> {
    let settings = RunSettings {
        perturbation,
        trajectories: None,
    };
    let loaded = runs::load_all(root, files, &settings)?;
    let runs = runs::run_all(loaded, &settings, &mut |_| {})?;
    comparison::data_differences(root, &runs)
}
