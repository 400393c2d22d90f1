//! The paper's claims about Figs. 1–8 (Section 4.2), checked against measured summaries.
//!
//! Each claim is stated in the paper's words, with the criterion used to decide it, what was
//! measured, and a verdict. Criteria are stated here so that a reader can disagree with them.

use serde::Serialize;

use rlv_sim::metrics::BALL_FRACTION;
use rlv_sim::summary::{ConvergenceMetrics, Metric, Summary};

/// Whether a claim holds on the measured run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// The criterion is met.
    Holds,
    /// Met on some channels or parts only.
    Partly,
    /// Not met.
    DoesNotHold,
}

/// One claim with its evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Which figures.
    pub figures: &'static str,
    /// The paper's claim.
    pub claim: &'static str,
    /// The criterion applied.
    pub criterion: String,
    /// What was measured.
    pub measured: String,
    /// The verdict.
    pub verdict: Verdict,
}

/// Whether `a` is available and more than twice `b` (also available).
fn exceeds_twice(a: &Metric, b: &Metric) -> bool {
    matches!((a.value(), b.value()), (Some(a), Some(b)) if a > 2.0 * b)
}

fn verdict(n_ok: usize, n: usize) -> Verdict {
    match n_ok {
        k if k == n => Verdict::Holds,
        0 => Verdict::DoesNotHold,
        _ => Verdict::Partly,
    }
}

/// Settling deadline for "converge quickly within finite time", s.
pub const SETTLE_DEADLINE_S: f64 = 5.0;

