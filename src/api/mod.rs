//! The HTTP transport: handlers that extract a request, call one use case of
//! [`crate::app::App`] and render its result; problem+json errors ([`error`]); the
//! HTTP-only concerns (rate limits, metrics, body limits, timeout, client address); and
//! [`app`], the router factory tests drive without a socket.

pub mod access;
pub mod compression; // transport: Accept-Encoding compression
pub mod environments;
pub mod error;
pub mod events; // transport: SSE
pub mod openapi;
pub use openapi::openapi;
pub mod pins;
pub mod placement;
pub mod search;
pub mod support;
pub mod sweeps; // transport: sweeps and bulk upload
pub mod tasks;
pub mod templates;
pub mod tokens;
pub mod worlds;

use crate::app::{AdminGrant, App, Notifier};
use crate::store::Store;
use axum::Router;
use axum::extract::{ConnectInfo, FromRequestParts, MatchedPath, Request, State};
use axum::http::request::Parts;
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use error::{ApiError, Problem, problem_response};
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::{Duration, Instant};
use support::{RateLimiter, bearer};

/// Limits and knobs of the HTTP layer.
#[derive(Debug, Clone)]
pub struct ApiConfig {
    /// Largest request body, bytes (imports may use `import_body_limit`).
    pub body_limit: usize,
    pub import_body_limit: usize,
    pub request_timeout: Duration,
    /// Placements per second per session and per client address (burst is 4×).
    pub placement_rate: f64,
    /// Crowd sessions started per second per client address (burst is 10×).
    pub session_rate: f64,
    /// Behind a reverse proxy: take the client address from the last `X-Forwarded-For`
    /// entry (the one the proxy appended) instead of the socket peer.
    pub trust_forwarded_for: bool,
    /// Requests per second per bearer token, on every route (burst is 5×).
    pub token_rate: f64,
    /// Served behind TLS: send `Strict-Transport-Security`.
    pub hsts: bool,
}

impl Default for ApiConfig {
    fn default() -> Self {
        ApiConfig {
            body_limit: 1 << 20,
            import_body_limit: 8 << 20,
            request_timeout: Duration::from_secs(30),
            placement_rate: 20.0,
            session_rate: 2.0,
            trust_forwarded_for: false,
            token_rate: 100.0,
            hsts: false,
        }
    }
}

/// Everything a handler needs: the application and the HTTP-only state. A handle: every
/// layer and extractor clones it per request, so it is one reference count.
#[derive(Clone)]
pub struct AppState(Arc<AppStateInner>);

/// What [`AppState`] holds.
#[derive(Clone)]
pub struct AppStateInner {
    pub app: App,
    /// Request families of `/metrics` (`crate::metrics`).
    pub http_metrics: Arc<crate::metrics::HttpMetrics>,
    pub placement_limiter: Arc<RateLimiter>,
    pub session_limiter: Arc<RateLimiter>,
    pub token_limiter: Arc<RateLimiter>,
    pub config: ApiConfig,
}

impl std::ops::Deref for AppState {
    type Target = AppStateInner;
    fn deref(&self) -> &AppStateInner {
        &self.0
    }
}

impl AppState {
    pub fn new(store: Arc<Store>, admin_token_hash: String, config: ApiConfig) -> AppState {
        AppState::for_app(App::new(store, admin_token_hash), config)
    }

    /// The HTTP state around an existing application.
    pub fn for_app(app: App, config: ApiConfig) -> AppState {
        AppState(Arc::new(AppStateInner {
            app,
            http_metrics: Arc::default(),
            placement_limiter: Arc::new(RateLimiter::new(
                config.placement_rate,
                config.placement_rate * 4.0,
            )),
            session_limiter: Arc::new(RateLimiter::new(
                config.session_rate,
                config.session_rate * 10.0,
            )),
            token_limiter: Arc::new(RateLimiter::new(config.token_rate, config.token_rate * 5.0)),
            config,
        }))
    }

    /// The same state, the application telling `notifier` about changes.
    pub fn with_notifier(mut self, notifier: Arc<dyn Notifier>) -> AppState {
        let inner = Arc::make_mut(&mut self.0);
        inner.app = inner.app.clone().with_notifier(notifier);
        self
    }
}

/// The bearer token of the request, if any; the application decides what it allows.
pub struct Bearer(pub Option<String>);

impl<S: Send + Sync> FromRequestParts<S> for Bearer {
    type Rejection = ApiError;
    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, Self::Rejection> {
        Ok(Bearer(bearer(&parts.headers).map(str::to_string)))
    }
}

impl Bearer {
    pub fn as_deref(&self) -> Option<&str> {
        self.0.as_deref()
    }
}

/// The admin grant, checked before the body is read (a request without the admin token
/// is refused whatever its body). A request the access policy admitted as a researcher
/// importing into or training its task carries the grant it stands for
/// ([`access::Authorized`], `Grant::delegated_admin`).
pub struct Admin(pub AdminGrant);

