//! Fixed-radius neighbour search behind one small interface.
//!
//! Every search returns, for each query point, the indices of all points
//! within the radius (the point itself excluded), in ascending order, in
//! compressed-sparse-row form. Periodic axes of the [`Domain`] wrap: a
//! neighbour across a periodic side is found through its nearest image.
//! The ascending order makes results independent of the search algorithm and
//! the thread count.

mod brute_force;
mod cell_list;
mod kd_tree;

pub use brute_force::BruteForce;
pub use cell_list::CellList;
pub use kd_tree::KdTree;

use crate::domain::Domain;
use crate::math::{Real, Vector};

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

/// Which neighbour search the solver uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NeighbourAlgorithm {
    /// Uniform cell list with counting sort (the default; see the benchmark).
    CellList,
    /// kiddo's immutable k-d tree.
    KdTree,
    /// O(N²) all-pairs search (tests only).
    BruteForce,
}

impl NeighbourAlgorithm {
    /// A fresh search of this kind.
    pub fn build(self) -> Box<dyn NeighbourSearch> {
        match self {
            NeighbourAlgorithm::CellList => Box::new(CellList::default()),
            NeighbourAlgorithm::KdTree => Box::new(KdTree::default()),
            NeighbourAlgorithm::BruteForce => Box::new(BruteForce),
        }
    }
}
