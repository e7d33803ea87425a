//! What is written for the plane (`DIM == 2`) only: the layer right after
//! [`core`](crate::core), the one place where the dimension is more than a
//! constant.
//!
//! - [`segment`]: straight wall elements, their normals and the projection
//!   of a point onto one (physics::walls builds the walls from them);
//! - [`circle`]: the algebraic circle fits (the interface curvature of
//!   physics::surface_tension, the contact angles of observables::wetting);
//! - [`contour`]: the level-1/2 contour of the phase indicator by marching
//!   squares, its regions and their areas;
//! - [`rings`]: conforming seeding rings along a circle's boundary.
//!
//! A `geometry3d` beside it would provide the same four for space: plane
//! triangles as wall elements (normal, projection of a point with its foot
//! inside the triangle), a sphere fit of the interface (A|q|² + B·q + D = 0
//! with q in 3D: a 5×5 moment matrix, the same normalisations), marching
//! cubes for the contour (a volume and an interface area instead of an area
//! and a perimeter) and spherical shells for the seeding. The callers name
//! these modules directly; a build for 3D selects the other module where
//! they do. Other 2D-only code outside this layer is listed in
//! [`core::math`](crate::core::math).

pub mod circle;
pub mod contour;
pub mod rings;
pub mod segment;
