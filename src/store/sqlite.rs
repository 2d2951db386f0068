//! The SQLite backend: one file in WAL mode, `synchronous = FULL` so an acknowledged write
//! survives a crash, a busy timeout, and write transactions opened with `BEGIN IMMEDIATE`
//! so concurrent writers queue instead of failing on lock upgrades.

use super::sql::*;
use super::*;
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{Sqlite, SqliteConnection, SqlitePool, Transaction};
use std::str::FromStr;
use std::time::Duration;

pub struct SqliteStore {
    pub pool: SqlitePool,
}

impl SqliteStore {
    /// Opens (creating if missing) and migrates the database at `url` (`sqlite://path`,
    /// `sqlite::memory:` or a plain path).
    pub async fn connect(url: &str) -> anyhow::Result<SqliteStore> {
        let url = if url.starts_with("sqlite:") {
            url.to_string()
        } else {
            format!("sqlite://{url}")
        };
        let memory = url.contains(":memory:");
        let opts = SqliteConnectOptions::from_str(&url)?
            .create_if_missing(true)
            .journal_mode(if memory {
                SqliteJournalMode::Memory
            } else {
                SqliteJournalMode::Wal
            })
            .synchronous(SqliteSynchronous::Full)
            .busy_timeout(Duration::from_secs(10))
            .foreign_keys(true);
        let pool = SqlitePoolOptions::new()
            // An in-memory database lives in one connection.
            .max_connections(if memory { 1 } else { 8 })
            .connect_with(opts)
            .await?;
        sqlx::migrate!("./migrations/sqlite").run(&pool).await?;
        Ok(SqliteStore { pool })
    }

    /// Due job to claim.
    const CLAIM_CANDIDATE_SQL: &'static str = crate::claim_candidate_sql!("");
    /// Serialises claimers of one task.
    const LOCK_TASK_SQL: &'static str = "SELECT id FROM tasks WHERE id = $1";

    async fn write_tx(&self) -> Result<Transaction<'static, Sqlite>, sqlx::Error> {
        self.pool.begin_with("BEGIN IMMEDIATE").await
    }

    /// `BEGIN IMMEDIATE` already serialises writers; this only reads the stats.
    fn lock_environment_sql(&self) -> &'static str {
        "SELECT stats FROM environments WHERE id = $1"
    }
}

impl_store!(SqliteStore, "sqlite", SqliteConnection);
