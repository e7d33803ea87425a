//! All-pairs O(N²) search: the reference the fast searches are tested against.

use super::lists::{NeighbourSearch, Neighbours};
use crate::core::domain::Domain;
use crate::core::math::{Real, Vector};

/// Checks every pair; exact and slow.
#[derive(Clone, Copy, Debug, Default)]
pub struct BruteForce;

impl NeighbourSearch for BruteForce {
    fn search(
        &mut self,
        positions: &[Vector],
        queries: usize,
        domain: &Domain,
        radius: Real,
        out: &mut Neighbours,
    ) {
        let r2 = radius * radius;
        out.offsets.clear();
        out.indices.clear();
        out.offsets.push(0);
        for i in 0..queries {
            for (j, xj) in positions.iter().enumerate() {
                if j != i && domain.separation(&positions[i], xj).norm_squared() <= r2 {
                    out.indices.push(j as u32);
                }
            }
            out.offsets.push(out.indices.len() as u32);
        }
    }
}
