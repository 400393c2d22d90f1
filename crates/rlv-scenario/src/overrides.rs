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

use std::fmt;
use std::str::FromStr;

use serde::de::{self, IntoDeserializer};
use serde::{Deserialize, Serialize};

use crate::schema::{DevicesSpec, Scenario};

/// A path to a field of a [`Scenario`]: field names separated by dots, each followed by any
/// number of array indices in brackets (`disturbances.aero_scale[2]`).
///
/// Names are made of `A–Z`, `a–z`, `0–9` and `_`; indices are whole numbers. Parsed with
/// [`FromStr`]; [`Display`](fmt::Display) gives back the canonical text (indices without
/// leading zeros). Read and written as that text by serde.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct FieldPath {
    segments: Vec<Segment>,
}

/// One step of a [`FieldPath`].
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum Segment {
    /// A field, or an enum variant's name.
    Field(String),
    /// An element of an array.
    Index(usize),
}

/// The units the schema's field names end with (every field that has a unit carries it in its
/// name: `*_deg`, `*_s`, `*_mps`, …), longest first, as the tables' metadata write them.
const UNIT_SUFFIXES: [(&str, &str); 15] = [
    ("_degps_per_rthz", "deg/s/sqrt(Hz)"),
    ("_deg_per_rthz", "deg/sqrt(Hz)"),
    ("_degps", "deg/s"),
    ("_deg", "deg"),
    ("_radps2", "rad/s^2"),
    ("_radps", "rad/s"),
    ("_kgpm3", "kg/m^3"),
    ("_nmps", "N m/s"),
    ("_nm", "N m"),
    ("_ftlbf", "ft lbf"),
    ("_hz", "Hz"),
    ("_mps", "m/s"),
    ("_m", "m"),
    ("_s", "s"),
    ("_samples", "samples"),
];

impl FieldPath {
    /// The unit of the field the path names, as its name states it (the schema's convention:
    /// `initial.alpha_deg` is in degrees, `devices.moment_lag_s` in seconds); `None` for a
    /// dimensionless field (a scale, a gain, a seed, a count).
    pub fn unit(&self) -> Option<&'static str> {
        let last = self.segments.iter().rev().find_map(|s| match s {
            Segment::Field(name) => Some(name.as_str()),
            Segment::Index(_) => None,
        })?;
        UNIT_SUFFIXES
            .iter()
            .find(|(suffix, _)| last.ends_with(suffix))
            .map(|(_, unit)| *unit)
    }

    /// The canonical text of the first `n` segments; "the scenario" for none.
    fn prefix(&self, n: usize) -> String {
        if n == 0 {
            return "the scenario".to_owned();
        }
        let mut out = String::new();
        for (i, s) in self.segments.iter().take(n).enumerate() {
            push_segment(&mut out, i == 0, s);
        }
        format!("`{out}`")
    }
}

/// Appends a segment in the canonical form (`.name`, `[i]`).
fn push_segment(out: &mut String, first: bool, s: &Segment) {
    match s {
        Segment::Field(name) if first => out.push_str(name),
        Segment::Field(name) => {
            out.push('.');
            out.push_str(name);
        }
        Segment::Index(i) => {
            out.push('[');
            out.push_str(&i.to_string());
            out.push(']');
        }
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        for (i, s) in self.segments.iter().enumerate() {
            push_segment(&mut out, i == 0, s);
        }
        f.write_str(&out)
    }
}

impl FromStr for FieldPath {
    type Err = OverrideError;

    fn from_str(text: &str) -> Result<Self, OverrideError> {
        parse(text)
            .map(|segments| FieldPath { segments })
            .map_err(|(at, problem)| OverrideError::BadPath {
                text: text.to_owned(),
                at: at + 1,
                problem,
            })
    }
}

impl TryFrom<String> for FieldPath {
    type Error = OverrideError;
    fn try_from(text: String) -> Result<Self, OverrideError> {
        text.parse()
    }
}

