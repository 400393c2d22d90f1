//! Single numbers of a loaded scenario read and changed by their path in the schema
//! (`initial.beta_deg`, `disturbances.aero_scale[2]`, `controller.outer_surface.l0`), for
//! Monte Carlo campaigns and scripts that vary a scenario without editing its file.
//!
//! How: the scenario is serialized (`serde_json::to_value`) into a small tree of its own
//! (`Node`), the numbers at the paths are replaced, and the tree is read back through the
//! schema's own deserializers (tracked by `serde_path_to_error`). Every check a file gets, an
//! override gets: a value out of its type's range ([`super::ValueError`]) or a loop whose
//! values no longer fit together (p > q, m > n) is refused with the type's own message and the
//! field it is in. The tree is not `serde_json::Value` because a JSON number cannot hold NaN or
//! an infinity: those must reach the typed deserializers to be refused with their message.
//!
//! The path walks the serialized form of the schema:
//! - an externally tagged enum is a layer `{"Variant": …}`; a segment that is not the variant's
//!   name descends through it, and naming the variant (`controller.SuperTwisting.outer_surface.l0`)
//!   also works. A layer is told from a struct by its one key starting with an upper-case letter
//!   (variant names are CamelCase, the schema's field names snake_case);
//! - `Some(x)` is `x`; `None` is not set, and cannot be overridden (the file must set it first);
//! - whole-number fields (the seed, counts, delays) take only whole values ≥ 0, written as
//!   integers so that their deserializers read them;
//! - the fields the schema skips when serializing are restored while a path is walked:
//!   `devices` (skipped when ideal) from [`DevicesSpec::default`], and `metrics.estimate_from_s`
//!   (skipped when `None`) as not set. The serialization itself is unchanged.
//!
//! Only numbers are overridden; a name, a text, a flag or a unit variant at a path is refused.

use serde::de;
use serde::Serialize;

use crate::schema::Scenario;

mod fill;
pub(crate) mod node;
mod path;
mod scale;
mod settings;
mod walk;

use fill::{tree, unfill};

use node::Node;
pub use path::{FieldPath, PathProblem};
pub use settings::Setting;
use walk::Walk;

/// Why a field could not be read or overridden. Each variant names the path as its canonical
/// text and says what to do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OverrideError {
    /// The path's text is not a path.
    #[error("field path `{text}`, character {at}: {problem}")]
    BadPath {
        /// The text as given.
        text: String,
        /// Where it goes wrong (1-based character).
        at: usize,
        /// What is wrong there and what to write.
        problem: PathProblem,
    },
    /// A name that is not a field where it is used.
    #[error("`{path}`: {at} has no field `{field}`; its fields are: {}", .fields.join(", "))]
    UnknownField {
        /// The path.
        path: String,
        /// Where the field was looked for.
        at: String,
        /// The name not found.
        field: String,
        /// The fields there are, sorted.
        fields: Vec<String>,
    },
    /// A field that the scenario's variant of an enum does not have.
    #[error("`{path}`: {at} is `{variant}` in this scenario, which has no field `{field}` (its fields: {}); to set it, choose the variant that has it in the file first", .fields.join(", "))]
    WrongVariant {
        /// The path.
        path: String,
        /// The enum field.
        at: String,
        /// The scenario's variant.
        variant: String,
        /// The name not found.
        field: String,
        /// The variant's fields, sorted.
        fields: Vec<String>,
    },
    /// A field name or an index applied to something that has neither fields nor elements.
    #[error("`{path}`: {at} is {found}, which has no {wanted}; shorten the path")]
    NotAContainer {
        /// The path.
        path: String,
        /// The field the path goes on from.
        at: String,
        /// What the field holds.
        found: String,
        /// What the path asks of it (`field `x``, `index [2]`).
        wanted: String,
    },
    /// An index past the end of an array.
    #[error("`{path}`: index {index} is out of range: {at} has {len} values (indices 0 to {})", .len.saturating_sub(1))]
    IndexOutOfRange {
        /// The path.
        path: String,
        /// The array.
        at: String,
        /// The index asked for.
        index: usize,
        /// The array's length.
        len: usize,
    },
    /// The path ends at something other than a number.
    #[error(
        "`{path}` is {found}, not a number: only numbers can be overridden; change it in the file"
    )]
    NotANumber {
        /// The path.
        path: String,
        /// What is there.
        found: String,
    },
    /// An optional field on the path is `None` in this scenario.
    #[error("`{path}`: {at} is not set in this scenario: set it in the file first")]
    NotSet {
        /// The path.
        path: String,
        /// The optional field that is not set.
        at: String,
    },
    /// A fractional, negative or non-finite value for a whole-number field.
    #[error("`{path}` is a whole number, and {} is not one: give a whole number from 0 to {}", cascade_core::fmt::Num(*.value), u64::MAX)]
    NotAnInteger {
        /// The path.
        path: String,
        /// The value given.
        value: f64,
    },
    /// The field's type (or the loop it is in) refused the scenario with the overrides.
    #[error("cannot set `{path}`: field `{field}`: {message}")]
    Refused {
        /// The override refused (all of them, comma-separated, when the refusal is not under
        /// any one of them).
        path: String,
        /// Where the schema refused it (with the enum variants, as in [`super::ScenarioError`]).
        field: String,
        /// The refusal in the schema's own words, as text: the deserializer hands every
        /// refusal over as its message (a [`super::ValueError`], a loop's check such as
        /// [`st_control::ControlError::SurfaceExponents`], an unknown variant), the same words
        /// a file with the value gets.
        message: String,
    },
    /// A setting without `=VALUE` (see [`Setting`]).
    #[error("`{text}` is not a setting: write PATH=VALUE, the value as in a scenario file (`initial.beta_deg=1.5`, `controller.derivative=Paper`, `filter=FirstOrder(tau_s: 0.02)`)")]
    NoValue {
        /// The text given (cut when long).
        text: String,
    },
    /// The scenario cannot be serialized (only a scenario holding values its types would not
    /// have accepted gets here).
    #[error("the scenario cannot be serialized to apply overrides: {problem}")]
    Unrepresentable {
        /// What went wrong.
        problem: SerializeProblem,
    },
}

