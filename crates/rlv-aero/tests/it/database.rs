//! The default database: committed file is current, its compact form is the same database bit
//! for bit, tables agree with the polynomials, and malformed files give errors that name the
//! file, the place and the problem.

use crate::common::{chain, DEG};

use rlv_aero::compact::{self, CompactProblem};
use rlv_aero::database::{AeroDatabaseFile, AxisFile, TableFile};
use rlv_aero::table::{AxisProblem, OutOfRange, TableError};
use rlv_aero::winged_cone::{database_ron, polynomial};
use rlv_aero::{
    AeroData, AeroError, DatabaseError, Deflections, FlightCondition, Geometry, SchemaProblem,
    TableSet, Term, WINGED_CONE_COMPACT, WINGED_CONE_DATABASE,
};

#[test]
fn committed_database_matches_the_generator() {
    // `cargo xtask gen-aero` regenerates it; this fails when the generator or the fits change
    // without regenerating the data file.
    assert!(
        database_ron() == rlv_aero::WINGED_CONE_DATABASE,
        "data/winged-cone.aero.ron is stale: run `cargo xtask gen-aero`"
    );
}

/// The bits of every number of a parsed database, in file order.
fn number_bits(data: &AeroDatabaseFile) -> Vec<u64> {
    let mut bits = Vec::new();
    for t in &data.tables {
        for a in &t.axes {
            bits.extend(a.points.iter().map(|p| p.to_bits()));
        }
        bits.extend(t.values.iter().map(|v| v.to_bits()));
    }
    bits
}

#[test]
fn compact_form_is_the_committed_ron_bit_for_bit() {
    let parsed: AeroDatabaseFile = ron::from_str(WINGED_CONE_DATABASE).unwrap();
    let hash = compact::ron_hash(WINGED_CONE_DATABASE);
    assert_eq!(
        compact::source_hash(WINGED_CONE_COMPACT),
        Some(hash),
        "data/winged-cone.aero.bin was not made from data/winged-cone.aero.ron: run `cargo xtask gen-aero`"
    );
    assert!(
        compact::encode(&parsed, hash) == WINGED_CONE_COMPACT,
        "data/winged-cone.aero.bin is stale: run `cargo xtask gen-aero`"
    );
    let decoded = compact::decode("winged-cone.aero.bin", WINGED_CONE_COMPACT).unwrap();
    assert_eq!(decoded, parsed);
    assert_eq!(number_bits(&decoded), number_bits(&parsed));
    // The loaded tables: the default (compact) path equals the RON path.
    let from_ron = TableSet::from_ron("winged-cone.aero.ron", WINGED_CONE_DATABASE).unwrap();
    assert_eq!(AeroData::winged_cone().unwrap(), AeroData::Tables(from_ron));
}

/// A small database of one table, in its compact form.
fn small_compact() -> Vec<u8> {
    let data = AeroDatabaseFile {
        name: "x".into(),
        description: String::new(),
        provenance: vec![],
        tables: vec![TableFile {
            coefficient: "CL_alpha".into(),
            source: "s".into(),
            out_of_range: OutOfRange::Clamp,
            axes: vec![
                AxisFile {
                    quantity: "mach".into(),
                    unit: "1".into(),
                    points: vec![2.0, 3.0],
                },
                AxisFile {
                    quantity: "alpha".into(),
                    unit: "deg".into(),
                    points: vec![0.0, 1.0],
                },
            ],
            values: vec![0.1, 0.2, 0.3, -0.0],
        }],
    };
    let bytes = compact::encode(&data, 7);
    assert_eq!(compact::decode("small.bin", &bytes).unwrap(), data);
    bytes
}

