//! The `rlv-sim` command under faults: closed pipes and full devices on its standard streams,
//! scenarios that ask for too much, input paths that are not regular files, and signals
//! during a run. Never a panic, never a hang, never a stale or truncated output.

use crate::common::*;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

/// How long a child may run before it is taken as hung: a guard against a hang (a refusal that
/// does not come, a signal that is ignored), far above what any of these commands takes on a
/// loaded machine, not a measure of speed. The tests wait on events (a file, an exit), never on
/// time.
const WATCHDOG: Duration = Duration::from_secs(600);

/// Waits for `child` at most `limit`; kills it and fails if it is still running then.
fn wait_at_most(mut child: Child, limit: Duration, what: &str) -> ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what}: still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Runs the command with a time limit, its output captured.
fn output_within(mut cmd: Command, limit: Duration, what: &str) -> Output {
    let child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || tx.send(child.wait_with_output()));
    match rx.recv_timeout(limit) {
        Ok(out) => out.unwrap(),
        Err(_) => {
            let _ = Command::new("kill")
                .arg("-KILL")
                .arg(pid.to_string())
                .status();
            panic!("{what}: still running after {limit:?}");
        }
    }
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A short run of the paper's scenario, written to `dir`.
fn short_scenario(dir: &Path, duration: &str) -> PathBuf {
    let p = dir.join("short.ron");
    std::fs::write(
        &p,
        paper().replace("duration_s: 40.0", &format!("duration_s: {duration}")),
    )
    .unwrap();
    p
}

