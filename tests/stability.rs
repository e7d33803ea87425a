//! The projection near walls and corners does not feed energy into the flow:
//! a nearly inviscid fluid at rest in a closed box, kicked with small random
//! velocities, loses kinetic energy over a thousand steps.

mod common;

use mpldd::core::math::Vector;

#[test]
fn kicked_closed_box_does_not_gain_energy() {
    let text = common::closed_box(
        "kicked_box",
        1.0,
        1.0,
        r#"
[fluid1]
density = 1000.0
viscosity = 1e-3
[fluid2]
density = 1000.0
viscosity = 1e-3
[[regions]]
fluid = 1
rectangle = { min = [0.0, 0.0], max = [1.0, 1.0] }
[numerics]
particle_spacing = 0.05
ppe_tolerance = 1e-10
max_time_step = 0.01
"#,
    );
    let mut sim = common::scene(&text).build();
    // A deterministic pseudo-random kick of about 1 mm/s.
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for u in sim.cloud.velocity.iter_mut() {
        *u = Vector::new(next(), next()) * 2e-3;
    }
    let energy = |s: &mpldd::simulation::Simulation| {
        s.cloud
            .velocity
            .iter()
            .map(|u| u.norm_squared())
            .sum::<f64>()
    };
    sim.step(f64::INFINITY).unwrap();
    let after_first = energy(&sim);
    let mut largest = after_first;
    for _ in 0..1000 {
        sim.step(f64::INFINITY).unwrap_or_else(|e| panic!("{e}"));
        largest = largest.max(energy(&sim));
    }
    let last = energy(&sim);
    println!("kinetic energy after the first step {after_first:.4e}, largest {largest:.4e}, after 1000 more {last:.4e}");
    assert!(
        largest <= after_first * 1.001,
        "energy grew to {largest} from {after_first}"
    );
    assert!(last < after_first, "energy {last} from {after_first}");
}

/// The energy budget (src/simulation/energy.rs): a droplet at rest keeps within it for
/// a thousand steps; velocities that no source supplied are refused with an
/// error that names the cause, and the same run is fine again without them.
#[test]
fn energy_from_nowhere_is_refused() {
    let mut scene = common::case("static_droplet");
    scene.set("numerics.particle_spacing", "0.04").unwrap();
    let mut sim = scene.build();
    sim.advance_to(0.5, |_| true)
        .unwrap_or_else(|e| panic!("{e}"));
    sim.check_energy().unwrap();
    let state = sim.snapshot();
    // A kick of 2 m/s everywhere: ½·ρ·area·u² = 2 J/m from nowhere, against
    // an allowance of 80 % of it plus 10 % of the surface energy σ·2πR =
    // 1.6 J/m for measuring the interface.
    for u in sim.cloud.velocity.iter_mut() {
        u[0] += 2.0;
    }
    let e = sim.check_energy().expect_err("a kick from nowhere passed");
    assert!(matches!(
        e,
        mpldd::simulation::SolverError::EnergyGrowth { .. }
    ));
    assert!(e.is_instability());
    let message = e.to_string();
    assert!(message.contains("mechanical energy grew"), "{message}");
    println!("{message}");
    sim.restore(state);
    sim.check_energy().unwrap();
}
