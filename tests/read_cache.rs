//! The in-memory read caches of the serving path (`spat::app::cache`) never serve what a
//! write replaced: a new template version, a new or removed pin, a changed `public` flag,
//! a revoked token, a new snapshot, a changed item list are visible on the next request of
//! the node that wrote them (both backends), and on another node sharing the PostgreSQL
//! database within the change feed's latency.

mod common;

use axum::Router;
use axum::http::Method;
use common::{ADMIN, TestApp};
use serde_json::{Value, json};
use spat::jobs::{WorkerConfig, spawn_workers};
use std::time::{Duration, Instant};

/// One answer of a router.
struct Answer {
    status: axum::http::StatusCode,
    body: Value,
    text: String,
}

/// A request to `app` (either node) without a socket.
async fn call(
    app: &Router,
    method: Method,
    uri: &str,
    token: Option<&str>,
    body: Option<Value>,
) -> Answer {
    use tower::ServiceExt;
    let mut b = axum::http::Request::builder().method(method).uri(uri);
    if let Some(t) = token {
        b = b.header("authorization", format!("Bearer {t}"));
    }
    let req = match body {
        Some(v) => b
            .header("content-type", "application/json")
            .body(axum::body::Body::from(v.to_string()))
            .unwrap(),
        None => b.body(axum::body::Body::empty()).unwrap(),
    };
    let res = app.clone().oneshot(req).await.unwrap();
    let status = res.status();
    let bytes = axum::body::to_bytes(res.into_body(), usize::MAX)
        .await
        .unwrap();
    Answer {
        status,
        body: serde_json::from_slice(&bytes).unwrap_or(Value::Null),
        text: String::from_utf8_lossy(&bytes).to_string(),
    }
}

const T0: i64 = 1_797_000_000_000;
const M: i64 = 60_000;

fn workers() -> WorkerConfig {
    WorkerConfig {
        owner: "cache-test".into(),
        lease: Duration::from_millis(1500),
        poll: Duration::from_millis(20),
        max_attempts: 5,
        debounce: Duration::from_millis(0),
    }
}

