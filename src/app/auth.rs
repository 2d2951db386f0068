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
