//! The figures of the report: histograms, percentile envelopes, sensitivity scatter plots and
//! paired comparisons, each an SVG file linked from the markdown.

use std::fmt::Write as _;

use svg_figures::{render, Figure, Panel, Series, Trace};

use crate::compose::{cell, of_design};
use rlv_campaign::run::DispersionEntry;
use rlv_campaign::Effect;

use crate::stats::{nearest_rank, sig, sorted_finite, spearman, Z95};
use crate::{Campaign, Row, ERRORS, RMS};

/// Colours of the designs, in manifest order (cycled).
const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f",
];

fn color(d: usize) -> &'static str {
    COLORS[d % COLORS.len()]
}

/// A figure of one column of panels over `x_range`.
fn figure(title: String, xlabel: String, x_range: (f64, f64), panels: Vec<Panel>) -> Figure {
    Figure {
        title,
        subtitle: None,
        xlabel,
        x_range,
        columns: 1,
        panels,
    }
}

/// The range of the finite values, widened when it is a single value; (0, 1) for none.
fn span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let s = sorted_finite(values);
    match (s.first(), s.last()) {
        (Some(lo), Some(hi)) if hi > lo => (*lo, *hi),
        (Some(v), Some(_)) => {
            let half = if *v == 0.0 { 0.5 } else { 0.1 * v.abs() };
            (v - half, v + half)
        }
        _ => (0.0, 1.0),
    }
}

