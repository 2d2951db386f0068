//! Serving learned templates (thesis Ch. 5–6): versioned templates with ETags, their
//! datasets, forced retrains and job records. HTTP handlers over `crate::app::templates`.

use super::error::ApiResult;
use super::error::parse_json;
use super::support::{PageQuery, Paged};
use super::{Admin, AppState};
use crate::app::template_diff::{DiffQuery, TemplateDiff};
use crate::app::templates::{
    Rendered, TemplateQuery, TemplateView, TrainRequest, VersionQuery, VersionSummary,
};
use crate::store::JobRecord;
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::Deserialize;
use utoipa::{IntoParams, OpenApi, ToSchema};

/// True when `If-None-Match` names `etag` (or `*`).
fn not_modified(headers: &HeaderMap, etag: &str) -> bool {
    headers
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.split(',').any(|t| t.trim() == etag || t.trim() == "*"))
}

/// A JSON body with its `ETag`, or 304 when the client holds it already.
fn json_with_etag(r: &Rendered, headers: &HeaderMap) -> Response {
    let mut res = if not_modified(headers, &r.etag) {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        ([(header::CONTENT_TYPE, "application/json")], r.json.clone()).into_response()
    };
    if let Ok(v) = HeaderValue::from_str(&r.etag) {
        res.headers_mut().insert(header::ETAG, v);
    }
    res
}

/// `?format=`: `csv` answers as CSV (as `Accept: text/csv` does); default JSON.
#[derive(Debug, Default, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct FormatQuery {
    /// `json` (default) or `csv` (same as `Accept: text/csv`).
    pub format: Option<Format>,
}

/// The format of an export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    Json,
    Csv,
}

/// Whether the request asks for CSV: `?format=csv`, or `Accept: text/csv` without
/// `?format=json`.
pub(super) fn wants_csv(headers: &HeaderMap, q: &FormatQuery) -> bool {
    match q.format {
        Some(f) => f == Format::Csv,
        None => headers
            .get_all(header::ACCEPT)
            .iter()
            .filter_map(|v| v.to_str().ok())
            .any(|v| v.split(',').any(|t| t.trim().starts_with("text/csv"))),
    }
}

/// A CSV body.
pub(super) fn csv_response(body: String) -> Response {
    ([(header::CONTENT_TYPE, "text/csv; charset=utf-8")], body).into_response()
}

/// The newest template of a task (or `?version=N`), with `ETag`; honours `If-None-Match`.
/// As CSV (`?format=csv` or `Accept: text/csv`): one row per model with π, ψ, Φ,
/// validity, K, the cluster's mean and covariance.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template", tag = "templates",
    params(("id" = i64, Path), TemplateQuery, FormatQuery),
    responses((status = 200, description = "the template (JSON), or its models as CSV",
            content((TemplateView = "application/json"), (String = "text/csv"))),
        (status = 304, description = "not modified")))]
pub async fn get_template(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<TemplateQuery>,
    Query(f): Query<FormatQuery>,
    headers: HeaderMap,
) -> ApiResult<Response> {
    if wants_csv(&headers, &f) {
        return Ok(csv_response(st.app.template_csv(id, q).await?));
    }
    let rendered = st.app.template(id, q).await?;
    Ok(json_with_etag(&rendered, &headers))
}

/// What changed between two versions (default: the newest and the one before): the
/// parameters, hypotheses added and removed, hypotheses re-ranked or with another π, Φ,
/// K or validity, and both default plans step by step.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template/diff", tag = "templates",
    params(("id" = i64, Path), DiffQuery),
    responses((status = 200, body = TemplateDiff)))]
pub async fn get_diff(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<DiffQuery>,
) -> ApiResult<Json<TemplateDiff>> {
    Ok(Json(st.app.template_diff(id, q).await?))
}

/// Every template version of a task, newest first.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template/versions", tag = "templates", params(("id" = i64, Path)),
    responses((status = 200, body = Vec<VersionSummary>)))]
