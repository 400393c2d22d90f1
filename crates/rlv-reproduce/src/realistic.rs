//! The loop as it would fly: the scenarios of `scenarios/realistic/` side by side with their
//! ideal counterparts, and the sample-time study.
//!
//! The study runs each design of [`STUDY_DESIGNS`] on its scenario with the paper's ideal loop
//! (exact sensors, no delay, no actuator dynamics: sampling is the only change) at every sample
//! time of [`SAMPLE_TIMES_S`], the plant integrated with RK4 at the sample time up to
//! [`PLANT_STEP_S`] and at that fixed step beyond (`plant_substeps` = h / 1 ms). A design whose
//! gains depend on the sample time (the designed SMC's boundary layer) is designed again at
//! each; where its design has no solution the point says so. Each point ends by its outcome:
//! the tracking metrics, or the time the run left the model's domain.

use anyhow::{Context, Result};
use rlv_scenario::{Count, DevicesSpec, Seconds};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Scenario};

use super::report::{ms, plain};
use super::runs::{Run, Runs};

/// The sample times of the study, s.
pub const SAMPLE_TIMES_S: [f64; 8] = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2];

/// The plant's integration step where the sample time is longer, s (the paper's 1 ms).
pub const PLANT_STEP_S: f64 = 1e-3;

/// The designs of the study: label and the scenario whose design it runs.
pub const STUDY_DESIGNS: [(&str, &str); 4] = [
    ("proposed", "paper"),
    ("SMC, designed", "realistic-smc-designed"),
    ("NDI-PI", "realistic-ndi"),
    ("SMC, hand-set", "paper-smc"),
];

/// The realistic scenarios and the ideal run each is compared with (itself: the same scenario
/// run again without its devices; none for `realistic-surfaces`, whose ideal loop is chaotic:
/// a last-bit change decides whether it holds, so no single run stands for it).
pub const REALISTIC: [(&str, Option<&str>); 7] = [
    ("realistic-proposed", Some("paper")),
    ("realistic-smc", Some("paper-smc")),
    ("realistic-smc-designed", Some("realistic-smc-designed")),
    ("realistic-ndi", Some("realistic-ndi")),
    ("realistic-surfaces", None),
    (
        "realistic-surfaces-smc-designed",
        Some("realistic-surfaces-smc-designed"),
    ),
    ("realistic-surfaces-ndi", Some("realistic-surfaces-ndi")),
];

/// The surface-mode scenarios, one per design: label and scenario. Each is run again with its
/// one speed knob ([`with_speed_scaled`]) scaled by each of [`surface_scales`].
pub const SURFACE_DESIGNS: [(&str, &str); 3] = [
    ("proposed", "realistic-surfaces"),
    ("SMC, designed", "realistic-surfaces-smc-designed"),
    ("NDI-PI", "realistic-surfaces-ndi"),
];

/// The scales of the surface-mode study: 2^(i/2) for i from −4 to 2 (¼ to 2).
pub fn surface_scales() -> impl Iterator<Item = f64> {
    (-4..=2).map(|i| 2f64.powf(f64::from(i) / 2.0))
}

/// One run of the surface-mode study: the scale and the run's summary (or why the design
/// could not be built at that scale).
pub struct ScaledPoint {
    /// The scale of the design's speed knob.
    pub k: f64,
    /// The run's summary, or why the design could not be built.
    pub outcome: std::result::Result<Summary, String>,
}

/// Whether a run holds the case: it completes and every channel settles in its band.
pub fn holds(s: &Summary) -> bool {
    s.completed && s.channels.iter().all(|c| c.settle_time_s.value().is_some())
}

