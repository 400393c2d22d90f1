//! A small SVG line-plot writer: stacked panels sharing the time axis, no fonts needed to write
//! (text is SVG text, rendered by the viewer).

use std::fmt::Write;

/// One line.
pub struct Series<'a> {
    pub label: &'a str,
    pub color: &'a str,
    pub dashed: bool,
    pub x: &'a [f64],
    pub y: Vec<f64>,
}

/// One panel.
pub struct Panel<'a> {
    pub ylabel: String,
    pub series: Vec<Series<'a>>,
    /// Fix the y-range to the data with x ≥ this value (earlier points are clipped).
    pub range_from_x: Option<f64>,
}

const W: f64 = 760.0;
const PH: f64 = 190.0;
const ML: f64 = 86.0;
const MR: f64 = 16.0;
const MT: f64 = 40.0;
const GAP: f64 = 34.0;

fn nice_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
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

fn fmt_tick(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e4 || v.abs() < 1e-3 {
        return format!("{v:.1e}");
    }
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Renders stacked panels with a common x axis.
pub fn render(title: &str, xlabel: &str, panels: &[Panel<'_>]) -> String {
    let h = MT + panels.len() as f64 * (PH + GAP) + 30.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{h}" viewBox="0 0 {W} {h}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        W / 2.0,
        esc(title)
    );
    for (k, p) in panels.iter().enumerate() {
        let top = MT + k as f64 * (PH + GAP);
        panel(&mut s, p, top, k, k + 1 == panels.len(), xlabel);
    }
    s.push_str("</svg>\n");
    s
}

fn panel(s: &mut String, p: &Panel<'_>, top: f64, k: usize, last: bool, xlabel: &str) {
    let pw = W - ML - MR;
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for se in &p.series {
        for (x, y) in se.x.iter().zip(&se.y) {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            x0 = x0.min(*x);
            x1 = x1.max(*x);
            if p.range_from_x.is_none_or(|from| *x >= from) {
                y0 = y0.min(*y);
                y1 = y1.max(*y);
            }
        }
    }
    if !x0.is_finite() {
        return;
    }
    if (y1 - y0).abs() < 1e-300 || !y0.is_finite() {
        let c = if y0.is_finite() { y0 } else { 0.0 };
        y0 = c - 1.0f64.max(c.abs() * 0.1);
        y1 = c + 1.0f64.max(c.abs() * 0.1);
    }
    let pad = 0.05 * (y1 - y0);
    let (y0, y1) = (y0 - pad, y1 + pad);
    let sx = |x: f64| ML + (x - x0) / (x1 - x0).max(1e-300) * pw;
    let sy = |y: f64| top + PH - (y - y0) / (y1 - y0) * PH;
    let _ = writeln!(
        s,
        r#"<defs><clipPath id="c{k}"><rect x="{ML}" y="{top}" width="{pw}" height="{PH}"/></clipPath></defs>"#
    );
    let _ = writeln!(
        s,
        r##"<rect x="{ML}" y="{top}" width="{pw}" height="{PH}" fill="none" stroke="#444"/>"##
    );
    let ys = nice_step(y1 - y0);
    let mut v = (y0 / ys).ceil() * ys;
    while v <= y1 {
        let y = sy(v);
        let _ = writeln!(
            s,
            r##"<line x1="{ML}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/>"##,
            ML + pw
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            ML - 5.0,
            y + 4.0,
            fmt_tick(v, ys)
        );
        v += ys;
    }
    let xs = nice_step(x1 - x0);
    let mut v = (x0 / xs).ceil() * xs;
    while v <= x1 + 1e-9 {
        let x = sx(v);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{:.1}" stroke="#eee"/>"##,
            top + PH
        );
        let _ = writeln!(
            s,
            r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            top + PH + 15.0,
            fmt_tick(v, xs)
        );
        v += xs;
    }
    let _ = writeln!(
        s,
        r#"<text transform="translate(18,{:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
        top + PH / 2.0,
        esc(&p.ylabel)
    );
    if last {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            ML + pw / 2.0,
            top + PH + 30.0,
            esc(xlabel)
        );
    }
    for (j, se) in p.series.iter().enumerate() {
        let mut d = String::new();
        let mut pen = false;
        for (x, y) in se.x.iter().zip(&se.y) {
            if !(x.is_finite() && y.is_finite()) {
                pen = false;
                continue;
            }
            let yc = sy(*y).clamp(top - 2.0 * PH, top + 3.0 * PH);
            let _ = write!(d, "{}{:.2},{:.2} ", if pen { "L" } else { "M" }, sx(*x), yc);
            pen = true;
        }
        let dash = if se.dashed {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.3"{dash} clip-path="url(#c{k})"/>"#,
            se.color
        );
        let lx = ML + 10.0 + j as f64 * 165.0;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{}</text>"#,
            top - 8.0,
            lx + 22.0,
            top - 8.0,
            se.color,
            lx + 27.0,
            top - 4.0,
            esc(se.label)
        );
    }
}

/// Rasterizes an SVG to PNG with an embedded font (DejaVu Sans), so no system font is needed.
pub fn to_png(svg: &str, path: &std::path::Path) -> anyhow::Result<()> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..usvg::Options::default()
    };
    let db = opt.fontdb_mut();
    db.load_font_data(dejavu::sans::regular().to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    let tree = usvg::Tree::from_str(svg, &opt)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| anyhow::anyhow!("empty image"))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.save_png(path)?;
    Ok(())
}
