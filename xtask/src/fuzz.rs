//! `cargo xtask fuzz`: mutation testing of the three file parsers, in-process, on stable Rust.
//!
//! Each input is a seed file (the scenarios in `scenarios/`, the vehicle in
//! `crates/rlv-dynamics/data/`, and a small database cut from `crates/rlv-aero/data/`'s, whose
//! 1.7 MB would make each parse cost milliseconds) changed by a few structure-aware edits:
//! tokens deleted, duplicated, swapped or truncated after; numbers replaced by special values
//! (NaN, infinities, −0, 1e308, 5e-324, 2⁵³, integers beyond 64 bits, `1e99999`, …);
//! punctuation inserted; names replaced by long ones; values nested deeply; bytes that are not
//! UTF-8; tokens spliced from another seed. Each input goes through the same parse and checks a
//! user's file does ([`Target::check`]) under `catch_unwind`, and must either be accepted or be
//! refused with a message that carries a location (`file:line:column`, or the file and a
//! field) and is of bounded length.
//!
//! Deterministic: input `i` of seed `s` is the same bytes on every machine (SplitMix64, seeded
//! from `s` and `i`). A failing input is written to the failures directory; once fixed, it goes
//! into `tests/fuzz-corpus/<target>/`, which the test `the_regression_corpus_passes` replays
//! on every `cargo test`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use rlv_aero::database::{AeroDatabaseFile, AxisFile, TableFile};
use rlv_aero::ron_text;
use rlv_dynamics::Vehicle;
use rlv_scenario::{AeroSource, VehicleSource};
use rlv_sim::Scenario;

/// The name every input is parsed under (it starts every located message).
const FILE: &str = "fuzz.ron";

/// The longest message a rejection may print, in characters (input is echoed cut short).
const MAX_MESSAGE: usize = 2000;

/// The inputs of one CI run.
pub const CI_INPUTS: u64 = 100_000;

/// A parser under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// `Scenario::from_ron` and `Scenario::build`.
    Scenario,
    /// `Vehicle::from_ron` (parse and physical checks).
    Vehicle,
    /// `TableSet::from_ron` (parse and table checks).
    Aero,
}

impl Target {
    /// Every target, in the order inputs cycle through them.
    pub const ALL: [Target; 3] = [Target::Scenario, Target::Vehicle, Target::Aero];

    /// The folder name of the target's corpus.
    pub fn name(self) -> &'static str {
        match self {
            Target::Scenario => "scenario",
            Target::Vehicle => "vehicle",
            Target::Aero => "aero",
        }
    }

    /// Parses and checks `bytes` as a file of this kind: `Ok` if accepted, the full message
    /// (with its causes) if refused.
    pub fn check(self, bytes: &[u8]) -> Result<(), String> {
        let text = ron_text::utf8(bytes).map_err(|e| format!("{FILE}:{e}"))?;
        match self {
            Target::Scenario => check_scenario(text),
            Target::Vehicle => Vehicle::from_ron(FILE, text)
                .map(drop)
                .map_err(|e| chain(&e)),
            Target::Aero => rlv_aero::TableSet::from_ron(FILE, text)
                .map(drop)
                .map_err(|e| chain(&e)),
        }
    }
}

/// A scenario is parsed, then built (the checks between fields, the vehicle, the blocks and
/// the plant). A scenario naming files is only parsed: the fuzzer reads no file. The default
/// tables are swapped for the polynomials they were generated from before the build, so that
/// an input does not re-parse the 1.7 MB database (the aero target covers that parser).
fn check_scenario(text: &str) -> Result<(), String> {
    let mut s = Scenario::from_ron(FILE, text).map_err(|e| chain(&e))?;
    if matches!(s.vehicle, VehicleSource::File(_)) || matches!(s.aero, AeroSource::File(_)) {
        return Ok(());
    }
    if s.aero == AeroSource::WingedConeTables {
        s.aero = AeroSource::WingedConePolynomials;
    }
    s.build(FILE, Path::new("."))
        .map(drop)
        .map_err(|e| chain(&e))
}

/// An error and its causes, as the command line prints them.
fn chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        out += &format!(": {c}");
        cause = c.source();
    }
    out
}

/// What one input did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Parsed and checked without error.
    Accepted,
    /// Refused with a located, bounded message.
    Rejected,
    /// A panic, or a refusal without a location or with an unbounded message.
    Failed(String),
}

