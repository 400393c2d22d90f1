//! `cargo xtask reproduce [--check]`: run the reproduction scenarios, write the figures, the
//! data and the report; with `--check`, rerun and compare with what is committed.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use rlv_sim::claims::{self, Verdict};
use rlv_sim::metrics::Summary;
use rlv_sim::output::{CsvRecorder, MemoryRecorder, COLUMNS};
use rlv_sim::scenario::{FtsmdoLoopSpec, ObserverSpec};
use rlv_sim::{run_scenario, Scenario};
use serde_json::{json, Value};

use crate::svg::{render, Panel, Series};

/// Relative tolerance of `--check` (plus 1e-12 absolute).
const CHECK_RTOL: f64 = 1e-6;

/// Seconds between the trajectory samples kept in `docs/data/` for `--check`.
const DATA_EVERY_S: f64 = 1.0;

/// A finished run.
struct Run {
    scenario: Scenario,
    file: String,
    summary: Summary,
    columns: BTreeMap<&'static str, Vec<f64>>,
}

impl Run {
    fn col(&self, name: &str) -> &[f64] {
        &self.columns[name]
    }
    fn deg(&self, name: &str) -> Vec<f64> {
        self.col(name).iter().map(|v| v.to_degrees()).collect()
    }
}

fn scenario_files(root: &Path) -> Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = ["paper", "paper-literal", "paper-smc", "paper-surfaces"]
        .iter()
        .map(|n| root.join("scenarios").join(format!("{n}.ron")))
        .collect();
    let mut study: Vec<PathBuf> = std::fs::read_dir(root.join("scenarios/gain-study"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    study.sort();
    v.extend(study);
    Ok(v)
}

fn run_one(root: &Path, path: &Path, out_dir: Option<&Path>) -> Result<Run> {
    let file = path
        .strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string();
    let scenario = Scenario::load(path)?;
    let built = scenario.build(&file, path.parent().unwrap_or(root))?;
    let mut rec = MemoryRecorder::new(&built.plant, built.timing.sample_time);
    let t0 = Instant::now();
    let report = run_scenario(&scenario, &built, &mut rec);
    let wall_s = t0.elapsed().as_secs_f64();
    let columns = COLUMNS
        .iter()
        .map(|c| (*c, rec.column(c).unwrap_or_default()))
        .collect();
    if let Some(dir) = out_dir {
        let dir = dir.join(&scenario.name);
        std::fs::create_dir_all(&dir)?;
        let f = std::fs::File::create(dir.join("trajectory.csv"))?;
        let mut csv = CsvRecorder::new(
            &built.plant,
            built.timing.sample_time,
            std::io::BufWriter::new(f),
        );
        let mut s2 = report.summary.clone();
        // Rerun into the CSV writer (the run is deterministic: same bits as the one above).
        let again = run_scenario(&scenario, &built, &mut csv);
        csv.finish()?;
        if again.summary != report.summary {
            bail!(
                "{file}: two runs of the same scenario differ; the simulation is not deterministic"
            );
        }
        s2.performance.wall_time_s = wall_s;
        s2.performance.real_time_factor = s2.simulated_time_s / wall_s.max(1e-9);
        std::fs::write(
            dir.join("summary.json"),
            serde_json::to_string_pretty(&s2)? + "\n",
        )?;
    }
    println!(
        "  {:28} {:>6} samples  {}",
        scenario.name,
        report.summary.samples,
        report
            .summary
            .stop
            .as_deref()
            .map_or("completed".to_owned(), |s| format!("STOPPED: {s}"))
    );
    Ok(Run {
        scenario,
        file,
        summary: report.summary,
        columns,
    })
}

/// The deterministic data kept in `docs/data/<name>.json`.
fn data_of(r: &Run) -> Value {
    let mut summary = serde_json::to_value(&r.summary).expect("summary serializes");
    summary.as_object_mut().map(|o| o.remove("performance"));
    let t = r.col("t_s");
    let pick: Vec<usize> = (0..t.len())
        .filter(|&i| (t[i] / DATA_EVERY_S - (t[i] / DATA_EVERY_S).round()).abs() < 1e-9)
        .collect();
    let mut traj = serde_json::Map::new();
    for c in [
        "t_s",
        "alpha_rad",
        "beta_rad",
        "mu_rad",
        "p_radps",
        "q_radps",
        "r_radps",
        "eta1",
        "eta2",
        "eta3",
        "roll_moment_cmd_nm",
        "pitch_moment_cmd_nm",
        "yaw_moment_cmd_nm",
        "d_w_hat1",
        "d_w_hat2",
        "d_w_hat3",
    ] {
        traj.insert(
            c.into(),
            json!(pick.iter().map(|&i| r.col(c)[i]).collect::<Vec<_>>()),
        );
    }
    json!({ "scenario_file": r.file, "summary": summary, "trajectory_every_1s": traj })
}

fn compare(path: &str, old: &Value, new: &Value, diffs: &mut Vec<String>) {
    match (old, new) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            if !((a - b).abs() <= CHECK_RTOL * a.abs().max(b.abs()) + 1e-12) {
                diffs.push(format!("{path}: committed {a:e}, now {b:e}"));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                match b.get(k) {
                    Some(vb) => compare(&format!("{path}.{k}"), va, vb, diffs),
                    None => diffs.push(format!("{path}.{k}: missing now")),
                }
            }
            for k in b.keys().filter(|k| !a.contains_key(*k)) {
                diffs.push(format!("{path}.{k}: new"));
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (va, vb)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}[{i}]"), va, vb, diffs);
            }
        }
        (a, b) if a == b => {}
        (a, b) => diffs.push(format!("{path}: committed {a}, now {b}")),
    }
}