impl OverrideError {
    /// The variant's stable name, its own in snake case (`"bad_path"`, `"unknown_field"`,
    /// `"not_an_integer"`, …): what a caller that cannot match on the enum tells failures
    /// apart by (the Python package's exceptions carry it as `kind`, `"override.refused"`). A
    /// name keeps its meaning; a new variant gets a new one.
    pub fn kind(&self) -> &'static str {
        match self {
            OverrideError::BadPath { .. } => "bad_path",
            OverrideError::UnknownField { .. } => "unknown_field",
            OverrideError::WrongVariant { .. } => "wrong_variant",
            OverrideError::NotAContainer { .. } => "not_a_container",
            OverrideError::IndexOutOfRange { .. } => "index_out_of_range",
            OverrideError::NotANumber { .. } => "not_a_number",
            OverrideError::NotSet { .. } => "not_set",
            OverrideError::NotAnInteger { .. } => "not_an_integer",
            OverrideError::Refused { .. } => "refused",
            OverrideError::NoValue { .. } => "no_value",
            OverrideError::Unrepresentable { .. } => "unrepresentable",
        }
    }
}

/// Why a scenario could not be serialized to apply overrides (see
/// [`OverrideError::Unrepresentable`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SerializeProblem {
    /// The serializer refused a value: its own message, as text (`serde_json`'s error, which
    /// cannot be cloned or compared, explains itself in words).
    #[error("{0}")]
    Serializer(String),
    /// An enum of the serialized form has no variant.
    #[error("an enum layer without a variant")]
    EnumWithoutVariant,
}

impl Scenario {
    /// The number at `path` (a whole-number field as an `f64`, exact up to 2⁵³).
    ///
    /// Fails when the path does not lead to a number of this scenario (see
    /// [`OverrideError`]). A field the file leaves to its default reads as the default.
    pub fn get(&self, path: &FieldPath) -> Result<f64, OverrideError> {
        let mut tree = tree(self)?;
        let mut walk = Walk::new(path);
        match walk.down(&mut tree, 0)? {
            Node::F64(x) => Ok(*x),
            Node::U64(n) => Ok(*n as f64),
            Node::I64(n) => Ok(*n as f64),
            other => Err(not_a_number(path, other)),
        }
    }

