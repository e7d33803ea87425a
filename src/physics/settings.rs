//! Physical and numerical settings of a run (what a scene sets).

use crate::core::math::{Real, Vector};
use crate::core::neighbours::NeighbourAlgorithm;
use crate::core::points::Fluid;

/// How the viscous term of the prediction is integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscosityScheme {
    /// Forward Euler; Δt is limited by the viscous number.
    Explicit,
    /// Backward Euler, one linear solve per velocity component; no viscous Δt limit.
    Implicit,
    /// Forward Euler in the steps the viscous limit allows, backward Euler in
    /// those it would shorten: Δt is never limited by viscosity, and a step
    /// pays for the solves only where they lengthen it.
    Auto,
}

/// How the coefficient of a flux term is averaged between two points of
/// different fluids (φ = 1/ρ in the pressure equation, φ = μ in viscosity).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterfaceMean {
    /// (φ_i + φ_j)/2, as printed in the paper's Eq. 6.
    Arithmetic,
    /// 2 φ_i φ_j / (φ_i + φ_j): flux-continuous for an interface midway between the points.
    Harmonic,
    /// 1/(θ/φ_i + (1−θ)/φ_j) with θ where the interface cuts the pair
    /// (see [`crate::physics::interface`]): flux-continuous wherever it lies (the default).
    Sharp,
}

impl InterfaceMean {
    /// Where this mean places the interface along a pair whose segment has
    /// the fraction `theta` on i's side: θ for the sharp mean, the middle
    /// for the others (the jump of a pair is taken there).
    #[inline]
    pub fn crossing(self, theta: Real) -> Real {
        match self {
            InterfaceMean::Sharp => theta,
            InterfaceMean::Arithmetic | InterfaceMean::Harmonic => 0.5,
        }
    }

    /// The pair coefficient of φ_i and φ_j (both ≥ 0) for a pair whose
    /// segment has the fraction `theta` on i's side.
    #[inline]
    pub fn pair(self, phi_i: Real, phi_j: Real, theta: Real) -> Real {
        if phi_i == phi_j {
            return phi_i;
        }
        let theta = match self {
            InterfaceMean::Arithmetic => return 0.5 * (phi_i + phi_j),
            InterfaceMean::Harmonic => 0.5,
            InterfaceMean::Sharp => theta,
        };
        if phi_i <= 0.0 || phi_j <= 0.0 {
            return 0.0;
        }
        1.0 / (theta / phi_i + (1.0 - theta) / phi_j)
    }
}

/// Numerical parameters.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Numerics {
    /// Lattice spacing δr of the initial points, m.
    pub particle_spacing: Real,
    /// Support radius over spacing, r_s/δr.
    pub support_factor: Real,
    /// Relative residual at which the pressure solve stops (and the implicit
    /// viscous solve, when it is used).
    pub ppe_tolerance: Real,
    /// Iteration cap of the pressure solve.
    pub ppe_max_iterations: usize,
    /// Courant number: Δt ≤ cfl·δr/max|u|.
    pub cfl: Real,
    /// Viscous number: Δt ≤ viscous_number·δr²·ρ/μ (explicit viscosity only).
    pub viscous_number: Real,
    /// Largest internal time step, s (`Real::MAX` for none).
    pub max_time_step: Real,
    /// Viscous integration scheme.
    pub viscosity: ViscosityScheme,
    /// Which Laplacian weights (Eq. 6 as printed, or corrected).
    pub laplacian: crate::core::operators::LaplacianKind,
    /// Interface average of 1/ρ in the pressure equation.
    pub pressure_mean: InterfaceMean,
    /// Interface average of μ in the viscous term.
    pub viscosity_mean: InterfaceMean,
    /// Particle shifting coefficient (0 switches shifting off).
    pub shifting: Real,
    /// Fraction of a fluid's number-density error removed per Courant step
    /// (0 switches the volume correction off; see [`crate::physics::volume`]).
    pub volume_correction: Real,
    /// Worker threads, 0 = all cores.
    pub threads: usize,
    /// Neighbour search algorithm.
    pub neighbour_search: NeighbourAlgorithm,
    /// How the initial points are placed.
    pub seeding: Seeding,
    /// Largest offset of an initial point from its seeded place along each
    /// axis, in units of δr (uniform, the same every run; 0 for none).
    pub seeding_jitter: Real,
    /// Which viscous stress the prediction uses.
    pub viscous_stress: ViscousStress,
    /// Most points a run may seed (checked before anything is allocated).
    pub max_points: usize,
    /// Most internal steps one communication step of a master may take (the
    /// command line's `run` does not limit them).
    pub max_internal_steps: usize,
}

