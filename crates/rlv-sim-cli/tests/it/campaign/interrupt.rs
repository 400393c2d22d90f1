//! A campaign stopped by SIGINT: within a run (between samples, not after its chunk), with
//! what was done written and a manifest and an exit code that agree; a second signal is not
//! ignored. The signal is sent at an event of the campaign's own (its folder started), and
//! the child is waited for with a watchdog against a hang, not timed.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::{read, setup};

const CAMPAIGN: &str = r#"Campaign(
    name: "signal",
    scenarios: ["proposed.ron", "smc.ron"],
    runs: 4,
    seed: 3,
    dispersions: [
        (name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
    ],
    requirements: [Completes(name: "completes")],
)"#;

/// A guard against a hang, far above what stopping takes.
const WATCHDOG: Duration = Duration::from_secs(300);

#[cfg(unix)]
#[test]
fn a_signal_stops_a_campaign_within_its_runs_and_the_manifest_and_exit_code_agree() {
    for signals in [1, 2] {
        let d = setup(&format!("signal-{signals}"), CAMPAIGN);
        // Runs of 400 s simulated (seconds of computing each): the signal, sent the moment the
        // campaign's folder is started, lands inside the first runs.
        for f in ["proposed.ron", "smc.ron"] {
            let t = String::from_utf8(read(&d.join(f))).unwrap();
            std::fs::write(d.join(f), t.replace("duration_s: 1.0", "duration_s: 400.0")).unwrap();
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
            .args(["campaign", "campaign.ron", "--out", "res", "--jobs", "1"])
            .current_dir(&d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let started = || {
            std::fs::read_dir(d.join("res"))
                .ok()
                .is_some_and(|entries| {
                    entries.flatten().any(|e| {
                        let n = e.file_name().to_string_lossy().into_owned();
                        n.starts_with(".campaign-") && e.path().join("trajectories").exists()
                    })
                })
        };
        while !started() {
            if let Some(status) = child.try_wait().unwrap() {
                panic!("the campaign ended ({status}) before it started its folder");
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        let pid = child.id().to_string();
        for _ in 0..signals {
            assert!(Command::new("kill")
                .args(["-INT", &pid])
                .status()
                .unwrap()
                .success());
        }
        let begin = Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if begin.elapsed() > WATCHDOG {
                let _ = child.kill();
                panic!("{signals} SIGINT: the campaign is still running after {WATCHDOG:?}");
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        let mut stderr = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
        assert_eq!(status.code(), Some(130), "{signals} SIGINT: {stderr}");
        let manifest: serde_json::Value =
            serde_json::from_slice(&read(&d.join("res/manifest.json"))).unwrap();
        assert_eq!(manifest["complete"], false, "{stderr}");
        // Stopped inside the first chunk: had it stopped only between chunks, the four runs of
        // its first chunk would be done.
        assert_eq!(manifest["runs_done"], 0, "{stderr}");
        assert!(
            stderr.contains("interrupted by SIGINT") && stderr.contains("campaign resume"),
            "{stderr}"
        );
        let runs = String::from_utf8(read(&d.join("res/runs.csv"))).unwrap();
        assert_eq!(runs.lines().count(), 1, "the header alone: {runs}");
        let hidden: Vec<String> = std::fs::read_dir(d.join("res"))
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(hidden.is_empty(), "{hidden:?}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