    /// The canonical form of `path` in this scenario: every enum layer named by its variant
    /// (`controller.outer_reaching.lambda1` and `controller.SuperTwisting.outer_reaching.lambda1`
    /// are one field, and both resolve to the second), indices without leading zeros. Two paths
    /// name the same field exactly when their resolved forms are equal.
    ///
    /// Fails as [`Scenario::get`] does when the path does not lead to a number.
    pub fn resolve(&self, path: &FieldPath) -> Result<FieldPath, OverrideError> {
        let mut tree = tree(self)?;
        let mut walk = Walk::new(path);
        match walk.down(&mut tree, 0)? {
            Node::F64(_) | Node::U64(_) | Node::I64(_) => walk.resolved.parse(),
            other => Err(not_a_number(path, other)),
        }
    }

    /// This scenario with the number at each path replaced by its value, checked as a file
    /// is: each type's range and each loop's conditions. Overrides apply in order (a path given
    /// twice takes the last value); the checks run once, on the result, so values that must
    /// fit together (p > q) may be changed together.
    ///
    /// With no overrides the result equals `self`.
    pub fn with_overrides(
        &self,
        overrides: &[(FieldPath, f64)],
    ) -> Result<Scenario, OverrideError> {
        let mut tree = tree(self)?;
        let mut resolved = Vec::with_capacity(overrides.len());
        for (path, value) in overrides {
            resolved.push(set(&mut tree, path, *value)?);
        }
        unfill(&mut tree);
        serde_path_to_error::deserialize(tree).map_err(|e| {
            let paths: Vec<&FieldPath> = overrides.iter().map(|(p, _)| p).collect();
            refused(&e, &paths, &resolved)
        })
    }
}

impl Scenario {
    /// Samples in the run: duration_s / sample_time_s, rounded (as the engine's
    /// `Timing::samples` counts them).
    pub fn samples(&self) -> u64 {
        (self.duration_s.get() / self.sample_time_s.get()).round() as u64
    }

    /// This scenario cut to its first `samples` samples (at least one, at most the whole run):
    /// the short runs that read a design's metric names and time its cost.
    pub fn shortened(&self, samples: u64) -> Result<Scenario, OverrideError> {
        let n = samples.min(self.samples()).max(1);
        let duration = "duration_s".parse::<FieldPath>()?;
        self.with_overrides(&[(duration, n as f64 * self.sample_time_s.get())])
    }
}

/// Sets the number at `path`; returns the path as the deserializer names it.
fn set(tree: &mut Node<'_>, path: &FieldPath, value: f64) -> Result<String, OverrideError> {
    let mut walk = Walk::new(path);
    let leaf = walk.down(tree, 0)?;
    match leaf {
        Node::F64(x) => *x = value,
        Node::U64(_) | Node::I64(_) => *leaf = Node::U64(whole(path, value)?),
        other => return Err(not_a_number(path, other)),
    }
    Ok(walk.resolved)
}

/// `value` as a whole number ≥ 0 that fits a `u64`.
fn whole(path: &FieldPath, value: f64) -> Result<u64, OverrideError> {
    const TWO_64: f64 = 18_446_744_073_709_551_616.0;
    if value.fract() == 0.0 && (0.0..TWO_64).contains(&value) {
        // In range and whole: the conversion is exact (−0 gives 0).
        Ok(value as u64)
    } else {
        Err(OverrideError::NotAnInteger {
            path: path.to_string(),
            value,
        })
    }
}

/// The refusal of the deserializer, attributed to the override it is under (or over: a loop's
/// check names the loop).
fn refused(
    e: &serde_path_to_error::Error<de::value::Error>,
    paths: &[&FieldPath],
    resolved: &[String],
) -> OverrideError {
    let field = e.path().to_string();
    let path = match resolved
        .iter()
        .rposition(|r| under(r, &field) || under(&field, r))
    {
        Some(k) => paths[k].to_string(),
        None if paths.is_empty() => "(no override)".to_owned(),
        None => paths
            .iter()
            .map(|p| p.to_string())
            .collect::<Vec<_>>()
            .join(", "),
    };
    OverrideError::Refused {
        path,
        field,
        message: e.inner().to_string(),
    }
}

/// Whether the field `a` is `b` or inside it.
fn under(a: &str, b: &str) -> bool {
    a.strip_prefix(b)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
}

