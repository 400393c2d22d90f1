//! The sources stay small and typed: no file over 600 lines, the run's own library small, no
//! error that is only a string in a public signature.

use std::path::{Path, PathBuf};

use workspace_tests::root;

/// The most lines a source file may have: past it a file usually holds more than one idea.
const MAX_LINES: usize = 600;

/// Generated files exempt from [`MAX_LINES`] (none today; a generator's output is named here
/// with the command that writes it).
const GENERATED: [&str; 0] = [];

/// The most lines of the `rlv-sim` library (`crates/rlv-sim/src`): the run, its metrics, the
/// summary's schema and the run's budget, nothing else.
const RLV_SIM_MAX_LINES: usize = 3000;

/// Every file with one of the `extensions` under `dir`, except build output.
fn files_with(dir: &Path, extensions: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let p = entry.unwrap().path();
        let name = p.file_name().unwrap_or_default().to_string_lossy();
        if p.is_dir() && name != "target" && !name.starts_with('.') {
            files_with(&p, extensions, out);
        } else if p
            .extension()
            .is_some_and(|e| extensions.iter().any(|x| e == *x))
        {
            out.push(p);
        }
    }
}

/// Every `.rs` file under `dir`, except build output.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    files_with(dir, &["rs"], out);
}

/// The workspace's Rust sources (the crates, xtask, the workspace tests, the Python package's
/// extension, the outside examples, workspace-hack).
fn workspace_sources() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in [
        "crates",
        "xtask",
        "tests",
        "python",
        "examples",
        "workspace-hack",
    ] {
        rust_files(&root().join(dir), &mut files);
    }
    files.sort();
    files
}

/// The workspace's Python sources (the package, its tests, the examples, the test helpers).
fn python_sources() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["python", "examples", "tests"] {
        files_with(&root().join(dir), &["py"], &mut files);
    }
    files.sort();
    files
}

fn lines(p: &Path) -> usize {
    std::fs::read_to_string(p).unwrap().lines().count()
}

fn relative(p: &Path) -> String {
    p.strip_prefix(root()).unwrap_or(p).display().to_string()
}

#[test]
fn no_source_file_is_over_600_lines() {
    let mut files = workspace_sources();
    assert!(files.len() > 100, "{} files found", files.len());
    let python = python_sources();
    assert!(python.len() > 3, "{} Python files found", python.len());
    files.extend(python);
    let long: Vec<String> = files
        .iter()
        .filter(|p| !GENERATED.contains(&relative(p).as_str()))
        .filter(|p| lines(p) > MAX_LINES)
        .map(|p| format!("{} ({} lines)", relative(p), lines(p)))
        .collect();
    assert!(
        long.is_empty(),
        "source files over {MAX_LINES} lines (split them by idea): {long:#?}"
    );
}

#[test]
fn the_rlv_sim_library_stays_small() {
    let mut files = Vec::new();
    rust_files(&root().join("crates/rlv-sim/src"), &mut files);
    let total: usize = files.iter().map(|p| lines(p)).sum();
    assert!(
        total < RLV_SIM_MAX_LINES,
        "crates/rlv-sim/src has {total} lines, more than {RLV_SIM_MAX_LINES}: \
         what is not the run, its metrics, the summary or the budget belongs in another crate"
    );
    assert!(total > 500, "{total} lines: the library was not found");
}

/// The public signatures of `text` whose error is a `String`: `pub fn … -> Result<…, String>`
/// (across lines), and `type Error = String` of a public conversion.
fn string_errors(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("pub fn ") {
        let tail = &rest[i..];
        let end = tail.find(['{', ';']).unwrap_or(tail.len());
        let signature: String = tail[..end].split_whitespace().collect::<Vec<_>>().join(" ");
        let error = signature
            .split("->")
            .nth(1)
            .and_then(|ret| ret.trim().strip_prefix("Result<"))
            .and_then(|args| generic_arguments(args).get(1).cloned());
        if error.as_deref() == Some("String") {
            found.push(signature.clone());
        }
        rest = &tail[end.max(1)..];
    }
    found.extend(
        text.lines()
            .filter(|l| l.trim_start().starts_with("type Error = String"))
            .map(|l| l.trim().to_owned()),
    );
    found
}

/// The top-level arguments of a generic list that starts at `args` (after its `<`), up to its
/// closing `>`: `Vec<u8>, String> {` gives `["Vec<u8>", "String"]`.
fn generic_arguments(args: &str) -> Vec<String> {
    let (mut depth, mut current, mut out) = (0usize, String::new(), Vec::new());
    for c in args.chars() {
        match c {
            '<' | '(' | '[' => depth += 1,
            '>' | ')' | ']' if depth == 0 => break,
            '>' | ')' | ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(current.trim().to_owned());
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    out.push(current.trim().to_owned());
    out
}

#[test]
fn no_public_signature_has_a_string_error() {
    let mut found = Vec::new();
    // This file names the patterns it looks for.
    let this = root().join("tests/workspace/sources.rs");
    for p in workspace_sources().into_iter().filter(|p| *p != this) {
        let text = std::fs::read_to_string(&p).unwrap();
        found.extend(
            string_errors(&text)
                .into_iter()
                .map(|s| format!("{}: {s}", relative(&p))),
        );
    }
    assert!(
        found.is_empty(),
        "errors that are only text (give each failure a variant with its data): {found:#?}"
    );
}

#[test]
fn a_string_error_is_found_across_lines() {
    // Written with `PUB` so that this file does not hold the signatures it tests.
    let text = "PUB fn a(x: u8) -> Result<u8, Error> {}\n\
                PUB fn b(\n    x: u8,\n) -> Result<Vec<u8>, String> {\n}\n\
                PUB fn c() -> Result<BTreeMap<String, String>> {}\n\
                impl TryFrom<u8> for X {\n    type Error = String;\n}\n\
                fn private() -> Result<(), String> {}\n"
        .replace("PUB", "pub");
    assert_eq!(
        string_errors(&text),
        [
            "pub fn b( x: u8, ) -> Result<Vec<u8>, String>",
            "type Error = String;"
        ]
    );
}