/// `range` widened by 5 % on each side, so that markers at its ends are drawn whole.
fn padded((lo, hi): (f64, f64)) -> (f64, f64) {
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Counts per bin of `edges` (equal bins; the last bin includes its upper edge).
fn histogram(values: &[f64], edges: &[f64]) -> Vec<f64> {
    let bins = edges.len().saturating_sub(1);
    let mut counts = vec![0.0; bins];
    let (Some(lo), Some(hi)) = (edges.first(), edges.last()) else {
        return counts;
    };
    for v in values.iter().filter(|v| v.is_finite()) {
        let i = ((v - lo) / (hi - lo) * bins as f64).floor();
        if i >= 0.0 && v <= hi {
            let i = (i as usize).min(bins.saturating_sub(1));
            if let Some(c) = counts.get_mut(i) {
                *c += 1.0;
            }
        }
    }
    counts
}

/// A histogram panel of one metric over `range`, the designs overlaid on the same bins.
fn histogram_panel(
    c: &Campaign,
    ylabel: String,
    range: (f64, f64),
    metric: impl Fn(&Row) -> f64,
) -> Panel {
    let per_design: Vec<Vec<f64>> = (0..c.manifest.designs.len())
        .map(|d| of_design(c, d).map(&metric).collect())
        .collect();
    let n = per_design.iter().map(Vec::len).max().unwrap_or(1).max(1);
    // Sturges' rule: ⌈log₂ n⌉ + 1 bins.
    let bins = (n as f64).log2().ceil() as usize + 1;
    let (lo, hi) = range;
    let edges: Vec<f64> = (0..=bins)
        .map(|i| lo + (hi - lo) * i as f64 / bins as f64)
        .collect();
    let series = per_design
        .iter()
        .enumerate()
        .map(|(d, v)| Series {
            label: c.manifest.designs[d].clone(),
            color: color(d),
            dashed: d % 2 == 1,
            trace: Trace::Steps {
                edges: edges.clone(),
                counts: histogram(v, &edges),
                filled: false,
            },
        })
        .collect();
    Panel::new(ylabel, series)
}

pub(crate) fn histograms(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let _ = writeln!(md, "\n## Histograms\n");
    let _ = writeln!(
        md,
        "Runs per bin, the designs overlaid on the same bins (Sturges' rule: ⌈log₂ n⌉ + 1 equal \
         bins for n runs per design). The three RMS errors share one axis in degrees; the roll \
         moment's total variation has its own figure.\n"
    );
    let x_range = span(c.rows.iter().flat_map(|r| r.rms));
    let panels = RMS
        .iter()
        .enumerate()
        .map(|(k, (ch, _))| {
            let mut p = histogram_panel(c, "runs".into(), x_range, |r| r.rms[k]);
            p.title = Some(format!("RMS tracking error {ch}"));
            p
        })
        .collect();
    let fig = figure(
        format!("{}: RMS tracking error per run", c.manifest.campaign),
        "RMS tracking error (deg)".into(),
        x_range,
        panels,
    );
    push_figure(md, figs, "histogram-rms.svg", "RMS error histograms", &fig);
    if c.has_roll_tv {
        let x_range = span(c.rows.iter().map(|r| r.roll_tv));
        let p = histogram_panel(c, "runs".into(), x_range, |r| r.roll_tv);
        let fig = figure(
            format!(
                "{}: total variation of the roll moment",
                c.manifest.campaign
            ),
            "total variation of the roll moment (N·m)".into(),
            x_range,
            vec![p],
        );
        push_figure(
            md,
            figs,
            "histogram-roll-tv.svg",
            "roll-moment total variation histogram",
            &fig,
        );
    }
}

fn push_figure(
    md: &mut String,
    figs: &mut Vec<(String, String)>,
    name: &str,
    alt: &str,
    fig: &Figure,
) {
    let _ = writeln!(md, "![{alt}]({name})\n");
    figs.push((name.to_owned(), render(fig)));
}

pub(crate) fn envelopes(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let _ = writeln!(md, "\n## Percentile envelopes\n");
    let _ = writeln!(
        md,
        "At each sample time, the 5 %, 50 % and 95 % percentiles of |error| over the runs of a \
         design present at that time (a run that stopped early drops out), by the nearest-rank \
         rule: the p-th percentile of n sorted values is the value of rank ⌈p·n/100⌉. Band: \
         5–95 %; line: median.\n"
    );
    let mut panels = Vec::new();
    for (ch, (symbol, _)) in ERRORS.iter().enumerate() {
        let mut series = Vec::new();
        for (d, (times, values)) in c.series.iter().enumerate() {
            let name = &c.manifest.designs[d];
            let pct = |p: f64| -> Vec<f64> {
                values
                    .iter()
                    .map(|at| {
                        let s = sorted_finite(at.iter().map(|e| e[ch]));
                        nearest_rank(&s, p).unwrap_or(f64::NAN)
                    })
                    .collect()
            };
            series.push(Series {
                label: format!("{name}: median"),
                color: color(d),
                dashed: false,
                trace: Trace::Line {
                    x: times.clone(),
                    y: pct(50.0),
                },
            });
            series.push(Series {
                label: format!("{name}: 5–95 %"),
                color: color(d),
                dashed: false,
                trace: Trace::Band {
                    x: times.clone(),
                    lo: pct(5.0),
                    hi: pct(95.0),
                },
            });
        }
        panels.push(Panel::new(format!("|error {symbol}| (deg)"), series));
    }
    let x_range = span(c.series.iter().flat_map(|(t, _)| t.iter().copied()));
    let fig = figure(
        format!("{}: |tracking error| percentiles", c.manifest.campaign),
        "t (s)".into(),
        x_range,
        panels,
    );
    push_figure(
        md,
        figs,
        "envelopes.svg",
        "percentile envelopes of |error|",
        &fig,
    );
}

/// A main metric: its label and its value in a row (NaN when absent).
type Metric = (String, Box<dyn Fn(&Row) -> f64>);

/// The main metrics of the sensitivity table.
fn main_metrics(c: &Campaign) -> Vec<Metric> {
    let mut m: Vec<Metric> = vec![(
        "max RMS error".into(),
        Box::new(|r: &Row| r.max_rms().map_or(f64::NAN, |v| v.0)),
    )];
    for (k, (ch, _)) in RMS.iter().enumerate() {
        m.push((format!("RMS error {ch}"), Box::new(move |r: &Row| r.rms[k])));
    }
    if c.has_roll_tv {
        m.push(("roll-moment TV".into(), Box::new(|r: &Row| r.roll_tv)));
    }
    m
}

/// A file-name-safe form of a name: ASCII letters, digits, '-' and '_', others as '_'.
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// What the campaign's check found dispersion `disp` does to `design` (`None`: a manifest of
/// a version without the check).
fn effect_on<'a>(disp: &'a DispersionEntry, design: &str) -> Option<&'a Effect> {
    disp.effects
        .iter()
        .find(|e| e.design == design)
        .map(|e| &e.effect)
}