pub fn run(root: &Path, check: bool) -> Result<()> {
    println!("running the reproduction scenarios (40 s at 1 ms each)");
    let out_dir = root.join("out/reproduction");
    let mut runs = BTreeMap::new();
    for path in scenario_files(root)? {
        let r = run_one(root, &path, (!check).then_some(out_dir.as_path()))?;
        runs.insert(r.scenario.name.clone(), r);
    }
    let data_dir = root.join("docs/data");
    std::fs::create_dir_all(&data_dir)?;
    let mut diffs = Vec::new();
    for (name, r) in &runs {
        let path = data_dir.join(format!("{name}.json"));
        let new = data_of(r);
        if check {
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("reading {}", path.display()))?;
            let old: Value = serde_json::from_str(&text)?;
            compare(name, &old, &new, &mut diffs);
        } else {
            std::fs::write(&path, serde_json::to_string_pretty(&new)? + "\n")?;
        }
    }
    let ablation = ablation(root)?;
    let report = report(&runs, &ablation);
    let report_path = root.join("docs/reproduction.md");
    if check {
        let old = std::fs::read_to_string(&report_path).unwrap_or_default();
        for (i, (a, b)) in old.lines().zip(report.lines()).enumerate() {
            if a != b {
                diffs.push(format!(
                    "docs/reproduction.md line {}:\n    committed: {a}\n    now:       {b}",
                    i + 1
                ));
            }
        }
        if old.lines().count() != report.lines().count() {
            diffs.push("docs/reproduction.md: the number of lines changed".into());
        }
        if !diffs.is_empty() {
            let shown: Vec<_> = diffs.iter().take(40).cloned().collect();
            bail!(
                "the reproduction differs from what is committed (relative tolerance {CHECK_RTOL:e}); {} difference(s):\n{}\nrun `cargo xtask reproduce` and review the change",
                diffs.len(),
                shown.join("\n")
            );
        }
        println!("the reproduction matches docs/data and docs/reproduction.md");
        return Ok(());
    }
    std::fs::write(&report_path, report)?;
    figures(root, &runs)?;
    println!(
        "wrote docs/reproduction.md, docs/figures/*.svg, docs/data/*.json and out/reproduction/*/"
    );
    Ok(())
}

/// Which of the literal readings make the published design fail: every combination of the
/// four changes between paper-literal.ron and paper.ron, run for 5 s.
struct Ablation {
    rows: Vec<(String, String, String, String, Summary)>,
}

