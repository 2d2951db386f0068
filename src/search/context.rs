//! Beyond the thesis (SPEC §8): a persistence model that knows the other surfaces and the
//! time of day. (Placeholder: TPM scores until the model lands.)

use super::SearchError;
use super::model::{Millis, PairState, SurfaceClock};

/// Scores of every surface (same order as `surfaces`) for `item` at `at`.
pub fn scores(
    _item: &str,
    at: Millis,
    surfaces: &[String],
    slots: &[Option<&PairState>],
    _clocks: &[SurfaceClock],
) -> Result<Vec<f64>, SearchError> {
    debug_assert_eq!(surfaces.len(), slots.len());
    Ok(slots
        .iter()
        .map(|s| s.map_or(0.0, |p| p.probability(at)))
        .collect())
}
