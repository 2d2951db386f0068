//! The access model (docs/access.md) on both backends: every operation of the policy table
//! × {no token, a wrong token, every kind of credential}, checked end to end over HTTP
//! against an expectation table written out here independently of `src/api/access.rs`;
//! the policy table covers exactly the operations of the OpenAPI document; minting,
//! listing, revocation (at once), expiry, and only hashes stored.

mod common;

use axum::http::Method;
use common::{ADMIN, TestApp, assert_problem};
use serde_json::{Value, json};
use spat::api::access::{Policy, RULES};
use spat::app::Action;
use std::collections::BTreeSet;
use utoipa::OpenApi;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Cred {
    Anonymous,
    Wrong,
    Admin,
    Robot1,
    Robot2,
    ReadEnv1,
    RobotScopedEnv1,
    ReadTask1,
    ResearcherTask1,
    ResearcherTask2,
    ResearcherAll,
    Session1,
    Revoked,
    Expired,
}

const CREDS: [Cred; 14] = [
    Cred::Anonymous,
    Cred::Wrong,
    Cred::Robot1,
    Cred::Robot2,
    Cred::ReadEnv1,
    Cred::RobotScopedEnv1,
    Cred::ReadTask1,
    Cred::ResearcherTask1,
    Cred::ResearcherTask2,
    Cred::ResearcherAll,
    Cred::Session1,
    Cred::Revoked,
    Cred::Expired,
    // Last: the admin really deletes and revokes.
    Cred::Admin,
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    Admitted,
    Unauthorized,
    Forbidden,
}

/// What each credential gets for each kind of rule (resources: environment 1, task 1,
/// session 1, a job of task 1).
fn expected(policy: Policy, cred: Cred) -> Outcome {
    use Cred::*;
    use Outcome::*;
    let scoped = matches!(
        cred,
        ReadEnv1 | RobotScopedEnv1 | ReadTask1 | ResearcherTask1 | ResearcherTask2 | ResearcherAll
    );
    let refuse = if scoped { Forbidden } else { Unauthorized };
    match policy {
        Policy::Public => Admitted,
        Policy::Admin => match cred {
            Admin => Admitted,
            _ => refuse,
        },
        Policy::Environment(Action::Read) => match cred {
            Admin | Robot1 | ReadEnv1 | RobotScopedEnv1 => Admitted,
            _ => refuse,
        },
        // Posting observations is the robot's: its own token or a scoped robot token (the
        // `{}` body is refused after the policy; tests/living_environments.rs posts real
        // ones with a scoped token). The admin's token is not the robot's: 401.
        Policy::Environment(_) => match cred {
            Robot1 | RobotScopedEnv1 => Admitted,
            Admin => Unauthorized,
            _ => refuse,
        },
        // The fixture's task 1 is private (not marked public), so its template answers
        // need what reading the task needs.
        Policy::Task(Action::Read) | Policy::Job(_) | Policy::PublicTask => match cred {
            Admin | ReadTask1 | ResearcherTask1 | ResearcherAll => Admitted,
            _ => refuse,
        },
        Policy::Task(_) => match cred {
            Admin | ResearcherTask1 | ResearcherAll => Admitted,
            _ => refuse,
        },
        // The session's own token; the admin may read a session too.
        Policy::Session(Action::Read) => match cred {
            Session1 | Admin => Admitted,
            _ => refuse,
        },
        Policy::Session(_) => match cred {
            Session1 => Admitted,
            Admin => Unauthorized,
            _ => refuse,
        },
    }
}

struct Fixture {
    world: i64,
    configuration: i64,
    task1: i64,
    env1: i64,
    session1: i64,
    job1: i64,
    scratch_token: i64,
    tokens: std::collections::BTreeMap<Cred, String>,
}

async fn mint(t: &TestApp, body: Value) -> Value {
    let r = t
        .call(Method::POST, "/api/v1/tokens", Some(ADMIN), Some(body))
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    r.body
}

async fn environment(t: &TestApp, name: &str) -> (i64, String) {
    let r = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": name, "surfaces": ["Table"], "items": ["Cup"]}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    (
        r.body["environment"]["id"].as_i64().unwrap(),
        r.body["robot_token"].as_str().unwrap().to_string(),
    )
}

