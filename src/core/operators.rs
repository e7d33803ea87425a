//! The second-order consistent LDD operators (paper Eq. 5 and Eq. 6).
//!
//! For each fluid point i with neighbours j (fluid or boundary points),
//! x_ij = x_j − x_i and W_ij = W(|x_ij| / r_s):
//!
//! ```text
//! M_i = Σ_j W_ij x_ij ⊗ x_ij,   B_i = M_i⁻¹,   o_i = Σ_j W_ij x_ij
//! ⟨∇f⟩_i = B_i Σ_j W_ij x_ij (f_j − f_i)                                   (5)
//! L_ij  = W_ij (1 − x_ij · B_i o_i)
//! ⟨∇·(φ∇f)⟩_i = 2d Σ_j L_ij φ_ij (f_j − f_i) / Σ_j L_ij |x_ij|²           (6)
//! ```
//!
//! Σ_j L_ij x_ij = o_i − M_i B_i o_i = 0, so (6) vanishes for linear f and is
//! exact for quadratics. Where M_i is near singular (one-sided support) it is
//! regularised by lifting its smallest eigenvalues to `REGULARISATION · tr(M_i)`.

use crate::core::domain::Domain;
use crate::core::kernel::weight;
use crate::core::math::{Matrix, Real, Vector, DIM};
use crate::core::neighbours::Neighbours;
use rayon::prelude::*;

/// Smallest eigenvalue of M_i kept, as a fraction of tr(M_i).
pub const REGULARISATION: Real = 1e-4;

/// Where Σ_j L_ij |x_ij|² < this fraction of Σ_j W_ij |x_ij|², the renormalised
/// Laplacian weights are degenerate: least-squares weights replace them, and
/// plain L_ij = W_ij only where those are singular too.
pub const LAPLACIAN_FALLBACK: Real = 0.05;

/// The per-point and per-pair quantities of the LDD operators, for the fluid
/// points (rows) of one neighbour structure.
#[derive(Clone, Debug, Default)]
pub struct Operators {
    /// B_i = M_i⁻¹, the renormalisation tensor, 1/m².
    pub renormalisation_tensor: Vec<Matrix>,
    /// o_i = Σ_j W_ij x_ij, the offset vector, m.
    pub offset_vector: Vec<Vector>,
    /// 2d / Σ_j L_ij |x_ij|², the Laplacian normalisation, 1/m².
    pub laplacian_scale: Vec<Real>,
    /// x_ij per neighbour pair (CSR order), m.
    pub separation: Vec<Vector>,
    /// W_ij per neighbour pair.
    pub weight: Vec<Real>,
    /// L_ij per neighbour pair.
    pub laplacian_weight: Vec<Real>,
    /// Number of points whose M_i needed regularisation in the last update.
    pub regularised: usize,
    /// Number of points whose Laplacian weights were replaced (see [`LAPLACIAN_FALLBACK`]).
    pub laplacian_fallbacks: usize,
    /// Which Laplacian weights are built.
    pub laplacian: LaplacianKind,
}

/// Splits a CSR value buffer into one mutable slice per row.
pub fn rows_mut<'a, T>(mut buffer: &'a mut [T], offsets: &[u32]) -> Vec<&'a mut [T]> {
    let mut rows = Vec::with_capacity(offsets.len().saturating_sub(1));
    for w in offsets.windows(2) {
        let (row, rest) = buffer.split_at_mut((w[1] - w[0]) as usize);
        rows.push(row);
        buffer = rest;
    }
    rows
}

