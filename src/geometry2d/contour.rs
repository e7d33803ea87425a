//! The interface contour of the dispersed phase (fluid 2): the area it
//! encloses, the length of the fluid–fluid interface and the length of box
//! side it wets.
//!
//! **2D only** (`DIM == 2`): the method is marching squares. With another
//! `DIM` the module compiles but [`phase_contour`] panics.
//!
//! # Method
//!
//! 1. A smoothed phase indicator is built on a regular grid of nodes by
//!    Shepard interpolation of the point colour χ_j (1 for the dispersed
//!    phase, 0 for the continuous one):
//!
//!    c(x) = Σ_j W(|x − x_j| / R) χ_j / Σ_j W(|x − x_j| / R),
//!
//!    with the Wendland C2 kernel W(q) = (1 − q)⁴ (1 + 4q) for q < 1 and the
//!    support radius R = `radius`. Nodes with no point within R get c = 0.
//!    The grid spacing is about `spacing / 2` along each axis, adjusted so that
//!    a whole number of cells fits the box. On a non-periodic axis the first
//!    and last nodes lie exactly on the box sides; on a periodic axis the grid
//!    wraps (node n ≡ node 0) and the Shepard sums include the points across
//!    the periodic side (every periodic image within R).
//! 2. Marching squares at the level c = 1/2. The crossing on a cell edge is
//!    placed by linear interpolation between the two nodes of the edge. The
//!    saddle case (two diagonally opposite corners above 1/2) is resolved with
//!    the cell-centre value, the mean of the four corners: above 1/2 the two
//!    corners are joined.
//! 3. In each cell the sub-cell polygon where c > 1/2 is bounded by pieces of
//!    the cell sides and by contour segments. The sum of these polygon areas
//!    (shoelace in cell-local coordinates) is the enclosed area. It is exact
//!    for the piecewise-linear contour, needs no closed loops and is
//!    unaffected by the periodic wrap or by regions that touch a box side.
//!    The contour segments are the fluid–fluid interface; the pieces of cell
//!    sides lying on a non-periodic box side are the wetted part of the wall.
//!
//! # Accuracy
//!
//! The contour converges to the interface that lies midway between points of
//! the two phases, with two errors controlled by the ratio R / δr
//! (δr = `spacing`), not by δr alone:
//!
//! * Smoothing bias: the level-1/2 line of the smoothed indicator lies
//!   R²κ/28 on the concave side of an interface of curvature κ (1/28 is half
//!   the second moment of W along a line). Each closed contour therefore
//!   loses about πR²/14 of area (whatever its shape: ∮κ ds = 2π), and a
//!   circle of radius a loses a fraction R²/(28a²) of its perimeter.
//! * Staircase ripple: the phase boundary of points on a lattice is a
//!   staircase; the smoothing leaves a ripple of wavelength ~δr on the
//!   contour that lengthens it. Measured on a square lattice, a circle's
//!   perimeter comes out too long by about 1.6 % at R = 2.5δr, 0.9 % at
//!   3δr, 0.5 % at 3.5δr and 0.3 % at 4δr, independently of δr; the area is
//!   hardly affected.
//!
//! R ≈ 4δr keeps both near 0.5 % or below for a droplet of radius ≥ 20δr;
//! use R ≈ 2.5–3δr if only the area matters and the droplet is small. (On
//! top of this, the points themselves only sample the true shape: on a
//! lattice the area N_dispersed·δr² of a circle of radius 20δr differs from
//! πa² by up to ~0.6 %.)
//!
//! # Cost
//!
//! Points are binned in cells of size ≥ R. Where the 3×3 block of bins
//! around a node holds one phase only, c is known without the sums (0, or 1
//! where a point is within R). The Shepard sums are only done near the
//! interface, by a sweep over node rows (in parallel) of the points sorted by
//! y. The marching costs O(number of nodes). When every bin holds both
//! phases it falls back to O(N (R/δr)²) sums everywhere.
//!
//! The bins are not [`core::neighbours`](crate::core::neighbours): that
//! search lists the neighbours of each point among the points, in index
//! order, while the contour asks which phases the 3×3 block around a grid
//! node holds and sums over the points in y order. Its lists would be
//! needed for every node (about four per point), most of them only to learn
//! that the node is far from the interface.

use crate::core::domain::Domain;
use crate::core::kernel::wendland_c2;
use crate::core::math::{Real, Vector, DIM};
use rayon::prelude::*;

/// Kernel radius of the phase contours, in δr: the radius that keeps both
/// the smoothing bias and the staircase ripple small (see Accuracy above).
pub const CONTOUR_RADIUS: Real = 4.0;

/// The level-1/2 contour of the smoothed dispersed-phase indicator (2D).
///
/// Lengths in metres, areas in m² (per unit depth of the 2D plane).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Contour {
    /// Fluid–fluid interface as straight segments `[start, end]`, m, oriented
    /// with the dispersed phase (c > 1/2) on the left: they run
    /// counter-clockwise around a droplet or bubble. Points lie in the box
    /// `[domain.min, domain.max]`; a contour crossing a periodic side is cut
    /// there into pieces on both sides. Adjacent segments share bit-identical
    /// end points (except across a periodic side), so they can be chained by
    /// exact comparison.
    pub segments: Vec<[Vector; 2]>,
    /// Parts of the non-periodic box sides covered by the dispersed phase, as
    /// segments `[start, end]` on the sides, m, with the same orientation as
    /// `segments`: together the two lists close the boundary of the region.
    pub wall_segments: Vec<[Vector; 2]>,
    /// Area enclosed by the contour and, where the region touches them, by the
    /// box sides, m². Sums every dispersed region in the box.
    pub area: Real,
    /// Length of the fluid–fluid interface (sum of the `segments` lengths), m.
    /// Excludes the wetted part of the box sides.
    pub perimeter: Real,
    /// Length of box side covered by the dispersed phase (sum of the
    /// `wall_segments` lengths), m: for a droplet on a wall, its base width.
    pub wetted_length: Real,
}

impl Contour {
    /// The amplitude ε of the shape mode cos 4φ of the region the contour
    /// bounds (with the box sides it wets), about `centre`: the real part of
    /// its fourth complex moment ∫ (z − z_c)⁴ dA over πR⁶, R the radius of
    /// the contour's area, the moment by Green's theorem over the boundary
    /// (∫ f dA = ∮ F dy with ∂F/∂x = f, exact on each straight segment by
    /// three-point Gauss quadrature). For the boundary r = r₀(1 + ε cos 4φ)
    /// it is ε(1 + ε²): the moment is ∫ r⁶/6 e^{4iφ} dφ = πεr₀⁶(1 + 5ε²/2)
    /// and R⁶ = r₀⁶(1 + 3ε²/2) to that order. No other mode of a boundary
    /// near the circle contributes at first order. A square with its sides
    /// along the axes has −π²/60 = −0.164, the same square as a diamond
    /// (corners on the axes) +0.164. From the contour, not the points: it
    /// does not depend on how evenly the points fill the droplet, nor see
    /// the odd point a tip sheds as the extent does. One
    /// droplet's measure; 0 where the contour encloses nothing. A region cut
    /// by a periodic side is not closed by these pieces: there it means
    /// nothing. (2D: z = x + iy.)
    pub fn mode4_amplitude(&self, centre: Vector) -> Real {
        // Gauss–Legendre on [0, 1], exact for the degree-5 integrands.
        const NODES: [(Real, Real); 3] = [
            (0.112_701_665_379_258_3, 5.0 / 18.0),
            (0.5, 8.0 / 18.0),
            (0.887_298_334_620_741_7, 5.0 / 18.0),
        ];
        if self.area <= 0.0 {
            return 0.0;
        }
        let mut moment = 0.0;
        for [p, q] in self.segments.iter().chain(&self.wall_segments) {
            let (a, b) = (p - centre, q - centre);
            let dy = b[1] - a[1];
            for (t, w) in NODES {
                let (x, y) = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
                let (x2, y2) = (x * x, y * y);
                // F with ∂F/∂x = x⁴ − 6x²y² + y⁴.
                moment += w * x * (x2 * x2 / 5.0 - 2.0 * x2 * y2 + y2 * y2) * dy;
            }
        }
        let r2 = self.area / std::f64::consts::PI;
        moment / (std::f64::consts::PI * r2 * r2 * r2)
    }
}

