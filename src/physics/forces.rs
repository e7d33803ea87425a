//! The terms of the prediction u* = uⁿ + Δt [(1/ρ)∇·(μ∇u) + g + a + …]
//! behind one trait, chosen once from a run's settings: a scene without an
//! effect has no term for it. The viscous term comes first and sets u*
//! (with the body force); the others add to it in their order.

use crate::core::math::{Real, Vector};
use crate::numerics::linear_solver::CsrMatrix;
use crate::physics::contact_angle::TripleLine;
use crate::physics::frame::Frame;
use crate::physics::settings::{
    ContactAngle, ContactAngleModel, Numerics, Physics, SurfaceTensionModel, ViscosityScheme,
    ViscousStress,
};
use crate::physics::surface_tension::InterfaceTension;
use crate::physics::viscosity::{self, ImplicitViscosity};
use crate::physics::walls::Walls;
use rayon::prelude::*;

/// What the terms read besides the frame.
#[derive(Clone, Copy)]
pub struct Sources<'a> {
    /// uⁿ of fluid then boundary points, m/s.
    pub velocity: &'a [Vector],
    /// g + a, m/s².
    pub body: Vector,
    /// The walls (the boundary points' velocity rules).
    pub walls: &'a Walls,
    /// Curvature and jumps of this step (empty without surface tension).
    pub tension: &'a InterfaceTension,
    /// The triple line of this step (empty without walls that the interface meets).
    pub triple_line: &'a TripleLine,
}

/// A linear solve of a term that did not reach its tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotConverged {
    /// Relative residual reached.
    pub residual: Real,
}

/// One term of the prediction.
pub trait ForceTerm: Send + Sync {
    /// Applies the term for the frame's Δt to the predicted velocities
    /// `predicted` (one per fluid point), using `matrix` as its buffer where
    /// it solves; the iterations of its linear solves.
    fn predict(
        &mut self,
        frame: &Frame,
        sources: &Sources,
        matrix: &mut CsrMatrix,
        predicted: &mut [Vector],
    ) -> Result<usize, NotConverged>;
}

/// The terms of a run's prediction, in order.
pub fn prediction_terms(physics: &Physics, numerics: &Numerics) -> Vec<Box<dyn ForceTerm>> {
    let mut terms: Vec<Box<dyn ForceTerm>> = Vec::new();
    terms.push(match numerics.viscosity {
        ViscosityScheme::Explicit => Box::new(ExplicitViscosity::new(numerics)),
        ViscosityScheme::Implicit => Box::new(ImplicitViscosity::new(numerics)),
        ViscosityScheme::Auto => Box::new(EitherViscosity {
            explicit: ExplicitViscosity::new(numerics),
            implicit: ImplicitViscosity::new(numerics),
            explicit_limit: viscosity::explicit_time_step_limit(physics, numerics),
        }),
    });
    // The viscous stress's (∇u)ᵀ∇μ part, where the viscosity jumps.
    if numerics.viscous_stress == ViscousStress::Full
        && physics.fluids[0].viscosity != physics.fluids[1].viscosity
    {
        terms.push(Box::new(TransposedStress {
            mean_density: physics.mean_density(),
        }));
    }
    // The continuum surface force, after the viscous step of either scheme.
    if physics
        .surface_tension
        .is_some_and(|s| s.sigma > 0.0 && s.model == SurfaceTensionModel::Csf)
    {
        terms.push(Box::new(ContinuumSurfaceForce));
    }
    if let Some(model) = physics
        .contact_angle
        .filter(|c| c.sigma > 0.0 && c.model == ContactAngleModel::Printed)
    {
        terms.push(Box::new(PrintedContactForce {
            model,
            mean_density: physics.mean_density(),
        }));
    }
    terms
}

/// Forward-Euler viscosity: u* = uⁿ + Δt [(1/ρ)⟨∇·(μ∇u)⟩ + g + a].
struct ExplicitViscosity {
    /// Interface average of μ.
    mean: crate::physics::settings::InterfaceMean,
    /// (1/ρ)⟨∇·(μ∇u)⟩ of each point, m/s².
    acceleration: Vec<Vector>,
}

