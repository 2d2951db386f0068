//! Settings: small named values the service keeps (e.g. the admin token hash).

use super::backend::Backend;
use super::{Store, StoreError, now_ms, with_pool};

const SELECT_VALUE: &str = "SELECT value FROM settings WHERE key = $1";
const INSERT_IF_ABSENT: &str =
    "INSERT INTO settings (key, value) VALUES ($1, $2) ON CONFLICT (key) DO NOTHING";
const UPSERT: &str = "INSERT INTO settings (key, value) VALUES ($1, $2) \
     ON CONFLICT (key) DO UPDATE SET value = excluded.value";

/// The settings key [`Store::readiness`] writes.
const HEARTBEAT_KEY: &str = "readiness_heartbeat";

impl Store {
    /// The value stored under `key`.
    #[tracing::instrument(skip_all)]
    pub async fn get_setting(&self, key: &str) -> Result<Option<String>, StoreError> {
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_scalar(SELECT_VALUE)
                .bind(key)
                .fetch_optional(p)
                .await?)
        })
    }

    /// Stores `value` under `key` unless a value exists; returns the value now stored.
    #[tracing::instrument(skip_all)]
    pub async fn init_setting(&self, key: &str, value: &str) -> Result<String, StoreError> {
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(INSERT_IF_ABSENT)
                .bind(key)
                .bind(value)
                .execute(&mut *tx)
                .await?;
            let stored: String = sqlx::query_scalar(SELECT_VALUE)
                .bind(key)
                .fetch_one(&mut *tx)
                .await?;
            tx.commit().await?;
            Ok(stored)
        })
    }

    /// The write probe of [`Store::readiness`]: upserts the heartbeat row in a write
    /// transaction.
    pub(super) async fn heartbeat(&self) -> Result<(), StoreError> {
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(UPSERT)
                .bind(HEARTBEAT_KEY)
                .bind(now_ms().to_string())
                .execute(&mut *tx)
                .await?;
            tx.commit().await?;
            Ok(())
        })
    }
}
