//! Cell list vs k-d tree on jittered lattices, radius 3 spacings, build + query.
//!
//! Run with `cargo bench --bench neighbours`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use mpldd::core::domain::Domain;
use mpldd::core::math::{Real, Vector, DIM};
use mpldd::core::neighbours::{CellList, KdTree, NeighbourSearch, Neighbours};
use rand::{Rng, SeedableRng};

/// About `n` points on a lattice of spacing `h` filling a box of aspect ratio
/// 2.5 : 1, each moved by up to ±0.25 h per axis; returns the points and the box.
fn jittered_lattice(n: usize, h: Real, seed: u64) -> (Vec<Vector>, Domain) {
    let ny = ((n as Real / 2.5).sqrt().round() as usize).max(1);
    let mut counts = [ny; DIM];
    counts[0] = n.div_ceil(ny.pow(DIM as u32 - 1));
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let total: usize = counts.iter().product();
    let points = (0..total)
        .map(|mut k| {
            let mut x = Vector::zeros();
            for a in 0..DIM {
                x[a] = ((k % counts[a]) as Real + 0.5 + rng.gen_range(-0.25..0.25)) * h;
                k /= counts[a];
            }
            x
        })
        .collect();
    let max = Vector::from_fn(|a, _| counts[a] as Real * h);
    (points, Domain::new(Vector::zeros(), max))
}

/// Benchmarks one search on every size, periodic or not along x.
fn bench_search<S: NeighbourSearch + Default>(c: &mut Criterion, name: &str) {
    let h = 0.01;
    for periodic_x in [false, true] {
        let mut group = c.benchmark_group(if periodic_x {
            "neighbours_periodic_x"
        } else {
            "neighbours"
        });
        group.sample_size(20);
        for n in [10_000, 100_000] {
            let (points, mut domain) = jittered_lattice(n, h, 42);
            domain.periodic[0] = periodic_x;
            let mut search = S::default();
            let mut out = Neighbours::default();
            group.bench_with_input(BenchmarkId::new(name, n), &points, |b, points| {
                b.iter(|| {
                    search.search(points, points.len(), &domain, 3.0 * h, &mut out);
                    out.pair_count()
                })
            });
        }
        group.finish();
    }
}

/// Cell list benchmarks.
fn cell_list(c: &mut Criterion) {
    bench_search::<CellList>(c, "cell_list");
}

/// k-d tree benchmarks.
fn kd_tree(c: &mut Criterion) {
    bench_search::<KdTree>(c, "kd_tree");
}

criterion_group!(benches, cell_list, kd_tree);
criterion_main!(benches);
