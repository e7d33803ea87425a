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
mod lists;

pub use brute_force::BruteForce;
pub use cell_list::CellList;
pub use kd_tree::KdTree;
pub use lists::{NeighbourSearch, Neighbours};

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
