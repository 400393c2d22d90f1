//! One design of one run: its row, its coarse series and, when kept, its trajectory; and the
//! bookkeeping of the tallies and of the runs whose trajectories are kept.

use std::path::{Path, PathBuf};

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{idx, RlvInput, State};

use super::{Halt, Retained, Stop, Tally, Watch, Writing, HALT_EVERY};
use crate::chain;
use crate::error::{CampaignError, TableError};
use crate::spec::{Prepared, Requirement};
use crate::supplied::Supplied;
use crate::table::{self, RunRow, SeriesRow};
use rlv_files::AtomicFile;
use rlv_output::ParquetRecorder;
use rlv_sim::{run_scenario_watched, run_scenario_with, Built, RunReport};

/// The coarse series of one run: every `every`-th sample.
struct SeriesProbe {
    every: u64,
    rows: Vec<SeriesRow>,
}

impl Probe<State, RlvInput> for SeriesProbe {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        if r.k.is_multiple_of(self.every) {
            let x = &r.x;
            let e = |i: usize, j: usize| (x[i] - r.reference.omega_d[j]).to_degrees();
            let u = r.control.u;
            self.rows.push((
                r.t,
                [
                    e(idx::ALPHA, 0),
                    e(idx::BETA, 1),
                    e(idx::MU, 2),
                    u[0],
                    u[1],
                    u[2],
                    x[idx::ETA],
                    x[idx::ETA + 1],
                    x[idx::ETA + 2],
                ],
            ));
        }
        Ok(Flow::Continue)
    }
}

/// Asks `stop` every [`HALT_EVERY`] samples and interrupts the run at `level` or beyond.
struct HaltProbe<'a> {
    stop: Stop<'a>,
    level: Halt,
    halted: bool,
}

impl HaltProbe<'_> {
    /// Whether `stop` says [`Halt::Now`].
    fn now(&self) -> bool {
        (self.stop)() == Halt::Now
    }
}

impl Probe<State, RlvInput> for HaltProbe<'_> {
    #[inline]
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        if r.k.is_multiple_of(HALT_EVERY) && (self.stop)() >= self.level {
            self.halted = true;
            return Ok(Flow::Interrupt);
        }
        Ok(Flow::Continue)
    }
}

/// Runs design `d` built as `built`, with the controller the caller supplies for it (made for
/// this run: `controller`) or else its scenario's own.
fn run_design(
    built: &Built,
    controller: Option<Supplied>,
    recorder: &mut impl Probe<State, RlvInput>,
    watch: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    match controller {
        Some(c) => run_scenario_with(built, c, recorder, watch),
        None => run_scenario_watched(built, recorder, watch),
    }
}

/// The stop kind of a run whose scenario or supplied controller could not be made.
const INVALID: &str = "invalid";

/// A row for a run whose scenario could not be made or built: `message`, the error's text
/// with its causes, is the row's stop message (data of the row, as a stop's message is).
fn invalid_row(p: &Prepared, run: u64, design: usize, values: &[f64], message: String) -> RunRow {
    RunRow {
        run,
        design,
        values: values.to_vec(),
        completed: false,
        stop_kind: Some(INVALID.into()),
        stop_time_s: Some(0.0),
        stop_message: Some(message),
        metrics: vec![None; p.metrics.len()],
        requirements: vec![false; p.campaign.requirements.len()],
    }
}

