//! The access policy of the REST API (docs/access.md): one table naming, for every
//! operation (method + route), what a caller must prove. [`enforce`] applies it to every
//! request before the handler runs, asking [`crate::app::App::authorize`] for the decision;
//! [`document`] writes the same table into the OpenAPI document as security requirements.
//! A route under `/api/` missing from the table is refused (fail closed), and the access
//! tests walk the table, so a new route cannot go unprotected unnoticed.

use super::AppState;
use super::error::ApiError;
use super::support::{bearer, hash_token};
use crate::app::{Action, Grant, Resource};
use axum::extract::{FromRequestParts, MatchedPath, RawPathParams, Request, State};
use axum::http::{HeaderValue, Method, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

/// What a caller must prove for one operation. Resource ids come from the route's first
/// path parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Policy {
    /// Anyone (what the crowd page needs, the public template answers, operations probes).
    Public,
    /// The admin token.
    Admin,
    /// The environment `{id}`: its robot token, the admin, or a scoped token reaching it.
    Environment(Action),
    /// The task `{id}`: the admin or a scoped token reaching it.
    Task(Action),
    /// The task of job `{id}`.
    Job(Action),
    /// The crowd session `{id}`: its session token (or the admin).
    Session(Action),
    /// The task `{id}`'s template answers: anyone when an admin marked the task public,
    /// otherwise as `Task(Read)`.
    PublicTask,
}

/// One row of the policy table.
#[derive(Debug, Clone, Copy)]
pub struct Rule {
    pub method: &'static str,
    pub route: &'static str,
    pub policy: Policy,
}

const fn rule(method: &'static str, route: &'static str, policy: Policy) -> Rule {
    Rule {
        method,
        route,
        policy,
    }
}

use Action::{Read, Research, Write};
use Policy::{Admin, Environment as Env, Job, Public, PublicTask, Session, Task};

/// Every operation of the API and what it requires.
pub const RULES: &[Rule] = &[
    rule("GET", "/healthz", Public),
    rule("GET", "/readyz", Public),
    rule("GET", "/metrics", Public),
    // Worlds, configurations and items: the crowd page shows them.
    rule("POST", "/api/v1/worlds", Admin),
    rule("GET", "/api/v1/worlds", Public),
    rule("GET", "/api/v1/worlds/{id}", Public),
    rule("DELETE", "/api/v1/worlds/{id}", Admin),
    rule("POST", "/api/v1/worlds/{id}/configurations", Admin),
    rule("GET", "/api/v1/worlds/{id}/configurations", Public),
    rule("GET", "/api/v1/configurations/{id}", Public),
    rule("POST", "/api/v1/items", Admin),
    rule("GET", "/api/v1/items", Public),
    // Tasks and crowd sessions.
    rule("POST", "/api/v1/tasks", Admin),
    rule("GET", "/api/v1/tasks", Public),
    rule("GET", "/api/v1/tasks/{id}", Public),
    rule("DELETE", "/api/v1/tasks/{id}", Admin),
    rule("PATCH", "/api/v1/tasks/{id}", Admin),
    rule("GET", "/api/v1/tasks/{id}/placements", Task(Research)),
    rule("POST", "/api/v1/tasks/{id}/import", Task(Research)),
    rule("POST", "/api/v1/tasks/{id}/sessions", Public),
    rule("GET", "/api/v1/sessions/{id}", Session(Read)),
    rule("POST", "/api/v1/sessions/{id}/placements", Session(Write)),
    rule("POST", "/api/v1/sessions/{id}/complete", Session(Write)),
    // Templates, plans, placement answers: public only for a task an admin marked public
    // (thesis §8.3 serving); raw data never is.
    rule("GET", "/api/v1/tasks/{id}/template", PublicTask),
    rule("GET", "/api/v1/tasks/{id}/template/events", PublicTask),
    rule("GET", "/api/v1/tasks/{id}/template/versions", PublicTask),
    rule("GET", "/api/v1/tasks/{id}/template/diff", PublicTask),
    rule(
        "GET",
        "/api/v1/tasks/{id}/template/datasets",
        Task(Research),
    ),
    rule("POST", "/api/v1/tasks/{id}/train", Task(Research)),
    rule("GET", "/api/v1/tasks/{id}/jobs", Task(Read)),
    rule("GET", "/api/v1/jobs/{id}", Job(Read)),
    rule("GET", "/api/v1/tasks/{id}/pins", PublicTask),
    rule("PUT", "/api/v1/tasks/{id}/pins/{item}", Admin),
    rule("DELETE", "/api/v1/tasks/{id}/pins/{item}", Admin),
    rule("POST", "/api/v1/tasks/{id}/place", PublicTask),
    rule("GET", "/api/v1/tasks/{id}/plan", PublicTask),
    rule("POST", "/api/v1/tasks/{id}/plan", PublicTask),
    // Robot environments: private to their robot, the admin and scoped tokens.
    rule("POST", "/api/v1/environments", Admin),
    rule("GET", "/api/v1/environments", Admin),
    rule("GET", "/api/v1/environments/{id}", Env(Read)),
    rule("PATCH", "/api/v1/environments/{id}", Admin),
    rule("POST", "/api/v1/environments/{id}/snapshots", Env(Write)),
    rule("GET", "/api/v1/environments/{id}/snapshots", Env(Read)),
    rule("GET", "/api/v1/environments/{id}/search", Env(Read)),
    rule("GET", "/api/v1/environments/{id}/models", Env(Read)),
    rule("GET", "/api/v1/environments/{id}/curve", Env(Read)),
    rule("POST", "/api/v1/environments/{id}/moves", Env(Write)),
    rule("POST", "/api/v1/environments/{id}/sweeps", Env(Write)),
    rule(
        "POST",
        "/api/v1/environments/{id}/snapshots/bulk",
        Env(Write),
    ),
    rule("GET", "/api/v1/environments/{id}/events", Env(Read)),
    // Scoped tokens.
    rule("POST", "/api/v1/tokens", Admin),
    rule("GET", "/api/v1/tokens", Admin),
    rule("DELETE", "/api/v1/tokens/{id}", Admin),
    rule("GET", "/api/v1/tokens/self", Public),
];

