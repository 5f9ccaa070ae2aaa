//! The time each target gets, and the execution counts that the long runs report.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Random-engine time per target in a plain `cargo test` (debug, CI): short. Long runs set
/// `BOLERO_RANDOM_TEST_TIME_MS` and `BOLERO_RANDOM_ITERATIONS`, which take precedence.
pub const CI_TIME: Duration = Duration::from_secs(2);

/// Longest a single execution may take before it counts as a hang (debug build, loaded machine).
pub const HANG_LIMIT: Duration = Duration::from_secs(30);

/// Counts the executions of one target and times each.
pub struct Counter {
    name: &'static str,
    count: AtomicU64,
}

impl Counter {
    /// A counter for the target `name`.
    pub const fn new(name: &'static str) -> Self {
        Self {
            name,
            count: AtomicU64::new(0),
        }
    }

    /// Runs one execution, failing it when it takes longer than [`HANG_LIMIT`].
    pub fn run(&self, execution: impl FnOnce()) {
        let start = Instant::now();
        execution();
        let took = start.elapsed();
        assert!(
            took < HANG_LIMIT,
            "{}: one execution took {took:?}",
            self.name
        );
        self.count.fetch_add(1, Ordering::Relaxed);
    }

    /// Prints the count (shown with `--nocapture`; the long runs record it).
    pub fn report(&self) {
        let n = self.count.load(Ordering::Relaxed);
        println!("fuzz target {}: {n} executions", self.name);
    }
}