impl From<FieldPath> for String {
    fn from(p: FieldPath) -> String {
        p.to_string()
    }
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The segments of `text`, or the 0-based character where it goes wrong and what to write.
fn parse(text: &str) -> Result<Vec<Segment>, (usize, String)> {
    let chars: Vec<char> = text.chars().collect();
    let mut segments = Vec::new();
    let mut i = 0;
    loop {
        let start = i;
        while chars.get(i).is_some_and(|c| is_name_char(*c)) {
            i += 1;
        }
        if i == start {
            return Err((i, expected_name(chars.get(i).copied(), i == 0)));
        }
        segments.push(Segment::Field(chars[start..i].iter().collect()));
        while chars.get(i) == Some(&'[') {
            let (index, next) = parse_index(&chars, i + 1)?;
            segments.push(Segment::Index(index));
            i = next;
        }
        match chars.get(i) {
            None => return Ok(segments),
            Some('.') => i += 1,
            Some(c) => {
                return Err((
                    i,
                    format!("`{c}` cannot follow a name or an index: write `.` before the next name, or `[i]` for an index"),
                ))
            }
        }
    }
}

/// What is wrong where a field name was expected.
fn expected_name(found: Option<char>, at_start: bool) -> String {
    match found {
        None if at_start => {
            "the path is empty: write field names separated by dots, e.g. `initial.beta_deg`"
                .to_owned()
        }
        None | Some('.') => {
            "empty field name: write one name between dots, e.g. `initial.beta_deg`".to_owned()
        }
        Some('[') => "an index must follow a field name, e.g. `aero_scale[2]`".to_owned(),
        Some(c) => format!(
            "`{c}` is not allowed in a field name: names are letters A–Z and a–z, digits and `_`"
        ),
    }
}

/// The index whose digits start at `start` (after `[`), and the position after its `]`.
fn parse_index(chars: &[char], start: usize) -> Result<(usize, usize), (usize, String)> {
    let mut i = start;
    while chars.get(i).is_some_and(char::is_ascii_digit) {
        i += 1;
    }
    let digits: String = chars[start..i].iter().collect();
    if digits.is_empty() || chars.get(i) != Some(&']') {
        let problem = match chars.get(i) {
            None if !digits.is_empty() => "missing `]` after the index".to_owned(),
            Some(c) if !digits.is_empty() => format!("`{c}` in an index: close it with `]`"),
            _ => "an index is a whole number ≥ 0 in brackets, e.g. `[2]`".to_owned(),
        };
        return Err((i, problem));
    }
    let index = digits.parse::<usize>().map_err(|_| {
        (
            start,
            format!("index {digits} is too large (at most {})", usize::MAX),
        )
    })?;
    Ok((index, i + 1))
}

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
        /// What is wrong and what to write.
        problem: String,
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
        /// The type's message (e.g. a [`super::ValueError`]).
        message: String,
    },
    /// The scenario cannot be serialized (only a scenario holding values its types would not
    /// have accepted gets here).
    #[error("the scenario cannot be serialized to apply overrides: {message}")]
    Unrepresentable {
        /// The serializer's message.
        message: String,
    },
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
        serde_path_to_error::deserialize(tree).map_err(|e| refused(&e, overrides, &resolved))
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
fn set(tree: &mut Node, path: &FieldPath, value: f64) -> Result<String, OverrideError> {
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
    overrides: &[(FieldPath, f64)],
    resolved: &[String],
) -> OverrideError {
    let field = e.path().to_string();
    let path = match resolved
        .iter()
        .rposition(|r| under(r, &field) || under(&field, r))
    {
        Some(k) => overrides[k].0.to_string(),
        None if overrides.is_empty() => "(no override)".to_owned(),
        None => overrides
            .iter()
            .map(|(p, _)| p.to_string())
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

fn not_a_number(path: &FieldPath, found: &Node) -> OverrideError {
    OverrideError::NotANumber {
        path: path.to_string(),
        found: describe(found),
    }
}

/// What a node holds, for a message.
fn describe(node: &Node) -> String {
    match node {
        Node::Null => "not set".to_owned(),
        Node::Bool(b) => format!("the flag `{b}`"),
        Node::U64(n) => format!("the number {n}"),
        Node::I64(n) => format!("the number {n}"),
        Node::F64(x) => format!("the number {}", cascade_core::fmt::Num(*x)),
        Node::Str(s) => format!("the name or text `{s}`"),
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

fn group(fields: &[(String, Node)]) -> String {
    format!("a group of fields ({})", names(fields).join(", "))
}

/// The sorted names of a group's fields.
fn names(fields: &[(String, Node)]) -> Vec<String> {
    let mut names: Vec<String> = fields.iter().map(|(k, _)| k.clone()).collect();
    names.sort();
    names
}

/// Whether a single key of a map is an enum variant's name (CamelCase; fields are snake_case).
fn is_variant(key: &str) -> bool {
    key.starts_with(|c: char| c.is_ascii_uppercase())
}

/// The variant's name when a map is an enum layer: one key, a variant's name.
fn variant_of(fields: &[(String, Node)]) -> Option<String> {
    match fields {
        [(name, _)] if is_variant(name) => Some(name.clone()),
        _ => None,
    }
}

/// A walk of a path down a tree: the path, the enum layer last passed through, and the path as
/// the deserializer names it (with the variants).
struct Walk<'p> {
    path: &'p FieldPath,
    /// The enum field (as the path's prefix) and its variant, while inside that variant.
    variant: Option<(String, String)>,
    resolved: String,
}

impl<'p> Walk<'p> {
    fn new(path: &'p FieldPath) -> Self {
        Walk {
            path,
            variant: None,
            resolved: String::new(),
        }
    }

    fn resolve(&mut self, step: &Segment) {
        let first = self.resolved.is_empty();
        push_segment(&mut self.resolved, first, step);
    }

    /// The node at the path's segments from `i` on, below `node`.
    fn down<'n>(&mut self, node: &'n mut Node, i: usize) -> Result<&'n mut Node, OverrideError> {
        let seg = self.path.segments.get(i);
        match node {
            Node::Map(fields) => match variant_of(fields) {
                Some(name) => {
                    let named = matches!(seg, Some(Segment::Field(f)) if *f == name);
                    self.resolve(&Segment::Field(name.clone()));
                    self.variant = Some((self.path.prefix(i), name));
                    match fields.first_mut() {
                        Some((_, inner)) => self.down(inner, i + usize::from(named)),
                        None => Err(OverrideError::Unrepresentable {
                            message: "an enum layer without a variant".to_owned(),
                        }),
                    }
                }
                None => match seg {
                    None => Err(OverrideError::NotANumber {
                        path: self.path.to_string(),
                        found: group(fields),
                    }),
                    Some(Segment::Field(f)) => match fields.iter().position(|(k, _)| k == f) {
                        Some(p) => {
                            self.variant = None;
                            self.resolve(&Segment::Field(f.clone()));
                            self.down(&mut fields[p].1, i + 1)
                        }
                        None => Err(self.unknown(i, f, fields)),
                    },
                    Some(Segment::Index(k)) => Err(OverrideError::NotAContainer {
                        path: self.path.to_string(),
                        at: self.path.prefix(i),
                        found: group(fields),
                        wanted: format!("index [{k}]"),
                    }),
                },
            },
            Node::Seq(items) => match seg {
                Some(Segment::Index(k)) => {
                    let len = items.len();
                    match items.get_mut(*k) {
                        Some(item) => {
                            self.variant = None;
                            self.resolve(&Segment::Index(*k));
                            self.down(item, i + 1)
                        }
                        None => Err(OverrideError::IndexOutOfRange {
                            path: self.path.to_string(),
                            at: self.path.prefix(i),
                            index: *k,
                            len,
                        }),
                    }
                }
                None => Err(OverrideError::NotANumber {
                    path: self.path.to_string(),
                    found: list(items.len()),
                }),
                Some(Segment::Field(f)) => Err(OverrideError::NotAContainer {
                    path: self.path.to_string(),
                    at: self.path.prefix(i),
                    found: list(items.len()),
                    wanted: format!("field `{f}`"),
                }),
            },
            Node::Null => Err(OverrideError::NotSet {
                path: self.path.to_string(),
                at: self.path.prefix(i),
            }),
            leaf => match seg {
                None => Ok(leaf),
                Some(s) => Err(OverrideError::NotAContainer {
                    path: self.path.to_string(),
                    at: self.path.prefix(i),
                    found: describe(leaf),
                    wanted: wanted(s),
                }),
            },
        }
    }

    /// A name not among `fields`, inside the variant passed through last or not.
    fn unknown(&self, i: usize, field: &str, fields: &[(String, Node)]) -> OverrideError {
        let path = self.path.to_string();
        let fields = names(fields);
        match &self.variant {
            Some((at, variant)) => OverrideError::WrongVariant {
                path,
                at: at.clone(),
                variant: variant.clone(),
                field: field.to_owned(),
                fields,
            },
            None => OverrideError::UnknownField {
                path,
                at: self.path.prefix(i),
                field: field.to_owned(),
                fields,
            },
        }
    }
}

fn wanted(s: &Segment) -> String {
    match s {
        Segment::Field(f) => format!("field `{f}`"),
        Segment::Index(k) => format!("index [{k}]"),
    }
}

/// The scenario's serialized form, with the skipped fields restored.
fn tree(s: &Scenario) -> Result<Node, OverrideError> {
    let mut root = to_node(s)?;
    if let Node::Map(fields) = &mut root {
        if !fields.iter().any(|(k, _)| k == "devices") {
            fields.push(("devices".to_owned(), to_node(&DevicesSpec::default())?));
        }
        if let Some(Node::Map(metrics)) = field_mut(fields, "metrics") {
            if !metrics.iter().any(|(k, _)| k == ESTIMATE_FROM) {
                metrics.push((ESTIMATE_FROM.to_owned(), Node::Null));
            }
        }
    }
    Ok(root)
}

/// `metrics.estimate_from_s`, skipped when `None` and read without `Some(…)`: the `null` that
/// stands for it while a path is walked must not reach its deserializer.
const ESTIMATE_FROM: &str = "estimate_from_s";

/// Removes what [`tree`] added that the deserializer would refuse.
fn unfill(root: &mut Node) {
    if let Node::Map(fields) = root {
        if let Some(Node::Map(metrics)) = field_mut(fields, "metrics") {
            metrics.retain(|(k, v)| !(k == ESTIMATE_FROM && *v == Node::Null));
        }
    }
}

fn field_mut<'a>(fields: &'a mut [(String, Node)], key: &str) -> Option<&'a mut Node> {
    fields.iter_mut().find(|(k, _)| k == key).map(|(_, v)| v)
}

