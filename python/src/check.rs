//! A scenario (with overrides) or a campaign file checked as `rlv-sim check` checks it, its
//! report handed to Python as the JSON of the one report type of each kind of file
//! ([`ScenarioCheck`], [`CampaignCheck`]) with its text.

use std::path::PathBuf;

use pyo3::prelude::*;
use rlv_campaign::{chain, is_campaign_text, CampaignCheck, Prepared};
use rlv_sim::check::ScenarioCheck;
use serde::Serialize;
use serde_json::Value;

use crate::errors::{argument_error, input_error, input_error_saying};
use crate::failure::Failure;
use crate::run::{json, load};

/// Validates a scenario (with overrides) or a campaign file, as `rlv-sim check` does: the JSON
/// of its check with `kind` (`"scenario"` or `"campaign"`) and `text`, what the command prints
/// (for a campaign, without the cost the command measures on a short run of each design).
#[pyfunction]
#[pyo3(signature = (path, overrides = Vec::new(), allow_large = false, dict = None))]
pub(crate) fn check(
    py: Python<'_>,
    path: PathBuf,
    overrides: Vec<(String, crate::run::OverrideValue)>,
    allow_large: bool,
    dict: Option<String>,
) -> PyResult<String> {
    let file = path.display().to_string();
    if let Some(json) = dict {
        let built = load(py, &path, Some(&json), &overrides, allow_large, true)?;
        return report("scenario", &ScenarioCheck::of(&file, &built));
    }
    let text = rlv_files::read_text(&path)
        .map_err(|e| input_error_saying(py, &e, format!("{file}: {}", chain(&e))))?;
    if !is_campaign_text(&text) {
        let built = load(py, &path, None, &overrides, allow_large, true)?;
        return report("scenario", &ScenarioCheck::of(&file, &built));
    }
    if !overrides.is_empty() {
        let f = Failure::new("argument.value")
            .in_file(&file)
            .at_field("overrides");
        let message = format!(
            "{file}: overrides apply to a scenario; a campaign's values are its dispersions"
        );
        return Err(argument_error(py, f, message));
    }
    let p = Prepared::load(&path).map_err(|e| input_error(py, &e))?;
    report("campaign", &CampaignCheck::of(&file, &p))
}

/// The JSON of `check` with its `kind` and its `text`.
fn report(kind: &str, check: &(impl Serialize + std::fmt::Display)) -> PyResult<String> {
    let mut value = serde_json::to_value(check)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    if let Value::Object(fields) = &mut value {
        fields.insert("kind".to_owned(), Value::from(kind));
        fields.insert("text".to_owned(), Value::from(check.to_string()));
    }
    json(&value)
}
