//! Access decisions and scoped tokens (docs/access.md): [`App::authorize`] decides whether
//! a bearer token may do an action on a resource; the admin mints, lists and revokes
//! scoped tokens. Tokens are looked up through the read cache (`super::cache`): a
//! revocation holds for the next request on the node that revoked, and on other nodes as
//! soon as the database's change announcement arrives.

use super::auth::{Action, Grant, Resource, SCOPES, hash_token, new_token, token_matches};
use super::{AdminGrant, App, AppError, AppResult};
use crate::store::{NewTokenRecord, StoreError, TokenRecord, now_ms};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// A token to mint.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewToken {
    /// Who holds it or what it is for (1–100 characters).
    pub name: String,
    /// `read` (one environment or one task), `robot` (one environment) or `researcher`
    /// (one task, or every task without `task_id`).
    pub scope: String,
    #[serde(default)]
    pub environment_id: Option<i64>,
    #[serde(default)]
    pub task_id: Option<i64>,
    /// Seconds from now until the token is refused (1 s – 10 years); none: no expiry.
    #[serde(default)]
    pub expires_in_seconds: Option<i64>,
}

/// A minted token: the secret (shown once) and what it grants.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MintedToken {
    /// Send as `Authorization: Bearer <token>`. Only its hash is stored.
    pub token: String,
    #[serde(flatten)]
    pub record: TokenRecord,
}

/// What a presented token grants, for a dashboard to show.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct WhoAmI {
    /// `admin`, `robot`, `session`, `read`, `researcher`, or `none`.
    pub kind: String,
    /// In words.
    pub grants: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub environment_id: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task_id: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expires_at: Option<i64>,
}

const TEN_YEARS_S: i64 = 10 * 366 * 24 * 3600;

impl App {
    /// Decides whether `bearer` may do `action` on `resource`. No token, or one that is
    /// unknown, revoked or expired: `Unauthorized`; a valid token that does not reach this
    /// far: `Forbidden`. A token that matches nothing never reveals whether the resource
    /// exists.
    pub async fn authorize(
        &self,
        bearer: Option<&str>,
        resource: Resource,
        action: Action,
    ) -> AppResult<Grant> {
        let Some(token) = bearer.filter(|t| !t.is_empty()) else {
            return Err(AppError::Unauthorized(
                "this endpoint needs `Authorization: Bearer <token>`".into(),
            ));
        };
        let grant = self.identify(token, resource).await?;
        match grant {
            Some(g) if g.permits(resource, action) => Ok(g),
            // Only the robot or the session itself writes there; to them the admin token
            // is just not their token.
            Some(Grant::Admin) => Err(AppError::Unauthorized(
                "this needs the robot or session token of the resource".into(),
            )),
            Some(g) => Err(AppError::Forbidden(format!(
                "the {} may not do this",
                g.describe()
            ))),
            None => Err(AppError::Unauthorized("the token is not valid".into())),
        }
    }

    /// Who `token` is: the admin, a live scoped token, or the robot/session token of the
    /// resource asked about. `None` when it is none of these.
    async fn identify(&self, token: &str, resource: Resource) -> AppResult<Option<Grant>> {
        if token_matches(token, &self.admin_token_hash) {
            return Ok(Some(Grant::Admin));
        }
        if let Some(t) = self.cache.token(&self.store, &hash_token(token)).await? {
            if t.revoked_at.is_some() {
                return Err(AppError::Unauthorized("the token was revoked".into()));
            }
            if t.expires_at.is_some_and(|e| e <= now_ms()) {
                return Err(AppError::Unauthorized("the token has expired".into()));
            }
            return Ok(Some(Grant::Scoped(t)));
        }
        let found = match resource {
            Resource::Environment(id) => match self.cache.environment(&self.store, id).await {
                Ok(e) => token_matches(token, &e.env.robot_token_hash)
                    .then_some(Grant::Robot { environment_id: id }),
                Err(StoreError::NotFound(_)) => None,
                Err(e) => return Err(e.into()),
            },
            Resource::Session(id) => match self.store.get_session(id).await {
                Ok(s) => {
                    token_matches(token, &s.token_hash).then_some(Grant::Session { session_id: id })
                }
                Err(StoreError::NotFound(_)) => None,
                Err(e) => return Err(e.into()),
            },
            Resource::Service | Resource::Task(_) => None,
        };
        Ok(found)
    }

