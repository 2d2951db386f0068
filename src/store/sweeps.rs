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
    EnvironmentRecord, HistoryEvent, HistoryNeed, NewObservation, ObservationInput,
    ObservationModel, ObservationsIngested, Pool, SnapshotRecord, Store, StoreError, StoredPair,
    now_ms,
};
use spat_core::search::TimeNeighbors;
use std::collections::{BTreeSet, HashMap};
use std::sync::Arc;

/// The stored observation times next to `$2` in environment `$1`: the latest at or before
/// it and the earliest after it (a seek of the time index each; both backends).
pub(super) const GAP_NEIGHBORS_SQL: &str = "SELECT \
     (SELECT observed_at FROM snapshots WHERE environment_id = $1 AND observed_at <= $2 \
      AND kind = 'observation' ORDER BY observed_at DESC LIMIT 1), \
     (SELECT observed_at FROM snapshots WHERE environment_id = $1 AND observed_at > $2 \
      AND kind = 'observation' ORDER BY observed_at LIMIT 1)";

/// Whether `model` needs every stored observation time: it asked for them, or the stored
/// times next to its late ones (`neighbors`) do not settle the TP Random range.
pub(super) fn needs_all_times(
    need: &HistoryNeed,
    model: &dyn ObservationModel,
    stats: &str,
    fresh: &[&NewObservation],
    neighbors: &[TimeNeighbors],
) -> Result<bool, StoreError> {
    Ok(need.times
        || (!neighbors.is_empty()
            && model
                .needs_times(stats, fresh, neighbors)
                .map_err(StoreError::Invalid)?))
}

/// The `kind` of an observation record and of a robot move record.
pub(super) const OBSERVATION_KIND: &str = "observation";
pub(super) const ROBOT_MOVE_KIND: &str = "robot_move";

/// An environment's row as the write transaction locks it: its model statistics and its
/// active lists (JSON).
#[derive(sqlx::FromRow)]
pub(super) struct LockedEnvironment {
    pub stats: String,
    pub surfaces: String,
    pub items: String,
}

impl LockedEnvironment {
    /// Whether the active surfaces and items are still those of `env` (the record a
    /// request was checked against): no change of the environment committed since.
    pub fn lists_are(&self, env: &EnvironmentRecord) -> Result<bool, StoreError> {
        let surfaces: Vec<String> = serde_json::from_str(&self.surfaces)?;
        let items: Vec<String> = serde_json::from_str(&self.items)?;
        Ok(surfaces == env.surfaces && items == env.items)
    }
}

/// Rows per multi-row statement (well under both backends' bind-parameter limits).
pub(super) const CHUNK: usize = 400;

/// The columns of [`KeyedSnapshot`].
pub(super) const KEYED_COLUMNS: &str = "id, surface, observed_at, items, kind, out_of_order, \
     created_at, idempotency_key, fingerprint";

/// A stored snapshot found by its idempotency key, with the fingerprint of the request
/// that stored it.
#[derive(sqlx::FromRow)]
pub(super) struct KeyedSnapshot {
    pub id: i64,
    pub surface: String,
    pub observed_at: i64,
    pub items: String,
    pub kind: String,
    pub out_of_order: i64,
    pub created_at: i64,
    pub idempotency_key: Option<String>,
    pub fingerprint: Option<String>,
}

impl KeyedSnapshot {
    /// The stored record (a replay's answer).
    pub fn record(&self, environment_id: i64) -> Result<SnapshotRecord, StoreError> {
        Ok(SnapshotRecord {
            id: self.id,
            environment_id,
            surface: self.surface.clone(),
            observed_at: self.observed_at,
            items: serde_json::from_str(&self.items)?,
            kind: self.kind.clone(),
            out_of_order: self.out_of_order != 0,
            created_at: self.created_at,
        })
    }
}

/// Forgets the idempotency keys (and fingerprints) of the records `ids`, whose keys are
/// older than the key memory: the next request with such a key is a new request.
pub(super) async fn forget_keys<DB>(
    tx: &mut sqlx::Transaction<'_, DB>,
    ids: &[i64],
) -> Result<(), sqlx::Error>
where
    DB: sqlx::Database,
    for<'c> &'c mut DB::Connection: sqlx::Executor<'c, Database = DB>,
    i64: for<'q> sqlx::Encode<'q, DB> + sqlx::Type<DB>,
    <DB as sqlx::Database>::Arguments: sqlx::IntoArguments<DB>,
{
    for &id in ids {
        sqlx::query::<DB>(
            "UPDATE snapshots SET idempotency_key = NULL, fingerprint = NULL WHERE id = $1",
        )
        .bind(id)
        .execute(&mut **tx)
        .await?;
    }
    Ok(())
}

