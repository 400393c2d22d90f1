//! The allocation-model study: the paper's runs again with the allocator inverting the other
//! moment model ([`AllocationModel`]), the rest unchanged, over the whole run.
//!
//! In paper actuation the commanded moment is applied as such and the allocated deflections act
//! only through the elastic forcing of Eq. (2) and the force increments; in surface actuation
//! they make the moment. Either way the allocator's moment model decides the deflections, so
//! this study says which of the report's numbers and verdicts are the paper's design and which
//! are this choice.

use rlv_aero::allocation::AllocationModel;
use rlv_sim::run_scenario;
use rlv_sim::summary::Summary;

use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::runs::Run;

/// The scenarios the study runs again: the claims' two ([`crate::claims::evaluate`]) and the
/// surface-mode one.
pub const CASES: [Case; 3] = [Case::Paper, Case::PaperSmc, Case::PaperSurfaces];

/// One scenario under both models.
pub struct Row {
    /// The scenario.
    pub case: Case,
    /// Its own model (the committed run's); the study's run has the [`other`].
    pub own: AllocationModel,
    /// The run with the other model.
    pub summary: Summary,
}

/// The study: one row per [`CASES`], in that order.
pub struct AllocationStudy {
    /// The rows.
    pub rows: Vec<Row>,
}

impl AllocationStudy {
    /// The run of `case` with the other model.
    pub fn of(&self, case: Case) -> Option<&Row> {
        self.rows.iter().find(|r| r.case == case)
    }
}

/// The model other than `m`.
pub fn other(m: AllocationModel) -> AllocationModel {
    match m {
        AllocationModel::Full => AllocationModel::OddRollYaw,
        AllocationModel::OddRollYaw => AllocationModel::Full,
    }
}

/// Runs each of [`CASES`] with the other allocation model.
pub fn run(runs: &Runs) -> Result<AllocationStudy, ReproduceError> {
    let rows = CASES
        .iter()
        .map(|&case| run_other(case, &runs[case]))
        .collect::<Result<_, _>>()?;
    Ok(AllocationStudy { rows })
}

fn run_other(case: Case, r: &Run) -> Result<Row, ReproduceError> {
    let mut s = r.scenario.clone();
    let own = s.actuation.allocation().2;
    let other = other(own);
    *s.actuation.allocation_model_mut() = other;
    s.name = format!("{} with the {other:?} allocation model", r.scenario.name);
    let built = s
        .build(&r.file, &r.folder)
        .map_err(|e| ReproduceError::Variant {
            file: r.file.clone(),
            study: "allocation-model study",
            variant: s.name.clone(),
            source: Box::new(e),
        })?;
    Ok(Row {
        case,
        own,
        summary: run_scenario(&built, &mut ()).summary,
    })
}