/// One connected region of a contour: the interface segments and wetted wall
/// pieces that chain into its boundary (a droplet with the wall it wets; a
/// hole in a droplet is a region of its own, of negative area).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Region {
    /// Its fluid–fluid interface segments, oriented as [`Contour::segments`].
    pub segments: Vec<[Vector; 2]>,
    /// Its wetted pieces of the box sides, as [`Contour::wall_segments`].
    pub wall_segments: Vec<[Vector; 2]>,
    /// The area its boundary encloses (Green's theorem), m²: negative for a hole.
    pub area: Real,
    /// The centroid of that area, m.
    pub centroid: Vector,
}

impl Contour {
    /// The contour's connected regions: segments and wall pieces joined where
    /// they share an end point (bit-identical, see [`Contour::segments`]). A
    /// region cut by a periodic side comes out as two, one on each side.
    pub fn regions(&self) -> Vec<Region> {
        use std::collections::HashMap;
        let all: Vec<(&[Vector; 2], bool)> = self
            .segments
            .iter()
            .map(|s| (s, false))
            .chain(self.wall_segments.iter().map(|s| (s, true)))
            .collect();
        // Union–find over the pieces, joined through their end points.
        let mut parent: Vec<usize> = (0..all.len()).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let key = |v: &Vector| (v[0].to_bits(), v[1].to_bits());
        let mut first_at: HashMap<(u64, u64), usize> = HashMap::with_capacity(2 * all.len());
        for (i, (s, _)) in all.iter().enumerate() {
            for end in s.iter() {
                let j = *first_at.entry(key(end)).or_insert(i);
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a.max(b)] = a.min(b);
            }
        }
        // Each root's region, in the order the roots first appear.
        let mut index = vec![usize::MAX; all.len()];
        let mut regions: Vec<Region> = Vec::new();
        for (i, (s, wall)) in all.iter().enumerate() {
            let r = root(&mut parent, i);
            if index[r] == usize::MAX {
                index[r] = regions.len();
                regions.push(Region::default());
            }
            let k = index[r];
            if *wall {
                regions[k].wall_segments.push(**s);
            } else {
                regions[k].segments.push(**s);
            }
        }
        for region in &mut regions {
            // Green's theorem about the first vertex, for precision.
            let origin = region
                .segments
                .first()
                .or(region.wall_segments.first())
                .map_or(Vector::zeros(), |s| s[0]);
            let (mut twice_area, mut moment) = (0.0, Vector::zeros());
            for [p, q] in region.segments.iter().chain(&region.wall_segments) {
                let (a, b) = (p - origin, q - origin);
                let cross = a[0] * b[1] - a[1] * b[0];
                twice_area += cross;
                moment += (a + b) * cross;
            }
            region.area = 0.5 * twice_area;
            region.centroid = if twice_area != 0.0 {
                origin + moment / (3.0 * twice_area)
            } else {
                origin
            };
        }
        regions
    }
}

/// Measures the interface contour of the dispersed phase (2D only).
///
/// * `positions`: fluid points of both phases, m; they should roughly fill
///   the box uniformly. Points with a non-finite coordinate are ignored.
/// * `inside[i]`: whether point `i` belongs to the dispersed phase (fluid 2).
/// * `domain`: the box and its periodic axes.
/// * `spacing`: typical point spacing δr, m; the indicator grid has spacing
///   about δr / 2.
/// * `radius`: support radius R of the Shepard kernel, m; 2.5–4 δr (see the
///   module documentation for the accuracy this gives).
///
/// # Panics
/// If `positions` and `inside` differ in length, if `spacing` or `radius` is
/// not positive and finite, if the box has no positive extent, or if
/// `DIM != 2`.
pub fn phase_contour(
    positions: &[Vector],
    inside: &[bool],
    domain: &Domain,
    spacing: Real,
    radius: Real,
) -> Contour {
    assert_eq!(DIM, 2, "phase_contour is implemented for 2D only");
    assert_eq!(
        positions.len(),
        inside.len(),
        "positions and inside must have the same length"
    );
    assert!(
        spacing > 0.0 && spacing.is_finite(),
        "spacing must be positive and finite"
    );
    assert!(
        radius > 0.0 && radius.is_finite(),
        "radius must be positive and finite"
    );

    let grid = Grid::new(domain, spacing);
    let values = grid.indicator(positions, inside, domain, radius);
    grid.march(&values)
}

/// The vector (x, y), m. Written without `Vector::new` so that the module
/// still compiles when `DIM` is changed (it then panics when called).
#[inline]
fn xy(x: Real, y: Real) -> Vector {
    let mut v = Vector::zeros();
    v[0] = x;
    v[1] = y;
    v
}

/// Adds the kernel weights of one point to a run of nodes of a row: node
/// x coordinates `xs` (plus `offset`, which includes −x_p), squared vertical
/// distance `dy2`, 1/R² `inv_r2` and point colour `chi`.
#[inline]
fn accumulate(
    sum: &mut [Real],
    sum_in: &mut [Real],
    xs: &[Real],
    offset: Real,
    dy2: Real,
    inv_r2: Real,
    chi: Real,
) {
    let weight = |x: Real| {
        let dx = x + offset;
        // q ≤ 1 up to round-off in the node range; W(1) = 0.
        let q = ((dx * dx + dy2) * inv_r2).min(1.0).sqrt();
        wendland_c2(q)
    };
    if chi > 0.0 {
        for ((s, s_in), &x) in sum.iter_mut().zip(sum_in.iter_mut()).zip(xs) {
            let w = weight(x);
            *s += w;
            *s_in += w;
        }
    } else {
        for (s, &x) in sum.iter_mut().zip(xs) {
            *s += weight(x);
        }
    }
}

/// What the 3×3 block of bins around a bin holds: the indicator is uniform
/// on the nodes of the bin unless the block holds points of both phases.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Block {
    /// No dispersed point: c = 0.
    Continuous,
    /// Dispersed points only: c = 1 where a point is within R, else 0.
    Dispersed,
    /// Both phases: c from the Shepard sums.
    Mixed,
}

/// Uniform bins of edge length ≥ R over the box: every point within R of a
/// position lies in the position's bin or in one of its 8 neighbours.
struct Bins {
    /// Number of bins per axis.
    count: [usize; 2],
    /// Bin edge length per axis, m.
    size: [Real; 2],
    /// Box lower corner, m.
    min: Vector,
    /// Whether each axis wraps.
    periodic: [bool; 2],
    /// CSR starts of the bins (row-major, x fastest), plus one.
    offsets: Vec<usize>,
    /// Points wrapped into the box along periodic axes, sorted by bin, with
    /// whether they are dispersed.
    points: Vec<(Vector, bool)>,
    /// Content of the 3×3 block around each bin.
    block: Vec<Block>,
}

