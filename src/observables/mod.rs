//! What a scene measures: observables of the dispersed phase (fluid 2) and of
//! the whole flow, computed from the point cloud.

pub mod contour;

use crate::math::{Real, Vector, DIM};
use crate::points::{PointCloud, DISPERSED};
use crate::simulation::Simulation;

/// Every observable name, as reported in CSV columns and FMI outputs.
pub const NAMES: &[&str] = &[
    "fluid2.centroid_x",
    "fluid2.centroid_y",
    "fluid2.velocity_x",
    "fluid2.velocity_y",
    "fluid2.area",
    "fluid2.width",
    "fluid2.height",
    "fluid2.circularity",
    "fluid1.area",
    "kinetic_energy",
    "max_speed",
    "solver.steps",
    "solver.points",
    "solver.ppe_iterations",
    "solver.dt",
];

/// The measured state of a run at one instant.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Observables {
    /// Simulated time, s.
    pub time: Real,
    /// Centroid of fluid 2, y_c = ∫₂ x / ∫₂ 1, m (mean of its points' positions).
    pub centroid: Vector,
    /// Mean velocity of fluid 2, v_c = ∫₂ u / ∫₂ 1, m/s.
    pub velocity: Vector,
    /// Area of fluid 2 from the contour of the phase indicator, m² (per unit depth).
    pub area: Real,
    /// Area of fluid 1 from the contour of its phase indicator, m².
    pub continuous_area: Real,
    /// Extent of fluid 2 along x, m (point extent plus one spacing).
    pub width: Real,
    /// Extent of fluid 2 along y, m.
    pub height: Real,
    /// Hysing's circularity: perimeter of the area-equivalent circle over the
    /// interface perimeter (1 for a disc).
    pub circularity: Real,
    /// Σ ½ ρ |u|² V_i, J/m (per unit depth).
    pub kinetic_energy: Real,
    /// Largest point speed, m/s.
    pub max_speed: Real,
    /// Internal steps so far.
    pub steps: u64,
    /// Fluid points.
    pub points: usize,
    /// Pressure-solve iterations of the last step.
    pub ppe_iterations: usize,
    /// Last internal step, s.
    pub dt: Real,
}

impl Observables {
    /// Measures `simulation` now.
    pub fn measure(simulation: &Simulation) -> Observables {
        let cloud = &simulation.cloud;
        let spacing = simulation.numerics.particle_spacing;
        let volume = spacing.powi(DIM as i32);
        let mut o = point_statistics(cloud, volume, spacing);
        let inside: Vec<bool> = cloud.phase.iter().map(|&p| p == DISPERSED).collect();
        let radius = 4.0 * spacing;
        let c2 = contour::phase_contour(
            &cloud.position,
            &inside,
            &simulation.domain,
            spacing,
            radius,
        );
        let outside: Vec<bool> = inside.iter().map(|&b| !b).collect();
        let c1 = contour::phase_contour(
            &cloud.position,
            &outside,
            &simulation.domain,
            spacing,
            radius,
        );
        o.area = c2.area;
        o.continuous_area = c1.area;
        o.circularity = if c2.perimeter > 0.0 {
            2.0 * (std::f64::consts::PI * c2.area).sqrt() / c2.perimeter
        } else {
            0.0
        };
        o.time = simulation.time;
        o.steps = simulation.steps;
        o.points = cloud.len();
        o.ppe_iterations = simulation.last_step.ppe_iterations;
        o.dt = simulation.last_step.dt;
        o
    }

    /// The value of observable `name` (one of [`NAMES`]).
    pub fn get(&self, name: &str) -> Option<Real> {
        Some(match name {
            "fluid2.centroid_x" => self.centroid[0],
            "fluid2.centroid_y" => self.centroid[1],
            "fluid2.velocity_x" => self.velocity[0],
            "fluid2.velocity_y" => self.velocity[1],
            "fluid2.area" => self.area,
            "fluid2.width" => self.width,
            "fluid2.height" => self.height,
            "fluid2.circularity" => self.circularity,
            "fluid1.area" => self.continuous_area,
            "kinetic_energy" => self.kinetic_energy,
            "max_speed" => self.max_speed,
            "solver.steps" => self.steps as Real,
            "solver.points" => self.points as Real,
            "solver.ppe_iterations" => self.ppe_iterations as Real,
            "solver.dt" => self.dt,
            _ => return None,
        })
    }
}

/// Centroid, mean velocity, extents, kinetic energy and largest speed from the points.
fn point_statistics(cloud: &PointCloud, volume: Real, spacing: Real) -> Observables {
    let mut o = Observables::default();
    let mut count = 0usize;
    let mut lo = Vector::repeat(Real::INFINITY);
    let mut hi = Vector::repeat(Real::NEG_INFINITY);
    for i in 0..cloud.len() {
        let u = cloud.velocity[i];
        let speed2 = u.norm_squared();
        o.kinetic_energy += 0.5 * cloud.density[i] * speed2 * volume;
        o.max_speed = o.max_speed.max(speed2.sqrt());
        if cloud.phase[i] == DISPERSED {
            count += 1;
            o.centroid += cloud.position[i];
            o.velocity += u;
            lo = lo.inf(&cloud.position[i]);
            hi = hi.sup(&cloud.position[i]);
        }
    }
    if count > 0 {
        o.centroid /= count as Real;
        o.velocity /= count as Real;
        o.width = hi[0] - lo[0] + spacing;
        o.height = hi[1] - lo[1] + spacing;
    }
    o
}
