//! Whether a dispersion acts on a design: the design built at each end of the dispersion's
//! distribution ([`crate::Distribution::extremes`]) and run, every sample of every run reduced
//! to a digest of its bits (true state, measured state, estimates, control output, applied
//! moment, deflections), and the runs compared.
//!
//! The runs are first compared over [`FIRST_LOOK_S`] of simulated time (most fields act at
//! once: an initial condition, a disturbance, a sensor); only when those agree bit for bit are
//! they run to the end, and their summaries compared too, so a field that acts late (a metric's
//! setting, a bound the summary reads) is not taken for inert, and checking a campaign costs a
//! few short runs per dispersion and design.

use std::hash::{Hash, Hasher};

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{RlvInput, State};
use rlv_scenario::{Built, FieldPath};
use rlv_sim::budget::Budget;
use serde::{Deserialize, Serialize};

use crate::error::{DispersionProblem, SpecProblem};
use crate::spec::{Design, Dispersion};
use crate::supplied::{Controllers, Supplied};
use crate::CampaignError;

/// The simulated time of the first comparison, s.
pub const FIRST_LOOK_S: f64 = 1.0;

/// What a dispersion does to a design's run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Effect {
    /// The runs at the ends of the distribution first differ at this simulated time, s.
    Trajectory {
        /// The time of the first sample whose bits differ, s.
        from_s: f64,
    },
    /// The trajectories are bit-identical to the end; the summaries differ (a setting of the
    /// metrics, or a bound that a metric reads).
    MetricsOnly,
    /// Every run is bit-identical, trajectory and summary: nothing reads the field.
    None,
}

impl Effect {
    /// Whether the dispersion changes anything.
    pub fn acts(&self) -> bool {
        !matches!(self, Effect::None)
    }

    /// The evidence in words.
    pub fn evidence(&self) -> String {
        match self {
            Effect::Trajectory { from_s } => {
                format!(
                    "the runs at its extremes differ from t = {} s",
                    cascade_core::fmt::Num(*from_s)
                )
            }
            Effect::MetricsOnly => {
                "the trajectories at its extremes are bit-identical; the metrics differ".to_owned()
            }
            Effect::None => "no effect: the runs at its extremes are bit-identical".to_owned(),
        }
    }
}

/// What a dispersion does to one design, as the check prints it and the manifest keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DispersionEffect {
    /// The design's scenario name.
    pub design: String,
    /// The effect.
    pub effect: Effect,
    /// The evidence, in words ([`Effect::evidence`]).
    pub evidence: String,
}

impl crate::Prepared {
    /// What the campaign's dispersion `k` does to each design it applies to, in design order.
    pub fn effects_of(&self, k: usize) -> Vec<DispersionEffect> {
        self.designs
            .iter()
            .filter_map(|design| {
                let at = design.dispersions.iter().position(|&j| j == k)?;
                let effect = *design.effects.get(at)?;
                Some(DispersionEffect {
                    design: design.name.clone(),
                    effect,
                    evidence: effect.evidence(),
                })
            })
            .collect()
    }
}

/// Why a dispersion of the command filter acts on nothing in a design whose controller is
/// supplied.
const SUPPLIED_IGNORES: &str = "the design's controller is supplied by the caller, and its runs do not read it (the scenario's controller and command filter sections do not run)";

/// A digest per sample of a run, up to a number of samples.
struct Digests {
    limit: u64,
    times: Vec<f64>,
    digests: Vec<u64>,
}

impl Digests {
    fn new(limit: u64) -> Self {
        Self {
            limit,
            times: Vec::new(),
            digests: Vec::new(),
        }
    }
}

fn hash_all(h: &mut impl Hasher, values: impl IntoIterator<Item = f64>) {
    for v in values {
        v.to_bits().hash(h);
    }
}

