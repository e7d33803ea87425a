//! Taylor–Green vortex in a periodic box: the kinetic energy decays as
//! exp(−4νk²t), and the error falls with δr.
//!
//! The 2 % target at δr = 1/64 holds for the explicit viscous scheme (the
//! default), whose limit sets Δt here (205 steps). `auto` takes the implicit
//! scheme at the Courant step instead (132 steps) and is checked for
//! convergence: its error at 1/64 is 2.40 % against the explicit 1.76 %, the
//! cost of the longer step (docs/method.md, "Prediction and viscosity").

mod common;

use std::f64::consts::PI;

/// Largest relative deviation of the kinetic energy from exp(−4νk²t) over [0, end].
fn energy_error(spacing: f64, end: f64, laplacian: &str, scheme: &str) -> (f64, usize, u64) {
    let (nu, speed) = (0.01, 1.0);
    let scene = common::scene(&format!(
        r#"
name = "taylor_green"
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = [true, true]
[fluid1]
density = 1.0
viscosity = {nu}
[fluid2]
density = 1.0
viscosity = {nu}
[[regions]]
fluid = 1
rectangle = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}
[numerics]
particle_spacing = {spacing}
ppe_tolerance = 1e-8
laplacian = "{laplacian}"
viscosity = "{scheme}"
"#
    ));
    let mut sim = scene.build();
    let k = 2.0 * PI;
    for i in 0..sim.cloud.len() {
        let x = sim.cloud.position[i];
        sim.cloud.velocity[i] = mpldd::core::math::Vector::new(
            speed * (k * x[0]).sin() * (k * x[1]).cos(),
            -speed * (k * x[0]).cos() * (k * x[1]).sin(),
        );
        sim.cloud.pressure[i] =
            0.25 * speed * speed * ((2.0 * k * x[0]).cos() + (2.0 * k * x[1]).cos());
    }
    let energy = |sim: &mpldd::simulation::Simulation| {
        sim.cloud
            .velocity
            .iter()
            .map(|u| 0.5 * u.norm_squared())
            .sum::<f64>()
    };
    let e0 = energy(&sim);
    let mut worst: f64 = 0.0;
    sim.advance_to(end, |s| {
        let exact = e0 * (-4.0 * nu * k * k * s.time).exp();
        worst = worst.max((energy(s) / exact - 1.0).abs());
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    (worst, sim.cloud.len(), sim.steps)
}

#[test]
fn kinetic_energy_decays_at_the_viscous_rate() {
    let end = 0.5;
    for (scheme, laplacian) in [
        ("explicit", "ldd"),
        ("explicit", "corrected"),
        ("auto", "ldd"),
    ] {
        let (coarse, n1, s1) = energy_error(1.0 / 32.0, end, laplacian, scheme);
        let (fine, n2, s2) = energy_error(1.0 / 64.0, end, laplacian, scheme);
        println!(
        "Taylor–Green, Re = 100, {scheme} viscosity, {laplacian} Laplacian, to t = {end} s: δr = 1/32 ({n1} points, {s1} steps) error {coarse:.3e}; δr = 1/64 ({n2} points, {s2} steps) error {fine:.3e}; order {:.2}",
        (coarse / fine).log2()
    );
        if scheme == "explicit" {
            assert!(fine < 0.02, "kinetic energy off by {fine}");
        }
        assert!(fine < coarse, "no convergence: {coarse} → {fine}");
    }
}
