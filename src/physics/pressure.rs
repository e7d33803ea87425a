//! The variable-density pressure Poisson equation (Eq. 3) and the velocity
//! correction.
//!
//! For fluid point i, with Eq. 6 on the left and Eq. 5 for the divergence:
//!
//! ```text
//! 2d Σ_j L_ij φ_ij (p_j − p_i) / Σ_j L_ij |x_ij|² = ⟨∇·u*⟩_i / Δt,   φ_ij = mean(1/ρ_i, 1/ρ_j)
//! ```
//!
//! A boundary neighbour b carries p_b = p_s + q_b (the Neumann condition of
//! the projection, see [`crate::physics::boundary`]), so its coefficient lands on its source point's column
//! and q_b moves to the right-hand side. Closed and periodic boxes leave the
//! level of p free: a weak pull of every row towards the previous pressure fixes it.
//!
//! The correction uses the same pair coefficient:
//! ∇p/ρ|_i = B_i Σ_j W_ij x_ij φ_ij (p_j − p_i), except at the denser fluid's
//! points next to the interface, whose gradient takes the pair coefficient's
//! rule for the normal part only (`PressureGradient::denser_side`). With the sharp
//! pair coefficient of [`crate::physics::interface`], a fluid at rest under gravity with
//! a flat interface is in discrete balance to round-off either way.

use crate::core::math::{Matrix, Real, Vector};
use crate::core::neighbours::Neighbours;
use crate::core::operators::renormalisation_tensor;
use crate::core::points::{fluid_index, PointCloud, DISPERSED};
use crate::numerics::linear_solver::{BiCgStab, CsrMatrix, PreconditionerKind, SolveReport};
use crate::numerics::multigrid::Hierarchy;
use crate::physics::boundary::fill_pressure_offsets;
use crate::physics::frame::Frame;
use crate::physics::interface::{density_of, phase_of};
use crate::physics::settings::{
    InterfaceMean, Numerics, PressureGuess, SurfaceTension, SurfaceTensionModel,
};
use crate::physics::surface_tension::InterfaceTension;
use crate::physics::walls::BoundaryPoint;
use rayon::prelude::*;
use std::sync::Arc;

/// Weight of the pull towards the previous pressure that fixes the pressure
/// level, relative to the mean diagonal of the pressure matrix.
pub const LEVEL_PULL: Real = 1e-8;

/// A multigrid setup costs about as much as this many iterations of the
/// pressure solve (`ppe_lab`-style timing on the rising bubble at 2·10⁴ and
/// 2·10⁵ points: 5–7), so a hierarchy is kept until the iterations it costs
/// beyond the fewest it has needed add up to as many.
pub const REBUILD_AFTER_EXTRA_ITERATIONS: usize = 6;

/// The multigrid hierarchy of the pressure solve and when to build it anew.
/// Part of a run's state, so that a restored run repeats its steps bit for bit.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HierarchyReuse {
    hierarchy: Option<Arc<Hierarchy>>,
    /// The fewest iterations a solve with it has taken.
    fewest_iterations: usize,
    /// Iterations beyond `fewest_iterations`, summed over the later solves.
    extra_iterations: usize,
}

impl HierarchyReuse {
    /// The hierarchy to reuse for a matrix of `rows` rows, if any is due.
    fn reusable(&self, rows: usize) -> Option<&Arc<Hierarchy>> {
        self.hierarchy
            .as_ref()
            .filter(|h| h.fine_rows() == rows)
            .filter(|_| self.extra_iterations < REBUILD_AFTER_EXTRA_ITERATIONS)
    }

    fn built(&mut self, hierarchy: Arc<Hierarchy>, iterations: usize) {
        *self = HierarchyReuse {
            hierarchy: Some(hierarchy),
            fewest_iterations: iterations,
            extra_iterations: 0,
        };
    }

    fn reused(&mut self, iterations: usize) {
        self.fewest_iterations = self.fewest_iterations.min(iterations);
        self.extra_iterations += iterations - self.fewest_iterations;
    }
}

/// Assembles and solves the pressure equation; keeps its storage between
/// steps (the matrix buffer is the caller's, shared with the implicit
/// viscous solve).
#[derive(Default)]
pub struct PressureSolver {
    rhs: Vec<Real>,
    solution: Vec<Real>,
    /// q_b of each boundary point this step (p_b = p_s + q_b), Pa.
    boundary_offset: Vec<Real>,
    solver: BiCgStab,
    /// The multigrid hierarchy kept between solves.
    pub hierarchy: HierarchyReuse,
    /// Wall time of the last solve's multigrid setup, s (None when it reused one).
    pub last_setup: Option<Real>,
}

