//! The sample-time study: each design of [`STUDY_DESIGNS`] with the paper's ideal loop at
//! every sample time of [`SAMPLE_TIMES_S`].

use rlv_scenario::{Count, DevicesSpec, Seconds};
use rlv_sim::Scenario;

use super::{outcome_words, sweep, worst_rms_deg, Outcome, Study};
use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::progress::{Progress, StudyKind};
use crate::report::{ms, plain};
use crate::runs::Run;

/// The sample times of the study, s.
pub const SAMPLE_TIMES_S: [f64; 8] = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2];

/// The plant's integration step where the sample time is longer, s (the paper's 1 ms).
pub const PLANT_STEP_S: f64 = 1e-3;

/// The designs of the study: label and the scenario whose design it runs.
pub const STUDY_DESIGNS: [(&str, Case); 4] = [
    ("proposed", Case::Paper),
    ("SMC, designed", Case::RealisticSmcDesigned),
    ("NDI-PI", Case::RealisticNdi),
    ("SMC, hand-set", Case::PaperSmc),
];

/// How much a design's worst RMS error may grow over its own at 1 ms and still count as
/// holding.
pub const HOLDING_FACTOR: f64 = 2.0;

/// One point of the study.
pub struct Point {
    /// Sample time, s.
    pub h: f64,
    /// The run's summary, or why the design could not be built at this sample time.
    pub outcome: Outcome,
}

/// `run`'s scenario with the ideal loop, sampled every `h` s.
pub fn at_sample_time(run: &Run, h: f64) -> Result<Scenario, ReproduceError> {
    let value = |field| {
        move |source| ReproduceError::Value {
            file: run.file.clone(),
            study: "sample-time study",
            field,
            source,
        }
    };
    let mut s = run.scenario.clone();
    s.devices = DevicesSpec::default();
    s.sample_time_s = Seconds::new(h).map_err(value("sample_time_s"))?;
    let substeps = (h / PLANT_STEP_S).round().max(1.0) as u32;
    s.plant_substeps = Count::new(substeps).map_err(value("plant_substeps"))?;
    Ok(s)
}

/// Runs the study.
pub fn study(
    runs: &Runs,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<Study>, ReproduceError> {
    sweep(
        runs,
        &STUDY_DESIGNS,
        || SAMPLE_TIMES_S.to_vec(),
        at_sample_time,
        |h, outcome| Point { h, outcome },
        StudyKind::SampleTime,
        progress,
    )
}

/// A point's outcome in words: the worst RMS error, or when and why it stopped.
pub fn outcome_text(p: &Point) -> String {
    outcome_words(&p.outcome, |_, e| format!("{e:.3}°"))
}

/// The study as a Markdown table: one row per sample time, one column per design.
pub fn table(studies: &[Study]) -> String {
    let mut out = String::from("| h (ms) | plant steps per sample |");
    for s in studies {
        out.push_str(&format!(" {} (`{}`) |", s.label, s.scenario.name()));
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
        .and_then(|p| p.outcome.summary())
        .and_then(worst_rms_deg)?;
    study
        .points
        .iter()
        .filter(|p| p.h >= 1e-3)
        .take_while(|p| {
            p.outcome
                .summary()
                .and_then(worst_rms_deg)
                .is_some_and(|e| e <= factor * at_1ms)
        })
        .last()
        .map(|p| p.h)
}

/// Which sample times each design holds, in words.
pub fn holding(studies: &[Study]) -> String {
    let holding = studies
        .iter()
        .map(|s| match longest_holding(s, HOLDING_FACTOR) {
            Some(h) => format!("{} up to {} ms", s.label, ms(h)),
            None => format!("{} at no sample time from 1 ms on", s.label),
        })
        .collect::<Vec<_>>();
    format!(
        "Longest sample time from 1 ms on at which each design completes the run with its worst RMS error within a factor {} of its own at 1 ms: {}.",
        plain(HOLDING_FACTOR, 0),
        holding.join("; ")
    )
}
