//! `rlv-sim run SCENARIO --out DIR`: the run with its trajectory and summary written beside
//! their final names and renamed into place, the end of the run described in the summary, and
//! what the command prints.

use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use cascade_sim::StopReason;
use rlv_files::{remove_stale, AtomicFile};
use rlv_output::{CsvRecorder, Format, ParquetRecorder, TrajectoryRecorders};
use rlv_sim::summary::{StopKind, StopStage, StopSummary, Summary};
use rlv_sim::{budget, run_scenario_watched, Built, RunReport};

use crate::console::Console;
use crate::signals::{signal_name, Interrupts, Progress};

/// Where a trajectory goes while it is written: the temporary file, or (in tests) a writer
/// around it.
trait Sink: Write {
    /// The file, to commit.
    fn into_file(self) -> AtomicFile;
}

impl Sink for AtomicFile {
    fn into_file(self) -> AtomicFile {
        self
    }
}

/// The files of a run, in its output directory.
struct Outputs {
    /// trajectory.csv.
    trajectory: PathBuf,
    /// trajectory.parquet.
    parquet: PathBuf,
    summary: PathBuf,
    /// Which trajectory files are written.
    format: Format,
}

impl Outputs {
    /// Creates `dir` and removes the outputs of an earlier run (every trajectory format, so
    /// no stale file sits beside the new summary).
    fn prepare(dir: &Path, format: Format) -> Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let outputs = Self {
            trajectory: dir.join("trajectory.csv"),
            parquet: dir.join("trajectory.parquet"),
            summary: dir.join("summary.json"),
            format,
        };
        for stale in [&outputs.summary, &outputs.trajectory, &outputs.parquet] {
            remove_stale(stale).with_context(|| format!("removing {}", stale.display()))?;
        }
        Ok(outputs)
    }

    /// The trajectory files written, as paths.
    fn trajectories(&self) -> Vec<&Path> {
        let mut paths = Vec::new();
        if self.format.csv() {
            paths.push(self.trajectory.as_path());
        }
        if self.format.parquet() {
            paths.push(self.parquet.as_path());
        }
        paths
    }

    /// The trajectory files' names, for messages (`trajectory.csv and trajectory.parquet`;
    /// `summary.json` when no trajectory is written).
    fn names(&self) -> String {
        let mut paths = self.trajectories();
        if paths.is_empty() {
            paths.push(self.summary.as_path());
        }
        let names: Vec<String> = paths
            .iter()
            .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect();
        names.join(" and ")
    }

    /// The trajectory recorders of these outputs, writing to temporary files.
    fn recorders<'a>(
        &self,
        b: &'a Built,
        scenario: &str,
    ) -> Result<TrajectoryRecorders<'a, AtomicFile, AtomicFile>> {
        let create = |path: &Path| {
            AtomicFile::create(path).with_context(|| format!("creating {}", path.display()))
        };
        let csv = match self.format.csv() {
            true => Some(CsvRecorder::new(&b.plant, create(&self.trajectory)?)),
            false => None,
        };
        let parquet = match self.format.parquet() {
            true => Some(
                ParquetRecorder::new(&b.plant, create(&self.parquet)?, scenario)
                    .with_context(|| format!("starting {}", self.parquet.display()))?,
            ),
            false => None,
        };
        Ok(TrajectoryRecorders::new(&b.plant, csv, parquet))
    }
}

/// What a run wrote: the report (its summary as written) and how writing went.
struct Written {
    report: RunReport,
    /// The trajectory's failure, if it was not written whole.
    trajectory: Option<anyhow::Error>,
    /// The summary's failure, if it was not written.
    summary: Option<anyhow::Error>,
    /// The signal that interrupted the run, if one did.
    signal: Option<usize>,
}