/// Runs one input through `target` and judges the outcome.
pub fn judge(target: Target, bytes: &[u8]) -> Verdict {
    match catch_unwind(AssertUnwindSafe(|| target.check(bytes))) {
        Ok(Ok(())) => Verdict::Accepted,
        Ok(Err(message)) => match unlocated(&message, bytes) {
            None => Verdict::Rejected,
            Some(why) => Verdict::Failed(format!("{why}: {}", ron_text::shorten_runs(&message))),
        },
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Verdict::Failed(format!("panicked: {what}"))
        }
    }
}

/// Why a refusal's message is not acceptable, if it is not: it must name the file, then a
/// line and column inside the input or a field (or table), and be at most [`MAX_MESSAGE`]
/// characters long.
fn unlocated(message: &str, bytes: &[u8]) -> Option<&'static str> {
    if message.chars().count() > MAX_MESSAGE {
        return Some("message too long");
    }
    let Some(rest) = message.strip_prefix(FILE) else {
        return Some("the message does not start with the file");
    };
    if let Some((line, _column)) = line_column_prefix(rest) {
        let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
        return (line == 0 || line > lines).then_some("line outside the input");
    }
    let named = rest.starts_with(": ")
        && (rest.contains("field `") || rest.contains("table `") || rest.contains("fields `"));
    (!named).then_some("no line, column or field")
}

/// `(line, column)` of a message that continues `:LINE:COLUMN: `.
fn line_column_prefix(rest: &str) -> Option<(usize, usize)> {
    let mut parts = rest.strip_prefix(':')?.splitn(3, ':');
    let line = parts.next()?.parse().ok()?;
    let column: usize = parts.next()?.parse().ok()?;
    parts.next()?.starts_with(' ').then_some((line, column))
}

/// SplitMix64: a small, portable, seeded generator (the fuzzer's only source of choices).
struct Rng(u64);

