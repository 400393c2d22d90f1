//! Deterministic SVG figures: a grid of panels sharing one x axis, one legend per figure,
//! lines, min/max bands, point markers (scatter plots) and step outlines (histograms), linear
//! and logarithmic y axes.
//!
//! One job: turn numbers into SVG text that is the same, byte for byte, on every machine. It
//! writes fixed-precision numbers and nothing that depends on the machine (no fonts are
//! measured, no clock is read, no hash map is iterated), so the same [`Figure`] gives the same
//! bytes on every run and a figure committed to a repository can be checked by regenerating it.
//!
//! What it does not do: no data reduction (the caller decimates or bins), no axis inference
//! beyond the y range (the x range is given), no text measurement (label widths are bounded
//! by a per-character estimate), no interactivity.
//!
//! Key design decision: the layout is computed first ([`layout`]) and then drawn ([`render`]),
//! so that the placement of the legend and the panels can be tested without parsing SVG. Ticks
//! are "nice" steps of 1, 2 or 5 × 10^k computed as integer multiples ([`linear_ticks`]), so
//! zero is exactly zero and an end that is a multiple gets its tick. Why the project keeps this
//! plotter rather than a plotting library: `docs/design-notes.md`, "Figures".
//!
//! # Example
//!
//! ```
//! use svg_figures::{render, Figure, Panel, Series, Trace};
//!
//! let fig = Figure {
//!     title: "A ramp".into(),
//!     subtitle: None,
//!     xlabel: "t (s)".into(),
//!     x_range: (0.0, 2.0),
//!     columns: 1,
//!     panels: vec![Panel::new(
//!         "y",
//!         vec![Series {
//!             label: "ramp".into(),
//!             color: "#1f77b4",
//!             dashed: false,
//!             trace: Trace::Line { x: vec![0.0, 2.0], y: vec![0.0, 1.0] },
//!         }],
//!     )],
//! };
//! let svg = render(&fig);
//! assert!(svg.starts_with("<svg") && svg == render(&fig));
//! ```

use std::fmt::Write;

/// What a series draws.
#[derive(Debug, Clone)]
pub enum Trace {
    /// A line through the points (x, y); a non-finite value breaks it.
    Line {
        /// Abscissae, in the figure's x units.
        x: Vec<f64>,
        /// Ordinates, one per abscissa (extra values of the longer vector are ignored).
        y: Vec<f64>,
    },
    /// A min/max envelope per column at x: filled between `lo` and `hi`, outlined. Where a
    /// column holds one sample (`lo == hi`) the band is a line; a non-finite value breaks it.
    Band {
        /// Abscissae of the columns.
        x: Vec<f64>,
        /// Lower bound per column.
        lo: Vec<f64>,
        /// Upper bound per column.
        hi: Vec<f64>,
    },
    /// A marker (a small filled circle) at each point (x, y): a scatter plot. A point with a
    /// non-finite coordinate is not drawn.
    Points {
        /// Abscissae.
        x: Vec<f64>,
        /// Ordinates, one per abscissa.
        y: Vec<f64>,
    },
    /// A histogram's step outline: bin `i` spans `edges[i]..edges[i + 1]` at height
    /// `counts[i]`, drawn from the zero baseline up and back down (so the y range includes 0);
    /// `filled` shades the area under it. `edges` has one more element than `counts` (extra
    /// values are ignored); a non-finite value breaks the outline.
    Steps {
        /// Bin edges, increasing, `counts.len() + 1` of them.
        edges: Vec<f64>,
        /// Height of each bin (a count, or a density).
        counts: Vec<f64>,
        /// Whether the area under the outline is shaded.
        filled: bool,
    },
}

impl Trace {
    /// The points as (x, lower, upper).
    fn points(&self) -> Vec<(f64, f64, f64)> {
        match self {
            Trace::Line { x, y } | Trace::Points { x, y } => {
                x.iter().zip(y).map(|(x, y)| (*x, *y, *y)).collect()
            }
            Trace::Steps { edges, counts, .. } => step_outline(edges, counts)
                .into_iter()
                .map(|(x, y)| (x, y, y))
                .collect(),
            Trace::Band { x, lo, hi } => x
                .iter()
                .zip(lo.iter().zip(hi))
                .map(|(x, (l, h))| (*x, *l, *h))
                .collect(),
        }
    }
}

