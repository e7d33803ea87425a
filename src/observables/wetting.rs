//! A droplet on the floor of the box: the apparent contact angles at the two
//! ends of its wetted length, measured from the interface contour (not from
//! the contact angle model's own angle).
//!
//! The droplet is the largest region of the contour that wets the floor
//! ([`Contour::regions`]; satellites are regions of their own). At each end
//! of its wetted part of the floor (its wall segments on the box's lower
//! side), a circle is fitted to its contour's vertices on that end's side of
//! its centroid, the circle's centre on the centroid's vertical; the angle is
//! the one between the floor, pointing into the droplet, and the circle's
//! tangent where it meets the floor, measured through the droplet. A circular
//! cap shows its own angle.
//!
//! That circle is kept where it meets the floor within 1.5 `skip` of the
//! contour's contact point. Where it does not (a puddle, flat on top, or a
//! film), a circle with its centre free goes through the droplet's end alone,
//! on the same condition; failing that, the angle is the chord's from the
//! contact point to where the contour rises. Every end shows a number
//! (docs/method.md, "Measured contact angles").
//!
//! A droplet that leans (on a tilted wall) has its centroid moved downhill of
//! the middle of its wetted floor: the downhill half is steeper, the uphill
//! half flatter, which circles centred on the middle's vertical would hide.
//! The contour bends within its kernel radius of the floor (its indicator
//! sees no points beyond the wall), so vertices closer to the floor than
//! `skip` are left out of the fit, and the circle is extrapolated to the
//! floor. Local fits (a parabola or circle near the contact point) scatter:
//! the contour's ripple of a spacing's length decides a short fit.
//!
//! The circles are geometry2d::circle's: centred on the vertical
//! ([`circle_over`]), and with the centre free ([`kasa_circle`]).

use crate::core::math::{Real, Vector};
use crate::geometry2d::circle::{circle_over, kasa_circle};
use crate::geometry2d::contour::Contour;
use std::f64::consts::FRAC_PI_2;

/// Contour vertices closer to the wall than this, in δr, are left out of the
/// contact angle's fit (the contour bends within its kernel radius of a wall).
pub const CONTACT_ANGLE_SKIP: Real = 2.0;

/// The droplet's contact with the floor, from the circles fitted at its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorContact {
    /// Apparent contact angles (left, right), radians (π where the end's
    /// circle passes above the floor).
    pub angles: (Real, Real),
    /// Where the fitted circles meet the floor (left, right), m: below the
    /// centre of a circle that passes above it; the contour's contact point
    /// where no circle meets the floor near it.
    pub feet: (Real, Real),
    /// The droplet's extent along the floor's normal, m: the contour's highest
    /// point over the floor, or over the fitted circles' lowest point where
    /// both pass above the floor (θ = 180°: the droplet touches it at most at
    /// a point, and the contour's wetted piece is a film it bridges).
    pub height: Real,
}

impl FloorContact {
    /// The wetted length between the feet, m.
    pub fn wetted_length(&self) -> Real {
        self.feet.1 - self.feet.0
    }
}

