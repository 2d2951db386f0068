//! A robot's sweep (one time, many surfaces, surfaces seen empty included) and the bulk
//! upload of its history, each through the same Alg. 5 update as a single snapshot
//! (thesis Ch. 7; `app::persistence`), in one transaction per sweep or batch.

use super::auth::{Action, Grant, Resource, token_matches};
use super::idempotency::{self, IdempotencyKey, KEY_TTL_MS};
use super::persistence;
use super::validate::{self, check_time};
use super::{App, AppError, AppResult};
use crate::store::{
    EnvironmentRecord, NewObservation, NewSnapshot, ObservationsIngested, SnapshotRecord,
    StoreError, now_ms,
};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::sync::Arc;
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
    /// `false`: only track (update last-seen times and presence, not μ or the counts; the
    /// thesis's test phase). Default `true`; a surface's own `learn` overrides it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<bool>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepSurface {
    pub surface: String,
    pub items: Vec<String>,
    /// `false`: only track this surface's observation (see [`SweepInput::learn`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<bool>,
}

/// The stored snapshots of a sweep or batch, and whether this call stored them.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct SweepResult {
    pub snapshots: Vec<SnapshotRecord>,
    /// False when an idempotent replay returned what an earlier call stored.
    pub created: bool,
}

/// Attempts at storing observations while changes of their environment's lists commit
/// between the check and the store (each attempt reads the environment again).
pub(super) const LIST_ATTEMPTS: usize = 3;

/// The error when the environment's lists changed under every attempt.
pub(super) fn lists_kept_changing() -> AppError {
    AppError::conflict(
        "the environment's items or surfaces kept changing while this request was stored; \
         send it again",
    )
}

/// Largest number of snapshots in one bulk batch transaction.
pub const BULK_BATCH: usize = 5000;

/// Snapshots stored by one history upload after which the store's planner statistics are
/// refreshed ([`crate::store::Store::refresh_snapshot_statistics`]).
const STATISTICS_AFTER: usize = 10_000;

/// What an idempotency fingerprint covers of one observation: the validated request, with
/// the time as the client sent it (`None`: "now", so a retry later is the same request).
#[derive(Serialize)]
struct Validated<'a> {
    surface: &'a str,
    observed_at: Option<i64>,
    items: &'a [String],
    learn: bool,
}

/// An observation's time: the client's (validated), or now.
pub(super) fn observed_at(
    field: &str,
    t: Option<&validate::TimeInput>,
) -> AppResult<(i64, Option<i64>)> {
    match t {
        Some(t) => {
            let v = validate::time(field, t)?;
            Ok((v, Some(v)))
        }
        None => Ok((check_time(field, now_ms())?, None)),
    }
}

/// Checks one snapshot against the environment (`field` prefixes the error paths) and
/// returns it ready to store. Duplicate items count once (the first occurrence is kept),
/// as the persistence model reads them. `key`: the raw idempotency key and the caller's
/// token, when the request carries one.
#[allow(clippy::too_many_arguments)]
pub(super) fn check(
    env: &EnvironmentRecord,
    field: &str,
    surface: String,
    (at, given): (i64, Option<i64>),
    items: Vec<String>,
    learn: Option<bool>,
    key: Option<(&[u8], Option<&str>)>,
) -> AppResult<NewObservation> {
    if !env.surfaces.contains(&surface) {
        let why = if env.retired_surfaces.contains(&surface) {
            "was retired from this environment"
        } else {
            "is not a surface of this environment"
        };
        return Err(AppError::invalid(
            format!("{field}surface"),
            format!("{surface:?} {why}"),
        ));
    }
    let mut seen = HashSet::new();
    let mut kept = Vec::with_capacity(items.len());
    for (i, it) in items.into_iter().enumerate() {
        if !env.items.contains(&it) {
            let why = if env.retired_items.contains(&it) {
                "was retired from this environment"
            } else {
                "is not an item of this environment"
            };
            return Err(AppError::invalid(
                format!("{field}items[{i}]"),
                format!("{it:?} {why}"),
            ));
        }
        if seen.insert(it.clone()) {
            kept.push(it);
        }
    }
    let mut o = NewObservation {
        snapshot: NewSnapshot {
            surface,
            observed_at: at,
            items: kept,
            kind: persistence::OBSERVATION.into(),
            idempotency_key: None,
        },
        learn: learn.unwrap_or(true),
        fingerprint: None,
    };
    if let Some((raw, token)) = key {
        let v = validated(&o, given);
        if let Some(k) = IdempotencyKey::of(Some(raw), token, &v)? {
            o.snapshot.idempotency_key = Some(k.stored());
            o.fingerprint = Some(k.fingerprint);
        }
    }
    Ok(o)
}

