//! The one place that fixes the scalar type and the spatial dimension.
//!
//! Every module writes `Vector`, `Matrix` and `DIM` from here, so a 3D build
//! is a change of this file (or a feature that selects it), not a rewrite.

/// Floating-point type of every physical quantity.
pub type Real = f64;

/// Spatial dimension d of the simulation (2 for every validation case).
pub const DIM: usize = 2;

/// A point or a vector in space, in metres (or the unit of what it holds).
pub type Vector = nalgebra::SVector<Real, DIM>;

/// A d×d tensor, e.g. the LDD moment matrix M_i or its inverse B_i.
pub type Matrix = nalgebra::SMatrix<Real, DIM, DIM>;

/// Builds a vector from a slice of `DIM` components.
pub fn vector_from_slice(components: &[Real]) -> Vector {
    Vector::from_column_slice(components)
}