impl ExplicitViscosity {
    fn new(numerics: &Numerics) -> Self {
        ExplicitViscosity {
            mean: numerics.viscosity_mean,
            acceleration: Vec::new(),
        }
    }
}

impl ForceTerm for ExplicitViscosity {
    fn predict(
        &mut self,
        frame: &Frame,
        sources: &Sources,
        _matrix: &mut CsrMatrix,
        predicted: &mut [Vector],
    ) -> Result<usize, NotConverged> {
        let (dt, body) = (frame.dt, sources.body);
        self.acceleration
            .resize(frame.points.len(), Vector::zeros());
        viscosity::explicit_acceleration(
            frame,
            sources.velocity,
            self.mean,
            &mut self.acceleration,
        );
        predicted
            .par_iter_mut()
            .zip(frame.points.velocity.par_iter())
            .zip(self.acceleration.par_iter())
            .for_each(|((ustar, u), acc)| *ustar = u + dt * (acc + body));
        Ok(0)
    }
}

impl ForceTerm for ImplicitViscosity {
    fn predict(
        &mut self,
        frame: &Frame,
        sources: &Sources,
        matrix: &mut CsrMatrix,
        predicted: &mut [Vector],
    ) -> Result<usize, NotConverged> {
        let report = self.solve(frame, matrix, sources.walls, sources.body, predicted);
        if report.converged {
            Ok(report.iterations)
        } else {
            Err(NotConverged {
                residual: report.relative_residual,
            })
        }
    }
}

/// Forward-Euler viscosity where the step is within its limit, backward
/// Euler where it is longer ([`ViscosityScheme::Auto`]).
struct EitherViscosity {
    explicit: ExplicitViscosity,
    implicit: ImplicitViscosity,
    /// The explicit scheme's stable step, s.
    explicit_limit: Real,
}

impl ForceTerm for EitherViscosity {
    fn predict(
        &mut self,
        frame: &Frame,
        sources: &Sources,
        matrix: &mut CsrMatrix,
        predicted: &mut [Vector],
    ) -> Result<usize, NotConverged> {
        if frame.dt <= self.explicit_limit {
            self.explicit.predict(frame, sources, matrix, predicted)
        } else {
            self.implicit.predict(frame, sources, matrix, predicted)
        }
    }
}

/// The (∇u)ᵀ∇μ part of the viscous stress ([`viscosity::add_transposed_stress`]).
struct TransposedStress {
    /// ρ̄, kg/m³.
    mean_density: Real,
}

impl ForceTerm for TransposedStress {
    fn predict(
        &mut self,
        frame: &Frame,
        sources: &Sources,
        _matrix: &mut CsrMatrix,
        predicted: &mut [Vector],
    ) -> Result<usize, NotConverged> {
        viscosity::add_transposed_stress(frame, sources.velocity, self.mean_density, predicted);
        Ok(0)
    }
}

/// Surface tension as the continuum surface force σκ∇χ/ρ
/// ([`InterfaceTension::apply_csf`]; the jump model acts in the pressure
/// equation instead).
struct ContinuumSurfaceForce;

impl ForceTerm for ContinuumSurfaceForce {
    fn predict(
        &mut self,
        frame: &Frame,
        sources: &Sources,
        _matrix: &mut CsrMatrix,
        predicted: &mut [Vector],
    ) -> Result<usize, NotConverged> {
        sources.tension.apply_csf(frame, predicted);
        Ok(0)
    }
}

/// The printed contact angle model's tangential force at the triple line
/// ([`TripleLine::apply_force`]).
struct PrintedContactForce {
    model: ContactAngle,
    /// ρ̄, kg/m³.
    mean_density: Real,
}

impl ForceTerm for PrintedContactForce {
    fn predict(
        &mut self,
        frame: &Frame,
        sources: &Sources,
        _matrix: &mut CsrMatrix,
        predicted: &mut [Vector],
    ) -> Result<usize, NotConverged> {
        sources.triple_line.apply_force(
            &self.model,
            frame.spacing,
            self.mean_density,
            frame.dt,
            predicted,
        );
        Ok(0)
    }
}
