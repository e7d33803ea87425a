//! Algebraic circle fits: the circle A|q|² + B·q + D = 0 that best fits
//! weighted points q, in the least-squares sense of the algebraic residual.
//!
//! Every fit builds the same moment matrix M = Σ w φ φᵀ of φ = (|q|², q, 1)
//! ([`moments`]) and differs only in how the coefficients v = (A, B, D) are
//! normalised, which decides what vᵀ M v is minimised over:
//!
//! - [`Normalisation::Pratt`]: |B|² − 4AD = 1 (Pratt 1987), the generalised
//!   eigenproblem M v = η N v. Independent of the frame and fits a line as
//!   well as a circle (A = 0): the curvature of the interface
//!   (physics::surface_tension).
//! - [`Normalisation::Kasa`]: A = 1 (Kåsa), the normal equations of
//!   |q|² + B·q + D = 0, linear in B and D. Biased towards small circles on
//!   a short arc; a circle must exist.
//! - [`Normalisation::CentreOnVertical`]: A = 1 and the centre on the
//!   vertical q_x = 0 (B_x = 0): the normal equations in B_y and D.
//!
//! The wetting measures (observables::wetting) use the last two; Pratt would
//! give them other circles (a different objective, not round-off), so each
//! keeps its own.

use crate::core::math::{Real, Vector};

/// What the coefficients (A, B, D) of a fit are normalised by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normalisation {
    /// |B|² − 4AD = 1.
    Pratt,
    /// A = 1.
    Kasa,
    /// A = 1, B_x = 0: the centre on the vertical q_x = 0.
    CentreOnVertical,
}

/// A fitted circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// A of A|q|² + B·q + D = 0 (in the coordinates of the samples): the
    /// curvature is 2|A| under the Pratt normalisation; 1 otherwise.
    pub a: Real,
    /// The centre −B/(2A), in the samples' coordinates (zero for a line, A = 0).
    pub centre: Vector,
    /// The radius (infinite for a line).
    pub radius: Real,
}

/// The moment matrix Σ w φ φᵀ of φ = (|q|², q_x, q_y, 1) over the samples
/// (point, weight), in their order.
pub fn moments(samples: impl IntoIterator<Item = (Vector, Real)>) -> nalgebra::Matrix4<Real> {
    let mut m = nalgebra::Matrix4::<Real>::zeros();
    for (q, w) in samples {
        let phi = nalgebra::Vector4::new(q.norm_squared(), q[0], q[1], 1.0);
        m += w * phi * phi.transpose();
    }
    m
}

/// The circle fitted to `samples` (point, weight) under `normalisation`, in
/// the samples' coordinates; None where the samples do not determine it
/// (too few, on a line for the A = 1 forms, or a singular system).
///
/// Pratt: the generalised eigenproblem M v = η N v, smallest η ≥ 0, solved
/// as the symmetric problem L⁻¹ N L⁻ᵀ w = w/η with M = L Lᵀ. The A = 1
/// forms: the normal equations of the free coefficients; the samples should
/// be centred (about their mean, or the axis and the mean height), for the
/// conditioning.
pub fn fit(samples: &[(Vector, Real)], normalisation: Normalisation) -> Option<Fit> {
    let m = moments(samples.iter().copied());
    match normalisation {
        Normalisation::Pratt => pratt(m),
        Normalisation::Kasa => kasa(m, samples.len()),
        Normalisation::CentreOnVertical => centre_on_vertical(m, samples.len()),
    }
}

/// Pratt's normalisation |B|² − 4AD = 1 of the moment matrix `m`.
fn pratt(mut m: nalgebra::Matrix4<Real>) -> Option<Fit> {
    // Points exactly on a circle make M singular: lift it by a trace fraction.
    let lift = 1e-12 * m.trace();
    for k in 0..4 {
        m[(k, k)] += lift;
    }
    let l = m.cholesky()?.l();
    let l_inv = l.try_inverse()?;
    let mut constraint = nalgebra::Matrix4::<Real>::zeros();
    constraint[(0, 3)] = -2.0;
    constraint[(3, 0)] = -2.0;
    constraint[(1, 1)] = 1.0;
    constraint[(2, 2)] = 1.0;
    let symmetric = l_inv * constraint * l_inv.transpose();
    let eigen = nalgebra::SymmetricEigen::new(0.5 * (symmetric + symmetric.transpose()));
    let (k, &largest) = eigen
        .eigenvalues
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if largest <= 0.0 {
        return None;
    }
    let v = l_inv.transpose() * eigen.eigenvectors.column(k);
    let norm = v[1] * v[1] + v[2] * v[2] - 4.0 * v[0] * v[3];
    if norm <= 0.0 {
        return None;
    }
    let v = v / norm.sqrt();
    let a = v[0];
    let (centre, radius) = if a != 0.0 {
        // |B|² − 4AD = 1 is (2A r)².
        (
            Vector::from([-v[1] / (2.0 * a), -v[2] / (2.0 * a)]),
            0.5 / a.abs(),
        )
    } else {
        (Vector::zeros(), Real::INFINITY)
    };
    Some(Fit { a, centre, radius })
}

