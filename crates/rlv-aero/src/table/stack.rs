//! Tables of one grid interleaved, so that one located cell serves them all.

use super::{Located, Table};

/// `K` tables on one grid (two or three axes) with their values interleaved node by node, so
/// that one located cell, one flat index and one range check per corner serve all `K`.
/// [`Stack::interpolate2`] and [`Stack::interpolate3`] make, for each table, the same
/// operations in the same order as [`Table::interpolate2`] and [`Table::interpolate3`]: the
/// same bits.
#[derive(Debug, Clone, PartialEq)]
pub struct Stack<const K: usize> {
    strides: [usize; 2],
    axes: usize,
    values: Vec<[f64; K]>,
}

/// lo + f·(hi − lo), lane by lane.
#[inline(always)]
fn lerp<const K: usize>(lo: &[f64; K], hi: &[f64; K], f: f64) -> [f64; K] {
    let mut out = [0.0; K];
    for ((o, l), h) in out.iter_mut().zip(lo).zip(hi) {
        *o = l + f * (h - l);
    }
    out
}

impl<const K: usize> Stack<K> {
    /// The stack of `tables`, in this order; None unless they all have the grid (breakpoints
    /// and policy) of the first, with two or three axes.
    pub fn of(tables: [&Table; K]) -> Option<Self> {
        let first = tables.first()?;
        let axes = first.axes.len();
        if !(2..=3).contains(&axes) || tables.iter().any(|t| !t.same_grid(first)) {
            return None;
        }
        let values = (0..first.values.len())
            .map(|n| core::array::from_fn(|k| tables[k].values[n]))
            .collect();
        Some(Self {
            strides: [first.strides[0], first.strides[1]],
            axes,
            values,
        })
    }

    /// The number of axes (2 or 3).
    pub fn axes(&self) -> usize {
        self.axes
    }

    /// Bilinear interpolation of every table of a two-axis stack (see [`Table::interpolate2`]).
    #[inline(always)]
    pub fn interpolate2(&self, [a, b]: &[Located; 2]) -> [f64; K] {
        let s0 = self.strides[0];
        let i = a.index * s0 + b.index;
        let lo = self.line(i, b.frac);
        let hi = self.line(i + s0, b.frac);
        lerp(&lo, &hi, a.frac)
    }

    /// Trilinear interpolation of every table of a three-axis stack (see
    /// [`Table::interpolate3`]).
    #[inline(always)]
    pub fn interpolate3(&self, [a, b, c]: &[Located; 3]) -> [f64; K] {
        let (s0, s1) = (self.strides[0], self.strides[1]);
        let i = a.index * s0 + b.index * s1 + c.index;
        let lo = self.plane(i, s1, b.frac, c.frac);
        let hi = self.plane(i + s0, s1, b.frac, c.frac);
        lerp(&lo, &hi, a.frac)
    }

    /// Along the last axis from node `j`.
    #[inline(always)]
    fn line(&self, j: usize, f: f64) -> [f64; K] {
        let p = &self.values[j..j + 2];
        lerp(&p[0], &p[1], f)
    }

    /// Along the last two axes from node `j`.
    #[inline(always)]
    fn plane(&self, j: usize, s1: usize, fb: f64, fc: f64) -> [f64; K] {
        let lo = self.line(j, fc);
        let hi = self.line(j + s1, fc);
        lerp(&lo, &hi, fb)
    }
}
