//! BiCGSTAB on rayon, and its preconditioners (Jacobi, block ILU(0), multigrid).

use crate::numerics::multigrid::Multigrid;
use crate::numerics::sparse::merge_row;
pub use crate::numerics::sparse::CsrMatrix;

use crate::core::math::Real;
use rayon::prelude::*;

/// Outcome of an iterative solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    /// Iterations taken.
    pub iterations: usize,
    /// Final residual ‖b − Ax‖ / ‖b‖ (or absolute when b = 0).
    pub relative_residual: Real,
    /// Whether the tolerance was met.
    pub converged: bool,
}

impl SolveReport {
    /// This solve followed by `next` from where it ended: the iterations of
    /// both, and where `next` ended.
    pub fn then(self, next: SolveReport) -> SolveReport {
        SolveReport {
            iterations: self.iterations + next.iterations,
            ..next
        }
    }
}

/// Which preconditioner BiCGSTAB uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PreconditionerKind {
    /// Diagonal scaling.
    Jacobi,
    /// Incomplete LU without fill on contiguous blocks of rows (block Jacobi
    /// with ILU(0) blocks), one block per share of work, applied in parallel.
    BlockIlu,
    /// One V-cycle of aggregation algebraic multigrid ([`crate::numerics::multigrid`]).
    #[default]
    Multigrid,
}

/// A preconditioner M ≈ A, applied as z = M⁻¹ r.
#[derive(Clone, Debug, Default)]
pub struct Preconditioner {
    /// Which kind.
    pub kind: PreconditionerKind,
    inverse_diagonal: Vec<Real>,
    blocks: Vec<IluBlock>,
    /// The multigrid hierarchy, when that is the kind.
    pub multigrid: Multigrid,
}

/// ILU(0) factors of the diagonal block of rows [start, end).
#[derive(Clone, Debug, Default)]
struct IluBlock {
    start: usize,
    end: usize,
    /// CSR of the block (local column indices, sorted), L below and U on/above the diagonal.
    offsets: Vec<u32>,
    columns: Vec<u32>,
    values: Vec<Real>,
    diagonal_at: Vec<u32>,
}

impl IluBlock {
    fn factor(a: &CsrMatrix, start: usize, end: usize) -> IluBlock {
        let mut block = IluBlock {
            start,
            end,
            ..Default::default()
        };
        block.offsets.push(0);
        let mut row: Vec<(u32, Real)> = Vec::new();
        for i in start..end {
            row.clear();
            for k in a.offsets[i] as usize..a.offsets[i + 1] as usize {
                let c = a.columns[k] as usize;
                if c >= start && c < end {
                    row.push(((c - start) as u32, a.values[k]));
                }
            }
            row.push(((i - start) as u32, 0.0));
            let merged = merge_row(std::mem::take(&mut row));
            let local = (i - start) as u32;
            let at = block.columns.len() + merged.iter().position(|e| e.0 == local).unwrap();
            block.diagonal_at.push(at as u32);
            for (c, v) in merged {
                block.columns.push(c);
                block.values.push(v);
            }
            block.offsets.push(block.columns.len() as u32);
        }
        // IKJ ILU(0) on the block's pattern.
        let n = end - start;
        let mut position = vec![u32::MAX; n];
        for i in 0..n {
            let (a0, a1) = (block.offsets[i] as usize, block.offsets[i + 1] as usize);
            for k in a0..a1 {
                position[block.columns[k] as usize] = k as u32;
            }
            for k in a0..a1 {
                let c = block.columns[k] as usize;
                if c >= i {
                    break;
                }
                let pivot = block.values[block.diagonal_at[c] as usize];
                if pivot == 0.0 {
                    continue;
                }
                let factor = block.values[k] / pivot;
                block.values[k] = factor;
                for m in block.diagonal_at[c] as usize + 1..block.offsets[c + 1] as usize {
                    let p = position[block.columns[m] as usize];
                    if p != u32::MAX {
                        block.values[p as usize] -= factor * block.values[m];
                    }
                }
            }
            let d = block.diagonal_at[i] as usize;
            if block.values[d].abs() < 1e-300 {
                block.values[d] = 1.0;
            }
            for k in a0..a1 {
                position[block.columns[k] as usize] = u32::MAX;
            }
        }
        block
    }