/// The right-hand side of one pressure solve besides the frame.
#[derive(Clone, Copy)]
pub struct Sources<'a> {
    /// The predicted velocities u* of fluid then boundary points, as the
    /// divergence sees them, m/s.
    pub velocity: &'a [Vector],
    /// g + a, m/s² (the boundary points' Neumann offsets).
    pub body: Vector,
    /// Surface tension's terms, in scenes with it.
    pub surface: Option<SurfaceTerms<'a>>,
    /// Each fluid's uniform divergence source that keeps its volume, 1/s
    /// (see [`crate::physics::volume`]).
    pub volume_source: Option<[Real; 2]>,
}

/// The pair coefficient φ_ij for 1/ρ.
#[inline]
fn inverse_density_mean(mean: InterfaceMean, rho_i: Real, rho_j: Real, theta: Real) -> Real {
    mean.pair(1.0 / rho_i, 1.0 / rho_j, theta)
}

impl PressureSolver {
    /// Solves for the new pressure, warm-started from the frame's, in
    /// `matrix` (a buffer the caller owns); where it converged,
    /// [`PressureSolver::store`] writes it to the points.
    pub fn solve(
        &mut self,
        frame: &Frame,
        matrix: &mut CsrMatrix,
        sources: &Sources,
        numerics: &Numerics,
    ) -> SolveReport {
        let (neighbours, cloud, boundary) = (frame.neighbours, frame.points, frame.boundary);
        let (body, surface) = (sources.body, sources.surface);
        let n = cloud.len();
        if n == 0 {
            return SolveReport {
                iterations: 0,
                relative_residual: 0.0,
                converged: true,
            };
        }
        fill_pressure_offsets(boundary, &cloud.density, &body, &mut self.boundary_offset);
        self.assemble(frame, matrix, sources, numerics.pressure_mean);
        let guess = |solution: &mut Vec<Real>| {
            solution.clear();
            solution.extend_from_slice(&cloud.pressure);
            if let Some(surface) = surface {
                surface.apply_guess(neighbours, cloud, solution);
            }
        };
        guess(&mut self.solution);
        // Scale for an all-zero right-hand side: the pressure differences present.
        let p_max = cloud.pressure.iter().map(|p| p.abs()).fold(0.0, Real::max);
        let q_max = self
            .boundary_offset
            .iter()
            .map(|q| q.abs())
            .fold(0.0, Real::max);
        let scale = matrix.diagonal.iter().map(|d| d.abs()).sum::<Real>() / n as Real
            * (p_max + q_max).max(1e-30);
        let mut report = self.solve_with_hierarchy(matrix, scale, numerics, true);
        if !report.converged && self.last_setup.is_none() {
            // A hierarchy of earlier steps that no longer serves: build it anew.
            guess(&mut self.solution);
            report = report.then(self.solve_with_hierarchy(matrix, scale, numerics, false));
        }
        let at_rest = cloud.pressure.iter().all(|&p| p == 0.0);
        // Starting from p = 0 (rest), the pull towards the previous pressure is
        // felt at the level ε·p: solve once more, pulling towards the first solution.
        if report.converged && at_rest {
            let mean_diagonal = matrix.diagonal.iter().map(|d| d.abs()).sum::<Real>() / n as Real;
            let pull = LEVEL_PULL * mean_diagonal / (1.0 + LEVEL_PULL);
            for i in 0..n {
                self.rhs[i] += pull * self.solution[i];
            }
            report = report.then(self.iterate(matrix, scale, numerics));
        }
        self.solver.release();
        if report.converged && !at_rest {
            // The pull holds the level only weakly against the discrete
            // system's incompatibility: keep the mean pressure where it was.
            let previous_mean = cloud.pressure.iter().sum::<Real>() / n as Real;
            let shift = self.solution.iter().sum::<Real>() / n as Real - previous_mean;
            self.solution.iter_mut().for_each(|s| *s -= shift);
        }
        report
    }