fn to_node<T: Serialize>(value: &T) -> Result<Node, OverrideError> {
    serde_json::to_value(value)
        .map(Node::from)
        .map_err(|e| OverrideError::Unrepresentable {
            message: e.to_string(),
        })
}

/// A serialized value: JSON's data model, with numbers that may be NaN or infinite.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Null,
    Bool(bool),
    U64(u64),
    I64(i64),
    F64(f64),
    Str(String),
    Seq(Vec<Node>),
    /// Fields in the serializer's order; an enum variant is a map of one entry.
    Map(Vec<(String, Node)>),
}

impl From<serde_json::Value> for Node {
    fn from(v: serde_json::Value) -> Self {
        use serde_json::Value;
        match v {
            Value::Null => Node::Null,
            Value::Bool(b) => Node::Bool(b),
            Value::Number(n) => match (n.as_u64(), n.as_i64()) {
                (Some(u), _) => Node::U64(u),
                (None, Some(i)) => Node::I64(i),
                (None, None) => Node::F64(n.as_f64().unwrap_or(f64::NAN)),
            },
            Value::String(s) => Node::Str(s),
            Value::Array(items) => Node::Seq(items.into_iter().map(Node::from).collect()),
            Value::Object(map) => Node::Map(map.into_iter().map(|(k, v)| (k, v.into())).collect()),
        }
    }
}