/// The viscous term of the momentum equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscousStress {
    /// ∇·(μ∇u), Eq. 2 as printed.
    Laplacian,
    /// ∇·(μ(∇u + ∇uᵀ)): adds (∇u)ᵀ∇μ where the viscosity jumps (docs/method.md).
    Full,
}

/// How a scene's initial points are placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Seeding {
    /// A square lattice everywhere: a circle's boundary is a staircase of points.
    Lattice,
    /// Rings of points filling every circle region and three layers around
    /// it, the lattice elsewhere: the interface starts smooth.
    Conforming,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            particle_spacing: 0.01,
            support_factor: 3.0,
            ppe_tolerance: 1e-6,
            ppe_max_iterations: 2000,
            cfl: 0.2,
            viscous_number: 0.1,
            max_time_step: Real::MAX,
            viscosity: ViscosityScheme::Explicit,
            laplacian: crate::core::operators::LaplacianKind::Ldd,
            pressure_mean: InterfaceMean::Sharp,
            viscosity_mean: InterfaceMean::Sharp,
            shifting: 0.05,
            volume_correction: 0.1,
            threads: 0,
            neighbour_search: NeighbourAlgorithm::CellList,
            seeding: Seeding::Conforming,
            seeding_jitter: 0.0,
            viscous_stress: ViscousStress::Laplacian,
            max_points: 2_000_000,
            max_internal_steps: 10_000,
        }
    }
}

impl Numerics {
    /// Support radius r_s, m.
    pub fn support_radius(&self) -> Real {
        self.support_factor * self.particle_spacing
    }
}

/// How surface tension enters the step (method.md, "Surface tension").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceTensionModel {
    /// The Young–Laplace jump σκ imposed across each interface pair in the
    /// pressure equation and the pressure gradient (ghost-fluid reading): a
    /// droplet at rest is in exact discrete balance.
    #[default]
    Jump,
    /// Continuum surface force σκ∇χ per volume in the prediction (the paper's
    /// Eq. 9 in its dimensionally consistent reading).
    Csf,
}

/// The pressure solve's initial guess at interface points of fluid 2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PressureGuess {
    /// The previous pressure (the default: fewest iterations, measured).
    #[default]
    None,
    /// The mean pressure of the point's fluid-1 neighbours plus σκ.
    YoungLaplace,
    /// The previous pressure plus σδr/ρ_i (Eq. 8 as printed).
    Printed,
}

/// How the curvature of the interface is estimated at an interface point
/// (physics::curvature; docs/method.md, "Curvature").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurvatureFit {
    /// The fitted circle alone (Pratt's algebraic fit over 2 r_s; the
    /// default).
    #[default]
    Circle,
    /// A quartic height function in the tangent frame of the fitted circle:
    /// no smoothing bias on short waves of a smooth interface.
    Height,
    /// κ = −∇·n̂ of the indicator's normalised gradient, both by Eq. 5 (the
    /// paper's Eq. 10 as printed).
    Divergence,
}

/// Surface tension of the fluid 1 – fluid 2 interface.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SurfaceTension {
    /// Surface tension coefficient σ, N/m.
    pub sigma: Real,
    /// How it enters the step.
    pub model: SurfaceTensionModel,
    /// The pressure solve's initial guess.
    pub initial_guess: PressureGuess,
    /// How κ is estimated.
    pub curvature: CurvatureFit,
}

/// The dynamic contact angle model at walls (method.md, "Dynamic contact
/// angle"; paper Eq. 11–16). Angles in radians, measured inside fluid 2.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactAngle {
    /// Most stable (maximum dynamic) advancing angle θ_mda, rad.
    pub advancing: Real,
    /// Most stable (maximum dynamic) receding angle θ_mdr, rad.
    pub receding: Real,
    /// Reference speed U_ref of the velocity correction (Eq. 13), m/s.
    pub velocity_scale: Real,
    /// σ of the fluid–fluid interface, N/m: the model's coefficient.
    pub sigma: Real,
    /// How the angle acts at the triple line.
    pub model: ContactAngleModel,
}

