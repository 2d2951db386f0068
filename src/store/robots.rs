//! Robot environments, their observation snapshots, and the persistence-model state the
//! snapshots update (thesis Ch. 7).

use super::backend::Backend;
use super::error::{conflict_on_unique, not_found};
use super::query::decode_all;
use super::sweeps::{
    KEYED_COLUMNS, KeyedSnapshot, LockedEnvironment, OBSERVATION_KIND, ROBOT_MOVE_KIND, forget_keys,
};
use super::{
    EnvironmentRecord, NewSnapshot, Page, PersistenceInput, PersistenceState, PersistenceUpdate,
    RecordIngest, SnapshotRecord, Store, StoreError, StoredPair, now_ms, with_pool,
};

/// The newest time of any record on a surface (`$1` environment, `$2` surface). Snapshots
/// are found by surface only through the index that leads with their kind, so the newest
/// of each kind is looked up on its own (two index seeks) and the later one taken.
static NEWEST_ON_SURFACE_SQL: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| {
    format!(
        "SELECT MAX(t) FROM (\
         SELECT MAX(observed_at) AS t FROM snapshots \
         WHERE environment_id = $1 AND kind = '{OBSERVATION_KIND}' AND surface = $2 \
         UNION ALL SELECT MAX(observed_at) FROM snapshots \
         WHERE environment_id = $1 AND kind = '{ROBOT_MOVE_KIND}' AND surface = $2) AS newest"
    )
});

/// Writes one pair's persistence state (new or changed), as the Alg. 5 update produced it.
pub(super) const UPSERT_PAIR_SQL: &str = "INSERT INTO persistence_pairs \
     (environment_id, item, surface, state, updated_at) \
     VALUES ($1, $2, $3, $4, $5) ON CONFLICT (environment_id, item, surface) \
     DO UPDATE SET state = excluded.state, updated_at = excluded.updated_at";

const ENVIRONMENT_COLUMNS: &str = "id, name, surfaces, items, robot_token_hash, seed, created_at, \
     retired_surfaces, retired_items";
const SNAPSHOT_COLUMNS: &str =
    "id, environment_id, surface, observed_at, items, kind, out_of_order, created_at";
const PAIR_COLUMNS: &str = "item, surface, state";
const SELECT_STATS: &str = "SELECT stats FROM environments WHERE id = $1";

#[derive(sqlx::FromRow)]
struct EnvironmentRow {
    id: i64,
    name: String,
    surfaces: String,
    items: String,
    robot_token_hash: String,
    seed: i64,
    created_at: i64,
    retired_surfaces: String,
    retired_items: String,
}

impl TryFrom<EnvironmentRow> for EnvironmentRecord {
    type Error = StoreError;
    fn try_from(r: EnvironmentRow) -> Result<Self, StoreError> {
        Ok(EnvironmentRecord {
            id: r.id,
            name: r.name,
            surfaces: serde_json::from_str(&r.surfaces)?,
            items: serde_json::from_str(&r.items)?,
            robot_token_hash: r.robot_token_hash,
            seed: r.seed,
            created_at: r.created_at,
            retired_surfaces: serde_json::from_str(&r.retired_surfaces)?,
            retired_items: serde_json::from_str(&r.retired_items)?,
        })
    }
}

#[derive(sqlx::FromRow)]
struct SnapshotRow {
    id: i64,
    environment_id: i64,
    surface: String,
    observed_at: i64,
    items: String,
    kind: String,
    out_of_order: i64,
    created_at: i64,
}

impl TryFrom<SnapshotRow> for SnapshotRecord {
    type Error = StoreError;
    fn try_from(r: SnapshotRow) -> Result<Self, StoreError> {
        Ok(SnapshotRecord {
            id: r.id,
            environment_id: r.environment_id,
            surface: r.surface,
            observed_at: r.observed_at,
            items: serde_json::from_str(&r.items)?,
            kind: r.kind,
            out_of_order: r.out_of_order != 0,
            created_at: r.created_at,
        })
    }
}

