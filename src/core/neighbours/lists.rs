//! The neighbour lists every search fills, and the interface of a search.

use crate::core::domain::Domain;
use crate::core::math::{Real, Vector};

/// Neighbour lists in CSR form: the neighbours of query `i` are
/// `indices[offsets[i]..offsets[i + 1]]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Neighbours {
    /// Row starts, one per query point plus one.
    pub offsets: Vec<u32>,
    /// Neighbour indices, ascending within each row.
    pub indices: Vec<u32>,
}

impl Neighbours {
    /// Number of query points.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether there are no query points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbours of query point `i`.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Total number of neighbour pairs stored.
    pub fn pair_count(&self) -> usize {
        self.indices.len()
    }
}

/// A fixed-radius neighbour search.
pub trait NeighbourSearch: Send + Sync {
    /// Finds, for each of the first `queries` points of `positions`, every
    /// point of `positions` (queries and others) within `radius`, and writes
    /// them to `out` (reusing its storage).
    fn search(
        &mut self,
        positions: &[Vector],
        queries: usize,
        domain: &Domain,
        radius: Real,
        out: &mut Neighbours,
    );
}