/// Runs the scenario into `outputs`: the trajectory through `recorders`, then the summary,
/// each renamed into place when complete. `interrupts` and `progress` see every sample; the
/// wall time of the run goes into the summary.
fn run_into<C: Sink, P: Sink + Send>(
    b: &Built,
    outputs: &Outputs,
    mut recorders: TrajectoryRecorders<'_, C, P>,
    interrupts: &Interrupts,
    progress: Progress,
) -> Written {
    let t0 = Instant::now();
    let mut watch = (interrupts.clone(), progress);
    let mut report = run_scenario_watched(b, &mut recorders, &mut watch);
    let wall = t0.elapsed().as_secs_f64();
    let trajectory = finish_trajectory(recorders, &report, outputs).err();
    let signal = match &report.stop {
        Some(stop) if matches!(stop.reason, StopReason::Interrupted) => interrupts.caught(),
        _ => None,
    };
    describe_end(&mut report, &outputs.names(), signal, trajectory.as_ref());
    report.summary.performance.wall_time_s = wall;
    report.summary.performance.real_time_factor = report.summary.simulated_time_s / wall.max(1e-9);
    let summary = write_summary(&report.summary, &outputs.summary).err();
    Written {
        report,
        trajectory,
        summary,
        signal,
    }
}

/// Commits the trajectory files, unless writing them failed during the run (a last row may be
/// cut: the temporary files are removed).
fn finish_trajectory<C: Sink, P: Sink + Send>(
    recorders: TrajectoryRecorders<'_, C, P>,
    report: &RunReport,
    outputs: &Outputs,
) -> Result<()> {
    let paths: Vec<String> = outputs
        .trajectories()
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    let what = || format!("writing {}", paths.join(" and "));
    if let Some(stop) = &report.stop {
        if let StopReason::Probe(e) = &stop.reason {
            return Err(anyhow::anyhow!("{e}")).with_context(what);
        }
    }
    let (csv, parquet) = recorders.finish().with_context(what)?;
    // Both are finished before either is renamed into place: a failure keeps neither.
    let files: Vec<AtomicFile> = [csv.map(Sink::into_file), parquet.map(Sink::into_file)]
        .into_iter()
        .flatten()
        .collect();
    for file in files {
        file.commit().with_context(what)?;
    }
    Ok(())
}

/// Makes the summary say how the run ended: interrupted by which signal, or with a trajectory
/// that could not be written.
fn describe_end(
    report: &mut RunReport,
    names: &str,
    signal: Option<usize>,
    trajectory: Option<&anyhow::Error>,
) {
    let summary = &mut report.summary;
    if let (Some(signal), Some(stop)) = (signal, summary.stop.as_mut()) {
        stop.message = format!(
            "interrupted by {} at t = {:.4} s (sample {}); {names} holds the run up to there",
            signal_name(signal).0,
            stop.t_s,
            stop.sample
        );
    }
    if let Some(e) = trajectory {
        summary.completed = false;
        let failed_in_run = report
            .stop
            .as_ref()
            .is_some_and(|stop| matches!(stop.reason, StopReason::Probe(_)));
        let note = format!("{names} was not written (a partial trajectory is not kept)");
        match summary.stop.as_mut() {
            // The stop already says that writing failed, when and why.
            Some(stop) if failed_in_run => stop.message = format!("{}; {note}", stop.message),
            Some(stop) => stop.message = format!("{}; {e:#}; {note}", stop.message),
            // The run completed; writing the trajectory failed when it was finished.
            None => {
                summary.stop = Some(StopSummary {
                    kind: StopKind::Probe,
                    t_s: summary.simulated_time_s,
                    sample: summary.samples,
                    stage: StopStage::Recording,
                    message: format!("{e:#}; {note}"),
                })
            }
        }
    }
}

fn write_summary(summary: &Summary, path: &Path) -> Result<()> {
    let what = || format!("writing {}", path.display());
    let text = serde_json::to_string_pretty(summary)? + "\n";
    let mut file = AtomicFile::create(path).with_context(what)?;
    file.write_all(text.as_bytes()).with_context(what)?;
    file.commit().with_context(what)?;
    Ok(())
}

/// Holds the output folder `out` (created if missing) for the whole run, and removes the
/// temporary files that runs killed in it left (holding it, no other run is writing there).
fn hold(out: &Path, what: &str) -> Result<rlv_files::FolderLock> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let lock = rlv_files::FolderLock::acquire(out, rlv_files::LockMode::Exclusive, what)?;
    let entries = std::fs::read_dir(out).with_context(|| format!("listing {}", out.display()))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if rlv_files::is_temp_name(&name) && entry.file_type().is_ok_and(|t| t.is_file()) {
            remove_stale(&entry.path())
                .with_context(|| format!("removing {}", entry.path().display()))?;
        }
    }
    Ok(lock)
}

