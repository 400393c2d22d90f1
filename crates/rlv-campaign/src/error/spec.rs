//! The problems of a campaign file that its schema alone does not catch.

use std::fmt;

use crate::spec::MAX_RUNS;
use rlv_scenario::{OverrideError, ScenarioError};

/// What is wrong with a field of a campaign (the file and field are the error's).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SpecProblem {
    /// A campaign or requirement name that cannot be a column.
    #[error("must be 1 to 80 letters, digits, spaces, `_`, `-` or `.`")]
    BadName {
        /// The name as written.
        name: String,
    },
    /// A dispersion name that cannot be a column.
    #[error("`{name}`: must be 1 to 80 letters, digits, spaces, `_`, `-` or `.`")]
    BadDispersionName {
        /// The name as written.
        name: String,
    },
    /// `scenarios: []`.
    #[error("is empty: name at least one scenario file")]
    NoScenarios,
    /// `dispersions: []`.
    #[error("is empty: every run would be the same case; disperse at least one field (a sensor-noise `Seed` for repeated noise realisations)")]
    NoDispersions,
    /// Two designs of one scenario name.
    #[error(
        "names the scenario `{name}` a second time: each design must have its own scenario name"
    )]
    DuplicateScenario {
        /// The scenario name.
        name: String,
    },
    /// Two dispersions of one name.
    #[error(
        "`{name}` is used twice: each dispersion needs its own name (it keys its random stream)"
    )]
    DuplicateDispersion {
        /// The name.
        name: String,
    },
    /// A dispersion's path that is not a field path.
    #[error("{error}")]
    Path {
        /// Why the path does not parse.
        error: Box<OverrideError>,
    },
    /// `only` names a design the campaign does not have.
    #[error("`{name}` is not a design of this campaign ({})", .designs.join(", "))]
    UnknownDesign {
        /// The name.
        name: String,
        /// The campaign's designs.
        designs: Vec<String>,
    },
    /// A controller is supplied for a design the campaign does not have.
    #[error("a controller is supplied for `{name}`, which is not a design of this campaign ({}): name a design by its scenario's `name`", .designs.join(", "))]
    UnknownSupplied {
        /// The name.
        name: String,
        /// The campaign's designs.
        designs: Vec<String>,
    },
    /// A dispersion of the `controller` section of a design whose controller is supplied by
    /// the caller: nothing reads it.
    #[error("`{path}` is a field of design `{design}`'s controller section, which does not run: the design's controller is supplied by the caller; limit the dispersion to the other designs with `only`, or disperse the supplied controller's own gains in its code")]
    SuppliedController {
        /// The field path.
        path: String,
        /// The design.
        design: String,
    },
    /// Two dispersions of one field in one design.
    #[error("`{path}` is dispersed by `{other}` too in design `{design}`: give each field one dispersion (or split them between designs with `only`)")]
    DispersedTwice {
        /// The field path.
        path: String,
        /// The other dispersion's name.
        other: String,
        /// The design.
        design: String,
    },
    /// A dispersion whose values all give the same run of a design: nothing reads the field in
    /// that design's configuration.
    #[error("`{path}` has no effect in design `{design}`: its runs at {ends} (the ends of its distribution) are bit-identical (every state, measurement, input and metric){}; {}",
        .why.as_ref().map_or(String::new(), |w| format!(", because {w}")),
        match .instead {
            Some(i) => format!("disperse `{i}` instead, or mark the dispersion `intentionally_inert: true` if a column of values that act on nothing is what you want"),
            None => "check the path (a device or block this design does not have, a setting another one overrides), restrict the dispersion to the designs it acts on with `only`, or mark it `intentionally_inert: true`".to_owned(),
        })]
    Inert {
        /// The field path, as written.
        path: String,
        /// The design.
        design: String,
        /// The values tried, in words.
        ends: String,
        /// Why, when the schema knows ([`rlv_scenario::Scenario::inert_reason`]).
        why: Option<String>,
        /// What to disperse instead, when there is such a field.
        instead: Option<String>,
    },
    /// A dispersion marked `intentionally_inert` whose values do change a design's run.
    #[error("`{path}` is marked `intentionally_inert` but acts in design `{design}` ({evidence}): remove the mark, or restrict the dispersion with `only` to the designs it does not act on")]
    MarkedInertButActs {
        /// The field path, as written.
        path: String,
        /// The design.
        design: String,
        /// How its runs differ, in words ([`crate::Effect`]).
        evidence: String,
    },
    /// An end of a dispersion's support is beyond a limit of one run of a design: a scenario
    /// file with the value is refused ([`crate::spec::limits`]).
    #[error("`{path}` = {} at the {end} end of its distribution is beyond a limit every run of design `{design}` is held to: {exceeded}. Narrow the distribution so that the whole of it is within the limit (a scenario file with this value is refused)", cascade_core::fmt::Num(*.value))]
    BeyondLimit {
        /// The field path, as written.
        path: String,
        /// The design.
        design: String,
        /// The value at the end.
        value: f64,
        /// Which end.
        end: crate::spec::limits::SupportEnd,
        /// The limit, and by how much.
        exceeded: crate::spec::limits::LimitExceeded,
    },
    /// An unbounded distribution (a normal) on a field that sets the size of a design's runs.
    #[error("`{path}` sets the size of the runs of design `{design}` (their samples, sub-steps or trajectory rows), and {distribution} has no ends: every value it can give must be within the limits of one run, and a normal reaches past any limit; use a bounded distribution (TruncatedNormal, Uniform, LogUniform or Choice)")]
    UnboundedSize {
        /// The field path, as written.
        path: String,
        /// The design.
        design: String,
        /// The distribution, as the campaign file writes it.
        distribution: String,
    },
    /// The ends of the dispersions that make a design's runs largest are each within the
    /// limits of one run, and together beyond one.
    #[error("at the ends of their distributions that make the runs of design `{design}` largest, {} together reach beyond a limit every run is held to: {exceeded}. Narrow one of these distributions (each is within the limit alone)", crate::spec::limits::ends_in_words(.ends))]
    BeyondLimitTogether {
        /// The design.
        design: String,
        /// Each dispersion's name and the end tried, in the campaign's order.
        ends: Vec<(String, f64)>,
        /// The limit, and by how much.
        exceeded: crate::spec::limits::LimitExceeded,
    },
    /// Two requirements of one name.
    #[error("`{name}` is used twice")]
    DuplicateRequirement {
        /// The name.
        name: String,
    },
    /// A requirement limit that is not a finite number.
    #[error("must be a finite number")]
    LimitNotFinite {
        /// The limit as read.
        limit: f64,
    },
    /// A metric pattern that matches no metric.
    #[error("{0}")]
    Pattern(PatternError),
}

