//! The SQLite side of [`super::Store::ingest_observations`]: the same transaction as the
//! PostgreSQL side (lock, keys, pairs, history, model, writes), run synchronously through
//! [`super::sqlite_direct`] on the file's writer connection or a locked pooled one, so a
//! snapshot costs no hand-off to sqlx's connection thread per statement.
//!
//! `BEGIN IMMEDIATE` takes the database's write lock before anything is read, so the
//! environment row, its pairs and its history are read under the lock (snapshots of one
//! database apply one at a time, as on PostgreSQL per environment).

use super::sqlite_direct::{Arg, Db, SqliteFailure, Value, WriteTx};
use super::sweeps::{
    CHUNK, GAP_NEIGHBORS_SQL, HistoryRow, KEYED_COLUMNS, KeyPlan, KeyedSnapshot, LockedEnvironment,
    env_and_in, history_sql, ingested, needs_all_times, pairs_upsert_sql, plan_keys,
    records_insert_sql,
};
use super::{
    EnvironmentRecord, NewObservation, ObservationInput, ObservationModel, ObservationsIngested,
    StoreError, StoredPair,
};
use spat_core::search::TimeNeighbors;
use std::collections::{BTreeSet, HashMap};

/// Runs `f`, which blocks on SQLite (its write lock, the WAL's fsync at commit), without
/// stalling the other tasks of a multi-threaded runtime's worker (`block_in_place`); on a
/// current-thread runtime (tests) it just runs. For the pooled connection, whose lock
/// borrows the connection; the writer connection's transaction goes to `spawn_blocking`.
pub(super) fn run_blocking<T>(f: impl FnOnce() -> T) -> T {
    use tokio::runtime::{Handle, RuntimeFlavor};
    match Handle::try_current().map(|h| h.runtime_flavor()) {
        Ok(RuntimeFlavor::MultiThread) => tokio::task::block_in_place(f),
        _ => f(),
    }
}

fn db_err(e: SqliteFailure) -> StoreError {
    e.into_store_error()
}

fn key_conflict(e: SqliteFailure) -> StoreError {
    if e.is_unique_violation() {
        StoreError::Conflict("idempotency key already used".into())
    } else {
        e.into_store_error()
    }
}

/// Takes the columns of a row in order.
struct Cols(std::vec::IntoIter<Value>);

impl Cols {
    fn of(row: Vec<Value>) -> Cols {
        Cols(row.into_iter())
    }
    fn next(&mut self) -> Result<Value, StoreError> {
        self.0.next().ok_or_else(|| StoreError::Internal {
            what: "a row has fewer columns than selected".into(),
            source: None,
        })
    }
    fn int(&mut self) -> Result<i64, StoreError> {
        self.next()?.int()
    }
    fn text(&mut self) -> Result<String, StoreError> {
        self.next()?.text()
    }
    fn opt_text(&mut self) -> Result<Option<String>, StoreError> {
        self.next()?.opt_text()
    }
    fn opt_int(&mut self) -> Result<Option<i64>, StoreError> {
        match self.next()? {
            Value::Null => Ok(None),
            v => v.int().map(Some),
        }
    }
}