fn ablation(root: &Path) -> Result<Ablation> {
    use st_control_names::*;
    let path = root.join("scenarios/paper-literal.ron");
    let base = Scenario::load(&path)?;
    let mut rows = Vec::new();
    for derivative in [AS_PRINTED, CORRECTED] {
        for algebraic in [MEASURED, EXACT] {
            for start in [MEASURED, FIRST] {
                for attitude in [EXPLICIT, IMPLICIT] {
                    let mut s = base.clone();
                    s.duration_s = rlv_sim::scenario::Seconds::new(5.0)?;
                    s.name = format!("ablation {derivative}/{algebraic}/{start}/{attitude}");
                    set_controller(&mut s, derivative, algebraic, start);
                    if let ObserverSpec::Ftsmdo { attitude: a, .. } = &mut s.observer {
                        set_discretization(a, attitude);
                    }
                    let b =
                        s.build("scenarios/paper-literal.ron", path.parent().unwrap_or(root))?;
                    let r = run_scenario(&s, &b, &mut rlv_sim::engine::NoRecorder);
                    rows.push((
                        derivative.into(),
                        algebraic.into(),
                        start.into(),
                        attitude.into(),
                        r.summary,
                    ));
                }
            }
        }
    }
    Ok(Ablation { rows })
}

mod st_control_names {
    pub const AS_PRINTED: &str = "as printed";
    pub const CORRECTED: &str = "corrected";
    pub const MEASURED: &str = "measured";
    pub const EXACT: &str = "exact";
    pub const FIRST: &str = "first command";
    pub const EXPLICIT: &str = "explicit";
    pub const IMPLICIT: &str = "implicit";
}

fn set_controller(s: &mut Scenario, derivative: &str, algebraic: &str, start: &str) {
    use rlv_sim::scenario::ControllerSpec as C;
    use st_control_names::*;
    if let C::SuperTwisting {
        derivative: d,
        algebraic_loop: a,
        filter_start: f,
        ..
    } = &mut s.controller
    {
        *d = if derivative == AS_PRINTED {
            st::SurfaceDerivative::AsPrinted
        } else {
            st::SurfaceDerivative::Corrected
        };
        *a = if algebraic == MEASURED {
            st::AlgebraicLoop::MeasuredRate
        } else {
            st::AlgebraicLoop::Exact
        };
        *f = if start == MEASURED {
            st::FilterStart::MeasuredRate
        } else {
            st::FilterStart::FirstCommand
        };
    }
}

fn set_discretization(l: &mut FtsmdoLoopSpec, which: &str) {
    l.discretization = if which == st_control_names::EXPLICIT {
        sm::Discretization::Explicit
    } else {
        sm::Discretization::Implicit
    };
}

mod st {
    pub use rlv_sim::scenario::st_reexports::{AlgebraicLoop, FilterStart, SurfaceDerivative};
}
mod sm {
    pub use rlv_sim::scenario::st_reexports::Discretization;
}

fn verdict_text(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "**holds**",
        Verdict::Partly => "**partly**",
        Verdict::DoesNotHold => "**does not hold**",
    }
}

fn sci(v: f64) -> String {
    format!("{v:.3e}")
}

