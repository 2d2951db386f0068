//! Tokens and the rules of who may do what. Only SHA-256 hashes of tokens are stored;
//! a presented token is compared in constant time. Transports pass the bearer token they
//! received (`None` when the request carried none); the decisions are made here, so every
//! transport enforces the same rules.

use super::error::{AppError, AppResult};
use sha2::{Digest, Sha256};
use subtle::ConstantTimeEq;

/// A fresh random token: 32 bytes, hex.
pub fn new_token() -> String {
    let a: u128 = rand::random();
    let b: u128 = rand::random();
    format!("{a:032x}{b:032x}")
}

/// The SHA-256 of a token, hex.
pub fn hash_token(token: &str) -> String {
    hex::encode(Sha256::digest(token.as_bytes()))
}

/// Compares a presented token against a stored hash in constant time.
pub fn token_matches(presented: &str, stored_hash: &str) -> bool {
    let h = hash_token(presented);
    !stored_hash.is_empty() && bool::from(h.as_bytes().ct_eq(stored_hash.as_bytes()))
}

/// Requires a token matching `stored_hash`; `what` names the token in the error.
pub fn require_token(token: Option<&str>, stored_hash: &str, what: &str) -> AppResult<()> {
    match token {
        Some(t) if token_matches(t, stored_hash) => Ok(()),
        Some(_) => Err(AppError::Unauthorized(format!(
            "the {what} token is not valid"
        ))),
        None => Err(AppError::Unauthorized(format!(
            "this endpoint needs `Authorization: Bearer <{what} token>`"
        ))),
    }
}

/// Proof that the caller presented the admin token; the admin use cases take it.
/// Only [`super::App::admin`] makes one.
#[derive(Debug)]
pub struct AdminGrant(pub(super) ());

/// What a request touches, for [`super::App::authorize`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Resource {
    /// The service as a whole (worlds, items, task and environment lists, tokens).
    Service,
    /// One robot environment: its snapshots, persistence models, curves, search answers.
    Environment(i64),
    /// One task: its jobs, raw placements, datasets, imports and training.
    Task(i64),
    /// One crowd session: its state and placements.
    Session(i64),
}

/// What a request does to its [`Resource`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Action {
    /// Read derived data (models, answers, jobs, a session's state).
    Read,
    /// Add observations (snapshots, robot moves) or crowd placements.
    Write,
    /// Read a task's raw data (placements, datasets), import into it, train it.
    Research,
    /// Change the service itself (create, delete, pin, mint tokens).
    Administer,
}

/// Who the caller proved to be; [`super::App::authorize`] returns one only when it
/// permits the (resource, action) it was asked about.
#[derive(Debug, Clone, PartialEq)]
pub enum Grant {
    Admin,
    /// The robot token of this environment (minted when it was created).
    Robot {
        environment_id: i64,
    },
    /// The token of this crowd session.
    Session {
        session_id: i64,
    },
    /// A scoped token the admin minted.
    Scoped(crate::store::TokenRecord),
}

/// Scopes of minted tokens.
pub const SCOPES: [&str; 3] = ["read", "robot", "researcher"];

impl Grant {
    /// Whether this grant permits `action` on `resource`; the whole rule table of the
    /// access model (docs/access.md).
    pub fn permits(&self, resource: Resource, action: Action) -> bool {
        use Action as A;
        use Resource as R;
        match self {
            // Observations and crowd placements come only from their robot or session.
            Grant::Admin => !matches!(
                (resource, action),
                (R::Environment(_) | R::Session(_), A::Write)
            ),
            Grant::Robot { environment_id } => {
                matches!(resource, R::Environment(e) if e == *environment_id)
                    && matches!(action, A::Read | A::Write)
            }
            Grant::Session { session_id } => {
                matches!(resource, R::Session(s) if s == *session_id)
                    && matches!(action, A::Read | A::Write)
            }
            Grant::Scoped(t) => match (t.scope.as_str(), resource, action) {
                ("read", R::Environment(e), A::Read) => t.environment_id == Some(e),
                ("read", R::Task(k), A::Read) => t.task_id == Some(k),
                ("robot", R::Environment(e), A::Read | A::Write) => t.environment_id == Some(e),
                ("researcher", R::Task(k), A::Read | A::Research) => {
                    t.task_id.is_none_or(|own| own == k)
                }
                _ => false,
            },
        }
    }

    /// The admin grant this grant stands for on `resource`/`action`, if any: the admin
    /// itself, or a researcher importing into or training a task it is scoped to (those use
    /// cases take an [`AdminGrant`]).
    pub fn delegated_admin(&self, resource: Resource, action: Action) -> Option<AdminGrant> {
        let ok = match self {
            Grant::Admin => true,
            Grant::Scoped(t) => {
                t.scope == "researcher"
                    && action == Action::Research
                    && matches!(resource, Resource::Task(_))
                    && self.permits(resource, action)
            }
            _ => false,
        };
        ok.then_some(AdminGrant(()))
    }

    /// A short description for logs and the token-introspection answer.
    pub fn describe(&self) -> String {
        match self {
            Grant::Admin => "admin".into(),
            Grant::Robot { environment_id } => format!("robot of environment {environment_id}"),
            Grant::Session { session_id } => format!("crowd session {session_id}"),
            Grant::Scoped(t) => match (t.environment_id, t.task_id) {
                (Some(e), _) => format!("{} token {} for environment {e}", t.scope, t.id),
                (_, Some(k)) => format!("{} token {} for task {k}", t.scope, t.id),
                _ => format!("{} token {} for every task", t.scope, t.id),
            },
        }
    }
}
