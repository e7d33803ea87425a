//! Aggregation algebraic multigrid: a V-cycle used as the preconditioner of
//! BiCGSTAB for the pressure equation.
//!
//! Each level groups strongly coupled unknowns into aggregates (greedy, on
//! the graph of the off-diagonal entries at least `STRENGTH` of the row's
//! largest). The prolongation is the piecewise-constant P of the aggregates
//! smoothed by one damped-Jacobi step, P = (I − ωD⁻¹A)P_tent (smoothed
//! aggregation; `SMOOTHED`), the coarse matrix the Galerkin product PᵀAP, and
//! the cycle smooths with damped Jacobi, which parallelises. Without the
//! smoothing (plain aggregation) the coarse correction is too short and is
//! scaled by `OVER_CORRECTION`. The cycle is a V-cycle (`CYCLE_INDEX` = 2 gives
//! W-cycles below the finest level: measured no faster).

use crate::core::math::Real;
use crate::numerics::sparse::{merge_row, CsrMatrix};
use rayon::prelude::*;

/// Relative size of an off-diagonal entry that makes a strong coupling.
pub const STRENGTH: Real = 0.08;
/// Damping of the Jacobi smoother.
pub const JACOBI_DAMPING: Real = 0.7;
/// Scale of the coarse-grid correction.
pub const OVER_CORRECTION: Real = 1.6;
/// Smoothing sweeps before and after the coarse correction.
pub const SWEEPS: usize = 1;
/// Visits of each coarse level per visit of the one above (2: W-cycle).
pub const CYCLE_INDEX: usize = 1;
/// Levels stop coarsening below this many unknowns.
pub const COARSEST: usize = 300;

#[derive(Clone, Debug, Default)]
struct Level {
    matrix: CsrMatrix,
    inverse_diagonal: Vec<Real>,
    /// Aggregate (coarse unknown) of each unknown of this level.
    aggregate: Vec<u32>,
    /// Smoothed prolongation P (rows of this level, columns of the next),
    /// when smoothed aggregation is on; restriction is Pᵀ.
    prolongation: Option<CsrMatrix>,
}

/// Whether the prolongation is smoothed by one damped-Jacobi step.
pub const SMOOTHED: bool = true;
/// Damping of the prolongation smoothing.
pub const PROLONGATION_DAMPING: Real = 2.0 / 3.0;

/// P = (I − ω D⁻¹A) P_tent for the tentative P of the aggregates.
fn smoothed_prolongation(a: &CsrMatrix, agg: &[u32], inverse_diagonal: &[Real]) -> CsrMatrix {
    let n = a.rows();
    let rows: Vec<Vec<(u32, Real)>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let scale = PROLONGATION_DAMPING * inverse_diagonal[i];
            let mut row: Vec<(u32, Real)> =
                Vec::with_capacity(a.offsets[i + 1] as usize - a.offsets[i] as usize + 1);
            row.push((agg[i], 1.0));
            for k in a.offsets[i] as usize..a.offsets[i + 1] as usize {
                row.push((agg[a.columns[k] as usize], -scale * a.values[k]));
            }
            merge_row(row)
        })
        .collect();
    from_rows(rows)
}

/// Transpose of `m` (whose columns number `columns`).
fn transpose(m: &CsrMatrix, columns: usize) -> CsrMatrix {
    let mut counts = vec![0u32; columns + 1];
    for &c in &m.columns {
        counts[c as usize + 1] += 1;
    }
    for k in 0..columns {
        counts[k + 1] += counts[k];
    }
    let mut t = CsrMatrix {
        offsets: counts.clone(),
        columns: vec![0; m.columns.len()],
        values: vec![0.0; m.values.len()],
        diagonal: vec![0.0; columns],
    };
    let mut next = counts;
    for i in 0..m.rows() {
        for k in m.offsets[i] as usize..m.offsets[i + 1] as usize {
            let c = m.columns[k] as usize;
            let at = next[c] as usize;
            t.columns[at] = i as u32;
            t.values[at] = m.values[k];
            next[c] += 1;
        }
    }
    t
}

/// The coarse matrix RAP (R = Pᵀ given as rows over fine unknowns), coarse row
/// by coarse row with a dense accumulator, without forming AP.
fn galerkin_product(r: &CsrMatrix, a: &CsrMatrix, p: &CsrMatrix, columns: usize) -> CsrMatrix {
    let rows: Vec<Vec<(u32, Real)>> = (0..r.rows())
        .into_par_iter()
        .map_init(
            || (vec![0.0; columns], vec![false; columns], Vec::<u32>::new()),
            |(acc, seen, touched), coarse_row| {
                for q in r.offsets[coarse_row] as usize..r.offsets[coarse_row + 1] as usize {
                    let i = r.columns[q] as usize;
                    let weight = r.values[q];
                    for k in a.offsets[i] as usize..a.offsets[i + 1] as usize {
                        let j = a.columns[k] as usize;
                        let v = weight * a.values[k];
                        for m in p.offsets[j] as usize..p.offsets[j + 1] as usize {
                            let c = p.columns[m] as usize;
                            if !seen[c] {
                                seen[c] = true;
                                touched.push(c as u32);
                            }
                            acc[c] += v * p.values[m];
                        }
                    }
                }
                touched.sort_unstable();
                let row = touched.iter().map(|&c| (c, acc[c as usize])).collect();
                for &c in touched.iter() {
                    acc[c as usize] = 0.0;
                    seen[c as usize] = false;
                }
                touched.clear();
                row
            },
        )
        .collect();
    from_rows(rows)
}

