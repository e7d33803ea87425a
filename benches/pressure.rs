//! Cost of the pressure solve alone, on the systems of the Hysing case 1
//! scene with surface tension at about 2·10⁴ and 2·10⁵ points: the
//! multigrid setup, a solve that reuses a hierarchy, and a solve that
//! builds its own, each from the warm start of a run.

use criterion::{criterion_group, criterion_main, Criterion};
use mpldd::numerics::linear_solver::BiCgStab;
use mpldd::numerics::multigrid::Hierarchy;
use mpldd::scene::Scene;
use std::sync::Arc;

fn pressure(c: &mut Criterion) {
    let mut group = c.benchmark_group("pressure_solve");
    group.sample_size(10);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/rising_bubble.toml");
    for (label, spacing) in [("2e4_points", "0.01"), ("2e5_points", "0.00316")] {
        let mut scene = Scene::from_file(std::path::Path::new(path)).expect("scene");
        scene
            .set("numerics.particle_spacing", spacing)
            .expect("spacing");
        let mut sim = scene.try_build().expect("build");
        for _ in 0..5 {
            sim.step(f64::INFINITY).expect("warm-up step");
        }
        let guess = sim.cloud.pressure.clone();
        sim.step(f64::INFINITY).expect("step");
        let (a, b) = sim.pressure_system();
        let (a, b) = (a.clone(), b.to_vec());
        let scale = 1.0;
        let hierarchy = Arc::new(Hierarchy::build(&a));
        group.bench_function(format!("{label}/setup"), |bench| {
            bench.iter(|| Hierarchy::build(&a))
        });
        let mut solver = BiCgStab::default();
        group.bench_function(format!("{label}/solve_reusing"), |bench| {
            bench.iter(|| {
                let mut x = guess.clone();
                assert!(solver.preconditioner.multigrid.reuse(&a, &hierarchy));
                let report = solver.solve_prepared(&a, &b, &mut x, 1e-6, scale, 1000);
                assert!(report.converged);
                report.iterations
            })
        });
        group.bench_function(format!("{label}/solve_with_setup"), |bench| {
            bench.iter(|| {
                let mut x = guess.clone();
                let report = solver.solve(&a, &b, &mut x, 1e-6, scale, 1000);
                assert!(report.converged);
                report.iterations
            })
        });
    }
    group.finish();
}

criterion_group!(benches, pressure);
criterion_main!(benches);