type DeError = de::value::Error;

impl<'de> IntoDeserializer<'de, DeError> for Node {
    type Deserializer = Node;
    fn into_deserializer(self) -> Node {
        self
    }
}

/// Reads a node as `serde_json::Value` would be read: an enum from a name (unit variant) or
/// a map of one entry, an option from `null` or the value.
impl<'de> de::Deserializer<'de> for Node {
    type Error = DeError;

    fn deserialize_any<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self {
            Node::Null => visitor.visit_unit(),
            Node::Bool(b) => visitor.visit_bool(b),
            Node::U64(n) => visitor.visit_u64(n),
            Node::I64(n) => visitor.visit_i64(n),
            Node::F64(x) => visitor.visit_f64(x),
            Node::Str(s) => visitor.visit_string(s),
            Node::Seq(items) => {
                let mut seq = de::value::SeqDeserializer::new(items.into_iter());
                let value = visitor.visit_seq(&mut seq)?;
                seq.end()?;
                Ok(value)
            }
            Node::Map(fields) => {
                let mut map = de::value::MapDeserializer::new(fields.into_iter());
                let value = visitor.visit_map(&mut map)?;
                map.end()?;
                Ok(value)
            }
        }
    }

    fn deserialize_option<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self {
            Node::Null => visitor.visit_none(),
            some => visitor.visit_some(some),
        }
    }

    fn deserialize_newtype_struct<V: de::Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_enum<V: de::Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Node::Str(s) => visitor.visit_enum(IntoDeserializer::<DeError>::into_deserializer(s)),
            Node::Map(fields) if fields.len() == 1 => match fields.into_iter().next() {
                Some((variant, value)) => visitor.visit_enum(Variant { variant, value }),
                None => Err(de::Error::custom("an enum needs a variant")),
            },
            other => Err(de::Error::custom(format_args!(
                "expected an enum variant, found {}",
                describe(&other)
            ))),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        unit unit_struct seq tuple tuple_struct map struct identifier ignored_any
    }
}

