//! Poiseuille flow between no-slip walls, periodic in x, driven by a body
//! acceleration: one fluid against the parabola, and two layers of viscosity
//! ratio 10 against the analytic two-layer profile.

mod common;

use mpldd::scene::Scene;

/// Channel [0, 0.25] × [0, 1], periodic in x, walls at y = 0 and y = 1.
fn channel(mu_lower: f64, mu_upper: f64, spacing: f64, viscosity: &str) -> Scene {
    common::scene(&format!(
        r#"
name = "poiseuille"
body_acceleration = [1.0, 0.0]
[domain]
min = [0.0, 0.0]
max = [0.25, 1.0]
periodic = [true, false]
[[walls]]
points = [[0.0, 0.0], [0.25, 0.0]]
[[walls]]
points = [[0.0, 1.0], [0.25, 1.0]]
[fluid1]
density = 1.0
viscosity = {mu_upper}
[fluid2]
density = 1.0
viscosity = {mu_lower}
[[regions]]
fluid = 1
rectangle = {{ min = [0.0, 0.0], max = [0.25, 1.0] }}
[[regions]]
fluid = 2
rectangle = {{ min = [0.0, 0.0], max = [0.25, 0.5] }}
[numerics]
particle_spacing = {spacing}
ppe_tolerance = 1e-8
viscosity = "{viscosity}"
"#
    ))
}

/// Steady velocity u(y) for body acceleration a, density ρ, viscosity μ₁ below
/// y_i and μ₂ above, no slip at y = 0 and y = H.
fn two_layer_profile(y: f64, a: f64, rho: f64, mu1: f64, mu2: f64, yi: f64, h: f64) -> f64 {
    let k = 1.0 / mu1 - 1.0 / mu2;
    let c = (rho * a * h * h / (2.0 * mu2) + rho * a * yi * yi * k / 2.0) / (yi * k + h / mu2);
    let f = |y: f64| -rho * a * y * y / 2.0 + c * y;
    if y <= yi {
        f(y) / mu1
    } else {
        f(y) / mu2 - f(h) / mu2
    }
}

/// Largest deviation from the profile over the largest speed, at t = `until`.
fn profile_error(mu_lower: f64, mu_upper: f64, until: f64, spacing: f64, viscosity: &str) -> f64 {
    let scene = channel(mu_lower, mu_upper, spacing, viscosity);
    let mut sim = scene.build();
    sim.advance_to(until, |_| true)
        .unwrap_or_else(|e| panic!("{e}"));
    let exact = |y: f64| two_layer_profile(y, 1.0, 1.0, mu_lower, mu_upper, 0.5, 1.0);
    let peak = (0..=100)
        .map(|k| exact(k as f64 / 100.0))
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (x, u) in sim.cloud.position.iter().zip(&sim.cloud.velocity) {
        worst = worst.max((u[0] - exact(x[1])).abs()).max(u[1].abs());
    }
    println!(
        "δr {spacing}, {viscosity} viscosity, μ {mu_lower} below, {mu_upper} above: t = {:.2} s after {} steps, peak {peak:.4e} m/s, error {:.3e} of the peak",
        sim.time,
        sim.steps,
        worst / peak
    );
    worst / peak
}

#[test]
fn single_fluid_reaches_the_parabola() {
    // Viscous time H²/ν = 1 s; by t = 1.2 s the transient is below e^{-π²·1.2} ≈ 7e-6.
    let explicit = profile_error(1.0, 1.0, 1.2, 0.05, "explicit");
    let coarse = profile_error(1.0, 1.0, 1.2, 0.05, "implicit");
    let fine = profile_error(1.0, 1.0, 1.2, 0.025, "implicit");
    println!("observed order {:.2}", (coarse / fine).log2());
    assert!(
        explicit < 0.015,
        "explicit viscosity at δr = 0.05: {explicit}"
    );
    assert!(fine < 0.01 && fine < 0.5 * coarse, "{coarse} → {fine}");
}

#[test]
fn two_layers_of_viscosity_ratio_ten() {
    // The slower viscous time is H²/ν_min = 10 s, but the layered transient is
    // dominated by the lower, less viscous layer; run to 6 s.
    let error = profile_error(0.1, 1.0, 6.0, 0.025, "implicit");
    assert!(error < 0.01, "{error}");
}
