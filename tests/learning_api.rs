//! Learning through the API on both backends: a task's parameters (create, PATCH, errors
//! as JSON pointers), `POST …/train` with a one-version override, what each version
//! records (parameters, code version, K choices), reproducibility (same data + same
//! parameters ⇒ the same template bytes), the per-task public flag, the admin reading a
//! crowd session, and import idempotency (replay, reuse refused, per caller, forgotten).

mod common;

use axum::body::Body;
use axum::http::{Method, Request};
use common::{ADMIN, Reply, TestApp, assert_problem};
use serde_json::{Value, json};
use spat::jobs::{WorkerConfig, spawn_workers};
use std::time::{Duration, Instant};

fn workers() -> WorkerConfig {
    WorkerConfig {
        owner: "learning-test".into(),
        lease: Duration::from_millis(3000),
        poll: Duration::from_millis(20),
        max_attempts: 3,
        debounce: Duration::from_millis(0),
    }
}

/// The demo world and tasks (without crowd data), and the world's configuration ids.
async fn demo(t: &TestApp) -> (spat::demo_load::DemoSummary, Vec<i64>) {
    let s = spat::demo_load::load_with(t.store.as_ref(), 7, false)
        .await
        .unwrap();
    let world = t.get(&format!("/api/v1/worlds/{}", s.world_id)).await.body;
    let ids = world["configurations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_i64().unwrap())
        .collect();
    (s, ids)
}

fn field(r: &Reply) -> &str {
    r.body["field"].as_str().unwrap_or("")
}

/// Queues a retrain (with an optional body) and waits for its job to finish.
async fn train(t: &TestApp, task: i64, body: Option<Value>) -> Value {
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/train"),
            Some(ADMIN),
            body,
        )
        .await;
    assert_eq!(r.status, 202, "{}", r.text);
    let job = r.body["id"].as_i64().unwrap();
    let start = Instant::now();
    loop {
        let j = t.get(&format!("/api/v1/jobs/{job}")).await;
        match j.body["state"].as_str() {
            Some("succeeded") => return j.body,
            Some("failed") => panic!("training failed: {}", j.text),
            _ => {}
        }
        assert!(start.elapsed() < Duration::from_secs(120), "{}", j.text);
        tokio::time::sleep(Duration::from_millis(25)).await;
    }
}

/// A template body without what differs between versions of equal content.
fn content(mut v: Value) -> Value {
    for k in ["version", "watermark", "trained_at", "duration_ms"] {
        v.as_object_mut().unwrap().remove(k);
    }
    v
}