/// The multigrid hierarchy of one matrix.
#[derive(Clone, Debug, Default)]
pub struct Multigrid {
    levels: Vec<Level>,
    /// Rows of the finest matrix (level 0 holds no copy of it).
    fine_rows: usize,
    /// Work vectors per level: right-hand side, solution, residual.
    work: Vec<(Vec<Real>, Vec<Real>, Vec<Real>)>,
}

fn from_rows(rows: Vec<Vec<(u32, Real)>>) -> CsrMatrix {
    let mut m = CsrMatrix::default();
    m.offsets.push(0);
    for (i, row) in rows.iter().enumerate() {
        let mut d = 0.0;
        for &(c, v) in row {
            m.columns.push(c);
            m.values.push(v);
            if c as usize == i {
                d += v;
            }
        }
        m.diagonal.push(d);
        m.offsets.push(m.columns.len() as u32);
    }
    m
}

/// Greedy aggregation on strong couplings. Returns the aggregate of each row and their count.
fn aggregate(a: &CsrMatrix) -> (Vec<u32>, usize) {
    let n = a.rows();
    const NONE: u32 = u32::MAX;
    let strong = |i: usize| {
        let (s, e) = (a.offsets[i] as usize, a.offsets[i + 1] as usize);
        let largest = (s..e)
            .filter(|&k| a.columns[k] as usize != i)
            .map(|k| a.values[k].abs())
            .fold(0.0, Real::max);
        (s..e).filter(move |&k| {
            a.columns[k] as usize != i && a.values[k].abs() >= STRENGTH * largest && largest > 0.0
        })
    };
    let mut agg = vec![NONE; n];
    let mut count = 0u32;
    // Pass 1: a root and its strong neighbours, where none is taken yet.
    for i in 0..n {
        if agg[i] != NONE {
            continue;
        }
        if strong(i).all(|k| agg[a.columns[k] as usize] == NONE) {
            agg[i] = count;
            for k in strong(i) {
                agg[a.columns[k] as usize] = count;
            }
            count += 1;
        }
    }
    // Pass 2: the rest join the aggregate of their strongest aggregated neighbour.
    let snapshot = agg.clone();
    for (i, g) in agg.iter_mut().enumerate() {
        if *g != NONE {
            continue;
        }
        let best = strong(i)
            .filter(|&k| snapshot[a.columns[k] as usize] != NONE)
            .max_by(|&x, &y| a.values[x].abs().total_cmp(&a.values[y].abs()));
        if let Some(k) = best {
            *g = snapshot[a.columns[k] as usize];
        }
    }
    // Pass 3: isolated rows are aggregates of their own.
    for a in agg.iter_mut() {
        if *a == NONE {
            *a = count;
            count += 1;
        }
    }
    (agg, count as usize)
}

/// Galerkin coarse matrix PᵀAP for piecewise-constant P.
fn coarse_matrix(a: &CsrMatrix, agg: &[u32], coarse: usize) -> CsrMatrix {
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); coarse];
    for (i, &g) in agg.iter().enumerate() {
        members[g as usize].push(i as u32);
    }
    let rows: Vec<Vec<(u32, Real)>> = members
        .par_iter()
        .map(|fine_rows| {
            let mut row: Vec<(u32, Real)> = Vec::new();
            for &i in fine_rows {
                let i = i as usize;
                for k in a.offsets[i] as usize..a.offsets[i + 1] as usize {
                    row.push((agg[a.columns[k] as usize], a.values[k]));
                }
            }
            merge_row(row)
        })
        .collect();
    from_rows(rows)
}

