//! Files a run writes for other tools.

pub mod vtk;
