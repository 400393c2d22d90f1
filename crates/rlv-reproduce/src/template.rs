//! A minimal template filler: `{{name}}` placeholders replaced by named values.
//!
//! The report's prose lives in a template so that every number in it is visibly a
//! placeholder. Filling is strict: a placeholder without a value, a value without a
//! placeholder, or a malformed placeholder is an error, so prose and code cannot drift apart.

use std::collections::{BTreeMap, BTreeSet};

use thiserror::Error;

/// Why a template could not be filled.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum TemplateError {
    /// `{{` without a closing `}}`, or a name that is not `[a-z0-9_]+`.
    #[error("line {line}: malformed placeholder `{text}`; write `{{{{name}}}}` with a name of a–z, 0–9 and _")]
    Malformed {
        /// Line in the template (1-based).
        line: usize,
        /// The text from `{{` on (at most 40 characters).
        text: String,
    },
    /// Placeholders that no value fills.
    #[error("placeholders without a value: {}; compute them or remove them from the template", .0.join(", "))]
    Missing(Vec<String>),
    /// Values that no placeholder uses.
    #[error("values that the template does not use: {}; use them in the template or stop computing them", .0.join(", "))]
    Unused(Vec<String>),
}

/// The placeholder names of `template`, in order of appearance (repeats included).
pub fn placeholders(template: &str) -> Result<Vec<&str>, TemplateError> {
    Ok(pieces(template)?
        .into_iter()
        .filter_map(|p| match p {
            Piece::Name(n) => Some(n),
            Piece::Text(_) => None,
        })
        .collect())
}

/// `template` with every `{{name}}` replaced by `values[name]`. Every placeholder must have a
/// value and every value must be used.
pub fn fill(template: &str, values: &BTreeMap<String, String>) -> Result<String, TemplateError> {
    let used: BTreeSet<&str> = placeholders(template)?.into_iter().collect();
    let missing: Vec<String> = used
        .iter()
        .filter(|n| !values.contains_key(**n))
        .map(|n| (*n).to_owned())
        .collect();
    if !missing.is_empty() {
        return Err(TemplateError::Missing(missing));
    }
    let unused: Vec<String> = values
        .keys()
        .filter(|k| !used.contains(k.as_str()))
        .cloned()
        .collect();
    if !unused.is_empty() {
        return Err(TemplateError::Unused(unused));
    }
    let mut out = String::with_capacity(template.len() * 2);
    for p in pieces(template)? {
        match p {
            Piece::Text(t) => out.push_str(t),
            Piece::Name(n) => out.push_str(&values[n]),
        }
    }
    Ok(out)
}

/// A part of a template.
enum Piece<'a> {
    Text(&'a str),
    Name(&'a str),
}

fn pieces(template: &str) -> Result<Vec<Piece<'_>>, TemplateError> {
    let mut out = Vec::new();
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push(Piece::Text(&rest[..open]));
        let after = &rest[open + 2..];
        let malformed = || TemplateError::Malformed {
            line: template[..template.len() - rest.len() + open]
                .matches('\n')
                .count()
                + 1,
            text: rest[open..].chars().take(40).collect(),
        };
        let close = after.find("}}").ok_or_else(malformed)?;
        let name = &after[..close];
        let valid = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !valid {
            return Err(malformed());
        }
        out.push(Piece::Name(name));
        rest = &after[close + 2..];
    }
    out.push(Piece::Text(rest));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect()
    }

    #[test]
    fn fills_every_placeholder_and_keeps_single_braces() {
        let t = "a {{x}} b {{y_2}} c {{x}} u_{k} {}";
        let out = fill(t, &values(&[("x", "1"), ("y_2", "two")])).unwrap();
        assert_eq!(out, "a 1 b two c 1 u_{k} {}");
        assert_eq!(placeholders(t).unwrap(), ["x", "y_2", "x"]);
    }

    #[test]
    fn a_missing_value_is_an_error() {
        let err = fill("{{a}} {{b}}", &values(&[("a", "1")])).unwrap_err();
        assert_eq!(err, TemplateError::Missing(vec!["b".into()]));
    }

    #[test]
    fn an_unused_value_is_an_error() {
        let err = fill("{{a}}", &values(&[("a", "1"), ("b", "2")])).unwrap_err();
        assert_eq!(err, TemplateError::Unused(vec!["b".into()]));
    }

    #[test]
    fn malformed_placeholders_are_errors_with_their_line() {
        for (t, line) in [
            ("ok\n{{open", 2),
            ("{{Upper}}", 1),
            ("a\nb\n{{}}", 3),
            ("{{with space}}", 1),
        ] {
            match fill(t, &BTreeMap::new()) {
                Err(TemplateError::Malformed { line: l, .. }) => assert_eq!(l, line, "{t:?}"),
                other => panic!("{t:?}: {other:?}"),
            }
        }
    }
}
