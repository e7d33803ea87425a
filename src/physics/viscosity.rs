//! The viscous term of the prediction: (1/ρ)∇·(μ∇u) by Eq. 6 (Eq. 2 as
//! printed), and with `numerics.viscous_stress = "full"` the rest of the
//! stress ∇·(μ(∇u + ∇uᵀ)), (∇u)ᵀ∇μ, where the viscosity jumps.

use crate::core::math::{Matrix, Real, Vector, DIM};
use crate::core::points::PointCloud;
use crate::numerics::linear_solver::{BiCgStab, CsrMatrix, SolveReport};
use crate::physics::boundary::velocity_map;
use crate::physics::frame::Frame;
use crate::physics::interface::own_point;
use crate::physics::settings::{InterfaceMean, Numerics, Physics};
use crate::physics::walls::{BoundaryPoint, Walls};
use rayon::prelude::*;

/// μ of point or boundary point `j` (a boundary point takes its source's).
#[inline]
fn viscosity_of(cloud: &PointCloud, boundary: &[BoundaryPoint], j: usize) -> Real {
    cloud.viscosity[own_point(cloud, boundary, j)]
}

/// Explicit viscous acceleration (1/ρ_i)⟨∇·(μ∇u)⟩_i, m/s², into `out`.
/// `velocity` holds fluid then boundary point velocities.
pub fn explicit_acceleration(
    frame: &Frame,
    velocity: &[Vector],
    mean: InterfaceMean,
    out: &mut [Vector],
) {
    let (operators, neighbours) = (frame.operators, frame.neighbours);
    let (cloud, boundary) = (frame.points, frame.boundary);
    let fraction = &frame.interface.fraction;
    out.par_iter_mut().enumerate().for_each(|(i, acc)| {
        let mu_i = cloud.viscosity[i];
        let ui = velocity[i];
        let start = neighbours.offsets[i] as usize;
        let lap = operators.pair_laplacian_at(neighbours, i, Vector::zeros(), |pair, j| {
            (velocity[j] - ui)
                * mean.pair(
                    mu_i,
                    viscosity_of(cloud, boundary, j),
                    fraction.get(i, pair - start),
                )
        });
        *acc = lap / cloud.density[i];
    });
}

/// The largest explicit stiffness Δt |∇μ|/(ρ̄ δr) of the transposed stress at
/// a point; beyond it the term is scaled down to it. With the mean density ρ̄
/// it is a guard that the Hysing cases do not reach; with a point's own
/// density the light fluid's points went far beyond it and blew up
/// (docs/method.md, "Viscous stress where μ jumps").
pub const STIFFNESS_LIMIT: Real = 1.0;

/// The rest of the viscous stress where μ varies: ∇·(μ(∇u + ∇uᵀ)) =
/// ∇·(μ∇u) + (∇u)ᵀ∇μ for ∇·u = 0. The term lives on the interface (∇μ is
/// zero elsewhere), a surface force spread over the rows of both fluids next
/// to it; each row takes it with the mean density ρ̄ = (ρ₁ + ρ₂)/2 (the
/// density scaling of Brackbill's CSF), so that the lighter fluid's rows are
/// not driven by ρ₂/ρ₁ times the heavier's acceleration. Adds
/// Δt (∇u)ᵀ∇μ/ρ̄, both gradients by Eq. 5, to `out` at the points with a
/// neighbour of the other fluid (the run includes it only when the fluids'
/// viscosities differ), scaled down where it would be stiffer than
/// [`STIFFNESS_LIMIT`]. `velocity` holds fluid then boundary point velocities.
pub fn add_transposed_stress(
    frame: &Frame,
    velocity: &[Vector],
    mean_density: Real,
    out: &mut [Vector],
) {
    let (operators, neighbours) = (frame.operators, frame.neighbours);
    let (cloud, boundary) = (frame.points, frame.boundary);
    let fraction = &frame.interface.fraction;
    let (dt, spacing) = (frame.dt, frame.spacing);
    out.par_iter_mut().enumerate().for_each(|(i, u)| {
        if !fraction.has_pairs_across(i) {
            return;
        }
        let mu_i = cloud.viscosity[i];
        let ui = velocity[i];
        let grad_u = operators.vector_gradient_at(neighbours, i, |j| velocity[j] - ui);
        let grad_mu =
            operators.gradient_at(neighbours, i, |j| viscosity_of(cloud, boundary, j) - mu_i);
        let stiffness = dt * grad_mu.norm() / (mean_density * spacing);
        let scale = (STIFFNESS_LIMIT / stiffness).min(1.0);
        *u += scale * dt * grad_u.transpose() * grad_mu / mean_density;
    });
}

/// The explicit scheme's stable step, Δt ≤ viscous_number·δr²/max(μ/ρ), s
/// (infinite for inviscid fluids).
pub fn explicit_time_step_limit(physics: &Physics, numerics: &Numerics) -> Real {
    let kinematic = physics
        .fluids
        .iter()
        .map(|f| f.viscosity / f.density)
        .fold(0.0, Real::max);
    if kinematic > 0.0 {
        numerics.viscous_number * numerics.particle_spacing.powi(2) / kinematic
    } else {
        Real::INFINITY
    }
}

