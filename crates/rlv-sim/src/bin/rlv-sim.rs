//! `rlv-sim`: run or check a scenario.
//!
//! ```text
//! rlv-sim run SCENARIO --out DIR    write DIR/trajectory.csv and DIR/summary.json
//! rlv-sim check SCENARIO            validate the scenario and print the gain audit
//! ```
//!
//! Exit codes: 0 success; 1 the run stopped early (its files are still written); 2 bad usage,
//! an invalid scenario, or an IO failure.

use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use rlv_dynamics::RlvPlant;
use rlv_sim::engine::{Recorder, StepRecord};
use rlv_sim::output::CsvRecorder;
use rlv_sim::{audit, run_scenario, Scenario};

const USAGE: &str = "usage:\n  rlv-sim run SCENARIO --out DIR\n  rlv-sim check SCENARIO";

fn main() -> ExitCode {
    match real_main() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn real_main() -> Result<ExitCode> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("run") => {
            let (mut scenario, mut out) = (None, None);
            let mut it = args[1..].iter();
            while let Some(a) = it.next() {
                match a.as_str() {
                    "--out" => {
                        out = Some(PathBuf::from(it.next().context("--out needs a directory")?))
                    }
                    s if !s.starts_with('-') && scenario.is_none() => {
                        scenario = Some(PathBuf::from(s))
                    }
                    s => bail!("unexpected argument `{s}`\n{USAGE}"),
                }
            }
            let scenario = scenario.context(USAGE)?;
            let out = out.context("missing --out DIR")?;
            run(&scenario, &out)
        }
        Some("check") => {
            let path = args.get(1).context(USAGE)?;
            check(Path::new(path))
        }
        Some("-h" | "--help") => {
            println!("{USAGE}");
            Ok(ExitCode::SUCCESS)
        }
        _ => bail!("{USAGE}"),
    }
}

fn load(path: &Path) -> Result<(Scenario, rlv_sim::Built)> {
    Ok(Scenario::load_and_build(path)?)
}

fn check(path: &Path) -> Result<ExitCode> {
    let (s, b) = load(path)?;
    println!(
        "{}: valid ({} s at {} ms, {} samples)",
        path.display(),
        s.duration_s,
        s.sample_time_s.get() * 1e3,
        b.timing.samples()
    );
    let audits = audit::audit(&s);
    if audits.is_empty() {
        println!("no gain conditions apply to these blocks");
    }
    for a in audits {
        print!("{a}");
    }
    Ok(ExitCode::SUCCESS)
}

/// Forwards to the CSV recorder and prints progress on a terminal.
struct WithProgress<'a, R> {
    inner: R,
    duration: f64,
    h: f64,
    next_report: f64,
    show: bool,
    _plant: std::marker::PhantomData<&'a RlvPlant>,
}

impl<R: Recorder<RlvPlant>> Recorder<RlvPlant> for WithProgress<'_, R> {
    fn record(&mut self, r: &StepRecord<'_, RlvPlant>) -> Result<bool, String> {
        let t = r.k as f64 * self.h;
        if self.show && t >= self.next_report {
            eprint!(
                "\r  t = {t:6.2} s / {:.2} s ({:3.0} %)",
                self.duration,
                100.0 * t / self.duration
            );
            let _ = std::io::stderr().flush();
            self.next_report = t + self.duration / 50.0;
        }
        self.inner.record(r)
    }
}

fn run(path: &Path, out: &Path) -> Result<ExitCode> {
    let (s, b) = load(path)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let csv_path = out.join("trajectory.csv");
    let file = std::fs::File::create(&csv_path)
        .with_context(|| format!("creating {}", csv_path.display()))?;
    let mut rec = WithProgress {
        inner: CsvRecorder::new(&b.plant, b.timing.sample_time, BufWriter::new(file)),
        duration: s.duration_s.get(),
        h: b.timing.sample_time,
        next_report: 0.0,
        show: std::io::stderr().is_terminal(),
        _plant: std::marker::PhantomData,
    };
    let t0 = Instant::now();
    let mut report = run_scenario(&s, &b, &mut rec);
    let wall = t0.elapsed().as_secs_f64();
    if rec.show {
        eprintln!();
    }
    rec.inner
        .finish()
        .with_context(|| format!("writing {}", csv_path.display()))?;
    let rtf = report.summary.simulated_time_s / wall.max(1e-9);
    report.summary.performance.wall_time_s = wall;
    report.summary.performance.real_time_factor = rtf;
    let summary_path = out.join("summary.json");
    std::fs::write(
        &summary_path,
        serde_json::to_string_pretty(&report.summary)? + "\n",
    )
    .with_context(|| format!("writing {}", summary_path.display()))?;
    println!(
        "wrote {} and {}",
        csv_path.display(),
        summary_path.display()
    );
    for c in &report.summary.channels {
        println!(
            "  {:5}: settled {} , RMS error {:.4}°, max {:.4}°",
            c.name,
            c.settle_time_s
                .map_or("never".to_owned(), |t| format!("at {t:.3} s")),
            c.rms_error_deg,
            c.max_error_deg
        );
    }
    println!("  {rtf:.0}× real time ({wall:.3} s wall)");
    if let Some(stop) = &report.summary.stop {
        eprintln!("the run stopped early: {stop}");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
