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

criterion_group!(benches, step);
criterion_main!(benches);
