//! Smoothed-aggregation algebraic multigrid: a V-cycle used as the
//! preconditioner of BiCGSTAB for the pressure equation.
//!
//! Each level groups strongly coupled unknowns into aggregates (greedy, on
//! the graph of the off-diagonal entries at least `STRENGTH` of the row's
//! largest). The prolongation is the piecewise-constant P of the aggregates
//! smoothed by one damped-Jacobi step, P = (I − ωD⁻¹A)P_tent, the coarse
//! matrix the Galerkin product PᵀAP, and the cycle smooths with damped
//! Jacobi, which parallelises. The coarsest level is solved exactly (dense
//! LU): it carries the nearly free pressure level of closed boxes, which
//! smoothing cannot reach (`CYCLE_INDEX` = 2 gives W-cycles below the finest
//! level: measured no faster).
//!
//! The coarse levels ([`Hierarchy`]) are only a preconditioner: BiCGSTAB
//! solves with the current matrix whatever they were built from. They can
//! therefore be built once and reused while the matrix changes little
//! ([`Multigrid::reuse`]); the finest level's smoother always takes the
//! current matrix.

use crate::core::math::Real;
use crate::numerics::sparse::{merge_row, CsrMatrix};
use rayon::prelude::*;
use std::sync::Arc;

/// Relative size of an off-diagonal entry that makes a strong coupling.
pub const STRENGTH: Real = 0.08;
/// Damping of the Jacobi smoother.
pub const JACOBI_DAMPING: Real = 0.7;
/// Smoothing sweeps before and after the coarse correction.
pub const SWEEPS: usize = 1;
/// Visits of each coarse level per visit of the one above (2: W-cycle).
pub const CYCLE_INDEX: usize = 1;
/// Levels stop coarsening below this many unknowns.
pub const COARSEST: usize = 300;
/// The coarsest level is solved by dense LU up to this many unknowns (and
/// smoothed, as the others, above it).
pub const DIRECT_LIMIT: usize = 2000;
/// Damping of the prolongation smoothing.
pub const PROLONGATION_DAMPING: Real = 2.0 / 3.0;

/// One coarse level: its matrix and the prolongation from it to the level above.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Level {
    matrix: CsrMatrix,
    inverse_diagonal: Vec<Real>,
    /// Smoothed prolongation P (rows of the level above, columns of this
    /// one); restriction is Pᵀ.
    prolongation: CsrMatrix,
}

/// The coarse levels of one matrix, immutable once built, so a run and its
/// saved states share them.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(from = "HierarchyLevels")]
pub struct Hierarchy {
    /// Rows of the matrix it was built from.
    fine_rows: usize,
    /// Levels below the finest, coarsest last.
    levels: Vec<Level>,
    /// LU factors of the coarsest matrix, when it is solved exactly
    /// (recomputed, not stored, when a state is read back).
    coarsest: Option<nalgebra::LU<Real, nalgebra::Dyn, nalgebra::Dyn>>,
}

/// What a [`Hierarchy`] stores: everything but the factors it recomputes.
#[derive(serde::Deserialize)]
struct HierarchyLevels {
    fine_rows: usize,
    levels: Vec<Level>,
}

impl serde::Serialize for Hierarchy {
    /// As [`HierarchyLevels`], borrowed (serde's `into` would copy the levels).
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Stored<'a> {
            fine_rows: usize,
            levels: &'a [Level],
        }
        serde::Serialize::serialize(
            &Stored {
                fine_rows: self.fine_rows,
                levels: &self.levels,
            },
            serializer,
        )
    }
}

impl From<HierarchyLevels> for Hierarchy {
    fn from(stored: HierarchyLevels) -> Hierarchy {
        Hierarchy::new(stored.fine_rows, stored.levels)
    }
}

impl PartialEq for Hierarchy {
    /// The factors follow from the levels.
    fn eq(&self, other: &Hierarchy) -> bool {
        self.fine_rows == other.fine_rows && self.levels == other.levels
    }
}

