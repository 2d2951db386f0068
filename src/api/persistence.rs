//! Glue between snapshot ingestion and the persistence models of `crate::search`.

use crate::store::{EnvironmentRecord, NewSnapshot, PersistenceOutput, PersistenceUpdate};

/// Environment-level model state of a new environment.
pub fn initial_stats() -> String {
    "{}".into()
}

/// The model update a snapshot triggers, run inside its transaction.
pub fn snapshot_update(_env: &EnvironmentRecord, _snap: &NewSnapshot) -> PersistenceUpdate {
    Box::new(|input| {
        Ok(PersistenceOutput {
            stats: input.stats,
            pairs: Vec::new(),
        })
    })
}
