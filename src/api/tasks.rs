//! Tasks, crowd sessions, placements and bulk import (thesis §5.3.1): HTTP handlers over
//! `crate::app::tasks`.

use super::error::{ApiError, ApiJson, ApiResult, parse_json, read_body};
use super::support::{PageQuery, Paged, idempotency_key};
use super::templates::{FormatQuery, csv_response, wants_csv};
use super::{Admin, AppState, Bearer, ClientAddr};
use crate::app::tasks::{
    Completion, ImportSessionInput, NewTask, PlacementInput, SessionView, StartedSession,
    TaskPatch, TaskPlacement, TaskView,
};
use crate::app::validate;
use crate::store::{ImportOutcome, PlacementRecord};
use axum::Json;
use axum::extract::{Path, Query, Request, State};
use axum::http::StatusCode;

/// 201 when the call stored something, 200 when it replayed a stored result.
pub(super) fn created_or_ok(created: bool) -> StatusCode {
    if created {
        StatusCode::CREATED
    } else {
        StatusCode::OK
    }
}

/// Create a task over a world's configurations.
#[utoipa::path(post, path = "/api/v1/tasks", tag = "tasks", request_body = NewTask, security(("admin" = [])),
    responses((status = 201, body = TaskView)))]
pub async fn create_task(
    State(st): State<AppState>,
    Admin(g): Admin,
    ApiJson(t): ApiJson<NewTask>,
) -> ApiResult<(StatusCode, Json<TaskView>)> {
    Ok((StatusCode::CREATED, Json(st.app.create_task(&g, t).await?)))
}

/// List tasks with their counts.
#[utoipa::path(get, path = "/api/v1/tasks", tag = "tasks", params(PageQuery),
    responses((status = 200, body = Paged<TaskView>)))]
pub async fn list_tasks(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<TaskView>>> {
    Ok(Json(st.app.list_tasks(q.page()?).await?))
}

/// Read a task.
#[utoipa::path(get, path = "/api/v1/tasks/{id}", tag = "tasks", params(("id" = i64, Path)),
    responses((status = 200, body = TaskView)))]
pub async fn get_task(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<TaskView>> {
    Ok(Json(st.app.get_task(id).await?))
}

/// Change a task's learning parameters (any subset; the others stay) and/or its public
/// flag (admin). New parameters make the next retrain train a new version even without
/// new placements.
#[utoipa::path(patch, path = "/api/v1/tasks/{id}", tag = "tasks", params(("id" = i64, Path)),
    request_body(content = TaskPatch, example = json!({"params": {"seed": 7, "k_method": "thesis_cv"}, "public": true})),
    security(("admin" = [])),
    responses((status = 200, body = TaskView)))]
pub async fn patch_task(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path(id): Path<i64>,
    ApiJson(p): ApiJson<TaskPatch>,
) -> ApiResult<Json<TaskView>> {
    Ok(Json(st.app.patch_task(&g, id, p).await?))
}

/// Routes of the task endpoints that are not in the main route list.
pub fn routes() -> axum::Router<AppState> {
    axum::Router::new().route("/api/v1/tasks/{id}", axum::routing::patch(patch_task))
}

/// Delete a task and its demonstrations.
#[utoipa::path(delete, path = "/api/v1/tasks/{id}", tag = "tasks", params(("id" = i64, Path)),
    security(("admin" = [])), responses((status = 204)))]
pub async fn delete_task(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path(id): Path<i64>,
) -> ApiResult<StatusCode> {
    st.app.delete_task(&g, id).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// Every placement of a task with its session's configuration. As CSV (`?format=csv` or
/// `Accept: text/csv`): one row per placement, pose in the surface frame.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/placements", tag = "tasks", params(("id" = i64, Path), FormatQuery),
    responses((status = 200, description = "the placements, as JSON or CSV",
        content((Vec<TaskPlacement> = "application/json"), (String = "text/csv")))))]
pub async fn task_placements(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(f): Query<FormatQuery>,
    headers: axum::http::HeaderMap,
) -> ApiResult<axum::response::Response> {
    use axum::response::IntoResponse;
    let rows = st.app.task_placements(id).await?;
    Ok(if wants_csv(&headers, &f) {
        csv_response(crate::app::export::placements_csv(&rows))
    } else {
        Json(rows).into_response()
    })
}

/// Start a crowd session: the server assigns one of the task's world configurations at random.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/sessions", tag = "crowd", params(("id" = i64, Path)),
    responses((status = 201, body = StartedSession)))]
