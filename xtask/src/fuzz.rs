//! `cargo xtask fuzz`: mutation testing of the four file parsers, in-process, on stable Rust.
//!
//! Each input is a seed file (the full scenarios in `scenarios/`, the vehicle in
//! `crates/rlv-dynamics/data/`, a small database cut from `crates/rlv-aero/data/`'s, whose
//! 1.7 MB would make each parse cost milliseconds, and the campaigns in `scenarios/campaigns/`)
//! changed by a few structure-aware edits: tokens deleted, duplicated, swapped or truncated
//! after; numbers replaced by special values (NaN, infinities, −0, 1e308, 5e-324, 2⁵³, integers
//! beyond 64 bits, `1e99999`, …); punctuation inserted; names replaced by long ones; values
//! nested deeply; bytes that are not UTF-8; tokens spliced from another seed. Each input goes
//! through the same parse and checks a user's file does ([`Target::check`]) under
//! `catch_unwind`, and must either be accepted or be refused with a message that carries a
//! location (`file:line:column`, or the file and a field) and is of bounded length.
//!
//! A campaign input is parsed as a file beside the campaign seeds, so the scenario files it
//! names are the real ones (an edited path is refused as a file that cannot be read, under its
//! field `scenarios[i]`), and checked against those designs as `rlv-sim check` does, short of
//! building and running them at the ends of each dispersion ([`check_campaign`]).
//!
//! Deterministic: input `i` of seed `s` is the same bytes on every machine (SplitMix64, seeded
//! from `s` and `i`). A failing input is written to the failures directory; once fixed, it goes
//! into `tests/fuzz-corpus/<target>/`, which the test `the_regression_corpus_passes` replays
//! on every `cargo test`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use cascade_core::fmt::chain;
use rlv_aero::database::{AeroDatabaseFile, AxisFile, TableFile};
use rlv_aero::ron_text;
use rlv_campaign::{CampaignError, Prepared};
use rlv_dynamics::Vehicle;
use rlv_scenario::{AeroSource, VehicleSource};
use rlv_sim::Scenario;

/// The name every input is parsed under (it starts every located message); a campaign input
/// is parsed as this file in the campaign seeds' folder ([`Target::file`]).
const FILE: &str = "fuzz.ron";

/// The longest message a rejection may print, in characters (input is echoed cut short).
const MAX_MESSAGE: usize = 2000;

mod mutate;

use mutate::{mutate, Rng};

/// The inputs of one CI run.
pub const CI_INPUTS: u64 = 100_000;

/// The folder of the campaign seeds, relative to the workspace root: a campaign input's
/// scenario files are looked up from there.
const CAMPAIGNS: &str = "scenarios/campaigns";

/// The number of targets.
const TARGETS: usize = Target::ALL.len();

/// A parser under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// `Scenario::from_ron` and `Scenario::build`.
    Scenario,
    /// `Vehicle::from_ron` (parse and physical checks).
    Vehicle,
    /// `TableSet::from_ron` (parse and table checks).
    Aero,
    /// `Prepared::check`: the campaign parsed and checked against its designs, without the
    /// runs at the ends of each dispersion.
    Campaign,
}

impl Target {
    /// Every target, in the order inputs cycle through them.
    pub const ALL: [Target; 4] = [
        Target::Scenario,
        Target::Vehicle,
        Target::Aero,
        Target::Campaign,
    ];

    /// The folder name of the target's corpus.
    pub fn name(self) -> &'static str {
        match self {
            Target::Scenario => "scenario",
            Target::Vehicle => "vehicle",
            Target::Aero => "aero",
            Target::Campaign => "campaign",
        }
    }

    /// The name an input is parsed under: [`FILE`], in the folder `campaigns` for a campaign
    /// (whose scenario files are found from there).
    pub fn file(self, campaigns: &Path) -> String {
        match self {
            Target::Campaign => campaigns.join(FILE).display().to_string(),
            _ => FILE.to_owned(),
        }
    }

    /// Parses and checks `bytes` as a file of this kind (a campaign as the file `fuzz.ron` of
    /// the folder `campaigns`): `Ok` if accepted, the refusal (the loader's own error) if
    /// refused.
    pub fn check(self, bytes: &[u8], campaigns: &Path) -> Result<(), Refusal> {
        let file = self.file(campaigns);
        let text = ron_text::utf8(bytes).map_err(|e| Refusal::Text(e.in_file(file.as_str())))?;
        match self {
            Target::Scenario => check_scenario(text),
            Target::Vehicle => Vehicle::from_ron(FILE, text)
                .map(drop)
                .map_err(Refusal::Vehicle),
            Target::Aero => rlv_aero::TableSet::from_ron(FILE, text)
                .map(drop)
                .map_err(|e| Refusal::Aero(Box::new(e))),
            Target::Campaign => {
                check_campaign(&file, text).map_err(|e| Refusal::Campaign(Box::new(e)))
            }
        }
    }
}

