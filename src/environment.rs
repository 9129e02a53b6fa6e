//! The process's settings from the environment and the global flags, checked before any
//! work: the memory limit and the thread count.

use crate::error::InputError;

/// The environment's settings, checked before any work: `TMDOPT_MAX_MEMORY` (a size;
/// `--max-memory` wins) and `RAYON_NUM_THREADS` (a number, which rayon would otherwise
/// ignore without a word when it is not one).
pub fn apply(max_memory: Option<u64>) -> Result<(), InputError> {
    let env = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
    let limit = match (max_memory, env("TMDOPT_MAX_MEMORY")) {
        (Some(b), _) => Some(b),
        (None, Some(v)) => Some(
            tmdopt_problems::memory::parse_size(&v)
                .map_err(|e| InputError::new(format!("TMDOPT_MAX_MEMORY: {e}")))?,
        ),
        (None, None) => None,
    };
    if let Some(b) = limit {
        tmdopt_problems::memory::set_limit(b);
    }
    if let Some(v) = env("RAYON_NUM_THREADS") {
        if v.trim().parse::<usize>().is_err() {
            return Err(InputError::new(format!(
                "RAYON_NUM_THREADS: expected a number of threads (0 for one per core), got \"{v}\""
            )));
        }
    }
    Ok(())
}
