//! What the reproduction tells its caller as it goes: the library prints nothing, the caller
//! shows each [`Progress`] (its `Display` is the line `cargo xtask reproduce` prints).

use std::fmt;

use crate::cases::Case;

/// A step of the reproduction done.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Progress<'a> {
    /// The scenarios are loaded; `count` of them are about to run.
    Scenarios {
        /// How many.
        count: usize,
    },
    /// A scenario ran.
    Ran {
        /// Its name.
        scenario: &'a str,
        /// The samples it ran.
        samples: u64,
        /// Why it stopped early, if it did (the stop's message).
        stop: Option<&'a str>,
    },
    /// A study ran every point of one design.
    Study {
        /// Which study.
        study: StudyKind,
        /// The design's scenario.
        scenario: Case,
        /// How many points.
        points: usize,
    },
    /// The equal-effort tuning chose a bandwidth scale for a baseline.
    EqualEffort {
        /// The baseline's scenario.
        scenario: Case,
        /// The scale chosen (`None`: no scale tried completes within the activity).
        scale: Option<f64>,
    },
}

/// The studies that run a design at several points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StudyKind {
    /// The ideal loop at each sample time.
    SampleTime,
    /// Surface mode with the design's speed knob scaled.
    SurfaceMode,
}

impl fmt::Display for Progress<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Progress::Scenarios { count } => {
                write!(f, "running the {count} reproduction scenarios")
            }
            Progress::Ran {
                scenario,
                samples,
                stop,
            } => {
                let outcome = stop.map_or("completed".to_owned(), |s| format!("STOPPED: {s}"));
                write!(f, "  {scenario:28} {samples:>6} samples  {outcome}")
            }
            Progress::Study {
                study,
                scenario,
                points,
            } => {
                let name = scenario.name();
                let study = match study {
                    StudyKind::SampleTime => "sample-time",
                    StudyKind::SurfaceMode => "surface-mode",
                };
                write!(f, "  {study} study of {name}: {points} points")
            }
            Progress::EqualEffort { scenario, scale } => {
                let name = scenario.name();
                match scale {
                    Some(scale) => write!(
                        f,
                        "  equal effort: {name} at bandwidth scale {}",
                        cascade_core::fmt::Num(*scale)
                    ),
                    None => write!(
                        f,
                        "  equal effort: {name}: no bandwidth scale tried completes within the activity"
                    ),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lines are those `cargo xtask reproduce` printed before the library took a callback.
    #[test]
    fn the_lines_read_as_before() {
        let lines = [
            Progress::Scenarios { count: 24 }.to_string(),
            Progress::Ran {
                scenario: "paper",
                samples: 40001,
                stop: None,
            }
            .to_string(),
            Progress::Ran {
                scenario: "paper-literal",
                samples: 12,
                stop: Some("left the domain"),
            }
            .to_string(),
            Progress::Study {
                study: StudyKind::SampleTime,
                scenario: Case::Paper,
                points: 8,
            }
            .to_string(),
            Progress::EqualEffort {
                scenario: Case::RealisticNdi,
                scale: Some(0.5),
            }
            .to_string(),
            Progress::EqualEffort {
                scenario: Case::RealisticNdi,
                scale: None,
            }
            .to_string(),
        ];
        assert_eq!(
            lines,
            [
                "running the 24 reproduction scenarios",
                "  paper                         40001 samples  completed",
                "  paper-literal                    12 samples  STOPPED: left the domain",
                "  sample-time study of paper: 8 points",
                "  equal effort: realistic-ndi at bandwidth scale 0.5",
                "  equal effort: realistic-ndi: no bandwidth scale tried completes within the activity",
            ]
        );
    }
}