impl Bins {
    fn new(positions: &[Vector], inside: &[bool], domain: &Domain, radius: Real) -> Self {
        let extent = domain.extent();
        let mut count = [1usize; 2];
        let mut size = [0.0; 2];
        for a in 0..2 {
            // At least R wide; at most 1024 bins per axis (wider bins are
            // still correct, they only classify less finely).
            count[a] = ((extent[a] / radius).floor() as usize).clamp(1, 1024);
            size[a] = extent[a] / count[a] as Real;
        }
        let mut bins = Bins {
            count,
            size,
            min: domain.min,
            periodic: [domain.periodic[0], domain.periodic[1]],
            offsets: vec![0; count[0] * count[1] + 1],
            points: Vec::new(),
            block: Vec::new(),
        };
        let points: Vec<(Vector, bool)> = positions
            .iter()
            .zip(inside)
            .filter(|(p, _)| p[0].is_finite() && p[1].is_finite())
            .map(|(p, &b)| (domain.wrap(*p), b))
            .collect();
        let bin_of: Vec<usize> = points.iter().map(|(p, _)| bins.bin_of(p)).collect();
        for &b in &bin_of {
            bins.offsets[b + 1] += 1;
        }
        for b in 0..count[0] * count[1] {
            bins.offsets[b + 1] += bins.offsets[b];
        }
        let mut cursor = bins.offsets.clone();
        bins.points = vec![(Vector::zeros(), false); points.len()];
        for (point, &b) in points.into_iter().zip(&bin_of) {
            bins.points[cursor[b]] = point;
            cursor[b] += 1;
        }
        // Phases present in each bin, then in each 3×3 block.
        let has: Vec<(bool, bool)> = (0..count[0] * count[1])
            .map(|b| {
                let slice = &bins.points[bins.offsets[b]..bins.offsets[b + 1]];
                (slice.iter().any(|p| p.1), slice.iter().any(|p| !p.1))
            })
            .collect();
        bins.block = (0..count[0] * count[1])
            .map(|b| {
                let (mut dispersed, mut continuous) = (false, false);
                bins.for_block(b, |n| {
                    dispersed |= has[n].0;
                    continuous |= has[n].1;
                });
                match (dispersed, continuous) {
                    (false, _) => Block::Continuous,
                    (true, false) => Block::Dispersed,
                    (true, true) => Block::Mixed,
                }
            })
            .collect();
        bins
    }

    /// Bin index along axis `a` of coordinate `x`, clamped to the bin range.
    #[inline]
    fn axis_bin(&self, a: usize, x: Real) -> usize {
        let s = ((x - self.min[a]) / self.size[a]).floor();
        if s > 0.0 {
            (s as usize).min(self.count[a] - 1)
        } else {
            0
        }
    }

    #[inline]
    fn bin_of(&self, x: &Vector) -> usize {
        self.axis_bin(0, x[0]) + self.count[0] * self.axis_bin(1, x[1])
    }

    /// Calls `f` once for each distinct bin of the 3×3 block around bin `b`.
    fn for_block(&self, b: usize, mut f: impl FnMut(usize)) {
        let around = |a: usize, k: usize| -> ([usize; 3], usize) {
            let n = self.count[a];
            if self.periodic[a] && n >= 3 {
                ([(k + n - 1) % n, k, (k + 1) % n], 3)
            } else if self.periodic[a] {
                ([0, 1, 2], n)
            } else {
                let (lo, hi) = (k.saturating_sub(1), (k + 1).min(n - 1));
                ([lo, lo + 1, lo + 2], hi - lo + 1)
            }
        };
        let (bx, nx) = around(0, b % self.count[0]);
        let (by, ny) = around(1, b / self.count[0]);
        for &j in &by[..ny] {
            for &i in &bx[..nx] {
                f(i + self.count[0] * j);
            }
        }
    }

    /// Whether any point lies within `radius` of `x` (nearest periodic image).
    fn any_within(&self, x: &Vector, domain: &Domain, radius: Real) -> bool {
        let r2 = radius * radius;
        let mut found = false;
        self.for_block(self.bin_of(x), |b| {
            found = found
                || self.points[self.offsets[b]..self.offsets[b + 1]]
                    .iter()
                    .any(|(p, _)| domain.separation(x, p).norm_squared() < r2);
        });
        found
    }
}

/// The points that can reach a node of a mixed block, sorted by y.
struct SortedPoints {
    /// x coordinates, m.
    x: Vec<Real>,
    /// y coordinates, ascending, m.
    y: Vec<Real>,
    /// Colour χ: 1 for the dispersed phase, 0 for the continuous one.
    colour: Vec<Real>,
}

impl SortedPoints {
    /// The points of every bin whose 3×3 block contains a mixed bin.
    fn near_mixed(bins: &Bins) -> Self {
        let mut points: Vec<(Vector, Real)> = Vec::new();
        for b in 0..bins.block.len() {
            let mut near = false;
            bins.for_block(b, |n| near |= bins.block[n] == Block::Mixed);
            if near {
                let slice = &bins.points[bins.offsets[b]..bins.offsets[b + 1]];
                points.extend(slice.iter().map(|&(p, d)| (p, if d { 1.0 } else { 0.0 })));
            }
        }
        points
            .par_sort_unstable_by(|a, b| a.0[1].total_cmp(&b.0[1]).then(a.0[0].total_cmp(&b.0[0])));
        SortedPoints {
            x: points.iter().map(|p| p.0[0]).collect(),
            y: points.iter().map(|p| p.0[1]).collect(),
            colour: points.iter().map(|p| p.1).collect(),
        }
    }
}

/// The regular node grid of the smoothed indicator.
struct Grid {
    /// Number of cells per axis.
    cells: [usize; 2],
    /// Number of nodes per axis: cells + 1, or cells on a periodic axis.
    nodes: [usize; 2],
    /// Cell edge lengths, m.
    step: [Real; 2],
    /// Box lower corner, m.
    min: Vector,
    /// Box upper corner, m.
    max: Vector,
    /// Whether each axis wraps.
    periodic: [bool; 2],
}

impl Grid {
    fn new(domain: &Domain, spacing: Real) -> Self {
        let extent = domain.extent();
        let target = 0.5 * spacing;
        let mut cells = [1usize; 2];
        let mut nodes = [2usize; 2];
        let mut step = [0.0; 2];
        for a in 0..2 {
            assert!(
                extent[a] > 0.0 && extent[a].is_finite(),
                "the domain must have a positive, finite extent"
            );
            // The small tolerance keeps an exact fit (e.g. L / (δr/2) = 160)
            // from rounding up to one more cell.
            cells[a] = ((extent[a] / target - 1e-9).ceil() as usize).max(1);
            if domain.periodic[a] {
                // At least two cells, so that a wrapped cell has two distinct sides.
                cells[a] = cells[a].max(2);
                nodes[a] = cells[a];
            } else {
                nodes[a] = cells[a] + 1;
            }
            step[a] = extent[a] / cells[a] as Real;
        }
        Grid {
            cells,
            nodes,
            step,
            min: domain.min,
            max: domain.max,
            periodic: [domain.periodic[0], domain.periodic[1]],
        }
    }