/// Runs one design in one run: its row, and its coarse series; `trajectory` also records the
/// run as Parquet: the rows `rlv-sim run` writes (every `log_every`-th sample), or every sample
/// with the campaign's `retention.full_rate`. Which samples are written changes nothing else
/// (the row and the series are the same bits). With `stop`, the run is abandoned (`None`, and
/// no trajectory written) when it says [`Halt::Soon`] or beyond, or [`Halt::Now`] for a kept
/// trajectory.
pub(crate) fn run_one(
    p: &Prepared,
    run: u64,
    design: usize,
    values: &[f64],
    trajectory: Option<&Path>,
    stop: Option<Stop>,
) -> Result<Option<(RunRow, Vec<SeriesRow>)>, CampaignError> {
    let d = &p.designs[design];
    let s = match p.scenario(design, values) {
        Ok(s) => s,
        Err(e) => {
            return Ok(Some((
                invalid_row(p, run, design, values, e.to_string()),
                Vec::new(),
            )))
        }
    };
    let file = d.file.display().to_string();
    let built = match s.build(&file, d.file.parent().unwrap_or(Path::new("."))) {
        Ok(b) => b,
        Err(e) => {
            let row = invalid_row(p, run, design, values, chain(&e));
            return Ok(Some((row, Vec::new())));
        }
    };
    let controller = match p.controllers.controller(&d.name, &built) {
        None => None,
        Some(Ok(c)) => Some(c),
        Some(Err(message)) => {
            let why = format!(
                "the controller supplied for design `{}` could not be made: {message}",
                d.name
            );
            return Ok(Some((invalid_row(p, run, design, values, why), Vec::new())));
        }
    };
    let supplied = controller.is_some();
    let mut series = SeriesProbe {
        every: d.series_every,
        rows: Vec::new(),
    };
    let never = || Halt::No;
    let mut halt = HaltProbe {
        stop: stop.unwrap_or(&never),
        level: if trajectory.is_some() {
            Halt::Now
        } else {
            Halt::Soon
        },
        halted: false,
    };
    let report = match trajectory {
        None => run_design(&built, controller, &mut (), &mut (&mut series, &mut halt)),
        Some(path) => {
            let io = |source| CampaignError::Io {
                path: path.display().to_string(),
                what: "writing the trajectory",
                source,
            };
            let f = AtomicFile::create(path).map_err(io)?;
            let recorder = |e| CampaignError::Table {
                path: path.display().to_string(),
                source: TableError::Trajectory(e),
            };
            let mut rec = ParquetRecorder::new(&built.plant, f, &s.name).map_err(recorder)?;
            let report = if p.campaign.retention.full_rate {
                run_design(
                    &built,
                    controller,
                    &mut (),
                    &mut (&mut series, (&mut rec, &mut halt)),
                )
            } else {
                // The rows `rlv-sim run` writes: every `log_every`-th sample.
                run_design(&built, controller, &mut rec, &mut (&mut series, &mut halt))
            };
            let f = rec.finish().map_err(recorder)?;
            if halt.halted || supplied && halt.now() {
                return Ok(None); // the temporary file goes with `f`
            }
            f.commit().map_err(io)?;
            report
        }
    };
    // A supplied controller that failed asks to stop at once (the Python package's, on an
    // exception): the run it ended is abandoned with the others, not written as a stop.
    if halt.halted || supplied && halt.now() {
        return Ok(None);
    }
    let summary = &report.summary;
    let mut metrics = vec![None; p.metrics.len()];
    for (k, v) in table::flatten(summary) {
        if let Some(&i) = p.metric_columns.get(&k) {
            metrics[i] = v.filter(|x| x.is_finite());
        }
    }
    let requirements = p
        .campaign
        .requirements
        .iter()
        .zip(&p.patterns)
        .map(|(r, pat)| match (r, pat) {
            (Requirement::Completes { .. }, _) => summary.completed,
            (Requirement::AtMost { limit, .. }, Some(pat)) => {
                pat.max(&metrics).is_some_and(|v| v <= *limit)
            }
            (Requirement::AtLeast { limit, .. }, Some(pat)) => {
                pat.min(&metrics).is_some_and(|v| v >= *limit)
            }
            _ => false,
        })
        .collect();
    let stop = summary.stop.as_ref();
    let row = RunRow {
        run,
        design,
        values: values.to_vec(),
        completed: summary.completed,
        stop_kind: stop.map(|s| {
            serde_json::to_value(s.kind)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_else(|| "other".into())
        }),
        stop_time_s: stop.map(|s| s.t_s),
        stop_message: stop.map(|s| s.message.clone()),
        metrics,
        requirements,
    };
    Ok(Some((row, series.rows)))
}

/// What one design in one run gives: its row and its coarse series.
pub(crate) type RunOutput = (RunRow, Vec<SeriesRow>);

/// The score ranking the worst runs: the largest `worst_by` value, +∞ without one.
fn score(p: &Prepared, row: &RunRow) -> f64 {
    p.worst_by.max(&row.metrics).unwrap_or(f64::INFINITY)
}

/// The trajectory file of a kept run, relative to the results folder.
pub fn trajectory_name(design: &str, run: u64) -> String {
    format!("trajectories/{design}-run{run:06}.parquet")
}

