//! mpldd: two-phase incompressible flow of droplets, bubbles and contact lines
//! by multiphase Lagrangian Differencing Dynamics (MP-LDD).
//!
//! The layers, each using only those above it in this list
//! (docs/architecture.md draws them):
//! - [`core`]: numbers, the domain, the point cloud, neighbours, kernels and
//!   the LDD operators;
//! - [`geometry2d`]: what is written for the plane only: wall segments, the
//!   circle fits, the phase contour, the seeding rings;
//! - [`numerics`]: sparse matrices, the linear solvers, multigrid;
//! - [`physics`]: the settings of a run and each term of the step: walls,
//!   the interface, pressure, viscosity, shifting, volume, surface tension,
//!   the contact angle;
//! - [`simulation`]: the step, the time step, the energy budget;
//! - [`observables`]: what a run measures;
//! - [`scene`]: a scene file, its variables and their bounds;
//! - [`output`]: files for ParaView;
//! - [`fmi`]: the FMI 2.0 Co-Simulation unit and its packaging.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod core;
pub mod fmi;
pub mod geometry2d;
pub mod numerics;
pub mod observables;
pub mod output;
pub mod physics;
pub mod scene;
pub mod simulation;
