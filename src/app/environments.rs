//! Robot environments and observation snapshots (thesis Ch. 7).

use super::auth::{hash_token, new_token};
use super::persistence;
use super::sweeps::{check, observed_at};
use super::validate::{self, name};
use super::{AdminGrant, App, AppError, AppResult, Paged};
use crate::store::{EnvironmentRecord, Page, SnapshotRecord};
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
    /// Items seen on the surface (may be empty; an item listed twice counts once).
    pub items: Vec<String>,
    /// `false`: only track — update last-seen times and presence, not μ or the counts
    /// (the thesis's test phase). Default `true`: learn (Alg. 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<bool>,
}

/// Changes to a living environment: items and surfaces added, or retired (their history
/// and models are kept; they are no longer observed or suggested). Adding a retired name
/// brings it back with its history.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentChange {
    #[serde(default)]
    pub add_surfaces: Vec<String>,
    #[serde(default)]
    pub add_items: Vec<String>,
    #[serde(default)]
    pub retire_surfaces: Vec<String>,
    #[serde(default)]
    pub retire_items: Vec<String>,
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

    /// Adds and retires items and surfaces of an environment (admin). Names added must be
    /// new or retired; names retired must be active; at least one surface and one item
    /// stay active.
    pub async fn change_environment(
        &self,
        _: &AdminGrant,
        id: i64,
        c: EnvironmentChange,
    ) -> AppResult<EnvironmentView> {
        let old = self.store.get_environment(id).await?;
        let mut new = old.clone();
        let mut named = HashSet::new();
        let lists = [
            ("add_surfaces", &c.add_surfaces),
            ("retire_surfaces", &c.retire_surfaces),
            ("add_items", &c.add_items),
            ("retire_items", &c.retire_items),
        ];
        for (field, list) in lists {
            if list.len() > 1000 {
                return Err(AppError::invalid(
                    format!("/{field}"),
                    "must list at most 1000 names",
                ));
            }
            for (i, n) in list.iter().enumerate() {
                let at = format!("/{field}/{i}");
                name(&at, n)?;
                let kind = if field.ends_with("items") { "i" } else { "s" };
                if !named.insert((kind, n.as_str())) {
                    return Err(AppError::invalid(at, format!("{n:?} is named twice")));
                }
            }
        }
        fn add(
            active: &mut Vec<String>,
            retired: &mut Vec<String>,
            field: &str,
            names: &[String],
        ) -> AppResult<()> {
            for (i, n) in names.iter().enumerate() {
                if active.contains(n) {
                    return Err(AppError::invalid(
                        format!("/{field}/{i}"),
                        format!("{n:?} is already in the environment"),
                    ));
                }
                retired.retain(|r| r != n);
                active.push(n.clone());
            }
            Ok(())
        }
        fn retire(
            active: &mut Vec<String>,
            retired: &mut Vec<String>,
            field: &str,
            names: &[String],
        ) -> AppResult<()> {
            for (i, n) in names.iter().enumerate() {
                if !active.contains(n) {
                    return Err(AppError::invalid(
                        format!("/{field}/{i}"),
                        format!("{n:?} is not an active name of the environment"),
                    ));
                }
                active.retain(|a| a != n);
                retired.push(n.clone());
            }
            Ok(())
        }
        add(
            &mut new.surfaces,
            &mut new.retired_surfaces,
            "add_surfaces",
            &c.add_surfaces,
        )?;
        retire(
            &mut new.surfaces,
            &mut new.retired_surfaces,
            "retire_surfaces",
            &c.retire_surfaces,
        )?;
        add(
            &mut new.items,
            &mut new.retired_items,
            "add_items",
            &c.add_items,
        )?;
        retire(
            &mut new.items,
            &mut new.retired_items,
            "retire_items",
            &c.retire_items,
        )?;
        if new.surfaces.is_empty() {
            return Err(AppError::invalid(
                "/retire_surfaces",
                "at least one surface stays active",
            ));
        }
        if new.items.is_empty() {
            return Err(AppError::invalid(
                "/retire_items",
                "at least one item stays active",
            ));
        }
        if new.surfaces.len() > 1000 || new.items.len() > 1000 {
            return Err(AppError::invalid(
                "/add_items",
                "an environment has at most 1000 items and 1000 surfaces",
            ));
        }
        if new != old {
            self.store.update_environment_lists(&old, &new).await?;
        }
        self.environment_view(new).await
    }

    /// Ingests an observation snapshot (the environment's robot token or a scoped `robot`
    /// token): the record and the persistence models' update (thesis Alg. 5, late data by
    /// replay; `app::persistence`) commit in one transaction.
    pub async fn ingest_snapshot(
        &self,
        token: Option<&str>,
        id: i64,
        idempotency_key: Option<&[u8]>,
        s: SnapshotInput,
    ) -> AppResult<Ingested> {
        let env = self.writable_environment(token, id).await?;
        validate::idempotency_key(idempotency_key)?;
        let time = observed_at("observed_at", s.observed_at.as_ref())?;
        let key = idempotency_key.map(|k| (k, token));
        let r = self
            .ingest_checked(token, id, env, |env| {
                let o = check(
                    env,
                    "",
                    s.surface.clone(),
                    time,
                    s.items.clone(),
                    s.learn,
                    key,
                )?;
                Ok(vec![o])
            })
            .await?;
        let snapshot = r
            .records
            .into_iter()
            .next()
            .ok_or_else(|| AppError::internal("a snapshot was stored without its record"))?;
        let created = r.created.first().copied().unwrap_or(true);
        if created {
            crate::metrics::snapshots_ingested("single", 1);
        }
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
