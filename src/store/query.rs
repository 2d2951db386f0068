//! Query shapes every aggregate repeats: a row by id, a page of rows with the total.

use super::error::not_found;
use super::{Page, Store, StoreError, with_pool};
use sqlx::postgres::PgRow;
use sqlx::sqlite::SqliteRow;

/// A row type that decodes from both backends (a `#[derive(sqlx::FromRow)]` struct).
pub(crate) trait BackendRow:
    for<'r> sqlx::FromRow<'r, SqliteRow> + for<'r> sqlx::FromRow<'r, PgRow> + Send + Unpin
{
}

impl<T> BackendRow for T where
    T: for<'r> sqlx::FromRow<'r, SqliteRow> + for<'r> sqlx::FromRow<'r, PgRow> + Send + Unpin
{
}

/// Decodes every row, failing on the first that does not.
pub(crate) fn decode_all<R, T>(rows: Vec<R>) -> Result<Vec<T>, StoreError>
where
    T: TryFrom<R, Error = StoreError>,
{
    rows.into_iter().map(T::try_from).collect()
}

impl Store {
    /// The row `sql` selects with `$1 = id`, if any.
    pub(crate) async fn fetch_by_id<R: BackendRow>(
        &self,
        sql: String,
        id: i64,
    ) -> Result<Option<R>, StoreError> {
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(id)
                .fetch_optional(p)
                .await?)
        })
    }

    /// The record `sql` selects with `$1 = id`, decoded; not-found names it `what id`.
    pub(crate) async fn fetch_record<R, T>(
        &self,
        sql: String,
        id: i64,
        what: &str,
    ) -> Result<T, StoreError>
    where
        R: BackendRow,
        T: TryFrom<R, Error = StoreError>,
    {
        let row: Option<R> = self.fetch_by_id(sql, id).await?;
        row.ok_or_else(|| not_found(what, id))?.try_into()
    }

    /// One page of `sql` (which ends in `LIMIT $1 OFFSET $2`) and the `count` of all rows.
    pub(crate) async fn fetch_page<R: BackendRow>(
        &self,
        sql: String,
        count: &'static str,
        page: Page,
    ) -> Result<(Vec<R>, i64), StoreError> {
        with_pool!(&self.pool, |p| {
            let rows = sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(page.limit)
                .bind(page.offset)
                .fetch_all(p)
                .await?;
            let total = sqlx::query_scalar(count).fetch_one(p).await?;
            Ok((rows, total))
        })
    }
}