impl Rng {
    /// The generator of input `index` under `seed`.
    fn new(seed: u64, index: u64) -> Self {
        let mut r = Rng(seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        r.next();
        r
    }

    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n` > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Numbers that probe the edges of every range check and of the number parser.
const SPECIAL_NUMBERS: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "-1",
    "-1.0",
    "1e308",
    "1.7976931348623157e308",
    "-1e308",
    "5e-324",
    "2.2250738585072014e-308",
    "9007199254740992",
    "9007199254740993",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "340282366920938463463374607431768211456",
    "99999999999999999999999999999999999999999999",
    "1e99999",
    "-1e99999",
    "1e-99999",
    "0x10",
    "1_000",
    "1.",
    ".5",
    "1e",
    "+1",
    "--1",
];

/// Punctuation and fragments that break the syntax.
const FRAGMENTS: &[&str] = &[
    ",", ":", "(", ")", "[", "]", "{", "}", "\"", "//", "/*", "'", "#", "r#\"", "Some(", "None",
    "true", "()", ",,",
];

/// Byte sequences that are not UTF-8: a lone continuation byte, an overlong encoding, a
/// surrogate, a byte that never occurs, and a sequence cut short.
const NOT_UTF8: &[&[u8]] = &[
    b"\x80",
    b"\xC0\x80",
    b"\xED\xA0\x80",
    b"\xFF",
    b"\xE2\x82",
    b"\xF4\x90\x80\x80",
];

/// The tokens of a seed: comments, strings, words and numbers, whitespace, single characters.
fn tokenize(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let n = token_len(rest);
        out.push(&rest[..n]);
        rest = &rest[n..];
    }
    out
}

/// The byte length of the token `s` starts with.
fn token_len(s: &str) -> usize {
    if let Some(body) = s.strip_prefix("//") {
        return 2 + body.find('\n').unwrap_or(body.len());
    }
    if let Some(body) = s.strip_prefix('"') {
        let mut escaped = false;
        for (i, c) in body.char_indices() {
            match c {
                '\\' if !escaped => escaped = true,
                '"' if !escaped => return i + 2,
                _ => escaped = false,
            }
        }
        return s.len();
    }
    let class = |c: char| -> u8 {
        if c.is_whitespace() {
            0
        } else if c.is_alphanumeric() || matches!(c, '_' | '.' | '+' | '-') {
            1
        } else {
            2
        }
    };
    let first = s.chars().next().map_or(2, class);
    if first == 2 {
        return s.chars().next().map_or(1, char::len_utf8);
    }
    s.find(|c| class(c) != first).unwrap_or(s.len())
}

/// Whether a token is significant (not whitespace or a comment).
fn significant(t: &[u8]) -> bool {
    !t.is_empty() && !t[0].is_ascii_whitespace() && !t.starts_with(b"//")
}

/// One input: `seed` changed by one to four edits.
fn mutate(rng: &mut Rng, seed: &str, seeds: &[String]) -> Vec<u8> {
    let mut tokens: Vec<Vec<u8>> = tokenize(seed)
        .iter()
        .map(|t| t.as_bytes().to_vec())
        .collect();
    for _ in 0..=rng.below(4) {
        edit(rng, &mut tokens, seeds);
    }
    tokens.concat()
}

/// The index of a significant token (or 0 when there is none).
fn any_token(rng: &mut Rng, tokens: &[Vec<u8>]) -> usize {
    for _ in 0..16 {
        let k = rng.below(tokens.len().max(1));
        if tokens.get(k).is_some_and(|t| significant(t)) {
            return k;
        }
    }
    0
}

/// The index of a number token, if one is found quickly.
fn number_token(rng: &mut Rng, tokens: &[Vec<u8>]) -> Option<usize> {
    (0..32).map(|_| rng.below(tokens.len().max(1))).find(|&k| {
        tokens
            .get(k)
            .and_then(|t| t.first())
            .is_some_and(|b| b.is_ascii_digit() || *b == b'-')
    })
}

/// One structure-aware edit.
fn edit(rng: &mut Rng, tokens: &mut Vec<Vec<u8>>, seeds: &[String]) {
    if tokens.is_empty() {
        tokens.push(rng.pick(FRAGMENTS).as_bytes().to_vec());
        return;
    }
    let k = any_token(rng, tokens);
    match rng.below(12) {
        0 => {
            tokens.remove(k);
        }
        1 => tokens.insert(k, tokens[k].clone()),
        2 => {
            let j = any_token(rng, tokens);
            tokens.swap(k, j);
        }
        3 | 4 => {
            let at = number_token(rng, tokens).unwrap_or(k);
            tokens[at] = rng.pick(SPECIAL_NUMBERS).as_bytes().to_vec();
        }
        5 => tokens.insert(k, rng.pick(FRAGMENTS).as_bytes().to_vec()),
        6 => tokens[k] = long_name(rng),
        7 => nest(rng, tokens, k),
        8 => not_utf8(rng, tokens, k),
        9 => tokens.truncate(k),
        10 => {
            let seed: &String = rng.pick(seeds);
            let other = tokenize(seed);
            let t = other[any_significant(rng, &other)];
            tokens[k] = t.as_bytes().to_vec();
        }
        _ => tokens[k] = long_string(rng),
    }
}

/// The index of a significant token of `tokens` (strings).
fn any_significant(rng: &mut Rng, tokens: &[&str]) -> usize {
    (0..16)
        .map(|_| rng.below(tokens.len().max(1)))
        .find(|&k| tokens.get(k).is_some_and(|t| significant(t.as_bytes())))
        .unwrap_or(0)
}

/// A name just past the echo limit, a long one, or (rarely) one of a megabyte.
fn long_name(rng: &mut Rng) -> Vec<u8> {
    let len = *rng.pick(&[1, 64, 65, 1000, 1000, 1000, 1000, 1 << 20]);
    let mut name = vec![b'x'; len];
    name[0] = b'z';
    name
}

/// A string that is long, empty, unclosed, or full of escapes.
fn long_string(rng: &mut Rng) -> Vec<u8> {
    match rng.below(4) {
        0 => b"\"\"".to_vec(),
        1 => b"\"unclosed".to_vec(),
        2 => b"\"\\u{110000}\\x\"".to_vec(),
        _ => {
            let mut s = vec![b'"'];
            s.extend(std::iter::repeat_n(b'y', 5000));
            s.push(b'"');
            s
        }
    }
}

/// Token `k` inside `depth` brackets of one kind.
fn nest(rng: &mut Rng, tokens: &mut [Vec<u8>], k: usize) {
    let depth = *rng.pick(&[2, 8, 63, 64, 65, 129, 1000, 20_000]);
    let (open, close) = *rng.pick(&[(b'(', b')'), (b'[', b']'), (b'{', b'}')]);
    let mut t = vec![open; depth];
    t.extend_from_slice(&tokens[k]);
    t.extend(std::iter::repeat_n(close, depth));
    tokens[k] = t;
}

/// Bytes that are not UTF-8, before, inside or instead of token `k`.
fn not_utf8(rng: &mut Rng, tokens: &mut [Vec<u8>], k: usize) {
    let bad = rng.pick(NOT_UTF8).to_vec();
    let t = &mut tokens[k];
    let at = rng.below(t.len() + 1);
    // Inside a multi-byte character is as good a place as any: it is what a broken file holds.
    t.splice(at..at, bad);
}

/// The seeds of each target, in [`Target::ALL`] order.
pub fn seeds(root: &Path) -> Result<[Vec<String>; 3]> {
    let mut scenarios = Vec::new();
    for dir in ["scenarios", "scenarios/gain-study"] {
        for path in ron_files(&root.join(dir))? {
            scenarios
                .push(std::fs::read_to_string(&path).with_context(|| path.display().to_string())?);
        }
    }
    let mut vehicles = Vec::new();
    for path in ron_files(&root.join("crates/rlv-dynamics/data"))? {
        vehicles.push(std::fs::read_to_string(&path).with_context(|| path.display().to_string())?);
    }
    if scenarios.is_empty() || vehicles.is_empty() {
        bail!("no seed files under scenarios/ or crates/rlv-dynamics/data/");
    }
    Ok([scenarios, vehicles, vec![small_database()?]])
}

/// The `.ron` files of a folder, sorted (so the seeds do not depend on the file system).
fn ron_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    Ok(files)
}

/// The default database cut to the first two breakpoints of each axis: every table, every
/// field and the same syntax as the full file, in a few kilobytes.
pub fn small_database() -> Result<String> {
    let mut db: AeroDatabaseFile = ron::from_str(rlv_aero::WINGED_CONE_DATABASE)
        .context("parsing the default aerodynamic database")?;
    for t in &mut db.tables {
        *t = cut_table(t);
    }
    db.provenance.truncate(2);
    let pretty = ron::ser::PrettyConfig::default().struct_names(true);
    ron::ser::to_string_pretty(&db, pretty).context("writing the small database")
}

/// A table on the first two breakpoints of each of its axes.
fn cut_table(t: &TableFile) -> TableFile {
    const KEEP: usize = 2;
    let dims: Vec<usize> = t.axes.iter().map(|a| a.points.len()).collect();
    let kept: Vec<usize> = dims.iter().map(|&d| d.min(KEEP)).collect();
    let mut values = Vec::new();
    let mut index = vec![0usize; dims.len()];
    loop {
        let flat = index.iter().zip(&dims).fold(0, |acc, (i, d)| acc * d + i);
        values.push(t.values.get(flat).copied().unwrap_or(0.0));
        // Advance the multi-index, last axis fastest.
        let mut axis = dims.len();
        loop {
            if axis == 0 {
                return TableFile {
                    axes: t
                        .axes
                        .iter()
                        .zip(&kept)
                        .map(|(a, &k)| AxisFile {
                            points: a.points[..k].to_vec(),
                            ..a.clone()
                        })
                        .collect(),
                    values,
                    ..t.clone()
                };
            }
            axis -= 1;
            index[axis] += 1;
            if index[axis] < kept[axis] {
                break;
            }
            index[axis] = 0;
        }
    }
}

/// How a fuzzing run went.
#[derive(Debug, Default)]
pub struct Tally {
    /// Inputs accepted, per target.
    pub accepted: [u64; 3],
    /// Inputs refused with a located message, per target.
    pub rejected: [u64; 3],
    /// Failing inputs (index, target, what went wrong).
    pub failed: Vec<(u64, Target, String)>,
}

/// Runs `inputs` inputs of `seed`, writing each failing input to `failures`.
pub fn run(root: &Path, inputs: u64, seed: u64, failures: &Path) -> Result<()> {
    let seeds = seeds(root)?;
    println!("== fuzz: {inputs} inputs, seed {seed}");
    let start = Instant::now();
    let tally = quietly(|| fuzz(&seeds, seed, 0..inputs));
    let elapsed = start.elapsed().as_secs_f64();
    for (i, target) in Target::ALL.iter().enumerate() {
        println!(
            "{:>8}: {} accepted, {} refused with a location",
            target.name(),
            tally.accepted[i],
            tally.rejected[i]
        );
    }
    println!(
        "{inputs} inputs in {elapsed:.1} s ({:.0} inputs/s)",
        inputs as f64 / elapsed.max(1e-9)
    );
    if tally.failed.is_empty() {
        return Ok(());
    }
    std::fs::create_dir_all(failures)
        .with_context(|| format!("creating {}", failures.display()))?;
    for (index, target, why) in &tally.failed {
        let bytes = input(&seeds, seed, *index).1;
        let path = failures.join(format!("{}-{seed}-{index}.ron", target.name()));
        std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))?;
        println!("FAILED {}: {why}", path.display());
    }
    bail!(
        "{} of {inputs} inputs failed; they are in {} (add each, once fixed, to tests/fuzz-corpus/<target>/)",
        tally.failed.len(),
        failures.display()
    )
}

/// Input `index` of `seed`: its target and bytes.
fn input(seeds: &[Vec<String>; 3], seed: u64, index: u64) -> (Target, Vec<u8>) {
    let t = (index % 3) as usize;
    let mut rng = Rng::new(seed, index);
    let base = rng.pick(&seeds[t]).clone();
    (Target::ALL[t], mutate(&mut rng, &base, &seeds[t]))
}

/// Judges the inputs `range` of `seed`.
fn fuzz(seeds: &[Vec<String>; 3], seed: u64, range: std::ops::Range<u64>) -> Tally {
    let mut tally = Tally::default();
    for index in range {
        let (target, bytes) = input(seeds, seed, index);
        let t = target as usize;
        match judge(target, &bytes) {
            Verdict::Accepted => tally.accepted[t] += 1,
            Verdict::Rejected => tally.rejected[t] += 1,
            Verdict::Failed(why) => tally.failed.push((index, target, why)),
        }
    }
    tally
}

/// Runs `f` with the panic message silenced (a panic is caught and reported as a failure).
fn quietly<T>(f: impl FnOnce() -> T) -> T {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let out = f();
    std::panic::set_hook(hook);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        crate::root()
    }

    /// Every file of the committed corpus, which holds inputs that once failed or probe a
    /// message, passes: no panic, and a located message if refused.
    #[test]
    fn the_regression_corpus_passes() {
        let corpus = root().join("tests/fuzz-corpus");
        let mut seen = 0;
        for target in Target::ALL {
            let dir = corpus.join(target.name());
            let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                .map(|e| e.unwrap().path())
                .collect();
            files.sort();
            for path in files {
                let bytes = std::fs::read(&path).unwrap();
                let verdict = judge(target, &bytes);
                assert!(
                    !matches!(verdict, Verdict::Failed(_)),
                    "{}: {verdict:?}",
                    path.display()
                );
                seen += 1;
            }
        }
        assert!(seen >= 10, "only {seen} corpus files");
    }

    /// The seeds themselves are accepted (else every mutation would test only the first
    /// error), and the small database is small.
    #[test]
    fn the_seeds_are_valid_files() {
        let seeds = seeds(&root()).unwrap();
        for (target, files) in Target::ALL.iter().zip(&seeds) {
            for text in files {
                assert_eq!(
                    judge(*target, text.as_bytes()),
                    Verdict::Accepted,
                    "{target:?}"
                );
            }
        }
        assert!(seeds[2][0].len() < 40_000, "{}", seeds[2][0].len());
    }

    /// The same seed gives the same inputs; another seed other inputs.
    #[test]
    fn inputs_are_deterministic() {
        let seeds = seeds(&root()).unwrap();
        let a: Vec<_> = (0..30).map(|i| input(&seeds, 7, i)).collect();
        let b: Vec<_> = (0..30).map(|i| input(&seeds, 7, i)).collect();
        let c: Vec<_> = (0..30).map(|i| input(&seeds, 8, i)).collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    /// The oracle: what counts as a located message, and a caught panic.
    #[test]
    fn the_oracle_refuses_panics_and_unlocated_messages() {
        let cases: &[(&str, &[u8], Option<&str>)] = &[
            (
                "fuzz.ron:3:7: field `x`: expected a number",
                b"a\nb\nc\n",
                None,
            ),
            ("fuzz.ron: field `initial`: outside", b"", None),
            ("fuzz.ron: table `CL_alpha`: missing", b"", None),
            (
                "fuzz.ron:9:1: expected a number",
                b"one line",
                Some("line outside the input"),
            ),
            (
                "fuzz.ron: cannot read",
                b"",
                Some("no line, column or field"),
            ),
            (
                "Expected float",
                b"",
                Some("the message does not start with the file"),
            ),
        ];
        for (message, bytes, expected) in cases {
            assert_eq!(unlocated(message, bytes), *expected, "{message}");
        }
        let long = format!("fuzz.ron:1:1: {}", "x ".repeat(MAX_MESSAGE));
        assert_eq!(unlocated(&long, b""), Some("message too long"));
        let caught = quietly(|| {
            catch_unwind(|| -> () { panic!("boom") }).map_err(|p| p.downcast_ref::<&str>().copied())
        });
        assert_eq!(caught, Err(Some("boom")));
    }

    /// A short run finds nothing (the full run is `cargo xtask fuzz`, a step of `ci`).
    #[test]
    fn a_short_run_finds_no_failure() {
        let seeds = seeds(&root()).unwrap();
        let tally = quietly(|| fuzz(&seeds, 1, 0..600));
        assert!(tally.failed.is_empty(), "{:?}", tally.failed);
        // The mutations are not all fatal: some inputs of each target are still accepted.
        assert!(
            tally.accepted.iter().all(|&n| n > 0),
            "{:?}",
            tally.accepted
        );
    }
}