async fn fixture(t: &TestApp) -> Fixture {
    let demo = t.demo().await;
    let mut task_ids = demo.tasks.values().copied();
    let task1 = task_ids.next().unwrap();
    let task2 = task_ids.next().unwrap();
    // The demo marks its tasks public; task 1 is made private so the table checks the
    // private answers (the public ones are checked in tests/learning_api.rs).
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{task1}"),
            Some(ADMIN),
            Some(json!({"public": false})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["public"], false);
    let (env1, robot1) = environment(t, "Flat 1").await;
    let (_env2, robot2) = environment(t, "Flat 2").await;
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task1}/sessions"),
            None,
            None,
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let session1 = r.body["session"]["id"].as_i64().unwrap();
    let session_token = r.body["token"].as_str().unwrap().to_string();
    let configuration = r.body["configuration"]["id"].as_i64().unwrap();
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task1}/train"),
            Some(ADMIN),
            None,
        )
        .await;
    assert_eq!(r.status, 202, "{}", r.text);
    let job1 = r.body["id"].as_i64().unwrap();

    let mut tokens = std::collections::BTreeMap::new();
    let secret = |v: &Value| v["token"].as_str().unwrap().to_string();
    tokens.insert(Cred::Wrong, "not-a-token-anyone-minted".to_string());
    tokens.insert(Cred::Admin, ADMIN.to_string());
    tokens.insert(Cred::Robot1, robot1);
    tokens.insert(Cred::Robot2, robot2);
    tokens.insert(Cred::Session1, session_token);
    for (cred, body) in [
        (
            Cred::ReadEnv1,
            json!({"name": "viewer", "scope": "read", "environment_id": env1}),
        ),
        (
            Cred::RobotScopedEnv1,
            json!({"name": "robot", "scope": "robot", "environment_id": env1}),
        ),
        (
            Cred::ReadTask1,
            json!({"name": "task viewer", "scope": "read", "task_id": task1}),
        ),
        (
            Cred::ResearcherTask1,
            json!({"name": "r1", "scope": "researcher", "task_id": task1}),
        ),
        (
            Cred::ResearcherTask2,
            json!({"name": "r2", "scope": "researcher", "task_id": task2}),
        ),
        (
            Cred::ResearcherAll,
            json!({"name": "lab", "scope": "researcher"}),
        ),
        (
            Cred::Expired,
            json!({"name": "old", "scope": "read", "environment_id": env1, "expires_in_seconds": 1}),
        ),
    ] {
        tokens.insert(cred, secret(&mint(t, body).await));
    }
    let revoked = mint(
        t,
        json!({"name": "gone", "scope": "read", "environment_id": env1}),
    )
    .await;
    let r = t
        .call(
            Method::DELETE,
            &format!("/api/v1/tokens/{}", revoked["id"]),
            Some(ADMIN),
            None,
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    tokens.insert(Cred::Revoked, secret(&revoked));
    let scratch = mint(t, json!({"name": "scratch", "scope": "researcher"})).await;
    // Let the 1 s token expire.
    tokio::time::sleep(std::time::Duration::from_millis(1100)).await;
    Fixture {
        world: demo.world_id,
        configuration,
        task1,
        env1,
        session1,
        job1,
        scratch_token: scratch["id"].as_i64().unwrap(),
        tokens,
    }
}

/// The concrete URI of a rule's route for the fixture.
fn uri(f: &Fixture, method: &str, route: &str, policy: Policy) -> String {
    let id = match policy {
        Policy::Environment(_) => f.env1,
        Policy::Session(_) => f.session1,
        Policy::Job(_) => f.job1,
        Policy::Task(_) => f.task1,
        _ if method == "DELETE"
            && !route.contains("{item}")
            && !route.starts_with("/api/v1/tokens") =>
        {
            // Admin deletes of worlds and tasks name nothing, so the table leaves the data intact.
            999_999
        }
        _ if route.starts_with("/api/v1/worlds") => f.world,
        _ if route.starts_with("/api/v1/configurations") => f.configuration,
        _ if route.starts_with("/api/v1/tokens") => f.scratch_token,
        _ => f.task1,
    };
    let path = route
        .replace("{id}", &id.to_string())
        .replace("{item}", "Fork");
    match route {
        r if r.ends_with("/search") || r.ends_with("/models") || r.ends_with("/curve") => {
            format!("{path}?item=Cup")
        }
        _ => path,
    }
}