impl FromRequestParts<AppState> for Admin {
    type Rejection = ApiError;
    async fn from_request_parts(parts: &mut Parts, st: &AppState) -> Result<Self, Self::Rejection> {
        if let Some(a) = parts.extensions.get::<access::Authorized>()
            && let Some(g) = a.grant.delegated_admin(a.resource, a.action)
        {
            return Ok(Admin(g));
        }
        Ok(Admin(st.app.admin(bearer(&parts.headers))?))
    }
}

/// The client's address, for rate limits: the socket peer (`local` when driven without a
/// socket), or behind a trusted proxy the last `X-Forwarded-For` entry.
pub struct ClientAddr(pub String);

impl FromRequestParts<AppState> for ClientAddr {
    type Rejection = ApiError;
    async fn from_request_parts(parts: &mut Parts, st: &AppState) -> Result<Self, Self::Rejection> {
        if st.config.trust_forwarded_for
            && let Some(last) = parts
                .headers
                .get_all("x-forwarded-for")
                .iter()
                .filter_map(|v| v.to_str().ok())
                .flat_map(|v| v.split(','))
                .map(str::trim)
                .rfind(|v| !v.is_empty())
        {
            return Ok(ClientAddr(last.to_string()));
        }
        Ok(ClientAddr(
            parts
                .extensions
                .get::<ConnectInfo<SocketAddr>>()
                .map(|c| c.0.ip().to_string())
                .unwrap_or_else(|| "local".into()),
        ))
    }
}

/// Process is up.
#[utoipa::path(get, path = "/healthz", tag = "operations", responses((status = 200, body = String)))]
async fn healthz() -> &'static str {
    "ok"
}

/// The database answers.
#[utoipa::path(get, path = "/readyz", tag = "operations",
    responses((status = 200, body = String), (status = 503, body = Problem)))]
async fn readyz(State(st): State<AppState>) -> Result<&'static str, ApiError> {
    st.app.ready().await?;
    Ok("ready")
}

/// Prometheus metrics (`crate::metrics`): requests and latency by route, job queue depth
/// by state, job durations and outcomes, training time per task, newest template version
/// per task, pool connections, snapshots ingested, rows stored, `spat_build_info`.
#[utoipa::path(get, path = "/metrics", tag = "operations", responses((status = 200, body = String, content_type = "text/plain")))]
async fn metrics(State(st): State<AppState>) -> Response {
    let body = crate::metrics::render(&st.http_metrics, &st.app.store).await;
    let mut res = body.into_response();
    res.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(crate::metrics::CONTENT_TYPE),
    );
    res
}

/// Frames every answer, in one layer (one future per request instead of one per concern):
/// gives the request an id (its `X-Request-Id` when it is short and printable, else a fresh
/// one), echoed in the response and in problem bodies; turns every error response that is
/// not already problem+json (unknown routes, wrong methods, rejected paths or queries,
/// timeouts) into one; sets the security headers (pages that set their own CSP keep it);
/// records the request in the metrics and logs one line.
async fn frame(State(st): State<AppState>, req: Request, next: Next) -> Response {
    let id = req
        .headers()
        .get("x-request-id")
        .and_then(|v| v.to_str().ok())
        .filter(|v| {
            !v.is_empty()
                && v.len() <= 128
                && v.bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b"-_.:".contains(&b))
        })
        .map(str::to_string)
        .unwrap_or_else(|| format!("{:016x}", rand::random::<u64>()));
    let route = req.extensions().get::<MatchedPath>().cloned();
    let method = req.method().clone();
    let docs = req.uri().path().starts_with("/docs");
    let unrouted = route.is_none().then(|| req.uri().path().to_string());
    let start = Instant::now();
    let mut res = error::REQUEST_ID
        .scope(
            id.clone(),
            async move { as_problem(next.run(req).await).await },
        )
        .await;
    security_headers(res.headers_mut(), docs, st.config.hsts);
    let route = route.as_ref().map_or("unmatched", MatchedPath::as_str);
    let elapsed = start.elapsed().as_secs_f64();
    st.http_metrics
        .record(method.as_str(), route, res.status().as_u16(), elapsed);
    tracing::info!(
        request_id = %id,
        method = %method,
        route = %unrouted.as_deref().unwrap_or(route),
        status = res.status().as_u16(),
        latency_ms = elapsed * 1000.0,
        "request"
    );
    if let Ok(v) = HeaderValue::from_str(&id) {
        res.headers_mut().insert("x-request-id", v);
    }
    res
}

/// Security headers on every response; pages that set their own CSP keep it.
fn security_headers(h: &mut axum::http::HeaderMap, docs: bool, hsts: bool) {
    h.insert(
        "x-content-type-options",
        HeaderValue::from_static("nosniff"),
    );
    h.entry("referrer-policy")
        .or_insert(HeaderValue::from_static("no-referrer"));
    h.entry("x-frame-options")
        .or_insert(HeaderValue::from_static("DENY"));
    let csp = if docs {
        // The vendored Swagger UI: its own scripts and styles (it injects inline styles),
        // the document from this origin, inline SVG images.
        "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; \
         img-src 'self' data:; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; \
         form-action 'none'"
    } else {
        "default-src 'none'; frame-ancestors 'none'; base-uri 'none'"
    };
    h.entry(header::CONTENT_SECURITY_POLICY)
        .or_insert(HeaderValue::from_static(csp));
    if hsts {
        h.insert(
            header::STRICT_TRANSPORT_SECURITY,
            HeaderValue::from_static("max-age=31536000; includeSubDomains"),
        );
    }
}

