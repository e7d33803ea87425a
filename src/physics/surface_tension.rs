//! Surface tension at the fluid 1 – fluid 2 interface (method.md, "Surface
//! tension"; paper Eq. 8–10). Only points near the interface do any work; a
//! scene without surface tension never calls this module.
//!
//! The curvature κ = −∇·n̂ (n̂ into fluid 2, so κ > 0 where fluid 2 is convex,
//! κ = 1/R for a droplet) is evaluated at each interface point by fitting a
//! circle through the interface reference points (mean midpoints of its pairs
//! across the interface) of the interface points within twice the support
//! radius. In the continuum this is
//! the divergence of the normal field; on points, differentiating the normals
//! (or the smoothed colour) was far noisier (docs/method.md has the numbers).
//! Points near the interface that are not interface points take κ of the
//! nearest interface point. Near a contact point (the triple line, see
//! contact_angle.rs) the fit also sees the interface continued beyond the
//! wall: its reference points mirrored through the line through the contact
//! point along the normal of the wall's angle (90° without the contact angle
//! model, the wall's own line; θ_d with wall adhesion).

use crate::core::math::{Real, Vector};
use crate::core::neighbours::Neighbours;
use crate::core::operators::Operators;
use crate::core::points::{PointCloud, DISPERSED};
use crate::physics::contact_angle::TripleLine;
use crate::physics::curvature;
use crate::physics::frame::{Frame, Geometry};
use crate::physics::interface::{phase_of, InterfaceGeometry};
use crate::physics::settings::{CurvatureFit, InterfaceMean, SurfaceTension};
use crate::physics::walls::BoundaryPoint;
use rayon::prelude::*;

/// Per-point surface tension data of one step.
#[derive(Clone, Debug, Default)]
pub struct InterfaceTension {
    /// κ, 1/m, at points with a neighbour of the other fluid (0 elsewhere).
    pub curvature: Vec<Real>,
    /// σκ, Pa: the Young–Laplace jump p₂ − p₁ seen by each such point.
    pub jump: Vec<Real>,
}

impl InterfaceTension {
    /// Curvature and jump for the current interface.
    pub fn update(
        &mut self,
        surface_tension: &SurfaceTension,
        step: &Geometry,
        triple_line: Option<&TripleLine>,
    ) {
        let (geometry, operators, neighbours) = (step.interface, step.operators, step.neighbours);
        let (cloud, radius) = (step.points, step.radius);
        let n = cloud.len();
        self.curvature.resize(n, 0.0);
        self.jump.resize(n, 0.0);
        if surface_tension.curvature == CurvatureFit::Divergence {
            let kappa = divergence_of_normal(step);
            self.set(
                surface_tension.sigma,
                geometry,
                neighbours,
                operators,
                &kappa,
            );
            return;
        }
        // κ at interface points from the fit through the interface reference
        // points within twice the support radius.
        let fitted: Vec<Option<Real>> = (0..n)
            .into_par_iter()
            .map(|i| {
                if !geometry.is_interface_point[i] {
                    return None;
                }
                let x = cloud.position[i];
                // Where the interface meets a wall: continued beyond it at the
                // contact angle.
                let mirrors = triple_line.map_or(Vec::new(), |t| t.mirrors_near(x, 3.0 * radius));
                curvature::curvature(step, i, &mirrors, surface_tension.curvature)
            })
            .collect();
        self.set(
            surface_tension.sigma,
            geometry,
            neighbours,
            operators,
            &fitted,
        );
    }

    /// κ and σκ at every point with a neighbour of the other fluid: its own
    /// κ in `fitted`, or that of the nearest neighbour that has one.
    fn set(
        &mut self,
        sigma: Real,
        geometry: &InterfaceGeometry,
        neighbours: &Neighbours,
        operators: &Operators,
        fitted: &[Option<Real>],
    ) {
        let n = fitted.len();
        self.curvature
            .par_iter_mut()
            .zip(self.jump.par_iter_mut())
            .enumerate()
            .for_each(|(i, (kappa, jump))| {
                *kappa = 0.0;
                *jump = 0.0;
                if !geometry.fraction.has_pairs_across(i) {
                    return;
                }
                let nbrs = neighbours.of(i);
                let value = fitted[i].or_else(|| {
                    let start = neighbours.offsets[i] as usize;
                    let mut best = (Real::INFINITY, None);
                    for (k, &j) in nbrs.iter().enumerate() {
                        let j = j as usize;
                        if j < n {
                            if let Some(kj) = fitted[j] {
                                let d = operators.separation[start + k].norm_squared();
                                if d < best.0 {
                                    best = (d, Some(kj));
                                }
                            }
                        }
                    }
                    best.1
                });
                if let Some(k) = value {
                    *kappa = k;
                    *jump = sigma * k;
                }
            });
    }

