//! Pinned hypotheses (thesis §8.3) over HTTP: handlers over `crate::app::templates`.

use super::error::{ApiJson, ApiResult};
use super::{Admin, AppState};
use crate::app::templates::PinInput;
use crate::store::Pin;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::routing::{get, put};
use utoipa::OpenApi;

/// Pin the hypothesis plans and placement answers use for an item (admin).
#[utoipa::path(put, path = "/api/v1/tasks/{id}/pins/{item}", tag = "templates",
    params(("id" = i64, Path), ("item" = String, Path)), request_body = PinInput, security(("admin" = [])),
    responses((status = 200, body = Pin)))]
pub async fn put_pin(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path((id, item)): Path<(i64, String)>,
    ApiJson(p): ApiJson<PinInput>,
) -> ApiResult<Json<Pin>> {
    Ok(Json(st.app.put_pin(&g, id, item, p).await?))
}

/// Remove a pin (admin).
#[utoipa::path(delete, path = "/api/v1/tasks/{id}/pins/{item}", tag = "templates",
    params(("id" = i64, Path), ("item" = String, Path)), security(("admin" = [])),
    responses((status = 204)))]
pub async fn delete_pin(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path((id, item)): Path<(i64, String)>,
) -> ApiResult<StatusCode> {
    st.app.delete_pin(&g, id, &item).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// The pins of a task.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/pins", tag = "templates", params(("id" = i64, Path)),
    responses((status = 200, body = Vec<Pin>)))]
pub async fn list_pins(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<Vec<Pin>>> {
    Ok(Json(st.app.list_pins(id).await?))
}

#[derive(OpenApi)]
#[openapi(paths(put_pin, delete_pin, list_pins))]
pub struct PinsApi;

/// Routes of the pin endpoints.
pub fn routes() -> axum::Router<AppState> {
    axum::Router::new()
        .route("/api/v1/tasks/{id}/pins", get(list_pins))
        .route(
            "/api/v1/tasks/{id}/pins/{item}",
            put(put_pin).delete(delete_pin),
        )
}
