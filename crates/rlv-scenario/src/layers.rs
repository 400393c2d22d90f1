//! Scenario files that state only how they differ from another: a `base` file and the fields
//! that change.
//!
//! ```ron
//! // smc.ron, beside paper.ron: the paper's case with the conventional SMC.
//! (
//!     base: "paper.ron",
//!     name: "paper-smc",
//!     observer: None,
//!     filter: FirstOrder(tau_s: 0.02),
//!     controller: ConventionalSmc(outer: (k: 2.0, rho: 0.02, phi: 0.01), inner: (k: 30.0, rho: 8.0, phi: 0.02)),
//! )
//! ```
//!
//! The base (a path relative to the layer's folder) is read first, itself a full scenario or
//! another layer; each other field of the layer replaces the base's field of that name whole
//! (an enum field such as `controller` may switch variant), as a setting of that path does
//! ([`Scenario::with_settings`]). The result is checked as a full file is. Deeper changes
//! without repeating a group are `rlv-sim run --set PATH=VALUE`.

use std::path::Path;

use rlv_aero::ron_text::{self, line_column, RonError};
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};

use crate::error::ScenarioError;
use crate::overrides::node::split_raw_message;
use crate::overrides::{OverrideError, Setting};
use crate::schema::Scenario;

/// The most files a scenario may be built from, the layer included: a longer chain of bases
/// is refused (it is a cycle, or a mistake).
pub const MAX_LAYERS: usize = 8;

/// The top-level fields of a file, each value as its RON text in the file.
struct Entries<'a>(Vec<(String, &'a ron::value::RawValue)>);

