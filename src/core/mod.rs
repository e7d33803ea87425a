//! The ground every other layer stands on: numbers and vectors, the domain,
//! the point cloud, neighbour search, the kernels and the LDD operators.

pub mod domain;
pub mod kernel;
pub mod math;
pub mod neighbours;
pub mod operators;
pub mod points;
