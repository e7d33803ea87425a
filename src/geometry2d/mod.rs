//! What is written for the plane (`DIM == 2`) only: the layer right after
//! [`core`](crate::core), the one place where the dimension is more than a
//! constant.
//!
//! - [`circle`]: the algebraic circle fits (the interface curvature of
//!   physics::surface_tension, the contact angles of observables::wetting);
//! - [`contour`]: the level-1/2 contour of the phase indicator by marching
//!   squares, its regions and their areas.

pub mod circle;
pub mod contour;