impl Hierarchy {
    fn new(fine_rows: usize, levels: Vec<Level>) -> Hierarchy {
        let coarsest = levels
            .last()
            .filter(|l| l.matrix.rows() <= DIRECT_LIMIT)
            .and_then(|l| {
                let m = &l.matrix;
                let n = m.rows();
                let mut dense = nalgebra::DMatrix::<Real>::zeros(n, n);
                for i in 0..n {
                    for k in m.offsets[i] as usize..m.offsets[i + 1] as usize {
                        dense[(i, m.columns[k] as usize)] += m.values[k];
                    }
                }
                let lu = dense.lu();
                lu.is_invertible().then_some(lu)
            });
        Hierarchy {
            fine_rows,
            levels,
            coarsest,
        }
    }

    /// Builds the coarse levels of `a`.
    pub fn build(a: &CsrMatrix) -> Hierarchy {
        let mut levels: Vec<Level> = Vec::new();
        loop {
            let fine = levels.last().map_or(a, |l| &l.matrix);
            let n = fine.rows();
            // Stop when small enough, deep enough, or when aggregation no
            // longer coarsens (more than 80 % of the rows would remain).
            let coarsening = (n > COARSEST && levels.len() < 20)
                .then(|| aggregate(fine))
                .filter(|&(_, coarse_size)| coarse_size as Real <= 0.8 * n as Real);
            let Some((aggregate, coarse_size)) = coarsening else {
                break;
            };
            let prolongation = smoothed_prolongation(fine, &aggregate, &inverse_diagonal(fine));
            let matrix = galerkin_product(
                &transpose(&prolongation, coarse_size),
                fine,
                &prolongation,
                coarse_size,
            );
            levels.push(Level {
                inverse_diagonal: inverse_diagonal(&matrix),
                matrix,
                prolongation,
            });
        }
        Hierarchy::new(a.rows(), levels)
    }

    /// Rows and stored entries of each level below the finest.
    pub fn coarse_levels(&self) -> Vec<(usize, usize)> {
        self.levels
            .iter()
            .map(|l| (l.matrix.rows(), l.matrix.values.len()))
            .collect()
    }

    /// Rows of the matrix it was built from.
    pub fn fine_rows(&self) -> usize {
        self.fine_rows
    }
}

fn inverse_diagonal(m: &CsrMatrix) -> Vec<Real> {
    m.diagonal
        .iter()
        .map(|&d| if d != 0.0 { 1.0 / d } else { 0.0 })
        .collect()
}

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

/// The V-cycle: a [`Hierarchy`] and the current finest matrix's diagonal.
#[derive(Clone, Debug, Default)]
pub struct Multigrid {
    hierarchy: Arc<Hierarchy>,
    /// 1/diagonal of the current finest matrix.
    fine_inverse_diagonal: Vec<Real>,
    /// Work vectors per level, finest first: right-hand side, solution, residual.
    work: Vec<(Vec<Real>, Vec<Real>, Vec<Real>)>,
}

impl Multigrid {
    /// Builds a new hierarchy for `a`, which the cycle then uses as its
    /// finest level, without a copy: pass the same matrix to [`Multigrid::apply`].
    pub fn setup(&mut self, a: &CsrMatrix) {
        self.hierarchy = Arc::new(Hierarchy::build(a));
        self.prepare(a);
    }

    /// Uses `hierarchy` (built for an earlier matrix of the same rows) with
    /// the current `a` as the finest level. Returns false, and changes
    /// nothing, when the rows differ.
    pub fn reuse(&mut self, a: &CsrMatrix, hierarchy: &Arc<Hierarchy>) -> bool {
        if hierarchy.fine_rows != a.rows() {
            return false;
        }
        self.hierarchy = Arc::clone(hierarchy);
        self.prepare(a);
        true
    }

    fn prepare(&mut self, a: &CsrMatrix) {
        self.fine_inverse_diagonal = inverse_diagonal(a);
        let rows =
            std::iter::once(a.rows()).chain(self.hierarchy.levels.iter().map(|l| l.matrix.rows()));
        self.work = rows
            .map(|n| (vec![0.0; n], vec![0.0; n], vec![0.0; n]))
            .collect();
    }

    /// The hierarchy in use.
    pub fn hierarchy(&self) -> &Arc<Hierarchy> {
        &self.hierarchy
    }

