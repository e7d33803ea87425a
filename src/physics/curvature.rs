//! The interface around one point as a circle, shared by the curvature of
//! surface tension and the angle at the triple line: a weighted algebraic
//! fit through the interface reference points near the point, which may
//! see the interface continued beyond a wall through a [`Mirror`]. The
//! curvature of surface tension refines it by a height function in the
//! circle's tangent frame ([`curvature`]).

use crate::core::kernel;
use crate::core::math::{Real, Vector, DIM};
use crate::geometry2d::circle;
use crate::physics::frame::Geometry;
use crate::physics::settings::CurvatureFit;

/// The circle (or line) fitted through the interface around interface point
/// i: a weighted algebraic circle fit (Pratt 1987) through the interface
/// reference points of the interface points within 2 r_s (neighbours and
/// their neighbours) on i's side of a thin film (normals within 90° of i's):
/// A|q|² + B·q + D = 0 with |B|² − 4AD = 1. Independent of the frame: a sharp
/// tip, where the normal fitted through the points can be off by 90°, still
/// gets its curvature (a parabola in that frame gave κ of the wrong sign
/// there, and the oscillating square droplet shed points from its tips).
/// None where the points do not determine it.
pub(crate) fn fit_circle(step: &Geometry, i: usize, mirrors: &[Mirror]) -> Option<InterfaceCircle> {
    let fit = Samples::around(step, i, mirrors)?;
    fit.circle()
}

/// κ at interface point i, 1/m, by `method`: the circle of [`fit_circle`],
/// or a quartic height function fitted to the same samples in the circle's
/// tangent frame (the circle where the height function is not defined: a
/// circle smaller than the reach, samples on one side only), and the circle
/// wherever the fit sees the interface continued beyond a wall: the
/// continuation has a kink at the contact point that the circle's average
/// turns into the wall's pull and a quartic would follow.
pub(crate) fn curvature(
    step: &Geometry,
    i: usize,
    mirrors: &[Mirror],
    method: CurvatureFit,
) -> Option<Real> {
    let fit = Samples::around(step, i, mirrors)?;
    let circle = fit.circle()?;
    match method {
        CurvatureFit::Height if mirrors.is_empty() => {
            Some(fit.height_curvature(&circle).unwrap_or(circle.curvature))
        }
        _ => Some(circle.curvature),
    }
}

/// The weighted interface reference points around one interface point, in
/// units of the reach 2 r_s, relative to its own reference point.
struct Samples {
    /// (point, kernel weight) pairs.
    points: Vec<(Vector, Real)>,
    /// The point's reference point relative to the point, m.
    origin: Vector,
    /// The point's interface normal into fluid 2.
    normal: Vector,
    /// 2 r_s, m.
    reach: Real,
}

impl Samples {
    /// The samples of interface point i; None where it has no normal or
    /// fewer than six samples.
    fn around(step: &Geometry, i: usize, mirrors: &[Mirror]) -> Option<Samples> {
        let (geometry, operators, neighbours) = (step.interface, step.operators, step.neighbours);
        let (n, radius, position) = (step.points.len(), step.radius, step.points.position[i]);
        debug_assert_eq!(DIM, 2, "the curvature fit is written for 2D");
        if !geometry.is_interface_point[i] || geometry.normal[i].norm_squared() == 0.0 {
            return None;
        }
        let normal = geometry.normal[i];
        let reach = 2.0 * radius;
        let usable = |j: usize| {
            j < n && geometry.is_interface_point[j] && geometry.normal[j].dot(&normal) > 0.0
        };
        // Reference points relative to x_i: i's own, its interface neighbours',
        // and theirs (two hops cover 2 r_s), each once.
        let mut points: Vec<(u32, Vector)> = vec![(i as u32, geometry.plane_offset[i])];
        let start_i = neighbours.offsets[i] as usize;
        for (k, &j) in neighbours.of(i).iter().enumerate() {
            let j = j as usize;
            if !usable(j) {
                continue;
            }
            let x_ij = operators.separation[start_i + k];
            points.push((j as u32, x_ij + geometry.plane_offset[j]));
            let start_j = neighbours.offsets[j] as usize;
            for (m, &l) in neighbours.of(j).iter().enumerate() {
                let l = l as usize;
                if usable(l) {
                    points.push((
                        l as u32,
                        x_ij + operators.separation[start_j + m] + geometry.plane_offset[l],
                    ));
                }
            }
        }
        points.sort_unstable_by_key(|p| p.0);
        points.dedup_by_key(|p| p.0);
        // Relative to i's own reference point, in units of the reach.
        let origin = geometry.plane_offset[i];
        // Beyond walls: the points' images through each mirror that fall there.
        let mut images = Vec::new();
        for m in mirrors {
            for &(_, q) in &points {
                // Relative to the contact point.
                let from_contact = q + position - m.point;
                let image = q - 2.0 * from_contact.dot(&m.normal) * m.normal;
                let height = (image + position - m.point).dot(&m.wall_normal);
                // Beyond the wall, or kept on the fluid's side where the
                // continuation turns past its fold limit (Mirror::fold).
                if height < 0.0 || !m.fold {
                    images.push((u32::MAX, image));
                } else if from_contact.dot(&m.wall_normal) > 0.0 {
                    // An image on the fluid's side (where the interface bends
                    // away from its direction at the contact point; the mirror
                    // itself is kept so that that direction's image lies beyond
                    // the wall, contact_angle::mirror_angle): folded back through
                    // the wall, it still bends the continuation the way the angle
                    // pulls.
                    images.push((u32::MAX, image - 2.0 * height * m.wall_normal));
                }
            }
        }
        let samples: Vec<(Vector, Real)> = points
            .iter()
            .chain(images.iter())
            .filter_map(|&(_, q)| {
                let w = kernel::weight(q.norm(), reach);
                (w > 0.0).then(|| ((q - origin) / reach, w))
            })
            .collect();
        if samples.len() < 6 {
            return None;
        }
        Some(Samples {
            points: samples,
            origin,
            normal,
            reach,
        })
    }

