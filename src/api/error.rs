//! The error type of the HTTP API, rendered as RFC 9457 `application/problem+json`:
//! [`AppError`]s of the application layer and the failures of HTTP itself (bodies that are
//! not JSON, too large, malformed; rate limits).

use crate::app::AppError;
use crate::app::error::pointer;
use crate::store::StoreError;
use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::de::DeserializeOwned;

/// The RFC 9457 problem document, shared with every transport (`app/error.rs`).
pub use crate::app::error::Problem;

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

    /// The problem document; `field` as a JSON pointer whatever form it was given in.
    pub fn problem(&self) -> Problem {
        let mut p = Problem::new(self.kind, self.status.as_u16(), self.detail.clone());
        if let Some(f) = &self.field {
            p = p.with_field(f);
        }
        p.request_id = current_request_id();
        p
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
    /// The status, type and field come from the application's own mapping
    /// ([`AppError::problem`]), so REST and rosbridge present an error alike.
    fn from(e: AppError) -> Self {
        let (kind, status) = e.kind_and_status();
        ApiError {
            status: StatusCode::from_u16(status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR),
            kind,
            detail: e.detail().to_string(),
            field: match &e {
                AppError::Invalid { field, .. } => Some(pointer(field)),
                _ => None,
            },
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

/// Parses JSON, naming the position and reason of the first error; a value of the wrong
/// shape names its field as a JSON pointer (`/rooms/0/surface/1/position/x`).
pub fn parse_json<T: DeserializeOwned>(bytes: &[u8]) -> ApiResult<T> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(ApiError::bad_request("the request body is empty"));
    }
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = json_pointer(e.path());
        decode_error(path, e.into_inner())
    })?;
    // Trailing characters after the value are a syntax error like any other.
    de.end().map_err(|e| decode_error(String::new(), e))?;
    Ok(value)
}

/// A body that is not JSON is a 400; JSON of the wrong shape a 422 naming the field.
fn decode_error(path: String, e: serde_json::Error) -> ApiError {
    if !e.is_data() {
        return ApiError::new(StatusCode::BAD_REQUEST, "malformed-json", e.to_string());
    }
    let msg = e.to_string();
    // A missing member is reported at the object that lacks it: name the member.
    let field = match msg
        .strip_prefix("missing field `")
        .and_then(|r| r.split_once('`'))
    {
        Some((name, _)) => format!("{path}/{}", escape(name)),
        None => path,
    };
    ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid-field", msg).with_field(field)
}

/// serde's path to a value as a JSON pointer (RFC 6901).
fn json_pointer(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    path.iter()
        .filter_map(|s| match s {
            Segment::Seq { index } => Some(format!("/{index}")),
            Segment::Map { key } => Some(format!("/{}", escape(key))),
            Segment::Enum { .. } | Segment::Unknown => None,
        })
        .collect()
}

/// Escapes one pointer segment (`~` → `~0`, `/` → `~1`).
fn escape(segment: &str) -> String {
    segment.replace('~', "~0").replace('/', "~1")
}