impl Multigrid {
    /// Builds the hierarchy for `a` (which the cycle then uses as its finest
    /// level, without a copy: pass the same matrix to [`Multigrid::apply`]).
    pub fn setup(&mut self, a: &CsrMatrix) {
        self.levels.clear();
        self.fine_rows = a.rows();
        let mut matrix = CsrMatrix::default();
        loop {
            let fine = if self.levels.is_empty() { a } else { &matrix };
            let n = fine.rows();
            let inverse_diagonal = fine
                .diagonal
                .iter()
                .map(|&d| if d != 0.0 { 1.0 / d } else { 0.0 })
                .collect();
            // The coarsest level: small enough, deep enough, or aggregation
            // no longer coarsens (more than 80 % of the rows would remain).
            let coarsening = (n > COARSEST && self.levels.len() < 20)
                .then(|| aggregate(fine))
                .filter(|&(_, coarse_size)| coarse_size as Real <= 0.8 * n as Real);
            let Some((aggregate, coarse_size)) = coarsening else {
                self.levels.push(Level {
                    matrix: std::mem::take(&mut matrix),
                    inverse_diagonal,
                    aggregate: Vec::new(),
                    prolongation: None,
                });
                break;
            };
            let (next, prolongation) = if SMOOTHED {
                let p = smoothed_prolongation(fine, &aggregate, &inverse_diagonal);
                let coarse = galerkin_product(&transpose(&p, coarse_size), fine, &p, coarse_size);
                (coarse, Some(p))
            } else {
                (coarse_matrix(fine, &aggregate, coarse_size), None)
            };
            let own = std::mem::replace(&mut matrix, next);
            self.levels.push(Level {
                matrix: own,
                inverse_diagonal,
                aggregate,
                prolongation,
            });
        }
        self.work = self
            .levels
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let n = if k == 0 {
                    self.fine_rows
                } else {
                    l.matrix.rows()
                };
                (vec![0.0; n], vec![0.0; n], vec![0.0; n])
            })
            .collect();
    }

    /// Number of levels.
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// z = M⁻¹ r: one V-cycle from z = 0, for the matrix `a` given to setup.
    pub fn apply(&mut self, a: &CsrMatrix, r: &[Real], z: &mut [Real]) {
        self.work[0].0.copy_from_slice(r);
        self.cycle(a, 0);
        z.copy_from_slice(&self.work[0].1);
    }

    fn smooth(
        matrix: &CsrMatrix,
        level: &Level,
        b: &[Real],
        x: &mut [Real],
        residual: &mut [Real],
        sweeps: usize,
    ) {
        for _ in 0..sweeps {
            matrix.multiply(x, residual);
            x.par_iter_mut()
                .zip(residual.par_iter())
                .zip(b.par_iter())
                .zip(level.inverse_diagonal.par_iter())
                .for_each(|(((x, ax), b), d)| *x += JACOBI_DAMPING * d * (b - ax));
        }
    }

    fn cycle(&mut self, fine: &CsrMatrix, l: usize) {
        let last = l + 1 == self.levels.len();
        let (b, mut x, mut residual) = std::mem::take(&mut self.work[l]);
        x.iter_mut().for_each(|v| *v = 0.0);
        let level = &self.levels[l];
        let matrix = if l == 0 { fine } else { &level.matrix };
        if last {
            Self::smooth(matrix, level, &b, &mut x, &mut residual, 20);
            self.work[l] = (b, x, residual);
            return;
        }
        Self::smooth(matrix, level, &b, &mut x, &mut residual, SWEEPS);
        // The level below is visited once from the finest level and
        // CYCLE_INDEX times from coarser ones (1: a V-cycle).
        let visits = if l == 0 { 1 } else { CYCLE_INDEX };
        for _ in 0..visits {
            let level = &self.levels[l];
            let matrix = if l == 0 { fine } else { &level.matrix };
            matrix.multiply(&x, &mut residual);
            residual
                .par_iter_mut()
                .zip(b.par_iter())
                .for_each(|(r, b)| *r = b - *r);
            {
                let coarse_b = &mut self.work[l + 1].0;
                coarse_b.iter_mut().for_each(|v| *v = 0.0);
                match &level.prolongation {
                    // r_c = Pᵀ r, scattered row by row.
                    Some(p) => {
                        for (i, r) in residual.iter().enumerate() {
                            for k in p.offsets[i] as usize..p.offsets[i + 1] as usize {
                                coarse_b[p.columns[k] as usize] += p.values[k] * r;
                            }
                        }
                    }
                    None => {
                        for (g, r) in level.aggregate.iter().zip(residual.iter()) {
                            coarse_b[*g as usize] += r;
                        }
                    }
                }
            }
            self.cycle(fine, l + 1);
            let level = &self.levels[l];
            let coarse_x = &self.work[l + 1].1;
            match &level.prolongation {
                Some(p) => {
                    p.multiply(coarse_x, &mut residual);
                    x.par_iter_mut()
                        .zip(residual.par_iter())
                        .for_each(|(x, e)| *x += e);
                }
                None => x
                    .par_iter_mut()
                    .zip(level.aggregate.par_iter())
                    .for_each(|(x, &g)| *x += OVER_CORRECTION * coarse_x[g as usize]),
            }
        }
        let level = &self.levels[l];
        let matrix = if l == 0 { fine } else { &level.matrix };
        Self::smooth(matrix, level, &b, &mut x, &mut residual, SWEEPS);
        self.work[l] = (b, x, residual);
    }
}
