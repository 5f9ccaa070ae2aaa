//! The N-impulse planner of Sec IV.
