//! Which of the literal readings make the published design fail: every combination of the
//! settings in which `paper-literal.ron` differs from `paper.ron`, run for [`DURATION_S`].

use rlv_scenario::{ControllerSpec, ObserverSpec};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Scenario};
use sm_observers::Discretization;
use st_control::{AlgebraicLoop, FilterStart, SurfaceDerivative};

use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::runs::Run;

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

    /// Sets these settings in `s`, the scenario of `file`, which must have the paper's
    /// controller and observer.
    pub fn apply(&self, s: &mut Scenario, file: &str) -> Result<(), ReproduceError> {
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
            _ => Err(no_variant(file)),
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

/// The error of a scenario without the settings the ablation varies.
fn no_variant(file: &str) -> ReproduceError {
    ReproduceError::MissingBlock {
        file: file.to_owned(),
        needs: "super-twisting controller with an FTSMDO; the ablation needs both",
    }
}

/// The settings of `r`'s scenario, or the error that says it has none.
fn variant_of(r: &Run) -> Result<Variant, ReproduceError> {
    Variant::of(&r.scenario).ok_or_else(|| no_variant(&r.file))
}

/// Runs every combination from `paper-literal.ron`.
pub fn run(runs: &Runs) -> Result<Ablation, ReproduceError> {
    let (literal, paper) = (&runs[Case::PaperLiteral], &runs[Case::Paper]);
    let (lv, pv) = (variant_of(literal)?, variant_of(paper)?);
    let mut aligned = literal.scenario.clone();
    pv.apply(&mut aligned, &literal.file)?;
    if !same_design(&aligned, &paper.scenario) {
        return Err(ReproduceError::Unlike {
            file: literal.file.clone(),
            reference: paper.file.clone(),
            beyond: "the ablated settings",
            assumption: "the ablation (and the report's reading of it) assumes it does not",
        });
    }
    let rows = Variant::all()
        .into_iter()
        .map(|variant| run_variant(literal, variant))
        .collect::<Result<_, _>>()?;
    Ok(Ablation {
        differences: lv.differences(&pv),
        rows,
    })
}

/// `literal` with the settings of `variant`, run for [`DURATION_S`].
fn run_variant(literal: &Run, variant: Variant) -> Result<Row, ReproduceError> {
    let mut s = literal.scenario.clone();
    s.duration_s =
        rlv_scenario::Seconds::new(DURATION_S).map_err(|source| ReproduceError::Value {
            file: literal.file.clone(),
            study: "ablation",
            field: "duration_s",
            source,
        })?;
    s.name = format!("ablation {variant:?}");
    variant.apply(&mut s, &literal.file)?;
    let built = s
        .build(&literal.file, &literal.folder)
        .map_err(|e| ReproduceError::Variant {
            file: literal.file.clone(),
            study: "ablation",
            variant: s.name.clone(),
            source: Box::new(e),
        })?;
    let r = run_scenario(&built, &mut ());
    Ok(Row {
        variant,
        summary: r.summary,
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