#[test]
fn malformed_compact_databases_are_errors_with_the_offset() {
    let good = small_compact();
    // Offsets: header 20; name 5, description 4, provenance 4, table count 4; coefficient 12,
    // source 5: the policy byte is at 54. The last 36 bytes are the value count and 4 values.
    let with = |at: usize, bytes: &[u8]| {
        let mut b = good.clone();
        b[at..at + bytes.len()].copy_from_slice(bytes);
        b
    };
    let mut trailing = good.clone();
    trailing.push(0);
    let mut not_utf8 = good.clone();
    not_utf8[24] = 0xFF;
    let cases: [(&str, Vec<u8>, usize, CompactProblem); 8] = [
        ("empty", vec![], 0, CompactProblem::EndsEarly),
        (
            "RON text",
            b"AeroDatabase(name: \"x\")".to_vec(),
            0,
            CompactProblem::NotCompact,
        ),
        (
            "next version",
            with(8, &2u32.to_le_bytes()),
            8,
            CompactProblem::UnsupportedVersion,
        ),
        (
            "truncated",
            good[..good.len() - 3].to_vec(),
            good.len() - 36,
            CompactProblem::CountTooLarge,
        ),
        (
            "trailing byte",
            trailing,
            good.len(),
            CompactProblem::TrailingBytes,
        ),
        (
            "huge table count",
            with(33, &u32::MAX.to_le_bytes()),
            33,
            CompactProblem::CountTooLarge,
        ),
        (
            "policy code",
            with(54, &[9]),
            54,
            CompactProblem::UnknownPolicy,
        ),
        (
            "name not UTF-8",
            not_utf8,
            24,
            CompactProblem::StringNotUtf8,
        ),
    ];
    for (what, bytes, offset, problem) in cases {
        match TableSet::from_compact("x.bin", &bytes) {
            Err(
                e @ DatabaseError::Compact {
                    offset: at,
                    problem: p,
                    ..
                },
            ) => {
                let msg = e.to_string();
                assert_eq!((at, p), (offset, problem), "{what}: {msg}");
                // The message says where, what, and how to make the file again.
                assert!(
                    msg.starts_with(&format!("x.bin: byte {offset}: {problem}; ")),
                    "{what}: {msg}"
                );
                assert!(msg.contains("cargo xtask gen-aero"), "{what}: {msg}");
            }
            other => panic!("{what}: expected a compact-form error, got {other:?}"),
        }
    }
}

#[test]
fn a_compact_database_goes_through_the_checks_of_a_parsed_one() {
    // The small database lacks 20 terms: the same schema error as from RON text.
    match TableSet::from_compact("small.bin", &small_compact()) {
        Err(DatabaseError::Schema {
            file,
            problem: SchemaProblem::Missing { terms },
            ..
        }) => {
            assert_eq!(file, "small.bin");
            assert_eq!(terms, Term::ALL[1..]);
        }
        other => panic!("expected the missing-terms error, got {other:?}"),
    }
}

/// Off-grid points: mid-cell in every axis, spread over the envelope.
fn off_grid_points() -> Vec<(f64, f64, f64)> {
    let mut v = Vec::new();
    for m in [2.75, 4.25, 6.75, 7.9, 10.25, 14.75, 19.25, 23.75] {
        for a in [-3.5, 0.5, 4.5, 5.62, 8.5, 11.5] {
            for d in [-37.5, -12.5, -2.5, 2.5, 17.5, 32.5] {
                v.push((m, a * DEG, d * DEG));
            }
        }
    }
    v
}

#[test]
fn interpolated_terms_match_the_polynomials_off_grid() {
    let tables = AeroData::winged_cone().unwrap();
    // Stated tolerance: 0.6 % of the largest magnitude of the term over the envelope (the
    // worst measured is about 0.5 %, Cn_beta). It comes from the interpolation error of the grid (h²/8 · |f''|) with the
    // rounding to 6 significant figures. Stated relative to the term's magnitude over the
    // envelope so that near-zero terms are not judged on relative error.
    for term in Term::ALL {
        let mut scale: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for (m, a, d) in off_grid_points() {
            let exact = polynomial(term, m, a, d);
            let (got, oor) = tables.term(term, m, a, d).unwrap();
            assert!(!oor);
            scale = scale.max(exact.abs());
            worst = worst.max((got - exact).abs());
        }
        let rel = worst / scale;
        assert!(
            rel < 0.006,
            "{}: worst error {worst:e} is {:.2} % of max |term| {scale:e}",
            term.name(),
            100.0 * rel
        );
    }
}