pub async fn list_versions(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<Vec<VersionSummary>>> {
    Ok(Json(st.app.template_versions(id).await?))
}

/// The datasets of Alg. 2 behind a version, for plotting: points (x, y, θ in the reference
/// frame), before flags, hard cluster labels, the components of the fit, and the pruned
/// datasets. As CSV: one row per point (dataset, pose, before flag, session, label, K).
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template/datasets", tag = "templates",
    params(("id" = i64, Path), VersionQuery, FormatQuery),
    responses((status = 200, description = "`{datasets: [FittedDataset], pruned: [Dataset]}`, or one CSV row per point",
        content((Object = "application/json"), (String = "text/csv")))))]
pub async fn get_datasets(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<VersionQuery>,
    Query(f): Query<FormatQuery>,
    headers: HeaderMap,
) -> ApiResult<Response> {
    let rendered = st.app.template_datasets(id, q).await?;
    if wants_csv(&headers, &f) {
        return Ok(csv_response(crate::app::export::datasets_csv(
            &rendered.json,
        )?));
    }
    Ok(json_with_etag(&rendered, &headers))
}

/// Force a retrain now (admin or researcher). A pending retrain of the task is brought
/// forward. An optional body sets parameters for this one version; a new version is
/// trained whenever the parameters differ from the newest version's, even without new
/// placements (otherwise the job reports `up_to_date`).
#[utoipa::path(post, path = "/api/v1/tasks/{id}/train", tag = "templates", params(("id" = i64, Path)),
    request_body(content = Option<TrainRequest>, description = "optional: parameters for this one version, e.g. another seed or K method",
        example = json!({"params": {"seed": 7, "k_method": "thesis_cv"}})),
    security(("admin" = [])),
    responses((status = 202, body = JobRecord)))]
pub async fn train(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path(id): Path<i64>,
    body: axum::body::Bytes,
) -> ApiResult<(StatusCode, Json<JobRecord>)> {
    // The body is optional: none (or only whitespace) trains with the task's parameters.
    let req: Option<TrainRequest> = if body.iter().all(|b| b.is_ascii_whitespace()) {
        None
    } else {
        Some(parse_json(&body)?)
    };
    Ok((StatusCode::ACCEPTED, Json(st.app.train(&g, id, req).await?)))
}

/// A job: state, attempts, lease, progress, outcome.
#[utoipa::path(get, path = "/api/v1/jobs/{id}", tag = "templates", params(("id" = i64, Path)),
    responses((status = 200, body = JobRecord)))]
pub async fn get_job(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<JobRecord>> {
    Ok(Json(st.app.get_job(id).await?))
}

/// Jobs of a task, newest first.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/jobs", tag = "templates", params(("id" = i64, Path), PageQuery),
    responses((status = 200, body = Paged<JobRecord>)))]
pub async fn list_jobs(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<JobRecord>>> {
    let page = q.page()?;
    Ok(Json(st.app.list_jobs(id, page).await?))
}

#[derive(OpenApi)]
#[openapi(
    paths(
        get_template,
        list_versions,
        get_datasets,
        train,
        get_job,
        list_jobs,
        get_diff
    ),
    components(schemas(Format))
)]
pub struct TemplatesApi;

/// Routes of the template endpoints.
pub fn routes() -> axum::Router<AppState> {
    axum::Router::new()
        .route("/api/v1/tasks/{id}/template", get(get_template))
        .route("/api/v1/tasks/{id}/template/versions", get(list_versions))
        .route("/api/v1/tasks/{id}/template/diff", get(get_diff))
        .route("/api/v1/tasks/{id}/template/datasets", get(get_datasets))
        .route("/api/v1/tasks/{id}/train", post(train))
        .route("/api/v1/tasks/{id}/jobs", get(list_jobs))
        .route("/api/v1/jobs/{id}", get(get_job))
}
