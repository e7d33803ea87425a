//! Uniform cell list: the default neighbour search.
//!
//! The points are sorted into a uniform grid whose cells are at least a third
//! of the radius wide (a counting sort into a cell → points CSR table), so
//! every neighbour of a point lies within [`SUBDIV`] cells of its own along
//! each axis. Periodic axes span exactly the domain box and wrap their cell
//! indices; other axes span the bounding box of the points, so points outside
//! the domain box (e.g. wall points) are handled like any other.
//!
//! The queries are processed in cell order, which keeps the scanned cells in
//! cache whatever the order of the points, into per-chunk buffers that are
//! then gathered into the rows in index order. The result does not depend on
//! the thread count.
//!
//! Distances are computed exactly as [`BruteForce`](super::brute_force::BruteForce) does
//! (`domain.separation(&xi, &xj).norm_squared() <= radius²`), so both searches
//! return the same lists bit for bit, even for points at exactly the radius.

use rayon::prelude::*;

use super::lists::{NeighbourSearch, Neighbours};
use crate::core::domain::Domain;
use crate::core::math::{Real, Vector, DIM};

/// Points handled by one parallel work unit.
pub(super) const CHUNK: usize = 1024;

/// Marks a point that is in no cell (a non-finite coordinate).
const NO_CELL: u32 = u32::MAX;

/// Cells per radius: cells are at least radius / `SUBDIV` wide, and a query
/// scans (2 `SUBDIV` + 1)^DIM cells. Finer cells scan less area (5.4 r² for 3
/// against 9 r² for 1, in 2D) and, for index orders that follow space, give
/// rows that are nearly sorted already; 3 was the fastest of 1 to 4 in the
/// benchmark.
const SUBDIV: usize = 3;

/// Uniform-grid neighbour search; keeps its buffers from one call to the next.
#[derive(Clone, Debug, Default)]
pub struct CellList {
    /// Linear cell index of every point, or [`NO_CELL`].
    cell_of: Vec<u32>,
    /// Slot of every point in `sorted_ids`, or [`NO_CELL`].
    slot_of: Vec<u32>,
    /// Start of each cell in `sorted_ids`, one per cell plus one.
    cell_start: Vec<u32>,
    /// Fill cursor of each cell during the counting sort.
    cursor: Vec<u32>,
    /// Point indices grouped by cell, ascending within a cell.
    sorted_ids: Vec<u32>,
    /// Positions in the order of `sorted_ids`, for contiguous scans.
    sorted_pos: Vec<Vector>,
    /// Per slot: start of the row of its point in the chunk buffer.
    row_start: Vec<u32>,
    /// Per slot: length of the row of its point.
    row_len: Vec<u32>,
    /// Per chunk of slots: the rows of its points, one after the other.
    chunks: Vec<Vec<u32>>,
}

/// One axis of the grid.
#[derive(Clone, Copy, Debug)]
struct Axis {
    /// Coordinate of the lower side of cell 0.
    origin: Real,
    /// Reciprocal of the cell width.
    inv_width: Real,
    /// Number of cells (at least one).
    cells: usize,
    /// Whether cell indices wrap around.
    periodic: bool,
}

impl Axis {
    /// The cell holding coordinate `x` (finite).
    #[inline]
    fn cell(&self, x: Real) -> usize {
        // `as` saturates, so far-away coordinates stay in range.
        let c = ((x - self.origin) * self.inv_width).floor() as i64;
        if self.periodic {
            c.rem_euclid(self.cells as i64) as usize
        } else {
            c.clamp(0, self.cells as i64 - 1) as usize
        }
    }