#[test]
fn totals_from_tables_match_totals_from_polynomials_at_the_reference_condition() {
    let g = Geometry::WINGED_CONE;
    let fc = FlightCondition {
        mach: 7.9,
        speed: 2400.0,
        alpha: 5.62 * DEG,
        beta: 2.0 * DEG,
        rates: [0.01, -0.02, 0.005],
    };
    let d = Deflections {
        aileron: 3.3 * DEG,
        flap: -7.1 * DEG,
        tail: 1.7 * DEG,
    };
    let t = AeroData::winged_cone()
        .unwrap()
        .coefficients(&g, &fc, &d)
        .unwrap();
    let p = AeroData::Polynomials.coefficients(&g, &fc, &d).unwrap();
    for (name, a, b, tol) in [
        ("lift", t.lift, p.lift, 1e-3),
        ("drag", t.drag, p.drag, 1e-3),
        ("side", t.side, p.side, 1e-3),
        ("roll", t.roll, p.roll, 1e-4),
        ("pitch", t.pitch, p.pitch, 1e-4),
        ("yaw", t.yaw, p.yaw, 1e-4),
    ] {
        assert!((a - b).abs() < tol, "{name}: table {a} vs polynomial {b}");
    }
}

#[test]
fn out_of_grid_queries_are_clamped_and_reported() {
    let g = Geometry::WINGED_CONE;
    let fc = FlightCondition {
        mach: 7.9,
        speed: 2400.0,
        alpha: 30.0 * DEG,
        beta: 0.0,
        rates: [0.0; 3],
    };
    let c = AeroData::winged_cone()
        .unwrap()
        .coefficients(&g, &fc, &Deflections::default())
        .unwrap();
    assert!(c.out_of_range);
    let edge = FlightCondition {
        alpha: 12.0 * DEG,
        ..fc
    };
    let e = AeroData::winged_cone()
        .unwrap()
        .coefficients(&g, &edge, &Deflections::default())
        .unwrap();
    assert!(!e.out_of_range);
    assert!(
        (c.lift - e.lift).abs() < 1e-12,
        "clamped lift equals the edge value"
    );
}

#[test]
fn invalid_flight_conditions_are_errors_not_nan() {
    let g = Geometry::WINGED_CONE;
    let fc = FlightCondition {
        mach: f64::NAN,
        speed: 2400.0,
        alpha: 0.1,
        beta: 0.0,
        rates: [0.0; 3],
    };
    let e = AeroData::winged_cone()
        .unwrap()
        .coefficients(&g, &fc, &Deflections::default());
    assert!(
        matches!(
            e,
            Err(AeroError::Invalid {
                quantity: "mach",
                ..
            })
        ),
        "{e:?}"
    );
}

fn load_err(text: &str) -> DatabaseError {
    match TableSet::from_ron("bad.ron", text) {
        Err(e) => e,
        Ok(_) => panic!("a malformed database loaded"),
    }
}

