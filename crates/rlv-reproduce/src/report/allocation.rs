//! The allocation-model study in the report: each scenario of the study under both moment
//! models, and the paper's claims under each.

use rlv_aero::allocation::AllocationModel;
use rlv_sim::summary::Summary;
use serde::Serialize;

use super::format::{and_list, completion, joined, verdict_text};
use crate::allocation::{AllocationStudy, CASES};
use crate::cases::{Case, Runs};
use crate::claims::{self, Claim};
use crate::error::ReproduceError;

#[derive(Debug, Default, Serialize)]
pub(super) struct AllocationValues {
    allocation_rows: String,
    allocation_claims: String,
    allocation_dependent: String,
    allocation_alpha_residual: String,
    allocation_saturation: String,
    allocation_surfaces: String,
}

/// The model's name as a scenario spells it.
fn label(m: AllocationModel) -> String {
    format!("`{m:?}`")
}

/// The summary of `case` under `model`: the committed run's, or the study's.
fn summary_of<'a>(
    runs: &'a Runs,
    study: &'a AllocationStudy,
    case: Case,
    model: AllocationModel,
) -> Result<&'a Summary, ReproduceError> {
    let row = study.of(case).ok_or(ReproduceError::MissingBlock {
        file: runs[case].file.clone(),
        needs: "a run of the allocation-model study",
    })?;
    Ok(if row.own == model {
        &runs[case].summary
    } else {
        &row.summary
    })
}

/// A channel's symbol (α, β, μ) from its name in the summary.
fn symbol(name: &str) -> &str {
    match name {
        "alpha" => "α",
        "beta" => "β",
        "mu" => "μ",
        other => other,
    }
}

/// One table row: a scenario under one model.
fn row(name: &str, model: AllocationModel, m: &Summary) -> String {
    let flap = m.deflections.iter().find(|d| d.name == "delta_f");
    format!(
        "| `{name}` | {} | {} | {} | {} | {} | {} | {} |",
        label(model),
        completion(m),
        joined(&m.channels, |c| format!("{:.4}", c.rms_error_deg)),
        joined(&m.channels, |c| format!("{:.1e}", c.residual_amplitude_deg)),
        flap.map_or("—".into(), |d| {
            format!("{:.3}", d.rms_rate_last_5s_radps.map(f64::to_degrees))
        }),
        joined(&m.moments, |x| format!(
            "{:.2e}",
            x.variation_rate_after_1s_nmps
        )),
        joined(&m.elastic, |e| {
            format!("{:.4} → {:.4}", e.peak_first_5s, e.peak_last_5s)
        }),
    )
}

/// The claims under each model, paired in [`claims::evaluate`] order.
fn claims_under(runs: &Runs, study: &AllocationStudy) -> Result<[Vec<Claim>; 2], ReproduceError> {
    let mut out = [Vec::new(), Vec::new()];
    for (claims, model) in out.iter_mut().zip(MODELS) {
        *claims = claims::evaluate(
            summary_of(runs, study, Case::Paper, model)?,
            summary_of(runs, study, Case::PaperSmc, model)?,
        );
    }
    Ok(out)
}

/// Both models, in table order.
const MODELS: [AllocationModel; 2] = [AllocationModel::Full, AllocationModel::OddRollYaw];

/// The study's values.
pub(super) fn allocation_values(
    runs: &Runs,
    study: &AllocationStudy,
) -> Result<AllocationValues, ReproduceError> {
    let mut rows = Vec::new();
    for case in CASES {
        for model in MODELS {
            let m = summary_of(runs, study, case, model)?;
            rows.push(row(&runs[case].scenario.name, model, m));
        }
    }
    let [full, odd] = claims_under(runs, study)?;
    let mut claim_rows = Vec::new();
    let mut moved = Vec::new();
    for (f, o) in full.iter().zip(&odd) {
        claim_rows.push(format!(
            "| {} | {} | {} | {} |",
            f.figures,
            f.claim,
            verdict_text(f.verdict),
            verdict_text(o.verdict)
        ));
        if f.verdict != o.verdict {
            moved.push(format!(
                "{} ({} with {}, {} with {})",
                f.figures,
                verdict_text(f.verdict),
                label(AllocationModel::Full),
                verdict_text(o.verdict),
                label(AllocationModel::OddRollYaw)
            ));
        }
    }
    let dependent = if moved.is_empty() {
        "No verdict depends on the allocation model.".to_owned()
    } else {
        format!(
            "The verdicts that depend on the allocation model: {}.",
            and_list(&moved)
        )
    };
    let alpha = |model| -> Result<String, ReproduceError> {
        let m = summary_of(runs, study, Case::Paper, model)?;
        Ok(m.channels.first().map_or("—".into(), |c| {
            format!("{:.1e}°", c.residual_amplitude_deg)
        }))
    };
    let ratio = {
        let a = |model| {
            summary_of(runs, study, Case::Paper, model)
                .ok()
                .and_then(|m| m.channels.first())
                .and_then(|c| c.residual_amplitude_deg.value())
        };
        match (a(AllocationModel::Full), a(AllocationModel::OddRollYaw)) {
            (Some(f), Some(o)) if o > 0.0 && f >= o => {
                format!("lower with `OddRollYaw` by a factor {:.0}", f / o)
            }
            (Some(f), Some(o)) if f > 0.0 => {
                format!("higher with `OddRollYaw` by a factor {:.0}", o / f)
            }
            _ => "a ratio that cannot be computed (a residual is missing or zero)".into(),
        }
    };
    let paper = summary_of(runs, study, Case::Paper, AllocationModel::Full)?;
    let share = |k: usize| {
        paper.saturation.fraction[k]
            .value()
            .map_or("—".to_owned(), |f| format!("{:.0} %", 100.0 * f))
    };
    let saturation = format!(
        "in `paper.ron` the aileron is at its limit in {} of the samples and the rudder in {}",
        share(0),
        share(2)
    );
    let mut held = false;
    let surfaces: Vec<String> = MODELS
        .iter()
        .map(|&model| -> Result<String, ReproduceError> {
            let m = summary_of(runs, study, Case::PaperSurfaces, model)?;
            let worst = m
                .channels
                .iter()
                .filter_map(|c| c.rms_error_deg.value().map(|e| (e, symbol(&c.name))))
                .fold(None, |w: Option<(f64, &str)>, x| match w {
                    Some(w) if w.0 >= x.0 => Some(w),
                    _ => Some(x),
                });
            let settled = m.channels.iter().all(|c| c.settle_time_s.value().is_some());
            held |= m.completed && settled;
            Ok(match (m.completed, settled, worst) {
                (false, ..) => format!(
                    "with {} the run stops at {:.3} s",
                    label(model),
                    m.simulated_time_s
                ),
                (true, true, _) => format!("with {} it holds the case", label(model)),
                (true, false, Some((e, name))) => format!(
                    "with {} it completes without tracking (RMS error {e:.1}° on {name})",
                    label(model)
                ),
                (true, false, None) => format!("with {} it completes unsettled", label(model)),
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(AllocationValues {
        allocation_rows: rows.join("\n"),
        allocation_claims: claim_rows.join("\n"),
        allocation_dependent: dependent,
        allocation_saturation: saturation,
        allocation_surfaces: format!(
            "{}: neither model makes the design hold it",
            and_list(&surfaces)
        ),
        allocation_alpha_residual: format!(
            "{} with {} and {} with {} ({ratio})",
            alpha(AllocationModel::Full)?,
            label(AllocationModel::Full),
            alpha(AllocationModel::OddRollYaw)?,
            label(AllocationModel::OddRollYaw),
        ),
    })
}
