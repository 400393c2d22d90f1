//! Which of the literal readings make the published design fail: every combination of the
//! settings in which `paper-literal.ron` differs from `paper.ron`, run for [`DURATION_S`].

use anyhow::{ensure, Context, Result};
use rlv_scenario::{ControllerSpec, ObserverSpec};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Scenario};
use sm_observers::Discretization;
use st_control::{AlgebraicLoop, FilterStart, SurfaceDerivative};

use super::runs::{Run, Runs};

/// Length of each ablation run, s.
pub const DURATION_S: f64 = 5.0;

/// The settings the ablation varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    /// The surface derivative in (39)/(62) (paper notes, item 11).
    pub derivative: SurfaceDerivative,
    /// How Ė in (39)/(62) is obtained (item 12).
    pub algebraic: AlgebraicLoop,
    /// Where the command filter starts (item 26).
    pub start: FilterStart,
    /// The attitude observer's switching term (items 23–24).
    pub attitude: Discretization,
}

impl Variant {
    /// Every combination, in table order.
    pub fn all() -> Vec<Variant> {
        let mut out = Vec::new();
        for derivative in [SurfaceDerivative::AsPrinted, SurfaceDerivative::Corrected] {
            for algebraic in [AlgebraicLoop::MeasuredRate, AlgebraicLoop::Exact] {
                for start in [FilterStart::MeasuredRate, FilterStart::FirstCommand] {
                    for attitude in [Discretization::Explicit, Discretization::Implicit] {
                        out.push(Variant {
                            derivative,
                            algebraic,
                            start,
                            attitude,
                        });
                    }
                }
            }
        }
        out
    }

    /// The settings of a scenario with the paper's controller and observer.
    pub fn of(s: &Scenario) -> Option<Variant> {
        match (&s.controller, &s.observer) {
            (
                ControllerSpec::SuperTwisting {
                    derivative,
                    algebraic_loop,
                    filter_start,
                    ..
                },
                ObserverSpec::Ftsmdo { attitude, .. },
            ) => Some(Variant {
                derivative: *derivative,
                algebraic: *algebraic_loop,
                start: *filter_start,
                attitude: attitude.discretization,
            }),
            _ => None,
        }
    }

    /// Sets these settings in a scenario with the paper's controller and observer.
    pub fn apply(&self, s: &mut Scenario) -> Result<()> {
        match (&mut s.controller, &mut s.observer) {
            (
                ControllerSpec::SuperTwisting {
                    derivative,
                    algebraic_loop,
                    filter_start,
                    ..
                },
                ObserverSpec::Ftsmdo { attitude, .. },
            ) => {
                *derivative = self.derivative;
                *algebraic_loop = self.algebraic;
                *filter_start = self.start;
                attitude.discretization = self.attitude;
                Ok(())
            }
            _ => anyhow::bail!(
                "scenario `{}` has no super-twisting controller with an FTSMDO; the ablation needs both",
                s.name
            ),
        }
    }

    /// How many of the four settings differ.
    pub fn differences(&self, other: &Variant) -> usize {
        [
            self.derivative != other.derivative,
            self.algebraic != other.algebraic,
            self.start != other.start,
            self.attitude != other.attitude,
        ]
        .iter()
        .filter(|d| **d)
        .count()
    }
}

/// One row of the ablation.
pub struct Row {
    /// The settings.
    pub variant: Variant,
    /// What the run measured.
    pub summary: Summary,
}

/// The ablation of `paper-literal.ron` against `paper.ron`.
pub struct Ablation {
    /// How many settings differ between the two files.
    pub differences: usize,
    /// Every combination, in [`Variant::all`] order.
    pub rows: Vec<Row>,
}

/// True if `a` equals `b` apart from the name, description, deviations, log interval and
/// sensitivity class (which do not change the run).
pub fn same_design(a: &Scenario, b: &Scenario) -> bool {
    let mut a = a.clone();
    a.name.clone_from(&b.name);
    a.description.clone_from(&b.description);
    a.deviations.clone_from(&b.deviations);
    a.log_every = b.log_every;
    a.sensitivity = b.sensitivity;
    a == *b
}

/// Runs every combination from `paper-literal.ron`.
pub fn run(runs: &Runs) -> Result<Ablation> {
    let (literal, paper) = (runs.get("paper-literal")?, runs.get("paper")?);
    let no_variant = |r: &Run| {
        format!(
            "`{}` has no super-twisting controller with an FTSMDO",
            r.file
        )
    };
    let lv = Variant::of(&literal.scenario).with_context(|| no_variant(literal))?;
    let pv = Variant::of(&paper.scenario).with_context(|| no_variant(paper))?;
    let mut aligned = literal.scenario.clone();
    pv.apply(&mut aligned)?;
    ensure!(
        same_design(&aligned, &paper.scenario),
        "`{}` differs from `{}` in more than the ablated settings; the ablation (and the report's reading of it) assumes it does not",
        literal.file,
        paper.file
    );
    let base = literal
        .path
        .parent()
        .context("a scenario file has a folder")?;
    let mut rows = Vec::new();
    for variant in Variant::all() {
        let mut s = literal.scenario.clone();
        s.duration_s = rlv_scenario::Seconds::new(DURATION_S)?;
        s.name = format!("ablation {variant:?}");
        variant.apply(&mut s)?;
        let built = s.build(&literal.file, base)?;
        let r = run_scenario(&s, &built, &mut ());
        rows.push(Row {
            variant,
            summary: r.summary,
        });
    }
    Ok(Ablation {
        differences: lv.differences(&pv),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_combination_once_in_table_order() {
        let all = Variant::all();
        assert_eq!(all.len(), 16);
        for (i, a) in all.iter().enumerate() {
            assert!(all[i + 1..].iter().all(|b| b != a), "{a:?} twice");
        }
        assert_eq!(all[0].derivative, SurfaceDerivative::AsPrinted);
        assert_eq!(all[15].attitude, Discretization::Implicit);
        assert_eq!(all[0].differences(&all[15]), 4);
        assert_eq!(all[0].differences(&all[1]), 1);
    }
}
