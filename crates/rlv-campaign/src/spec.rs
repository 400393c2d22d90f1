//! The campaign file (RON) and its checked preparation.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{CampaignError, DispersionProblem, RunCountError, SpecProblem};
use crate::sample::{Distribution, Sampler, Sampling};
use crate::supplied::Controllers;
use crate::table::{self, MetricPattern};
use rlv_scenario::{FieldPath, OverrideError, Scenario};

mod inputs;
pub mod limits;
mod requirement;
mod retention;

use inputs::sha256_hex;
pub use requirement::Requirement;
pub use retention::Retention;

/// The most runs one campaign may plan.
pub const MAX_RUNS: u32 = 10_000_000;

/// A Monte Carlo campaign: designs (scenario files) run on the same dispersed cases.
///
/// ```ron
/// Campaign(
///     name: "realistic-dispersed",
///     scenarios: ["../realistic/proposed.ron", "../realistic/ndi.ron"],
///     runs: 200,
///     seed: 2026,
///     dispersions: [
///         (name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
///         (name: "noise", path: "devices.seed", distribution: Seed),
///     ],
///     requirements: [
///         Completes(name: "no departure"),
///         AtMost(name: "settles within 5 s", metric: "channels.*.settle_time_s", limit: 5.0),
///     ],
/// )
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Campaign {
    /// The campaign's name (the report's title).
    pub name: String,
    /// What it asks.
    #[serde(default)]
    pub description: String,
    /// The designs: scenario files, relative to the campaign file's folder. Every design runs
    /// every run's dispersed values (a paired comparison); their scenario names must differ.
    pub scenarios: Vec<String>,
    /// The planned run count (1 to 10,000,000); `--runs N` runs the first N of them.
    pub runs: RunCount,
    /// The master seed of every dispersion's stream.
    pub seed: u64,
    /// Plain draws or a Latin hypercube over the planned runs.
    #[serde(default)]
    pub sampling: Sampling,
    /// The dispersed fields.
    #[serde(default)]
    pub dispersions: Vec<Dispersion>,
    /// What a run must meet.
    #[serde(default)]
    pub requirements: Vec<Requirement>,
    /// What is kept of each run besides its row.
    #[serde(default)]
    pub retention: Retention,
}

/// A planned run count, 1 to [`MAX_RUNS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "u64", into = "u32")]
pub struct RunCount(u32);

impl TryFrom<u64> for RunCount {
    type Error = RunCountError;
    fn try_from(runs: u64) -> Result<Self, RunCountError> {
        match u32::try_from(runs) {
            Ok(n) if (1..=MAX_RUNS).contains(&n) => Ok(Self(n)),
            _ => Err(RunCountError { runs }),
        }
    }
}

impl From<RunCount> for u32 {
    fn from(r: RunCount) -> u32 {
        r.0
    }
}

impl RunCount {
    /// The count.
    pub fn get(self) -> u32 {
        self.0
    }
}

/// One dispersed field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dispersion {
    /// The column name (`d.<name>` in the results) and the key of its random stream: renaming a
    /// dispersion changes its values.
    pub name: String,
    /// The scenario field, by path (`initial.beta_deg`, `disturbances.aero_scale[2]`,
    /// `controller.outer_surface.l0`); see [`FieldPath`].
    pub path: String,
    /// Its distribution.
    pub distribution: Distribution,
    /// The designs (scenario names) it applies to; empty: every design. In a campaign file,
    /// leaving `only` out means every design, and `only: []` is refused (it would select
    /// none).
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "designs_named"
    )]
    pub only: Vec<String>,
    /// The dispersion is meant to act on nothing in the designs it applies to (a column of
    /// values kept for comparison, say): without this mark a dispersion whose values all give
    /// the same run of a design is refused ([`crate::effect`]); with it, one that acts in any of
    /// its designs is refused.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub intentionally_inert: bool,
}

