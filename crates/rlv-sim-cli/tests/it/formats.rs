//! `rlv-sim run --format`: the trajectory files the command writes.

use crate::common::{scenarios, temp};

/// Each `--format` writes the files it names and `summary.json`; an unknown one is a usage
/// error that lists the formats.
#[test]
fn the_command_writes_the_formats_asked_for() {
    let dir = temp("cli");
    let text = std::fs::read_to_string(scenarios().join("paper.ron"))
        .unwrap()
        .replace("duration_s: 40.0", "duration_s: 0.5");
    let scenario = dir.join("short.ron");
    std::fs::write(&scenario, text).unwrap();
    let cases: [(&[&str], bool, bool); 5] = [
        (&[], true, false),
        (&["--format", "csv"], true, false),
        (&["--format", "parquet"], false, true),
        (&["--format", "both"], true, true),
        (&["--format", "none"], false, false),
    ];
    for (k, (flags, csv, parquet)) in cases.into_iter().enumerate() {
        let out = dir.join(format!("out{k}"));
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
            .arg("run")
            .arg(&scenario)
            .arg("--out")
            .arg(&out)
            .args(flags)
            .output()
            .unwrap();
        assert!(status.status.success(), "{flags:?}: {status:?}");
        let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
        assert!(
            summary.contains("\"completed\": true"),
            "{flags:?}: {summary}"
        );
        assert_eq!(out.join("trajectory.csv").exists(), csv, "{flags:?}");
        assert_eq!(
            out.join("trajectory.parquet").exists(),
            parquet,
            "{flags:?}"
        );
        if parquet {
            let file = std::fs::File::open(out.join("trajectory.parquet")).unwrap();
            let reader = parquet::file::reader::SerializedFileReader::new(file).unwrap();
            let groups: Vec<i64> = parquet::file::reader::FileReader::metadata(&reader)
                .row_groups()
                .iter()
                .map(|g| g.num_rows())
                .collect();
            assert_eq!(groups, [50], "{flags:?}");
        }
    }
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
        .arg("run")
        .arg(&scenario)
        .args(["--out", "unused", "--format", "xlsx"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("xlsx") && stderr.contains("parquet"),
        "{stderr}"
    );
}
