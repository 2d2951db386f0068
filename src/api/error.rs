//! The error type of the HTTP API, rendered as RFC 9457 `application/problem+json`:
//! [`AppError`]s of the application layer and the failures of HTTP itself (bodies that are
//! not JSON, too large, malformed; rate limits).

use crate::app::AppError;
use crate::store::StoreError;
use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// An RFC 9457 problem document.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct Problem {
    /// A URI naming the problem type.
    #[serde(rename = "type")]
    pub problem_type: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    /// The request field the problem is about, as a JSON pointer-like path, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// The request's id (`X-Request-Id`), to quote when reporting a problem.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub request_id: Option<String>,
}

tokio::task_local! {
    /// The id of the request being served (set by the request-id layer in `api/mod.rs`).
    pub static REQUEST_ID: String;
}

/// The id of the request being served, if any.
pub fn current_request_id() -> Option<String> {
    REQUEST_ID.try_with(Clone::clone).ok()
}

/// Why a request failed.
#[derive(Debug)]
pub struct ApiError {
    pub status: StatusCode,
    pub kind: &'static str,
    pub detail: String,
    pub field: Option<String>,
}

pub type ApiResult<T> = Result<T, ApiError>;

impl ApiError {
    pub fn new(status: StatusCode, kind: &'static str, detail: impl Into<String>) -> ApiError {
        ApiError {
            status,
            kind,
            detail: detail.into(),
            field: None,
        }
    }
    /// 422: a field holds a value outside what it may hold.
    pub fn invalid(field: impl Into<String>, detail: impl Into<String>) -> ApiError {
        ApiError {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            kind: "invalid-field",
            detail: detail.into(),
            field: Some(field.into()),
        }
    }
    pub fn bad_request(detail: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::BAD_REQUEST, "bad-request", detail)
    }
    pub fn not_found(detail: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::NOT_FOUND, "not-found", detail)
    }
    pub fn conflict(detail: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::CONFLICT, "conflict", detail)
    }
    pub fn unauthorized(detail: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::UNAUTHORIZED, "unauthorized", detail)
    }
    pub fn too_many(detail: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::TOO_MANY_REQUESTS, "rate-limited", detail)
    }
    pub fn internal(detail: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, "internal", detail)
    }
    pub fn with_field(mut self, field: impl Into<String>) -> ApiError {
        self.field = Some(field.into());
        self
    }

    pub fn problem(&self) -> Problem {
        Problem {
            problem_type: format!("https://spat.dev/problems/{}", self.kind),
            title: self
                .status
                .canonical_reason()
                .unwrap_or("Error")
                .to_string(),
            status: self.status.as_u16(),
            detail: self.detail.clone(),
            field: self.field.clone(),
            request_id: current_request_id(),
        }
    }
}

/// Renders a problem document with the given status.
pub fn problem_response(status: StatusCode, problem: &Problem) -> Response {
    let body = serde_json::to_vec(problem).unwrap_or_default();
    let mut res = (status, body).into_response();
    res.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/problem+json"),
    );
    res
}

impl IntoResponse for ApiError {
    fn into_response(mut self) -> Response {
        let request_id = current_request_id().unwrap_or_default();
        if self.status == StatusCode::INTERNAL_SERVER_ERROR {
            // The cause goes to the log; the client gets only the id to quote.
            tracing::error!(request_id = %request_id, detail = %self.detail, "internal error");
            self.detail =
                format!("internal error; quote request id {request_id:?} when reporting it");
        } else if self.status.is_server_error() {
            tracing::warn!(request_id = %request_id, detail = %self.detail, "request failed");
        }
        let mut res = problem_response(self.status, &self.problem());
        if self.status == StatusCode::SERVICE_UNAVAILABLE {
            // The store's timeouts are short, so a retry after a second is reasonable.
            res.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
        }
        res
    }
}

impl From<AppError> for ApiError {
    fn from(e: AppError) -> Self {
        use StatusCode as S;
        match e {
            AppError::NotFound(d) => ApiError::not_found(d),
            AppError::Invalid { field, detail } => ApiError::invalid(field, detail),
            AppError::Unprocessable { kind, detail } => {
                ApiError::new(S::UNPROCESSABLE_ENTITY, kind, detail)
            }
            AppError::BadRequest(d) => ApiError::bad_request(d),
            AppError::Conflict(d) => ApiError::conflict(d),
            AppError::Unauthorized(d) => ApiError::unauthorized(d),
            AppError::Forbidden(d) => ApiError::new(S::FORBIDDEN, "forbidden", d),
            AppError::TooLarge(d) => ApiError::new(S::PAYLOAD_TOO_LARGE, "body-too-large", d),
            AppError::Unavailable { kind, detail } => {
                ApiError::new(S::SERVICE_UNAVAILABLE, kind, detail)
            }
            AppError::Internal(d) => ApiError::internal(d),
        }
    }
}

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> Self {
        AppError::from(e).into()
    }
}

/// A JSON body whose every failure (wrong content type, too large, malformed, wrong types,
/// numbers out of range) is a problem+json 4xx.
pub struct ApiJson<T>(pub T);

impl<S, T> FromRequest<S> for ApiJson<T>
where
    S: Send + Sync,
    T: DeserializeOwned,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        let json_type = req
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .map(|v| {
                let v = v
                    .split(';')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_ascii_lowercase();
                v == "application/json" || v.ends_with("+json")
            })
            .unwrap_or(false);
        if !json_type {
            return Err(ApiError::new(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "unsupported-media-type",
                "the body must be JSON (Content-Type: application/json)",
            ));
        }
        let bytes = read_body(req, state).await?;
        parse_json(&bytes).map(ApiJson)
    }
}

/// Reads the whole body, mapping a too-large body to 413.
pub async fn read_body<S: Send + Sync>(req: Request, state: &S) -> ApiResult<Bytes> {
    Bytes::from_request(req, state).await.map_err(|e| {
        let status = e.status();
        if status == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::new(
                status,
                "body-too-large",
                "the request body exceeds the size limit",
            )
        } else {
            ApiError::bad_request(format!("the request body could not be read: {e}"))
        }
    })
}

/// Parses JSON, naming the position and reason of the first error.
pub fn parse_json<T: DeserializeOwned>(bytes: &[u8]) -> ApiResult<T> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(ApiError::bad_request("the request body is empty"));
    }
    serde_json::from_slice(bytes).map_err(|e| {
        let kind = if e.is_data() {
            "invalid-field"
        } else {
            "malformed-json"
        };
        let status = if e.is_data() {
            StatusCode::UNPROCESSABLE_ENTITY
        } else {
            StatusCode::BAD_REQUEST
        };
        let mut err = ApiError::new(status, kind, e.to_string());
        if let Some(field) = field_of(&e.to_string()) {
            err.field = Some(field);
        }
        err
    })
}

/// Pulls the field name out of serde's "missing field `x`" / "unknown field `x`" messages.
fn field_of(msg: &str) -> Option<String> {
    let start = msg.find('`')?;
    let rest = &msg[start + 1..];
    let end = rest.find('`')?;
    Some(rest[..end].to_string())
}
