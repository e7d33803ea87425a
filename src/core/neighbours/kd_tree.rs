//! Neighbour search with kiddo's immutable k-d tree.
//!
//! The tree is rebuilt on every call from the finite points (wrapped into the
//! box along periodic axes). Each query collects the tree's candidates within a
//! slightly enlarged radius, around the query point and, when it is within a
//! radius of a periodic side, around its images shifted by ± the period; the
//! candidates are then tested exactly as [`BruteForce`](super::brute_force::BruteForce)
//! does (`domain.separation(&xi, &xj).norm_squared() <= radius²`), deduplicated
//! and sorted, so both searches return the same lists bit for bit.

use kiddo::SquaredEuclidean;
use rayon::prelude::*;

use super::cell_list::{
    candidate_radius, degenerate_period, empty_rows, is_finite, prefix_sum, split_rows, CHUNK,
};
use super::lists::{NeighbourSearch, Neighbours};
use crate::core::domain::Domain;
use crate::core::math::{Real, Vector, DIM};

/// The kiddo tree type: f64 coordinates, u32 items (point indices).
type Tree = kiddo::ImmutableKdTree<Real, DIM>;

/// k-d tree neighbour search; keeps its buffers from one call to the next.
#[derive(Default)]
pub struct KdTree {
    /// (point index, coordinates wrapped on periodic axes) of the finite points.
    entries: Vec<(u32, [Real; DIM])>,
    /// Per-chunk neighbour rows, concatenated into the output.
    chunks: Vec<Vec<u32>>,
}

impl std::fmt::Debug for KdTree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KdTree")
            .field("points", &self.entries.len())
            .finish()
    }
}

/// One periodic axis: lower side and period (positive).
#[derive(Clone, Copy, Debug)]
struct Period {
    /// Lower side of the box.
    min: Real,
    /// Period, > 0.
    length: Real,
}

impl Period {
    /// `x` mapped into [min, min + length).
    #[inline]
    fn wrap(&self, x: Real) -> Real {
        let s = (x - self.min).rem_euclid(self.length);
        self.min + if s >= self.length { 0.0 } else { s }
    }
}

/// Fills `out` with `queries` rows, computed in parallel by `row(i, buf)`,
/// which appends the ascending neighbours of query `i` to `buf`. The rows go
/// to one buffer per chunk of queries (kept in `chunks` for reuse), then are
/// concatenated, so the result does not depend on the thread count.
fn assemble_rows<F>(queries: usize, chunks: &mut Vec<Vec<u32>>, out: &mut Neighbours, row: F)
where
    F: Fn(usize, &mut Vec<u32>) + Sync,
{
    out.offsets.clear();
    out.offsets.resize(queries + 1, 0);
    let n_chunks = queries.div_ceil(CHUNK);
    if chunks.len() < n_chunks {
        chunks.resize_with(n_chunks, Vec::new);
    }
    let chunks = &mut chunks[..n_chunks];
    out.offsets[1..]
        .par_chunks_mut(CHUNK)
        .zip(chunks.par_iter_mut())
        .enumerate()
        .for_each(|(c, (lens, buf))| {
            buf.clear();
            for (k, len) in lens.iter_mut().enumerate() {
                let before = buf.len();
                row(c * CHUNK + k, buf);
                *len = (buf.len() - before) as u32;
            }
        });
    let total = prefix_sum(&mut out.offsets);
    // Resizing only touches the change in length when `out` is reused.
    out.indices.resize(total, 0);
    split_rows(&out.offsets, &mut out.indices)
        .into_par_iter()
        .zip(chunks.par_iter())
        .for_each(|((_, rows), buf)| rows.copy_from_slice(buf));
}

