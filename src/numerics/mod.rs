//! Linear algebra on the point cloud's sparsity: the compressed-row matrix,
//! the Krylov solvers and their preconditioners, aggregation multigrid.

pub mod linear_solver;
pub mod multigrid;
pub mod sparse;