    /// BiCGSTAB on `matrix` from `self.solution`, with the preconditioner as prepared.
    fn iterate(&mut self, matrix: &CsrMatrix, scale: Real, numerics: &Numerics) -> SolveReport {
        self.solver.solve_prepared(
            matrix,
            &self.rhs,
            &mut self.solution,
            numerics.ppe_tolerance,
            scale,
            numerics.ppe_max_iterations,
        )
    }

    /// One solve from `self.solution`, with the kept multigrid hierarchy
    /// where `reuse` allows and one is due, else with a new one.
    fn solve_with_hierarchy(
        &mut self,
        matrix: &CsrMatrix,
        scale: Real,
        numerics: &Numerics,
        reuse: bool,
    ) -> SolveReport {
        let preconditioner = &mut self.solver.preconditioner;
        let multigrid = preconditioner.kind == PreconditionerKind::Multigrid;
        let reusable = (reuse && multigrid)
            .then(|| self.hierarchy.reusable(matrix.rows()))
            .flatten();
        let reused = reusable.is_some_and(|h| preconditioner.multigrid.reuse(matrix, h));
        self.last_setup = (!reused).then(|| {
            let start = std::time::Instant::now();
            preconditioner.factor(matrix);
            start.elapsed().as_secs_f64()
        });
        let report = self.iterate(matrix, scale, numerics);
        if multigrid {
            if reused {
                self.hierarchy.reused(report.iterations);
            } else {
                let built = Arc::clone(self.solver.preconditioner.multigrid.hierarchy());
                self.hierarchy.built(built, report.iterations);
            }
        }
        report
    }

    /// The right-hand side of the last solve.
    pub fn rhs(&self) -> &[Real] {
        &self.rhs
    }

    /// Writes the pressure of the last converged solve to `pressure`, Pa.
    pub fn store(&self, pressure: &mut [Real]) {
        pressure.copy_from_slice(&self.solution);
    }

    fn assemble(
        &mut self,
        frame: &Frame,
        matrix: &mut CsrMatrix,
        sources: &Sources,
        mean: InterfaceMean,
    ) {
        let (operators, neighbours) = (frame.operators, frame.neighbours);
        let (cloud, boundary, dt) = (frame.points, frame.boundary, frame.dt);
        let fraction = &frame.interface.fraction;
        let (velocity, volume_source) = (sources.velocity, sources.volume_source);
        let jump = sources.surface.and_then(|s| s.jump_in_equation());
        let n = cloud.len();
        let offsets = &self.boundary_offset;
        matrix.fill_neighbour_rows(neighbours, &mut self.rhs, |i, cols, vals| {
            let start = neighbours.offsets[i] as usize;
            let rho_i = cloud.density[i];
            let scale = operators.laplacian_scale[i];
            let ui = velocity[i];
            let divergence = operators
                .vector_gradient_at(neighbours, i, |j| velocity[j] - ui)
                .trace();
            // Rows hold −⟨∇·(φ∇p)⟩ so the diagonal is positive.
            let mut b = -divergence / dt;
            // The projection then sets ∇·u to the fluid's volume source (volume.rs).
            if let Some(source) = volume_source {
                b += source[fluid_index(cloud.phase[i])] / dt;
            }
            let mut d = 0.0;
            cols[0] = i as u32;
            for (k, &j) in neighbours.of(i).iter().enumerate() {
                let j = j as usize;
                let c = scale
                    * operators.laplacian_weight[start + k]
                    * inverse_density_mean(
                        mean,
                        rho_i,
                        density_of(cloud, boundary, j),
                        fraction.get(i, k),
                    );
                d += c;
                if j < n {
                    cols[k + 1] = j as u32;
                } else {
                    cols[k + 1] = boundary[j - n].source;
                    b += c * offsets[j - n];
                }
                if let Some(jump) = jump {
                    // p_j − p_i − J_ij across the interface (Young–Laplace).
                    b -= c * jump.pair_jump(cloud, boundary, i, j, mean, fraction.get(i, k));
                }
                vals[k + 1] = -c;
            }
            vals[0] = d;
            b
        });
        // Fix the pressure level, which closed and periodic boxes leave free,
        // by a weak pull of every row towards the previous pressure:
        // (A + εD̄) p = b + εD̄ pⁿ with ε = LEVEL_PULL. Every point keeps its own
        // mass balance, and the small incompatibility of the discrete system
        // is spread over all rows. Pinning one point instead drops that
        // point's mass balance; its neighbourhood then compresses without
        // bound (measured in the Taylor–Green vortex).
        let m = matrix;
        let mean_diagonal = m.diagonal.iter().map(|d| d.abs()).sum::<Real>() / n.max(1) as Real;
        let pull = LEVEL_PULL * mean_diagonal;
        for i in 0..n {
            m.values[m.offsets[i] as usize] += pull;
            m.diagonal[i] += pull;
            self.rhs[i] += pull * cloud.pressure[i];
        }
    }