/// Kåsa's normalisation A = 1: B and D from the normal equations
/// M_bb (B, D) = −M_b0.
fn kasa(m: nalgebra::Matrix4<Real>, count: usize) -> Option<Fit> {
    if count < 3 {
        return None;
    }
    let normal: nalgebra::Matrix3<Real> = m.fixed_view::<3, 3>(1, 1).into();
    // 0 − Σ, as the sum −= would give it (the sign of a zero included).
    let rhs: nalgebra::Vector3<Real> = nalgebra::Vector3::zeros() - m.fixed_view::<3, 1>(1, 0);
    let [bx, by, d]: [Real; 3] = normal.lu().solve(&rhs)?.into();
    let centre = Vector::from([-0.5 * bx, -0.5 * by]);
    let r2 = centre.norm_squared() - d;
    (r2 > 0.0 && r2.is_finite()).then(|| Fit {
        a: 1.0,
        centre,
        radius: r2.sqrt(),
    })
}

/// A = 1 with the centre on q_x = 0: |q|² = 2 y y_c + c, linear in y_c and
/// c = R² − y_c², by Cramer's rule on the normal equations in (2y, 1).
fn centre_on_vertical(m: nalgebra::Matrix4<Real>, count: usize) -> Option<Fit> {
    if count < 2 {
        return None;
    }
    // Σ (2y)², Σ 2y, Σ 1, Σ 2y|q|², Σ |q|²: the moments scaled by powers of
    // two, which is exact.
    let (syy, sy, n, sby, sb) = (
        4.0 * m[(2, 2)],
        2.0 * m[(2, 3)],
        m[(3, 3)],
        2.0 * m[(2, 0)],
        m[(3, 0)],
    );
    let det = syy * n - sy * sy;
    if det.abs() <= 1e-300 || !det.is_finite() {
        return None;
    }
    let yc = (sby * n - sy * sb) / det;
    let c = (syy * sb - sy * sby) / det;
    let r2 = c + yc * yc;
    (r2 > 0.0 && r2.is_finite()).then(|| Fit {
        a: 1.0,
        centre: Vector::from([0.0, yc]),
        radius: r2.sqrt(),
    })
}

/// The least-squares (Kåsa) circle through `points`, about their mean:
/// centre and radius, or None for fewer than three points or points on a
/// line.
pub fn kasa_circle(points: &[Vector]) -> Option<(Vector, Real)> {
    if points.len() < 3 {
        return None;
    }
    let mean = points.iter().sum::<Vector>() / points.len() as Real;
    let samples: Vec<(Vector, Real)> = points.iter().map(|p| (p - mean, 1.0)).collect();
    fit(&samples, Normalisation::Kasa).map(|f| (mean + f.centre, f.radius))
}

/// The least-squares circle through `points` whose centre lies on the
/// vertical x = `axis`, heights about their mean: centre and radius, or None
/// for fewer than two points or points all at one height.
pub fn circle_over(points: &[Vector], axis: Real) -> Option<(Vector, Real)> {
    if points.len() < 2 {
        return None;
    }
    let mean = points.iter().map(|p| p[1]).sum::<Real>() / points.len() as Real;
    let origin = Vector::from([axis, mean]);
    let samples: Vec<(Vector, Real)> = points.iter().map(|p| (p - origin, 1.0)).collect();
    fit(&samples, Normalisation::CentreOnVertical)
        .map(|f| (Vector::from([axis, mean + f.centre[1]]), f.radius))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc(centre: Vector, r: Real, from: Real, to: Real, n: usize) -> Vec<Vector> {
        (0..n)
            .map(|k| {
                let a = from + (to - from) * k as Real / (n - 1) as Real;
                centre + r * Vector::from([a.cos(), a.sin()])
            })
            .collect()
    }

    #[test]
    fn every_normalisation_finds_an_exact_circle() {
        let centre = Vector::from([0.3, -0.2]);
        let points = arc(centre, 0.5, 0.2, 2.5, 40);
        let (c, r) = kasa_circle(&points).unwrap();
        assert!((c - centre).norm() < 1e-12 && (r - 0.5).abs() < 1e-12);
        let (c, r) = circle_over(&points, 0.3).unwrap();
        assert!((c - centre).norm() < 1e-12 && (r - 0.5).abs() < 1e-12);
        let samples: Vec<(Vector, Real)> = points.iter().map(|p| (*p, 1.0)).collect();
        let f = fit(&samples, Normalisation::Pratt).unwrap();
        assert!((f.centre - centre).norm() < 1e-6, "{:?}", f.centre);
        assert!((2.0 * f.a.abs() - 2.0).abs() < 1e-5 && (f.radius - 0.5).abs() < 1e-5);
    }

    #[test]
    fn too_few_or_collinear_points_give_none() {
        let line: Vec<Vector> = (0..5).map(|k| Vector::from([k as Real, 1.0])).collect();
        assert!(kasa_circle(&line).is_none());
        assert!(circle_over(&line, 2.0).is_none());
        assert!(kasa_circle(&line[..2]).is_none());
        assert!(circle_over(&line[..1], 0.0).is_none());
        // Pratt fits the line (A = 0).
        let samples: Vec<(Vector, Real)> = line.iter().map(|p| (p * 0.1, 1.0)).collect();
        let samples: Vec<(Vector, Real)> = samples
            .into_iter()
            .chain((0..5).map(|k| (Vector::from([k as Real * 0.1 + 0.05, 0.1]), 1.0)))
            .collect();
        let f = fit(&samples, Normalisation::Pratt).unwrap();
        assert!(f.a.abs() < 1e-6, "{f:?}");
    }
}
