//! Running a search on a given number of threads.

use crate::error::{Error, Result};

/// Runs `f` on a pool of `threads` threads (rayon's parallel iterators
/// inside it use that pool), or on rayon's global pool when `None`.
///
/// # Errors
/// [`Error::NoThreads`] for `Some(0)`; [`Error::ThreadPool`] if the pool
/// cannot be started.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(Error::NoThreads),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|error| Error::ThreadPool {
                    problem: error.to_string(),
                })?;
            Ok(pool.install(f))
        }
    }
}