/// Why a loader refused an input: its own error.
#[derive(Debug, thiserror::Error)]
pub enum Refusal {
    /// The bytes are not UTF-8 text.
    #[error(transparent)]
    Text(ron_text::ParseError),
    /// The scenario loader refused it.
    #[error(transparent)]
    Scenario(rlv_scenario::ScenarioError),
    /// The vehicle loader refused it.
    #[error(transparent)]
    Vehicle(rlv_dynamics::DynamicsError),
    /// The aerodynamic database loader refused it.
    #[error(transparent)]
    Aero(Box<rlv_aero::DatabaseError>),
    /// The campaign check refused it.
    #[error(transparent)]
    Campaign(Box<rlv_campaign::CampaignError>),
}

/// A campaign is parsed and checked against its designs ([`Prepared::check`], its scenario
/// files relative to `file`'s folder) as `rlv-sim check` does, without building and running
/// each design at the ends of each dispersion (half a second per shipped campaign): each
/// dispersion's field is only set to the ends of its distribution in each design.
fn check_campaign(file: &str, text: &str) -> Result<(), CampaignError> {
    Prepared::check(Path::new(file), text, false).map(drop)
}

/// A scenario is parsed, then built (the checks between fields, the vehicle, the blocks and
/// the plant). A scenario naming files is only parsed: the fuzzer reads no file. The default
/// tables are swapped for the polynomials they were generated from before the build, so that
/// an input does not re-parse the 1.7 MB database (the aero target covers that parser).
fn check_scenario(text: &str) -> Result<(), Refusal> {
    let mut s = Scenario::from_ron(FILE, text).map_err(Refusal::Scenario)?;
    if matches!(s.vehicle, VehicleSource::File(_)) || matches!(s.aero, AeroSource::File(_)) {
        return Ok(());
    }
    if s.aero == AeroSource::WingedConeTables {
        s.aero = AeroSource::WingedConePolynomials;
    }
    s.build(FILE, Path::new("."))
        .map(drop)
        .map_err(Refusal::Scenario)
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
pub fn judge(target: Target, bytes: &[u8], campaigns: &Path) -> Verdict {
    match catch_unwind(AssertUnwindSafe(|| target.check(bytes, campaigns))) {
        Ok(Ok(())) => Verdict::Accepted,
        Ok(Err(refusal)) => match unlocated(&chain(&refusal), &target.file(campaigns), bytes) {
            None => Verdict::Rejected,
            Some(why) => Verdict::Failed(format!(
                "{why}: {}",
                ron_text::shorten_runs(&chain(&refusal))
            )),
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

/// Why a refusal's message is not acceptable, if it is not: it must name the `file`, then a
/// line and column inside the input or a field (or table, or a campaign's dispersion by its
/// name), and be at most [`MAX_MESSAGE`] characters long.
fn unlocated(message: &str, file: &str, bytes: &[u8]) -> Option<&'static str> {
    if message.chars().count() > MAX_MESSAGE {
        return Some("message too long");
    }
    let Some(rest) = message.strip_prefix(file) else {
        return Some("the message does not start with the file");
    };
    if let Some((line, _column)) = line_column_prefix(rest) {
        let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
        return (line == 0 || line > lines).then_some("line outside the input");
    }
    let named = rest.starts_with(": dispersion `")
        || rest.starts_with(": ")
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

/// The seed files of every target, and where a campaign input's scenario files are.
pub struct Seeds {
    /// The texts of each target's seeds, in [`Target::ALL`] order.
    pub files: [Vec<String>; TARGETS],
    /// The folder of the campaign seeds.
    pub campaigns: PathBuf,
}

/// The seeds of each target.
pub fn seeds(root: &Path) -> Result<Seeds> {
    // The full scenario files: a layer (`base: …`) names another file, which the fuzzer does
    // not read (the layers' own tests cover their parse).
    let mut scenarios = Vec::new();
    for dir in ["scenarios", "scenarios/gain-study", "scenarios/realistic"] {
        let dir = root.join(dir);
        scenarios.extend(
            read_all(&dir)?
                .into_iter()
                .filter(|text| rlv_scenario::layers::bases(&dir.join("seed.ron"), text).is_empty()),
        );
    }
    let vehicles = read_all(&root.join("crates/rlv-dynamics/data"))?;
    let campaigns = root.join(CAMPAIGNS);
    let campaign_seeds = read_all(&campaigns)?;
    if scenarios.is_empty() || vehicles.is_empty() || campaign_seeds.is_empty() {
        bail!("no seed files under scenarios/, crates/rlv-dynamics/data/ or {CAMPAIGNS}/");
    }
    Ok(Seeds {
        files: [scenarios, vehicles, vec![small_database()?], campaign_seeds],
        campaigns,
    })
}

/// The texts of the `.ron` files of a folder, in [`ron_files`] order.
fn read_all(dir: &Path) -> Result<Vec<String>> {
    ron_files(dir)?
        .iter()
        .map(|path| std::fs::read_to_string(path).with_context(|| path.display().to_string()))
        .collect()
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
    pub accepted: [u64; TARGETS],
    /// Inputs refused with a located message, per target.
    pub rejected: [u64; TARGETS],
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
fn input(seeds: &Seeds, seed: u64, index: u64) -> (Target, Vec<u8>) {
    let t = (index % TARGETS as u64) as usize;
    let mut rng = Rng::new(seed, index);
    let files = &seeds.files[t];
    let base = rng.pick(files).clone();
    (Target::ALL[t], mutate(&mut rng, &base, files))
}

/// Judges the inputs `range` of `seed`.
fn fuzz(seeds: &Seeds, seed: u64, range: std::ops::Range<u64>) -> Tally {
    let mut tally = Tally::default();
    for index in range {
        let (target, bytes) = input(seeds, seed, index);
        let t = target as usize;
        match judge(target, &bytes, &seeds.campaigns) {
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
    /// message, passes: no panic, and a located message if refused. A campaign's scenario
    /// files are looked up from the campaign seeds' folder, as a fuzzed campaign's are.
    #[test]
    fn the_regression_corpus_passes() {
        let corpus = root().join("tests/fuzz-corpus");
        let campaigns = root().join(CAMPAIGNS);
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
                let verdict = judge(target, &bytes, &campaigns);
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
        for (target, files) in Target::ALL.iter().zip(&seeds.files) {
            for text in files {
                assert_eq!(
                    judge(*target, text.as_bytes(), &seeds.campaigns),
                    Verdict::Accepted,
                    "{target:?}"
                );
            }
        }
        let small = &seeds.files[Target::Aero as usize][0];
        assert!(small.len() < 40_000, "{}", small.len());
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
                "fuzz.ron: dispersion `seed` on design `paper`: the value 0.5: whole",
                b"",
                None,
            ),
            (
                "fuzz.ron: the dispersion `seed`",
                b"",
                Some("no line, column or field"),
            ),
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
            assert_eq!(unlocated(message, FILE, bytes), *expected, "{message}");
        }
        let long = format!("fuzz.ron:1:1: {}", "x ".repeat(MAX_MESSAGE));
        assert_eq!(unlocated(&long, FILE, b""), Some("message too long"));
        let caught = quietly(|| {
            catch_unwind(|| -> () { panic!("boom") }).map_err(|p| p.downcast_ref::<&str>().copied())
        });
        assert_eq!(caught, Err(Some("boom")));
    }

    /// A short run finds nothing (the full run is `cargo xtask fuzz`, a step of `ci`).
    #[test]
    fn a_short_run_finds_no_failure() {
        let seeds = seeds(&root()).unwrap();
        let tally = quietly(|| fuzz(&seeds, 1, 0..800));
        assert!(tally.failed.is_empty(), "{:?}", tally.failed);
        // The mutations are not all fatal: some inputs of each target are still accepted.
        assert!(
            tally.accepted.iter().all(|&n| n > 0),
            "{:?}",
            tally.accepted
        );
    }
}
