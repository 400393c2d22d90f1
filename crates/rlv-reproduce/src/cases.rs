//! The scenarios the reproduction reads by name, as a type: each [`Case`] is one scenario
//! the report, the studies or the figures need, and [`Runs`] holds every run with each case
//! resolved once, so that a missing scenario is one error before anything runs and the rest of
//! the code reads `runs[Case::Paper]`.

use std::ops::Index;

use crate::error::ReproduceError;
use crate::runs::Run;

/// A scenario of the reproduction that is read by name (the reproduction runs others too:
/// every file of `scenarios/gain-study/` and `scenarios/realistic/`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Case {
    /// The proposed design as the reproduction runs it.
    Paper,
    /// Every gain and formula as printed.
    PaperLiteral,
    /// The conventional SMC with the project's hand-set gains.
    PaperSmc,
    /// The proposed design with the surfaces as the only actuators.
    PaperSurfaces,
    /// The explicit (published) attitude observer.
    AttitudeExplicit,
    /// The explicit attitude observer with smoothing.
    AttitudeSmoothed,
    /// The explicit attitude observer with α_Ω = d̄_Ω.
    AttitudeAlphaSized,
    /// Surface mode with a small initial sideslip.
    SmallBeta0Surfaces,
    /// Gains that meet Theorems 2 and 4, explicit attitude observer.
    TheoremGainsExplicit,
    /// Gains that meet Theorems 2 and 4, implicit attitude observer.
    TheoremGainsImplicit,
    /// The proposed design with sensors, actuators and delays.
    RealisticProposed,
    /// The hand-set SMC with sensors, actuators and delays.
    RealisticSmc,
    /// The SMC designed by its reaching condition, with sensors, actuators and delays.
    RealisticSmcDesigned,
    /// The NDI-PI baseline with sensors, actuators and delays.
    RealisticNdi,
    /// The proposed design in surface mode with rate-limited surfaces.
    RealisticSurfaces,
    /// The designed SMC in surface mode with rate-limited surfaces.
    RealisticSurfacesSmcDesigned,
    /// The NDI-PI baseline in surface mode with rate-limited surfaces.
    RealisticSurfacesNdi,
}

impl Case {
    /// Every case, in declaration order (`ALL[c as usize] == c`).
    pub const ALL: [Case; 17] = [
        Case::Paper,
        Case::PaperLiteral,
        Case::PaperSmc,
        Case::PaperSurfaces,
        Case::AttitudeExplicit,
        Case::AttitudeSmoothed,
        Case::AttitudeAlphaSized,
        Case::SmallBeta0Surfaces,
        Case::TheoremGainsExplicit,
        Case::TheoremGainsImplicit,
        Case::RealisticProposed,
        Case::RealisticSmc,
        Case::RealisticSmcDesigned,
        Case::RealisticNdi,
        Case::RealisticSurfaces,
        Case::RealisticSurfacesSmcDesigned,
        Case::RealisticSurfacesNdi,
    ];

    /// The scenario's name and the file it is in, relative to the checkout.
    const fn entry(self) -> (&'static str, &'static str) {
        match self {
            Case::Paper => ("paper", "scenarios/paper.ron"),
            Case::PaperLiteral => ("paper-literal", "scenarios/paper-literal.ron"),
            Case::PaperSmc => ("paper-smc", "scenarios/paper-smc.ron"),
            Case::PaperSurfaces => ("paper-surfaces", "scenarios/paper-surfaces.ron"),
            Case::AttitudeExplicit => (
                "attitude-explicit",
                "scenarios/gain-study/attitude-explicit.ron",
            ),
            Case::AttitudeSmoothed => (
                "attitude-smoothed",
                "scenarios/gain-study/attitude-smoothed.ron",
            ),
            Case::AttitudeAlphaSized => (
                "attitude-alpha-sized",
                "scenarios/gain-study/attitude-alpha-sized.ron",
            ),
            Case::SmallBeta0Surfaces => (
                "small-beta0-surfaces",
                "scenarios/gain-study/small-beta0-surfaces.ron",
            ),
            Case::TheoremGainsExplicit => (
                "theorem-gains-explicit",
                "scenarios/gain-study/theorem-gains-explicit.ron",
            ),
            Case::TheoremGainsImplicit => (
                "theorem-gains-implicit",
                "scenarios/gain-study/theorem-gains-implicit.ron",
            ),
            Case::RealisticProposed => ("realistic-proposed", "scenarios/realistic/proposed.ron"),
            Case::RealisticSmc => ("realistic-smc", "scenarios/realistic/smc.ron"),
            Case::RealisticSmcDesigned => (
                "realistic-smc-designed",
                "scenarios/realistic/smc-designed.ron",
            ),
            Case::RealisticNdi => ("realistic-ndi", "scenarios/realistic/ndi.ron"),
            Case::RealisticSurfaces => ("realistic-surfaces", "scenarios/realistic/surfaces.ron"),
            Case::RealisticSurfacesSmcDesigned => (
                "realistic-surfaces-smc-designed",
                "scenarios/realistic/surfaces-smc-designed.ron",
            ),
            Case::RealisticSurfacesNdi => (
                "realistic-surfaces-ndi",
                "scenarios/realistic/surfaces-ndi.ron",
            ),
        }
    }

