//! `docs/reproduction.md`: the template `xtask/templates/reproduction.md` filled with values
//! computed from the runs.
//!
//! Every number and every comparison in the report is a value computed here; the template
//! holds only prose, labels (equation, figure, section numbers) and names. The values are the
//! fields of [`ReportValues`], one per placeholder, grouped by the report's sections.

use std::collections::BTreeMap;

use crate::claims::{self, Verdict};
use anyhow::{bail, ensure, Context, Result};
use rlv_dynamics::idx;
use rlv_scenario::{ControllerSpec, ObserverSpec};
use rlv_sim::summary::{Metric, Summary};
use serde::Serialize;
use sm_observers::Discretization;
use st_control::{
    audit_theorem2, AlgebraicLoop, FilterStart, LoopKind, ReachingGains, SurfaceDerivative,
};

use super::ablation::{self, Ablation, Variant};
use super::figures::TRACKING_ERROR_RANGE_FROM_S;
use super::runs::{Columns, Run, Runs, FULL_RATE_S};
use super::template;
use result_compare::{Sensitivity, ORDER_FACTOR, SMOOTH_RTOL, STOP_FACTOR};

/// The report's template.
pub const TEMPLATE: &str = include_str!("../templates/reproduction.md");

/// The grid step on which the peak of the paper's d_w is taken, s.
const DISTURBANCE_GRID_S: f64 = 0.01;

/// Every value of the template, by placeholder name.
#[derive(Debug, Default, Serialize)]
pub struct ReportValues {
    #[serde(flatten)]
    header: Header,
    #[serde(flatten)]
    verdicts: Verdicts,
    #[serde(flatten)]
    notes: Notes,
    #[serde(flatten)]
    metrics: Metrics,
    #[serde(flatten)]
    ablation: AblationValues,
    #[serde(flatten)]
    chatter: Chatter,
    #[serde(flatten)]
    gains: Gains,
    #[serde(flatten)]
    observer: ObserverStudy,
    #[serde(flatten)]
    figures: Figures,
    #[serde(flatten)]
    realistic: super::realistic::Values,
    deviations: String,
}

/// The report for these runs and this ablation.
pub fn render(
    runs: &Runs,
    ablation: &Ablation,
    realistic: &super::realistic::Section,
) -> Result<String> {
    let values = ReportValues {
        header: header(runs)?,
        verdicts: verdicts(runs, realistic)?,
        notes: notes(runs)?,
        metrics: metrics(runs)?,
        ablation: ablation_values(runs, ablation)?,
        chatter: chatter(runs)?,
        gains: gains(runs)?,
        observer: observer_study(runs)?,
        figures: figures(runs)?,
        realistic: super::realistic::values(runs, realistic)?,
        deviations: deviations(runs),
    };
    Ok(template::fill(TEMPLATE, &values.to_map()?)?)
}

impl ReportValues {
    /// The values by placeholder name.
    pub fn to_map(&self) -> Result<BTreeMap<String, String>> {
        let value = serde_json::to_value(self)?;
        let object = value
            .as_object()
            .context("the report values are a struct")?;
        object
            .iter()
            .map(|(k, v)| match v {
                serde_json::Value::String(s) => Ok((k.clone(), s.clone())),
                other => bail!("report value `{k}` is not text: {other}"),
            })
            .collect()
    }
}

// ----- Formatting -----

/// `v` with at most `decimals` decimals, trailing zeros removed ("10", "0.25", "28.65").
pub fn plain(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Seconds as milliseconds, plain.
pub fn ms(seconds: f64) -> String {
    plain(seconds * 1e3, 3)
}

fn secs(v: f64) -> String {
    format!("{} s", plain(v, 3))
}

fn sci(v: impl std::fmt::LowerExp) -> String {
    format!("{v:.3e}")
}

/// A number with a typographic minus.
fn signed(v: f64, decimals: usize) -> String {
    plain(v, decimals).replace('-', "−")
}

/// "a", "a and b", "a, b and c".
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// A value shared by the runs: the most common one alone, the others with the runs they
/// belong to ("every 10 ms; every 1 ms for `paper-literal`").
fn by_value<'a>(runs: impl IntoIterator<Item = &'a Run>, f: impl Fn(&Run) -> String) -> String {
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for r in runs {
        let v = f(r);
        match groups.iter_mut().find(|(g, _)| *g == v) {
            Some((_, names)) => names.push(format!("`{}`", r.scenario.name)),
            None => groups.push((v, vec![format!("`{}`", r.scenario.name)])),
        }
    }
    groups.sort_by_key(|g| std::cmp::Reverse(g.1.len()));
    let mut parts = Vec::new();
    for (i, (v, names)) in groups.iter().enumerate() {
        parts.push(if i == 0 {
            v.clone()
        } else {
            format!("{v} for {}", names.join(", "))
        });
    }
    parts.join("; ")
}

fn verdict_text(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "**holds**",
        Verdict::Partly => "**partly**",
        Verdict::DoesNotHold => "**does not hold**",
    }
}

/// `100 a / b`, or the reason one of them is missing.
fn percent_of(a: &Metric, b: &Metric) -> Metric {
    match b.value() {
        Some(b) => a.map(|a| 100.0 * a / b),
        None => b.clone(),
    }
}

fn largest(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(f64::NEG_INFINITY, f64::max)
}

// ----- Header -----

#[derive(Debug, Default, Serialize)]
struct Header {
    check_rtol: String,
    order_factor: String,
    stop_factor: String,
    chaotic: String,
    diverging: String,
    sample_times: String,
    log_intervals: String,
    vehicle_name: String,
    h0_km: String,
    v0_mps: String,
    commands: String,
}