/// The droplet's contact with the floor y = `floor`, or None where it does
/// not wet the floor. The droplet is the contour's largest region
/// ([`Contour::regions`]): satellites that a film sheds into a corner, or
/// single points, neither move its circles nor count to its wetted length,
/// nor stand for it while it is off the floor. The fitted circles' centres
/// lie on the vertical through its centroid.
pub fn floor_contact(contour: &Contour, floor: Real, skip: Real) -> Option<FloorContact> {
    let tolerance = 1e-9 * (1.0 + floor.abs());
    let on_floor = |s: &&[Vector; 2]| s.iter().all(|x| (x[1] - floor).abs() <= tolerance);
    let droplet = contour
        .regions()
        .into_iter()
        .max_by(|a, b| a.area.total_cmp(&b.area))?;
    let axis = droplet.centroid[0];
    let (left, right) = droplet
        .wall_segments
        .iter()
        .filter(on_floor)
        .flat_map(|s| s.iter())
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x[0]), hi.max(x[0]))
        });
    if right <= left {
        return None;
    }
    // A cap's centred circles meet the floor close to the contour's contact
    // points; on a puddle, whose top is flat, they miss them by far (lattice
    // shapes, tests below).
    let reach = 1.5 * skip;
    // Where a circle meets the floor on the side of `contact`: (angle, foot,
    // its lowest point over the floor where it passes above it, else 0), if
    // it meets it within `reach` of the contact point.
    // (`whole`: the circle is the droplet's half, which may touch the floor
    // at a point.)
    let meets_floor = |(centre, radius): (Vector, Real),
                       contact: Real,
                       into_droplet: Real,
                       whole: bool|
     -> Option<(Real, Real, Real)> {
        let h = floor - centre[1];
        let half_chord2 = radius * radius - h * h;
        if half_chord2 < 0.0 {
            // The droplet's circle passes above the floor, within the band
            // the fit left out: it touches at most at a point, below its
            // centre (θ = 180°). The contour's wetted piece is then the film
            // it bridges: the circle must come within `reach` of the floor at
            // its end. (An end's circle that passes above the floor is a bulge
            // over a foot too thin to fit.)
            if !whole {
                return None;
            }
            let gap = centre[1] - radius - floor;
            let dx = contact - centre[0];
            let over_contact = centre[1] - (radius * radius - dx * dx).sqrt() - floor;
            return (centre[1] > floor && gap <= skip && over_contact <= reach).then_some((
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
        (theta.is_finite() && (x - contact).abs() <= reach).then_some((theta, x, 0.0))
    };
    // The droplet's contour vertices (each segment's two ends, in order).
    let all: Vec<Vector> = droplet
        .segments
        .iter()
        .flat_map(|s| s.iter().copied())
        .collect();
    let angle = |contact: Real, into_droplet: Real| -> (Real, Real, Real) {
        let mut points: Vec<Vector> = all
            .iter()
            .copied()
            .filter(|x| x[1] - floor >= skip && (x[0] - axis) * into_droplet <= 0.0)
            .collect();
        points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        points.dedup();
        if let Some(cap) = circle_over(&points, axis)
            .and_then(|circle| meets_floor(circle, contact, into_droplet, true))
        {
            return cap;
        }
        // Not a cap: a circle through the droplet's end alone, from the
        // contact inwards to where the contour first reaches 0.9 of its top
        // on this side (with what overhangs the contact), its centre free.
        // Where that circle does not meet the floor near the contact either,
        // or the droplet is a film that rises less than `skip` above the band
        // the fits leave out, the angle is the chord's from the contact point
        // to that vertex, and the foot the contour's own.
        let rising = |points: &[Vector]| -> Option<Vector> {
            let top = points
                .iter()
                .map(|x| x[1])
                .fold(Real::NEG_INFINITY, Real::max);
            points
                .iter()
                .filter(|x| x[1] - floor >= 0.9 * (top - floor) && x[1] > floor)
                .min_by(|a, b| {
                    ((a[0] - contact) * into_droplet).total_cmp(&((b[0] - contact) * into_droplet))
                })
                .copied()
        };
        let film = points.iter().all(|x| x[1] - floor < 2.0 * skip);
        if let Some(rise) = rising(&points) {
            let end: Vec<Vector> = points
                .iter()
                .copied()
                .filter(|x| (x[0] - rise[0]) * into_droplet <= 0.0)
                .collect();
            if let Some(circle) = (!film)
                .then(|| kasa_circle(&end))
                .flatten()
                .and_then(|circle| meets_floor(circle, contact, into_droplet, false))
            {
                return circle;
            }
        }
        // The chord, to the rising vertex above the band, or (a film within
        // it) of all this side's vertices, or (none on this side) of the
        // droplet's.
        let side: Vec<Vector> = all
            .iter()
            .copied()
            .filter(|x| (x[0] - axis) * into_droplet <= 0.0)
            .collect();
        // (A region with an area has a vertex above the floor.)
        let theta = rising(&points)
            .or_else(|| rising(&side))
            .or_else(|| rising(&all))
            .map_or(FRAC_PI_2, |rise| {
                (rise[1] - floor).atan2((rise[0] - contact) * into_droplet)
            });
        (theta, contact, 0.0)
    };
    let (l, r) = (angle(left, 1.0), angle(right, -1.0));
    // The contour's top over the floor, or over the lower of the two circles'
    // lowest points where both pass above it.
    let lowest = if l.2 > 0.0 && r.2 > 0.0 {
        l.2.min(r.2)
    } else {
        0.0
    };
    let height = all.iter().map(|x| x[1]).fold(Real::NAN, Real::max) - floor - lowest;
    Some(FloorContact {
        angles: (l.0, r.0),
        feet: (l.1, r.1),
        height,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
    /// `end` in `pieces`, with the floor wetted within `half` of x = 0.5,
    /// the arc's ends joined to the wetted piece's (one region).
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
        let (left, right) = (
            Vector::from([0.5 - half, 0.0]),
            Vector::from([0.5 + half, 0.0]),
        );
        let mut segments = vec![[right, at(0)]];
        segments.extend((0..pieces).map(|k| [at(k), at(k + 1)]));
        segments.push([at(pieces), left]);
        Contour {
            segments,
            wall_segments: vec![[left, right]],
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
            let (left, right) = floor_contact(&contour, 0.0, 0.002)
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
        // non-wetting droplet's contour bridges that gap), from its lowest
        // point round.
        let contour =
            |gap: Real| polar_contour(-FRAC_PI_2, 3.0 * FRAC_PI_2, 400, |_| 0.1, 0.1 + gap, 0.01);
        // Within the band the fit leaves out (0.002): touching.
        let c = floor_contact(&contour(0.001), 0.0, 0.002).expect("a contact");
        assert_eq!(c.angles, (std::f64::consts::PI, std::f64::consts::PI));
        assert!(c.wetted_length().abs() < 1e-9, "{}", c.wetted_length());
        // Its height is its own diameter, not its top over the floor (0.201).
        assert!((c.height - 0.2).abs() < 1e-5, "{}", c.height);
        // A cap that wets: its top over the floor.
        let c = floor_contact(&cap(0.1, 0.05, 400), 0.0, 0.002).expect("a contact");
        assert!((c.height - 0.15).abs() < 1e-6, "{}", c.height);
        // Well above it the circle says nothing about the wetted piece: the
        // angles are the contour's chords from its ends, the feet its own.
        let c = floor_contact(&contour(0.02), 0.0, 0.002).expect("a contact");
        for angle in [c.angles.0, c.angles.1] {
            assert!(
                angle > FRAC_PI_2 && angle < 0.9 * std::f64::consts::PI,
                "{:?}",
                c.angles
            );
        }
        assert!(
            (c.wetted_length() - 0.02).abs() < 1e-12,
            "{}",
            c.wetted_length()
        );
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
                let c = floor_contact(&contour, 0.0, 0.008).expect("a contact");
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
        let c = floor_contact(&contour, 0.0, 0.002).expect("a contact");
        let (left, right) = (c.angles.0.to_degrees(), c.angles.1.to_degrees());
        assert!(right - left > 3.0, "{left:.2}° / {right:.2}°");
        assert!(left > 84.3 && right < 95.7, "{left:.2}° / {right:.2}°");
    }

    #[test]
    fn no_angle_without_a_wetted_floor() {
        let mut contour = cap(0.1, 0.05, 100);
        contour.wall_segments.clear();
        assert!(floor_contact(&contour, 0.0, 0.0).is_none());
    }

    /// The contour of the cap of angle θ and radius R whose base is centred
    /// on the floor at x = `axis`, on the lattice of [`lattice_shape`].
    fn lattice_cap(theta: Real, radius: Real, spacing: Real, axis: Real) -> Contour {
        let centre = Vector::from([axis, -radius * theta.cos()]);
        lattice_shape(spacing, |x| (x - centre).norm() <= radius)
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
            let c = floor_contact(&contour, 0.0, CONTACT_ANGLE_SKIP * spacing)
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
            let (left, right) = floor_contact(&contour, 0.0, CONTACT_ANGLE_SKIP * spacing)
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

    /// Points on a lattice of spacing δr in [0, 0.4] × [0, 0.12], fluid 2
    /// where `inside`; their contour, as the observables measure it.
    fn lattice_shape(spacing: Real, inside: impl Fn(Vector) -> bool) -> Contour {
        let (nx, ny) = ((0.4 / spacing) as usize, (0.12 / spacing) as usize);
        let mut positions = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                positions.push(Vector::from([
                    (i as Real + 0.5) * spacing,
                    (j as Real + 0.5) * spacing,
                ]));
            }
        }
        let inside: Vec<bool> = positions.iter().map(|&x| inside(x)).collect();
        let domain = crate::core::domain::Domain::new(Vector::zeros(), Vector::from([0.4, 0.12]));
        crate::geometry2d::contour::phase_contour(
            &positions,
            &inside,
            &domain,
            spacing,
            crate::geometry2d::contour::CONTOUR_RADIUS * spacing,
        )
    }

    /// A puddle of height h on [a, b]: flat on top, its ends circular arcs
    /// meeting the floor at θ (radius ρ = h / (1 − cos θ)).
    fn puddle(a: Real, b: Real, h: Real, theta: Real) -> impl Fn(Vector) -> bool {
        let rho = h / (1.0 - theta.cos());
        let reach = rho * theta.sin();
        move |x: Vector| {
            if x[1] > h || x[0] < a || x[0] > b {
                return false;
            }
            let left = Vector::from([a + reach, h - rho]);
            let right = Vector::from([b - reach, h - rho]);
            if x[0] < a + reach {
                (x - left).norm() <= rho
            } else if x[0] > b - reach {
                (x - right).norm() <= rho
            } else {
                true
            }
        }
    }

    #[test]
    fn a_puddle_shows_the_angle_of_its_ends_and_its_wetted_length() {
        // Puddles 0.36 m long, flat on top, their ends circular arcs meeting
        // the floor at θ, on the lattice. Their centred circles missed the
        // contact points by 12–40 δr and read 4–13° and wetted lengths of
        // 0.42–0.62 m; the circles through their ends read within 8° and 2.2 %
        // (measured: 29.7–37.6° for 30°, 56.0–57.4° for 60°, 80.6–95.3° for
        // 90°, wetted 0.352–0.360 m).
        for spacing in [0.004, 0.003, 0.002] {
            for (height, degrees) in [(0.012, 60.0_f64), (0.015, 90.0), (0.02, 30.0)] {
                if height < 4.0 * spacing {
                    continue;
                }
                let contour =
                    lattice_shape(spacing, puddle(0.02, 0.38, height, degrees.to_radians()));
                let c =
                    floor_contact(&contour, 0.0, CONTACT_ANGLE_SKIP * spacing).expect("a contact");
                let (left, right) = (c.angles.0.to_degrees(), c.angles.1.to_degrees());
                println!("δr {spacing}, {degrees}° puddle {height} m high: {left:.1}° / {right:.1}°, wetted {:.4} m", c.wetted_length());
                for measured in [left, right] {
                    assert!(
                        (measured - degrees).abs() < 10.0,
                        "{measured:.1}° for {degrees}° (δr {spacing})"
                    );
                }
                assert!(
                    (c.wetted_length() / 0.36 - 1.0).abs() < 0.025,
                    "{} (δr {spacing}, {degrees}°)",
                    c.wetted_length()
                );
            }
        }
    }

    #[test]
    fn a_film_too_thin_to_fit_shows_the_chord_of_its_ends() {
        // A 30° puddle 2.5 spacings high: nothing of it lies above the band
        // the fits leave out but a spacing's strip of its top. It shows the
        // chord from each contact point to where its contour rises (measured
        // 18.7°), and the contour's own wetted length; never NaN.
        let spacing = 0.004;
        let contour = lattice_shape(spacing, puddle(0.02, 0.38, 0.01, 30.0_f64.to_radians()));
        let c = floor_contact(&contour, 0.0, CONTACT_ANGLE_SKIP * spacing).expect("a contact");
        for angle in [c.angles.0, c.angles.1] {
            assert!(
                angle.to_degrees() > 5.0 && angle.to_degrees() < 45.0,
                "{:?}",
                c.angles
            );
        }
        assert!((c.wetted_length() - contour.wetted_length).abs() < 1e-12);
        assert!(c.height.is_finite());
    }

    #[test]
    fn a_satellite_in_the_corner_is_not_the_droplet() {
        // A 30° cap and a wedge of fluid 2 in the box's left corner (what a
        // film that broke up left there). The wedge is a region of its own:
        // the cap's measures are those of the cap alone (before, the left
        // circle was fitted through both and read 166°).
        let spacing = 0.003;
        let theta = 30.0_f64.to_radians();
        let radius = sessile_cap_radius(theta);
        let centre = Vector::from([0.22, -radius * theta.cos()]);
        let in_cap = move |x: Vector| (x - centre).norm() <= radius;
        let alone =
            floor_contact(&lattice_shape(spacing, in_cap), 0.0, 2.0 * spacing).expect("a contact");
        let with = floor_contact(
            &lattice_shape(spacing, move |x: Vector| in_cap(x) || x[0] + x[1] < 0.03),
            0.0,
            2.0 * spacing,
        )
        .expect("a contact");
        assert_eq!(alone, with);
        assert!(
            (alone.angles.0.to_degrees() - 30.0).abs() < 1.5,
            "{:?}",
            alone.angles
        );
        // A droplet off the floor, and the wedge on it: nothing wets the floor
        // (the wedge measured in its stead had shown a contact).
        let above = Vector::from([0.22, 0.08]);
        let off = lattice_shape(spacing, move |x: Vector| {
            (x - above).norm() <= 0.03 || x[0] + x[1] < 0.03
        });
        assert!(floor_contact(&off, 0.0, 2.0 * spacing).is_none());
    }
}