/// Inverse of a symmetric positive semi-definite M, regularised when near singular.
/// Returns the inverse and whether regularisation was applied.
pub fn renormalisation_tensor(moment: &Matrix) -> (Matrix, bool) {
    let trace = moment.trace();
    if trace <= 0.0 || !trace.is_finite() {
        return (Matrix::zeros(), true);
    }
    let floor = REGULARISATION * trace;
    let det = moment.determinant();
    // Cheap test first: a well-conditioned M has det ≫ floor·(tr/d)^(d−1).
    if det > 10.0 * floor * (trace / DIM as Real).powi(DIM as i32 - 1) {
        if let Some(inv) = moment.try_inverse() {
            return (inv, false);
        }
    }
    let eigen = moment.symmetric_eigen();
    let mut lifted = eigen.eigenvalues;
    let mut changed = false;
    for value in lifted.iter_mut() {
        if *value < floor {
            *value = floor;
            changed = true;
        }
    }
    let inverse_values = lifted.map(|v| 1.0 / v);
    let inv = eigen.eigenvectors
        * Matrix::from_diagonal(&inverse_values)
        * eigen.eigenvectors.transpose();
    (inv, changed)
}

/// Which weights the Laplacian (Eq. 6) uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaplacianKind {
    /// L_ij = W_ij (1 − x_ij·B_i o_i), as printed: exact for isotropic
    /// quadratics on any cloud, for all quadratics only where Σ L x xᵀ is isotropic.
    #[default]
    Ldd,
    /// L_ij = W_ij (a + b·x_ij + x_ijᵀ Q x_ij) with Q traceless, chosen so that
    /// Σ L x = 0 and Σ L x xᵀ = 2I: exact for every quadratic on any cloud, and
    /// equal to the printed weights wherever those are already isotropic.
    Corrected,
}

/// Number of second-order moments (x_a and x_a x_b, a ≤ b), and of the basis
/// terms of the moment-matched Laplacian weights.
const QUADRATIC_TERMS: usize = DIM + DIM * (DIM + 1) / 2;

type QuadraticColumn = nalgebra::SVector<Real, QUADRATIC_TERMS>;

/// The moments a Laplacian's weights must reproduce: x_a (→ 0) and x_a x_b, a ≤ b (→ 2δ_ab).
fn quadratic_moments(x: &Vector) -> QuadraticColumn {
    let mut m = QuadraticColumn::zeros();
    let mut k = 0;
    for a in 0..DIM {
        m[k] = x[a];
        k += 1;
    }
    for a in 0..DIM {
        for b in a..DIM {
            m[k] = x[a] * x[b];
            k += 1;
        }
    }
    m
}

/// Weights c_ij = W_ij basis(x_ij)·α such that Σ_j c_ij m(x_ij) = (0, 2δ_ab) for
/// the moments m of [`quadratic_moments`]: Σ_j c_ij (f_j − f_i) is then the
/// Laplacian of every quadratic f. Written to `out`; false when singular.
fn moment_matched_weights(
    separation: &[Vector],
    weight: &[Real],
    basis: impl Fn(&Vector) -> QuadraticColumn,
    out: &mut [Real],
) -> bool {
    let mut system = nalgebra::SMatrix::<Real, QUADRATIC_TERMS, QUADRATIC_TERMS>::zeros();
    for (x, &w) in separation.iter().zip(weight) {
        system += w * quadratic_moments(x) * basis(x).transpose();
    }
    let mut target = QuadraticColumn::zeros();
    let mut k = DIM;
    for a in 0..DIM {
        for b in a..DIM {
            if a == b {
                target[k] = 2.0;
            }
            k += 1;
        }
    }
    let Some(alpha) = system.lu().solve(&target) else {
        return false;
    };
    for ((x, &w), c) in separation.iter().zip(weight).zip(out.iter_mut()) {
        *c = w * basis(x).dot(&alpha);
    }
    out.iter().all(|c| c.is_finite())
}

/// The corrected Laplacian weights of [`LaplacianKind::Corrected`]: basis 1,
/// x_a and the traceless quadratics x_a x_b (a < b), x_a² − x_d² (a < d).
pub fn corrected_laplacian_weights(
    separation: &[Vector],
    weight: &[Real],
    out: &mut [Real],
) -> bool {
    let basis = |x: &Vector| {
        let mut p = QuadraticColumn::zeros();
        let mut k = 0;
        p[k] = 1.0;
        k += 1;
        for a in 0..DIM {
            p[k] = x[a];
            k += 1;
        }
        for a in 0..DIM {
            for b in a + 1..DIM {
                p[k] = x[a] * x[b];
                k += 1;
            }
        }
        for a in 0..DIM - 1 {
            p[k] = x[a] * x[a] - x[DIM - 1] * x[DIM - 1];
            k += 1;
        }
        p
    };
    moment_matched_weights(separation, weight, basis, out)
}

