//! `spat bench learn`.

/// Runs the learning benchmark and returns its report.
pub fn run(_quick: bool) -> anyhow::Result<String> {
    anyhow::bail!("learn benchmark is not built yet")
}
