//! Interpolation, extrapolation and clamping, stacks, and the checks of axes, values and
//! queries.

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
    assert!(
        matches!(&e, TableError::OutOfRange { table, axis, value, .. } if table == "t" && axis == "y" && *value == 3.0),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(msg.contains("table `t`") && msg.contains("y = 3"), "{msg}");
}

#[test]
fn bad_axes_and_values_are_refused() {
    assert!(matches!(
        Axis::new("t", "x", vec![0.0, 0.5, 0.5]),
        Err(TableError::BadAxis {
            problem: AxisProblem::NotIncreasing {
                index: 1,
                value: 0.5,
                next: 0.5
            },
            ..
        })
    ));
    assert!(matches!(
        Axis::new("t", "x", vec![0.0, f64::NAN]),
        Err(TableError::BadAxis {
            problem: AxisProblem::NonFinite { index: 1 },
            ..
        })
    ));
    assert!(matches!(
        Axis::new("t", "x", vec![1.0]),
        Err(TableError::BadAxis {
            problem: AxisProblem::TooFewPoints { count: 1 },
            ..
        })
    ));
    // The message names the table, the axis, the breakpoints and the fix.
    let e = Axis::new("t", "x", vec![0.0, 2.0, 1.5]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "table `t`, axis `x`: breakpoints #1 and #2 (2 and 1.5) are not strictly increasing; give at least two finite, strictly increasing breakpoints"
    );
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