    /// The distinct cells within `SUBDIV` of cell `c` (itself included),
    /// ascending, as one or two runs of consecutive cells `(first, last)`.
    #[inline]
    fn runs(&self, c: usize) -> ([(usize, usize); 2], usize) {
        let (n, k) = (self.cells, SUBDIV);
        if !self.periodic {
            ([(c.saturating_sub(k), (c + k).min(n - 1)), (0, 0)], 1)
        } else if n <= 2 * k + 1 {
            ([(0, n - 1), (0, 0)], 1)
        } else if c < k {
            ([(0, c + k), (n + c - k, n - 1)], 2)
        } else if c + k >= n {
            ([(0, c + k - n), (c - k, n - 1)], 2)
        } else {
            ([(c - k, c + k), (0, 0)], 1)
        }
    }
}

/// The radius used to size cells or to collect candidates: slightly larger
/// than `radius` so that rounding in cell indices or in a library's distance
/// never loses a pair that the exact test keeps. `scale` is the largest
/// coordinate magnitude involved.
pub(super) fn candidate_radius(radius: Real, scale: Real) -> Real {
    radius.abs() * (1.0 + 1e-9) + scale * 1e-12
}

/// Whether every coordinate of `x` is finite. A point with a non-finite
/// coordinate is at a NaN or infinite distance from every point, so it is
/// nobody's neighbour and has none.
#[inline]
pub(super) fn is_finite(x: &Vector) -> bool {
    x.iter().all(|c| c.is_finite())
}

/// Whether a periodic axis of `domain` has no usable period (zero or not
/// finite); the minimum image is then NaN, and no pair is ever in range.
pub(super) fn degenerate_period(domain: &Domain) -> bool {
    (0..DIM).any(|a| {
        let l = domain.max[a] - domain.min[a];
        domain.periodic[a] && !(l.is_finite() && l != 0.0)
    })
}

/// Sorts a neighbour row: insertion sort, which is linear on the nearly
/// sorted rows that index orders following space give, switching to
/// `sort_unstable` as soon as the row turns out to be far from sorted.
#[inline]
pub(super) fn sort_row(row: &mut [u32]) {
    let mut moves = 0;
    for k in 1..row.len() {
        let v = row[k];
        let mut m = k;
        while m > 0 && row[m - 1] > v {
            row[m] = row[m - 1];
            m -= 1;
        }
        row[m] = v;
        moves += k - m;
        if moves > row.len() {
            row.sort_unstable();
            return;
        }
    }
}

/// Sets `out` to `queries` empty rows.
pub(super) fn empty_rows(queries: usize, out: &mut Neighbours) {
    out.offsets.clear();
    out.offsets.resize(queries + 1, 0);
    out.indices.clear();
}

/// Turns row lengths stored in `offsets[1..]` into row starts; returns the
/// number of pairs.
pub(super) fn prefix_sum(offsets: &mut [u32]) -> usize {
    let mut total: u32 = 0;
    for o in offsets.iter_mut().skip(1) {
        total = total
            .checked_add(*o)
            .expect("more than u32::MAX neighbour pairs");
        *o = total;
    }
    total as usize
}

/// Splits `indices` into the pieces that hold the rows of consecutive chunks
/// of [`CHUNK`] queries, as (first query, rows) pairs.
pub(super) fn split_rows<'a>(
    offsets: &[u32],
    indices: &'a mut [u32],
) -> Vec<(usize, &'a mut [u32])> {
    let queries = offsets.len() - 1;
    let mut parts = Vec::with_capacity(queries.div_ceil(CHUNK));
    let mut rest = indices;
    for first in (0..queries).step_by(CHUNK) {
        let last = (first + CHUNK).min(queries);
        let (part, tail) = rest.split_at_mut((offsets[last] - offsets[first]) as usize);
        parts.push((first, part));
        rest = tail;
    }
    parts
}

/// The binned points and what a query needs to scan them.
struct Scan<'a> {
    /// The grid axes.
    axes: [Axis; DIM],
    /// Linear cell index step along each axis.
    stride: [usize; DIM],
    /// Start of each cell in `ids`, one per cell plus one.
    cell_start: &'a [u32],
    /// Point indices grouped by cell.
    ids: &'a [u32],
    /// Positions in the order of `ids`.
    pos: &'a [Vector],
    /// The domain, for the minimum image.
    domain: &'a Domain,
    /// Per axis: |separation| up to which the minimum image is the identity.
    no_wrap: [Real; DIM],
    /// Squared radius.
    r2: Real,
}

