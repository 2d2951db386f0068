//! Change feeds read from the database itself, so every node of a cluster sees the same
//! changes whichever node made them (docs/design.md: a change stream is a transport over
//! the store, not an in-process channel).

use super::{Store, StoreError, with_pool};

/// A template version as a change: which task, which version, when.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct TemplateVersionEvent {
    /// The row id: increases with every stored version, across tasks.
    pub id: i64,
    pub task_id: i64,
    pub version: i64,
    pub etag: String,
    pub placements: i64,
    pub trained_at: i64,
}

impl Store {
    /// The newest template-version row id (0 when none): where a feed starts.
    #[tracing::instrument(skip_all)]
    pub async fn template_versions_cursor(&self) -> Result<i64, StoreError> {
        const SQL: &str = "SELECT COALESCE(MAX(id), 0) FROM template_versions";
        with_pool!(&self.pool, |p| {
            let v: i64 = sqlx::query_scalar(SQL).fetch_one(p).await?;
            Ok(v)
        })
    }

    /// Template versions stored after row `after_id`, oldest first, at most `limit`.
    #[tracing::instrument(skip_all)]
    pub async fn template_versions_after(
        &self,
        after_id: i64,
        limit: i64,
    ) -> Result<Vec<TemplateVersionEvent>, StoreError> {
        const SQL: &str = "SELECT id, task_id, version, etag, placements, trained_at \
             FROM template_versions WHERE id > $1 ORDER BY id LIMIT $2";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL)
                .bind(after_id)
                .bind(limit)
                .fetch_all(p)
                .await?)
        })
    }
}

#[derive(sqlx::FromRow)]
struct SnapshotEventRow {
    id: i64,
    environment_id: i64,
    surface: String,
    observed_at: i64,
    items: String,
    kind: String,
    out_of_order: i64,
    created_at: i64,
}

impl Store {
    /// A task's template versions stored after row `after_id`, oldest first.
    #[tracing::instrument(skip_all)]
    pub async fn task_versions_after(
        &self,
        task_id: i64,
        after_id: i64,
        limit: i64,
    ) -> Result<Vec<TemplateVersionEvent>, StoreError> {
        const SQL: &str = "SELECT id, task_id, version, etag, placements, trained_at \
             FROM template_versions WHERE task_id = $1 AND id > $2 ORDER BY id LIMIT $3";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL)
                .bind(task_id)
                .bind(after_id)
                .bind(limit)
                .fetch_all(p)
                .await?)
        })
    }

    /// An environment's snapshots stored after row `after_id`, in storage order.
    #[tracing::instrument(skip_all)]
    pub async fn snapshots_after(
        &self,
        environment_id: i64,
        after_id: i64,
        limit: i64,
    ) -> Result<Vec<super::SnapshotRecord>, StoreError> {
        const SQL: &str = "SELECT id, environment_id, surface, observed_at, items, kind, \
             out_of_order, created_at FROM snapshots \
             WHERE environment_id = $1 AND id > $2 ORDER BY id LIMIT $3";
        let rows: Vec<SnapshotEventRow> = with_pool!(&self.pool, |p| {
            sqlx::query_as(SQL)
                .bind(environment_id)
                .bind(after_id)
                .bind(limit)
                .fetch_all(p)
                .await?
        });
        rows.into_iter()
            .map(|r| {
                Ok(super::SnapshotRecord {
                    id: r.id,
                    environment_id: r.environment_id,
                    surface: r.surface,
                    observed_at: r.observed_at,
                    items: serde_json::from_str(&r.items)?,
                    kind: r.kind,
                    out_of_order: r.out_of_order != 0,
                    created_at: r.created_at,
                })
            })
            .collect()
    }

    /// The newest snapshot row id of an environment (0 when none).
    #[tracing::instrument(skip_all)]
    pub async fn snapshots_cursor(&self, environment_id: i64) -> Result<i64, StoreError> {
        const SQL: &str = "SELECT COALESCE(MAX(id), 0) FROM snapshots WHERE environment_id = $1";
        with_pool!(&self.pool, |p| {
            let v: i64 = sqlx::query_scalar(SQL)
                .bind(environment_id)
                .fetch_one(p)
                .await?;
            Ok(v)
        })
    }
}

impl Store {
    /// Jobs in the queue by kind and state (`pending`, `running`, `succeeded`, `failed`),
    /// for the metrics.
    #[tracing::instrument(skip_all)]
    pub async fn job_counts_by_state(&self) -> Result<Vec<(String, String, i64)>, StoreError> {
        const SQL: &str = "SELECT kind, state, COUNT(*) FROM jobs GROUP BY kind, state";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL).fetch_all(p).await?)
        })
    }

    /// The newest template version of every task (0 for a task never trained).
    #[tracing::instrument(skip_all)]
    pub async fn template_version_heads(&self) -> Result<Vec<(i64, i64)>, StoreError> {
        const SQL: &str = "SELECT t.id, COALESCE(MAX(v.version), 0) FROM tasks t \
             LEFT JOIN template_versions v ON v.task_id = t.id GROUP BY t.id ORDER BY t.id";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL).fetch_all(p).await?)
        })
    }
}