fn not_a_number(path: &FieldPath, found: &Node<'_>) -> OverrideError {
    OverrideError::NotANumber {
        path: path.to_string(),
        found: describe(found),
    }
}

/// What a node holds, for a message.
fn describe(node: &Node<'_>) -> String {
    match node {
        Node::Null => "not set".to_owned(),
        Node::Bool(b) => format!("the flag `{b}`"),
        Node::U64(n) => format!("the number {n}"),
        Node::I64(n) => format!("the number {n}"),
        Node::F64(x) => format!("the number {}", cascade_core::fmt::Num(*x)),
        Node::Str(s) => format!("the name or text `{s}`"),
        Node::Raw(text) => format!("the value `{}`", rlv_aero::ron_text::shorten(text)),
        Node::Seq(items) => list(items.len()),
        Node::Map(fields) => match fields.as_slice() {
            [(name, _)] if is_variant(name) => format!("the variant `{name}`"),
            _ => group(fields),
        },
    }
}

fn list(len: usize) -> String {
    format!("a list of {len} values (index it, e.g. `[0]`)")
}

fn group(fields: &[(String, Node<'_>)]) -> String {
    format!("a group of fields ({})", names(fields).join(", "))
}

/// The sorted names of a group's fields.
fn names(fields: &[(String, Node<'_>)]) -> Vec<String> {
    let mut names: Vec<String> = fields.iter().map(|(k, _)| k.clone()).collect();
    names.sort();
    names
}

/// Whether a single key of a map is an enum variant's name (CamelCase; fields are snake_case).
fn is_variant(key: &str) -> bool {
    key.starts_with(|c: char| c.is_ascii_uppercase())
}

/// The variant's name when a map is an enum layer: one key, a variant's name.
fn variant_of(fields: &[(String, Node<'_>)]) -> Option<String> {
    match fields {
        [(name, _)] if is_variant(name) => Some(name.clone()),
        _ => None,
    }
}

fn to_node<'r, T: Serialize>(value: &T) -> Result<Node<'r>, OverrideError> {
    serde_json::to_value(value)
        .map(Node::from)
        .map_err(|e| OverrideError::Unrepresentable {
            problem: SerializeProblem::Serializer(e.to_string()),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `under` is a prefix at a segment boundary, not of a name.
    #[test]
    fn under_respects_segment_boundaries() {
        assert!(under("a.b", "a"));
        assert!(under("a[1]", "a"));
        assert!(under("a", "a"));
        assert!(!under("ab", "a"));
        assert!(!under("a", "a.b"));
    }

    /// Every variant has its own name, the documented one.
    #[test]
    fn every_variant_has_a_distinct_kind() {
        let s = String::new;
        let all = [
            OverrideError::BadPath {
                text: s(),
                at: 1,
                problem: PathProblem::Empty,
            },
            OverrideError::UnknownField {
                path: s(),
                at: s(),
                field: s(),
                fields: vec![],
            },
            OverrideError::WrongVariant {
                path: s(),
                at: s(),
                variant: s(),
                field: s(),
                fields: vec![],
            },
            OverrideError::NotAContainer {
                path: s(),
                at: s(),
                found: s(),
                wanted: s(),
            },
            OverrideError::IndexOutOfRange {
                path: s(),
                at: s(),
                index: 3,
                len: 3,
            },
            OverrideError::NotANumber {
                path: s(),
                found: s(),
            },
            OverrideError::NotSet { path: s(), at: s() },
            OverrideError::NotAnInteger {
                path: s(),
                value: 0.5,
            },
            OverrideError::Refused {
                path: s(),
                field: s(),
                message: s(),
            },
            OverrideError::NoValue {
                text: "x".to_owned(),
            },
            OverrideError::Unrepresentable {
                problem: SerializeProblem::EnumWithoutVariant,
            },
        ];
        let kinds: Vec<&str> = all.iter().map(OverrideError::kind).collect();
        let distinct: std::collections::BTreeSet<&str> = kinds.iter().copied().collect();
        assert_eq!(distinct.len(), kinds.len(), "{kinds:?}");
        let expected = "bad_path unknown_field wrong_variant not_a_container index_out_of_range \
                        not_a_number not_set not_an_integer refused no_value unrepresentable";
        assert_eq!(kinds.join(" "), expected);
    }
}
