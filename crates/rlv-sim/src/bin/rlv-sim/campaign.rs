//! `rlv-sim campaign …` and `rlv-sim check CAMPAIGN`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use rlv_sim::campaign::{self, Options, Prepared, Progress};

use crate::{signal_name, Console, Interrupts};

/// `rlv-sim campaign`: run a campaign, or act on a results folder.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct CampaignArgs {
    #[command(subcommand)]
    action: Option<Action>,
    /// The campaign file (RON).
    #[arg(required = true)]
    campaign: Option<PathBuf>,
    /// The results folder (created if missing; earlier results in it are replaced).
    #[arg(long, value_name = "DIR", required = true)]
    out: Option<PathBuf>,
    /// Threads (default: one per core).
    #[arg(long, value_name = "K")]
    jobs: Option<usize>,
    /// Run only runs 0..N-1 of the campaign (a prefix: the same values as in the full campaign).
    #[arg(long, value_name = "N")]
    runs: Option<u64>,
}

#[derive(Debug, Subcommand)]
enum Action {
    /// Write DIR/report/report.md and its figures from a results folder.
    Report {
        /// The results folder.
        dir: PathBuf,
    },
    /// Run one run of a campaign again at full rate (every design, or one) and compare it
    /// with its row in DIR/runs.csv.
    Rerun {
        /// The results folder.
        dir: PathBuf,
        /// The run index.
        #[arg(long, value_name = "N")]
        run: u64,
        /// Only this design (its scenario name).
        #[arg(long, value_name = "NAME")]
        design: Option<String>,
        /// The campaign file, where it is not at the path the manifest records (run from
        /// another folder).
        #[arg(long, value_name = "FILE")]
        campaign: Option<PathBuf>,
    },
}

/// Whether `path` holds a campaign (its first item is `Campaign(`), not a scenario.
pub fn is_campaign_file(path: &Path) -> bool {
    rlv_sim::files::read_text(path).is_ok_and(|t| campaign::is_campaign_text(&t))
}

pub fn dispatch(args: &CampaignArgs, console: &mut Console) -> Result<u8> {
    match &args.action {
        Some(Action::Report { dir }) => report(dir, console),
        Some(Action::Rerun {
            dir,
            run,
            design,
            campaign,
        }) => rerun(dir, *run, design.as_deref(), campaign.as_deref(), console),
        None => match (&args.campaign, &args.out) {
            (Some(file), Some(out)) => run(file, out, args.jobs, args.runs, console),
            _ => anyhow::bail!("name the campaign file and --out DIR"),
        },
    }
}

/// The wall time of one sample of each design, measured on a short run (the library reads no
/// clock; the estimate is the command's).
fn sample_cost(p: &Prepared) -> Result<Vec<f64>> {
    let mut costs = Vec::new();
    for d in &p.designs {
        let short = d
            .scenario
            .shortened(500)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let samples = short.samples() as f64;
        let file = d.file.display().to_string();
        let built = short.build(&file, d.file.parent().unwrap_or(Path::new(".")))?;
        let t0 = Instant::now();
        let _ = rlv_sim::run_scenario(&short, &built, &mut ());
        costs.push(t0.elapsed().as_secs_f64() / samples);
    }
    Ok(costs)
}

/// Threads the campaign will use.
fn threads(jobs: Option<usize>) -> usize {
    jobs.filter(|&j| j > 0).unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    })
}

fn estimate(p: &Prepared, runs: u64, jobs: usize) -> Result<String> {
    let costs = sample_cost(p)?;
    let mut samples = 0.0;
    let mut cpu = 0.0;
    for (d, c) in p.designs.iter().zip(&costs) {
        let n = d.scenario.samples() as f64 * runs as f64;
        samples += n;
        cpu += n * c;
    }
    Ok(format!(
        "{runs} runs × {} designs = {} simulations, {samples:.3e} samples; about {cpu:.0} CPU-s, {:.0} s on {jobs} threads (measured on a short run of each design)",
        p.designs.len(),
        runs * p.designs.len() as u64,
        cpu / jobs as f64
    ))
}