/// The scenarios of one sensitivity class, as a list of names ("none" if there is none).
fn of_class(runs: &Runs, s: Sensitivity) -> String {
    let names: Vec<String> = runs
        .0
        .values()
        .filter(|r| r.scenario.sensitivity == s)
        .map(|r| format!("`{}`", r.scenario.name))
        .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

fn header(runs: &Runs) -> Result<Header> {
    let paper = runs.get("paper")?;
    let x0 = &paper.built.x0;
    let c = &paper.built.commands;
    let half_period = std::f64::consts::PI / c.omega;
    let commands: Vec<String> = ["α_d", "β_d", "μ_d"]
        .iter()
        .enumerate()
        .map(|(i, symbol)| {
            sine_command(
                symbol,
                c.mean[i].to_degrees(),
                c.amplitude[i].to_degrees(),
                half_period,
            )
        })
        .collect();
    Ok(Header {
        check_rtol: format!("{SMOOTH_RTOL:e}"),
        order_factor: plain(ORDER_FACTOR, 1),
        stop_factor: plain(STOP_FACTOR, 1),
        chaotic: of_class(runs, Sensitivity::Chaotic),
        diverging: of_class(runs, Sensitivity::Diverging),
        sample_times: by_value(runs.0.values(), |r| format!("{} ms", ms(r.sample_time()))),
        log_intervals: by_value(runs.0.values(), |r| {
            format!("every {} ms", ms(r.log_interval()))
        }),
        vehicle_name: paper.built.plant.vehicle().name.clone(),
        h0_km: plain(x0[idx::H] / 1e3, 3),
        v0_mps: plain(x0[idx::V], 1),
        commands: commands.join(", "),
    })
}

/// "α_d = 5° + 1° sin(πt/10)", without a zero mean.
fn sine_command(symbol: &str, mean_deg: f64, amplitude_deg: f64, half_period_s: f64) -> String {
    let wave = format!(
        "{}° sin(πt/{})",
        signed(amplitude_deg, 3),
        plain(half_period_s, 3)
    );
    if plain(mean_deg, 3) == "0" {
        format!("{symbol} = {wave}")
    } else {
        format!("{symbol} = {}° + {wave}", signed(mean_deg, 3))
    }
}

// ----- Verdicts -----

/// The baseline designed by its own rule that Fig. 2's claim is also checked against.
const DESIGNED_SMC: &str = "realistic-smc-designed";

#[derive(Debug, Default, Serialize)]
struct Verdicts {
    claim_rows: String,
    literal_sample_time: String,
    literal_duration: String,
    literal_outcome: String,
    literal_verdict: String,
}

fn verdicts(runs: &Runs, realistic: &super::realistic::Section) -> Result<Verdicts> {
    let (paper, smc, literal) = (
        runs.get("paper")?,
        runs.get("paper-smc")?,
        runs.get("paper-literal")?,
    );
    // Fig. 2 again against the SMC designed by its own reaching condition, in the paper's loop.
    let designed = realistic
        .ideal
        .iter()
        .find(|(n, _)| *n == DESIGNED_SMC)
        .map(|(_, s)| s)
        .with_context(|| format!("no ideal run of `{DESIGNED_SMC}`"))?;
    let mut claims = claims::evaluate(&paper.summary, &smc.summary);
    let at = claims
        .iter()
        .position(|c| c.figures == "Fig. 2")
        .map_or(claims.len(), |i| i + 1);
    claims.insert(
        at,
        claims::more_accurate_than(
            &paper.summary,
            designed,
            "designed SMC",
            "the SMC's designed by the reaching condition of [28] (`realistic-smc-designed` without its devices, i.e. in the paper's loop)",
        ),
    );
    let rows: Vec<String> = claims
        .into_iter()
        .map(|c| {
            format!(
                "| {} | {} | {} | {} | {} |",
                c.figures,
                c.claim,
                c.criterion,
                c.measured,
                verdict_text(c.verdict)
            )
        })
        .collect();
    Ok(Verdicts {
        claim_rows: rows.join("\n"),
        literal_sample_time: format!("{} ms", ms(literal.sample_time())),
        literal_duration: secs(literal.built.timing.duration),
        literal_outcome: literal
            .summary
            .stop
            .as_ref()
            .map_or_else(|| "completed".into(), |s| s.message.clone()),
        literal_verdict: verdict_text(if literal.summary.completed {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        })
        .into(),
    })
}

// ----- Notes on the verdicts -----

#[derive(Debug, Default, Serialize)]
struct Notes {
    d_omega_rms_truth: String,
    d_omega_rms_error: String,
    d_omega_relative_pct: String,
    d_w_rms_truth: String,
    d_w_relative_pct: String,
    dw_roll_start: String,
    dw_roll_peak: String,
    late_moments: String,
    eta_late_ratios: String,
    late_deflections: String,
    aileron_limit_deg: String,
    roll_authority: String,
    authority_vs_disturbance: String,
    surface_outcomes: String,
}

fn notes(runs: &Runs) -> Result<Notes> {
    let paper = runs.get("paper")?;
    let m = &paper.summary;
    let plant = &paper.built.plant;
    let authority = plant
        .roll_authority(&paper.built.x0)
        .context("the roll authority at the initial condition of `paper.ron`")?;
    let dw_start = plant.paper_roll_disturbance(0.0)?;
    let dw_peak =
        plant.paper_roll_disturbance_peak(paper.built.timing.duration, DISTURBANCE_GRID_S)?;
    let surfaces = [
        runs.get("paper-surfaces")?,
        runs.get("small-beta0-surfaces")?,
    ];
    Ok(Notes {
        d_omega_rms_truth: format!("{:.2e}", m.d_omega_estimate.rms_truth),
        d_omega_rms_error: format!("{:.2e}", m.d_omega_estimate.rms_error),
        d_omega_relative_pct: format!("{:.1}", m.d_omega_estimate.relative.map(|r| 100.0 * r)),
        d_w_rms_truth: format!("{:.2e}", m.d_w_estimate.rms_truth),
        d_w_relative_pct: format!("{:.2}", m.d_w_estimate.relative.map(|r| 100.0 * r)),
        dw_roll_start: format!("{dw_start:.2e}"),
        dw_roll_peak: format!("{dw_peak:.2e}"),
        late_moments: late_moments(m),
        eta_late_ratios: and_list(
            &m.elastic
                .iter()
                .enumerate()
                .map(|(i, e)| {
                    format!(
                        "{:.0} % for η{}",
                        percent_of(&e.peak_last_5s, &e.peak_first_5s),
                        i + 1
                    )
                })
                .collect::<Vec<_>>(),
        ),
        late_deflections: late_deflections(m),
        aileron_limit_deg: plain(authority.aileron_limit.to_degrees(), 2),
        roll_authority: format!("{:.2e}", authority.authority),
        authority_vs_disturbance: compared(authority.authority, dw_peak).into(),
        surface_outcomes: surfaces
            .iter()
            .map(|r| surface_outcome(r))
            .collect::<Result<Vec<_>>>()?
            .join("; "),
    })
}

/// "below", "above" or "equal to".
fn compared(a: f64, b: f64) -> &'static str {
    if a < b {
        "below"
    } else if a > b {
        "above"
    } else {
        "equal to"
    }
}

