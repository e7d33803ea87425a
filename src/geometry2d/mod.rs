//! What is written for the plane (`DIM == 2`) only: the layer right after
//! [`core`](crate::core), the one place where the dimension is more than a
//! constant.
//!
//! - [`contour`]: the level-1/2 contour of the phase indicator by marching
//!   squares, its regions and their areas.

pub mod contour;
