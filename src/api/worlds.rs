//! Worlds, world configurations and the item catalogue (thesis §4.2).

use super::error::{ApiError, ApiJson, ApiResult, finite, finite_pose, name};
use super::support::{PageQuery, Paged};
use super::{Admin, AppState};
use crate::store::{ConfigurationRecord, ItemRecord, WorldRecord};
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use spat_core::model::{Footprint, Layout};
use std::collections::HashSet;
use utoipa::ToSchema;

/// A world configuration to create: a name and the thesis's layout JSON.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct NewConfiguration {
    pub name: String,
    #[serde(flatten)]
    pub layout: Layout,
}

/// A world to create, with at least one configuration.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct NewWorld {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub configurations: Vec<NewConfiguration>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewItem {
    pub name: String,
    pub footprint: Footprint,
}

fn footprint(field: &str, f: &Footprint) -> ApiResult<()> {
    for (k, v) in [("width", f.width), ("depth", f.depth)] {
        finite(&format!("{field}.{k}"), v)?;
        if v <= 0.0 || v > 1000.0 {
            return Err(ApiError::invalid(
                format!("{field}.{k}"),
                "must be in (0, 1000] metres",
            ));
        }
    }
    Ok(())
}

/// Checks a layout: finite poses, positive footprints, names unique across the
/// configuration's surfaces and POIs (SPEC §1), at least one surface.
pub fn validate_layout(field: &str, layout: &Layout) -> ApiResult<()> {
    let mut names = HashSet::new();
    let mut surfaces = 0;
    if layout.rooms.is_empty() {
        return Err(ApiError::invalid(
            format!("{field}.rooms"),
            "a configuration needs at least one room",
        ));
    }
    for (ri, room) in layout.rooms.iter().enumerate() {
        let rf = format!("{field}.rooms[{ri}]");
        name(&format!("{rf}.name"), &room.name)?;
        finite_pose(&format!("{rf}.position"), &room.position)?;
        if let Some(f) = &room.footprint {
            footprint(&format!("{rf}.footprint"), f)?;
        }
        for (si, s) in room.surface.iter().enumerate() {
            let sf = format!("{rf}.surface[{si}]");
            name(&format!("{sf}.name"), &s.name)?;
            finite_pose(&format!("{sf}.position"), &s.position)?;
            footprint(&format!("{sf}.footprint"), &s.footprint)?;
            if !names.insert(s.name.clone()) {
                return Err(ApiError::invalid(
                    format!("{sf}.name"),
                    format!("{:?} is used twice", s.name),
                ));
            }
            surfaces += 1;
            for (pi, p) in s.poi.iter().enumerate() {
                let pf = format!("{sf}.poi[{pi}]");
                name(&format!("{pf}.name"), &p.name)?;
                name(&format!("{pf}.type"), &p.poi_type)?;
                finite_pose(&format!("{pf}.position"), &p.position)?;
                footprint(&format!("{pf}.footprint"), &p.footprint)?;
                if !names.insert(p.name.clone()) {
                    return Err(ApiError::invalid(
                        format!("{pf}.name"),
                        format!("{:?} is used twice", p.name),
                    ));
                }
            }
        }
    }
    if surfaces == 0 {
        return Err(ApiError::invalid(
            format!("{field}.rooms"),
            "a configuration needs at least one surface",
        ));
    }
    Ok(())
}

/// Create a world with its configurations.
#[utoipa::path(post, path = "/api/v1/worlds", tag = "worlds", request_body = NewWorld,
    security(("admin" = [])),
    responses((status = 201, body = WorldRecord), (status = "4XX", body = super::error::Problem)))]
pub async fn create_world(
    State(st): State<AppState>,
    _: Admin,
    ApiJson(w): ApiJson<NewWorld>,
) -> ApiResult<(StatusCode, Json<WorldRecord>)> {
    name("name", &w.name)?;
    if w.description.len() > 10_000 {
        return Err(ApiError::invalid(
            "description",
            "must be at most 10 000 bytes",
        ));
    }
    if w.configurations.is_empty() || w.configurations.len() > 1000 {
        return Err(ApiError::invalid(
            "configurations",
            "a world needs 1 to 1000 configurations",
        ));
    }
    let mut seen = HashSet::new();
    let mut configs = Vec::with_capacity(w.configurations.len());
    for (i, c) in w.configurations.iter().enumerate() {
        name(&format!("configurations[{i}].name"), &c.name)?;
        if !seen.insert(c.name.clone()) {
            return Err(ApiError::invalid(
                format!("configurations[{i}].name"),
                "is used twice",
            ));
        }
        validate_layout(&format!("configurations[{i}]"), &c.layout)?;
        configs.push((c.name.clone(), c.layout.clone()));
    }
    let rec = st
        .store
        .create_world(&w.name, &w.description, &configs)
        .await?;
    Ok((StatusCode::CREATED, Json(rec)))
}

