//! Loading the reproduction scenarios and running each one once.
//!
//! One run gives everything the report, the data and the figures need: the summary (computed
//! inside the run at the full sample rate), the decimated log (every `log_every` samples, as
//! the scenario asks), every sample of the first [`FULL_RATE_S`] seconds (for the gain-study
//! figure), the min and max of every channel at every sample per figure column
//! ([`Envelopes`], for the other figures), and, when writing, the CSV trajectory and
//! `summary.json` under the trajectories' folder.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{RlvInput, RlvPlant, State};
use rlv_output::{CsvRecorder, MemoryRecorder, TrajectoryRow, COLUMNS};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Built, Scenario};

use crate::cases::Case;
use crate::envelopes::{Envelopes, DERIVED};
use crate::error::ReproduceError;
use crate::files;
use crate::progress::Progress;

/// The scenarios in the reproduction, besides every file in `scenarios/gain-study/` and
/// `scenarios/realistic/`.
const MAIN_SCENARIOS: [Case; 4] = [
    Case::Paper,
    Case::PaperLiteral,
    Case::PaperSmc,
    Case::PaperSurfaces,
];

/// Seconds at the start of every run that are also kept at every sample: a decimated log would
/// alias the period-2 chatter of the explicit observer into a constant offset (paper notes,
/// item 25).
pub const FULL_RATE_S: f64 = 1.0;

/// A trajectory column: its index in [`COLUMNS`], found when the crate is compiled (by the
/// crate's `column!` macro), so that reading a column cannot fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column(usize);

impl Column {
    /// The column `name`. Only for constants (through the crate's `column!` macro): a name
    /// that is not one of [`COLUMNS`] then fails the build.
    pub const fn named(name: &str) -> Self {
        let mut i = 0;
        while i < COLUMNS.len() {
            if same(COLUMNS[i].as_bytes(), name.as_bytes()) {
                return Column(i);
            }
            i += 1;
        }
        panic!("not a trajectory column")
    }

    /// Its name in [`COLUMNS`].
    pub fn name(self) -> &'static str {
        COLUMNS[self.0]
    }
}

/// Whether two byte strings are equal (`==` is not `const`).
const fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Logged columns, in [`COLUMNS`] order.
pub struct Columns(Vec<Vec<f64>>);

impl Columns {
    /// The columns of the rows `rec` kept.
    fn of(rec: &MemoryRecorder<'_>) -> Self {
        let mut columns = vec![Vec::with_capacity(rec.rows.len()); COLUMNS.len()];
        for row in &rec.rows {
            for (c, v) in columns.iter_mut().zip(row.values()) {
                c.push(v);
            }
        }
        Self(columns)
    }

    /// Columns made by `f` from each column's name (for tests).
    #[cfg(test)]
    pub fn from_fn(f: impl Fn(&str) -> Vec<f64>) -> Self {
        Self(COLUMNS.iter().map(|c| f(c)).collect())
    }

    /// One column.
    pub fn col(&self, c: Column) -> &[f64] {
        &self.0[c.0]
    }
}

/// A finished run.
pub struct Run {
    /// The scenario file, relative to the checkout.
    pub file: String,
    /// The folder its relative paths are resolved against.
    pub folder: PathBuf,
    /// The scenario as loaded.
    pub scenario: Scenario,
    /// What it built (the plant, the blocks, the timing as the scenario states it).
    pub built: Built,
    /// The summary.
    pub summary: Summary,
    /// Every `log_every`-th sample.
    pub logged: Columns,
    /// Every sample of the first [`FULL_RATE_S`] seconds.
    pub full_rate: Columns,
    /// The min and max of every channel at every sample, per figure column.
    pub envelopes: Envelopes,
}

impl Run {
    /// Sample time, s.
    pub fn sample_time(&self) -> f64 {
        self.built.timing.sample_time
    }

    /// Time between logged samples, s.
    pub fn log_interval(&self) -> f64 {
        self.built.timing.sample_time * f64::from(self.built.log_every)
    }
}

/// Inputs scaled by `factor` in every scenario run: the sensitivity probe of the comparison
/// (`1 + 1e-12` must leave every result within its rule; `1.01` must not, for a smooth run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// The scale.
    pub factor: f64,
    /// Which inputs it scales.
    pub inputs: PerturbedInputs,
}

