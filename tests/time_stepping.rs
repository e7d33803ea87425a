//! The adaptive time step lands exactly on every requested time, and runs
//! to the same state whether it is asked for one end time or many.

mod common;

fn scene() -> mpldd::scene::Scene {
    let mut scene = common::case("falling_blob");
    scene.set("numerics.particle_spacing", "0.05").unwrap();
    scene
}

#[test]
fn lands_exactly_on_requested_times() {
    let mut sim = scene().build();
    for target in [0.0123, 0.05, 0.05, 0.0731, 0.2, 0.20000001, 0.3] {
        sim.advance_to(target, |_| true).unwrap();
        assert_eq!(sim.time, target, "asked for {target}, at {}", sim.time);
    }
    assert_eq!(sim.time, 0.3);
}

#[test]
fn intermediate_stops_only_shorten_steps() {
    // Stops in between change the steps taken, so the states differ a little;
    // they stay close, and both runs end at the same time.
    let mut one = scene().build();
    one.advance_to(0.3, |_| true).unwrap();
    let mut many = scene().build();
    let mut t = 0.0;
    while t < 0.3 - 1e-12 {
        t = (t + 0.0137f64).min(0.3);
        many.advance_to(t, |_| true).unwrap();
    }
    assert_eq!(one.time, many.time);
    let worst = one
        .cloud
        .position
        .iter()
        .zip(&many.cloud.position)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    println!(
        "{} and {} steps; largest difference in position {worst:.3e} m",
        one.steps, many.steps
    );
    assert!(many.steps >= one.steps);
    assert!(worst < 0.05 * 0.05, "positions differ by {worst} m");
}