    /// Pratt's circle through the samples.
    fn circle(&self) -> Option<InterfaceCircle> {
        let (origin, normal, reach) = (self.origin, self.normal, self.reach);
        let circle::Fit { a, centre, .. } =
            circle::fit(&self.points, circle::Normalisation::Pratt)?;
        let curvature = if a == 0.0 {
            0.0
        } else {
            centre.dot(&normal).signum() * 2.0 * a.abs() / reach
        };
        curvature.is_finite().then_some(InterfaceCircle {
            origin,
            curvature,
            centre: origin + reach * centre,
            normal,
        })
    }

    /// κ, 1/m, of the height function h(s) = Σ_{k≤4} c_k s^k fitted to the
    /// samples (weighted least squares) in the frame of `circle` at the
    /// point: s along its tangent, h along its normal into fluid 2 there;
    /// κ = 2c₂/(1 + c₁²)^{3/2}. A circle fitted over the reach averages κ
    /// over it (it reads a wave of a quarter of a droplet's circumference at
    /// 17 points per radius 9 % low); the quartic terms take up what varies
    /// within the reach. The circle's frame, not the point's normal, keeps
    /// it right at sharp tips. None where the circle is smaller than the
    /// reach (h(s) is not single-valued there), where fewer than two samples
    /// lie beyond a third of the reach on either side, or where the system
    /// is singular.
    fn height_curvature(&self, circle: &InterfaceCircle) -> Option<Real> {
        // κ in units of the reach.
        let kappa = circle.curvature * self.reach;
        if kappa.abs() >= 1.0 {
            return None;
        }
        // The frame: the circle's normal at its point nearest the reference
        // point (the frame's origin), into fluid 2 (towards the centre where
        // κ > 0); for a near-line the point's own normal through the
        // reference point (the centre's distance would cancel there).
        let (normal, foot) = if kappa.abs() < 1e-9 {
            (self.normal, Vector::zeros())
        } else {
            let centre = (circle.centre - circle.origin) / self.reach;
            let length = centre.norm();
            if length == 0.0 {
                return None;
            }
            let towards = centre / length;
            (towards * kappa.signum(), centre - towards / kappa.abs())
        };
        let tangent = Vector::new(-normal[1], normal[0]);
        let mut moments = nalgebra::SMatrix::<Real, 5, 5>::zeros();
        let mut rhs = nalgebra::SVector::<Real, 5>::zeros();
        let (mut before, mut beyond) = (0, 0);
        for &(q, w) in &self.points {
            let d = q - foot;
            let (s, h) = (d.dot(&tangent), d.dot(&normal));
            before += (s < -1.0 / 3.0) as usize;
            beyond += (s > 1.0 / 3.0) as usize;
            let powers =
                nalgebra::SVector::<Real, 5>::from([1.0, s, s * s, s * s * s, s * s * s * s]);
            moments += w * powers * powers.transpose();
            rhs += w * h * powers;
        }
        if before < 2 || beyond < 2 {
            return None;
        }
        let c = moments.cholesky()?.solve(&rhs);
        let curvature = 2.0 * c[2] / (1.0 + c[1] * c[1]).powf(1.5) / self.reach;
        curvature.is_finite().then_some(curvature)
    }
}