/// The surfaces' saturation and deflection rates over the last 5 s, in words.
fn late_deflections(m: &Summary) -> String {
    let rates: Vec<String> = ["δ_a", "δ_f", "δ_t"]
        .iter()
        .zip(&m.deflections)
        .map(|(n, d)| {
            format!(
                "{n} moves at {:.3} °/s RMS",
                d.rms_rate_last_5s_radps.map(f64::to_degrees)
            )
        })
        .collect();
    format!(
        "{}, with a surface at a limit in {:.0} % of the samples of the run",
        and_list(&rates),
        m.saturation.fraction_any.map(|f| 100.0 * f)
    )
}

/// For which moments the peak after the start-up exceeds the start-up peak.
fn late_moments(m: &Summary) -> String {
    let names: Vec<String> = ["roll", "pitch", "yaw"]
        .iter()
        .zip(&m.moments)
        .filter(|(_, x)| x.peak_after_5s_nm > x.peak_first_2s_nm)
        .map(|(n, _)| (*n).to_owned())
        .collect();
    match names.len() {
        0 => "for none of the moments".into(),
        1 => format!("for the {} moment", names[0]),
        _ => format!("for the {} moments", and_list(&names)),
    }
}

/// "`name` saturates from the first sample (…) and loses attitude control (…)".
fn surface_outcome(r: &Run) -> Result<String> {
    Ok(format!(
        "`{}` {} and {}",
        r.scenario.name,
        saturation_onset(r)?,
        control_outcome(r)
    ))
}

fn saturation_onset(r: &Run) -> Result<String> {
    let c = &r.full_rate;
    let t = c.col("t_s");
    let flags = [c.col("sat_a"), c.col("sat_f"), c.col("sat_t")];
    let first = (0..t.len()).find(|&k| flags.iter().any(|f| f[k] != 0.0));
    let share = format!(
        "a surface at its limit in {:.0} % of the samples",
        r.summary.saturation.fraction_any.map(|f| 100.0 * f)
    );
    Ok(match first {
        Some(0) => format!("saturates from the first sample ({share})"),
        Some(k) => format!("saturates from t = {} s ({share})", plain(t[k], 3)),
        None if t.is_empty() => bail!("`{}` recorded no sample", r.file),
        None => format!(
            "does not saturate in its first {} ({share})",
            secs(FULL_RATE_S)
        ),
    })
}

fn control_outcome(r: &Run) -> String {
    let m = &r.summary;
    if !m.completed {
        return format!(
            "loses attitude control (its run stops at t = {:.2} s)",
            m.simulated_time_s
        );
    }
    let settled: Vec<f64> = m
        .channels
        .iter()
        .filter_map(|c| c.settle_time_s.value())
        .collect();
    if settled.len() == m.channels.len() {
        return format!(
            "holds the attitude (every channel settles, the last at t = {:.2} s)",
            largest(settled)
        );
    }
    let rms: Vec<String> = m
        .channels
        .iter()
        .map(|c| format!("{:.0}°", c.rms_error_deg))
        .collect();
    format!(
        "loses attitude control (it runs the {:.0} s without holding the attitude: RMS error α/β/μ {})",
        m.simulated_time_s,
        rms.join(" / ")
    )
}

// ----- Metrics table -----

#[derive(Debug, Default, Serialize)]
struct Metrics {
    settle_band_deg: String,
    estimate_from: String,
    metrics_rows: String,
}

fn metrics(runs: &Runs) -> Result<Metrics> {
    let paper = runs.get("paper")?;
    Ok(Metrics {
        settle_band_deg: format!("{}", paper.summary.settle_band_deg),
        estimate_from: by_value(runs.0.values(), |r| {
            secs(r.scenario.metrics.estimate_from_s())
        }),
        metrics_rows: runs
            .0
            .iter()
            .map(|(name, r)| metrics_row(name, &r.summary))
            .collect::<Vec<_>>()
            .join("\n"),
    })
}

fn joined<T>(items: &[T], f: impl Fn(&T) -> String) -> String {
    items.iter().map(f).collect::<Vec<_>>().join(" / ")
}

fn metrics_row(name: &str, m: &Summary) -> String {
    format!(
        "| `{name}` | {} | {} | {} | {} | {:.3} | {:.4} | {} | {} | {} | {:.0} % |",
        if m.completed {
            "yes".to_owned()
        } else {
            format!("stopped at {:.3} s", m.simulated_time_s)
        },
        joined(&m.channels, |c| format!("{:.2}", c.settle_time_s)),
        joined(&m.channels, |c| format!("{:.4}", c.rms_error_deg)),
        joined(&m.channels, |c| match c.residual_amplitude_deg.value() {
            Some(_) => format!(
                "{:.1e} @ {:.0}",
                c.residual_amplitude_deg, c.residual_frequency_hz
            ),
            None => "—".to_owned(),
        }),
        m.d_omega_estimate.relative,
        m.d_w_estimate.relative,
        joined(&m.moments, |x| sci(&x.peak_nm)),
        joined(&m.moments, |x| sci(&x.variation_rate_after_1s_nmps)),
        joined(&m.elastic, |e| format!("{:.3}", e.peak)),
        m.saturation.fraction_any.map(|f| 100.0 * f),
    )
}

// ----- Ablation -----

#[derive(Debug, Default, Serialize)]
struct AblationValues {
    paper_sample_time: String,
    ablation_differences: String,
    ablation_combinations: String,
    ablation_duration: String,
    ablation_rows: String,
    measured_total: String,
    measured_stops: String,
    measured_completed: String,
    exact_completed: String,
    exact_total: String,
}

fn derivative_label(d: SurfaceDerivative) -> &'static str {
    match d {
        SurfaceDerivative::AsPrinted => "as printed",
        SurfaceDerivative::Corrected => "corrected",
    }
}

fn algebraic_label(a: AlgebraicLoop) -> &'static str {
    match a {
        AlgebraicLoop::MeasuredRate => "measured",
        AlgebraicLoop::Exact => "exact",
    }
}

fn start_label(f: FilterStart) -> &'static str {
    match f {
        FilterStart::MeasuredRate => "measured",
        FilterStart::FirstCommand => "first command",
    }
}

fn discretization_label(d: Discretization) -> &'static str {
    match d {
        Discretization::Explicit => "explicit",
        Discretization::Implicit => "implicit",
    }
}

/// A variant in words, for the prose.
fn variant_words(v: &Variant) -> String {
    format!(
        "surface derivative {}, filter started at the {}, {} attitude observer",
        derivative_label(v.derivative),
        match v.start {
            FilterStart::MeasuredRate => "measured rate",
            FilterStart::FirstCommand => "first command",
        },
        discretization_label(v.attitude)
    )
}