    /// u ← u − Δt ∇p/ρ for every fluid point, with the pair coefficient of
    /// the solve and the frame's (new) pressure.
    pub fn correct(
        &self,
        frame: &Frame,
        mean: InterfaceMean,
        surface: Option<SurfaceTerms>,
        velocity: &mut [Vector],
    ) {
        let gradient = PressureGradient {
            frame: *frame,
            boundary_offset: &self.boundary_offset,
            mean,
            jump: surface.and_then(|s| s.jump_in_equation()),
        };
        let (fraction, normal) = (&frame.interface.fraction, &frame.interface.normal);
        let dt = frame.dt;
        velocity.par_iter_mut().enumerate().for_each(|(i, u)| {
            // Where the interface's plane is known (θ of the pairs across).
            let denser = if fraction.has_pairs_across(i) && normal[i].norm_squared() > 0.0 {
                gradient.denser_side(i)
            } else {
                None
            };
            *u -= dt * denser.unwrap_or_else(|| gradient.acceleration(i));
        });
    }
}

/// ∇p/ρ of one step as the correction takes it: the boundary points'
/// pressures p_b = p_s + q_b, the pair coefficient and, with `jump`, the
/// Young–Laplace jump taken out of each pair across the interface.
struct PressureGradient<'a> {
    frame: Frame<'a>,
    boundary_offset: &'a [Real],
    mean: InterfaceMean,
    jump: Option<&'a InterfaceTension>,
}

impl PressureGradient<'_> {
    /// ∇p/ρ at fluid point i, m/s².
    #[inline]
    fn acceleration(&self, i: usize) -> Vector {
        let (operators, neighbours) = (self.frame.operators, self.frame.neighbours);
        let (cloud, boundary) = (self.frame.points, self.frame.boundary);
        let (boundary_offset, mean, jump) = (self.boundary_offset, self.mean, self.jump);
        let fraction = &self.frame.interface.fraction;
        let p_i = cloud.pressure[i];
        let rho_i = cloud.density[i];
        let start = neighbours.offsets[i] as usize;
        operators.pair_gradient_at(neighbours, i, |pair, j| {
            let theta = fraction.get(i, pair - start);
            let surface = jump.map_or(0.0, |t| t.pair_jump(cloud, boundary, i, j, mean, theta));
            (neighbour_pressure(cloud, boundary, boundary_offset, j) - p_i - surface)
                * inverse_density_mean(mean, rho_i, density_of(cloud, boundary, j), theta)
        })
    }
}

/// p of point or boundary point `j`, Pa: a boundary point carries its
/// source's pressure plus the Neumann offset q_b.
#[inline]
fn neighbour_pressure(
    cloud: &PointCloud,
    boundary: &[BoundaryPoint],
    boundary_offset: &[Real],
    j: usize,
) -> Real {
    let n = cloud.len();
    if j < n {
        cloud.pressure[j]
    } else {
        cloud.pressure[boundary[j - n].source as usize] + boundary_offset[j - n]
    }
}