    /// Coordinate along axis `a` of grid line `k` (0..=cells), m; the last
    /// line is exactly the upper box side.
    #[inline]
    fn line(&self, a: usize, k: usize) -> Real {
        if k == self.cells[a] {
            self.max[a]
        } else {
            self.min[a] + self.step[a] * k as Real
        }
    }

    /// The smoothed indicator c at every node, row-major (x fastest).
    ///
    /// Only nodes whose bin block holds both phases need the Shepard sums;
    /// elsewhere c is 0, or 1 where a (dispersed) point is within R.
    fn indicator(
        &self,
        positions: &[Vector],
        inside: &[bool],
        domain: &Domain,
        radius: Real,
    ) -> Vec<Real> {
        let [nnx, nny] = self.nodes;
        if !inside.iter().any(|&b| b) {
            return vec![0.0; nnx * nny];
        }
        let bins = Bins::new(positions, inside, domain, radius);
        let mut values = if bins.block.contains(&Block::Mixed) {
            self.shepard(&SortedPoints::near_mixed(&bins), radius)
        } else {
            vec![0.0; nnx * nny]
        };
        values.par_chunks_mut(nnx).enumerate().for_each(|(j, row)| {
            let y = self.line(1, j);
            let by = bins.axis_bin(1, y);
            for (i, v) in row.iter_mut().enumerate() {
                let x = xy(self.line(0, i), y);
                match bins.block[bins.axis_bin(0, x[0]) + bins.count[0] * by] {
                    Block::Mixed => {}
                    Block::Continuous => *v = 0.0,
                    Block::Dispersed => {
                        *v = if bins.any_within(&x, domain, radius) {
                            1.0
                        } else {
                            0.0
                        }
                    }
                }
            }
        });
        values
    }

    /// Shepard-interpolated indicator at every node, row-major (x fastest),
    /// from the given points (exact at the nodes that all of them can reach).
    ///
    /// For each node row, the points within R in y are a contiguous range of
    /// the y-sorted points (one range per periodic image); each such point
    /// adds its weight to the nodes of the row within R in x.
    fn shepard(&self, points: &SortedPoints, radius: Real) -> Vec<Real> {
        let [nnx, nny] = self.nodes;
        let r2 = radius * radius;
        let [lx, ly] = [self.max[0] - self.min[0], self.max[1] - self.min[1]];
        // Periodic images of the points to consider along y (and the index
        // range of images along x is found per point from the node range).
        let y_images: Vec<Real> = if self.periodic[1] {
            let k = (radius / ly).ceil() as i64;
            (-k..=k).map(|m| m as Real * ly).collect()
        } else {
            vec![0.0]
        };
        let inv_r2 = 1.0 / r2;
        let xs: Vec<Real> = (0..nnx).map(|i| self.line(0, i)).collect();
        let mut values = vec![0.0; nnx * nny];
        values.par_chunks_mut(nnx).enumerate().for_each(|(j, row)| {
            let yj = self.line(1, j);
            let mut sum = vec![0.0; nnx];
            let mut sum_in = vec![0.0; nnx];
            for &shift in &y_images {
                // Points with |y + shift − yj| < R.
                let lo = points.y.partition_point(|&y| y + shift <= yj - radius);
                let hi = points.y.partition_point(|&y| y + shift < yj + radius);
                for k in lo..hi {
                    let dy = points.y[k] + shift - yj;
                    let dy2 = dy * dy;
                    if dy2 >= r2 {
                        continue;
                    }
                    let half = (r2 - dy2).sqrt();
                    let xp = points.x[k];
                    let chi = points.colour[k];
                    // Node columns (unwrapped index) with |x_i − xp| ≤ half.
                    let first = ((xp - half - self.min[0]) / self.step[0]).ceil() as i64;
                    let last = ((xp + half - self.min[0]) / self.step[0]).floor() as i64;
                    if self.periodic[0] {
                        // Split the range by periodic image m of the nodes.
                        let n = nnx as i64;
                        for m in first.div_euclid(n)..=last.div_euclid(n) {
                            let a = (first - m * n).max(0) as usize;
                            let b = (last - m * n).min(n - 1) as usize;
                            let offset = m as Real * lx - xp;
                            accumulate(
                                &mut sum[a..=b],
                                &mut sum_in[a..=b],
                                &xs[a..=b],
                                offset,
                                dy2,
                                inv_r2,
                                chi,
                            );
                        }
                    } else {
                        let a = first.max(0) as usize;
                        let b = last.min(nnx as i64 - 1);
                        if b < a as i64 {
                            continue;
                        }
                        let b = b as usize;
                        accumulate(
                            &mut sum[a..=b],
                            &mut sum_in[a..=b],
                            &xs[a..=b],
                            -xp,
                            dy2,
                            inv_r2,
                            chi,
                        );
                    }
                }
            }
            for ((v, s), s_in) in row.iter_mut().zip(&sum).zip(&sum_in) {
                *v = if *s > 0.0 { s_in / s } else { 0.0 };
            }
        });
        values
    }

    /// Marching squares at level 1/2 over every cell.
    fn march(&self, values: &[Real]) -> Contour {
        let [ncx, ncy] = self.cells;
        let [nnx, nny] = self.nodes;
        let node = |i: usize, j: usize| values[(i % nnx) + nnx * (j % nny)];
        let rows: Vec<RowResult> = (0..ncy)
            .into_par_iter()
            .map(|j| {
                let mut out = RowResult::default();
                let (y0, y1) = (self.line(1, j), self.line(1, j + 1));
                for i in 0..ncx {
                    let c = [
                        node(i, j),
                        node(i + 1, j),
                        node(i + 1, j + 1),
                        node(i, j + 1),
                    ];
                    let (x0, x1) = (self.line(0, i), self.line(0, i + 1));
                    let p = [xy(x0, y0), xy(x1, y0), xy(x1, y1), xy(x0, y1)];
                    // Cell sides on a non-periodic box side:
                    // 0 bottom, 1 right, 2 top, 3 left (counter-clockwise).
                    let on_wall = [
                        !self.periodic[1] && j == 0,
                        !self.periodic[0] && i == ncx - 1,
                        !self.periodic[1] && j == ncy - 1,
                        !self.periodic[0] && i == 0,
                    ];
                    out.area += cell(&c, &p, &on_wall, &mut out.segments, &mut out.walls);
                }
                out
            })
            .collect();
        let mut contour = Contour::default();
        for row in rows {
            contour.area += row.area;
            contour.segments.extend(row.segments);
            contour.wall_segments.extend(row.walls);
        }
        let length = |s: &[Vector; 2]| (s[1] - s[0]).norm();
        contour.perimeter = contour.segments.iter().map(length).sum();
        contour.wetted_length = contour.wall_segments.iter().map(length).sum();
        contour
    }
}

/// Partial result of one row of cells.
#[derive(Default)]
struct RowResult {
    area: Real,
    segments: Vec<[Vector; 2]>,
    walls: Vec<[Vector; 2]>,
}