/// How the contact angle acts at the triple line (docs/method.md, "Dynamic
/// contact angle").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactAngleModel {
    /// Wall adhesion: the curvature fit sees the interface continued beyond
    /// the wall at θ_d (its reference points mirrored through the line along
    /// θ_d's normal at the contact point), so the Young–Laplace jump carries
    /// the contact line's pull; a cap of angle θ_d is in discrete balance.
    #[default]
    Adhesion,
    /// The paper's Eq. 15 force and Eq. 16 jump in their consistent reading,
    /// on a neutral (90°) wall: kept to measure (unstable, docs/method.md).
    Printed,
}

impl ContactAngle {
    /// θ_s of Eq. 11–12, rad.
    pub fn static_angle(&self) -> Real {
        static_angle(self.advancing, self.receding)
    }
}

/// Radius factor r(θ) = (sin³θ / (2 − 3cosθ + cos³θ))^(1/3) of a spherical cap
/// of contact angle θ (Eq. 11, with the printed denominator's typo corrected to
/// the cap volume, Tadmor 2004). Infinite at θ = 0, zero at θ = π.
pub fn cap_radius_factor(theta: Real) -> Real {
    let c = theta.cos();
    let denominator = 2.0 - 3.0 * c + c * c * c;
    if denominator <= 0.0 {
        return Real::INFINITY;
    }
    (theta.sin().max(0.0).powi(3) / denominator).cbrt()
}

/// Static contact angle θ_s = acos((r_A cosθ_mda + r_R cosθ_mdr)/(r_A + r_R))
/// (Eq. 12), radians, from the most stable advancing and receding angles
/// (radians, in [0, π]). Equal angles give that angle; an angle of 0 dominates.
pub fn static_angle(advancing: Real, receding: Real) -> Real {
    let (r_a, r_r) = (cap_radius_factor(advancing), cap_radius_factor(receding));
    let cosine = match (r_a.is_finite(), r_r.is_finite()) {
        (false, false) => return 0.0,
        (false, true) => advancing.cos(),
        (true, false) => receding.cos(),
        (true, true) if r_a + r_r == 0.0 => return std::f64::consts::PI,
        (true, true) => (r_a * advancing.cos() + r_r * receding.cos()) / (r_a + r_r),
    };
    cosine.clamp(-1.0, 1.0).acos()
}

/// Everything physical about a run: the two fluids and the body forces.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Physics {
    /// Fluid 1 (continuous) and fluid 2 (dispersed).
    pub fluids: [Fluid; 2],
    /// Gravitational acceleration g, m/s².
    pub gravity: Vector,
    /// Extra body acceleration a(t), m/s² (an input a master may drive; constant in a scene).
    pub body_acceleration: Vector,
    /// Surface tension, when the scene has it switched on.
    pub surface_tension: Option<SurfaceTension>,
    /// The contact angle model, when the scene has it switched on.
    pub contact_angle: Option<ContactAngle>,
}

impl Physics {
    /// The fluid of phase `phase` (1 or 2).
    pub fn fluid(&self, phase: u8) -> &Fluid {
        &self.fluids[crate::core::points::fluid_index(phase)]
    }

    /// ρ̄ = (ρ₁ + ρ₂)/2, kg/m³: the capillary time step's density and the one
    /// that spreads an interface force over both fluids' rows.
    pub fn mean_density(&self) -> Real {
        0.5 * (self.fluids[0].density + self.fluids[1].density)
    }

    /// g + a, m/s².
    pub fn total_body_acceleration(&self) -> Vector {
        self.gravity + self.body_acceleration
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_angles_give_that_angle() {
        for degrees in [0.0, 1.0, 30.0, 60.0, 90.0, 120.0, 150.0, 179.0, 180.0] {
            let theta = Real::to_radians(degrees);
            let s = static_angle(theta, theta);
            assert!((s - theta).abs() < 1e-9, "{degrees}: {}", s.to_degrees());
        }
    }

    #[test]
    fn hysteresis_lies_between_and_leans_to_the_smaller_angle() {
        let (a, r) = (Real::to_radians(100.0), Real::to_radians(60.0));
        let s = static_angle(a, r);
        assert!(s > r && s < a);
        // The smaller angle has the larger cap radius factor, so θ_s is below the mean.
        assert!(s < 0.5 * (a + r), "{}", s.to_degrees());
        // Cap factor of a half sphere (90°): (1/2)^(1/3).
        assert!((cap_radius_factor(Real::to_radians(90.0)) - 0.5f64.cbrt()).abs() < 1e-12);
    }
}
