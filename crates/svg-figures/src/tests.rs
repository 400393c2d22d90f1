//! Tests of whole figures: the layout of legends and panels, and the drawn SVG.

use crate::axes::y_axis;
use crate::model::step_outline;
use crate::*;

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