/// List worlds.
#[utoipa::path(get, path = "/api/v1/worlds", tag = "worlds", params(PageQuery),
    responses((status = 200, body = Paged<WorldRecord>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_worlds(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<WorldRecord>>> {
    let page = q.page()?;
    let (items, total) = st.store.list_worlds(page).await?;
    Ok(Json(Paged::new(items, total, page)))
}

/// Read a world.
#[utoipa::path(get, path = "/api/v1/worlds/{id}", tag = "worlds", params(("id" = i64, Path)),
    responses((status = 200, body = WorldRecord), (status = "4XX", body = super::error::Problem)))]
pub async fn get_world(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<WorldRecord>> {
    Ok(Json(st.store.get_world(id).await?))
}

/// Delete a world, its configurations, tasks and their placements.
#[utoipa::path(delete, path = "/api/v1/worlds/{id}", tag = "worlds", params(("id" = i64, Path)),
    security(("admin" = [])),
    responses((status = 204), (status = "4XX", body = super::error::Problem)))]
pub async fn delete_world(
    State(st): State<AppState>,
    _: Admin,
    Path(id): Path<i64>,
) -> ApiResult<StatusCode> {
    st.store.delete_world(id).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// Add a configuration to a world.
#[utoipa::path(post, path = "/api/v1/worlds/{id}/configurations", tag = "worlds", params(("id" = i64, Path)),
    request_body = NewConfiguration, security(("admin" = [])),
    responses((status = 201, body = ConfigurationRecord), (status = "4XX", body = super::error::Problem)))]
pub async fn add_configuration(
    State(st): State<AppState>,
    _: Admin,
    Path(id): Path<i64>,
    ApiJson(c): ApiJson<NewConfiguration>,
) -> ApiResult<(StatusCode, Json<ConfigurationRecord>)> {
    name("name", &c.name)?;
    validate_layout("", &c.layout)?;
    let rec = st.store.add_configuration(id, &c.name, &c.layout).await?;
    Ok((StatusCode::CREATED, Json(rec)))
}

/// List a world's configurations with their layouts.
#[utoipa::path(get, path = "/api/v1/worlds/{id}/configurations", tag = "worlds", params(("id" = i64, Path)),
    responses((status = 200, body = Vec<ConfigurationRecord>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_configurations(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<Vec<ConfigurationRecord>>> {
    st.store.get_world(id).await?;
    Ok(Json(st.store.list_configurations(id).await?))
}

/// Read one configuration.
#[utoipa::path(get, path = "/api/v1/configurations/{id}", tag = "worlds", params(("id" = i64, Path)),
    responses((status = 200, body = ConfigurationRecord), (status = "4XX", body = super::error::Problem)))]
pub async fn get_configuration(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<ConfigurationRecord>> {
    Ok(Json(st.store.get_configuration(id).await?))
}

/// Add an item type to the catalogue.
#[utoipa::path(post, path = "/api/v1/items", tag = "worlds", request_body = NewItem, security(("admin" = [])),
    responses((status = 201, body = ItemRecord), (status = "4XX", body = super::error::Problem)))]
pub async fn create_item(
    State(st): State<AppState>,
    _: Admin,
    ApiJson(i): ApiJson<NewItem>,
) -> ApiResult<(StatusCode, Json<ItemRecord>)> {
    name("name", &i.name)?;
    footprint("footprint", &i.footprint)?;
    Ok((
        StatusCode::CREATED,
        Json(st.store.create_item(&i.name, i.footprint).await?),
    ))
}

/// List the item catalogue.
#[utoipa::path(get, path = "/api/v1/items", tag = "worlds", params(PageQuery),
    responses((status = 200, body = Paged<ItemRecord>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_items(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<ItemRecord>>> {
    let page = q.page()?;
    let (items, total) = st.store.list_items(page).await?;
    Ok(Json(Paged::new(items, total, page)))
}