fn report(runs: &BTreeMap<String, Run>, ablation: &Ablation) -> String {
    let mut s = String::new();
    let paper = &runs["paper"];
    let smc = &runs["paper-smc"];
    let literal = &runs["paper-literal"];
    let _ = writeln!(s, "# Reproduction of Yang et al. (IJCAS 2022), Section 4\n");
    let _ = writeln!(s, "Generated by `cargo xtask reproduce` from the scenarios in `scenarios/`; do not edit by hand.");
    let _ = writeln!(s, "`cargo xtask reproduce --check` reruns every scenario and fails if a number differs from `docs/data/` (relative tolerance {CHECK_RTOL:e}) or this file would change.");
    let _ = writeln!(s, "Every metric is computed inside the run at the full 1 ms sample rate (not from the decimated logs). Trajectories (CSV, every 10 ms) and summaries land in `out/reproduction/<scenario>/`.\n");
    let _ = writeln!(s, "The vehicle data, flight condition and commands are not in the paper; they are those of the project's vehicle data (Winged-Cone aerodynamics, X-33 inertia, assumed elasticity; h₀ = 30 km, v₀ = 2400 m/s; α_d = 5° + 1° sin(πt/10), β_d = 1° sin(πt/10), μ_d = −5° + 2° sin(πt/10)).\n");
    let _ = writeln!(s, "## Verdicts on the paper's claims\n");
    let _ = writeln!(
        s,
        "Proposed design: `scenarios/paper.ron`; comparison: `scenarios/paper-smc.ron`.\n"
    );
    let _ = writeln!(
        s,
        "| Figures | Claim | Criterion | Measured | Verdict |\n|---|---|---|---|---|"
    );
    for c in claims::evaluate(&paper.summary, &smc.summary) {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            c.figures,
            c.claim,
            c.criterion,
            c.measured,
            verdict_text(c.verdict)
        );
    }
    let _ = writeln!(
        s,
        "| — | The published design works at a fixed 1 ms sampling time. | `paper-literal.ron` (every gain and formula as printed) completes 40 s | {} | {} |\n",
        literal.summary.stop.as_deref().unwrap_or("completed"),
        verdict_text(if literal.summary.completed { Verdict::Holds } else { Verdict::DoesNotHold })
    );
    let (auth, dw_roll) = roll_authority(paper);
    let _ = writeln!(
        s,
        "Notes on the verdicts. *Estimates:* the attitude-loop disturbance the plant experiences is small (RMS {:.2e} rad/s), and the sampled estimate misses it by {:.2e} rad/s RMS; the causes of that residual have not been separated (the one-step prediction of the Euler-discretized observer (30) is one candidate). The rate-loop estimate tracks a disturbance four orders of magnitude larger to {:.2} %. *Moments:* the controller cancels d_w, which grows over the run, so the late roll and pitch moments exceed the start-up ones. *Elastic modes:* the allocated deflections keep forcing the modes through Eq. (2); the peak |η| over the last 5 s is {} of the peak over the first 5 s. *Surface mode:* the roll authority of ±20° of aileron at the reference condition is {:.2e} N·m, while the roll part of the paper's d_w reaches {:.2e} N·m within the run: `paper-surfaces` saturates from the first sample and loses attitude control ({}), and so does `small-beta0-surfaces` ({}).\n",
        paper.summary.d_omega_estimate.rms_truth,
        paper.summary.d_omega_estimate.rms_error,
        100.0 * paper.summary.d_w_estimate.relative,
        paper
            .summary
            .elastic
            .iter()
            .enumerate()
            .map(|(i, e)| format!("{:.0} % for η{}", 100.0 * e.peak_last_5s / e.peak_first_5s, i + 1))
            .collect::<Vec<_>>()
            .join(", "),
        auth,
        dw_roll,
        loss_of_control(&runs["paper-surfaces"]),
        loss_of_control(&runs["small-beta0-surfaces"]),
    );
    let _ = writeln!(s, "## Metrics\n");
    let _ = writeln!(s, "Settling: the last entry into the ±{}° band; RMS/max error after settling (or over the last quarter when a channel never settles). Moment variation: Σ|Δu| per second after the first second, a chattering index. Estimate errors: RMS ‖d̂ − d‖ from 1 s on, where d is the lumped disturbance the plant actually experienced (Ω̇ − G_Ω w − F_Ω and ẇ − G_w w − F_w u).\n", paper.summary.settle_band_deg);
    let _ = writeln!(s, "| scenario | completed | settle α/β/μ (s) | RMS error α/β/μ (°) | residual α/β/μ (°, Hz) | d̂_Ω rel. err. | d̂_w rel. err. | peak L/M/N (N·m) | variation L/M/N (N·m/s) | peak η₁/η₂/η₃ | saturated (any) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, r) in runs {
        let m = &r.summary;
        let ch = |f: &dyn Fn(&rlv_sim::metrics::ChannelMetrics) -> String| {
            m.channels.iter().map(f).collect::<Vec<_>>().join(" / ")
        };
        let _ = writeln!(
            s,
            "| `{name}` | {} | {} | {} | {} | {:.3} | {:.4} | {} | {} | {} | {:.0} % |",
            if m.completed {
                "yes".to_owned()
            } else {
                format!("stopped at {:.3} s", m.simulated_time_s)
            },
            ch(&|c| c.settle_time_s.map_or("—".into(), |t| format!("{t:.2}"))),
            ch(&|c| format!("{:.4}", c.rms_error_deg)),
            ch(&|c| format!(
                "{:.1e} @ {:.0}",
                c.residual_amplitude_deg, c.residual_frequency_hz
            )),
            m.d_omega_estimate.relative,
            m.d_w_estimate.relative,
            m.moments
                .iter()
                .map(|x| sci(x.peak_nm))
                .collect::<Vec<_>>()
                .join(" / "),
            m.moments
                .iter()
                .map(|x| sci(x.variation_rate_after_1s_nmps))
                .collect::<Vec<_>>()
                .join(" / "),
            m.elastic
                .iter()
                .map(|e| format!("{:.3}", e.peak))
                .collect::<Vec<_>>()
                .join(" / "),
            100.0 * m.saturation.fraction_any,
        );
    }
    let _ = writeln!(
        s,
        "\n## Why the published design fails at 1 ms, and what the reproduction changes\n"
    );
    let _ = writeln!(s, "`paper-literal.ron` differs from `paper.ron` in four places. Each of the 16 combinations, run for 5 s from the same start (the rest as published):\n");
    let _ = writeln!(s, "| surface derivative | Ė in (39)/(62) | filter start | attitude observer switching | outcome | peak L/M/N (N·m) | M variation (N·m/s) |\n|---|---|---|---|---|---|---|");
    for (d, a, f, o, m) in &ablation.rows {
        let _ = writeln!(
            s,
            "| {d} | {a} | {f} | {o} | {} | {} | {} |",
            m.stop
                .as_deref()
                .map_or("completed".to_owned(), |x| x.replace('|', "/")),
            m.moments
                .iter()
                .map(|x| sci(x.peak_nm))
                .collect::<Vec<_>>()
                .join(" / "),
            sci(m.moments[1].variation_rate_after_1s_nmps)
        );
    }
    let _ = writeln!(s, "\nReading the table: evaluating Ė in (39)/(62) with the measured rate and the previous input (a literal reading of the printed laws) makes a discrete feedback u_k ≈ −(D/l₀)u_{{k−1}} that diverges within a few samples wherever D(E) > l₀; only the combination with the measured-rate filter start and the implicit attitude observer survives it here, by starting with E_w = 0. The exact resolution (paper notes, item 12) removes the failure in every combination. With it, the explicit attitude observer still makes d̂_Ω alternate by ±α_Ω = ±3.5 rad/s every sample (α_Ω is three orders of magnitude above |d_Ω|), which puts moment commands of order 10⁸ N·m and a chattering index of order 10¹¹ N·m/s into the loop (`gain-study/attitude-explicit`); the implicit switching term removes that without changing a gain.\n");
    let _ = writeln!(s, "## Documented deviations of each scenario\n");
    for (name, r) in runs {
        let _ = writeln!(s, "**`{}`** ({name}): {}\n", r.file, r.scenario.description);
        for d in &r.scenario.deviations {
            let _ = writeln!(s, "- {d}");
        }
        s.push('\n');
    }
    let _ = writeln!(s, "## Gain conditions of the published gains\n");
    let _ = writeln!(s, "From `rlv-sim check scenarios/paper.ron` (the bounds are those in the scenario's `bounds`):\n\n```text");
    for a in rlv_sim::audit::audit(&paper.scenario) {
        let _ = write!(s, "{a}");
    }
    let _ = writeln!(s, "```\n");
    let _ = writeln!(s, "The sufficient conditions (40) and (63) ask for λ₃ of order 10³–10⁴; with them the 1 ms loop is unstable (`gain-study/theorem-gains-*` stop within 0.3 s), while the published gains, which violate the conditions, track to a few thousandths of a degree. The conditions are sufficient, not necessary, and they are continuous-time: at 1 ms they are not a design tool for this loop.\n");
    let _ = writeln!(s, "## Figures\n");
    for (f, cap) in FIGURES {
        let _ = writeln!(s, "![{cap}](figures/{f}.svg)\n\n*{cap}*\n");
    }
    let _ = writeln!(s, "Wall time of this reproduction's runs is reported in `out/reproduction/*/summary.json`; the benchmark is in `docs/performance.md`.");
    s
}

