//! Worlds, world configurations and the item catalogue (thesis §4.2): HTTP handlers over
//! `crate::app::worlds`.

use super::error::{ApiJson, ApiResult};
use super::support::{PageQuery, Paged};
use super::{Admin, AppState};
use crate::app::worlds::{NewConfiguration, NewItem, NewWorld, WorldView};
use crate::store::{ConfigurationRecord, ItemRecord, WorldRecord};
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::StatusCode;

/// Create a world with its configurations.
#[utoipa::path(post, path = "/api/v1/worlds", tag = "worlds", request_body = NewWorld,
    security(("admin" = [])),
    responses((status = 201, body = WorldRecord)))]
pub async fn create_world(
    State(st): State<AppState>,
    Admin(g): Admin,
    ApiJson(w): ApiJson<NewWorld>,
) -> ApiResult<(StatusCode, Json<WorldRecord>)> {
    Ok((StatusCode::CREATED, Json(st.app.create_world(&g, w).await?)))
}

/// List worlds.
#[utoipa::path(get, path = "/api/v1/worlds", tag = "worlds", params(PageQuery),
    responses((status = 200, body = Paged<WorldRecord>)))]
pub async fn list_worlds(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<WorldRecord>>> {
    Ok(Json(st.app.list_worlds(q.page()?).await?))
}

/// Read a world with every configuration's layout, in the shape `POST /api/v1/worlds`
/// takes back.
#[utoipa::path(get, path = "/api/v1/worlds/{id}", tag = "worlds", params(("id" = i64, Path)),
    responses((status = 200, body = WorldView)))]
pub async fn get_world(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<WorldView>> {
    Ok(Json(st.app.get_world(id).await?))
}

/// Delete a world, its configurations, tasks and their placements.
#[utoipa::path(delete, path = "/api/v1/worlds/{id}", tag = "worlds", params(("id" = i64, Path)),
    security(("admin" = [])),
    responses((status = 204)))]
pub async fn delete_world(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path(id): Path<i64>,
) -> ApiResult<StatusCode> {
    st.app.delete_world(&g, id).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// Add a configuration to a world.
#[utoipa::path(post, path = "/api/v1/worlds/{id}/configurations", tag = "worlds", params(("id" = i64, Path)),
    request_body = NewConfiguration, security(("admin" = [])),
    responses((status = 201, body = ConfigurationRecord)))]
pub async fn add_configuration(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path(id): Path<i64>,
    ApiJson(c): ApiJson<NewConfiguration>,
) -> ApiResult<(StatusCode, Json<ConfigurationRecord>)> {
    Ok((
        StatusCode::CREATED,
        Json(st.app.add_configuration(&g, id, c).await?),
    ))
}

/// List a world's configurations with their layouts.
#[utoipa::path(get, path = "/api/v1/worlds/{id}/configurations", tag = "worlds", params(("id" = i64, Path)),
    responses((status = 200, body = Vec<ConfigurationRecord>)))]
pub async fn list_configurations(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<Vec<ConfigurationRecord>>> {
    Ok(Json(st.app.list_configurations(id).await?))
}

/// Read one configuration.
#[utoipa::path(get, path = "/api/v1/configurations/{id}", tag = "worlds", params(("id" = i64, Path)),
    responses((status = 200, body = ConfigurationRecord)))]
pub async fn get_configuration(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<ConfigurationRecord>> {
    Ok(Json(st.app.get_configuration(id).await?))
}

/// Add an item type to the catalogue.
#[utoipa::path(post, path = "/api/v1/items", tag = "worlds", request_body = NewItem, security(("admin" = [])),
    responses((status = 201, body = ItemRecord)))]
pub async fn create_item(
    State(st): State<AppState>,
    Admin(g): Admin,
    ApiJson(i): ApiJson<NewItem>,
) -> ApiResult<(StatusCode, Json<ItemRecord>)> {
    Ok((StatusCode::CREATED, Json(st.app.create_item(&g, i).await?)))
}

/// List the item catalogue.
#[utoipa::path(get, path = "/api/v1/items", tag = "worlds", params(PageQuery),
    responses((status = 200, body = Paged<ItemRecord>)))]
pub async fn list_items(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<ItemRecord>>> {
    Ok(Json(st.app.list_items(q.page()?).await?))
}