/// The inputs a [`Perturbation`] scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PerturbedInputs {
    /// `disturbances.f_omega_fraction` and `disturbances.d_w_amplitude_ftlbf`
    /// ([`Scenario::scale_disturbances`]).
    #[default]
    Disturbances,
    /// Every real number of the scenario ([`Scenario::scaled`]).
    Every,
}

impl Perturbation {
    /// The disturbance inputs scaled by `factor`.
    pub fn disturbances(factor: f64) -> Self {
        Self {
            factor,
            inputs: PerturbedInputs::Disturbances,
        }
    }

    /// Every input scaled by `factor`.
    pub fn every_input(factor: f64) -> Self {
        Self {
            factor,
            inputs: PerturbedInputs::Every,
        }
    }
}

/// How the scenarios are run: perturbed or not, and where the trajectories go.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunSettings<'a> {
    /// The perturbation of every scenario's disturbance inputs.
    pub perturbation: Option<Perturbation>,
    /// The folder of `<name>/trajectory.csv` and `<name>/summary.json`, if they are written.
    pub trajectories: Option<&'a Path>,
}

/// The scenario files of the reproduction, in run order: `paper`, `paper-literal`,
/// `paper-smc` and `paper-surfaces`, then every `.ron` file of `scenarios/gain-study/` and
/// `scenarios/realistic/`, each folder sorted.
pub fn scenario_files(root: &Path) -> Result<Vec<PathBuf>, ReproduceError> {
    let mut found: Vec<PathBuf> = MAIN_SCENARIOS.iter().map(|c| root.join(c.file())).collect();
    for folder in ["gain-study", "realistic"] {
        found.extend(files::list(&root.join("scenarios").join(folder), "ron")?);
    }
    Ok(found)
}

/// A scenario file, loaded and perturbed, not yet built.
pub struct Loaded {
    /// The file, relative to the checkout.
    pub file: String,
    /// Its folder.
    pub folder: PathBuf,
    /// The scenario.
    pub scenario: Scenario,
}

/// Loads every file of `files` (perturbed as `settings` asks), without building or running it.
pub fn load_all(
    root: &Path,
    files: &[PathBuf],
    settings: &RunSettings<'_>,
) -> Result<Vec<Loaded>, ReproduceError> {
    files.iter().map(|p| load(root, p, settings)).collect()
}

fn load(root: &Path, path: &Path, settings: &RunSettings<'_>) -> Result<Loaded, ReproduceError> {
    let file = path
        .strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string();
    let mut scenario = Scenario::load(path).map_err(|e| ReproduceError::Scenario {
        file: file.clone(),
        source: Box::new(e),
    })?;
    if let Some(Perturbation { factor, inputs }) = settings.perturbation {
        match inputs {
            PerturbedInputs::Disturbances => {
                scenario.scale_disturbances(factor).map_err(|source| {
                    ReproduceError::Perturbation {
                        file: file.clone(),
                        factor,
                        source,
                    }
                })?
            }
            PerturbedInputs::Every => {
                scenario = scenario.scaled(factor).map_err(|source| {
                    ReproduceError::PerturbationRefused {
                        file: file.clone(),
                        factor,
                        source: Box::new(source),
                    }
                })?;
            }
        }
    }
    let folder = path.parent().unwrap_or(root).to_path_buf();
    Ok(Loaded {
        file,
        folder,
        scenario,
    })
}

/// Builds and runs every loaded scenario once, in order, telling `progress` of each.
pub fn run_all(
    loaded: Vec<Loaded>,
    settings: &RunSettings<'_>,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<Run>, ReproduceError> {
    progress(Progress::Scenarios {
        count: loaded.len(),
    });
    let mut runs = Vec::with_capacity(loaded.len());
    for l in loaded {
        let r = run_one(l, settings.trajectories)?;
        progress(Progress::Ran {
            scenario: &r.scenario.name,
            samples: r.summary.samples,
            stop: r.summary.stop.as_ref().map(|s| s.message.as_str()),
        });
        runs.push(r);
    }
    Ok(runs)
}