/// One marching-squares cell with corner values `c` and corner positions `p`
/// (counter-clockwise from the lower-left corner). Appends the contour
/// segments, and the wall pieces of the sides flagged in `on_wall`, and
/// returns the area of the cell where c > 1/2.
fn cell(
    c: &[Real; 4],
    p: &[Vector; 4],
    on_wall: &[bool; 4],
    segments: &mut Vec<[Vector; 2]>,
    walls: &mut Vec<[Vector; 2]>,
) -> Real {
    const LEVEL: Real = 0.5;
    const SNAP: Real = 1e-9;
    let b = c.map(|v| v > LEVEL);
    let n_in = b.iter().filter(|&&v| v).count();
    if n_in == 0 {
        return 0.0;
    }
    let h = p[2] - p[0];
    // Zero-length segments (a crossing snapped to a node, see below) are dropped.
    let push = |list: &mut Vec<[Vector; 2]>, a: Vector, e: Vector| {
        if a != e {
            list.push([a, e]);
        }
    };
    if n_in == 4 {
        for k in 0..4 {
            if on_wall[k] {
                push(walls, p[k], p[(k + 1) % 4]);
            }
        }
        return h[0] * h[1];
    }
    // Crossing on edge k (corner k to corner k + 1), computed from the edge's
    // canonical direction (left to right, bottom to top) so that the two cells
    // sharing the edge get bit-identical points.
    const CANONICAL: [(usize, usize); 4] = [(0, 1), (1, 2), (3, 2), (0, 3)];
    let mut x = [Vector::zeros(); 4];
    for (k, &(u, v)) in CANONICAL.iter().enumerate() {
        if b[u] != b[v] {
            let t = (LEVEL - c[u]) / (c[v] - c[u]);
            // A crossing within round-off of a node (c ≈ 1/2 there) is put
            // exactly on the node, so that the cells around the node agree.
            x[k] = if t < SNAP {
                p[u]
            } else if t > 1.0 - SNAP {
                p[v]
            } else {
                p[u] + (p[v] - p[u]) * t
            };
        }
    }
    // Shoelace over the boundary of the inside polygon(s), in coordinates
    // relative to the cell corner for precision.
    let cross = |a: &Vector, e: &Vector| {
        let (a, e) = (a - p[0], e - p[0]);
        a[0] * e[1] - a[1] * e[0]
    };
    let mut twice_area = 0.0;
    // Inside pieces of the cell sides, walked counter-clockwise.
    for k in 0..4 {
        let l = (k + 1) % 4;
        let piece = match (b[k], b[l]) {
            (true, true) => Some((p[k], p[l])),
            (true, false) => Some((p[k], x[k])),
            (false, true) => Some((x[k], p[l])),
            (false, false) => None,
        };
        if let Some((a, e)) = piece {
            twice_area += cross(&a, &e);
            if on_wall[k] {
                push(walls, a, e);
            }
        }
    }
    // Contour segments: from an exit crossing (inside to outside, walking the
    // cell counter-clockwise) to the entry crossing that closes the same
    // inside polygon.
    let saddle = n_in == 2 && b[0] == b[2];
    let joined = saddle && 0.25 * (c[0] + c[1] + c[2] + c[3]) > LEVEL;
    for e in (0..4).filter(|&e| b[e] && !b[(e + 1) % 4]) {
        let entry = match (saddle, joined) {
            (true, true) => (e + 1) % 4,
            (true, false) => (e + 3) % 4,
            // The only entry edge of the cell.
            _ => (0..4)
                .find(|&k| !b[k] && b[(k + 1) % 4])
                .unwrap_or((e + 1) % 4),
        };
        twice_area += cross(&x[e], &x[entry]);
        push(segments, x[e], x[entry]);
    }
    0.5 * twice_area
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Points on a square lattice of spacing h at the cell centres of the box.
    fn lattice(domain: &Domain, h: Real) -> Vec<Vector> {
        let e = domain.extent();
        let (nx, ny) = ((e[0] / h).round() as usize, (e[1] / h).round() as usize);
        let mut pts = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let offset = xy((i as Real + 0.5) * h, (j as Real + 0.5) * h);
                pts.push(domain.min + offset);
            }
        }
        pts
    }

    /// Deterministic (LCG) jitter of every point by up to `amplitude` per axis.
    fn jitter(points: &mut [Vector], amplitude: Real) {
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as Real / (1u64 << 53) as Real) * 2.0 - 1.0
        };
        for p in points.iter_mut() {
            p[0] += amplitude * next();
            p[1] += amplitude * next();
        }
    }

    fn unit_box() -> Domain {
        Domain::new(xy(0.0, 0.0), xy(1.0, 1.0))
    }

    /// Points strictly within `r` of `centre` (through periodic sides).
    fn in_disc(domain: &Domain, pts: &[Vector], centre: Vector, r: Real) -> Vec<bool> {
        pts.iter()
            .map(|p| domain.separation(&centre, p).norm() < r)
            .collect()
    }

    /// Contour of the disc with kernel radius `ratio` · h.
    fn disc(
        domain: &Domain,
        pts: &[Vector],
        centre: Vector,
        r: Real,
        h: Real,
        ratio: Real,
    ) -> Contour {
        phase_contour(pts, &in_disc(domain, pts, centre, r), domain, h, ratio * h)
    }

    fn rel(a: Real, b: Real) -> Real {
        (a - b) / b
    }

    /// Circle centres at several sub-lattice offsets (the lattice
    /// discretisation of a circle depends on where it sits).
    fn centres(h: Real) -> impl Iterator<Item = Vector> {
        (0..8).map(move |t| xy(0.5 + 0.137 * h * t as Real, 0.5 + 0.291 * h * t as Real))
    }

    struct Errors {
        /// Max |relative area error| against π r².
        area: Real,
        /// Mean relative area error against the point area N_in h².
        area_vs_points: Real,
        /// Max |relative perimeter error| against 2π r.
        perimeter: Real,
        /// Mean relative perimeter error against 2π r.
        perimeter_mean: Real,
    }

    fn circle_errors(n: usize, ratio: Real, jittered: bool) -> Errors {
        let d = unit_box();
        let r = 0.25;
        let h = 1.0 / n as Real;
        let mut pts = lattice(&d, h);
        if jittered {
            jitter(&mut pts, 0.2 * h);
        }
        let mut e = Errors {
            area: 0.0,
            area_vs_points: 0.0,
            perimeter: 0.0,
            perimeter_mean: 0.0,
        };
        let m = centres(h).count() as Real;
        for centre in centres(h) {
            let inside = in_disc(&d, &pts, centre, r);
            let point_area = inside.iter().filter(|&&b| b).count() as Real * h * h;
            let c = phase_contour(&pts, &inside, &d, h, ratio * h);
            assert!(c.wall_segments.is_empty() && c.wetted_length == 0.0);
            e.area = e.area.max(rel(c.area, PI * r * r).abs());
            e.area_vs_points += rel(c.area, point_area) / m;
            let ep = rel(c.perimeter, 2.0 * PI * r);
            e.perimeter = e.perimeter.max(ep.abs());
            e.perimeter_mean += ep / m;
        }
        println!(
            "circle r=0.25, h=1/{n}, R={ratio:.2}h{}: max|area err| {:.2e}, area vs N·h² {:+.2e} \
             (predicted -(R/r)²/14 = {:+.2e}), max|perimeter err| {:.2e}, mean {:+.2e}",
            if jittered { ", jittered 0.2h" } else { "" },
            e.area,
            e.area_vs_points,
            -(ratio * h / r).powi(2) / 14.0,
            e.perimeter,
            e.perimeter_mean
        );
        e
    }

    /// The indicator by direct summation over all points (nearest image).
    fn brute_force(
        grid: &Grid,
        pts: &[Vector],
        inside: &[bool],
        d: &Domain,
        radius: Real,
    ) -> Vec<Real> {
        let mut out = Vec::new();
        for j in 0..grid.nodes[1] {
            for i in 0..grid.nodes[0] {
                let x = xy(grid.line(0, i), grid.line(1, j));
                let (mut sum, mut sum_in) = (0.0, 0.0);
                for (p, &b) in pts.iter().zip(inside) {
                    let q = d.separation(&x, p).norm() / radius;
                    if q < 1.0 {
                        sum += wendland_c2(q);
                        sum_in += if b { wendland_c2(q) } else { 0.0 };
                    }
                }
                out.push(if sum > 0.0 { sum_in / sum } else { 0.0 });
            }
        }
        out
    }

    #[test]
    fn indicator_matches_direct_summation() {
        // Random points with holes in the cloud, two blobs of dispersed
        // phase (one across the sides), every combination of periodic axes,
        // and radii giving many bins or fewer than three per axis.
        let mut pts = Vec::new();
        let mut state: u64 = 12345;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as Real / (1u64 << 53) as Real
        };
        while pts.len() < 1500 {
            let p = xy(next(), 0.7 * next());
            if (p - xy(0.6, 0.3)).norm() > 0.12 {
                pts.push(p);
            }
        }
        let inside: Vec<bool> = pts
            .iter()
            .map(|p| (p - xy(0.3, 0.35)).norm() < 0.15 || p[0] > 0.93 || p[1] < 0.04)
            .collect();
        for periodic in [[false, false], [true, false], [false, true], [true, true]] {
            let mut d = Domain::new(xy(0.0, 0.0), xy(1.0, 0.7));
            d.periodic = periodic;
            for radius in [0.03, 0.08, 0.3] {
                let grid = Grid::new(&d, 0.02);
                let fast = grid.indicator(&pts, &inside, &d, radius);
                let slow = brute_force(&grid, &pts, &inside, &d, radius);
                let worst = fast
                    .iter()
                    .zip(&slow)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, Real::max);
                assert!(
                    worst < 1e-12,
                    "periodic {periodic:?}, R {radius}: deviation {worst}"
                );
                assert!(slow.iter().any(|&c| c > 0.0 && c < 1.0));
            }
        }
    }

    #[test]
    fn circle_at_fixed_kernel_ratio() {
        let e40 = circle_errors(40, 4.0, false);
        let e80 = circle_errors(80, 4.0, false);
        let e160 = circle_errors(160, 4.0, false);
        // 1 % at h = 1/80 with R = 4h.
        assert!(e80.area < 1e-2 && e80.perimeter < 1e-2);
        assert!(e160.area < 5e-3 && e160.perimeter < 1e-2);
        // The smoothing bias (against the area the points cover) shrinks as
        // (R/r)² ∝ h² and matches the predicted −(R/r)²/14 within 10 %.
        for (e, n) in [(&e40, 40.0_f64), (&e80, 80.0), (&e160, 160.0)] {
            let predicted = -(4.0 / n / 0.25).powi(2) / 14.0;
            assert!((e.area_vs_points / predicted - 1.0).abs() < 0.1);
        }
        assert!(e80.area_vs_points.abs() < 0.3 * e40.area_vs_points.abs());
        assert!(e160.area_vs_points.abs() < 0.3 * e80.area_vs_points.abs());
        // Against π r² the error improves too (it includes the lattice
        // discretisation of the circle itself).
        assert!(e80.area < e40.area && e160.area < e80.area);
    }

    #[test]
    fn circle_converges_with_kernel_radius_growing_as_sqrt_h() {
        // R = 2.5h at h = 1/40, R ∝ √h: bias ∝ h and the staircase ripple,
        // which depends on R/h only, fades.
        let ratios = [(40, 2.5), (80, 2.5 * 2f64.sqrt()), (160, 5.0)];
        let e: Vec<Errors> = ratios
            .iter()
            .map(|&(n, f)| circle_errors(n, f, false))
            .collect();
        assert!(e[0].perimeter < 2e-2 && e[1].perimeter < 1e-2 && e[2].perimeter < 3e-3);
        for k in 0..2 {
            assert!(e[k + 1].perimeter < e[k].perimeter);
            assert!(e[k + 1].area_vs_points.abs() < e[k].area_vs_points.abs());
        }
    }

    #[test]
    fn perimeter_ripple_at_usual_kernel_radii() {
        // The documented staircase ripple of a circle on a lattice.
        let mean = [(2.5, 1.6e-2), (3.0, 0.9e-2), (3.5, 0.5e-2), (4.0, 0.3e-2)];
        for (ratio, documented) in mean {
            let e = circle_errors(80, ratio, false);
            assert!((e.perimeter_mean - documented).abs() < 0.3e-2);
        }
    }

    /// The contour of a lattice of spacing `h` in the box [−0.1, 0.1]², fluid 2
    /// where `shape` (about the origin).
    fn lattice_contour(h: Real, shape: impl Fn(Real, Real) -> bool) -> Contour {
        let d = Domain::new(xy(-0.1, -0.1), xy(0.1, 0.1));
        let pts = lattice(&d, h);
        let inside: Vec<bool> = pts.iter().map(|p| shape(p[0], p[1])).collect();
        phase_contour(&pts, &inside, &d, h, CONTOUR_RADIUS * h)
    }

    #[test]
    fn the_contours_fourth_moment_reads_the_mode_4_amplitude() {
        // The square droplet's circle of equal area at 42 points per radius.
        // (At 17, the square droplet's coarse spacing, a lattice disc itself
        // reads 0.009: which lattice points fall inside has the lattice's
        // fourfold symmetry.)
        let (radius, h) = (0.0423, 0.001);
        let mode = |n: Real, epsilon: Real| {
            move |x: Real, y: Real| x.hypot(y) < radius * (1.0 + epsilon * (n * y.atan2(x)).cos())
        };
        let centre = Vector::zeros();
        let circle = lattice_contour(h, mode(4.0, 0.0)).mode4_amplitude(centre);
        assert!(circle.abs() < 1e-3, "a circle reads {circle}");
        for epsilon in [0.05, -0.05, 0.2] {
            let got = lattice_contour(h, mode(4.0, epsilon)).mode4_amplitude(centre);
            // ε(1 + ε²) (measured within 1 %).
            assert!(
                (got / (epsilon * (1.0 + epsilon * epsilon)) - 1.0).abs() < 0.02,
                "r = R(1 + {epsilon} cos 4φ) reads {got}"
            );
        }
        // Other modes enter at second order only: mode 2 with 5ε²/4 (0.003),
        // mode 8 not at all.
        let two = lattice_contour(h, mode(2.0, 0.05)).mode4_amplitude(centre);
        let eight = lattice_contour(h, mode(8.0, 0.05)).mode4_amplitude(centre);
        assert!(
            two.abs() < 4e-3 && eight.abs() < 1e-3,
            "modes 2 and 8 read {two}, {eight}"
        );
        // The square, sides along the axes, and as a diamond (their corners
        // rounded by the contour's kernel: 0.8 % low).
        let side = 0.075;
        let square = lattice_contour(h, |x, y| x.abs() < side / 2.0 && y.abs() < side / 2.0)
            .mode4_amplitude(centre);
        let diamond = lattice_contour(h, |x, y| x.abs() + y.abs() < side / 2.0_f64.sqrt())
            .mode4_amplitude(centre);
        let exact = std::f64::consts::PI.powi(2) / 60.0;
        assert!((square + exact).abs() < 0.02 * exact, "square {square}");
        assert!((diamond - exact).abs() < 0.02 * exact, "diamond {diamond}");
    }

    #[test]
    fn jittered_lattice() {
        let e40 = circle_errors(40, 4.0, true);
        let e80 = circle_errors(80, 4.0, true);
        // Coarse: r = 10h and R/r = 0.4, so the bias alone is −1.1 %.
        assert!(e40.area < 4e-2 && e40.perimeter < 1.5e-2);
        assert!(e80.area < 1e-2 && e80.perimeter < 1e-2);
    }

    #[test]
    fn segments_run_counter_clockwise_and_chain() {
        let d = unit_box();
        let h = 1.0 / 60.0;
        let centre = xy(0.47, 0.52);
        let c = disc(&d, &lattice(&d, h), centre, 0.2, h, 2.5);
        for s in &c.segments {
            let a = s[0] - centre;
            let t = s[1] - s[0];
            assert!(
                a[0] * t[1] - a[1] * t[0] > 0.0,
                "segment {s:?} is not counter-clockwise"
            );
        }
        // Each end point is exactly the start of another segment: closed loops.
        let key = |v: &Vector| (v[0].to_bits(), v[1].to_bits());
        let mut starts: Vec<_> = c.segments.iter().map(|s| key(&s[0])).collect();
        let mut ends: Vec<_> = c.segments.iter().map(|s| key(&s[1])).collect();
        starts.sort_unstable();
        ends.sort_unstable();
        assert_eq!(starts, ends);
        // Green's theorem over the closed oriented segments gives the same area.
        let green: Real = c
            .segments
            .iter()
            .map(|s| 0.5 * (s[0][0] * s[1][1] - s[0][1] * s[1][0]))
            .sum();
        assert!(
            rel(green, c.area).abs() < 1e-10,
            "green {green} vs cell sum {}",
            c.area
        );
    }

    #[test]
    fn saddle_cells() {
        let p = [xy(0.0, 0.0), xy(1.0, 0.0), xy(1.0, 1.0), xy(0.0, 1.0)];
        let (mut segs, mut walls) = (Vec::new(), Vec::new());
        // Centre 0.5 (not above): two separate corner triangles of legs t.
        let t: Real = 0.4 / 0.8;
        let a = cell(
            &[0.9, 0.1, 0.9, 0.1],
            &p,
            &[false; 4],
            &mut segs,
            &mut walls,
        );
        assert!((a - t * t).abs() < 1e-12 && segs.len() == 2);
        // Centre 0.55: the two inside corners are joined by a band.
        segs.clear();
        let t: Real = 0.4 / 0.7;
        let a = cell(
            &[0.9, 0.2, 0.9, 0.2],
            &p,
            &[false; 4],
            &mut segs,
            &mut walls,
        );
        assert!((a - (1.0 - (1.0 - t) * (1.0 - t))).abs() < 1e-12 && segs.len() == 2);
        // Joined: segments go from edge 0 to edge 1 and from edge 2 to edge 3.
        assert!(segs[0][0][1] == 0.0 && segs[0][1][0] == 1.0);
        assert!(walls.is_empty());
    }

    #[test]
    fn rectangle_area() {
        let d = unit_box();
        let h = 1.0 / 80.0;
        let pts = lattice(&d, h);
        let (x0, x1, y0, y1) = (0.3, 0.7, 0.35, 0.6);
        let inside: Vec<bool> = pts
            .iter()
            .map(|p| p[0] > x0 && p[0] < x1 && p[1] > y0 && p[1] < y1)
            .collect();
        let area = (x1 - x0) * (y1 - y0);
        let perimeter = 2.0 * (x1 - x0 + y1 - y0);
        for ratio in [2.5, 4.0] {
            let c = phase_contour(&pts, &inside, &d, h, ratio * h);
            let (ea, ep) = (rel(c.area, area), rel(c.perimeter, perimeter));
            println!("rectangle 0.4×0.25, h=1/80, R={ratio}h: area err {ea:+.2e}, perimeter err {ep:+.2e}");
            // The smoothing rounds the four corners (radius ≈ R/2): area
            // loss (4 − π)(R/2)², perimeter loss (8 − 2π)(R/2).
            let rho = 0.5 * ratio * h;
            assert!((ea * area / ((PI - 4.0) * rho * rho) - 1.0).abs() < 0.25);
            assert!((ep * perimeter / ((2.0 * PI - 8.0) * rho) - 1.0).abs() < 0.25);
        }
        // The straight sides, away from the corners, are exact.
        let c = phase_contour(&pts, &inside, &d, h, 2.5 * h);
        let bottom: Real = c
            .segments
            .iter()
            .filter(|s| s[0][0] > 0.35 && s[1][0] < 0.65 && s[0][1] < 0.45)
            .map(|s| {
                assert!((s[0][1] - y0).abs() < 1e-12 && (s[1][1] - y0).abs() < 1e-12);
                s[1][0] - s[0][0]
            })
            .sum();
        assert!(bottom > 0.29);
    }

    #[test]
    fn regions_part_the_droplets_and_keep_their_wetted_walls() {
        let d = unit_box();
        let h = 1.0 / 80.0;
        let pts = lattice(&d, h);
        // A half disc on the floor, a disc in the air and a disc with a hole.
        let inside: Vec<bool> = pts
            .iter()
            .map(|p| {
                let r = |c: Vector| (p - c).norm();
                r(xy(0.3, 0.0)) < 0.2
                    || r(xy(0.75, 0.3)) < 0.12
                    || (r(xy(0.6, 0.75)) < 0.2 && r(xy(0.6, 0.75)) > 0.1)
            })
            .collect();
        let c = phase_contour(&pts, &inside, &d, h, 4.0 * h);
        let mut regions = c.regions();
        regions.sort_by(|a, b| b.area.total_cmp(&a.area));
        assert_eq!(
            regions.len(),
            4,
            "{:?}",
            regions.iter().map(|r| r.area).collect::<Vec<_>>()
        );
        let total: Real = regions.iter().map(|r| r.area).sum();
        assert!(rel(total, c.area).abs() < 1e-10, "{total} vs {}", c.area);
        // By area: the ring's outer edge, the half disc, the disc, the hole.
        let [ring, half, air, hole] = [0, 1, 2, 3].map(|k| &regions[k]);
        assert!(
            (half.centroid - xy(0.3, 4.0 * 0.2 / (3.0 * PI))).norm() < 0.01,
            "{:?}",
            half.centroid
        );
        assert!(
            !half.wall_segments.is_empty() && half.wall_segments.iter().all(|s| s[0][1] == 0.0)
        );
        assert!(
            (air.centroid - xy(0.75, 0.3)).norm() < 1e-3,
            "{:?}",
            air.centroid
        );
        assert!(air.wall_segments.is_empty() && ring.wall_segments.is_empty());
        assert!((ring.centroid - xy(0.6, 0.75)).norm() < 1e-3 && hole.area < 0.0);
        assert!(rel(-hole.area, PI * 0.01).abs() < 0.1, "{}", hole.area);
    }

    #[test]
    fn half_disc_on_the_bottom_wall() {
        let d = unit_box();
        let r = 0.25;
        for n in [40, 80] {
            let h = 1.0 / n as Real;
            let c = disc(&d, &lattice(&d, h), xy(0.5, 0.0), r, h, 4.0);
            let ea = rel(c.area, 0.5 * PI * r * r);
            let ep = rel(c.perimeter, PI * r);
            let ew = rel(c.wetted_length, 2.0 * r);
            println!(
                "half disc r=0.25 on y=0, h=1/{n}, R=4h: area err {ea:+.2e}, \
                 perimeter err {ep:+.2e}, wetted length err {ew:+.2e}"
            );
            let tolerance = if n == 40 { 1.5e-2 } else { 1e-2 };
            assert!(ea.abs() < tolerance && ep.abs() < tolerance && ew.abs() < tolerance);
            // Wall segments lie on y = 0 and run in +x (region on the left).
            assert!(!c.wall_segments.is_empty());
            for s in &c.wall_segments {
                assert!(s[0][1] == 0.0 && s[1][1] == 0.0 && s[1][0] > s[0][0]);
            }
            // Interface and wall segments close the region: Green's theorem agrees.
            let green: Real = c
                .segments
                .iter()
                .chain(&c.wall_segments)
                .map(|s| 0.5 * (s[0][0] * s[1][1] - s[0][1] * s[1][0]))
                .sum();
            assert!(rel(green, c.area).abs() < 1e-10);
        }
    }

    #[test]
    fn circle_across_periodic_sides_matches_unshifted() {
        let h = 1.0 / 80.0;
        let r = 0.25;
        let mut d = unit_box();
        d.periodic = [true, false];
        let pts = lattice(&d, h);
        // Shifts by whole lattice steps: the same point set up to the wrap.
        let centred = disc(&d, &pts, xy(0.5, 0.5), r, h, 4.0);
        let shifted = disc(&d, &pts, xy(0.05, 0.5), r, h, 4.0);
        println!(
            "periodic x: area {} vs {}, perimeter {} vs {}",
            shifted.area, centred.area, shifted.perimeter, centred.perimeter
        );
        assert!(rel(shifted.area, centred.area).abs() < 1e-9);
        assert!(rel(shifted.perimeter, centred.perimeter).abs() < 1e-9);
        assert!(shifted.wall_segments.is_empty() && shifted.wetted_length == 0.0);
        assert!(shifted
            .segments
            .iter()
            .any(|s| s[0][0] == 0.0 || s[1][0] == 0.0));
        assert!(shifted
            .segments
            .iter()
            .any(|s| s[0][0] == 1.0 || s[1][0] == 1.0));
        assert!(rel(shifted.area, PI * r * r).abs() < 1e-2);
        assert!(rel(shifted.perimeter, 2.0 * PI * r).abs() < 1e-2);
        // The same disc in a non-periodic box.
        let closed = disc(&unit_box(), &pts, xy(0.5, 0.5), r, h, 4.0);
        assert!(rel(closed.area, centred.area).abs() < 1e-9);
        assert!(rel(closed.perimeter, centred.perimeter).abs() < 1e-9);

        // Periodic in both axes, centred near a corner: the disc is cut in four.
        d.periodic = [true, true];
        let corner = disc(&d, &pts, xy(0.05, 0.9625), r, h, 4.0);
        assert!(rel(corner.area, centred.area).abs() < 1e-9);
        assert!(rel(corner.perimeter, centred.perimeter).abs() < 1e-9);
        assert!(corner.wetted_length == 0.0);
    }

    #[test]
    fn band_across_periodic_axis() {
        // A horizontal band spanning a periodic x axis: no ends, exact area.
        let mut d = Domain::new(xy(0.0, 0.0), xy(2.0, 1.0));
        d.periodic = [true, false];
        let h = 1.0 / 40.0;
        let pts = lattice(&d, h);
        let inside: Vec<bool> = pts.iter().map(|p| p[1] > 0.3 && p[1] < 0.55).collect();
        let c = phase_contour(&pts, &inside, &d, h, 3.0 * h);
        assert!((c.area - 0.5).abs() < 1e-12, "area {}", c.area);
        assert!(
            (c.perimeter - 4.0).abs() < 1e-12,
            "perimeter {}",
            c.perimeter
        );
        assert!(c.wetted_length == 0.0);
    }

    #[test]
    fn empty_and_full() {
        let d = unit_box();
        let h = 1.0 / 40.0;
        let pts = lattice(&d, h);
        let none = phase_contour(&pts, &vec![false; pts.len()], &d, h, 2.5 * h);
        assert_eq!(none, Contour::default());
        let all = phase_contour(&pts, &vec![true; pts.len()], &d, h, 2.5 * h);
        assert!((all.area - 1.0).abs() < 1e-12);
        assert!(all.perimeter == 0.0 && all.segments.is_empty());
        assert!((all.wetted_length - 4.0).abs() < 1e-12);
        assert_eq!(phase_contour(&[], &[], &d, h, 2.5 * h), Contour::default());
        // Points of the dispersed phase only in one corner, nothing elsewhere:
        // nodes without points are c = 0.
        let few = [xy(0.1, 0.1)];
        let c = phase_contour(&few, &[true], &d, h, 2.5 * h);
        assert!(c.area > 0.0 && c.area < PI * (2.5 * h).powi(2));
    }

    #[test]
    fn ellipse() {
        let d = unit_box();
        let h = 1.0 / 80.0;
        let pts = lattice(&d, h);
        let (a, b) = (0.3, 0.15);
        let inside: Vec<bool> = pts
            .iter()
            .map(|p| ((p[0] - 0.5) / a).powi(2) + ((p[1] - 0.5) / b).powi(2) < 1.0)
            .collect();
        let c = phase_contour(&pts, &inside, &d, h, 4.0 * h);
        // Ramanujan's second approximation (relative error ~1e-7 here).
        let l = ((a - b) / (a + b)).powi(2);
        let perimeter = PI * (a + b) * (1.0 + 3.0 * l / (10.0 + (4.0 - 3.0 * l).sqrt()));
        let ea = rel(c.area, PI * a * b);
        let ep = rel(c.perimeter, perimeter);
        println!("ellipse 0.3×0.15, h=1/80, R=4h: area err {ea:+.2e}, perimeter err {ep:+.2e}");
        assert!(ea.abs() < 1e-2 && ep.abs() < 1e-2);
    }

    /// Timing for 10⁵ points (prints; the bound is loose for slow machines).
    #[test]
    fn hundred_thousand_points() {
        let d = unit_box();
        let h = 1.0 / 316.0;
        let pts = lattice(&d, h);
        let inside = in_disc(&d, &pts, xy(0.5, 0.5), 0.25);
        for ratio in [2.5, 4.0] {
            let _ = phase_contour(&pts, &inside, &d, h, ratio * h); // warm-up
            let runs = 5;
            let start = std::time::Instant::now();
            let mut c = Contour::default();
            for _ in 0..runs {
                c = phase_contour(&pts, &inside, &d, h, ratio * h);
            }
            let ms = start.elapsed().as_secs_f64() * 1e3 / runs as Real;
            println!(
                "{} points, R={ratio}h, {} threads: {ms:.1} ms per call, area err {:+.2e}, perimeter err {:+.2e}",
                pts.len(),
                rayon::current_num_threads(),
                rel(c.area, PI * 0.0625),
                rel(c.perimeter, PI * 0.5)
            );
            assert!(ms < 2000.0);
        }
        // Worst case: a random phase per point, so that every bin is mixed.
        let mut state: u64 = 7;
        let random: Vec<bool> = (0..pts.len())
            .map(|_| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                state >> 63 == 1
            })
            .collect();
        for ratio in [2.5, 4.0] {
            let start = std::time::Instant::now();
            let c = phase_contour(&pts, &random, &d, h, ratio * h);
            let ms = start.elapsed().as_secs_f64() * 1e3;
            println!(
                "{} points, R={ratio}h, random phases (all bins mixed): {ms:.1} ms, area {:.3}",
                pts.len(),
                c.area
            );
            assert!(ms < 5000.0);
        }
    }
}
