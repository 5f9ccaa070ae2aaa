//! Planning benchmarks.
fn main() {}
