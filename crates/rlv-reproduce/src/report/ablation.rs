//! Why the published design fails at the paper's sample time: the ablation of the literal
//! readings, and the chatter of the explicit attitude observer.

use rlv_scenario::ObserverSpec;
use rlv_sim::summary::Summary;
use serde::Serialize;
use sm_observers::Discretization;
use st_control::{AlgebraicLoop, FilterStart, SurfaceDerivative};

use super::format::{joined, largest, ms, plain, sci, secs};
use crate::ablation::{self, Ablation, Variant};
use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::runs::{Run, FULL_RATE_S};

#[derive(Debug, Default, Serialize)]
pub(super) struct AblationValues {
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

pub(super) fn discretization_label(d: Discretization) -> &'static str {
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

/// One table row per combination of the ablation.
fn ablation_rows(a: &Ablation) -> String {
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
    rows.join("\n")
}

/// The ablation's table and its reading.
pub(super) fn ablation_values(runs: &Runs, a: &Ablation) -> AblationValues {
    let paper = &runs[Case::Paper];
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
    AblationValues {
        paper_sample_time: format!("{} ms", ms(paper.sample_time())),
        ablation_differences: a.differences.to_string(),
        ablation_combinations: a.rows.len().to_string(),
        ablation_duration: secs(ablation::DURATION_S),
        ablation_rows: ablation_rows(a),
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
    }
}

#[derive(Debug, Default, Serialize)]
pub(super) struct Chatter {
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
fn step_rms(r: &Run) -> Result<f64, ReproduceError> {
    let c = &r.full_rate;
    let cols = [
        c.col(column!("d_omega_hat1")),
        c.col(column!("d_omega_hat2")),
        c.col(column!("d_omega_hat3")),
    ];
    let n = cols[0].len();
    if n < 2 {
        return Err(ReproduceError::ShortLog {
            file: r.file.clone(),
            samples: n,
            needed: 2,
            needs: "the sample-to-sample jump of d̂_Ω",
        });
    }
    let sum: f64 = (1..n)
        .map(|k| cols.iter().map(|x| (x[k] - x[k - 1]).powi(2)).sum::<f64>())
        .sum();
    Ok((sum / (n - 1) as f64).sqrt())
}

/// The attitude observer's α_Ω of an FTSMDO scenario, rad/s.
fn attitude_alpha(r: &Run) -> Result<f64, ReproduceError> {
    match &r.scenario.observer {
        ObserverSpec::Ftsmdo { attitude, .. } => Ok(attitude.alpha),
        _ => Err(ReproduceError::MissingBlock {
            file: r.file.clone(),
            needs: "FTSMDO; the report's study of the explicit attitude observer needs one",
        }),
    }
}

/// Checks that `explicit` differs from `paper` only in the attitude observer's switching term.
fn only_switching_differs(explicit: &Run, paper: &Run) -> Result<(), ReproduceError> {
    let mut aligned = explicit.scenario.clone();
    if let (ObserverSpec::Ftsmdo { attitude: a, .. }, ObserverSpec::Ftsmdo { attitude: p, .. }) =
        (&mut aligned.observer, &paper.scenario.observer)
    {
        a.discretization = p.discretization;
    }
    if ablation::same_design(&aligned, &paper.scenario) {
        Ok(())
    } else {
        Err(ReproduceError::Unlike {
            file: explicit.file.clone(),
            reference: paper.file.clone(),
            beyond: "the attitude observer's switching term",
            assumption: "the report compares them as if it did not",
        })
    }
}

/// The chatter of the explicit attitude observer against the implicit one of `paper.ron`.
pub(super) fn chatter(runs: &Runs) -> Result<Chatter, ReproduceError> {
    let (explicit, paper) = (&runs[Case::AttitudeExplicit], &runs[Case::Paper]);
    only_switching_differs(explicit, paper)?;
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
        explicit_step_rms: format!("{:.2e}", step_rms(explicit)?),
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
        implicit_step_rms: format!("{:.2e}", step_rms(paper)?),
        paper_peak_moment: peak(&paper.summary),
        paper_variation: variation(&paper.summary),
    })
}
