//! Robot environments and observation snapshots (thesis Ch. 7): HTTP handlers over
//! `crate::app::environments`.

use super::error::{ApiJson, ApiResult};
use super::support::{PageQuery, Paged, idempotency_key};
use super::tasks::created_or_ok;
use super::{Admin, AppState, Bearer};
use crate::app::environments::{
    CreatedEnvironment, EnvironmentChange, EnvironmentView, NewEnvironment, SnapshotInput,
    SnapshotQuery,
};
use crate::store::SnapshotRecord;
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode};

/// Create a robot environment (admin).
#[utoipa::path(post, path = "/api/v1/environments", tag = "environments", request_body = NewEnvironment,
    security(("admin" = [])),
    responses((status = 201, body = CreatedEnvironment)))]
pub async fn create_environment(
    State(st): State<AppState>,
    Admin(g): Admin,
    ApiJson(e): ApiJson<NewEnvironment>,
) -> ApiResult<(StatusCode, Json<CreatedEnvironment>)> {
    Ok((
        StatusCode::CREATED,
        Json(st.app.create_environment(&g, e).await?),
    ))
}

/// List environments.
#[utoipa::path(get, path = "/api/v1/environments", tag = "environments", params(PageQuery),
    responses((status = 200, body = Paged<EnvironmentView>)))]
pub async fn list_environments(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<EnvironmentView>>> {
    Ok(Json(st.app.list_environments(q.page()?).await?))
}

/// Read an environment.
#[utoipa::path(get, path = "/api/v1/environments/{id}", tag = "environments", params(("id" = i64, Path)),
    responses((status = 200, body = EnvironmentView)))]
pub async fn get_environment(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<EnvironmentView>> {
    Ok(Json(st.app.get_environment(id).await?))
}

/// Add and retire items and surfaces (admin): a living environment. Retired names keep
/// their history and models but are no longer observed or suggested; adding a retired
/// name back resumes its history.
#[utoipa::path(patch, path = "/api/v1/environments/{id}", tag = "environments",
    params(("id" = i64, Path)), request_body = EnvironmentChange, security(("admin" = [])),
    responses((status = 200, body = EnvironmentView)))]
pub async fn patch_environment(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path(id): Path<i64>,
    ApiJson(c): ApiJson<EnvironmentChange>,
) -> ApiResult<Json<EnvironmentView>> {
    Ok(Json(st.app.change_environment(&g, id, c).await?))
}

/// Post an observation snapshot (the environment's robot token or a scoped `robot`
/// token). The persistence models update in the same transaction; `"learn": false` only
/// tracks (last-seen times and presence; μ and counts unchanged). A snapshot older than
/// the newest of its surface (late data) is applied by replaying the surface's history in
/// time order, so the models equal in-order ingestion; it is flagged `out_of_order`.
/// Items listed twice count once. The same `Idempotency-Key` (per caller, remembered
/// 24 h) with the same snapshot replays it (200); with another snapshot it is a 422.
#[utoipa::path(post, path = "/api/v1/environments/{id}/snapshots", tag = "environments",
    params(("id" = i64, Path), ("Idempotency-Key" = Option<String>, Header, description = "retries with the same key do not duplicate")),
    request_body = SnapshotInput, security(("robot" = [])),
    responses((status = 201, body = SnapshotRecord), (status = 200, body = SnapshotRecord, description = "replayed")))]
pub async fn post_snapshot(
    State(st): State<AppState>,
    token: Bearer,
    headers: HeaderMap,
    Path(id): Path<i64>,
    ApiJson(s): ApiJson<SnapshotInput>,
) -> ApiResult<(StatusCode, Json<SnapshotRecord>)> {
    let ingested = st
        .app
        .ingest_snapshot(token.as_deref(), id, idempotency_key(&headers), s)
        .await?;
    Ok((created_or_ok(ingested.created), Json(ingested.snapshot)))
}

/// Snapshots of an environment in time order.
#[utoipa::path(get, path = "/api/v1/environments/{id}/snapshots", tag = "environments",
    params(("id" = i64, Path), SnapshotQuery),
    responses((status = 200, body = Paged<SnapshotRecord>)))]
pub async fn list_snapshots(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<SnapshotQuery>,
) -> ApiResult<Json<Paged<SnapshotRecord>>> {
    Ok(Json(st.app.list_snapshots(id, q).await?))
}
