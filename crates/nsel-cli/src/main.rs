//! nsel command line.
fn main() {}
