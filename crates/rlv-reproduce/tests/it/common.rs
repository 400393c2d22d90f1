//! Helpers shared by this crate's integration tests.

use std::path::{Path, PathBuf};

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{RlvInput, State};
use rlv_sim::{run_scenario, Scenario};

/// The root of the checkout this crate is in (the tests run its scenarios).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The first record of `scenarios/paper.ron` (the run asked to stop there).
pub fn first_record() -> Record<State, RlvInput> {
    struct First(Option<Record<State, RlvInput>>);
    impl Probe<State, RlvInput> for First {
        fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
            self.0 = Some(*r);
            Ok(Flow::Stop)
        }
    }
    let file = root().join("scenarios/paper.ron");
    let built = Scenario::load_and_build(&file).unwrap();
    let mut first = First(None);
    run_scenario(&built, &mut first);
    first.0.unwrap()
}