    /// z = (LU)⁻¹ r on this block.
    fn solve(&self, r: &[Real], z: &mut [Real]) {
        let n = self.end - self.start;
        for i in 0..n {
            let mut s = r[i];
            for k in self.offsets[i] as usize..self.diagonal_at[i] as usize {
                s -= self.values[k] * z[self.columns[k] as usize];
            }
            z[i] = s;
        }
        for i in (0..n).rev() {
            let d = self.diagonal_at[i] as usize;
            let mut s = z[i];
            for k in d + 1..self.offsets[i + 1] as usize {
                s -= self.values[k] * z[self.columns[k] as usize];
            }
            z[i] = s / self.values[d];
        }
    }
}

impl Preconditioner {
    /// Prepares the preconditioner for the matrix `a`.
    pub fn factor(&mut self, a: &CsrMatrix) {
        let n = a.rows();
        self.inverse_diagonal.clear();
        self.blocks.clear();
        match self.kind {
            PreconditionerKind::Jacobi => {
                self.inverse_diagonal.extend(a.diagonal.iter().map(|&d| {
                    if d != 0.0 {
                        1.0 / d
                    } else {
                        1.0
                    }
                }));
            }
            PreconditionerKind::BlockIlu => {
                let count = (4 * rayon::current_num_threads()).clamp(1, n.max(1));
                let bounds: Vec<(usize, usize)> = (0..count)
                    .map(|b| (b * n / count, (b + 1) * n / count))
                    .collect();
                self.blocks = bounds
                    .into_par_iter()
                    .map(|(s, e)| IluBlock::factor(a, s, e))
                    .collect();
            }
            PreconditionerKind::Multigrid => self.multigrid.setup(a),
        }
    }

    /// z = M⁻¹ r, for the matrix `a` it was factored for.
    pub fn apply(&mut self, a: &CsrMatrix, r: &[Real], z: &mut [Real]) {
        match self.kind {
            PreconditionerKind::Jacobi => {
                z.par_iter_mut()
                    .zip(r.par_iter())
                    .zip(self.inverse_diagonal.par_iter())
                    .for_each(|((z, r), d)| *z = r * d);
            }
            PreconditionerKind::BlockIlu => {
                let mut rest = &mut z[..];
                let mut parts = Vec::with_capacity(self.blocks.len());
                for b in &self.blocks {
                    let (head, tail) = rest.split_at_mut(b.end - b.start);
                    parts.push(head);
                    rest = tail;
                }
                parts
                    .into_par_iter()
                    .zip(self.blocks.par_iter())
                    .for_each(|(z, b)| b.solve(&r[b.start..b.end], z));
            }
            PreconditionerKind::Multigrid => self.multigrid.apply(a, r, z),
        }
    }
}

/// Work vectors of BiCGSTAB, kept between solves to avoid reallocation.
#[derive(Clone, Debug, Default)]
pub struct BiCgStab {
    r: Vec<Real>,
    r0: Vec<Real>,
    p: Vec<Real>,
    v: Vec<Real>,
    s: Vec<Real>,
    t: Vec<Real>,
    y: Vec<Real>,
    z: Vec<Real>,
    /// The preconditioner.
    pub preconditioner: Preconditioner,
}

/// Chunk length of the dot product's partial sums.
const DOT_CHUNK: usize = 4096;

/// a·b, summed in fixed chunks and then in chunk order, so the result is the
/// same bit for bit whatever the number of threads and however rayon splits.
fn dot(a: &[Real], b: &[Real]) -> Real {
    let partials: Vec<Real> = a
        .par_chunks(DOT_CHUNK)
        .zip(b.par_chunks(DOT_CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(x, y)| x * y).sum::<Real>())
        .collect();
    partials.iter().sum()
}

impl BiCgStab {
    /// Frees the work vectors and the preconditioner's storage (they are
    /// rebuilt by the next solve), so that solves taken in turn do not hold
    /// their memory at the same time.
    /// The multigrid hierarchy is kept, for [`Multigrid::reuse`].
    pub fn release(&mut self) {
        let kind = self.preconditioner.kind;
        let mut multigrid = std::mem::take(&mut self.preconditioner.multigrid);
        multigrid.release_work();
        *self = BiCgStab::default();
        self.preconditioner.kind = kind;
        self.preconditioner.multigrid = multigrid;
    }

    /// Solves A x = b from the initial guess in `x`, to ‖b − Ax‖ ≤ tolerance·‖b‖
    /// (or ≤ tolerance·`scale` when b is zero), with the preconditioner
    /// factored for `a` here.
    pub fn solve(
        &mut self,
        a: &CsrMatrix,
        b: &[Real],
        x: &mut [Real],
        tolerance: Real,
        scale: Real,
        max_iterations: usize,
    ) -> SolveReport {
        self.preconditioner.factor(a);
        self.solve_prepared(a, b, x, tolerance, scale, max_iterations)
    }

