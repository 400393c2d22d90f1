//! Shards run as separate processes merge into the single-process bytes; missing and
//! duplicated runs are named, resume runs only the missing ones, a killed shard leaves no
//! folder that looks complete, and shard arguments that do not fit are named.

use super::*;
use std::process::Command;

/// `rlv-sim campaign campaign.ron --out OUT --shard SPEC` in `d`.
fn shard(d: &Path, out: &str, spec: &str) -> (i32, String, String) {
    rlv_sim_in(
        d,
        &["campaign", "campaign.ron", "--out", out, "--shard", spec],
    )
}

/// The manifest of a results folder without its wall time (the one field that is not a result).
fn manifest_without_time(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_slice(&read(&dir.join("manifest.json"))).unwrap();
    v["wall_time_s"] = serde_json::Value::Null;
    v
}

/// Asserts that the merged results in `merged` are the single-process results in `single`:
/// the tables and kept trajectories byte for byte, the manifest but for its wall time.
fn assert_same_results(single: &Path, merged: &Path) {
    for f in ["runs.parquet", "runs.csv", "series.parquet"] {
        assert!(
            read(&single.join(f)) == read(&merged.join(f)),
            "{f}: the merged shards differ from the single-process campaign"
        );
    }
    let kept = |dir: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(dir.join("trajectories"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(kept(single), kept(merged));
    assert!(!kept(single).is_empty());
    for f in kept(single) {
        let t = Path::new("trajectories").join(&f);
        assert!(
            read(&single.join(&t)) == read(&merged.join(&t)),
            "{f} differs"
        );
    }
    assert_eq!(manifest_without_time(single), manifest_without_time(merged));
}

#[test]
fn shards_run_as_separate_processes_merge_into_the_single_process_bytes() {
    let d = setup("shards", &CAMPAIGN.replace("runs: 6", "runs: 7"));
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "campaign.ron", "--out", "single"]);
    assert_eq!(c, 0, "{o}{e}");
    // Shards 0 and 1 of 3 by number, shard 2 as the last task of a Slurm array 5-7.
    for i in 0..2 {
        let (c, o, e) = shard(&d, "sharded", &format!("{i}/3"));
        assert_eq!(c, 0, "{o}{e}");
        assert!(o.contains(&format!("results in sharded/shard-{i}")), "{o}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
        .args([
            "campaign",
            "campaign.ron",
            "--out",
            "sharded",
            "--shard",
            "slurm",
            "--jobs",
            "1",
        ])
        .envs([
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ])
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    // The fixed assignment: runs ⌊i·7/3⌋..⌊(i+1)·7/3⌋, i.e. 0–1, 2–3, 4–6.
    for (i, runs) in [(0, "[[0,2]]"), (1, "[[2,4]]"), (2, "[[4,7]]")] {
        let m = manifest_without_time(&d.join(format!("sharded/shard-{i}")));
        assert_eq!(m["shard"]["runs"].to_string(), runs, "shard {i}");
        assert_eq!(m["shard"]["label"], format!("{i}/3"));
        assert_eq!(m["complete"], true);
    }
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "merge", "sharded"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(
        o.contains("7 runs merged from 3 (shard-0, shard-1, shard-2)"),
        "{o}"
    );
    assert_same_results(&d.join("single"), &d.join("sharded"));
    // The merged results are a campaign's: a run reruns bit for bit from them.
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "rerun", "sharded", "--run", "5"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("bit for bit"), "{o}");
}

#[test]
fn merge_names_missing_and_duplicated_runs_and_resume_runs_only_the_missing_ones() {
    let d = setup("resume", CAMPAIGN);
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "campaign.ron", "--out", "single"]);
    assert_eq!(c, 0, "{o}{e}");
    for i in [0, 2] {
        let (c, o, e) = shard(&d, "res", &format!("{i}/3"));
        assert_eq!(c, 0, "{o}{e}");
    }
    // Shard 1 of 3 (runs 2 and 3) never ran.
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("2 of the campaign's 6 runs are missing: runs 2–3")
            && e.contains("shard-0, shard-2")
            && e.contains("rlv-sim campaign resume res"),
        "{e}"
    );
    assert!(!d.join("res/runs.parquet").exists());
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "resume", "res", "--jobs", "1"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(
        o.contains("2 of 2 runs") && o.contains("res/resume-0"),
        "{o}"
    );
    let m = manifest_without_time(&d.join("res/resume-0"));
    assert_eq!(m["shard"]["runs"].to_string(), "[[2,4]]");
    assert_eq!(m["runs_done"], 2);
    // Nothing is left to resume.
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "resume", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("no run is missing"), "{o}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("(shard-0, resume-0, shard-2)"), "{o}");
    assert_same_results(&d.join("single"), &d.join("res"));

    // A shard run twice under another name: the runs in two shards are named.
    let (c, o, e) = shard(&d, "dup", "0/2");
    assert_eq!(c, 0, "{o}{e}");
    copy_dir(&d.join("dup/shard-0"), &d.join("dup/resume-3"));
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "dup"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("3 runs are in more than one shard") && e.contains("run 0 in "),
        "{e}"
    );

    // A shard of another version, and one whose campaign file has changed since.
    let edit = |file: &Path, from: &str, to: &str| {
        let text = std::fs::read_to_string(file).unwrap();
        assert!(text.contains(from), "{}: no {from}", file.display());
        std::fs::write(file, text.replacen(from, to, 1)).unwrap();
    };
    std::fs::remove_dir_all(d.join("dup/resume-3")).unwrap();
    let (c, o, e) = shard(&d, "dup", "1/2");
    assert_eq!(c, 0, "{o}{e}");
    let version = format!("\"version\": \"{}\"", env!("CARGO_PKG_VERSION"));
    edit(
        &d.join("dup/shard-1/manifest.json"),
        &version,
        "\"version\": \"0.0.0\"",
    );
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "dup"]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("shard-1") && e.contains("rlv-sim 0.0.0"), "{e}");
    edit(
        &d.join("dup/shard-1/manifest.json"),
        "\"version\": \"0.0.0\"",
        &version,
    );
    edit(&d.join("campaign.ron"), "seed: 11", "seed: 12");
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "dup"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("campaign.ron") && e.contains("has changed since the campaign ran"),
        "{e}"
    );
}

