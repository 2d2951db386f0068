//! Object search over the API: suggestions, persistence models and curves, robot moves
//! (thesis Ch. 7): HTTP handlers over `crate::app::search`.

use super::error::{ApiJson, ApiResult, Problem};
use super::support::idempotency_key;
use super::tasks::created_or_ok;
use super::{AppState, Bearer};
use crate::app::search::{CurveQuery, ModelsQuery, ModelsView, MoveInput, MoveResult, SearchQuery};
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode};
use axum::routing::{get, post};
use axum::{Json, Router};
use spat_core::search::{Curve, Suggestion};
use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(paths(search, models, curve, post_move))]
pub struct SearchApi;

/// Routes of the search endpoints.
pub fn routes() -> Router<AppState> {
    Router::new()
        .route("/api/v1/environments/{id}/search", get(search))
        .route("/api/v1/environments/{id}/models", get(models))
        .route("/api/v1/environments/{id}/curve", get(curve))
        .route("/api/v1/environments/{id}/moves", post(post_move))
}

/// Where to look for an item: every surface ranked by the chosen strategy (thesis Eq. 7.3
/// for `tpm`), with P, μ (ms, `null` = ∞ or no model), t_{i,s} and the observation count;
/// `suggestion` is the argmax.
#[utoipa::path(get, path = "/api/v1/environments/{id}/search", tag = "search",
    params(("id" = i64, Path), SearchQuery),
    responses((status = 200, body = Suggestion)))]
pub async fn search(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<SearchQuery>,
) -> ApiResult<Json<Suggestion>> {
    Ok(Json(st.app.search(id, q).await?))
}

/// Pair models (first/last seen, presence, μ and its history) of an environment.
#[utoipa::path(get, path = "/api/v1/environments/{id}/models", tag = "search",
    params(("id" = i64, Path), ModelsQuery),
    responses((status = 200, body = ModelsView)))]
pub async fn models(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<ModelsQuery>,
) -> ApiResult<Json<ModelsView>> {
    Ok(Json(st.app.models(id, q).await?))
}

/// The persistence curve P(t) = exp(−(t − t_{i,s})/μ) of one pair over a window, as chart
/// points (thesis Fig. 7.1).
#[utoipa::path(get, path = "/api/v1/environments/{id}/curve", tag = "search",
    params(("id" = i64, Path), CurveQuery),
    responses((status = 200, body = Curve), (status = 404, body = Problem, description = "the item was never seen on the surface")))]
pub async fn curve(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<CurveQuery>,
) -> ApiResult<Json<Curve>> {
    Ok(Json(st.app.curve(id, q).await?))
}

/// Report that the robot moved an item itself (robot token): the removal time is known, so
/// μ of (item, from) is updated with the exact duration (no sampling) and the item is
/// marked present on `to`. Stored as a replayable snapshot record of kind `robot_move`.
#[utoipa::path(post, path = "/api/v1/environments/{id}/moves", tag = "search",
    params(("id" = i64, Path), ("Idempotency-Key" = Option<String>, Header, description = "retries with the same key do not duplicate")),
    request_body = MoveInput, security(("robot" = [])),
    responses((status = 201, body = MoveResult), (status = 200, body = MoveResult, description = "replayed")))]
pub async fn post_move(
    State(st): State<AppState>,
    token: Bearer,
    headers: HeaderMap,
    Path(id): Path<i64>,
    ApiJson(m): ApiJson<MoveInput>,
) -> ApiResult<(StatusCode, Json<MoveResult>)> {
    let (result, created) = st
        .app
        .robot_move(token.as_deref(), id, idempotency_key(&headers), m)
        .await?;
    Ok((created_or_ok(created), Json(result)))
}
