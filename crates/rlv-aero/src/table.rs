//! N-dimensional coefficient tables (1 to 4 axes) with multilinear interpolation.
//!
//! Values are stored row-major: the last axis varies fastest. Each table has its own
//! out-of-range policy, and every evaluation says whether it was outside the grid.

use serde::{Deserialize, Serialize};

mod error;
mod stack;
#[cfg(test)]
mod tests;

pub use error::{AxisProblem, TableError};
pub use stack::Stack;

/// The most axes a table may have (e.g. Mach × α × β × δ).
pub const MAX_AXES: usize = 4;

/// What a table does with a query outside its grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum OutOfRange {
    /// Hold the value at the nearest edge (the query is clamped to the grid).
    Clamp,
    /// Continue the edge cell's multilinear interpolant.
    Extrapolate,
    /// Refuse the query with [`TableError::OutOfRange`].
    Error,
}

/// One breakpoint axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    name: String,
    points: Vec<f64>,
    /// Reciprocal spacing of a uniform grid (for O(1) lookup), if the axis is uniform.
    uniform_inv_step: Option<f64>,
}

impl Axis {
    /// A checked axis: at least two finite, strictly increasing points.
    pub fn new(table: &str, name: &str, points: Vec<f64>) -> Result<Self, TableError> {
        let bad = |problem: AxisProblem| TableError::BadAxis {
            table: table.to_owned(),
            axis: name.to_owned(),
            problem,
        };
        if points.len() < 2 {
            return Err(bad(AxisProblem::TooFewPoints {
                count: points.len(),
            }));
        }
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(bad(AxisProblem::NonFinite { index }));
        }
        if let Some(index) = points.windows(2).position(|w| w[1] <= w[0]) {
            return Err(bad(AxisProblem::NotIncreasing {
                index,
                value: points[index],
                next: points[index + 1],
            }));
        }
        let step = (points[points.len() - 1] - points[0]) / (points.len() - 1) as f64;
        let uniform = points
            .iter()
            .enumerate()
            .all(|(i, p)| (p - (points[0] + step * i as f64)).abs() <= 1e-9 * step);
        Ok(Self {
            name: name.to_owned(),
            points,
            uniform_inv_step: uniform.then_some(1.0 / step),
        })
    }

    /// The axis name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The breakpoints.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// The grid's extent on this axis: the lowest and highest breakpoints (in the table's
    /// internal units: radians for angle axes). A query outside `[lo, hi]` is off the grid.
    pub fn range(&self) -> (f64, f64) {
        (self.points[0], self.points[self.points.len() - 1])
    }

    /// Where `x` falls on this axis under `policy` (for [`Table::interpolate_located`]).
    /// Inlined into its callers: a located coordinate is a handful of flops, less than a call.
    #[inline(always)]
    pub fn locate_point(&self, x: f64, policy: OutOfRange) -> Located {
        let (index, frac, outside) = self.locate(x, policy);
        Located {
            index,
            frac,
            outside,
        }
    }

    /// The lower cell index and the fractional position in it; `outside` when x is off-grid.
    #[inline(always)]
    fn locate(&self, x: f64, policy: OutOfRange) -> (usize, f64, bool) {
        let n = self.points.len();
        let (lo, hi) = (self.points[0], self.points[n - 1]);
        let outside = x < lo || x > hi;
        let xq = if outside && policy == OutOfRange::Clamp {
            x.clamp(lo, hi)
        } else {
            x
        };
        if let Some(inv) = self.uniform_inv_step {
            // Truncation is floor for the non-negative argument (and avoids a libm call).
            let u = (xq - lo) * inv;
            let i = (u.max(0.0) as usize).min(n - 2);
            return (i, u - i as f64, outside);
        }
        let i = self.points.partition_point(|p| *p <= xq).clamp(1, n - 1) - 1;
        let (a, b) = (self.points[i], self.points[i + 1]);
        (i, (xq - a) / (b - a), outside)
    }
}

/// A table of one coefficient over 1 to 4 axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    name: String,
    axes: Vec<Axis>,
    values: Vec<f64>,
    strides: [usize; MAX_AXES],
    policy: OutOfRange,
}

/// A coordinate located on an axis: lower cell index, fractional position, off-grid flag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located {
    /// Lower breakpoint index of the cell.
    pub index: usize,
    /// Position in the cell (0 at the lower breakpoint; outside [0, 1] when extrapolating).
    pub frac: f64,
    /// Whether the coordinate was outside the axis.
    pub outside: bool,
}

