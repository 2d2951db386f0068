//! Storage: one concrete [`Store`] over SQLite or PostgreSQL.
//!
//! The methods live in one file per aggregate: [`settings`], [`worlds`] (worlds,
//! configurations, items, tasks), [`crowd`] (sessions, placements, import), [`robots`]
//! (environments, snapshots, persistence state), [`templates`] (versions, pins) and
//! [`jobs`] (the retrain queue). Each query is written once; [`with_pool!`] type-checks it
//! for each backend. What differs between the backends is in [`backend`].
//!
//! Every write runs in one transaction, so a request either stores everything it carries
//! or nothing. Timestamps are epoch milliseconds.

pub mod backend;
mod crowd;
mod events; // rosbridge + SSE change feeds
pub use events::TemplateVersionEvent;
pub use events::{CHANGES_CHANNEL, ChangeObserver, Changing, LocalChanges, StoredChange};
mod error;
mod ingest_group; // group commit of SQLite ingest transactions
mod ingest_group_pg; // group commit of PostgreSQL ingest transactions, per environment
mod ingest_sqlite; // the SQLite side of the ingest transaction
mod jobs;
mod query;
mod records;
mod robots;
mod settings;
mod sqlite_direct; // statements run on a SQLite connection in this thread
mod sweeps; // sweeps and bulk snapshot upload
mod templates;
mod tokens;
mod worlds;

pub use backend::{SqliteSync, StoreConfig};
pub use error::{StoreError, StoreErrorKind};
pub use records::*;
pub use tokens::{NewTokenRecord, TokenRecord};

use sqlx::{PgPool, SqlitePool};
use std::sync::Arc;

/// Runs `body` with `p` bound to the backend's pool (`&SqlitePool` or `&PgPool`). The body
/// is ordinary Rust, compiled once per backend; backend differences come from
/// [`backend::Backend`] methods on `p`.
macro_rules! with_pool {
    ($pool:expr, |$p:ident| $body:expr) => {
        match $pool {
            $crate::store::Pool::Sqlite($p) => $body,
            $crate::store::Pool::Postgres($p) => $body,
        }
    };
}
pub(crate) use with_pool;

/// The connection pool of one backend.
#[derive(Debug, Clone)]
pub enum Pool {
    Sqlite(SqlitePool),
    Postgres(PgPool),
}

/// Everything SPAT keeps.
#[derive(Debug, Clone)]
pub struct Store {
    pool: Pool,
    config: StoreConfig,
    /// Who hears of this process's writes (`events::ChangeObserver`).
    local: Arc<LocalChanges>,
    /// A SQLite file's own writer connection for the ingest transaction
    /// ([`sqlite_direct::Connection`]); `None` on PostgreSQL, in memory, read-only, or
    /// over a pool opened elsewhere, where ingest locks a pooled connection instead.
    writer: Option<Arc<ingest_group::Writer>>,
    /// PostgreSQL's ingest requests waiting behind another of the same environment.
    pg_groups: Arc<ingest_group_pg::Groups>,
    /// When this process last asked PostgreSQL to refresh the snapshot table's statistics
    /// (epoch ms; [`Store::refresh_snapshot_statistics`]).
    analyzed_at: Arc<std::sync::atomic::AtomicI64>,
}

/// Whether the store can serve reads and writes now.
#[derive(Debug, Clone, PartialEq)]
pub struct Readiness {
    pub ready: bool,
    /// Why not, in words fit for an operator's dashboard (no driver text).
    pub reason: Option<String>,
}

/// Current time in epoch milliseconds.
pub fn now_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_millis() as i64)
        .unwrap_or(0)
}

/// Opens the store a database URL names (`sqlite://…`, a file path, or `postgres://…`),
/// creating and migrating the schema, with [`StoreConfig::from_env`].
pub async fn connect(url: &str) -> anyhow::Result<Arc<Store>> {
    Ok(Arc::new(
        Store::connect(url, StoreConfig::from_env()).await?,
    ))
}

