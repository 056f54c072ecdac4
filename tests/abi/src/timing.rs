//! Timing for the benches (examples/bench.rs, examples/fmi3_bench.rs): one median, so both
//! editions' figures are measured the same way.

use std::time::Instant;

/// Median of `f` over `reps` runs, in nanoseconds per call for `calls` calls per run.
pub fn median_ns(reps: usize, calls: usize, mut f: impl FnMut()) -> f64 {
    let mut runs: Vec<f64> = (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e9 / calls as f64
        })
        .collect();
    runs.sort_by(f64::total_cmp);
    runs[reps / 2]
}