fn ablation_values(runs: &Runs, a: &Ablation) -> Result<AblationValues> {
    let paper = runs.get("paper")?;
    let rows: Vec<String> = a
        .rows
        .iter()
        .map(|r| {
            let m = &r.summary;
            format!(
                "| {} | {} | {} | {} | {} | {} | {} |",
                derivative_label(r.variant.derivative),
                algebraic_label(r.variant.algebraic),
                start_label(r.variant.start),
                discretization_label(r.variant.attitude),
                m.stop
                    .as_ref()
                    .map_or("completed".to_owned(), |x| x.message.replace('|', "/")),
                joined(&m.moments, |x| sci(&x.peak_nm)),
                m.moments
                    .get(1)
                    .map_or("—".into(), |x| sci(&x.variation_rate_after_1s_nmps)),
            )
        })
        .collect();
    let with = |loop_: AlgebraicLoop| -> Vec<&ablation::Row> {
        a.rows
            .iter()
            .filter(|r| r.variant.algebraic == loop_)
            .collect()
    };
    let (measured, exact) = (
        with(AlgebraicLoop::MeasuredRate),
        with(AlgebraicLoop::Exact),
    );
    let stopped: Vec<u64> = measured
        .iter()
        .filter(|r| !r.summary.completed)
        .map(|r| r.summary.samples)
        .collect();
    let completed: Vec<String> = measured
        .iter()
        .filter(|r| r.summary.completed)
        .map(|r| variant_words(&r.variant))
        .collect();
    Ok(AblationValues {
        paper_sample_time: format!("{} ms", ms(paper.sample_time())),
        ablation_differences: a.differences.to_string(),
        ablation_combinations: a.rows.len().to_string(),
        ablation_duration: secs(ablation::DURATION_S),
        ablation_rows: rows.join("\n"),
        measured_total: measured.len().to_string(),
        measured_stops: match stopped.iter().max() {
            None => "none stops".into(),
            Some(max) => format!("{} stop, each within {max} samples", stopped.len()),
        },
        measured_completed: if completed.is_empty() {
            "none completes".into()
        } else {
            format!("those that complete are: {}", completed.join("; "))
        },
        exact_completed: exact
            .iter()
            .filter(|r| r.summary.completed)
            .count()
            .to_string(),
        exact_total: exact.len().to_string(),
    })
}

// ----- The explicit attitude observer's chatter -----

#[derive(Debug, Default, Serialize)]
struct Chatter {
    explicit_step_rms: String,
    full_rate_window: String,
    alpha_omega: String,
    alpha_over_d_omega: String,
    explicit_peak_moment: String,
    explicit_variation: String,
    implicit_step_rms: String,
    paper_peak_moment: String,
    paper_variation: String,
}

/// RMS over the samples of ‖d̂_Ω,k − d̂_Ω,k−1‖, rad/s.
fn step_rms(c: &Columns) -> Result<f64> {
    let cols = [
        c.col("d_omega_hat1"),
        c.col("d_omega_hat2"),
        c.col("d_omega_hat3"),
    ];
    let n = cols[0].len();
    ensure!(n >= 2, "the full-rate log has fewer than two samples");
    let sum: f64 = (1..n)
        .map(|k| cols.iter().map(|x| (x[k] - x[k - 1]).powi(2)).sum::<f64>())
        .sum();
    Ok((sum / (n - 1) as f64).sqrt())
}

fn attitude_alpha(r: &Run) -> Result<f64> {
    match &r.scenario.observer {
        ObserverSpec::Ftsmdo { attitude, .. } => Ok(attitude.alpha.get()),
        _ => bail!("`{}` has no FTSMDO", r.file),
    }
}

fn chatter(runs: &Runs) -> Result<Chatter> {
    let (explicit, paper) = (runs.get("attitude-explicit")?, runs.get("paper")?);
    let mut aligned = explicit.scenario.clone();
    if let (ObserverSpec::Ftsmdo { attitude: a, .. }, ObserverSpec::Ftsmdo { attitude: p, .. }) =
        (&mut aligned.observer, &paper.scenario.observer)
    {
        a.discretization = p.discretization;
    }
    ensure!(
        ablation::same_design(&aligned, &paper.scenario),
        "`{}` differs from `{}` in more than the attitude observer's switching term; the report compares them as if it did not",
        explicit.file,
        paper.file
    );
    let alpha = attitude_alpha(explicit)?;
    let peak = |m: &Summary| sci(largest(m.moments.iter().filter_map(|x| x.peak_nm.value())));
    let variation = |m: &Summary| {
        sci(largest(
            m.moments
                .iter()
                .filter_map(|x| x.variation_rate_after_1s_nmps.value()),
        ))
    };
    Ok(Chatter {
        explicit_step_rms: format!("{:.2e}", step_rms(&explicit.full_rate)?),
        full_rate_window: secs(FULL_RATE_S),
        alpha_omega: plain(alpha, 3),
        alpha_over_d_omega: format!(
            "{:.0}",
            explicit
                .summary
                .d_omega_estimate
                .rms_truth
                .map(|d| alpha / d)
        ),
        explicit_peak_moment: peak(&explicit.summary),
        explicit_variation: variation(&explicit.summary),
        implicit_step_rms: format!("{:.2e}", step_rms(&paper.full_rate)?),
        paper_peak_moment: peak(&paper.summary),
        paper_variation: variation(&paper.summary),
    })
}

// ----- Gain conditions -----

#[derive(Debug, Default, Serialize)]
struct Gains {
    paper_audit: String,
    theorem_gains_status: String,
    theorem_lambda3: String,
    paper_lambda3: String,
    theorem_gains_outcomes: String,
    paper_gains_status: String,
    paper_max_rms_error: String,
    design_tool_verdict: String,
}

/// The outer and inner reaching gains of a super-twisting scenario.
fn reaching(r: &Run) -> Result<(ReachingGains, ReachingGains)> {
    match &r.scenario.controller {
        ControllerSpec::SuperTwisting {
            outer_reaching,
            inner_reaching,
            ..
        } => Ok((outer_reaching.gains(), inner_reaching.gains())),
        _ => bail!("`{}` has no super-twisting controller", r.file),
    }
}

/// Whether conditions (40) and (63) hold with the scenario's bounds.
fn meets_theorems_2_and_4(r: &Run) -> Result<bool> {
    let (outer, inner) = reaching(r)?;
    let b = &r.scenario.bounds;
    Ok(
        audit_theorem2(LoopKind::Outer, &outer, b.b_omega.get()).holds()
            && audit_theorem2(LoopKind::Inner, &inner, b.b_w.get()).holds(),
    )
}