impl Store {
    /// Opens the store `url` names with `config`; see [`connect`].
    pub async fn connect(url: &str, config: StoreConfig) -> anyhow::Result<Store> {
        if url.starts_with("postgres://") || url.starts_with("postgresql://") {
            let pool = Pool::Postgres(backend::open_postgres(url, &config).await?);
            return Ok(Store::from_pool(pool, config));
        }
        let (pool, file) = backend::open_sqlite_file(url, &config).await?;
        // Without its own writer the ingest transaction locks a pooled connection instead,
        // which works the same, only slower; so a file the writer cannot open is no reason
        // not to start.
        let writer = file.and_then(|path| {
            match sqlite_direct::Connection::open(
                &path,
                config.statement_timeout,
                config.sqlite_synchronous.pragma(),
            ) {
                Ok(c) => Some(Arc::new(ingest_group::Writer::new(c))),
                Err(e) => {
                    tracing::warn!(error = %e, "SQLite writer connection not opened; ingest uses the pool");
                    None
                }
            }
        });
        let mut store = Store::from_pool(Pool::Sqlite(pool), config);
        store.writer = writer;
        Ok(store)
    }

    /// A store over a pool opened elsewhere; the schema must already be migrated.
    pub fn from_pool(pool: Pool, config: StoreConfig) -> Store {
        Store {
            pool,
            config,
            local: Arc::default(),
            writer: None,
            pg_groups: Arc::default(),
            analyzed_at: Arc::default(),
        }
    }

    /// The pool, for tools that need raw access (tests, diagnostics).
    pub fn pool(&self) -> &Pool {
        &self.pool
    }

    /// `sqlite` or `postgres`.
    pub fn backend(&self) -> &'static str {
        match self.pool {
            Pool::Sqlite(_) => "sqlite",
            Pool::Postgres(_) => "postgres",
        }
    }

    /// The database answers a read.
    #[tracing::instrument(skip_all)]
    pub async fn ping(&self) -> Result<(), StoreError> {
        with_pool!(&self.pool, |p| {
            sqlx::query("SELECT 1").execute(p).await?;
            Ok(())
        })
    }

    /// Whether the database is reachable *and writable*: upserts a heartbeat row of
    /// `settings` in a write transaction. Bounded by the acquire and statement timeouts,
    /// so a dead database answers not-ready in about the acquire timeout, and a read-only
    /// database (a read-only SQLite file, a PostgreSQL standby) answers not-ready too.
    #[tracing::instrument(skip_all)]
    pub async fn readiness(&self) -> Readiness {
        let bound = self.config.acquire_timeout + self.config.statement_timeout;
        match tokio::time::timeout(bound, self.heartbeat()).await {
            Ok(Ok(())) => Readiness {
                ready: true,
                reason: None,
            },
            Ok(Err(e)) => {
                tracing::warn!(error = %e, "store not ready");
                Readiness {
                    ready: false,
                    reason: Some(e.client_message().into_owned()),
                }
            }
            Err(_) => Readiness {
                ready: false,
                reason: Some("the database did not answer in time".into()),
            },
        }
    }

    /// After a large history upload: refreshes PostgreSQL's planner statistics of the
    /// snapshot table (`ANALYZE`) in the background, at most once in 10 s per process.
    /// Until autovacuum gets to it, the planner takes a freshly loaded table for a small one
    /// and seeks the neighbouring times of a snapshot (and a late surface's history) through
    /// the wrong index, reading the whole history (docs/design.md, "A snapshot"). SQLite
    /// picks the same indexes without statistics, so there this does nothing.
    pub fn refresh_snapshot_statistics(&self) {
        use std::sync::atomic::Ordering;
        let Pool::Postgres(p) = &self.pool else {
            return;
        };
        let now = now_ms();
        let last = self.analyzed_at.load(Ordering::Relaxed);
        if now - last < 10_000
            || self
                .analyzed_at
                .compare_exchange(last, now, Ordering::Relaxed, Ordering::Relaxed)
                .is_err()
        {
            return;
        }
        let p = p.clone();
        tokio::spawn(async move {
            if let Err(e) = sqlx::query("ANALYZE snapshots").execute(&p).await {
                tracing::warn!(error = %e, "refreshing the snapshot statistics failed");
            }
        });
    }

    /// Rows stored, for dashboards and metrics.
    #[tracing::instrument(skip_all)]
    pub async fn counts(&self) -> Result<Counts, StoreError> {
        const SQL: &str = "SELECT (SELECT COUNT(*) FROM worlds) AS worlds, \
             (SELECT COUNT(*) FROM tasks) AS tasks, \
             (SELECT COUNT(*) FROM crowd_sessions) AS sessions, \
             (SELECT COUNT(*) FROM placements) AS placements, \
             (SELECT COUNT(*) FROM environments) AS environments, \
             (SELECT COUNT(*) FROM snapshots) AS snapshots";
        with_pool!(&self.pool, |p| Ok(sqlx::query_as(SQL).fetch_one(p).await?))
    }
}
