//! Particle shifting: keeps the point cloud regular (Fickian shifting,
//! δx = −A r_s² ∇C with C the weight sum normalised by a perfect lattice's),
//! tangential to the interface so that no point changes phase and the
//! interface stays sharp (except towards a gap that opened between the
//! fluids), and towards a wall no nearer than half a spacing.

use crate::core::domain::Domain;
use crate::core::kernel::{weight, weight_derivative};
use crate::core::math::{Real, Vector, DIM};
use crate::core::points::DISPERSED;
use crate::physics::frame::Geometry;
use crate::physics::walls::BoundaryPoint;
use rayon::prelude::*;

/// Largest shift per step as a fraction of δr.
pub const MAX_SHIFT: Real = 0.05;

/// Distance to the nearest point of the other fluid, in δr, beyond which a
/// point near the interface may shift towards it (docs/method.md, "Particle
/// shifting": nearer lets the interface rows creep together, further leaves
/// the gaps behind a rising bubble).
pub const GAP: Real = 1.3;

/// The nearest a shift brings a point to a wall, in δr.
pub const WALL_GAP: Real = 0.5;

/// Σ_j W_ij of a point inside a perfect square lattice of spacing `spacing`.
pub fn lattice_weight_sum(spacing: Real, radius: Real) -> Real {
    let reach = (radius / spacing).ceil() as i64;
    let mut sum = 0.0;
    let mut index = [-reach; DIM];
    loop {
        let mut x = Vector::zeros();
        for a in 0..DIM {
            x[a] = index[a] as Real * spacing;
        }
        let r = x.norm();
        if r > 0.0 {
            sum += weight(r, radius);
        }
        let mut a = 0;
        loop {
            if a == DIM {
                return sum;
            }
            index[a] += 1;
            if index[a] > reach {
                index[a] = -reach;
                a += 1;
            } else {
                break;
            }
        }
    }
}

/// Particle shifting of a run: the lattice's weight sum it normalises by,
/// and the shifts of the step.
pub struct Shifting {
    lattice_weight_sum: Real,
    shift: Vec<Vector>,
}

impl Shifting {
    /// Shifting for points of spacing `spacing` with support radius `radius`, m.
    pub fn new(spacing: Real, radius: Real) -> Shifting {
        Shifting {
            lattice_weight_sum: lattice_weight_sum(spacing, radius),
            shift: Vec::new(),
        }
    }

    /// Σ_j W_ij of a point inside a perfect lattice (see [`lattice_weight_sum`]).
    pub fn lattice_weight_sum(&self) -> Real {
        self.lattice_weight_sum
    }

    /// The shift δx of each point of `step` (the points after the move,
    /// the neighbours, boundary points and interface of the step), with
    /// shifting coefficient `coefficient`; [`Shifting::apply`] moves them.
    pub fn plan(&mut self, step: &Geometry, coefficient: Real) {
        let (neighbours, boundary, interface) = (step.neighbours, step.boundary, step.interface);
        let (domain, radius, spacing) = (step.domain, step.radius, step.spacing);
        let (cloud, lattice_weight_sum) = (step.points, self.lattice_weight_sum);
        let work = &mut self.shift;
        let n = cloud.len();
        work.resize(n, Vector::zeros());
        let positions = &cloud.position;
        let phase = &cloud.phase;
        let max_shift = MAX_SHIFT * spacing;
        work.par_iter_mut().enumerate().for_each(|(i, dx)| {
            let xi = positions[i];
            let mut gradient = Vector::zeros();
            let mut interface_near = false;
            // Nearest point of the other fluid: offset and distance.
            let mut nearest_other = (Real::INFINITY, Vector::zeros());
            for &j in neighbours.of(i) {
                let j = j as usize;
                // Boundary points are mirror images of fluid points: they complete the support.
                let (xj, pj) = if j < n {
                    (positions[j], phase[j])
                } else {
                    (
                        ghost_position(boundary, positions, j - n),
                        phase[boundary[j - n].source as usize],
                    )
                };
                let x = domain.separation(&xi, &xj);
                let r = x.norm();
                if r > 0.0 {
                    gradient -= weight_derivative(r, radius) * x / r;
                }
                if pj != phase[i] {
                    interface_near = true;
                    if j < n && r < nearest_other.0 {
                        nearest_other = (r, x);
                    }
                }
            }
            let mut d = -coefficient * radius * radius * gradient / lattice_weight_sum;
            // Towards the interface: the direction of the interface normal (or of
            // the nearest point of the other fluid), pointing to the other fluid.
            // No motion along it; a point next to the other fluid with neither
            // does not move.
            let towards = interface_near.then(|| {
                let normal = interface.normal[i];
                if normal.norm_squared() > 0.0 {
                    if phase[i] == DISPERSED {
                        -normal
                    } else {
                        normal
                    }
                } else if nearest_other.0.is_finite() {
                    nearest_other.1 / nearest_other.0
                } else {
                    Vector::zeros()
                }
            });
            let free = d;
            match towards {
                Some(direction) if direction.norm_squared() == 0.0 => d = Vector::zeros(),
                Some(direction) if direction.norm() > 1e-6 => {
                    let unit = direction / direction.norm();
                    d -= d.dot(&unit) * unit;
                }
                _ => {}
            }
            let walls = &boundary[crate::physics::walls::boundary_of(boundary, i)];
            // Where the other fluid has drawn back (its nearest point further than
            // GAP·δr: a gap opened between the fluids), the point may move towards
            // it by up to half the excess: otherwise nothing fills a gap normal to
            // the interface. Next to a wall only along it, the wall's constraint
            // keeping priority (a contact line drawing back leaves its gap there).
            if let Some(mut direction) = towards.filter(|_| nearest_other.0.is_finite()) {
                for b in walls {
                    direction -= direction.dot(&b.normal) * b.normal;
                }
                let room = 0.5 * (nearest_other.0 - GAP * spacing);
                let approach = free.dot(&direction);
                if room > 0.0 && approach > 0.0 {
                    d += approach.min(room) * direction;
                }
            }
            let len = d.norm();
            if len > max_shift {
                d *= max_shift / len;
            }
            // Towards a wall no nearer than WALL_GAP·δr (the first row of a
            // lattice); points already nearer do not approach it.
            for b in walls
                .iter()
                .filter(|b| b.parent == crate::physics::walls::NO_PARENT)
            {
                let along = d.dot(&b.normal);
                let limit = (WALL_GAP * spacing - b.distance).min(0.0);
                if along < limit {
                    d += (limit - along) * b.normal;
                }
            }
            *dx = d;
        });
    }

    /// Moves `positions` by the planned shifts, wrapped into `domain`.
    /// Velocities are carried unchanged.
    pub fn apply(&self, positions: &mut [Vector], domain: &Domain) {
        positions
            .par_iter_mut()
            .zip(self.shift.par_iter())
            .for_each(|(x, d)| *x = domain.wrap(*x + d));
    }
}

/// Position of boundary point `k` for the current (moved) fluid positions.
fn ghost_position(boundary: &[BoundaryPoint], positions: &[Vector], k: usize) -> Vector {
    let b = &boundary[k];
    let base = if b.parent == crate::physics::walls::NO_PARENT {
        positions[b.source as usize]
    } else {
        ghost_position(boundary, positions, b.parent as usize)
    };
    b.reflect(&base)
}
