//! Two layers at rest under gravity, density ratio 1000, in a closed box:
//! the pressure is hydrostatic, spurious currents stay at round-off, the
//! interface does not move.

mod common;

#[test]
fn two_layers_at_rest_stay_at_rest() {
    let (g, height, interface) = (9.81, 1.0, 0.5);
    let text = common::closed_box(
        "hydrostatics",
        1.0,
        height,
        r#"
gravity = [0.0, -9.81]
[fluid1]
density = 1.0
viscosity = 1e-3
[fluid2]
density = 1000.0
viscosity = 1e-3
[[regions]]
fluid = 1
rectangle = { min = [0.0, 0.0], max = [1.0, 1.0] }
[[regions]]
fluid = 2
rectangle = { min = [0.0, 0.0], max = [1.0, 0.5] }
[numerics]
particle_spacing = 0.05
ppe_tolerance = 1e-10
"#,
    );
    let scene = common::scene(&text);
    let mut sim = scene.build();
    let start = sim.cloud.position.clone();
    let (rho1, rho2) = (scene.fluid1.density, scene.fluid2.density);
    let mut max_speed: f64 = 0.0;
    for _ in 0..1000 {
        sim.step(f64::INFINITY).unwrap_or_else(|e| panic!("{e}"));
        max_speed = max_speed.max(
            sim.cloud
                .velocity
                .iter()
                .map(|u| u.norm())
                .fold(0.0, f64::max),
        );
    }
    // Hydrostatic profile up to the free level: p(y) = ρ₁ g (H − y) above, + ρ₂ g (y_I − y) below.
    let exact = |y: f64| {
        if y >= interface {
            rho1 * g * (height - y)
        } else {
            rho1 * g * (height - interface) + rho2 * g * (interface - y)
        }
    };
    let n = sim.cloud.len();
    let level: f64 = (0..n)
        .map(|i| sim.cloud.pressure[i] - exact(sim.cloud.position[i][1]))
        .sum::<f64>()
        / n as f64;
    let scale = exact(0.0);
    let worst = (0..n)
        .map(|i| (sim.cloud.pressure[i] - level - exact(sim.cloud.position[i][1])).abs() / scale)
        .fold(0.0, f64::max);
    // The interface: how far the points next to it moved across it (along y).
    // (Particle shifting may rearrange points along it and elsewhere.)
    let moved = sim
        .cloud
        .position
        .iter()
        .zip(&start)
        .filter(|(_, b)| (b[1] - interface).abs() < 0.1)
        .map(|(a, b)| (a[1] - b[1]).abs())
        .fold(0.0, f64::max);
    let phase_crossed =
        (0..n).any(|i| (sim.cloud.position[i][1] < interface) != (start[i][1] < interface));
    let reference_speed = (g * height).sqrt();
    println!(
        "steps {} t = {:.3} s: pressure error {worst:.3e} of ρgH, max speed {:.3e}·√(gH), interface points moved {moved:.3e} m across it, PPE iterations {}",
        sim.steps,
        sim.time,
        max_speed / reference_speed,
        sim.last_step.ppe_iterations
    );
    assert!(
        worst < 0.01,
        "pressure deviates {worst} of the hydrostatic scale"
    );
    assert!(
        max_speed < 1e-6 * reference_speed,
        "spurious speed {max_speed}"
    );
    assert!(moved < 1e-6 * height, "interface points moved {moved} m");
    assert!(!phase_crossed, "a point crossed the interface");
}