/// The evidence column of the sensitivity table for `disp` on `design`.
fn evidence(disp: &DispersionEntry, design: &str) -> String {
    if !disp.only.is_empty() && !disp.only.iter().any(|d| d == design) {
        return "not dispersed".to_owned();
    }
    match effect_on(disp, design) {
        // To the microsecond: a sample's time k·h prints without its rounding error.
        Some(Effect::Trajectory { from_s }) => {
            format!("acts from t = {} s", (from_s * 1e6).round() / 1e6)
        }
        Some(Effect::MetricsOnly) => "metrics only".to_owned(),
        Some(Effect::None) => "no effect (marked inert)".to_owned(),
        None => "not checked".to_owned(),
    }
}

/// |ρ| beyond which a rank correlation over `n` pairs differs from zero at 95 % (two-sided,
/// the large-sample null distribution ρ ~ N(0, 1/(n − 1))).
pub(crate) fn rho_threshold(n: usize) -> f64 {
    Z95 / ((n.max(2) - 1) as f64).sqrt()
}

pub(crate) fn sensitivity(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let _ = writeln!(md, "\n## Sensitivity\n");
    let _ = writeln!(
        md,
        "Spearman rank correlation ρ between each dispersed parameter and each main metric, per \
         design, over the runs where both have a value (ties get average ranks; \"—\" where ρ \
         is undefined). **Bold**: |ρ| beyond the 95 % threshold of no correlation for its number \
         of runs (Z₉₅/√(n − 1)); the others are indistinguishable from noise. Evidence: what the \
         campaign's check found the dispersion does to the design's run (the design built at the \
         ends of its distribution and run, bit for bit): a parameter with no effect gets no ρ. \
         Scatter plots: the max RMS error over the channels against each dispersion.\n"
    );
    let metrics = main_metrics(c);
    let names: Vec<&str> = metrics.iter().map(|(n, _)| n.as_str()).collect();
    let _ = writeln!(
        md,
        "| design | dispersion | evidence | {} |\n|---|---|---|{}",
        names.join(" | "),
        "---|".repeat(names.len())
    );
    for (d, design) in c.manifest.designs.iter().enumerate() {
        for (k, disp) in c.manifest.dispersions.iter().enumerate() {
            let effect = effect_on(disp, design);
            let cells: Vec<String> = metrics
                .iter()
                .map(|(_, f)| {
                    if effect == Some(&Effect::None) {
                        return "no effect".to_owned();
                    }
                    let (x, y): (Vec<f64>, Vec<f64>) = of_design(c, d)
                        .map(|r| (r.dispersions.get(k).copied().unwrap_or(f64::NAN), f(r)))
                        .filter(|(x, y)| x.is_finite() && y.is_finite())
                        .unzip();
                    match spearman(&x, &y) {
                        None => "—".into(),
                        Some(rho) if rho.abs() > rho_threshold(x.len()) => {
                            format!("**{}**", sig(rho, 3))
                        }
                        Some(rho) => sig(rho, 3),
                    }
                })
                .collect();
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} |",
                cell(design),
                cell(&disp.name),
                evidence(disp, design),
                cells.join(" | ")
            );
        }
    }
    let _ = writeln!(md);
    for (k, disp) in c.manifest.dispersions.iter().enumerate() {
        let x_of = |r: &Row| r.dispersions.get(k).copied().unwrap_or(f64::NAN);
        let series = (0..c.manifest.designs.len())
            .map(|d| {
                let (x, y) = of_design(c, d)
                    .map(|r| (x_of(r), r.max_rms().map_or(f64::NAN, |v| v.0)))
                    .unzip();
                Series {
                    label: c.manifest.designs[d].clone(),
                    color: color(d),
                    dashed: false,
                    trace: Trace::Points { x, y },
                }
            })
            .collect();
        let fig = figure(
            format!(
                "{}: max RMS error against {}",
                c.manifest.campaign, disp.name
            ),
            format!("{} ({})", disp.name, disp.path),
            padded(span(c.rows.iter().map(x_of))),
            vec![Panel::new("max RMS error (deg)", series)],
        );
        let name = format!("scatter-{}.svg", file_stem(&disp.name));
        push_figure(
            md,
            figs,
            &name,
            &format!("max RMS error against {}", disp.name),
            &fig,
        );
    }
}

