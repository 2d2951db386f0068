//! The PostgreSQL backend, for several SPAT nodes sharing one database.

use super::sql::*;
use super::*;
use sqlx::postgres::PgPoolOptions;
use sqlx::{PgConnection, PgPool, Postgres, Transaction};
use std::time::Duration;

pub struct PgStore {
    pub pool: PgPool,
}

impl PgStore {
    /// Connects to `url` and migrates the schema.
    pub async fn connect(url: &str) -> anyhow::Result<PgStore> {
        let pool = PgPoolOptions::new()
            .max_connections(16)
            .acquire_timeout(Duration::from_secs(10))
            .connect(url)
            .await?;
        sqlx::migrate!("./migrations/postgres").run(&pool).await?;
        Ok(PgStore { pool })
    }

    /// Due job to claim.
    const CLAIM_CANDIDATE_SQL: &'static str =
        crate::claim_candidate_sql!(" FOR UPDATE OF j SKIP LOCKED");
    /// Serialises claimers of one task.
    const LOCK_TASK_SQL: &'static str = "SELECT id FROM tasks WHERE id = $1 FOR UPDATE";

    async fn write_tx(&self) -> Result<Transaction<'static, Postgres>, sqlx::Error> {
        self.pool.begin().await
    }

    /// Row lock: snapshots of one environment apply one at a time across nodes.
    fn lock_environment_sql(&self) -> &'static str {
        "SELECT stats FROM environments WHERE id = $1 FOR UPDATE"
    }
}

impl_store!(PgStore, "postgres", PgConnection);
