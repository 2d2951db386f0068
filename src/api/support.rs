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
        let entry = b.entry(key.to_string()).or_insert((self.burst, now));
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

const BUCKETS_MS: [f64; 12] = [
    0.5, 1.0, 2.0, 5.0, 10.0, 25.0, 50.0, 100.0, 250.0, 500.0, 1000.0, 5000.0,
];

#[derive(Default)]
struct Histogram {
    counts: [u64; BUCKETS_MS.len()],
    sum_ms: f64,
    count: u64,
}

/// Request counters and latency histograms, rendered in Prometheus text format.
#[derive(Default)]
pub struct Metrics {
    requests: Mutex<HashMap<(String, String, u16), u64>>,
    latency: Mutex<HashMap<String, Histogram>>,
}

impl Metrics {
    pub fn record(&self, method: &str, route: &str, status: u16, ms: f64) {
        *self
            .requests
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .entry((method.to_string(), route.to_string(), status))
            .or_default() += 1;
        let mut l = self.latency.lock().unwrap_or_else(|p| p.into_inner());
        let h = l.entry(route.to_string()).or_default();
        for (i, b) in BUCKETS_MS.iter().enumerate() {
            if ms <= *b {
                h.counts[i] += 1;
            }
        }
        h.sum_ms += ms;
        h.count += 1;
    }

    pub fn render(&self, rows: &[(&str, i64)]) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        out.push_str(
            "# HELP spat_http_requests_total HTTP requests by method, route and status.\n",
        );
        out.push_str("# TYPE spat_http_requests_total counter\n");
        let reqs = self.requests.lock().unwrap_or_else(|p| p.into_inner());
        let mut keys: Vec<_> = reqs.iter().collect();
        keys.sort();
        for ((m, r, s), n) in keys {
            let _ = writeln!(
                out,
                "spat_http_requests_total{{method=\"{m}\",route=\"{r}\",status=\"{s}\"}} {n}"
            );
        }
        drop(reqs);
        out.push_str("# HELP spat_http_request_duration_seconds Request latency by route.\n");
        out.push_str("# TYPE spat_http_request_duration_seconds histogram\n");
        let lat = self.latency.lock().unwrap_or_else(|p| p.into_inner());
        let mut routes: Vec<_> = lat.iter().collect();
        routes.sort_by(|a, b| a.0.cmp(b.0));
        for (r, h) in routes {
            for (i, b) in BUCKETS_MS.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "spat_http_request_duration_seconds_bucket{{route=\"{r}\",le=\"{}\"}} {}",
                    b / 1000.0,
                    h.counts[i]
                );
            }
            let _ = writeln!(
                out,
                "spat_http_request_duration_seconds_bucket{{route=\"{r}\",le=\"+Inf\"}} {}",
                h.count
            );
            let _ = writeln!(
                out,
                "spat_http_request_duration_seconds_sum{{route=\"{r}\"}} {}",
                h.sum_ms / 1000.0
            );
            let _ = writeln!(
                out,
                "spat_http_request_duration_seconds_count{{route=\"{r}\"}} {}",
                h.count
            );
        }
        out.push_str(
            "# HELP spat_rows_stored Rows stored, by table.\n# TYPE spat_rows_stored gauge\n",
        );
        for (t, n) in rows {
            let _ = writeln!(out, "spat_rows_stored{{table=\"{t}\"}} {n}");
        }
        out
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
