//! Everything that differs between SQLite and PostgreSQL, in one place.
//!
//! The store's SQL is written once (`$n` placeholders, `RETURNING`, `ON CONFLICT` work on
//! both). What differs:
//! - opening the pool (connect options, timeouts, migrations);
//! - how a write transaction starts: `BEGIN IMMEDIATE` on SQLite takes the database's one
//!   write lock up front, so concurrent writers queue on the busy timeout instead of
//!   failing on a lock upgrade; PostgreSQL uses `BEGIN` plus row locks (`FOR UPDATE`);
//! - the job claim: PostgreSQL skips rows other workers hold (`FOR UPDATE SKIP LOCKED`),
//!   SQLite needs no clause because its write transaction is exclusive.

use sqlx::postgres::{PgConnectOptions, PgPoolOptions};
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{PgPool, Postgres, Sqlite, SqlitePool, Transaction};
use std::str::FromStr;
use std::time::Duration;

/// How the store talks to its database. Operators set it through the environment (see
/// [`StoreConfig::from_env`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StoreConfig {
    /// Longest wait for a pooled connection before a call fails as unavailable. Short, so
    /// a database outage answers 503 quickly instead of holding every request.
    pub acquire_timeout: Duration,
    /// Longest a statement may run (PostgreSQL `statement_timeout`) or wait for SQLite's
    /// write lock (`busy_timeout`).
    pub statement_timeout: Duration,
    /// Pool size; `None` picks 8 (SQLite file), 1 (SQLite in memory) or 16 (PostgreSQL).
    pub max_connections: Option<u32>,
    /// When a SQLite commit reaches the disk.
    pub sqlite_synchronous: SqliteSync,
}

/// SQLite's `synchronous` setting in WAL mode, the one durability choice of the SQLite
/// store. Either way an acknowledged write survives the process being killed (`kill -9`):
/// a committed transaction is in the WAL file, in the operating system's hands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum SqliteSync {
    /// `FULL` (the default): every commit waits for the WAL's fsync, so it also survives
    /// a power loss or an operating-system crash.
    #[default]
    Full,
    /// `NORMAL`: the WAL is fsynced at checkpoints only, so the last commits before a
    /// power loss or an operating-system crash may be rolled back (never corrupted); a
    /// commit costs one fsync less.
    Normal,
}

impl SqliteSync {
    /// The `PRAGMA synchronous` value.
    pub fn pragma(self) -> &'static str {
        match self {
            SqliteSync::Full => "FULL",
            SqliteSync::Normal => "NORMAL",
        }
    }
}

impl Default for StoreConfig {
    fn default() -> Self {
        StoreConfig {
            acquire_timeout: Duration::from_millis(1500),
            statement_timeout: Duration::from_secs(5),
            max_connections: None,
            sqlite_synchronous: SqliteSync::Full,
        }
    }
}

impl StoreConfig {
    /// The defaults, overridden by `SPAT_DB_ACQUIRE_TIMEOUT_MS`,
    /// `SPAT_DB_STATEMENT_TIMEOUT_MS` and `SPAT_DB_MAX_CONNECTIONS` where set to a number
    /// and by `SPAT_SQLITE_SYNCHRONOUS` (`full` or `normal`).
    pub fn from_env() -> StoreConfig {
        let num = |key: &str| std::env::var(key).ok().and_then(|v| v.parse::<u64>().ok());
        let mut c = StoreConfig::default();
        if let Some(ms) = num("SPAT_DB_ACQUIRE_TIMEOUT_MS") {
            c.acquire_timeout = Duration::from_millis(ms);
        }
        if let Some(ms) = num("SPAT_DB_STATEMENT_TIMEOUT_MS") {
            c.statement_timeout = Duration::from_millis(ms);
        }
        if let Some(n) = num("SPAT_DB_MAX_CONNECTIONS") {
            c.max_connections = u32::try_from(n).ok().filter(|&n| n > 0);
        }
        if let Ok(v) = std::env::var("SPAT_SQLITE_SYNCHRONOUS") {
            use clap::ValueEnum;
            if let Ok(sync) = SqliteSync::from_str(&v, true) {
                c.sqlite_synchronous = sync;
            }
        }
        c
    }
}

/// Opens (creating if missing) and migrates the SQLite database at `url` (`sqlite://path`,
/// `sqlite::memory:` or a plain path; `?mode=ro` opens it read-only and skips migrations).
/// WAL mode with `synchronous` as configured ([`SqliteSync`]; `FULL` by default: an
/// acknowledged write survives a crash of the process or of the machine).
pub async fn open_sqlite(url: &str, config: &StoreConfig) -> anyhow::Result<SqlitePool> {
    Ok(open_sqlite_file(url, config).await?.0)
}