/// `scenario` with its design's one speed knob scaled by `k`: both loops' bandwidths of a
/// baseline ([`with_bandwidths_scaled`]), or the reaching-law gains λ₁…λ₄ of both loops of the
/// proposed design ((38) and (61)).
pub fn with_speed_scaled(scenario: &Scenario, k: f64) -> Result<Scenario> {
    use rlv_scenario::{ControllerSpec, Positive};
    let mut s = scenario.clone();
    let ControllerSpec::SuperTwisting {
        outer_reaching,
        inner_reaching,
        ..
    } = &mut s.controller
    else {
        return with_bandwidths_scaled(scenario, k);
    };
    for r in [outer_reaching, inner_reaching] {
        for g in [
            &mut r.lambda1,
            &mut r.lambda2,
            &mut r.lambda3,
            &mut r.lambda4,
        ] {
            *g = Positive::new(g.get() * k)?;
        }
    }
    Ok(s)
}

/// The surface-mode study: each of [`SURFACE_DESIGNS`] at each of [`surface_scales`].
pub fn surface_study(runs: &Runs) -> Result<Vec<Study<ScaledPoint>>> {
    SURFACE_DESIGNS
        .iter()
        .map(|&(label, name)| {
            let run = runs.get(name)?;
            let points = surface_scales()
                .map(|k| {
                    let outcome = run_variant(run, &with_speed_scaled(&run.scenario, k)?)?;
                    Ok(ScaledPoint { k, outcome })
                })
                .collect::<Result<Vec<_>>>()?;
            println!("  surface-mode study of {name}: {} points", points.len());
            Ok(Study {
                label,
                scenario: name,
                points,
            })
        })
        .collect()
}

/// `s`, a variant of `run`'s scenario, built from `run`'s file and folder and run: its summary,
/// or why it could not be built.
fn run_variant(run: &Run, s: &Scenario) -> Result<std::result::Result<Summary, String>> {
    let base = run.path.parent().context("a scenario file has a folder")?;
    Ok(match s.build(&run.file, base) {
        Ok(built) => Ok(run_scenario(s, &built, &mut ()).summary),
        Err(e) => Err(error_chain(&e)),
    })
}