impl Probe<State, RlvInput> for Digests {
    fn observe(&mut self, rec: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        // SipHash with fixed keys: the same bits give the same digest on every run.
        let mut h = std::hash::DefaultHasher::new();
        hash_all(&mut h, rec.x.iter().copied());
        hash_all(&mut h, rec.measured.iter().copied());
        for v in [
            &rec.estimate.d_omega,
            &rec.estimate.d_w,
            &rec.control.u,
            &rec.control.rate_command,
            &rec.applied,
            &rec.input.moment,
        ] {
            hash_all(&mut h, v.iter().copied());
        }
        hash_all(&mut h, rec.input.deflections.to_array());
        self.times.push(rec.t);
        self.digests.push(h.finish());
        Ok(if self.digests.len() as u64 >= self.limit {
            Flow::Interrupt
        } else {
            Flow::Continue
        })
    }
}

/// The time of the first sample at which `b` differs from `a` (a run that ends earlier differs
/// at the sample it lacks), or `None` when they agree.
fn first_difference(a: &Digests, b: &Digests) -> Option<f64> {
    let common = a.digests.len().min(b.digests.len());
    match (0..common).find(|&k| a.digests[k] != b.digests[k]) {
        Some(k) => Some(a.times[k]),
        None if a.digests.len() == b.digests.len() => None,
        None => Some(if common < a.times.len() {
            a.times[common]
        } else {
            b.times[common]
        }),
    }
}

/// What changing the field from the value of `builds[0]` to those of the others does, judged
/// by the runs' bits ([module docs](self)). `builds` are one design at each end of a
/// distribution (at least two different values, as every distribution has); fewer than two
/// give [`Effect::None`].
pub fn effect(builds: &[Built]) -> Effect {
    effect_with(builds, &[])
}

/// [`effect`], each build run with its controller in `supplied` where there is one (a design
/// whose controller the caller supplies, run as the campaign runs it; empty: none).
fn effect_with(builds: &[Built], supplied: &[Supplied]) -> Effect {
    let Some(first) = builds.first() else {
        return Effect::None;
    };
    // The first look only where it is shorter than every build's run (a dispersed duration
    // has builds of different lengths): a run cut by the look ends as not completed, and two
    // cut runs could agree where the whole ones differ.
    let look = (FIRST_LOOK_S / first.timing.sample_time).round().max(1.0) as u64;
    let short = builds.iter().all(|b| look < b.timing.samples());
    let limits: &[u64] = if short {
        &[look, u64::MAX]
    } else {
        &[u64::MAX]
    };
    for &limit in limits {
        let run = |k: usize| {
            let mut d = Digests::new(limit);
            // The watch sees every sample (the recorder only every `log_every`-th).
            let b = &builds[k];
            let report = match supplied.get(k) {
                Some(c) => rlv_sim::run_scenario_with(b, c.clone(), &mut (), &mut d),
                None => rlv_sim::run_scenario_watched(b, &mut (), &mut d),
            };
            (d, report.summary)
        };
        let (a, sa) = run(0);
        // Every run ended before the look (it stopped on its own): the look is the whole run.
        let mut ended = (a.digests.len() as u64) < limit;
        let mut metrics_differ = false;
        for k in 1..builds.len() {
            let (d, sb) = run(k);
            if let Some(t) = first_difference(&a, &d) {
                return Effect::Trajectory { from_s: t };
            }
            ended &= (d.digests.len() as u64) < limit;
            metrics_differ |= !same_metrics(&sa, &sb);
        }
        if limit == u64::MAX || ended {
            return if metrics_differ {
                Effect::MetricsOnly
            } else {
                Effect::None
            };
        }
    }
    Effect::None
}

/// Whether two summaries have the same metrics, bit for bit.
fn same_metrics(a: &rlv_sim::summary::Summary, b: &rlv_sim::summary::Summary) -> bool {
    let (fa, fb) = (crate::table::flatten(a), crate::table::flatten(b));
    let bits = |v: &Option<f64>| v.map(f64::to_bits);
    fa.len() == fb.len()
        && fa
            .iter()
            .zip(&fb)
            .all(|((ka, va), (kb, vb))| ka == kb && bits(va) == bits(vb))
}

