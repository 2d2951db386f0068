//! HTTP-only pieces of the API: bearer extraction, rate limits, metrics, pagination
//! query. Tokens themselves live in the application layer (`crate::app::auth`).

use super::error::ApiResult;
use axum::http::HeaderMap;
use serde::Deserialize;
use std::collections::HashMap;
use std::sync::Mutex;
use std::time::Instant;
use utoipa::IntoParams;

pub use crate::app::auth::{hash_token, new_token};

/// The bearer token of a request, if any.
pub fn bearer(headers: &HeaderMap) -> Option<&str> {
    let v = headers
        .get(axum::http::header::AUTHORIZATION)?
        .to_str()
        .ok()?;
    crate::app::validate::bearer_credential(v)
}

/// A token-bucket rate limiter keyed by string (session id, client address).
pub struct RateLimiter {
    per_second: f64,
    burst: f64,
    buckets: Mutex<HashMap<String, (f64, Instant)>>,
}

impl RateLimiter {
    pub fn new(per_second: f64, burst: f64) -> RateLimiter {
        RateLimiter {
            per_second,
            burst,
            buckets: Mutex::new(HashMap::new()),
        }
    }

    /// Takes one token for `key`; false when the bucket is empty.
    pub fn check(&self, key: &str) -> bool {
        let now = Instant::now();
        let mut b = self.buckets.lock().unwrap_or_else(|p| p.into_inner());
        if b.len() > 100_000 {
            let (rate, burst) = (self.per_second, self.burst);
            b.retain(|_, (tokens, at)| {
                *tokens + now.duration_since(*at).as_secs_f64() * rate < burst
            });
        }
        // Looked up before inserting: a known key (the common case) allocates nothing.
        if !b.contains_key(key) {
            b.insert(key.to_string(), (self.burst, now));
        }
        let Some(entry) = b.get_mut(key) else {
            return false;
        };
        let refill = now.duration_since(entry.1).as_secs_f64() * self.per_second;
        entry.0 = (entry.0 + refill).min(self.burst);
        entry.1 = now;
        if entry.0 >= 1.0 {
            entry.0 -= 1.0;
            true
        } else {
            false
        }
    }
}

/// `?offset=&limit=` of list endpoints.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct PageQuery {
    /// Rows to skip (default 0).
    pub offset: Option<i64>,
    /// Rows to return, 1–500 (default 50).
    pub limit: Option<i64>,
}

impl PageQuery {
    pub fn page(&self) -> ApiResult<crate::store::Page> {
        Ok(crate::app::validate::page(self.offset, self.limit)?)
    }
}

/// The raw `Idempotency-Key` header, if any (the application layer checks it).
pub fn idempotency_key(headers: &HeaderMap) -> Option<&[u8]> {
    headers.get("idempotency-key").map(|v| v.as_bytes())
}

pub use crate::app::Paged;