pub(crate) fn run(
    path: &Path,
    settings: &[rlv_scenario::Setting],
    out: &Path,
    format: Format,
    allow_large: bool,
    console: &mut Console,
) -> Result<u8> {
    let b = crate::load(path, settings)?;
    let s = b.scenario();
    let cost = budget::estimate(&b);
    let cost = match format {
        Format::None => cost.without_trajectory(),
        _ => cost,
    };
    cost.check(&path.display().to_string(), allow_large)?;
    let _held = hold(out, &format!("rlv-sim run {}", path.display()))?;
    let outputs = Outputs::prepare(out, format)?;
    let recorders = outputs.recorders(&b, &s.name)?;
    let interrupts = Interrupts::register().context("catching SIGINT and SIGTERM")?;
    let show = io::stderr().is_terminal();
    let progress = Progress {
        show,
        duration: s.duration_s.get(),
        next_report: 0.0,
    };
    let written = run_into(&b, &outputs, recorders, &interrupts, progress);
    if show {
        console.err(format_args!("\n"));
    }
    report(&written, &outputs, console)
}

/// Prints what a run wrote and returns its exit code.
fn report(written: &Written, outputs: &Outputs, console: &mut Console) -> Result<u8> {
    if let Some(e) = &written.summary {
        if let Some(t) = &written.trajectory {
            console.err(format_args!("error: {t:#}\n"));
        }
        return Err(anyhow::anyhow!("{e:#}"));
    }
    let summary = &written.report.summary;
    if let Some(e) = &written.trajectory {
        console.err(format_args!(
            "error: {e:#}; the trajectory was not kept; {} says where the run stopped\n",
            outputs.summary.display()
        ));
        return Ok(2);
    }
    for path in outputs.trajectories() {
        console.out(format_args!("wrote {}\n", path.display()));
    }
    console.out(format_args!("wrote {}\n", outputs.summary.display()));
    for c in &summary.channels {
        let settled = c
            .settle_time_s
            .value()
            .map_or("never".to_owned(), |t| format!("at {t:.3} s"));
        console.out(format_args!(
            "  {:5}: settled {settled} , RMS error {:.4}°, max {:.4}°\n",
            c.name, c.rms_error_deg, c.max_error_deg
        ));
    }
    let perf = &summary.performance;
    console.out(format_args!(
        "  {:.0}× real time ({:.3} s wall)\n",
        perf.real_time_factor, perf.wall_time_s
    ));
    if let Some(signal) = written.signal {
        let (name, code) = signal_name(signal);
        console.err(format_args!(
            "interrupted by {name}: the files hold the run up to the stop\n"
        ));
        return Ok(code);
    }
    if let Some(stop) = &summary.stop {
        console.err(format_args!("the run stopped early: {}\n", stop.message));
        return Ok(1);
    }
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that fails with "no space" after `left` bytes, like a full disk.
    struct FullAfter {
        file: AtomicFile,
        left: usize,
    }

    impl Write for FullAfter {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.left == 0 {
                return Err(io::Error::other("no space left on device"));
            }
            let n = buf.len().min(self.left);
            self.left -= n;
            self.file.write(&buf[..n])
        }

        fn flush(&mut self) -> io::Result<()> {
            self.file.flush()
        }
    }

    impl Sink for FullAfter {
        fn into_file(self) -> AtomicFile {
            self.file
        }
    }

    /// The recorders of a CSV-only run into `sink`.
    fn csv_only<W: Sink>(b: &Built, sink: W) -> TrajectoryRecorders<'_, W, AtomicFile> {
        TrajectoryRecorders::new(&b.plant, Some(CsvRecorder::new(&b.plant, sink)), None)
    }

    fn scenario(duration: &str) -> Built {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let text = std::fs::read_to_string(root.join("paper.ron"))
            .unwrap()
            .replace("duration_s: 40.0", &format!("duration_s: {duration}"));
        let s = rlv_sim::Scenario::from_ron("short.ron", &text).unwrap();
        s.build("short.ron", &root).unwrap()
    }

    fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("rlv-sim-bin-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn quiet() -> Progress {
        Progress {
            show: false,
            duration: 1.0,
            next_report: 0.0,
        }
    }

    fn summary(dir: &Path) -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
    }

    /// A full disk mid-run: the run stops, the partial trajectory is not kept under any name,
    /// and the summary (written where space remains) says the run did not complete and why.
    #[test]
    fn a_full_disk_keeps_no_partial_trajectory_and_says_why() {
        let b = scenario("1.0");
        for left in [0, 1, 5000, 20_000] {
            let dir = temp(&format!("full-{left}"));
            std::fs::write(dir.join("summary.json"), "{\"completed\": true}").unwrap();
            let outputs = Outputs::prepare(&dir, Format::Csv).unwrap();
            let file = AtomicFile::create(&outputs.trajectory).unwrap();
            let sink = FullAfter { file, left };
            let w = run_into(
                &b,
                &outputs,
                csv_only(&b, sink),
                &Interrupts::default(),
                quiet(),
            );
            assert!(w.trajectory.is_some(), "{left}: the failure is reported");
            assert!(w.summary.is_none());
            assert_eq!(
                names(&dir),
                ["summary.json"],
                "{left}: no partial trajectory"
            );
            let j = summary(&dir);
            assert_eq!(j["completed"], false, "{left}");
            let stop = j["stop"]["message"].as_str().unwrap();
            assert!(
                stop.contains("trajectory.csv") && stop.contains("not written"),
                "{left}: {stop}"
            );
            // Metrics stop where the writing stopped: fewer samples than the run's 1000.
            assert!(j["samples"].as_u64().unwrap() < 1000, "{left}");
            let mut console = Console::default();
            assert_eq!(report(&w, &outputs, &mut console).unwrap(), 2);
        }
    }

    /// A run that completes writes both files under their final names and no temporary file.
    #[test]
    fn a_complete_run_renames_both_files_into_place() {
        let b = scenario("0.2");
        let dir = temp("complete");
        let outputs = Outputs::prepare(&dir, Format::Csv).unwrap();
        let file = AtomicFile::create(&outputs.trajectory).unwrap();
        let w = run_into(
            &b,
            &outputs,
            csv_only(&b, file),
            &Interrupts::default(),
            quiet(),
        );
        assert!(w.trajectory.is_none() && w.summary.is_none());
        assert_eq!(names(&dir), ["summary.json", "trajectory.csv"]);
        assert_eq!(summary(&dir)["completed"], true);
        let csv = std::fs::read_to_string(&outputs.trajectory).unwrap();
        assert_eq!(csv.lines().count(), 1 + 20);
    }

    /// An interrupt flag set before the run stops it at its first sample: the trajectory holds
    /// that sample, and the summary names the signal.
    #[test]
    fn an_interrupt_keeps_the_trajectory_up_to_the_stop() {
        let b = scenario("0.2");
        let dir = temp("interrupt");
        let outputs = Outputs::prepare(&dir, Format::Csv).unwrap();
        let file = AtomicFile::create(&outputs.trajectory).unwrap();
        let interrupts = Interrupts::default();
        interrupts.set(signal_hook::consts::SIGTERM as usize);
        let w = run_into(&b, &outputs, csv_only(&b, file), &interrupts, quiet());
        assert_eq!(w.signal, Some(signal_hook::consts::SIGTERM as usize));
        assert_eq!(names(&dir), ["summary.json", "trajectory.csv"]);
        let j = summary(&dir);
        assert_eq!(j["completed"], false);
        assert_eq!(j["stop"]["kind"], "interrupted");
        assert!(j["stop"]["message"]
            .as_str()
            .unwrap()
            .starts_with("interrupted by SIGTERM"));
        let csv = std::fs::read_to_string(&outputs.trajectory).unwrap();
        assert_eq!(csv.lines().count(), 2, "the header and sample 0");
        let mut console = Console::default();
        assert_eq!(report(&w, &outputs, &mut console).unwrap(), 143);
    }
}
