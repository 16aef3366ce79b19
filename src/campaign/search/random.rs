//! Uniform random search: independent draws in the unit cube, the
//! baseline a search method has to beat (and the sampling of a random
//! campaign, restated as a search with a budget and a history).
//!
//! All points are asked in one batch (the budget), so the executor flies
//! them with every thread busy; the draws come from a ChaCha8 stream of the
//! search's seed, one coordinate after another.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Proposer;

/// Uniform random search (see the module docs).
pub struct RandomSearch {
    dim: usize,
    rng: ChaCha8Rng,
}

impl RandomSearch {
    /// A search of dimension `dim` seeded with `seed`.
    pub fn new(dim: usize, seed: u64) -> Self {
        Self {
            dim,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
}

impl Proposer for RandomSearch {
    fn ask(&mut self, remaining: usize) -> Vec<Vec<f64>> {
        (0..remaining)
            .map(|_| (0..self.dim).map(|_| self.rng.gen::<f64>()).collect())
            .collect()
    }

    fn tell(&mut self, _costs: &[f64]) {}
}
