//! Template versions (the model trained from a task's placements, thesis Ch. 5–6) and
//! pins, a caller's preferred hypothesis for an item (thesis §8.3).

use super::backend::Backend;
use super::error::{conflict_on_unique, not_found};
use super::{Pin, Store, StoreError, TemplateVersionRecord, TemplateVersionSummary, with_pool};

const VERSION_COLUMNS: &str = "id, task_id, version, watermark, placements, code_version, etag, \
     template, job_id, duration_ms, trained_at";
const PIN_COLUMNS: &str = "task_id, item, reference_kind, reference_name, created_at";

impl Store {
    /// The newest version number of a task's template (a cheap read).
    #[tracing::instrument(skip_all)]
    pub async fn template_head(&self, task_id: i64) -> Result<Option<i64>, StoreError> {
        const SQL: &str = "SELECT MAX(version) FROM template_versions WHERE task_id = $1";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_scalar(SQL).bind(task_id).fetch_one(p).await?)
        })
    }

    /// The newest template version of a task, or a given one.
    #[tracing::instrument(skip_all)]
    pub async fn get_template(
        &self,
        task_id: i64,
        version: Option<i64>,
    ) -> Result<Option<TemplateVersionRecord>, StoreError> {
        let sql = format!(
            "SELECT {VERSION_COLUMNS} FROM template_versions \
             WHERE task_id = $1 AND ($2 IS NULL OR version = $2) ORDER BY version DESC LIMIT 1"
        );
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(task_id)
                .bind(version)
                .fetch_optional(p)
                .await?)
        })
    }

    /// Every version of a task's template, newest first.
    #[tracing::instrument(skip_all)]
    pub async fn list_template_versions(
        &self,
        task_id: i64,
    ) -> Result<Vec<TemplateVersionSummary>, StoreError> {
        const SQL: &str = "SELECT version, etag, watermark, placements, trained_at \
             FROM template_versions WHERE task_id = $1 ORDER BY version DESC";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL).bind(task_id).fetch_all(p).await?)
        })
    }

    /// The datasets JSON of a version.
    #[tracing::instrument(skip_all)]
    pub async fn template_datasets(
        &self,
        task_id: i64,
        version: i64,
    ) -> Result<Option<String>, StoreError> {
        const SQL: &str =
            "SELECT datasets FROM template_versions WHERE task_id = $1 AND version = $2";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_scalar(SQL)
                .bind(task_id)
                .bind(version)
                .fetch_optional(p)
                .await?)
        })
    }

    /// Stores (or replaces) the pin of an item.
    #[tracing::instrument(skip_all)]
    pub async fn set_pin(&self, pin: &Pin) -> Result<Pin, StoreError> {
        let sql = format!(
            "INSERT INTO template_pins ({PIN_COLUMNS}) VALUES ($1, $2, $3, $4, $5) \
             ON CONFLICT (task_id, item) DO UPDATE SET \
             reference_kind = excluded.reference_kind, \
             reference_name = excluded.reference_name, created_at = excluded.created_at"
        );
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(sqlx::AssertSqlSafe(sql))
                .bind(pin.task_id)
                .bind(&pin.item)
                .bind(&pin.reference_kind)
                .bind(&pin.reference_name)
                .bind(pin.created_at)
                .execute(&mut *tx)
                .await
                .map_err(|e| conflict_on_unique(e, || "pin exists".into()))?;
            tx.commit().await?;
        });
        Ok(pin.clone())
    }

    #[tracing::instrument(skip_all)]
    pub async fn delete_pin(&self, task_id: i64, item: &str) -> Result<(), StoreError> {
        const SQL: &str = "DELETE FROM template_pins WHERE task_id = $1 AND item = $2";
        let n = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let n = sqlx::query(SQL)
                .bind(task_id)
                .bind(item)
                .execute(&mut *tx)
                .await?
                .rows_affected();
            tx.commit().await?;
            n
        });
        if n == 0 {
            return Err(not_found("pin for item", item));
        }
        Ok(())
    }

    /// The pins of a task, by item.
    #[tracing::instrument(skip_all)]
    pub async fn list_pins(&self, task_id: i64) -> Result<Vec<Pin>, StoreError> {
        let sql =
            format!("SELECT {PIN_COLUMNS} FROM template_pins WHERE task_id = $1 ORDER BY item");
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(task_id)
                .fetch_all(p)
                .await?)
        })
    }
}
