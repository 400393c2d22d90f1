//! The summary's schema: every value of a [`Summary`] declared once, with its unit and how it
//! behaves under a last-bit change of the inputs, and the one flattening of a summary into
//! named values ([`Summary::entries`]) that the campaign tables, the comparison with a
//! reference, the reports and the Python package all read.
//!
//! A value has one **name**, dot-separated, with the elements of a list named by what they are
//! (`channels.alpha.rms_error_deg`, `moments.roll.total_variation_nm`,
//! `saturation.fraction.delta_a`, `observer_convergence.rate.entry_time_s`), and one
//! **location** in `summary.json`, where lists are indexed (`channels[0].rms_error_deg`): the
//! location is where the value is in the file (the summary's `non_finite` list gives
//! locations), the name is what every table and pattern calls it.

use result_compare::{Behaviour, Quantity};
use serde_json::Value as Json;

use super::Summary;

/// The unit of a summary value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Unit {
    /// Degrees.
    Deg,
    /// Radians per second.
    RadPerS,
    /// Radians per second squared.
    RadPerS2,
    /// Seconds.
    Seconds,
    /// Hertz.
    Hertz,
    /// Newton-metres.
    NewtonMetre,
    /// Newton-metres per second.
    NewtonMetrePerS,
    /// Per second (the rate of a modal coordinate).
    PerSecond,
    /// A fraction of the run's samples, in [0, 1].
    Fraction,
    /// A number of samples.
    Samples,
    /// A dimensionless number (a modal coordinate, a ratio of two norms).
    One,
}

impl Unit {
    /// The unit as the tables' metadata write it (`deg`, `rad/s^2`, `N m`, `1`).
    pub fn text(self) -> &'static str {
        match self {
            Unit::Deg => "deg",
            Unit::RadPerS => "rad/s",
            Unit::RadPerS2 => "rad/s^2",
            Unit::Seconds => "s",
            Unit::Hertz => "Hz",
            Unit::NewtonMetre => "N m",
            Unit::NewtonMetrePerS => "N m/s",
            Unit::PerSecond => "1/s",
            Unit::Fraction | Unit::One => "1",
            Unit::Samples => "samples",
        }
    }

    /// The magnitude below which a value of this unit counts as 0 when two runs are compared by
    /// orders of magnitude: 1 N·m (or N·m/s), 0.1 Hz, 1 ms, 10⁻³ of the run, one sample, and
    /// 10⁻⁹ of the unit otherwise.
    pub fn floor(self) -> f64 {
        match self {
            Unit::NewtonMetre | Unit::NewtonMetrePerS | Unit::Samples => 1.0,
            Unit::Hertz => 0.1,
            Unit::Seconds | Unit::Fraction => 1e-3,
            _ => 1e-9,
        }
    }
}

/// A declared number: its unit and behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Number {
    unit: Unit,
    behaviour: Behaviour,
}