    /// As [`BiCgStab::solve`], with the preconditioner as the caller prepared
    /// it for `a` (factored, or a multigrid hierarchy reused).
    pub fn solve_prepared(
        &mut self,
        a: &CsrMatrix,
        b: &[Real],
        x: &mut [Real],
        tolerance: Real,
        scale: Real,
        max_iterations: usize,
    ) -> SolveReport {
        let n = a.rows();
        for v in [
            &mut self.r,
            &mut self.r0,
            &mut self.p,
            &mut self.v,
            &mut self.s,
            &mut self.t,
            &mut self.y,
            &mut self.z,
        ] {
            v.clear();
            v.resize(n, 0.0);
        }

        let b_norm = dot(b, b).sqrt();
        let reference = if b_norm > 0.0 {
            b_norm
        } else {
            scale.max(Real::MIN_POSITIVE)
        };
        let target = tolerance * reference;

        a.multiply(x, &mut self.r);
        self.r
            .par_iter_mut()
            .zip(b.par_iter())
            .for_each(|(r, b)| *r = b - *r);
        let mut r_norm = dot(&self.r, &self.r).sqrt();
        if !r_norm.is_finite() {
            return SolveReport {
                iterations: 0,
                relative_residual: Real::NAN,
                converged: false,
            };
        }
        if r_norm <= target {
            return SolveReport {
                iterations: 0,
                relative_residual: r_norm / reference,
                converged: true,
            };
        }
        self.r0.copy_from_slice(&self.r);
        let (mut rho, mut alpha, mut omega) = (1.0, 1.0, 1.0);
        for iteration in 1..=max_iterations {
            let rho_new = dot(&self.r0, &self.r);
            if rho_new == 0.0 || !rho_new.is_finite() {
                // Breakdown: restart from the current residual.
                self.r0.copy_from_slice(&self.r);
                rho = 1.0;
                alpha = 1.0;
                omega = 1.0;
                self.p.iter_mut().for_each(|p| *p = 0.0);
                self.v.iter_mut().for_each(|v| *v = 0.0);
                continue;
            }
            let beta = (rho_new / rho) * (alpha / omega);
            rho = rho_new;
            self.p
                .par_iter_mut()
                .zip(self.r.par_iter())
                .zip(self.v.par_iter())
                .for_each(|((p, r), v)| *p = r + beta * (*p - omega * v));
            self.preconditioner.apply(a, &self.p, &mut self.y);
            a.multiply(&self.y, &mut self.v);
            let r0v = dot(&self.r0, &self.v);
            if r0v == 0.0 || !r0v.is_finite() {
                return SolveReport {
                    iterations: iteration,
                    relative_residual: r_norm / reference,
                    converged: false,
                };
            }
            alpha = rho / r0v;
            self.s
                .par_iter_mut()
                .zip(self.r.par_iter())
                .zip(self.v.par_iter())
                .for_each(|((s, r), v)| *s = r - alpha * v);
            let s_norm = dot(&self.s, &self.s).sqrt();
            if s_norm <= target {
                x.par_iter_mut()
                    .zip(self.y.par_iter())
                    .for_each(|(x, y)| *x += alpha * y);
                return SolveReport {
                    iterations: iteration,
                    relative_residual: s_norm / reference,
                    converged: true,
                };
            }
            self.preconditioner.apply(a, &self.s, &mut self.z);
            a.multiply(&self.z, &mut self.t);
            let tt = dot(&self.t, &self.t);
            omega = if tt > 0.0 {
                dot(&self.t, &self.s) / tt
            } else {
                0.0
            };
            x.par_iter_mut()
                .zip(self.y.par_iter())
                .zip(self.z.par_iter())
                .for_each(|((x, y), z)| *x += alpha * y + omega * z);
            self.r
                .par_iter_mut()
                .zip(self.s.par_iter())
                .zip(self.t.par_iter())
                .for_each(|((r, s), t)| *r = s - omega * t);
            r_norm = dot(&self.r, &self.r).sqrt();
            if !r_norm.is_finite() {
                return SolveReport {
                    iterations: iteration,
                    relative_residual: Real::NAN,
                    converged: false,
                };
            }
            if r_norm <= target {
                return SolveReport {
                    iterations: iteration,
                    relative_residual: r_norm / reference,
                    converged: true,
                };
            }
            if omega == 0.0 {
                return SolveReport {
                    iterations: iteration,
                    relative_residual: r_norm / reference,
                    converged: false,
                };
            }
        }
        SolveReport {
            iterations: max_iterations,
            relative_residual: r_norm / reference,
            converged: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A non-symmetric 1D convection–diffusion matrix.
    fn matrix(n: usize) -> CsrMatrix {
        let mut m = CsrMatrix::default();
        m.offsets.push(0);
        for i in 0..n {
            if i > 0 {
                m.columns.push(i as u32 - 1);
                m.values.push(-1.3);
            }
            m.columns.push(i as u32);
            m.values.push(2.5);
            if i + 1 < n {
                m.columns.push(i as u32 + 1);
                m.values.push(-0.7);
            }
            m.offsets.push(m.columns.len() as u32);
            m.diagonal.push(2.5);
        }
        m
    }

    #[test]
    fn bicgstab_solves_a_nonsymmetric_system() {
        let n = 500;
        let a = matrix(n);
        let exact: Vec<Real> = (0..n).map(|i| (i as Real * 0.01).sin()).collect();
        let mut b = vec![0.0; n];
        a.multiply(&exact, &mut b);
        let mut x = vec![0.0; n];
        let report = BiCgStab::default().solve(&a, &b, &mut x, 1e-10, 1.0, 1000);
        assert!(report.converged, "{report:?}");
        let mut jacobi = BiCgStab::default();
        jacobi.preconditioner.kind = PreconditionerKind::Jacobi;
        let mut xj = vec![0.0; n];
        let rj = jacobi.solve(&a, &b, &mut xj, 1e-10, 1.0, 1000);
        assert!(rj.converged, "{rj:?}");
        assert!(
            report.iterations < rj.iterations,
            "ILU {} vs Jacobi {} iterations",
            report.iterations,
            rj.iterations
        );
        let err = x
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, Real::max);
        assert!(err < 1e-8, "max error {err}");
        // A warm start at the solution takes no iteration.
        let again = BiCgStab::default().solve(&a, &b, &mut x, 1e-8, 1.0, 1000);
        assert_eq!(again.iterations, 0);
    }

    /// A non-symmetric 2D convection–diffusion matrix on an m×m grid.
    fn grid_matrix(m: usize) -> CsrMatrix {
        let mut a = CsrMatrix::default();
        a.offsets.push(0);
        for y in 0..m {
            for x in 0..m {
                let i = y * m + x;
                let mut diag = 1e-3;
                for (dx, dy, w) in [(-1i64, 0i64, 1.2), (1, 0, 0.8), (0, -1, 1.0), (0, 1, 1.0)] {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    diag += w;
                    if nx >= 0 && ny >= 0 && (nx as usize) < m && (ny as usize) < m {
                        a.columns.push((ny as usize * m + nx as usize) as u32);
                        a.values.push(-w);
                    }
                }
                a.columns.push(i as u32);
                a.values.push(diag);
                a.diagonal.push(diag);
                a.offsets.push(a.columns.len() as u32);
            }
        }
        a
    }

    #[test]
    fn multigrid_preconditioner_beats_jacobi_on_a_grid() {
        let a = grid_matrix(80);
        let n = a.rows();
        let exact: Vec<Real> = (0..n)
            .map(|i| ((i % 80) as Real * 0.1).sin() + ((i / 80) as Real * 0.07).cos())
            .collect();
        let mut b = vec![0.0; n];
        a.multiply(&exact, &mut b);
        let mut iterations = Vec::new();
        for kind in [
            PreconditionerKind::Jacobi,
            PreconditionerKind::BlockIlu,
            PreconditionerKind::Multigrid,
        ] {
            let mut solver = BiCgStab::default();
            solver.preconditioner.kind = kind;
            let mut x = vec![0.0; n];
            let report = solver.solve(&a, &b, &mut x, 1e-9, 1.0, 5000);
            assert!(report.converged, "{kind:?}: {report:?}");
            let err = x
                .iter()
                .zip(&exact)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, Real::max);
            assert!(err < 1e-5, "{kind:?}: error {err}");
            iterations.push(report.iterations);
        }
        println!(
            "iterations: Jacobi {}, block ILU(0) {}, multigrid {}",
            iterations[0], iterations[1], iterations[2]
        );
        assert!(iterations[2] * 3 < iterations[0], "{iterations:?}");
    }
}
