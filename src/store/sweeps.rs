//! Many observation snapshots of one environment in one transaction: a single snapshot, a
//! robot's sweep (one time, many surfaces) or a batch of its history (thesis Ch. 7).
//!
//! The environment row is locked once; idempotency keys are looked up in chunks; the pairs
//! of every surface observed are read once and handed, with the fresh observations, to
//! one [`ObservationModel`] call (Alg. 5 on decoded state, `app::persistence`); the records
//! and the changed pairs are written back with multi-row statements. When the model says
//! an observation is late it is also given the environment's stored history, so it can
//! replay the late surfaces exactly.

use super::backend::Backend;
use super::error::{conflict_on_unique, not_found};
use super::{
    HistoryEvent, NewObservation, ObservationInput, ObservationModel, ObservationsIngested,
    SnapshotRecord, Store, StoreError, StoredPair, now_ms, with_pool,
};
use std::collections::{BTreeSet, HashMap};

/// Rows per multi-row statement (well under both backends' bind-parameter limits).
const CHUNK: usize = 400;

#[derive(sqlx::FromRow)]
struct KeyedSnapshot {
    id: i64,
    surface: String,
    observed_at: i64,
    items: String,
    kind: String,
    out_of_order: i64,
    created_at: i64,
    idempotency_key: Option<String>,
    fingerprint: Option<String>,
}

#[derive(sqlx::FromRow)]
struct HistoryRow {
    surface: String,
    observed_at: i64,
    items: String,
    kind: String,
    learn: i64,
    out_of_order: i64,
}

/// Bind placeholders for `rows` rows of `width` values, numbered from `from`
/// (`($from, $from+1, …), …`), or anonymous (`(?, ?, …)`) for SQLite, whose lookup of
/// numbered parameters by name costs time quadratic in their count.
fn placeholders(rows: usize, width: usize, from: usize, anonymous: bool) -> String {
    let mut s = String::with_capacity(rows * width * 6);
    for r in 0..rows {
        if r > 0 {
            s.push_str(", ");
        }
        s.push('(');
        for c in 0..width {
            if c > 0 {
                s.push_str(", ");
            }
            if anonymous {
                s.push('?');
            } else {
                s.push('$');
                s.push_str(&(from + r * width + c).to_string());
            }
        }
        s.push(')');
    }
    s
}

/// `environment_id = P AND column IN (P, …)` for `n` values, placeholders as above.
fn env_and_in(column: &str, n: usize, anonymous: bool) -> String {
    let env = if anonymous { "?" } else { "$1" };
    let list = placeholders(1, n, 2, anonymous);
    format!("environment_id = {env} AND {column} IN {list}")
}