/// Second-order least-squares Laplacian weights, c_ij = W_ij m(x_ij)·α with the
/// moments themselves as basis: the fallback where Eq. 6 degenerates.
pub fn least_squares_laplacian_weights(
    separation: &[Vector],
    weight: &[Real],
    out: &mut [Real],
) -> bool {
    moment_matched_weights(separation, weight, quadratic_moments, out)
}

impl Operators {
    /// Recomputes every operator quantity for the first `neighbours.len()`
    /// points of `positions`, with support radius `radius`.
    pub fn update(
        &mut self,
        positions: &[Vector],
        neighbours: &Neighbours,
        domain: &Domain,
        radius: Real,
    ) {
        let n = neighbours.len();
        let pairs = neighbours.pair_count();
        let kind = self.laplacian;
        self.renormalisation_tensor.resize(n, Matrix::zeros());
        self.offset_vector.resize(n, Vector::zeros());
        self.laplacian_scale.resize(n, 0.0);
        self.separation.resize(pairs, Vector::zeros());
        self.weight.resize(pairs, 0.0);
        self.laplacian_weight.resize(pairs, 0.0);

        let offsets = &neighbours.offsets;
        let sep_rows = rows_mut(&mut self.separation, offsets);
        let w_rows = rows_mut(&mut self.weight, offsets);
        let l_rows = rows_mut(&mut self.laplacian_weight, offsets);
        let regularised: (usize, usize) = sep_rows
            .into_par_iter()
            .zip(w_rows)
            .zip(l_rows)
            .zip(self.renormalisation_tensor.par_iter_mut())
            .zip(self.offset_vector.par_iter_mut())
            .zip(self.laplacian_scale.par_iter_mut())
            .enumerate()
            .map(|(i, (((((sep, w), l), b), o), scale))| {
                let xi = positions[i];
                let mut moment = Matrix::zeros();
                let mut offset = Vector::zeros();
                for (k, &j) in neighbours.of(i).iter().enumerate() {
                    let x = domain.separation(&xi, &positions[j as usize]);
                    let wij = weight(x.norm(), radius);
                    sep[k] = x;
                    w[k] = wij;
                    moment += wij * x * x.transpose();
                    offset += wij * x;
                }
                let (inv, was_regularised) = renormalisation_tensor(&moment);
                let bo = inv * offset;
                let mut norm = 0.0;
                let mut plain_norm = 0.0;
                for k in 0..sep.len() {
                    let lij = w[k] * (1.0 - sep[k].dot(&bo));
                    l[k] = lij;
                    norm += lij * sep[k].norm_squared();
                    plain_norm += w[k] * sep[k].norm_squared();
                }
                // A strongly one-sided support (a corner) can make Σ L_ij |x_ij|²
                // vanish or turn negative: fall back to least-squares weights there.
                let mut fallback = false;
                if kind == LaplacianKind::Corrected && corrected_laplacian_weights(sep, w, l) {
                    norm = 2.0 * DIM as Real;
                } else if norm < LAPLACIAN_FALLBACK * plain_norm {
                    fallback = true;
                    if least_squares_laplacian_weights(sep, w, l) {
                        norm = 2.0 * DIM as Real;
                    } else {
                        l.copy_from_slice(w);
                        norm = plain_norm;
                        fallback = true;
                    }
                }
                *b = inv;
                *o = offset;
                *scale = if norm > 0.0 {
                    2.0 * DIM as Real / norm
                } else {
                    0.0
                };
                (was_regularised as usize, fallback as usize)
            })
            .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        self.regularised = regularised.0;
        self.laplacian_fallbacks = regularised.1;
    }