async fn table(t: TestApp) {
    let f = fixture(&t).await;
    let mut checked = 0;
    let mut rules: Vec<_> = RULES.iter().collect();
    // Deletes last, so nothing the other rows use is gone.
    rules.sort_by_key(|r| r.method == "DELETE");
    for rule in rules {
        let method = Method::from_bytes(rule.method.as_bytes()).unwrap();
        let u = uri(&f, rule.method, rule.route, rule.policy);
        for cred in CREDS {
            let token = f.tokens.get(&cred).map(String::as_str);
            let body = matches!(rule.method, "POST" | "PUT").then(|| json!({}));
            let r = t.call(method.clone(), &u, token, body).await;
            let got = match r.status.as_u16() {
                401 => Outcome::Unauthorized,
                403 => Outcome::Forbidden,
                _ => Outcome::Admitted,
            };
            // Asking what a dead token grants says that it is dead.
            let want = if rule.route == "/api/v1/tokens/self"
                && matches!(cred, Cred::Revoked | Cred::Expired)
            {
                Outcome::Unauthorized
            } else {
                expected(rule.policy, cred)
            };
            assert_eq!(
                got, want,
                "{} {u} ({}) with {cred:?}: {} {}",
                rule.method, t.backend, r.status, r.text
            );
            if got == Outcome::Admitted {
                assert!(
                    r.status.as_u16() < 500 && r.status != 405 && r.status != 429,
                    "{} {u} with {cred:?}: {} {}",
                    rule.method,
                    r.status,
                    r.text
                );
                assert!(
                    !(r.status == 404 && r.body["detail"] == "Not Found"),
                    "{} {} is not routed",
                    rule.method,
                    rule.route
                );
            } else {
                assert!(
                    r.headers["content-type"]
                        .to_str()
                        .unwrap()
                        .starts_with("application/problem+json"),
                    "{}",
                    r.text
                );
            }
            checked += 1;
        }
    }
    eprintln!(
        "{}: {checked} (operation, credential) pairs checked",
        t.backend
    );
    t.finish().await;
}

#[tokio::test]
async fn every_operation_by_every_credential_sqlite() {
    table(common::sqlite().await).await;
}

#[tokio::test]
async fn every_operation_by_every_credential_postgres() {
    if let Some(t) = common::postgres().await {
        table(t).await;
    }
}

/// Every operation of the OpenAPI document has a rule, and every rule names an operation.
#[test]
fn the_policy_table_covers_the_openapi_document() {
    let mut doc = spat::api::openapi();
    doc.merge(spat::api::tokens::TokensApi::openapi());
    let mut ops = BTreeSet::new();
    for (path, item) in &doc.paths.paths {
        for (m, op) in [
            ("GET", &item.get),
            ("POST", &item.post),
            ("PUT", &item.put),
            ("DELETE", &item.delete),
            ("PATCH", &item.patch),
        ] {
            if op.is_some() {
                ops.insert((m.to_string(), path.clone()));
            }
        }
    }
    let rules: BTreeSet<_> = RULES
        .iter()
        .map(|r| (r.method.to_string(), r.route.to_string()))
        .collect();
    assert_eq!(RULES.len(), rules.len(), "a rule is listed twice");
    let undocumented: Vec<_> = rules.difference(&ops).collect();
    let unruled: Vec<_> = ops.difference(&rules).collect();
    assert!(
        unruled.is_empty(),
        "operations without an access rule: {unruled:?}"
    );
    assert!(
        undocumented.is_empty(),
        "rules for no documented operation: {undocumented:?}"
    );

    // The document written from the table: public operations carry no requirement, the
    // others name their schemes.
    spat::api::access::document(&mut doc);
    let schemes = doc.components.as_ref().unwrap().security_schemes.clone();
    for s in ["admin", "robot", "session", "scoped"] {
        assert!(schemes.contains_key(s), "{s}");
    }
    let env_read = doc.paths.paths["/api/v1/environments/{id}/search"]
        .get
        .as_ref()
        .unwrap();
    let sec = serde_json::to_value(&env_read.security).unwrap();
    assert_eq!(sec, json!([{"admin": []}, {"robot": []}, {"scoped": []}]));
    let public = doc.paths.paths["/api/v1/tasks"].get.as_ref().unwrap();
    assert!(public.security.is_none());
    // A task's template answers: the admin, a scoped token, or none for a public task.
    let template = doc.paths.paths["/api/v1/tasks/{id}/template"]
        .get
        .as_ref()
        .unwrap();
    let sec = serde_json::to_value(&template.security).unwrap();
    assert_eq!(sec, json!([{"admin": []}, {"scoped": []}, {}]));
}