/// An error response that is not already problem+json, as one (inside the request id's
/// scope, so the body names it).
async fn as_problem(res: Response) -> Response {
    let status = res.status();
    if !(status.is_client_error() || status.is_server_error()) {
        return res;
    }
    let is_problem = res
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with("application/problem+json"));
    if is_problem {
        return res;
    }
    let allow = res.headers().get(header::ALLOW).cloned();
    let body = axum::body::to_bytes(res.into_body(), 64 * 1024)
        .await
        .unwrap_or_default();
    let text = String::from_utf8_lossy(&body).trim().to_string();
    let detail = if text.is_empty() {
        status.canonical_reason().unwrap_or("error").to_string()
    } else {
        text
    };
    let kind = match status {
        StatusCode::NOT_FOUND => "not-found",
        StatusCode::METHOD_NOT_ALLOWED => "method-not-allowed",
        StatusCode::REQUEST_TIMEOUT => "timeout",
        StatusCode::PAYLOAD_TOO_LARGE => "body-too-large",
        s if s.is_server_error() => "internal",
        _ => "bad-request",
    };
    let mut out = problem_response(status, &ApiError::new(status, kind, detail).problem());
    if let Some(a) = allow {
        out.headers_mut().insert(header::ALLOW, a);
    }
    out
}

/// The whole service as a router: API, documents, pages.
pub fn app(state: AppState) -> Router {
    use axum::extract::DefaultBodyLimit;
    use tower_http::timeout::TimeoutLayer;

    let api = Router::new()
        .route(
            "/api/v1/worlds",
            post(worlds::create_world).get(worlds::list_worlds),
        )
        .route(
            "/api/v1/worlds/{id}",
            get(worlds::get_world).delete(worlds::delete_world),
        )
        .route(
            "/api/v1/worlds/{id}/configurations",
            post(worlds::add_configuration).get(worlds::list_configurations),
        )
        .route(
            "/api/v1/configurations/{id}",
            get(worlds::get_configuration),
        )
        .route(
            "/api/v1/items",
            post(worlds::create_item).get(worlds::list_items),
        )
        .route(
            "/api/v1/tasks",
            post(tasks::create_task).get(tasks::list_tasks),
        )
        .route(
            "/api/v1/tasks/{id}",
            get(tasks::get_task).delete(tasks::delete_task),
        )
        .route("/api/v1/tasks/{id}/placements", get(tasks::task_placements))
        .route("/api/v1/tasks/{id}/sessions", post(tasks::start_session))
        .route("/api/v1/sessions/{id}", get(tasks::get_session))
        .route(
            "/api/v1/sessions/{id}/placements",
            post(tasks::post_placement),
        )
        .route(
            "/api/v1/sessions/{id}/complete",
            post(tasks::complete_session),
        )
        .route(
            "/api/v1/environments",
            post(environments::create_environment).get(environments::list_environments),
        )
        .route(
            "/api/v1/environments/{id}",
            get(environments::get_environment),
        )
        .route(
            "/api/v1/environments/{id}",
            axum::routing::patch(environments::patch_environment),
        )
        .route(
            "/api/v1/environments/{id}/snapshots",
            post(environments::post_snapshot).get(environments::list_snapshots),
        )
        .merge(search::routes())
        .merge(tasks::routes())
        .merge(templates::routes())
        .merge(placement::routes())
        .merge(pins::routes())
        .merge(tokens::routes())
        .layer(DefaultBodyLimit::max(state.config.body_limit));
    let api = api.merge(sweeps::routes()).merge(events::routes()); // transport
    let import = Router::new()
        .route("/api/v1/tasks/{id}/import", post(tasks::import))
        .layer(DefaultBodyLimit::max(state.config.import_body_limit));

    let timeout = state.config.request_timeout;
    Router::new()
        .merge(api)
        .merge(import)
        .route("/healthz", get(healthz))
        .route("/readyz", get(readyz))
        .route("/metrics", get(metrics))
        .merge(utoipa_swagger_ui::SwaggerUi::new("/docs").url("/openapi.json", openapi()))
        .merge(crate::pages::router())
        // transport: rosbridge v2 on the main port
        .merge(crate::rosbridge::routes(
            state.app.clone(),
            crate::rosbridge::BridgeConfig::default(),
            "/rosbridge",
        ))
        .layer(middleware::from_fn_with_state(
            state.clone(),
            access::enforce,
        ))
        // Inside the framing layer, so a timeout is problem+json with the same headers and
        // id as every other answer, and counted in the metrics.
        .layer(TimeoutLayer::with_status_code(
            StatusCode::REQUEST_TIMEOUT,
            timeout,
        ))
        .layer(middleware::from_fn_with_state(state.clone(), frame))
        // Outermost: zstd/br/gzip by Accept-Encoding over the final body (not SSE, not
        // tiny answers).
        .layer(compression::compression_layer())
        .with_state(state)
}
