//! Straight wall elements in the plane: the normal of a segment and the
//! projection of a point onto it. The walls (physics::walls) are polylines of
//! these; their conditions are physics.

use crate::core::math::{Real, Vector};

/// Unit normal of the segment from `a` to `b`, on the side facing `interior`.
pub fn normal_towards(a: Vector, b: Vector, interior: Vector) -> Vector {
    let t = b - a;
    let mut normal = Vector::new(-t[1], t[0]).normalize();
    let mid = 0.5 * (a + b);
    if (interior - mid).dot(&normal) < 0.0 {
        normal = -normal;
    }
    normal
}

/// The foot of `x` on the segment from `start` to `end` (unit normal
/// `normal`) and its distance in front of it, where `x` lies in front
/// (0 ≤ distance < `reach`) with its foot inside the segment.
#[inline]
pub fn project(
    start: Vector,
    end: Vector,
    normal: Vector,
    x: &Vector,
    reach: Real,
) -> Option<(Vector, Real)> {
    let d = (x - start).dot(&normal);
    if d < 0.0 || d >= reach {
        return None;
    }
    let t = end - start;
    let along = (x - start).dot(&t) / t.norm_squared();
    if !(0.0..=1.0).contains(&along) {
        return None;
    }
    Some((start + along * t, d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_faces_the_interior_and_the_foot_stays_on_the_segment() {
        let (a, b) = (Vector::new(0.0, 0.0), Vector::new(2.0, 0.0));
        assert_eq!(
            normal_towards(a, b, Vector::new(1.0, 1.0)),
            Vector::new(0.0, 1.0)
        );
        assert_eq!(
            normal_towards(a, b, Vector::new(1.0, -1.0)),
            Vector::new(0.0, -1.0)
        );
        let n = Vector::new(0.0, 1.0);
        assert_eq!(
            project(a, b, n, &Vector::new(0.5, 0.25), 1.0),
            Some((Vector::new(0.5, 0.0), 0.25))
        );
        assert_eq!(project(a, b, n, &Vector::new(0.5, -0.25), 1.0), None);
        assert_eq!(project(a, b, n, &Vector::new(0.5, 1.0), 1.0), None);
        assert_eq!(project(a, b, n, &Vector::new(2.5, 0.25), 1.0), None);
    }
}