#[derive(sqlx::FromRow)]
pub(super) struct HistoryRow {
    pub surface: String,
    pub observed_at: i64,
    pub items: String,
    pub kind: String,
    pub learn: i64,
    pub out_of_order: i64,
}

/// Largest batch (records, changed pairs) written by one statement ([`small_write_sql`]).
const SMALL_ROWS: usize = 64;
const SMALL_PAIRS: usize = 256;

/// The multi-row insert of `rows` snapshot records (10 values each), ids returned.
pub(super) fn records_insert_sql(rows: usize, anonymous: bool) -> String {
    format!(
        "INSERT INTO snapshots (environment_id, surface, observed_at, items, kind, \
         out_of_order, idempotency_key, created_at, learn, fingerprint) VALUES {} RETURNING id",
        placeholders(rows, 10, 1, anonymous)
    )
}

/// The multi-row upsert of `pairs` pair states (5 values each, parameters numbered from
/// `from` unless `anonymous`).
pub(super) fn pairs_upsert_sql(pairs: usize, from: usize, anonymous: bool) -> String {
    format!(
        "INSERT INTO persistence_pairs (environment_id, item, surface, state, updated_at) \
         VALUES {} ON CONFLICT (environment_id, item, surface) \
         DO UPDATE SET state = excluded.state, updated_at = excluded.updated_at",
        placeholders(pairs, 5, from, anonymous)
    )
}

/// PostgreSQL: the writes of a small batch as one statement whose data-modifying CTEs
/// all run: `rows` snapshot records (10 values each, ids returned), `pairs` pair upserts
/// (5 values each), then the environment's stats and id.
fn small_write_sql(rows: usize, pairs: usize) -> String {
    let insert = records_insert_sql(rows, false);
    let mut sql = format!("WITH s AS ({insert})");
    if pairs > 0 {
        let upsert = pairs_upsert_sql(pairs, 1 + rows * 10, false);
        sql.push_str(&format!(", p AS ({upsert})"));
    }
    let n = 1 + rows * 10 + pairs * 5;
    sql.push_str(&format!(
        ", e AS (UPDATE environments SET stats = ${n} WHERE id = ${}) SELECT id FROM s",
        n + 1
    ));
    sql
}

/// Bind placeholders for `rows` rows of `width` values, numbered from `from`
/// (`($from, $from+1, …), …`), or anonymous (`(?, ?, …)`) for SQLite, whose lookup of
/// numbered parameters by name costs time quadratic in their count.
pub(super) fn placeholders(rows: usize, width: usize, from: usize, anonymous: bool) -> String {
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
pub(super) fn env_and_in(column: &str, n: usize, anonymous: bool) -> String {
    let env = if anonymous { "?" } else { "$1" };
    let list = placeholders(1, n, 2, anonymous);
    format!("environment_id = {env} AND {column} IN {list}")
}

/// What the stored idempotency keys make of a batch.
pub(super) struct KeyPlan {
    /// Per observation: the stored record when it is an idempotent replay.
    pub replays: Vec<Option<SnapshotRecord>>,
    /// Records whose keys are older than the key memory: their keys are cleared.
    pub forgotten: Vec<i64>,
}

/// Decides, from the records `prior` found by the batch's keys, which observations are
/// replays and which old keys are forgotten. `Err(i)`: observation `i`'s key names
/// another request (or is used twice in the batch); nothing may be written.
pub(super) fn plan_keys(
    environment_id: i64,
    batch: &[NewObservation],
    prior: &HashMap<String, KeyedSnapshot>,
    now: i64,
    key_ttl_ms: i64,
) -> Result<Result<KeyPlan, usize>, StoreError> {
    let mut replays: Vec<Option<SnapshotRecord>> = vec![None; batch.len()];
    let mut forgotten = Vec::new();
    let mut in_batch: HashMap<&str, usize> = HashMap::new();
    for (i, o) in batch.iter().enumerate() {
        let Some(k) = o.snapshot.idempotency_key.as_deref() else {
            continue;
        };
        if in_batch.insert(k, i).is_some() {
            // The same key twice in one request names two different observations.
            return Ok(Err(i));
        }
        let Some(row) = prior.get(k) else { continue };
        if now.saturating_sub(row.created_at) >= key_ttl_ms {
            forgotten.push(row.id);
            continue;
        }
        if row.fingerprint != o.fingerprint {
            return Ok(Err(i));
        }
        replays[i] = Some(row.record(environment_id)?);
    }
    Ok(Ok(KeyPlan { replays, forgotten }))
}

/// The answer for a batch: the stored records of the replays, the new records (ids in
/// insert order) of the rest.
pub(super) fn ingested(
    environment_id: i64,
    batch: &[NewObservation],
    replays: Vec<Option<SnapshotRecord>>,
    ids: &[i64],
    out_of_order: &[bool],
    now: i64,
) -> ObservationsIngested {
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
                    out_of_order: out_of_order[next],
                    created_at: now,
                });
                created.push(true);
                next += 1;
            }
        }
    }
    ObservationsIngested {
        records,
        created,
        ..Default::default()
    }
}