async fn parameters_on_a_task(t: &TestApp) {
    let (s, _) = demo(t).await;
    let napkin = s.tasks["napkin"];
    let task = t.get(&format!("/api/v1/tasks/{napkin}")).await;
    let items = task.body["items"].clone();

    // Defaults, as documented.
    assert_eq!(task.body["params"]["k_method"], "noise_bic");
    assert_eq!(task.body["params"]["folds"], 10);
    assert_eq!(task.body["params"]["seed"], 0);

    // Creation with a subset; the rest are defaults.
    let r = t
        .admin_post(
            "/api/v1/tasks",
            json!({"name": "napkin-thesis", "world_id": s.world_id, "items": items,
                "params": {"k_method": "thesis_cv", "seed": 11}}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let id = r.body["id"].as_i64().unwrap();
    assert_eq!(r.body["params"]["k_method"], "thesis_cv");
    assert_eq!(r.body["params"]["seed"], 11);
    assert_eq!(r.body["params"]["folds"], 10);
    assert_eq!(r.body["public"], false);

    // Bad values: 422 naming the member as a JSON pointer, and nothing stored.
    let before = t.get("/api/v1/tasks").await.body["total"].clone();
    for (params, at) in [
        (json!({"folds": 1}), "/params/folds"),
        (json!({"folds": "ten"}), "/params/folds"),
        (json!({"k_method": "magic"}), "/params/k_method"),
        (json!({"k_max": 51}), "/params/k_max"),
        (json!({"alpha": 1.5}), "/params/alpha"),
        (json!({"seeed": 3}), "/params/seeed"),
        (json!("fast"), "/params"),
    ] {
        let r = t
            .admin_post(
                "/api/v1/tasks",
                json!({"name": "bad", "world_id": s.world_id, "items": items, "params": params}),
            )
            .await;
        assert_problem(&r, 422);
        assert_eq!(field(&r), at, "{}", r.text);
    }
    assert_eq!(t.get("/api/v1/tasks").await.body["total"], before);

    // PATCH replaces the members given and keeps the others.
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{id}"),
            Some(ADMIN),
            Some(json!({"params": {"folds": 5}})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["params"]["folds"], 5);
    assert_eq!(r.body["params"]["seed"], 11);
    assert_eq!(r.body["params"]["k_method"], "thesis_cv");
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{id}"),
            Some(ADMIN),
            Some(json!({"params": {"em_inits": 0}})),
        )
        .await;
    assert_problem(&r, 422);
    assert_eq!(field(&r), "/params/em_inits");
    assert_eq!(
        t.get(&format!("/api/v1/tasks/{id}")).await.body["params"]["em_inits"],
        3
    );
    // PATCH is the admin's; a stranger learns nothing.
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{id}"),
            None,
            Some(json!({"public": true})),
        )
        .await;
    assert_problem(&r, 401);
    let r = t
        .call(
            Method::PATCH,
            "/api/v1/tasks/999999",
            Some(ADMIN),
            Some(json!({"public": true})),
        )
        .await;
    assert_problem(&r, 404);
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{id}"),
            Some(ADMIN),
            Some(json!({"publik": true})),
        )
        .await;
    assert_problem(&r, 422);

    // The train override is checked the same way.
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{id}/train"),
            Some(ADMIN),
            Some(json!({"params": {"seed": -1}})),
        )
        .await;
    assert_problem(&r, 422);
    assert_eq!(field(&r), "/params/seed");
}