async fn lifecycle(t: TestApp) {
    let demo = t.demo().await;
    let task = *demo.tasks.values().next().unwrap();
    let (env, _) = environment(&t, "Home").await;
    let search = format!("/api/v1/environments/{env}/search?item=Cup");

    // A stranger learns nothing, not even whether the environment exists.
    assert_problem(&t.anon_get(&search).await, 401);
    assert_problem(
        &t.anon_get("/api/v1/environments/424242/search?item=Cup")
            .await,
        401,
    );
    assert_problem(&t.anon_get("/api/v1/environments").await, 401);

    // Minting: checked input, nothing stored on refusal.
    for (body, field) in [
        (
            json!({"name": "x", "scope": "owner", "environment_id": env}),
            "scope",
        ),
        (
            json!({"name": "", "scope": "read", "environment_id": env}),
            "name",
        ),
        (json!({"name": "x", "scope": "read"}), "environment_id"),
        (
            json!({"name": "x", "scope": "read", "environment_id": env, "task_id": task}),
            "environment_id",
        ),
        (
            json!({"name": "x", "scope": "robot", "task_id": task}),
            "environment_id",
        ),
        (
            json!({"name": "x", "scope": "researcher", "environment_id": env}),
            "environment_id",
        ),
        (
            json!({"name": "x", "scope": "read", "environment_id": 424242}),
            "environment_id",
        ),
        (
            json!({"name": "x", "scope": "read", "task_id": 424242}),
            "task_id",
        ),
        (
            json!({"name": "x", "scope": "read", "environment_id": env, "expires_in_seconds": 0}),
            "expires_in_seconds",
        ),
    ] {
        let r = t
            .call(
                Method::POST,
                "/api/v1/tokens",
                Some(ADMIN),
                Some(body.clone()),
            )
            .await;
        assert_problem(&r, 422);
        assert_eq!(r.body["field"], format!("/{field}"), "{body}");
    }
    let list = t.get("/api/v1/tokens").await;
    assert_eq!(list.body, json!([]));

    let minted = mint(
        &t,
        json!({"name": "family tablet", "scope": "read", "environment_id": env}),
    )
    .await;
    let token = minted["token"].as_str().unwrap().to_string();
    let id = minted["id"].as_i64().unwrap();
    assert_eq!(
        t.call(Method::GET, &search, Some(&token), None)
            .await
            .status,
        200
    );
    let me = t
        .call(Method::GET, "/api/v1/tokens/self", Some(&token), None)
        .await;
    assert_eq!(me.body["kind"], "read");
    assert_eq!(me.body["environment_id"], env);
    assert_eq!(t.anon_get("/api/v1/tokens/self").await.body["kind"], "none");

    // Listed without the secret or its hash; only the SHA-256 is stored.
    let list = t.get("/api/v1/tokens").await;
    assert_eq!(list.body.as_array().unwrap().len(), 1);
    assert!(!list.text.contains(&token));
    assert!(list.body[0].get("token_hash").is_none());
    let stored = t
        .store
        .token_by_hash(&spat::api::support::hash_token(&token))
        .await
        .unwrap()
        .unwrap();
    assert_eq!(stored.id, id);
    assert_ne!(stored.token_hash, token);

    // Revocation holds for the very next request.
    let r = t
        .call(
            Method::DELETE,
            &format!("/api/v1/tokens/{id}"),
            Some(ADMIN),
            None,
        )
        .await;
    assert_eq!(r.status, 200);
    assert!(r.body["revoked_at"].is_i64());
    let r = t.call(Method::GET, &search, Some(&token), None).await;
    assert_problem(&r, 401);
    assert!(r.body["detail"].as_str().unwrap().contains("revoked"));
    assert_eq!(r.headers["www-authenticate"], "Bearer");
    assert_problem(
        &t.call(Method::DELETE, "/api/v1/tokens/424242", Some(ADMIN), None)
            .await,
        404,
    );

    // A researcher trains and imports its own task, and not another one.
    let other = *demo.tasks.values().nth(1).unwrap();
    let r = mint(
        &t,
        json!({"name": "lab", "scope": "researcher", "task_id": task}),
    )
    .await;
    let researcher = r["token"].as_str().unwrap().to_string();
    let train = |k: i64| format!("/api/v1/tasks/{k}/train");
    let r = t
        .call(Method::POST, &train(task), Some(&researcher), None)
        .await;
    assert_eq!(r.status, 202, "{}", r.text);
    assert_problem(
        &t.call(Method::POST, &train(other), Some(&researcher), None)
            .await,
        403,
    );
    let r = t
        .call(
            Method::GET,
            &format!("/api/v1/tasks/{task}/placements"),
            Some(&researcher),
            None,
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    // Its grant stops at the task: no admin use case beyond it.
    assert_problem(
        &t.call(
            Method::POST,
            "/api/v1/items",
            Some(&researcher),
            Some(json!({"name": "Cup"})),
        )
        .await,
        403,
    );
    t.finish().await;
}

#[tokio::test]
async fn mint_list_revoke_sqlite() {
    lifecycle(common::sqlite().await).await;
}

#[tokio::test]
async fn mint_list_revoke_postgres() {
    if let Some(t) = common::postgres().await {
        lifecycle(t).await;
    }
}

/// Requests per token are limited as well as per address.
#[tokio::test]
async fn rate_limit_per_token() {
    let t = common::sqlite_with(spat::api::ApiConfig {
        token_rate: 1.0,
        ..common::config()
    })
    .await;
    let mut statuses = Vec::new();
    for _ in 0..8 {
        statuses.push(t.get("/api/v1/tasks").await.status.as_u16());
    }
    assert_eq!(&statuses[..5], &[200; 5], "{statuses:?}");
    assert!(statuses[5..].contains(&429), "{statuses:?}");
    // Another token (none at all) is not held up by the first.
    assert_eq!(t.anon_get("/api/v1/tasks").await.status, 200);
    t.finish().await;
}

/// Security headers on API answers, documents, pages and errors; the request id echoed in
/// the response and in problem bodies; the Swagger UI's page loads only what its CSP
/// allows (no inline scripts).
#[tokio::test]
async fn security_headers_and_request_ids() {
    let t = common::sqlite().await;
    for uri in [
        "/api/v1/tasks",
        "/openapi.json",
        "/docs/",
        "/healthz",
        "/api/v1/nothing",
    ] {
        let r = t.anon_get(uri).await;
        assert_eq!(r.headers["x-content-type-options"], "nosniff", "{uri}");
        assert!(r.headers.contains_key("referrer-policy"), "{uri}");
        assert!(r.headers.contains_key("x-frame-options"), "{uri}");
        let csp = r.headers["content-security-policy"].to_str().unwrap();
        assert!(csp.contains("frame-ancestors 'none'"), "{uri}: {csp}");
        assert!(r.headers.contains_key("x-request-id"), "{uri}");
        assert!(!r.headers.contains_key("strict-transport-security"));
    }
    let docs = t.anon_get("/docs/").await;
    assert_eq!(docs.status, 200, "{}", docs.text);
    let csp = docs.headers["content-security-policy"].to_str().unwrap();
    assert!(csp.contains("script-src 'self'"), "{csp}");
    let inline_scripts =
        docs.text.matches("<script>").count() + docs.text.matches("<script >").count();
    assert_eq!(
        inline_scripts, 0,
        "the Swagger UI page has inline scripts: {}",
        docs.text
    );

    let req = axum::http::Request::get("/api/v1/environments")
        .header("x-request-id", "probe-42")
        .body(axum::body::Body::empty())
        .unwrap();
    let r = t.raw(req).await;
    assert_eq!(r.status, 401);
    assert_eq!(r.headers["x-request-id"], "probe-42");
    assert_eq!(r.body["request_id"], "probe-42");
    t.finish().await;

    let t = common::sqlite_with(spat::api::ApiConfig {
        hsts: true,
        ..common::config()
    })
    .await;
    let r = t.anon_get("/api/v1/tasks").await;
    assert!(
        r.headers["strict-transport-security"]
            .to_str()
            .unwrap()
            .contains("max-age=")
    );
    t.finish().await;
}
