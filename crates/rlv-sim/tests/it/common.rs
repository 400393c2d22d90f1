//! Helpers shared by this crate's integration tests.

use std::path::{Path, PathBuf};

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{RlvInput, State};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Scenario};

/// The workspace's `scenarios/` folder.
pub fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// The first record of `scenarios/paper.ron` (the run asked to stop there), and that run's
/// summary.
pub fn first_record() -> (Record<State, RlvInput>, Summary) {
    struct First(Option<Record<State, RlvInput>>);
    impl Probe<State, RlvInput> for First {
        fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
            self.0 = Some(*r);
            Ok(Flow::Stop)
        }
    }
    let built = Scenario::load_and_build(&scenarios().join("paper.ron")).unwrap();
    let mut first = First(None);
    let report = run_scenario(&built, &mut first);
    (first.0.unwrap(), report.summary)
}
