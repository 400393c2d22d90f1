//! Loading the reproduction scenarios and running each one once.
//!
//! One run gives everything the report, the data and the figures need: the summary (computed
//! inside the run at the full sample rate), the decimated log (every `log_every` samples, as
//! the scenario asks), every sample of the first [`FULL_RATE_S`] seconds (for the gain-study
//! figure), the min and max of every channel at every sample per figure column
//! ([`Envelopes`], for the other figures), and, when writing, the CSV trajectory and
//! `summary.json` under `out/`.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{RlvInput, RlvPlant, State};
use rlv_output::{CsvRecorder, MemoryRecorder, TrajectoryRow, COLUMNS};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Built, Scenario};

/// The scenarios in the reproduction, besides every file in `scenarios/gain-study/` and
/// `scenarios/realistic/`.
const MAIN_SCENARIOS: [&str; 4] = ["paper", "paper-literal", "paper-smc", "paper-surfaces"];

/// Seconds at the start of every run that are also kept at every sample: a decimated log would
/// alias the period-2 chatter of the explicit observer into a constant offset (paper notes,
/// item 25).
pub const FULL_RATE_S: f64 = 1.0;

/// Columns of a figure's time axis over the planned duration of a run: the recorder keeps the
/// min and max of every channel over the samples of each (with 1 ms samples over 40 s, 20
/// samples a column), so that a figure drawn from them shows every sample's extent and the
/// ≈65 Hz limit cycle of the loop is a band, not the false low-frequency wave a 10 ms log
/// draws (its Nyquist frequency is 50 Hz).
pub const ENVELOPE_BINS: usize = 2000;

/// A channel computed from a trajectory row.
pub type RowChannel = fn(&TrajectoryRow) -> f64;

/// Channels computed from a trajectory row besides its columns, by name: the tracking errors
/// of Fig. 2, rad (the envelope of a difference is not the difference of the envelopes).
pub const DERIVED: [(&str, RowChannel); 3] = [
    ("alpha_error_rad", |r| r.alpha_rad - r.alpha_cmd_rad),
    ("beta_error_rad", |r| r.beta_rad - r.beta_cmd_rad),
    ("mu_error_rad", |r| r.mu_rad - r.mu_cmd_rad),
];

/// The min and max of a fixed set of channels at every sample, per column of a time axis
/// divided into equal numbers of planned samples: O(columns) memory, whatever the run's length.
#[derive(Debug, Clone)]
pub struct Envelopes {
    names: Vec<&'static str>,
    planned_samples: u64,
    count: Vec<u32>,
    /// First and last sample time in each column, s.
    t: Vec<(f64, f64)>,
    /// Per column, per channel (column-major: `[bin * names.len() + channel]`).
    lo: Vec<f64>,
    hi: Vec<f64>,
}

/// One channel's envelope, per column: where no sample fell in a column (a run that stopped
/// early), its time and bounds are NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Middle of the column's first and last sample times, s.
    pub t: Vec<f64>,
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Samples in each column.
    pub count: Vec<u32>,
}

impl Envelopes {
    /// Empty envelopes of `names` over `planned_samples` samples in `bins` columns (fewer when
    /// the run has fewer samples, so that every column of a finished run holds one).
    pub fn new(names: Vec<&'static str>, planned_samples: u64, bins: usize) -> Self {
        let planned = planned_samples.max(1);
        let bins = bins.clamp(1, usize::try_from(planned).unwrap_or(usize::MAX));
        let n = names.len();
        Self {
            names,
            planned_samples: planned,
            count: vec![0; bins],
            t: vec![(f64::NAN, f64::NAN); bins],
            lo: vec![f64::INFINITY; bins * n],
            hi: vec![f64::NEG_INFINITY; bins * n],
        }
    }

    /// The envelopes of the trajectory columns and [`DERIVED`] for a run of this timing.
    fn of_run(planned_samples: u64) -> Self {
        let names = COLUMNS
            .iter()
            .copied()
            .chain(DERIVED.iter().map(|(n, _)| *n))
            .collect();
        Self::new(names, planned_samples, ENVELOPE_BINS)
    }

    /// Number of columns.
    pub fn bins(&self) -> usize {
        self.count.len()
    }

    /// Planned samples per column.
    pub fn samples_per_bin(&self) -> f64 {
        self.planned_samples as f64 / self.bins() as f64
    }

    /// Adds sample `k` at time `t`, with one value per channel in the order of the names
    /// (non-finite values are left out of the bounds; a sample past the plan goes to the last
    /// column).
    pub fn add(&mut self, k: u64, t: f64, values: impl IntoIterator<Item = f64>) {
        let bins = self.bins();
        let bin = (u128::from(k) * bins as u128 / u128::from(self.planned_samples)) as usize;
        let bin = bin.min(bins - 1);
        let n = self.names.len();
        self.count[bin] += 1;
        let span = &mut self.t[bin];
        if self.count[bin] == 1 {
            span.0 = t;
        }
        span.1 = t;
        let (lo, hi) = (&mut self.lo[bin * n..][..n], &mut self.hi[bin * n..][..n]);
        for ((l, h), v) in lo.iter_mut().zip(hi.iter_mut()).zip(values) {
            if v.is_finite() {
                *l = l.min(v);
                *h = h.max(v);
            }
        }
    }

