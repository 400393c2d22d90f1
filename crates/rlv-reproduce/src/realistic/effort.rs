//! The baselines at no more effort: each baseline of [`EQUAL_EFFORT`] tuned to the control
//! activity of the proposed design in `realistic-proposed`.

use rlv_scenario::{ControllerSpec, Positive};
use rlv_sim::summary::Summary;
use rlv_sim::Scenario;

use super::{activity, activity_text, rms_text, run_variant, worst_rms_deg, Section};
use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::progress::Progress;
use crate::report::plain;
use crate::runs::Run;

/// The baselines tuned to the proposed design's control activity: realistic scenario, label.
pub const EQUAL_EFFORT: [(Case, &str); 2] = [
    (Case::RealisticSmcDesigned, "SMC, designed"),
    (Case::RealisticNdi, "NDI-PI"),
];

/// The run whose activity the baselines are held to.
pub const TARGET: Case = Case::RealisticProposed;

/// The bandwidth scales tried: 2^(i/2) for i from −4 to 8 (¼ to 16).
pub fn effort_scales() -> impl Iterator<Item = f64> {
    (-4..=8).map(|i| 2f64.powf(f64::from(i) / 2.0))
}

/// `run`'s scenario with both loops' bandwidths scaled by `k` (a baseline's one tuning knob).
pub fn with_bandwidths_scaled(run: &Run, k: f64) -> Result<Scenario, ReproduceError> {
    let mut s = run.scenario.clone();
    let scale = |bandwidth: f64| {
        Positive::new(bandwidth * k)
            .map(Positive::get)
            .map_err(|source| ReproduceError::Value {
                file: run.file.clone(),
                study: "bandwidth scaling",
                field: "controller.*.bandwidth_radps",
                source,
            })
    };
    match &mut s.controller {
        ControllerSpec::DesignedSmc { outer, inner } => {
            outer.bandwidth_radps = scale(outer.bandwidth_radps)?;
            inner.bandwidth_radps = scale(inner.bandwidth_radps)?;
        }
        ControllerSpec::Ndi { outer, inner, .. } => {
            outer.bandwidth_radps = scale(outer.bandwidth_radps)?;
            inner.bandwidth_radps = scale(inner.bandwidth_radps)?;
        }
        _ => {
            return Err(ReproduceError::MissingBlock {
                file: run.file.clone(),
                needs: "bandwidth to scale (a designed SMC or an NDI-PI controller)",
            })
        }
    }
    Ok(s)
}

/// A baseline at the proposed design's activity.
pub struct EqualEffort {
    /// Its label.
    pub label: &'static str,
    /// Its scenario.
    pub scenario: Case,
    /// The bandwidth scale chosen (`None`: no scale tried completes within the activity).
    pub scale: Option<f64>,
    /// The run at that scale.
    pub summary: Option<Summary>,
}

/// The activity the baselines are held to: the proposed design's in [`TARGET`].
pub fn target(runs: &Runs) -> f64 {
    activity(&runs[TARGET].summary)
}

/// The tuning: for each baseline, of the bandwidth scales k of [`effort_scales`] (both loops
/// scaled), the one with the smallest worst RMS tracking error among the runs that complete
/// with an activity at most `target` (the best tracking at no more effort).
pub fn equal_effort(
    runs: &Runs,
    target: f64,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<EqualEffort>, ReproduceError> {
    EQUAL_EFFORT
        .iter()
        .map(|&(case, label)| {
            let best = best_scale(&runs[case], target)?;
            let scale = best.as_ref().map(|b| b.0);
            progress(Progress::EqualEffort {
                scenario: case,
                scale,
            });
            Ok(EqualEffort {
                label,
                scenario: case,
                scale,
                summary: best.map(|b| b.1),
            })
        })
        .collect()
}

/// The scale of [`effort_scales`] with the smallest worst RMS error among the completed runs
/// of `run`'s scenario with an activity at most `target`, and its run.
fn best_scale(run: &Run, target: f64) -> Result<Option<(f64, Summary)>, ReproduceError> {
    let mut best: Option<(f64, f64, Summary)> = None;
    for k in effort_scales() {
        let Some(summary) = run_variant(run, &with_bandwidths_scaled(run, k)?).into_summary()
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
    Ok(best.map(|(k, _, s)| (k, s)))
}

/// The equal-effort comparison as a Markdown table, the proposed design first.
pub fn table(runs: &Runs, section: &Section) -> String {
    let proposed = &runs[TARGET].summary;
    let mut rows = vec![format!(
        "| proposed (`{}`) | as published | {} | {} |",
        TARGET.name(),
        activity_text(proposed),
        rms_text(proposed)
    )];
    for e in &section.efforts {
        let name = e.scenario.name();
        rows.push(match (&e.scale, &e.summary) {
            (Some(k), Some(s)) => format!(
                "| {} (`{name}`) | × {} | {} | {} |",
                e.label,
                plain(*k, 3),
                activity_text(s),
                rms_text(s)
            ),
            _ => format!(
                "| {} (`{name}`) | none of the scales tried completes within the activity | — | — |",
                e.label
            ),
        });
    }
    rows.join("\n")
}

/// How much of the activity cap each baseline's chosen scale uses: where it is well below the
/// cap, the cap did not decide the scale.
pub fn binding(runs: &Runs, section: &Section) -> String {
    let target = target(runs);
    let shares: Vec<String> = section
        .efforts
        .iter()
        .filter_map(|e| e.summary.as_ref().map(|s| (e.label, activity(s))))
        .map(|(label, a)| format!("{label} {} %", plain(100.0 * a / target, 1)))
        .collect();
    if shares.is_empty() {
        "No baseline completes within the cap at any scale tried.".to_owned()
    } else {
        format!(
            "The chosen scales use this share of the proposed design's activity: {}; where the share is well below 100 %, the cap did not bind and the scale is the baseline's best over the range tried.",
            shares.join(", ")
        )
    }
}