/// Fig. 2's claim against one baseline: the proposed design's RMS tracking error (after
/// settling, or over the last quarter) is lower than `baseline`'s on every channel. `name`
/// labels the baseline's numbers ("SMC"), `whose` names it in the criterion ("the SMC's").
pub fn more_accurate_than(paper: &Summary, baseline: &Summary, name: &str, whose: &str) -> Claim {
    let better = paper
        .channels
        .iter()
        .zip(&baseline.channels)
        .filter(|(p, s)| p.rms_error_deg < s.rms_error_deg)
        .count();
    Claim {
        figures: "Fig. 2",
        claim: "The proposed design tracks with higher accuracy than the traditional SMC.",
        criterion: format!(
            "RMS tracking error after settling (or over the last quarter) lower than {whose} on every channel"
        ),
        measured: paper
            .channels
            .iter()
            .zip(&baseline.channels)
            .map(|(p, s)| {
                format!(
                    "{}: {:.4}° vs {name} {:.4}°",
                    p.name, p.rms_error_deg, s.rms_error_deg
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        verdict: verdict(better, 3),
    }
}

/// Checks the claims on the proposed design (`paper`) and the conventional SMC (`smc`).
pub fn evaluate(paper: &Summary, smc: &Summary) -> Vec<Claim> {
    let mut out = Vec::new();
    let settled: Vec<_> = paper
        .channels
        .iter()
        .map(|c| c.settle_time_s.value())
        .collect();
    let ok = settled
        .iter()
        .filter(|s| matches!(s, Some(t) if *t <= SETTLE_DEADLINE_S))
        .count();
    out.push(Claim {
        figures: "Fig. 1",
        claim: "The attitude angles converge to their commands quickly, within finite time, despite the uncertainties and disturbances.",
        criterion: format!(
            "every channel enters the ±{}° band within {SETTLE_DEADLINE_S} s and stays in it to the end",
            paper.settle_band_deg
        ),
        measured: paper
            .channels
            .iter()
            .map(|c| format!("{} settles at {}", c.name, c.settle_time_s.value().map_or("never".into(), |t| format!("{t:.3} s"))))
            .collect::<Vec<_>>()
            .join("; "),
        verdict: if paper.completed { verdict(ok, 3) } else { Verdict::DoesNotHold },
    });
    out.push(more_accurate_than(paper, smc, "SMC", "the SMC's"));
    let calm_moments = (0..3)
        .filter(|&i| {
            exceeds_twice(
                &paper.moments[i].peak_first_2s_nm,
                &paper.moments[i].peak_after_5s_nm,
            )
        })
        .count();
    let calm_rates = (0..3)
        .filter(|&i| {
            exceeds_twice(
                &paper.rate_peak_first_2s_radps[i],
                &paper.rate_peak_after_5s_radps[i],
            )
        })
        .count();
    let moments = ["L", "M", "N"].iter().zip(&paper.moments).map(|(n, m)| {
        format!(
            "{n}: {:.3e} N·m in 0–2 s vs {:.3e} N·m after 5 s",
            m.peak_first_2s_nm, m.peak_after_5s_nm
        )
    });
    let rates = ["p", "q", "r"].iter().enumerate().map(|(i, n)| {
        format!(
            "{n}: {:.3} °/s in 0–2 s vs {:.3} °/s after 5 s",
            paper.rate_peak_first_2s_radps[i].map(f64::to_degrees),
            paper.rate_peak_after_5s_radps[i].map(f64::to_degrees)
        )
    });
    out.push(Claim {
        figures: "Figs. 3, 6",
        claim: "Angular rates and control moments vary dramatically at the beginning, then stay within an appropriate range.",
        criterion: "for each rate and each moment, the peak over the first 2 s exceeds twice the peak after 5 s".into(),
        measured: rates.chain(moments).collect::<Vec<_>>().join("; "),
        verdict: verdict(calm_moments + calm_rates, 6),
    });
    let est_ok = [&paper.d_omega_estimate, &paper.d_w_estimate]
        .iter()
        .filter(|e| e.relative.value().is_some_and(|r| r < 0.1))
        .count();
    out.push(Claim {
        figures: "Figs. 4, 5",
        claim: "The estimates of the uncertainty d_Ω and the disturbance d_w are effective.",
        criterion: "RMS estimate error below 10 % of the RMS of the true lumped disturbance the plant experienced, from 1 s on, at the full sample rate".into(),
        measured: format!(
            "d_Ω: {:.3e} rad/s error vs {:.3e} rad/s truth ({:.1} %); d_w: {:.3e} rad/s² vs {:.3e} rad/s² ({:.3} %)",
            paper.d_omega_estimate.rms_error,
            paper.d_omega_estimate.rms_truth,
            paper.d_omega_estimate.relative.map(|r| 100.0 * r),
            paper.d_w_estimate.rms_error,
            paper.d_w_estimate.rms_truth,
            paper.d_w_estimate.relative.map(|r| 100.0 * r)
        ),
        verdict: verdict(est_ok, 2),
    });
    out.push(observer_convergence(paper));
    let decayed = paper
        .elastic
        .iter()
        .filter(|e| exceeds_twice(&e.peak_first_5s, &e.peak_last_5s))
        .count();
    out.push(Claim {
        figures: "Fig. 7",
        claim: "The elastic coordinates are large at the beginning and then decrease evidently.",
        criterion: "for each mode, the peak magnitude of η over the last 5 s is below half that over the first 5 s".into(),
        measured: paper
            .elastic
            .iter()
            .enumerate()
            .map(|(i, e)| format!("η{}: {:.4} first 5 s, {:.4} last 5 s", i + 1, e.peak_first_5s, e.peak_last_5s))
            .collect::<Vec<_>>()
            .join("; "),
        verdict: verdict(decayed, 3),
    });
    out.push(elastic_rates(paper));
    out.push(deflection_activity(paper));
    out
}

/// "1.234 s", or why there is none.
fn seconds(m: &Metric) -> String {
    match m.value() {
        Some(t) => format!("{t:.3} s"),
        None => format!("never ({})", m.reason().unwrap_or_default()),
    }
}

/// Whether a loop's error entered its ball, to stay, by Theorem 1's bound.
fn converged_by_bound(c: &ConvergenceMetrics) -> bool {
    matches!((c.entry_time_s.value(), c.bound_s.value()), (Some(t), Some(b)) if t <= b)
}

/// Theorem 1: each observer's error enters its ball, and stays, within the bound.
fn observer_convergence(paper: &Summary) -> Claim {
    let loops = ["d_Ω", "d_w"];
    let measured = loops
        .iter()
        .zip(&paper.observer_convergence)
        .map(|(name, c)| {
            format!(
                "{name}: ball {:.2e}, entered for good: {}, bound {}; α = {} vs peak ‖{name}‖ = {:.2e}",
                c.ball_radius,
                seconds(&c.entry_time_s),
                seconds(&c.bound_s),
                c.alpha,
                c.peak_truth
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    let ok = paper
        .observer_convergence
        .iter()
        .filter(|c| converged_by_bound(c))
        .count();
    Claim {
        figures: "Theorem 1",
        claim: "The estimates d̂_Ω and d̂_w converge to the real uncertainty d_Ω and disturbance d_w within finite time.",
        criterion: format!(
            "each loop's error ‖d̂ − d‖ enters its ball and stays in it to the end of the run no later than the bound of the proof of Theorem 1, t_f ≤ V^((1−q/p)/2) / (2^((q/p+1)/2) k₂ (1−q/p)/2); the ball is the smallest radius d̄·2^(−j/2) (d̄ the scenario's bound on ‖d‖) at or above {:.0} % of the RMS truth; the paper gives no initial observer error, so V = ½‖h·d(0)‖², the error after the first sample (with Z(0) = x(0), A(0) = 0 and the bound would be 0 s)",
            100.0 * BALL_FRACTION
        ),
        measured,
        verdict: if paper.completed && paper.observer_convergence.len() == 2 {
            verdict(ok, 2)
        } else {
            Verdict::DoesNotHold
        },
    }
}

/// Fig. 8: the peak |η̇| decreases as Fig. 7's η does.
fn elastic_rates(paper: &Summary) -> Claim {
    let decayed = paper
        .elastic
        .iter()
        .filter(|e| exceeds_twice(&e.rate_peak_first_5s, &e.rate_peak_last_5s))
        .count();
    Claim {
        figures: "Fig. 8",
        claim: "The derivatives of the elastic coordinates are large at the beginning and then decrease evidently.",
        criterion: "for each mode, the peak magnitude of η̇ over the last 5 s is below half that over the first 5 s".into(),
        measured: paper
            .elastic
            .iter()
            .enumerate()
            .map(|(i, e)| {
                format!(
                    "η̇{}: {:.4} 1/s first 5 s, {:.4} 1/s last 5 s",
                    i + 1,
                    e.rate_peak_first_5s,
                    e.rate_peak_last_5s
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        verdict: verdict(decayed, paper.elastic.len().max(1)),
    }
}

/// The paper's explanation of Figs. 7–8: the deflections change suddenly at the beginning.
fn deflection_activity(paper: &Summary) -> Claim {
    let active = paper
        .deflections
        .iter()
        .filter(|d| exceeds_twice(&d.rms_rate_first_5s_radps, &d.rms_rate_last_5s_radps))
        .count();
    Claim {
        figures: "Figs. 7, 8 (cause)",
        claim: "The elastic vibration is large and changes quickly at the beginning due to the sudden change of the deflection angles.",
        criterion: "for each surface, the RMS deflection rate over the first 5 s exceeds twice that over the last 5 s (the windows of the η and η̇ verdicts; in paper mode the deflections are the allocation's)".into(),
        measured: paper
            .deflections
            .iter()
            .map(|d| {
                format!(
                    "{}: RMS {:.3} °/s first 5 s (peak {:.1} °/s), {:.3} °/s last 5 s (peak {:.1} °/s)",
                    d.name,
                    d.rms_rate_first_5s_radps.map(f64::to_degrees),
                    d.peak_rate_first_5s_radps.map(f64::to_degrees),
                    d.rms_rate_last_5s_radps.map(f64::to_degrees),
                    d.peak_rate_last_5s_radps.map(f64::to_degrees)
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        verdict: if paper.deflections.is_empty() {
            Verdict::DoesNotHold
        } else {
            verdict(active, paper.deflections.len())
        },
    }
}
