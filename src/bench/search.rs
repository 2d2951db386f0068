//! `spat bench search` (in-memory part).

/// Runs the in-memory search benchmark and returns its report.
pub fn run(_quick: bool) -> anyhow::Result<String> {
    anyhow::bail!("search benchmark is not built yet")
}
