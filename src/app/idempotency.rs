//! Idempotency keys, as the IETF httpapi `Idempotency-Key` draft describes them: a key
//! names one request of one caller. The same caller sending the same key with the same
//! request gets the first outcome again (a replay); the same key with a different request
//! is refused with [`reused`]; a key older than [`KEY_TTL_MS`] is forgotten, and the next
//! request carrying it is a new request. Keys of different callers never meet.
//!
//! The stores keep, beside the written rows and in the same transaction, the key under
//! its caller's scope ([`IdempotencyKey::stored`]) and the request's
//! [`IdempotencyKey::fingerprint`], so a replay decision never sees a half-written request.

use super::error::{AppError, AppResult};
use serde::Serialize;
use sha2::{Digest, Sha256};

/// How long a key is remembered: 24 hours, in milliseconds.
pub const KEY_TTL_MS: i64 = 24 * 3600 * 1000;

/// The problem `kind` of a key reused for another request.
pub const REUSED_KIND: &str = "idempotency-key-reused";

/// A validated key, the caller it belongs to, and the fingerprint of the request it names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IdempotencyKey {
    /// The key as the client sent it.
    pub key: String,
    /// The caller: a short hash of the bearer token, or `anonymous`.
    pub scope: String,
    /// SHA-256 (hex) of the request's canonical JSON (see [`fingerprint`]).
    pub fingerprint: String,
}

impl IdempotencyKey {
    /// Builds the key of one request: `raw` as [`super::validate::idempotency_key`]
    /// accepts it, the caller's bearer token, and the validated request.
    pub fn of<T: Serialize>(
        raw: Option<&[u8]>,
        token: Option<&str>,
        request: &T,
    ) -> AppResult<Option<IdempotencyKey>> {
        let Some(key) = super::validate::idempotency_key(raw)? else {
            return Ok(None);
        };
        Ok(Some(IdempotencyKey {
            key,
            scope: scope(token),
            fingerprint: fingerprint(request)?,
        }))
    }

    /// The value stored in a table's `idempotency_key` column: scope and key, so that two
    /// callers' equal keys are different stored keys.
    pub fn stored(&self) -> String {
        format!("{}:{}", self.scope, self.key)
    }

    /// Whether a stored key written at `created_at` (epoch ms) is still remembered at `now`.
    pub fn remembered(created_at: i64, now: i64) -> bool {
        now.saturating_sub(created_at) < KEY_TTL_MS
    }
}

/// The caller scope of a bearer token: the first 16 hex digits of its SHA-256, or
/// `anonymous` without a token.
pub fn scope(token: Option<&str>) -> String {
    match token {
        Some(t) => super::auth::hash_token(t)[..16].to_string(),
        None => "anonymous".to_string(),
    }
}

/// SHA-256 (hex) of the validated request serialized again as JSON: two bodies that
/// differ only in whitespace, member order or number spelling (`1e3` vs `1000.0`) decode
/// to the same input and have the same fingerprint.
pub fn fingerprint<T: Serialize>(request: &T) -> AppResult<String> {
    let bytes = serde_json::to_vec(request)
        .map_err(|e| AppError::internal(format!("request fingerprint: {e}")))?;
    Ok(hex::encode(Sha256::digest(&bytes)))
}

/// The error for a remembered key sent with a different request.
pub fn reused() -> AppError {
    AppError::Unprocessable {
        kind: REUSED_KIND,
        detail: "this Idempotency-Key was already used for a different request; \
                 send a new key for a new request"
            .into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_request_same_fingerprint_other_request_other() {
        #[derive(serde::Deserialize, Serialize)]
        struct Snap {
            surface: String,
            at: f64,
        }
        let read = |s: &str| serde_json::from_str::<Snap>(s).unwrap();
        let a = read(r#"{"surface": "Counter", "at": 1e3}"#);
        let b = read(r#"{ "at":1000.0,"surface":"Counter" }"#);
        let c = read(r#"{"surface": "Table", "at": 1000}"#);
        assert_eq!(fingerprint(&a).unwrap(), fingerprint(&b).unwrap());
        assert_ne!(fingerprint(&a).unwrap(), fingerprint(&c).unwrap());
    }

    #[test]
    fn keys_are_scoped_to_the_caller() {
        let r = serde_json::json!({});
        let k1 = IdempotencyKey::of(Some(b"k"), Some("tok1"), &r)
            .unwrap()
            .unwrap();
        let k2 = IdempotencyKey::of(Some(b"k"), Some("tok2"), &r)
            .unwrap()
            .unwrap();
        let k3 = IdempotencyKey::of(Some(b"k"), None, &r).unwrap().unwrap();
        assert_ne!(k1.stored(), k2.stored());
        assert_eq!(k3.stored(), "anonymous:k");
        assert!(IdempotencyKey::of(None, Some("t"), &r).unwrap().is_none());
    }

    #[test]
    fn keys_expire_after_the_ttl() {
        assert!(IdempotencyKey::remembered(0, KEY_TTL_MS - 1));
        assert!(!IdempotencyKey::remembered(0, KEY_TTL_MS));
    }
}
