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

/// Weighted Pratt fit of A|q|² + B·q + D = 0 to `samples` (point, weight),
/// normalised by |B|² − 4AD = 1: returns A (the curvature is 2|A|) and the
/// circle's centre −B/(2A) (meaningless when A = 0). The generalised
/// eigenproblem M v = η N v, smallest η ≥ 0, is solved as the symmetric
/// problem L⁻¹ N L⁻ᵀ w = w/η with M = L Lᵀ. 2D (`DIM == 2`).
pub fn pratt_circle(samples: &[(Vector, Real)]) -> Option<(Real, Vector)> {
    let mut m = nalgebra::Matrix4::<Real>::zeros();
    for &(q, w) in samples {
        let phi = nalgebra::Vector4::new(q.norm_squared(), q[0], q[1], 1.0);
        m += w * phi * phi.transpose();
    }
    // Points exactly on a circle make M singular: lift it by a trace fraction.
    let lift = 1e-12 * m.trace();
    for k in 0..4 {
        m[(k, k)] += lift;
    }
    let l = m.cholesky()?.l();
    let l_inv = l.try_inverse()?;
    let mut constraint = nalgebra::Matrix4::<Real>::zeros();
    constraint[(0, 3)] = -2.0;
    constraint[(3, 0)] = -2.0;
    constraint[(1, 1)] = 1.0;
    constraint[(2, 2)] = 1.0;
    let symmetric = l_inv * constraint * l_inv.transpose();
    let eigen = nalgebra::SymmetricEigen::new(0.5 * (symmetric + symmetric.transpose()));
    let (k, &largest) = eigen
        .eigenvalues
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if largest <= 0.0 {
        return None;
    }
    let v = l_inv.transpose() * eigen.eigenvectors.column(k);
    let norm = v[1] * v[1] + v[2] * v[2] - 4.0 * v[0] * v[3];
    if norm <= 0.0 {
        return None;
    }
    let v = v / norm.sqrt();
    let a = v[0];
    let centre = if a != 0.0 {
        Vector::from([-v[1] / (2.0 * a), -v[2] / (2.0 * a)])
    } else {
        Vector::zeros()
    };
    Some((a, centre))
}
