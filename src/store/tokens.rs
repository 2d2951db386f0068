//! Scoped API tokens (docs/access.md): minted by the admin, looked up by hash on every
//! request that presents one, revoked by setting `revoked_at`.

use super::backend::Backend;
use super::{Store, StoreError, StoredChange, now_ms, with_pool};
use serde::Serialize;
use utoipa::ToSchema;

/// A stored scoped token (never the token itself, only its hash).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema, sqlx::FromRow)]
pub struct TokenRecord {
    pub id: i64,
    /// What the admin called it (who holds it, what for).
    pub name: String,
    /// `read`, `robot` or `researcher`.
    pub scope: String,
    /// The environment a `read` or `robot` token is bound to.
    pub environment_id: Option<i64>,
    /// The task a `read` or `researcher` token is bound to (`researcher` without one: every task).
    pub task_id: Option<i64>,
    #[serde(skip)]
    #[schema(ignore)]
    pub token_hash: String,
    pub created_at: i64,
    /// Epoch ms after which the token is refused; none: no expiry.
    pub expires_at: Option<i64>,
    /// Epoch ms of the revocation; none: not revoked.
    pub revoked_at: Option<i64>,
}

const COLUMNS: &str = "id, name, scope, environment_id, task_id, token_hash, created_at, \
     expires_at, revoked_at";

/// What a new token is for.
#[derive(Debug, Clone)]
pub struct NewTokenRecord<'a> {
    pub name: &'a str,
    pub scope: &'a str,
    pub environment_id: Option<i64>,
    pub task_id: Option<i64>,
    pub token_hash: &'a str,
    pub expires_at: Option<i64>,
}

impl Store {
    /// Stores a scoped token's hash and what it grants.
    #[tracing::instrument(skip_all)]
    pub async fn create_token(&self, t: NewTokenRecord<'_>) -> Result<TokenRecord, StoreError> {
        let sql = format!(
            "INSERT INTO api_tokens (name, scope, environment_id, task_id, token_hash, \
             created_at, expires_at) VALUES ($1, $2, $3, $4, $5, $6, $7) RETURNING {COLUMNS}"
        );
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let rec: TokenRecord = sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(t.name)
                .bind(t.scope)
                .bind(t.environment_id)
                .bind(t.task_id)
                .bind(t.token_hash)
                .bind(now_ms())
                .bind(t.expires_at)
                .fetch_one(&mut *tx)
                .await?;
            tx.commit().await?;
            self.changed(StoredChange::Tokens);
            Ok(rec)
        })
    }

    /// The token whose hash is `hash`, revoked or not.
    #[tracing::instrument(skip_all)]
    pub async fn token_by_hash(&self, hash: &str) -> Result<Option<TokenRecord>, StoreError> {
        let sql = format!("SELECT {COLUMNS} FROM api_tokens WHERE token_hash = $1");
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(hash)
                .fetch_optional(p)
                .await?)
        })
    }

    /// Every scoped token, newest first.
    #[tracing::instrument(skip_all)]
    pub async fn list_tokens(&self) -> Result<Vec<TokenRecord>, StoreError> {
        let sql = format!("SELECT {COLUMNS} FROM api_tokens ORDER BY id DESC");
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .fetch_all(p)
                .await?)
        })
    }

    /// Revokes token `id` (again: no change); the record as it now is.
    #[tracing::instrument(skip_all)]
    pub async fn revoke_token(&self, id: i64) -> Result<TokenRecord, StoreError> {
        let sql = format!(
            "UPDATE api_tokens SET revoked_at = COALESCE(revoked_at, $2) WHERE id = $1 \
             RETURNING {COLUMNS}"
        );
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let rec: Option<TokenRecord> = sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(id)
                .bind(now_ms())
                .fetch_optional(&mut *tx)
                .await?;
            tx.commit().await?;
            self.changed(StoredChange::Tokens);
            rec.ok_or_else(|| StoreError::NotFound(format!("token {id}")))
        })
    }
}