impl NeighbourSearch for KdTree {
    fn search(
        &mut self,
        positions: &[Vector],
        queries: usize,
        domain: &Domain,
        radius: Real,
        out: &mut Neighbours,
    ) {
        assert!(
            queries <= positions.len(),
            "{queries} queries but only {} points",
            positions.len()
        );
        assert!(
            positions.len() <= u32::MAX as usize,
            "too many points for u32 indices"
        );
        let periods: [Option<Period>; DIM] = std::array::from_fn(|a| {
            domain.periodic[a].then(|| Period {
                min: domain.min[a].min(domain.max[a]),
                length: (domain.max[a] - domain.min[a]).abs(),
            })
        });
        self.entries.clear();
        if !degenerate_period(domain) {
            self.entries.extend(
                positions
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| is_finite(x))
                    .map(|(i, x)| {
                        let p: [Real; DIM] = std::array::from_fn(|a| match periods[a] {
                            Some(period) => period.wrap(x[a]),
                            None => x[a],
                        });
                        (i as u32, p)
                    }),
            );
        }
        if self.entries.is_empty() {
            empty_rows(queries, out);
            return;
        }
        let tree = Tree::new_from_entries(&self.entries).expect("k-d tree construction failed");

        let mut scale: Real = 0.0;
        for (_, p) in &self.entries {
            for c in p {
                scale = scale.max(c.abs());
            }
        }
        for a in 0..DIM {
            if domain.periodic[a] {
                scale = scale.max(domain.min[a].abs()).max(domain.max[a].abs());
            }
        }
        let rc = candidate_radius(radius, scale);
        let rc2 = rc * rc;
        let r2 = radius * radius;

        assemble_rows(queries, &mut self.chunks, out, |i, buf| {
            let xi = positions[i];
            if !is_finite(&xi) {
                return;
            }
            let before = buf.len();
            // Per axis, the shifts of the query image: 0, and ± the period
            // when the query is within the radius of a periodic side.
            let mut q = [0.0; DIM];
            let mut shifts = [[0.0; 3]; DIM];
            let mut n_shifts = [1usize; DIM];
            for a in 0..DIM {
                q[a] = xi[a];
                if let Some(period) = periods[a] {
                    q[a] = period.wrap(xi[a]);
                    if q[a] - period.min <= rc {
                        shifts[a][n_shifts[a]] = period.length;
                        n_shifts[a] += 1;
                    }
                    if period.min + period.length - q[a] <= rc {
                        shifts[a][n_shifts[a]] = -period.length;
                        n_shifts[a] += 1;
                    }
                }
            }
            let images: usize = n_shifts.iter().product();
            let mut pick = [0usize; DIM];
            for _ in 0..images {
                let image: [Real; DIM] = std::array::from_fn(|a| q[a] + shifts[a][pick[a]]);
                tree.query(&image)
                    .within::<SquaredEuclidean<Real>>(rc2)
                    .unsorted()
                    .visit(|hit| {
                        let j = hit.item;
                        if j as usize != i
                            && domain
                                .separation(&xi, &positions[j as usize])
                                .norm_squared()
                                <= r2
                        {
                            buf.push(j);
                        }
                    });
                for a in 0..DIM {
                    pick[a] += 1;
                    if pick[a] < n_shifts[a] {
                        break;
                    }
                    pick[a] = 0;
                }
            }
            let row = &mut buf[before..];
            row.sort_unstable();
            if images > 1 {
                // A neighbour may have been found through several images.
                let mut kept = before;
                for k in before..buf.len() {
                    if k == before || buf[k] != buf[kept - 1] {
                        buf[kept] = buf[k];
                        kept += 1;
                    }
                }
                buf.truncate(kept);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::neighbours::cell_list::tests::{
        jittered_lattice, reuse, suite, thread_count_independent,
    };

    #[test]
    fn kd_tree_matches_brute_force() {
        suite::<KdTree>();
    }

    #[test]
    fn kd_tree_thread_count_independent() {
        thread_count_independent::<KdTree>();
    }

    #[test]
    fn kd_tree_reuse() {
        reuse::<KdTree>();
    }

    #[test]
    fn kd_tree_jittered_lattice() {
        jittered_lattice::<KdTree>(11);
    }

    #[test]
    fn period_wrap_stays_in_box() {
        let p = Period {
            min: -1.0,
            length: 2.0,
        };
        for x in [
            -1.0,
            1.0,
            -3.0,
            3.5,
            -1e-17,
            -1.0 - 1e-17,
            0.999_999_999_999_999_9,
        ] {
            let w = p.wrap(x);
            assert!((-1.0..1.0).contains(&w), "{x} -> {w}");
        }
    }
}