impl Store {
    /// Stores a robot environment with its initial statistics (JSON).
    #[tracing::instrument(skip_all)]
    pub async fn create_environment(
        &self,
        name: &str,
        surfaces: &[String],
        items: &[String],
        robot_token_hash: &str,
        seed: i64,
        stats: &str,
    ) -> Result<EnvironmentRecord, StoreError> {
        let now = now_ms();
        let id: i64 = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let id = sqlx::query_scalar(
                "INSERT INTO environments \
                 (name, surfaces, items, robot_token_hash, seed, stats, created_at) \
                 VALUES ($1, $2, $3, $4, $5, $6, $7) RETURNING id",
            )
            .bind(name)
            .bind(serde_json::to_string(surfaces)?)
            .bind(serde_json::to_string(items)?)
            .bind(robot_token_hash)
            .bind(seed)
            .bind(stats)
            .bind(now)
            .fetch_one(&mut *tx)
            .await
            .map_err(|e| {
                conflict_on_unique(e, || format!("an environment named {name:?} exists"))
            })?;
            tx.commit().await?;
            id
        });
        Ok(EnvironmentRecord {
            id,
            name: name.to_string(),
            surfaces: surfaces.to_vec(),
            items: items.to_vec(),
            robot_token_hash: robot_token_hash.to_string(),
            seed,
            created_at: now,
            retired_surfaces: Vec::new(),
            retired_items: Vec::new(),
        })
    }

    /// Replaces the active and retired item and surface lists of `old` (a living
    /// environment), if nobody changed them since `old` was read: otherwise a conflict.
    #[tracing::instrument(skip_all)]
    pub async fn update_environment_lists(
        &self,
        old: &EnvironmentRecord,
        new: &EnvironmentRecord,
    ) -> Result<(), StoreError> {
        let json = |v: &Vec<String>| serde_json::to_string(v);
        let (os, oi, ors, ori) = (
            json(&old.surfaces)?,
            json(&old.items)?,
            json(&old.retired_surfaces)?,
            json(&old.retired_items)?,
        );
        let (ns, ni, nrs, nri) = (
            json(&new.surfaces)?,
            json(&new.items)?,
            json(&new.retired_surfaces)?,
            json(&new.retired_items)?,
        );
        let n = with_pool!(&self.pool, |p| {
            sqlx::query(
                "UPDATE environments SET surfaces = $2, items = $3, retired_surfaces = $4, \
                 retired_items = $5 WHERE id = $1 AND surfaces = $6 AND items = $7 \
                 AND retired_surfaces = $8 AND retired_items = $9",
            )
            .bind(old.id)
            .bind(&ns)
            .bind(&ni)
            .bind(&nrs)
            .bind(&nri)
            .bind(&os)
            .bind(&oi)
            .bind(&ors)
            .bind(&ori)
            .execute(p)
            .await?
            .rows_affected()
        });
        self.changed(super::StoredChange::Environment(old.id));
        if n == 0 {
            self.get_environment(old.id).await?;
            return Err(StoreError::Conflict(
                "the environment was changed by another request; read it again".into(),
            ));
        }
        Ok(())
    }

    #[tracing::instrument(skip_all)]
    pub async fn get_environment(&self, id: i64) -> Result<EnvironmentRecord, StoreError> {
        let sql = format!("SELECT {ENVIRONMENT_COLUMNS} FROM environments WHERE id = $1");
        self.fetch_record::<EnvironmentRow, _>(sql, id, "environment")
            .await
    }

    /// A page of environments in id order, and how many there are.
    #[tracing::instrument(skip_all)]
    pub async fn list_environments(
        &self,
        page: Page,
    ) -> Result<(Vec<EnvironmentRecord>, i64), StoreError> {
        let sql = format!(
            "SELECT {ENVIRONMENT_COLUMNS} FROM environments ORDER BY id LIMIT $1 OFFSET $2"
        );
        let (rows, total): (Vec<EnvironmentRow>, i64) = self
            .fetch_page(sql, "SELECT COUNT(*) FROM environments", page)
            .await?;
        Ok((decode_all(rows)?, total))
    }

    /// Stores a snapshot and, in the same transaction, the persistence-model update that
    /// `update` computes from the state of the pairs on `touched_surfaces` (thesis §7.3).
    /// The environment row is locked first, so snapshots of one environment apply one at
    /// a time. A repeated idempotency key stored within `key_ttl_ms` with the same
    /// `fingerprint` returns the stored snapshot and `false`, without running `update`;
    /// with another fingerprint nothing is written and the answer is `None` (the key was
    /// used for another request). A key older than the TTL is cleared on its old row and
    /// the snapshot stored as new.
    #[tracing::instrument(skip_all)]
    pub async fn ingest_snapshot(
        &self,
        environment_id: i64,
        snapshot: &NewSnapshot,
        fingerprint: Option<&str>,
        key_ttl_ms: i64,
        touched_surfaces: &[String],
        update: PersistenceUpdate,
    ) -> Result<Option<(SnapshotRecord, bool)>, StoreError> {
        let r = self
            .ingest_record(
                environment_id,
                None,
                snapshot,
                fingerprint,
                key_ttl_ms,
                touched_surfaces,
                update,
            )
            .await?;
        Ok(match r {
            RecordIngest::Stored(rec, created) => Some((rec, created)),
            RecordIngest::KeyReused | RecordIngest::ListsChanged => None,
        })
    }

    /// [`Store::ingest_snapshot`] for a record checked against `env`: if the active item
    /// or surface lists of the locked environment row are no longer `env`'s (a change of
    /// the environment committed after the check), nothing is written and the answer is
    /// [`RecordIngest::ListsChanged`].
    #[tracing::instrument(skip_all)]
    pub async fn ingest_checked_snapshot(
        &self,
        env: &EnvironmentRecord,
        snapshot: &NewSnapshot,
        fingerprint: Option<&str>,
        key_ttl_ms: i64,
        touched_surfaces: &[String],
        update: PersistenceUpdate,
    ) -> Result<RecordIngest, StoreError> {
        self.ingest_record(
            env.id,
            Some(env),
            snapshot,
            fingerprint,
            key_ttl_ms,
            touched_surfaces,
            update,
        )
        .await
    }

    #[allow(clippy::too_many_arguments)]
    async fn ingest_record(
        &self,
        environment_id: i64,
        expected: Option<&EnvironmentRecord>,
        snapshot: &NewSnapshot,
        fingerprint: Option<&str>,
        key_ttl_ms: i64,
        touched_surfaces: &[String],
        update: PersistenceUpdate,
    ) -> Result<RecordIngest, StoreError> {
        let s = snapshot;
        let now = now_ms();
        let by_key = format!(
            "SELECT {KEYED_COLUMNS} FROM snapshots \
             WHERE environment_id = $1 AND idempotency_key = $2"
        );
        let pairs_of_surface = format!(
            "SELECT {PAIR_COLUMNS} FROM persistence_pairs \
             WHERE environment_id = $1 AND surface = $2 ORDER BY item"
        );
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let locked: Option<LockedEnvironment> = sqlx::query_as(p.lock_environment_sql())
                .bind(environment_id)
                .fetch_optional(&mut *tx)
                .await?;
            let locked = locked.ok_or_else(|| not_found("environment", environment_id))?;
            if let Some(env) = expected
                && !locked.lists_are(env)?
            {
                tx.rollback().await?;
                return Ok(RecordIngest::ListsChanged);
            }
            let stats = locked.stats;
            if let Some(key) = &s.idempotency_key {
                let prior: Option<KeyedSnapshot> = sqlx::query_as(sqlx::AssertSqlSafe(by_key))
                    .bind(environment_id)
                    .bind(key)
                    .fetch_optional(&mut *tx)
                    .await?;
                if let Some(row) = prior {
                    if now.saturating_sub(row.created_at) >= key_ttl_ms {
                        forget_keys(&mut tx, &[row.id]).await?;
                    } else if row.fingerprint.as_deref() != fingerprint {
                        tx.rollback().await?;
                        return Ok(RecordIngest::KeyReused);
                    } else {
                        tx.commit().await?;
                        return Ok(RecordIngest::Stored(row.record(environment_id)?, false));
                    }
                }
            }
            let newest: Option<i64> = sqlx::query_scalar(NEWEST_ON_SURFACE_SQL.as_str())
                .bind(environment_id)
                .bind(&s.surface)
                .fetch_one(&mut *tx)
                .await?;
            let out_of_order = newest.is_some_and(|n| s.observed_at < n);
            let mut pairs = Vec::new();
            for surface in touched_surfaces {
                let rows: Vec<StoredPair> =
                    sqlx::query_as(sqlx::AssertSqlSafe(pairs_of_surface.clone()))
                        .bind(environment_id)
                        .bind(surface)
                        .fetch_all(&mut *tx)
                        .await?;
                pairs.extend(rows);
            }
            let input = PersistenceInput {
                stats,
                pairs,
                out_of_order,
            };
            let out = update(input).map_err(StoreError::Invalid)?;
            for pair in &out.pairs {
                sqlx::query(UPSERT_PAIR_SQL)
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
                .bind(&out.stats)
                .execute(&mut *tx)
                .await?;
            let id: i64 = sqlx::query_scalar(
                "INSERT INTO snapshots (environment_id, surface, observed_at, items, kind, \
                 out_of_order, idempotency_key, created_at, fingerprint) \
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9) RETURNING id",
            )
            .bind(environment_id)
            .bind(&s.surface)
            .bind(s.observed_at)
            .bind(serde_json::to_string(&s.items)?)
            .bind(&s.kind)
            .bind(out.out_of_order as i64)
            .bind(&s.idempotency_key)
            .bind(now)
            .bind(fingerprint)
            .fetch_one(&mut *tx)
            .await
            .map_err(|e| conflict_on_unique(e, || "idempotency key already used".into()))?;
            let announced = self.changing(super::StoredChange::Snapshots(environment_id));
            tx.commit().await?;
            drop(announced);
            let record = SnapshotRecord {
                id,
                environment_id,
                surface: s.surface.clone(),
                observed_at: s.observed_at,
                items: s.items.clone(),
                kind: s.kind.clone(),
                out_of_order: out.out_of_order,
                created_at: now,
            };
            Ok(RecordIngest::Stored(record, true))
        })
    }

    /// Snapshots in time order (`observed_at`, then id), optionally of one surface; and how
    /// many match.
    #[tracing::instrument(skip_all)]
    pub async fn list_snapshots(
        &self,
        environment_id: i64,
        surface: Option<&str>,
        page: Page,
    ) -> Result<(Vec<SnapshotRecord>, i64), StoreError> {
        // `$2 IS NULL` keeps one statement for both filters.
        let filter = "environment_id = $1 AND ($2 IS NULL OR surface = $2)";
        let sql = format!(
            "SELECT {SNAPSHOT_COLUMNS} FROM snapshots WHERE {filter} \
             ORDER BY observed_at, id LIMIT $3 OFFSET $4"
        );
        let count = format!("SELECT COUNT(*) FROM snapshots WHERE {filter}");
        let (rows, total): (Vec<SnapshotRow>, i64) = with_pool!(&self.pool, |p| {
            let rows = sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(environment_id)
                .bind(surface)
                .bind(page.limit)
                .bind(page.offset)
                .fetch_all(p)
                .await?;
            let total = sqlx::query_scalar(sqlx::AssertSqlSafe(count))
                .bind(environment_id)
                .bind(surface)
                .fetch_one(p)
                .await?;
            (rows, total)
        });
        Ok((decode_all(rows)?, total))
    }

    /// The stats and every pair state of an environment.
    #[tracing::instrument(skip_all)]
    pub async fn persistence_state(
        &self,
        environment_id: i64,
    ) -> Result<PersistenceState, StoreError> {
        self.load_persistence(environment_id, None).await
    }

    /// [`Store::persistence_state`] restricted to the pairs of one item (a search query).
    #[tracing::instrument(skip_all)]
    pub async fn item_persistence_state(
        &self,
        environment_id: i64,
        item: &str,
    ) -> Result<PersistenceState, StoreError> {
        self.load_persistence(environment_id, Some(item)).await
    }

    async fn load_persistence(
        &self,
        environment_id: i64,
        item: Option<&str>,
    ) -> Result<PersistenceState, StoreError> {
        let sql = format!(
            "SELECT {PAIR_COLUMNS} FROM persistence_pairs \
             WHERE environment_id = $1 AND ($2 IS NULL OR item = $2) ORDER BY item, surface"
        );
        let (stats, pairs): (Option<String>, Vec<StoredPair>) = with_pool!(&self.pool, |p| {
            let stats = sqlx::query_scalar(SELECT_STATS)
                .bind(environment_id)
                .fetch_optional(p)
                .await?;
            let pairs = sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(environment_id)
                .bind(item)
                .fetch_all(p)
                .await?;
            (stats, pairs)
        });
        let stats = stats.ok_or_else(|| not_found("environment", environment_id))?;
        Ok(PersistenceState { stats, pairs })
    }
}
