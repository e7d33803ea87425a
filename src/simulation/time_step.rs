//! The adaptive time step: Δt = min(CFL, body force, viscous, capillary, largest step),
//! shortened to land on the next requested time.

use crate::core::math::Real;
use crate::core::points::PointCloud;
use crate::physics::settings::{Numerics, Physics, ViscosityScheme};
use rayon::prelude::*;

/// Which limit set the time step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum TimeStepLimits {
    /// Δt ≤ cfl·δr / max|u|.
    #[default]
    Courant,
    /// Δt ≤ 0.25 √(δr / |g + a|).
    BodyForce,
    /// Δt ≤ viscous_number·δr²·ρ/μ (the explicit viscosity scheme only).
    Viscous,
    /// Δt ≤ √(ρ_min δr³ / (2πσ)) (capillary waves; scenes with surface tension).
    Capillary,
    /// The configured largest step.
    Maximum,
}

impl TimeStepLimits {
    /// The number that output `solver.dt_limit` gives it.
    pub fn code(self) -> i64 {
        match self {
            TimeStepLimits::Courant => 1,
            TimeStepLimits::BodyForce => 2,
            TimeStepLimits::Viscous => 3,
            TimeStepLimits::Capillary => 4,
            TimeStepLimits::Maximum => 5,
        }
    }

    /// Its name in log lines.
    pub fn describe(self) -> &'static str {
        match self {
            TimeStepLimits::Courant => "the Courant number",
            TimeStepLimits::BodyForce => "the body force",
            TimeStepLimits::Viscous => "explicit viscosity",
            TimeStepLimits::Capillary => "capillary waves",
            TimeStepLimits::Maximum => "numerics.max_time_step",
        }
    }
}

/// The largest stable Δt, s, the limit that sets it, and the Courant step
/// cfl·δr/max|u| alone (infinite at rest).
pub fn limits(
    cloud: &PointCloud,
    physics: &Physics,
    numerics: &Numerics,
) -> (Real, TimeStepLimits, Real) {
    let spacing = numerics.particle_spacing;
    let max_speed = cloud
        .velocity
        .par_iter()
        .map(|u| u.norm())
        .reduce(|| 0.0, Real::max);
    let courant = if max_speed > 0.0 {
        numerics.cfl * spacing / max_speed
    } else {
        Real::INFINITY
    };
    let mut best = (Real::INFINITY, TimeStepLimits::Maximum);
    let mut consider = |dt: Real, which| {
        if dt < best.0 {
            best = (dt, which);
        }
    };
    consider(courant, TimeStepLimits::Courant);
    let body = physics.total_body_acceleration().norm();
    if body > 0.0 {
        consider(0.25 * (spacing / body).sqrt(), TimeStepLimits::BodyForce);
    }
    if numerics.viscosity == ViscosityScheme::Explicit {
        consider(
            crate::physics::viscosity::explicit_time_step_limit(physics, numerics),
            TimeStepLimits::Viscous,
        );
    }
    if let Some(st) = physics.surface_tension.filter(|s| s.sigma > 0.0) {
        // Brackbill's limit with the mean density (docs/method.md, "Time
        // step"): the lighter fluid's density made it far stricter at large
        // density ratios.
        let density = physics.mean_density();
        consider(
            (density * spacing.powi(3) / (2.0 * std::f64::consts::PI * st.sigma)).sqrt(),
            TimeStepLimits::Capillary,
        );
    }
    consider(numerics.max_time_step, TimeStepLimits::Maximum);
    (best.0, best.1, courant)
}