    /// One channel by name.
    pub fn channel(&self, name: &str) -> Result<Envelope> {
        let j = self
            .names
            .iter()
            .position(|c| *c == name)
            .with_context(|| {
                format!(
                    "no envelope channel `{name}`; the channels are {:?}",
                    self.names
                )
            })?;
        let n = self.names.len();
        let bound = |v: &[f64], b: usize| {
            let x = v[b * n + j];
            if self.count[b] > 0 && x.is_finite() {
                x
            } else {
                f64::NAN
            }
        };
        let bins = 0..self.bins();
        Ok(Envelope {
            t: self.t.iter().map(|(a, b)| 0.5 * (a + b)).collect(),
            min: bins.clone().map(|b| bound(&self.lo, b)).collect(),
            max: bins.map(|b| bound(&self.hi, b)).collect(),
            count: self.count.clone(),
        })
    }
}

/// Logged columns by name.
pub struct Columns(BTreeMap<&'static str, Vec<f64>>);

impl Columns {
    fn of(rec: &MemoryRecorder<'_>) -> Self {
        Self(
            COLUMNS
                .iter()
                .map(|c| (*c, rec.column(c).unwrap_or_default()))
                .collect(),
        )
    }

    /// One column. The names are those of [`COLUMNS`]; another name is a bug in this crate.
    pub fn col(&self, name: &str) -> &[f64] {
        match self.0.get(name) {
            Some(c) => c,
            None => panic!("no trajectory column `{name}`; the columns are {COLUMNS:?}"),
        }
    }
}

impl FromIterator<(&'static str, Vec<f64>)> for Columns {
    fn from_iter<I: IntoIterator<Item = (&'static str, Vec<f64>)>>(columns: I) -> Self {
        Self(columns.into_iter().collect())
    }
}

/// A finished run.
pub struct Run {
    /// The scenario file, relative to the workspace root.
    pub file: String,
    /// Its path.
    pub path: PathBuf,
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

/// Disturbance inputs scaled by `factor` in the scenarios named (all when `only` is `None`).
#[derive(Debug, Clone)]
pub struct Perturbation {
    /// The scale of `f_omega_fraction` and `d_w_amplitude_ftlbf`.
    pub factor: f64,
    /// The one scenario perturbed, or every one.
    pub only: Option<String>,
}

impl Perturbation {
    fn applies_to(&self, name: &str) -> bool {
        self.only.as_deref().is_none_or(|o| o == name)
    }
}

/// The finished runs by scenario name.
pub struct Runs(pub BTreeMap<String, Run>);

impl Runs {
    /// The run of scenario `name`.
    pub fn get(&self, name: &str) -> Result<&Run> {
        self.0.get(name).with_context(|| {
            format!("the reproduction needs the scenario `{name}`, which is not among those run")
        })
    }
}

/// The scenario files of the reproduction, in run order.
fn scenario_files(root: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = MAIN_SCENARIOS
        .iter()
        .map(|n| root.join("scenarios").join(format!("{n}.ron")))
        .collect();
    for folder in ["gain-study", "realistic"] {
        let dir = root.join("scenarios").join(folder);
        let mut found: Vec<PathBuf> = std::fs::read_dir(&dir)
            .with_context(|| format!("listing {}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .collect();
        found.sort();
        files.extend(found);
    }
    Ok(files)
}

/// Runs every scenario once; with `out_dir`, also writes `<out_dir>/<name>/trajectory.csv`
/// and `summary.json`.
/// With `perturbation`, the scenarios it names have their disturbance inputs scaled first
/// (the sensitivity probe of the `--check` tests).
pub fn run_all(
    root: &Path,
    out_dir: Option<&Path>,
    perturbation: Option<&Perturbation>,
) -> Result<Runs> {
    let files = scenario_files(root)?;
    println!("running the {} reproduction scenarios", files.len());
    let mut runs = BTreeMap::new();
    for path in files {
        let r = run_one(root, &path, out_dir, perturbation)?;
        runs.insert(r.scenario.name.clone(), r);
    }
    Ok(Runs(runs))
}

fn run_one(
    root: &Path,
    path: &Path,
    out_dir: Option<&Path>,
    perturbation: Option<&Perturbation>,
) -> Result<Run> {
    let file = path
        .strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string();
    let mut scenario = Scenario::load(path)?;
    if let Some(p) = perturbation.filter(|p| p.applies_to(&scenario.name)) {
        scenario
            .scale_disturbances(p.factor)
            .with_context(|| format!("perturbing {file}"))?;
    }
    let mut built = scenario.build(&file, path.parent().unwrap_or(root))?;
    let (timing, log_every) = (built.timing, built.log_every);
    // The recorder sees every sample and decimates itself, so that one run gives the log at
    // the scenario's rate and the full-rate start. Recording does not change the run.
    built.log_every = 1;
    let out = match out_dir {
        Some(dir) => {
            let dir = dir.join(&scenario.name);
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            Some(dir)
        }
        None => None,
    };
    let csv = match &out {
        Some(dir) => {
            let f = File::create(dir.join("trajectory.csv"))
                .with_context(|| format!("creating {}/trajectory.csv", dir.display()))?;
            Some(CsvRecorder::new(&built.plant, BufWriter::new(f)))
        }
        None => None,
    };
    let mut rec = RunRecorder {
        plant: &built.plant,
        envelopes: Envelopes::of_run(timing.samples()),
        log_every: u64::from(log_every.max(1)),
        full_rate_samples: (FULL_RATE_S / timing.sample_time).round() as u64,
        logged: MemoryRecorder::new(&built.plant),
        full_rate: MemoryRecorder::new(&built.plant),
        csv,
    };
    let t0 = Instant::now();
    let report = run_scenario(&scenario, &built, &mut rec);
    let wall_s = t0.elapsed().as_secs_f64();
    let (logged, full_rate) = (Columns::of(&rec.logged), Columns::of(&rec.full_rate));
    let envelopes = rec.envelopes;
    if let Some(csv) = rec.csv {
        csv.finish().context("writing the trajectory CSV")?;
    }
    if let Some(dir) = &out {
        let mut s = report.summary.clone();
        s.performance.wall_time_s = wall_s;
        s.performance.real_time_factor = s.simulated_time_s / wall_s.max(1e-9);
        std::fs::write(
            dir.join("summary.json"),
            serde_json::to_string_pretty(&s)? + "\n",
        )?;
    }
    built.log_every = log_every;
    println!(
        "  {:28} {:>6} samples  {}",
        scenario.name,
        report.summary.samples,
        report
            .summary
            .stop
            .as_ref()
            .map_or("completed".to_owned(), |s| format!(
                "STOPPED: {}",
                s.message
            ))
    );
    Ok(Run {
        file,
        path: path.to_path_buf(),
        scenario,
        built,
        summary: report.summary,
        logged,
        full_rate,
        envelopes,
    })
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

    /// A 65 Hz sine sampled at 1 kHz and binned into 20 ms columns is a band from −A to +A in
    /// every column, where every 10th sample of it (the 10 ms log) swings far less in many of
    /// them: the alias the envelope avoids.
    #[test]
    fn a_limit_cycle_above_the_log_nyquist_frequency_is_a_full_band() {
        let (a, f, h) = (0.3, 65.0, 1e-3);
        let (samples, bins) = (40_000u64, 2000);
        let mut env = Envelopes::new(vec!["x", "decimated"], samples, bins);
        let mut logged = 0.0;
        for k in 0..=samples {
            let t = k as f64 * h;
            let x = a * (2.0 * std::f64::consts::PI * f * t).sin();
            if k % 10 == 0 {
                logged = x;
            }
            env.add(k, t, [x, logged]);
        }
        let (x, d) = (env.channel("x").unwrap(), env.channel("decimated").unwrap());
        assert_eq!(env.samples_per_bin(), 20.0);
        assert_eq!(x.count.iter().sum::<u32>() as u64, samples + 1);
        for b in 0..bins {
            assert!(
                x.min[b] <= -0.97 * a && x.max[b] >= 0.97 * a,
                "column {b}: {x:?}"
            );
            let t = (b as f64 + 0.5) * 20.0 * h;
            assert!(
                (x.t[b] - t).abs() < 1e-3,
                "column {b} centred at {}",
                x.t[b]
            );
        }
        let narrow = (0..bins).filter(|&b| d.max[b] - d.min[b] < a).count();
        assert!(
            narrow > bins / 4,
            "{narrow} of {bins} decimated columns are narrow"
        );
    }

    /// Columns no sample reached are NaN; an unknown channel is an error naming the channels.
    #[test]
    fn empty_columns_and_unknown_channels() {
        let mut env = Envelopes::new(vec!["x"], 100, 10);
        for k in 0..35 {
            env.add(k, k as f64, [k as f64]);
        }
        let x = env.channel("x").unwrap();
        assert_eq!((x.min[0], x.max[0], x.count[0]), (0.0, 9.0, 10));
        assert_eq!((x.min[3], x.max[3], x.count[3]), (30.0, 34.0, 5));
        assert!(x.min[4].is_nan() && x.max[9].is_nan() && x.t[4].is_nan());
        let err = env.channel("y").unwrap_err().to_string();
        assert!(err.contains("`y`") && err.contains("\"x\""), "{err}");
        assert_eq!(Envelopes::new(vec!["x"], 5, 2000).bins(), 5);
    }
}