/// The outline of a histogram: from (e₀, 0) up to the first bin's height, across every bin,
/// and down to (eₙ, 0) at the last edge; empty without a complete bin.
fn step_outline(edges: &[f64], counts: &[f64]) -> Vec<(f64, f64)> {
    let bins = counts.len().min(edges.len().saturating_sub(1));
    if bins == 0 {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(2 * bins + 2);
    out.push((edges[0], 0.0));
    for (w, c) in edges.windows(2).zip(counts) {
        out.push((w[0], *c));
        out.push((w[1], *c));
    }
    out.push((edges[bins], 0.0));
    out
}

/// One series of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend entry; series of one figure with the same label share one entry.
    pub label: String,
    /// An SVG colour, e.g. `"#1f77b4"`.
    pub color: &'static str,
    /// Whether a line (and its legend swatch) is dashed.
    pub dashed: bool,
    /// What the series draws.
    pub trace: Trace,
}

/// The scale of a panel's y axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear, with "nice" ticks ([`linear_ticks`]).
    Linear,
    /// Logarithmic, in whole decades; values ≤ 0 are not drawn.
    Log,
}

/// One panel.
#[derive(Debug, Clone)]
pub struct Panel {
    /// A heading above the panel's plot area (for panels told apart by more than the y label).
    pub title: Option<String>,
    /// The y axis label, drawn rotated left of the plot area.
    pub ylabel: String,
    /// Drawn last to first, so that the first (the quantity the panel is about) is on top.
    pub series: Vec<Series>,
    /// Fix the y-range to the data with x ≥ this value (earlier points are clipped).
    pub range_from_x: Option<f64>,
    /// The y axis scale.
    pub scale: Scale,
}

impl Panel {
    /// A linear panel without heading.
    pub fn new(ylabel: impl Into<String>, series: Vec<Series>) -> Self {
        Self {
            title: None,
            ylabel: ylabel.into(),
            series,
            range_from_x: None,
            scale: Scale::Linear,
        }
    }
}

/// One figure: panels laid out row by row in `columns` columns, sharing the x range.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The heading, centred at the top.
    pub title: String,
    /// A second line under the title (how the data were sampled and decimated).
    pub subtitle: Option<String>,
    /// The x axis label, under the bottom row of panels.
    pub xlabel: String,
    /// The x axis of every panel, from, to (both ends get a tick when they are multiples of
    /// the tick step).
    pub x_range: (f64, f64),
    /// Panels per row (0 is taken as 1).
    pub columns: usize,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
}

/// Font size of tick labels and legend text, px.
const FONT: f64 = 12.0;
/// Width of one character, px, as an upper bound for the fonts a viewer picks (DejaVu Sans,
/// Helvetica, Arial average about 0.55 em).
const CHAR_W: f64 = 0.62 * FONT;
/// Plot height of a panel, px.
const PH: f64 = 170.0;
/// Plot width of a panel: one column, several columns, px.
const PW_ONE: f64 = 658.0;
const PW_MANY: f64 = 440.0;
/// Left margin of a column (y tick labels and y label), right margin, px.
const ML: f64 = 86.0;
const MR: f64 = 16.0;
/// Space above a panel's plot area (its heading), below it (x tick labels), px.
const PANEL_TOP: f64 = 22.0;
const PANEL_BOTTOM: f64 = 24.0;
/// Height of the x label under the bottom row, px.
const XLABEL_H: f64 = 22.0;
/// Legend: swatch length, gap swatch–text, gap between entries, row height, px.
const SWATCH: f64 = 24.0;
const SWATCH_GAP: f64 = 6.0;
const ENTRY_GAP: f64 = 22.0;
const LEGEND_ROW: f64 = 20.0;
/// Radius of a point marker, px.
const MARKER_R: f64 = 2.5;

/// An axis-aligned rectangle, px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge, px from the figure's left.
    pub x: f64,
    /// Top edge, px from the figure's top.
    pub y: f64,
    /// Width, px.
    pub w: f64,
    /// Height, px.
    pub h: f64,
}

impl Rect {
    /// Whether the two rectangles share interior points.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }
}

/// One legend entry: its swatch (a line at mid-height of the rectangle) and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// The series label.
    pub label: String,
    /// The series colour.
    pub color: &'static str,
    /// Whether the swatch is dashed.
    pub dashed: bool,
    /// Whether the swatch is a marker (the series are [`Trace::Points`]) rather than a line.
    pub marker: bool,
    /// Where the swatch goes.
    pub swatch: Rect,
    /// Where the text goes (its width estimated, see [`layout`]).
    pub text: Rect,
}

/// Where everything goes.
#[derive(Debug, Clone)]
pub struct Layout {
    /// The figure's width, px.
    pub width: f64,
    /// The figure's height, px.
    pub height: f64,
    /// The legend's box (`None` when every panel has a single series).
    pub legend: Option<Rect>,
    /// The legend's entries, in first-seen order.
    pub entries: Vec<LegendEntry>,
    /// The plot area of each panel, in panel order.
    pub plots: Vec<Rect>,
}

/// Estimated width of a text line, px (an upper bound, see [`CHAR_W`]).
fn text_width(s: &str) -> f64 {
    s.chars().count() as f64 * CHAR_W
}

