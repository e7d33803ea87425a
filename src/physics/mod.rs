//! The settings of a run and the terms of the step, one module each: walls
//! and their boundary points, the step's frame, the interface and its
//! circle fit, pressure, viscosity, the prediction's force terms, shifting,
//! the volume correction, surface tension and the contact angle.

pub mod boundary;
pub mod contact_angle;
pub mod curvature;
pub mod forces;
pub mod frame;
pub mod interface;
pub mod pressure;
pub mod settings;
pub mod shifting;
pub mod surface_tension;
pub mod viscosity;
pub mod volume;
pub mod walls;