    /// The jump J_ij = p_j − p_i that the interface puts between point i and
    /// its neighbour j (point or boundary point) where their segment crosses
    /// it: ±σ((1 − c)κ_i + cκ_j) across the interface, 0 within one fluid,
    /// with c = `mean`.crossing(`theta`) the fraction of the way from i at
    /// which the pair coefficient places the interface
    /// ([`InterfaceMean::crossing`]: θ, floored next to the denser point,
    /// for the sharp mean; ½ for the others and where no plane cuts the
    /// pair). κ_i and κ_j stand for the curvature at the two points' feet on
    /// the interface, so that this is σκ where the pair crosses.
    #[inline]
    pub fn pair_jump(
        &self,
        cloud: &PointCloud,
        boundary: &[BoundaryPoint],
        i: usize,
        j: usize,
        mean: InterfaceMean,
        theta: Real,
    ) -> Real {
        let c = mean.crossing(theta);
        let n = cloud.len();
        let (phase_j, jump_j) = if j < n {
            (cloud.phase[j], self.jump[j])
        } else {
            let s = boundary[j - n].source as usize;
            (cloud.phase[s], self.jump[s])
        };
        let phase_i = cloud.phase[i];
        if phase_i == phase_j {
            return 0.0;
        }
        let jump = (1.0 - c) * self.jump[i] + c * jump_j;
        if phase_j == DISPERSED {
            jump
        } else {
            -jump
        }
    }

    /// Applies the continuum surface force per unit mass, σκ∇χ/ρ_i (zero away
    /// from the interface), for the frame's Δt, to `velocity`.
    pub fn apply_csf(&self, frame: &Frame, velocity: &mut [Vector]) {
        let (operators, neighbours) = (frame.operators, frame.neighbours);
        let (cloud, boundary, dt) = (frame.points, frame.boundary, frame.dt);
        velocity.par_iter_mut().enumerate().for_each(|(i, u)| {
            if self.jump[i] == 0.0 {
                return;
            }
            let chi_i = (cloud.phase[i] == DISPERSED) as u8 as Real;
            let gradient = operators.gradient_at(neighbours, i, |j| {
                (phase_of(cloud, boundary, j) == DISPERSED) as u8 as Real - chi_i
            });
            *u += dt * self.jump[i] * gradient / cloud.density[i];
        });
    }
}

/// κ = −∇·n̂ with n̂ = ∇χ/|∇χ| (the paper's Eq. 10; χ the indicator of fluid
/// 2, whose gradient is the paper's ∇ρ/ρ_diff up to its sign), both by Eq. 5,
/// at every point with a neighbour of the other fluid. The divergence takes
/// only neighbours that have a normal; a boundary point or a point without
/// one counts as having i's.
fn divergence_of_normal(step: &Geometry) -> Vec<Option<Real>> {
    let (geometry, operators, neighbours) = (step.interface, step.operators, step.neighbours);
    let (cloud, boundary) = (step.points, step.boundary);
    let n = cloud.len();
    let indicator = |j: usize| (phase_of(cloud, boundary, j) == DISPERSED) as u8 as Real;
    let normals: Vec<Option<Vector>> = (0..n)
        .into_par_iter()
        .map(|i| {
            if !geometry.fraction.has_pairs_across(i) {
                return None;
            }
            let chi_i = indicator(i);
            let g = operators.gradient_at(neighbours, i, |j| indicator(j) - chi_i);
            let length = g.norm();
            (length > 0.0).then(|| g / length)
        })
        .collect();
    (0..n)
        .into_par_iter()
        .map(|i| {
            let n_i = normals[i]?;
            let gradient = operators.vector_gradient_at(neighbours, i, |j| {
                normals
                    .get(j)
                    .copied()
                    .flatten()
                    .map_or(Vector::zeros(), |n_j| n_j - n_i)
            });
            let kappa = -gradient.trace();
            kappa.is_finite().then_some(kappa)
        })
        .collect()
}