/// A legend item: label, colour, dashed, marker.
type Item = (String, &'static str, bool, bool);

/// The legend's entries: one per distinct (label, colour, dash, marker) in first-seen order,
/// none when no panel has more than one series (its y label names what it shows).
fn legend_items(fig: &Figure) -> Vec<Item> {
    if fig.panels.iter().all(|p| p.series.len() <= 1) {
        return Vec::new();
    }
    let mut items: Vec<Item> = Vec::new();
    for s in fig.panels.iter().flat_map(|p| &p.series) {
        let marker = matches!(s.trace, Trace::Points { .. });
        let item = (s.label.clone(), s.color, s.dashed, marker);
        if !items.contains(&item) {
            items.push(item);
        }
    }
    items
}

/// Lays out the figure: title, subtitle, legend rows (entries flowed left to right, wrapped
/// at the figure's width), then the panels.
pub fn layout(fig: &Figure) -> Layout {
    let columns = fig.columns.max(1);
    let pw = if columns == 1 { PW_ONE } else { PW_MANY };
    let width = columns as f64 * (ML + pw + MR);
    let mut y = if fig.subtitle.is_some() { 48.0 } else { 32.0 };
    let items = legend_items(fig);
    let (legend, entries) = if items.is_empty() {
        (None, Vec::new())
    } else {
        let (rect, entries) = legend_box(&items, y, width);
        y = rect.y + rect.h + 4.0;
        (Some(rect), entries)
    };
    let rows = fig.panels.len().div_ceil(columns);
    let slot = PANEL_TOP + PH + PANEL_BOTTOM;
    let plots = (0..fig.panels.len())
        .map(|i| Rect {
            x: (i % columns) as f64 * (ML + pw + MR) + ML,
            y: y + (i / columns) as f64 * slot + PANEL_TOP,
            w: pw,
            h: PH,
        })
        .collect();
    Layout {
        width,
        height: y + rows as f64 * slot + XLABEL_H,
        legend,
        entries,
        plots,
    }
}

/// The legend's box starting at `top`, and its entries.
fn legend_box(items: &[Item], top: f64, width: f64) -> (Rect, Vec<LegendEntry>) {
    let (left, right) = (ML, width - MR);
    let (mut x, mut row) = (left + 8.0, 0.0);
    let mut entries = Vec::new();
    for (label, color, dashed, marker) in items {
        let w = SWATCH + SWATCH_GAP + text_width(label);
        if x + w > right - 8.0 && x > left + 8.0 {
            x = left + 8.0;
            row += 1.0;
        }
        let y = top + 4.0 + row * LEGEND_ROW;
        entries.push(LegendEntry {
            label: label.clone(),
            color,
            dashed: *dashed,
            marker: *marker,
            swatch: Rect {
                x,
                y,
                w: SWATCH,
                h: LEGEND_ROW - 4.0,
            },
            text: Rect {
                x: x + SWATCH + SWATCH_GAP,
                y,
                w: text_width(label),
                h: LEGEND_ROW - 4.0,
            },
        });
        x += w + ENTRY_GAP;
    }
    let rect = Rect {
        x: left,
        y: top,
        w: right - left,
        h: (row + 1.0) * LEGEND_ROW + 4.0,
    };
    (rect, entries)
}

// ----- Ticks -----

/// The "nice" tick step for a span: 1, 2 or 5 × 10^k, giving about five intervals.
pub fn nice_step(span: f64) -> f64 {
    let raw = (span / 5.0).abs().max(f64::MIN_POSITIVE);
    let mag = 10f64.powi(decade(raw));
    let n = raw / mag;
    mag * if n < 1.5 {
        1.0
    } else if n < 3.5 {
        2.0
    } else if n < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// ⌊log₁₀ v⌋ for v > 0, robust to the rounding of log10 at exact powers of ten.
fn decade(v: f64) -> i32 {
    let k = v.log10().floor() as i32;
    if 10f64.powi(k + 1) <= v {
        k + 1
    } else if 10f64.powi(k) > v {
        k - 1
    } else {
        k
    }
}

/// The ticks of a linear axis over [lo, hi]: the multiples i·step inside it (computed as
/// multiples, not by accumulation, so 0 is exactly 0 and an end that is a multiple gets its
/// tick), with their labels.
pub fn linear_ticks(lo: f64, hi: f64) -> Vec<(f64, String)> {
    let step = nice_step(hi - lo);
    let eps = 1e-9;
    let first = (lo / step - eps).ceil() as i64;
    let last = (hi / step + eps).floor() as i64;
    let values: Vec<f64> = (first..=last).map(|i| i as f64 * step).collect();
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scientific = largest >= 1e4 || step < 1e-3;
    values
        .into_iter()
        .map(|v| (v, tick_label(v, step, scientific)))
        .collect()
}

/// The ticks of a logarithmic axis over whole decades [10^lo, 10^hi]: every decade, or every
/// other one beyond six decades.
pub fn log_ticks(lo: i32, hi: i32) -> Vec<(f64, String)> {
    let every = if hi - lo > 6 { 2 } else { 1 };
    (lo..=hi)
        .filter(|k| (k - lo) % every == 0)
        .map(|k| (10f64.powi(k), decade_label(k)))
        .collect()
}

/// "0.01", "0.1", "1", …, "1000", else "1e−5", "1e6".
fn decade_label(k: i32) -> String {
    if (-2..=3).contains(&k) {
        tick_label(10f64.powi(k), 10f64.powi(k), false)
    } else {
        format!("1e{k}").replace('-', "−")
    }
}

/// A tick label with the fewest digits the step needs: exactly "0" at zero, no trailing zeros,
/// a minus sign (−) for negative values and exponents, scientific notation ("2.5e8") when asked.
pub fn tick_label(v: f64, step: f64, scientific: bool) -> String {
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    let step_decade = decade(step.abs());
    let text = if scientific {
        let decimals = (decade(v.abs()) - step_decade).max(0) as usize;
        let s = format!("{v:.decimals$e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        }
    } else {
        let decimals = (-step_decade).max(0) as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_owned()
    };
    text.replace('-', "−")
}

/// "1.50" → "1.5", "2.00" → "2", "20" → "20".
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

// ----- Drawing -----

/// Escapes text for SVG character data.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Renders the figure.
pub fn render(fig: &Figure) -> String {
    let lay = layout(fig);
    let (w, h) = (lay.width, lay.height);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif" font-size="{FONT}">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        w / 2.0,
        esc(&fig.title)
    );
    if let Some(sub) = &fig.subtitle {
        let _ = writeln!(
            s,
            r##"<text x="{}" y="40" text-anchor="middle" fill="#444">{}</text>"##,
            w / 2.0,
            esc(sub)
        );
    }
    draw_legend(&mut s, &lay);
    let columns = fig.columns.max(1);
    for (k, (p, plot)) in fig.panels.iter().zip(&lay.plots).enumerate() {
        let xlabel = (k + columns >= fig.panels.len()).then_some(fig.xlabel.as_str());
        draw_panel(&mut s, p, plot, k, fig.x_range, xlabel);
    }
    s.push_str("</svg>\n");
    s
}

fn dash_attr(dashed: bool) -> &'static str {
    if dashed {
        r#" stroke-dasharray="6,4""#
    } else {
        ""
    }
}

fn draw_legend(s: &mut String, lay: &Layout) {
    let Some(r) = lay.legend else { return };
    let _ = writeln!(
        s,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#bbb"/>"##,
        r.x, r.y, r.w, r.h
    );
    for e in &lay.entries {
        let mid = e.swatch.y + e.swatch.h / 2.0;
        if e.marker {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{mid:.1}" r="{MARKER_R}" fill="{}"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                e.swatch.x + e.swatch.w / 2.0,
                e.color,
                e.text.x,
                mid + 4.0,
                esc(&e.label)
            );
            continue;
        }
        let _ = writeln!(
            s,
            r#"<line x1="{:.1}" y1="{mid:.1}" x2="{:.1}" y2="{mid:.1}" stroke="{}" stroke-width="2.5"{}/><text x="{:.1}" y="{:.1}">{}</text>"#,
            e.swatch.x,
            e.swatch.x + e.swatch.w,
            e.color,
            dash_attr(e.dashed),
            e.text.x,
            mid + 4.0,
            esc(&e.label)
        );
    }
}

