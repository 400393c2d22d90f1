//! Why the reproduction could not run, or could not read what is committed.
//!
//! A variant with a cause does not repeat it in its message: the cause is its
//! [`source`](std::error::Error::source), for the caller to print after it (as `anyhow`'s
//! `{:#}` does).

use std::io;
use std::path::PathBuf;

use rlv_scenario::{ScenarioError, ValueError};

use crate::report::plain;
use crate::template::TemplateError;

/// Why the reproduction could not run, write its files or read the committed ones.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReproduceError {
    /// A scenario file of the reproduction cannot be loaded or built.
    #[error("{file}: the reproduction cannot load or build this scenario")]
    Scenario {
        /// The scenario file, relative to the checkout.
        file: String,
        /// Cause (boxed: a scenario error is large).
        source: Box<ScenarioError>,
    },
    /// A study changed a scenario into a variant that cannot be built.
    #[error("{file}: the {study} cannot build its variant `{variant}`")]
    Variant {
        /// The scenario file the variant comes from.
        file: String,
        /// The study (`ablation`, `ideal-loop comparison`).
        study: &'static str,
        /// The variant's name or settings.
        variant: String,
        /// Cause (boxed: a scenario error is large).
        source: Box<ScenarioError>,
    },
    /// A study set a scenario value out of its range.
    #[error("{file}: the {study} cannot set `{field}`")]
    Value {
        /// The scenario file the study changes.
        file: String,
        /// The study.
        study: &'static str,
        /// The field it sets.
        field: &'static str,
        /// Cause.
        source: ValueError,
    },
    /// Every input of a scenario scaled by the perturbation's factor is refused by the schema.
    #[error("{file}: its inputs scaled by {factor} are refused")]
    PerturbationRefused {
        /// The scenario file.
        file: String,
        /// The factor.
        factor: f64,
        /// Cause.
        source: Box<rlv_scenario::OverrideError>,
    },
    /// The disturbance inputs of a scenario cannot be scaled by the perturbation's factor.
    #[error("{file}: cannot scale the disturbance inputs by {factor}")]
    Perturbation {
        /// The scenario file.
        file: String,
        /// The factor.
        factor: f64,
        /// Cause.
        source: ValueError,
    },
    /// Reading, writing, creating or listing a file or folder failed.
    #[error("cannot {action} {}", .path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What was being done: `read`, `write`, `create`, `list`.
        action: &'static str,
        /// Cause.
        source: io::Error,
    },
    /// Writing a run's trajectory CSV failed.
    #[error("cannot write the trajectory CSV of {file}")]
    Trajectory {
        /// The scenario file.
        file: String,
        /// Cause.
        source: cascade_sim::ProbeError,
    },
    /// A value could not be written as JSON.
    #[error("cannot write {what} as JSON")]
    Json {
        /// What (`the summary of paper`, `the report values`).
        what: String,
        /// Cause.
        source: serde_json::Error,
    },
    /// A committed data file (`docs/data/<name>.json`) cannot be read as this version's data.
    #[error("cannot read the data file {}", .path.display())]
    Data {
        /// The data file.
        path: PathBuf,
        /// What is wrong with it.
        #[source]
        problem: DataProblem,
    },
    /// A scenario the reproduction reads by name was not run.
    #[error(
        "the reproduction needs {file} (scenario `{name}`), which is not among the scenarios run ({}); restore the file, or give the scenario in it the name `{name}`",
        .available.join(", ")
    )]
    MissingScenario {
        /// The scenario's name.
        name: &'static str,
        /// The file it is expected in, relative to the checkout.
        file: &'static str,
        /// The names of the scenarios that were run.
        available: Vec<String>,
    },
    /// Two scenario files of the reproduction give their scenario the same name.
    #[error("{} and {} both name their scenario `{name}`; give each scenario its own name (the data file docs/data/<name>.json is named by it)", .files[0], .files[1])]
    DuplicateScenario {
        /// The name.
        name: String,
        /// The two files.
        files: [String; 2],
    },
    /// A scenario lacks the block a study or a section of the report needs.
    #[error("`{file}` has no {needs}")]
    MissingBlock {
        /// The scenario file.
        file: String,
        /// What it lacks, and who needs it.
        needs: &'static str,
    },
    /// A scenario differs from the one it is compared with in more than the study assumes.
    #[error("`{file}` differs from `{reference}` in more than {beyond}; {assumption}")]
    Unlike {
        /// The scenario file compared.
        file: String,
        /// The scenario file it is compared with.
        reference: String,
        /// What the two may differ in.
        beyond: &'static str,
        /// What the comparison assumes, and so why it is refused.
        assumption: &'static str,
    },
    /// No scenario differs from `paper.ron` only in the attitude observer.
    #[error("no scenario differs from `{file}` only in the attitude observer; the report's d̂_Ω study compares such variants")]
    NoObserverVariants {
        /// `paper.ron`'s file.
        file: String,
    },
    /// A run recorded fewer full-rate samples than a section of the report needs.
    #[error("`{file}` recorded {samples} sample(s) in its full-rate log; {needs} needs at least {needed}")]
    ShortLog {
        /// The scenario file.
        file: String,
        /// Samples recorded.
        samples: usize,
        /// Samples needed.
        needed: usize,
        /// What needs them.
        needs: &'static str,
    },
    /// The run that sets the baselines' activity did not complete.
    #[error("`{name}` did not complete, so it sets no activity for the baselines")]
    NoActivity {
        /// The scenario.
        name: &'static str,
    },
    /// A realistic scenario compared with itself without devices has no such run.
    #[error("no ideal run of `{name}`; list it in the realistic comparison with its ideal loop")]
    NoIdealRun {
        /// The scenario.
        name: &'static str,
    },
    /// Two runs that one figure draws on one time axis have different axes.
    #[error(
        "Fig. 2 draws `{}` and `{}` on one time axis, but one runs {} s ({}) and the other {} s ({}); give them the same duration_s, sample_time_s",
        .files[0], .files[1], plain(.durations_s[0], 3), .sampling[0], plain(.durations_s[1], 3), .sampling[1]
    )]
    TimeAxes {
        /// The two scenario files.
        files: [String; 2],
        /// Their planned durations, s.
        durations_s: [f64; 2],
        /// How each was sampled and drawn.
        sampling: [String; 2],
    },
    /// A quantity of the vehicle model cannot be evaluated.
    #[error("cannot evaluate {what}")]
    Dynamics {
        /// The quantity.
        what: &'static str,
        /// Cause.
        source: rlv_dynamics::DynamicsError,
    },
    /// A figure that is not drawn was asked for.
    #[error("no figure `{stem}`; the figures are {figures:?}")]
    UnknownFigure {
        /// The stem asked for.
        stem: String,
        /// The figures there are.
        figures: Vec<&'static str>,
    },
    /// An envelope channel that is not recorded was asked for.
    #[error("no envelope channel `{name}`; the channels are {channels:?}")]
    UnknownChannel {
        /// The channel asked for.
        name: String,
        /// The channels there are.
        channels: Vec<&'static str>,
    },
    /// The report's template and its values do not match.
    #[error(transparent)]
    Template(#[from] TemplateError),
    /// A report value is not text.
    #[error("report value `{name}` is not text: {value}; make it a `String`")]
    NotText {
        /// The placeholder.
        name: String,
        /// The value, as JSON.
        value: String,
    },
}

