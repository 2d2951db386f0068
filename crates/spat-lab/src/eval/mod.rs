//! Thesis experiments re-run from the command line (`spat eval <name>`): [`run`] dispatches
//! every experiment by name, so the CLI calls one function.

pub mod kselect;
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

/// Every experiment [`run`] knows, in the order the CLI lists them.
pub const EXPERIMENTS: [&str; 9] = [
    "tower",
    "pyramid",
    "household",
    "apartment",
    "mobility",
    "kselect-small",
    "kselect",
    "kselect-wide",
    "kselect-full",
];

/// Runs the experiment `name` and returns its printed report (tables, or JSON with
/// `opts.json`).
pub fn run(name: &str, opts: &EvalOptions) -> anyhow::Result<String> {
    match name {
        "tower" | "pyramid" | "household" => templates::run(name, opts),
        "apartment" | "mobility" => search_eval::run(name, opts),
        "kselect-small" => kselect::run(kselect::GridSize::Small, opts),
        "kselect" => kselect::run(kselect::GridSize::Default, opts),
        "kselect-wide" => kselect::run(kselect::GridSize::Wide, opts),
        "kselect-full" => kselect::run(kselect::GridSize::Full, opts),
        other => anyhow::bail!(
            "unknown experiment {other:?}: choose one of {}",
            EXPERIMENTS.join(", ")
        ),
    }
}