/// The rule for `method` on the matched `route`.
pub fn policy_for(method: &Method, route: &str) -> Option<Policy> {
    RULES
        .iter()
        .find(|r| r.route == route && r.method == method.as_str())
        .map(|r| r.policy)
}

/// What an admitted request proved; handlers' extractors (the admin grant of a researcher
/// importing or training) read it.
#[derive(Debug, Clone)]
pub struct Authorized {
    pub grant: Grant,
    pub resource: Resource,
    pub action: Action,
}

/// Applies [`RULES`] to a routed request (a layer of the router, so the matched route and
/// its path parameters are known). Also takes one token of the per-token rate limit.
pub async fn enforce(State(st): State<AppState>, req: Request, next: Next) -> Response {
    let Some(matched) = req.extensions().get::<MatchedPath>().cloned() else {
        return next.run(req).await;
    };
    let route = matched.as_str();
    let policy = match policy_for(req.method(), route) {
        Some(p) => p,
        // A method the route does not have: answer 405 from the table, so no handler
        // runs without a rule.
        None if RULES.iter().any(|r| r.route == route) => {
            let allow: Vec<&str> = RULES
                .iter()
                .filter(|r| r.route == route)
                .map(|r| r.method)
                .collect();
            let mut res = ApiError::new(
                axum::http::StatusCode::METHOD_NOT_ALLOWED,
                "method-not-allowed",
                format!("{route} allows {}", allow.join(", ")),
            )
            .into_response();
            if let Ok(v) = HeaderValue::from_str(&allow.join(", ")) {
                res.headers_mut().insert(header::ALLOW, v);
            }
            return res;
        }
        None if route.starts_with("/api/") => {
            tracing::error!(%route, method = %req.method(), "route without an access rule");
            return ApiError::new(
                axum::http::StatusCode::FORBIDDEN,
                "forbidden",
                "this operation has no access rule",
            )
            .into_response();
        }
        None => return next.run(req).await,
    };
    let token = bearer(req.headers()).map(str::to_string);
    if let Some(t) = &token
        && !st.token_limiter.check(&hash_token(t))
    {
        return ApiError::too_many("too many requests with this token").into_response();
    }
    if policy == Policy::Public {
        return next.run(req).await;
    }
    let (mut parts, body) = req.into_parts();
    let id = match RawPathParams::from_request_parts(&mut parts, &st).await {
        Ok(params) => params.iter().next().map(|(_, v)| v.parse::<i64>()),
        Err(_) => None,
    };
    let id = match id {
        Some(Ok(id)) => Some(id),
        Some(Err(_)) => {
            return ApiError::bad_request("the id in the path must be an integer").into_response();
        }
        None => None,
    };
    let (resource, action) = match (policy, id) {
        (Policy::Admin, _) => (Resource::Service, Action::Administer),
        (Policy::Environment(a), Some(id)) => (Resource::Environment(id), a),
        (Policy::Task(a), Some(id)) => (Resource::Task(id), a),
        (Policy::Session(a), Some(id)) => (Resource::Session(id), a),
        (Policy::PublicTask, Some(id)) => match st.app.task_is_public(id).await {
            Ok(true) => return next.run(Request::from_parts(parts, body)).await,
            Ok(false) => (Resource::Task(id), Action::Read),
            Err(e) => return ApiError::from(e).into_response(),
        },
        (Policy::Job(a), Some(id)) => match st.app.store.get_job(id).await {
            Ok(job) => (Resource::Task(job.task_id), a),
            // Unknown job: only the admin reaches the handler's 404.
            Err(crate::store::StoreError::NotFound(_)) => (Resource::Service, Action::Administer),
            Err(e) => return ApiError::from(e).into_response(),
        },
        _ => (Resource::Service, Action::Administer),
    };
    match st.app.authorize(token.as_deref(), resource, action).await {
        Ok(grant) => {
            let mut req = Request::from_parts(parts, body);
            req.extensions_mut().insert(Authorized {
                grant,
                resource,
                action,
            });
            next.run(req).await
        }
        Err(e) => {
            let unauthorized = matches!(e, crate::app::AppError::Unauthorized(_));
            let mut res = ApiError::from(e).into_response();
            if unauthorized {
                res.headers_mut()
                    .insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
            }
            res
        }
    }
}