/// The shape of a part of the summary.
#[derive(Debug, Clone, Copy)]
enum Node {
    /// A number, or a metric (a number, or why there is none).
    Number(Number),
    /// A text.
    Text,
    /// A flag.
    Flag,
    /// An object: its fields in the order of the summary's declaration.
    Object(&'static [(&'static str, Node)]),
    /// A list whose elements are named by their own `name` field.
    Named(&'static Node),
    /// A list of a fixed set of elements, each named, each with its own shape.
    Each(&'static [(&'static str, Node)]),
    /// A list of any length, its elements named by their index.
    Indexed(&'static Node),
    /// `null`, or the node.
    Optional(&'static Node),
}

const fn n(unit: Unit, behaviour: Behaviour) -> Node {
    Node::Number(Number { unit, behaviour })
}

const fn plain(unit: Unit) -> Node {
    n(unit, Behaviour::Plain)
}

const CHANNEL: Node = Node::Object(&[
    ("name", Node::Text),
    ("settle_time_s", n(Unit::Seconds, Behaviour::Crossing)),
    ("rms_error_deg", plain(Unit::Deg)),
    ("max_error_deg", plain(Unit::Deg)),
    ("residual_amplitude_deg", plain(Unit::Deg)),
    (
        "residual_frequency_hz",
        n(Unit::Hertz, Behaviour::Frequency),
    ),
]);

/// The estimation metrics of a loop whose disturbance is in `u`.
macro_rules! estimate {
    ($u:expr) => {
        Node::Object(&[
            ("rms_error", plain($u)),
            ("rms_truth", plain($u)),
            ("relative", plain(Unit::One)),
            ("relative_previous_sample", plain(Unit::One)),
            ("rms_truth_step", plain($u)),
            ("rms_euler_defect", plain($u)),
        ])
    };
}

/// The convergence metrics of an observer loop whose disturbance is in `u`.
macro_rules! convergence {
    ($u:expr) => {
        Node::Object(&[
            ("ball_radius", plain($u)),
            ("entry_time_s", plain(Unit::Seconds)),
            ("bound_s", plain(Unit::Seconds)),
            ("alpha", plain($u)),
            ("peak_truth", plain($u)),
        ])
    };
}

const MOMENT: Node = Node::Object(&[
    ("peak_nm", plain(Unit::NewtonMetre)),
    ("total_variation_nm", plain(Unit::NewtonMetre)),
    ("variation_rate_after_1s_nmps", plain(Unit::NewtonMetrePerS)),
    ("peak_first_2s_nm", plain(Unit::NewtonMetre)),
    ("peak_after_5s_nm", plain(Unit::NewtonMetre)),
]);

const MODE: Node = Node::Object(&[
    ("peak", plain(Unit::One)),
    ("peak_first_5s", plain(Unit::One)),
    ("peak_last_5s", plain(Unit::One)),
    ("peak_rate_per_s", plain(Unit::PerSecond)),
    ("rate_peak_first_5s", plain(Unit::PerSecond)),
    ("rate_peak_last_5s", plain(Unit::PerSecond)),
]);

const DEFLECTION: Node = Node::Object(&[
    ("name", Node::Text),
    ("rms_rate_first_5s_radps", plain(Unit::RadPerS)),
    ("rms_rate_last_5s_radps", plain(Unit::RadPerS)),
    ("peak_rate_first_5s_radps", plain(Unit::RadPerS)),
    ("peak_rate_last_5s_radps", plain(Unit::RadPerS)),
]);

/// A value per body axis p, q, r.
const RATES: Node = Node::Each(&[
    ("p", plain(Unit::RadPerS)),
    ("q", plain(Unit::RadPerS)),
    ("r", plain(Unit::RadPerS)),
]);

/// A fraction per surface δ_a, δ_f, δ_t.
const SURFACES: Node = Node::Each(&[
    ("delta_a", n(Unit::Fraction, Behaviour::Fraction)),
    ("delta_f", n(Unit::Fraction, Behaviour::Fraction)),
    ("delta_t", n(Unit::Fraction, Behaviour::Fraction)),
]);

const STOP: Node = Node::Object(&[
    ("kind", Node::Text),
    ("t_s", n(Unit::Seconds, Behaviour::Extent)),
    ("sample", n(Unit::Samples, Behaviour::Extent)),
    ("stage", Node::Text),
    ("message", Node::Text),
]);

const OUT_OF_GRID: Node = Node::Object(&[
    ("table", Node::Text),
    ("axis", Node::Text),
    ("samples", n(Unit::Samples, Behaviour::Extent)),
    ("first_t_s", plain(Unit::Seconds)),
]);

/// The summary as `summary.json` holds it (its `performance`, the machine's wall time, is not a
/// result of the run and is left out). The parts are declared in the order of the summary's
/// `non_finite` list: the run's extent, the channels, the estimates, the observer's
/// convergence, the surfaces' activity, the moments, the modes, the rates and the saturation.
const SUMMARY: Node = Node::Object(&[
    ("scenario", Node::Text),
    ("completed", Node::Flag),
    ("stop", Node::Optional(&STOP)),
    ("samples", n(Unit::Samples, Behaviour::Extent)),
    ("simulated_time_s", n(Unit::Seconds, Behaviour::Extent)),
    ("settle_band_deg", plain(Unit::Deg)),
    ("settle_dwell_s", plain(Unit::Seconds)),
    ("channels", Node::Named(&CHANNEL)),
    ("d_omega_estimate", estimate!(Unit::RadPerS)),
    ("d_w_estimate", estimate!(Unit::RadPerS2)),
    (
        "observer_convergence",
        Node::Each(&[
            ("attitude", convergence!(Unit::RadPerS)),
            ("rate", convergence!(Unit::RadPerS2)),
        ]),
    ),
    ("deflections", Node::Named(&DEFLECTION)),
    (
        "moments",
        Node::Each(&[("roll", MOMENT), ("pitch", MOMENT), ("yaw", MOMENT)]),
    ),
    (
        "elastic",
        Node::Each(&[("eta1", MODE), ("eta2", MODE), ("eta3", MODE)]),
    ),
    ("rate_peak_first_2s_radps", RATES),
    ("rate_peak_after_5s_radps", RATES),
    (
        "saturation",
        Node::Object(&[
            ("fraction", SURFACES),
            ("fraction_rate_limited", SURFACES),
            ("fraction_any", n(Unit::Fraction, Behaviour::Fraction)),
            ("rms_allocation_error_nm", plain(Unit::NewtonMetre)),
            ("time_s", n(Unit::Seconds, Behaviour::Accumulated)),
        ]),
    ),
    ("non_finite", Node::Indexed(&Node::Text)),
    (
        "domain",
        Node::Object(&[
            ("policy", Node::Text),
            ("gridded", Node::Flag),
            ("out_of_grid", Node::Indexed(&OUT_OF_GRID)),
        ]),
    ),
]);

/// One value of a summary.
#[derive(Debug, Clone, PartialEq)]
pub enum EntryValue {
    /// A number.
    Number(f64),
    /// A metric without a value, and why.
    Unavailable(String),
    /// A metric whose value is not finite (`NaN`, `inf`, `-inf`).
    NonFinite(String),
    /// A text.
    Text(String),
    /// A flag.
    Flag(bool),
    /// No value (no stop, for a run that completed).
    Null,
}

/// One value of a summary: its name, its location in `summary.json`, the value, and for a
/// number its unit and behaviour.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The name (`channels.alpha.rms_error_deg`).
    pub name: String,
    /// The location in `summary.json` (`channels[0].rms_error_deg`).
    pub location: String,
    /// The value.
    pub value: EntryValue,
    /// The unit and behaviour of a number or metric (`None` for a text, a flag or `null`).
    pub quantity: Option<(Unit, Behaviour)>,
    /// The location's parts, for [`Entry::json_order`].
    parts: Vec<Part>,
}

