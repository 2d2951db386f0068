//! Background retraining and serving on both backends: placements posted over HTTP train a
//! template without further calls, bursts are debounced, a dead worker's job is taken
//! over, versions are immutable, and the new endpoints reject bad input.

mod common;

use axum::http::{Method, Request};
use common::{ADMIN, TestApp, assert_problem};
use serde_json::{Value, json};
use spat::jobs::{WorkerConfig, spawn_workers};
use std::time::{Duration, Instant};

fn fast_workers(owner: &str, debounce_ms: u64) -> WorkerConfig {
    WorkerConfig {
        owner: owner.into(),
        lease: Duration::from_millis(1500),
        poll: Duration::from_millis(20),
        max_attempts: 5,
        debounce: Duration::from_millis(debounce_ms),
    }
}

/// An app whose placement hook schedules retrains (as `spat serve` does).
fn with_hook(t: &TestApp, cfg: &WorkerConfig) -> axum::Router {
    let state = spat::api::AppState::new(
        t.store.clone(),
        spat::api::support::hash_token(ADMIN),
        common::config(),
    );
    let state = state.with_notifier(spat::jobs::retrain_notifier(t.store.clone(), cfg.clone()));
    spat::api::app(state)
}

async fn send(
    app: &axum::Router,
    method: Method,
    uri: &str,
    token: Option<&str>,
    body: Option<Value>,
) -> (u16, Value) {
    use tower::ServiceExt;
    let mut b = Request::builder().method(method).uri(uri);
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
    let status = res.status().as_u16();
    let bytes = axum::body::to_bytes(res.into_body(), usize::MAX)
        .await
        .unwrap();
    (
        status,
        serde_json::from_slice(&bytes).unwrap_or(Value::Null),
    )
}

