//! Each fluid keeps its volume: a divergence source per fluid in the
//! pressure equation that returns the fluid's volume to its initial value
//! (docs/method.md, "Volume of each fluid").
//!
//! The approximate projection leaves a small divergence where the pressure
//! jumps across the interface, of one sign on each side; integrated over a
//! run it moves volume from one fluid to the other (Hysing case 1 at
//! δr = 0.02: the bubble +6 % by t = 3, its interior number density −12 %).
//! With C_i = Σ_j W_ij / Σ_lattice W (boundary mirror points completing the
//! support), a point stands for the volume V_i = δr²/C_i, and fluid f's
//! volume is Σ_f V_i = N_f δr²/C̄_f with C̄_f the harmonic mean of C_i over the
//! fluid's points. Fluid f gets the uniform target divergence
//!
//! ```text
//! s_f = α (C̄_f / C̄_f(0) − 1) / Δt_c,    Δt_c = cfl δr / max|u|
//! ```
//!
//! less the point-weighted mean over both fluids (a closed box holds its
//! volume), so that the projection sets ∇·u = s_f instead of 0: a fluid that
//! has spread out converges. The rate goes with the flow, as the drift does
//! (at rest Δt_c is infinite and nothing is added); α is
//! `numerics.volume_correction`, the fraction of the error removed per Courant
//! step. Uniform within each fluid, the source moves no point relative to its
//! fluid's neighbours: a source per point, from C_i − C̄, also kept the area,
//! but stirred the bubble's points against each other (its mean velocity
//! swung by ±15 %). The arithmetic mean of C_i, held until 2026-12-17, is the
//! volume only while the points lie evenly: the bubble's crowded interface
//! rows (C ≈ 1.08) and thinned interior (0.95) kept it while the volume grew.

use crate::core::math::Real;
use crate::core::neighbours::Neighbours;
use crate::core::operators::Operators;
use crate::core::points::{fluid_index, Phase};

/// The fluids' initial number densities C̄_f(0) (continuous, dispersed).
pub type Reference = [Real; 2];

/// Each fluid's number density C̄_f now (the harmonic mean of C_i over its
/// points: its points over its volume) and its number of points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumberDensity {
    /// C̄_f (continuous, dispersed).
    pub mean: Reference,
    /// Points of each fluid.
    pub count: [usize; 2],
}

impl NumberDensity {
    /// C̄_f of each fluid, or None where a fluid has no points.
    pub fn measure(
        operators: &Operators,
        neighbours: &Neighbours,
        phase: &[Phase],
        lattice_weight_sum: Real,
    ) -> Option<NumberDensity> {
        Self::of(phase.iter().enumerate().map(|(i, &p)| {
            let range = neighbours.offsets[i] as usize..neighbours.offsets[i + 1] as usize;
            (
                p,
                operators.weight[range].iter().sum::<Real>() / lattice_weight_sum,
            )
        }))
    }

    /// C̄_f from each point's phase and C_i.
    pub fn of(points: impl Iterator<Item = (Phase, Real)>) -> Option<NumberDensity> {
        // In order, one point after another: the sum must not depend on how
        // many threads a run has (tests/determinism.rs).
        // Σ 1/C_i: each fluid's volume in lattice cells.
        let mut volume = [0.0; 2];
        let mut count = [0usize; 2];
        for (p, c) in points {
            // A point with an empty support stands for no measurable volume.
            if c > 0.0 {
                let f = fluid_index(p);
                volume[f] += 1.0 / c;
                count[f] += 1;
            }
        }
        (count[0] > 0 && count[1] > 0).then(|| NumberDensity {
            mean: [0, 1].map(|f| count[f] as Real / volume[f]),
            count,
        })
    }

    /// The target divergence s_f of each fluid's points (1/s), against the
    /// densities `reference` at the start, with `rate` = α / Δt_c, less the
    /// point-weighted mean over both fluids (a closed or periodic box holds
    /// its volume).
    pub fn source(&self, reference: &Reference, rate: Real) -> [Real; 2] {
        let per_fluid = [0, 1].map(|f| rate * (self.mean[f] / reference[f] - 1.0));
        let average = (per_fluid[0] * self.count[0] as Real + per_fluid[1] * self.count[1] as Real)
            / (self.count[0] + self.count[1]) as Real;
        per_fluid.map(|s| s - average)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::points::{CONTINUOUS, DISPERSED};

    /// Per point, for three points of the continuous fluid and one of the dispersed.
    fn per_point(mean: Reference, reference: &Reference, rate: Real) -> Vec<Real> {
        let s = NumberDensity {
            mean,
            count: [3, 1],
        }
        .source(reference, rate);
        vec![s[0], s[0], s[0], s[1]]
    }

    #[test]
    fn a_fluid_that_spread_out_converges_and_the_sources_balance() {
        // The dispersed fluid's number density fell 2 %, the continuous one's rose 1 %.
        let source = per_point([1.01, 0.98], &[1.0, 1.0], 10.0);
        assert!(
            source[3] < 0.0,
            "the spread-out fluid converges: {source:?}"
        );
        assert!(source[0] > 0.0, "the compressed one expands: {source:?}");
        assert!(source.iter().sum::<Real>().abs() < 1e-12);
        // At the reference densities nothing is added.
        let source = per_point([1.0, 0.98], &[1.0, 0.98], 10.0);
        assert!(source.iter().all(|s| s.abs() < 1e-15));
    }

    #[test]
    fn points_that_crowd_at_the_edge_and_thin_inside_keep_their_fluids_volume() {
        // Four points of fluid 2 on the lattice, then two of them crowded
        // (C = 1.25, 0.8 cells each) and two thinned (C = 1/1.2, 1.2 cells
        // each): the same four cells, so no source, though the arithmetic
        // mean of C rose 4 %. Spread out by 2 %, the fluid converges.
        let fluid = |c: &[Real]| {
            let points = c.iter().map(|&c| (DISPERSED, c));
            NumberDensity::of(std::iter::repeat_n((CONTINUOUS, 1.0), 4).chain(points)).unwrap()
        };
        let start = fluid(&[1.0; 4]).mean;
        let regrouped = fluid(&[1.25, 1.25, 1.0 / 1.2, 1.0 / 1.2]);
        assert!((regrouped.mean[1] - 1.0).abs() < 1e-12, "{regrouped:?}");
        assert!(regrouped
            .source(&start, 10.0)
            .iter()
            .all(|s| s.abs() < 1e-12));
        let spread = fluid(&[1.0 / 1.02; 4]);
        assert!(spread.source(&start, 10.0)[1] < 0.0, "{spread:?}");
        // An empty support counts for nothing.
        assert_eq!(fluid(&[1.0, 1.0, 1.0, 1.0, 0.0]).count, [4, 4]);
    }
}