/// Most cells a query scans across the outer axes (1..DIM).
const MAX_ROWS: usize = (2 * SUBDIV + 1).pow(DIM as u32 - 1);

impl Scan<'_> {
    /// Appends the ascending neighbours of point `i`, at `xi` in cell `cell`,
    /// to `buf`.
    #[inline]
    fn row<const PERIODIC: bool>(&self, i: usize, xi: &Vector, cell: usize, buf: &mut Vec<u32>) {
        // Linear index of the first cell of each row of cells to scan (one
        // per combination of cells along the outer axes), ascending.
        let mut rows = [0usize; MAX_ROWS];
        let mut n_rows = 1;
        for a in 1..DIM {
            let axis = &self.axes[a];
            let (runs, n_runs) = axis.runs((cell / self.stride[a]) % axis.cells);
            let mut next = [0usize; MAX_ROWS];
            let mut n_next = 0;
            for &base in &rows[..n_rows] {
                for &(first, last) in &runs[..n_runs] {
                    for c in first..=last {
                        next[n_next] = base + c * self.stride[a];
                        n_next += 1;
                    }
                }
            }
            rows = next;
            n_rows = n_next;
        }
        let rows = &rows[..n_rows];
        // Along axis 0 the cells of a run are contiguous in `ids`.
        let (runs, n_runs) = self.axes[0].runs(cell % self.axes[0].cells);
        let runs = &runs[..n_runs];
        let range = |base: usize, &(first, last): &(usize, usize)| {
            self.cell_start[base + first] as usize..self.cell_start[base + last + 1] as usize
        };

        // Branch-free filter: every candidate is written, and the write
        // position advances only for a hit.
        let before = buf.len();
        let candidates: usize = rows
            .iter()
            .flat_map(|&base| runs.iter().map(move |run| range(base, run).len()))
            .sum();
        buf.resize(before + candidates, 0);
        let mut hits = before;
        for &base in rows {
            for run in runs {
                let r = range(base, run);
                for (&j, xj) in self.ids[r.clone()].iter().zip(&self.pos[r]) {
                    let mut d = xj - xi;
                    // Bit-identical to `domain.separation(xi, xj)`: below
                    // `no_wrap`, round(d / l) = 0 and the wrap is the identity.
                    if PERIODIC && (0..DIM).any(|a| d[a].abs() > self.no_wrap[a]) {
                        d = self.domain.min_image(d);
                    }
                    buf[hits] = j;
                    hits += usize::from((d.norm_squared() <= self.r2) & (j as usize != i));
                }
            }
        }
        buf.truncate(hits);
        sort_row(&mut buf[before..]);
    }
}

