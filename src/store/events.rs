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
