//! TEMPORARY during development: replaced by the real search.
use super::{BruteForce, NeighbourSearch, Neighbours};
use crate::domain::Domain;
use crate::math::{Real, Vector};
#[derive(Default)]
pub struct KdTree;
impl NeighbourSearch for KdTree {
    fn search(&mut self, p: &[Vector], q: usize, d: &Domain, r: Real, out: &mut Neighbours) {
        BruteForce.search(p, q, d, r, out)
    }
}