impl CellList {
    /// Lays the grid over the finite points of `positions`. Returns `None`
    /// when there is no finite point.
    fn grid(positions: &[Vector], domain: &Domain, radius: Real) -> Option<[Axis; DIM]> {
        type Bounds = ([Real; DIM], [Real; DIM]);
        let merge = |(mut lo, mut hi): Bounds, (l, h): Bounds| {
            for a in 0..DIM {
                lo[a] = lo[a].min(l[a]);
                hi[a] = hi[a].max(h[a]);
            }
            (lo, hi)
        };
        let empty = || ([Real::INFINITY; DIM], [Real::NEG_INFINITY; DIM]);
        let (lo, hi) = positions
            .par_iter()
            .filter(|x| is_finite(x))
            .fold(empty, |b, x| merge(b, ((*x).into(), (*x).into())))
            .reduce(empty, merge);
        if lo[0] > hi[0] {
            return None;
        }
        // Per axis: origin, extent, periodic.
        let mut spans = [(0.0, 0.0, false); DIM];
        let mut scale: Real = 0.0;
        for a in 0..DIM {
            spans[a] = if domain.periodic[a] {
                let min = domain.min[a].min(domain.max[a]);
                let max = domain.min[a].max(domain.max[a]);
                scale = scale.max(min.abs()).max(max.abs());
                (min, max - min, true)
            } else {
                (lo[a], hi[a] - lo[a], false)
            };
            scale = scale.max(lo[a].abs()).max(hi[a].abs());
        }
        // Cells at least 1/SUBDIV of the (slightly enlarged) radius wide;
        // wider if the grid would otherwise have far more cells than points.
        let cap = (2 * positions.len()).clamp(64, u32::MAX as usize / 2) as Real;
        let mut width = (candidate_radius(radius, scale) / SUBDIV as Real).max(Real::MIN_POSITIVE);
        // Each pass divides the cell count by at least 1.01^DIM: a few
        // thousand passes at most reach a single cell.
        loop {
            if !width.is_finite() {
                // A single cell along every axis: scan everything.
                return Some(std::array::from_fn(|a| Axis {
                    origin: spans[a].0,
                    inv_width: 0.0,
                    cells: 1,
                    periodic: spans[a].2,
                }));
            }
            let counts = spans.map(|(_, extent, periodic)| {
                let n = (extent / width).floor();
                if periodic {
                    n.max(1.0)
                } else {
                    n + 1.0
                }
            });
            let total: Real = counts.iter().product();
            if total <= cap {
                return Some(std::array::from_fn(|a| {
                    let (origin, extent, periodic) = spans[a];
                    let cells = counts[a] as usize;
                    let w = if periodic {
                        extent / cells as Real
                    } else {
                        width
                    };
                    Axis {
                        origin,
                        inv_width: 1.0 / w,
                        cells,
                        periodic,
                    }
                }));
            }
            width *= (total / cap).powf(1.0 / DIM as Real).max(1.01);
        }
    }

    /// Counting sort of the finite points into the cells of `axes`; returns
    /// the linear index stride of each axis.
    fn bin(&mut self, positions: &[Vector], axes: &[Axis; DIM]) -> [usize; DIM] {
        let mut stride = [1usize; DIM];
        for a in 1..DIM {
            stride[a] = stride[a - 1] * axes[a - 1].cells;
        }
        let n_cells = stride[DIM - 1] * axes[DIM - 1].cells;
        positions
            .par_iter()
            .map(|x| {
                if is_finite(x) {
                    (0..DIM)
                        .map(|a| axes[a].cell(x[a]) * stride[a])
                        .sum::<usize>() as u32
                } else {
                    NO_CELL
                }
            })
            .collect_into_vec(&mut self.cell_of);

        self.cell_start.clear();
        self.cell_start.resize(n_cells + 1, 0);
        for &c in &self.cell_of {
            if c != NO_CELL {
                self.cell_start[c as usize + 1] += 1;
            }
        }
        for c in 0..n_cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        let binned = self.cell_start[n_cells] as usize;
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.cell_start[..n_cells]);
        self.sorted_ids.resize(binned, 0);
        self.sorted_pos.resize(binned, Vector::zeros());
        self.slot_of.resize(positions.len(), 0);
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.slot_of[i] = if c == NO_CELL {
                NO_CELL
            } else {
                let slot = &mut self.cursor[c as usize];
                self.sorted_ids[*slot as usize] = i as u32;
                self.sorted_pos[*slot as usize] = positions[i];
                *slot += 1;
                *slot - 1
            };
        }
        stride
    }
}