/// An error and its sources, joined by ": ".
fn error_chain(e: &(dyn std::error::Error + 'static)) -> String {
    std::iter::successors(Some(e), |e| e.source())
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(": ")
}

/// A surface-mode point in words: "holds" with the worst RMS error, the worst RMS error of a
/// run that completes without settling, or when it stopped.
fn scaled_text(p: &ScaledPoint) -> String {
    outcome_words(&p.outcome, |s, e| {
        if holds(s) {
            format!("holds, {e:.3}°")
        } else {
            format!("unsettled, {e:.3}°")
        }
    })
}

/// The surface-mode study as a Markdown table: one row per scale, one column per design.
fn surface_table(study: &[Study<ScaledPoint>]) -> String {
    let mut out = String::from("| scale k |");
    for s in study {
        out.push_str(&format!(" {} (`{}`) |", s.label, s.scenario));
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(study.len()));
    for (i, k) in surface_scales().enumerate() {
        out.push_str(&format!("\n| × {} |", plain(k, 3)));
        for s in study {
            out.push_str(&format!(" {} |", scaled_text(&s.points[i])));
        }
    }
    out
}

/// Which scales of the study hold the case, per design, in words.
fn surface_holding(study: &[Study<ScaledPoint>]) -> String {
    let per: Vec<String> = study
        .iter()
        .map(|Study { label, points, .. }| {
            let held: Vec<String> = points
                .iter()
                .filter(|p| p.outcome.as_ref().is_ok_and(holds))
                .map(|p| format!("× {}", plain(p.k, 3)))
                .collect();
            if held.is_empty() {
                format!("{label} at none of the scales tried")
            } else {
                format!("{label} at {}", held.join(", "))
            }
        })
        .collect();
    format!(
        "The scales at which each design holds the case: {}.",
        per.join("; ")
    )
}

/// One point of the study.
pub struct Point {
    /// Sample time, s.
    pub h: f64,
    /// The run's summary, or why the design could not be built at this sample time.
    pub outcome: std::result::Result<Summary, String>,
}

/// The study of one design: one point per sample time ([`Point`]) or per scale
/// ([`ScaledPoint`]).
pub struct Study<P = Point> {
    /// Its label.
    pub label: &'static str,
    /// Its scenario.
    pub scenario: &'static str,
    /// One point per sample time or scale.
    pub points: Vec<P>,
}

/// `scenario` with the ideal loop, sampled every `h` s.
pub fn at_sample_time(scenario: &Scenario, h: f64) -> Result<Scenario> {
    let mut s = scenario.clone();
    s.devices = DevicesSpec::default();
    s.sample_time_s = Seconds::new(h)?;
    let substeps = (h / PLANT_STEP_S).round().max(1.0) as u32;
    s.plant_substeps = Count::new(substeps)?;
    Ok(s)
}

/// Runs the study.
pub fn sample_time_study(runs: &Runs) -> Result<Vec<Study>> {
    STUDY_DESIGNS
        .iter()
        .map(|&(label, name)| {
            let run = runs.get(name)?;
            let points = SAMPLE_TIMES_S
                .iter()
                .map(|&h| {
                    let outcome = run_variant(run, &at_sample_time(&run.scenario, h)?)?;
                    Ok(Point { h, outcome })
                })
                .collect::<Result<Vec<_>>>()?;
            println!("  sample-time study of {name}: {} points", points.len());
            Ok(Study {
                label,
                scenario: name,
                points,
            })
        })
        .collect()
}

/// The largest RMS tracking error over α, β, μ, deg, of a completed run.
pub fn worst_rms_deg(s: &Summary) -> Option<f64> {
    if !s.completed {
        return None;
    }
    s.channels
        .iter()
        .map(|c| c.rms_error_deg.value())
        .try_fold(0.0f64, |m, v| v.map(|v| m.max(v)))
}

/// A point's outcome in words: the worst RMS error, or when and why it stopped.
pub fn outcome_text(p: &Point) -> String {
    outcome_words(&p.outcome, |_, e| format!("{e:.3}°"))
}

/// An outcome in words: why the design could not be built, `completed(summary, worst RMS
/// error)` for a completed run, or when the run stopped.
fn outcome_words(
    outcome: &std::result::Result<Summary, String>,
    completed: impl Fn(&Summary, f64) -> String,
) -> String {
    match outcome {
        Err(e) => format!("not designable ({})", first_clause(e)),
        Ok(s) => match (worst_rms_deg(s), &s.stop) {
            (Some(e), _) => completed(s, e),
            (None, Some(stop)) => format!("left at {} s", plain(stop.t_s, 2)),
            (None, None) => "no metrics".to_owned(),
        },
    }
}

/// The part of an error message after its file and field prefix, up to the first ';'.
fn first_clause(message: &str) -> String {
    let tail = message.rsplit(": ").next().unwrap_or(message);
    tail.split(';').next().unwrap_or(tail).trim().to_owned()
}

/// The study as a Markdown table: one row per sample time, one column per design.
pub fn study_table(studies: &[Study]) -> String {
    let mut out = String::from("| h (ms) | plant steps per sample |");
    for s in studies {
        out.push_str(&format!(" {} (`{}`) |", s.label, s.scenario));
    }
    out.push_str("\n|---|---|");
    out.push_str(&"---|".repeat(studies.len()));
    for (i, &h) in SAMPLE_TIMES_S.iter().enumerate() {
        let substeps = (h / PLANT_STEP_S).round().max(1.0);
        out.push_str(&format!("\n| {} | {} |", ms(h), plain(substeps, 0)));
        for s in studies {
            out.push_str(&format!(" {} |", outcome_text(&s.points[i])));
        }
    }
    out
}

/// The longest sample time at which a design still completes the run with its worst RMS
/// error within `factor` of its error at 1 ms.
pub fn longest_holding(study: &Study, factor: f64) -> Option<f64> {
    let at_1ms = study
        .points
        .iter()
        .find(|p| p.h == 1e-3)
        .and_then(|p| p.outcome.as_ref().ok())
        .and_then(worst_rms_deg)?;
    study
        .points
        .iter()
        .filter(|p| p.h >= 1e-3)
        .take_while(|p| {
            p.outcome
                .as_ref()
                .ok()
                .and_then(worst_rms_deg)
                .is_some_and(|e| e <= factor * at_1ms)
        })
        .last()
        .map(|p| p.h)
}

/// The RMS errors α / β / μ of a completed run, deg, or when it stopped.
fn rms_text(s: &Summary) -> String {
    match worst_rms_deg(s) {
        Some(_) => s
            .channels
            .iter()
            .map(|c| format!("{:.3}", c.rms_error_deg))
            .collect::<Vec<_>>()
            .join(" / "),
        None => format!(
            "stopped at {} s",
            plain(s.stop.as_ref().map_or(s.simulated_time_s, |x| x.t_s), 2)
        ),
    }
}

/// [`activity`] in a table cell ("—" for a run that did not complete).
fn activity_text(s: &Summary) -> String {
    let a = activity(s);
    if a.is_finite() {
        format!("{a:.2e}")
    } else {
        "—".to_owned()
    }
}

/// One row of the realistic comparison: the realistic run beside its ideal counterpart.
pub fn realistic_row(real: &Summary, ideal: Option<&Summary>, name: &str) -> String {
    let none = || "—".to_owned();
    let rate_limited = real
        .saturation
        .fraction_rate_limited
        .iter()
        .filter_map(|f| f.value())
        .fold(0.0, f64::max);
    format!(
        "| `{name}` | {} | {} | {} | {} | {:.0} % | {:.1} % |",
        ideal.map_or_else(none, rms_text),
        rms_text(real),
        ideal.map_or_else(none, activity_text),
        activity_text(real),
        real.saturation.fraction_any.value().unwrap_or(f64::NAN) * 100.0,
        rate_limited * 100.0,
    )
}

/// What this section runs besides the scenarios: the sample-time study and the equal-effort
/// tuning of the baselines.
pub struct Section {
    /// One study per design of [`STUDY_DESIGNS`].
    pub studies: Vec<Study>,
    /// One per baseline of [`EQUAL_EFFORT`].
    pub efforts: Vec<EqualEffort>,
    /// The realistic scenarios compared with themselves without devices, run so.
    pub ideal: Vec<(&'static str, Summary)>,
    /// The surface-mode study: one per design of [`SURFACE_DESIGNS`].
    pub surfaces: Vec<Study<ScaledPoint>>,
}

/// Runs the study and the tuning.
pub fn run(runs: &Runs) -> Result<Section> {
    let studies = sample_time_study(runs)?;
    let target = effort_target(runs)?;
    anyhow::ensure!(
        target.is_finite(),
        "`realistic-proposed` did not complete, so it sets no activity for the baselines"
    );
    let efforts = equal_effort(runs, target)?;
    let ideal = REALISTIC
        .iter()
        .filter(|(real, ideal)| Some(*real) == *ideal)
        .map(|&(name, _)| {
            let run = runs.get(name)?;
            let mut s = run.scenario.clone();
            s.devices = DevicesSpec::default();
            let summary = run_variant(run, &s)?.map_err(anyhow::Error::msg)?;
            Ok((name, summary))
        })
        .collect::<Result<Vec<_>>>()?;
    let surfaces = surface_study(runs)?;
    Ok(Section {
        studies,
        efforts,
        ideal,
        surfaces,
    })
}

/// The activity the baselines are held to: the proposed design's in `realistic-proposed`.
fn effort_target(runs: &Runs) -> Result<f64> {
    Ok(activity(&runs.get("realistic-proposed")?.summary))
}

/// The equal-effort comparison as a Markdown table, the proposed design first.
fn effort_table(runs: &Runs, section: &Section) -> Result<String> {
    let proposed = &runs.get("realistic-proposed")?.summary;
    let mut rows = vec![format!(
        "| proposed (`realistic-proposed`) | as published | {} | {} |",
        activity_text(proposed),
        rms_text(proposed)
    )];
    for e in &section.efforts {
        rows.push(match (&e.scale, &e.summary) {
            (Some(k), Some(s)) => format!(
                "| {} (`{}`) | × {} | {} | {} |",
                e.label,
                e.scenario,
                plain(*k, 3),
                activity_text(s),
                rms_text(s)
            ),
            _ => format!(
                "| {} (`{}`) | none of the scales tried completes within the activity | — | — |",
                e.label, e.scenario
            ),
        });
    }
    Ok(rows.join("\n"))
}

/// How much of the activity cap each baseline's chosen scale uses: where it is well below the
/// cap, the cap did not decide the scale.
fn effort_binding(runs: &Runs, section: &Section) -> Result<String> {
    let target = effort_target(runs)?;
    let shares: Vec<String> = section
        .efforts
        .iter()
        .filter_map(|e| e.summary.as_ref().map(|s| (e.label, activity(s))))
        .map(|(label, a)| format!("{label} {} %", plain(100.0 * a / target, 1)))
        .collect();
    Ok(if shares.is_empty() {
        "No baseline completes within the cap at any scale tried.".to_owned()
    } else {
        format!(
            "The chosen scales use this share of the proposed design's activity: {}; where the share is well below 100 %, the cap did not bind and the scale is the baseline's best over the range tried.",
            shares.join(", ")
        )
    })
}

/// The report's values of this section.
#[derive(Debug, Default, serde::Serialize)]
pub struct Values {
    realistic_rows: String,
    sample_time_rows: String,
    sample_time_holding: String,
    study_h_min: String,
    study_h_max: String,
    plant_step: String,
    effort_rows: String,
    effort_scales: String,
    effort_binding: String,
    surface_rows: String,
    surface_holding: String,
    surface_scales: String,
}

/// The values for these runs and this study.
pub fn values(runs: &Runs, section: &Section) -> Result<Values> {
    let studies = &section.studies;
    let realistic_rows = REALISTIC
        .iter()
        .map(|&(real, ideal)| {
            let Some(ideal) = ideal else {
                return Ok(realistic_row(&runs.get(real)?.summary, None, real));
            };
            let ideal_summary = if real == ideal {
                section
                    .ideal
                    .iter()
                    .find(|(n, _)| *n == real)
                    .map(|(_, s)| s.clone())
                    .with_context(|| format!("no ideal run of `{real}`"))?
            } else {
                runs.get(ideal)?.summary.clone()
            };
            Ok(realistic_row(
                &runs.get(real)?.summary,
                Some(&ideal_summary),
                real,
            ))
        })
        .collect::<Result<Vec<_>>>()?
        .join("\n");
    let holding = studies
        .iter()
        .map(|s| match longest_holding(s, HOLDING_FACTOR) {
            Some(h) => format!("{} up to {} ms", s.label, ms(h)),
            None => format!("{} at no sample time from 1 ms on", s.label),
        })
        .collect::<Vec<_>>();
    Ok(Values {
        realistic_rows,
        sample_time_rows: study_table(studies),
        sample_time_holding: format!(
            "Longest sample time from 1 ms on at which each design completes the run with its worst RMS error within a factor {} of its own at 1 ms: {}.",
            plain(HOLDING_FACTOR, 0),
            holding.join("; ")
        ),
        study_h_min: ms(SAMPLE_TIMES_S[0]),
        study_h_max: ms(SAMPLE_TIMES_S[SAMPLE_TIMES_S.len() - 1]),
        plant_step: ms(PLANT_STEP_S),
        effort_rows: effort_table(runs, section)?,
        effort_binding: effort_binding(runs, section)?,
        effort_scales: effort_scales()
            .map(|k| plain(k, 3))
            .collect::<Vec<_>>()
            .join(", "),
        surface_rows: surface_table(&section.surfaces),
        surface_holding: surface_holding(&section.surfaces),
        surface_scales: surface_scales()
            .map(|k| plain(k, 3))
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// How much a design's worst RMS error may grow over its own at 1 ms and still count as
/// holding.
pub const HOLDING_FACTOR: f64 = 2.0;

/// The baselines tuned to the proposed design's control activity: realistic scenario, label.
pub const EQUAL_EFFORT: [(&str, &str); 2] = [
    ("realistic-smc-designed", "SMC, designed"),
    ("realistic-ndi", "NDI-PI"),
];

/// The bandwidth scales tried: 2^(i/2) for i from −4 to 8 (¼ to 16).
pub fn effort_scales() -> impl Iterator<Item = f64> {
    (-4..=8).map(|i| 2f64.powf(f64::from(i) / 2.0))
}

/// The control activity of a run: the largest `variation_rate_after_1s_nmps` over the three
/// moments, N·m/s (∞ for a run that did not complete).
pub fn activity(s: &Summary) -> f64 {
    if !s.completed {
        return f64::INFINITY;
    }
    s.moments
        .iter()
        .map(|m| {
            m.variation_rate_after_1s_nmps
                .value()
                .unwrap_or(f64::INFINITY)
        })
        .fold(0.0, f64::max)
}

/// `scenario` with both loops' bandwidths scaled by `k` (a baseline's one tuning knob).
pub fn with_bandwidths_scaled(scenario: &Scenario, k: f64) -> Result<Scenario> {
    use rlv_scenario::{ControllerSpec, Positive};
    let mut s = scenario.clone();
    let scale = |p: Positive| Positive::new(p.get() * k);
    match &mut s.controller {
        ControllerSpec::DesignedSmc { outer, inner } => {
            outer.bandwidth_radps = scale(outer.bandwidth_radps)?;
            inner.bandwidth_radps = scale(inner.bandwidth_radps)?;
        }
        ControllerSpec::Ndi { outer, inner, .. } => {
            outer.bandwidth_radps = scale(outer.bandwidth_radps)?;
            inner.bandwidth_radps = scale(inner.bandwidth_radps)?;
        }
        _ => anyhow::bail!("`{}` has no bandwidth to scale", s.name),
    }
    Ok(s)
}

/// A baseline at the proposed design's activity.
pub struct EqualEffort {
    /// Its label.
    pub label: &'static str,
    /// Its scenario.
    pub scenario: &'static str,
    /// The bandwidth scale chosen (`None`: no scale tried completes within the activity).
    pub scale: Option<f64>,
    /// The run at that scale.
    pub summary: Option<Summary>,
}

/// The tuning: for each baseline, of the bandwidth scales k of [`effort_scales`] (both loops
/// scaled), the one with the smallest worst RMS tracking error among the runs that complete
/// with an activity at most `target` (the best tracking at no more effort).
pub fn equal_effort(runs: &Runs, target: f64) -> Result<Vec<EqualEffort>> {
    EQUAL_EFFORT
        .iter()
        .map(|&(name, label)| {
            let run = runs.get(name)?;
            let mut best: Option<(f64, f64, Summary)> = None;
            for k in effort_scales() {
                let Ok(summary) = run_variant(run, &with_bandwidths_scaled(&run.scenario, k)?)?
                else {
                    continue;
                };
                let Some(err) = worst_rms_deg(&summary) else {
                    continue;
                };
                if activity(&summary) <= target && best.as_ref().is_none_or(|b| err < b.1) {
                    best = Some((k, err, summary));
                }
            }
            let scale = best.as_ref().map(|b| b.0);
            println!("  equal effort: {name} at bandwidth scale {scale:?}");
            Ok(EqualEffort {
                label,
                scenario: name,
                scale,
                summary: best.map(|b| b.2),
            })
        })
        .collect()
}

/// The figures of this section, by file stem (`docs/figures/<stem>.svg`).
pub const FIGURES: [&str; 2] = ["realistic-tracking", "sample-time-study"];

/// The realistic runs drawn in `realistic-tracking`: scenario, label, colour, dashed.
const TRACKED: [(&str, &str, &str, bool); 3] = [
    ("realistic-proposed", "proposed", "#1f77b4", false),
    ("realistic-smc-designed", "SMC, designed", "#ff7f0e", true),
    ("realistic-ndi", "NDI-PI", "#2ca02c", false),
];

/// Colours of the designs of the study, in [`STUDY_DESIGNS`] order.
const STUDY_COLORS: [&str; 4] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#7f7f7f"];

/// The figure `stem` of [`FIGURES`].
pub fn figure(stem: &str, runs: &Runs, section: &Section) -> Result<svg_figures::Figure> {
    use svg_figures::{Figure, Panel, Scale, Series, Trace};
    let deg = 180.0 / std::f64::consts::PI;
    match stem {
        "realistic-tracking" => {
            let first = runs.get(TRACKED[0].0)?;
            let panels = [
                ("alpha_error_rad", "α"),
                ("beta_error_rad", "β"),
                ("mu_error_rad", "μ"),
            ]
            .iter()
            .map(|&(ch, sym)| {
                let series = TRACKED
                    .iter()
                    .map(|&(name, label, color, dashed)| {
                        super::figures::peak_abs(
                            &runs.get(name)?.envelopes,
                            ch,
                            deg,
                            label,
                            color,
                            dashed,
                        )
                    })
                    .collect::<Result<Vec<_>>>()?;
                Ok(Panel {
                    scale: Scale::Log,
                    ..Panel::new(format!("|{sym} error| (deg)"), series)
                })
            })
            .collect::<Result<Vec<_>>>()?;
            Ok(Figure {
                title: "Tracking errors with sensors, actuators and delays".into(),
                subtitle: Some(format!(
                    "scenarios/realistic/: peak |error| per column, {}",
                    super::figures::sampling(first)
                )),
                xlabel: "t (s)".into(),
                x_range: (0.0, first.built.timing.duration),
                columns: 1,
                panels,
            })
        }
        "sample-time-study" => {
            let x: Vec<f64> = SAMPLE_TIMES_S.iter().map(|h| (h / 1e-3).log10()).collect();
            let series = section
                .studies
                .iter()
                .zip(STUDY_COLORS)
                .map(|(s, color)| Series {
                    label: s.label.into(),
                    color,
                    dashed: false,
                    trace: Trace::Line {
                        x: x.clone(),
                        y: s.points
                            .iter()
                            .map(|p| {
                                p.outcome
                                    .as_ref()
                                    .ok()
                                    .and_then(worst_rms_deg)
                                    .unwrap_or(f64::NAN)
                            })
                            .collect(),
                    },
                })
                .collect();
            Ok(Figure {
                title: "Sample-time study: worst RMS tracking error against the sample time".into(),
                subtitle: Some(format!(
                    "ideal loop; h from {} to {} ms; a line ends where the run leaves the domain or the design has no gains",
                    ms(SAMPLE_TIMES_S[0]),
                    ms(SAMPLE_TIMES_S[SAMPLE_TIMES_S.len() - 1])
                )),
                xlabel: "log₁₀(h / 1 ms)".into(),
                x_range: (x[0], x[x.len() - 1]),
                columns: 1,
                panels: vec![Panel {
                    scale: Scale::Log,
                    ..Panel::new("worst RMS error over α, β, μ (deg)", series)
                }],
            })
        }
        other => anyhow::bail!("no figure `{other}`; the figures are {FIGURES:?}"),
    }
}

/// Writes the figures of [`FIGURES`] to `docs/figures/`.
pub fn write_figures(root: &std::path::Path, runs: &Runs, section: &Section) -> Result<()> {
    let dir = root.join("docs/figures");
    std::fs::create_dir_all(&dir)?;
    for stem in FIGURES {
        let svg = svg_figures::render(&figure(stem, runs, section)?);
        std::fs::write(dir.join(format!("{stem}.svg")), svg)?;
    }
    Ok(())
}
