//! The foundation API on both backends: worlds, tasks, the crowd flow, import, robot
//! snapshots, and every rejection case (problem+json, nothing stored).

mod common;

use axum::http::Method;
use common::{ADMIN, TestApp, assert_problem};
use serde_json::{Value, json};

fn layout(table_width: f64) -> Value {
    json!({"rooms": [{"name": "Kitchen", "position": {"x": 1.0, "y": 2.0, "theta": 0.5},
        "surface": [{"name": "Table", "position": {"x": 0.5, "y": 0.0, "theta": 0.0},
            "footprint": {"width": table_width, "depth": 1.0},
            "poi": [{"name": "Chair 1", "type": "Chair", "position": {"x": 0.0, "y": -0.6, "theta": 0.0},
                     "footprint": {"width": 0.4, "depth": 0.4}}]},
            {"name": "Counter", "position": {"x": -1.0, "y": 0.0, "theta": 1.57}, "footprint": {"width": 2.0, "depth": 0.6}}]}]})
}

/// Creates a small world, two items and a task; returns (world id, task id, config ids).
async fn small_task(t: &TestApp) -> (i64, i64, Vec<i64>) {
    let mut c1 = layout(2.0);
    c1["name"] = json!("A");
    let mut c2 = layout(1.6);
    c2["name"] = json!("B");
    let r = t
        .admin_post(
            "/api/v1/worlds",
            json!({"name": "Flat", "description": "d", "configurations": [c1, c2]}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let world = r.body["id"].as_i64().unwrap();
    let configs: Vec<i64> = r.body["configurations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_i64().unwrap())
        .collect();
    for item in ["Cup", "Plate"] {
        let r = t
            .admin_post(
                "/api/v1/items",
                json!({"name": item, "footprint": {"width": 0.1, "depth": 0.1}}),
            )
            .await;
        assert_eq!(r.status, 201, "{}", r.text);
    }
    let r = t
        .admin_post(
            "/api/v1/tasks",
            json!({"name": "setting", "description": "set it", "world_id": world,
                   "items": [{"item": "Cup", "count": 1}, {"item": "Plate", "count": 2}]}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    (world, r.body["id"].as_i64().unwrap(), configs)
}

async fn worlds_roundtrip(t: &TestApp) {
    let (world, task, configs) = small_task(t).await;
    let r = t.get(&format!("/api/v1/worlds/{world}")).await;
    assert_eq!(r.status, 200);
    assert_eq!(r.body["configurations"].as_array().unwrap().len(), 2);
    let r = t
        .get(&format!("/api/v1/configurations/{}", configs[0]))
        .await;
    assert_eq!(
        r.body["layout"]["rooms"][0]["surface"][0]["poi"][0]["type"],
        "Chair"
    );
    assert_eq!(r.body["layout"]["rooms"][0]["position"]["theta"], 0.5);
    let r = t.get("/api/v1/items?limit=1&offset=1").await;
    assert_eq!(r.body["total"], 2);
    assert_eq!(r.body["items"].as_array().unwrap().len(), 1);
    assert_eq!(r.body["items"][0]["name"], "Plate");
    let r = t.get(&format!("/api/v1/tasks/{task}")).await;
    assert_eq!(r.body["items"][1]["count"], 2);
    assert_eq!(r.body["sessions"], 0);
    // A configuration added later.
    let mut c3 = layout(1.0);
    c3["name"] = json!("C");
    let r = t
        .admin_post(&format!("/api/v1/worlds/{world}/configurations"), c3)
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(
        t.get(&format!("/api/v1/worlds/{world}/configurations"))
            .await
            .body
            .as_array()
            .unwrap()
            .len(),
        3
    );
}

async fn writes_need_admin(t: &TestApp) {
    let body = json!({"name": "Cup", "footprint": {"width": 0.1, "depth": 0.1}});
    assert_problem(
        &t.call(Method::POST, "/api/v1/items", None, Some(body.clone()))
            .await,
        401,
    );
    assert_problem(
        &t.call(
            Method::POST,
            "/api/v1/items",
            Some("wrong-token"),
            Some(body.clone()),
        )
        .await,
        401,
    );
    assert_problem(
        &t.call(Method::DELETE, "/api/v1/worlds/1", None, None).await,
        401,
    );
    assert_eq!(t.counts().await.worlds, 0);
    let r = t
        .store
        .list_items(spat::store::Page {
            offset: 0,
            limit: 10,
        })
        .await
        .unwrap();
    assert_eq!(r.1, 0);
}

async fn crowd_flow(t: &TestApp) {
    let (_, task, _) = small_task(t).await;
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/sessions"),
            None,
            None,
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let sid = r.body["session"]["id"].as_i64().unwrap();
    let token = r.body["token"].as_str().unwrap().to_string();
    assert_eq!(r.body["items"].as_array().unwrap().len(), 2);
    assert!(r.body["configuration"]["layout"]["rooms"].is_array());
    let url = format!("/api/v1/sessions/{sid}/placements");
    let place = |item: &str, surface: &str, x: f64, seq: i64| json!({"item": item, "surface": surface, "pose": {"x": x, "y": 0.1, "theta": 0.3}, "seq": seq});
    let r = t
        .call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Plate", "Table", 0.2, 0)),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let first_id = r.body["id"].as_i64().unwrap();
    // A retry of the same seq returns the stored placement, not a duplicate.
    let r = t
        .call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Plate", "Table", 0.2, 0)),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["id"].as_i64().unwrap(), first_id);
    // The same seq with other content is a conflict.
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Cup", "Table", 0.2, 0)),
        )
        .await,
        409,
    );
    // No token, wrong token.
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            None,
            Some(place("Cup", "Table", 0.2, 1)),
        )
        .await,
        401,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(ADMIN),
            Some(place("Cup", "Table", 0.2, 1)),
        )
        .await,
        401,
    );
    // Off the footprint, unknown surface, item not in the task, negative seq.
    let off = t
        .call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Cup", "Counter", 1.2, 1)),
        )
        .await;
    assert_problem(&off, 422);
    assert_eq!(off.body["field"], "/pose");
    // The Counter's footprint is the world's own, and the refusal says so.
    let detail = off.body["detail"].as_str().unwrap();
    assert!(
        detail.contains("off the \"Counter\" footprint (2 × 0.6 m, as the world gives it"),
        "{detail}"
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Cup", "Sofa", 0.0, 1)),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Fork", "Table", 0.0, 1)),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Cup", "Table", 0.0, -1)),
        )
        .await,
        422,
    );
    // Completing early is refused.
    let done = format!("/api/v1/sessions/{sid}/complete");
    assert_problem(&t.call(Method::POST, &done, Some(&token), None).await, 409);
    assert_eq!(
        t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Plate", "Counter", 0.5, 1))
        )
        .await
        .status,
        201
    );
    // A third plate exceeds the task's count.
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Plate", "Table", 0.1, 2)),
        )
        .await,
        409,
    );
    assert_eq!(
        t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Cup", "Table", -0.3, 2))
        )
        .await
        .status,
        201
    );
    // Resume view.
    let r = t
        .call(
            Method::GET,
            &format!("/api/v1/sessions/{sid}"),
            Some(&token),
            None,
        )
        .await;
    assert_eq!(r.body["placements"].as_array().unwrap().len(), 3);
    assert_eq!(r.body["next_seq"], 3);
    assert_eq!(r.body["remaining"].as_array().unwrap().len(), 0);
    let r = t.call(Method::POST, &done, Some(&token), None).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let code = r.body["completion_code"].as_str().unwrap().to_string();
    // Completing again returns the same code; placing after completion is refused.
    assert_eq!(
        t.call(Method::POST, &done, Some(&token), None).await.body["completion_code"],
        code.as_str()
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&token),
            Some(place("Cup", "Table", 0.0, 3)),
        )
        .await,
        409,
    );
    // Exactly the three placements are stored, with their seqs and surfaces.
    let r = t.get(&format!("/api/v1/tasks/{task}/placements")).await;
    let rows = r.body.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let got: Vec<(String, String, i64)> = rows
        .iter()
        .map(|p| {
            (
                p["item"].as_str().unwrap().into(),
                p["surface"].as_str().unwrap().into(),
                p["seq"].as_i64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        got,
        vec![
            ("Plate".into(), "Table".into(), 0),
            ("Plate".into(), "Counter".into(), 1),
            ("Cup".into(), "Table".into(), 2)
        ]
    );
    assert_eq!(rows[0]["pose"]["theta"], 0.3);
}

async fn bad_input_is_rejected_and_not_stored(t: &TestApp) {
    let (_, task, _) = small_task(t).await;
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/sessions"),
            None,
            None,
        )
        .await;
    let sid = r.body["session"]["id"].as_i64().unwrap();
    let token = r.body["token"].as_str().unwrap().to_string();
    let url = format!("/api/v1/sessions/{sid}/placements");
    let before = t.counts().await;
    let cases: &[(&str, u16)] = &[
        ("{", 400),
        ("", 400),
        ("   ", 400),
        ("[]", 422),
        ("null", 422),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": NaN, "y": 0, "theta": 0}, "seq": 0}"#,
            400,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": "NaN", "y": 0, "theta": 0}, "seq": 0}"#,
            422,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": 1e400, "y": 0, "theta": 0}, "seq": 0}"#,
            400,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": -1e999, "y": 0, "theta": 0}, "seq": 0}"#,
            400,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": "inf", "y": 0, "theta": 0}, "seq": 0}"#,
            422,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": 0, "y": 0}, "seq": 0}"#,
            422,
        ),
        (
            r#"{"item": 5, "surface": "Table", "pose": {"x": 0, "y": 0, "theta": 0}, "seq": 0}"#,
            422,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": 0, "y": 0, "theta": 0}, "seq": 1.5}"#,
            422,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": 0, "y": 0, "theta": 0}, "seq": 99999999999999999999}"#,
            422,
        ),
        (
            r#"{"item": "Cup", "surface": "Table", "pose": {"x": 0, "y": 0, "theta": 0}, "seq": 0, "extra": 1}"#,
            422,
        ),
    ];
    for (body, status) in cases {
        let r = t.send_text(Method::POST, &url, Some(&token), body).await;
        assert_problem(&r, *status);
    }
    // Wrong content type.
    let r = t
        .raw(
            axum::http::Request::post(&url)
                .header("authorization", format!("Bearer {token}"))
                .header("content-type", "text/plain")
                .body(axum::body::Body::from("{}"))
                .unwrap(),
        )
        .await;
    assert_problem(&r, 415);
    // A 10 MB body.
    let big = format!("{{\"item\": \"{}\"}}", "x".repeat(10 << 20));
    assert_problem(
        &t.send_text(Method::POST, &url, Some(&token), &big).await,
        413,
    );
    assert_problem(
        &t.send_text(Method::POST, "/api/v1/worlds", Some(ADMIN), &big)
            .await,
        413,
    );
    // Unknown ids and routes, wrong methods, bad path and query values.
    assert_problem(&t.get("/api/v1/worlds/999").await, 404);
    assert_problem(&t.get("/api/v1/tasks/999").await, 404);
    assert_problem(&t.get("/api/v1/configurations/999").await, 404);
    assert_problem(&t.get("/api/v1/environments/999").await, 404);
    assert_problem(
        &t.call(Method::POST, "/api/v1/tasks/999/sessions", None, None)
            .await,
        404,
    );
    assert_problem(
        &t.call(
            Method::POST,
            "/api/v1/sessions/999/placements",
            Some(&token),
            Some(json!({})),
        )
        .await,
        // Access is decided before the body is read (docs/access.md).
        401,
    );
    assert_problem(&t.get("/api/v1/worlds/abc").await, 400);
    assert_problem(&t.get("/api/v1/nothing").await, 404);
    assert_problem(
        &t.call(Method::PUT, "/api/v1/worlds", None, None).await,
        405,
    );
    assert_problem(&t.get("/api/v1/worlds?limit=0").await, 422);
    assert_problem(&t.get("/api/v1/worlds?limit=abc").await, 400);
    assert_problem(&t.get("/api/v1/worlds?offset=-1").await, 422);
    // Worlds: duplicate names, bad layouts, NaN footprints, duplicate surface names.
    let mut c = layout(2.0);
    c["name"] = json!("A");
    assert_problem(
        &t.admin_post(
            "/api/v1/worlds",
            json!({"name": "Flat", "configurations": [c.clone()]}),
        )
        .await,
        409,
    );
    assert_problem(
        &t.admin_post(
            "/api/v1/worlds",
            json!({"name": "", "configurations": [c.clone()]}),
        )
        .await,
        422,
    );
    assert_problem(
        &t.admin_post("/api/v1/worlds", json!({"name": "W", "configurations": []}))
            .await,
        422,
    );
    let mut neg = c.clone();
    neg["rooms"][0]["surface"][0]["footprint"]["width"] = json!(-1.0);
    assert_problem(
        &t.admin_post(
            "/api/v1/worlds",
            json!({"name": "W", "configurations": [neg]}),
        )
        .await,
        422,
    );
    let mut dup = c.clone();
    dup["rooms"][0]["surface"][1]["name"] = json!("Table");
    let r = t
        .admin_post(
            "/api/v1/worlds",
            json!({"name": "W", "configurations": [dup]}),
        )
        .await;
    assert_problem(&r, 422);
    assert!(
        r.body["field"].as_str().unwrap().contains("surface/1/name"),
        "{}",
        r.text
    );
    let mut poi_dup = c.clone();
    poi_dup["rooms"][0]["surface"][0]["poi"][0]["name"] = json!("Counter");
    assert_problem(
        &t.admin_post(
            "/api/v1/worlds",
            json!({"name": "W", "configurations": [poi_dup]}),
        )
        .await,
        422,
    );
    assert_problem(
        &t.admin_post(
            "/api/v1/worlds",
            json!({"name": "W", "configurations": [c.clone(), c.clone()]}),
        )
        .await,
        422,
    );
    // Items and tasks.
    assert_problem(
        &t.admin_post(
            "/api/v1/items",
            json!({"name": "Cup", "footprint": {"width": 0.1, "depth": 0.1}}),
        )
        .await,
        409,
    );
    assert_problem(
        &t.admin_post(
            "/api/v1/items",
            json!({"name": "Mug", "footprint": {"width": 0, "depth": 0.1}}),
        )
        .await,
        422,
    );
    assert_problem(
        &t.admin_post(
            "/api/v1/tasks",
            json!({"name": "t2", "world_id": 1, "items": [{"item": "Spork", "count": 1}]}),
        )
        .await,
        422,
    );
    assert_problem(
        &t.admin_post(
            "/api/v1/tasks",
            json!({"name": "t2", "world_id": 999, "items": [{"item": "Cup", "count": 1}]}),
        )
        .await,
        422,
    );
    assert_problem(
        &t.admin_post(
            "/api/v1/tasks",
            json!({"name": "t2", "world_id": 1, "items": [{"item": "Cup", "count": 0}]}),
        )
        .await,
        422,
    );
    assert_problem(
        &t.admin_post(
            "/api/v1/tasks",
            json!({"name": "setting", "world_id": 1, "items": [{"item": "Cup", "count": 1}]}),
        )
        .await,
        409,
    );
    let after = t.counts().await;
    assert_eq!(before, after, "a rejected request stored something");
}