impl NeighbourSearch for CellList {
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
            positions.len() < NO_CELL as usize,
            "too many points for u32 indices"
        );
        let grid = if degenerate_period(domain) {
            None
        } else {
            Self::grid(positions, domain, radius)
        };
        let Some(axes) = grid else {
            // No pair can be in range.
            empty_rows(queries, out);
            return;
        };
        let stride = self.bin(positions, &axes);
        let CellList {
            cell_of,
            slot_of,
            cell_start,
            sorted_ids,
            sorted_pos,
            row_start,
            row_len,
            chunks,
            ..
        } = self;
        let scan = Scan {
            axes,
            stride,
            cell_start,
            ids: sorted_ids,
            pos: sorted_pos,
            domain,
            no_wrap: std::array::from_fn(|a| {
                if domain.periodic[a] {
                    0.49 * (domain.max[a] - domain.min[a]).abs()
                } else {
                    Real::INFINITY
                }
            }),
            r2: radius * radius,
        };

        // Rows in cell order, per chunk of slots.
        let binned = sorted_ids.len();
        row_start.resize(binned, 0);
        row_len.resize(binned, 0);
        let n_chunks = binned.div_ceil(CHUNK);
        if chunks.len() < n_chunks {
            chunks.resize_with(n_chunks, Vec::new);
        }
        let periodic = domain.has_periodic();
        row_start
            .par_chunks_mut(CHUNK)
            .zip(row_len.par_chunks_mut(CHUNK))
            .zip(chunks[..n_chunks].par_iter_mut())
            .enumerate()
            .for_each(|(c, ((starts, lens), buf))| {
                buf.clear();
                for (k, (start, len)) in starts.iter_mut().zip(lens).enumerate() {
                    let slot = c * CHUNK + k;
                    let i = scan.ids[slot] as usize;
                    let before = buf.len();
                    if i < queries {
                        let (xi, cell) = (&scan.pos[slot], cell_of[i] as usize);
                        if periodic {
                            scan.row::<true>(i, xi, cell, buf);
                        } else {
                            scan.row::<false>(i, xi, cell, buf);
                        }
                    }
                    *start = before as u32;
                    *len = (buf.len() - before) as u32;
                }
            });

        // Gather the rows in index order.
        out.offsets.clear();
        out.offsets.resize(queries + 1, 0);
        out.offsets[1..]
            .par_iter_mut()
            .zip(&slot_of[..queries])
            .for_each(|(o, &s)| *o = if s == NO_CELL { 0 } else { row_len[s as usize] });
        let total = prefix_sum(&mut out.offsets);
        // Resizing only touches the change in length when `out` is reused.
        out.indices.resize(total, 0);
        let (row_start, row_len, chunks, slot_of) = (&*row_start, &*row_len, &*chunks, &*slot_of);
        split_rows(&out.offsets, &mut out.indices)
            .into_par_iter()
            .for_each(|(first, rows)| {
                let mut at = 0;
                for &s in &slot_of[first..(first + CHUNK).min(queries)] {
                    if s == NO_CELL {
                        continue;
                    }
                    let s = s as usize;
                    let (start, len) = (row_start[s] as usize, row_len[s] as usize);
                    rows[at..at + len].copy_from_slice(&chunks[s / CHUNK][start..start + len]);
                    at += len;
                }
            });
    }
}

#[cfg(test)]
pub(crate) mod tests {
    //! Checks against [`BruteForce`]; the helpers are shared with the k-d tree tests.

    use super::*;
    use crate::core::neighbours::BruteForce;
    use rand::{Rng, SeedableRng};

    /// Deterministic random generator for the tests.
    pub(crate) fn rng(seed: u64) -> rand::rngs::StdRng {
        rand::rngs::StdRng::seed_from_u64(seed)
    }

    /// Uniform random points in [min, max].
    pub(crate) fn random_points(n: usize, min: Vector, max: Vector, seed: u64) -> Vec<Vector> {
        let mut rng = rng(seed);
        (0..n)
            .map(|_| Vector::from_fn(|a, _| rng.gen_range(min[a]..=max[a])))
            .collect()
    }

    /// A row-major lattice of `n[0] × n[1] × …` points of spacing `h` from `min`
    /// (cell-centred when `centred`).
    pub(crate) fn lattice(n: [usize; DIM], h: Real, min: Vector, centred: bool) -> Vec<Vector> {
        let total: usize = n.iter().product();
        let shift = if centred { 0.5 } else { 0.0 };
        (0..total)
            .map(|mut k| {
                let mut x = min;
                for a in 0..DIM {
                    x[a] += ((k % n[a]) as Real + shift) * h;
                    k /= n[a];
                }
                x
            })
            .collect()
    }

