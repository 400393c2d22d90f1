//! The verdicts on the paper's claims, and the notes on them.

use rlv_sim::summary::Summary;
use serde::Serialize;

use super::format::{and_list, largest, ms, percent_of, plain, secs, verdict_text};
use crate::cases::{Case, Runs};
use crate::claims::{self, Verdict};
use crate::error::ReproduceError;
use crate::realistic::Section;
use crate::runs::{Run, FULL_RATE_S};

/// The grid step on which the peak of the paper's d_w is taken, s.
const DISTURBANCE_GRID_S: f64 = 0.01;

/// The baseline designed by its own rule that Fig. 2's claim is also checked against.
const DESIGNED_SMC: Case = Case::RealisticSmcDesigned;

#[derive(Debug, Default, Serialize)]
pub(super) struct Verdicts {
    claim_rows: String,
    literal_sample_time: String,
    literal_duration: String,
    literal_outcome: String,
    literal_verdict: String,
}

/// The claims' table and the verdict on the literal design.
pub(super) fn verdicts(runs: &Runs, realistic: &Section) -> Result<Verdicts, ReproduceError> {
    let literal = &runs[Case::PaperLiteral];
    Ok(Verdicts {
        claim_rows: claim_rows(runs, realistic)?,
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

/// One row per claim, with Fig. 2's claim also against the SMC designed by its own reaching
/// condition, in the paper's loop.
fn claim_rows(runs: &Runs, realistic: &Section) -> Result<String, ReproduceError> {
    let (paper, smc) = (&runs[Case::Paper], &runs[Case::PaperSmc]);
    let designed = realistic.ideal_of(DESIGNED_SMC)?;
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
    Ok(rows.join("\n"))
}

#[derive(Debug, Default, Serialize)]
pub(super) struct Notes {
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

/// The notes on the verdicts: the estimates, the moments, the elastic modes, surface mode.
pub(super) fn notes(runs: &Runs) -> Result<Notes, ReproduceError> {
    let paper = &runs[Case::Paper];
    let m = &paper.summary;
    let plant = &paper.built.plant;
    let dynamics = |what| move |source| ReproduceError::Dynamics { what, source };
    let authority = plant.roll_authority(&paper.built.x0).map_err(dynamics(
        "the roll authority at the initial condition of `paper.ron`",
    ))?;
    let dw_start = plant
        .paper_roll_disturbance(0.0)
        .map_err(dynamics("the roll part of the paper's d_w at t = 0"))?;
    let dw_peak = plant
        .paper_roll_disturbance_peak(paper.built.timing.duration, DISTURBANCE_GRID_S)
        .map_err(dynamics("the peak roll part of the paper's d_w"))?;
    let surfaces = [&runs[Case::PaperSurfaces], &runs[Case::SmallBeta0Surfaces]];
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
            .collect::<Result<Vec<_>, _>>()?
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
fn surface_outcome(r: &Run) -> Result<String, ReproduceError> {
    Ok(format!(
        "`{}` {} and {}",
        r.scenario.name,
        saturation_onset(r)?,
        control_outcome(r)
    ))
}

/// When a surface first reaches its limit, with the share of samples at a limit.
fn saturation_onset(r: &Run) -> Result<String, ReproduceError> {
    let c = &r.full_rate;
    let t = c.col(column!("t_s"));
    let flags = [
        c.col(column!("sat_a")),
        c.col(column!("sat_f")),
        c.col(column!("sat_t")),
    ];
    let first = (0..t.len()).find(|&k| flags.iter().any(|f| f[k] != 0.0));
    let share = format!(
        "a surface at its limit in {:.0} % of the samples",
        r.summary.saturation.fraction_any.map(|f| 100.0 * f)
    );
    Ok(match first {
        Some(0) => format!("saturates from the first sample ({share})"),
        Some(k) => format!("saturates from t = {} s ({share})", plain(t[k], 3)),
        None if t.is_empty() => {
            return Err(ReproduceError::ShortLog {
                file: r.file.clone(),
                samples: 0,
                needed: 1,
                needs: "the onset of saturation",
            })
        }
        None => format!(
            "does not saturate in its first {} ({share})",
            secs(FULL_RATE_S)
        ),
    })
}

/// Whether the run holds the attitude, or when and how it loses it.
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparisons_in_words() {
        assert_eq!(compared(1.0, 2.0), "below");
        assert_eq!(compared(2.0, 1.0), "above");
        assert_eq!(compared(1.0, 1.0), "equal to");
    }
}
