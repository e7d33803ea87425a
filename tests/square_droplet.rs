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
    // Tolerances of this resolution: at δr = 0.0025 the diamond comes 9 %
    // late and the square again 13 % (the small mode below: 11 % by its width; it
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

/// R of the circle of the square droplet's area, m.
fn square_radius() -> f64 {
    0.075 / std::f64::consts::PI.sqrt()
}

/// The square droplet's scene with the droplet a circle of the square's area
/// carrying the mode r = R(1 + ε cos 4φ) (ε = `amplitude`), at spacing
/// `spacing` and with the curvature option `curvature`.
fn mode_droplet(spacing: f64, amplitude: f64, curvature: &str) -> mpldd::scene::Scene {
    let mut scene = common::case("square_droplet");
    let droplet = &mut scene.regions[1];
    droplet.rectangle = None;
    droplet.circle = Some(mpldd::scene::Circle {
        center: [0.1, 0.1],
        radius: square_radius(),
        mode: Some([4.0, amplitude]),
    });
    scene
        .set("numerics.particle_spacing", &spacing.to_string())
        .unwrap();
    scene.set("surface_tension.curvature", curvature).unwrap();
    scene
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
    let radius = square_radius();
    // Lamb's period for the equal-area radius R (1 + ε²/2)^½.
    let equal_area = radius * (1.0 + 0.5 * amplitude * amplitude).sqrt();
    let period =
        2.0 * std::f64::consts::PI / (60.0 * 0.02361 / (798.88 * equal_area.powi(3))).sqrt();
    let mut errors = Vec::new();
    for spacing in [0.00375, 0.0025] {
        let mut sim = mode_droplet(spacing, amplitude, "circle").build();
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

/// The curvature the fit reads on the small mode r = R(1 + ε cos 4φ) at
/// t = 0, against the exact κ(φ) of that curve at each point's angle: the
/// slope of the regression of κR on the exact κR (1 for an unbiased fit)
/// and the scatter about it.
fn mode_curvature(spacing: f64, curvature: &str) -> (f64, f64) {
    let (amplitude, radius) = (0.05, square_radius());
    let mut sim = mode_droplet(spacing, amplitude, curvature).build();
    sim.step(1e-6).unwrap();
    let exact = |phi: f64| {
        let c = (4.0 * phi).cos();
        let r = radius * (1.0 + amplitude * c);
        let r1 = -4.0 * radius * amplitude * (4.0 * phi).sin();
        let r2 = -16.0 * radius * amplitude * c;
        (r * r + 2.0 * r1 * r1 - r * r2) / (r * r + r1 * r1).powf(1.5)
    };
    let samples: Vec<(f64, f64)> = sim
        .curvature()
        .iter()
        .zip(&sim.cloud.position)
        .filter(|(k, _)| **k != 0.0)
        .map(|(k, x)| (exact((x[1] - 0.1).atan2(x[0] - 0.1)) * radius, k * radius))
        .collect();
    let n = samples.len() as f64;
    let (mx, my) = (
        samples.iter().map(|s| s.0).sum::<f64>() / n,
        samples.iter().map(|s| s.1).sum::<f64>() / n,
    );
    let sxy: f64 = samples.iter().map(|s| (s.0 - mx) * (s.1 - my)).sum();
    let sxx: f64 = samples.iter().map(|s| (s.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    let scatter = (samples
        .iter()
        .map(|s| (s.1 - my - slope * (s.0 - mx)).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    (slope, scatter)
}

/// The height function reads the small mode's curvature without the
/// circle's smoothing: measured slopes 0.910 / 0.981 (circle) and 0.983 /
/// 1.000 (height) at R/δr = 17 / 34, the scatter 0.043 / 0.022 and 0.042 /
/// 0.021 of 1/R.
#[test]
fn the_height_function_reads_a_short_wave_without_the_circles_bias() {
    let mut slopes = Vec::new();
    for spacing in [0.0025, 0.00125] {
        let (circle, circle_scatter) = mode_curvature(spacing, "circle");
        let (height, height_scatter) = mode_curvature(spacing, "height");
        println!(
            "δr {spacing}: slope circle {circle:.4} (scatter {circle_scatter:.4}), height {height:.4} (scatter {height_scatter:.4})"
        );
        assert!(height_scatter < 1.1 * circle_scatter, "δr {spacing}");
        slopes.push((circle, height));
    }
    // The circle is biased low on the wave, and less so on a finer spacing.
    assert!(slopes[0].0 < 0.93 && slopes[1].0 > slopes[0].0);
    // The height function is within 2 % at 17 points per radius, 0.5 % at 34.
    assert!((slopes[0].1 - 1.0).abs() < 0.02, "{slopes:?}");
    assert!((slopes[1].1 - 1.0).abs() < 0.005, "{slopes:?}");
    // The paper's Eq. 10 (measured: slope 0.81, scatter 0.20 of 1/R at
    // R = 17 δr) is there to be compared: it reads the wave with the right
    // sign and size, noisily.
    let (divergence, scatter) = mode_curvature(0.0025, "divergence");
    println!("δr 0.0025: slope divergence {divergence:.4} (scatter {scatter:.4})");
    assert!(divergence > 0.6 && divergence < 1.2 && scatter.is_finite());
}

/// The first step from rest of the small mode r = R(1 + ε cos 4φ), ε = 0.01,
/// at R = 17 δr: the dense fluid's acceleration projected on that of
/// potential flow, −∇p/ρ₂ with p = σε(n² − 1)/R (r/R)⁴ cos 4φ times
/// ρ₂/(ρ₁ + ρ₂), over all its points and over those with a neighbour of the
/// other fluid. One over its square root is how much slower than Lamb's
/// the mode would swing if nothing else acted.
fn mode_acceleration(curvature: &str) -> (f64, f64) {
    let (amplitude, radius, spacing) = (0.01, square_radius(), 0.0025);
    let mut sim = mode_droplet(spacing, amplitude, curvature).build();
    let dt = sim.step(1e-5).unwrap().dt;
    let [fluid1, fluid2] = sim.physics.fluids;
    let sigma = sim.physics.surface_tension.unwrap().sigma;
    let scale = fluid2.density / (fluid1.density + fluid2.density) * sigma * amplitude * 15.0
        / radius
        * 4.0
        / radius.powi(4)
        / fluid2.density;
    let (mut all, mut all_norm, mut row, mut row_norm) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..sim.cloud.len() {
        if sim.cloud.phase[i] != mpldd::core::points::DISPERSED {
            continue;
        }
        let x = sim.cloud.position[i] - mpldd::core::math::Vector::new(0.1, 0.1);
        let (r, phi) = (x.norm(), x[1].atan2(x[0]));
        let (radial, around) = (x / r, mpldd::core::math::Vector::new(-x[1], x[0]) / r);
        // −∇[r⁴ cos 4φ] = −4r³ (cos 4φ e_r − sin 4φ e_φ).
        let exact = -scale * r.powi(3) * ((4.0 * phi).cos() * radial - (4.0 * phi).sin() * around);
        let a = sim.cloud.velocity[i] / dt;
        all += a.dot(&exact);
        all_norm += exact.norm_squared();
        if sim.curvature()[i] != 0.0 {
            row += a.dot(&exact);
            row_norm += exact.norm_squared();
        }
    }
    (all / all_norm, row / row_norm)
}

/// Measured: 0.883 (the points next to the interface 0.871) with the circle
/// and 0.955 (0.942) with the height function; with the pairs across read
/// at their midpoint's jump and only their normal part stretched, as
/// before, 0.857 (0.832) and 0.926 (0.899).
#[test]
fn the_small_modes_first_acceleration_is_near_potential_flow() {
    for (curvature, least) in [("circle", 0.87), ("height", 0.94)] {
        let (all, row) = mode_acceleration(curvature);
        println!(
            "{curvature}: acceleration {all:.4} of potential flow, next to the interface {row:.4}"
        );
        assert!(all > least && all < 1.02, "{curvature}: {all:.4}");
        assert!(row > least - 0.02 && row < 1.02, "{curvature}: {row:.4}");
    }
}
