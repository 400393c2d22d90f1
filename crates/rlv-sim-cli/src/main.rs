//! `rlv-sim`: run or check a scenario.
//!
//! ```text
//! rlv-sim run SCENARIO --out DIR [--format csv|parquet|both|none] [--allow-large]
//!                                    write DIR/trajectory.csv (or .parquet, both, or
//!                                    none) and DIR/summary.json
//! rlv-sim check SCENARIO [--allow-large]   validate, estimate the cost, print the audit
//! rlv-sim check CAMPAIGN               validate every design, path and pattern; the cost
//! rlv-sim campaign CAMPAIGN --out DIR [--jobs K] [--runs N] [--shard i/N|slurm]
//!                                    run a Monte Carlo campaign (or one shard) into DIR
//! rlv-sim campaign merge DIR [--campaign FILE]
//!                                    merge the shards in DIR into one campaign's results
//! rlv-sim campaign resume DIR [--campaign FILE] [--jobs K]
//!                                    run only the runs no shard in DIR holds
//! rlv-sim campaign report DIR          write DIR/report/report.md and its figures
//! rlv-sim campaign rerun DIR --run N [--design NAME] [--campaign FILE]
//!                                    run one run again, full rate, and compare with its row
//! ```
//!
//! Exit codes: 0 success; 1 the run stopped early (its files are still written); 2 bad usage,
//! an invalid scenario, a run above the size limits without `--allow-large`, or an IO failure
//! (an output file, standard output or standard error that cannot be written); 130 or 143
//! the run was interrupted by SIGINT or SIGTERM (its files hold the run up to the stop).
//!
//! A closed pipe on standard output or standard error (`rlv-sim check x.ron | head -1`) ends
//! the printing quietly: nothing more is written to that stream, and the exit code is the
//! work's (0 when it succeeded). Any other write failure on them exits 2 with one line on
//! standard error, if it can still be written.
//!
//! `run` writes its files to hidden temporary files beside their final names and renames them
//! when complete; it removes the outputs of an earlier run first. A trajectory that could not
//! be written whole (a full disk) is not kept, and `summary.json` says why.

mod campaign;

use std::fmt;
use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result};
use cascade_sim::{Flow, Probe, ProbeError, Record, StopReason};
use clap::{Parser, Subcommand};
use rlv_dynamics::{RlvInput, State};
use rlv_files::{remove_stale, AtomicFile};
use rlv_output::{CsvRecorder, Format, ParquetRecorder, TrajectoryRecorders};
use rlv_scenario::audit;
use rlv_sim::summary::{StopKind, StopStage, StopSummary, Summary};
use rlv_sim::{budget, run_scenario_watched, Built, RunReport, Scenario};

/// Closed-loop reentry attitude simulation of the aeroservoelastic RLV.
#[derive(Debug, Parser)]
#[command(name = "rlv-sim", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario: write DIR/trajectory.csv (or .parquet, or both) and DIR/summary.json.
    Run {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// The output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Which trajectory files to write (trajectory.csv, trajectory.parquet, both, or none:
        /// summary.json only).
        #[arg(long, value_enum, default_value_t = FormatArg::Csv)]
        format: FormatArg,
        /// Run even above the size limits (samples, RK4 steps, output bytes).
        #[arg(long)]
        allow_large: bool,
    },
    /// Validate a scenario (estimate its cost, print the gain audit of Theorems 1–4) or a
    /// campaign (every design, dispersion path and metric pattern; the cost).
    Check {
        /// The scenario or campaign file (RON).
        scenario: PathBuf,
        /// Accept a scenario above the size limits.
        #[arg(long)]
        allow_large: bool,
    },
    /// Run a Monte Carlo campaign (or report on one, or rerun one of its runs).
    Campaign(campaign::CampaignArgs),
}

/// `--format`: which trajectory files a run writes ([`Format`], named for the command line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum FormatArg {
    /// `trajectory.csv` only.
    Csv,
    /// `trajectory.parquet` only.
    Parquet,
    /// Both files, with the same rows.
    Both,
    /// No trajectory file: `summary.json` only (the summary is measured at the full rate
    /// whatever the format).
    None,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Csv => Format::Csv,
            FormatArg::Parquet => Format::Parquet,
            FormatArg::Both => Format::Both,
            FormatArg::None => Format::None,
        }
    }
}

fn main() -> ExitCode {
    let mut console = Console::default();
    let code = match Cli::try_parse() {
        Ok(cli) => dispatch(&cli, &mut console),
        Err(e) => usage(&e, &mut console),
    };
    console.finish(code)
}