/// A part of a location: an object's key or a list's index.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Part {
    Key(String),
    Index(usize),
}

impl Entry {
    /// The order of the entry in a JSON object whose keys are sorted (the order of the columns
    /// of a campaign's tables): keys by text, list elements by index.
    pub fn json_order(&self) -> impl Ord + '_ {
        &self.parts
    }

    /// The comparison's quantity of a number or metric.
    pub fn compared_as(&self) -> Option<Quantity> {
        self.quantity.map(|(u, b)| Quantity::new(b, u.floor()))
    }

    /// Whether the entry is a metric of the run (a number or metric outside its identity,
    /// outcome and extent: not `samples`, not the stop, not the list of non-finite values).
    pub fn is_metric(&self) -> bool {
        self.quantity.is_some()
            && !matches!(
                self.parts.first(),
                Some(Part::Key(k)) if matches!(k.as_str(), "samples" | "stop")
            )
    }
}

impl Summary {
    /// Every value of the summary, in the order of the schema's declaration: the one flattening
    /// of a summary (see the module's documentation).
    pub fn entries(&self) -> Vec<Entry> {
        let mut out = Vec::new();
        // A summary is plain data: serializing it cannot fail.
        if let Ok(json) = serde_json::to_value(self) {
            walk(&SUMMARY, &json, &mut Path::default(), &mut out);
        }
        out
    }
}

/// Where the walk is: the name, the location and its parts so far.
#[derive(Default, Clone)]
struct Path {
    name: String,
    location: String,
    parts: Vec<Part>,
}

