//! `spat eval apartment|mobility` (thesis §7.4).
use super::EvalOptions;

/// Runs one object-search experiment and returns the printed report.
pub fn run(name: &str, _opts: &EvalOptions) -> anyhow::Result<String> {
    anyhow::bail!("experiment {name} is not built yet")
}
