//! A scenario given as a Python dict: the scenario file's fields in serde's JSON form (a
//! struct is a dict, an enum variant with fields a dict of one key, `{"Sine": {...}}`, a unit
//! variant its name, `"Implicit"`), with an optional `base` file whose fields the dict's
//! replace whole, as a layer file's do ([`rlv_scenario::layers`]); and a scenario file as such a
//! dict.

use std::path::Path;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rlv_sim::Scenario;
use serde_json::Value;

use crate::errors::{described, input_error};
use crate::failure::Failure;

/// The scenario of the dict `json` (its JSON text), named `file` in errors, its `base` and the
/// files it names read relative to `file`'s folder. A value the schema refuses is a
/// `ValueError` naming the field by its path (`commands.Sine.period_s`).
pub(crate) fn scenario_of_dict(py: Python<'_>, file: &Path, json: &str) -> PyResult<Scenario> {
    let name = file.display().to_string();
    let refuse = |field: Option<String>, message: String| {
        let mut f = Failure::new("scenario.dict");
        f.file = Some(name.clone());
        f.field = field;
        described(py, PyValueError::new_err(message), &f)
    };
    let mut value: Value = serde_json::from_str(json)
        .map_err(|e| refuse(None, format!("{name}: not a scenario dict ({e})")))?;
    let Value::Object(fields) = &mut value else {
        return Err(refuse(
            None,
            format!("{name}: a scenario dict is a dict of its fields"),
        ));
    };
    if let Some(base) = fields.remove("base") {
        let Value::String(base) = base else {
            let message = format!("{name}: field `base`: the base scenario is a file name (a str), relative to the current folder");
            return Err(refuse(Some("base".into()), message));
        };
        let dir = file.parent().unwrap_or(Path::new("."));
        let base_file = dir.join(&base);
        let scenario = Scenario::load(&base_file).map_err(|e| input_error(py, &e))?;
        let Ok(Value::Object(mut merged)) = serde_json::to_value(&scenario) else {
            let message = format!("{name}: the base `{base}` does not convert to a dict");
            return Err(refuse(None, message));
        };
        // Each field of the dict replaces the base's whole, as in a layer file.
        merged.extend(std::mem::take(fields));
        let out = deserialize(Value::Object(merged), &name, &refuse)?;
        // A relative file the dict keeps from a base in another folder would be read from the
        // dict's folder, as a layer file's would (refused there too).
        let bdir = base_file.parent().unwrap_or(Path::new("."));
        if let Some(f) = rlv_scenario::layers::kept_from_elsewhere(&scenario, bdir, &out, dir) {
            let message = format!(
                "{name}: field `base`: the base `{base}` names the file `{f}` relative to its own folder, which is not the current folder: give the vehicle, aero and commands fields in the dict, or run from the base's folder"
            );
            return Err(refuse(Some("base".into()), message));
        }
        return Ok(out);
    }
    deserialize(value, &name, &refuse)
}

/// The scenario of a dict's `value`, a refused field named by its path (`None` at the top).
fn deserialize(
    value: Value,
    name: &str,
    refuse: &dyn Fn(Option<String>, String) -> PyErr,
) -> PyResult<Scenario> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        match path.as_str() {
            "." | "" => refuse(None, format!("{name}: {}", e.inner())),
            _ => {
                let message = format!("{name}: field `{path}`: {}", e.inner());
                refuse(Some(path), message)
            }
        }
    })
}

/// The scenario file at `path` (a layer with its bases merged) as the JSON text of its dict.
#[pyfunction]
pub(crate) fn scenario_json(py: Python<'_>, path: std::path::PathBuf) -> PyResult<String> {
    let scenario = Scenario::load(&path).map_err(|e| input_error(py, &e))?;
    serde_json::to_string(&scenario).map_err(|e| PyValueError::new_err(e.to_string()))
}