/// Stores `batch` as [`super::Store::ingest_observations`] describes, in one write
/// transaction on `db`.
pub(super) fn ingest(
    db: &mut Db<'_>,
    env: &EnvironmentRecord,
    batch: &[NewObservation],
    model: &dyn ObservationModel,
    key_ttl_ms: i64,
    now: i64,
) -> Result<ObservationsIngested, StoreError> {
    let environment_id = env.id;
    let mut tx = WriteTx::begin(db).map_err(db_err)?;
    let db = tx.db();

    let mut rows = db
        .query(
            "SELECT stats, surfaces, items FROM environments WHERE id = ?",
            &[Arg::Int(environment_id)],
        )
        .map_err(db_err)?;
    let Some(row) = rows.pop() else {
        return Err(super::error::not_found("environment", environment_id));
    };
    let mut c = Cols::of(row);
    let locked = LockedEnvironment {
        stats: c.text()?,
        surfaces: c.text()?,
        items: c.text()?,
    };
    if !locked.lists_are(env)? {
        // A change of the environment committed after the batch was checked (dropping
        // `tx` rolls back).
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
            env_and_in("idempotency_key", chunk.len(), true)
        );
        let mut args = vec![Arg::Int(environment_id)];
        args.extend(chunk.iter().map(|k| Arg::Text(k)));
        for row in db.query(&sql, &args).map_err(db_err)? {
            let mut c = Cols::of(row);
            let k = KeyedSnapshot {
                id: c.int()?,
                surface: c.text()?,
                observed_at: c.int()?,
                items: c.text()?,
                kind: c.text()?,
                out_of_order: c.int()?,
                created_at: c.int()?,
                idempotency_key: c.opt_text()?,
                fingerprint: c.opt_text()?,
            };
            if let Some(key) = k.idempotency_key.clone() {
                prior.insert(key, k);
            }
        }
    }
    let KeyPlan { replays, forgotten } =
        match plan_keys(environment_id, batch, &prior, now, key_ttl_ms)? {
            Ok(plan) => plan,
            Err(i) => {
                return Ok(ObservationsIngested {
                    reused: Some(i),
                    ..Default::default()
                });
            }
        };
    for id in forgotten {
        db.query(
            "UPDATE snapshots SET idempotency_key = NULL, fingerprint = NULL WHERE id = ?",
            &[Arg::Int(id)],
        )
        .map_err(db_err)?;
    }
    let fresh: Vec<&NewObservation> = batch
        .iter()
        .zip(&replays)
        .filter(|(_, r)| r.is_none())
        .map(|(o, _)| o)
        .collect();
    if fresh.is_empty() {
        tx.commit().map_err(db_err)?;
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
            "SELECT item, surface, state FROM persistence_pairs WHERE {} ORDER BY surface, item",
            env_and_in("surface", chunk.len(), true)
        );
        let mut args = vec![Arg::Int(environment_id)];
        args.extend(chunk.iter().map(|s| Arg::Text(s)));
        for row in db.query(&sql, &args).map_err(db_err)? {
            let mut c = Cols::of(row);
            pairs.push(StoredPair {
                item: c.text()?,
                surface: c.text()?,
                state: c.text()?,
            });
        }
    }
    let need = model
        .needs_history(&stats, &fresh)
        .map_err(StoreError::Invalid)?;
    let history = if need.surfaces.is_empty() {
        None
    } else {
        let sql = history_sql(need.surfaces.len(), true);
        let mut args = vec![Arg::Int(environment_id)];
        args.extend(need.surfaces.iter().map(|s| Arg::Text(s)));
        args.push(Arg::Int(environment_id));
        let mut events = Vec::new();
        for row in db.query(&sql, &args).map_err(db_err)? {
            let mut c = Cols::of(row);
            c.int()?; // the id: the rows come in id order
            let r = HistoryRow {
                surface: c.text()?,
                observed_at: c.int()?,
                items: c.text()?,
                kind: c.text()?,
                learn: c.int()?,
                out_of_order: c.int()?,
            };
            events.push(r.event()?);
        }
        Some(events)
    };
    let mut gap_neighbors = Vec::with_capacity(need.gap_neighbors.len());
    for &at in &need.gap_neighbors {
        let row = db
            .query(GAP_NEIGHBORS_SQL, &[Arg::Int(environment_id), Arg::Int(at)])
            .map_err(db_err)?
            .pop()
            .ok_or_else(|| StoreError::Internal {
                what: "no row from the neighbouring-times query".into(),
                source: None,
            })?;
        let mut c = Cols::of(row);
        gap_neighbors.push(TimeNeighbors {
            at,
            before: c.opt_int()?,
            after: c.opt_int()?,
        });
    }
    let all_times = needs_all_times(&need, model, &stats, &fresh, &gap_neighbors)?;
    let times = if all_times {
        let rows = db
            .query(
                "SELECT observed_at FROM snapshots WHERE environment_id = ? AND kind = 'observation'",
                &[Arg::Int(environment_id)],
            )
            .map_err(db_err)?;
        Some(
            rows.into_iter()
                .map(|r| Cols::of(r).int())
                .collect::<Result<Vec<_>, _>>()?,
        )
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
    let mut encoded_items = Vec::with_capacity(n_fresh);
    for &i in &fresh_idx {
        encoded_items.push(serde_json::to_string(&batch[i].snapshot.items)?);
    }
    let mut ids: Vec<i64> = Vec::with_capacity(n_fresh);
    for (c, chunk) in fresh_idx.chunks(CHUNK).enumerate() {
        let mut args = Vec::with_capacity(chunk.len() * 10);
        for (k, &i) in chunk.iter().enumerate() {
            let o = &batch[i];
            args.extend([
                Arg::Int(environment_id),
                Arg::Text(&o.snapshot.surface),
                Arg::Int(o.snapshot.observed_at),
                Arg::Text(&encoded_items[c * CHUNK + k]),
                Arg::Text(&o.snapshot.kind),
                Arg::Int(out.out_of_order[c * CHUNK + k] as i64),
                Arg::OptText(o.snapshot.idempotency_key.as_deref()),
                Arg::Int(now),
                Arg::Int(o.learn as i64),
                Arg::OptText(o.fingerprint.as_deref()),
            ]);
        }
        let rows = db
            .query(&records_insert_sql(chunk.len(), true), &args)
            .map_err(key_conflict)?;
        let mut got = rows
            .into_iter()
            .map(|r| Cols::of(r).int())
            .collect::<Result<Vec<_>, _>>()?;
        got.sort_unstable();
        ids.extend(got);
    }
    for chunk in out.pairs.chunks(CHUNK) {
        let mut args = Vec::with_capacity(chunk.len() * 5);
        for pair in chunk {
            args.extend([
                Arg::Int(environment_id),
                Arg::Text(&pair.item),
                Arg::Text(&pair.surface),
                Arg::Text(&pair.state),
                Arg::Int(now),
            ]);
        }
        db.query(&pairs_upsert_sql(chunk.len(), 1, true), &args)
            .map_err(db_err)?;
    }
    db.query(
        "UPDATE environments SET stats = ? WHERE id = ?",
        &[Arg::Text(&out.stats), Arg::Int(environment_id)],
    )
    .map_err(db_err)?;
    tx.commit().map_err(db_err)?;
    Ok(ingested(
        environment_id,
        batch,
        replays,
        &ids,
        &out.out_of_order,
        now,
    ))
}
