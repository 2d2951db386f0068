//! The one error type of the application layer and its one presentation: every transport
//! (the HTTP API in `src/api/error.rs`, the rosbridge transport in `src/rosbridge/`)
//! renders an [`AppError`] through [`AppError::problem`], an RFC 9457 problem document
//! whose `status` is the HTTP status the error corresponds to. Nothing here does HTTP.

use crate::store::StoreError;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Why a use case failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AppError {
    /// The named thing does not exist.
    #[error("{0}")]
    NotFound(String),
    /// A field of the input holds a value outside what it may hold. `field` is a path into
    /// the input, as a JSON pointer (`/items/2/count`) or in the dotted form
    /// (`items[2].count`, `[0].placements[1].pose`); empty for the whole input. Problems
    /// always carry it as a JSON pointer ([`pointer`]).
    #[error("{field}: {detail}")]
    Invalid { field: String, detail: String },
    /// The input is well-formed but cannot be acted on; `kind` names why (`no-plan`, or
    /// `invalid` for a rule the store enforces).
    #[error("{detail}")]
    Unprocessable { kind: &'static str, detail: String },
    /// The input could not be read at all.
    #[error("{0}")]
    BadRequest(String),
    /// The request contradicts the current state (a duplicate, an unfinished session).
    #[error("{0}")]
    Conflict(String),
    /// No credential, or one that is not valid.
    #[error("{0}")]
    Unauthorized(String),
    /// A valid credential that may not do this.
    #[error("{0}")]
    Forbidden(String),
    /// The input exceeds a size limit.
    #[error("{0}")]
    TooLarge(String),
    /// A dependency (the database) cannot answer now; `kind` names which.
    #[error("{detail}")]
    Unavailable { kind: &'static str, detail: String },
    /// A fault of the service (stored data that cannot be read).
    #[error("{0}")]
    Internal(String),
}

pub type AppResult<T> = Result<T, AppError>;

impl AppError {
    pub fn invalid(field: impl Into<String>, detail: impl Into<String>) -> AppError {
        AppError::Invalid {
            field: field.into(),
            detail: detail.into(),
        }
    }
    pub fn not_found(detail: impl Into<String>) -> AppError {
        AppError::NotFound(detail.into())
    }
    pub fn conflict(detail: impl Into<String>) -> AppError {
        AppError::Conflict(detail.into())
    }
    pub fn internal(detail: impl Into<String>) -> AppError {
        AppError::Internal(detail.into())
    }
}

impl From<StoreError> for AppError {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::NotFound(what) => AppError::NotFound(format!("{what} does not exist")),
            StoreError::Conflict(d) => AppError::Conflict(d),
            StoreError::Invalid(d) => AppError::Unprocessable {
                kind: "invalid",
                detail: d,
            },
            StoreError::Unavailable(_) => {
                tracing::warn!(error = %e, "database unavailable");
                AppError::Unavailable {
                    kind: "storage-unavailable",
                    detail: e.client_message().into_owned(),
                }
            }
            StoreError::Internal { .. } => {
                tracing::error!(error = ?e, "storage error");
                AppError::Internal(e.client_message().into_owned())
            }
        }
    }
}

/// The problem types (the last segment of a problem's `type` URI) and their statuses.
const PROBLEM_BASE: &str = "https://spat.dev/problems/";

/// An RFC 9457 problem document.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct Problem {
    /// A URI naming the problem type.
    #[serde(rename = "type")]
    pub problem_type: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    /// The request field the problem is about, as a JSON pointer (see [`pointer`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// The request's id (`X-Request-Id`), to quote when reporting a problem.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub request_id: Option<String>,
}

impl Problem {
    /// A problem of type `kind` (`invalid-field`, `not-found`, …) with an HTTP status.
    pub fn new(kind: &str, status: u16, detail: impl Into<String>) -> Problem {
        Problem {
            problem_type: format!("{PROBLEM_BASE}{kind}"),
            title: reason_phrase(status).to_string(),
            status,
            detail: detail.into(),
            field: None,
            request_id: None,
        }
    }

    /// The same problem naming a field; the path is normalised to a JSON pointer.
    pub fn with_field(mut self, field: &str) -> Problem {
        self.field = Some(pointer(field));
        self
    }

    /// The problem type's last segment (`invalid-field`).
    pub fn kind(&self) -> &str {
        self.problem_type
            .strip_prefix(PROBLEM_BASE)
            .unwrap_or(&self.problem_type)
    }
}

/// The reason phrase of the statuses problems use (RFC 9110 §15), for `title`.
pub fn reason_phrase(status: u16) -> &'static str {
    match status {
        400 => "Bad Request",
        401 => "Unauthorized",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        406 => "Not Acceptable",
        408 => "Request Timeout",
        409 => "Conflict",
        412 => "Precondition Failed",
        413 => "Payload Too Large",
        415 => "Unsupported Media Type",
        422 => "Unprocessable Entity",
        429 => "Too Many Requests",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        504 => "Gateway Timeout",
        _ => "Error",
    }
}