async fn import_is_all_or_nothing(t: &TestApp) {
    let (_, task, configs) = small_task(t).await;
    let url = format!("/api/v1/tasks/{task}/import");
    let good = |ext: &str| {
        json!({"external_id": ext, "configuration_id": configs[0], "placements": [
            {"item": "Plate", "surface": "Table", "pose": {"x": 0.1, "y": 0.1, "theta": 0.0}, "seq": 0},
            {"item": "Cup", "surface": "Table", "pose": {"x": 0.3, "y": 0.1, "theta": 0.0}, "seq": 1}]})
    };
    let mut bad = good("u3");
    bad["placements"][1]["pose"]["x"] = json!(5.0);
    let r = t
        .admin_post(&url, json!([good("u1"), good("u2"), bad]))
        .await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/2/placements/1/pose");
    assert_eq!(t.counts().await.placements, 0);
    assert_eq!(t.counts().await.sessions, 0);
    // Unauthenticated, unknown task, unknown configuration, repeated seq.
    assert_problem(
        &t.call(Method::POST, &url, None, Some(json!([good("u1")])))
            .await,
        401,
    );
    assert_problem(
        &t.admin_post("/api/v1/tasks/999/import", json!([good("u1")]))
            .await,
        404,
    );
    let mut cfg = good("u1");
    cfg["configuration_id"] = json!(999);
    assert_problem(&t.admin_post(&url, json!([cfg])).await, 422);
    let mut rep = good("u1");
    rep["placements"][1]["seq"] = json!(0);
    assert_problem(&t.admin_post(&url, json!([rep])).await, 422);
    assert_problem(&t.admin_post(&url, json!([])).await, 422);
    assert_eq!(t.counts().await.placements, 0);
    // A good import with an idempotency key, then its retry.
    let req = |body: String, ct: &str| {
        axum::http::Request::post(&url)
            .header("authorization", format!("Bearer {ADMIN}"))
            .header("content-type", ct)
            .header("idempotency-key", "batch-1")
            .body(axum::body::Body::from(body))
            .unwrap()
    };
    let body = json!([good("u1"), good("u2")]).to_string();
    let r = t.raw(req(body.clone(), "application/json")).await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(r.body["placements"], 4);
    let r = t.raw(req(body, "application/json")).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["replayed"], true);
    assert_eq!(t.counts().await.placements, 4);
    // NDJSON, one session per line; a repeated external id is a conflict and stores nothing.
    let nd = format!("{}\n{}\n", good("u3"), good("u4"));
    let r = t
        .raw(
            axum::http::Request::post(&url)
                .header("authorization", format!("Bearer {ADMIN}"))
                .header("content-type", "application/x-ndjson")
                .body(axum::body::Body::from(nd))
                .unwrap(),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(t.counts().await.placements, 8);
    assert_problem(
        &t.admin_post(&url, json!([good("u5"), good("u1")])).await,
        409,
    );
    assert_eq!(t.counts().await.placements, 8);
    let r = t
        .raw(
            axum::http::Request::post(&url)
                .header("authorization", format!("Bearer {ADMIN}"))
                .header("content-type", "application/x-ndjson")
                .body(axum::body::Body::from(format!("{}\n{{oops\n", good("u6"))))
                .unwrap(),
        )
        .await;
    assert_problem(&r, 400);
    assert!(
        r.body["detail"].as_str().unwrap().starts_with("line 2"),
        "{}",
        r.text
    );
    assert_eq!(t.counts().await.placements, 8);
}

