//! The vehicle file: its units converted once at load, and each invalid value refused as a
//! typed problem whose message names the file, the field and the value.

use rlv_dynamics::vehicle::InertiaError;
use rlv_dynamics::{DynamicsError, ReferenceDimension, Vehicle, VehicleOrigin, VehicleProblem};

fn vehicle_err(from: &str, to: &str) -> DynamicsError {
    let text = rlv_dynamics::vehicle::WINGED_CONE_VEHICLE.replacen(from, to, 1);
    assert_ne!(
        text,
        rlv_dynamics::vehicle::WINGED_CONE_VEHICLE,
        "pattern `{from}` not found"
    );
    Vehicle::from_ron("v.ron", &text).unwrap_err()
}

/// A problem of the vehicle file `v.ron`.
fn in_file(e: &DynamicsError, expected: fn(&VehicleProblem) -> bool) -> bool {
    matches!(e, DynamicsError::Vehicle { vehicle: VehicleOrigin::File(f), problem } if f == "v.ron" && expected(problem))
}

/// Each invalid value of a vehicle file: the problem it is, and the words of its message.
#[test]
fn invalid_vehicles_are_named_errors() {
    type Case = (
        &'static str,
        &'static str,
        fn(&DynamicsError) -> bool,
        &'static str,
    );
    let not_positive_definite = |e: &DynamicsError| {
        in_file(
            e,
            |p| matches!(p, VehicleProblem::Inertia(e) if matches!(**e, InertiaError::NotPositiveDefinite { ixz, smallest_eigenvalue, .. } if ixz == 9e6 && smallest_eigenvalue < 0.0)),
        )
    };
    let cases: [Case; 15] = [
        (
            "ixx: 434270.0",
            "ixx: -434270.0",
            |e| {
                in_file(
                    e,
                    |p| matches!(p, VehicleProblem::Inertia(e) if matches!(**e, InertiaError::NotPositiveDefinite { .. })),
                )
            },
            "inertia",
        ),
        (
            "ixz: 17880.0",
            "ixz: 9000000.0",
            not_positive_definite,
            "positive definite",
        ),
        (
            "ixz: 17880.0",
            "ixz: 9000000.0",
            not_positive_definite,
            "Ixz = 9000000,",
        ),
        (
            "ixz: 17880.0",
            "ixz: 9000000.0",
            not_positive_definite,
            "smallest eigenvalue is -",
        ),
        (
            "area_m2: 334.729",
            "area_m2: -1.0",
            |e| {
                in_file(e, |p| {
                    matches!(
                        p,
                        VehicleProblem::GeometryNotPositive {
                            dimension: ReferenceDimension::Area,
                            value: -1.0
                        }
                    )
                })
            },
            "geometry.area_m2",
        ),
        (
            "mass: 9375.0",
            "mass: -1.0",
            |e| {
                in_file(e, |p| {
                    matches!(p, VehicleProblem::MassNotPositive { mass: -1.0 })
                })
            },
            "`mass`",
        ),
        (
            "damping: 0.02",
            "damping: 1.5",
            |e| {
                in_file(e, |p| {
                    matches!(
                        p,
                        VehicleProblem::ModeDamping {
                            index: 0,
                            damping: 1.5
                        }
                    )
                })
            },
            "modes.damping",
        ),
        (
            "53.92, damping: 0.02",
            "53.92, damping: 1.5",
            |e| {
                in_file(e, |p| {
                    matches!(
                        p,
                        VehicleProblem::ModeDamping {
                            index: 1,
                            damping: 1.5
                        }
                    )
                })
            },
            "mode 2 (modes[1]): 1.5 must be in [0, 1)",
        ),
        (
            "frequency_radps: 109.1",
            "frequency_radps: -1.0",
            |e| {
                in_file(e, |p| {
                    matches!(
                        p,
                        VehicleProblem::ModeFrequency {
                            index: 2,
                            frequency_radps: -1.0
                        }
                    )
                })
            },
            "mode 3 (modes[2]): -1 must be finite and positive",
        ),
        (
            "surface_limit_deg: 20.0",
            "surface_limit_deg: 0.0",
            |e| {
                in_file(e, |p| {
                    matches!(p, VehicleProblem::SurfaceLimitDeg { limit_deg: 0.0 })
                })
            },
            "surface_limit_deg",
        ),
        (
            "surface_limit_deg: 20.0",
            "surface_limit_deg: 60.0",
            |e| {
                in_file(e, |p| {
                    matches!(p, VehicleProblem::SurfaceLimitDeg { limit_deg: 60.0 })
                })
            },
            "(0, 45] deg",
        ),
        (
            "mass: 9375.0",
            "mass: 9375.0, wingspan: 3.0",
            |e| matches!(e, DynamicsError::VehicleParse(p) if p.file() == "v.ron" && p.field() == Some("wingspan")),
            "wingspan",
        ),
        (
            "lift_per_eta: 0.03",
            "lift_per_eta: NaN",
            |e| {
                in_file(
                    e,
                    |p| matches!(p, VehicleProblem::ElasticNotFinite { index: 0, coefficient: "lift_per_eta", value } if value.is_nan()),
                )
            },
            "`elastic.modes`: mode 1 (entry 0): `lift_per_eta` = NaN must be finite",
        ),
        (
            "n_delta: (5.7e-6, 1.9e-5, 0.0)",
            "n_delta: (5.7e-6, inf, 0.0)",
            |e| {
                in_file(e, |p| {
                    matches!(
                        p,
                        VehicleProblem::ElasticNotFinite {
                            index: 1,
                            coefficient: "n_delta[1]",
                            value: f64::INFINITY
                        }
                    )
                })
            },
            "mode 2 (entry 1): `n_delta[1]`",
        ),
        (
            "n_eta: (0.0, 0.0, 0.0),\n             lift_per_eta: 0.05",
            "n_eta: (0.0, 0.0, -inf),\n             lift_per_eta: 0.05",
            |e| {
                in_file(e, |p| {
                    matches!(
                        p,
                        VehicleProblem::ElasticNotFinite {
                            index: 1,
                            coefficient: "n_eta[2]",
                            value: f64::NEG_INFINITY
                        }
                    )
                })
            },
            "mode 2 (entry 1): `n_eta[2]`",
        ),
    ];
    for (from, to, expected, needle) in cases {
        let e = vehicle_err(from, to);
        assert!(expected(&e), "{from} → {to}: {e:?}");
        let msg = e.to_string();
        assert!(
            msg.contains(needle) && msg.starts_with("v.ron"),
            "expected `{needle}` in: {msg}"
        );
    }
}

