//! Plans Example 3's first orbit (N = 72, feedback, exact execution) many times: the loop to put
//! under a profiler, e.g.
//!
//! ```text
//! cargo build --release --example plan_loop
//! valgrind --tool=callgrind target/release/examples/plan_loop 200
//! callgrind_annotate --inclusive=yes callgrind.out.*
//! ```

use std::f64::consts::PI;

use nsel::plan::examples::paper_example;
use nsel::plan::{PlanConfig, plan};
use nsel::{CartesianState, MU_EARTH};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let count: usize = std::env::args().nth(1).map_or(Ok(1000), |s| s.parse())?;
    let example = paper_example(3)?;
    let initial = CartesianState::from_classical(&example.initial, MU_EARTH)?;
    let target = example.target_elements()?;
    let config = PlanConfig::new(5.0 * PI / 180.0, 1);
    let mut total = 0.0;
    for _ in 0..count {
        total += plan(std::hint::black_box(&initial), &target, &config)?.total_dv();
    }
    println!(
        "{count} plans, mean total dv {:.9} m/s",
        total / count as f64
    );
    Ok(())
}