/// The demo with its crowd loaded, napkin trained once: (task, configuration ids).
async fn trained_napkin(t: &TestApp) -> (i64, Vec<i64>) {
    let s = t.demo().await;
    let task = s.tasks["napkin"];
    let world = t.get(&format!("/api/v1/worlds/{}", s.world_id)).await.body;
    let ids = world["configurations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_i64().unwrap())
        .collect();
    train_and_wait(t, task).await;
    (task, ids)
}

/// Forces a retrain and waits until its job finished (not by polling the template, so
/// the read that follows is the first one after the new version was stored).
async fn train_and_wait(t: &TestApp, task: i64) {
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/train"),
            Some(ADMIN),
            None,
        )
        .await;
    assert!(r.status.is_success(), "{}", r.text);
    let job = r.body["id"].as_i64().unwrap();
    let start = Instant::now();
    loop {
        let j = t.get(&format!("/api/v1/jobs/{job}")).await.body;
        if j["state"] == "succeeded" {
            return;
        }
        assert_ne!(j["state"], "failed", "{j}");
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "job never ran: {j}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

async fn template(t: &Router, task: i64) -> Value {
    let r = call(
        t,
        Method::GET,
        &format!("/api/v1/tasks/{task}/template"),
        None,
        None,
    )
    .await;
    assert_eq!(r.status, 200, "{}", r.text);
    r.body
}

async fn place_fork(t: &Router, task: i64) -> Value {
    let r = call(
        t,
        Method::POST,
        &format!("/api/v1/tasks/{task}/place"),
        None,
        Some(json!({"item": "Fork"})),
    )
    .await;
    assert_eq!(r.status, 200, "{}", r.text);
    r.body
}

async fn set_public(t: &TestApp, task: i64, public: bool) -> u16 {
    t.call(
        Method::PATCH,
        &format!("/api/v1/tasks/{task}"),
        Some(ADMIN),
        Some(json!({ "public": public })),
    )
    .await
    .status
    .as_u16()
}

/// Versions, pins and the public flag, each read (and so cached) before it changes.
async fn task_changes_are_seen_at_once(t: &TestApp) {
    let _w = spawn_workers(t.store.clone(), &workers(), 1);
    let (task, ids) = trained_napkin(t).await;
    let v1 = template(&t.app, task).await["version"].as_i64().unwrap();
    assert_eq!(template(&t.app, task).await["version"], v1);

    // A new version.
    let r = t
        .admin_post(
            &format!("/api/v1/tasks/{task}/import"),
            common::napkin_sessions(&ids, 20, 5, "cache"),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    train_and_wait(t, task).await;
    assert_eq!(template(&t.app, task).await["version"], v1 + 1);
    assert_eq!(place_fork(&t.app, task).await["version"], v1 + 1);

    // A pin, then its removal.
    assert_eq!(place_fork(&t.app, task).await["pinned"], false);
    assert_eq!(template(&t.app, task).await["pins"], json!([]));
    let r = t
        .call(
            Method::PUT,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            Some(json!({"reference": {"kind": "item", "name": "Plate"}})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    let pins = &template(&t.app, task).await["pins"];
    assert_eq!(pins.as_array().unwrap().len(), 1, "{pins}");
    assert_eq!(place_fork(&t.app, task).await["pinned"], true);
    let plan = call(
        &t.app,
        Method::GET,
        &format!("/api/v1/tasks/{task}/plan"),
        None,
        None,
    )
    .await
    .body;
    let fork = plan["plan"]["steps"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["item"] == "Fork")
        .unwrap()
        .clone();
    assert_eq!(fork["pinned"], true, "{plan}");
    let r = t
        .call(
            Method::DELETE,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            None,
        )
        .await;
    assert!(r.status.is_success(), "{}", r.text);
    assert_eq!(template(&t.app, task).await["pins"], json!([]));
    assert_eq!(place_fork(&t.app, task).await["pinned"], false);

    // The public flag: private at once, public again at once.
    assert_eq!(set_public(t, task, false).await, 200);
    for uri in ["template", "plan"] {
        let r = call(
            &t.app,
            Method::GET,
            &format!("/api/v1/tasks/{task}/{uri}"),
            None,
            None,
        )
        .await;
        assert_eq!(r.status, 401, "{uri}: {}", r.text);
    }
    assert_eq!(set_public(t, task, true).await, 200);
    template(&t.app, task).await;
}

async fn environment(t: &TestApp) -> (i64, String) {
    let r = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": "cache flat", "surfaces": ["Table", "Counter"], "items": ["Cup"]}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    (
        r.body["environment"]["id"].as_i64().unwrap(),
        r.body["robot_token"].as_str().unwrap().to_string(),
    )
}

async fn snapshot(t: &TestApp, env: i64, robot: &str, surface: &str, at: i64, items: Value) {
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/environments/{env}/snapshots"),
            Some(robot),
            Some(json!({"surface": surface, "observed_at": at, "items": items})),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
}

async fn best(t: &Router, env: i64, token: &str, item: &str, at: i64) -> Value {
    let r = call(
        t,
        Method::GET,
        &format!("/api/v1/environments/{env}/search?item={item}&at={at}"),
        Some(token),
        None,
    )
    .await;
    assert_eq!(r.status, 200, "{}", r.text);
    r.body["surfaces"][0].clone()
}

/// Snapshots, item lists and tokens, each read (and so cached) before it changes.
async fn environment_changes_are_seen_at_once(t: &TestApp) {
    let (env, robot) = environment(t).await;
    snapshot(t, env, &robot, "Table", T0, json!(["Cup"])).await;
    let b = best(&t.app, env, &robot, "Cup", T0 + M).await;
    assert_eq!(b["surface"], "Table", "{b}");
    assert_eq!(best(&t.app, env, &robot, "Cup", T0 + M).await, b);
    // The cup moved: the next search says so.
    snapshot(t, env, &robot, "Table", T0 + 2 * M, json!([])).await;
    snapshot(t, env, &robot, "Counter", T0 + 2 * M, json!(["Cup"])).await;
    let b = best(&t.app, env, &robot, "Cup", T0 + 3 * M).await;
    assert_eq!(b["surface"], "Counter", "{b}");
    assert_eq!(b["present"], true, "{b}");
    let models = t
        .get(&format!("/api/v1/environments/{env}/models?item=Cup"))
        .await;
    assert_eq!(models.status, 200, "{}", models.text);

    // A new item is searchable at once.
    let r = t
        .call(
            Method::GET,
            &format!("/api/v1/environments/{env}/search?item=Plant"),
            Some(&robot),
            None,
        )
        .await;
    assert_eq!(r.status, 422, "{}", r.text);
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/environments/{env}"),
            Some(ADMIN),
            Some(json!({"add_items": ["Plant"]})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    best(&t.app, env, &robot, "Plant", T0 + 3 * M).await;

    // A scoped read token works until it is revoked, then not on the very next request.
    let r = t
        .admin_post(
            "/api/v1/tokens",
            json!({"name": "dashboard", "scope": "read", "environment_id": env}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let (id, token) = (
        r.body["id"].as_i64().unwrap(),
        r.body["token"].as_str().unwrap().to_string(),
    );
    best(&t.app, env, &token, "Cup", T0 + 3 * M).await;
    best(&t.app, env, &token, "Cup", T0 + 3 * M).await;
    let r = t
        .call(
            Method::DELETE,
            &format!("/api/v1/tokens/{id}"),
            Some(ADMIN),
            None,
        )
        .await;
    assert!(r.status.is_success(), "{}", r.text);
    let r = t
        .call(
            Method::GET,
            &format!("/api/v1/environments/{env}/search?item=Cup"),
            Some(&token),
            None,
        )
        .await;
    assert_eq!(r.status, 401, "{}", r.text);
}

#[tokio::test]
async fn sqlite_task_changes_are_seen_at_once() {
    task_changes_are_seen_at_once(&common::sqlite().await).await;
}

#[tokio::test]
async fn postgres_task_changes_are_seen_at_once() {
    let Some(t) = common::postgres().await else {
        return;
    };
    task_changes_are_seen_at_once(&t).await;
    t.finish().await;
}

#[tokio::test]
async fn sqlite_environment_changes_are_seen_at_once() {
    environment_changes_are_seen_at_once(&common::sqlite().await).await;
}

#[tokio::test]
async fn postgres_environment_changes_are_seen_at_once() {
    let Some(t) = common::postgres().await else {
        return;
    };
    environment_changes_are_seen_at_once(&t).await;
    t.finish().await;
}

/// Polls `f` on the other node until it holds (the change feed's latency), at most 10 s.
async fn eventually<F, Fut>(what: &str, mut f: F)
where
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = bool>,
{
    let start = Instant::now();
    while !f().await {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "the other node never saw: {what}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

/// Two nodes (two stores, two routers) on one PostgreSQL database: what one writes, the
/// other — which read and cached the old state first — serves within the feed's latency.
#[tokio::test]
async fn postgres_changes_reach_the_other_nodes_cache() {
    let Some(a) = common::postgres().await else {
        return;
    };
    let store_b = spat::store::connect(&a.url).await.unwrap();
    let b = spat::api::app(spat::api::AppState::new(
        store_b.clone(),
        spat::api::support::hash_token(ADMIN),
        common::config(),
    ));
    let _w = spawn_workers(a.store.clone(), &workers(), 1);
    let (task, _) = trained_napkin(&a).await;
    let bn = &b;
    let (env, robot) = environment(&a).await;
    let robot = robot.as_str();
    snapshot(&a, env, robot, "Table", T0, json!(["Cup"])).await;
    // Node b reads everything first, until its listener is up and it serves from memory.
    tokio::time::sleep(Duration::from_millis(300)).await;
    for _ in 0..3 {
        assert_eq!(template(&b, task).await["pins"], json!([]));
        assert_eq!(
            best(&b, env, robot, "Cup", T0 + M).await["surface"],
            "Table"
        );
    }
    let r = a
        .admin_post(
            "/api/v1/tokens",
            json!({"name": "d", "scope": "read", "environment_id": env}),
        )
        .await;
    let (token_id, token) = (
        r.body["id"].as_i64().unwrap(),
        r.body["token"].as_str().unwrap().to_string(),
    );
    let token = token.as_str();
    best(&b, env, token, "Cup", T0 + M).await;

    // Pin on a: b's template shows it.
    let r = a
        .call(
            Method::PUT,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            Some(json!({"reference": {"kind": "item", "name": "Plate"}})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    eventually("the pin", move || async move {
        template(bn, task).await["pins"].as_array().unwrap().len() == 1
    })
    .await;
    // Private on a: b refuses strangers.
    a.call(
        Method::PATCH,
        &format!("/api/v1/tasks/{task}"),
        Some(ADMIN),
        Some(json!({"public": false})),
    )
    .await;
    eventually("the task made private", move || async move {
        call(
            bn,
            Method::GET,
            &format!("/api/v1/tasks/{task}/template"),
            None,
            None,
        )
        .await
        .status
            == 401
    })
    .await;
    // A snapshot on a: b's search moves.
    snapshot(&a, env, robot, "Table", T0 + 2 * M, json!([])).await;
    snapshot(&a, env, robot, "Counter", T0 + 2 * M, json!(["Cup"])).await;
    eventually("the snapshot", move || async move {
        best(bn, env, robot, "Cup", T0 + 3 * M).await["surface"] == "Counter"
    })
    .await;
    // A new item on a: b searches it.
    a.call(
        Method::PATCH,
        &format!("/api/v1/environments/{env}"),
        Some(ADMIN),
        Some(json!({"add_items": ["Plant"]})),
    )
    .await;
    eventually("the new item", move || async move {
        call(
            bn,
            Method::GET,
            &format!("/api/v1/environments/{env}/search?item=Plant"),
            Some(robot),
            None,
        )
        .await
        .status
            == 200
    })
    .await;
    // A token revoked on a: b refuses it.
    a.call(
        Method::DELETE,
        &format!("/api/v1/tokens/{token_id}"),
        Some(ADMIN),
        None,
    )
    .await;
    eventually("the revocation", move || async move {
        call(
            bn,
            Method::GET,
            &format!("/api/v1/environments/{env}/search?item=Cup"),
            Some(token),
            None,
        )
        .await
        .status
            == 401
    })
    .await;
    drop(b);
    drop(store_b);
    a.finish().await;
}

/// A PostgreSQL node listens on one connection, whichever of its caches and change feeds
/// use it: the read cache's listener also wakes the feeds' waiters.
#[tokio::test]
async fn a_postgres_node_listens_on_one_connection() {
    let Some(a) = common::postgres().await else {
        return;
    };
    // Cached reads and three subscribers.
    let (env, robot) = environment(&a).await;
    best(&a.app, env, &robot, "Cup", T0).await;
    let feeds: Vec<_> = (0..3)
        .map(|_| spat::app::events::ChangeFeed::of(&a.store))
        .collect();
    let mut waiters: Vec<_> = feeds
        .iter()
        .map(|f| f.subscribe(Duration::from_millis(200)))
        .collect();
    let start = Instant::now();
    while !waiters.iter().all(|w| w.pushed()) {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "the listener never came up"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let spat::store::Pool::Postgres(pool) = a.store.pool() else {
        panic!("a PostgreSQL store")
    };
    let listening: i64 = sqlx::query_scalar(
        "SELECT count(*) FROM pg_stat_activity \
         WHERE datname = current_database() AND query ILIKE 'LISTEN%'",
    )
    .fetch_one(pool)
    .await
    .unwrap();
    assert_eq!(listening, 1, "listening connections of one node");
    // And a snapshot wakes every waiter through it.
    snapshot(&a, env, &robot, "Table", T0 + M, json!(["Cup"])).await;
    for w in &mut waiters {
        let woke = w
            .changed_within(Duration::from_secs(5), |c| {
                c == spat::app::events::Change::Snapshots(env)
            })
            .await;
        assert!(woke, "a waiter was not woken by the snapshot");
    }
}

/// While a write announced with `Store::changing` is under way (a training job between its
/// commit and the end of its call), nothing it may change is kept from reads: a head read
/// then may be the one the write replaces. Other entries are kept, and once the write is
/// over, reads are kept again.
#[tokio::test]
async fn nothing_read_during_an_announced_write_is_kept() {
    use spat::app::cache::ReadCache;
    use spat::store::StoredChange;
    use std::sync::Arc;
    let t = common::sqlite().await;
    let demo = t.demo().await;
    let (task, other) = (demo.tasks["napkin"], demo.tasks["table"]);
    let cache = ReadCache::of(&t.store);
    let kept = |a: &Arc<_>, b: &Arc<_>| Arc::ptr_eq(a, b);

    let announced = t.store.changing(StoredChange::Template(task));
    let a = cache.task_head(&t.store, task).await.unwrap();
    let b = cache.task_head(&t.store, task).await.unwrap();
    assert!(!kept(&a, &b), "a head read during the write was kept");
    // Another task's write being over does not end this one, and another task's head is
    // kept meanwhile.
    t.store.changed(StoredChange::Template(other));
    let c = cache.task_head(&t.store, task).await.unwrap();
    assert!(!kept(&b, &c), "kept while a write was still under way");
    let o1 = cache.task_head(&t.store, other).await.unwrap();
    let o2 = cache.task_head(&t.store, other).await.unwrap();
    assert!(
        kept(&o1, &o2),
        "a write of one task kept another task's head from the cache"
    );
    drop(announced);

    let d = cache.task_head(&t.store, task).await.unwrap();
    let e = cache.task_head(&t.store, task).await.unwrap();
    assert!(kept(&d, &e), "reads are kept again once the write is over");
    assert_eq!(d.version, a.version);
}
