//! The Eq. 5.1 placement answer and execution plans (Alg. 3/4) over HTTP: handlers over
//! `crate::app::placement`, which serves what `spat_core::learn::grounding` computes.

use super::AppState;
use super::error::{ApiJson, ApiResult};
use crate::app::placement::{PlaceRequest, PlaceResponse, PlanQuery, PlanRequest, PlanView};
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::routing::{get, post};
use utoipa::OpenApi;

/// Where should the robot put this item? (Eq. 5.1)
#[utoipa::path(post, path = "/api/v1/tasks/{id}/place", tag = "templates", params(("id" = i64, Path)),
    request_body = PlaceRequest,
    responses((status = 200, body = PlaceResponse)))]
pub async fn place(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    ApiJson(r): ApiJson<PlaceRequest>,
) -> ApiResult<Json<PlaceResponse>> {
    Ok(Json(st.app.place(id, r).await?))
}

/// The execution order (Alg. 3 greedy or Alg. 4 optimal) with cost and fallback flag.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/plan", tag = "templates", params(("id" = i64, Path), PlanQuery),
    responses((status = 200, body = PlanView)))]
pub async fn get_plan(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<PlanQuery>,
) -> ApiResult<Json<PlanView>> {
    Ok(Json(st.app.plan(id, q.into()).await?))
}

/// The execution order grounded in a configuration or the robot's own layout.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/plan", tag = "templates", params(("id" = i64, Path)),
    request_body = PlanRequest,
    responses((status = 200, body = PlanView)))]
pub async fn post_plan(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    ApiJson(r): ApiJson<PlanRequest>,
) -> ApiResult<Json<PlanView>> {
    Ok(Json(st.app.plan(id, r).await?))
}

#[derive(OpenApi)]
#[openapi(paths(place, get_plan, post_plan))]
pub struct PlacementApi;

/// Routes of the placement and plan endpoints.
pub fn routes() -> axum::Router<AppState> {
    axum::Router::new()
        .route("/api/v1/tasks/{id}/place", post(place))
        .route("/api/v1/tasks/{id}/plan", get(get_plan).post(post_plan))
}
