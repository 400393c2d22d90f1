//! Helpers shared by this crate's integration tests: the command, the checkout's files and
//! temporary folders.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The root of the checkout.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The workspace's `scenarios/` folder.
pub fn scenarios() -> PathBuf {
    root().join("scenarios")
}

/// The text of `scenarios/paper.ron`.
pub fn paper() -> String {
    std::fs::read_to_string(scenarios().join("paper.ron")).unwrap()
}

/// The `rlv-sim` command, started in the checkout's root, with no standard input.
pub fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rlv-sim"));
    c.current_dir(root()).stdin(Stdio::null());
    c
}

/// Runs the command with `args` in `dir`: its exit code (-1 for a signal), standard output and
/// standard error.
pub fn rlv_sim_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).current_dir(dir).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// [`rlv_sim_in`] the checkout's root.
pub fn rlv_sim(args: &[&str]) -> (i32, String, String) {
    rlv_sim_in(&root(), args)
}

/// A fresh, empty temporary folder of this test process.
pub fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rlv-sim-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