/// A closed pipe on standard output (`rlv-sim check x.ron | head -0`) ends the printing
/// quietly: the exit code is the work's, nothing on standard error, no panic.
#[test]
fn a_closed_pipe_ends_the_printing_quietly() {
    let dir = temp("pipe");
    let scen = short_scenario(&dir, "0.1");
    let out = dir.join("out");
    let cases: [(Vec<&str>, i32); 4] = [
        (vec!["check", "scenarios/paper.ron"], 0),
        (vec!["--help"], 0),
        (vec!["--version"], 0),
        (
            vec![
                "run",
                scen.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            0,
        ),
    ];
    for (args, expected) in cases {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = bin()
            .args(&args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = text(&o.stderr);
        assert_eq!(o.status.code(), Some(expected), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
    // The run's files were written although its report could not be printed.
    assert!(out.join("summary.json").is_file() && out.join("trajectory.csv").is_file());
    // A closed standard error: the error cannot be shown, the exit code still says it.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = bin()
        .args(["check", "no/such/file.ron"])
        .stderr(writer)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

/// Standard output or standard error on a full device: exit 2 with one line on whichever
/// stream still works, never a panic (exit 101).
#[cfg(target_os = "linux")]
#[test]
fn a_full_device_exits_2_with_one_line() {
    let dir = temp("full");
    let scen = short_scenario(&dir, "0.1");
    let out = dir.join("out");
    let run = vec![
        "run",
        scen.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    for args in [
        vec!["check", "scenarios/paper.ron"],
        run.clone(),
        vec!["--help"],
        vec!["--version"],
        vec!["check", "--help"],
    ] {
        let o = bin()
            .args(&args)
            .stdout(File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        let stderr = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            stderr,
            "error: cannot write to standard output: No space left on device (os error 28)\n",
            "{args:?}"
        );
    }
    // Standard error full: what would be written there (an error, a stopped run's reason)
    // cannot be, and the exit code is 2; standard output is unaffected.
    let literal_out = dir.join("literal");
    for args in [
        vec!["check", "no/such/file.ron"],
        vec![
            "run",
            "scenarios/paper-literal.ron",
            "--out",
            literal_out.to_str().unwrap(),
        ],
        vec!["check", "scenarios/paper.ron", "--chek"],
    ] {
        let o = bin()
            .args(&args)
            .stderr(File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!text(&o.stdout).contains("panicked"), "{args:?}");
    }
    // Nothing to write on standard error: a valid check succeeds with it full.
    let o = bin()
        .args(["check", "scenarios/paper.ron"])
        .stderr(File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
}

/// `check` prints the cost of a run before it is run.
#[test]
fn check_prints_the_cost() {
    let o = bin()
        .args(["check", "scenarios/paper.ron"])
        .output()
        .unwrap();
    let stdout = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        stdout.contains(
            "cost: 40000 samples, 40000 RK4 steps (1 per sample), 40000 filter sub-steps \
             (1 per sample), 4000 trajectory rows (at most 4.8 MiB of CSV)"
        ),
        "{stdout}"
    );
    let o = bin()
        .args(["check", "scenarios/gain-study/filter-levant.ron"])
        .output()
        .unwrap();
    assert!(
        text(&o.stdout).contains("400000 filter sub-steps (10 per sample)"),
        "{}",
        text(&o.stdout)
    );
}

/// Replaces the filter of paper.ron.
fn with_filter(text: &str, filter: &str) -> String {
    let start = text.find("    filter: ").unwrap();
    let end = text.find("    controller: ").unwrap();
    format!("{}    filter: {filter},\n{}", &text[..start], &text[end..])
}

/// Each hard bound refuses the scenario, with `--allow-large` or without; each soft limit
/// refuses it without the flag and accepts it with, in `check` and (refused) in `run`. The
/// error names the field and the fix. Nothing large is run.
#[test]
fn each_resource_limit_is_enforced_before_the_run() {
    let dir = temp("limits");
    let good = paper();
    let levant = |n: u32| format!("Levant(lipschitz: 10.0, substeps: {n})");
    // (file, text, field, words of the message, refused even with --allow-large)
    let cases = [
        (
            "plant-substeps.ron",
            good.replace("plant_substeps: 1,", "plant_substeps: 1000000000,"),
            "plant_substeps",
            "more than the limit of 1000",
            true,
        ),
        (
            "filter-substeps.ron",
            good.replace("scheme: Explicit", "scheme: Substeps(4294967295)"),
            "filter.IntegralSliding.scheme",
            "more than the limit of 1000",
            true,
        ),
        (
            "levant-substeps.ron",
            with_filter(&good, &levant(1_000_000_000)),
            "filter.Levant.substeps",
            "more than the limit of 1000",
            true,
        ),
        (
            "denormal-sample-time.ron",
            good.replace("sample_time_s: 0.001", "sample_time_s: 5e-324"),
            "sample_time_s",
            "shorter than the shortest sample time, 1e-6 s",
            true,
        ),
        (
            "nanosecond-sample-time.ron",
            good.replace("sample_time_s: 0.001", "sample_time_s: 1e-9")
                .replace("duration_s: 40.0", "duration_s: 0.05"),
            "sample_time_s",
            "shorter than the shortest sample time",
            true,
        ),
        (
            "samples.ron",
            good.replace("duration_s: 40.0", "duration_s: 20000.0"),
            "duration_s",
            "the run needs 20000000 samples, more than the limit of 10000000",
            false,
        ),
        (
            "rk4-steps.ron",
            good.replace("duration_s: 40.0", "duration_s: 400.0")
                .replace("plant_substeps: 1,", "plant_substeps: 100,"),
            "plant_substeps",
            "the run needs 40000000 RK4 steps",
            false,
        ),
        (
            "filter-steps.ron",
            with_filter(&good, &levant(1000)).replace("duration_s: 40.0", "duration_s: 200.0"),
            "filter.Levant.substeps",
            "the run needs 200000000 filter sub-steps",
            false,
        ),
        (
            "output-bytes.ron",
            good.replace("duration_s: 40.0", "duration_s: 2000.0")
                .replace("log_every: 10,", "log_every: 1,"),
            "log_every",
            "(2000000 rows), more than the limit of 1.0 GiB; raise log_every",
            false,
        ),
    ];
    for (file, text_, field, words, hard) in cases {
        let p = dir.join(file);
        std::fs::write(&p, &text_).unwrap();
        let out = dir.join(format!("{file}.out"));
        let p = p.to_str().unwrap();
        let o = out.to_str().unwrap();
        let refuse = |args: &[&str]| {
            let r = output_within(
                {
                    let mut c = bin();
                    c.args(args);
                    c
                },
                WATCHDOG,
                file,
            );
            let stderr = text(&r.stderr);
            assert_eq!(r.status.code(), Some(2), "{args:?}: {stderr}");
            assert!(
                stderr.contains(&format!("{file}: field `{field}`: ")) && stderr.contains(words),
                "{args:?}: expected `{field}` and `{words}` in {stderr}"
            );
        };
        refuse(&["check", p]);
        refuse(&["run", p, "--out", o]);
        assert!(!out.exists(), "{file}: a refused run writes nothing");
        if hard {
            refuse(&["check", p, "--allow-large"]);
            refuse(&["run", p, "--out", o, "--allow-large"]);
        } else {
            let r = bin().args(["check", p]).output().unwrap();
            assert!(
                text(&r.stderr).contains("or allow large runs (`--allow-large`)"),
                "{}",
                text(&r.stderr)
            );
            let r = bin().args(["check", p, "--allow-large"]).output().unwrap();
            assert_eq!(r.status.code(), Some(0), "{file}: {}", text(&r.stderr));
            assert!(text(&r.stdout).contains("cost: "), "{file}");
        }
    }
}

/// Input paths that are not regular files (a device that never ends, a FIFO no one writes,
/// a directory), a file above the size cap and a file that is not UTF-8: refused at once, as
/// the scenario and as the vehicle or aero file it names, with the file and the fix.
#[cfg(unix)]
#[test]
fn input_files_must_be_small_regular_text_files() {
    let dir = temp("inputs");
    let fifo = dir.join("fifo.ron");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let big = dir.join("big.ron");
    File::create(&big)
        .unwrap()
        .set_len(rlv_files::MAX_INPUT_BYTES + 1)
        .unwrap();
    let latin1 = dir.join("latin1.ron");
    std::fs::write(&latin1, b"Scenario(\n  name: \"caf\xe9\",\n").unwrap();
    let fifo = fifo.to_str().unwrap();
    let (big, latin1) = (big.to_str().unwrap(), latin1.to_str().unwrap());
    let d = dir.to_str().unwrap();
    let inputs = [
        ("/dev/zero", "it is a character device, not a regular file"),
        (
            "/dev/urandom",
            "it is a character device, not a regular file",
        ),
        (fifo, "it is a FIFO, not a regular file"),
        (d, "it is a directory, not a regular file"),
        (big, "it has more than 16777216 bytes (16 MiB), the limit"),
        (latin1, "byte 22 (line 2, column 13) is not UTF-8 text"),
    ];
    for (path, words) in inputs {
        // The scenario's own text is read by the RON reader, which locates a byte that is not
        // UTF-8 at its line, column and field.
        let scenario = match path == latin1 {
            true => format!(
                "{path}:2:13: field `name`: byte 0xE9 (offset 22) is not UTF-8; save the file as UTF-8 text"
            ),
            false => format!("{path}: cannot read the scenario: {words}"),
        };
        let mut cases = vec![(path.to_owned(), scenario)];
        for (field, line) in [
            ("vehicle", format!("    vehicle: File(\"{path}\"),\n")),
            ("aero", format!("    aero: File(\"{path}\"),\n")),
        ] {
            let p = dir.join(format!("{field}-{}.ron", cases.len()));
            let t = paper().replacen("    initial:", &format!("{line}    initial:"), 1);
            std::fs::write(&p, t).unwrap();
            let p = p.to_str().unwrap().to_owned();
            let expected = format!("{p}: field `{field}`: cannot read {path}: {words}");
            cases.push((p, expected));
        }
        for (scenario, expected) in cases {
            let mut c = bin();
            c.args(["check", &scenario]);
            let o = output_within(c, WATCHDOG, &scenario);
            let stderr = text(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{scenario}: {stderr}");
            assert!(
                stderr.contains(&expected),
                "expected `{expected}` in {stderr}"
            );
        }
    }
}

/// Starts a long run in `dir` and sends `signal` once its trajectory is being written.
fn interrupted_run(dir: &Path, signal: &str) -> (ExitStatus, PathBuf) {
    // A run far too long to end before the signal (25 h simulated): the signal, sent once the
    // trajectory holds its first rows, always lands in the middle of the run.
    let scen = short_scenario(dir, "90000.0");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // The outputs of an earlier run are removed first, whatever happens next.
    std::fs::write(out.join("summary.json"), "{\"completed\": true}\n").unwrap();
    std::fs::write(out.join("trajectory.csv"), "stale\n").unwrap();
    let child = bin()
        .args([
            "run",
            scen.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--allow-large",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut child = child;
    let prefix = format!(".trajectory.csv.{}.", child.id());
    let temp_csv = || {
        std::fs::read_dir(&out)
            .ok()?
            .flatten()
            .find(|e| e.file_name().to_string_lossy().starts_with(&prefix))
            .map(|e| e.path())
    };
    // The event: the trajectory's temporary file holds its first rows.
    while temp_csv()
        .and_then(|p| std::fs::metadata(p).ok())
        .is_none_or(|m| m.len() < 20_000)
    {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before it wrote its first rows");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(
        !out.join("summary.json").exists(),
        "the stale summary is removed"
    );
    let sent = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    (wait_at_most(child, WATCHDOG, signal), out)
}

/// SIGINT and SIGTERM mid-run: exit 130 or 143, the trajectory up to the stop in whole rows,
/// the summary saying the run did not complete and why.
#[cfg(unix)]
#[test]
fn a_signal_stops_the_run_and_keeps_what_was_computed() {
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let dir = temp(&format!("signal-{signal}"));
        let (status, out) = interrupted_run(&dir, signal);
        assert_eq!(status.code(), Some(code), "SIG{signal}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["completed"], false);
        let stop = summary["stop"]["message"].as_str().unwrap();
        assert!(
            stop.starts_with(&format!("interrupted by SIG{signal} at t = ")),
            "{stop}"
        );
        let samples = summary["samples"].as_u64().unwrap();
        assert!(samples > 10 && samples < 90_000_000, "{samples}");
        let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
        assert!(csv.ends_with('\n'));
        let mut lines = csv.lines();
        let columns = lines.next().unwrap().split(',').count();
        assert!(columns > 40);
        let mut rows = 0;
        for line in lines {
            assert_eq!(line.split(',').count(), columns, "{line}");
            rows += 1;
        }
        // Every 10th sample is a row, up to and including the last one run.
        assert_eq!(rows, samples.div_ceil(10), "SIG{signal}");
        let names: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 2, "no temporary file is left: {names:?}");
    }
}

/// A second run into a folder another holds is refused at once with the holder's process id,
/// and writes nothing; the orphan temporary file of a killed run is removed by the next run.
#[test]
fn a_run_into_a_folder_in_use_is_refused_with_its_holder() {
    let dir = temp("in-use");
    let scen = short_scenario(&dir, "0.1");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let held = rlv_files::FolderLock::acquire(
        &out,
        rlv_files::LockMode::Exclusive,
        "rlv-sim run other.ron",
    )
    .unwrap();
    let args = [
        "run",
        scen.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let o = output_within(
        {
            let mut c = bin();
            c.args(args);
            c
        },
        WATCHDOG,
        "a run into a held folder",
    );
    let stderr = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    let holder = format!("in use by process {}", std::process::id());
    assert!(
        stderr.contains(&holder) && stderr.contains("other.ron"),
        "{stderr}"
    );
    assert!(!out.join("summary.json").exists());
    drop(held);
    let orphan = out.join(".trajectory.csv.1.00000000000000ff.tmp");
    std::fs::write(&orphan, "half").unwrap();
    let o = output_within(
        {
            let mut c = bin();
            c.args(args);
            c
        },
        WATCHDOG,
        "a run into a free folder",
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(out.join("summary.json").is_file() && !orphan.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
