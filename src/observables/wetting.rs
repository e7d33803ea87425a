//! A droplet on the floor of the box: the apparent contact angles at the two
//! ends of its wetted length, measured from the interface contour (not from
//! the contact angle model's own angle).
//!
//! At each end of the wetted part of the floor (the contour's wall segments on
//! the box's lower side), a circle is fitted to the contour's vertices on that
//! end's side of the droplet's centroid, its centre on the centroid's
//! vertical; the angle is the one between the floor, pointing into the
//! droplet, and the circle's tangent where it meets the floor, measured
//! through the droplet. A circular cap shows its own angle. A droplet that
//! leans (on a tilted wall) has its centroid moved downhill of the middle of
//! its wetted floor: the downhill half is steeper, the uphill half flatter
//! (their circles' centres on the middle's vertical hid that: a droplet pinned
//! under a tilt read 89.4 / 89.0° where a local fit of its contour within half
//! its height of the floor reads 77.7 / 95.2°, on the centroid's vertical
//! 86.7 / 92.0°: the lean shows, about a third of it). The
//! contour bends within its kernel radius of the floor (its indicator sees no
//! points beyond the wall), so vertices closer to the floor than `skip` are
//! left out of the fit, and the circle is extrapolated to the floor. Local
//! fits (a parabola or circle within 10–20 δr of the contact point) scattered
//! by 5–15° on lattice caps at 30–40 points per radius: the contour's ripple
//! of a spacing's length decides a short fit.

use super::contour::Contour;
use crate::math::{Real, Vector};

/// The droplet's contact with the floor, from the circles fitted at its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorContact {
    /// Apparent contact angles (left, right), radians (NaN at an end whose
    /// contour does not determine a circle; π where its circle passes above
    /// the floor).
    pub angles: (Real, Real),
    /// Where the fitted circles meet the floor (left, right), m (NaN likewise;
    /// below the centre of a circle that passes above it).
    pub feet: (Real, Real),
    /// The droplet's extent along the floor's normal, m: the contour's highest
    /// point over the floor, or over the fitted circles' lowest point where
    /// both pass above the floor (θ = 180°: the droplet touches it at most at
    /// a point, and the contour's wetted piece is a film it bridges).
    pub height: Real,
}

impl FloorContact {
    /// The wetted length between the fitted feet, m (NaN where an end has none).
    pub fn wetted_length(&self) -> Real {
        self.feet.1 - self.feet.0
    }
}

/// The droplet's contact with the floor y = `floor`, or None where the
/// contour does not wet the floor; `axis` is the x of the droplet's centroid
/// (the fitted circles' centres lie on its vertical).
pub fn floor_contact(
    contour: &Contour,
    floor: Real,
    skip: Real,
    axis: Real,
) -> Option<FloorContact> {
    let tolerance = 1e-9 * (1.0 + floor.abs());
    let (left, right) = contour
        .wall_segments
        .iter()
        .filter(|s| s.iter().all(|x| (x[1] - floor).abs() <= tolerance))
        .flat_map(|s| s.iter())
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x[0]), hi.max(x[0]))
        });
    if right <= left {
        return None;
    }
    // (angle, foot, the circle's lowest point over the floor where it passes
    // above it, else 0)
    let angle = |contact: Real, into_droplet: Real| -> Option<(Real, Real, Real)> {
        let mut points: Vec<Vector> = contour
            .segments
            .iter()
            .flat_map(|s| s.iter().copied())
            .filter(|x| x[1] - floor >= skip && (x[0] - axis) * into_droplet <= 0.0)
            .collect();
        points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        points.dedup();
        let (centre, radius) = fit_circle_over(&points, axis)?;
        // Where the circle meets the floor, on the side of this contact point.
        let h = floor - centre[1];
        let half_chord2 = radius * radius - h * h;
        if half_chord2 < 0.0 {
            // The circle passes above the floor, within the band the fit left
            // out: it touches at most at a point, below its centre (θ = 180°).
            let gap = centre[1] - radius - floor;
            return (centre[1] > floor && gap <= skip).then_some((
                std::f64::consts::PI,
                centre[0],
                gap,
            ));
        }
        let half_chord = half_chord2.sqrt();
        let feet = [centre[0] - half_chord, centre[0] + half_chord];
        let x = if (feet[0] - contact).abs() <= (feet[1] - contact).abs() {
            feet[0]
        } else {
            feet[1]
        };
        let radial = (Vector::from([x, floor]) - centre) / radius;
        // The tangent at the foot that leaves the floor.
        let mut tangent = Vector::from([-radial[1], radial[0]]);
        if tangent[1] < 0.0 {
            tangent = -tangent;
        }
        let theta = tangent[1].atan2(tangent[0] * into_droplet);
        theta.is_finite().then_some((theta, x, 0.0))
    };
    let nan = (Real::NAN, Real::NAN, Real::NAN);
    let (l, r) = (
        angle(left, 1.0).unwrap_or(nan),
        angle(right, -1.0).unwrap_or(nan),
    );
    // The contour's top over the floor, or over the lower of the two circles'
    // lowest points where both pass above it (NaN gaps, an end without a
    // circle, count as touching).
    let lowest = if l.2 > 0.0 && r.2 > 0.0 {
        l.2.min(r.2)
    } else {
        0.0
    };
    let height = contour
        .segments
        .iter()
        .flat_map(|s| s.iter())
        .map(|x| x[1])
        .fold(Real::NAN, Real::max)
        - floor
        - lowest;
    Some(FloorContact {
        angles: (l.0, r.0),
        feet: (l.1, r.1),
        height,
    })
}

