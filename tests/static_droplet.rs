//! Case 5 at coarse resolution: a circular droplet at rest (R = 0.25 m,
//! σ = 1 N/m, 12 points per radius, conforming seeding). The Laplace pressure σ/R
//! within 1 % and spurious currents below 10⁻³ of the capillary speed,
//! not growing (cases.md, case 5; method.md, "Surface tension").

mod common;

use mpldd::observables::Observables;

/// The droplet at `density_ratio`, with fluid 2's viscosity scaled alike (equal
/// kinematic viscosities, so the droplet's Laplace number σρR/μ² is the same).
fn run(density_ratio: f64, steps: usize) -> (Vec<f64>, Vec<f64>, f64, f64) {
    let mut scene = common::case("static_droplet");
    scene
        .set("fluid2.density", &density_ratio.to_string())
        .unwrap();
    scene
        .set("fluid2.viscosity", &(0.1 * density_ratio).to_string())
        .unwrap();
    let mut sim = scene.try_build().unwrap();
    let mut jumps = Vec::new();
    let mut speeds = Vec::new();
    for _ in 0..steps {
        sim.step(f64::INFINITY).unwrap();
        let o = sim.install(|s| Observables::measure_with(s, true));
        jumps.push(o.pressure_jump);
        speeds.push(o.max_speed);
    }
    // The droplet's area is what its points carry, N₂·δr² (the contour's
    // area is smoothed low by about 0.7 % here: geometry2d::contour).
    let spacing = sim.numerics.particle_spacing;
    let area = sim.cloud.count(mpldd::core::points::DISPERSED) as f64 * spacing * spacing;
    let radius = (area / std::f64::consts::PI).sqrt();
    (jumps, speeds, radius, sim.time)
}

#[test]
fn laplace_pressure_and_spurious_currents_at_density_ratio_1() {
    let (jumps, speeds, radius, time) = run(1.0, 300);
    let sigma = 1.0;
    let expected = sigma / radius;
    let late = &jumps[200..];
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    let error = (mean - expected) / expected;
    // Capillary velocity scale √(σ/(ρR)).
    let scale = (sigma / (1.0 * radius)).sqrt();
    let early_max = speeds[100..200].iter().cloned().fold(0.0, f64::max) / scale;
    let late_max = speeds[200..].iter().cloned().fold(0.0, f64::max) / scale;
    println!(
        "static droplet, ratio 1, {} steps to t = {time:.3} s: Δp = {mean:.4} Pa vs σ/R = {expected:.4} ({:+.2} %), \
         spurious max|u|/√(σ/ρR) = {early_max:.2e} (steps 100-200), {late_max:.2e} (200-300)",
        speeds.len(),
        100.0 * error
    );
    // cases.md's targets: within 1 %, below 1e-3 and not growing.
    assert!(
        error.abs() < 0.01,
        "Laplace pressure off by {:.2} %",
        100.0 * error
    );
    assert!(late_max < 1e-3, "spurious currents {late_max:.2e}");
    assert!(
        late_max <= 1.2 * early_max,
        "spurious currents grow: {early_max:.2e} -> {late_max:.2e}"
    );
}

#[test]
fn laplace_pressure_at_density_ratio_1000() {
    let (jumps, speeds, radius, time) = run(1000.0, 300);
    let expected = 1.0 / radius;
    let late = &jumps[200..];
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    let error = (mean - expected) / expected;
    let early_max = speeds[100..200].iter().cloned().fold(0.0, f64::max);
    let late_max = speeds[200..].iter().cloned().fold(0.0, f64::max);
    // In units of the light fluid's capillary speed √(σ/(ρ₁R)) and the droplet's √(σ/(ρ₂R)).
    let light = (1.0 / radius).sqrt();
    let heavy = (1.0 / (1000.0 * radius)).sqrt();
    println!(
        "static droplet, ratio 1000, {} steps to t = {time:.3} s: Δp = {mean:.4} Pa vs σ/R = {expected:.4} ({:+.2} %), \
         max|u| = {late_max:.3e} m/s (steps 200-300; {early_max:.3e} in 100-200) = {:.2e} of √(σ/ρ₁R), {:.2e} of √(σ/ρ₂R)",
        speeds.len(),
        100.0 * error,
        late_max / light,
        late_max / heavy
    );
    assert!(
        error.abs() < 0.01,
        "Laplace pressure off by {:.2} %",
        100.0 * error
    );
    assert!(
        late_max / heavy < 1e-3,
        "spurious currents {late_max:.2e} m/s"
    );
    assert!(
        late_max <= 1.2 * early_max,
        "spurious currents grow: {early_max:.2e} -> {late_max:.2e}"
    );
}
