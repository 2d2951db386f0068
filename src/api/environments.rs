//! Robot environments and observation snapshots (thesis Ch. 7).

use super::error::{ApiError, ApiJson, ApiResult, name};
use super::support::{PageQuery, Paged, hash_token, idempotency_key, new_token, require_token};
use super::{Admin, AppState};
use crate::store::{EnvironmentRecord, NewSnapshot, SnapshotRecord, now_ms};
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode};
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

fn names(field: &str, v: &[String]) -> ApiResult<()> {
    if v.is_empty() || v.len() > 1000 {
        return Err(ApiError::invalid(field, "must list 1 to 1000 names"));
    }
    let mut seen = HashSet::new();
    for (i, n) in v.iter().enumerate() {
        name(&format!("{field}[{i}]"), n)?;
        if !seen.insert(n) {
            return Err(ApiError::invalid(
                format!("{field}[{i}]"),
                format!("{n:?} is listed twice"),
            ));
        }
    }
    Ok(())
}

/// Create a robot environment (admin).
#[utoipa::path(post, path = "/api/v1/environments", tag = "environments", request_body = NewEnvironment,
    security(("admin" = [])),
    responses((status = 201, body = CreatedEnvironment), (status = "4XX", body = super::error::Problem)))]
pub async fn create_environment(
    State(st): State<AppState>,
    _: Admin,
    ApiJson(e): ApiJson<NewEnvironment>,
) -> ApiResult<(StatusCode, Json<CreatedEnvironment>)> {
    name("name", &e.name)?;
    names("surfaces", &e.surfaces)?;
    names("items", &e.items)?;
    let token = new_token();
    let seed = (rand::random::<u64>() >> 1) as i64;
    let stats = super::persistence::initial_stats();
    let environment = st
        .store
        .create_environment(
            &e.name,
            &e.surfaces,
            &e.items,
            &hash_token(&token),
            seed,
            &stats,
        )
        .await?;
    Ok((
        StatusCode::CREATED,
        Json(CreatedEnvironment {
            environment,
            robot_token: token,
        }),
    ))
}

/// List environments.
#[utoipa::path(get, path = "/api/v1/environments", tag = "environments", params(PageQuery),
    responses((status = 200, body = Paged<EnvironmentView>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_environments(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<EnvironmentView>>> {
    let page = q.page()?;
    let (envs, total) = st.store.list_environments(page).await?;
    let mut items = Vec::with_capacity(envs.len());
    for environment in envs {
        let (_, snapshots) = st
            .store
            .list_snapshots(
                environment.id,
                None,
                crate::store::Page {
                    offset: 0,
                    limit: 1,
                },
            )
            .await?;
        items.push(EnvironmentView {
            environment,
            snapshots,
        });
    }
    Ok(Json(Paged::new(items, total, page)))
}

/// Read an environment.
#[utoipa::path(get, path = "/api/v1/environments/{id}", tag = "environments", params(("id" = i64, Path)),
    responses((status = 200, body = EnvironmentView), (status = "4XX", body = super::error::Problem)))]
pub async fn get_environment(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<EnvironmentView>> {
    let environment = st.store.get_environment(id).await?;
    let (_, snapshots) = st
        .store
        .list_snapshots(
            id,
            None,
            crate::store::Page {
                offset: 0,
                limit: 1,
            },
        )
        .await?;
    Ok(Json(EnvironmentView {
        environment,
        snapshots,
    }))
}

/// What a robot saw on one surface.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SnapshotInput {
    pub surface: String,
    /// When the robot looked, epoch milliseconds (default: now).
    #[serde(default)]
    pub observed_at: Option<i64>,
    /// Items seen on the surface (may be empty).
    pub items: Vec<String>,
}

pub(super) fn check_time(field: &str, t: i64) -> ApiResult<i64> {
    // 1970 … 2500: anything else is a unit mistake (seconds, microseconds).
    if !(0..=16_725_225_600_000).contains(&t) {
        return Err(ApiError::invalid(
            field,
            "must be epoch milliseconds between 1970 and 2500",
        ));
    }
    Ok(t)
}

/// Post an observation snapshot (robot token). The persistence models update in the same
/// transaction. A snapshot older than the newest of its surface is stored and flagged
/// `out_of_order`.
#[utoipa::path(post, path = "/api/v1/environments/{id}/snapshots", tag = "environments",
    params(("id" = i64, Path), ("Idempotency-Key" = Option<String>, Header, description = "retries with the same key do not duplicate")),
    request_body = SnapshotInput, security(("robot" = [])),
    responses((status = 201, body = SnapshotRecord), (status = 200, body = SnapshotRecord, description = "replayed"),
        (status = "4XX", body = super::error::Problem)))]
pub async fn post_snapshot(
    State(st): State<AppState>,
    headers: HeaderMap,
    Path(id): Path<i64>,
    ApiJson(s): ApiJson<SnapshotInput>,
) -> ApiResult<(StatusCode, Json<SnapshotRecord>)> {
    let env = st.store.get_environment(id).await?;
    require_token(&headers, &env.robot_token_hash, "robot")?;
    let key = idempotency_key(&headers)?;
    if !env.surfaces.contains(&s.surface) {
        return Err(ApiError::invalid(
            "surface",
            format!("{:?} is not a surface of this environment", s.surface),
        ));
    }
    let mut seen = HashSet::new();
    for (i, it) in s.items.iter().enumerate() {
        if !env.items.contains(it) {
            return Err(ApiError::invalid(
                format!("items[{i}]"),
                format!("{it:?} is not an item of this environment"),
            ));
        }
        if !seen.insert(it) {
            return Err(ApiError::invalid(
                format!("items[{i}]"),
                format!("{it:?} is listed twice"),
            ));
        }
    }
    let observed_at = check_time("observed_at", s.observed_at.unwrap_or_else(now_ms))?;
    let snap = NewSnapshot {
        surface: s.surface.clone(),
        observed_at,
        items: s.items,
        kind: "observation".into(),
        idempotency_key: key,
    };
    let update = super::persistence::snapshot_update(&env, &snap);
    let (rec, created) = st
        .store
        .ingest_snapshot(id, &snap, std::slice::from_ref(&snap.surface), update)
        .await?;
    Ok((
        if created {
            StatusCode::CREATED
        } else {
            StatusCode::OK
        },
        Json(rec),
    ))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SnapshotQuery {
    /// Only snapshots of this surface.
    pub surface: Option<String>,
    pub offset: Option<i64>,
    pub limit: Option<i64>,
}

/// Snapshots of an environment in time order.
#[utoipa::path(get, path = "/api/v1/environments/{id}/snapshots", tag = "environments",
    params(("id" = i64, Path), SnapshotQuery),
    responses((status = 200, body = Paged<SnapshotRecord>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_snapshots(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<SnapshotQuery>,
) -> ApiResult<Json<Paged<SnapshotRecord>>> {
    let page = PageQuery {
        offset: q.offset,
        limit: q.limit,
    }
    .page()?;
    st.store.get_environment(id).await?;
    let (items, total) = st
        .store
        .list_snapshots(id, q.surface.as_deref(), page)
        .await?;
    Ok(Json(Paged::new(items, total, page)))
}