    /// Points per axis of a lattice of about `points` points.
    pub(crate) fn side(points: usize) -> usize {
        (points as Real).powf(1.0 / DIM as Real).round() as usize
    }

    /// A box from `min` to `max` with the given periodic axes.
    pub(crate) fn domain(min: Vector, max: Vector, periodic: [bool; DIM]) -> Domain {
        Domain { min, max, periodic }
    }

    /// Runs `search` and [`BruteForce`] and asserts identical results; returns
    /// the number of pairs so callers can check the case is not trivial.
    pub(crate) fn check<S: NeighbourSearch>(
        search: &mut S,
        positions: &[Vector],
        queries: usize,
        domain: &Domain,
        radius: Real,
    ) -> usize {
        let mut expected = Neighbours::default();
        BruteForce.search(positions, queries, domain, radius, &mut expected);
        // Stale content must be overwritten.
        let mut got = Neighbours {
            offsets: vec![7, 9],
            indices: vec![3, 1, 4],
        };
        search.search(positions, queries, domain, radius, &mut got);
        assert_eq!(got.len(), queries);
        if got != expected {
            for (i, x) in positions[..queries].iter().enumerate() {
                assert_eq!(
                    got.of(i),
                    expected.of(i),
                    "row {i} of {queries}, point {x:?}"
                );
            }
            panic!("offsets differ");
        }
        expected.pair_count()
    }

