//! The Eq. 5.1 placement answer and execution plans (Alg. 3/4) over HTTP: handlers over
//! `crate::app::placement`, which serves what `spat_core::learn::grounding` computes.

use super::AppState;
use super::error::{ApiJson, ApiResult};
use super::templates::{FormatQuery, csv_response, wants_csv};
use crate::app::placement::{PlaceRequest, PlaceResponse, PlanQuery, PlanRequest, PlanView};
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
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

/// A plan as JSON, or its steps as CSV when asked.
fn plan_response(p: PlanView, csv: bool) -> Response {
    if csv {
        csv_response(crate::app::export::plan_csv(&p))
    } else {
        Json(p).into_response()
    }
}

/// The execution order (Alg. 3 greedy or Alg. 4 optimal) with cost and fallback flag. As
/// CSV (`?format=csv` or `Accept: text/csv`): one row per step.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/plan", tag = "templates", params(("id" = i64, Path), PlanQuery, FormatQuery),
    responses((status = 200, description = "the plan, or its steps as CSV",
        content((PlanView = "application/json"), (String = "text/csv")))))]
pub async fn get_plan(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<PlanQuery>,
    Query(f): Query<FormatQuery>,
    headers: HeaderMap,
) -> ApiResult<Response> {
    let csv = wants_csv(&headers, &f);
    Ok(plan_response(st.app.plan(id, q.into()).await?, csv))
}

/// The execution order grounded in a configuration or the robot's own layout.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/plan", tag = "templates", params(("id" = i64, Path), FormatQuery),
    request_body = PlanRequest,
    responses((status = 200, description = "the plan, or its steps as CSV",
        content((PlanView = "application/json"), (String = "text/csv")))))]
pub async fn post_plan(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(f): Query<FormatQuery>,
    headers: HeaderMap,
    ApiJson(r): ApiJson<PlanRequest>,
) -> ApiResult<Response> {
    let csv = wants_csv(&headers, &f);
    Ok(plan_response(st.app.plan(id, r).await?, csv))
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