impl AppError {
    /// The problem type (`invalid-field`, `not-found`, …) and status of this error: the
    /// one mapping every transport renders from.
    pub fn kind_and_status(&self) -> (&'static str, u16) {
        match self {
            AppError::NotFound(_) => ("not-found", 404),
            AppError::Invalid { .. } => ("invalid-field", 422),
            AppError::Unprocessable { kind, .. } => (kind, 422),
            AppError::BadRequest(_) => ("bad-request", 400),
            AppError::Conflict(_) => ("conflict", 409),
            AppError::Unauthorized(_) => ("unauthorized", 401),
            AppError::Forbidden(_) => ("forbidden", 403),
            AppError::TooLarge(_) => ("body-too-large", 413),
            AppError::Unavailable { kind, .. } => (kind, 503),
            AppError::Internal(_) => ("internal", 500),
        }
    }

    /// The human-readable part, without the field.
    pub fn detail(&self) -> &str {
        match self {
            AppError::Invalid { detail, .. }
            | AppError::Unprocessable { detail, .. }
            | AppError::Unavailable { detail, .. } => detail,
            AppError::NotFound(d)
            | AppError::BadRequest(d)
            | AppError::Conflict(d)
            | AppError::Unauthorized(d)
            | AppError::Forbidden(d)
            | AppError::TooLarge(d)
            | AppError::Internal(d) => d,
        }
    }

    /// The problem document of this error (no request id: the transport adds its own).
    pub fn problem(&self) -> Problem {
        let (kind, status) = self.kind_and_status();
        let p = Problem::new(kind, status, self.detail());
        match self {
            AppError::Invalid { field, .. } => p.with_field(field),
            _ => p,
        }
    }
}

/// A field path as a JSON pointer (RFC 6901) into the request's input: the body's members
/// and array indices (`/rooms/0/surface/1/name`), query parameters and headers as one
/// segment named as documented (`/limit`, `/Idempotency-Key`), the empty string for the
/// whole body. NDJSON bodies count their lines from 0 like a JSON array's elements.
///
/// Accepts what the use cases write — a pointer already (`/items/2`), the dotted form
/// (`items[2].count`, `[0].placements[1].pose`), an NDJSON line prefix
/// (`line 3: surface`) — so their call sites need not change.
pub fn pointer(path: &str) -> String {
    let path = path.trim();
    if path.starts_with('/') {
        return path.to_string();
    }
    let mut segments: Vec<String> = Vec::new();
    let mut rest = path;
    if let Some(after) = rest.strip_prefix("line ")
        && let Some((n, tail)) = after.split_once(':')
        && let Ok(n) = n.trim().parse::<usize>()
    {
        segments.push(n.saturating_sub(1).to_string());
        rest = tail.trim_start();
    }
    let mut current = String::new();
    for c in rest.chars() {
        match c {
            '.' | '/' | '[' | ']' => {
                if !current.is_empty() {
                    segments.push(std::mem::take(&mut current));
                }
            }
            '~' => current.push_str("~0"),
            c => current.push(c),
        }
    }
    if !current.is_empty() {
        segments.push(current);
    }
    segments.iter().map(|s| format!("/{s}")).collect()
}

#[cfg(test)]
mod pointer_tests {
    use super::*;

    #[test]
    fn every_path_form_becomes_a_pointer() {
        for (path, want) in [
            ("", ""),
            ("name", "/name"),
            ("items[2].count", "/items/2/count"),
            ("[0].placements[1].pose", "/0/placements/1/pose"),
            ("[3]/pose/x", "/3/pose/x"),
            (
                "layout.rooms[0].surface[1].poi[2].name",
                "/layout/rooms/0/surface/1/poi/2/name",
            ),
            ("line 3: surface", "/2/surface"),
            ("line 1: items[0]", "/0/items/0"),
            ("/rooms/0/name", "/rooms/0/name"),
            ("Idempotency-Key", "/Idempotency-Key"),
            ("a~b", "/a~0b"),
        ] {
            assert_eq!(pointer(path), want, "{path}");
            assert_eq!(pointer(&pointer(path)), want, "{path} twice");
        }
    }

    #[test]
    fn problems_carry_status_type_and_pointer() {
        let p = AppError::invalid("items[1]", "is listed twice").problem();
        assert_eq!(p.status, 422);
        assert_eq!(p.problem_type, "https://spat.dev/problems/invalid-field");
        assert_eq!(p.kind(), "invalid-field");
        assert_eq!(p.title, "Unprocessable Entity");
        assert_eq!(p.field.as_deref(), Some("/items/1"));
        let p = AppError::conflict("taken").problem();
        assert_eq!((p.status, p.field.clone()), (409, None));
        assert_eq!(p.title, "Conflict");
    }
}