/// An interpolated value and whether any coordinate was outside the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lookup {
    /// The interpolated value.
    pub value: f64,
    /// True when the query was outside the grid on some axis (and the policy was applied).
    pub out_of_range: bool,
}

impl Table {
    /// A checked table (values row-major, last axis fastest).
    pub fn new(
        name: &str,
        axes: Vec<Axis>,
        values: Vec<f64>,
        policy: OutOfRange,
    ) -> Result<Self, TableError> {
        if axes.is_empty() || axes.len() > MAX_AXES {
            return Err(TableError::AxisCount {
                table: name.to_owned(),
                count: axes.len(),
            });
        }
        let lengths: Vec<usize> = axes.iter().map(|a| a.points.len()).collect();
        let Some(expected) = lengths.iter().try_fold(1usize, |n, l| n.checked_mul(*l)) else {
            return Err(TableError::TooLarge {
                table: name.to_owned(),
                lengths,
            });
        };
        if values.len() != expected {
            return Err(TableError::ValueCount {
                table: name.to_owned(),
                expected,
                got: values.len(),
            });
        }
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(TableError::NonFiniteValue {
                table: name.to_owned(),
                index,
            });
        }
        let mut strides = [0; MAX_AXES];
        let mut s = 1;
        for (k, a) in axes.iter().enumerate().rev() {
            strides[k] = s;
            s *= a.points.len();
        }
        Ok(Self {
            name: name.to_owned(),
            axes,
            values,
            strides,
            policy,
        })
    }

    /// The table's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The axes.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The out-of-range policy.
    pub fn policy(&self) -> OutOfRange {
        self.policy
    }

    /// Whether `other` has the same breakpoints and policy (so located coordinates can be shared).
    pub fn same_grid(&self, other: &Table) -> bool {
        self.policy == other.policy
            && self.axes.len() == other.axes.len()
            && self
                .axes
                .iter()
                .zip(&other.axes)
                .all(|(a, b)| a.points == b.points)
    }

    /// Multilinear interpolation at coordinates already located on this table's axes (one per
    /// axis; located with this table's policy). The caller guarantees the arity; a `locs`
    /// longer than the axes is truncated.
    ///
    /// Inlined into its callers (the coefficient build-up makes dozens of these per sample on
    /// the same cells): the two- and three-axis cases are [`Table::interpolate2`] and
    /// [`Table::interpolate3`].
    #[inline(always)]
    pub fn interpolate_located(&self, locs: &[Located]) -> f64 {
        let d = self.axes.len().min(locs.len());
        match d {
            2 => self.interpolate2(&[locs[0], locs[1]]),
            3 => self.interpolate3(&[locs[0], locs[1], locs[2]]),
            _ => self.interpolate_any(&locs[..d]),
        }
    }

    /// Bilinear interpolation of a two-axis table at located coordinates: the line along the
    /// last axis at the lower and upper first-axis breakpoints, then along the first axis.
    /// The cell's values are read as two pairs (one range check each).
    #[inline(always)]
    pub fn interpolate2(&self, [a, b]: &[Located; 2]) -> f64 {
        let s0 = self.strides[0];
        let i = a.index * s0 + b.index;
        let line = |j: usize| {
            let p = &self.values[j..j + 2];
            p[0] + b.frac * (p[1] - p[0])
        };
        let lo = line(i);
        lo + a.frac * (line(i + s0) - lo)
    }

    /// Trilinear interpolation of a three-axis table at located coordinates: lines along the
    /// last axis, planes along the second, then the first (the same operations, in the same
    /// order, as [`Table::slice_last_axis`] followed by [`Table::interpolate2`]).
    #[inline(always)]
    pub fn interpolate3(&self, [a, b, c]: &[Located; 3]) -> f64 {
        let (s0, s1) = (self.strides[0], self.strides[1]);
        let i = a.index * s0 + b.index * s1 + c.index;
        let line = |j: usize| {
            let p = &self.values[j..j + 2];
            p[0] + c.frac * (p[1] - p[0])
        };
        let plane = |j: usize| {
            let lo = line(j);
            lo + b.frac * (line(j + s1) - lo)
        };
        let lo = plane(i);
        lo + a.frac * (plane(i + s0) - lo)
    }

    /// Multilinear interpolation over any number of axes (the one- and four-axis tables), as a
    /// weighted sum over the cell's corners.
    #[inline(never)]
    fn interpolate_any(&self, locs: &[Located]) -> f64 {
        let d = locs.len();
        let mut base = 0;
        for (k, l) in locs.iter().enumerate() {
            base += l.index * self.strides[k];
        }
        let mut value = 0.0;
        for corner in 0..(1usize << d) {
            let mut w = 1.0;
            let mut idx = base;
            for (k, l) in locs.iter().enumerate() {
                if corner >> k & 1 == 1 {
                    w *= l.frac;
                    idx += self.strides[k];
                } else {
                    w *= 1.0 - l.frac;
                }
            }
            value += w * self.values[idx];
        }
        value
    }

    /// The derivative along the last axis of the trilinear interpolant at coordinates already
    /// located on this table's three axes: exact inside a cell, the slope of the lower-index
    /// cell at a breakpoint, the end cell's slope when extrapolating, and 0 beyond a clamped
    /// grid (where the interpolant is constant). None for tables with other than three axes.
    #[inline]
    pub fn slope_last_axis(&self, locs: &[Located; 3]) -> Option<f64> {
        if self.axes.len() != 3 {
            return None;
        }
        let (a, b, c) = (&locs[0], &locs[1], &locs[2]);
        if c.outside && self.policy == OutOfRange::Clamp {
            return Some(0.0);
        }
        let (s0, s1) = (self.strides[0], self.strides[1]);
        let i = a.index * s0 + b.index * s1 + c.index;
        let v = &self.values;
        let diff = |j: usize| v[j + 1] - v[j];
        let plane = |j: usize| {
            let lo = diff(j);
            lo + b.frac * (diff(j + s1) - lo)
        };
        let lo = plane(i);
        let p = &self.axes[2].points;
        Some((lo + a.frac * (plane(i + s0) - lo)) / (p[c.index + 1] - p[c.index]))
    }

    /// This three-axis table at a fixed coordinate `x` of its last axis: a table over the first
    /// two axes whose values are the interpolant along the last axis at `x`, and whether `x` is
    /// off the last axis. Interpolating the slice at located (a, b) gives the same bits as
    /// interpolating this table at (a, b, x), since trilinear interpolation first interpolates
    /// along the last axis. None for tables with other than three axes, or when `x` is off the
    /// last axis under the `Error` policy.
    pub fn slice_last_axis(&self, x: f64) -> Option<(Table, bool)> {
        if self.axes.len() != 3 {
            return None;
        }
        let c = self.axes[2].locate_point(x, self.policy);
        if c.outside && self.policy == OutOfRange::Error {
            return None;
        }
        let (s0, s1) = (self.strides[0], self.strides[1]);
        let v = &self.values;
        let values = (0..self.axes[0].points.len())
            .flat_map(|i| (0..self.axes[1].points.len()).map(move |j| i * s0 + j * s1 + c.index))
            .map(|k| v[k] + c.frac * (v[k + 1] - v[k]))
            .collect();
        let axes = vec![self.axes[0].clone(), self.axes[1].clone()];
        let slice = Table::new(&self.name, axes, values, self.policy).ok()?;
        Some((slice, c.outside))
    }

    /// Multilinear interpolation at `x` (one coordinate per axis, in the table's units).
    pub fn lookup(&self, x: &[f64]) -> Result<Lookup, TableError> {
        let d = self.axes.len();
        if x.len() != d {
            return Err(TableError::Arity {
                table: self.name.clone(),
                expected: d,
                got: x.len(),
            });
        }
        let mut locs = [Located {
            index: 0,
            frac: 0.0,
            outside: false,
        }; MAX_AXES];
        let mut out_of_range = false;
        for (k, (axis, &xk)) in self.axes.iter().zip(x).enumerate() {
            if !xk.is_finite() {
                return Err(TableError::NonFiniteQuery {
                    table: self.name.clone(),
                    axis: axis.name.clone(),
                });
            }
            let l = axis.locate_point(xk, self.policy);
            if l.outside && self.policy == OutOfRange::Error {
                return Err(TableError::OutOfRange {
                    table: self.name.clone(),
                    axis: axis.name.clone(),
                    value: xk,
                    lo: axis.points[0],
                    hi: axis.points[axis.points.len() - 1],
                });
            }
            out_of_range |= l.outside;
            locs[k] = l;
        }
        let value = self.interpolate_located(&locs[..d]);
        Ok(Lookup {
            value,
            out_of_range,
        })
    }
}
