//! The scalar type and the spatial dimension.
//!
//! Every module writes `Vector`, `Matrix` and `DIM` from here. The point
//! cloud, the domain, the neighbour search, the kernels, the LDD operators
//! (their moment matrices and quadratic terms are sized by `DIM`), the
//! linear solvers and the pressure, viscosity, shifting and volume terms are
//! written for any `DIM`. A 3D build needs, besides `DIM = 3` here:
//!
//! - a `geometry3d` beside [`geometry2d`](crate::geometry2d) (wall
//!   elements, the circle fit, the phase contour, the seeding rings; its
//!   module doc says what each becomes);
//! - physics::surface_tension and physics::contact_angle, which gather the
//!   interface points for a circle fit and mirror the interface through the
//!   contact point's line: in 3D a sphere fit and a contact line, mirrored
//!   through a plane;
//! - observables::wetting, the contact angles at the two ends of a
//!   droplet's wetted floor (in 3D an angle along the contact line);
//! - the scene's shapes (rectangle, circle, polygon) and the variable
//!   table, which names x and y components, with the FMU's variables.

/// Floating-point type of every physical quantity.
pub type Real = f64;

/// Spatial dimension d of the simulation (2 for every validation case).
pub const DIM: usize = 2;

/// A point or a vector in space, in metres (or the unit of what it holds).
pub type Vector = nalgebra::SVector<Real, DIM>;

/// A d×d tensor, e.g. the LDD moment matrix M_i or its inverse B_i.
pub type Matrix = nalgebra::SMatrix<Real, DIM, DIM>;

/// A number as messages show it: a whole number as an integer, any other in
/// the shortest form that reads back exactly, with an exponent where it is
/// very large or small (`1e300`, not 301 digits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shown(pub Real);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x.is_finite() && x.fract() == 0.0 && x.abs() < 1e15 {
            write!(f, "{}", x as i64)
        } else {
            write!(f, "{x:?}")
        }
    }
}

/// Builds a vector from a slice of `DIM` components.
pub fn vector_from_slice(components: &[Real]) -> Vector {
    Vector::from_column_slice(components)
}