    /// The scenario's name (its `name` field, and the stem of its `docs/data/` file).
    pub const fn name(self) -> &'static str {
        self.entry().0
    }

    /// The file the scenario is in, relative to the checkout.
    pub const fn file(self) -> &'static str {
        self.entry().1
    }
}

/// Where each case is among the scenarios `named` (name, file): the index of each
/// [`Case::ALL`] entry, or the error that names the first one missing. Two scenarios of one
/// name are an error.
pub fn resolve<'a>(
    named: impl IntoIterator<Item = (&'a str, &'a str)>,
) -> Result<[usize; Case::ALL.len()], ReproduceError> {
    let names: Vec<(&str, &str)> = named.into_iter().collect();
    for (i, (name, file)) in names.iter().enumerate() {
        if let Some((_, other)) = names[..i].iter().find(|(n, _)| n == name) {
            return Err(ReproduceError::DuplicateScenario {
                name: (*name).to_owned(),
                files: [(*other).to_owned(), (*file).to_owned()],
            });
        }
    }
    let mut at = [0; Case::ALL.len()];
    for (slot, case) in at.iter_mut().zip(Case::ALL) {
        *slot = names
            .iter()
            .position(|(n, _)| *n == case.name())
            .ok_or_else(|| ReproduceError::MissingScenario {
                name: case.name(),
                file: case.file(),
                available: names.iter().map(|(n, _)| (*n).to_owned()).collect(),
            })?;
    }
    Ok(at)
}

/// Every run of the reproduction, in order of scenario name, with each [`Case`] resolved.
pub struct Runs {
    runs: Vec<Run>,
    cases: [usize; Case::ALL.len()],
}

impl Runs {
    /// The runs, or the error that names a missing case or a name given twice.
    pub fn new(mut runs: Vec<Run>) -> Result<Self, ReproduceError> {
        runs.sort_by(|a, b| a.scenario.name.cmp(&b.scenario.name));
        let cases = resolve(
            runs.iter()
                .map(|r| (r.scenario.name.as_str(), r.file.as_str())),
        )?;
        Ok(Self { runs, cases })
    }

    /// Every run, in order of scenario name.
    pub fn iter(&self) -> std::slice::Iter<'_, Run> {
        self.runs.iter()
    }

    /// Whether a scenario of this name was run.
    pub fn contains(&self, name: &str) -> bool {
        self.runs.iter().any(|r| r.scenario.name == name)
    }
}

impl Index<Case> for Runs {
    type Output = Run;

    /// The run of `case` (always there: [`Runs::new`] resolved every case).
    fn index(&self, case: Case) -> &Run {
        &self.runs[self.cases[case as usize]]
    }
}

impl<'a> IntoIterator for &'a Runs {
    type Item = &'a Run;
    type IntoIter = std::slice::Iter<'a, Run>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_is_at_its_discriminant_and_named_once() {
        for (i, c) in Case::ALL.iter().enumerate() {
            assert_eq!(*c as usize, i, "{c:?}");
            assert!(c.file().ends_with(".ron"), "{c:?}");
        }
        let mut names: Vec<&str> = Case::ALL.iter().map(|c| c.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Case::ALL.len());
    }

    /// Every case's file is in the checkout and names its scenario as the case does.
    #[test]
    fn every_case_is_the_scenario_of_its_file() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for c in Case::ALL {
            let s = rlv_scenario::Scenario::load(&root.join(c.file())).unwrap();
            assert_eq!(s.name, c.name(), "{}", c.file());
        }
    }

    #[test]
    fn a_missing_case_and_a_name_given_twice_are_errors() {
        let all: Vec<(&str, &str)> = Case::ALL.iter().map(|c| (c.name(), c.file())).collect();
        assert!(resolve(all.iter().copied()).is_ok());
        let without = all.iter().copied().filter(|(n, _)| *n != "paper-smc");
        let e = resolve(without).unwrap_err().to_string();
        assert!(
            e.contains("scenarios/paper-smc.ron (scenario `paper-smc`)"),
            "{e}"
        );
        let twice = all.iter().copied().chain([("paper", "scenarios/copy.ron")]);
        let e = resolve(twice).unwrap_err().to_string();
        assert!(
            e.contains("scenarios/paper.ron and scenarios/copy.ron"),
            "{e}"
        );
    }
}
