//! The random generator every optimiser receives.
//!
//! One concrete, portable, seedable generator (ChaCha8) keeps `dyn Optimizer` object safe
//! and makes a seed mean the same stream on every platform and crate version of rand.

use rand::SeedableRng;

/// The generator injected into every optimiser. Never seeded from the OS inside an algorithm.
pub type Rng = rand_chacha::ChaCha8Rng;

/// A generator from a run's seed.
pub fn rng_from_seed(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}