/// Builds and runs one scenario; with `trajectories`, writes its CSV trajectory and summary
/// under `<trajectories>/<name>/`.
fn run_one(l: Loaded, trajectories: Option<&Path>) -> Result<Run, ReproduceError> {
    let Loaded {
        file,
        folder,
        scenario,
    } = l;
    let mut built = scenario
        .build(&file, &folder)
        .map_err(|e| ReproduceError::Scenario {
            file: file.clone(),
            source: Box::new(e),
        })?;
    let (timing, log_every) = (built.timing, built.log_every);
    // The recorder sees every sample and decimates itself, so that one run gives the log at
    // the scenario's rate and the full-rate start. Recording does not change the run.
    built.log_every = 1;
    let out = trajectories.map(|dir| dir.join(&scenario.name));
    let csv = match &out {
        Some(dir) => Some(csv_writer(dir)?),
        None => None,
    };
    let mut rec = RunRecorder {
        plant: &built.plant,
        envelopes: Envelopes::of_run(timing.samples()),
        log_every: u64::from(log_every.max(1)),
        full_rate_samples: (FULL_RATE_S / timing.sample_time).round() as u64,
        logged: MemoryRecorder::new(&built.plant),
        full_rate: MemoryRecorder::new(&built.plant),
        csv: csv.map(|w| CsvRecorder::new(&built.plant, w)),
    };
    let t0 = Instant::now();
    let report = run_scenario(&built, &mut rec);
    let wall_s = t0.elapsed().as_secs_f64();
    let (logged, full_rate) = (Columns::of(&rec.logged), Columns::of(&rec.full_rate));
    let envelopes = rec.envelopes;
    if let Some(csv) = rec.csv {
        csv.finish().map_err(|source| ReproduceError::Trajectory {
            file: file.clone(),
            source,
        })?;
    }
    if let Some(dir) = &out {
        write_summary(dir, &report.summary, wall_s)?;
    }
    built.log_every = log_every;
    Ok(Run {
        file,
        folder,
        scenario,
        built,
        summary: report.summary,
        logged,
        full_rate,
        envelopes,
    })
}

/// Creates `dir` and its `trajectory.csv`.
fn csv_writer(dir: &Path) -> Result<BufWriter<File>, ReproduceError> {
    files::create_dir(dir)?;
    Ok(BufWriter::new(files::create(&dir.join("trajectory.csv"))?))
}

/// Writes `<dir>/summary.json`: the summary with the run's wall time and real-time factor.
fn write_summary(dir: &Path, summary: &Summary, wall_s: f64) -> Result<(), ReproduceError> {
    let mut s = summary.clone();
    s.performance.wall_time_s = wall_s;
    s.performance.real_time_factor = s.simulated_time_s / wall_s.max(1e-9);
    let text = serde_json::to_string_pretty(&s).map_err(|source| ReproduceError::Json {
        what: format!("the summary of {}", s.scenario),
        source,
    })?;
    files::write(&dir.join("summary.json"), text + "\n")
}

/// Called at every sample: keeps every `log_every`-th sample (in memory and in the CSV), every
/// sample before `full_rate_samples`, and the envelopes of every sample.
struct RunRecorder<'a> {
    plant: &'a RlvPlant,
    envelopes: Envelopes,
    log_every: u64,
    full_rate_samples: u64,
    logged: MemoryRecorder<'a>,
    full_rate: MemoryRecorder<'a>,
    csv: Option<CsvRecorder<'a, BufWriter<File>>>,
}

impl Probe<State, RlvInput> for RunRecorder<'_> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        let row = TrajectoryRow::of(self.plant, r);
        let derived = DERIVED.iter().map(|(_, f)| f(&row));
        self.envelopes
            .add(r.k, r.t, row.values().into_iter().chain(derived));
        if r.k < self.full_rate_samples {
            self.full_rate.observe(r)?;
        }
        if r.k.is_multiple_of(self.log_every) {
            self.logged.observe(r)?;
            if let Some(csv) = &mut self.csv {
                csv.observe(r)?;
            }
        }
        Ok(Flow::Continue)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_found_by_name_when_compiled() {
        assert_eq!(column!("t_s").name(), "t_s");
        assert_eq!(column!("sat_t").name(), "sat_t");
        let c = Columns::from_fn(|n| vec![f64::from(u8::from(n == "eta2"))]);
        assert_eq!(c.col(column!("eta2")), [1.0]);
        assert_eq!(c.col(column!("eta1")), [0.0]);
    }
}