pub async fn start_session(
    State(st): State<AppState>,
    ClientAddr(client): ClientAddr,
    Path(id): Path<i64>,
) -> ApiResult<(StatusCode, Json<StartedSession>)> {
    if !st.session_limiter.check(&format!("start:{client}")) {
        return Err(ApiError::too_many(
            "too many sessions started from this address; retry later",
        ));
    }
    Ok((StatusCode::CREATED, Json(st.app.start_session(id).await?)))
}

/// Read a crowd session (needs the session token, or the admin's).
#[utoipa::path(get, path = "/api/v1/sessions/{id}", tag = "crowd", params(("id" = i64, Path)),
    security(("session" = [])),
    responses((status = 200, body = SessionView)))]
pub async fn get_session(
    State(st): State<AppState>,
    token: Bearer,
    Path(id): Path<i64>,
) -> ApiResult<Json<SessionView>> {
    Ok(Json(st.app.get_session(token.as_deref(), id).await?))
}

/// Store a placement (needs the session token). Idempotent on (session, seq).
#[utoipa::path(post, path = "/api/v1/sessions/{id}/placements", tag = "crowd", params(("id" = i64, Path)),
    request_body = PlacementInput, security(("session" = [])),
    responses((status = 201, body = PlacementRecord, description = "stored"),
        (status = 200, body = PlacementRecord, description = "a retry: the placement stored before")))]
pub async fn post_placement(
    State(st): State<AppState>,
    ClientAddr(client): ClientAddr,
    token: Bearer,
    Path(id): Path<i64>,
    ApiJson(p): ApiJson<PlacementInput>,
) -> ApiResult<(StatusCode, Json<PlacementRecord>)> {
    st.app.authorize_session(token.as_deref(), id).await?;
    if !st.placement_limiter.check(&format!("s:{id}"))
        || !st.placement_limiter.check(&format!("c:{client}"))
    {
        return Err(ApiError::too_many(
            "too many placements; slow down and retry",
        ));
    }
    let posted = st.app.post_placement(token.as_deref(), id, p).await?;
    Ok((created_or_ok(posted.created), Json(posted.placement)))
}

/// Complete a session once every item is placed (needs the session token).
#[utoipa::path(post, path = "/api/v1/sessions/{id}/complete", tag = "crowd", params(("id" = i64, Path)),
    security(("session" = [])),
    responses((status = 200, body = Completion)))]
pub async fn complete_session(
    State(st): State<AppState>,
    token: Bearer,
    Path(id): Path<i64>,
) -> ApiResult<Json<Completion>> {
    Ok(Json(st.app.complete_session(token.as_deref(), id).await?))
}

/// Bulk import of demonstrations (admin): a JSON array of sessions, or NDJSON with one
/// session per line. All are validated and stored in one transaction, or none is.
/// An `Idempotency-Key` header makes a retry return the first outcome.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/import", tag = "tasks", params(("id" = i64, Path),
        ("Idempotency-Key" = Option<String>, Header, description = "retries with the same key do not duplicate")),
    request_body(content = Vec<ImportSessionInput>, content_type = "application/json", description = "a JSON array of sessions, or NDJSON (Content-Type: application/x-ndjson) with one session per line"),
    security(("admin" = [])),
    responses((status = 201, body = ImportOutcome), (status = 200, body = ImportOutcome, description = "replayed")))]
pub async fn import(
    State(st): State<AppState>,
    Admin(g): Admin,
    token: Bearer,
    Path(id): Path<i64>,
    req: Request,
) -> ApiResult<(StatusCode, Json<ImportOutcome>)> {
    let raw_key = idempotency_key(req.headers()).map(<[u8]>::to_vec);
    // A malformed key is refused before the body is read.
    validate::idempotency_key(raw_key.as_deref())?;
    let ndjson = req
        .headers()
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| {
            v.starts_with("application/x-ndjson") || v.starts_with("application/ndjson")
        });
    let body = read_body(req, &()).await?;
    let sessions: Vec<ImportSessionInput> = if ndjson {
        let text = std::str::from_utf8(&body)
            .map_err(|_| ApiError::bad_request("the body is not UTF-8"))?;
        let mut out = Vec::new();
        for (n, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            out.push(parse_json(line.as_bytes()).map_err(|e| {
                let f = e.field.clone().unwrap_or_default();
                ApiError {
                    detail: format!("line {}: {}", n + 1, e.detail),
                    field: Some(format!("[{n}]{f}")),
                    ..e
                }
            })?);
        }
        out
    } else {
        parse_json(&body)?
    };
    let outcome = st
        .app
        .import(&g, id, token.as_deref(), raw_key.as_deref(), sessions)
        .await?;
    Ok((created_or_ok(!outcome.replayed), Json(outcome)))
}