    /// The whole comparison suite, run for every search type.
    pub(crate) fn suite<S: NeighbourSearch + Default>() {
        let unit = Vector::from_element(1.0);
        let zero = Vector::zeros();
        let mut s = S::default();

        // (a) Random points in a box, several radii.
        let pts = random_points(3000, zero, unit, 1);
        for &r in &[0.0, 0.01, 0.05, 0.13] {
            let pairs = check(
                &mut s,
                &pts,
                pts.len(),
                &domain(zero, unit, [false; DIM]),
                r,
            );
            assert!(r == 0.0 || pairs > 0);
        }

        // (b) Lattices with the radius exactly 3h, and around it.
        for &(h, centred) in &[
            (0.1, false),
            (0.01, true),
            (1.0 / 30.0, true),
            (0.37, false),
        ] {
            let n = [side(1600); DIM];
            let min = Vector::from_element(-0.3);
            let pts = lattice(n, h, min, centred);
            let max = min + Vector::from_element(n[0] as Real * h);
            for &r in &[
                3.0 * h,
                3.0 * h * (1.0 + 1e-12),
                3.0 * h * (1.0 - 1e-12),
                2.0 * h,
                h,
            ] {
                for periodic in periodic_options() {
                    let pairs = check(&mut s, &pts, pts.len(), &domain(min, max, periodic), r);
                    assert!(pairs > 0);
                }
            }
        }

        // (c) Periodic axes with points crowding the sides.
        let pts_sides: Vec<Vector> = random_points(2000, zero, unit, 2)
            .into_iter()
            .map(|x| {
                x.map(|c| {
                    if c < 0.5 {
                        c * 0.1
                    } else {
                        1.0 - (1.0 - c) * 0.1
                    }
                })
            })
            .collect();
        for periodic in periodic_options() {
            for &r in &[0.02, 0.07, 0.3] {
                check(
                    &mut s,
                    &pts_sides,
                    pts_sides.len(),
                    &domain(zero, unit, periodic),
                    r,
                );
            }
            // A point exactly on each side and corner.
            let mut edge = pts_sides.clone();
            edge.extend([zero, unit, Vector::from_element(0.5)]);
            check(
                &mut s,
                &edge,
                edge.len(),
                &domain(zero, unit, periodic),
                0.05,
            );
        }

        // (d) Fewer queries than points: extra points outside the box (walls).
        let mut pts = random_points(1500, zero, unit, 3);
        let fluid = pts.len();
        pts.extend(random_points(300, Vector::from_element(-0.04), zero, 4));
        pts.extend(random_points(300, unit, Vector::from_element(1.04), 5));
        for periodic in periodic_options() {
            let pairs = check(&mut s, &pts, fluid, &domain(zero, unit, periodic), 0.06);
            assert!(pairs > 0);
            check(&mut s, &pts, 0, &domain(zero, unit, periodic), 0.06);
            check(&mut s, &pts, 10, &domain(zero, unit, periodic), 0.06);
        }

        // (e) Few points or none.
        let d = domain(zero, unit, [false; DIM]);
        check(&mut s, &[], 0, &d, 0.1);
        check(&mut s, &[Vector::from_element(0.5)], 1, &d, 0.1);
        check(&mut s, &[Vector::from_element(0.5)], 0, &d, 0.1);
        let two = [Vector::from_element(0.5), Vector::from_element(0.55)];
        assert_eq!(check(&mut s, &two, 2, &d, 0.1), 2);
        let same = [Vector::from_element(0.5); 3];
        assert_eq!(check(&mut s, &same, 3, &d, 0.0), 6);
        for periodic in periodic_options() {
            let d = domain(zero, unit, periodic);
            check(&mut s, &[], 0, &d, 0.1);
            check(&mut s, &[zero, unit], 2, &d, 0.1);
        }

        // (f) Periodic boxes only about one to three radii wide.
        for &width_in_radii in &[0.6, 1.0, 1.5, 2.0, 2.2, 3.0, 3.5] {
            let r = 0.1;
            let max = Vector::from_element(width_in_radii * r);
            let pts = random_points(400, zero, max, 6);
            for periodic in periodic_options() {
                check(&mut s, &pts, pts.len(), &domain(zero, max, periodic), r);
            }
        }

        // Many coincident points (more than a k-d tree bucket holds).
        let mut piles = vec![Vector::from_element(0.25); 100];
        piles.extend(vec![Vector::from_element(0.75); 100]);
        piles.extend(random_points(100, zero, unit, 12));
        for periodic in periodic_options() {
            check(
                &mut s,
                &piles,
                piles.len(),
                &domain(zero, unit, periodic),
                0.0,
            );
            check(
                &mut s,
                &piles,
                piles.len(),
                &domain(zero, unit, periodic),
                0.1,
            );
        }

        // Non-finite positions are nobody's neighbours.
        let mut bad = random_points(200, zero, unit, 7);
        bad[3][0] = Real::NAN;
        bad[10][DIM - 1] = Real::INFINITY;
        for periodic in periodic_options() {
            check(&mut s, &bad, bad.len(), &domain(zero, unit, periodic), 0.2);
        }

        // Points far from a small radius (many cells would be needed).
        let mut spread = random_points(100, zero, unit, 8);
        spread.push(Vector::from_element(1e6));
        spread.push(Vector::from_element(-1e300));
        check(&mut s, &spread, spread.len(), &d, 1e-4);
        check(&mut s, &spread, spread.len(), &d, 0.3);
    }

    /// Every combination of periodic axes.
    pub(crate) fn periodic_options() -> Vec<[bool; DIM]> {
        (0..1usize << DIM)
            .map(|m| std::array::from_fn(|a| m >> a & 1 == 1))
            .collect()
    }

    /// Reusing one search object on different inputs gives fresh, correct results.
    /// Each periodic option on a lattice of 10⁴ points jittered by ±0.2 h.
    pub(crate) fn jittered_lattice<S: NeighbourSearch + Default>(seed: u64) {
        let mut rng = rng(seed);
        let h = 1.0 / side(10_000) as Real;
        let pts: Vec<Vector> = lattice([side(10_000); DIM], h, Vector::zeros(), true)
            .into_iter()
            .map(|x| x + Vector::from_fn(|_, _| rng.gen_range(-0.2 * h..0.2 * h)))
            .collect();
        let max = Vector::from_element(1.0);
        for periodic in periodic_options() {
            check(
                &mut S::default(),
                &pts,
                pts.len(),
                &domain(Vector::zeros(), max, periodic),
                3.0 * h,
            );
        }
    }

