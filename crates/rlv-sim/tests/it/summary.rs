//! The summary's schema covers the summary: every value `summary.json` holds is declared once,
//! with a unique name and its unit; the campaign tables' order is that of a JSON object with
//! sorted keys; the comparison sees every value.

use std::collections::BTreeSet;

use rlv_scenario::domain::{GridAxis, OutOfGrid};
use rlv_sim::summary::{quantity_of, Entry, EntryValue, Metric, StopSummary, Summary};
use rlv_sim::{run_scenario, Scenario};
use serde_json::Value;

use crate::common::scenarios;

/// A summary with every part filled: a short run of the paper's scenario, with a stop, a value
/// off a table's grid, a non-finite metric and an unavailable one.
fn full_summary() -> Summary {
    let mut s = Scenario::load(&scenarios().join("paper.ron")).unwrap();
    s.duration_s = rlv_scenario::Seconds::new(6.0).unwrap();
    let b = s.build("paper.ron", &scenarios()).unwrap();
    let mut summary = run_scenario(&b, &mut ()).summary;
    let stop = cascade_sim::Stop::<std::io::Error> {
        t: 5.5,
        k: 5500,
        stage: cascade_sim::Stage::Control,
        reason: cascade_sim::StopReason::Requested,
    };
    summary.stop = Some(StopSummary::of(&stop));
    summary.domain.out_of_grid.push(OutOfGrid {
        table: "CL".into(),
        axis: GridAxis::Alpha,
        samples: 3,
        first_t_s: 0.25,
    });
    summary.moments[1].peak_nm = Metric::of(f64::NAN);
    summary.channels[2].settle_time_s = Metric::Unavailable("not settled".into());
    summary.non_finite = vec!["moments[1].peak_nm".into()];
    summary
}

/// Every leaf of a JSON value by its location (`channels[0].rms_error_deg`).
fn leaves(v: &Value, at: &str, out: &mut BTreeSet<String>) {
    let join = |k: &str| {
        if at.is_empty() {
            k.to_owned()
        } else {
            format!("{at}.{k}")
        }
    };
    match v {
        Value::Object(o) => o.iter().for_each(|(k, x)| leaves(x, &join(k), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| leaves(x, &format!("{at}[{i}]"), out)),
        _ => {
            out.insert(at.to_owned());
        }
    }
}

/// The JSON leaf an entry stands for.
fn leaf(e: &Entry) -> String {
    match e.value {
        EntryValue::Unavailable(_) => format!("{}.unavailable", e.location),
        EntryValue::NonFinite(_) => format!("{}.non_finite", e.location),
        _ => e.location.clone(),
    }
}

#[test]
fn the_schema_declares_every_value_of_the_summary_once() {
    let summary = full_summary();
    let mut json = serde_json::to_value(&summary).unwrap();
    json.as_object_mut().unwrap().remove("performance");
    let mut expected = BTreeSet::new();
    leaves(&json, "", &mut expected);
    let entries = summary.entries();
    let got: BTreeSet<String> = entries.iter().map(leaf).collect();
    assert_eq!(
        got, expected,
        "the schema and summary.json hold other values"
    );
    assert_eq!(got.len(), entries.len(), "a value appears twice");
    let names: BTreeSet<&str> = entries.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names.len(), entries.len(), "two values share a name");
    for e in &entries {
        let is_number = matches!(
            e.value,
            EntryValue::Number(_) | EntryValue::Unavailable(_) | EntryValue::NonFinite(_)
        );
        assert_eq!(e.quantity.is_some(), is_number, "{}: {:?}", e.name, e.value);
        assert_eq!(quantity_of(&e.name), e.quantity, "{}", e.name);
    }
}

#[test]
fn names_say_what_the_elements_are() {
    let summary = full_summary();
    let entries = summary.entries();
    let find = |name: &str| {
        entries
            .iter()
            .find(|e| e.name == name)
            .unwrap_or_else(|| panic!("no {name}"))
    };
    for (name, location, unit) in [
        (
            "channels.alpha.rms_error_deg",
            "channels[0].rms_error_deg",
            "deg",
        ),
        (
            "moments.roll.total_variation_nm",
            "moments[0].total_variation_nm",
            "N m",
        ),
        ("saturation.fraction.delta_t", "saturation.fraction[2]", "1"),
        (
            "observer_convergence.rate.peak_truth",
            "observer_convergence[1].peak_truth",
            "rad/s^2",
        ),
        (
            "elastic.eta2.peak_rate_per_s",
            "elastic[1].peak_rate_per_s",
            "1/s",
        ),
        (
            "deflections.delta_f.rms_rate_first_5s_radps",
            "deflections[1].rms_rate_first_5s_radps",
            "rad/s",
        ),
        (
            "rate_peak_after_5s_radps.q",
            "rate_peak_after_5s_radps[1]",
            "rad/s",
        ),
        (
            "d_w_estimate.rms_error",
            "d_w_estimate.rms_error",
            "rad/s^2",
        ),
        ("stop.t_s", "stop.t_s", "s"),
        (
            "domain.out_of_grid.0.samples",
            "domain.out_of_grid[0].samples",
            "samples",
        ),
    ] {
        let e = find(name);
        assert_eq!(e.location, location);
        assert_eq!(e.quantity.map(|(u, _)| u.text()), Some(unit), "{name}");
    }
    assert_eq!(
        summary.non_finite,
        ["moments[1].peak_nm"],
        "the non-finite list names locations in summary.json"
    );
}

#[test]
fn the_metrics_sorted_for_the_tables_follow_sorted_json_keys() {
    let summary = full_summary();
    let mut metrics: Vec<Entry> = summary
        .entries()
        .into_iter()
        .filter(Entry::is_metric)
        .collect();
    metrics.sort_by(|a, b| a.json_order().cmp(&b.json_order()));
    // serde_json's objects keep their keys sorted: its walk is the tables' column order.
    let mut json = serde_json::to_value(&summary).unwrap();
    let o = json.as_object_mut().unwrap();
    for k in [
        "scenario",
        "completed",
        "stop",
        "performance",
        "non_finite",
        "samples",
    ] {
        o.remove(k);
    }
    let mut sorted = Vec::new();
    numbers(&json, "", &mut sorted);
    let got: Vec<String> = metrics.iter().map(leaf).collect();
    assert_eq!(got, sorted);
}

/// The locations of the numbers and metrics of a JSON value, in its own order.
fn numbers(v: &Value, at: &str, out: &mut Vec<String>) {
    let join = |k: &str| {
        if at.is_empty() {
            k.to_owned()
        } else {
            format!("{at}.{k}")
        }
    };
    match v {
        Value::Object(o)
            if o.len() == 1 && (o.contains_key("unavailable") || o.contains_key("non_finite")) =>
        {
            let k = o.keys().next().unwrap();
            out.push(format!("{at}.{k}"));
        }
        Value::Object(o) => o.iter().for_each(|(k, x)| numbers(x, &join(k), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| numbers(x, &format!("{at}[{i}]"), out)),
        Value::Number(_) => out.push(at.to_owned()),
        _ => {}
    }
}