impl PressureGradient<'_> {
    /// ∇p/ρ at a point of the denser fluid next to the interface: the weighted
    /// least-squares gradient in which a pair across the interface stands for
    /// the point where it crosses, stretched beyond it by the lighter fluid's
    /// share, e_ij = (ρ̄_ij/ρ_i) x_ij with ρ̄_ij = θρ_i + (1 − θ)ρ_j, and
    /// carries p_j − J_ij with the jump where it crosses: the normal
    /// acceleration is continuous across the interface (the sharp pair
    /// coefficient's rule), and the tangential pressure gradient is the denser
    /// side's where the lighter fluid's pressure is uniform along the
    /// interface (as the density ratio grows; at ratio 10 the tangential
    /// stretch is longer than that by (1 − θ)/10 of the pair's). Exact for the
    /// hydrostatic pressure of a flat interface where the θ floor
    /// (interface::DENSER_SIDE_MIN) is not reached.
    fn denser_side(&self, i: usize) -> Option<Vector> {
        let (operators, neighbours) = (self.frame.operators, self.frame.neighbours);
        let (cloud, boundary) = (self.frame.points, self.frame.boundary);
        let (boundary_offset, jump) = (self.boundary_offset, self.jump);
        let fraction = &self.frame.interface.fraction;
        let rho_i = cloud.density[i];
        let phase = cloud.phase[i];
        let p_i = cloud.pressure[i];
        let start = neighbours.offsets[i] as usize;
        let mut moment = Matrix::zeros();
        let mut sum = Vector::zeros();
        let mut denser = false;
        for (k, &j) in neighbours.of(i).iter().enumerate() {
            let j = j as usize;
            let w = operators.weight[start + k];
            let x = operators.separation[start + k];
            let p_j = neighbour_pressure(cloud, boundary, boundary_offset, j);
            let theta = fraction.get(i, k);
            let surface = jump.map_or(0.0, |t| {
                t.pair_jump(cloud, boundary, i, j, self.mean, theta)
            });
            let e = if phase_of(cloud, boundary, j) != phase {
                let rho_j = density_of(cloud, boundary, j);
                if rho_j >= rho_i {
                    return None;
                }
                denser = true;
                let rho_pair = theta * rho_i + (1.0 - theta) * rho_j;
                (rho_pair / rho_i) * x
            } else {
                x
            };
            moment += w * e * e.transpose();
            sum += w * (p_j - p_i - surface) * e;
        }
        if !denser {
            return None;
        }
        let (inverse, regularised) = renormalisation_tensor(&moment);
        (!regularised).then(|| inverse * sum / rho_i)
    }
}

/// What surface tension brings to the pressure solve.
#[derive(Clone, Copy)]
pub struct SurfaceTerms<'a> {
    /// Curvature and jumps of this step.
    pub tension: &'a InterfaceTension,
    /// The model's settings.
    pub settings: SurfaceTension,
    /// δr, m (for the printed guess).
    pub spacing: Real,
}

impl<'a> SurfaceTerms<'a> {
    /// The jumps, when the model puts them in the pressure equation.
    fn jump_in_equation(self) -> Option<&'a InterfaceTension> {
        (self.settings.model == SurfaceTensionModel::Jump).then_some(self.tension)
    }

    /// The initial guess at interface points of fluid 2 (method.md: selectable).
    fn apply_guess(self, neighbours: &Neighbours, cloud: &PointCloud, guess: &mut [Real]) {
        if self.settings.initial_guess == PressureGuess::None {
            return;
        }
        let n = cloud.len();
        for (i, guess_i) in guess.iter_mut().enumerate() {
            if cloud.phase[i] != DISPERSED || self.tension.jump[i] == 0.0 {
                continue;
            }
            match self.settings.initial_guess {
                PressureGuess::None => {}
                PressureGuess::Printed => {
                    *guess_i += self.settings.sigma * self.spacing / cloud.density[i]
                }
                PressureGuess::YoungLaplace => {
                    let (sum, count) = neighbours
                        .of(i)
                        .iter()
                        .map(|&j| j as usize)
                        .filter(|&j| j < n && cloud.phase[j] != DISPERSED)
                        .fold((0.0, 0usize), |(s, c), j| (s + cloud.pressure[j], c + 1));
                    if count > 0 {
                        *guess_i = sum / count as Real + self.tension.jump[i];
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hierarchy_is_kept_until_its_extra_iterations_pay_for_a_setup() {
        let mut reuse = HierarchyReuse::default();
        assert!(reuse.reusable(10).is_none(), "none built yet");
        reuse.built(Arc::new(Hierarchy::default()), 9);
        // Hierarchy::default() was built for 0 rows.
        assert!(reuse.reusable(10).is_none(), "other rows");
        assert!(reuse.reusable(0).is_some());
        // Fewer iterations lower the mark; then each solve above it adds up.
        for iterations in [5, 6, 5, 7, 6] {
            assert!(reuse.reusable(0).is_some());
            reuse.reused(iterations);
        }
        // 0 + 1 + 0 + 2 + 1 = 4 extra iterations: still kept.
        assert!(reuse.reusable(0).is_some());
        reuse.reused(7);
        assert_eq!(reuse.extra_iterations, REBUILD_AFTER_EXTRA_ITERATIONS);
        assert!(reuse.reusable(0).is_none(), "due for a new one");
    }
}