    /// B_i Σ_j W_ij x_ij Δ_j for a per-neighbour difference Δ_j given by `difference(j)`.
    #[inline]
    pub fn gradient_at(
        &self,
        neighbours: &Neighbours,
        i: usize,
        mut difference: impl FnMut(usize) -> Real,
    ) -> Vector {
        self.pair_gradient_at(neighbours, i, |_, j| difference(j))
    }

    /// As [`Operators::gradient_at`], with `difference(pair, j)` also given the pair's CSR index.
    #[inline]
    pub fn pair_gradient_at(
        &self,
        neighbours: &Neighbours,
        i: usize,
        mut difference: impl FnMut(usize, usize) -> Real,
    ) -> Vector {
        let start = neighbours.offsets[i] as usize;
        let mut sum = Vector::zeros();
        for (k, &j) in neighbours.of(i).iter().enumerate() {
            sum += self.weight[start + k]
                * difference(start + k, j as usize)
                * self.separation[start + k];
        }
        self.renormalisation_tensor[i] * sum
    }

    /// ⟨∇u⟩_i, the velocity gradient tensor (∂u_a/∂x_b), from a per-neighbour
    /// vector difference `difference(j)` = u_j − u_i.
    #[inline]
    pub fn vector_gradient_at(
        &self,
        neighbours: &Neighbours,
        i: usize,
        mut difference: impl FnMut(usize) -> Vector,
    ) -> Matrix {
        let start = neighbours.offsets[i] as usize;
        let mut sum = Matrix::zeros();
        for (k, &j) in neighbours.of(i).iter().enumerate() {
            sum += (self.weight[start + k] * difference(j as usize))
                * self.separation[start + k].transpose();
        }
        sum * self.renormalisation_tensor[i]
    }

    /// ⟨∇·(φ∇f)⟩_i (Eq. 6) from per-neighbour terms φ_ij (f_j − f_i) given by `flux(j)`.
    #[inline]
    pub fn laplacian_at<T>(
        &self,
        neighbours: &Neighbours,
        i: usize,
        zero: T,
        mut flux: impl FnMut(usize) -> T,
    ) -> T
    where
        T: std::ops::Add<Output = T> + std::ops::Mul<Real, Output = T>,
    {
        self.pair_laplacian_at(neighbours, i, zero, |_, j| flux(j))
    }

    /// As [`Operators::laplacian_at`], with `flux(pair, j)` also given the pair's CSR index.
    #[inline]
    pub fn pair_laplacian_at<T>(
        &self,
        neighbours: &Neighbours,
        i: usize,
        zero: T,
        mut flux: impl FnMut(usize, usize) -> T,
    ) -> T
    where
        T: std::ops::Add<Output = T> + std::ops::Mul<Real, Output = T>,
    {
        let start = neighbours.offsets[i] as usize;
        let mut sum = zero;
        for (k, &j) in neighbours.of(i).iter().enumerate() {
            sum = sum + flux(start + k, j as usize) * self.laplacian_weight[start + k];
        }
        sum * self.laplacian_scale[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::neighbours::{BruteForce, NeighbourSearch};
    use crate::core::points::lattice;
    use rand::{Rng, SeedableRng};

    /// Points on a lattice of spacing h in [0,1]², each moved by a random
    /// offset of up to `jitter`·h per axis.
    fn cloud(h: Real, jitter: Real, seed: u64) -> Vec<Vector> {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        lattice(&Vector::new(0.0, 0.0), &Vector::new(1.0, 1.0), h)
            .into_iter()
            .map(|x| {
                x + Vector::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)) * (jitter * h)
            })
            .collect()
    }

    fn operators_of(points: &[Vector], radius: Real) -> (Neighbours, Operators) {
        let domain = Domain::new(Vector::new(0.0, 0.0), Vector::new(1.0, 1.0));
        let mut nb = Neighbours::default();
        BruteForce.search(points, points.len(), &domain, radius, &mut nb);
        let mut ops = Operators::default();
        ops.update(points, &nb, &domain, radius);
        (nb, ops)
    }