/// A dispersion's `only` as written: at least one design (an empty list is not "every
/// design", which is written by leaving `only` out).
fn designs_named<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<String>, D::Error> {
    let names = Vec::<String>::deserialize(d)?;
    if names.is_empty() {
        return Err(serde::de::Error::custom(
            "`only: []` selects no design: name the designs the dispersion applies to, or leave `only` out to apply it to every design",
        ));
    }
    Ok(names)
}

/// A design of a prepared campaign.
#[derive(Debug, Clone)]
pub struct Design {
    /// Its scenario's name.
    pub name: String,
    /// The scenario file as the campaign names it, and resolved.
    pub file: PathBuf,
    /// The scenario as loaded.
    pub scenario: Scenario,
    /// The dispersions (indices into the campaign's) that apply to it.
    pub dispersions: Vec<usize>,
    /// What each of them does to its run, in the order of `dispersions`.
    pub effects: Vec<crate::Effect>,
    /// The coarse-series decimation: samples per series row.
    pub series_every: u64,
    /// Its largest run over the dispersions' supports, and its own ([`Prepared::largest_run`]).
    pub largest_run: limits::LargestRun,
}

/// A campaign checked against its designs: every path exists and accepts the values its
/// distribution can give, every metric pattern matches.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The campaign as read.
    pub campaign: Campaign,
    /// The campaign file.
    pub file: PathBuf,
    /// The designs, in the campaign's order.
    pub designs: Vec<Design>,
    /// Each dispersion's field path.
    pub paths: Vec<FieldPath>,
    /// The summary metrics, in column order (the union over designs).
    pub metrics: Vec<String>,
    /// Each metric's column, by name.
    pub metric_columns: std::collections::HashMap<String, usize>,
    /// Each requirement's metric pattern (`None` for `Completes`).
    pub patterns: Vec<Option<MetricPattern>>,
    /// The pattern ranking the worst runs.
    pub worst_by: MetricPattern,
    /// The uniform numbers.
    pub sampler: Sampler,
    /// SHA-256 of the campaign file and of each scenario file, in that order (hex).
    pub hashes: Vec<(String, String)>,
    /// The controllers the caller supplies for some designs ([`crate::supplied`]; empty: every
    /// design runs its scenario's own).
    pub controllers: Controllers,
}

/// Whether a name may be a column: letters, digits, `_`, `-`, `.`, ` ` (not empty).
fn valid_name(name: &str) -> bool {
    !name.trim().is_empty()
        && name.len() <= 80
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | ' '))
}

/// Whether the file's first item (after comments and blanks) is a `Campaign(...)`: how
/// `rlv-sim check` tells a campaign from a scenario.
pub fn is_campaign_text(text: &str) -> bool {
    let mut rest = text.strip_prefix('\u{feff}').unwrap_or(text);
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("//") {
            rest = r.split_once('\n').map_or("", |(_, r)| r);
        } else if let Some(r) = rest.strip_prefix("/*") {
            rest = r.split_once("*/").map_or("", |(_, r)| r);
        } else if let Some(r) = rest.strip_prefix("#![") {
            rest = r.split_once(']').map_or("", |(_, r)| r);
        } else {
            break;
        }
    }
    rest.strip_prefix("Campaign")
        .is_some_and(|r| r.trim_start().starts_with('('))
}

impl Campaign {
    /// Parses a campaign from RON text; `file` names it in errors (line, column, field).
    pub fn from_ron(file: &str, text: &str) -> Result<Self, CampaignError> {
        rlv_aero::ron_text::from_str(text).map_err(|error| CampaignError::Parse {
            file: file.to_owned(),
            error,
        })
    }

    /// The dispersions' names, in order.
    pub fn dispersion_names(&self) -> Vec<String> {
        self.dispersions.iter().map(|d| d.name.clone()).collect()
    }
}

/// Reads a file within the input limits, as text.
fn read_input(path: &Path) -> Result<(String, Vec<u8>), CampaignError> {
    let bytes = rlv_files::read_bytes(path).map_err(|source| CampaignError::Input {
        file: path.display().to_string(),
        source,
    })?;
    let text = rlv_aero::ron_text::utf8(&bytes)
        .map_err(|error| CampaignError::Parse {
            file: path.display().to_string(),
            error,
        })?
        .to_owned();
    Ok((text, bytes))
}

