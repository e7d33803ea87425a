//! The square ethanol droplet (cases.md, case 1) at a coarse resolution
//! (δr = 0.0025, 17 points per radius): surface tension pulls the square
//! round and beyond, into the mode-4 oscillation of the 2D Lamb period
//! T₄ = 1.2988 s. Its width (x-extent) is largest half a period in (the
//! square turned diamond) and smallest after a whole one.

mod common;

use mpldd::observables::Observables;

/// 2D Lamb period of mode 4 for the case's droplet (cases.md).
const T4: f64 = 1.2988;

#[test]
fn square_droplet_oscillates_with_the_lamb_period() {
    let mut scene = common::case("square_droplet");
    scene.set("numerics.particle_spacing", "0.0025").unwrap();
    let mut sim = scene.build();
    let start = Observables::measure(&sim);
    let (mut series, mut worst_area) = (Vec::new(), 0.0f64);
    let mut t = 0.0;
    while t < 1.6 - 1e-9 {
        t += 0.01;
        sim.advance_to(t, |_| true)
            .unwrap_or_else(|e| panic!("t = {t}: {e}"));
        let o = Observables::measure(&sim);
        worst_area = worst_area.max((o.area / start.area - 1.0).abs());
        series.push((sim.time, o.width));
    }
    let widest = series
        .iter()
        .copied()
        .fold((0.0, 0.0), |best, s| if s.1 > best.1 { s } else { best });
    let narrowest =
        series
            .iter()
            .copied()
            .filter(|s| s.0 > widest.0)
            .fold(
                (0.0, f64::INFINITY),
                |best, s| if s.1 < best.1 { s } else { best },
            );
    println!(
        "{} points, {} steps: widest {:.4} m at t = {:.2} s (T₄/2 = {:.3}), narrowest {:.4} m at {:.2} s (T₄ = {T4}), area within {:.2} %",
        sim.cloud.len(),
        sim.steps,
        widest.1,
        widest.0,
        T4 / 2.0,
        narrowest.1,
        narrowest.0,
        100.0 * worst_area
    );
    // Tolerances of this resolution (at δr = 0.0025 the first maximum comes
    // 3 % late and the minimum 4 %); a curvature off by 2× moves them by 40 %.
    assert!(
        (widest.0 / (T4 / 2.0) - 1.0).abs() < 0.06,
        "first widest at t = {:.2} s, T₄/2 = {:.3} s",
        widest.0,
        T4 / 2.0
    );
    assert!(
        (narrowest.0 / T4 - 1.0).abs() < 0.07,
        "first narrowest again at t = {:.2} s, T₄ = {T4} s",
        narrowest.0
    );
    // The square turned diamond: its width grows towards the diagonal.
    assert!(widest.1 > 1.25 * start.width, "widest {:.4} m", widest.1);
    assert!(
        worst_area < 0.015,
        "area changed by {:.2} %",
        100.0 * worst_area
    );
}