/// The least-squares circle through `points` whose centre lies on the
/// vertical x = `axis` ((x − axis)² + y² = 2 y y_c + R² − y_c², linear in y_c
/// and R² − y_c²): centre and radius, or None for fewer than two points or
/// points all at one height.
fn fit_circle_over(points: &[Vector], axis: Real) -> Option<(Vector, Real)> {
    if points.len() < 2 {
        return None;
    }
    // Heights relative to their mean, for the conditioning.
    let mean = points.iter().map(|p| p[1]).sum::<Real>() / points.len() as Real;
    let (mut syy, mut sy, mut n, mut sby, mut sb) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in points {
        let (x, y) = (p[0] - axis, p[1] - mean);
        let b = x * x + y * y;
        syy += 4.0 * y * y;
        sy += 2.0 * y;
        n += 1.0;
        sby += 2.0 * y * b;
        sb += b;
    }
    let det = syy * n - sy * sy;
    if det.abs() <= 1e-300 || !det.is_finite() {
        return None;
    }
    let yc = (sby * n - sy * sb) / det;
    let c = (syy * sb - sy * sby) / det;
    let r2 = c + yc * yc;
    (r2 > 0.0 && r2.is_finite()).then(|| (Vector::from([axis, mean + yc]), r2.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// A contour that is the arc of a circle of radius `r` centred at
    /// (0.5, yc) above the floor y = 0, with the floor between its feet wetted.
    fn cap(r: Real, yc: Real, pieces: usize) -> Contour {
        let half = (r * r - yc * yc).sqrt();
        // From the right foot counter-clockwise over the top to the left foot.
        let start = (-yc).atan2(half);
        let end = std::f64::consts::PI - start;
        polar_contour(start, end, pieces, |_| r, yc, half)
    }

    /// The contour r(a)·(cos a, sin a) + (0.5, yc) for a from `start` to
    /// `end` in `pieces`, with the floor wetted within `half` of x = 0.5.
    fn polar_contour(
        start: Real,
        end: Real,
        pieces: usize,
        r: impl Fn(Real) -> Real,
        yc: Real,
        half: Real,
    ) -> Contour {
        let at = |k: usize| {
            let a = start + (end - start) * k as Real / pieces as Real;
            Vector::from([0.5 + r(a) * a.cos(), yc + r(a) * a.sin()])
        };
        Contour {
            segments: (0..pieces).map(|k| [at(k), at(k + 1)]).collect(),
            wall_segments: vec![[
                Vector::from([0.5 - half, 0.0]),
                Vector::from([0.5 + half, 0.0]),
            ]],
            ..Contour::default()
        }
    }

    #[test]
    fn a_circular_cap_shows_its_angle_at_both_ends() {
        for degrees in [30.0_f64, 60.0, 90.0, 120.0, 150.0, 170.0] {
            let theta = degrees.to_radians();
            let r = 0.1;
            // The cap of angle θ: its centre lies −R cos θ above the floor.
            let contour = cap(r, -r * theta.cos(), 400);
            let (left, right) = floor_contact(&contour, 0.0, 0.002, 0.5)
                .map(|c| c.angles)
                .unwrap_or_else(|| panic!("no angles at {degrees}°"));
            for (side, measured) in [("left", left), ("right", right)] {
                assert!(
                    (measured.to_degrees() - degrees).abs() < 0.5,
                    "{side} angle {:.3}° for {degrees}°",
                    measured.to_degrees()
                );
            }
        }
    }

    #[test]
    fn a_circle_just_above_the_floor_shows_180_degrees_and_no_wetted_length() {
        // The contour of a circle of radius 0.1 whose lowest point is `gap`
        // above the floor, with a piece of wetted floor under it (a
        // non-wetting droplet's contour bridges that gap).
        let contour =
            |gap: Real| polar_contour(0.0, std::f64::consts::TAU, 400, |_| 0.1, 0.1 + gap, 0.01);
        // Within the band the fit leaves out (0.002): touching.
        let c = floor_contact(&contour(0.001), 0.0, 0.002, 0.5).expect("a contact");
        assert_eq!(c.angles, (std::f64::consts::PI, std::f64::consts::PI));
        assert!(c.wetted_length().abs() < 1e-9, "{}", c.wetted_length());
        // Its height is its own diameter, not its top over the floor (0.201).
        assert!((c.height - 0.2).abs() < 1e-5, "{}", c.height);
        // A cap that wets: its top over the floor.
        let c = floor_contact(&cap(0.1, 0.05, 400), 0.0, 0.002, 0.5).expect("a contact");
        assert!((c.height - 0.15).abs() < 1e-6, "{}", c.height);
        // Well above it the circle says nothing about the wetted piece.
        let c = floor_contact(&contour(0.02), 0.0, 0.002, 0.5).expect("a contact");
        assert!(c.angles.0.is_nan() && c.angles.1.is_nan(), "{:?}", c.angles);
    }

    #[test]
    fn a_rippled_cap_shows_its_angle() {
        // A 60° cap of radius 0.08 whose contour ripples by ±0.0008 (a fifth
        // of a spacing at δr 0.004, as a relaxed droplet's does). A circle
        // fitted freely over each half moved its centre sideways with the
        // ripple: 54.7–63.4° here (and 57° on a droplet at rest whose points
        // lie on a 60° cap); centred over the wetted base it stays within 1.2°.
        let (r, theta) = (0.08, 60.0_f64.to_radians());
        for waves in [8.0, 12.0, 16.0] {
            for phase in [0.0, 1.0, 2.0] {
                let contour = polar_contour(
                    FRAC_PI_2 - theta,
                    FRAC_PI_2 + theta,
                    400,
                    |a| r + 0.0008 * (waves * a + phase).sin(),
                    -r * theta.cos(),
                    r * theta.sin(),
                );
                let c = floor_contact(&contour, 0.0, 0.008, 0.5).expect("a contact");
                for angle in [c.angles.0, c.angles.1] {
                    assert!(
                        (angle.to_degrees() - 60.0).abs() < 1.2,
                        "{:.2}° ({waves} waves, phase {phase})",
                        angle.to_degrees()
                    );
                }
            }
        }
    }

    #[test]
    fn a_leaning_cap_is_steeper_downhill() {
        // A 90° cap of radius 0.1 sheared by x' = x + s·y (s = 0.1, leaning
        // towards +x over the same base): its tangents at the feet turn to
        // 84.3° (left) and 95.7° (right). Centred on the centroid's vertical
        // (moved s·4R/3π) the circles show the lean, about half of it
        // (measured 87.2 / 92.7°).
        let (r, s) = (0.1, 0.1);
        let mut contour = cap(r, 0.0, 400);
        for segment in &mut contour.segments {
            for x in segment.iter_mut() {
                x[0] += s * x[1];
            }
        }
        let axis = 0.5 + s * 4.0 * r / (3.0 * std::f64::consts::PI);
        let c = floor_contact(&contour, 0.0, 0.002, axis).expect("a contact");
        let (left, right) = (c.angles.0.to_degrees(), c.angles.1.to_degrees());
        assert!(right - left > 3.0, "{left:.2}° / {right:.2}°");
        assert!(left > 84.3 && right < 95.7, "{left:.2}° / {right:.2}°");
    }

    #[test]
    fn no_angle_without_a_wetted_floor() {
        let mut contour = cap(0.1, 0.05, 100);
        contour.wall_segments.clear();
        assert!(floor_contact(&contour, 0.0, 0.0, 0.5).is_none());
    }

    /// Points on a lattice of spacing δr in [0, 0.4] × [0, 0.12], fluid 2
    /// inside the cap of angle θ and radius R whose base is centred on the
    /// floor at x = `axis`; its contour, as the observables measure it.
    fn lattice_cap(theta: Real, radius: Real, spacing: Real, axis: Real) -> Contour {
        let centre = Vector::from([axis, -radius * theta.cos()]);
        let (nx, ny) = ((0.4 / spacing) as usize, (0.12 / spacing) as usize);
        let mut positions = Vec::new();
        let mut inside = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                let x = Vector::from([(i as Real + 0.5) * spacing, (j as Real + 0.5) * spacing]);
                positions.push(x);
                inside.push((x - centre).norm() <= radius);
            }
        }
        let domain = crate::domain::Domain::new(Vector::zeros(), Vector::from([0.4, 0.12]));
        super::super::contour::phase_contour(
            &positions,
            &inside,
            &domain,
            spacing,
            super::super::CONTOUR_RADIUS * spacing,
        )
    }

    /// Radius R of the circular cap of angle θ and the sessile case's area
    /// (0.06² m²): A = R²(θ − sinθ cosθ).
    fn sessile_cap_radius(theta: Real) -> Real {
        (0.0036 / (theta - theta.sin() * theta.cos())).sqrt()
    }

    /// What the measurement reads on exact caps of the sessile case's area at
    /// the sweep's spacings, the cap's centre moved over the lattice by 0, ¼
    /// and ½ spacing: (the largest |wetted length error| in %, the largest
    /// |angle error| in degrees) for each angle.
    fn lattice_scatter(spacing: Real, degrees: Real) -> (Real, Real) {
        let theta = degrees.to_radians();
        let radius = sessile_cap_radius(theta);
        let chord = 2.0 * radius * theta.sin();
        let (mut length, mut angle) = (0.0_f64, 0.0_f64);
        for offset in [0.0, 0.25, 0.5] {
            let axis = 0.2 + offset * spacing;
            let contour = lattice_cap(theta, radius, spacing, axis);
            let c = floor_contact(
                &contour,
                0.0,
                super::super::CONTACT_ANGLE_SKIP * spacing,
                axis,
            )
            .unwrap_or_else(|| panic!("no contact at {degrees}°"));
            length = length.max(100.0 * (c.wetted_length() / chord - 1.0).abs());
            for a in [c.angles.0, c.angles.1] {
                angle = angle.max((a.to_degrees() - degrees).abs());
            }
        }
        (length, angle)
    }

    #[test]
    fn at_the_sweeps_spacings_the_measurement_scatters_over_the_lattice_most_at_150_degrees() {
        // Measured: at δr 0.004 the wetted length within 3.1 % (angles 1.7°)
        // from 30 to 90°, 4.9 % (2.3°) at 120°, 8.5 % (3.5°) at 150°, whose
        // chord is 8.6 spacings; at δr 0.003 within 1.7 % (1.8°) throughout.
        // A droplet's wetted length at δr 0.004 is as exact as that.
        for (spacing, bounds) in [
            (
                0.004,
                [(3.5, 2.0), (3.5, 2.0), (3.5, 2.0), (5.5, 2.8), (9.5, 4.0)],
            ),
            (0.003, [(2.0, 2.5); 5]),
        ] {
            for (degrees, (length_bound, angle_bound)) in
                [30.0, 60.0, 90.0, 120.0, 150.0].into_iter().zip(bounds)
            {
                let (length, angle) = lattice_scatter(spacing, degrees);
                println!("δr {spacing}, {degrees}°: wetted length within {length:.2} %, angles within {angle:.2}°");
                assert!(
                    length < length_bound && angle < angle_bound,
                    "δr {spacing}, {degrees}°: {length:.2} %, {angle:.2}°"
                );
            }
        }
    }

    #[test]
    fn caps_of_points_show_their_angle_within_a_few_degrees() {
        // A cap of the sessile case's area (0.06² m²) at δr = 0.002, on the
        // lattice (measured: within 0.51° from 30° to 150°; 1.9° with the
        // circles' centres free).
        let spacing = 0.002;
        for degrees in [30.0_f64, 60.0, 90.0, 120.0, 150.0] {
            let theta = degrees.to_radians();
            let radius = sessile_cap_radius(theta);
            let contour = lattice_cap(theta, radius, spacing, 0.2);
            let (left, right) = floor_contact(
                &contour,
                0.0,
                super::super::CONTACT_ANGLE_SKIP * spacing,
                0.2,
            )
            .map(|c| c.angles)
            .unwrap_or_else(|| panic!("no angles at {degrees}°"));
            println!(
                "cap of {degrees}° (R = {radius:.4} m): measured {:.2}° / {:.2}°",
                left.to_degrees(),
                right.to_degrees()
            );
            for measured in [left, right] {
                assert!(
                    (measured.to_degrees() - degrees).abs() < 1.0,
                    "{:.2}° for a cap of {degrees}°",
                    measured.to_degrees()
                );
            }
        }
    }
}