impl Prepared {
    /// Reads the campaign file and its scenarios and checks everything that can be checked
    /// before a run: names, paths (each dispersion's field exists in each design it applies to
    /// and accepts both ends of its distribution, built), the limits of one run at those ends
    /// ([`limits`]), each dispersion's effect on each design (run at those ends: a dispersion
    /// that changes nothing is refused unless marked, [`crate::effect`]), the requirements'
    /// metric patterns.
    pub fn load(path: &Path) -> Result<Self, CampaignError> {
        Self::load_with(path, Controllers::new())
    }

    /// [`Prepared::load`] with `controllers` supplied for some designs, named by their
    /// scenarios' names ([`crate::supplied`]): their dispersions' effects are judged on runs with
    /// the supplied controllers, and a dispersion of a supplied design's `controller` section
    /// is refused (nothing reads it).
    pub fn load_with(path: &Path, controllers: Controllers) -> Result<Self, CampaignError> {
        Self::check_with(path, &read_input(path)?.0, true, controllers)
    }

    /// [`Prepared::load`] of a campaign file at `path` holding `text` (not read; its scenario
    /// files are). With `effects` false no dispersion is built or run at the ends of its
    /// distribution ([`Design::effects`] stays empty; each is only set there): only the
    /// designs' metric probes run.
    pub fn check(path: &Path, text: &str, effects: bool) -> Result<Self, CampaignError> {
        Self::check_with(path, text, effects, Controllers::new())
    }