impl Path {
    fn key(&self, k: &str) -> Self {
        let join = |s: &str| {
            if s.is_empty() {
                k.to_owned()
            } else {
                format!("{s}.{k}")
            }
        };
        let mut parts = self.parts.clone();
        parts.push(Part::Key(k.to_owned()));
        Self {
            name: join(&self.name),
            location: join(&self.location),
            parts,
        }
    }

    fn element(&self, i: usize, label: &str) -> Self {
        let mut parts = self.parts.clone();
        parts.push(Part::Index(i));
        Self {
            name: format!("{}.{label}", self.name),
            location: format!("{}[{i}]", self.location),
            parts,
        }
    }

    fn entry(&self, value: EntryValue, quantity: Option<(Unit, Behaviour)>) -> Entry {
        Entry {
            name: self.name.clone(),
            location: self.location.clone(),
            value,
            quantity,
            parts: self.parts.clone(),
        }
    }
}

fn walk(node: &Node, v: &Json, at: &mut Path, out: &mut Vec<Entry>) {
    match (node, v) {
        (Node::Optional(_), Json::Null) => out.push(at.entry(EntryValue::Null, None)),
        (Node::Optional(inner), v) => walk(inner, v, at, out),
        (Node::Number(d), v) => out.push(at.entry(number(v), Some((d.unit, d.behaviour)))),
        (Node::Text, v) => {
            let text = v.as_str().map_or_else(|| v.to_string(), str::to_owned);
            out.push(at.entry(EntryValue::Text(text), None));
        }
        (Node::Flag, v) => out.push(at.entry(EntryValue::Flag(v.as_bool() == Some(true)), None)),
        (Node::Object(fields), Json::Object(o)) => {
            for (k, field) in *fields {
                if let Some(x) = o.get(*k) {
                    walk(field, x, &mut at.key(k), out);
                }
            }
        }
        (Node::Named(item), Json::Array(items)) => {
            for (i, x) in items.iter().enumerate() {
                let own = x.get("name").and_then(Json::as_str);
                let label = own.map_or_else(|| i.to_string(), str::to_owned);
                walk(item, x, &mut at.element(i, &label), out);
            }
        }
        (Node::Each(elements), Json::Array(items)) => {
            for (i, (x, (label, item))) in items.iter().zip(*elements).enumerate() {
                walk(item, x, &mut at.element(i, label), out);
            }
        }
        (Node::Indexed(item), Json::Array(items)) => {
            for (i, x) in items.iter().enumerate() {
                walk(item, x, &mut at.element(i, &i.to_string()), out);
            }
        }
        // A part of another shape than declared (a summary of another version): nothing of it
        // is read.
        _ => {}
    }
}

/// A number or metric as `summary.json` holds it: a number, `{"unavailable": reason}` or
/// `{"non_finite": "NaN"}`.
fn number(v: &Json) -> EntryValue {
    let text = |key: &str| v.get(key).and_then(Json::as_str).map(str::to_owned);
    match v {
        Json::Number(x) => EntryValue::Number(x.as_f64().unwrap_or(f64::NAN)),
        _ => match (text("unavailable"), text("non_finite")) {
            (Some(reason), _) => EntryValue::Unavailable(reason),
            (None, Some(value)) => EntryValue::NonFinite(value),
            (None, None) => EntryValue::Null,
        },
    }
}

/// The unit and behaviour of the summary value named `name`
/// (`channels.alpha.settle_time_s`), if the schema declares one.
pub fn quantity_of(name: &str) -> Option<(Unit, Behaviour)> {
    let mut node = &SUMMARY;
    for part in name.split('.') {
        let here = match node {
            Node::Optional(inner) => inner,
            other => other,
        };
        node = match here {
            Node::Object(fields) | Node::Each(fields) => {
                &fields.iter().find(|(k, _)| *k == part)?.1
            }
            Node::Named(item) | Node::Indexed(item) => item,
            Node::Number(_) | Node::Text | Node::Flag | Node::Optional(_) => return None,
        };
    }
    match node {
        Node::Number(d) => Some((d.unit, d.behaviour)),
        _ => None,
    }
}