/// An enum variant and its content.
struct Variant {
    variant: String,
    value: Node,
}

impl<'de> de::EnumAccess<'de> for Variant {
    type Error = DeError;
    type Variant = Node;

    fn variant_seed<S: de::DeserializeSeed<'de>>(
        self,
        seed: S,
    ) -> Result<(S::Value, Node), DeError> {
        let name =
            seed.deserialize(IntoDeserializer::<DeError>::into_deserializer(self.variant))?;
        Ok((name, self.value))
    }
}

impl<'de> de::VariantAccess<'de> for Node {
    type Error = DeError;

    fn unit_variant(self) -> Result<(), DeError> {
        <()>::deserialize(self)
    }

    fn newtype_variant_seed<S: de::DeserializeSeed<'de>>(
        self,
        seed: S,
    ) -> Result<S::Value, DeError> {
        seed.deserialize(self)
    }

    fn tuple_variant<V: de::Visitor<'de>>(
        self,
        _len: usize,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        de::Deserializer::deserialize_any(self, visitor)
    }

    fn struct_variant<V: de::Visitor<'de>>(
        self,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        de::Deserializer::deserialize_any(self, visitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Canonical text: leading zeros of an index dropped, everything else as written.
    #[test]
    fn paths_print_back_canonically() {
        for (text, canonical) in [
            ("initial.beta_deg", "initial.beta_deg"),
            ("disturbances.aero_scale[02]", "disturbances.aero_scale[2]"),
            ("a[1][0].b_2", "a[1][0].b_2"),
        ] {
            let p: FieldPath = text.parse().unwrap();
            assert_eq!(p.to_string(), canonical);
            assert_eq!(canonical.parse::<FieldPath>().unwrap(), p);
        }
    }

    /// Each malformed path is refused at the character where it goes wrong.
    #[test]
    fn malformed_paths_name_the_character() {
        for (text, at, fragment) in [
            ("", 1, "the path is empty"),
            ("a..b", 3, "empty field name"),
            (".a", 1, "empty field name"),
            ("a.", 3, "empty field name"),
            ("a[]", 3, "whole number ≥ 0 in brackets"),
            ("a[-1]", 3, "whole number ≥ 0 in brackets"),
            ("a[1", 4, "missing `]`"),
            ("a[1x]", 4, "`x` in an index"),
            ("a[99999999999999999999999]", 3, "too large"),
            ("[0]", 1, "must follow a field name"),
            ("a b", 2, "cannot follow a name"),
            ("β", 1, "not allowed in a field name"),
            ("a]", 2, "cannot follow a name"),
        ] {
            match text.parse::<FieldPath>() {
                Err(OverrideError::BadPath { at: a, problem, .. }) => {
                    assert_eq!(a, at, "{text:?}: {problem}");
                    assert!(problem.contains(fragment), "{text:?}: {problem}");
                }
                other => panic!("{text:?} gave {other:?}"),
            }
        }
    }

    /// `under` is a prefix at a segment boundary, not of a name.
    #[test]
    fn under_respects_segment_boundaries() {
        assert!(under("a.b", "a"));
        assert!(under("a[1]", "a"));
        assert!(under("a", "a"));
        assert!(!under("ab", "a"));
        assert!(!under("a", "a.b"));
    }
}
