//! Forces, moments and elastic generalized forces of the default vehicle at the reference
//! flight condition (h = 30 km, v = 2400 m/s, α = 5.62°, β = 28.65°, μ = −5.46°, surfaces at 0).
//!
//! Run: `cargo run -p rlv-dynamics --example reference_condition`

use rlv_aero::allocation::{effectiveness, moments};
use rlv_aero::{AeroData, Deflections, FlightCondition};
use rlv_dynamics::state::paper_initial_state;
use rlv_dynamics::{idx, Actuation, RlvInput, RlvPlant, Vehicle};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let plant = RlvPlant::builder(Vehicle::winged_cone()?, AeroData::winged_cone()?)
        .actuation(Actuation::Surfaces)
        .build()?;
    let x = paper_initial_state();
    let ev = plant.evaluate(0.0, &x, &RlvInput::ZERO, true)?;
    println!("reference condition: h = 30 km, v = 2400 m/s, alpha = 5.62 deg, beta = 28.65 deg");
    println!("  density       {:.5e} kg/m^3", ev.air.density);
    println!("  Mach          {:.3}", ev.air.mach);
    println!("  qbar          {:.1} Pa", ev.air.qbar);
    println!("  lift L        {:.4e} N", ev.forces[0]);
    println!("  drag D        {:.4e} N", ev.forces[1]);
    println!("  side Y        {:.4e} N", ev.forces[2]);
    println!("  roll  L-bar   {:.4e} N*m", ev.moment[0]);
    println!("  pitch M-bar   {:.4e} N*m", ev.moment[1]);
    println!("  yaw   N-bar   {:.4e} N*m", ev.moment[2]);
    for (k, n) in ev.generalized_forces.iter().enumerate() {
        println!(
            "  N_{}           {:.4e} N (generalized force, Eq. (2))",
            k + 1,
            n
        );
    }
    println!(
        "  F_Omega       [{:.4e}, {:.4e}, {:.4e}] rad/s",
        ev.f_omega[0], ev.f_omega[1], ev.f_omega[2]
    );
    let fc = FlightCondition {
        mach: ev.air.mach,
        speed: x[idx::V],
        alpha: x[idx::ALPHA],
        beta: x[idx::BETA],
        rates: [0.0; 3],
    };
    let g = &plant.vehicle().geometry;
    let b = effectiveness(plant.aero(), g, &fc, &Deflections::default(), ev.air.qbar)?;
    println!("control effectiveness d[L,M,N]/d[da,df,dt], N*m/rad:");
    for r in 0..3 {
        println!(
            "  [{:+.4e} {:+.4e} {:+.4e}]",
            b[(r, 0)],
            b[(r, 1)],
            b[(r, 2)]
        );
    }
    let lim = plant.vehicle().surface_limit;
    let full = moments(
        plant.aero(),
        g,
        &fc,
        &Deflections {
            aileron: lim,
            ..Default::default()
        },
        ev.air.qbar,
    )?;
    println!(
        "roll moment at full aileron ({:.0} deg): {:.4e} N*m",
        lim.to_degrees(),
        full[0]
    );
    Ok(())
}
