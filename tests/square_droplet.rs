//! The square ethanol droplet (cases.md, case 1) at a coarse resolution
//! (δr = 0.0025, 17 points per radius): surface tension pulls the square
//! round and beyond, into the mode-4 oscillation of the 2D Lamb period
//! T₄ = 1.2988 s. Its mode-4 amplitude ε₄ (the contour's fourth moment,
//! `fluid2.mode4`) starts at −0.157 (the square) and is largest half a
//! period in (the square turned diamond), smallest again after a whole one.

mod common;

use mpldd::observables::Observables;

/// 2D Lamb period of mode 4 for the case's droplet (cases.md).
const T4: f64 = 1.2988;

/// The time of the largest (`largest`) or smallest sample of `series` within
/// `range`, refined by a parabola through it and its neighbours, and that
/// sample's value.
fn extremum(series: &[(f64, f64)], range: std::ops::Range<f64>, largest: bool) -> (f64, f64) {
    let k = (1..series.len() - 1)
        .filter(|&k| range.contains(&series[k].0))
        .max_by(|&a, &b| {
            let order = series[a].1.total_cmp(&series[b].1);
            if largest {
                order
            } else {
                order.reverse()
            }
        })
        .expect("samples in the range");
    let ((t0, y0), (t1, y1), (_, y2)) = (series[k - 1], series[k], series[k + 1]);
    let h = t1 - t0;
    (t1 + 0.5 * h * (y0 - y2) / (y0 - 2.0 * y1 + y2), y1)
}

#[test]
fn square_droplet_oscillates_with_the_lamb_period() {
    let mut scene = common::case("square_droplet");
    scene.set("numerics.particle_spacing", "0.0025").unwrap();
    let mut sim = scene.build();
    let start = Observables::measure(&sim);
    let (mut series, mut worst_area) = (vec![(0.0, start.mode4)], 0.0f64);
    let mut t = 0.0;
    while t < 1.7 - 1e-9 {
        t += 0.01;
        sim.advance_to(t, |_| true)
            .unwrap_or_else(|e| panic!("t = {t}: {e}"));
        let o = Observables::measure(&sim);
        worst_area = worst_area.max((o.area / start.area - 1.0).abs());
        series.push((sim.time, o.mode4));
    }
    let diamond = extremum(&series, 0.3..1.1, true);
    let square = extremum(&series, diamond.0..1.7, false);
    println!(
        "{} points, {} steps: ε₄ {:.4} at the start, {:.4} at t = {:.3} s (T₄/2 = {:.3}), {:.4} at {:.3} s (T₄ = {T4}), area within {:.2} %",
        sim.cloud.len(),
        sim.steps,
        start.mode4,
        diamond.1,
        diamond.0,
        T4 / 2.0,
        square.1,
        square.0,
        100.0 * worst_area
    );
    // The square, then the diamond: the mode swung through the circle.
    assert!(
        start.mode4 < -0.15 && diamond.1 > 0.12,
        "ε₄ {:.4} then {:.4}",
        start.mode4,
        diamond.1
    );
    // Tolerances of this resolution: at δr = 0.0025 the diamond comes 11 %
    // late and the square again 14 % (the small mode below: 11 %; it
    // converges, docs/validation.md); a curvature off by 2× moves them by 40 %.
    let (half, whole) = (2.0 * diamond.0 / T4 - 1.0, square.0 / T4 - 1.0);
    assert!(
        half > 0.0 && half < 0.15,
        "diamond at t = {:.3} s, T₄/2 = {:.3} s",
        diamond.0,
        T4 / 2.0
    );
    assert!(
        whole > 0.0 && whole < 0.18,
        "square again at t = {:.3} s, T₄ = {T4} s",
        square.0
    );
    assert!(
        worst_area < 0.015,
        "area changed by {:.2} %",
        100.0 * worst_area
    );
}

/// The droplet of the square's area as a circle with a small mode 4,
/// r = R(1 + ε cos 4φ), ε = 0.05: the linear Lamb oscillation without the
/// square's corners. Its width along x starts at its largest and is smallest
/// half a period later. Measured: the half period 25 % long at δr = 0.00375
/// and 12 % at 0.0025 (docs/method.md, "Where it stands"): the test holds
/// that it converges, not that it has arrived.
#[test]
fn a_small_mode_4_converges_towards_the_lamb_period() {
    let amplitude: f64 = 0.05;
    let radius = 0.075 / std::f64::consts::PI.sqrt();
    // Lamb's period for the equal-area radius R (1 + ε²/2)^½.
    let equal_area = radius * (1.0 + 0.5 * amplitude * amplitude).sqrt();
    let period =
        2.0 * std::f64::consts::PI / (60.0 * 0.02361 / (798.88 * equal_area.powi(3))).sqrt();
    let mut errors = Vec::new();
    for spacing in [0.00375, 0.0025] {
        let mut scene = common::case("square_droplet");
        let droplet = &mut scene.regions[1];
        droplet.rectangle = None;
        droplet.circle = Some(mpldd::scene::Circle {
            center: [0.1, 0.1],
            radius,
            mode: Some([4.0, amplitude]),
        });
        scene
            .set("numerics.particle_spacing", &spacing.to_string())
            .unwrap();
        let mut sim = scene.build();
        let mut series = vec![(0.0, Observables::measure(&sim).width)];
        let mut t = 0.0;
        while t < 1.0 - 1e-9 {
            t += 0.01;
            sim.advance_to(t, |_| true)
                .unwrap_or_else(|e| panic!("δr = {spacing}, t = {t}: {e}"));
            series.push((sim.time, Observables::measure(&sim).width));
        }
        // The first minimum.
        let (t_min, narrowest) = extremum(&series, 0.0..1.0, false);
        let error = 2.0 * t_min / period - 1.0;
        println!(
            "mode 4, ε = {amplitude}, δr = {spacing}: narrowest {narrowest:.5} m at t = {t_min:.3} s (T₄/2 = {:.3} s, {:+.1} %), 2R(1 − ε) = {:.5} m",
            period / 2.0,
            100.0 * error,
            2.0 * radius * (1.0 - amplitude)
        );
        // It swung through the circle to the opposite shape, and no further.
        assert!(
            (narrowest - 2.0 * radius * (1.0 - amplitude)).abs() < 0.25 * spacing,
            "δr = {spacing}: narrowest {narrowest:.5} m"
        );
        errors.push(error);
    }
    assert!(
        errors[1] > 0.0 && errors[1] < 0.15 && errors[1] < 0.7 * errors[0],
        "half-period errors {errors:?} (δr 0.00375, 0.0025)"
    );
}