    /// Number of levels, the finest included.
    pub fn depth(&self) -> usize {
        self.hierarchy.levels.len() + 1
    }

    /// Frees the work vectors; the hierarchy is kept.
    pub fn release_work(&mut self) {
        self.work = Vec::new();
        self.fine_inverse_diagonal = Vec::new();
    }

    /// z = M⁻¹ r: one V-cycle from z = 0, for the matrix `a` given to setup.
    pub fn apply(&mut self, a: &CsrMatrix, r: &[Real], z: &mut [Real]) {
        self.work[0].0.copy_from_slice(r);
        self.cycle(a, 0);
        z.copy_from_slice(&self.work[0].1);
    }

    fn smooth(
        matrix: &CsrMatrix,
        inverse_diagonal: &[Real],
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
                .zip(inverse_diagonal.par_iter())
                .for_each(|(((x, ax), b), d)| *x += JACOBI_DAMPING * d * (b - ax));
        }
    }

    /// Level l's matrix and inverse diagonal (0 is the finest, the caller's).
    fn level<'a>(&'a self, fine: &'a CsrMatrix, l: usize) -> (&'a CsrMatrix, &'a [Real]) {
        match l {
            0 => (fine, &self.fine_inverse_diagonal),
            _ => {
                let level = &self.hierarchy.levels[l - 1];
                (&level.matrix, &level.inverse_diagonal)
            }
        }
    }

    fn cycle(&mut self, fine: &CsrMatrix, l: usize) {
        let last = l == self.hierarchy.levels.len();
        let (b, mut x, mut residual) = std::mem::take(&mut self.work[l]);
        x.iter_mut().for_each(|v| *v = 0.0);
        if last {
            match (&self.hierarchy.coarsest, l) {
                (Some(lu), 1..) => {
                    let mut v = nalgebra::DVector::from_column_slice(&b);
                    lu.solve_mut(&mut v);
                    x.copy_from_slice(v.as_slice());
                }
                _ => {
                    let (matrix, inverse_diagonal) = self.level(fine, l);
                    Self::smooth(matrix, inverse_diagonal, &b, &mut x, &mut residual, 20)
                }
            }
            self.work[l] = (b, x, residual);
            return;
        }
        let (matrix, inverse_diagonal) = self.level(fine, l);
        Self::smooth(matrix, inverse_diagonal, &b, &mut x, &mut residual, SWEEPS);
        // The level below is visited once from the finest level and
        // CYCLE_INDEX times from coarser ones (1: a V-cycle).
        let visits = if l == 0 { 1 } else { CYCLE_INDEX };
        for _ in 0..visits {
            let (matrix, _) = self.level(fine, l);
            matrix.multiply(&x, &mut residual);
            residual
                .par_iter_mut()
                .zip(b.par_iter())
                .for_each(|(r, b)| *r = b - *r);
            let p = &self.hierarchy.levels[l].prolongation;
            {
                // r_c = Pᵀ r, scattered row by row.
                let coarse_b = &mut self.work[l + 1].0;
                coarse_b.iter_mut().for_each(|v| *v = 0.0);
                for (i, r) in residual.iter().enumerate() {
                    for k in p.offsets[i] as usize..p.offsets[i + 1] as usize {
                        coarse_b[p.columns[k] as usize] += p.values[k] * r;
                    }
                }
            }
            self.cycle(fine, l + 1);
            let p = &self.hierarchy.levels[l].prolongation;
            p.multiply(&self.work[l + 1].1, &mut residual);
            x.par_iter_mut()
                .zip(residual.par_iter())
                .for_each(|(x, e)| *x += e);
        }
        let (matrix, inverse_diagonal) = self.level(fine, l);
        Self::smooth(matrix, inverse_diagonal, &b, &mut x, &mut residual, SWEEPS);
        self.work[l] = (b, x, residual);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::linear_solver::BiCgStab;

    /// The 5-point Laplacian on an m×m grid with zero-flux sides, plus the
    /// weak pull ε·D that fixes the level as the pressure equation's does:
    /// the constant is then a mode of eigenvalue about ε.
    fn neumann_grid(m: usize, pull: Real, stretch: Real) -> CsrMatrix {
        let mut a = CsrMatrix::default();
        a.offsets.push(0);
        for y in 0..m {
            for x in 0..m {
                let i = y * m + x;
                // A coefficient field that varies, as the density does.
                let w = if x < m / 2 { 1.0 } else { stretch };
                let mut diag = 0.0;
                for (dx, dy) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if nx >= 0 && ny >= 0 && (nx as usize) < m && (ny as usize) < m {
                        a.columns.push((ny as usize * m + nx as usize) as u32);
                        a.values.push(-w);
                        diag += w;
                    }
                }
                diag *= 1.0 + pull;
                a.columns.push(i as u32);
                a.values.push(diag);
                a.diagonal.push(diag);
                a.offsets.push(a.columns.len() as u32);
            }
        }
        a
    }

    /// A right-hand side with a part off the range of the unpulled operator
    /// (a nonzero mean), as the discrete pressure equation's small
    /// incompatibility gives.
    fn incompatible_rhs(n: usize) -> Vec<Real> {
        (0..n).map(|i| (i as Real * 0.37).sin() + 1e-3).collect()
    }

    #[test]
    fn the_nearly_free_level_is_solved_on_the_coarsest_level() {
        let a = neumann_grid(120, 1e-8, 10.0);
        let b = incompatible_rhs(a.rows());
        let mut solver = BiCgStab::default();
        let mut x = vec![0.0; a.rows()];
        let report = solver.solve(&a, &b, &mut x, 1e-6, 1.0, 200);
        let hierarchy = solver.preconditioner.multigrid.hierarchy();
        let coarsest = hierarchy.coarse_levels().last().unwrap().0;
        assert!(hierarchy.coarsest.is_some(), "{coarsest} rows not factored");
        assert!(report.converged, "{report:?}");
        // Without the exact coarsest level this system stalls for tens of
        // iterations between 1e-5 and 1e-6 (docs/method.md, "The solver").
        assert!(report.iterations <= 12, "{report:?}");
    }

    #[test]
    fn a_kept_hierarchy_preconditions_a_changed_matrix() {
        let a = neumann_grid(80, 1e-8, 10.0);
        let changed = neumann_grid(80, 1e-8, 13.0);
        let b = incompatible_rhs(a.rows());
        let mut fresh = BiCgStab::default();
        let mut x = vec![0.0; a.rows()];
        let own = fresh.solve(&changed, &b, &mut x, 1e-6, 1.0, 200);
        let kept = Arc::new(Hierarchy::build(&a));
        let mut solver = BiCgStab::default();
        assert!(solver.preconditioner.multigrid.reuse(&changed, &kept));
        let mut y = vec![0.0; a.rows()];
        let reused = solver.solve_prepared(&changed, &b, &mut y, 1e-6, 1.0, 200);
        assert!(reused.converged, "{reused:?}");
        assert!(
            reused.iterations <= 2 * own.iterations,
            "{reused:?} vs {own:?}"
        );
        // A matrix of other rows is refused, and the hierarchy kept.
        let other = neumann_grid(40, 1e-8, 1.0);
        assert!(!solver.preconditioner.multigrid.reuse(&other, &kept));
        assert!(Arc::ptr_eq(
            solver.preconditioner.multigrid.hierarchy(),
            &kept
        ));
    }

    #[test]
    fn a_stored_hierarchy_reads_back_with_the_same_cycle() {
        let a = neumann_grid(60, 1e-8, 10.0);
        let built = Arc::new(Hierarchy::build(&a));
        let bytes = postcard::to_stdvec(&*built).unwrap();
        let read: Hierarchy = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(read, *built);
        let r = incompatible_rhs(a.rows());
        let cycle = |h: Arc<Hierarchy>| {
            let mut m = Multigrid::default();
            assert!(m.reuse(&a, &h));
            let mut z = vec![0.0; a.rows()];
            m.apply(&a, &r, &mut z);
            z
        };
        // The factors are recomputed, to the same bits.
        assert_eq!(cycle(built), cycle(Arc::new(read)));
    }
}
