//! The one timer of the studies: the median over batches of the wall-clock time per call.
//!
//! Times measured here vary from run to run and machine to machine, so they are reported
//! apart from the results (`timing.json`, `controllers_timing.json`), never inside them.

use std::time::Instant;

/// Median over `batches` runs of `batch` of the time per call (ns), `batch` making `calls`
/// calls each run. The median of an odd count is its middle value; `NaN` for no batches.
///
/// `batch` should pass what it computes through [`std::hint::black_box`] so that the calls
/// are not optimised away.
pub fn median_ns_per_call(batches: usize, calls: usize, mut batch: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..batches)
        .map(|_| {
            let begin = Instant::now();
            batch();
            begin.elapsed().as_secs_f64() * 1e9 / calls.max(1) as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times.get(times.len() / 2).copied().unwrap_or(f64::NAN)
}
