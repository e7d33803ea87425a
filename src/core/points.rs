//! The fluid point cloud in structure-of-arrays form.

use crate::core::math::{Real, Vector};

/// Which of the two fluids a point belongs to.
pub type Phase = u8;

/// Fluid 1: the continuous phase.
pub const CONTINUOUS: Phase = 1;
/// Fluid 2: the dispersed phase (bubble or droplet).
pub const DISPERSED: Phase = 2;

/// Index of `phase`'s fluid in per-fluid arrays (0 continuous, 1 dispersed).
#[inline]
pub fn fluid_index(phase: Phase) -> usize {
    (phase as usize).clamp(1, 2) - 1
}

/// Material properties of one fluid.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Density ρ, kg/m³.
    pub density: Real,
    /// Dynamic viscosity μ, Pa·s.
    pub viscosity: Real,
}

/// The moving fluid points. Index `i` refers to the same point in every array.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointCloud {
    /// Position x_i, m.
    pub position: Vec<Vector>,
    /// Velocity u_i, m/s.
    pub velocity: Vec<Vector>,
    /// Pressure p_i, Pa.
    pub pressure: Vec<Real>,
    /// Fluid the point belongs to ([`CONTINUOUS`] or [`DISPERSED`]).
    pub phase: Vec<Phase>,
    /// Density ρ_i, kg/m³.
    pub density: Vec<Real>,
    /// Dynamic viscosity μ_i, Pa·s.
    pub viscosity: Vec<Real>,
}

impl PointCloud {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether the cloud holds no point.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Adds a point at rest.
    pub fn push(&mut self, position: Vector, phase: Phase, fluid: &Fluid) {
        self.position.push(position);
        self.velocity.push(Vector::zeros());
        self.pressure.push(0.0);
        self.phase.push(phase);
        self.density.push(fluid.density);
        self.viscosity.push(fluid.viscosity);
    }

    /// Sets the properties of every point of `phase` from `fluid`.
    pub fn assign_fluid(&mut self, phase: Phase, fluid: &Fluid) {
        for i in 0..self.len() {
            if self.phase[i] == phase {
                self.density[i] = fluid.density;
                self.viscosity[i] = fluid.viscosity;
            }
        }
    }

    /// Number of points of `phase`.
    pub fn count(&self, phase: Phase) -> usize {
        self.phase.iter().filter(|&&p| p == phase).count()
    }
}

/// Cell-centred lattice points of spacing `spacing` filling the box
/// [min, max]: x = min + g/2 + (k + ½)·δr along each axis, where g is what is
/// left of the box after a whole number of spacings (so a spacing that does
/// not divide the box leaves the same gap at both walls, not one gap at one).
pub fn lattice(min: &Vector, max: &Vector, spacing: Real) -> Vec<Vector> {
    use crate::core::math::DIM;
    let mut counts = [0usize; DIM];
    for a in 0..DIM {
        counts[a] = (((max[a] - min[a]) / spacing) + 1e-9).floor().max(0.0) as usize;
    }
    let mut gap = [0.0; DIM];
    for a in 0..DIM {
        gap[a] = 0.5 * ((max[a] - min[a]) - counts[a] as Real * spacing).max(0.0);
    }
    let total: usize = counts.iter().product();
    let mut out = Vec::with_capacity(total);
    let mut index = [0usize; DIM];
    for _ in 0..total {
        let mut x = Vector::zeros();
        for a in 0..DIM {
            x[a] = min[a] + gap[a] + (index[a] as Real + 0.5) * spacing;
        }
        out.push(x);
        for a in 0..DIM {
            index[a] += 1;
            if index[a] < counts[a] {
                break;
            }
            index[a] = 0;
        }
    }
    out
}
