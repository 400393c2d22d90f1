//! The gain conditions of the published gains: Theorems 2 and 4 audited, and the runs of
//! gains that meet them.

use rlv_scenario::ControllerSpec;
use serde::Serialize;
use st_control::{audit_theorem2, LoopKind, ReachingGains};

use super::format::{and_list, by_value, largest, ms, plain};
use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::runs::Run;

#[derive(Debug, Default, Serialize)]
pub(super) struct Gains {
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
fn reaching(r: &Run) -> Result<(ReachingGains, ReachingGains), ReproduceError> {
    match &r.scenario.controller {
        ControllerSpec::SuperTwisting {
            outer_reaching,
            inner_reaching,
            ..
        } => Ok((*outer_reaching, *inner_reaching)),
        _ => Err(ReproduceError::MissingBlock {
            file: r.file.clone(),
            needs: "super-twisting controller; the audit of Theorems 2 and 4 needs one",
        }),
    }
}

/// Whether conditions (40) and (63) hold with the scenario's bounds.
fn meets_theorems_2_and_4(r: &Run) -> Result<bool, ReproduceError> {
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

/// λ₃ of the outer and inner loops of a super-twisting scenario, or "—".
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

/// Whether a run completes, or when it stops, in words.
fn run_outcome(r: &Run) -> String {
    if r.summary.completed {
        format!("`{}` completes", r.scenario.name)
    } else {
        format!(
            "`{}` stops at t = {} s",
            r.scenario.name,
            plain(r.summary.simulated_time_s, 3)
        )
    }
}

/// The audit of the published gains and the runs of the gains that meet the conditions.
pub(super) fn gains(runs: &Runs) -> Result<Gains, ReproduceError> {
    let paper = &runs[Case::Paper];
    let theorem = [
        &runs[Case::TheoremGainsExplicit],
        &runs[Case::TheoremGainsImplicit],
    ];
    let outcomes: Vec<String> = theorem.iter().map(|r| run_outcome(r)).collect();
    let meets = theorem
        .iter()
        .map(|r| meets_theorems_2_and_4(r))
        .collect::<Result<Vec<_>, _>>()?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_in_words() {
        assert_eq!(status(&[true, true]), "meet");
        assert_eq!(status(&[true, false]), "do not all meet");
        assert_eq!(status(&[false]), "do not meet");
    }
}