#[test]
fn vehicle_units_are_converted_once_at_load() {
    // vehicle-data.md §1–2: the slug·ft² inertia and slug mass of the file, in SI.
    let v = Vehicle::winged_cone().unwrap();
    for (got, want) in [
        (v.inertia[(0, 0)], 588_791.0),
        (v.inertia[(1, 1)], 1_303_239.0),
        (v.inertia[(2, 2)], 1_534_164.0),
        (-v.inertia[(0, 2)], 24_242.0),
        (v.mass, 136_820.0),
    ] {
        assert!((got / want - 1.0).abs() < 1e-4, "{got} vs {want}");
    }
    assert!((v.surface_limit - 20f64.to_radians()).abs() < 1e-15);
    // The same vehicle in SI units loads to the same numbers.
    let si = rlv_dynamics::vehicle::WINGED_CONE_VEHICLE
        .replace("mass_unit: Slug,", "mass_unit: Kg,")
        .replace("mass: 9375.0,", &format!("mass: {},", v.mass))
        .replace(
            "inertia: (unit: SlugFt2, ixx: 434270.0, iyy: 961220.0, izz: 1131541.0, ixz: 17880.0,",
            &format!(
                "inertia: (unit: KgM2, ixx: {}, iyy: {}, izz: {}, ixz: {},",
                v.inertia[(0, 0)],
                v.inertia[(1, 1)],
                v.inertia[(2, 2)],
                -v.inertia[(0, 2)]
            ),
        );
    let w = Vehicle::from_ron("si.ron", &si).unwrap();
    assert!((w.inertia - v.inertia).norm() < 1e-6 && (w.mass - v.mass).abs() < 1e-9);
}

/// A vehicle file that cannot be read carries the operating system's error, its kind kept; the
/// message does not repeat it, so that the chain a user reads says the cause once.
#[test]
fn a_missing_vehicle_file_is_an_io_error_naming_it() {
    let e = Vehicle::load(std::path::Path::new("no/such/v.ron")).unwrap_err();
    assert!(
        matches!(&e, DynamicsError::VehicleRead { file, source } if file == "no/such/v.ron" && source.kind() == std::io::ErrorKind::NotFound),
        "{e:?}"
    );
    assert_eq!(e.to_string(), "no/such/v.ron: cannot read the vehicle file");
    let os = std::error::Error::source(&e).unwrap().to_string();
    assert_eq!(
        cascade_core::fmt::chain(&e),
        format!("no/such/v.ron: cannot read the vehicle file: {os}")
    );
}
