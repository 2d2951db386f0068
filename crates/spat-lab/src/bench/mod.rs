//! In-process benchmarks (`spat bench learn|search`): they print medians, never assert times.

pub mod learn;
pub mod search;