/// A copy of a folder tree.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn a_killed_shard_leaves_no_folder_that_looks_complete_and_its_runs_are_resumed() {
    let d = setup("killed", &CAMPAIGN.replace("runs: 6", "runs: 60"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
        .args([
            "campaign",
            "campaign.ron",
            "--out",
            "res",
            "--shard",
            "1/2",
            "--jobs",
            "1",
        ])
        .current_dir(&d)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Killed (SIGKILL: no chance to tidy up) once its results folder has been started: at that
    // event it is frozen (SIGSTOP), so that what is on disk when it is killed is what it had
    // written then, with 30 runs still ahead of it (seconds of work, against the milliseconds
    // between the event and the freeze).
    let partial = d.join("res/.shard-1.partial");
    while !partial.join("trajectories").exists() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the shard ended ({status}) before it started its results folder");
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let pid = child.id().to_string();
    let frozen = Command::new("kill").args(["-STOP", &pid]).status().unwrap();
    assert!(frozen.success());
    assert!(
        child.try_wait().unwrap().is_none() && !d.join("res/shard-1").exists(),
        "the shard finished before it was frozen"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!d.join("res/shard-1").exists());
    assert!(!partial.join("manifest.json").exists());
    let (c, o, e) = shard(&d, "res", "0/2");
    assert_eq!(c, 0, "{o}{e}");
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("30 of the campaign's 60 runs are missing: runs 30–59")
            && e.contains("unfinished attempts (killed before they ended): .shard-1.partial"),
        "{e}"
    );
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "resume", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "campaign.ron", "--out", "single"]);
    assert_eq!(c, 0, "{o}{e}");
    assert_same_results(&d.join("single"), &d.join("res"));
}

#[test]
fn shard_arguments_and_slurm_environments_that_do_not_fit_are_named() {
    let d = setup("shard-args", CAMPAIGN);
    let slurm = |env: &[(&str, &str)]| {
        let out = Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
            .args(["campaign", "campaign.ron", "--out", "x", "--shard", "slurm"])
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("SLURM_ARRAY_TASK_COUNT")
            .env_remove("SLURM_ARRAY_TASK_MIN")
            .env_remove("SLURM_ARRAY_TASK_MAX")
            .env_remove("SLURM_ARRAY_TASK_STEP")
            .envs(env.iter().copied())
            .current_dir(&d)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let cases: [(&[(&str, &str)], &str); 4] = [
        (&[], "SLURM_ARRAY_TASK_ID is not set"),
        (
            &[("SLURM_ARRAY_TASK_ID", "x1")],
            "SLURM_ARRAY_TASK_ID=x1 is not a whole number",
        ),
        (
            &[("SLURM_ARRAY_TASK_ID", "1")],
            "neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX",
        ),
        (
            &[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
            ],
            "not one contiguous range: submit it with --array=0-2",
        ),
    ];
    for (env, message) in cases {
        let (code, e) = slurm(env);
        assert_eq!(code, Some(2), "{env:?}: {e}");
        assert!(e.contains(message), "{env:?}: {e}");
    }
    for (spec, message) in [
        ("3/3", "--shard 3/3: give it as i/N with 0 ≤ i < N"),
        ("1", "--shard 1: give it as i/N"),
        ("0/0", "--shard 0/0: give it as i/N"),
        (
            "0/7",
            "--shard 0/7: 7 shards for 6 runs would leave some empty",
        ),
    ] {
        let (c, _, e) = rlv_sim_in(
            &d,
            &["campaign", "campaign.ron", "--out", "x", "--shard", spec],
        );
        assert_eq!(c, 2, "{spec}: {e}");
        assert!(e.contains(message), "{spec}: {e}");
    }
    assert!(
        !d.join("x").exists(),
        "nothing is written for a refused shard"
    );
}