pub fn check(path: &Path, console: &mut Console) -> Result<u8> {
    let p = Prepared::load(path)?;
    let file = path.display().to_string();
    let c = &p.campaign;
    console.out(format_args!(
        "{file}: valid campaign `{}`: {} runs, master seed {}, {:?} sampling\n",
        c.name,
        c.runs.get(),
        c.seed,
        c.sampling
    ));
    for d in &p.designs {
        console.out(format_args!(
            "  design `{}` ({}): {} s at {} ms\n",
            d.name,
            d.file.display(),
            d.scenario.duration_s.get(),
            d.scenario.sample_time_s.get() * 1e3
        ));
    }
    for d in &c.dispersions {
        console.out(format_args!(
            "  dispersion `{}`: {} ~ {}{}\n",
            d.name,
            d.path,
            d.distribution,
            if d.only.is_empty() {
                String::new()
            } else {
                format!(" (only {})", d.only.join(", "))
            }
        ));
    }
    for (r, pat) in c.requirements.iter().zip(&p.patterns) {
        let n = pat.as_ref().map_or(0, |p| p.columns.len());
        console.out(format_args!(
            "  requirement `{}`: {}{}\n",
            r.name(),
            r.describe(),
            if n > 0 {
                format!(" ({n} metrics)")
            } else {
                String::new()
            }
        ));
    }
    console.out(format_args!(
        "  {} summary metrics per run; every path accepts both ends of its distribution\n  cost: {}\n",
        p.metrics.len(),
        estimate(&p, u64::from(c.runs.get()), threads(None))?
    ));
    Ok(0)
}

fn run(
    path: &Path,
    out: &Path,
    jobs: Option<usize>,
    runs: Option<u64>,
    console: &mut Console,
) -> Result<u8> {
    let p = Prepared::load(path)?;
    let interrupts = Interrupts::register().context("catching SIGINT and SIGTERM")?;
    let jobs = threads(jobs);
    let total = runs.unwrap_or(u64::from(p.campaign.runs.get()));
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:32}] {pos}/{len} runs, {msg}, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_message("0 failed");
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let t0 = Instant::now();
    let mut show = |pr: Progress| {
        bar.set_position(pr.done);
        bar.set_message(format!("{} failed", pr.failed));
    };
    let stop = || interrupts.caught().is_some();
    let outcome = campaign::run_campaign(
        &p,
        &path.display().to_string(),
        out,
        Options { runs, jobs },
        &mut show,
        &stop,
    )?;
    bar.finish_and_clear();
    let mut manifest = outcome.manifest;
    manifest.wall_time_s = Some(t0.elapsed().as_secs_f64());
    campaign::run::write_manifest(out, &manifest)?;
    console.out(format_args!(
        "{}: {} of {} runs on {jobs} threads in {:.1} s; results in {}\n",
        manifest.campaign,
        manifest.runs_done,
        total,
        manifest.wall_time_s.unwrap_or(0.0),
        out.display()
    ));
    for t in &manifest.tallies {
        let (lo, hi) = campaign::report::wilson(t.passed, t.runs, 1.959_963_984_540_054);
        console.out(format_args!(
            "  {}: {} of {} runs pass every requirement ({:.1} %, 95 % Wilson interval {:.1}–{:.1} %); {} stopped early\n",
            t.design,
            t.passed,
            t.runs,
            100.0 * t.passed as f64 / t.runs.max(1) as f64,
            100.0 * lo,
            100.0 * hi,
            t.stopped
        ));
    }
    console.out(format_args!(
        "  report: rlv-sim campaign report {}\n",
        out.display()
    ));
    if let Some(signal) = interrupts.caught() {
        let (name, code) = signal_name(signal);
        console.err(format_args!(
            "interrupted by {name}: the {} runs done are written (manifest: complete = false)\n",
            manifest.runs_done
        ));
        return Ok(code);
    }
    Ok(0)
}

fn report(dir: &Path, console: &mut Console) -> Result<u8> {
    let files = campaign::report::write_report(dir)?;
    console.out(format_args!(
        "{}: the report, with {} figures beside it\n",
        files.markdown.display(),
        files.figures.len()
    ));
    Ok(0)
}

fn rerun(
    dir: &Path,
    run: u64,
    design: Option<&str>,
    file: Option<&Path>,
    console: &mut Console,
) -> Result<u8> {
    let reruns = campaign::rerun(dir, run, design, file)?;
    let mut code = 0;
    for r in reruns {
        if r.differences.is_empty() {
            console.out(format_args!(
                "run {run} of `{}`: its row is the campaign's bit for bit; full-rate trajectory in {}\n",
                r.design,
                dir.join(&r.trajectory).display()
            ));
        } else {
            code = 1;
            console.out(format_args!(
                "run {run} of `{}` differs from the campaign's row:\n",
                r.design
            ));
            for (c, then, now) in r.differences {
                console.out(format_args!("  {c}: {then} in runs.csv, {now} now\n"));
            }
        }
    }
    Ok(code)
}
