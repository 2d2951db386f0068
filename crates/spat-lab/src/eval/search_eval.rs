//! `spat eval apartment|mobility` (thesis §7.4): the object-search experiments.
//!
//! * [`apartment`] — the robotic apartment of §7.4.2 (Table 7.2, Fig. 7.7);
//! * [`mobility`] — single-item tracking of §7.4.1 (Table 7.1) on generated trajectories.
//!
//! Which reading of the thesis each protocol follows is listed in `docs/thesis-map.md`.

use super::EvalOptions;
use spat_core::search::Strategy;

#[path = "search_apartment.rs"]
pub mod apartment;
#[path = "search_mobility.rs"]
pub mod mobility;

pub use apartment::{ApartmentRun, apartment_run, learning_curve};
pub use mobility::mobility_trial;

/// Runs one object-search experiment and returns the printed report.
pub fn run(name: &str, opts: &EvalOptions) -> anyhow::Result<String> {
    match name {
        "apartment" => Ok(apartment::report(opts)),
        "mobility" => Ok(mobility::report(opts)),
        other => anyhow::bail!("unknown search experiment `{other}` (apartment, mobility)"),
    }
}

/// Methods in Table 7.2's order, then the two models beyond the thesis.
pub const METHODS: [(Strategy, &str); 7] = [
    (Strategy::Tpm, "TPM"),
    (Strategy::TpRandom, "TP Random"),
    (Strategy::LastSeen, "Last Seen"),
    (Strategy::MostFrequent, "Most Frequent"),
    (Strategy::Random, "Random"),
    (Strategy::Context, "Context"),
    (Strategy::Routine, "Routine (ours)"),
];

/// Sample mean and standard deviation (n − 1).
pub(crate) fn mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len().max(1) as f64;
    let m = xs.iter().sum::<f64>() / n;
    let v = if xs.len() > 1 {
        xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (m, v.sqrt())
}

/// The seeds `seed, seed + 1, …` of a run.
pub(crate) fn seeds(opts: &EvalOptions) -> Vec<u64> {
    (0..opts.seeds.max(1) as u64)
        .map(|k| opts.seed.wrapping_add(k))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `cargo test -p spat-lab --release --lib print_search_reports -- --ignored --nocapture`
    /// prints the reports without building the service (`SPAT_EVAL=apartment,mobility`,
    /// `SPAT_SEED` default 1, `SPAT_SEEDS` default 3, `SPAT_JSON` for JSON).
    #[test]
    #[ignore]
    fn print_search_reports() {
        let var = |k: &str, d: u64| {
            std::env::var(k)
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(d)
        };
        let which = std::env::var("SPAT_EVAL").unwrap_or_else(|_| "apartment,mobility".into());
        for name in which.split(',') {
            let o = EvalOptions {
                seed: var("SPAT_SEED", 1),
                seeds: var("SPAT_SEEDS", 3) as usize,
                json: std::env::var("SPAT_JSON").is_ok(),
            };
            println!("{}", run(name, &o).unwrap());
        }
    }

    #[test]
    fn unknown_experiment_is_an_error() {
        let o = EvalOptions {
            seed: 1,
            seeds: 1,
            json: false,
        };
        assert!(run("tower", &o).is_err());
    }
}