fn validated(o: &NewObservation, given: Option<i64>) -> Validated<'_> {
    Validated {
        surface: &o.snapshot.surface,
        observed_at: given,
        items: &o.snapshot.items,
        learn: o.learn,
    }
}

impl App {
    /// The environment `id` if `token` may post observations to it (its robot token or a
    /// scoped `robot` token; docs/access.md).
    pub(super) async fn writable_environment(
        &self,
        token: Option<&str>,
        id: i64,
    ) -> AppResult<EnvironmentRecord> {
        // Through the read cache: the lists are compared again under the environment's
        // lock when the observations are stored (`lists_are`), and a change of the row
        // drops the entry (`app::cache`), so a cached record is never trusted for more
        // than the check.
        let env = match self.cache.environment(&self.store, id).await {
            Ok(e) => Some(e.env.clone()),
            Err(StoreError::NotFound(_)) => None,
            Err(e) => return Err(e.into()),
        };
        self.writable(token, id, env).await
    }

    /// [`App::writable_environment`] read from the database: after the lists were found
    /// changed under the lock, the cache may not have heard of the change yet.
    pub(super) async fn fresh_writable_environment(
        &self,
        token: Option<&str>,
        id: i64,
    ) -> AppResult<EnvironmentRecord> {
        let env = match self.store.get_environment(id).await {
            Ok(e) => Some(e),
            Err(StoreError::NotFound(_)) => None,
            Err(e) => return Err(e.into()),
        };
        self.writable(token, id, env).await
    }

    async fn writable(
        &self,
        token: Option<&str>,
        id: i64,
        env: Option<EnvironmentRecord>,
    ) -> AppResult<EnvironmentRecord> {
        let (resource, action) = (Resource::Environment(id), Action::Write);
        // The environment's own robot token, decided from the row just read (the common
        // case: saves the token-table and second environment reads of `authorize`).
        if let (Some(env), Some(t)) = (&env, token)
            && token_matches(t, &env.robot_token_hash)
            && (Grant::Robot { environment_id: id }).permits(resource, action)
        {
            return Ok(env.clone());
        }
        self.authorize(token, resource, action).await?;
        env.ok_or_else(|| AppError::not_found(format!("environment {id} does not exist")))
    }

    /// Stores a batch of observations through the one persistence path (`app::persistence`
    /// [`persistence::BatchModel`]). A key reused for another request refuses the batch.
    pub(super) async fn store_observations(
        &self,
        env: &EnvironmentRecord,
        batch: &[NewObservation],
    ) -> AppResult<ObservationsIngested> {
        let model = Arc::new(persistence::BatchModel::new(
            env.seed as u64,
            env.id,
            self.cache.pairs.clone(),
        ));
        let r = self
            .store
            .ingest_observations(env, batch, model, KEY_TTL_MS)
            .await?;
        if r.reused.is_some() {
            return Err(idempotency::reused());
        }
        Ok(r)
    }

    /// Checks observations against the environment with `check_all` and stores them in
    /// one transaction. The rule for a concurrent change of the environment (PATCH): the
    /// observations are stored only if the active item and surface lists under the
    /// environment's lock are still the ones they were checked against; otherwise the
    /// environment is read again and they are checked again, so a snapshot naming an
    /// item or surface that a committed change retired is refused (422), and one naming
    /// a name it added is stored. Either way a snapshot is applied against the lists as
    /// they are when it commits.
    pub(super) async fn ingest_checked<F>(
        &self,
        token: Option<&str>,
        id: i64,
        mut env: EnvironmentRecord,
        mut check_all: F,
    ) -> AppResult<ObservationsIngested>
    where
        F: FnMut(&EnvironmentRecord) -> AppResult<Vec<NewObservation>>,
    {
        for _ in 0..LIST_ATTEMPTS {
            let batch = check_all(&env)?;
            let r = self.store_observations(&env, &batch).await?;
            if !r.lists_changed {
                return Ok(r);
            }
            env = self.fresh_writable_environment(token, id).await?;
        }
        Err(lists_kept_changing())
    }