/// Help and version go to standard output (exit 0), usage errors to standard error (exit 2).
fn usage(e: &clap::Error, console: &mut Console) -> u8 {
    let text = e.render().to_string();
    if e.use_stderr() {
        console.err(format_args!("{text}"));
    } else {
        console.out(format_args!("{text}"));
    }
    e.exit_code().clamp(0, 255) as u8
}

fn dispatch(cli: &Cli, console: &mut Console) -> u8 {
    let result = match &cli.command {
        Command::Run {
            scenario,
            out,
            format,
            allow_large,
        } => run(scenario, out, (*format).into(), *allow_large, console),
        Command::Check {
            scenario,
            allow_large,
        } => match campaign::is_campaign_file(scenario) {
            true => campaign::check(scenario, console),
            false => check(scenario, *allow_large, console),
        },
        Command::Campaign(args) => campaign::dispatch(args, console),
    };
    result.unwrap_or_else(|e| {
        console.err(format_args!("error: {e:#}\n"));
        2
    })
}

/// Which standard stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stream {
    Out,
    Err,
}

impl fmt::Display for Stream {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stream::Out => "standard output",
            Stream::Err => "standard error",
        })
    }
}

/// All the printing of the command: writes that return their errors, remembered per stream.
/// After a stream failed, nothing more is written to it; [`Console::finish`] turns the first
/// failure into the exit code.
#[derive(Default)]
pub(crate) struct Console {
    failed: [Option<io::Error>; 2],
}

impl Console {
    pub(crate) fn out(&mut self, text: fmt::Arguments) {
        let _ = self.write(Stream::Out, text);
    }

    pub(crate) fn err(&mut self, text: fmt::Arguments) {
        let _ = self.write(Stream::Err, text);
    }

    /// Writes and flushes `text`; a failure is remembered and returned.
    fn write(&mut self, stream: Stream, text: fmt::Arguments) -> io::Result<()> {
        let slot = &mut self.failed[stream as usize];
        if slot.is_some() {
            return Err(io::Error::other("the stream failed before"));
        }
        let result = match stream {
            Stream::Out => write_flush(&mut io::stdout().lock(), text),
            Stream::Err => write_flush(&mut io::stderr().lock(), text),
        };
        if let Err(e) = &result {
            *slot = Some(io::Error::new(e.kind(), e.to_string()));
        }
        result
    }

    /// The exit code: `code` if every write succeeded or a pipe was closed, 2 (with one line
    /// on standard error, if it still works) if a stream failed otherwise.
    fn finish(mut self, code: u8) -> ExitCode {
        let broken = [Stream::Out, Stream::Err].into_iter().find_map(|s| {
            let e = self.failed[s as usize].as_ref()?;
            (e.kind() != io::ErrorKind::BrokenPipe).then(|| (s, e.to_string()))
        });
        match broken {
            None => ExitCode::from(code),
            Some((stream, e)) => {
                self.failed[Stream::Err as usize] = None;
                self.err(format_args!("error: cannot write to {stream}: {e}\n"));
                ExitCode::from(2)
            }
        }
    }
}

fn write_flush(w: &mut impl Write, text: fmt::Arguments) -> io::Result<()> {
    w.write_fmt(text)?;
    w.flush()
}

fn load(path: &Path) -> Result<(Scenario, Built)> {
    Ok(Scenario::load_and_build(path)?)
}

fn check(path: &Path, allow_large: bool, console: &mut Console) -> Result<u8> {
    let (s, b) = load(path)?;
    let cost = budget::estimate(&s, &b);
    let file = path.display().to_string();
    if let Err(e) = cost.check(&s, &file, allow_large) {
        console.out(format_args!("{file}: {cost}\n"));
        return Err(e.into());
    }
    console.out(format_args!(
        "{file}: valid ({} s at {} ms, {} samples)\n  {cost}\n",
        s.duration_s.get(),
        s.sample_time_s.get() * 1e3,
        b.timing.samples()
    ));
    for note in &b.notes {
        console.out(format_args!("note: {note}\n"));
    }
    let audits = audit::audit(&s);
    if audits.is_empty() {
        console.out(format_args!("no gain conditions apply to these blocks\n"));
    }
    for a in audits {
        console.out(format_args!("{a}"));
    }
    Ok(0)
}

/// Prints the progress of a run on a terminal; a failure to print does not stop the run.
struct Progress {
    show: bool,
    duration: f64,
    next_report: f64,
}