/// The max RMS error of design `d` by run index (runs without a value left out).
fn max_rms_by_run(c: &Campaign, d: usize) -> Vec<(u64, f64)> {
    let mut v: Vec<(u64, f64)> = of_design(c, d)
        .filter_map(|r| r.max_rms().map(|m| (r.run, m.0)))
        .collect();
    v.sort_by_key(|p| p.0);
    v
}

pub(crate) fn paired(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let designs = &c.manifest.designs;
    if designs.len() < 2 {
        return;
    }
    let _ = writeln!(md, "\n## Paired comparison\n");
    let _ = writeln!(
        md,
        "Per pair of designs A, B, on the runs both have (the same dispersed parameters): the \
         fraction of runs where A's max RMS error is below B's, and the median (nearest rank) \
         of A − B, in degrees.\n"
    );
    let _ = writeln!(
        md,
        "| A | B | runs | fraction A < B | median A − B (deg) |\n|---|---|---|---|---|"
    );
    let mut pending = Vec::new();
    for a in 0..designs.len() {
        for b in a + 1..designs.len() {
            let vb = max_rms_by_run(c, b);
            let pairs: Vec<(f64, f64)> = max_rms_by_run(c, a)
                .into_iter()
                .filter_map(|(run, x)| {
                    let i = vb.binary_search_by_key(&run, |p| p.0).ok()?;
                    vb.get(i).map(|p| (x, p.1))
                })
                .collect();
            let n = pairs.len();
            let below = pairs.iter().filter(|(x, y)| x < y).count();
            let fraction = if n == 0 {
                f64::NAN
            } else {
                below as f64 / n as f64
            };
            let diff = sorted_finite(pairs.iter().map(|(x, y)| x - y));
            let median = nearest_rank(&diff, 50.0).unwrap_or(f64::NAN);
            let _ = writeln!(
                md,
                "| {} | {} | {n} | {} | {} |",
                cell(&designs[a]),
                cell(&designs[b]),
                sig(fraction, 4),
                sig(median, 4)
            );
            pending.push((a, b, pairs));
        }
    }
    let _ = writeln!(md);
    for (a, b, pairs) in pending {
        let (lo, hi) = span(pairs.iter().flat_map(|(x, y)| [*x, *y]));
        let (x, y) = pairs.into_iter().unzip();
        let series = vec![
            Series {
                label: "runs".into(),
                color: color(0),
                dashed: false,
                trace: Trace::Points { x, y },
            },
            Series {
                label: "A = B".into(),
                color: "#7f7f7f",
                dashed: true,
                trace: Trace::Line {
                    x: vec![lo, hi],
                    y: vec![lo, hi],
                },
            },
        ];
        let fig = figure(
            format!(
                "max RMS error per run: {} against {}",
                designs[b], designs[a]
            ),
            format!("{} (A): max RMS error (deg)", designs[a]),
            padded((lo, hi)),
            vec![Panel::new(format!("{} (B) (deg)", designs[b]), series)],
        );
        let name = format!(
            "paired-{}-{}.svg",
            file_stem(&designs[a]),
            file_stem(&designs[b])
        );
        push_figure(
            md,
            figs,
            &name,
            &format!("{} against {}", designs[b], designs[a]),
            &fig,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_counts_every_value_in_range_once() {
        let edges = [0.0, 1.0, 2.0, 3.0];
        let counts = histogram(&[0.0, 0.5, 1.0, 2.9, 3.0, -0.1, 3.1, f64::NAN], &edges);
        assert_eq!(counts, [2.0, 1.0, 2.0]);
    }
}
