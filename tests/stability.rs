//! The projection near walls and corners does not feed energy into the flow:
//! a nearly inviscid fluid at rest in a closed box, kicked with small random
//! velocities, loses kinetic energy over a thousand steps.

mod common;

use mpldd::math::Vector;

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