/// Maps data to pixels for one panel.
struct Axes {
    plot: Rect,
    x: (f64, f64),
    y: (f64, f64),
    scale: Scale,
}

impl Axes {
    fn sx(&self, x: f64) -> f64 {
        self.plot.x + (x - self.x.0) / (self.x.1 - self.x.0).max(1e-300) * self.plot.w
    }

    /// The pixel row of y, clamped to a few panel heights around the plot (the clip path cuts
    /// the rest); `None` for a value the scale cannot show.
    fn sy(&self, y: f64) -> Option<f64> {
        let v = match self.scale {
            Scale::Linear if y.is_finite() => y,
            Scale::Log if y.is_finite() && y > 0.0 => y.log10(),
            _ => return None,
        };
        let (top, ph) = (self.plot.y, self.plot.h);
        let py = top + ph - (v - self.y.0) / (self.y.1 - self.y.0) * ph;
        Some(py.clamp(top - 2.0 * ph, top + 3.0 * ph))
    }
}

/// The y range of the data (with x ≥ `from` when given), in axis units (log₁₀ for a log axis).
fn y_range(p: &Panel) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (x, l, h) in p.series.iter().flat_map(|se| se.trace.points()) {
        if !x.is_finite() || p.range_from_x.is_some_and(|from| x < from) {
            continue;
        }
        for v in [l, h] {
            let v = match p.scale {
                Scale::Linear => v,
                Scale::Log if v > 0.0 => v.log10(),
                Scale::Log => f64::NAN,
            };
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    lo.is_finite().then_some((lo, hi))
}

/// The y axis: its range in axis units and its ticks.
fn y_axis(p: &Panel) -> ((f64, f64), Vec<(f64, String)>) {
    match p.scale {
        Scale::Linear => {
            let (mut lo, mut hi) = y_range(p).unwrap_or((0.0, 0.0));
            if hi - lo <= 1e-12 * lo.abs().max(hi.abs()) || hi - lo < 1e-300 {
                let c = 0.5 * (lo + hi);
                let half = if c == 0.0 { 1.0 } else { 0.1 * c.abs() };
                (lo, hi) = (c - half, c + half);
            }
            let pad = 0.05 * (hi - lo);
            let (lo, hi) = (lo - pad, hi + pad);
            ((lo, hi), linear_ticks(lo, hi))
        }
        Scale::Log => {
            let (lo, hi) = y_range(p).unwrap_or((0.0, 0.0));
            let top = hi.ceil() as i32;
            let bottom = (lo.floor() as i32).clamp(top - 8, top - 1);
            let ticks = log_ticks(bottom, top)
                .into_iter()
                .map(|(v, l)| (v.log10(), l))
                .collect();
            ((f64::from(bottom), f64::from(top)), ticks)
        }
    }
}

fn draw_panel(
    s: &mut String,
    p: &Panel,
    plot: &Rect,
    k: usize,
    x: (f64, f64),
    xlabel: Option<&str>,
) {
    let (y, yticks) = y_axis(p);
    let ax = Axes {
        plot: *plot,
        x,
        y,
        scale: p.scale,
    };
    let Rect { x: l, y: top, w, h } = *plot;
    let _ = writeln!(
        s,
        r#"<defs><clipPath id="c{k}"><rect x="{l}" y="{top}" width="{w}" height="{h}"/></clipPath></defs>"#
    );
    draw_ticks(s, &ax, &yticks);
    for se in p.series.iter().rev() {
        draw_series(s, &ax, se, k);
    }
    let _ = writeln!(
        s,
        r##"<rect x="{l}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#444"/>"##
    );
    if let Some(t) = &p.title {
        let _ = writeln!(
            s,
            r#"<text x="{l}" y="{:.1}" font-size="13">{}</text>"#,
            top - 7.0,
            esc(t)
        );
    }
    let _ = writeln!(
        s,
        r#"<text transform="translate({:.1},{:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
        l - ML + 18.0,
        top + h / 2.0,
        esc(&p.ylabel)
    );
    if let Some(xl) = xlabel {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            l + w / 2.0,
            top + h + 36.0,
            esc(xl)
        );
    }
}

