//! Many snapshots of one environment in one transaction: a robot's sweep (one time, many
//! surfaces) or a batch of its history. Each snapshot goes through the same persistence
//! update as a single one (thesis Alg. 5, in order), so the stored models are the same as
//! after ingesting them one by one; only the round trips are shared: the environment is
//! locked once, each surface's pairs are read once, each changed pair is written once.

use super::backend::Backend;
use super::error::conflict_on_unique;
use super::{
    NewSnapshot, PersistenceInput, PersistenceUpdate, SnapshotRecord, Store, StoreError,
    StoredPair, now_ms, with_pool,
};
use std::collections::{BTreeMap, HashMap};

#[derive(sqlx::FromRow)]
struct KeyedSnapshot {
    id: i64,
    surface: String,
    observed_at: i64,
    items: String,
    kind: String,
    out_of_order: i64,
    created_at: i64,
}

impl Store {
    /// Stores `snapshots` in order in one transaction, each with its update. When the
    /// first snapshot's idempotency key is already stored, the snapshots stored under the
    /// batch's keys are returned with `false` and nothing is written.
    #[tracing::instrument(skip_all)]
    pub async fn ingest_snapshots(
        &self,
        environment_id: i64,
        snapshots: Vec<(NewSnapshot, PersistenceUpdate)>,
    ) -> Result<(Vec<SnapshotRecord>, bool), StoreError> {
        let now = now_ms();
        const BY_KEY: &str = "SELECT id, surface, observed_at, items, kind, out_of_order, \
             created_at FROM snapshots WHERE environment_id = $1 AND idempotency_key = $2";
        const PAIRS: &str = "SELECT item, surface, state FROM persistence_pairs \
             WHERE environment_id = $1 AND surface = $2 ORDER BY item";
        const NEWEST: &str = "SELECT MAX(observed_at) FROM snapshots \
             WHERE environment_id = $1 AND surface = $2";
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let stats: Option<String> = sqlx::query_scalar(p.lock_environment_sql())
                .bind(environment_id)
                .fetch_optional(&mut *tx)
                .await?;
            let mut stats =
                stats.ok_or_else(|| super::error::not_found("environment", environment_id))?;
            // The updates are `Send` but not `Sync`: no borrow of them is held across awaits.
            let keys: Vec<Option<String>> = snapshots
                .iter()
                .map(|s| s.0.idempotency_key.clone())
                .collect();
            if let Some(key) = keys.first().cloned().flatten() {
                let prior: Option<KeyedSnapshot> = sqlx::query_as(BY_KEY)
                    .bind(environment_id)
                    .bind(&key)
                    .fetch_optional(&mut *tx)
                    .await?;
                if prior.is_some() {
                    let mut out = Vec::new();
                    for k in keys.iter().flatten() {
                        let row: Option<KeyedSnapshot> = sqlx::query_as(BY_KEY)
                            .bind(environment_id)
                            .bind(k)
                            .fetch_optional(&mut *tx)
                            .await?;
                        if let Some(r) = row {
                            out.push(SnapshotRecord {
                                id: r.id,
                                environment_id,
                                surface: r.surface,
                                observed_at: r.observed_at,
                                items: serde_json::from_str(&r.items)?,
                                kind: r.kind,
                                out_of_order: r.out_of_order != 0,
                                created_at: r.created_at,
                            });
                        }
                    }
                    tx.commit().await?;
                    return Ok((out, false));
                }
            }
            // Per surface: its pairs by item, and its newest observation time.
            let mut pairs: HashMap<String, BTreeMap<String, StoredPair>> = HashMap::new();
            let mut newest: HashMap<String, Option<i64>> = HashMap::new();
            let mut dirty: BTreeMap<(String, String), ()> = BTreeMap::new();
            let mut records = Vec::with_capacity(snapshots.len());
            for (s, update) in snapshots {
                if !pairs.contains_key(&s.surface) {
                    let rows: Vec<StoredPair> = sqlx::query_as(PAIRS)
                        .bind(environment_id)
                        .bind(&s.surface)
                        .fetch_all(&mut *tx)
                        .await?;
                    let n: Option<i64> = sqlx::query_scalar(NEWEST)
                        .bind(environment_id)
                        .bind(&s.surface)
                        .fetch_one(&mut *tx)
                        .await?;
                    pairs.insert(
                        s.surface.clone(),
                        rows.into_iter().map(|r| (r.item.clone(), r)).collect(),
                    );
                    newest.insert(s.surface.clone(), n);
                }
                let surface_pairs = pairs.get_mut(&s.surface).expect("loaded above");
                let last = newest.get_mut(&s.surface).expect("loaded above");
                let input = PersistenceInput {
                    stats: std::mem::take(&mut stats),
                    pairs: surface_pairs.values().cloned().collect(),
                    out_of_order: last.is_some_and(|n| s.observed_at < n),
                };
                let out = update(input).map_err(StoreError::Invalid)?;
                stats = out.stats;
                for pair in out.pairs {
                    if pair.surface != s.surface {
                        // An update reads and writes its own surface's pairs only.
                        return Err(StoreError::Invalid(format!(
                            "the update of surface {:?} wrote a pair of {:?}",
                            s.surface, pair.surface
                        )));
                    }
                    dirty.insert((pair.surface.clone(), pair.item.clone()), ());
                    surface_pairs.insert(pair.item.clone(), pair);
                }
                *last = Some(last.map_or(s.observed_at, |n| n.max(s.observed_at)));
                let id: i64 = sqlx::query_scalar(
                    "INSERT INTO snapshots (environment_id, surface, observed_at, items, kind, \
                     out_of_order, idempotency_key, created_at) \
                     VALUES ($1, $2, $3, $4, $5, $6, $7, $8) RETURNING id",
                )
                .bind(environment_id)
                .bind(&s.surface)
                .bind(s.observed_at)
                .bind(serde_json::to_string(&s.items)?)
                .bind(&s.kind)
                .bind(out.out_of_order as i64)
                .bind(&s.idempotency_key)
                .bind(now)
                .fetch_one(&mut *tx)
                .await
                .map_err(|e| conflict_on_unique(e, || "idempotency key already used".into()))?;
                records.push(SnapshotRecord {
                    id,
                    environment_id,
                    surface: s.surface,
                    observed_at: s.observed_at,
                    items: s.items,
                    kind: s.kind,
                    out_of_order: out.out_of_order,
                    created_at: now,
                });
            }
            for (surface, item) in dirty.keys() {
                let Some(pair) = pairs.get(surface).and_then(|m| m.get(item)) else {
                    continue;
                };
                sqlx::query(super::robots::UPSERT_PAIR_SQL)
                    .bind(environment_id)
                    .bind(&pair.item)
                    .bind(&pair.surface)
                    .bind(&pair.state)
                    .bind(now)
                    .execute(&mut *tx)
                    .await?;
            }
            sqlx::query("UPDATE environments SET stats = $2 WHERE id = $1")
                .bind(environment_id)
                .bind(&stats)
                .execute(&mut *tx)
                .await?;
            tx.commit().await?;
            Ok((records, true))
        })
    }
}
