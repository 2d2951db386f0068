//! `spat eval tower|pyramid|household` (thesis §5.4, §6.3).
use super::EvalOptions;

/// Runs one template-learning experiment and returns the printed report.
pub fn run(name: &str, _opts: &EvalOptions) -> anyhow::Result<String> {
    anyhow::bail!("experiment {name} is not built yet")
}