/// What each kind of mistake is, and that its message names the file, the place, the table and
/// the fix.
#[test]
fn malformed_databases_name_file_place_and_problem() {
    // Unknown field: the parser names it, with line and column.
    let e = load_err(
        "AeroDatabase(name: \"x\", description: \"\", provenance: [],\n tables: [], colour: 3)",
    );
    assert!(
        matches!(&e, DatabaseError::Parse(p) if p.file() == "bad.ron" && p.line() == 2 && p.field() == Some("colour")),
        "{e:?}"
    );
    let msg = chain(&e);
    assert!(msg.starts_with("bad.ron:2:"), "{msg}");
    assert!(msg.contains("colour"), "{msg}");

    // Missing tables are listed.
    let e = load_err("AeroDatabase(name: \"x\", description: \"\", provenance: [], tables: [])");
    assert!(
        matches!(&e, DatabaseError::Schema { problem: SchemaProblem::Missing { terms }, .. } if terms[..] == Term::ALL),
        "{e:?}"
    );
    let msg = chain(&e);
    assert!(msg.contains("CL_alpha") && msg.contains("missing"), "{msg}");

    // A wrong unit on an axis names the table, the axis and the accepted units.
    let bad_unit = rlv_aero::WINGED_CONE_DATABASE.replacen("unit: \"deg\"", "unit: \"grad\"", 1);
    let e = load_err(&bad_unit);
    assert!(
        matches!(&e, DatabaseError::Schema {
            problem: SchemaProblem::WrongUnit { term: Term::ClAlpha, quantity, unit },
            ..
        } if quantity == "alpha" && unit == "grad"),
        "{e:?}"
    );
    let msg = chain(&e);
    assert!(
        msg.contains("CL_alpha") && msg.contains("grad") && msg.contains("\"deg\" or \"rad\""),
        "{msg}"
    );

    // A non-increasing axis.
    let bad_axis = rlv_aero::WINGED_CONE_DATABASE.replacen("2.5, 3.0,", "3.0, 2.5,", 1);
    let e = load_err(&bad_axis);
    assert!(
        matches!(&e, DatabaseError::Table {
            source: TableError::BadAxis {
                table,
                axis,
                problem: AxisProblem::NotIncreasing { index: 0, value: 3.0, next: 2.5 },
            },
            ..
        } if table == "CL_alpha" && axis == "mach"),
        "{e:?}"
    );
    let msg = chain(&e);
    assert!(
        msg.contains("strictly increasing") && msg.contains("mach"),
        "{msg}"
    );
}

/// Each schema mistake of a parsed database is its own problem, carrying the table's term and
/// what was found; the messages are those a user reads.
#[test]
fn schema_mistakes_are_typed() {
    let good = compact::decode("x.bin", WINGED_CONE_COMPACT).unwrap();
    type Edit = fn(&mut AeroDatabaseFile);
    let cases: [(Edit, SchemaProblem, &str); 5] = [
        (
            |d| d.tables[0].coefficient = "CL_alfa".into(),
            SchemaProblem::UnknownCoefficient {
                coefficient: "CL_alfa".into(),
            },
            "x.bin: table `CL_alfa`: unknown coefficient; expected one of CL_alpha, CD_alpha, ",
        ),
        (
            |d| d.tables[1] = d.tables[0].clone(),
            SchemaProblem::Repeated {
                term: Term::ClAlpha,
            },
            "x.bin: table `CL_alpha`: appears twice; keep one",
        ),
        (
            |d| d.tables[0].axes[1].quantity = "beta".into(),
            SchemaProblem::WrongAxes {
                term: Term::ClAlpha,
                got: vec!["mach".into(), "beta".into()],
                expected: &["mach", "alpha"],
            },
            "x.bin: table `CL_alpha`: axes are [\"mach\", \"beta\"]; this term needs [\"mach\", \"alpha\"]",
        ),
        (
            |d| d.tables[0].axes[0].unit = "deg".into(),
            SchemaProblem::WrongUnit {
                term: Term::ClAlpha,
                quantity: "mach".into(),
                unit: "deg".into(),
            },
            "x.bin: table `CL_alpha`: axis `mach` has unit `deg`; use \"1\" for mach, \"deg\" or \"rad\" for angles",
        ),
        (
            |d| {
                d.tables.retain(|t| t.coefficient != "Cl_r" && t.coefficient != "Cn_dr");
            },
            SchemaProblem::Missing {
                terms: vec![Term::CRollR, Term::CnRudder],
            },
            "x.bin: table `Cl_r, Cn_dr`: missing; a database needs every term",
        ),
    ];
    for (edit, problem, message) in cases {
        let mut d = good.clone();
        edit(&mut d);
        match TableSet::from_file_data("x.bin", d) {
            Err(e @ DatabaseError::Schema { .. }) => {
                let shown = e.to_string();
                let DatabaseError::Schema { file, problem: p } = e else {
                    unreachable!()
                };
                assert_eq!((file.as_str(), &p), ("x.bin", &problem));
                assert!(shown.starts_with(message), "{shown}");
            }
            other => panic!("{problem:?}: got {other:?}"),
        }
    }
    // A name echoed from the file is cut to 64 characters.
    let mut d = good;
    d.tables[3].coefficient = "é".repeat(100);
    match TableSet::from_file_data("x.bin", d) {
        Err(DatabaseError::Schema {
            problem: SchemaProblem::UnknownCoefficient { coefficient },
            ..
        }) => assert_eq!(coefficient, format!("{}…", "é".repeat(64))),
        other => panic!("got {other:?}"),
    }
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let e = TableSet::load(std::path::Path::new("no/such/aero.ron")).unwrap_err();
    assert!(matches!(e, DatabaseError::Io { .. }));
    assert!(e.to_string().contains("no/such/aero.ron"));
    // The OS's words appear once: the message does not repeat the cause it returns as source.
    let full = chain(&e);
    let os_text = std::error::Error::source(&e).unwrap().to_string();
    assert_eq!(full.matches(&os_text).count(), 1, "{full}");
    assert!(!e.to_string().contains(&os_text), "{e}");
}