/// Sets the field of dispersion `d` to each end of its distribution in `design`, building
/// nothing: the refusal of a value the field cannot hold, as [`at_extremes`] words it.
pub(crate) fn overrides_apply(
    file: &str,
    d: &Dispersion,
    fp: &FieldPath,
    design: &Design,
) -> Result<(), CampaignError> {
    for value in d.distribution.extremes() {
        design
            .scenario
            .with_overrides(&[(fp.clone(), value)])
            .map_err(|error| CampaignError::Dispersion {
                file: file.to_owned(),
                dispersion: d.name.clone(),
                design: design.name.clone(),
                value,
                problem: DispersionProblem::Override {
                    error: Box::new(error),
                },
            })?;
    }
    Ok(())
}

/// Builds `design` at every end of `d`'s distribution (the campaign's dispersion `k`, its
/// path parsed as `fp`), holds those builds to the limits of one run
/// ([`crate::spec::limits`]), runs them, and returns the [`Effect`] with, when the dispersion
/// sets the size of the design's runs, the end that makes the run largest and that run's budget.
/// A dispersion that acts on nothing and is not marked, or is marked and acts, is refused naming
/// the field of `file`.
pub(crate) fn at_extremes(
    file: &str,
    k: usize,
    d: &Dispersion,
    fp: &FieldPath,
    design: &Design,
    controllers: &Controllers,
) -> Result<(Effect, Option<(f64, Budget)>), CampaignError> {
    let invalid = |field: &str, problem: SpecProblem| CampaignError::Invalid {
        file: file.to_owned(),
        field: format!("dispersions[{k}].{field}"),
        problem: Box::new(problem),
    };
    let extremes = d.distribution.extremes();
    let built: Vec<Result<Built, DispersionProblem>> = extremes
        .iter()
        .map(|&v| crate::spec::limits::build_with(design, &[(fp.clone(), v)]))
        .collect();
    // The limits before any run: a run at an end beyond them must not start.
    let largest = crate::spec::limits::check_ends(file, k, d, design, &extremes, &built)?;
    let mut builds = Vec::with_capacity(built.len());
    for (b, &v) in built.into_iter().zip(&extremes) {
        builds.push(b.map_err(|problem| CampaignError::Dispersion {
            file: file.to_owned(),
            dispersion: d.name.clone(),
            design: design.name.clone(),
            value: v,
            problem,
        })?);
    }
    // A supplied design's controller for each end, made as a run makes it.
    let mut supplied = Vec::new();
    for (b, &v) in builds.iter().zip(&extremes) {
        match controllers.controller(&design.name, b) {
            None => break,
            Some(Ok(c)) => supplied.push(c),
            Some(Err(message)) => {
                return Err(CampaignError::Dispersion {
                    file: file.to_owned(),
                    dispersion: d.name.clone(),
                    design: design.name.clone(),
                    value: v,
                    problem: DispersionProblem::Supplied { message },
                })
            }
        }
    }
    let effect = effect_with(&builds, &supplied);
    match (effect.acts(), d.intentionally_inert) {
        (false, false) => {
            // The command filter is part of the scenario's controller, which a supplied design
            // does not run: the schema's reason would be of that controller.
            let filter = fp.to_string().split(['.', '[']).next() == Some("filter");
            let (why, instead) = match filter && controllers.supplies(&design.name) {
                true => (Some(SUPPLIED_IGNORES.to_owned()), None),
                false => {
                    let reason = design.scenario.inert_reason(fp);
                    (
                        reason.as_ref().map(|r| r.why.clone()),
                        reason.and_then(|r| r.instead),
                    )
                }
            };
            let problem = SpecProblem::Inert {
                path: d.path.clone(),
                design: design.name.clone(),
                ends: in_words(&extremes),
                why,
                instead,
            };
            Err(invalid("path", problem))
        }
        (true, true) => {
            let problem = SpecProblem::MarkedInertButActs {
                path: d.path.clone(),
                design: design.name.clone(),
                evidence: effect.evidence(),
            };
            Err(invalid("intentionally_inert", problem))
        }
        _ => Ok((effect, largest)),
    }
}

/// "0.8, 1 and 1.2".
fn in_words(values: &[f64]) -> String {
    let words: Vec<String> = values
        .iter()
        .map(|v| cascade_core::fmt::Num(*v).to_string())
        .collect();
    match words.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => words.join(""),
    }
}
