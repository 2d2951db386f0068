//! Robot environments and observation snapshots (thesis Ch. 7).

use super::auth::{hash_token, new_token, require_token};
use super::persistence;
use super::validate::{self, check_time, name};
use super::{AdminGrant, App, AppError, AppResult, Paged};
use crate::store::{EnvironmentRecord, NewSnapshot, Page, SnapshotRecord, now_ms};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use utoipa::{IntoParams, ToSchema};

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewEnvironment {
    pub name: String,
    /// The surfaces the robot observes.
    pub surfaces: Vec<String>,
    /// The items it looks for.
    pub items: Vec<String>,
}

/// A created environment with its robot token (shown once).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct CreatedEnvironment {
    pub environment: EnvironmentRecord,
    /// Send as `Authorization: Bearer <robot_token>` when posting snapshots.
    pub robot_token: String,
}

/// An environment with its snapshot count.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct EnvironmentView {
    #[serde(flatten)]
    pub environment: EnvironmentRecord,
    pub snapshots: i64,
}

/// What a robot saw on one surface.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SnapshotInput {
    pub surface: String,
    /// When the robot looked: epoch milliseconds or RFC 3339 (default: now). Stored and
    /// answered as epoch milliseconds.
    #[serde(default)]
    pub observed_at: Option<validate::TimeInput>,
    /// Items seen on the surface (may be empty).
    pub items: Vec<String>,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SnapshotQuery {
    /// Only snapshots of this surface.
    pub surface: Option<String>,
    pub offset: Option<i64>,
    pub limit: Option<i64>,
}

/// A stored snapshot, and whether this call stored it (false: an idempotent replay).
pub struct Ingested {
    pub snapshot: SnapshotRecord,
    pub created: bool,
}

impl App {
    /// Creates a robot environment with a fresh robot token and removal-time seed.
    pub async fn create_environment(
        &self,
        _: &AdminGrant,
        e: NewEnvironment,
    ) -> AppResult<CreatedEnvironment> {
        name("name", &e.name)?;
        validate::names("surfaces", &e.surfaces)?;
        validate::names("items", &e.items)?;
        let token = new_token();
        let seed = (rand::random::<u64>() >> 1) as i64;
        let environment = self
            .store
            .create_environment(
                &e.name,
                &e.surfaces,
                &e.items,
                &hash_token(&token),
                seed,
                &persistence::initial_stats(),
            )
            .await?;
        Ok(CreatedEnvironment {
            environment,
            robot_token: token,
        })
    }

    async fn environment_view(&self, environment: EnvironmentRecord) -> AppResult<EnvironmentView> {
        let one = Page {
            offset: 0,
            limit: 1,
        };
        let (_, snapshots) = self.store.list_snapshots(environment.id, None, one).await?;
        Ok(EnvironmentView {
            environment,
            snapshots,
        })
    }

    pub async fn list_environments(&self, page: Page) -> AppResult<Paged<EnvironmentView>> {
        let (envs, total) = self.store.list_environments(page).await?;
        let mut items = Vec::with_capacity(envs.len());
        for e in envs {
            items.push(self.environment_view(e).await?);
        }
        Ok(Paged::new(items, total, page))
    }

    pub async fn get_environment(&self, id: i64) -> AppResult<EnvironmentView> {
        let e = self.store.get_environment(id).await?;
        self.environment_view(e).await
    }

    /// The environment `id`, if `token` is its robot token.
    pub(super) async fn robot_environment(
        &self,
        token: Option<&str>,
        id: i64,
    ) -> AppResult<EnvironmentRecord> {
        let env = self.store.get_environment(id).await?;
        require_token(token, &env.robot_token_hash, "robot")?;
        Ok(env)
    }

    /// Ingests an observation snapshot (robot token): the record and the persistence
    /// models' update (thesis Alg. 5, `app::persistence`) commit in one transaction.
    pub async fn ingest_snapshot(
        &self,
        token: Option<&str>,
        id: i64,
        idempotency_key: Option<&[u8]>,
        s: SnapshotInput,
    ) -> AppResult<Ingested> {
        let env = self.robot_environment(token, id).await?;
        let key = validate::idempotency_key(idempotency_key)?;
        if !env.surfaces.contains(&s.surface) {
            return Err(AppError::invalid(
                "surface",
                format!("{:?} is not a surface of this environment", s.surface),
            ));
        }
        let mut seen = HashSet::new();
        for (i, it) in s.items.iter().enumerate() {
            if !env.items.contains(it) {
                return Err(AppError::invalid(
                    format!("items[{i}]"),
                    format!("{it:?} is not an item of this environment"),
                ));
            }
            if !seen.insert(it) {
                return Err(AppError::invalid(
                    format!("items[{i}]"),
                    format!("{it:?} is listed twice"),
                ));
            }
        }
        let observed_at = match &s.observed_at {
            Some(t) => validate::time("observed_at", t)?,
            None => check_time("observed_at", now_ms())?,
        };
        let snap = NewSnapshot {
            surface: s.surface,
            observed_at,
            items: s.items,
            kind: persistence::OBSERVATION.into(),
            idempotency_key: key,
        };
        let update = persistence::snapshot_update(&env, &snap);
        let (snapshot, created) = self
            .store
            .ingest_snapshot(id, &snap, std::slice::from_ref(&snap.surface), update)
            .await?;
        Ok(Ingested { snapshot, created })
    }

    /// Snapshots of an environment in time order.
    pub async fn list_snapshots(
        &self,
        id: i64,
        q: SnapshotQuery,
    ) -> AppResult<Paged<SnapshotRecord>> {
        let page = validate::page(q.offset, q.limit)?;
        // A surface name never holds control characters; PostgreSQL text cannot hold NUL.
        if let Some(surface) = &q.surface {
            name("surface", surface)?;
        }
        self.store.get_environment(id).await?;
        let (items, total) = self
            .store
            .list_snapshots(id, q.surface.as_deref(), page)
            .await?;
        Ok(Paged::new(items, total, page))
    }
}
