//! A robot's sweep (one time, many surfaces, surfaces seen empty included) and the bulk
//! upload of its history, each through the same Alg. 5 update as a single snapshot
//! (thesis Ch. 7; `app::persistence`), in one transaction per sweep or batch.

use super::environments::SnapshotInput;
use super::persistence;
use super::validate::{self, check_time};
use super::{App, AppError, AppResult};
use crate::store::{EnvironmentRecord, NewSnapshot, SnapshotRecord, now_ms};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use utoipa::ToSchema;

/// What a robot saw on each surface it looked at, at one time.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepInput {
    /// When the robot looked, epoch milliseconds (default: now).
    #[serde(default)]
    pub observed_at: Option<validate::TimeInput>,
    /// One entry per surface looked at (items may be empty: seen empty).
    pub surfaces: Vec<SweepSurface>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepSurface {
    pub surface: String,
    pub items: Vec<String>,
}

/// The stored snapshots of a sweep or batch, and whether this call stored them.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct SweepResult {
    pub snapshots: Vec<SnapshotRecord>,
    /// False when an idempotent replay returned what an earlier call stored.
    pub created: bool,
}

/// Largest number of snapshots in one bulk batch transaction.
pub const BULK_BATCH: usize = 2000;

/// Checks one snapshot against the environment (`field` prefixes the error paths).
fn check(
    env: &EnvironmentRecord,
    field: &str,
    s: SnapshotInput,
    key: Option<String>,
) -> AppResult<NewSnapshot> {
    if !env.surfaces.contains(&s.surface) {
        return Err(AppError::invalid(
            format!("{field}surface"),
            format!("{:?} is not a surface of this environment", s.surface),
        ));
    }
    let mut seen = HashSet::new();
    for (i, it) in s.items.iter().enumerate() {
        if !env.items.contains(it) {
            return Err(AppError::invalid(
                format!("{field}items[{i}]"),
                format!("{it:?} is not an item of this environment"),
            ));
        }
        if !seen.insert(it) {
            return Err(AppError::invalid(
                format!("{field}items[{i}]"),
                format!("{it:?} is listed twice"),
            ));
        }
    }
    let observed_at = match &s.observed_at {
        Some(t) => validate::time(&format!("{field}observed_at"), t)?,
        None => check_time(&format!("{field}observed_at"), now_ms())?,
    };
    Ok(NewSnapshot {
        surface: s.surface,
        observed_at,
        items: s.items,
        kind: persistence::OBSERVATION.into(),
        idempotency_key: key,
    })
}

impl App {
    /// Ingests a sweep (robot token) in one transaction. With an idempotency key `k`, the
    /// surfaces are stored under `k#0`, `k#1`, …; a retry returns the stored sweep.
    pub async fn ingest_sweep(
        &self,
        token: Option<&str>,
        id: i64,
        idempotency_key: Option<&[u8]>,
        s: SweepInput,
    ) -> AppResult<SweepResult> {
        let env = self.robot_environment(token, id).await?;
        let key = validate::idempotency_key(idempotency_key)?;
        if s.surfaces.is_empty() || s.surfaces.len() > env.surfaces.len() {
            return Err(AppError::invalid(
                "surfaces",
                format!("must list 1 to {} surfaces", env.surfaces.len()),
            ));
        }
        // One time for the whole sweep (validated once, then shared by every surface).
        let observed_at = Some(validate::TimeInput::Millis(match &s.observed_at {
            Some(t) => validate::time("observed_at", t)?,
            None => now_ms(),
        }));
        let mut seen = HashSet::new();
        let mut batch = Vec::with_capacity(s.surfaces.len());
        for (i, part) in s.surfaces.into_iter().enumerate() {
            if !seen.insert(part.surface.clone()) {
                return Err(AppError::invalid(
                    format!("surfaces[{i}].surface"),
                    format!("{:?} is listed twice", part.surface),
                ));
            }
            let input = SnapshotInput {
                surface: part.surface,
                observed_at: observed_at.clone(),
                items: part.items,
            };
            let k = key.as_ref().map(|k| format!("{k}#{i}"));
            batch.push(check(&env, &format!("surfaces[{i}]."), input, k)?);
        }
        self.store_batch(&env, batch).await
    }

    /// Ingests a robot's history (robot token): snapshots in the order given, in
    /// transactions of up to [`BULK_BATCH`]. Each line may carry its own
    /// `idempotency_key`, so a retried upload does not duplicate. Returns how many were
    /// stored and how many were replays.
    pub async fn ingest_bulk(
        &self,
        token: Option<&str>,
        id: i64,
        lines: Vec<BulkLine>,
    ) -> AppResult<BulkResult> {
        let env = self.robot_environment(token, id).await?;
        let mut result = BulkResult::default();
        let mut batch = Vec::with_capacity(BULK_BATCH.min(lines.len()));
        for (n, line) in lines.into_iter().enumerate() {
            let key = validate::idempotency_key(line.idempotency_key.as_deref().map(str::as_bytes))
                .map_err(|e| prefix(e, n))?;
            let s = SnapshotInput {
                surface: line.surface,
                observed_at: line.observed_at,
                items: line.items,
            };
            let snap = check(&env, &format!("line {}: ", n + 1), s, key)?;
            if snap.idempotency_key.is_some() {
                // Keyed lines go one by one so a replay is recognised per line.
                self.flush(&env, &mut batch, &mut result).await?;
                let r = self.store_batch(&env, vec![snap]).await?;
                if r.created {
                    result.stored += 1;
                } else {
                    result.replayed += 1;
                }
                continue;
            }
            batch.push(snap);
            if batch.len() >= BULK_BATCH {
                self.flush(&env, &mut batch, &mut result).await?;
            }
        }
        self.flush(&env, &mut batch, &mut result).await?;
        Ok(result)
    }

    async fn flush(
        &self,
        env: &EnvironmentRecord,
        batch: &mut Vec<NewSnapshot>,
        result: &mut BulkResult,
    ) -> AppResult<()> {
        if batch.is_empty() {
            return Ok(());
        }
        let r = self.store_batch(env, std::mem::take(batch)).await?;
        result.stored += r.snapshots.len();
        Ok(())
    }

    async fn store_batch(
        &self,
        env: &EnvironmentRecord,
        batch: Vec<NewSnapshot>,
    ) -> AppResult<SweepResult> {
        let with_updates = batch
            .into_iter()
            .map(|s| {
                let u = persistence::snapshot_update(env, &s);
                (s, u)
            })
            .collect();
        let (snapshots, created) = self.store.ingest_snapshots(env.id, with_updates).await?;
        Ok(SweepResult { snapshots, created })
    }
}

fn prefix(e: AppError, n: usize) -> AppError {
    match e {
        AppError::Invalid { field, detail } => AppError::Invalid {
            field: format!("line {}: {field}", n + 1),
            detail,
        },
        other => other,
    }
}

/// One line of an NDJSON bulk upload: a snapshot, optionally with its own key.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct BulkLine {
    pub surface: String,
    #[serde(default)]
    pub observed_at: Option<validate::TimeInput>,
    pub items: Vec<String>,
    #[serde(default)]
    pub idempotency_key: Option<String>,
}

/// What a bulk upload stored.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
pub struct BulkResult {
    pub stored: usize,
    pub replayed: usize,
}