/// "meet", "do not meet" or "do not all meet".
fn status(meets: &[bool]) -> &'static str {
    if meets.iter().all(|m| *m) {
        "meet"
    } else if meets.iter().any(|m| *m) {
        "do not all meet"
    } else {
        "do not meet"
    }
}

fn lambda3(r: &Run) -> String {
    match reaching(r) {
        Ok((outer, inner)) => format!(
            "{} and {}",
            plain(outer.lambda3, 4),
            plain(inner.lambda3, 4)
        ),
        Err(_) => "—".into(),
    }
}

/// Whether the gains that meet the conditions do better than the published ones at the
/// reproduction's sample time.
fn design_tool_verdict(paper: &Run, theorem: &[&Run], meets: &[bool]) -> String {
    let at = format!("at {} ms", ms(paper.sample_time()));
    let meeting: Vec<&&Run> = theorem
        .iter()
        .zip(meets)
        .filter(|(_, m)| **m)
        .map(|(r, _)| r)
        .collect();
    if meeting.is_empty() {
        return format!("{at} no gain set of the study meets them, so the runs cannot tell whether they guide the design");
    }
    let stopped = meeting.iter().filter(|r| !r.summary.completed).count();
    match (stopped == meeting.len(), paper.summary.completed) {
        (true, true) => format!(
            "{at} every gain set of the study that meets them stops while the published gains complete the run, so they are not a design tool for this loop"
        ),
        (false, _) => format!(
            "{at} {} of the {} gain sets of the study that meet them complete the run",
            meeting.len() - stopped,
            meeting.len()
        ),
        (true, false) => format!(
            "{at} the gain sets of the study that meet them stop, and so do the published gains"
        ),
    }
}

fn gains(runs: &Runs) -> Result<Gains> {
    let paper = runs.get("paper")?;
    let theorem = [
        runs.get("theorem-gains-explicit")?,
        runs.get("theorem-gains-implicit")?,
    ];
    let outcomes: Vec<String> = theorem
        .iter()
        .map(|r| {
            if r.summary.completed {
                format!("`{}` completes", r.scenario.name)
            } else {
                format!(
                    "`{}` stops at t = {} s",
                    r.scenario.name,
                    plain(r.summary.simulated_time_s, 3)
                )
            }
        })
        .collect();
    let meets = theorem
        .iter()
        .map(|r| meets_theorems_2_and_4(r))
        .collect::<Result<Vec<_>>>()?;
    Ok(Gains {
        paper_audit: rlv_scenario::audit::audit(&paper.scenario)
            .iter()
            .map(ToString::to_string)
            .collect(),
        theorem_gains_status: status(&meets).into(),
        theorem_lambda3: by_value(theorem, lambda3),
        paper_lambda3: lambda3(paper),
        theorem_gains_outcomes: and_list(&outcomes),
        paper_gains_status: status(&[meets_theorems_2_and_4(paper)?]).into(),
        design_tool_verdict: design_tool_verdict(paper, &theorem, &meets),
        paper_max_rms_error: format!(
            "{:.4}",
            largest(
                paper
                    .summary
                    .channels
                    .iter()
                    .filter_map(|c| c.rms_error_deg.value())
            )
        ),
    })
}

// ----- The attitude-loop estimate d̂_Ω -----

/// "Same tracking": every channel's RMS error within this fraction of `paper.ron`'s.
const SAME_TRACKING: f64 = 0.1;

/// "Much better estimate": the relative d̂_Ω error below this fraction of `paper.ron`'s.
const MUCH_BETTER: f64 = 0.5;

#[derive(Debug, Default, Serialize)]
struct ObserverStudy {
    observer_variant_count: String,
    observer_variant_rows: String,
    implicit_alpha_outcome: String,
    implicit_alpha_spread: String,
    defect_share: String,
    lag_verdict: String,
    truth_verdict: String,
    explicit_alpha_outcome: String,
    alpha_zero_outcome: String,
    paper_euler_defect: String,
    paper_rms_error_again: String,
    paper_relative_again_pct: String,
    paper_relative_previous_pct: String,
    paper_truth_step_pct: String,
    same_tracking_pct: String,
    much_better_pct: String,
    observer_choice: String,
}

/// The attitude loop's spec of a run's FTSMDO.
fn attitude_spec(r: &Run) -> Option<&rlv_scenario::FtsmdoLoopSpec> {
    match &r.scenario.observer {
        ObserverSpec::Ftsmdo { attitude, .. } => Some(attitude),
        _ => None,
    }
}

/// The runs that differ from `paper` only in the attitude observer, `paper` included.
fn observer_variants<'a>(runs: &'a Runs, paper: &Run) -> Vec<&'a Run> {
    runs.0
        .values()
        .filter(|r| {
            let mut aligned = r.scenario.clone();
            match (&mut aligned.observer, &paper.scenario.observer) {
                (
                    ObserverSpec::Ftsmdo { attitude: a, .. },
                    ObserverSpec::Ftsmdo { attitude: p, .. },
                ) => {
                    *a = *p;
                }
                _ => return false,
            }
            ablation::same_design(&aligned, &paper.scenario)
        })
        .collect()
}

/// A fraction in percent with `decimals` decimals, or "—".
fn pct(m: &Metric, decimals: usize) -> String {
    match m.value() {
        Some(v) => format!("{:.decimals$}", 100.0 * v),
        None => "—".into(),
    }
}

fn switching_label(a: &rlv_scenario::FtsmdoLoopSpec) -> String {
    let base = discretization_label(a.discretization).to_owned();
    match a.smoothing_tau_s {
        Some(tau) => format!("{base}, smoothed τ = {} ms", ms(tau.get())),
        None => base,
    }
}

fn observer_variant_row(r: &Run) -> String {
    let m = &r.summary;
    let e = &m.d_omega_estimate;
    let a = attitude_spec(r);
    format!(
        "| `{}` | {} | {} | {} % | {} % | {} / {} | {} | {} |",
        r.scenario.name,
        a.map_or("—".into(), switching_label),
        a.map_or("—".into(), |a| plain(a.alpha.get(), 4)),
        pct(&e.relative, 1),
        pct(&e.relative_previous_sample, 1),
        sci(&e.rms_error),
        sci(&e.rms_euler_defect),
        joined(&m.channels, |c| format!("{:.4}", c.rms_error_deg)),
        joined(&m.moments, |x| sci(&x.variation_rate_after_1s_nmps)),
    )
}