    /// [`Prepared::check`] with `controllers` supplied ([`Prepared::load_with`]).
    pub fn check_with(
        path: &Path,
        text: &str,
        effects: bool,
        controllers: Controllers,
    ) -> Result<Self, CampaignError> {
        let file = path.display().to_string();
        let campaign = Campaign::from_ron(&file, text)?;
        let mut hashes = vec![(file.clone(), sha256_hex(text.as_bytes()))];
        let invalid = |field: String, problem: SpecProblem| CampaignError::Invalid {
            file: file.clone(),
            field,
            problem: Box::new(problem),
        };
        if !valid_name(&campaign.name) {
            let name = campaign.name.clone();
            return Err(invalid("name".into(), SpecProblem::BadName { name }));
        }
        if campaign.scenarios.is_empty() {
            return Err(invalid("scenarios".into(), SpecProblem::NoScenarios));
        }
        if campaign.dispersions.is_empty() {
            return Err(invalid("dispersions".into(), SpecProblem::NoDispersions));
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let mut designs: Vec<Design> = Vec::new();
        for (i, s) in campaign.scenarios.iter().enumerate() {
            let sfile = base.join(s);
            let (stext, sbytes) = read_input(&sfile).map_err(|e| CampaignError::Scenario {
                file: file.clone(),
                index: i,
                source: Box::new(e),
            })?;
            let scenario = Scenario::from_file_text(&sfile, &stext).map_err(|source| {
                CampaignError::ScenarioFile {
                    file: file.clone(),
                    index: i,
                    source: Box::new(source),
                }
            })?;
            if designs.iter().any(|d| d.name == scenario.name) {
                let name = scenario.name.clone();
                return Err(invalid(
                    format!("scenarios[{i}]"),
                    SpecProblem::DuplicateScenario { name },
                ));
            }
            // Each design must build and be within the size limits of one run as it stands.
            let sname = sfile.display().to_string();
            let built = scenario
                .build(&sname, sfile.parent().unwrap_or(Path::new(".")))
                .map_err(|source| CampaignError::ScenarioFile {
                    file: file.clone(),
                    index: i,
                    source: Box::new(source),
                })?;
            let budget = rlv_sim::budget::estimate(&built);
            budget
                .check(&sname, false)
                .map_err(|source| CampaignError::Budget {
                    file: file.clone(),
                    index: i,
                    source: Box::new(source),
                })?;
            inputs::hash_into(&mut hashes, &sfile, (&stext, &sbytes), &scenario);
            let every = (campaign.retention.series_every_s.get() / scenario.sample_time_s.get())
                .round()
                .max(1.0) as u64;
            designs.push(Design {
                name: scenario.name.clone(),
                file: sfile,
                scenario,
                dispersions: Vec::new(),
                effects: Vec::new(),
                series_every: every,
                largest_run: limits::own_run(&budget),
            });
        }
        if let Some(e) = controllers
            .entries()
            .into_iter()
            .find(|e| !designs.iter().any(|d| d.name == e.design))
        {
            let problem = SpecProblem::UnknownSupplied {
                name: rlv_aero::ron_text::shorten(&e.design),
                designs: designs.iter().map(|x| x.name.clone()).collect(),
            };
            return Err(invalid("scenarios".into(), problem));
        }
        let mut paths = Vec::new();
        let mut largest = vec![Vec::new(); designs.len()];
        let mut resolved = vec![Vec::new(); designs.len()];
        for (k, d) in campaign.dispersions.iter().enumerate() {
            let field = |f: &str| format!("dispersions[{k}].{f}");
            if !valid_name(&d.name) {
                let name = rlv_aero::ron_text::shorten(&d.name);
                return Err(invalid(
                    field("name"),
                    SpecProblem::BadDispersionName { name },
                ));
            }
            if campaign.dispersions[..k].iter().any(|e| e.name == d.name) {
                let name = d.name.clone();
                return Err(invalid(
                    field("name"),
                    SpecProblem::DuplicateDispersion { name },
                ));
            }
            let fp: FieldPath = d.path.parse().map_err(|error| {
                invalid(
                    field("path"),
                    SpecProblem::Path {
                        error: Box::new(error),
                    },
                )
            })?;
            for o in &d.only {
                if !designs.iter().any(|x| &x.name == o) {
                    let problem = SpecProblem::UnknownDesign {
                        name: rlv_aero::ron_text::shorten(o),
                        designs: designs.iter().map(|x| x.name.clone()).collect(),
                    };
                    return Err(invalid(field("only"), problem));
                }
            }
            let each = designs.iter_mut().zip(&mut largest).zip(&mut resolved);
            for ((design, largest), resolved) in each {
                if !d.only.is_empty() && !d.only.contains(&design.name) {
                    continue;
                }
                // A supplied controller runs in place of the scenario's controller section:
                // nothing reads a dispersion of it.
                if fp.to_string().split(['.', '[']).next() == Some("controller")
                    && controllers.supplies(&design.name)
                {
                    let problem = SpecProblem::SuppliedController {
                        path: rlv_aero::ron_text::shorten(&d.path),
                        design: design.name.clone(),
                    };
                    return Err(invalid(field("path"), problem));
                }
                // Two dispersions of one field in one design: the later would overwrite the
                // earlier, whose column would record values never applied. Two spellings of
                // one field (with or without an enum's variant) are one field.
                let here = design.scenario.resolve(&fp).ok();
                let mut earlier = design.dispersions.iter().zip(&*resolved);
                if let Some((&j, _)) =
                    earlier.find(|(&j, r)| paths[j] == fp || here.is_some() && **r == here)
                {
                    let problem = SpecProblem::DispersedTwice {
                        path: rlv_aero::ron_text::shorten(&d.path),
                        other: campaign.dispersions[j].name.clone(),
                        design: design.name.clone(),
                    };
                    return Err(invalid(field("path"), problem));
                }
                // A continuous distribution on a whole-number field: its ends may be whole
                // numbers, the values between them are not.
                if !d.distribution.is_integral() {
                    if let Err(e @ OverrideError::NotAnInteger { .. }) =
                        design.scenario.with_overrides(&[(fp.clone(), 0.5)])
                    {
                        return Err(CampaignError::Dispersion {
                            file: file.clone(),
                            dispersion: d.name.clone(),
                            design: design.name.clone(),
                            value: 0.5,
                            problem: DispersionProblem::Fractional { error: Box::new(e) },
                        });
                    }
                }
                design.dispersions.push(k);
                resolved.push(here);
                if effects {
                    let (effect, end) =
                        crate::effect::at_extremes(&file, k, d, &fp, design, &controllers)?;
                    design.effects.push(effect);
                    largest.extend(end.map(|(v, budget)| (k, v, budget)));
                } else {
                    crate::effect::overrides_apply(&file, d, &fp, design)?;
                }
            }
            paths.push(fp);
        }
        for (design, largest) in designs.iter_mut().zip(&largest) {
            let (ds, ps) = (&campaign.dispersions, &paths);
            design.largest_run = limits::check_together(&file, ds, ps, design, largest)?;
        }
        // The metric columns: the union of the designs' flattened summaries, from a run of a
        // few samples each.
        let mut metrics: Vec<String> = Vec::new();
        for design in &designs {
            let keys = table::probe_metrics(&design.scenario, &design.file).map_err(|e| {
                CampaignError::ScenarioFile {
                    file: file.clone(),
                    index: designs
                        .iter()
                        .position(|d| d.name == design.name)
                        .unwrap_or(0),
                    source: Box::new(e),
                }
            })?;
            for k in keys {
                if !metrics.contains(&k) {
                    metrics.push(k);
                }
            }
        }
        let mut patterns = Vec::new();
        for (k, r) in campaign.requirements.iter().enumerate() {
            if !valid_name(r.name()) {
                let name = r.name().to_owned();
                return Err(invalid(
                    format!("requirements[{k}].name"),
                    SpecProblem::BadName { name },
                ));
            }
            if campaign.requirements[..k]
                .iter()
                .any(|e| e.name() == r.name())
            {
                let name = r.name().to_owned();
                return Err(invalid(
                    format!("requirements[{k}].name"),
                    SpecProblem::DuplicateRequirement { name },
                ));
            }
            patterns.push(match r {
                Requirement::Completes { .. } => None,
                Requirement::AtMost { metric, limit, .. }
                | Requirement::AtLeast { metric, limit, .. } => {
                    if !limit.is_finite() {
                        let problem = SpecProblem::LimitNotFinite { limit: *limit };
                        return Err(invalid(format!("requirements[{k}].limit"), problem));
                    }
                    Some(MetricPattern::new(metric, &metrics).map_err(|e| {
                        invalid(format!("requirements[{k}].metric"), SpecProblem::Pattern(e))
                    })?)
                }
            });
        }
        let worst_by = MetricPattern::new(&campaign.retention.worst_by, &metrics)
            .map_err(|e| invalid("retention.worst_by".into(), SpecProblem::Pattern(e)))?;
        let sampler = Sampler::new(
            campaign.seed,
            &campaign.dispersion_names(),
            campaign.sampling,
            campaign.runs.get(),
        );
        Ok(Self {
            campaign,
            file: path.to_path_buf(),
            designs,
            paths,
            metric_columns: metrics
                .iter()
                .enumerate()
                .map(|(i, m)| (m.clone(), i))
                .collect(),
            metrics,
            patterns,
            worst_by,
            sampler,
            hashes,
            controllers,
        })
    }

    /// The dispersed values of run `run`, one per dispersion, in the campaign's order (a
    /// dispersion restricted by `only` still has its value in every run).
    pub fn values(&self, run: u64) -> Vec<f64> {
        self.campaign
            .dispersions
            .iter()
            .enumerate()
            .map(|(k, d)| d.distribution.at(self.sampler.unit(k, run)))
            .collect()
    }

    /// The scenario of `design` in run `run`: the base with the run's values applied; the
    /// field's refusal when a value does not fit it.
    pub fn scenario(&self, design: usize, values: &[f64]) -> Result<Scenario, OverrideError> {
        let d = &self.designs[design];
        let overrides: Vec<(FieldPath, f64)> = d
            .dispersions
            .iter()
            .map(|&k| (self.paths[k].clone(), values[k]))
            .collect();
        d.scenario.with_overrides(&overrides)
    }
}