    /// What `bearer` grants (scoped, admin; robot and session tokens are only recognised
    /// against their own resource, so they answer `none` here).
    pub async fn whoami(&self, bearer: Option<&str>) -> AppResult<WhoAmI> {
        let grant = match bearer {
            Some(t) => self.identify(t, Resource::Service).await?,
            None => None,
        };
        Ok(match grant {
            Some(Grant::Scoped(t)) => WhoAmI {
                kind: t.scope.clone(),
                grants: Grant::Scoped(t.clone()).describe(),
                environment_id: t.environment_id,
                task_id: t.task_id,
                expires_at: t.expires_at,
            },
            Some(g) => WhoAmI {
                kind: "admin".into(),
                grants: g.describe(),
                environment_id: None,
                task_id: None,
                expires_at: None,
            },
            None => WhoAmI {
                kind: "none".into(),
                grants: "public data only".into(),
                environment_id: None,
                task_id: None,
                expires_at: None,
            },
        })
    }

    /// Mints a scoped token; the secret is in the answer only.
    pub async fn mint_token(&self, _: &AdminGrant, t: NewToken) -> AppResult<MintedToken> {
        let name = t.name.trim();
        if name.is_empty() || name.chars().count() > 100 {
            return Err(AppError::invalid("name", "must be 1–100 characters"));
        }
        if !SCOPES.contains(&t.scope.as_str()) {
            return Err(AppError::invalid(
                "scope",
                "must be `read`, `robot` or `researcher`",
            ));
        }
        match (t.scope.as_str(), t.environment_id, t.task_id) {
            ("read", Some(_), None) | ("read", None, Some(_)) => {}
            ("read", _, _) => {
                return Err(AppError::invalid(
                    "environment_id",
                    "a read token names exactly one of environment_id or task_id",
                ));
            }
            ("robot", Some(_), None) => {}
            ("robot", _, _) => {
                return Err(AppError::invalid(
                    "environment_id",
                    "a robot token names one environment_id and no task_id",
                ));
            }
            (_, None, _) => {}
            (_, Some(_), _) => {
                return Err(AppError::invalid(
                    "environment_id",
                    "a researcher token names a task_id (or none: every task)",
                ));
            }
        }
        if let Some(e) = t.environment_id {
            self.store
                .get_environment(e)
                .await
                .map_err(|err| match err {
                    StoreError::NotFound(_) => AppError::invalid(
                        "environment_id",
                        format!("environment {e} does not exist"),
                    ),
                    other => other.into(),
                })?;
        }
        if let Some(k) = t.task_id {
            self.store.get_task(k).await.map_err(|err| match err {
                StoreError::NotFound(_) => {
                    AppError::invalid("task_id", format!("task {k} does not exist"))
                }
                other => other.into(),
            })?;
        }
        let expires_at = match t.expires_in_seconds {
            None => None,
            Some(s) if (1..=TEN_YEARS_S).contains(&s) => Some(now_ms() + s * 1000),
            Some(_) => {
                return Err(AppError::invalid(
                    "expires_in_seconds",
                    "must be 1 s to 10 years",
                ));
            }
        };
        let token = new_token();
        let record = self
            .store
            .create_token(NewTokenRecord {
                name,
                scope: &t.scope,
                environment_id: t.environment_id,
                task_id: t.task_id,
                token_hash: &hash_token(&token),
                expires_at,
            })
            .await?;
        Ok(MintedToken { token, record })
    }

    /// Every scoped token (hashes are never shown).
    pub async fn list_tokens(&self, _: &AdminGrant) -> AppResult<Vec<TokenRecord>> {
        Ok(self.store.list_tokens().await?)
    }

    /// Revokes a scoped token; effective for the next request on every node.
    pub async fn revoke_token(&self, _: &AdminGrant, id: i64) -> AppResult<TokenRecord> {
        Ok(self.store.revoke_token(id).await?)
    }
}