/// [`open_sqlite`], and the path of the database file when it is one opened for writing
/// (not in memory, not read-only).
pub async fn open_sqlite_file(
    url: &str,
    config: &StoreConfig,
) -> anyhow::Result<(SqlitePool, Option<std::path::PathBuf>)> {
    let url = if url.starts_with("sqlite:") {
        url.to_string()
    } else {
        format!("sqlite://{url}")
    };
    let memory = url.contains(":memory:") || url.contains("mode=memory");
    let read_only = url.contains("mode=ro");
    let mut opts = SqliteConnectOptions::from_str(&url)?
        .synchronous(match config.sqlite_synchronous {
            SqliteSync::Full => SqliteSynchronous::Full,
            SqliteSync::Normal => SqliteSynchronous::Normal,
        })
        .busy_timeout(config.statement_timeout)
        .foreign_keys(true);
    if !read_only {
        opts = opts.create_if_missing(true).journal_mode(if memory {
            SqliteJournalMode::Memory
        } else {
            SqliteJournalMode::Wal
        });
    }
    let pool = SqlitePoolOptions::new()
        // An in-memory database lives in one connection.
        .max_connections(config.max_connections.unwrap_or(if memory { 1 } else { 8 }))
        // A connection to a local file does not go stale; the default ping before every
        // acquire is one more trip to the connection's thread per request.
        .test_before_acquire(false)
        .acquire_timeout(config.acquire_timeout)
        .connect_with(opts)
        .await?;
    if !read_only {
        sqlx::migrate!("./migrations/sqlite").run(&pool).await?;
    }
    let file = (!memory && !read_only).then(|| pool.connect_options().get_filename().to_owned());
    Ok((pool, file))
}

/// Connects to the PostgreSQL database at `url` and migrates it. Every connection carries
/// the configured `statement_timeout`.
pub async fn open_postgres(url: &str, config: &StoreConfig) -> anyhow::Result<PgPool> {
    let timeout_ms = config.statement_timeout.as_millis().to_string();
    let opts = PgConnectOptions::from_str(url)?.options([("statement_timeout", timeout_ms)]);
    let pool = PgPoolOptions::new()
        .max_connections(config.max_connections.unwrap_or(16))
        .acquire_timeout(config.acquire_timeout)
        .connect_with(opts)
        .await?;
    sqlx::migrate!("./migrations/postgres").run(&pool).await?;
    Ok(pool)
}

/// Due jobs whose task has no other live running job, oldest first; `$1` is now. The
/// backend appends its locking clause.
macro_rules! claim_candidate_sql {
    ($suffix:literal) => {
        concat!(
            "SELECT j.id, j.task_id FROM jobs j \
             WHERE ((j.state = 'pending' AND j.run_at <= $1) \
             OR (j.state = 'running' AND j.locked_until < $1)) \
             AND NOT EXISTS (SELECT 1 FROM jobs r WHERE r.task_id = j.task_id AND r.id <> j.id \
             AND r.state = 'running' AND r.locked_until >= $1) \
             ORDER BY j.run_at, j.id LIMIT 1",
            $suffix
        )
    };
}

/// The backend-specific parts of the store's SQL, implemented by each pool type.
pub(crate) trait Backend {
    type Db: sqlx::Database;

    /// Reads an environment's stats and its active surface and item lists (JSON), locking
    /// its row where the backend has row locks: snapshots of one environment apply one at
    /// a time, across nodes, and each sees the lists as the last committed change of the
    /// environment left them.
    const LOCK_ENVIRONMENT: &'static str;
    /// Serialises claimers of one task.
    const LOCK_TASK: &'static str;
    /// The due job to claim, inside the write transaction.
    const CLAIM_CANDIDATE: &'static str;

    fn lock_environment_sql(&self) -> &'static str {
        Self::LOCK_ENVIRONMENT
    }

    fn lock_task_sql(&self) -> &'static str {
        Self::LOCK_TASK
    }

    fn claim_candidate_sql(&self) -> &'static str {
        Self::CLAIM_CANDIDATE
    }

    /// Opens a write transaction.
    fn begin_write(
        &self,
    ) -> impl Future<Output = Result<Transaction<'static, Self::Db>, sqlx::Error>> + Send;
}

/// The due job to claim, read outside any transaction: an idle worker finds out that
/// nothing is due without taking a lock.
pub(crate) const CLAIM_CANDIDATE_PEEK: &str = claim_candidate_sql!("");

impl Backend for SqlitePool {
    type Db = Sqlite;

    // `BEGIN IMMEDIATE` already serialises writers; these only read.
    const LOCK_ENVIRONMENT: &'static str =
        "SELECT stats, surfaces, items FROM environments WHERE id = $1";
    const LOCK_TASK: &'static str = "SELECT id FROM tasks WHERE id = $1";
    const CLAIM_CANDIDATE: &'static str = claim_candidate_sql!("");

    async fn begin_write(&self) -> Result<Transaction<'static, Sqlite>, sqlx::Error> {
        self.begin_with("BEGIN IMMEDIATE").await
    }
}

impl Backend for PgPool {
    type Db = Postgres;

    const LOCK_ENVIRONMENT: &'static str =
        "SELECT stats, surfaces, items FROM environments WHERE id = $1 FOR UPDATE";
    const LOCK_TASK: &'static str = "SELECT id FROM tasks WHERE id = $1 FOR UPDATE";
    const CLAIM_CANDIDATE: &'static str = claim_candidate_sql!(" FOR UPDATE OF j SKIP LOCKED");

    async fn begin_write(&self) -> Result<Transaction<'static, Postgres>, sqlx::Error> {
        self.begin().await
    }
}
