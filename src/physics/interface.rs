//! The fluid–fluid interface as the operators see it: which points lie at it,
//! its local normal, and where it cuts each neighbour pair of different fluids.
//!
//! Near the interface the pressure equation and the viscous term need the
//! coefficient (1/ρ or μ) of a pair i–j whose segment crosses the interface.
//! With θ_ij the fraction of the segment on i's side, the flux-continuous
//! ("sharp", ghost-fluid-like) pair coefficient is the series mean
//! 1/(θ/φ_i + (1−θ)/φ_j): for 1/ρ the density θρ_i + (1−θ)ρ_j along the
//! segment. A fluid at rest under gravity is then in exact discrete balance
//! for a flat interface wherever it lies between the points.
//!
//! The interface is located locally: each point with a neighbour of the other
//! fluid within 1.5 δr (an interface point) carries a plane through the mean
//! midpoint of those pairs; its normal is that of the line (plane) fitted
//! through the reference points of the interface points around it, oriented
//! by the phase indicator's gradient ∇χ (Eq. 5). A pair's crossing fraction comes from the signed distances of
//! both ends to the plane of the interface point nearest to i.

use crate::core::math::{Matrix, Real, Vector, DIM};
use crate::core::neighbours::Neighbours;
use crate::core::operators::Operators;
use crate::core::points::{PointCloud, DISPERSED};
use crate::physics::walls::BoundaryPoint;
use rayon::prelude::*;

/// The least distance, in δr, from a point of the denser fluid to the
/// interface along any of its pairs across it: a point stands for the volume
/// around it, half a spacing each way. Nearer, the sharp pair coefficient
/// 1/(θρ_i + (1 − θ)ρ_j) tends to the lighter fluid's 1/ρ_j and a dense point
/// is thrown by pressure differences of the light side (the oscillating square
/// droplet shed points from its tips). Half a spacing keeps the hydrostatic
/// balance of an interface midway between rows exact.
pub const DENSER_SIDE_MIN: Real = 0.5;

/// Crossing fractions θ_ij, stored only for the rows (points) that have
/// neighbours of the other fluid; 1 everywhere else.
#[derive(Clone, Debug, Default)]
pub struct PairFractions {
    row_start: Vec<u32>,
    values: Vec<Real>,
}

impl PairFractions {
    /// `row_start` of a row without pairs of different fluids.
    pub const NONE: u32 = u32::MAX;

    /// Whether point `i` has a neighbour (point or boundary point) of the other fluid.
    #[inline]
    pub fn has_pairs_across(&self, i: usize) -> bool {
        self.row_start[i] != Self::NONE
    }

    /// θ of the `k`-th neighbour of point `i`.
    #[inline]
    pub fn get(&self, i: usize, k: usize) -> Real {
        match self.row_start[i] {
            Self::NONE => 1.0,
            start => self.values[start as usize + k],
        }
    }
}

/// Interface geometry of one step.
#[derive(Clone, Debug, Default)]
pub struct InterfaceGeometry {
    /// Per neighbour pair: the fraction θ_ij of x_i → x_j on i's
    /// side of the interface (1 for pairs of the same fluid).
    pub fraction: PairFractions,
    /// Per point: unit normal of the interface pointing into fluid 2 (zero away from it).
    pub normal: Vec<Vector>,
    /// Per point: offset from the point to its interface plane's reference point, m
    /// (meaningful where `is_interface_point`).
    pub(crate) plane_offset: Vec<Vector>,
    /// Per point: whether a neighbour of the other fluid lies within 1.5 δr.
    pub is_interface_point: Vec<bool>,
    /// Number of interface points.
    pub interface_points: usize,
}

/// The fluid point that point or boundary point `j` stands for: itself, or a
/// boundary point's source (whose fluid, ρ and μ it carries).
#[inline]
pub fn own_point(cloud: &PointCloud, boundary: &[BoundaryPoint], j: usize) -> usize {
    let n = cloud.len();
    if j < n {
        j
    } else {
        boundary[j - n].source as usize
    }
}

/// ρ of point or boundary point `j`.
#[inline]
pub fn density_of(cloud: &PointCloud, boundary: &[BoundaryPoint], j: usize) -> Real {
    cloud.density[own_point(cloud, boundary, j)]
}

/// Phase of point or boundary point `j`.
#[inline]
pub fn phase_of(cloud: &PointCloud, boundary: &[BoundaryPoint], j: usize) -> u8 {
    cloud.phase[own_point(cloud, boundary, j)]
}

