//! Running a search on a given number of threads.

use crate::error::{Error, Result};

/// The most worker threads a run starts: many times any machine's cores.
/// Each thread reserves a stack and a ranking's memory per path point grows
/// with them; starting 100,000 took 52 s before the pool gave up.
pub const MAX_THREADS: usize = 1024;

/// Checks a thread count before any work: the check [`with_threads`] makes.
///
/// # Errors
/// [`Error::NoThreads`] for `Some(0)`, [`Error::TooManyThreads`] beyond
/// [`MAX_THREADS`].
pub fn check_threads(threads: Option<usize>) -> Result<()> {
    match threads {
        Some(0) => Err(Error::NoThreads),
        Some(count) if count > MAX_THREADS => Err(Error::TooManyThreads {
            count,
            max: MAX_THREADS,
        }),
        _ => Ok(()),
    }
}

/// The threads a run on `threads` uses: the count given, else rayon's
/// global pool's (one per core, or `RAYON_NUM_THREADS`).
pub fn thread_count(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(rayon::current_num_threads)
}

/// Runs `f` on a pool of `threads` threads (rayon's parallel iterators
/// inside it use that pool), or on rayon's global pool when `None`.
///
/// # Errors
/// Those of [`check_threads`]; [`Error::ThreadPool`] if the pool cannot be
/// started.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T> {
    check_threads(threads)?;
    match threads {
        None => Ok(f()),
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
