//! Why a storage call failed, classified for the caller.
//!
//! The store turns every driver error into one of five kinds, so the HTTP layer can answer
//! truthfully: a database that is down, busy or read-only is [`StoreErrorKind::Unavailable`]
//! (retry later), not an internal error. The driver error is kept as the source for logs;
//! [`StoreError::client_message`] is what a client may see and never carries SQL or
//! driver text.

use std::borrow::Cow;

/// The class of a [`StoreError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StoreErrorKind {
    /// The database cannot serve now: connection refused or closed, pool acquire timeout,
    /// statement timeout, database busy or locked, database read-only. Retrying may help.
    Unavailable,
    /// The request contradicts stored data (a name in use, a sequence number reused, …).
    Conflict,
    /// A record the request names does not exist.
    NotFound,
    /// The request is not acceptable to the store (a reference to nothing, a model update
    /// that refused the input).
    Invalid,
    /// Stored data is corrupt or the database answered unexpectedly.
    Internal,
}

/// Why a storage call failed.
///
/// `Display` is for logs (it includes the driver's words); show clients
/// [`StoreError::client_message`].
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// `what` (e.g. `task 7`) does not exist.
    #[error("{0} not found")]
    NotFound(String),
    /// A conflict, described for the client.
    #[error("{0}")]
    Conflict(String),
    /// Unacceptable input, described for the client.
    #[error("{0}")]
    Invalid(String),
    /// The database cannot serve now (see [`StoreErrorKind::Unavailable`]).
    #[error("database unavailable: {0}")]
    Unavailable(#[source] sqlx::Error),
    /// Corrupt stored data or an unexpected database error.
    #[error("storage internal error: {what}")]
    Internal {
        /// What the store was doing, for logs.
        what: String,
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
}

impl StoreError {
    /// The class of this error.
    pub fn kind(&self) -> StoreErrorKind {
        match self {
            StoreError::NotFound(_) => StoreErrorKind::NotFound,
            StoreError::Conflict(_) => StoreErrorKind::Conflict,
            StoreError::Invalid(_) => StoreErrorKind::Invalid,
            StoreError::Unavailable(_) => StoreErrorKind::Unavailable,
            StoreError::Internal { .. } => StoreErrorKind::Internal,
        }
    }

    /// A message fit for a client: the store's own words for not-found, conflict and
    /// invalid input; a fixed sentence for unavailable and internal errors (no SQL, no
    /// driver text).
    pub fn client_message(&self) -> Cow<'_, str> {
        match self {
            StoreError::NotFound(what) => Cow::Owned(format!("{what} does not exist")),
            StoreError::Conflict(d) | StoreError::Invalid(d) => Cow::Borrowed(d),
            StoreError::Unavailable(_) => {
                Cow::Borrowed("the database is unavailable; retry the request later")
            }
            StoreError::Internal { .. } => Cow::Borrowed("the store could not read its data"),
        }
    }
}

impl From<sqlx::Error> for StoreError {
    fn from(e: sqlx::Error) -> Self {
        if is_unavailable(&e) {
            return StoreError::Unavailable(e);
        }
        if let sqlx::Error::Database(d) = &e
            && d.is_foreign_key_violation()
        {
            return StoreError::Invalid("a referenced record does not exist".into());
        }
        StoreError::Internal {
            what: "unexpected database error".into(),
            source: Some(Box::new(e)),
        }
    }
}

impl From<serde_json::Error> for StoreError {
    fn from(e: serde_json::Error) -> Self {
        StoreError::Internal {
            what: "stored JSON does not decode".into(),
            source: Some(Box::new(e)),
        }
    }
}

/// SQLite primary result codes meaning "cannot serve now" (sqlite.org/rescode.html): BUSY,
/// LOCKED, READONLY, CANTOPEN.
const SQLITE_UNAVAILABLE: [i64; 4] = [5, 6, 8, 14];

/// PostgreSQL SQLSTATEs meaning "cannot serve now" (postgresql.org/docs/current/errcodes-appendix.html):
/// connection exceptions (class 08), refused logins (28), insufficient resources (53),
/// operator intervention (57: shutdown, statement timeout), serialization failure and
/// deadlock (40001, 40P01), read-only transaction (25006), database gone (3D000).
fn pg_unavailable(state: &str) -> bool {
    ["08", "28", "53", "57"]
        .iter()
        .any(|c| state.starts_with(c))
        || matches!(state, "40001" | "40P01" | "25006" | "3D000")
}

fn is_unavailable(e: &sqlx::Error) -> bool {
    match e {
        sqlx::Error::Io(_)
        | sqlx::Error::Tls(_)
        | sqlx::Error::PoolTimedOut
        | sqlx::Error::PoolClosed
        | sqlx::Error::WorkerCrashed => true,
        sqlx::Error::Database(d) => {
            let Some(code) = d.code() else { return false };
            if d.try_downcast_ref::<sqlx::sqlite::SqliteError>().is_some() {
                // Extended codes carry the primary code in the low byte.
                code.parse::<i64>()
                    .is_ok_and(|c| SQLITE_UNAVAILABLE.contains(&(c & 0xff)))
            } else {
                pg_unavailable(&code)
            }
        }
        _ => false,
    }
}

/// Maps a unique-constraint violation to a conflict naming `what`; every other error is
/// classified as usual.
pub(crate) fn conflict_on_unique(e: sqlx::Error, what: impl FnOnce() -> String) -> StoreError {
    match &e {
        sqlx::Error::Database(d) if d.is_unique_violation() => StoreError::Conflict(what()),
        _ => StoreError::from(e),
    }
}

pub(crate) fn not_found(what: &str, id: impl std::fmt::Display) -> StoreError {
    StoreError::NotFound(format!("{what} {id}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pool_timeout_is_unavailable_and_says_nothing_of_the_driver() {
        let e = StoreError::from(sqlx::Error::PoolTimedOut);
        assert_eq!(e.kind(), StoreErrorKind::Unavailable);
        assert!(!e.client_message().contains("pool"));
    }

    #[test]
    fn decode_failures_are_internal() {
        let e = StoreError::from(sqlx::Error::RowNotFound);
        assert_eq!(e.kind(), StoreErrorKind::Internal);
        let j = serde_json::from_str::<i64>("x").unwrap_err();
        assert_eq!(StoreError::from(j).kind(), StoreErrorKind::Internal);
    }

    #[test]
    fn postgres_states() {
        assert!(pg_unavailable("08006"));
        assert!(pg_unavailable("57014"));
        assert!(pg_unavailable("25006"));
        assert!(!pg_unavailable("23505"));
        assert!(!pg_unavailable("42601"));
    }
}