/// The security schemes that satisfy `policy`, by name (see [`document`]).
pub fn schemes(policy: Policy) -> &'static [&'static str] {
    match policy {
        Policy::Public => &[],
        Policy::Admin => &["admin"],
        Policy::Environment(Action::Read) => &["admin", "robot", "scoped"],
        Policy::Environment(_) => &["robot", "scoped"],
        Policy::Task(_) | Policy::Job(_) => &["admin", "scoped"],
        Policy::Session(Action::Read) => &["session", "admin"],
        Policy::Session(_) => &["session"],
        // The empty name stands for "no token" (an empty security requirement): public
        // tasks answer without one.
        Policy::PublicTask => &["admin", "scoped", ""],
    }
}

/// Writes the policy table into `doc`: the bearer security schemes (admin, robot,
/// session, scoped) and, per operation, the alternatives that satisfy its rule (none for
/// public operations).
pub fn document(doc: &mut utoipa::openapi::OpenApi) {
    use utoipa::openapi::security::{
        HttpAuthScheme, HttpBuilder, SecurityRequirement, SecurityScheme,
    };
    let c = doc.components.get_or_insert_with(Default::default);
    for (name, what) in [
        (
            "admin",
            "the admin token (SPAT_ADMIN_TOKEN, or printed at first start)",
        ),
        ("session", "the token a crowd session got when it started"),
        (
            "robot",
            "the robot token an environment got when it was created",
        ),
        (
            "scoped",
            "a token the admin minted (POST /api/v1/tokens): read (one environment or \
             task), robot (one environment) or researcher (tasks); see docs/access.md",
        ),
    ] {
        c.add_security_scheme(
            name,
            SecurityScheme::Http(
                HttpBuilder::new()
                    .scheme(HttpAuthScheme::Bearer)
                    .description(Some(what))
                    .build(),
            ),
        );
    }
    for (path, item) in doc.paths.paths.iter_mut() {
        for (method, op) in [
            ("GET", item.get.as_mut()),
            ("POST", item.post.as_mut()),
            ("PUT", item.put.as_mut()),
            ("DELETE", item.delete.as_mut()),
            ("PATCH", item.patch.as_mut()),
        ] {
            let Some(op) = op else { continue };
            let Some(r) = RULES.iter().find(|r| r.route == path && r.method == method) else {
                continue;
            };
            let names = schemes(r.policy);
            op.security = if names.is_empty() {
                None
            } else {
                Some(
                    names
                        .iter()
                        .map(|n| match *n {
                            "" => SecurityRequirement::default(),
                            n => SecurityRequirement::new(n, Vec::<String>::new()),
                        })
                        .collect(),
                )
            };
        }
    }
}
