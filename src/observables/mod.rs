//! What a scene measures: observables of the dispersed phase (fluid 2) and of
//! the whole flow, computed from the point cloud.

pub mod wetting;

use crate::core::math::{Real, Vector, DIM};
use crate::core::points::{PointCloud, DISPERSED};
use crate::geometry2d::contour::{self, CONTOUR_RADIUS};
use crate::simulation::Simulation;

/// The contour of fluid 2 (its area, interface length, wetted box sides).
pub fn dispersed_contour(simulation: &Simulation) -> contour::Contour {
    let cloud = &simulation.cloud;
    let spacing = simulation.numerics.particle_spacing;
    let inside: Vec<bool> = cloud.phase.iter().map(|&p| p == DISPERSED).collect();
    contour::phase_contour(
        &cloud.position,
        &inside,
        &simulation.domain,
        spacing,
        CONTOUR_RADIUS * spacing,
    )
}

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
    /// Extent of fluid 2 along y, m: for a droplet on the floor the contour's
    /// highest point above it (above the fitted circles' lowest point where it
    /// shows 180°, [`wetting::FloorContact::height`]), otherwise the point
    /// extent plus one spacing.
    pub height: Real,
    /// The amplitude ε of the shape mode cos 4φ of fluid 2's contour about
    /// its centroid ([`contour::Contour::mode4_amplitude`]): the square
    /// droplet's Lamb mode.
    pub mode4: Real,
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
    /// Which limit set it.
    pub dt_limit: crate::simulation::time_step::TimeStepLimits,
    /// Length of floor that the droplet (fluid 2's largest region) wets,
    /// between the feet of its ends' circles, m: 0 where it is off the floor.
    pub wetted_length: Real,
    /// Apparent contact angles of fluid 2 on the floor at the left and right
    /// ends of its wetted part, from the contour's shape (observables::wetting),
    /// degrees: 180 where fluid 2 does not wet the floor.
    pub contact_angle: [Real; 2],
    /// Mean pressure of fluid 2 minus that of fluid 1, over points with no
    /// neighbour of the other fluid within the support radius, Pa (measured by
    /// [`pressure_jump`] where a scene asks for it; NaN until then).
    pub pressure_jump: Real,
}

impl Observables {
    /// Measures `simulation` now.
    pub fn measure(simulation: &Simulation) -> Observables {
        let cloud = &simulation.cloud;
        let spacing = simulation.numerics.particle_spacing;
        let volume = spacing.powi(DIM as i32);
        let mut o = point_statistics(cloud, volume, spacing);
        let c2 = dispersed_contour(simulation);
        let outside: Vec<bool> = cloud.phase.iter().map(|&p| p != DISPERSED).collect();
        let c1 = contour::phase_contour(
            &cloud.position,
            &outside,
            &simulation.domain,
            spacing,
            CONTOUR_RADIUS * spacing,
        );
        o.area = c2.area;
        o.continuous_area = c1.area;
        o.mode4 = c2.mode4_amplitude(o.centroid);
        // A droplet that wets no floor shows 180°, a circle touching it at a
        // point. Its wetted length on the floor is that between its ends'
        // feet (the contour's wall pieces reach about a spacing beyond or
        // short of the contact points, their kernel's width).
        let floor = wetting::floor_contact(
            &c2,
            simulation.domain.min[1],
            wetting::CONTACT_ANGLE_SKIP * spacing,
        );
        o.contact_angle = floor.map_or([180.0; 2], |c| {
            [c.angles.0.to_degrees(), c.angles.1.to_degrees()]
        });
        if let Some(height) = floor
            .map(|c| c.height)
            .filter(|h| h.is_finite() && *h > 0.0)
        {
            o.height = height;
        }
        // (Zero where both circles touch the floor at a point, 180°: the
        // contour's wall pieces would count the film it bridges under the
        // droplet, 37.5 mm at δr 0.004; and zero off the floor, where they
        // counted the ceiling or a side wall the droplet touched.)
        o.wetted_length = floor.map_or(0.0, |c| c.wetted_length().max(0.0));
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
        o.dt_limit = simulation.last_step.limit;
        o.pressure_jump = Real::NAN;
        o
    }

    /// Measures `simulation` now, with the pressure jump where `with_pressure_jump`.
    pub fn measure_with(simulation: &Simulation, with_pressure_jump: bool) -> Observables {
        let mut o = Observables::measure(simulation);
        if with_pressure_jump {
            o.pressure_jump = pressure_jump(simulation);
        }
        o
    }
}

/// Mean pressure of fluid 2 minus that of fluid 1, each over the points that
/// have no point of the other fluid within the support radius, Pa (the
/// Laplace pressure of a droplet at rest). 0 when either set is empty.
pub fn pressure_jump(simulation: &Simulation) -> Real {
    use crate::core::neighbours::{NeighbourAlgorithm, Neighbours};
    let cloud = &simulation.cloud;
    let mut neighbours = Neighbours::default();
    let mut search = NeighbourAlgorithm::CellList.build();
    search.search(
        &cloud.position,
        cloud.len(),
        &simulation.domain,
        simulation.support_radius(),
        &mut neighbours,
    );
    let mut sum = [0.0; 2];
    let mut count = [0usize; 2];
    for i in 0..cloud.len() {
        if neighbours
            .of(i)
            .iter()
            .all(|&j| cloud.phase[j as usize] == cloud.phase[i])
        {
            let k = usize::from(cloud.phase[i] == DISPERSED);
            sum[k] += cloud.pressure[i];
            count[k] += 1;
        }
    }
    if count[0] == 0 || count[1] == 0 {
        return 0.0;
    }
    sum[1] / count[1] as Real - sum[0] / count[0] as Real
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