/// Figures also written as PNG (shown in the README).
const README_PNG: [&str; 2] = ["fig1-attitude", "fig2-tracking-error"];

/// Roll moment of ±(surface limit) aileron at the reference condition (β = 0), N·m, and the
/// largest roll moment of the paper's d_w over the run, Ixx · d_w,1, N·m.
/// How a run that lost attitude control ended, for the notes.
fn loss_of_control(run: &Run) -> String {
    let m = &run.summary;
    if m.completed {
        let rms: Vec<String> = m
            .channels
            .iter()
            .map(|c| format!("{:.0}°", c.rms_error_deg))
            .collect();
        format!(
            "it runs the {:.0} s without holding the attitude: RMS error α/β/μ {}",
            m.simulated_time_s,
            rms.join(" / ")
        )
    } else {
        format!(
            "it leaves the model's valid domain at t = {:.2} s",
            m.simulated_time_s
        )
    }
}

fn roll_authority(paper: &Run) -> (f64, f64) {
    let built = match paper.scenario.build("paper", Path::new(".")) {
        Ok(b) => b,
        Err(_) => return (f64::NAN, f64::NAN),
    };
    let p = &built.plant;
    let mut x = built.x0;
    x[rlv_dynamics::idx::BETA] = 0.0;
    let limit = p.allocator().limits[0];
    let air = match p.air_data(x[rlv_dynamics::idx::H], x[rlv_dynamics::idx::V]) {
        Ok(a) => a,
        Err(_) => return (f64::NAN, f64::NAN),
    };
    let fc = rlv_aero::FlightCondition {
        mach: air.mach,
        speed: x[rlv_dynamics::idx::V],
        alpha: x[rlv_dynamics::idx::ALPHA],
        beta: 0.0,
        rates: [0.0; 3],
    };
    let g = &p.vehicle().geometry;
    let m = |da: f64| {
        rlv_aero::allocation::moments(
            p.aero(),
            g,
            &fc,
            &rlv_aero::Deflections {
                aileron: da,
                ..Default::default()
            },
            air.qbar,
        )
        .map(|v| v[0])
        .unwrap_or(f64::NAN)
    };
    let n = (paper.scenario.duration_s.get() / 0.01) as usize;
    let dw_roll = (0..=n)
        .map(|k| p.paper_d_w(k as f64 * 0.01)[0] * p.vehicle().inertia[(0, 0)])
        .fold(0.0, f64::max);
    ((m(limit) - m(-limit)).abs() / 2.0, dw_roll)
}