impl<'de> Deserialize<'de> for Entries<'de> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Fields;
        impl<'de> Visitor<'de> for Fields {
            type Value = Entries<'de>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a group of fields")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Entries<'de>, A::Error> {
                let mut out = Vec::new();
                while let Some(key) = m.next_key::<String>()? {
                    out.push((key, m.next_value::<&'de ron::value::RawValue>()?));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_struct("Scenario", &[], Fields)
    }
}

/// The scenario of `text` (the file `file` in the folder `dir`): a full scenario, or a layer
/// over its base, read from `dir`. `depth` counts the files read before this one.
pub(crate) fn parse(
    file: &str,
    text: &str,
    dir: &Path,
    depth: usize,
) -> Result<Scenario, ScenarioError> {
    // A byte-order mark, which some editors write, is skipped as the full-file reader skips it.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let entries = match ron_text::read_with(text, |d| Entries::deserialize(d)) {
        Ok(e) if e.0.iter().any(|(k, _)| k == "base") => e,
        // A full scenario, or text the schema's reader explains better.
        _ => return Scenario::from_ron(file, text),
    };
    // The error at `offset` characters of the value `raw` (0: its start), located in the file.
    let at_offset =
        |raw: &ron::value::RawValue, (dl, dc): (usize, usize), field: &str, message: String| {
            // The parser borrows each value from `text`, at a character boundary.
            let start = (raw.get_ron().as_ptr() as usize).saturating_sub(text.as_ptr() as usize);
            let (line, column) = line_column(text.get(..start).unwrap_or(text));
            let (line, column) = if dl <= 1 {
                (line, column + dc.saturating_sub(1))
            } else {
                (line + dl - 1, dc)
            };
            ScenarioError::Parse(
                RonError {
                    line,
                    column,
                    field: Some(field.to_owned()),
                    message,
                }
                .in_file(file),
            )
        };
    let at = |raw: &ron::value::RawValue, field: &str, message: String| {
        at_offset(raw, (1, 1), field, message)
    };
    let mut base = None;
    let mut settings = Vec::new();
    for (i, (key, raw)) in entries.0.iter().enumerate() {
        if key != "base" && entries.0[..i].iter().any(|(k, _)| k == key) {
            return Err(at(
                raw,
                key,
                format!("the field `{key}` is given twice in this layer; keep one"),
            ));
        }
        if key == "base" {
            if base.is_some() {
                return Err(at(
                    raw,
                    "base",
                    "a layer has one base; remove the other".into(),
                ));
            }
            let name: String = raw.into_rust().map_err(|_| {
                at(
                    raw,
                    "base",
                    "expected the base scenario's file, relative to this one, in quotes (such as \"paper.ron\")".into(),
                )
            })?;
            base = Some((raw, name));
        } else {
            let path = key
                .parse()
                .map_err(|e: OverrideError| at(raw, key, e.to_string()))?;
            settings.push((
                *raw,
                Setting {
                    path,
                    value: raw.get_ron().to_owned(),
                },
            ));
        }
    }
    let Some((raw, name)) = base else {
        return Scenario::from_ron(file, text);
    };
    if depth + 1 >= MAX_LAYERS {
        return Err(at(
            raw,
            "base",
            format!("more than {MAX_LAYERS} files stand on one another (is a base its own base?); start the chain from a full scenario"),
        ));
    }
    let path = dir.join(&name);
    let (bfile, btext) = crate::read(&path)?;
    let bdir = path.parent().unwrap_or(Path::new("."));
    let below = parse(&bfile, &btext, bdir, depth + 1)?;
    let all: Vec<Setting> = settings.iter().map(|(_, s)| s.clone()).collect();
    let result = below.with_settings(&all).map_err(|e| {
        let key = match &e {
            OverrideError::Refused { path, .. } | OverrideError::UnknownField { path, .. } => {
                Some(path.as_str())
            }
            _ => None,
        };
        let Some((raw, _)) = settings
            .iter()
            .find(|(_, s)| key.is_some_and(|k| s.path.to_string() == k))
        else {
            return at(raw, "base", e.to_string());
        };
        match e {
            OverrideError::Refused { field, message, .. } => {
                match split_raw_message(raw.get_ron(), &message) {
                    // Where in the value, and the message without the field it repeats.
                    Some((dl, dc, rest)) => {
                        let rest = match rest.strip_prefix("field `") {
                            Some(r) => r.split_once("`: ").map_or(rest, |(_, m)| m),
                            None => rest,
                        };
                        at_offset(raw, (dl, dc), &field, rest.to_owned())
                    }
                    None => at(raw, &field, message),
                }
            }
            OverrideError::UnknownField { field, fields, .. } => at(
                raw,
                &field,
                format!(
                    "a scenario has no field `{field}`; its fields are: {}",
                    fields.join(", ")
                ),
            ),
            other => at(raw, "base", other.to_string()),
        }
    })?;
    // A relative vehicle, aero or command table file that the layer keeps from a base in another
    // folder would be read from the layer's folder when the scenario is built.
    if let Some(f) = kept_from_elsewhere(&below, bdir, &result, dir) {
        return Err(at(
            raw,
            "base",
            format!("the base `{name}` names the file `{f}` relative to its own folder, which is not this file's; put the layer beside its base or give the vehicle, aero and commands fields here"),
        ));
    }
    Ok(result)
}

/// The relative vehicle, aero or command table file that `result` (read from the folder `dir`)
/// keeps from its base `below` (read from `bdir`) when the base is in another folder: that file
/// would be read from `dir`, not from the base's folder, when the scenario is built. `None`
/// when there is none (or the folders are one).
pub fn kept_from_elsewhere(
    below: &Scenario,
    bdir: &Path,
    result: &Scenario,
    dir: &Path,
) -> Option<String> {
    let elsewhere = match (std::fs::canonicalize(bdir), std::fs::canonicalize(dir)) {
        (Ok(b), Ok(d)) => b != d,
        _ => bdir != dir,
    };
    let kept = relative_file(result).filter(|f| relative_file(below).as_ref() == Some(f));
    kept.filter(|_| elsewhere)
}

/// A vehicle, aerodynamic or command table file the scenario names by a relative path.
fn relative_file(s: &Scenario) -> Option<String> {
    s.named_files()
        .into_iter()
        .flatten()
        .find(|f| Path::new(f).is_relative())
        .map(str::to_owned)
}

/// The files a scenario file stands on, nearest first: its `base`, the base's base, and so on
/// (none for a full scenario). For callers that record what a result was made from (a
/// campaign's manifest hashes each); a base that cannot be read ends the list, as loading the
/// file would have failed there.
pub fn bases(path: &Path, text: &str) -> Vec<std::path::PathBuf> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Vec::new();
    let (mut dir, mut text) = (
        path.parent().unwrap_or(Path::new(".")).to_path_buf(),
        text.to_owned(),
    );
    while out.len() + 1 < MAX_LAYERS {
        let Ok(entries) = ron_text::read_with(&text, |d| Entries::deserialize(d)) else {
            break;
        };
        let Some(name) = entries
            .0
            .iter()
            .find(|(k, _)| k == "base")
            .and_then(|(_, raw)| raw.into_rust::<String>().ok())
        else {
            break;
        };
        let next = dir.join(name);
        let Ok((_, t)) = crate::read(&next) else {
            break;
        };
        dir = next.parent().unwrap_or(Path::new(".")).to_path_buf();
        out.push(next);
        text = t;
    }
    out
}
