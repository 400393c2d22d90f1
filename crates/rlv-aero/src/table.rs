//! N-dimensional coefficient tables (1 to 4 axes) with multilinear interpolation.
//!
//! Values are stored row-major: the last axis varies fastest. Each table has its own
//! out-of-range policy, and every evaluation says whether it was outside the grid.

use serde::{Deserialize, Serialize};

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

/// A problem with a table or a query, naming the table and the axis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// The table has no axis or more than [`MAX_AXES`].
    #[error("table `{table}` has {count} axes; a table needs 1 to {MAX_AXES}")]
    AxisCount {
        /// Table name.
        table: String,
        /// Number of axes given.
        count: usize,
    },
    /// An axis is shorter than two points, not finite, or not strictly increasing.
    #[error("table `{table}`, axis `{axis}`: {problem}; give at least two finite, strictly increasing breakpoints")]
    BadAxis {
        /// Table name.
        table: String,
        /// Axis name.
        axis: String,
        /// What is wrong.
        problem: String,
    },
    /// The number of values does not match the product of the axis lengths.
    #[error("table `{table}` has {got} values but its axes need {expected} (row-major, last axis fastest)")]
    ValueCount {
        /// Table name.
        table: String,
        /// Product of the axis lengths.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// The axes' lengths multiply to more nodes than an index can count.
    #[error("table `{table}`'s axes have {lengths:?} breakpoints, more nodes than this machine can index; use fewer breakpoints")]
    TooLarge {
        /// Table name.
        table: String,
        /// Number of breakpoints of each axis.
        lengths: Vec<usize>,
    },
    /// A value is NaN or infinite.
    #[error("table `{table}` value #{index} is not finite")]
    NonFiniteValue {
        /// Table name.
        table: String,
        /// Index in the value list.
        index: usize,
    },
    /// A query was outside the grid of a table whose policy is `Error`.
    #[error(
        "table `{table}`: {axis} = {} is outside [{}, {}] and the table's policy is Error",
        cascade_core::fmt::Num(*.value),
        cascade_core::fmt::Num(*.lo),
        cascade_core::fmt::Num(*.hi)
    )]
    OutOfRange {
        /// Table name.
        table: String,
        /// Axis name.
        axis: String,
        /// The query value (in the table's internal units).
        value: f64,
        /// Lowest breakpoint.
        lo: f64,
        /// Highest breakpoint.
        hi: f64,
    },
    /// A query was NaN or infinite.
    #[error("table `{table}`: the query for axis `{axis}` is not finite")]
    NonFiniteQuery {
        /// Table name.
        table: String,
        /// Axis name.
        axis: String,
    },
    /// The query has the wrong number of coordinates.
    #[error("table `{table}` has {expected} axes but was queried with {got} coordinates")]
    Arity {
        /// Table name.
        table: String,
        /// Number of axes.
        expected: usize,
        /// Number of coordinates.
        got: usize,
    },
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
        let bad = |problem: String| TableError::BadAxis {
            table: table.to_owned(),
            axis: name.to_owned(),
            problem,
        };
        if points.len() < 2 {
            return Err(bad(format!("it has {} point(s)", points.len())));
        }
        if let Some(i) = points.iter().position(|p| !p.is_finite()) {
            return Err(bad(format!("breakpoint #{i} is not finite")));
        }
        if let Some(i) = points.windows(2).position(|w| w[1] <= w[0]) {
            return Err(bad(format!(
                "breakpoints #{i} and #{} ({} and {}) are not strictly increasing",
                i + 1,
                points[i],
                points[i + 1]
            )));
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn axis(name: &str, p: &[f64]) -> Axis {
        Axis::new("t", name, p.to_vec()).unwrap()
    }

    /// A function that multilinear interpolation reproduces exactly.
    fn bilinear(x: f64, y: f64, z: f64) -> f64 {
        1.0 + 2.0 * x - 3.0 * y + 0.5 * x * y + z * (1.0 - x * y)
    }

    fn table3(policy: OutOfRange) -> Table {
        let xs = [0.0, 1.0, 2.5, 4.0];
        let ys = [-1.0, 0.0, 1.0];
        let zs = [0.0, 2.0];
        let mut v = Vec::new();
        for x in xs {
            for y in ys {
                for z in zs {
                    v.push(bilinear(x, y, z));
                }
            }
        }
        Table::new(
            "t",
            vec![axis("x", &xs), axis("y", &ys), axis("z", &zs)],
            v,
            policy,
        )
        .unwrap()
    }

    proptest! {
        #[test]
        fn reproduces_multilinear_functions(x in 0.0..4.0f64, y in -1.0..1.0f64, z in 0.0..2.0f64) {
            let l = table3(OutOfRange::Error).lookup(&[x, y, z]).unwrap();
            prop_assert!((l.value - bilinear(x, y, z)).abs() < 1e-12);
            prop_assert!(!l.out_of_range);
        }

        /// A stack of tables gives, lane by lane, the bits of each table's own interpolation,
        /// inside, beyond and at the edges of the grid, on three axes and on two.
        #[test]
        fn a_stack_gives_each_tables_own_bits(
            x in -1.0..5.0f64,
            y in -1.5..1.5f64,
            z in -0.5..2.5f64,
            scales in proptest::array::uniform3(-3.0..3.0f64),
        ) {
            let base = table3(OutOfRange::Extrapolate);
            let scaled = |k: f64| {
                let values = base.values.iter().enumerate().map(|(n, v)| v * k + n as f64 * 0.1).collect();
                Table::new("t", base.axes.clone(), values, OutOfRange::Extrapolate).unwrap()
            };
            let tables = scales.map(scaled);
            let stack = Stack::of([&tables[0], &tables[1], &tables[2]]).unwrap();
            let at = |k: usize, v: f64| base.axes[k].locate_point(v, OutOfRange::Extrapolate);
            let cell = [at(0, x), at(1, y), at(2, z)];
            let got = stack.interpolate3(&cell);
            for (t, g) in tables.iter().zip(got) {
                prop_assert_eq!(t.interpolate3(&cell).to_bits(), g.to_bits());
            }
            let (slices, _): (Vec<Table>, Vec<bool>) =
                tables.iter().map(|t| t.slice_last_axis(z).unwrap()).unzip();
            let flat = Stack::of([&slices[0], &slices[1], &slices[2]]).unwrap();
            let got = flat.interpolate2(&[cell[0], cell[1]]);
            for (t, g) in slices.iter().zip(got) {
                prop_assert_eq!(t.interpolate2(&[cell[0], cell[1]]).to_bits(), g.to_bits());
            }
        }

        #[test]
        fn extrapolation_continues_the_edge_cell(x in 4.0..6.0f64) {
            let t = table3(OutOfRange::Extrapolate);
            let l = t.lookup(&[x, 0.3, 1.0]).unwrap();
            prop_assert!((l.value - bilinear(x, 0.3, 1.0)).abs() < 1e-9);
            prop_assert_eq!(l.out_of_range, x > 4.0);
        }
    }

    /// Only tables of one grid with two or three axes stack.
    #[test]
    fn stacks_need_one_grid() {
        let t = table3(OutOfRange::Clamp);
        assert!(Stack::of([&t, &t]).is_some());
        assert!(Stack::of([&t, &table3(OutOfRange::Error)]).is_none());
        let (slice, _) = t.slice_last_axis(1.0).unwrap();
        assert!(Stack::of([&t, &slice]).is_none());
        assert_eq!(Stack::of([&slice]).map(|s| s.axes()), Some(2));
        let one = Table::new(
            "t",
            vec![axis("x", &[0.0, 1.0])],
            vec![1.0, 2.0],
            OutOfRange::Clamp,
        );
        assert!(Stack::of([&one.unwrap()]).is_none());
    }

    #[test]
    fn clamp_holds_the_edge_and_reports() {
        let l = table3(OutOfRange::Clamp).lookup(&[9.0, 0.0, 0.0]).unwrap();
        assert!((l.value - bilinear(4.0, 0.0, 0.0)).abs() < 1e-12);
        assert!(l.out_of_range);
    }

    #[test]
    fn error_policy_names_table_and_axis() {
        let e = table3(OutOfRange::Error)
            .lookup(&[1.0, 3.0, 0.0])
            .unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("table `t`") && msg.contains("y = 3"), "{msg}");
    }

    #[test]
    fn bad_axes_and_values_are_refused() {
        assert!(matches!(
            Axis::new("t", "x", vec![0.0, 0.0]),
            Err(TableError::BadAxis { .. })
        ));
        assert!(matches!(
            Axis::new("t", "x", vec![0.0, f64::NAN]),
            Err(TableError::BadAxis { .. })
        ));
        assert!(matches!(
            Axis::new("t", "x", vec![1.0]),
            Err(TableError::BadAxis { .. })
        ));
        let r = Table::new(
            "t",
            vec![axis("x", &[0.0, 1.0])],
            vec![1.0],
            OutOfRange::Clamp,
        );
        assert!(matches!(
            r,
            Err(TableError::ValueCount {
                expected: 2,
                got: 1,
                ..
            })
        ));
        let r = Table::new(
            "t",
            vec![axis("x", &[0.0, 1.0])],
            vec![1.0, f64::INFINITY],
            OutOfRange::Clamp,
        );
        assert!(matches!(
            r,
            Err(TableError::NonFiniteValue { index: 1, .. })
        ));
        let five = (0..5).map(|i| axis(&i.to_string(), &[0.0, 1.0])).collect();
        let r = Table::new("t", five, vec![0.0; 32], OutOfRange::Clamp);
        assert!(matches!(r, Err(TableError::AxisCount { count: 5, .. })));
        let q = table3(OutOfRange::Clamp).lookup(&[f64::NAN, 0.0, 0.0]);
        assert!(matches!(q, Err(TableError::NonFiniteQuery { .. })));
        let q = table3(OutOfRange::Clamp).lookup(&[0.0, 0.0]);
        assert!(matches!(
            q,
            Err(TableError::Arity {
                expected: 3,
                got: 2,
                ..
            })
        ));
    }

    #[test]
    fn non_uniform_and_four_axes() {
        let a = [0.0, 0.1, 1.0];
        let vals: Vec<f64> = (0..81).map(|i| i as f64).collect();
        let t = Table::new(
            "t4",
            vec![axis("a", &a), axis("b", &a), axis("c", &a), axis("d", &a)],
            vals,
            OutOfRange::Error,
        )
        .unwrap();
        // At breakpoints the table returns the stored value.
        let l = t.lookup(&[0.1, 1.0, 0.0, 0.1]).unwrap();
        assert_eq!(l.value, (27 + 2 * 9 + 1) as f64);
    }
}