impl Probe<State, RlvInput> for Progress {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        if self.show && r.t >= self.next_report {
            let _ = write_flush(
                &mut io::stderr().lock(),
                format_args!(
                    "\r  t = {:6.2} s / {:.2} s ({:3.0} %)",
                    r.t,
                    self.duration,
                    100.0 * r.t / self.duration
                ),
            );
            self.next_report = r.t + self.duration / 50.0;
        }
        Ok(Flow::Continue)
    }
}

/// SIGINT and SIGTERM, caught: the run ends at the next sample with its files written.
#[derive(Clone, Default)]
pub(crate) struct Interrupts(Arc<AtomicUsize>);

impl Interrupts {
    /// Catches SIGINT and SIGTERM from now on (the flag holds the last signal's number).
    pub(crate) fn register() -> io::Result<Self> {
        let flag = Self::default();
        for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            signal_hook::flag::register_usize(signal, Arc::clone(&flag.0), signal as usize)?;
        }
        Ok(flag)
    }

    /// The signal caught, if any.
    pub(crate) fn caught(&self) -> Option<usize> {
        Some(self.0.load(Ordering::Relaxed)).filter(|&s| s != 0)
    }
}

impl Probe<State, RlvInput> for Interrupts {
    #[inline]
    fn observe(&mut self, _: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        Ok(match self.caught() {
            Some(_) => Flow::Interrupt,
            None => Flow::Continue,
        })
    }
}

/// The signal's name and the exit code for it (128 + its number).
pub(crate) fn signal_name(signal: usize) -> (&'static str, u8) {
    let name = match signal as i32 {
        signal_hook::consts::SIGINT => "SIGINT",
        signal_hook::consts::SIGTERM => "SIGTERM",
        _ => "a signal",
    };
    (name, (128 + signal).min(255) as u8)
}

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
    (s, b): (&Scenario, &Built),
    outputs: &Outputs,
    mut recorders: TrajectoryRecorders<'_, C, P>,
    interrupts: &Interrupts,
    progress: Progress,
) -> Written {
    let t0 = Instant::now();
    let mut watch = (interrupts.clone(), progress);
    let mut report = run_scenario_watched(s, b, &mut recorders, &mut watch);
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

fn run(
    path: &Path,
    out: &Path,
    format: Format,
    allow_large: bool,
    console: &mut Console,
) -> Result<u8> {
    let (s, b) = load(path)?;
    let cost = budget::estimate(&s, &b);
    let cost = match format {
        Format::None => cost.without_trajectory(),
        _ => cost,
    };
    cost.check(&s, &path.display().to_string(), allow_large)?;
    let outputs = Outputs::prepare(out, format)?;
    let recorders = outputs.recorders(&b, &s.name)?;
    let interrupts = Interrupts::register().context("catching SIGINT and SIGTERM")?;
    let show = io::stderr().is_terminal();
    let progress = Progress {
        show,
        duration: s.duration_s.get(),
        next_report: 0.0,
    };
    let written = run_into((&s, &b), &outputs, recorders, &interrupts, progress);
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

    fn scenario(duration: &str) -> (Scenario, Built) {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let text = std::fs::read_to_string(root.join("paper.ron"))
            .unwrap()
            .replace("duration_s: 40.0", &format!("duration_s: {duration}"));
        let s = Scenario::from_ron("short.ron", &text).unwrap();
        let b = s.build("short.ron", &root).unwrap();
        (s, b)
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
        let (s, b) = scenario("1.0");
        for left in [0, 1, 5000, 20_000] {
            let dir = temp(&format!("full-{left}"));
            std::fs::write(dir.join("summary.json"), "{\"completed\": true}").unwrap();
            let outputs = Outputs::prepare(&dir, Format::Csv).unwrap();
            let file = AtomicFile::create(&outputs.trajectory).unwrap();
            let sink = FullAfter { file, left };
            let w = run_into(
                (&s, &b),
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
        let (s, b) = scenario("0.2");
        let dir = temp("complete");
        let outputs = Outputs::prepare(&dir, Format::Csv).unwrap();
        let file = AtomicFile::create(&outputs.trajectory).unwrap();
        let w = run_into(
            (&s, &b),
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
        let (s, b) = scenario("0.2");
        let dir = temp("interrupt");
        let outputs = Outputs::prepare(&dir, Format::Csv).unwrap();
        let file = AtomicFile::create(&outputs.trajectory).unwrap();
        let interrupts = Interrupts::default();
        interrupts
            .0
            .store(signal_hook::consts::SIGTERM as usize, Ordering::Relaxed);
        let w = run_into((&s, &b), &outputs, csv_only(&b, file), &interrupts, quiet());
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
