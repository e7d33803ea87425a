//! What one step builds of the points and every stage after it reads: the
//! points, their boundary points, neighbours and operators, the interface,
//! and (once chosen) Δt. The stages borrow it instead of threading each part
//! through their arguments.

use crate::core::domain::Domain;
use crate::core::math::Real;
use crate::core::neighbours::Neighbours;
use crate::core::operators::Operators;
use crate::core::points::PointCloud;
use crate::physics::interface::InterfaceGeometry;
use crate::physics::walls::BoundaryPoint;

/// The geometry of one step, before Δt is chosen: what the interface
/// stage (curvature, triple line) and particle shifting read.
#[derive(Clone, Copy)]
pub struct Geometry<'a> {
    /// The fluid points.
    pub points: &'a PointCloud,
    /// Their boundary points (indices ≥ `points.len()` in the neighbour lists).
    pub boundary: &'a [BoundaryPoint],
    /// Neighbour lists of fluid rows over fluid and boundary points.
    pub neighbours: &'a Neighbours,
    /// M_i, B_i, o_i and L_ij of this step.
    pub operators: &'a Operators,
    /// Interface points, normals and crossing fractions.
    pub interface: &'a InterfaceGeometry,
    /// The box and its periodic axes.
    pub domain: &'a Domain,
    /// δr, m.
    pub spacing: Real,
    /// Support radius r_s, m.
    pub radius: Real,
}

impl<'a> Geometry<'a> {
    /// The frame of the step's dynamics with time step `dt`.
    pub fn at(self, dt: Real) -> Frame<'a> {
        Frame { geometry: self, dt }
    }
}

/// The frame of one step's dynamics: its [`Geometry`] and Δt, what the
/// prediction, the pressure solve and the correction read. It reads as its
/// geometry (`frame.points`, `frame.neighbours`, …) through `Deref`.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    /// What the step has built of the points.
    pub geometry: Geometry<'a>,
    /// Time step Δt, s.
    pub dt: Real,
}

impl<'a> std::ops::Deref for Frame<'a> {
    type Target = Geometry<'a>;

    fn deref(&self) -> &Geometry<'a> {
        &self.geometry
    }
}
