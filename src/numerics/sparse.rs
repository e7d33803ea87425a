//! Square sparse matrices in compressed-sparse-row form, with the point
//! cloud's neighbour lists as their sparsity.

use crate::core::math::Real;
use rayon::prelude::*;

/// Sorts sparse row entries by column and sums the entries of equal columns.
pub(crate) fn merge_row(mut row: Vec<(u32, Real)>) -> Vec<(u32, Real)> {
    row.sort_unstable_by_key(|e| e.0);
    let mut merged: Vec<(u32, Real)> = Vec::with_capacity(row.len());
    for (c, v) in row {
        match merged.last_mut() {
            Some(last) if last.0 == c => last.1 += v,
            _ => merged.push((c, v)),
        }
    }
    merged
}

/// A square sparse matrix in compressed-sparse-row form.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CsrMatrix {
    /// Row starts, one per row plus one.
    pub offsets: Vec<u32>,
    /// Column of each stored entry.
    pub columns: Vec<u32>,
    /// Value of each stored entry.
    pub values: Vec<Real>,
    /// Diagonal entry of each row (for the preconditioner).
    pub diagonal: Vec<Real>,
}

impl CsrMatrix {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Rebuilds the matrix with one row per query point of `neighbours`, each
    /// row holding the diagonal first and then one entry per neighbour, and
    /// fills the rows in parallel: `fill(i, columns, values)` writes row i
    /// and returns its right-hand side, stored in `rhs`. The diagonal (for
    /// preconditioners) is the sum of the row's entries in column i.
    pub fn fill_neighbour_rows(
        &mut self,
        neighbours: &crate::core::neighbours::Neighbours,
        rhs: &mut Vec<Real>,
        fill: impl Fn(usize, &mut [u32], &mut [Real]) -> Real + Sync,
    ) {
        let n = neighbours.len();
        self.offsets.clear();
        self.offsets.push(0);
        for i in 0..n {
            let len = self.offsets[i] + neighbours.of(i).len() as u32 + 1;
            self.offsets.push(len);
        }
        let nnz = *self.offsets.last().unwrap() as usize;
        self.columns.resize(nnz, 0);
        self.values.resize(nnz, 0.0);
        self.diagonal.resize(n, 0.0);
        rhs.resize(n, 0.0);
        let col_rows = crate::core::operators::rows_mut(&mut self.columns, &self.offsets);
        let val_rows = crate::core::operators::rows_mut(&mut self.values, &self.offsets);
        col_rows
            .into_par_iter()
            .zip(val_rows)
            .zip(self.diagonal.par_iter_mut())
            .zip(rhs.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((cols, vals), diag), b))| {
                *b = fill(i, cols, vals);
                *diag = cols
                    .iter()
                    .zip(vals.iter())
                    .filter(|(c, _)| **c as usize == i)
                    .map(|(_, v)| v)
                    .sum();
            });
    }

    /// y = A x.
    pub fn multiply(&self, x: &[Real], y: &mut [Real]) {
        y.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, yi)| {
                let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
                let mut s = 0.0;
                for k in a..b {
                    s += self.values[k] * x[self.columns[k] as usize];
                }
                *yi = s;
            });
    }
}