impl Store {
    /// Stores `batch` in order in one transaction with the update `model` computes.
    ///
    /// Idempotency: an observation whose stored key (`snapshot.idempotency_key`) is already
    /// stored within `key_ttl_ms` of `now` with the same fingerprint is a replay (its
    /// stored record is returned, nothing applied); with another fingerprint the whole
    /// batch is refused (`reused`, nothing written); a key older than the TTL is cleared
    /// from the old record and the observation is stored as new.
    #[tracing::instrument(skip_all)]
    pub async fn ingest_observations(
        &self,
        environment_id: i64,
        batch: &[NewObservation],
        model: &dyn ObservationModel,
        key_ttl_ms: i64,
    ) -> Result<ObservationsIngested, StoreError> {
        let now = now_ms();
        let anon = self.backend() == "sqlite";
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let stats: Option<String> = sqlx::query_scalar(p.lock_environment_sql())
                .bind(environment_id)
                .fetch_optional(&mut *tx)
                .await?;
            let stats = stats.ok_or_else(|| not_found("environment", environment_id))?;

            // Idempotency keys, in chunks.
            let keyed: Vec<&str> = batch
                .iter()
                .filter_map(|o| o.snapshot.idempotency_key.as_deref())
                .collect();
            let mut prior: HashMap<String, KeyedSnapshot> = HashMap::new();
            for chunk in keyed.chunks(CHUNK) {
                let sql = format!(
                    "SELECT id, surface, observed_at, items, kind, out_of_order, created_at, \
                     idempotency_key, fingerprint FROM snapshots WHERE {}",
                    env_and_in("idempotency_key", chunk.len(), anon)
                );
                let mut q = sqlx::query_as::<_, KeyedSnapshot>(sqlx::AssertSqlSafe(sql))
                    .bind(environment_id);
                for k in chunk {
                    q = q.bind(*k);
                }
                for row in q.fetch_all(&mut *tx).await? {
                    if let Some(k) = row.idempotency_key.clone() {
                        prior.insert(k, row);
                    }
                }
            }
            let mut replays: Vec<Option<SnapshotRecord>> = vec![None; batch.len()];
            let mut forgotten = Vec::new();
            let mut in_batch: HashMap<&str, usize> = HashMap::new();
            for (i, o) in batch.iter().enumerate() {
                let Some(k) = o.snapshot.idempotency_key.as_deref() else {
                    continue;
                };
                if in_batch.insert(k, i).is_some() {
                    // The same key twice in one request names two different observations.
                    tx.rollback().await?;
                    return Ok(ObservationsIngested {
                        reused: Some(i),
                        ..Default::default()
                    });
                }
                let Some(row) = prior.get(k) else { continue };
                if now.saturating_sub(row.created_at) >= key_ttl_ms {
                    forgotten.push(row.id);
                    continue;
                }
                if row.fingerprint != o.fingerprint {
                    tx.rollback().await?;
                    return Ok(ObservationsIngested {
                        reused: Some(i),
                        ..Default::default()
                    });
                }
                replays[i] = Some(SnapshotRecord {
                    id: row.id,
                    environment_id,
                    surface: row.surface.clone(),
                    observed_at: row.observed_at,
                    items: serde_json::from_str(&row.items)?,
                    kind: row.kind.clone(),
                    out_of_order: row.out_of_order != 0,
                    created_at: row.created_at,
                });
            }
            for id in forgotten {
                sqlx::query(
                    "UPDATE snapshots SET idempotency_key = NULL, fingerprint = NULL \
                     WHERE id = $1",
                )
                .bind(id)
                .execute(&mut *tx)
                .await?;
            }
            let fresh: Vec<&NewObservation> = batch
                .iter()
                .zip(&replays)
                .filter(|(_, r)| r.is_none())
                .map(|(o, _)| o)
                .collect();
            if fresh.is_empty() {
                tx.commit().await?;
                let n = batch.len();
                return Ok(ObservationsIngested {
                    records: replays.into_iter().flatten().collect(),
                    created: vec![false; n],
                    reused: None,
                });
            }

            // The pairs of every surface observed, and the history if the model needs it.
            let surfaces: BTreeSet<&str> =
                fresh.iter().map(|o| o.snapshot.surface.as_str()).collect();
            let mut pairs: Vec<StoredPair> = Vec::new();
            for chunk in surfaces.iter().collect::<Vec<_>>().chunks(CHUNK) {
                let sql = format!(
                    "SELECT item, surface, state FROM persistence_pairs WHERE {} \
                     ORDER BY surface, item",
                    env_and_in("surface", chunk.len(), anon)
                );
                let mut q =
                    sqlx::query_as::<_, StoredPair>(sqlx::AssertSqlSafe(sql)).bind(environment_id);
                for s in chunk {
                    q = q.bind(**s);
                }
                pairs.extend(q.fetch_all(&mut *tx).await?);
            }
            let history = if model
                .needs_history(&stats, &fresh)
                .map_err(StoreError::Invalid)?
            {
                let rows: Vec<HistoryRow> = sqlx::query_as(
                    "SELECT surface, observed_at, items, kind, learn, out_of_order \
                     FROM snapshots WHERE environment_id = $1 ORDER BY id",
                )
                .bind(environment_id)
                .fetch_all(&mut *tx)
                .await?;
                let mut events = Vec::with_capacity(rows.len());
                for r in rows {
                    events.push(HistoryEvent {
                        surface: r.surface,
                        observed_at: r.observed_at,
                        items: serde_json::from_str(&r.items)?,
                        kind: r.kind,
                        learn: r.learn != 0,
                        out_of_order: r.out_of_order != 0,
                    });
                }
                Some(events)
            } else {
                None
            };
            let n_fresh = fresh.len();
            let out = model
                .apply(ObservationInput {
                    stats,
                    pairs,
                    fresh,
                    history,
                })
                .map_err(StoreError::Invalid)?;
            if out.out_of_order.len() != n_fresh {
                return Err(StoreError::Invalid(format!(
                    "the model flagged {} of {n_fresh} observations",
                    out.out_of_order.len()
                )));
            }

            // Records, in order, many rows per statement; ids come back in insert order.
            let fresh_idx: Vec<usize> =
                (0..batch.len()).filter(|&i| replays[i].is_none()).collect();
            let mut ids: Vec<i64> = Vec::with_capacity(n_fresh);
            let mut encoded_items = Vec::with_capacity(n_fresh);
            for &i in &fresh_idx {
                encoded_items.push(serde_json::to_string(&batch[i].snapshot.items)?);
            }
            for (c, chunk) in fresh_idx.chunks(CHUNK).enumerate() {
                let sql = format!(
                    "INSERT INTO snapshots (environment_id, surface, observed_at, items, kind, \
                     out_of_order, idempotency_key, created_at, learn, fingerprint) \
                     VALUES {} RETURNING id",
                    placeholders(chunk.len(), 10, 1, anon)
                );
                let mut q = sqlx::query_scalar::<_, i64>(sqlx::AssertSqlSafe(sql));
                for (k, &i) in chunk.iter().enumerate() {
                    let o = &batch[i];
                    q = q
                        .bind(environment_id)
                        .bind(&o.snapshot.surface)
                        .bind(o.snapshot.observed_at)
                        .bind(&encoded_items[c * CHUNK + k])
                        .bind(&o.snapshot.kind)
                        .bind(out.out_of_order[c * CHUNK + k] as i64)
                        .bind(&o.snapshot.idempotency_key)
                        .bind(now)
                        .bind(o.learn as i64)
                        .bind(&o.fingerprint);
                }
                let mut got = q
                    .fetch_all(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || "idempotency key already used".into()))?;
                got.sort_unstable();
                ids.extend(got);
            }
            for chunk in out.pairs.chunks(CHUNK) {
                let sql = format!(
                    "INSERT INTO persistence_pairs (environment_id, item, surface, state, \
                     updated_at) VALUES {} ON CONFLICT (environment_id, item, surface) \
                     DO UPDATE SET state = excluded.state, updated_at = excluded.updated_at",
                    placeholders(chunk.len(), 5, 1, anon)
                );
                let mut q = sqlx::query(sqlx::AssertSqlSafe(sql));
                for pair in chunk {
                    q = q
                        .bind(environment_id)
                        .bind(&pair.item)
                        .bind(&pair.surface)
                        .bind(&pair.state)
                        .bind(now);
                }
                q.execute(&mut *tx).await?;
            }
            sqlx::query("UPDATE environments SET stats = $2 WHERE id = $1")
                .bind(environment_id)
                .bind(&out.stats)
                .execute(&mut *tx)
                .await?;
            tx.commit().await?;
            self.changed(super::StoredChange::Snapshots(environment_id));

            let mut records = Vec::with_capacity(batch.len());
            let mut created = Vec::with_capacity(batch.len());
            let mut next = 0;
            for (i, replay) in replays.into_iter().enumerate() {
                match replay {
                    Some(r) => {
                        records.push(r);
                        created.push(false);
                    }
                    None => {
                        let s = &batch[i].snapshot;
                        records.push(SnapshotRecord {
                            id: ids[next],
                            environment_id,
                            surface: s.surface.clone(),
                            observed_at: s.observed_at,
                            items: s.items.clone(),
                            kind: s.kind.clone(),
                            out_of_order: out.out_of_order[next],
                            created_at: now,
                        });
                        created.push(true);
                        next += 1;
                    }
                }
            }
            Ok(ObservationsIngested {
                records,
                created,
                reused: None,
            })
        })
    }
}