/// The demo napkin crowd as import sessions for the stored configuration ids.
async fn napkin_import(t: &TestApp, users: usize, seed: u64) -> (i64, Value) {
    let s = spat::demo_load::load_with(t.store.as_ref(), 7, false)
        .await
        .unwrap();
    let task = s.tasks["napkin"];
    let world = t.get(&format!("/api/v1/worlds/{}", s.world_id)).await.body;
    let ids: Vec<i64> = world["configurations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_i64().unwrap())
        .collect();
    (task, common::napkin_sessions(&ids, users, seed, "u"))
}

async fn wait_for_version(t: &TestApp, task: i64, version: i64, within: Duration) -> Value {
    let start = Instant::now();
    loop {
        let r = t.get(&format!("/api/v1/tasks/{task}/template")).await;
        if r.status == 200 && r.body["version"].as_i64() >= Some(version) {
            return r.body;
        }
        assert!(
            start.elapsed() < within,
            "no template version {version} after {within:?}: {}",
            r.text
        );
        tokio::time::sleep(Duration::from_millis(25)).await;
    }
}

async fn napkin_trains_by_itself(t: &TestApp) {
    let cfg = fast_workers("w", 100);
    let app = with_hook(t, &cfg);
    let _workers = spawn_workers(t.store.clone(), &cfg, 1);
    let (task, sessions) = napkin_import(t, 180, 3).await;
    let (status, body) = send(
        &app,
        Method::POST,
        &format!("/api/v1/tasks/{task}/import"),
        Some(ADMIN),
        Some(sessions),
    )
    .await;
    assert_eq!(status, 201, "{body}");
    let template = wait_for_version(t, task, 1, Duration::from_secs(60)).await;
    assert_eq!(template["placements"], 900);
    let plan = &template["plans"]["optimal"];
    let pos = |item: &str| {
        plan["steps"]
            .as_array()
            .unwrap()
            .iter()
            .position(|s| s["item"] == item)
            .unwrap()
    };
    assert!(
        pos("Napkin") < pos("Fork") && pos("Napkin") < pos("Spoon"),
        "{plan}"
    );
    // The plan endpoint, grounded in a configuration, gives world poses for every step.
    let cfg_id = t.store.list_configurations(1).await.unwrap()[0].id;
    let r = t
        .get(&format!(
            "/api/v1/tasks/{task}/plan?strategy=optimal&configuration_id={cfg_id}"
        ))
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    let grounded = r.body["grounded"].as_array().unwrap();
    assert_eq!(grounded.len(), 5);
    assert!(
        grounded.iter().all(|g| g["pose"]["x"].is_number()),
        "{}",
        r.text
    );
    // The plate goes at a chair of the Dining Table, where the crowd set the table, not at
    // the Kitchen Table's chairs (5–7).
    let plate = grounded.iter().find(|g| g["item"] == "Plate").unwrap();
    let chair = plate["reference_instance"].as_str().unwrap();
    assert!(
        ["Chair 1", "Chair 2", "Chair 3", "Chair 4"].contains(&chair),
        "{chair}"
    );
    let greedy = t
        .get(&format!("/api/v1/tasks/{task}/plan?strategy=greedy"))
        .await;
    assert_eq!(greedy.body["plan"]["kind"], "greedy");
    // Eq. 5.1: where does the fork go when the napkin is present?
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/place"),
            None,
            Some(json!({"item": "Fork", "configuration_id": cfg_id,
                        "items": {"Napkin": [{"x": 1.0, "y": 2.0, "theta": 0.0}]}, "samples": 5, "seed": 1})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(
        r.body["hypothesis"]["model"]["reference"]["name"], "Napkin",
        "{}",
        r.text
    );
    assert_eq!(r.body["samples"].as_array().unwrap().len(), 5);
    assert_eq!(r.body["samples_in_world"].as_array().unwrap().len(), 5);
    let wp = &r.body["hypothesis"]["world"][0]["pose"];
    assert!((wp["x"].as_f64().unwrap() - 1.0).abs() < 0.2, "{}", r.text);
    // The served Eq. 5.1 answer is the library's (`spat_core::learn::grounding`): same
    // model, same reference instances in the same order, same world poses.
    let rec = t.store.get_template(task, None).await.unwrap().unwrap();
    let tpl: spat_core::learn::TrainedTemplate = serde_json::from_str(&rec.template).unwrap();
    let layout = t.store.get_configuration(cfg_id).await.unwrap().layout;
    let no_items = std::collections::BTreeMap::new();
    let world = spat_core::learn::World {
        layout: &layout,
        items: &no_items,
    };
    let expected = spat_core::learn::grounding::query_in_world(&tpl, "Plate", &world).unwrap();
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/place"),
            None,
            Some(json!({"item": "Plate", "configuration_id": cfg_id})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    let h = &r.body["hypothesis"];
    assert_eq!(h["model"]["key"], expected.model.key.as_str(), "{}", r.text);
    let served = h["world"].as_array().unwrap();
    assert_eq!(served.len(), expected.world.len(), "{}", r.text);
    for (s, e) in served.iter().zip(&expected.world) {
        assert_eq!(s["reference_instance"], e.reference_instance.as_str());
        for (k, v) in [("x", e.pose.x), ("y", e.pose.y), ("theta", e.pose.theta)] {
            assert!(
                (s["pose"][k].as_f64().unwrap() - v).abs() < 1e-9,
                "{}",
                r.text
            );
        }
    }
    // Datasets for plotting.
    let d = t
        .get(&format!("/api/v1/tasks/{task}/template/datasets"))
        .await;
    assert_eq!(d.status, 200);
    assert!(!d.body["datasets"].as_array().unwrap().is_empty());
    assert!(d.body["datasets"][0]["labels"].is_array());
}

async fn burst_is_debounced(t: &TestApp) {
    let cfg = fast_workers("w", 1500);
    let app = with_hook(t, &cfg);
    let _workers = spawn_workers(t.store.clone(), &cfg, 2);
    let s = spat::demo_load::load_with(t.store.as_ref(), 7, false)
        .await
        .unwrap();
    let task = s.tasks["table"];
    // 250 crowd sessions × 4 items = 1 000 placements, as fast as they go.
    let mut posted = 0;
    for _ in 0..250 {
        let (status, started) = send(
            &app,
            Method::POST,
            &format!("/api/v1/tasks/{task}/sessions"),
            None,
            None,
        )
        .await;
        assert_eq!(status, 201);
        let sid = started["session"]["id"].as_i64().unwrap();
        let token = started["token"].as_str().unwrap().to_string();
        let layout: spat_core::model::Layout =
            serde_json::from_value(started["configuration"]["layout"].clone()).unwrap();
        assert!(layout.surface("Dining Table").is_some());
        for (seq, item) in ["Plate", "Fork", "Spoon", "Cup"].iter().enumerate() {
            let body = json!({"item": item, "surface": "Dining Table",
                "pose": {"x": 0.1 * seq as f64 - 0.15, "y": 0.05, "theta": 0.0}, "seq": seq});
            let (status, b) = send(
                &app,
                Method::POST,
                &format!("/api/v1/sessions/{sid}/placements"),
                Some(&token),
                Some(body),
            )
            .await;
            assert_eq!(status, 201, "{b}");
            posted += 1;
        }
    }
    assert_eq!(posted, 1000);
    // Wait until no job is pending or running, then count trainings.
    let start = Instant::now();
    loop {
        let (jobs, _) = t
            .store
            .list_jobs(
                task,
                spat::store::Page {
                    offset: 0,
                    limit: 100,
                },
            )
            .await
            .unwrap();
        if !jobs.is_empty() && jobs.iter().all(|j| j.state == "succeeded") {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(90), "{jobs:?}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let versions = t.store.list_template_versions(task).await.unwrap();
    assert!(
        (1..=3).contains(&versions.len()),
        "{} trainings for a burst",
        versions.len()
    );
    assert_eq!(
        versions[0].placements, 1000,
        "the newest version saw every placement"
    );
    assert!(t.store.count_job_runs(task).await.unwrap() <= 3);
}

async fn dead_worker_job_is_taken_over(t: &TestApp) {
    let (task, sessions) = napkin_import(t, 40, 5).await;
    let r = t
        .admin_post(&format!("/api/v1/tasks/{task}/import"), sessions)
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/train"),
            Some(ADMIN),
            None,
        )
        .await;
    assert_eq!(r.status, 202, "{}", r.text);
    let job = r.body["id"].as_i64().unwrap();
    // A worker claims the job and dies: it never renews nor finishes.
    let ghost = t
        .store
        .claim_job("ghost", spat::store::now_ms(), 400)
        .await
        .unwrap()
        .expect("claim");
    assert_eq!(ghost.id, job);
    // A live worker may not take it while the lease holds, then does.
    let cfg = fast_workers("live", 0);
    let _workers = spawn_workers(t.store.clone(), &cfg, 1);
    tokio::time::sleep(Duration::from_millis(150)).await;
    assert_eq!(
        t.store.get_job(job).await.unwrap().owner.as_deref(),
        Some("ghost")
    );
    wait_for_version(t, task, 1, Duration::from_secs(60)).await;
    let j = t.get(&format!("/api/v1/jobs/{job}")).await.body;
    assert_eq!(j["state"], "succeeded", "{j}");
    assert_eq!(j["attempts"], 2);
    assert_eq!(j["owner"], "live#0");
    // The ghost coming back late writes nothing.
    let late = spat::store::JobOutcome::Succeeded {
        result: json!({}),
        version: None,
        started_at: 0,
    };
    assert!(!t.store.finish_job(job, "ghost", late).await.unwrap());
    assert_eq!(t.store.list_template_versions(task).await.unwrap().len(), 1);
    assert_eq!(t.store.count_job_runs(task).await.unwrap(), 1);
}

async fn versions_are_immutable(t: &TestApp) {
    let cfg = fast_workers("w", 0);
    let _workers = spawn_workers(t.store.clone(), &cfg, 1);
    let (task, sessions) = napkin_import(t, 40, 9).await;
    let all = sessions.as_array().unwrap().clone();
    let (first, second) = all.split_at(30);
    assert_eq!(
        t.admin_post(
            &format!("/api/v1/tasks/{task}/import"),
            Value::Array(first.to_vec())
        )
        .await
        .status,
        201
    );
    t.call(
        Method::POST,
        &format!("/api/v1/tasks/{task}/train"),
        Some(ADMIN),
        None,
    )
    .await;
    let v1 = wait_for_version(t, task, 1, Duration::from_secs(60)).await;
    let r1 = t.get(&format!("/api/v1/tasks/{task}/template")).await;
    let etag1 = r1.headers["etag"].to_str().unwrap().to_string();
    // Same content, same ETag; If-None-Match answers 304.
    let again = t.get(&format!("/api/v1/tasks/{task}/template")).await;
    assert_eq!(again.headers["etag"].to_str().unwrap(), etag1);
    let r304 = t
        .raw(
            Request::get(format!("/api/v1/tasks/{task}/template"))
                .header("if-none-match", &etag1)
                .body(axum::body::Body::empty())
                .unwrap(),
        )
        .await;
    assert_eq!(r304.status, 304);
    // Retraining with nothing new writes no version.
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/train"),
            Some(ADMIN),
            None,
        )
        .await;
    let job = r.body["id"].as_i64().unwrap();
    let start = Instant::now();
    while t.store.get_job(job).await.unwrap().state != "succeeded" {
        assert!(start.elapsed() < Duration::from_secs(30));
        tokio::time::sleep(Duration::from_millis(25)).await;
    }
    assert_eq!(
        t.store.get_job(job).await.unwrap().result.unwrap()["up_to_date"],
        true
    );
    assert_eq!(t.store.list_template_versions(task).await.unwrap().len(), 1);
    // New placements make version 2 with another ETag; version 1 is unchanged.
    assert_eq!(
        t.admin_post(
            &format!("/api/v1/tasks/{task}/import"),
            Value::Array(second.to_vec())
        )
        .await
        .status,
        201
    );
    t.call(
        Method::POST,
        &format!("/api/v1/tasks/{task}/train"),
        Some(ADMIN),
        None,
    )
    .await;
    let v2 = wait_for_version(t, task, 2, Duration::from_secs(60)).await;
    assert_eq!(v2["placements"], 200);
    let r2 = t.get(&format!("/api/v1/tasks/{task}/template")).await;
    assert_ne!(r2.headers["etag"].to_str().unwrap(), etag1);
    let old = t
        .get(&format!("/api/v1/tasks/{task}/template?version=1"))
        .await;
    assert_eq!(old.headers["etag"].to_str().unwrap(), etag1);
    assert_eq!(old.body, v1);
    let versions = t
        .get(&format!("/api/v1/tasks/{task}/template/versions"))
        .await;
    assert_eq!(versions.body.as_array().unwrap().len(), 2);
    // α and δ overrides recompute Φ and validity without retraining.
    let strict = t
        .get(&format!(
            "/api/v1/tasks/{task}/template?delta=0.05&valid=true"
        ))
        .await;
    assert_eq!(strict.status, 200);
    let loose = t
        .get(&format!("/api/v1/tasks/{task}/template?valid=true"))
        .await;
    assert!(
        strict.body["models"].as_array().unwrap().len()
            < loose.body["models"].as_array().unwrap().len()
    );
    let a1 = t
        .get(&format!("/api/v1/tasks/{task}/template?alpha=1"))
        .await;
    let m = &a1.body["models"][0];
    let expect = m["pi"].as_f64().unwrap() / 1.1;
    assert!((m["phi"].as_f64().unwrap() - expect).abs() < 1e-9, "{m}");
    assert_eq!(t.store.list_template_versions(task).await.unwrap().len(), 2);
    // Pins: the plan honours a pinned hypothesis.
    let r = t
        .call(
            Method::PUT,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            Some(json!({"reference": {"kind": "item", "name": "Plate"}})),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    let plan = t.get(&format!("/api/v1/tasks/{task}/plan")).await.body;
    let fork = plan["plan"]["steps"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["item"] == "Fork")
        .unwrap()
        .clone();
    assert_eq!(fork["reference"]["name"], "Plate", "{plan}");
    assert_eq!(fork["pinned"], true);
    assert_eq!(
        t.get(&format!("/api/v1/tasks/{task}/pins"))
            .await
            .body
            .as_array()
            .unwrap()
            .len(),
        1
    );
    assert_eq!(
        t.call(
            Method::DELETE,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            None
        )
        .await
        .status,
        204
    );
}

async fn serving_rejects_bad_input(t: &TestApp) {
    let cfg = fast_workers("w", 0);
    let _workers = spawn_workers(t.store.clone(), &cfg, 1);
    let (task, sessions) = napkin_import(t, 30, 2).await;
    t.admin_post(&format!("/api/v1/tasks/{task}/import"), sessions)
        .await;
    t.call(
        Method::POST,
        &format!("/api/v1/tasks/{task}/train"),
        Some(ADMIN),
        None,
    )
    .await;
    wait_for_version(t, task, 1, Duration::from_secs(60)).await;
    let before = t.store.list_template_versions(task).await.unwrap();
    let place = format!("/api/v1/tasks/{task}/place");
    assert_problem(&t.get("/api/v1/tasks/999/template").await, 404);
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{}/template", task - 1)).await,
        404,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?version=77"))
            .await,
        404,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?version=0"))
            .await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?alpha=1.5"))
            .await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?alpha=-0.1"))
            .await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?delta=0"))
            .await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?delta=-1"))
            .await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?delta=NaN"))
            .await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/template?alpha=inf"))
            .await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/plan?strategy=fastest"))
            .await,
        400,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/plan?alpha=2")).await,
        422,
    );
    assert_problem(
        &t.get(&format!("/api/v1/tasks/{task}/plan?configuration_id=999"))
            .await,
        422,
    );
    assert_problem(&t.get("/api/v1/tasks/999/plan").await, 404);
    assert_problem(
        &t.call(Method::POST, &place, None, Some(json!({"item": "Toaster"})))
            .await,
        422,
    );
    assert_problem(
        // (A stranger gets 401 for a task that does not exist, as for a private one.)
        &t.call(
            Method::POST,
            "/api/v1/tasks/999/place",
            Some(ADMIN),
            Some(json!({"item": "Fork"})),
        )
        .await,
        404,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &place,
            None,
            Some(json!({"item": "Fork", "delta": 0})),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &place,
            None,
            Some(json!({"item": "Fork", "samples": 5000})),
        )
        .await,
        422,
    );
    // A reference set in which no model of the item is present.
    assert_problem(
        &t.call(
            Method::POST,
            &place,
            None,
            Some(json!({"item": "Fork", "present": []})),
        )
        .await,
        422,
    );
    assert_problem(
        &t.send_text(
            Method::POST,
            &place,
            None,
            r#"{"item": "Fork", "items": {"Napkin": [{"x": 1e999, "y": 0, "theta": 0}]}}"#,
        )
        .await,
        400,
    );
    assert_problem(
        &t.send_text(
            Method::POST,
            &place,
            None,
            r#"{"item": "Fork", "items": {"Napkin": [{"x": "NaN", "y": 0, "theta": 0}]}}"#,
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &place,
            None,
            Some(json!({"item": "Fork", "configuration_id": 999})),
        )
        .await,
        422,
    );
    // Training and pins need the admin token; pins must name a model.
    assert_problem(
        &t.call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/train"),
            None,
            None,
        )
        .await,
        401,
    );
    assert_problem(
        &t.call(Method::POST, "/api/v1/tasks/999/train", Some(ADMIN), None)
            .await,
        404,
    );
    assert_problem(
        &t.call(
            Method::PUT,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            None,
            Some(json!({"reference": {"kind": "item", "name": "Plate"}})),
        )
        .await,
        401,
    );
    assert_problem(
        &t.call(
            Method::PUT,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            Some(json!({"reference": {"kind": "item", "name": "Sofa"}})),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::PUT,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            Some(json!({"reference": {"kind": "shelf", "name": "Plate"}})),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::DELETE,
            &format!("/api/v1/tasks/{task}/pins/Fork"),
            Some(ADMIN),
            None,
        )
        .await,
        404,
    );
    assert_problem(&t.get("/api/v1/jobs/999").await, 404);
    assert_eq!(t.store.list_template_versions(task).await.unwrap(), before);
    assert!(t.store.list_pins(task).await.unwrap().is_empty());
}

/// Stopping workers waits for them and returns; a dropped handle stops them too (their
/// loop ends instead of polling a closed channel).
async fn workers_stop_when_asked_or_dropped(t: &TestApp) {
    let cfg = fast_workers("stopper", 100);
    let workers = spawn_workers(t.store.clone(), &cfg, 2);
    tokio::time::sleep(Duration::from_millis(50)).await;
    tokio::time::timeout(Duration::from_secs(10), workers.stop())
        .await
        .expect("stopped workers finish");
    let (tx, rx) = tokio::sync::watch::channel(false);
    let lone = tokio::spawn(spat::jobs::worker(t.store.clone(), cfg.clone(), rx));
    drop(tx);
    tokio::time::timeout(Duration::from_secs(10), lone)
        .await
        .expect("a worker whose stop channel is gone ends")
        .unwrap();
}

both_backends!(
    napkin_trains_by_itself,
    burst_is_debounced,
    dead_worker_job_is_taken_over,
    versions_are_immutable,
    serving_rejects_bad_input,
    workers_stop_when_asked_or_dropped,
);
