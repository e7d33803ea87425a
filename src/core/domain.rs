//! The computational box and its periodic directions.

use crate::core::math::{Real, Vector, DIM};

/// Axis-aligned box [min, max] that holds the fluid, with optional periodic wrap per axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// Lower corner, m.
    pub min: Vector,
    /// Upper corner, m.
    pub max: Vector,
    /// Whether the box wraps around along each axis.
    pub periodic: [bool; DIM],
}

impl Domain {
    /// A box without periodic directions.
    pub fn new(min: Vector, max: Vector) -> Self {
        Domain {
            min,
            max,
            periodic: [false; DIM],
        }
    }

    /// Edge lengths of the box, m.
    pub fn extent(&self) -> Vector {
        self.max - self.min
    }

    /// Whether any axis is periodic.
    pub fn has_periodic(&self) -> bool {
        self.periodic.iter().any(|&p| p)
    }

    /// The shortest image of a separation vector `d` under the periodic wrap.
    #[inline]
    pub fn min_image(&self, mut d: Vector) -> Vector {
        for a in 0..DIM {
            if self.periodic[a] {
                let l = self.max[a] - self.min[a];
                d[a] -= l * (d[a] / l).round();
            }
        }
        d
    }

    /// Separation x_ij = x_j − x_i, wrapped to the nearest image.
    #[inline]
    pub fn separation(&self, from: &Vector, to: &Vector) -> Vector {
        self.min_image(to - from)
    }

    /// Maps a position back into [min, max) along periodic axes.
    #[inline]
    pub fn wrap(&self, mut x: Vector) -> Vector {
        for a in 0..DIM {
            if self.periodic[a] {
                let l = self.max[a] - self.min[a];
                let mut s = (x[a] - self.min[a]).rem_euclid(l);
                if s >= l {
                    s -= l;
                }
                x[a] = self.min[a] + s;
            }
        }
        x
    }

    /// Whether `x` lies inside the box (boundaries included), with a tolerance in metres.
    pub fn contains(&self, x: &Vector, tolerance: Real) -> bool {
        (0..DIM).all(|a| x[a] >= self.min[a] - tolerance && x[a] <= self.max[a] + tolerance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_image_and_wrap() {
        let mut d = Domain::new(Vector::new(0.0, 0.0), Vector::new(1.0, 2.0));
        d.periodic = [true, false];
        let s = d.separation(&Vector::new(0.05, 0.5), &Vector::new(0.95, 0.5));
        assert!((s[0] + 0.1).abs() < 1e-12 && s[1].abs() < 1e-12);
        let w = d.wrap(Vector::new(1.25, 2.5));
        assert!((w[0] - 0.25).abs() < 1e-12 && (w[1] - 2.5).abs() < 1e-12);
        let w = d.wrap(Vector::new(-0.25, 0.0));
        assert!((w[0] - 0.75).abs() < 1e-12);
    }
}