/// A line through which the interface near a wall is continued in the
/// curvature fit: the fit's reference points mirrored through it, kept where
/// their images lie beyond the wall (folded back through the wall where they
/// do not, unless the continuation turns past its fold limit). The wall's own line continues the
/// interface at 90° (the symmetric image a free-slip wall is); a line through
/// the contact point along the normal of a prescribed angle continues it at
/// that angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    /// The contact point, on both the mirror line and the wall's, m (absolute).
    pub point: Vector,
    /// Unit normal of the mirror line.
    pub normal: Vector,
    /// The wall's unit normal into the fluid.
    pub wall_normal: Vector,
    /// Whether images on the fluid's side are folded back through the wall.
    pub fold: bool,
}

/// The interface around one point as a circle (a line where κ = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct InterfaceCircle {
    /// The point's interface reference point, relative to the point, m.
    pub origin: Vector,
    /// κ, 1/m, positive where the centre lies in fluid 2.
    pub curvature: Real,
    /// Centre relative to the point, m (meaningless where κ = 0).
    pub centre: Vector,
    /// The point's interface normal into fluid 2.
    pub normal: Vector,
}

impl InterfaceCircle {
    /// Where the circle meets the line through `foot` (relative to the point)
    /// with unit normal `line_normal`, nearest to the point's reference
    /// point, and the circle's unit normal into fluid 2 there; None where it
    /// does not reach the line.
    pub fn meets_line(&self, foot: Vector, line_normal: Vector) -> Option<(Vector, Vector)> {
        if self.curvature == 0.0 {
            // A line through the reference point with the point's normal.
            let t = Vector::new(-self.normal[1], self.normal[0]);
            let along = t.dot(&line_normal);
            if along.abs() < 1e-9 {
                return None;
            }
            let s = (foot - self.origin).dot(&line_normal) / along;
            return Some((self.origin + s * t, self.normal));
        }
        let r = 1.0 / self.curvature.abs();
        let d = (self.centre - foot).dot(&line_normal);
        if d.abs() > r {
            return None;
        }
        let t = Vector::new(-line_normal[1], line_normal[0]);
        let base = self.centre - d * line_normal;
        let half = (r * r - d * d).sqrt();
        let (p, q) = (base + half * t, base - half * t);
        let hit = if (p - self.origin).norm_squared() <= (q - self.origin).norm_squared() {
            p
        } else {
            q
        };
        // Into fluid 2: towards the centre where it lies in fluid 2.
        let normal = self.curvature.signum() * (self.centre - hit) / r;
        Some((hit, normal))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle of radius `r` meeting the floor y = 0 at `degrees` inside
    /// fluid 2 (the circle's inside), seen from a point at `x`.
    fn cap(r: Real, degrees: Real) -> InterfaceCircle {
        let theta = degrees.to_radians();
        let centre = Vector::new(0.0, -r * theta.cos());
        // A point on the arc at its top, with the normal into the circle.
        let top = centre + Vector::new(0.0, r);
        InterfaceCircle {
            origin: Vector::zeros(),
            curvature: 1.0 / r,
            centre: centre - top,
            normal: Vector::new(0.0, -1.0),
        }
    }

    #[test]
    fn a_circle_meets_a_line_at_its_angle() {
        let floor = Vector::new(0.0, 1.0);
        for degrees in [30.0, 60.0, 90.0, 120.0, 150.0] {
            let r = 0.05;
            let c = cap(r, degrees);
            // The floor, relative to the top point of the arc.
            let top_height = r - r * degrees.to_radians().cos();
            let foot = Vector::new(0.0, -top_height);
            let (hit, normal) = c.meets_line(foot, floor).unwrap();
            let angle = (-floor.dot(&normal)).acos().to_degrees();
            assert!((angle - degrees).abs() < 1e-9, "{degrees}: {angle}");
            assert!((hit[1] + top_height).abs() < 1e-12);
            let chord = r * degrees.to_radians().sin();
            assert!((hit[0].abs() - chord).abs() < 1e-12);
        }
        // A circle that does not reach the line.
        let c = cap(0.05, 90.0);
        assert!(c.meets_line(Vector::new(0.0, -0.2), floor).is_none());
        // A line meets it at the angle of its normal.
        let line = InterfaceCircle {
            origin: Vector::zeros(),
            curvature: 0.0,
            centre: Vector::zeros(),
            normal: Vector::new(-(1.0 as Real).sqrt() * 0.6, -0.8),
        };
        let (_, normal) = line.meets_line(Vector::new(0.0, -0.01), floor).unwrap();
        assert!((normal - line.normal).norm() < 1e-12);
    }
}
