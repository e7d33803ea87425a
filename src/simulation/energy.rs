//! The mechanical energy budget of a run: the invariant "kinetic energy
//! bounded by its physical source" of cases.md ("Stability under hard
//! cases"), which turns a run going unstable into a clear error instead of a
//! flow that silently fills with noise.
//!
//! E = kinetic + potential (−Σ m g·x) + σ × (length of the fluid–fluid
//! interface). Viscosity only dissipates, so E(t) ≤ E(0) + W(t), with W the
//! work of the input acceleration a(t) (∫ Σ m a·u dt). A run whose E exceeds
//! that by more than [`TOLERANCE`] of the energy in play has gained energy
//! that no physical source supplied. Moving walls do work that is not
//! accounted, so scenes with them are not checked.

use crate::core::domain::Domain;
use crate::core::math::{Real, Vector, DIM};
use crate::core::points::{PointCloud, DISPERSED};
use crate::physics::settings::Physics;
use crate::physics::walls::Walls;

/// Allowed gain, as a fraction of the energy in play (kinetic energy,
/// potential energy released, input work). The first-order time stepping
/// gains a good part of it where Δt is large (implicit viscosity); a run
/// gone unstable gains all of it (docs/method.md, "Energy budget").
pub const TOLERANCE: Real = 0.8;

/// Allowed gain for measuring the interface length, as a fraction of the
/// surface energy: the contour's smoothing (its kernel radius,
/// geometry2d::contour::CONTOUR_RADIUS) cuts corners, so a shape with corners (the
/// square droplet) starts with its length short, and its rounding off must
/// not read as a gain.
pub const SURFACE_ACCURACY: Real = 0.1;

/// Steps between checks (and at the end of every `advance_to`).
pub const CHECK_EVERY: u64 = 64;

/// What the budget measures of a run: its points, box and physics.
#[derive(Clone, Copy)]
pub struct System<'a> {
    /// The box and its periodic axes.
    pub domain: &'a Domain,
    /// Fluids and body forces.
    pub physics: &'a Physics,
    /// The fluid points.
    pub cloud: &'a PointCloud,
    /// δr, m (each point stands for δr^d of fluid).
    pub spacing: Real,
}

/// The parts of E at one instant, J/m (per unit depth in 2D).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Σ ½ m |u|².
    pub kinetic: Real,
    /// −Σ m g·x (0 where gravity runs along a periodic axis: its work is
    /// integrated with the inputs' instead).
    pub potential: Real,
    /// σ × interface length, less σ cosθ_s × wetted wall length with the
    /// contact angle model (0 without surface tension).
    pub surface: Real,
}

impl Energy {
    /// The sum of the parts.
    pub fn total(&self) -> Real {
        self.kinetic + self.potential + self.surface
    }
}

/// Whether gravity's potential is single-valued in this run (it is not
/// along a periodic axis).
fn has_potential(system: &System) -> bool {
    let g = system.physics.gravity;
    (0..DIM).all(|a| !system.domain.periodic[a] || g[a] == 0.0)
}

/// Whether the budget can be checked: no wall moves.
pub fn checkable(walls: &Walls) -> bool {
    walls
        .segments
        .iter()
        .all(|s| s.velocity.norm_squared() == 0.0)
}

/// The acceleration whose work is integrated (not a potential): a(t), plus g
/// where it runs along a periodic axis.
pub fn working_acceleration(system: &System) -> Vector {
    let a = system.physics.body_acceleration;
    if has_potential(system) {
        a
    } else {
        a + system.physics.gravity
    }
}

/// Σ m a·u, W/m: the power of acceleration `a` on the current velocities.
pub fn power(system: &System, a: &Vector) -> Real {
    let volume = system.spacing.powi(DIM as i32);
    let c = system.cloud;
    c.velocity
        .iter()
        .zip(&c.density)
        .map(|(u, rho)| rho * volume * a.dot(u))
        .sum()
}

/// E of the run now.
pub fn measure(system: &System) -> Energy {
    let c = system.cloud;
    let spacing = system.spacing;
    let volume = spacing.powi(DIM as i32);
    let g = system.physics.gravity;
    let potential_on = has_potential(system);
    let (mut kinetic, mut potential) = (0.0, 0.0);
    for i in 0..c.len() {
        let m = c.density[i] * volume;
        kinetic += 0.5 * m * c.velocity[i].norm_squared();
        if potential_on {
            potential -= m * g.dot(&c.position[i]);
        }
    }
    // σ × the fluid–fluid length, and with the contact angle model the wall's
    // part: wetting a length L of wall changes the energy by (σ_SL − σ_SG)L =
    // −σ cosθ_s L (Young).
    let surface = match system.physics.surface_tension.filter(|s| s.sigma > 0.0) {
        Some(st) if c.count(DISPERSED) > 0 => {
            let inside: Vec<bool> = c.phase.iter().map(|&p| p == DISPERSED).collect();
            let contour = crate::geometry2d::contour::phase_contour(
                &c.position,
                &inside,
                system.domain,
                spacing,
                crate::geometry2d::contour::CONTOUR_RADIUS * spacing,
            );
            let wall = system
                .physics
                .contact_angle
                .map_or(0.0, |ca| -ca.static_angle().cos() * contour.wetted_length);
            st.sigma * (contour.perimeter + wall)
        }
        _ => 0.0,
    };
    Energy {
        kinetic,
        potential,
        surface,
    }
}

/// The start of the budget: E(0) and the scale below which gains are noise.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Budget {
    /// E at the start of the run.
    pub initial: Energy,
    /// Absolute floor of the allowed gain, J/m (a run at rest with no source).
    pub floor: Real,
}

impl Budget {
    /// The budget of a run from its current (initial) state.
    pub fn start(system: &System) -> Budget {
        let initial = measure(system);
        let c = system.cloud;
        let volume = system.spacing.powi(DIM as i32);
        let mass: Real = c.density.iter().map(|rho| rho * volume).sum();
        let height = system.domain.extent().norm();
        let g = system.physics.gravity.norm();
        // A millionth of what gravity could release over the box, plus the
        // kinetic energy of everything moving at 1e-6 m/s.
        let floor =
            1e-6 * (mass * g * height + initial.surface + initial.kinetic) + 0.5 * mass * 1e-12;
        Budget { initial, floor }
    }

    /// The gain E(t) − E(0) − W beyond what is allowed, with `now` = E(t)
    /// and `work` = W(t); None while within the budget.
    pub fn excess(&self, now: &Energy, work: Real) -> Option<(Real, Real)> {
        let gain = now.total() - self.initial.total() - work;
        let in_play = self.initial.kinetic.max(now.kinetic)
            + (self.initial.potential - now.potential).abs()
            + work.abs();
        let measuring = SURFACE_ACCURACY * self.initial.surface.max(now.surface);
        let allowed = TOLERANCE * in_play + measuring + self.floor;
        (gain > allowed).then_some((gain, allowed))
    }
}