    /// Ingests a sweep (robot token) in one transaction. With an idempotency key `k`, the
    /// surfaces are stored under `k#0`, `k#1`, … with the fingerprint of the whole sweep;
    /// a retry returns the stored sweep, the same key with another sweep is refused.
    pub async fn ingest_sweep(
        &self,
        token: Option<&str>,
        id: i64,
        idempotency_key: Option<&[u8]>,
        s: SweepInput,
    ) -> AppResult<SweepResult> {
        let env = self.writable_environment(token, id).await?;
        validate::idempotency_key(idempotency_key)?;
        if s.surfaces.is_empty() || s.surfaces.len() > env.surfaces.len() {
            return Err(AppError::invalid(
                "surfaces",
                format!("must list 1 to {} surfaces", env.surfaces.len()),
            ));
        }
        // One time for the whole sweep (validated once, then shared by every surface).
        let time = observed_at("observed_at", s.observed_at.as_ref())?;
        let build = |env: &EnvironmentRecord| -> AppResult<Vec<NewObservation>> {
            let mut seen = HashSet::new();
            let mut batch = Vec::with_capacity(s.surfaces.len());
            for (i, part) in s.surfaces.iter().enumerate() {
                if !seen.insert(part.surface.as_str()) {
                    return Err(AppError::invalid(
                        format!("surfaces[{i}].surface"),
                        format!("{:?} is listed twice", part.surface),
                    ));
                }
                let learn = part.learn.or(s.learn);
                let field = format!("surfaces[{i}].");
                batch.push(check(
                    env,
                    &field,
                    part.surface.clone(),
                    time,
                    part.items.clone(),
                    learn,
                    None,
                )?);
            }
            let whole: Vec<Validated<'_>> = batch.iter().map(|o| validated(o, time.1)).collect();
            if let Some(k) = IdempotencyKey::of(idempotency_key, token, &whole)? {
                let stored = k.stored();
                for (i, o) in batch.iter_mut().enumerate() {
                    o.snapshot.idempotency_key = Some(format!("{stored}#{i}"));
                    o.fingerprint = Some(k.fingerprint.clone());
                }
            }
            Ok(batch)
        };
        let r = self.ingest_checked(token, id, env, build).await?;
        let stored = r.created.iter().filter(|&&c| c).count();
        crate::metrics::snapshots_ingested("sweep", stored as u64);
        Ok(SweepResult {
            created: r.created.iter().any(|&c| c),
            snapshots: r.records,
        })
    }

    /// Ingests a robot's history (robot token): snapshots in the order given, in
    /// transactions of up to [`BULK_BATCH`]. Every line is checked before anything is
    /// stored. Each line may carry its own `idempotency_key`, so a retried upload does not
    /// duplicate. Returns how many were stored and how many were replays.
    pub async fn ingest_bulk(
        &self,
        token: Option<&str>,
        id: i64,
        lines: Vec<BulkLine>,
    ) -> AppResult<BulkResult> {
        let mut env = self.writable_environment(token, id).await?;
        // Every line is checked before anything is stored; a chunk whose environment's
        // lists changed before it committed is checked again (see `ingest_checked`).
        let check_lines = |env: &EnvironmentRecord,
                           from: usize,
                           lines: &[BulkLine]|
         -> AppResult<Vec<NewObservation>> {
            let mut all = Vec::with_capacity(lines.len());
            for (k, line) in lines.iter().enumerate() {
                let n = from + k;
                let raw = line.idempotency_key.as_deref().map(str::as_bytes);
                validate::idempotency_key(raw).map_err(|e| prefix(e, n))?;
                let field = format!("line {}: ", n + 1);
                let time = observed_at(&format!("{field}observed_at"), line.observed_at.as_ref())?;
                let key = raw.map(|r| (r, token));
                let o = check(
                    env,
                    &field,
                    line.surface.clone(),
                    time,
                    line.items.clone(),
                    line.learn,
                    key,
                )
                .map_err(|e| prefix_other(e, n))?;
                all.push(o);
            }
            Ok(all)
        };
        let mut all = check_lines(&env, 0, &lines)?;
        let mut result = BulkResult::default();
        let mut start = 0;
        let mut attempts = 0;
        while start < all.len() {
            let end = (start + BULK_BATCH).min(all.len());
            let r = self.store_observations(&env, &all[start..end]).await?;
            if r.lists_changed {
                attempts += 1;
                if attempts >= LIST_ATTEMPTS {
                    return Err(lists_kept_changing());
                }
                env = self.fresh_writable_environment(token, id).await?;
                let again = check_lines(&env, start, &lines[start..])?;
                all.truncate(start);
                all.extend(again);
                continue;
            }
            attempts = 0;
            for c in r.created {
                if c {
                    result.stored += 1;
                } else {
                    result.replayed += 1;
                }
            }
            start = end;
        }
        crate::metrics::snapshots_ingested("bulk", result.stored as u64);
        if result.stored >= STATISTICS_AFTER {
            self.store.refresh_snapshot_statistics();
        }
        Ok(result)
    }
}

/// Errors of a line that `check` did not name a field for (a key that is not valid).
fn prefix_other(e: AppError, n: usize) -> AppError {
    match e {
        AppError::Invalid { field, detail } if !field.starts_with("line ") => {
            prefix(AppError::Invalid { field, detail }, n)
        }
        other => other,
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
    /// `false`: only track (see [`SnapshotInput::learn`](super::environments::SnapshotInput)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<bool>,
}

/// What a bulk upload stored.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
pub struct BulkResult {
    pub stored: usize,
    pub replayed: usize,
}