/// Backward-Euler viscosity: (I − Δt/ρ ∇·(μ∇))u* = uⁿ + Δt (g + a), one solve per component.
pub struct ImplicitViscosity {
    /// Interface average of μ.
    mean: InterfaceMean,
    /// Relative residual at which each solve stops.
    tolerance: Real,
    /// Iteration cap of each solve.
    max_iterations: usize,
    rhs: Vec<Real>,
    component: Vec<Real>,
    solver: BiCgStab,
}

impl ImplicitViscosity {
    /// The solver with the run's interface mean and the pressure solve's
    /// tolerance and iteration cap.
    pub fn new(numerics: &Numerics) -> Self {
        // The viscous matrix is diagonally dominant: Jacobi scaling is the
        // cheapest per step (cheaper than block ILU(0) and multigrid, by
        // `mpldd profile`).
        let mut solver = BiCgStab::default();
        solver.preconditioner.kind = crate::numerics::linear_solver::PreconditionerKind::Jacobi;
        ImplicitViscosity {
            mean: numerics.viscosity_mean,
            tolerance: numerics.ppe_tolerance,
            max_iterations: numerics.ppe_max_iterations,
            rhs: Vec::new(),
            component: Vec::new(),
            solver,
        }
    }

    /// Solves for the predicted velocity `out` with body acceleration `body`
    /// (m/s²), in `matrix` (a buffer the caller owns). Free-slip couplings
    /// between components (walls not aligned with an axis) are lagged to uⁿ.
    pub fn solve(
        &mut self,
        frame: &Frame,
        matrix: &mut CsrMatrix,
        walls: &Walls,
        body: Vector,
        out: &mut [Vector],
    ) -> SolveReport {
        let (cloud, boundary) = (frame.points, frame.boundary);
        let (tolerance, max_iterations) = (self.tolerance, self.max_iterations);
        let mut total = SolveReport {
            iterations: 0,
            relative_residual: 0.0,
            converged: true,
        };
        let maps: Vec<(Matrix, Vector)> = (0..boundary.len())
            .map(|k| velocity_map(walls, boundary, k))
            .collect();
        for axis in 0..DIM {
            self.assemble(matrix, &maps, frame, body, axis);
            self.component.clear();
            self.component
                .extend(cloud.velocity.iter().map(|u| u[axis]));
            let scale = cloud
                .velocity
                .iter()
                .map(|u| u.norm())
                .fold(0.0, Real::max)
                .max(1e-30);
            let report = self.solver.solve(
                matrix,
                &self.rhs,
                &mut self.component,
                tolerance,
                scale,
                max_iterations,
            );
            total.iterations += report.iterations;
            total.relative_residual = total.relative_residual.max(report.relative_residual);
            total.converged &= report.converged;
            for (u, c) in out.iter_mut().zip(&self.component) {
                u[axis] = *c;
            }
        }
        self.solver.release();
        total
    }

    fn assemble(
        &mut self,
        matrix: &mut CsrMatrix,
        maps: &[(Matrix, Vector)],
        frame: &Frame,
        body: Vector,
        axis: usize,
    ) {
        let (operators, neighbours) = (frame.operators, frame.neighbours);
        let (cloud, boundary, dt) = (frame.points, frame.boundary, frame.dt);
        let (fraction, mean) = (&frame.interface.fraction, self.mean);
        let n = cloud.len();
        matrix.fill_neighbour_rows(neighbours, &mut self.rhs, |i, cols, vals| {
            let factor = dt / cloud.density[i] * operators.laplacian_scale[i];
            let start = neighbours.offsets[i] as usize;
            let mu_i = cloud.viscosity[i];
            let mut b = cloud.velocity[i][axis] + dt * body[axis];
            let mut d = 1.0;
            cols[0] = i as u32;
            for (k, &j) in neighbours.of(i).iter().enumerate() {
                let j = j as usize;
                let c = factor
                    * operators.laplacian_weight[start + k]
                    * mean.pair(mu_i, viscosity_of(cloud, boundary, j), fraction.get(i, k));
                d += c;
                if j < n {
                    cols[k + 1] = j as u32;
                    vals[k + 1] = -c;
                } else {
                    let s = boundary[j - n].source as usize;
                    // u_b = R u_s + c: its same-axis factor R_aa is implicit on the
                    // source's column, the rest (other axes, wall velocity) lagged to uⁿ.
                    let (r, shift) = &maps[j - n];
                    let same_axis = r[(axis, axis)];
                    cols[k + 1] = s as u32;
                    vals[k + 1] = -c * same_axis;
                    let lagged =
                        (r * cloud.velocity[s] + shift)[axis] - same_axis * cloud.velocity[s][axis];
                    b += c * lagged;
                }
            }
            vals[0] = d;
            b
        });
    }
}