impl ReproduceError {
    /// The variant's stable name in snake case (`"scenario"`, `"missing_scenario"`,
    /// `"time_axes"`, …): what a caller that cannot match on the enum tells failures apart by.
    /// A name keeps its meaning; a new variant gets a new one.
    pub fn kind(&self) -> &'static str {
        use ReproduceError as R;
        match self {
            R::Scenario { .. } => "scenario",
            R::Variant { .. } => "variant",
            R::Value { .. } => "value",
            R::Perturbation { .. } => "perturbation",
            R::PerturbationRefused { .. } => "perturbation_refused",
            R::Io { .. } => "io",
            R::Trajectory { .. } => "trajectory",
            R::Json { .. } => "json",
            R::Data { .. } => "data",
            R::MissingScenario { .. } => "missing_scenario",
            R::DuplicateScenario { .. } => "duplicate_scenario",
            R::MissingBlock { .. } => "missing_block",
            R::Unlike { .. } => "unlike",
            R::NoObserverVariants { .. } => "no_observer_variants",
            R::ShortLog { .. } => "short_log",
            R::NoActivity { .. } => "no_activity",
            R::NoIdealRun { .. } => "no_ideal_run",
            R::TimeAxes { .. } => "time_axes",
            R::Dynamics { .. } => "dynamics",
            R::UnknownFigure { .. } => "unknown_figure",
            R::UnknownChannel { .. } => "unknown_channel",
            R::Template(_) => "template",
            R::NotText { .. } => "not_text",
        }
    }

    /// The scenario file (relative to the checkout) or the file the error is about, when it
    /// names one.
    pub fn file(&self) -> Option<String> {
        use ReproduceError as R;
        match self {
            R::Scenario { file, .. }
            | R::Variant { file, .. }
            | R::Value { file, .. }
            | R::Perturbation { file, .. }
            | R::Trajectory { file, .. }
            | R::MissingBlock { file, .. }
            | R::Unlike { file, .. }
            | R::NoObserverVariants { file, .. }
            | R::ShortLog { file, .. } => Some(file.clone()),
            R::MissingScenario { file, .. } => Some((*file).to_owned()),
            R::Io { path, .. } | R::Data { path, .. } => Some(path.display().to_string()),
            _ => None,
        }
    }
}