#[test]
fn shared_grid_evaluation_equals_per_table_lookups() {
    // The fast path (Mach, α, δ located once per call) must give the same numbers as looking
    // every term up in its own table.
    let data = AeroData::winged_cone().unwrap();
    let AeroData::Tables(set) = &data else {
        unreachable!()
    };
    assert!(set.shared_grids());
    let g = Geometry::WINGED_CONE;
    let fc = FlightCondition {
        mach: 9.3,
        speed: 2800.0,
        alpha: 7.7 * DEG,
        beta: -3.0 * DEG,
        rates: [0.02, 0.01, -0.03],
    };
    let d = Deflections {
        aileron: 6.0 * DEG,
        flap: 11.0 * DEG,
        tail: -4.0 * DEG,
    };
    let c = data.coefficients(&g, &fc, &d).unwrap();
    let t = |term: Term, delta: f64| data.term(term, fc.mach, fc.alpha, delta).unwrap().0;
    let (re, le) = (d.flap + d.aileron, d.flap - d.aileron);
    let lift = t(Term::ClAlpha, 0.0) + t(Term::ClElevon, re) + t(Term::ClElevon, le);
    let pitch = t(Term::CmAlpha, 0.0)
        + t(Term::CmElevon, re)
        + t(Term::CmElevon, le)
        + t(Term::CmQ, 0.0) * fc.rates[1] * g.chord_m / (2.0 * fc.speed);
    let yaw = t(Term::CnBeta, 0.0) * fc.beta + t(Term::CnElevon, re) - t(Term::CnElevon, le)
        + t(Term::CnRudder, d.tail)
        + (t(Term::CnP, 0.0) * fc.rates[0] + t(Term::CnR, 0.0) * fc.rates[2]) * g.span_m
            / (2.0 * fc.speed);
    assert!((c.lift - lift).abs() < 1e-15);
    assert!((c.pitch - pitch).abs() < 1e-15);
    assert!((c.yaw - yaw).abs() < 1e-15);
    let f = data.evaluate(&g, &fc, &d, rlv_aero::Want::Forces).unwrap();
    assert_eq!(
        (f.lift, f.drag, f.side, f.roll),
        (c.lift, c.drag, c.side, 0.0)
    );
}
