//! The one error type of the application layer. Transports render it (the HTTP API as
//! RFC 9457 problem+json, `src/api/error.rs`); nothing here knows about HTTP.

use crate::store::StoreError;

/// Why a use case failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AppError {
    /// The named thing does not exist.
    #[error("{0}")]
    NotFound(String),
    /// A field of the input holds a value outside what it may hold. `field` is a path into
    /// the input (`items[2].count`, `[0].placements[1].pose`; empty for the whole input).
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