/// The late surfaces' observations and every robot move (few; the model keeps those from
/// or to a late surface), with the environment's id as the first parameter and the
/// surfaces after it; `?` placeholders when `anonymous`.
pub(super) fn history_sql(surfaces: usize, anonymous: bool) -> String {
    format!(
        "SELECT id, surface, observed_at, items, kind, learn, out_of_order \
         FROM snapshots WHERE {} AND kind = '{OBSERVATION_KIND}' \
         UNION ALL SELECT id, surface, observed_at, items, kind, learn, \
         out_of_order FROM snapshots WHERE environment_id = {} \
         AND kind = '{ROBOT_MOVE_KIND}' ORDER BY id",
        env_and_in("surface", surfaces, anonymous),
        if anonymous { "?" } else { "$1" },
    )
}

impl HistoryRow {
    pub(super) fn event(self) -> Result<HistoryEvent, StoreError> {
        Ok(HistoryEvent {
            surface: self.surface,
            observed_at: self.observed_at,
            items: serde_json::from_str(&self.items)?,
            kind: self.kind,
            learn: self.learn != 0,
            out_of_order: self.out_of_order != 0,
        })
    }
}

impl Store {
    /// Stores `batch` in order in one transaction with the update `model` computes.
    ///
    /// Idempotency: an observation whose stored key (`snapshot.idempotency_key`) is already
    /// stored within `key_ttl_ms` of `now` with the same fingerprint is a replay (its
    /// stored record is returned, nothing applied); with another fingerprint the whole
    /// batch is refused (`reused`, nothing written); a key older than the TTL is cleared
    /// from the old record and the observation is stored as new.
    ///
    /// SQLite runs the transaction on a thread of the blocking pool on the file's own writer
    /// connection (the async worker stays free and keeps its queue, which costs less CPU
    /// than handing the worker over with `block_in_place`: docs/design.md, "A snapshot"),
    /// together with the requests that arrived meanwhile (`ingest_group`: one commit for
    /// all, a savepoint each), or in this thread on a locked pooled connection where there
    /// is none; PostgreSQL through sqlx, grouped the same way per environment while another
    /// request of it runs in this process (`ingest_group_pg`). Once queued, a transaction
    /// runs to its end even if the caller stops waiting, as a PostgreSQL one does once its
    /// COMMIT is sent.
    #[tracing::instrument(skip_all)]
    pub async fn ingest_observations(
        &self,
        env: &EnvironmentRecord,
        batch: &[NewObservation],
        model: Arc<dyn ObservationModel>,
        key_ttl_ms: i64,
    ) -> Result<ObservationsIngested, StoreError> {
        let now = now_ms();
        // Announced before the commit: the change feed may show a stored snapshot before
        // this call returns, and a reader who follows it must not get the cached models.
        let announced = self.changing(super::StoredChange::Snapshots(env.id));
        let r = match (&self.pool, &self.writer) {
            (Pool::Sqlite(_), Some(writer)) => {
                writer
                    .ingest(env, batch, model, key_ttl_ms, now, announced)
                    .await?
            }
            (Pool::Sqlite(p), None) => {
                let mut conn = p.acquire().await?;
                let mut handle = conn.lock_handle().await?;
                let r = super::ingest_sqlite::run_blocking(|| {
                    let mut db = super::sqlite_direct::Db::of(&mut handle);
                    super::ingest_sqlite::ingest(&mut db, env, batch, &*model, key_ttl_ms, now)
                });
                drop(announced);
                r?
            }
            // Should the caller stop waiting after the COMMIT went out, the database's
            // own announcement still reaches this node's listener.
            (Pool::Postgres(p), _) => {
                self.pg_groups
                    .ingest(p, env, batch, model, key_ttl_ms, now, announced)
                    .await?
            }
        };
        Ok(r)
    }
}