async fn robot_snapshots(t: &TestApp) {
    let r = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": "Apartment", "surfaces": ["Shelf", "Couch"], "items": ["Cup", "Book"]}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let env = r.body["environment"]["id"].as_i64().unwrap();
    let robot = r.body["robot_token"].as_str().unwrap().to_string();
    assert!(r.body["environment"].get("robot_token_hash").is_none());
    let url = format!("/api/v1/environments/{env}/snapshots");
    let snap = |surface: &str, at: i64, items: Value| json!({"surface": surface, "observed_at": at, "items": items});
    let r = t
        .call(
            Method::POST,
            &url,
            Some(&robot),
            Some(snap("Shelf", 1_000_000, json!(["Cup"]))),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(r.body["out_of_order"], false);
    let r = t
        .call(
            Method::POST,
            &url,
            Some(&robot),
            Some(snap("Shelf", 3_000_000, json!([]))),
        )
        .await;
    assert_eq!(r.status, 201);
    // Older than the newest of its surface: stored and flagged.
    let r = t
        .call(
            Method::POST,
            &url,
            Some(&robot),
            Some(snap("Shelf", 2_000_000, json!(["Book"]))),
        )
        .await;
    assert_eq!(r.status, 201);
    assert_eq!(r.body["out_of_order"], true);
    // Another surface's clock is its own.
    let r = t
        .call(
            Method::POST,
            &url,
            Some(&robot),
            Some(snap("Couch", 1_500_000, json!(["Book"]))),
        )
        .await;
    assert_eq!(r.body["out_of_order"], false);
    let before = t.counts().await;
    // Rejections: tokens, unknown surface or item, duplicates, bad times.
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            None,
            Some(snap("Shelf", 4_000_000, json!([]))),
        )
        .await,
        401,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(ADMIN),
            Some(snap("Shelf", 4_000_000, json!([]))),
        )
        .await,
        401,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&robot),
            Some(snap("Attic", 4_000_000, json!([]))),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&robot),
            Some(snap("Shelf", 4_000_000, json!(["Sock"]))),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&robot),
            // An item listed twice counts once (tests/living_environments.rs); one that is
            // not the environment's is refused.
            Some(snap("Shelf", 4_000_000, json!(["Cup", ""]))),
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            &url,
            Some(&robot),
            Some(snap("Shelf", -5, json!([]))),
        )
        .await,
        422,
    );
    assert_problem(
        &t.send_text(
            Method::POST,
            &url,
            Some(&robot),
            r#"{"surface": "Shelf", "observed_at": 1e400, "items": []}"#,
        )
        .await,
        400,
    );
    assert_problem(
        &t.send_text(
            Method::POST,
            &url,
            Some(&robot),
            r#"{"surface": "Shelf", "observed_at": "NaN", "items": []}"#,
        )
        .await,
        422,
    );
    assert_problem(
        &t.call(
            Method::POST,
            "/api/v1/environments/999/snapshots",
            Some(&robot),
            Some(snap("Shelf", 1, json!([]))),
        )
        .await,
        // Another environment's token learns nothing about 999 (docs/access.md).
        401,
    );
    assert_eq!(before, t.counts().await);
    // Idempotency key: the retry returns the stored snapshot.
    let keyed = |key: &str| {
        axum::http::Request::post(&url)
            .header("authorization", format!("Bearer {robot}"))
            .header("content-type", "application/json")
            .header("idempotency-key", key)
            .body(axum::body::Body::from(
                snap("Couch", 5_000_000, json!([])).to_string(),
            ))
            .unwrap()
    };
    let a = t.raw(keyed("k1")).await;
    assert_eq!(a.status, 201);
    let b = t.raw(keyed("k1")).await;
    assert_eq!(b.status, 200);
    assert_eq!(a.body["id"], b.body["id"]);
    // Listing is in time order; per surface too.
    let r = t
        .get(&format!("/api/v1/environments/{env}/snapshots"))
        .await;
    let times: Vec<i64> = r.body["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["observed_at"].as_i64().unwrap())
        .collect();
    assert_eq!(
        times,
        vec![1_000_000, 1_500_000, 2_000_000, 3_000_000, 5_000_000]
    );
    let r = t
        .get(&format!(
            "/api/v1/environments/{env}/snapshots?surface=Shelf&limit=2"
        ))
        .await;
    assert_eq!(r.body["total"], 3);
    assert_eq!(r.body["items"].as_array().unwrap().len(), 2);
    assert_eq!(
        t.get(&format!("/api/v1/environments/{env}")).await.body["snapshots"],
        5
    );
}

