//! Thesis experiments re-run from the command line (`spat eval <name>`).

pub mod search_eval;
pub mod templates;

/// Options shared by every experiment.
#[derive(Debug, Clone)]
pub struct EvalOptions {
    /// Seed of the first run.
    pub seed: u64,
    /// Number of seeds (runs `seed`, `seed + 1`, …) for experiments that report mean ± std.
    pub seeds: usize,
    /// Print JSON instead of tables.
    pub json: bool,
}