/// The relative d̂_Ω errors of the variants with the given switching, "α_Ω = 3.5: 121.4 %".
fn errors_at(variants: &[&Run], d: Discretization, alpha_zero: bool) -> Vec<String> {
    variants
        .iter()
        .filter_map(|r| attitude_spec(r).map(|a| (r, a)))
        .filter(|(_, a)| a.discretization == d && a.smoothing_tau_s.is_none())
        .filter(|(_, a)| (a.alpha.get() == 0.0) == alpha_zero)
        .map(|(r, a)| {
            format!(
                "α_Ω = {} (`{}`): {} %",
                plain(a.alpha.get(), 4),
                r.scenario.name,
                pct(&r.summary.d_omega_estimate.relative, 1)
            )
        })
        .collect()
}

/// Agreement within which two values are called the same in the d̂_Ω study.
const SAME_WITHIN: f64 = 0.05;

/// How far apart the implicit variants' errors are (with α_Ω > 0).
fn implicit_spread(variants: &[&Run]) -> String {
    let errors: Vec<f64> = variants
        .iter()
        .filter(|r| {
            attitude_spec(r).is_some_and(|a| {
                a.discretization == Discretization::Implicit
                    && a.alpha.get() > 0.0
                    && a.smoothing_tau_s.is_none()
            })
        })
        .filter_map(|r| r.summary.d_omega_estimate.relative.value())
        .collect();
    let (lo, hi) = (
        errors.iter().copied().fold(f64::INFINITY, f64::min),
        largest(errors.iter().copied()),
    );
    match errors.len() {
        0 | 1 => "a single implicit variant: no spread to compare".into(),
        _ if hi - lo <= SAME_WITHIN * hi => {
            format!("the same within {} %", plain(100.0 * SAME_WITHIN, 1))
        }
        _ => format!(
            "not the same: from {} % to {} %",
            plain(100.0 * lo, 1),
            plain(100.0 * hi, 1)
        ),
    }
}

/// The RMS Euler defect against the RMS estimate error.
fn defect_share(e: &rlv_sim::summary::EstimateMetrics) -> String {
    match (e.rms_error.value(), e.rms_euler_defect.value()) {
        (Some(err), Some(d)) if (err - d).abs() <= SAME_WITHIN * err => format!(
            "equal within {} %: the residual is the Euler defect",
            plain(100.0 * SAME_WITHIN, 1)
        ),
        (Some(err), Some(d)) => {
            format!("the defect is {} % of the error", plain(100.0 * d / err, 1))
        }
        _ => "one of them is not available".into(),
    }
}

/// Whether pairing with the previous truth explains the error.
fn lag_verdict(e: &rlv_sim::summary::EstimateMetrics) -> String {
    match (e.relative.value(), e.relative_previous_sample.value()) {
        (Some(now), Some(prev)) if prev >= (1.0 - SAME_WITHIN) * now => {
            "a one-sample lag is not the cause".into()
        }
        (Some(_), Some(_)) => "a one-sample lag accounts for part of the error".into(),
        _ => "one of them is not available".into(),
    }
}

