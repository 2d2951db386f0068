//! Template versions (the model trained from a task's placements, thesis Ch. 5–6) and
//! pins, a caller's preferred hypothesis for an item (thesis §8.3).

use super::backend::Backend;
use super::error::{conflict_on_unique, not_found};
use super::{
    Pin, Store, StoreError, StoredChange, TaskSettingsRecord, TemplateVersionRecord,
    TemplateVersionSummary, TrainOverrideRecord, now_ms, with_pool,
};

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
        self.changed(StoredChange::Task(pin.task_id));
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
        self.changed(StoredChange::Task(task_id));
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

    /// The stored learning settings of a task, if any were set.
    #[tracing::instrument(skip_all)]
    pub async fn task_settings(
        &self,
        task_id: i64,
    ) -> Result<Option<TaskSettingsRecord>, StoreError> {
        const SQL: &str =
            "SELECT task_id, params, public, updated_at FROM task_settings WHERE task_id = $1";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL).bind(task_id).fetch_optional(p).await?)
        })
    }

    /// Whether an admin marked the task public (false for a task without settings, and
    /// for one that does not exist).
    #[tracing::instrument(skip_all)]
    pub async fn task_is_public(&self, task_id: i64) -> Result<bool, StoreError> {
        const SQL: &str = "SELECT public FROM task_settings WHERE task_id = $1";
        let v: Option<i64> = with_pool!(&self.pool, |p| {
            sqlx::query_scalar(SQL)
                .bind(task_id)
                .fetch_optional(p)
                .await?
        });
        Ok(v.unwrap_or(0) != 0)
    }

    /// Stores (or replaces) a task's learning settings.
    #[tracing::instrument(skip_all)]
    pub async fn put_task_settings(
        &self,
        task_id: i64,
        params: &str,
        public: bool,
    ) -> Result<TaskSettingsRecord, StoreError> {
        const SQL: &str = "INSERT INTO task_settings (task_id, params, public, updated_at) \
             VALUES ($1, $2, $3, $4) ON CONFLICT (task_id) DO UPDATE SET \
             params = excluded.params, public = excluded.public, updated_at = excluded.updated_at";
        let rec = TaskSettingsRecord {
            task_id,
            params: params.to_string(),
            public: public as i64,
            updated_at: now_ms(),
        };
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(SQL)
                .bind(rec.task_id)
                .bind(&rec.params)
                .bind(rec.public)
                .bind(rec.updated_at)
                .execute(&mut *tx)
                .await
                .map_err(|e| conflict_on_unique(e, || format!("task {task_id} does not exist")))?;
            tx.commit().await?;
        });
        self.changed(StoredChange::Task(task_id));
        Ok(rec)
    }

    /// Queues parameters for the next trained version of a task (replacing any queued).
    #[tracing::instrument(skip_all)]
    pub async fn put_train_override(
        &self,
        task_id: i64,
        params: &str,
    ) -> Result<TrainOverrideRecord, StoreError> {
        const SQL: &str = "INSERT INTO train_overrides (task_id, params, created_at) \
             VALUES ($1, $2, $3) ON CONFLICT (task_id) DO UPDATE SET \
             params = excluded.params, created_at = excluded.created_at";
        let rec = TrainOverrideRecord {
            task_id,
            params: params.to_string(),
            created_at: now_ms(),
        };
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(SQL)
                .bind(rec.task_id)
                .bind(&rec.params)
                .bind(rec.created_at)
                .execute(&mut *tx)
                .await
                .map_err(|e| conflict_on_unique(e, || format!("task {task_id} does not exist")))?;
            tx.commit().await?;
        });
        Ok(rec)
    }

    /// The parameters queued for a task's next version, if any.
    #[tracing::instrument(skip_all)]
    pub async fn train_override(
        &self,
        task_id: i64,
    ) -> Result<Option<TrainOverrideRecord>, StoreError> {
        const SQL: &str =
            "SELECT task_id, params, created_at FROM train_overrides WHERE task_id = $1";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL).bind(task_id).fetch_optional(p).await?)
        })
    }

    /// Removes a queued override once a retrain used it, unless a newer one replaced it
    /// meanwhile (then the newer one waits for the next version).
    #[tracing::instrument(skip_all)]
    pub async fn consume_train_override(
        &self,
        used: &TrainOverrideRecord,
    ) -> Result<(), StoreError> {
        const SQL: &str = "DELETE FROM train_overrides \
             WHERE task_id = $1 AND created_at = $2 AND params = $3";
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(SQL)
                .bind(used.task_id)
                .bind(used.created_at)
                .bind(&used.params)
                .execute(&mut *tx)
                .await?;
            tx.commit().await?;
        });
        Ok(())
    }

    /// The stored template JSON of every version of a task, newest first (for reading
    /// the parameters and K choices each version recorded).
    #[tracing::instrument(skip_all)]
    pub async fn template_documents(
        &self,
        task_id: i64,
    ) -> Result<Vec<(i64, String, String)>, StoreError> {
        const SQL: &str = "SELECT version, code_version, template FROM template_versions \
             WHERE task_id = $1 ORDER BY version DESC";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL).bind(task_id).fetch_all(p).await?)
        })
    }
}
