//! The rosbridge v2 protocol over WebSocket: the transport of Robot Web Tools on which the
//! thesis builds SPAT (Ch. 3). A sibling of `src/api` (docs/design.md): every operation
//! becomes the same `App` call the REST handler makes, and failures are reported as
//! rosbridge `status` messages carrying the REST problem document.
//!
//! - [`clock`]: the time subscriptions run on (real, or simulated for benchmarks);
//! - [`protocol`]: frames, compression (`none`, `png`, `cbor`), fragments;
//! - [`services`]: `call_service` → `service_response`;
//! - [`topics`]: `/spat/snapshots`, `/spat/template_updates`, `/spat/suggestions`.
//!
//! Authentication uses the REST tokens: the upgrade request's `Authorization: Bearer`
//! header, or an `auth` op with the token in `mac` (what roslibjs's `authenticate()`
//! sends). Tokens are never read from the URL and never logged.

pub mod clock;
pub mod connection;
pub mod protocol;
pub mod services;
pub mod topics;

use crate::app::{App, AppError};
use axum::Router;
use axum::extract::State;
use axum::extract::ws::WebSocketUpgrade;
use axum::http::HeaderMap;
use axum::response::Response;
use axum::routing::get;
use serde_json::Value;
use std::sync::Arc;
use std::time::Duration;

/// Limits and knobs of the bridge, per connection.
#[derive(Debug, Clone)]
pub struct BridgeConfig {
    /// Largest incoming message (bytes); a larger one gets a `status` error.
    pub max_message: usize,
    /// Incoming operations per second (burst is 2×); over it, a `status` error.
    pub rate: f64,
    /// Subscriptions open at once.
    pub max_subscriptions: usize,
    /// How often a subscription reads the database for changes.
    pub poll: Duration,
}

impl Default for BridgeConfig {
    fn default() -> Self {
        BridgeConfig {
            max_message: 1 << 20,
            rate: 200.0,
            max_subscriptions: 64,
            poll: Duration::from_millis(250),
        }
    }
}

#[derive(Clone)]
pub struct Bridge {
    pub app: App,
    pub config: Arc<BridgeConfig>,
}

/// The bridge served at `path` (`/` on its own listener, as rosbridge_server does;
/// `/rosbridge` on the main port).
pub fn routes<S: Clone + Send + Sync + 'static>(
    app: App,
    config: BridgeConfig,
    path: &str,
) -> Router<S> {
    Router::new().route(path, get(upgrade)).with_state(Bridge {
        app,
        config: Arc::new(config),
    })
}

async fn upgrade(State(b): State<Bridge>, headers: HeaderMap, ws: WebSocketUpgrade) -> Response {
    let token = headers
        .get(axum::http::header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(crate::app::validate::bearer_credential)
        .map(str::to_string);
    // The socket's own limit sits above ours, so an oversized message is answered with a
    // `status` error instead of a closed connection.
    let hard = b.config.max_message.saturating_mul(4);
    ws.max_message_size(hard)
        .max_frame_size(hard)
        .on_upgrade(move |socket| connection::run(b, socket, token))
}

/// A rosbridge `status` error for an application error, with the REST problem document.
pub fn status_of(e: &AppError, id: Option<&str>) -> Value {
    let problem = e.problem();
    let msg = problem.detail.clone();
    protocol::status("error", id, &msg, serde_json::to_value(problem).ok())
}

/// A `status` error of the bridge itself (`kind` as the REST problem types name it).
pub fn status_error(kind: &'static str, status: u16, id: Option<&str>, detail: &str) -> Value {
    let problem = crate::app::error::Problem::new(kind, status, detail);
    protocol::status("error", id, detail, serde_json::to_value(problem).ok())
}