/// Why a committed data file cannot be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DataProblem {
    /// It is not JSON.
    #[error("it is not JSON")]
    NotJson(#[source] serde_json::Error),
    /// It names no sensitivity class.
    #[error("it names no `sensitivity`")]
    NoSensitivity(#[source] serde_json::Error),
    /// It has no trajectory.
    #[error("it has no `trajectory_every_1s`")]
    NoTrajectory,
    /// Its summary is not a run's summary.
    #[error("its `summary` is not a run's summary")]
    NotASummary(#[source] serde_json::Error),
    /// Its summary is one of another version of the schema.
    #[error("its `summary` is not one of this version's summaries; write the data again (`cargo xtask reproduce`)")]
    OtherVersion,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A variant's kind is its name in snake case, so that kinds are distinct and stable.
    #[test]
    fn a_kind_is_the_variant_name_in_snake_case() {
        let s = String::new;
        let all = [
            ReproduceError::Perturbation {
                file: s(),
                factor: 2.0,
                source: ValueError {
                    value: -1.0,
                    requirement: "finite",
                },
            },
            ReproduceError::Io {
                path: PathBuf::new(),
                action: "read",
                source: io::Error::other("x"),
            },
            ReproduceError::Json {
                what: s(),
                source: serde_json::from_str::<f64>("x").unwrap_err(),
            },
            ReproduceError::Data {
                path: PathBuf::new(),
                problem: DataProblem::NoTrajectory,
            },
            ReproduceError::MissingScenario {
                name: "paper",
                file: "scenarios/paper.ron",
                available: vec![],
            },
            ReproduceError::DuplicateScenario {
                name: s(),
                files: [s(), s()],
            },
            ReproduceError::MissingBlock {
                file: s(),
                needs: "x",
            },
            ReproduceError::NoObserverVariants { file: s() },
            ReproduceError::ShortLog {
                file: s(),
                samples: 1,
                needed: 2,
                needs: "x",
            },
            ReproduceError::NoActivity { name: "paper" },
            ReproduceError::NoIdealRun { name: "paper" },
            ReproduceError::UnknownFigure {
                stem: s(),
                figures: vec![],
            },
            ReproduceError::UnknownChannel {
                name: s(),
                channels: vec![],
            },
            ReproduceError::NotText {
                name: s(),
                value: s(),
            },
        ];
        for e in &all {
            let debug = format!("{e:?}");
            let name: String = debug
                .chars()
                .take_while(char::is_ascii_alphabetic)
                .collect();
            let mut snake = String::new();
            for (i, c) in name.chars().enumerate() {
                if c.is_ascii_uppercase() && i > 0 {
                    snake.push('_');
                }
                snake.push(c.to_ascii_lowercase());
            }
            assert_eq!(e.kind(), snake, "{debug}");
        }
        assert_eq!(all[4].file().as_deref(), Some("scenarios/paper.ron"));
        assert_eq!(all[11].file(), None);
    }
}
