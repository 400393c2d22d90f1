//! A run's results as `result-compare` sees them: every value of the summary by its name, the
//! logged trajectory's columns, each number with the quantity the schema declares for it.

use result_compare::{Behaviour, Item, Quantity, Results, Sensitivity};

use super::schema::{quantity_of, EntryValue};
use super::Summary;
use crate::trajectory::{COLUMNS, UNITS};

/// The results of a run of class `sensitivity`: every value of `summary` under `summary.` by
/// its name (a metric without a value as the text of its reason, under `.unavailable` or
/// `.non_finite`), and the logged `trajectory` columns under `trajectory.`. For a run that is
/// not smooth, which tables a diverging run crossed on its way out, and when, is left out: it
/// is more fragile than the stop time (a run stopped a few samples earlier crossed none). For
/// a diverging run the metrics are left out too: the values it reaches on its way out grow
/// with the time it stops, and a last-bit change of the inputs moves them by orders of
/// magnitude; it is compared by how and when it stops (`samples`, the stop's kind, stage and
/// time: not its message, which names the first quantity to leave the domain, as fragile as
/// the tables crossed) and its trajectory.
///
/// In a chaotic run, a crossing time that was not reached (a channel not settled) is the time
/// the run reached (`simulated_time_s`: not crossed by then), compared like any crossing: a
/// channel that settles near the end of one run and not in the other is one outcome within the
/// class's factor, as a last-bit change makes it; one that settles early in one run and never
/// in the other is a difference.
pub fn results(
    sensitivity: Sensitivity,
    summary: &Summary,
    trajectory: &[(&str, &[f64])],
) -> Results {
    let mut results = Results::new(sensitivity);
    for e in summary.entries() {
        if sensitivity != Sensitivity::Smooth && e.name.starts_with("domain.out_of_grid.") {
            continue;
        }
        if sensitivity == Sensitivity::Diverging && (e.is_metric() || e.name == "stop.message") {
            continue;
        }
        let path = format!("summary.{}", e.name);
        let quantity = e.compared_as();
        let item = match (e.value, quantity) {
            (EntryValue::Number(x), q) => Item::Number(x, q.unwrap_or_else(|| column(None))),
            (EntryValue::Unavailable(_), Some(q))
                if sensitivity == Sensitivity::Chaotic && q.behaviour == Behaviour::Crossing =>
            {
                Item::Number(summary.simulated_time_s, q)
            }
            (EntryValue::Unavailable(reason), _) => {
                results.insert(format!("{path}.unavailable"), Item::Text(reason));
                continue;
            }
            (EntryValue::NonFinite(value), _) => {
                results.insert(format!("{path}.non_finite"), Item::Text(value));
                continue;
            }
            (EntryValue::Text(t), _) => Item::Text(t),
            (EntryValue::Flag(b), _) => Item::Flag(b),
            (EntryValue::Null, _) => Item::Null,
        };
        results.insert(path, item);
    }
    let columns: Vec<(&str, &[f64], Quantity)> = trajectory
        .iter()
        .map(|(name, values)| (*name, *values, column(Some(name))))
        .collect();
    results.signals("trajectory", &columns);
    results
}

/// The quantity of the compared path `path` (`summary.channels.alpha.settle_time_s`,
/// `trajectory.alpha_rad`, `trajectory.alpha_rad.rms`, `trajectory.rows`), for reading a
/// snapshot text; `None` for a path the schema does not know.
pub fn quantity(path: &str) -> Option<Quantity> {
    if let Some(name) = path.strip_prefix("summary.") {
        let (unit, behaviour) = quantity_of(name)?;
        return Some(Quantity::new(behaviour, unit.floor()));
    }
    let signal = path.strip_prefix("trajectory.")?;
    if signal == "rows" {
        return Some(Quantity::new(Behaviour::Extent, 1.0));
    }
    let name = signal
        .strip_suffix(".rms")
        .or_else(|| signal.strip_suffix(".peak"))
        .unwrap_or(signal);
    COLUMNS.contains(&name).then(|| column(Some(name)))
}

/// The quantity of a trajectory column, from its unit: a plain value whose floor is 1 ms for a
/// time, 1 N·m for a moment and 10⁻⁹ of its unit otherwise.
fn column(name: Option<&str>) -> Quantity {
    let unit = name
        .and_then(|n| COLUMNS.iter().position(|c| *c == n))
        .map_or("1", |i| UNITS[i]);
    let floor = match unit {
        "s" => 1e-3,
        "N m" => 1.0,
        _ => 1e-9,
    };
    Quantity::new(Behaviour::Plain, floor)
}