const FIGURES: [(&str, &str); 9] = [
    ("fig1-attitude", "Fig. 1: attitude angles α, β, μ and their commands (paper.ron)"),
    ("fig2-tracking-error", "Fig. 2: tracking errors, proposed design vs conventional SMC (y-range set by t ≥ 2 s; the start-up transient from β₀ = 28.65° is clipped)"),
    ("fig3-rates", "Fig. 3: angular rates p, q, r and the filtered rate command ψ_w1"),
    ("fig4-d-omega", "Fig. 4: d_Ω experienced by the plant and its estimate d̂_Ω"),
    ("fig5-d-w", "Fig. 5: d_w experienced by the plant and its estimate d̂_w"),
    ("fig6-moments", "Fig. 6: commanded moments L̄, M̄, N̄"),
    ("fig7-eta", "Fig. 7: elastic coordinates η₁, η₂, η₃"),
    ("fig8-eta-dot", "Fig. 8: elastic coordinate rates η̇₁, η̇₂, η̇₃"),
    ("gain-study", "Gain study: yaw moment command over the first second for the attitude-observer variants (every sample)"),
];

fn figures(root: &Path, runs: &BTreeMap<String, Run>) -> Result<()> {
    let dir = root.join("docs/figures");
    std::fs::create_dir_all(&dir)?;
    let p = &runs["paper"];
    let smc = &runs["paper-smc"];
    let t = p.col("t_s");
    let three = |names: [&str; 3],
                 cmd: Option<[&str; 3]>,
                 labels: [&str; 3],
                 scale: fn(f64) -> f64,
                 from: Option<f64>|
     -> Vec<Panel<'_>> {
        (0..3)
            .map(|i| {
                let mut series = vec![Series {
                    label: "measured",
                    color: "#1f77b4",
                    dashed: false,
                    x: t,
                    y: p.col(names[i]).iter().map(|v| scale(*v)).collect(),
                }];
                if let Some(c) = cmd {
                    series.push(Series {
                        label: if c[0].starts_with("d_") {
                            "estimate"
                        } else {
                            "command"
                        },
                        color: "#d62728",
                        dashed: true,
                        x: t,
                        y: p.col(c[i]).iter().map(|v| scale(*v)).collect(),
                    });
                }
                Panel {
                    ylabel: labels[i].into(),
                    series,
                    range_from_x: from,
                }
            })
            .collect()
    };
    let deg = |v: f64| v.to_degrees();
    let id = |v: f64| v;
    // SVG for the docs; PNG as well for the two figures the README shows.
    let write = |name: &str, svg: String| -> Result<()> {
        std::fs::write(dir.join(format!("{name}.svg")), &svg)?;
        if README_PNG.contains(&name) {
            crate::svg::to_png(&svg, &dir.join(format!("{name}.png")))?;
        }
        Ok(())
    };
    write(
        "fig1-attitude",
        render(
            "Fig. 1 — attitude tracking (proposed design)",
            "t (s)",
            &three(
                ["alpha_rad", "beta_rad", "mu_rad"],
                Some(["alpha_cmd_rad", "beta_cmd_rad", "mu_cmd_rad"]),
                ["α (deg)", "β (deg)", "μ (deg)"],
                deg,
                None,
            ),
        ),
    )?;
    let errs: Vec<Panel<'_>> = (0..3)
        .map(|i| {
            let (m, c) = (
                ["alpha_rad", "beta_rad", "mu_rad"][i],
                ["alpha_cmd_rad", "beta_cmd_rad", "mu_cmd_rad"][i],
            );
            let e = |r: &Run| {
                r.col(m)
                    .iter()
                    .zip(r.col(c))
                    .map(|(a, b)| (a - b).to_degrees())
                    .collect::<Vec<_>>()
            };
            Panel {
                ylabel: ["α error (deg)", "β error (deg)", "μ error (deg)"][i].into(),
                series: vec![
                    Series {
                        label: "proposed",
                        color: "#1f77b4",
                        dashed: false,
                        x: t,
                        y: e(p),
                    },
                    Series {
                        label: "conventional SMC",
                        color: "#ff7f0e",
                        dashed: true,
                        x: smc.col("t_s"),
                        y: e(smc),
                    },
                ],
                range_from_x: Some(2.0),
            }
        })
        .collect();
    write(
        "fig2-tracking-error",
        render(
            "Fig. 2 — tracking errors: proposed vs conventional SMC",
            "t (s)",
            &errs,
        ),
    )?;
    let mut rates = three(
        ["p_radps", "q_radps", "r_radps"],
        None,
        ["p (deg/s)", "q (deg/s)", "r (deg/s)"],
        deg,
        None,
    );
    for (i, panel) in rates.iter_mut().enumerate() {
        panel.series.push(Series {
            label: "rate command (filter output)",
            color: "#2ca02c",
            dashed: true,
            x: t,
            y: p.deg(["p_cmd_radps", "q_cmd_radps", "r_cmd_radps"][i]),
        });
    }
    write(
        "fig3-rates",
        render("Fig. 3 — angular rates", "t (s)", &rates),
    )?;
    let dist = |truth: [&'static str; 3], est: [&'static str; 3], unit: &str| -> Vec<Panel<'_>> {
        (0..3)
            .map(|i| Panel {
                ylabel: format!("component {} ({unit})", i + 1),
                series: vec![
                    Series {
                        label: "experienced by the plant",
                        color: "#1f77b4",
                        dashed: false,
                        x: t,
                        y: p.col(truth[i]).to_vec(),
                    },
                    Series {
                        label: "estimate",
                        color: "#d62728",
                        dashed: true,
                        x: t,
                        y: p.col(est[i]).to_vec(),
                    },
                ],
                range_from_x: Some(1.0),
            })
            .collect()
    };
    write(
        "fig4-d-omega",
        render(
            "Fig. 4 — uncertainty d_Ω and its estimate (every 10 ms)",
            "t (s)",
            &dist(
                ["d_omega1", "d_omega2", "d_omega3"],
                ["d_omega_hat1", "d_omega_hat2", "d_omega_hat3"],
                "rad/s",
            ),
        ),
    )?;
    write(
        "fig5-d-w",
        render(
            "Fig. 5 — disturbance d_w and its estimate (every 10 ms)",
            "t (s)",
            &dist(
                ["d_w1", "d_w2", "d_w3"],
                ["d_w_hat1", "d_w_hat2", "d_w_hat3"],
                "rad/s²",
            ),
        ),
    )?;
    write(
        "fig6-moments",
        render(
            "Fig. 6 — commanded moments",
            "t (s)",
            &three(
                [
                    "roll_moment_cmd_nm",
                    "pitch_moment_cmd_nm",
                    "yaw_moment_cmd_nm",
                ],
                None,
                ["L̄ (N·m)", "M̄ (N·m)", "N̄ (N·m)"],
                id,
                None,
            ),
        ),
    )?;
    write(
        "fig7-eta",
        render(
            "Fig. 7 — elastic coordinates",
            "t (s)",
            &three(["eta1", "eta2", "eta3"], None, ["η₁", "η₂", "η₃"], id, None),
        ),
    )?;
    write(
        "fig8-eta-dot",
        render(
            "Fig. 8 — elastic coordinate rates",
            "t (s)",
            &three(
                ["eta1_dot", "eta2_dot", "eta3_dot"],
                None,
                ["η̇₁ (1/s)", "η̇₂ (1/s)", "η̇₃ (1/s)"],
                id,
                None,
            ),
        ),
    )?;
    gain_study_figure(root, &dir)?;
    Ok(())
}