    /// Within `margin` of two sides of the unit box, where the Laplacian may fall back.
    fn near_corner(x: &Vector, margin: Real) -> bool {
        x.iter().all(|&c| c < margin || c > 1.0 - margin)
    }

    fn interior(x: &Vector, margin: Real) -> bool {
        x.iter().all(|&c| c > margin && c < 1.0 - margin)
    }

    #[test]
    fn gradient_is_exact_for_linear_fields_and_offsets_cancel() {
        let h = 1.0 / 30.0;
        let points = cloud(h, 0.3, 1);
        let (nb, ops) = operators_of(&points, 3.0 * h);
        let f: Vec<Real> = points
            .iter()
            .map(|x| 2.0 + 3.0 * x[0] - 1.5 * x[1])
            .collect();
        let mut worst: Real = 0.0;
        let mut worst_offset: Real = 0.0;
        for i in 0..points.len() {
            let g = ops.gradient_at(&nb, i, |j| f[j] - f[i]);
            worst = worst.max((g - Vector::new(3.0, -1.5)).norm());
            // Σ_j L_ij x_ij = 0.
            let s = nb.of(i).len();
            let start = nb.offsets[i] as usize;
            let sum: Vector = (0..s)
                .map(|k| ops.laplacian_weight[start + k] * ops.separation[start + k])
                .sum();
            if !near_corner(&points[i], 2.0 * h) {
                worst_offset = worst_offset.max(sum.norm() / h);
            }
        }
        assert_eq!(ops.regularised, 0);
        assert!(worst < 1e-9, "gradient error {worst}");
        assert!(worst_offset < 1e-9, "Σ L x = {worst_offset}");
    }

    #[test]
    fn laplacian_is_exact_for_isotropic_quadratics() {
        let h = 1.0 / 30.0;
        let points = cloud(h, 0.3, 2);
        let (nb, ops) = operators_of(&points, 3.0 * h);
        // f = 5 |x − c|² + linear: ∇²f = 2d·5 everywhere, on any point set.
        let c = Vector::new(0.3, 0.7);
        let f: Vec<Real> = points
            .iter()
            .map(|x| 5.0 * (x - c).norm_squared() + x[0] - 4.0 * x[1])
            .collect();
        let mut worst: Real = 0.0;
        for i in 0..points.len() {
            let lap = ops.laplacian_at(&nb, i, 0.0, |j| f[j] - f[i]);
            if (lap - 20.0).abs() > 1e-6 {
                // Only the corner points, where the weights fall back.
                assert!(near_corner(&points[i], 2.0 * h), "{:?}", points[i]);
                continue;
            }
            worst = worst.max((lap - 20.0).abs());
        }
        assert!(
            ops.laplacian_fallbacks <= 8,
            "{} fallbacks",
            ops.laplacian_fallbacks
        );
        assert!(worst < 1e-8, "Laplacian error {worst}");
        // And for any quadratic on a lattice, whose second moments are isotropic.
        let points = cloud(h, 0.0, 0);
        let (nb, ops) = operators_of(&points, 3.0 * h);
        let f: Vec<Real> = points
            .iter()
            .map(|x| 3.0 * x[0] * x[0] + 2.0 * x[0] * x[1] - x[1] * x[1])
            .collect();
        for i in 0..points.len() {
            if interior(&points[i], 3.0 * h) {
                let lap = ops.laplacian_at(&nb, i, 0.0, |j| f[j] - f[i]);
                assert!((lap - 4.0).abs() < 1e-8, "lattice Laplacian {lap}");
            }
        }
    }

