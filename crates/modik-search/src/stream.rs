//! Parallel evaluation of a streamed enumeration, in enumeration order.

use rayon::prelude::*;

/// Number of items taken from the stream and evaluated in parallel at a
/// time: large enough to keep every thread busy, small enough that memory
/// stays bounded and progress is reported often.
pub(crate) const CHUNK: usize = 1024;

/// Evaluates every item of `items` with `evaluate` on the current rayon
/// pool, in chunks of [`CHUNK`], and hands each item with its result to
/// `sink` in stream order; calls `progress` with the number of items done
/// after each chunk.
///
/// At most one chunk of items and results is held at a time. The order in
/// which `sink` sees results is the stream's, whatever the number of
/// threads, so anything `sink` computes is deterministic.
pub(crate) fn evaluate_streamed<I, T, R>(
    items: I,
    evaluate: impl Fn(&T) -> R + Sync,
    mut sink: impl FnMut(T, R),
    progress: &mut dyn FnMut(u64),
) where
    I: Iterator<Item = T>,
    T: Sync,
    R: Send,
{
    let mut items = items.fuse();
    let mut chunk = Vec::with_capacity(CHUNK);
    let mut done = 0u64;
    loop {
        chunk.extend(items.by_ref().take(CHUNK));
        if chunk.is_empty() {
            break;
        }
        let results: Vec<R> = chunk.par_iter().map(&evaluate).collect();
        done += chunk.len() as u64;
        for (item, result) in chunk.drain(..).zip(results) {
            sink(item, result);
        }
        progress(done);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_arrive_in_stream_order_with_progress() {
        let n = 3 * CHUNK + 7;
        let mut seen = Vec::new();
        let mut reports = Vec::new();
        evaluate_streamed(0..n, |&i| i * 2, |i, r| seen.push((i, r)), &mut |done| {
            reports.push(done)
        });
        assert_eq!(seen, (0..n).map(|i| (i, 2 * i)).collect::<Vec<_>>());
        assert_eq!(reports.last().copied(), Some(n as u64));
        assert_eq!(reports.len(), 4);
    }
}
