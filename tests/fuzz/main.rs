//! Fuzz targets of issue 17 (bolero): the scenario parser, the OPM/OEM readers, `solve_impulses`
//! and `plan`. Each target is a `#[test]`: `cargo test --test fuzz` runs each for a short time on
//! random inputs (and replays the corpus under `tests/fuzz/__fuzz__/`); `cargo bolero test` runs
//! the same target under libFuzzer. See `docs/fuzzing.md`.

#[path = "../common/mod.rs"]
mod common;

mod budget;
mod bytes;
mod mutate;
mod parsers;
mod planner;
mod regressions;
mod solver;
