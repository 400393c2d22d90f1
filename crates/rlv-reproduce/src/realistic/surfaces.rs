//! The surface-mode study: each design of [`SURFACE_DESIGNS`] with its one speed knob scaled
//! by each of [`surface_scales`].

use rlv_scenario::{ControllerSpec, Positive};
use rlv_sim::Scenario;

use super::effort::with_bandwidths_scaled;
use super::{holds, outcome_words, sweep, Outcome, Study};
use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::progress::{Progress, StudyKind};
use crate::report::plain;
use crate::runs::Run;

/// The surface-mode scenarios, one per design: label and scenario. Each is run again with its
/// one speed knob ([`with_speed_scaled`]) scaled by each of [`surface_scales`].
pub const SURFACE_DESIGNS: [(&str, Case); 3] = [
    ("proposed", Case::RealisticSurfaces),
    ("SMC, designed", Case::RealisticSurfacesSmcDesigned),
    ("NDI-PI", Case::RealisticSurfacesNdi),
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
    pub outcome: Outcome,
}

/// `run`'s scenario with its design's one speed knob scaled by `k`: both loops' bandwidths of
/// a baseline ([`with_bandwidths_scaled`]), or the reaching-law gains λ₁…λ₄ of both loops of
/// the proposed design ((38) and (61)).
pub fn with_speed_scaled(run: &Run, k: f64) -> Result<Scenario, ReproduceError> {
    let mut s = run.scenario.clone();
    let ControllerSpec::SuperTwisting {
        outer_reaching,
        inner_reaching,
        ..
    } = &mut s.controller
    else {
        return with_bandwidths_scaled(run, k);
    };
    let refused = |source| ReproduceError::Value {
        file: run.file.clone(),
        study: "surface-mode study",
        field: "controller.SuperTwisting.*_reaching.lambda1…4",
        source,
    };
    for r in [outer_reaching, inner_reaching] {
        for g in [
            &mut r.lambda1,
            &mut r.lambda2,
            &mut r.lambda3,
            &mut r.lambda4,
        ] {
            *g = Positive::new(*g * k).map_err(refused)?.get();
        }
    }
    Ok(s)
}

/// The surface-mode study: each of [`SURFACE_DESIGNS`] at each of [`surface_scales`].
pub fn study(
    runs: &Runs,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<Study<ScaledPoint>>, ReproduceError> {
    sweep(
        runs,
        &SURFACE_DESIGNS,
        || surface_scales().collect(),
        with_speed_scaled,
        |k, outcome| ScaledPoint { k, outcome },
        StudyKind::SurfaceMode,
        progress,
    )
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
pub fn table(study: &[Study<ScaledPoint>]) -> String {
    let mut out = String::from("| scale k |");
    for s in study {
        out.push_str(&format!(" {} (`{}`) |", s.label, s.scenario.name()));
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
pub fn holding(study: &[Study<ScaledPoint>]) -> String {
    let per: Vec<String> = study
        .iter()
        .map(|Study { label, points, .. }| {
            let held: Vec<String> = points
                .iter()
                .filter(|p| p.outcome.summary().is_some_and(holds))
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