async fn versions_are_reproducible(t: &TestApp) {
    let (s, ids) = demo(t).await;
    let task = s.tasks["napkin"];
    let _workers = spawn_workers(t.store.clone(), &workers(), 1);
    let sessions = common::napkin_sessions(&ids, 40, 3, "u");
    let r = t
        .admin_post(&format!("/api/v1/tasks/{task}/import"), sessions)
        .await;
    assert_eq!(r.status, 201, "{}", r.text);

    // v1: the task's parameters (the defaults).
    let job = train(t, task, None).await;
    assert!(job["result"]["models"].as_u64().unwrap() > 0, "{job}");
    let v1 = t.get(&format!("/api/v1/tasks/{task}/template")).await;
    assert_eq!(v1.body["version"], 1);
    assert_eq!(v1.body["params"]["seed"], 0);
    assert!(
        v1.body["code_version"]
            .as_str()
            .unwrap()
            .starts_with("spat "),
        "{}",
        v1.body["code_version"]
    );
    let sel = v1.body["k_selection"].as_array().unwrap();
    assert!(!sel.is_empty());
    for d in sel {
        assert_eq!(d["selection"]["method"], "noise_bic", "{d}");
        assert!(!d["selection"]["scores"].as_array().unwrap().is_empty());
    }

    // Same data, same parameters: nothing new to train.
    let job = train(t, task, None).await;
    assert_eq!(job["result"]["up_to_date"], true, "{job}");

    // Another seed for one version: a new version with no new placements.
    let job = train(t, task, Some(json!({"params": {"seed": 5}}))).await;
    assert!(job["result"]["up_to_date"].is_null(), "{job}");
    let v2 = t.get(&format!("/api/v1/tasks/{task}/template")).await;
    assert_eq!(v2.body["version"], 2);
    assert_eq!(v2.body["params"]["seed"], 5);
    assert_eq!(v2.body["placements"], v1.body["placements"]);

    // The override held for one version only: the task's own parameters (seed 0) again
    // differ from the newest version's, so v3 is trained, and it is v1 byte for byte.
    let job = train(t, task, None).await;
    assert!(job["result"]["up_to_date"].is_null(), "{job}");
    let v3 = t.get(&format!("/api/v1/tasks/{task}/template")).await;
    assert_eq!(v3.body["version"], 3);
    assert_eq!(v3.body["params"]["seed"], 0);
    assert_eq!(content(v3.body.clone()), content(v1.body.clone()));
    let versions = t
        .get(&format!("/api/v1/tasks/{task}/template/versions"))
        .await;
    assert_eq!(versions.status, 200, "{}", versions.text);
    let vs = versions.body.as_array().unwrap();
    assert_eq!(vs.len(), 3);
    let etag = |v: i64| {
        vs.iter().find(|x| x["version"] == v).unwrap()["etag"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(
        etag(3),
        etag(1),
        "same data and parameters, same stored template"
    );
    assert_eq!(vs[0]["params"]["seed"], 0);
    assert_eq!(vs[1]["params"]["seed"], 5);
    assert!(vs[1]["code_version"].as_str().unwrap().starts_with("spat "));

    // Another K method through PATCH: the next retrain makes a version that records it.
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{task}"),
            Some(ADMIN),
            Some(json!({"params": {"k_method": "thesis_cv"}})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    train(t, task, None).await;
    let v4 = t.get(&format!("/api/v1/tasks/{task}/template")).await;
    assert_eq!(v4.body["version"], 4);
    assert_eq!(v4.body["params"]["k_method"], "thesis_cv");
    for d in v4.body["k_selection"].as_array().unwrap() {
        assert_eq!(d["selection"]["method"], "thesis_cv", "{d}");
    }
    // The diff of equal versions is empty; v1 → v4 names the K method.
    let d = t
        .get(&format!("/api/v1/tasks/{task}/template/diff?from=1&to=3"))
        .await;
    assert_eq!(d.status, 200, "{}", d.text);
    for k in ["params", "added", "removed", "changed"] {
        assert_eq!(d.body[k], json!([]), "{k}: {}", d.text);
    }
    assert_eq!(d.body["greedy_plan"]["same"], true);
    assert_eq!(d.body["optimal_plan"]["same"], true);
    let d = t
        .get(&format!("/api/v1/tasks/{task}/template/diff?from=1&to=4"))
        .await;
    assert_eq!(d.status, 200, "{}", d.text);
    assert_eq!(
        d.body["params"],
        json!([{"name": "k_method", "from": "noise_bic", "to": "thesis_cv"}])
    );
    let ks = |v: &Value| -> std::collections::BTreeMap<String, u64> {
        v["models"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| {
                (
                    m["key"].as_str().unwrap().to_string(),
                    m["k"].as_u64().unwrap(),
                )
            })
            .collect()
    };
    // Every hypothesis whose K differs between v1 and v4 is listed as changed.
    let (k1, k4) = (ks(&v1.body), ks(&v4.body));
    let changed: Vec<&str> = d.body["changed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["key"].as_str().unwrap())
        .collect();
    for (key, k) in &k1 {
        if k4.get(key).is_some_and(|k4| k4 != k) {
            assert!(changed.contains(&key.as_str()), "{key}: {}", d.text);
        }
    }
    // Defaults: the newest against the one before; bad versions are refused.
    let d = t.get(&format!("/api/v1/tasks/{task}/template/diff")).await;
    assert_eq!(
        (d.body["from"].clone(), d.body["to"].clone()),
        (json!(3), json!(4))
    );
    let d = t
        .get(&format!("/api/v1/tasks/{task}/template/diff?from=0"))
        .await;
    assert_problem(&d, 422);
    assert_eq!(field(&d), "/from");
    let d = t
        .get(&format!("/api/v1/tasks/{task}/template/diff?from=1&to=99"))
        .await;
    assert_problem(&d, 404);

    // And back: v5 equals v1 again.
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{task}"),
            Some(ADMIN),
            Some(json!({"params": {"k_method": "noise_bic"}})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    train(t, task, None).await;
    let v5 = t
        .get(&format!("/api/v1/tasks/{task}/template?version=5"))
        .await;
    assert_eq!(content(v5.body), content(v1.body));
    let versions = t
        .get(&format!("/api/v1/tasks/{task}/template/versions"))
        .await;
    let vs = versions.body.as_array().unwrap();
    assert_eq!(vs[0]["version"], 5);
    assert_eq!(vs[0]["etag"], vs[4]["etag"]);
    assert_ne!(
        vs[1]["etag"], vs[0]["etag"],
        "thesis_cv trained the same template"
    );
}

async fn public_flag(t: &TestApp) {
    let (s, ids) = demo(t).await;
    let task = s.tasks["napkin"];
    let other = s.tasks["table"];
    let _workers = spawn_workers(t.store.clone(), &workers(), 1);
    let r = t
        .admin_post(
            &format!("/api/v1/tasks/{task}/import"),
            common::napkin_sessions(&ids, 12, 4, "p"),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    train(t, task, None).await;
    let mint = |body: Value| async move {
        let r = t.admin_post("/api/v1/tokens", body).await;
        assert_eq!(r.status, 201, "{}", r.text);
        r.body["token"].as_str().unwrap().to_string()
    };
    let reader = mint(json!({"name": "reader", "scope": "read", "task_id": task})).await;
    let elsewhere = mint(json!({"name": "r2", "scope": "researcher", "task_id": other})).await;
    let item = t.get(&format!("/api/v1/tasks/{task}")).await.body["items"][0]["item"].clone();
    let reads = [
        (Method::GET, format!("/api/v1/tasks/{task}/template"), None),
        (
            Method::GET,
            format!("/api/v1/tasks/{task}/template/versions"),
            None,
        ),
        (Method::GET, format!("/api/v1/tasks/{task}/pins"), None),
        (Method::GET, format!("/api/v1/tasks/{task}/plan"), None),
        (
            Method::POST,
            format!("/api/v1/tasks/{task}/place"),
            Some(json!({"item": item, "configuration_id": ids[0]})),
        ),
    ];
    // The demo marks its tasks public: anyone reads the answers.
    for (m, u, b) in &reads {
        let r = t.call(m.clone(), u, None, b.clone()).await;
        assert_eq!(r.status, 200, "{m} {u}: {}", r.text);
    }
    // Private: the admin and tokens for the task only; the crowd page still works.
    let r = t
        .call(
            Method::PATCH,
            &format!("/api/v1/tasks/{task}"),
            Some(ADMIN),
            Some(json!({"public": false})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["public"], false);
    for (m, u, b) in &reads {
        let r = t.call(m.clone(), u, None, b.clone()).await;
        assert_problem(&r, 401);
        assert_eq!(r.headers["www-authenticate"], "Bearer");
        let r = t.call(m.clone(), u, Some(&elsewhere), b.clone()).await;
        assert_problem(&r, 403);
        for tok in [ADMIN, reader.as_str()] {
            let r = t.call(m.clone(), u, Some(tok), b.clone()).await;
            assert_eq!(r.status, 200, "{m} {u}: {}", r.text);
        }
    }
    // A task that does not exist looks like a private one to a stranger.
    let r = t.anon_get("/api/v1/tasks/999999/template").await;
    assert_problem(&r, 401);
    let r = t.anon_get(&format!("/api/v1/tasks/{task}")).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/sessions"),
            None,
            None,
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let session = r.body["session"]["id"].as_i64().unwrap();
    let token = r.body["token"].as_str().unwrap().to_string();

    // The admin reads a crowd session too; strangers and other sessions do not.
    for tok in [token.as_str(), ADMIN] {
        let r = t
            .call(
                Method::GET,
                &format!("/api/v1/sessions/{session}"),
                Some(tok),
                None,
            )
            .await;
        assert_eq!(r.status, 200, "{}", r.text);
        assert_eq!(r.body["session"]["id"], session);
    }
    let r = t.anon_get(&format!("/api/v1/sessions/{session}")).await;
    assert_problem(&r, 401);
    // Creating a public task.
    let items = t.get(&format!("/api/v1/tasks/{task}")).await.body["items"].clone();
    let r = t
        .admin_post(
            "/api/v1/tasks",
            json!({"name": "open", "world_id": s.world_id, "items": items, "public": true}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let open = r.body["id"].as_i64().unwrap();
    let r = t
        .anon_get(&format!("/api/v1/tasks/{open}/template/versions"))
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
}

async fn send(t: &TestApp, token: &str, key: &str, content_type: &str, body: String) -> Reply {
    let req = Request::builder()
        .method(Method::POST)
        .uri(format!("/api/v1/tasks/{}/import", key_task(key)))
        .header("authorization", format!("Bearer {token}"))
        .header("idempotency-key", key.split('@').next().unwrap())
        .header("content-type", content_type)
        .body(Body::from(body))
        .unwrap();
    t.raw(req).await
}

/// Keys in these tests are written `key@task`, so one helper sends to either task.
fn key_task(key: &str) -> i64 {
    key.split('@').nth(1).unwrap().parse().unwrap()
}

async fn age_import_keys(t: &TestApp) {
    let sql = format!(
        "UPDATE imports SET created_at = created_at - {}",
        spat::app::idempotency::KEY_TTL_MS + 1
    );
    if t.backend == "sqlite" {
        let p = sqlx::SqlitePool::connect(&t.url).await.unwrap();
        sqlx::query(sqlx::AssertSqlSafe(sql))
            .execute(&p)
            .await
            .unwrap();
        p.close().await;
    } else {
        let p = sqlx::PgPool::connect(&t.url).await.unwrap();
        sqlx::query(sqlx::AssertSqlSafe(sql))
            .execute(&p)
            .await
            .unwrap();
        p.close().await;
    }
}

async fn import_idempotency(t: &TestApp) {
    let (s, ids) = demo(t).await;
    let task = s.tasks["napkin"];
    let other = s.tasks["table"];
    let a = common::napkin_sessions(&ids, 3, 1, "a").to_string();
    let b = common::napkin_sessions(&ids, 3, 2, "b").to_string();
    let c = common::napkin_sessions(&ids, 2, 3, "c").to_string();
    let json = "application/json";
    let count = || async {
        t.get(&format!("/api/v1/tasks/{task}")).await.body["placements"]
            .as_i64()
            .unwrap()
    };
    let k = format!("k1@{task}");
    let r = send(t, ADMIN, &k, json, a.clone()).await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(r.body["replayed"], false);
    let stored = count().await;
    // The same body again (re-spaced: the same request) replays.
    let respaced =
        serde_json::to_string_pretty(&serde_json::from_str::<Value>(&a).unwrap()).unwrap();
    let r = send(t, ADMIN, &k, json, respaced).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["replayed"], true);
    assert_eq!(count().await, stored);
    // Another body with the same key: refused, nothing stored.
    let r = send(t, ADMIN, &k, json, b.clone()).await;
    assert_problem(&r, 422);
    assert!(
        r.body["type"]
            .as_str()
            .unwrap()
            .contains("idempotency-key-reused"),
        "{}",
        r.text
    );
    assert_eq!(count().await, stored);
    // The same key and body for another task is another request.
    let r = send(t, ADMIN, &format!("k1@{other}"), json, a.clone()).await;
    assert_problem(&r, 422);
    // NDJSON: the same rules (the body decodes to the same sessions as JSON would).
    let lines = |v: &str| {
        serde_json::from_str::<Vec<Value>>(v)
            .unwrap()
            .iter()
            .map(Value::to_string)
            .collect::<Vec<_>>()
            .join("\n")
    };
    let r = send(t, ADMIN, &k, "application/x-ndjson", lines(&a)).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["replayed"], true);
    let k2 = format!("k2@{task}");
    let r = send(t, ADMIN, &k2, "application/x-ndjson", lines(&c)).await;
    assert_eq!(r.status, 201, "{}", r.text);
    let r = send(t, ADMIN, &k2, "application/x-ndjson", lines(&b)).await;
    assert_problem(&r, 422);
    let stored = count().await;

    // Keys are the caller's: a researcher's k1 is not the admin's.
    let r = t
        .admin_post(
            "/api/v1/tokens",
            json!({"name": "lab", "scope": "researcher", "task_id": task}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let researcher = r.body["token"].as_str().unwrap().to_string();
    let r = send(t, &researcher, &k, json, b.clone()).await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(r.body["replayed"], false);
    assert!(count().await > stored);

    // After the key's time to live, it is forgotten: k1 with another body is new. (The
    // sessions of `a` are not imported twice: their external ids are taken, so a fresh
    // set is sent.)
    age_import_keys(t).await;
    let fresh = common::napkin_sessions(&ids, 2, 9, "z").to_string();
    let r = send(t, ADMIN, &k, json, fresh.clone()).await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(r.body["replayed"], false);
    let r = send(t, ADMIN, &k, json, fresh).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["replayed"], true);
}

async fn get_with(t: &TestApp, uri: &str, accept: &str) -> (String, String, u16) {
    let req = Request::builder()
        .method(Method::GET)
        .uri(uri)
        .header("authorization", format!("Bearer {ADMIN}"))
        .header("accept", accept)
        .body(Body::empty())
        .unwrap();
    let r = t.raw(req).await;
    let ct = r.headers["content-type"].to_str().unwrap().to_string();
    (ct, r.text, r.status.as_u16())
}

/// Rows of a CSV document without quoted cells (what these exports hold), header first.
fn rows(text: &str) -> Vec<Vec<String>> {
    text.split("\r\n")
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

async fn csv_exports(t: &TestApp) {
    let (s, ids) = demo(t).await;
    let task = s.tasks["napkin"];
    let _workers = spawn_workers(t.store.clone(), &workers(), 1);
    let r = t
        .admin_post(
            &format!("/api/v1/tasks/{task}/import"),
            common::napkin_sessions(&ids, 15, 6, "e"),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    train(t, task, None).await;

    // Placements: by ?format=csv and by Accept, one row each.
    let json = t.get(&format!("/api/v1/tasks/{task}/placements")).await;
    let n = json.body.as_array().unwrap().len();
    for (uri, accept) in [
        (format!("/api/v1/tasks/{task}/placements?format=csv"), "*/*"),
        (format!("/api/v1/tasks/{task}/placements"), "text/csv"),
    ] {
        let (ct, text, status) = get_with(t, &uri, accept).await;
        assert_eq!(status, 200, "{text}");
        assert!(ct.starts_with("text/csv"), "{ct}");
        let rows = rows(&text);
        assert_eq!(
            rows[0][..5],
            ["id", "session_id", "configuration_id", "item", "surface"]
        );
        assert_eq!(rows.len(), n + 1);
        let first = &json.body[0];
        assert_eq!(rows[1][0], first["id"].to_string());
        assert_eq!(
            rows[1][5].parse::<f64>().unwrap(),
            first["pose"]["x"].as_f64().unwrap()
        );
    }
    // ?format=json wins over Accept; an unknown format is refused.
    let (ct, _, _) = get_with(
        t,
        &format!("/api/v1/tasks/{task}/placements?format=json"),
        "text/csv",
    )
    .await;
    assert!(ct.starts_with("application/json"), "{ct}");
    let r = t
        .get(&format!("/api/v1/tasks/{task}/placements?format=xml"))
        .await;
    assert_problem(&r, 400);

    // Template: one row per model, π and the covariance as in the JSON.
    let tpl = t.get(&format!("/api/v1/tasks/{task}/template")).await.body;
    let (ct, text, _) = get_with(t, &format!("/api/v1/tasks/{task}/template"), "text/csv").await;
    assert!(ct.starts_with("text/csv"), "{ct}");
    let rows_t = rows(&text);
    let models = tpl["models"].as_array().unwrap();
    assert_eq!(rows_t.len(), models.len() + 1);
    let col = |name: &str| rows_t[0].iter().position(|h| h == name).unwrap();
    for (row, m) in rows_t[1..].iter().zip(models) {
        assert_eq!(row[col("key")], m["key"].as_str().unwrap());
        assert_eq!(
            row[col("pi")].parse::<f64>().unwrap(),
            m["pi"].as_f64().unwrap()
        );
        assert_eq!(row[col("k")], m["k"].to_string());
        assert_eq!(
            row[col("cov_xy")].parse::<f64>().unwrap(),
            m["covariance"][0][1].as_f64().unwrap()
        );
    }
    // Datasets: one row per point of every dataset, trained and pruned.
    let ds = t
        .get(&format!("/api/v1/tasks/{task}/template/datasets"))
        .await
        .body;
    let points: usize = ds["datasets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["dataset"]["points"].as_array().unwrap().len())
        .chain(
            ds["pruned"]
                .as_array()
                .unwrap()
                .iter()
                .map(|d| d["points"].as_array().unwrap().len()),
        )
        .sum();
    let (_, text, status) = get_with(
        t,
        &format!("/api/v1/tasks/{task}/template/datasets?format=csv"),
        "*/*",
    )
    .await;
    assert_eq!(status, 200, "{text}");
    assert_eq!(rows(&text).len(), points + 1);
    // Plans: one row per step, in order.
    let plan = t.get(&format!("/api/v1/tasks/{task}/plan")).await.body;
    let (_, text, _) = get_with(t, &format!("/api/v1/tasks/{task}/plan?format=csv"), "*/*").await;
    let rows_p = rows(&text);
    let steps = plan["plan"]["steps"].as_array().unwrap();
    assert_eq!(rows_p.len(), steps.len() + 1);
    for (row, st) in rows_p[1..].iter().zip(steps) {
        assert_eq!(row[1], st["item"].as_str().unwrap());
        assert_eq!(row[3], st["reference"]["name"].as_str().unwrap());
    }
}

/// The thesis's placement shape imports beside today's, and both store the same.
async fn thesis_placements_import(t: &TestApp) {
    let (s, ids) = demo(t).await;
    let task = s.tasks["napkin"];
    let flat = common::napkin_sessions(&ids, 2, 8, "f");
    let mut thesis = flat.clone();
    for (i, session) in thesis.as_array_mut().unwrap().iter_mut().enumerate() {
        session["external_id"] = json!(format!("thesis-{i}"));
        let ps = session["placements"].as_array_mut().unwrap();
        ps.sort_by_key(|p| p["seq"].as_i64().unwrap());
        for p in ps.iter_mut() {
            *p = json!({"surface": {"name": p["surface"]}, "item": {"name": p["item"], "position": p["pose"]}, "seq": p["seq"]});
        }
        // Without seq the order of the list is the order.
        for p in ps.iter_mut().skip(1) {
            p.as_object_mut().unwrap().remove("seq");
        }
    }
    for body in [flat, thesis] {
        let r = t
            .admin_post(&format!("/api/v1/tasks/{task}/import"), body)
            .await;
        assert_eq!(r.status, 201, "{}", r.text);
    }
    let rows = t
        .get(&format!("/api/v1/tasks/{task}/placements"))
        .await
        .body;
    let rows = rows.as_array().unwrap();
    let key = |p: &Value| {
        (
            p["item"].to_string(),
            p["surface"].to_string(),
            p["pose"].to_string(),
        )
    };
    let half = rows.len() / 2;
    let mut a: Vec<_> = rows[..half].iter().map(key).collect();
    let mut b: Vec<_> = rows[half..].iter().map(key).collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
    // A thesis-shaped placement with a wrong member is refused, naming it.
    let bad = json!([{"configuration_id": ids[0], "placements": [
        {"surface": {"name": "Dining Table"}, "item": {"name": "Napkin", "pos": {"x": 0, "y": 0, "theta": 0}}}
    ]}]);
    let r = t
        .admin_post(&format!("/api/v1/tasks/{task}/import"), bad)
        .await;
    assert_problem(&r, 422);
    assert!(r.text.contains("pos"), "{}", r.text);
}

both_backends!(
    thesis_placements_import,
    csv_exports,
    parameters_on_a_task,
    versions_are_reproducible,
    public_flag,
    import_idempotency,
);