/// The PostgreSQL channel on which the database announces changes (triggers of the
/// migrations `change_notify` and `cache_notify`): payloads `template:<task id>`,
/// `snapshots:<environment id>`, `task:<task id>` (pins, settings, deletion),
/// `environment:<environment id>` (its item and surface lists) and `tokens:<token id>`.
pub const CHANGES_CHANNEL: &str = "spat_changes";

/// A change announced on [`CHANGES_CHANNEL`], or noted by this process's own writes
/// ([`Store::changed`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StoredChange {
    /// A template version of the task was stored.
    Template(i64),
    /// Snapshots of the environment were stored (and its persistence models updated).
    Snapshots(i64),
    /// The task's pins or settings (the `public` flag) changed, or the task was deleted.
    Task(i64),
    /// The environment's item or surface lists changed.
    Environment(i64),
    /// A scoped token was minted, revoked or removed.
    Tokens,
    /// Anything may have changed (a cascade over many rows, such as deleting a world).
    Everything,
}

impl StoredChange {
    /// The change a notification payload names (`None` for anything else).
    pub fn parse(payload: &str) -> Option<StoredChange> {
        let (kind, id) = payload.split_once(':')?;
        let id: i64 = id.parse().ok()?;
        match kind {
            "template" => Some(StoredChange::Template(id)),
            "snapshots" => Some(StoredChange::Snapshots(id)),
            "task" => Some(StoredChange::Task(id)),
            "environment" => Some(StoredChange::Environment(id)),
            "tokens" => Some(StoredChange::Tokens),
            _ => None,
        }
    }
}

/// Whoever keeps state derived from the store in memory (the read caches of
/// `crate::app::cache`) and must hear of this process's writes the moment they commit.
pub trait ChangeObserver: Send + Sync {
    /// A write of `change` is about to commit: what it changes must not be kept from reads
    /// until the matching [`ChangeObserver::changed`].
    fn changing(&self, change: StoredChange);
    /// The write announced by `changing` committed (or gave up).
    fn changed(&self, change: StoredChange);
}

/// The observers of one store's writes (weak: an observer that is gone is dropped).
#[derive(Default)]
pub struct LocalChanges {
    observers: std::sync::RwLock<Vec<std::sync::Weak<dyn ChangeObserver>>>,
}

impl std::fmt::Debug for LocalChanges {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("LocalChanges")
    }
}

impl Store {
    /// Registers `o` to hear of every write this process commits through this store.
    pub fn observe(&self, o: std::sync::Weak<dyn ChangeObserver>) {
        let mut v = self
            .local
            .observers
            .write()
            .unwrap_or_else(|p| p.into_inner());
        v.retain(|w| w.strong_count() > 0);
        v.push(o);
    }

    /// Tells the observers that a write committed `change` (called after the commit, so
    /// an observer that reads again sees the new rows).
    pub fn changed(&self, change: StoredChange) {
        let _announced = self.changing(change);
    }

    /// Tells the observers that a write of `change` is about to commit; they hear that it
    /// committed when the returned guard drops. Taken before the commit, so that a reader
    /// who sees a row of the transaction (a job's state, a snapshot on the change feed)
    /// before the guard drops cannot be served, or keep, what the write replaced.
    pub fn changing(&self, change: StoredChange) -> Changing {
        self.local.each(|o| o.changing(change));
        Changing {
            local: self.local.clone(),
            change,
        }
    }
}

impl LocalChanges {
    fn each(&self, f: impl Fn(&dyn ChangeObserver)) {
        let v = self.observers.read().unwrap_or_else(|p| p.into_inner());
        for o in v.iter().filter_map(std::sync::Weak::upgrade) {
            f(&*o);
        }
    }
}

/// A write announced by [`Store::changing`]; dropping it tells the observers the write is
/// over. Owns what it needs, so it can go with a transaction to another thread and drop
/// there right after the commit.
#[must_use = "the observers hear that the write is over when this drops"]
pub struct Changing {
    local: std::sync::Arc<LocalChanges>,
    change: StoredChange,
}

impl Drop for Changing {
    fn drop(&mut self) {
        let change = self.change;
        self.local.each(|o| o.changed(change));
    }
}

impl Store {
    /// A connection listening on [`CHANGES_CHANNEL`] (PostgreSQL `LISTEN`); `None` on
    /// SQLite, whose feeds poll the tables instead. The listener holds one connection of
    /// the pool and reconnects by itself when the connection drops.
    pub async fn change_listener(&self) -> Result<Option<sqlx::postgres::PgListener>, StoreError> {
        match &self.pool {
            super::Pool::Sqlite(_) => Ok(None),
            super::Pool::Postgres(p) => {
                let mut l = sqlx::postgres::PgListener::connect_with(p).await?;
                l.listen(CHANGES_CHANNEL).await?;
                Ok(Some(l))
            }
        }
    }
}
