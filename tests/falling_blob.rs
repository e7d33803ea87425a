//! A blob of heavier fluid falls through a lighter one without surface
//! tension, hits the floor and spreads: each phase keeps its area (from the
//! contour of its phase indicator) within 1 %, nothing becomes NaN, no point
//! leaves the box.

mod common;

use mpldd::observables::Observables;
use mpldd::simulation::SolverError;

#[test]
fn falling_blob_keeps_its_area() {
    let mut scene = common::case("falling_blob");
    // 7.5 δr across the blob's radius: at 0.025 (6 δr) the contour that
    // measures the area is itself off by about 1 % once the blob has spread
    // into a puddle 4 δr high (docs/method.md, "Volume of each fluid").
    scene.set("numerics.particle_spacing", "0.02").unwrap();
    let mut sim = scene.build();
    let start = Observables::measure(&sim);
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut lowest = start.centroid[1];
    let mut t = 0.0;
    while t < 2.5 - 1e-9 {
        t += 0.1;
        sim.advance_to(t, |_| true)
            .unwrap_or_else(|e| panic!("{e}"));
        let o = Observables::measure(&sim);
        worst.0 = worst.0.max((o.area / start.area - 1.0).abs());
        worst.1 = worst
            .1
            .max((o.continuous_area / start.continuous_area - 1.0).abs());
        lowest = lowest.min(o.centroid[1]);
        assert!(
            sim.cloud
                .position
                .iter()
                .all(|x| sim.domain.contains(x, 0.0)),
            "a point left the box at t = {t}"
        );
    }
    let end = Observables::measure(&sim);
    println!(
        "{} points, {} steps to t = {:.2} s: centroid {:.3} → {:.3} m, width {:.3} → {:.3} m, area change fluid 2 {:.2e}, fluid 1 {:.2e}",
        sim.cloud.len(),
        sim.steps,
        sim.time,
        start.centroid[1],
        end.centroid[1],
        start.width,
        end.width,
        worst.0,
        worst.1
    );
    // It fell and spread, so the test is not of a fluid at rest.
    assert!(
        lowest < start.centroid[1] - 0.3,
        "centroid only fell to {lowest}"
    );
    assert!(
        end.width > 1.3 * start.width,
        "width {} from {}",
        end.width,
        start.width
    );
    assert!(worst.0 < 0.01 && worst.1 < 0.01, "area changes {worst:?}");
}

/// A point of one fluid alone inside the other (nothing of its own fluid
/// within its support radius) stops the run at once, naming the point and its fluid.
#[test]
fn a_point_alone_in_the_other_fluid_stops_the_run() {
    let mut scene = common::case("falling_blob");
    scene.set("numerics.particle_spacing", "0.05").unwrap();
    let mut sim = scene.build();
    let corner = (0..sim.cloud.len())
        .min_by(|&a, &b| {
            let d = |i: usize| sim.cloud.position[i].norm();
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    assert_eq!(sim.cloud.phase[corner], mpldd::core::points::CONTINUOUS);
    sim.cloud.phase[corner] = mpldd::core::points::DISPERSED;
    sim.cloud.density[corner] = scene.fluid2.density;
    let e = sim
        .step(f64::INFINITY)
        .expect_err("a lone point of fluid 2 ran on");
    assert!(
        matches!(e, SolverError::StrayPoint { point, fluid: 2, .. } if point == corner),
        "{e}"
    );
    assert!(e.is_instability(), "{e}");
    assert!(e.to_string().contains("of fluid 2"), "{e}");
}

/// The heavy blob of cases.md's hard cases (ρ 800 in 1, μ₂ 0.11 Pa·s, no
/// surface tension) splashes at its impact: it either completes with each
/// fluid's area within 1 % and no point alone in the other fluid, or is
/// stopped as unresolved, never run on with heavy points scattered through
/// the light fluid.
#[test]
fn the_heavy_blob_completes_its_impact_or_is_stopped_as_unresolved() {
    let mut scene = common::case("falling_blob");
    scene
        .set_all([
            ("numerics.particle_spacing", "0.04"),
            ("fluid2.density", "800"),
            ("fluid2.viscosity", "0.11"),
        ])
        .unwrap();
    let mut sim = scene.build();
    let start = Observables::measure(&sim);
    match sim.advance_to(2.5, |_| true) {
        Ok(()) => {
            let end = Observables::measure(&sim);
            assert!(
                (end.area / start.area - 1.0).abs() < 0.01,
                "area {} from {}",
                end.area,
                start.area
            );
        }
        Err(e) => {
            println!("stopped: {e}");
            assert!(matches!(e, SolverError::StrayPoint { .. }), "{e}");
            assert!(
                sim.time > 0.5,
                "stopped before the impact, at t = {}",
                sim.time
            );
        }
    }
}
