//! A whole sweep in one request, and the NDJSON bulk upload of a robot's history: HTTP
//! handlers over `crate::app::sweeps` (thesis Ch. 7 snapshots, Ch. 3's point that fewer,
//! larger messages are cheaper).

use super::error::{ApiError, ApiJson, ApiResult, Problem};
use super::support::idempotency_key;
use super::tasks::created_or_ok;
use super::{AppState, Bearer};
use crate::app::sweeps::{BulkLine, BulkResult, SweepInput, SweepResult};
use axum::Json;
use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, Path, State};
use axum::http::{HeaderMap, StatusCode};
use axum::routing::post;
use utoipa::OpenApi;

/// Largest bulk upload body (bytes); larger histories go in several uploads.
pub const BULK_BODY_LIMIT: usize = 256 << 20;

#[derive(OpenApi)]
#[openapi(paths(post_sweep, post_bulk))]
pub struct SweepsApi;

/// Routes of the sweep and bulk endpoints.
pub fn routes() -> axum::Router<AppState> {
    axum::Router::new()
        .route("/api/v1/environments/{id}/sweeps", post(post_sweep))
        .route(
            "/api/v1/environments/{id}/snapshots/bulk",
            post(post_bulk).layer(DefaultBodyLimit::max(BULK_BODY_LIMIT)),
        )
}

/// Post a sweep (robot token): one time, many surfaces with the items seen on each
/// (empty lists for surfaces seen empty), stored and applied in one transaction.
#[utoipa::path(post, path = "/api/v1/environments/{id}/sweeps", tag = "environments",
    params(("id" = i64, Path), ("Idempotency-Key" = Option<String>, Header, description = "retries with the same key do not duplicate")),
    request_body = SweepInput, security(("robot" = [])),
    responses((status = 201, body = SweepResult), (status = 200, body = SweepResult, description = "replayed"),
        (status = "4XX", body = Problem)))]
pub async fn post_sweep(
    State(st): State<AppState>,
    token: Bearer,
    headers: HeaderMap,
    Path(id): Path<i64>,
    ApiJson(s): ApiJson<SweepInput>,
) -> ApiResult<(StatusCode, Json<SweepResult>)> {
    let r = st
        .app
        .ingest_sweep(token.as_deref(), id, idempotency_key(&headers), s)
        .await?;
    Ok((created_or_ok(r.created), Json(r)))
}

/// Upload a robot's history (robot token) as NDJSON: one snapshot object per line
/// (`surface`, `observed_at`, `items`, optional `idempotency_key`), applied in order in
/// batched transactions. A bad line refuses the upload from that line on.
#[utoipa::path(post, path = "/api/v1/environments/{id}/snapshots/bulk", tag = "environments",
    params(("id" = i64, Path)),
    request_body(content = String, content_type = "application/x-ndjson", description = "one BulkLine per line"),
    security(("robot" = [])),
    responses((status = 200, body = BulkResult), (status = "4XX", body = Problem)))]
pub async fn post_bulk(
    State(st): State<AppState>,
    token: Bearer,
    Path(id): Path<i64>,
    body: Bytes,
) -> ApiResult<Json<BulkResult>> {
    let text = std::str::from_utf8(&body)
        .map_err(|_| ApiError::bad_request("the body is not UTF-8 text"))?;
    let mut lines = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let l: BulkLine = serde_json::from_str(line)
            .map_err(|e| ApiError::bad_request(format!("line {}: {e}", n + 1)))?;
        lines.push(l);
    }
    Ok(Json(st.app.ingest_bulk(token.as_deref(), id, lines).await?))
}
