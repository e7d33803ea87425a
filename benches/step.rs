//! Cost of one full two-phase step (neighbours, operators, interface,
//! prediction, pressure solve to 1e-6, correction, shifting) on the Hysing
//! rising-bubble geometry without surface tension, at about 10⁴ and 10⁵ points.

use criterion::{criterion_group, criterion_main, Criterion};
use mpldd::scene::Scene;

/// The Hysing case 1 box and fluids at spacing δr (no surface tension).
pub fn bubble_scene(spacing: f64) -> Scene {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/benches/bubble_without_surface_tension.toml"
    );
    let mut scene = Scene::from_file(std::path::Path::new(path)).expect("benchmark scene");
    scene
        .set("numerics.particle_spacing", &spacing.to_string())
        .expect("spacing");
    scene
}
fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("two_phase_step");
    group.sample_size(10);
    for (label, spacing) in [("1e4_points", 1.0 / 70.0), ("1e5_points", 1.0 / 224.0)] {
        let mut sim = bubble_scene(spacing).build();
        // A few steps first, so the pressure warm start is as in a run.
        for _ in 0..5 {
            sim.step(f64::INFINITY).expect("warm-up step");
        }
        group.bench_function(label, |b| b.iter(|| sim.step(f64::INFINITY).expect("step")));
    }
    group.finish();
}

/// What surface tension costs per step: the Hysing case 1 scene with the
/// effect on and off (same points, same fluids), and a one-fluid box with the
/// effect on but no interface, which must cost what it costs with it off.
fn surface_tension(c: &mut Criterion) {
    let mut group = c.benchmark_group("surface_tension_step");
    group.sample_size(10);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/rising_bubble.toml");
    for (label, on, one_fluid) in [
        ("bubble_on", true, false),
        ("bubble_off", false, false),
        ("no_interface_on", true, true),
        ("no_interface_off", false, true),
    ] {
        let mut scene = Scene::from_file(std::path::Path::new(path)).expect("scene");
        scene
            .set("numerics.particle_spacing", "0.01")
            .expect("spacing");
        scene
            .set("effects.surface_tension", if on { "true" } else { "false" })
            .expect("switch");
        if one_fluid {
            scene.regions.truncate(1);
        }
        let mut sim = scene.try_build().expect("build");
        // Warm up with the benchmark's Δt: with the effect off the natural Δt
        // of the box at rest is 12× longer, and its first steps then leave a
        // different pressure field to start the measured solves from.
        for _ in 0..5 {
            sim.step(0.002).expect("warm-up step");
        }
        group.bench_function(label, |b| b.iter(|| sim.step(0.002).expect("step")));
    }
    group.finish();
}

criterion_group!(benches, step, surface_tension);
criterion_main!(benches);
