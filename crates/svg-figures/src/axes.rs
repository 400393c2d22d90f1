//! A panel's axes: the y range and ticks from its data, and the map from data to pixels.

use crate::geometry::Rect;
use crate::model::{Panel, Scale};
use crate::ticks::{linear_ticks, log_ticks};

/// Maps data to pixels for one panel.
pub(crate) struct Axes {
    pub(crate) plot: Rect,
    pub(crate) x: (f64, f64),
    pub(crate) y: (f64, f64),
    pub(crate) scale: Scale,
}

impl Axes {
    pub(crate) fn sx(&self, x: f64) -> f64 {
        self.plot.x + (x - self.x.0) / (self.x.1 - self.x.0).max(1e-300) * self.plot.w
    }

    /// The pixel row of y, clamped to a few panel heights around the plot (the clip path cuts
    /// the rest); `None` for a value the scale cannot show.
    pub(crate) fn sy(&self, y: f64) -> Option<f64> {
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
pub(crate) fn y_axis(p: &Panel) -> ((f64, f64), Vec<(f64, String)>) {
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
