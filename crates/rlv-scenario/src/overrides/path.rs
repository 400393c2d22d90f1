//! The one path syntax for a field of a scenario ([`FieldPath`]): its text, its parse, and why
//! a text is not a path ([`PathProblem`]).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::OverrideError;

/// A path to a field of a [`Scenario`](crate::Scenario): field names separated by dots, each followed by any
/// number of array indices in brackets (`disturbances.aero_scale[2]`).
///
/// Names are made of `A–Z`, `a–z`, `0–9` and `_`; indices are whole numbers. Parsed with
/// [`FromStr`]; [`Display`](fmt::Display) gives back the canonical text (indices without
/// leading zeros). Read and written as that text by serde.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct FieldPath {
    pub(super) segments: Vec<Segment>,
}

/// One step of a [`FieldPath`].
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) enum Segment {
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
    pub(super) fn prefix(&self, n: usize) -> String {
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
pub(super) fn push_segment(out: &mut String, first: bool, s: &Segment) {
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

/// The segments of `text`, or the 0-based character where it goes wrong and what is wrong.
fn parse(text: &str) -> Result<Vec<Segment>, (usize, PathProblem)> {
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
            Some(c) => return Err((i, PathProblem::AfterName(*c))),
        }
    }
}

/// What is wrong where a field name was expected.
fn expected_name(found: Option<char>, at_start: bool) -> PathProblem {
    match found {
        None if at_start => PathProblem::Empty,
        None | Some('.') => PathProblem::EmptyName,
        Some('[') => PathProblem::IndexWithoutName,
        Some(c) => PathProblem::NameCharacter(c),
    }
}

/// The index whose digits start at `start` (after `[`), and the position after its `]`.
fn parse_index(chars: &[char], start: usize) -> Result<(usize, usize), (usize, PathProblem)> {
    let mut i = start;
    while chars.get(i).is_some_and(char::is_ascii_digit) {
        i += 1;
    }
    let digits: String = chars[start..i].iter().collect();
    if digits.is_empty() || chars.get(i) != Some(&']') {
        let problem = match chars.get(i) {
            None if !digits.is_empty() => PathProblem::MissingBracket,
            Some(c) if !digits.is_empty() => PathProblem::IndexCharacter(*c),
            _ => PathProblem::NotAnIndex,
        };
        return Err((i, problem));
    }
    let index = digits
        .parse::<usize>()
        .map_err(|_| (start, PathProblem::IndexTooLarge { digits }))?;
    Ok((index, i + 1))
}

/// Why a text is not a [`FieldPath`] (see [`OverrideError::BadPath`], which says where).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PathProblem {
    /// The text is empty.
    #[error("the path is empty: write field names separated by dots, e.g. `initial.beta_deg`")]
    Empty,
    /// A name is empty: two dots in a row, or a dot at either end.
    #[error("empty field name: write one name between dots, e.g. `initial.beta_deg`")]
    EmptyName,
    /// An index where a name must be (at the start, or after a dot).
    #[error("an index must follow a field name, e.g. `aero_scale[2]`")]
    IndexWithoutName,
    /// A character that names are not made of, where a name must be.
    #[error("`{0}` is not allowed in a field name: names are letters A–Z and a–z, digits and `_`")]
    NameCharacter(char),
    /// A character other than `.` or `[` after a name or an index.
    #[error(
        "`{0}` cannot follow a name or an index: write `.` before the next name, or `[i]` for an index"
    )]
    AfterName(char),
    /// The text ends inside an index.
    #[error("missing `]` after the index")]
    MissingBracket,
    /// A character other than a digit or `]` after an index's digits.
    #[error("`{0}` in an index: close it with `]`")]
    IndexCharacter(char),
    /// Brackets without a whole number in them (`[]`, `[-1]`, `[x]`).
    #[error("an index is a whole number ≥ 0 in brackets, e.g. `[2]`")]
    NotAnIndex,
    /// An index beyond the largest this machine's indices reach.
    #[error("index {digits} is too large (at most {})", usize::MAX)]
    IndexTooLarge {
        /// The index's digits as written.
        digits: String,
    },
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

    /// Each malformed path is refused at the character where it goes wrong, with what is wrong
    /// there.
    #[test]
    fn malformed_paths_name_the_character() {
        use PathProblem::*;
        let too_large = IndexTooLarge {
            digits: "99999999999999999999999".to_owned(),
        };
        for (text, at, problem) in [
            ("", 1, Empty),
            ("a..b", 3, EmptyName),
            (".a", 1, EmptyName),
            ("a.", 3, EmptyName),
            ("a[]", 3, NotAnIndex),
            ("a[-1]", 3, NotAnIndex),
            ("a[1", 4, MissingBracket),
            ("a[1x]", 4, IndexCharacter('x')),
            ("a[99999999999999999999999]", 3, too_large),
            ("[0]", 1, IndexWithoutName),
            ("a b", 2, AfterName(' ')),
            ("β", 1, NameCharacter('β')),
            ("a]", 2, AfterName(']')),
        ] {
            match text.parse::<FieldPath>() {
                Err(OverrideError::BadPath {
                    at: a, problem: p, ..
                }) => assert_eq!((a, p), (at, problem), "{text:?}"),
                other => panic!("{text:?} gave {other:?}"),
            }
        }
    }
}