fn draw_ticks(s: &mut String, ax: &Axes, yticks: &[(f64, String)]) {
    let Rect { x: l, y: top, w, h } = ax.plot;
    for (v, label) in yticks {
        let py = top + h - (v - ax.y.0) / (ax.y.1 - ax.y.0) * h;
        let _ = writeln!(
            s,
            r##"<line x1="{l}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            l + w,
            l - 5.0,
            py + 4.0,
            label
        );
    }
    for (v, label) in linear_ticks(ax.x.0, ax.x.1) {
        let px = ax.sx(v);
        let _ = writeln!(
            s,
            r##"<line x1="{px:.1}" y1="{top}" x2="{px:.1}" y2="{:.1}" stroke="#eee"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            top + h,
            top + h + 16.0,
            label
        );
    }
}

/// The drawable runs of points: maximal stretches where x and both bounds map to pixels.
fn runs(ax: &Axes, pts: &[(f64, f64, f64)]) -> Vec<Vec<(f64, f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (x, lo, hi) in pts {
        match (x.is_finite(), ax.sy(*lo), ax.sy(*hi)) {
            (true, Some(pl), Some(ph)) => out.last_mut().unwrap().push((ax.sx(*x), pl, ph)),
            (true, None, Some(ph)) if ax.scale == Scale::Log => {
                // A band reaching zero on a log axis: drawn down to the bottom of the plot.
                let bottom = ax.plot.y + ax.plot.h;
                out.last_mut().unwrap().push((ax.sx(*x), bottom, ph));
            }
            _ if !out.last().unwrap().is_empty() => out.push(Vec::new()),
            _ => {}
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// Draws a series of markers: one circle per drawable point, in one group.
fn draw_points(s: &mut String, ax: &Axes, se: &Series, k: usize) {
    let _ = write!(s, r#"<g fill="{}" clip-path="url(#c{k})">"#, se.color);
    for (px, py, _) in runs(ax, &se.trace.points()).into_iter().flatten() {
        let _ = write!(s, r#"<circle cx="{px:.2}" cy="{py:.2}" r="{MARKER_R}"/>"#);
    }
    s.push_str("</g>\n");
}

fn draw_series(s: &mut String, ax: &Axes, se: &Series, k: usize) {
    if matches!(se.trace, Trace::Points { .. }) {
        return draw_points(s, ax, se, k);
    }
    let band = matches!(se.trace, Trace::Band { .. });
    let shaded = matches!(se.trace, Trace::Steps { filled: true, .. });
    let mut d = String::new();
    for run in runs(ax, &se.trace.points()) {
        for (i, (px, _, ph)) in run.iter().enumerate() {
            let _ = write!(d, "{}{px:.2},{ph:.2} ", if i == 0 { "M" } else { "L" });
        }
        if band {
            for (px, pl, _) in run.iter().rev() {
                let _ = write!(d, "L{px:.2},{pl:.2} ");
            }
            d.push_str("Z ");
        }
    }
    let fill = if band {
        format!(r#" fill="{}" fill-opacity="0.3""#, se.color)
    } else if shaded {
        format!(r#" fill="{}" fill-opacity="0.2""#, se.color)
    } else {
        r#" fill="none""#.to_owned()
    };
    let _ = writeln!(
        s,
        r#"<path d="{}"{fill} stroke="{}" stroke-width="{}" stroke-linejoin="round"{} clip-path="url(#c{k})"/>"#,
        d.trim_end(),
        se.color,
        if band { "0.8" } else { "1.3" },
        dash_attr(se.dashed)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear ticks: (lo, hi) → every label, in order.
    const LINEAR: &[(f64, f64, &[&str])] = &[
        (0.0, 40.0, &["0", "10", "20", "30", "40"]),
        (0.0, 1.0, &["0", "0.2", "0.4", "0.6", "0.8", "1"]),
        (
            -0.33,
            0.31,
            &["−0.3", "−0.2", "−0.1", "0", "0.1", "0.2", "0.3"],
        ),
        (-5.4e-20, 2.1, &["0", "0.5", "1", "1.5", "2"]),
        (-1.1e-3, 1.1e-3, &["−1e−3", "−5e−4", "0", "5e−4", "1e−3"]),
        (
            -6.3e8,
            6.3e8,
            &["−6e8", "−4e8", "−2e8", "0", "2e8", "4e8", "6e8"],
        ),
        (
            1.2e5,
            1.8e5,
            &[
                "1.2e5", "1.3e5", "1.4e5", "1.5e5", "1.6e5", "1.7e5", "1.8e5",
            ],
        ),
        (2.0, 2.6, &["2", "2.1", "2.2", "2.3", "2.4", "2.5", "2.6"]),
        (
            -12.0,
            3.0,
            &["−12", "−10", "−8", "−6", "−4", "−2", "0", "2"],
        ),
    ];

    #[test]
    fn linear_ticks_are_nice_multiples_with_short_labels() {
        for (lo, hi, want) in LINEAR {
            let got: Vec<String> = linear_ticks(*lo, *hi).into_iter().map(|t| t.1).collect();
            assert_eq!(got, *want, "ticks over [{lo}, {hi}]");
        }
    }

    #[test]
    fn tick_steps_are_one_two_or_five_times_a_power_of_ten() {
        for span in [3e-7, 0.013, 0.64, 1.0, 7.0, 40.0, 99.0, 1.26e9] {
            let step = nice_step(span);
            let m = step / 10f64.powi(decade(step));
            assert!(
                [1.0, 2.0, 5.0].iter().any(|n| (m - n).abs() < 1e-9),
                "step {step} for span {span} is {m} × a power of ten"
            );
            let intervals = span / step;
            assert!((2.0..=10.0).contains(&intervals), "{intervals} intervals");
        }
    }

    #[test]
    fn zero_is_printed_as_zero_and_both_ends_of_the_time_axis_get_a_tick() {
        for (lo, hi) in [(-5.4e-20, 1.0), (-0.7, 0.7), (-3e8, 1e8), (0.0, 40.0)] {
            let ticks = linear_ticks(lo, hi);
            let zero: Vec<_> = ticks.iter().filter(|t| t.0.abs() < 1e-30).collect();
            assert_eq!(zero.len(), 1, "one zero tick over [{lo}, {hi}]: {ticks:?}");
            assert_eq!(zero[0].1, "0");
            assert!(ticks.iter().all(|t| !t.1.contains("e−2")), "{ticks:?}");
        }
        for end in [1.0, 10.0, 40.0, 25.0, 0.25] {
            let ticks = linear_ticks(0.0, end);
            assert_eq!(ticks.first().unwrap().1, "0");
            let last = ticks.last().unwrap().0;
            assert!(
                (last - end).abs() <= 1e-12 * end,
                "the end {end} has a tick: {ticks:?}"
            );
        }
    }

    #[test]
    fn log_ticks_are_decades() {
        let cases: &[(i32, i32, &[&str])] = &[
            (-3, 0, &["1e−3", "0.01", "0.1", "1"]),
            (-2, 2, &["0.01", "0.1", "1", "10", "100"]),
            (-8, 0, &["1e−8", "1e−6", "1e−4", "0.01", "1"]),
        ];
        for (lo, hi, want) in cases {
            let got: Vec<String> = log_ticks(*lo, *hi).into_iter().map(|t| t.1).collect();
            assert_eq!(got, *want);
        }
    }

    fn line(label: &str, color: &'static str) -> Series {
        Series {
            label: label.into(),
            color,
            dashed: false,
            trace: Trace::Line {
                x: vec![0.0, 1.0, 2.0],
                y: vec![0.0, 1.0, -1.0],
            },
        }
    }

    fn figure(columns: usize, labels: &[&str], panels: usize) -> Figure {
        const COLORS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
        Figure {
            title: "t".into(),
            subtitle: Some("s".into()),
            xlabel: "t (s)".into(),
            x_range: (0.0, 2.0),
            columns,
            panels: (0..panels)
                .map(|_| {
                    let series = labels
                        .iter()
                        .zip(COLORS.iter().cycle())
                        .map(|(l, c)| line(l, c))
                        .collect();
                    Panel::new("y", series)
                })
                .collect(),
        }
    }

    #[test]
    fn one_legend_outside_every_plot_area_with_no_overlaps() {
        let long = "a label long enough to need a second legend row when several are shown";
        let longer = "another label long enough to need a row of its own in a one-column figure";
        let cases: &[(usize, &[&str], usize)] = &[
            (1, &["vehicle", "command"], 3),
            (
                1,
                &["experienced by the plant", "estimate", long, longer],
                3,
            ),
            (2, &["proposed", "conventional SMC"], 6),
        ];
        for (columns, labels, panels) in cases {
            let lay = layout(&figure(*columns, labels, *panels));
            let legend = lay.legend.expect("a legend");
            assert_eq!(
                lay.entries.len(),
                labels.len(),
                "one entry per series label"
            );
            let rows = lay
                .entries
                .iter()
                .filter(|e| e.swatch.x == lay.entries[0].swatch.x);
            assert_eq!(
                rows.count() > 1,
                labels.contains(&long),
                "wrapped legend rows"
            );
            for plot in &lay.plots {
                assert!(!legend.overlaps(plot), "legend {legend:?} over {plot:?}");
            }
            for (i, e) in lay.entries.iter().enumerate() {
                assert!(!e.swatch.overlaps(&e.text), "swatch over its text: {e:?}");
                for part in [e.swatch, e.text] {
                    assert!(part.x >= legend.x && part.x + part.w <= legend.x + legend.w);
                    assert!(part.y >= legend.y && part.y + part.h <= legend.y + legend.h);
                }
                for o in &lay.entries[i + 1..] {
                    for (a, b) in [(e.swatch, o.swatch), (e.text, o.text), (e.text, o.swatch)] {
                        assert!(!a.overlaps(&b), "{e:?} and {o:?} overlap");
                    }
                }
            }
            for (i, a) in lay.plots.iter().enumerate() {
                assert!(a.x + a.w <= lay.width && a.y + a.h <= lay.height);
                assert!(lay.plots[i + 1..].iter().all(|b| !a.overlaps(b)));
            }
        }
    }

    #[test]
    fn single_series_panels_have_no_legend() {
        let lay = layout(&figure(1, &["measured"], 3));
        assert!(lay.legend.is_none() && lay.entries.is_empty());
        let svg = render(&figure(1, &["measured"], 3));
        assert!(!svg.contains("measured"), "no legend text in the SVG");
    }

    #[test]
    fn the_same_figure_gives_the_same_bytes() {
        let mut fig = figure(2, &["proposed", "conventional SMC"], 4);
        fig.panels[1].scale = Scale::Log;
        fig.panels[2].series[0].trace = Trace::Band {
            x: vec![0.5, 1.5],
            lo: vec![-1.0, f64::NAN],
            hi: vec![1.0, 2.0],
        };
        let a = render(&fig);
        let b = render(&fig.clone());
        assert_eq!(a, b);
        assert!(!a.contains("NaN") && !a.contains("inf"), "{a}");
        assert!(a.contains(r#"fill-opacity="0.3""#), "the band is filled");
    }

    /// Ticks over ranges that are not a time axis: (lo, hi) → every label.
    const ARBITRARY: &[(f64, f64, &[&str])] = &[
        (
            20.0,
            35.0,
            &["20", "22", "24", "26", "28", "30", "32", "34"],
        ),
        (0.37, 0.91, &["0.4", "0.5", "0.6", "0.7", "0.8", "0.9"]),
        (-7.5, -2.5, &["−7", "−6", "−5", "−4", "−3"]),
        (
            123.4,
            123.9,
            &["123.4", "123.5", "123.6", "123.7", "123.8", "123.9"],
        ),
        (1.0e6, 3.0e6, &["1e6", "1.5e6", "2e6", "2.5e6", "3e6"]),
    ];

    #[test]
    fn ticks_over_arbitrary_ranges() {
        for (lo, hi, want) in ARBITRARY {
            let got: Vec<String> = linear_ticks(*lo, *hi).into_iter().map(|t| t.1).collect();
            assert_eq!(got, *want, "ticks over [{lo}, {hi}]");
        }
    }

    proptest::proptest! {
        /// For any range, the ticks lie inside it, increase, are at least three, and have
        /// distinct labels.
        #[test]
        fn ticks_of_any_range_are_inside_increasing_and_distinct(
            lo in -1.0e7f64..1.0e7,
            span_exp in -6.0f64..7.0,
        ) {
            let hi = lo + 10f64.powf(span_exp);
            proptest::prop_assume!(hi > lo);
            let ticks = linear_ticks(lo, hi);
            let tol = 1e-9 * (hi - lo);
            proptest::prop_assert!(ticks.len() >= 3, "{:?}", ticks);
            for w in ticks.windows(2) {
                proptest::prop_assert!(w[0].0 < w[1].0);
                proptest::prop_assert_ne!(&w[0].1, &w[1].1);
            }
            for (v, _) in &ticks {
                proptest::prop_assert!(*v >= lo - tol && *v <= hi + tol, "{} in [{}, {}]", v, lo, hi);
            }
        }
    }

    fn scatter_and_histogram() -> Figure {
        let mut fig = figure(2, &["A", "B"], 2);
        fig.x_range = (20.0, 35.0);
        fig.panels[0].series[0].trace = Trace::Points {
            x: vec![21.0, 25.0, f64::NAN, 34.0],
            y: vec![1.0, 2.0, 3.0, f64::INFINITY],
        };
        fig.panels[1].series[0].trace = Trace::Steps {
            edges: vec![20.0, 25.0, 30.0, 35.0],
            counts: vec![2.0, 5.0, 1.0],
            filled: true,
        };
        fig.panels[1].series[1].trace = Trace::Steps {
            edges: vec![20.0, 25.0],
            counts: vec![3.0, 99.0],
            filled: false,
        };
        fig
    }

    #[test]
    fn points_draw_one_marker_per_finite_point_and_a_marker_swatch() {
        let fig = scatter_and_histogram();
        let svg = render(&fig);
        // Two finite points in the panel, plus the marker swatch of series "A".
        assert_eq!(svg.matches("<circle").count(), 3, "{svg}");
        let lay = layout(&fig);
        assert!(lay.entries.iter().any(|e| e.label == "A" && e.marker));
        assert!(lay.entries.iter().any(|e| e.label == "A" && !e.marker));
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert_eq!(svg, render(&fig.clone()));
    }

    #[test]
    fn steps_outline_every_bin_from_the_zero_baseline() {
        let outline = step_outline(&[20.0, 25.0, 30.0, 35.0], &[2.0, 5.0, 1.0]);
        let want = [
            (20.0, 0.0),
            (20.0, 2.0),
            (25.0, 2.0),
            (25.0, 5.0),
            (30.0, 5.0),
            (30.0, 1.0),
            (35.0, 1.0),
            (35.0, 0.0),
        ];
        assert_eq!(outline, want);
        // Extra counts are ignored; no complete bin draws nothing.
        assert_eq!(step_outline(&[20.0, 25.0], &[3.0, 99.0]).len(), 4);
        assert!(step_outline(&[1.0], &[3.0]).is_empty());
        assert!(step_outline(&[], &[]).is_empty());
        // The y range includes the baseline and the tallest bin (plus 5 % padding).
        let fig = scatter_and_histogram();
        let ((lo, hi), _) = y_axis(&fig.panels[1]);
        assert!(
            (lo + 0.25).abs() < 1e-12 && (hi - 5.25).abs() < 1e-12,
            "{lo} {hi}"
        );
        let svg = render(&fig);
        assert!(
            svg.contains(r#"fill-opacity="0.2""#),
            "the filled histogram is shaded"
        );
    }
}