/// The tallies and the runs whose trajectories to keep, kept as rows arrive in run order: the
/// same bookkeeping for a campaign, a shard and a merge, so merged results keep the same runs.
pub(crate) struct Books {
    pub(crate) tallies: Vec<Tally>,
    worst: Vec<Vec<(f64, u64)>>,
    failures: Vec<Vec<u64>>,
}

impl Books {
    pub(crate) fn new(p: &Prepared) -> Self {
        let n = p.designs.len();
        Self {
            tallies: p
                .designs
                .iter()
                .map(|d| Tally {
                    design: d.name.clone(),
                    runs: 0,
                    passed: 0,
                    requirement_passed: vec![0; p.campaign.requirements.len()],
                    stopped: 0,
                })
                .collect(),
            worst: vec![Vec::new(); n],
            failures: vec![Vec::new(); n],
        }
    }

    /// Counts a row (rows in run order).
    pub(crate) fn add(&mut self, p: &Prepared, row: &RunRow) {
        let retention = &p.campaign.retention;
        let t = &mut self.tallies[row.design];
        t.runs += 1;
        t.passed += u64::from(row.pass());
        t.stopped += u64::from(!row.completed);
        for (c, ok) in t.requirement_passed.iter_mut().zip(&row.requirements) {
            *c += u64::from(*ok);
        }
        // A run whose scenario or controller could not be made has no trajectory to keep.
        if row.stop_kind.as_deref() == Some(INVALID) {
            return;
        }
        if !row.pass() && self.failures[row.design].len() < retention.failures as usize {
            self.failures[row.design].push(row.run);
        }
        let w = &mut self.worst[row.design];
        w.push((score(p, row), row.run));
        // Largest score first; the earlier run first among equal scores.
        w.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        w.truncate(retention.worst as usize);
    }

    /// The runs whose trajectories to keep: per design, the first failures then the worst runs not
    /// already kept, as (design, run, reason).
    pub(crate) fn kept(&self) -> Vec<(usize, u64, &'static str)> {
        let mut out = Vec::new();
        for d in 0..self.tallies.len() {
            let mut keep: Vec<(u64, &str)> =
                self.failures[d].iter().map(|r| (*r, "failure")).collect();
            for (_, r) in &self.worst[d] {
                if !keep.iter().any(|(k, _)| k == r) {
                    keep.push((*r, "worst"));
                }
            }
            out.extend(keep.into_iter().map(|(r, why)| (d, r, why)));
        }
        out
    }
}

/// Writes the trajectories of the runs `books` keeps into `out/trajectories/`: copied
/// from `found` where a shard already has one (the same bits), run again otherwise (a run is a
/// function of its index), each told to `watch` as it begins. The manifest's list of them. At
/// [`Halt::Now`] the trajectories not yet kept are not made.
pub(crate) fn keep_trajectories(
    p: &Prepared,
    out: &Path,
    books: &Books,
    found: &dyn Fn(&str) -> Option<PathBuf>,
    stop: Stop,
    watch: &mut dyn Watch,
) -> Result<Vec<Retained>, CampaignError> {
    let mut retained = Vec::new();
    let kept = books.kept();
    for (k, &(d, run, reason)) in kept.iter().enumerate() {
        let name = &p.designs[d].name;
        watch.writing(&Writing::Trajectory {
            design: name.clone(),
            run,
            number: k + 1,
            of: kept.len(),
        });
        let file = trajectory_name(name, run);
        let target = out.join(&file);
        match found(&file) {
            Some(source) => {
                let io = |source| CampaignError::Io {
                    path: target.display().to_string(),
                    what: "copying a kept trajectory",
                    source,
                };
                let mut to = AtomicFile::create(&target).map_err(io)?;
                let mut from = std::fs::File::open(&source).map_err(io)?;
                std::io::copy(&mut from, &mut to).map_err(io)?;
                to.commit().map_err(io)?;
            }
            None => {
                if stop() == Halt::Now
                    || run_one(p, run, d, &p.values(run), Some(&target), Some(stop))?.is_none()
                {
                    break;
                }
            }
        }
        retained.push(Retained {
            design: name.clone(),
            run,
            reason: reason.into(),
            file,
            full_rate: p.campaign.retention.full_rate,
        });
    }
    Ok(retained)
}