impl InterfaceGeometry {
    /// Recomputes the interface geometry for the current neighbours and operators.
    pub fn update(
        &mut self,
        operators: &Operators,
        neighbours: &Neighbours,
        cloud: &PointCloud,
        boundary: &[BoundaryPoint],
        spacing: Real,
    ) {
        let n = cloud.len();
        self.normal.resize(n, Vector::zeros());
        self.plane_offset.resize(n, Vector::zeros());
        self.is_interface_point.resize(n, false);
        let near = (1.5 * spacing) * (1.5 * spacing) * (1.0 + 1e-9);

        // Interface points: normal and plane.
        let count: usize = self
            .normal
            .par_iter_mut()
            .zip(self.plane_offset.par_iter_mut())
            .zip(self.is_interface_point.par_iter_mut())
            .enumerate()
            .map(|(i, ((normal, offset), flag))| {
                let start = neighbours.offsets[i] as usize;
                let pi = cloud.phase[i];
                let mut sum = Vector::zeros();
                let mut count = 0usize;
                let mut any_cross = false;
                for (k, &j) in neighbours.of(i).iter().enumerate() {
                    let j = j as usize;
                    if phase_of(cloud, boundary, j) != pi {
                        any_cross = true;
                        let x = operators.separation[start + k];
                        if j < n && x.norm_squared() <= near {
                            sum += 0.5 * x;
                            count += 1;
                        }
                    }
                }
                *flag = count > 0;
                if any_cross {
                    let g = operators.gradient_at(neighbours, i, |j| {
                        (phase_of(cloud, boundary, j) == DISPERSED) as u8 as Real
                            - (pi == DISPERSED) as u8 as Real
                    });
                    let len = g.norm();
                    *normal = if len > 0.0 { g / len } else { Vector::zeros() };
                } else {
                    *normal = Vector::zeros();
                }
                *offset = if count > 0 {
                    sum / count as Real
                } else {
                    Vector::zeros()
                };
                count.min(1)
            })
            .sum();
        self.interface_points = count;

        // Refine the normals of interface points: the normal of the line (plane)
        // fitted through the interface reference points around them, which is
        // exact for a flat interface even where the support is one-sided (walls);
        // the indicator gradient only orients it.
        let chi_normal = self.normal.clone();
        let plane_offset = &self.plane_offset;
        let is_interface = &self.is_interface_point;
        self.normal
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, normal)| {
                if !is_interface[i] || chi_normal[i].norm_squared() == 0.0 {
                    return;
                }
                let start = neighbours.offsets[i] as usize;
                let mut points = vec![plane_offset[i]];
                for (k, &j) in neighbours.of(i).iter().enumerate() {
                    let j = j as usize;
                    if j < n && is_interface[j] {
                        points.push(operators.separation[start + k] + plane_offset[j]);
                    }
                }
                if points.len() < DIM {
                    return;
                }
                let centroid: Vector = points.iter().sum::<Vector>() / points.len() as Real;
                let mut covariance = Matrix::zeros();
                for p in &points {
                    let d = p - centroid;
                    covariance += d * d.transpose();
                }
                let eigen = covariance.symmetric_eigen();
                let smallest = (0..DIM)
                    .min_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]))
                    .unwrap_or(0);
                // Only trust a fit whose points spread along the interface.
                let spread = eigen.eigenvalues.iter().cloned().fold(0.0, Real::max);
                if spread <= 4.0 * eigen.eigenvalues[smallest] {
                    return;
                }
                let mut fitted: Vector = eigen.eigenvectors.column(smallest).into_owned();
                if fitted.dot(&chi_normal[i]) < 0.0 {
                    fitted = -fitted;
                }
                *normal = fitted;
            });

        // Points near but not at the interface take the plane of the nearest interface point.
        let normal = &self.normal;
        let plane_offset = &self.plane_offset;
        let is_interface = &self.is_interface_point;
        let planes: Vec<Option<(Vector, Vector)>> = (0..n)
            .into_par_iter()
            .map(|i| {
                if normal[i].norm_squared() == 0.0 {
                    return None;
                }
                if is_interface[i] {
                    return Some((plane_offset[i], normal[i]));
                }
                let start = neighbours.offsets[i] as usize;
                let mut best = (Real::INFINITY, None);
                for (k, &j) in neighbours.of(i).iter().enumerate() {
                    let j = j as usize;
                    if j < n && is_interface[j] && normal[j].norm_squared() > 0.0 {
                        let x = operators.separation[start + k];
                        if x.norm_squared() < best.0 {
                            best = (x.norm_squared(), Some((x + plane_offset[j], normal[j])));
                        }
                    }
                }
                best.1
            })
            .collect();
        for (i, plane) in planes.iter().enumerate() {
            if let Some((_, n)) = plane {
                self.normal[i] = *n;
            }
        }

        // Crossing fractions of the pairs of different fluids (0.5 where no
        // plane is known), stored for the rows that have such pairs only.
        let rows: Vec<Option<Vec<Real>>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let pi = cloud.phase[i];
                let nbrs = neighbours.of(i);
                if !nbrs
                    .iter()
                    .any(|&j| phase_of(cloud, boundary, j as usize) != pi)
                {
                    return None;
                }
                let start = neighbours.offsets[i] as usize;
                let theta = nbrs
                    .iter()
                    .enumerate()
                    .map(|(k, &j)| {
                        if phase_of(cloud, boundary, j as usize) == pi {
                            return 1.0;
                        }
                        match planes[i] {
                            Some((reference, n)) => {
                                let phi_i = -reference.dot(&n);
                                let phi_j = (operators.separation[start + k] - reference).dot(&n);
                                if phi_i * phi_j < 0.0 {
                                    let theta = (phi_i / (phi_i - phi_j)).clamp(0.0, 1.0);
                                    let length = operators.separation[start + k].norm();
                                    let floor = (DENSER_SIDE_MIN * spacing / length).min(0.5);
                                    let rho_i = cloud.density[i];
                                    let rho_j = density_of(cloud, boundary, j as usize);
                                    if rho_i > rho_j {
                                        theta.max(floor)
                                    } else if rho_i < rho_j {
                                        theta.min(1.0 - floor)
                                    } else {
                                        theta
                                    }
                                } else {
                                    0.5
                                }
                            }
                            None => 0.5,
                        }
                    })
                    .collect();
                Some(theta)
            })
            .collect();
        self.fraction.row_start.clear();
        self.fraction.values.clear();
        for row in rows {
            match row {
                Some(theta) => {
                    self.fraction
                        .row_start
                        .push(self.fraction.values.len() as u32);
                    self.fraction.values.extend(theta);
                }
                None => self.fraction.row_start.push(PairFractions::NONE),
            }
        }
    }
}