/// The PostgreSQL ingest transaction on `conn`, as [`Store::ingest_observations`]
/// describes: a transaction of its own, or a savepoint of the group's when `conn` is
/// already in one (`ingest_group_pg`; sqlx begins a savepoint at depth > 0).
pub(super) async fn ingest_postgres(
    conn: &mut sqlx::PgConnection,
    env: &EnvironmentRecord,
    batch: &[NewObservation],
    model: &dyn ObservationModel,
    key_ttl_ms: i64,
    now: i64,
) -> Result<ObservationsIngested, StoreError> {
    let environment_id = env.id;
    let mut tx = sqlx::Connection::begin(conn).await?;
    // The lock must precede the pairs read: a read in the locking statement would use
    // the snapshot taken before the lock wait.
    let locked: Option<LockedEnvironment> =
        sqlx::query_as(<sqlx::PgPool as Backend>::LOCK_ENVIRONMENT)
            .bind(environment_id)
            .fetch_optional(&mut *tx)
            .await?;
    let locked = locked.ok_or_else(|| not_found("environment", environment_id))?;
    if !locked.lists_are(env)? {
        // A change of the environment committed after the batch was checked.
        tx.rollback().await?;
        return Ok(ObservationsIngested {
            lists_changed: true,
            ..Default::default()
        });
    }
    let stats = locked.stats;

    // Idempotency keys, in chunks.
    let keyed: Vec<&str> = batch
        .iter()
        .filter_map(|o| o.snapshot.idempotency_key.as_deref())
        .collect();
    let mut prior: HashMap<String, KeyedSnapshot> = HashMap::new();
    for chunk in keyed.chunks(CHUNK) {
        let sql = format!(
            "SELECT {KEYED_COLUMNS} FROM snapshots WHERE {}",
            env_and_in("idempotency_key", chunk.len(), false)
        );
        let mut q =
            sqlx::query_as::<_, KeyedSnapshot>(sqlx::AssertSqlSafe(sql)).bind(environment_id);
        for k in chunk {
            q = q.bind(*k);
        }
        for row in q.fetch_all(&mut *tx).await? {
            if let Some(k) = row.idempotency_key.clone() {
                prior.insert(k, row);
            }
        }
    }
    let KeyPlan { replays, forgotten } =
        match plan_keys(environment_id, batch, &prior, now, key_ttl_ms)? {
            Ok(plan) => plan,
            Err(i) => {
                tx.rollback().await?;
                return Ok(ObservationsIngested {
                    reused: Some(i),
                    ..Default::default()
                });
            }
        };
    forget_keys(&mut tx, &forgotten).await?;
    let fresh: Vec<&NewObservation> = batch
        .iter()
        .zip(&replays)
        .filter(|(_, r)| r.is_none())
        .map(|(o, _)| o)
        .collect();
    if fresh.is_empty() {
        tx.commit().await?;
        return Ok(ingested(environment_id, batch, replays, &[], &[], now));
    }

    // The pairs of every surface observed, and the history if the model needs it.
    let surfaces: Vec<&str> = fresh
        .iter()
        .map(|o| o.snapshot.surface.as_str())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let mut pairs: Vec<StoredPair> = Vec::new();
    for chunk in surfaces.chunks(CHUNK) {
        let sql = format!(
            "SELECT item, surface, state FROM persistence_pairs WHERE {} \
             ORDER BY surface, item",
            env_and_in("surface", chunk.len(), false)
        );
        let mut q = sqlx::query_as::<_, StoredPair>(sqlx::AssertSqlSafe(sql)).bind(environment_id);
        for s in chunk {
            q = q.bind(*s);
        }
        pairs.extend(q.fetch_all(&mut *tx).await?);
    }
    let need = model
        .needs_history(&stats, &fresh)
        .map_err(StoreError::Invalid)?;
    let history = if need.surfaces.is_empty() {
        None
    } else {
        let sql = history_sql(need.surfaces.len(), false);
        let mut q = sqlx::query_as::<_, HistoryRow>(sqlx::AssertSqlSafe(sql)).bind(environment_id);
        for s in &need.surfaces {
            q = q.bind(s.as_str());
        }
        let rows = q.fetch_all(&mut *tx).await?;
        Some(
            rows.into_iter()
                .map(HistoryRow::event)
                .collect::<Result<Vec<_>, _>>()?,
        )
    };
    let mut gap_neighbors = Vec::with_capacity(need.gap_neighbors.len());
    for &at in &need.gap_neighbors {
        let (before, after): (Option<i64>, Option<i64>) = sqlx::query_as(GAP_NEIGHBORS_SQL)
            .bind(environment_id)
            .bind(at)
            .fetch_one(&mut *tx)
            .await?;
        gap_neighbors.push(TimeNeighbors { at, before, after });
    }
    let all_times = needs_all_times(&need, model, &stats, &fresh, &gap_neighbors)?;
    let times = if all_times {
        let t: Vec<i64> = sqlx::query_scalar(
            "SELECT observed_at FROM snapshots \
             WHERE environment_id = $1 AND kind = 'observation'",
        )
        .bind(environment_id)
        .fetch_all(&mut *tx)
        .await?;
        Some(t)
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
            times,
            gap_neighbors,
        })
        .map_err(StoreError::Invalid)?;
    if out.out_of_order.len() != n_fresh {
        return Err(StoreError::Invalid(format!(
            "the model flagged {} of {n_fresh} observations",
            out.out_of_order.len()
        )));
    }

    // Records, in order, many rows per statement; ids come back in insert order.
    let fresh_idx: Vec<usize> = (0..batch.len()).filter(|&i| replays[i].is_none()).collect();
    let mut ids: Vec<i64> = Vec::with_capacity(n_fresh);
    let mut encoded_items = Vec::with_capacity(n_fresh);
    for &i in &fresh_idx {
        encoded_items.push(serde_json::to_string(&batch[i].snapshot.items)?);
    }
    if n_fresh <= SMALL_ROWS && out.pairs.len() <= SMALL_PAIRS {
        // A single snapshot or a sweep: records, pairs and statistics in one statement
        // with data-modifying CTEs, one trip instead of three.
        let sql = small_write_sql(n_fresh, out.pairs.len());
        let mut q = sqlx::query_scalar::<_, i64>(sqlx::AssertSqlSafe(sql));
        for (k, &i) in fresh_idx.iter().enumerate() {
            let o = &batch[i];
            q = q
                .bind(environment_id)
                .bind(&o.snapshot.surface)
                .bind(o.snapshot.observed_at)
                .bind(&encoded_items[k])
                .bind(&o.snapshot.kind)
                .bind(out.out_of_order[k] as i64)
                .bind(&o.snapshot.idempotency_key)
                .bind(now)
                .bind(o.learn as i64)
                .bind(&o.fingerprint);
        }
        for pair in &out.pairs {
            q = q
                .bind(environment_id)
                .bind(&pair.item)
                .bind(&pair.surface)
                .bind(&pair.state)
                .bind(now);
        }
        let mut got = q
            .bind(&out.stats)
            .bind(environment_id)
            .fetch_all(&mut *tx)
            .await
            .map_err(|e| conflict_on_unique(e, || "idempotency key already used".into()))?;
        got.sort_unstable();
        ids.extend(got);
    } else {
        for (c, chunk) in fresh_idx.chunks(CHUNK).enumerate() {
            let sql = records_insert_sql(chunk.len(), false);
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
            let sql = pairs_upsert_sql(chunk.len(), 1, false);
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
    }
    tx.commit().await?;
    Ok(ingested(
        environment_id,
        batch,
        replays,
        &ids,
        &out.out_of_order,
        now,
    ))
}