/// Whether another variant estimates the same truth much better than `paper`.
fn truth_verdict(variants: &[&Run], paper: &Run) -> String {
    let rel = |r: &Run| r.summary.d_omega_estimate.relative.value();
    let best = variants
        .iter()
        .filter_map(|r| rel(r).map(|e| (*r, e)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    match (best, rel(paper)) {
        (Some((r, e)), Some(p)) if e < MUCH_BETTER * p => format!(
            "`{}` estimates the same truth to {} %: the definition of the truth does not make the residual",
            r.scenario.name,
            plain(100.0 * e, 1)
        ),
        _ => "no variant estimates the same truth much better: the definition of the truth is not ruled out".into(),
    }
}

/// Whether `r` tracks as `paper` does: every channel's RMS error within [`SAME_TRACKING`].
fn same_tracking(r: &Run, paper: &Run) -> bool {
    r.summary.completed
        && r.summary
            .channels
            .iter()
            .zip(&paper.summary.channels)
            .all(|(v, p)| {
                matches!((v.rms_error_deg.value(), p.rms_error_deg.value()),
                (Some(v), Some(p)) if (v - p).abs() <= SAME_TRACKING * p)
            })
}

/// The variant the evidence selects, and the sentence that says so.
fn observer_choice(variants: &[&Run], paper: &Run) -> String {
    let rel = |r: &Run| r.summary.d_omega_estimate.relative.value();
    let Some(paper_rel) = rel(paper) else {
        return "no choice: `paper.ron`'s d̂_Ω error is not available".into();
    };
    let best = variants
        .iter()
        .filter(|r| same_tracking(r, paper))
        .filter_map(|r| rel(r).map(|e| (*r, e)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    match best {
        Some((r, e)) if r.scenario.name != paper.scenario.name && e < MUCH_BETTER * paper_rel => {
            let meets = |r: &Run| {
                attitude_spec(r).is_some_and(|a| {
                    sm_observers::audit_theorem1(
                        "Ω",
                        &a.gains(),
                        r.scenario.bounds.d_omega_radps.get(),
                    )
                    .holds()
                })
            };
            let word = |m: bool| if m { "meets" } else { "does not meet" };
            format!(
                "`{}` tracks as `paper.ron` does and estimates d_Ω to {} % instead of {} %: by this rule it is the better attitude observer. It {} condition (29) of Theorem 1 at d̄_Ω = {} rad/s; `paper.ron`'s observer {} it, and `paper.ron` keeps that observer, the one Theorem 1 is about",
                r.scenario.name,
                pct(&r.summary.d_omega_estimate.relative, 1),
                pct(&paper.summary.d_omega_estimate.relative, 1),
                word(meets(r)),
                plain(r.scenario.bounds.d_omega_radps.get(), 6),
                word(meets(paper)),
            )
        }
        _ => format!(
            "no variant both tracks as `paper.ron` does and halves its d̂_Ω error ({} %): `paper.ron` keeps its attitude observer",
            pct(&paper.summary.d_omega_estimate.relative, 1)
        ),
    }
}

fn observer_study(runs: &Runs) -> Result<ObserverStudy> {
    let paper = runs.get("paper")?;
    let variants = observer_variants(runs, paper);
    ensure!(
        variants.len() > 1,
        "no scenario differs from `{}` only in the attitude observer; the report's d̂_Ω study compares such variants",
        paper.file
    );
    let e = &paper.summary.d_omega_estimate;
    let none = |v: Vec<String>| {
        if v.is_empty() {
            "no such variant was run".to_owned()
        } else {
            and_list(&v)
        }
    };
    Ok(ObserverStudy {
        observer_variant_count: variants.len().to_string(),
        observer_variant_rows: variants
            .iter()
            .map(|r| observer_variant_row(r))
            .collect::<Vec<_>>()
            .join("\n"),
        implicit_alpha_outcome: none(errors_at(&variants, Discretization::Implicit, false)),
        implicit_alpha_spread: implicit_spread(&variants),
        defect_share: defect_share(e),
        lag_verdict: lag_verdict(e),
        truth_verdict: truth_verdict(&variants, paper),
        explicit_alpha_outcome: none(errors_at(&variants, Discretization::Explicit, false)),
        alpha_zero_outcome: none(
            [Discretization::Explicit, Discretization::Implicit]
                .into_iter()
                .flat_map(|d| errors_at(&variants, d, true))
                .collect(),
        ),
        paper_euler_defect: format!("{:.3e}", e.rms_euler_defect),
        paper_rms_error_again: format!("{:.3e}", e.rms_error),
        paper_relative_again_pct: pct(&e.relative, 1),
        paper_relative_previous_pct: pct(&e.relative_previous_sample, 1),
        paper_truth_step_pct: pct(
            &percent_of(&e.rms_truth_step, &e.rms_truth).map(|p| p / 100.0),
            1,
        ),
        same_tracking_pct: plain(100.0 * SAME_TRACKING, 1),
        much_better_pct: plain(100.0 * MUCH_BETTER, 1),
        observer_choice: observer_choice(&variants, paper),
    })
}

// ----- Figures and deviations -----

#[derive(Debug, Default, Serialize)]
struct Figures {
    tracking_error_range_from: String,
    beta0_deg: String,
    /// How Figs. 1–8 and the deflections were sampled and drawn.
    figure_sampling: String,
    /// The limit cycle of `paper.ron` against the Nyquist frequency of its decimated log.
    limit_cycle_vs_log: String,
}

fn figures(runs: &Runs) -> Result<Figures> {
    let paper = runs.get("paper")?;
    let sources = super::figures::Sources::of(runs)?;
    Ok(Figures {
        tracking_error_range_from: secs(TRACKING_ERROR_RANGE_FROM_S),
        beta0_deg: plain(paper.built.x0[idx::BETA].to_degrees(), 2),
        figure_sampling: sources.sampling,
        limit_cycle_vs_log: limit_cycle_vs_log(paper),
    })
}

/// "The loop's limit cycle (65 Hz, …) is faster than the Nyquist frequency of the 10 ms log
/// (50 Hz), which would draw it as a false 35 Hz wave", or what holds instead.
fn limit_cycle_vs_log(paper: &Run) -> String {
    let log = paper.log_interval();
    let (rate, nyquist) = (1.0 / log, 0.5 / log);
    let f = largest(
        paper
            .summary
            .channels
            .iter()
            .filter_map(|c| c.residual_frequency_hz.value()),
    );
    let log_words = format!(
        "the Nyquist frequency of the {} ms log ({} Hz)",
        ms(log),
        plain(nyquist, 1)
    );
    if !f.is_finite() {
        return format!(
            "`{}` has no measured limit cycle to compare with {log_words}",
            paper.file
        );
    }
    let cycle = format!(
        "The limit cycle of `{}` (the largest residual frequency of its channels, {} Hz)",
        paper.file,
        plain(f, 1)
    );
    if f > nyquist {
        let alias = (f - rate * (f / rate).round()).abs();
        format!(
            "{cycle} is faster than {log_words}, which would draw it as a false {} Hz wave",
            plain(alias, 1)
        )
    } else {
        format!("{cycle} is below {log_words}; the log resolves it, and the figures show its extent per column")
    }
}

/// Each scenario's description and deviations, quoted.
fn deviations(runs: &Runs) -> String {
    runs.0
        .iter()
        .map(|(name, r)| {
            let mut block = format!("**`{}`** ({name}): {}\n\n", r.file, r.scenario.description);
            for d in &r.scenario.deviations {
                block.push_str(&format!("- {d}\n"));
            }
            block
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;
    use crate::figures::FIGURES;

    /// The template's placeholders and the computed values match one to one: filling it with
    /// every value succeeds (no placeholder without a value, no value unused).
    #[test]
    fn placeholders_and_values_match_one_to_one() {
        let values = ReportValues::default().to_map().unwrap();
        let names: BTreeSet<&str> = template::placeholders(TEMPLATE)
            .unwrap()
            .into_iter()
            .collect();
        let keys: BTreeSet<&str> = values.keys().map(String::as_str).collect();
        let missing: Vec<_> = names.difference(&keys).collect();
        let unused: Vec<_> = keys.difference(&names).collect();
        assert!(
            missing.is_empty() && unused.is_empty(),
            "placeholders without a value: {missing:?}; values without a placeholder: {unused:?}"
        );
        template::fill(TEMPLATE, &values).unwrap();
    }

    /// The report shows every figure that is written, and only those.
    #[test]
    fn the_report_shows_every_figure() {
        let shown: BTreeSet<&str> = TEMPLATE
            .split("](figures/")
            .skip(1)
            .filter_map(|rest| rest.split_once(".svg)").map(|(stem, _)| stem))
            .collect();
        let written = FIGURES.into_iter().chain(super::super::realistic::FIGURES);
        assert_eq!(shown, written.collect::<BTreeSet<_>>());
    }

    /// Names that contain digits and are not numbers.
    const NAMES_WITH_DIGITS: [&str; 3] = ["IJCAS 2022", "X-33", "u_{k−1}"];

    /// Words before a digit that make it a label: equation, figure, section, theorem and
    /// paper-notes item numbers.
    const LABEL_WORDS: [&str; 6] = ["Eq. ", "Fig. ", "Figs. ", "Section ", "Theorem ", "item "];

    /// Number words state a number as surely as digits do.
    const NUMBER_WORDS: [&str; 14] = [
        "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "dozen", "hundred",
        "thousand", "twice", "orders",
    ];

    fn is_digit(c: char) -> bool {
        c.is_ascii_digit() || "⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c)
    }

    /// The template's prose with what may hold digits removed: placeholders, code spans and
    /// link targets (file and command names), and [`NAMES_WITH_DIGITS`].
    fn prose(template: &str) -> String {
        let mut out = String::new();
        let mut rest = template;
        loop {
            let next = ["{{", "`", "]("]
                .iter()
                .filter_map(|m| rest.find(m).map(|i| (i, *m)))
                .min();
            let Some((i, open)) = next else {
                out.push_str(rest);
                break;
            };
            out.push_str(&rest[..i]);
            let close = match open {
                "{{" => "}}",
                "`" => "`",
                _ => ")",
            };
            let after = &rest[i + open.len()..];
            let end = after.find(close).map_or(after.len(), |j| j + close.len());
            out.push_str(if open == "](" { "]" } else { " " });
            rest = &after[end..];
        }
        NAMES_WITH_DIGITS
            .iter()
            .fold(out, |s, name| s.replace(name, " "))
    }

    /// The rule for numbers in the template: a digit (ASCII, or a superscript such as the
    /// ⁸ of "10⁸") states a number, and every number must be a computed value. So a digit in
    /// the template's own text is allowed only when it is not a number but
    /// - part of a symbol: right after a letter or `_` (η1, ψ_w1, s², fig1), or
    /// - a label: an equation number in parentheses, "(39)", or a number right after one of
    ///   [`LABEL_WORDS`] ("Fig. 2", "Section 4", "item 12"), or
    /// - inside a placeholder, a code span or a link target (names of files and commands),
    ///   or one of [`NAMES_WITH_DIGITS`].
    ///
    /// Units never come with a literal number ("1 ms" is a placeholder: the sample time is
    /// the scenario's), and the words of [`NUMBER_WORDS`] do not appear at all.
    #[test]
    fn the_template_states_no_number_of_its_own() {
        let text = prose(TEMPLATE);
        let bad = literal_numbers(&text);
        assert!(
            bad.is_empty(),
            "numbers written into the template: {bad:#?}"
        );
        let words = number_words(&text);
        assert!(words.is_empty(), "number words in the template: {words:?}");
    }

    /// Each number in `text` that the rule does not allow, with the text before it.
    fn literal_numbers(text: &str) -> Vec<String> {
        let chars: Vec<(usize, char)> = text.char_indices().collect();
        let mut bad = Vec::new();
        let mut i = 0;
        while i < chars.len() {
            let (at, c) = chars[i];
            if !is_digit(c) {
                i += 1;
                continue;
            }
            let mut j = i;
            while j < chars.len() && is_digit(chars[j].1) {
                j += 1;
            }
            let before = text[..at].chars().next_back();
            let after = chars.get(j).map(|(_, c)| *c);
            let symbol = before.is_some_and(|b| b.is_alphabetic() || b == '_');
            let equation = before == Some('(') && after == Some(')');
            let label = LABEL_WORDS.iter().any(|w| text[..at].ends_with(w));
            if !(symbol || equation || label) {
                let end = chars.get(j).map_or(text.len(), |(e, _)| *e);
                let from = text[..at]
                    .char_indices()
                    .rev()
                    .nth(30)
                    .map_or(0, |(s, _)| s);
                bad.push(format!("…{}…", &text[from..end]));
            }
            i = j;
        }
        bad
    }

    fn number_words(text: &str) -> Vec<&str> {
        text.split(|c: char| !c.is_alphanumeric())
            .filter(|w| NUMBER_WORDS.contains(&w.to_lowercase().as_str()))
            .collect()
    }

    #[test]
    fn the_rule_catches_literal_numbers() {
        for literal in [
            "stop within 0.3 s",
            "moments of order 10⁸ N·m",
            "at the full 1 ms sample rate",
            "±20° of aileron",
            "(about 1e-3 rad/s)",
            "in (0, 45]",
        ] {
            assert!(!literal_numbers(&prose(literal)).is_empty(), "{literal}");
        }
        for word in ["three orders of magnitude", "four places", "Twice the peak"] {
            assert!(!number_words(word).is_empty(), "{word}");
        }
        for allowed in [
            "Eq. (2) and (39)/(62)",
            "Fig. 3, Section 4, item 12, Theorem 1",
            "η1, ψ_w1, rad/s², λ₃",
            "`fig1-attitude.svg`, {{x_2}}, ![a](figures/fig2.svg)",
            "Yang et al. (IJCAS 2022), X-33, u_{k−1}",
            "one candidate, the often-cited often",
        ] {
            let text = prose(allowed);
            assert!(literal_numbers(&text).is_empty(), "{allowed}: {text}");
            assert!(number_words(&text).is_empty(), "{allowed}");
        }
    }

    /// A run that stopped before the estimate window prints "—" for what it did not measure,
    /// never 0.
    #[test]
    fn a_stopped_run_prints_no_zero_for_missing_metrics() {
        let stop = cascade_sim::Stop::<std::io::Error> {
            t: 0.0,
            k: 0,
            stage: cascade_sim::Stage::Recording,
            reason: cascade_sim::StopReason::Requested,
        };
        let mut metrics = rlv_sim::metrics::RlvMetrics::new(40_000, 1e-3, 1e-3, 1.0);
        cascade_sim::Probe::<rlv_dynamics::State, rlv_dynamics::RlvInput>::finish(
            &mut metrics,
            0,
            Some(&stop),
        );
        let m = metrics.summary("stopped");
        let row = metrics_row("stopped", &m);
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        // The d̂_Ω and d̂_w columns, then the moment peaks and variations.
        for (i, cell) in cells.iter().enumerate().skip(6).take(4) {
            assert!(cell.split(" / ").all(|c| c == "—"), "column {i}: {row}");
        }
        assert_eq!(cells[cells.len() - 2], "— %", "saturation: {row}");
    }

    #[test]
    fn plain_numbers() {
        for (v, d, s) in [
            (10.000000000000002, 3, "10"),
            (28.650000000000002, 2, "28.65"),
            (0.25, 3, "0.25"),
            (-0.0001, 2, "0"),
            (2400.0, 1, "2400"),
        ] {
            assert_eq!(plain(v, d), s);
        }
        assert_eq!(ms(0.001), "1");
        assert_eq!(
            sine_command("μ_d", -5.000000000000001, 2.0, 10.000000000000002),
            "μ_d = −5° + 2° sin(πt/10)"
        );
        assert_eq!(sine_command("β_d", 0.0, 1.0, 10.0), "β_d = 1° sin(πt/10)");
    }

    #[test]
    fn lists_in_words() {
        let s = |v: &[&str]| v.iter().map(|x| (*x).to_owned()).collect::<Vec<_>>();
        assert_eq!(and_list(&s(&[])), "");
        assert_eq!(and_list(&s(&["a"])), "a");
        assert_eq!(and_list(&s(&["a", "b"])), "a and b");
        assert_eq!(and_list(&s(&["a", "b", "c"])), "a, b and c");
        assert_eq!(compared(1.0, 2.0), "below");
        assert_eq!(compared(2.0, 1.0), "above");
        assert_eq!(status(&[true, true]), "meet");
        assert_eq!(status(&[true, false]), "do not all meet");
        assert_eq!(status(&[false]), "do not meet");
    }
}
