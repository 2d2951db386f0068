//! `field` of a problem is a JSON pointer on every endpoint (docs/design.md, the `Problem`
//! schema): bad input sent to every write operation of the OpenAPI document names its
//! field as `/…`, and a set of known mistakes name exactly the member, element, query
//! parameter or header at fault. Thesis-format worlds (§4.2.2) post as the thesis writes
//! them, and a world read back posts again as is. Both backends.
// The thesis's world example (§4.2.2) writes a bed's heading as -3.14, not π.
#![allow(clippy::approx_constant)]

mod common;

use axum::http::Method;
use common::{ADMIN, TestApp, assert_problem};
use serde_json::{Value, json};

fn is_pointer(f: &Value) -> bool {
    f.as_str()
        .is_some_and(|s| s.is_empty() || (s.starts_with('/') && !s.contains(['[', '.'])))
}

/// Every write operation with a JSON body, sent a body of the wrong shape: each 422 names
/// a field, as a pointer.
async fn every_write_names_a_pointer(t: &TestApp) {
    let demo = t.demo().await;
    let task = demo.tasks["napkin"];
    let doc = serde_json::to_value(spat::api::openapi()).unwrap();
    let mut checked = 0;
    for (path, item) in doc["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            let json_body = op["requestBody"]["content"]
                .as_object()
                .is_some_and(|c| c.contains_key("application/json"));
            if !json_body {
                continue;
            }
            let m = Method::from_bytes(method.to_uppercase().as_bytes()).unwrap();
            let uri = path
                .replace("{id}", &task.to_string())
                .replace("{item}", "Fork");
            for body in [
                json!({"name": ["not", "a", "string"], "items": 7, "rooms": 1, "surface": {}}),
                json!([{"seq": "zero"}]),
                json!("a string"),
            ] {
                let r = t
                    .call(m.clone(), &uri, Some(ADMIN), Some(body.clone()))
                    .await;
                if r.status == 422 {
                    assert!(
                        is_pointer(&r.body["field"]),
                        "{method} {uri} {body}: {}",
                        r.text
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 20, "only {checked} bodies were refused with 422");
}

/// Known mistakes and the exact pointer each names.
async fn known_mistakes_name_their_field(t: &TestApp) {
    let demo = t.demo().await;
    let task = demo.tasks["napkin"];
    let world = demo.world_id;
    let room = json!({"name": "Kitchen", "position": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "surface": [{"name": "Table", "position": {"x": 0.0, "y": 0.0, "theta": 0.0},
                     "footprint": {"width": 1.0, "depth": 1.0}},
                    {"name": "Table", "position": {"x": 1.0, "y": 0.0, "theta": 0.0}}]});
    let cases: Vec<(Method, String, Value, &str)> = vec![
        // A value the application refuses, deep in a body.
        (
            Method::POST,
            "/api/v1/worlds".into(),
            json!({"name": "W", "configurations": [{"name": "a", "rooms": [room.clone()]}]}),
            "/configurations/0/rooms/0/surface/1/name",
        ),
        // A type serde refuses, deep in a body.
        (
            Method::POST,
            "/api/v1/worlds".into(),
            json!({"name": "W", "configurations": [{"name": "a", "rooms": [
                {"name": "K", "position": {"x": "left", "y": 0.0, "theta": 0.0}}]}]}),
            "/configurations/0/rooms/0/position/x",
        ),
        // A member that is missing is named where it is missing.
        (
            Method::POST,
            "/api/v1/worlds".into(),
            json!({"name": "W", "configurations": [{"name": "a", "rooms": [
                {"name": "K", "position": {"x": 0.0, "theta": 0.0}}]}]}),
            "/configurations/0/rooms/0/position/y",
        ),
        (
            Method::POST,
            "/api/v1/items".into(),
            json!({"name": "Mug", "footprint": {"width": 0.0, "depth": 0.1}}),
            "/footprint/width",
        ),
        (
            Method::POST,
            format!("/api/v1/worlds/{world}/configurations"),
            json!({"name": "x", "rooms": []}),
            "/rooms",
        ),
        (
            Method::POST,
            "/api/v1/environments".into(),
            json!({"name": "E", "surfaces": ["a", "b"], "items": ["Cup", "Cup"]}),
            "/items/1",
        ),
        (
            Method::POST,
            "/api/v1/tokens".into(),
            json!({"name": "x", "scope": "read", "task_id": 424242}),
            "/task_id",
        ),
        (
            Method::POST,
            format!("/api/v1/tasks/{task}/import"),
            json!([{"placements": [{"item": "Cup", "surface": "X",
                "pose": {"x": 0.0, "y": 0.0, "theta": "up"}, "seq": 0}]}]),
            "/0/placements/0/pose/theta",
        ),
        (
            Method::POST,
            "/api/v1/tasks".into(),
            json!({"name": "T", "world_id": world, "items": [
                {"item": "Cup", "count": 1}, {"item": "Plate", "count": 0}]}),
            "/items/1/count",
        ),
    ];
    for (m, uri, body, want) in cases {
        let r = t
            .call(m.clone(), &uri, Some(ADMIN), Some(body.clone()))
            .await;
        assert_problem(&r, 422);
        assert_eq!(r.body["field"], want, "{m} {uri} {body}: {}", r.text);
    }
    // Query parameters and headers: one segment, named as documented.
    let r = t.get("/api/v1/worlds?limit=0").await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/limit", "{}", r.text);
    let r = t.get("/api/v1/items?offset=-1").await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/offset", "{}", r.text);
    let env = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": "Flat", "surfaces": ["Table", "Shelf"], "items": ["Cup"]}),
        )
        .await;
    assert_eq!(env.status, 201, "{}", env.text);
    let (eid, robot) = (
        env.body["environment"]["id"].as_i64().unwrap(),
        env.body["robot_token"].as_str().unwrap().to_string(),
    );
    let r = snap(
        t,
        eid,
        &robot,
        json!({"surface": "Table", "items": ["Cup"], "observed_at": "yesterday"}),
        None,
    )
    .await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/observed_at", "{}", r.text);
    let r = snap(
        t,
        eid,
        &robot,
        json!({"surface": "Table", "items": ["Cup", "Pan"]}),
        None,
    )
    .await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/items/1", "{}", r.text);
    let r = snap(
        t,
        eid,
        &robot,
        json!({"surface": "Table", "items": []}),
        Some(""),
    )
    .await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/Idempotency-Key", "{}", r.text);
    let r = t
        .call(
            Method::GET,
            &format!("/api/v1/environments/{eid}/search?item=Cup&at=noon"),
            Some(&robot),
            None,
        )
        .await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/at", "{}", r.text);
    // The whole body: the empty pointer.
    let r = t
        .call(
            Method::POST,
            "/api/v1/items",
            Some(ADMIN),
            Some(json!(true)),
        )
        .await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "", "{}", r.text);
    // Nothing of the above was stored.
    let items = t.get("/api/v1/items?limit=500").await;
    assert!(
        !items.text.contains("\"Mug\""),
        "a refused item was stored: {}",
        items.text
    );
}

/// The thesis's world JSON (§4.2.2, its brackets balanced): rooms → surface → poi with
/// `name` and `position` only.
fn thesis_world() -> Value {
    json!({
      "rooms": [{
        "name": "Bedroom",
        "position": {"x": -2.925, "y": 2.475, "theta": 0},
        "surface": [{
          "name": "Bed",
          "position": {"x": -1.55, "y": -0.875, "theta": -3.14},
          "poi": [{"name": "pillow", "position": {"x": 0.35, "y": 0.76, "theta": 0}}]
        }]
      }]
    })
}

async fn thesis_worlds_post_and_round_trip(t: &TestApp) {
    let r = t.admin_post("/api/v1/worlds", thesis_world()).await;
    assert_eq!(r.status, 201, "{}", r.text);
    let id = r.body["id"].as_i64().unwrap();
    let name = r.body["name"].as_str().unwrap().to_string();
    assert!(name.starts_with("World "), "{name}");
    assert_eq!(r.body["configurations"][0]["name"], "default");
    // The same layout again is the same default name: a conflict, nothing stored twice.
    let again = t.admin_post("/api/v1/worlds", thesis_world()).await;
    assert_problem(&again, 409);

    // Read back: every configuration with its layout, defaults filled in.
    let got = t.get(&format!("/api/v1/worlds/{id}")).await;
    assert_eq!(got.status, 200, "{}", got.text);
    let bed = &got.body["configurations"][0]["rooms"][0]["surface"][0];
    assert_eq!(bed["footprint"], json!({"width": 1.0, "depth": 1.0}));
    assert_eq!(bed["poi"][0]["type"], "poi");
    assert_eq!(
        bed["poi"][0]["footprint"],
        json!({"width": 0.1, "depth": 0.1})
    );
    assert_eq!(bed["position"]["theta"], -3.14);
    // Defaulted footprints say so.
    assert_eq!(bed["footprint_defaulted"], true, "{bed}");
    assert_eq!(bed["poi"][0]["footprint_defaulted"], true, "{bed}");

    // A placement off a defaulted footprint is refused, and the refusal says the footprint
    // is a default the world never gave.
    let r = t
        .admin_post(
            "/api/v1/items",
            json!({"name": "Pillow case", "footprint": {"width": 0.3, "depth": 0.2}}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let r = t
        .admin_post(
            "/api/v1/tasks",
            json!({"name": "make the bed", "world_id": id,
                   "items": [{"item": "Pillow case", "count": 1}]}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let task = r.body["id"].as_i64().unwrap();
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
    let place = |x: f64| {
        json!({"item": "Pillow case", "surface": "Bed",
               "pose": {"x": x, "y": 0.1, "theta": 0.0}, "seq": 0})
    };
    let url = format!("/api/v1/sessions/{sid}/placements");
    let off = t
        .call(Method::POST, &url, Some(&token), Some(place(0.7)))
        .await;
    assert_problem(&off, 422);
    assert_eq!(off.body["field"], "/pose");
    let detail = off.body["detail"].as_str().unwrap();
    assert!(
        detail.contains("off the \"Bed\" footprint (1 × 1 m, a default: the world gave no footprint for this surface"),
        "{detail}"
    );
    let on = t
        .call(Method::POST, &url, Some(&token), Some(place(0.4)))
        .await;
    assert_eq!(on.status, 201, "{}", on.text);

    // Named, with its own footprints and types kept.
    let mut named = thesis_world();
    named["name"] = json!("Thesis bedroom");
    named["rooms"][0]["surface"][0]["footprint"] = json!({"width": 2.0, "depth": 1.4});
    named["rooms"][0]["surface"][0]["poi"][0]["type"] = json!("Pillow");
    let r = t.admin_post("/api/v1/worlds", named).await;
    assert_eq!(r.status, 201, "{}", r.text);
    let nid = r.body["id"].as_i64().unwrap();
    let shown = t.get(&format!("/api/v1/worlds/{nid}")).await.body;
    let bed = &shown["configurations"][0]["rooms"][0]["surface"][0];
    assert_eq!(bed["footprint"], json!({"width": 2.0, "depth": 1.4}));
    assert_eq!(bed["poi"][0]["type"], "Pillow");
    // A given footprint is not marked; the POI's (not given) still is.
    assert!(bed.get("footprint_defaulted").is_none(), "{bed}");
    assert_eq!(bed["poi"][0]["footprint_defaulted"], true, "{bed}");

    // What GET returns posts back as is: delete the world, post its shape, read the same.
    let r = t
        .call(
            Method::DELETE,
            &format!("/api/v1/worlds/{nid}"),
            Some(ADMIN),
            None,
        )
        .await;
    assert!(r.status == 200 || r.status == 204, "{}", r.text);
    let r = t.admin_post("/api/v1/worlds", shown.clone()).await;
    assert_eq!(r.status, 201, "{}", r.text);
    let back = t
        .get(&format!("/api/v1/worlds/{}", r.body["id"]))
        .await
        .body;
    let strip = |v: &Value| {
        let mut v = v.clone();
        v["id"] = Value::Null;
        v["created_at"] = Value::Null;
        for c in v["configurations"].as_array_mut().unwrap() {
            c["id"] = Value::Null;
        }
        v
    };
    assert_eq!(strip(&back), strip(&shown));
    assert_eq!(
        back["configurations"][0]["rooms"][0]["surface"][0]["poi"][0]["footprint_defaulted"],
        true
    );

    // `footprint_defaulted` with a footprint other than the default contradicts itself:
    // refused at the flag, nothing stored.
    let mut odd = shown.clone();
    odd["name"] = json!("Odd");
    odd["configurations"][0]["rooms"][0]["surface"][0]["poi"][0]["footprint"] =
        json!({"width": 0.3, "depth": 0.3});
    let r = t.admin_post("/api/v1/worlds", odd).await;
    assert_problem(&r, 422);
    assert_eq!(
        r.body["field"],
        "/configurations/0/rooms/0/surface/0/poi/0/footprint_defaulted"
    );
    let mut odd = thesis_world();
    odd["name"] = json!("Odd");
    odd["rooms"][0]["surface"][0]["footprint"] = json!({"width": 2.0, "depth": 1.0});
    odd["rooms"][0]["surface"][0]["footprint_defaulted"] = json!(true);
    let r = t.admin_post("/api/v1/worlds", odd).await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/rooms/0/surface/0/footprint_defaulted");

    // Bad thesis-format input names its field and stores nothing.
    let mut bad = thesis_world();
    bad["name"] = json!("Bad");
    bad["rooms"][0]["surface"][0]["poi"][0]["position"] = json!({"x": 0.1, "y": 0.2});
    let r = t.admin_post("/api/v1/worlds", bad).await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/rooms/0/surface/0/poi/0/position/theta");
    let both = json!({"name": "Both", "rooms": thesis_world()["rooms"], "configurations": []});
    let r = t.admin_post("/api/v1/worlds", both).await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/rooms");
    let r = t
        .admin_post("/api/v1/worlds", json!({"name": "Empty"}))
        .await;
    assert_problem(&r, 422);
    assert_eq!(r.body["field"], "/configurations");
    let list = t.get("/api/v1/worlds?limit=500").await.text;
    assert!(
        !list.contains("\"Bad\"")
            && !list.contains("\"Both\"")
            && !list.contains("\"Empty\"")
            && !list.contains("\"Odd\"")
    );
}

both_backends!(
    every_write_names_a_pointer,
    known_mistakes_name_their_field,
    thesis_worlds_post_and_round_trip,
);

async fn snap(
    t: &TestApp,
    eid: i64,
    robot: &str,
    body: Value,
    key: Option<&'static str>,
) -> common::Reply {
    let mut req = axum::http::Request::builder()
        .method(Method::POST)
        .uri(format!("/api/v1/environments/{eid}/snapshots"))
        .header("authorization", format!("Bearer {robot}"))
        .header("content-type", "application/json");
    if let Some(k) = key {
        req = req.header("idempotency-key", k);
    }
    t.raw(req.body(axum::body::Body::from(body.to_string())).unwrap())
        .await
}
