//! Sane bounds of the plant's builder and the vehicle file: values that parse but describe no
//! physical vehicle, air or uncertainty are errors that name the value and its range.

use rlv_aero::atmosphere::{Atmosphere, AtmosphereError};
use rlv_aero::AeroData;
use rlv_dynamics::{
    DynamicsError, Perturbations, ReferenceDimension, RlvPlant, SpeedOfSound, Vehicle,
    VehicleOrigin, VehicleProblem,
};

/// A change to the default vehicle, perturbations, atmosphere or speed of sound.
type Edit = fn(&mut Vehicle, &mut Perturbations, &mut Atmosphere, &mut SpeedOfSound);

fn built(edit: Edit) -> Result<RlvPlant, DynamicsError> {
    let mut v = Vehicle::winged_cone().unwrap();
    let (mut p, mut a, mut c) = (Perturbations::NONE, Atmosphere::Us1976, SpeedOfSound::Local);
    edit(&mut v, &mut p, &mut a, &mut c);
    RlvPlant::builder(v, AeroData::Polynomials)
        .perturbations(p)
        .atmosphere(a)
        .speed_of_sound(c)
        .build()
}

/// Which error a case expects.
type Expect = fn(&DynamicsError) -> bool;

/// A problem of the default vehicle, built in code.
fn built_vehicle(e: &DynamicsError, expected: fn(&VehicleProblem) -> bool) -> bool {
    matches!(e, DynamicsError::Vehicle { vehicle: VehicleOrigin::Built(name), problem } if name == "winged-cone" && expected(problem))
}

/// Each out-of-range value, the error it gives, and the fragments of its message.
#[test]
fn the_builder_refuses_values_outside_their_sane_ranges() {
    let cases: [(&str, Edit, Expect, &[&str]); 9] = [
        (
            "a mass of 1e-300 kg",
            |v, _, _, _| v.mass = 1e-300,
            |e| {
                built_vehicle(
                    e,
                    |p| matches!(p, VehicleProblem::MassOutOfRange { mass_kg } if *mass_kg == 1e-300),
                )
            },
            &[
                "vehicle `",
                "field `mass`",
                "1e-300 kg is outside [1, 1e8] kg",
            ],
        ),
        (
            "a mass of 1e12 kg",
            |v, _, _, _| v.mass = 1e12,
            |e| {
                built_vehicle(
                    e,
                    |p| matches!(p, VehicleProblem::MassOutOfRange { mass_kg } if *mass_kg == 1e12),
                )
            },
            &["field `mass`", "1e12 kg is outside"],
        ),
        (
            "an inertia a million times too large",
            |v, _, _, _| v.inertia *= 1e7,
            |e| {
                built_vehicle(
                    e,
                    |p| matches!(p, VehicleProblem::PrincipalMomentOutOfRange { moment_kgm2 } if *moment_kgm2 > 1e12),
                )
            },
            &["field `inertia`", "outside [1, 1e12] kg·m²"],
        ),
        (
            "a zero reference chord",
            |v, _, _, _| v.geometry.chord_m = 0.0,
            |e| {
                built_vehicle(e, |p| {
                    matches!(
                        p,
                        VehicleProblem::GeometryOutOfRange {
                            dimension: ReferenceDimension::Chord,
                            value: 0.0
                        }
                    )
                })
            },
            &["field `geometry.chord_m`", "0 is outside"],
        ),
        (
            "a surface limit beyond 45°",
            |v, _, _, _| v.surface_limit = 1.0,
            |e| {
                built_vehicle(e, |p| {
                    matches!(p, VehicleProblem::SurfaceLimitOutOfRange { limit_rad: 1.0 })
                })
            },
            &["field `surface_limit_deg`", "must be in (0, 45] deg"],
        ),
        (
            "an aerodynamic scale of 50",
            |_, p, _, _| p.aero_scale[3] = 50.0,
            |e| {
                matches!(
                    e,
                    DynamicsError::Argument {
                        name: "aero_scale[3] (C_l)",
                        value: 50.0,
                        ..
                    }
                )
            },
            &["aero_scale[3] (C_l) = 50", "in [0.1, 10]"],
        ),
        (
            "an inertia scale of 20",
            |_, p, _, _| p.inertia_scale[1] = 20.0,
            |e| {
                matches!(
                    e,
                    DynamicsError::Argument {
                        name: "inertia_scale[1] (I_yy)",
                        value: 20.0,
                        ..
                    }
                )
            },
            &["inertia_scale[1] (I_yy) = 20"],
        ),
        (
            "a constant speed of sound of 1e-300 m/s",
            |_, _, _, c| *c = SpeedOfSound::Constant(1e-300),
            |e| {
                matches!(
                    e,
                    DynamicsError::Atmosphere(AtmosphereError::Parameter {
                        name: "speed_of_sound",
                        ..
                    })
                )
            },
            &["speed_of_sound = 1e-300 m/s is outside [150, 500] m/s"],
        ),
        (
            "an exponential atmosphere with a 10 m scale height",
            |_, _, a, _| {
                *a = Atmosphere::Exponential {
                    rho0: 1.2,
                    scale_height: 10.0,
                }
            },
            |e| {
                matches!(
                    e,
                    DynamicsError::Atmosphere(AtmosphereError::Parameter {
                        name: "scale_height",
                        ..
                    })
                )
            },
            &["scale_height = 10 m is outside [1000, 100000] m"],
        ),
    ];
    for (what, edit, expected, fragments) in cases {
        let e = built(edit)
            .err()
            .unwrap_or_else(|| panic!("{what}: accepted"));
        assert!(expected(&e), "{what}: {e:?}");
        let shown = e.to_string();
        for f in fragments {
            assert!(shown.contains(f), "{what}: `{f}` not in: {shown}");
        }
    }
}

/// The edges of every range are accepted, and the paper's plant is built as before.
#[test]
fn the_edges_of_the_ranges_are_accepted() {
    let cases: [Edit; 5] = [
        |_, _, _, _| {},
        |_, p, _, _| p.aero_scale = [0.1, 10.0, 1.0, 1.0, 1.0, 1.0],
        |_, p, _, _| p.inertia_scale = [0.1, 10.0, 1.0],
        |_, _, _, c| *c = SpeedOfSound::Constant(150.0),
        |_, _, a, _| {
            *a = Atmosphere::Exponential {
                rho0: 0.0,
                scale_height: 100_000.0,
            }
        },
    ];
    for (k, edit) in cases.into_iter().enumerate() {
        assert!(built(edit).is_ok(), "case {k}: {:?}", built(edit).err());
    }
    assert!(matches!(
        SpeedOfSound::constant(300.0),
        Ok(SpeedOfSound::Constant(300.0))
    ));
    assert!(SpeedOfSound::constant(f64::NAN).is_err());
}

/// A vehicle file with a mass far outside the range is refused at the field, in its file.
#[test]
fn a_vehicle_file_with_an_absurd_mass_is_refused() {
    let text = rlv_dynamics::vehicle::WINGED_CONE_VEHICLE.replacen("mass: 9375.0", "mass: 1e-9", 1);
    let e = Vehicle::from_ron("v.ron", &text).unwrap_err();
    assert!(
        matches!(&e, DynamicsError::Vehicle {
            vehicle: VehicleOrigin::File(file),
            problem: VehicleProblem::MassOutOfRange { .. },
        } if file == "v.ron"),
        "{e:?}"
    );
    let e = e.to_string();
    assert!(
        e.starts_with("v.ron: field `mass`: ") && e.contains("outside [1, 1e8] kg"),
        "{e}"
    );
}