    pub(crate) fn reuse<S: NeighbourSearch + Default>() {
        let unit = Vector::from_element(1.0);
        let zero = Vector::zeros();
        let mut s = S::default();
        let big = lattice([side(3600); DIM], 1.0 / side(3600) as Real, zero, true);
        let small = random_points(50, Vector::from_element(2.0), Vector::from_element(2.5), 9);
        let mut periodic = [false; DIM];
        periodic[0] = true;
        check(&mut s, &big, big.len(), &domain(zero, unit, periodic), 0.05);
        check(
            &mut s,
            &small,
            small.len(),
            &domain(zero, unit, [false; DIM]),
            0.1,
        );
        check(&mut s, &big, 100, &domain(zero, unit, [false; DIM]), 0.03);
        check(&mut s, &small, 20, &domain(zero, unit, [true; DIM]), 0.2);
    }

    #[test]
    fn every_algorithm_agrees() {
        use crate::core::neighbours::NeighbourAlgorithm;
        let pts = random_points(2000, Vector::zeros(), Vector::from_element(1.0), 13);
        let mut periodic = [false; DIM];
        periodic[DIM - 1] = true;
        let d = domain(Vector::zeros(), Vector::from_element(1.0), periodic);
        let results: Vec<Neighbours> = [
            NeighbourAlgorithm::BruteForce,
            NeighbourAlgorithm::CellList,
            NeighbourAlgorithm::KdTree,
        ]
        .into_iter()
        .map(|algorithm| {
            let mut out = Neighbours::default();
            algorithm.build().search(&pts, 1500, &d, 0.04, &mut out);
            out
        })
        .collect();
        assert!(results[0].pair_count() > 0);
        assert_eq!(results[1], results[0]);
        assert_eq!(results[2], results[0]);
    }

    /// Results on one thread equal those on the default pool.
    pub(crate) fn thread_count_independent<S: NeighbourSearch + Default>() {
        let pts = random_points(20_000, Vector::zeros(), Vector::from_element(1.0), 14);
        let mut periodic = [false; DIM];
        periodic[0] = true;
        let d = domain(Vector::zeros(), Vector::from_element(1.0), periodic);
        let run = || {
            let mut out = Neighbours::default();
            S::default().search(&pts, 15_000, &d, 0.02, &mut out);
            out
        };
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(run);
        let three = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap()
            .install(run);
        assert!(one.pair_count() > 0);
        assert_eq!(one, run());
        assert_eq!(three, one);
    }

    #[test]
    fn cell_list_thread_count_independent() {
        thread_count_independent::<CellList>();
    }

    #[test]
    fn cell_list_matches_brute_force() {
        suite::<CellList>();
    }

    #[test]
    fn cell_list_reuse() {
        reuse::<CellList>();
    }

    #[test]
    fn cell_list_jittered_lattice() {
        jittered_lattice::<CellList>(10);
    }

    #[test]
    fn axis_runs_visit_each_cell_once() {
        for cells in 1..12 {
            for periodic in [false, true] {
                let axis = Axis {
                    origin: 0.0,
                    inv_width: 1.0,
                    cells,
                    periodic,
                };
                for c in 0..cells {
                    let (runs, n) = axis.runs(c);
                    let visited: Vec<usize> = runs[..n].iter().flat_map(|&(f, l)| f..=l).collect();
                    let k = SUBDIV;
                    let mut expected: Vec<usize> = if periodic {
                        (c + cells * k - k..=c + cells * k + k)
                            .map(|m| m % cells)
                            .collect()
                    } else {
                        (c.saturating_sub(k)..=(c + k).min(cells - 1)).collect()
                    };
                    expected.sort_unstable();
                    expected.dedup();
                    assert_eq!(visited, expected, "cells {cells} periodic {periodic} c {c}");
                }
            }
        }
    }
}