/// The attitude-observer variants over the first second, logged at every sample (a decimated
/// log would alias the period-2 chatter into a constant offset; paper notes, item 25).
fn gain_study_figure(root: &Path, dir: &Path) -> Result<()> {
    // Drawn in this order, so the implicit (smallest) trace stays visible on top.
    let variants = [
        (
            "scenarios/gain-study/attitude-explicit.ron",
            "explicit (published)",
            "#d62728",
        ),
        (
            "scenarios/gain-study/attitude-smoothed.ron",
            "explicit + smoothing",
            "#9467bd",
        ),
        (
            "scenarios/gain-study/attitude-alpha-sized.ron",
            "explicit, α_Ω = d̄_Ω",
            "#2ca02c",
        ),
        ("scenarios/paper.ron", "implicit (paper.ron)", "#1f77b4"),
    ];
    let mut data = Vec::new();
    for (file, label, color) in variants {
        let path = root.join(file);
        let mut s = Scenario::load(&path)?;
        s.duration_s = rlv_sim::scenario::Seconds::new(1.0)?;
        s.log_every = rlv_sim::scenario::Count::ONE;
        let b = s.build(file, path.parent().unwrap_or(root))?;
        let mut rec = MemoryRecorder::new(&b.plant, b.timing.sample_time);
        let _ = run_scenario(&s, &b, &mut rec);
        data.push((
            label,
            color,
            rec.column("t_s").unwrap_or_default(),
            rec.column("yaw_moment_cmd_nm").unwrap_or_default(),
            rec.column("d_omega_hat3").unwrap_or_default(),
        ));
    }
    let panels = vec![
        Panel {
            ylabel: "N̄ command (N·m)".into(),
            series: data
                .iter()
                .map(|(l, c, t, y, _)| Series {
                    label: l,
                    color: c,
                    dashed: false,
                    x: t,
                    y: y.clone(),
                })
                .collect(),
            range_from_x: None,
        },
        Panel {
            ylabel: "d̂_Ω,3 (rad/s)".into(),
            series: data
                .iter()
                .map(|(l, c, t, _, y)| Series {
                    label: l,
                    color: c,
                    dashed: false,
                    x: t,
                    y: y.clone(),
                })
                .collect(),
            range_from_x: None,
        },
    ];
    std::fs::write(
        dir.join("gain-study.svg"),
        render(
            "Gain study — attitude observer discretization (first second, every sample)",
            "t (s)",
            &panels,
        ),
    )?;
    Ok(())
}