async fn operations_endpoints(t: &TestApp) {
    assert_eq!(t.get("/healthz").await.status, 200);
    assert_eq!(t.get("/readyz").await.status, 200);
    t.get("/api/v1/worlds").await;
    t.get("/api/v1/worlds/77").await;
    let r = t.get("/metrics").await;
    assert_eq!(r.status, 200);
    assert!(
        r.text.contains(
            r#"spat_http_requests_total{method="GET",route="/api/v1/worlds",status="200"} 1"#
        ),
        "{}",
        r.text
    );
    assert!(
        r.text
            .contains(r#"route="/api/v1/worlds/{id}",status="404""#),
        "{}",
        r.text
    );
    assert!(
        r.text.contains("spat_http_request_duration_seconds_bucket"),
        "{}",
        r.text
    );
    assert!(
        r.text.contains(r#"spat_rows_stored{table="placements"} 0"#),
        "{}",
        r.text
    );
    let r = t.get("/openapi.json").await;
    assert_eq!(r.status, 200);
    assert!(r.body["paths"]["/api/v1/sessions/{id}/placements"]["post"].is_object());
    assert_eq!(t.get("/docs/").await.status, 200);
}

async fn demo_loads_once(t: &TestApp) {
    let s = t.demo().await;
    assert!(s.created);
    assert_eq!(s.tasks.len(), 4);
    let w = t.get(&format!("/api/v1/worlds/{}", s.world_id)).await;
    assert_eq!(w.body["configurations"].as_array().unwrap().len(), 16);
    let placements = t.counts().await.placements;
    assert!(placements > 300, "{placements}");
    let again = t.demo().await;
    assert!(!again.created);
    assert_eq!(t.counts().await.placements, placements);
}

both_backends!(
    worlds_roundtrip,
    writes_need_admin,
    crowd_flow,
    bad_input_is_rejected_and_not_stored,
    import_is_all_or_nothing,
    robot_snapshots,
    operations_endpoints,
    demo_loads_once,
);

#[tokio::test]
async fn openapi_document_is_committed() {
    let generated = spat::api::openapi().to_pretty_json().unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");
    if std::env::var_os("SPAT_BLESS").is_some() {
        std::fs::write(path, format!("{generated}\n")).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed.trim_end() == generated.trim_end(),
        "openapi/openapi.json differs from what the code generates; run `SPAT_BLESS=1 cargo test --test api openapi` and commit it"
    );
}

/// Every `$ref` of the document names a schema it defines (a generator skips an operation
/// whose parameter points at nothing).
#[test]
fn openapi_references_resolve() {
    fn refs(v: &Value, out: &mut Vec<String>) {
        match v {
            Value::Object(m) => {
                if let Some(Value::String(r)) = m.get("$ref") {
                    out.push(r.clone());
                }
                m.values().for_each(|x| refs(x, out));
            }
            Value::Array(a) => a.iter().for_each(|x| refs(x, out)),
            _ => {}
        }
    }
    let doc: Value = serde_json::to_value(spat::api::openapi()).unwrap();
    let mut all = Vec::new();
    refs(&doc, &mut all);
    assert!(!all.is_empty());
    for r in all {
        let pointer = r
            .strip_prefix('#')
            .unwrap_or_else(|| panic!("external $ref {r}"));
        assert!(
            doc.pointer(pointer).is_some(),
            "{r} names nothing in the document"
        );
    }
}

#[tokio::test]
async fn placement_rate_limit() {
    let cfg = spat::api::ApiConfig {
        placement_rate: 1.0,
        ..common::config()
    };
    let t = common::sqlite_with(cfg).await;
    let (_, task, _) = small_task(&t).await;
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/tasks/{task}/sessions"),
            None,
            None,
        )
        .await;
    let sid = r.body["session"]["id"].as_i64().unwrap();
    let token = r.body["token"].as_str().unwrap().to_string();
    let url = format!("/api/v1/sessions/{sid}/placements");
    let mut limited = 0;
    for seq in 0..8 {
        let body = json!({"item": "Plate", "surface": "Table", "pose": {"x": 0.0, "y": 0.0, "theta": 0.0}, "seq": seq % 2});
        let r = t.call(Method::POST, &url, Some(&token), Some(body)).await;
        if r.status == 429 {
            assert_problem(&r, 429);
            limited += 1;
        }
    }
    assert!(limited >= 3, "{limited}");
}

#[tokio::test]
async fn session_rate_limit_per_forwarded_client() {
    async fn start(t: &TestApp, task: i64, client: &str) -> u16 {
        let req = axum::http::Request::post(format!("/api/v1/tasks/{task}/sessions"))
            .header("x-forwarded-for", format!("203.0.113.9, {client}"))
            .body(axum::body::Body::empty())
            .unwrap();
        t.raw(req).await.status.as_u16()
    }
    for trust in [true, false] {
        let cfg = spat::api::ApiConfig {
            session_rate: 0.5,
            trust_forwarded_for: trust,
            ..common::config()
        };
        let t = common::sqlite_with(cfg).await;
        let (_, task, _) = small_task(&t).await;
        let mut a = Vec::new();
        for _ in 0..8 {
            a.push(start(&t, task, "198.51.100.1").await);
        }
        assert!(a.contains(&429), "{a:?}");
        let b = start(&t, task, "198.51.100.2").await;
        // Trusted: the second client has its own bucket. Untrusted: the header is ignored
        // and both share the socket peer's.
        assert_eq!(b, if trust { 201 } else { 429 }, "trust = {trust}");
    }
}