    #[test]
    fn corrected_laplacian_is_exact_for_every_quadratic() {
        let h = 1.0 / 30.0;
        let points = cloud(h, 0.3, 3);
        let (nb, mut ops) = operators_of(&points, 3.0 * h);
        ops.laplacian = LaplacianKind::Corrected;
        let domain = Domain::new(Vector::new(0.0, 0.0), Vector::new(1.0, 1.0));
        ops.update(&points, &nb, &domain, 3.0 * h);
        let f: Vec<Real> = points
            .iter()
            .map(|x| 3.0 * x[0] * x[0] + 2.0 * x[0] * x[1] - x[1] * x[1] + x[0])
            .collect();
        let worst = (0..points.len())
            .map(|i| (ops.laplacian_at(&nb, i, 0.0, |j| f[j] - f[i]) - 4.0).abs())
            .fold(0.0, Real::max);
        assert!(worst < 1e-7, "corrected Laplacian error {worst}");
    }

    /// Max interior errors of the gradient and Laplacian of f = sin(2x) cos(3y).
    fn smooth_field_errors(h: Real, jitter: Real) -> (Real, Real) {
        smooth_field_errors_with(h, jitter, LaplacianKind::Ldd)
    }

    fn smooth_field_errors_with(h: Real, jitter: Real, kind: LaplacianKind) -> (Real, Real) {
        let points = cloud(h, jitter, 7);
        let domain = Domain::new(Vector::new(0.0, 0.0), Vector::new(1.0, 1.0));
        let mut nb = Neighbours::default();
        BruteForce.search(&points, points.len(), &domain, 3.0 * h, &mut nb);
        let mut ops = Operators {
            laplacian: kind,
            ..Default::default()
        };
        ops.update(&points, &nb, &domain, 3.0 * h);
        let f = |x: &Vector| (2.0 * x[0]).sin() * (3.0 * x[1]).cos();
        let values: Vec<Real> = points.iter().map(f).collect();
        let (mut eg, mut el): (Real, Real) = (0.0, 0.0);
        for (i, x) in points.iter().enumerate() {
            if !interior(x, 0.2) {
                continue;
            }
            let g = ops.gradient_at(&nb, i, |j| values[j] - values[i]);
            let exact = Vector::new(
                2.0 * (2.0 * x[0]).cos() * (3.0 * x[1]).cos(),
                -3.0 * (2.0 * x[0]).sin() * (3.0 * x[1]).sin(),
            );
            eg = eg.max((g - exact).norm());
            let lap = ops.laplacian_at(&nb, i, 0.0, |j| values[j] - values[i]);
            el = el.max((lap + 13.0 * f(x)).abs());
        }
        (eg, el)
    }

    #[test]
    fn observed_order_of_convergence() {
        let coarse = 1.0 / 40.0;
        let fine = 1.0 / 80.0;
        for (label, jitter) in [
            ("lattice", 0.0),
            ("jittered 0.1δr", 0.1),
            ("jittered 0.3δr", 0.3),
        ] {
            let (g1, l1) = smooth_field_errors(coarse, jitter);
            let (g2, l2) = smooth_field_errors(fine, jitter);
            let order_g = (g1 / g2).log2();
            let order_l = (l1 / l2).log2();
            println!("{label}: gradient error {g1:.3e} → {g2:.3e} (order {order_g:.2}), Laplacian error {l1:.3e} → {l2:.3e} (order {order_l:.2})");
            let (c1, c2) = (
                smooth_field_errors_with(coarse, jitter, LaplacianKind::Corrected).1,
                smooth_field_errors_with(fine, jitter, LaplacianKind::Corrected).1,
            );
            println!(
                "{label}: corrected Laplacian error {c1:.3e} → {c2:.3e} (order {:.2})",
                (c1 / c2).log2()
            );
            assert!(c2 < c1, "corrected Laplacian does not converge on {label}");
            if jitter == 0.0 {
                assert!(order_g >= 1.8, "gradient order {order_g}");
                assert!(order_l >= 1.8, "Laplacian order {order_l}");
            } else {
                // On a disordered cloud the gradient still converges; Eq. 6 is exact only
                // for isotropic quadratics, so its error stays at the level of the
                // cloud's anisotropy (docs/method.md): bounded, not convergent.
                assert!(order_g >= 0.5, "gradient order {order_g}");
                assert!(l2 < 0.12 * 13.0, "Laplacian error {l2}");
            }
        }
    }
}