/// What a dispersion's field said of a value its distribution gives (the file, dispersion,
/// design and value are the error's).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DispersionProblem {
    /// A whole-number field under a continuous distribution.
    #[error("{error}; a continuous distribution gives fractions: disperse a whole-number field with Choice of whole numbers, or Seed")]
    Fractional {
        /// What the field said of 0.5.
        error: Box<OverrideError>,
    },
    /// The field refuses the value (what it says quotes the path, as long as the campaign file
    /// writes it: cut to the echo limit).
    #[error("{}", rlv_aero::ron_text::shorten_runs(&.error.to_string()))]
    Override {
        /// What the field said.
        error: Box<OverrideError>,
    },
    /// The scenario with the value does not build.
    #[error("{}", crate::chain(&**.error))]
    Build {
        /// Why it does not build (printed with its causes).
        error: Box<ScenarioError>,
    },
    /// The controller supplied for the design could not be made for the scenario with the
    /// value ([`crate::Supply::controller`]).
    #[error("the controller supplied for the design could not be made: {message}")]
    Supplied {
        /// What the supply said, with its causes.
        message: String,
    },
}

/// A metric pattern that matches none of the summary's metrics.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
#[error("`{text}` matches no summary metric ({hint}); `*` matches one part")]
pub struct PatternError {
    /// The pattern as written.
    pub text: String,
    /// The metrics it may have meant.
    pub hint: PatternHint,
}

/// The metrics a pattern that matches nothing may have meant.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum PatternHint {
    /// The metrics under the pattern's first part (at most 12).
    Near {
        /// The first part.
        first: String,
        /// The metrics under it.
        metrics: Vec<String>,
    },
    /// No metric is under the first part: the summary's top-level groups.
    Groups(Vec<String>),
}

impl fmt::Display for PatternHint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PatternHint::Near { first, metrics } => {
                write!(f, "metrics under `{first}`: {}", metrics.join(", "))
            }
            PatternHint::Groups(groups) => {
                write!(f, "the summary's groups are {}", groups.join(", "))
            }
        }
    }
}

/// A planned run count outside 1 to [`MAX_RUNS`] (a located parse error of the campaign file
/// quotes it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
#[error("{runs} runs: a campaign plans 1 to {MAX_RUNS} runs (split a larger study into campaigns with different seeds)")]
pub struct RunCountError {
    /// The count as written.
    pub runs: u64,
}
