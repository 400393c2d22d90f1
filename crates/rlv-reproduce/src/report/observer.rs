//! The attitude-loop estimate d̂_Ω: every scenario that differs from `paper.ron` only in its
//! attitude observer, and what the evidence says about the residual and the choice.

use rlv_scenario::ObserverSpec;
use serde::Serialize;
use sm_observers::Discretization;

use super::ablation::discretization_label;
use super::format::{and_list, joined, largest, ms, pct, percent_of, plain, sci};
use crate::ablation;
use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::runs::Run;

/// "Same tracking": every channel's RMS error within this fraction of `paper.ron`'s.
const SAME_TRACKING: f64 = 0.1;

/// "Much better estimate": the relative d̂_Ω error below this fraction of `paper.ron`'s.
const MUCH_BETTER: f64 = 0.5;

#[derive(Debug, Default, Serialize)]
pub(super) struct ObserverStudy {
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
    runs.iter()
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

/// The attitude observer's switching term in words.
fn switching_label(a: &rlv_scenario::FtsmdoLoopSpec) -> String {
    let base = discretization_label(a.discretization).to_owned();
    match a.smoothing_tau_s {
        Some(tau) => format!("{base}, smoothed τ = {} ms", ms(tau)),
        None => base,
    }
}

/// One variant's row of the d̂_Ω table.
fn observer_variant_row(r: &Run) -> String {
    let m = &r.summary;
    let e = &m.d_omega_estimate;
    let a = attitude_spec(r);
    format!(
        "| `{}` | {} | {} | {} % | {} % | {} / {} | {} | {} |",
        r.scenario.name,
        a.map_or("—".into(), switching_label),
        a.map_or("—".into(), |a| plain(a.alpha, 4)),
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
        .filter(|(_, a)| (a.alpha == 0.0) == alpha_zero)
        .map(|(r, a)| {
            format!(
                "α_Ω = {} (`{}`): {} %",
                plain(a.alpha, 4),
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
                    && a.alpha > 0.0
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

/// The values of the d̂_Ω study.
pub(super) fn observer_study(runs: &Runs) -> Result<ObserverStudy, ReproduceError> {
    let paper = &runs[Case::Paper];
    let variants = observer_variants(runs, paper);
    if variants.len() <= 1 {
        return Err(ReproduceError::NoObserverVariants {
            file: paper.file.clone(),
        });
    }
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
