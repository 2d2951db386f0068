//! Robot environments that live: late uploads applied exactly (replay in time order),
//! track-only snapshots, items and surfaces added and retired, paged models, search
//! limits, idempotent snapshot/sweep/bulk writes, scoped robot tokens; on both backends.

mod common;

use axum::http::Method;
use common::{ADMIN, Reply, TestApp, assert_problem};
use serde_json::{Value, json};
use spat::app::auth::hash_token;
use spat::app::persistence::{
    BatchModel, EnvStats, OBSERVATION, PairMemo, decode_pairs, initial_stats,
};
use spat::store::{NewObservation, NewSnapshot, PersistenceState};
use spat_core::search::PairState;
use std::sync::Arc;

const T0: i64 = 1_704_092_400_000;
const M: i64 = 60_000;

struct Env {
    id: i64,
    token: String,
}

/// An environment created through the store with a chosen seed and a known robot token,
/// so two environments can share every removal-time draw.
async fn seeded(t: &TestApp, name: &str, surfaces: &[&str], items: &[&str], seed: i64) -> Env {
    let token = format!("robot-token-of-{name}-0123456789");
    let s: Vec<String> = surfaces.iter().map(|s| s.to_string()).collect();
    let i: Vec<String> = items.iter().map(|s| s.to_string()).collect();
    let e = t
        .store
        .create_environment(name, &s, &i, &hash_token(&token), seed, &initial_stats())
        .await
        .unwrap();
    Env { id: e.id, token }
}

async fn created(t: &TestApp, name: &str, surfaces: &[&str], items: &[&str]) -> Env {
    let r = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": name, "surfaces": surfaces, "items": items}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    Env {
        id: r.body["environment"]["id"].as_i64().unwrap(),
        token: r.body["robot_token"].as_str().unwrap().to_string(),
    }
}

async fn post(t: &TestApp, e: &Env, path: &str, body: Value) -> Reply {
    t.call(
        Method::POST,
        &format!("/api/v1/environments/{}/{path}", e.id),
        Some(&e.token),
        Some(body),
    )
    .await
}

async fn keyed(t: &TestApp, token: &str, uri: &str, key: &str, body: Value) -> Reply {
    let req = axum::http::Request::post(uri)
        .header("authorization", format!("Bearer {token}"))
        .header("content-type", "application/json")
        .header("idempotency-key", key)
        .body(axum::body::Body::from(body.to_string()))
        .unwrap();
    t.raw(req).await
}

async fn bulk(t: &TestApp, e: &Env, lines: &[Value]) -> Reply {
    let mut nd = String::new();
    for l in lines {
        nd.push_str(&l.to_string());
        nd.push('\n');
    }
    let req = axum::http::Request::post(format!("/api/v1/environments/{}/snapshots/bulk", e.id))
        .header("authorization", format!("Bearer {}", e.token))
        .header("content-type", "application/x-ndjson")
        .body(axum::body::Body::from(nd))
        .unwrap();
    t.raw(req).await
}

async fn state(t: &TestApp, e: &Env) -> PersistenceState {
    t.store.persistence_state(e.id).await.unwrap()
}

fn pairs(s: &PersistenceState) -> Vec<PairState> {
    decode_pairs(&s.pairs).unwrap()
}

fn pair<'a>(ps: &'a [PairState], item: &str, surface: &str) -> &'a PairState {
    ps.iter()
        .find(|p| p.item == item && p.surface == surface)
        .unwrap_or_else(|| panic!("{item}@{surface} missing"))
}

/// A deterministic permutation (xorshift), so a failure reproduces.
fn shuffle<T>(v: &mut [T], mut seed: u64) {
    for i in (1..v.len()).rev() {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        v.swap(i, (seed % (i as u64 + 1)) as usize);
    }
}

/// Bit for bit: every pair (μ and its history by their bits), the TP Random range, and
/// the surface clocks but for their count of late arrivals.
fn assert_same_models(a: &PersistenceState, b: &PersistenceState) {
    let (pa, pb) = (pairs(a), pairs(b));
    assert_eq!(pa.len(), pb.len());
    for (x, y) in pa.iter().zip(&pb) {
        assert_eq!(x.mu.to_bits(), y.mu.to_bits(), "{}@{}", x.item, x.surface);
        let bits = |v: &[f64]| v.iter().map(|m| m.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x.mu_history), bits(&y.mu_history));
        assert_eq!(x, y);
    }
    let (sa, sb) = (
        EnvStats::parse(&a.stats).unwrap(),
        EnvStats::parse(&b.stats).unwrap(),
    );
    assert_eq!(sa.gaps, sb.gaps);
    assert_eq!(sa.clocks.len(), sb.clocks.len());
    for (ca, cb) in sa.clocks.values().zip(sb.clocks.values()) {
        assert_eq!(
            (&ca.surface, ca.last_snapshot, ca.snapshots),
            (&cb.surface, cb.last_snapshot, cb.snapshots)
        );
    }
}

/// A shuffled history (single snapshots, bulk lines and sweeps, some track-only) gives
/// the same stored models as the same history in time order.
async fn late_data_equals_in_order(t: &TestApp) {
    use spat_lab::sim::{Apartment, Condition, SURFACES, robot_visits};
    let items: Vec<&str> = Condition::ALL.iter().map(|c| c.item()).collect();
    let ordered = seeded(t, "in order", &SURFACES, &items, 4242).await;
    let shuffled = seeded(t, "shuffled", &SURFACES, &items, 4242).await;
    let apt = Apartment::new(5, 4);
    let mut history: Vec<Value> = robot_visits(5, b"late", 0, 4)
        .into_iter()
        .enumerate()
        .map(|(k, (time, s))| {
            let o = apt.observe(s, time);
            // Every fifth snapshot only tracks (the thesis's test phase).
            json!({"surface": o.surface, "observed_at": o.time, "items": o.items, "learn": k % 5 != 4})
        })
        .collect();
    assert!(history.len() > 60, "{}", history.len());
    // A sweep of every surface at the end, missing the cup everywhere.
    let end = history.last().unwrap()["observed_at"].as_i64().unwrap() + M;
    for s in SURFACES {
        history.push(json!({"surface": s, "observed_at": end, "items": []}));
    }
    for h in &history {
        let r = post(t, &ordered, "snapshots", h.clone()).await;
        assert_eq!(r.status, 201, "{}", r.text);
        assert_eq!(r.body["out_of_order"], false, "{}", r.text);
    }
    let mut late = history.clone();
    shuffle(&mut late, 99);
    let third = late.len() / 3;
    let mut flagged = 0;
    for h in &late[..third] {
        let r = post(t, &shuffled, "snapshots", h.clone()).await;
        assert_eq!(r.status, 201, "{}", r.text);
        flagged += r.body["out_of_order"].as_bool().unwrap() as usize;
    }
    let r = bulk(t, &shuffled, &late[third..2 * third]).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["stored"], json!(third));
    for h in &late[2 * third..] {
        let sweep = json!({"observed_at": h["observed_at"], "learn": h["learn"],
            "surfaces": [{"surface": h["surface"], "items": h["items"]}]});
        let r = post(t, &shuffled, "sweeps", sweep).await;
        assert_eq!(r.status, 201, "{}", r.text);
        flagged += r.body["snapshots"][0]["out_of_order"].as_bool().unwrap() as usize;
    }
    assert!(
        flagged > 5,
        "the shuffle made only {flagged} snapshots late"
    );
    let (a, b) = (state(t, &ordered).await, state(t, &shuffled).await);
    assert_same_models(&a, &b);
    assert!(pairs(&a).iter().map(|p| p.removals).sum::<u64>() > 5);
    // And the answers agree, strategy by strategy.
    for item in &items {
        for strategy in ["tpm", "routine", "last_seen", "most_frequent", "tp_random"] {
            let q = format!("search?item={item}&at={}&strategy={strategy}", end + 30 * M);
            let x = t
                .call(
                    Method::GET,
                    &format!("/api/v1/environments/{}/{q}", ordered.id),
                    Some(&ordered.token),
                    None,
                )
                .await;
            let y = t
                .call(
                    Method::GET,
                    &format!("/api/v1/environments/{}/{q}", shuffled.id),
                    Some(&shuffled.token),
                    None,
                )
                .await;
            assert_eq!(x.status, 200, "{}", x.text);
            assert_eq!(x.body["surfaces"], y.body["surfaces"], "{item} {strategy}");
            assert_eq!(x.body["not_seen_since"], y.body["not_seen_since"]);
        }
    }
}

/// `learn: false` updates last-seen times and presence, never μ or the counts.
async fn track_only_keeps_mu(t: &TestApp) {
    let e = created(t, "track", &["Table", "Shelf"], &["Cup"]).await;
    let s = |at: i64, items: Value, learn: bool| json!({"surface": "Table", "observed_at": at, "items": items, "learn": learn});
    for (at, items) in [
        (T0, json!(["Cup"])),
        (T0 + 10 * M, json!([])),
        (T0 + 20 * M, json!(["Cup"])),
    ] {
        assert_eq!(
            post(t, &e, "snapshots", s(at, items, true)).await.status,
            201
        );
    }
    let learned = pair(&pairs(&state(t, &e).await), "Cup", "Table").clone();
    assert_eq!((learned.observations, learned.removals), (2, 1));
    assert!(learned.mu.is_finite());
    // Tracked: gone, then seen again (single, sweep, bulk line).
    let r = post(t, &e, "snapshots", s(T0 + 30 * M, json!([]), false)).await;
    assert_eq!(r.status, 201, "{}", r.text);
    let p = pair(&pairs(&state(t, &e).await), "Cup", "Table").clone();
    assert!(!p.present);
    assert_eq!(
        (p.mu.to_bits(), p.removals, p.observations),
        (learned.mu.to_bits(), 1, 2)
    );
    let sweep = json!({"observed_at": T0 + 40 * M, "learn": false,
        "surfaces": [{"surface": "Table", "items": ["Cup"]}, {"surface": "Shelf", "items": [], "learn": true}]});
    assert_eq!(post(t, &e, "sweeps", sweep).await.status, 201);
    let r = bulk(t, &e, &[json!({"surface": "Table", "observed_at": T0 + 50 * M, "items": ["Cup"], "learn": false})]).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let p = pair(&pairs(&state(t, &e).await), "Cup", "Table").clone();
    assert!(p.present);
    assert_eq!(p.last_seen, T0 + 50 * M);
    assert_eq!(
        (p.mu.to_bits(), p.removals, p.observations),
        (learned.mu.to_bits(), 1, 2)
    );
    assert_eq!(p.mu_history, learned.mu_history);
    assert_eq!(p.tod, learned.tod);
    // A learned snapshot learns again.
    assert_eq!(
        post(t, &e, "snapshots", s(T0 + 60 * M, json!([]), true))
            .await
            .status,
        201
    );
    assert_eq!(
        pair(&pairs(&state(t, &e).await), "Cup", "Table").removals,
        2
    );
    // `learn` must be a boolean.
    let r = post(
        t,
        &e,
        "snapshots",
        json!({"surface": "Table", "items": [], "learn": "no"}),
    )
    .await;
    assert!(r.status == 400 || r.status == 422, "{}", r.text);
}

async fn patch(t: &TestApp, e: &Env, token: Option<&str>, body: Value) -> Reply {
    t.call(
        Method::PATCH,
        &format!("/api/v1/environments/{}", e.id),
        token,
        Some(body),
    )
    .await
}

/// Items and surfaces added and retired; history kept; retired ones not suggested.
async fn living_environment(t: &TestApp) {
    let e = created(t, "flat", &["Table", "Counter"], &["Cup"]).await;
    let cup = |s: &str, at: i64| json!({"surface": s, "observed_at": at, "items": ["Cup"]});
    assert_eq!(
        post(t, &e, "snapshots", cup("Counter", T0)).await.status,
        201
    );
    assert_eq!(
        post(t, &e, "snapshots", cup("Table", T0 + M)).await.status,
        201
    );
    // Only the admin changes an environment.
    assert_problem(
        &patch(t, &e, Some(&e.token), json!({"add_items": ["Plant"]})).await,
        401,
    );
    assert_problem(
        &patch(t, &e, None, json!({"add_items": ["Plant"]})).await,
        401,
    );
    let r = patch(
        t,
        &e,
        Some(ADMIN),
        json!({"add_items": ["Plant"], "add_surfaces": ["Shelf"]}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["items"], json!(["Cup", "Plant"]));
    assert_eq!(r.body["surfaces"], json!(["Table", "Counter", "Shelf"]));
    let r = post(
        t,
        &e,
        "snapshots",
        json!({"surface": "Shelf", "observed_at": T0 + 2 * M, "items": ["Plant", "Plant"]}),
    )
    .await;
    assert_eq!(r.status, 201, "{}", r.text);
    // Listed twice counts once (as the persistence model reads it).
    assert_eq!(r.body["items"], json!(["Plant"]));
    assert_eq!(
        pair(&pairs(&state(t, &e).await), "Plant", "Shelf").observations,
        1
    );
    // Bad changes: 422 with a JSON pointer, nothing changed.
    for (body, field) in [
        (json!({"add_items": ["Cup"]}), "/add_items/0"),
        (json!({"retire_surfaces": ["Roof"]}), "/retire_surfaces/0"),
        (
            json!({"add_items": ["Lamp"], "retire_items": ["Lamp"]}),
            "/retire_items/0",
        ),
        (json!({"add_surfaces": [""]}), "/add_surfaces/0"),
        (json!({"retire_items": ["Cup", "Plant"]}), "/retire_items"),
    ] {
        let r = patch(t, &e, Some(ADMIN), body.clone()).await;
        assert_problem(&r, 422);
        assert_eq!(r.body["field"], field, "{body}: {}", r.text);
    }
    let r = patch(t, &e, Some(ADMIN), json!({"retire": ["Cup"]})).await;
    assert!(r.status == 400 || r.status == 422, "{}", r.text);
    // Retire the counter: kept in the models, gone from answers and snapshots.
    let before = state(t, &e).await;
    let r = patch(t, &e, Some(ADMIN), json!({"retire_surfaces": ["Counter"]})).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["retired_surfaces"], json!(["Counter"]));
    assert_eq!(state(t, &e).await, before);
    let r = t
        .get(&format!(
            "/api/v1/environments/{}/search?item=Cup&at={}",
            e.id,
            T0 + 3 * M
        ))
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    let names: Vec<&str> = r.body["surfaces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["surface"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["Table", "Shelf"], "{}", r.text);
    let r = post(t, &e, "snapshots", cup("Counter", T0 + 4 * M)).await;
    assert_problem(&r, 422);
    assert!(
        r.body["detail"].as_str().unwrap().contains("retired"),
        "{}",
        r.text
    );
    let r = t
        .get(&format!(
            "/api/v1/environments/{}/models?surface=Counter",
            e.id
        ))
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["total"], 1, "{}", r.text);
    let r = t
        .get(&format!(
            "/api/v1/environments/{}/curve?item=Cup&surface=Counter",
            e.id
        ))
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    // Retired items: not searched, not observed; back again with their history.
    let r = patch(t, &e, Some(ADMIN), json!({"retire_items": ["Plant"]})).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_problem(
        &t.get(&format!("/api/v1/environments/{}/search?item=Plant", e.id))
            .await,
        422,
    );
    let r = patch(
        t,
        &e,
        Some(ADMIN),
        json!({"add_items": ["Plant"], "add_surfaces": ["Counter"]}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["retired_items"], json!([]));
    assert_eq!(r.body["retired_surfaces"], json!([]));
    let r = t
        .get(&format!(
            "/api/v1/environments/{}/search?item=Cup&at={}",
            e.id,
            T0 + 3 * M
        ))
        .await;
    assert_eq!(
        r.body["surfaces"].as_array().unwrap().len(),
        3,
        "{}",
        r.text
    );
    assert_eq!(
        post(t, &e, "snapshots", cup("Counter", T0 + 5 * M))
            .await
            .status,
        201
    );
    assert_eq!(
        pair(&pairs(&state(t, &e).await), "Cup", "Counter").observations,
        2
    );
    assert_problem(
        &t.call(
            Method::PATCH,
            "/api/v1/environments/987654",
            Some(ADMIN),
            Some(json!({})),
        )
        .await,
        404,
    );
}

/// `/models` paged and filtered, time-of-day detail on request; `/search?limit=`.
async fn models_paged_and_search_limited(t: &TestApp) {
    let e = created(t, "paged", &["A", "B", "C"], &["x", "y"]).await;
    for (k, s) in ["A", "B", "C"].iter().enumerate() {
        let r = post(
            t,
            &e,
            "snapshots",
            json!({"surface": s, "observed_at": T0 + k as i64 * M, "items": ["x", "y"]}),
        )
        .await;
        assert_eq!(r.status, 201, "{}", r.text);
    }
    let get = |q: String| async move { t.get(&format!("/api/v1/environments/{}/{q}", e.id)).await };
    let r = get("models".into()).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(
        (
            r.body["total"].as_i64(),
            r.body["pairs"].as_array().unwrap().len()
        ),
        (Some(6), 6)
    );
    assert_eq!(
        r.body["pairs"][0]["tod"],
        json!([]),
        "no time-of-day detail by default"
    );
    let r = get("models?limit=2&offset=1".into()).await;
    let page: Vec<String> = r.body["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            format!(
                "{}@{}",
                p["item"].as_str().unwrap(),
                p["surface"].as_str().unwrap()
            )
        })
        .collect();
    assert_eq!(page, ["x@B", "x@C"], "{}", r.text);
    assert_eq!(r.body["total"], 6);
    let r = get("models?item=y&surface=C&detail=tod".into()).await;
    assert_eq!(r.body["total"], 1, "{}", r.text);
    assert_eq!(r.body["pairs"][0]["tod"].as_array().unwrap().len(), 96);
    for (q, field) in [
        ("models?detail=all", "/detail"),
        ("models?surface=Roof", "/surface"),
        ("models?limit=0", "/limit"),
        ("search?item=x&limit=0", "/limit"),
        ("search?item=x&limit=two", "/limit"),
        ("search?item=x&strategy=guess", "/strategy"),
        ("search?item=x&seed=-1", "/seed"),
    ] {
        let r = get(q.into()).await;
        assert_problem(&r, 422);
        assert_eq!(r.body["field"], field, "{q}: {}", r.text);
    }
    let r = get(format!("search?item=x&at={}&limit=2", T0 + 10 * M)).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let s = r.body["surfaces"].as_array().unwrap();
    assert_eq!(s.len(), 2);
    assert_eq!(r.body["ranked"], 3, "{}", r.text);
    assert_eq!(s[0]["surface"], "C");
    for x in s {
        assert!(x["probability"].as_f64().unwrap() > 0.0, "{}", r.text);
    }
}

/// Keys name one request of one caller: same key and body replays, same key with another
/// body is a 422, another caller's equal key is another key; for snapshots, sweeps and
/// bulk lines. A key past its time to live is forgotten.
async fn idempotent_writes(t: &TestApp) {
    let e = created(t, "keys", &["Table", "Shelf"], &["Cup"]).await;
    let uri = |p: &str| format!("/api/v1/environments/{}/{p}", e.id);
    let body = json!({"surface": "Table", "observed_at": T0, "items": ["Cup"]});
    let a = keyed(t, &e.token, &uri("snapshots"), "k-1", body.clone()).await;
    assert_eq!(a.status, 201, "{}", a.text);
    let same = json!({"items": ["Cup"], "observed_at": T0, "surface": "Table"});
    let b = keyed(t, &e.token, &uri("snapshots"), "k-1", same).await;
    assert_eq!(b.status, 200, "{}", b.text);
    assert_eq!(a.body["id"], b.body["id"]);
    let snapshots = t.counts().await.snapshots;
    let other = json!({"surface": "Table", "observed_at": T0, "items": []});
    let c = keyed(t, &e.token, &uri("snapshots"), "k-1", other).await;
    assert_problem(&c, 422);
    assert!(
        c.body["type"]
            .as_str()
            .unwrap()
            .contains("idempotency-key-reused"),
        "{}",
        c.text
    );
    assert_eq!(t.counts().await.snapshots, snapshots);
    // Another caller (a scoped robot token of the same environment) has its own keys.
    let minted = t
        .call(
            Method::POST,
            "/api/v1/tokens",
            Some(ADMIN),
            Some(json!({"name": "second robot", "scope": "robot", "environment_id": e.id})),
        )
        .await;
    assert_eq!(minted.status, 201, "{}", minted.text);
    let second = minted.body["token"].as_str().unwrap().to_string();
    let d = keyed(
        t,
        &second,
        &uri("snapshots"),
        "k-1",
        json!({"surface": "Table", "observed_at": T0 + M, "items": []}),
    )
    .await;
    assert_eq!(d.status, 201, "{}", d.text);
    // A sweep: replayed whole, refused with another body.
    let sweep = json!({"observed_at": T0 + 2 * M, "surfaces": [{"surface": "Table", "items": []}, {"surface": "Shelf", "items": ["Cup"]}]});
    let s1 = keyed(t, &e.token, &uri("sweeps"), "sweep-1", sweep.clone()).await;
    assert_eq!(s1.status, 201, "{}", s1.text);
    let s2 = keyed(t, &e.token, &uri("sweeps"), "sweep-1", sweep).await;
    assert_eq!(s2.status, 200, "{}", s2.text);
    assert_eq!(s1.body["snapshots"], s2.body["snapshots"]);
    assert_eq!(s2.body["created"], false);
    let s3 = keyed(
        t,
        &e.token,
        &uri("sweeps"),
        "sweep-1",
        json!({"observed_at": T0 + 2 * M, "surfaces": [{"surface": "Table", "items": ["Cup"]}]}),
    )
    .await;
    assert_problem(&s3, 422);
    // A sweep without a time is "now": its retry is the same request.
    let now_sweep = json!({"surfaces": [{"surface": "Shelf", "items": ["Cup"]}]});
    let n1 = keyed(t, &e.token, &uri("sweeps"), "sweep-now", now_sweep.clone()).await;
    assert_eq!(n1.status, 201, "{}", n1.text);
    let n2 = keyed(t, &e.token, &uri("sweeps"), "sweep-now", now_sweep).await;
    assert_eq!(n2.status, 200, "{}", n2.text);
    // Bulk lines with keys: replays counted, a reused key refuses the upload.
    let line = |k: &str, at: i64| json!({"surface": "Shelf", "observed_at": at, "items": [], "idempotency_key": k});
    let r = bulk(t, &e, &[line("l-1", T0 + 5 * M), line("l-2", T0 + 6 * M)]).await;
    assert_eq!(
        (r.status.as_u16(), &r.body),
        (200, &json!({"stored": 2, "replayed": 0})),
        "{}",
        r.text
    );
    let r = bulk(
        t,
        &e,
        &[
            line("l-1", T0 + 5 * M),
            line("l-2", T0 + 6 * M),
            line("l-3", T0 + 7 * M),
        ],
    )
    .await;
    assert_eq!(r.body, json!({"stored": 1, "replayed": 2}), "{}", r.text);
    let snapshots = t.counts().await.snapshots;
    let r = bulk(t, &e, &[line("l-4", T0 + 8 * M), line("l-1", T0 + 9 * M)]).await;
    assert_problem(&r, 422);
    let r = bulk(t, &e, &[line("l-5", T0 + 8 * M), line("l-5", T0 + 9 * M)]).await;
    assert_problem(&r, 422);
    assert_eq!(
        t.counts().await.snapshots,
        snapshots,
        "a refused upload stores nothing"
    );
    // Past its time to live a key is forgotten: the same key names a new request.
    let env = t.store.get_environment(e.id).await.unwrap();
    let stored_key =
        spat::app::idempotency::IdempotencyKey::of(Some(b"k-1"), Some(&e.token), &json!({}))
            .unwrap()
            .unwrap()
            .stored();
    let o = NewObservation {
        snapshot: NewSnapshot {
            surface: "Table".into(),
            observed_at: T0 + 20 * M,
            items: vec![],
            kind: OBSERVATION.into(),
            idempotency_key: Some(stored_key),
        },
        learn: true,
        fingerprint: Some("another request".into()),
    };
    let model = Arc::new(BatchModel::new(
        env.seed as u64,
        env.id,
        Arc::new(PairMemo::default()),
    ));
    let r = t
        .store
        .ingest_observations(
            &env,
            std::slice::from_ref(&o),
            model.clone(),
            24 * 3600 * 1000,
        )
        .await
        .unwrap();
    assert_eq!(r.reused, Some(0), "remembered within the TTL");
    let r = t
        .store
        .ingest_observations(&env, std::slice::from_ref(&o), model.clone(), 0)
        .await
        .unwrap();
    assert_eq!(
        (r.reused, r.created.clone()),
        (None, vec![true]),
        "forgotten after the TTL"
    );
    assert_ne!(r.records[0].id, a.body["id"].as_i64().unwrap());
    // A robot move: replayed with the same body, refused with another, per caller.
    let mv = json!({"item": "Cup", "from": "Shelf", "to": "Table", "at": T0 + 30 * M});
    let m1 = keyed(t, &e.token, &uri("moves"), "move-1", mv.clone()).await;
    assert_eq!(m1.status, 201, "{}", m1.text);
    let m2 = keyed(t, &e.token, &uri("moves"), "move-1", mv.clone()).await;
    assert_eq!(m2.status, 200, "{}", m2.text);
    assert_eq!(m1.body["snapshot"]["id"], m2.body["snapshot"]["id"]);
    let snapshots = t.counts().await.snapshots;
    let back = json!({"item": "Cup", "from": "Table", "to": "Shelf", "at": T0 + 31 * M});
    let m3 = keyed(t, &e.token, &uri("moves"), "move-1", back).await;
    assert_problem(&m3, 422);
    assert!(m3.text.contains("idempotency-key-reused"), "{}", m3.text);
    assert_eq!(
        t.counts().await.snapshots,
        snapshots,
        "a refused move stores nothing"
    );
    let m4 = keyed(t, &second, &uri("moves"), "move-1", mv).await;
    assert_eq!(m4.status, 201, "another caller's key: {}", m4.text);
}

/// A scoped `robot` token posts snapshots, sweeps, bulk lines and moves; a `read` token
/// and the admin do not (docs/access.md).
async fn scoped_robot_token_posts(t: &TestApp) {
    let e = created(t, "scoped", &["Table", "Shelf"], &["Cup"]).await;
    let mint = |scope: &str| json!({"name": format!("{scope} token"), "scope": scope, "environment_id": e.id});
    let robot = t
        .call(
            Method::POST,
            "/api/v1/tokens",
            Some(ADMIN),
            Some(mint("robot")),
        )
        .await;
    let read = t
        .call(
            Method::POST,
            "/api/v1/tokens",
            Some(ADMIN),
            Some(mint("read")),
        )
        .await;
    let (robot, read) = (
        robot.body["token"].as_str().unwrap(),
        read.body["token"].as_str().unwrap(),
    );
    let uri = |p: &str| format!("/api/v1/environments/{}/{p}", e.id);
    let snap = json!({"surface": "Table", "observed_at": T0, "items": ["Cup"]});
    let r = t
        .call(
            Method::POST,
            &uri("snapshots"),
            Some(robot),
            Some(snap.clone()),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let sweep = json!({"observed_at": T0 + M, "surfaces": [{"surface": "Shelf", "items": []}]});
    assert_eq!(
        t.call(Method::POST, &uri("sweeps"), Some(robot), Some(sweep))
            .await
            .status,
        201
    );
    let mv = json!({"item": "Cup", "from": "Table", "to": "Shelf", "at": T0 + 2 * M});
    let r = t
        .call(Method::POST, &uri("moves"), Some(robot), Some(mv))
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let req = axum::http::Request::post(uri("snapshots/bulk"))
        .header("authorization", format!("Bearer {robot}"))
        .body(axum::body::Body::from(format!(
            "{}\n",
            json!({"surface": "Table", "observed_at": T0 + 3 * M, "items": []})
        )))
        .unwrap();
    assert_eq!(t.raw(req).await.status, 200);
    assert_problem(
        &t.call(
            Method::POST,
            &uri("snapshots"),
            Some(read),
            Some(snap.clone()),
        )
        .await,
        403,
    );
    assert_problem(
        &t.call(Method::POST, &uri("snapshots"), Some(ADMIN), Some(snap))
            .await,
        401,
    );
    assert_eq!(t.counts().await.snapshots, 4);
}

/// TP Random's draw depends on the environment's seed: the same data in two environments
/// with different seeds gives different μ draws for the same query seed.
async fn tp_random_per_environment(t: &TestApp) {
    let surfaces = ["A", "B", "C", "D"];
    let one = seeded(t, "tp one", &surfaces, &["x"], 1).await;
    let two = seeded(t, "tp two", &surfaces, &["x"], 2).await;
    for e in [&one, &two] {
        for (k, s) in surfaces.iter().enumerate() {
            let at = T0 + k as i64 * 7 * M;
            let r = post(
                t,
                e,
                "snapshots",
                json!({"surface": s, "observed_at": at, "items": ["x"]}),
            )
            .await;
            assert_eq!(r.status, 201, "{}", r.text);
            let r = post(
                t,
                e,
                "snapshots",
                json!({"surface": s, "observed_at": at + (k as i64 + 1) * 3 * M, "items": []}),
            )
            .await;
            assert_eq!(r.status, 201, "{}", r.text);
        }
    }
    let q = |e: &Env| {
        format!(
            "/api/v1/environments/{}/search?item=x&strategy=tp_random&seed=5&at={}",
            e.id,
            T0 + 60 * M
        )
    };
    let a = t.get(&q(&one)).await;
    let b = t.get(&q(&two)).await;
    let again = t.get(&q(&one)).await;
    assert_eq!(a.status, 200, "{}", a.text);
    let mus = |r: &Reply| {
        r.body["surfaces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["mu"].clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(mus(&a), mus(&again), "deterministic per environment");
    assert_ne!(mus(&a), mus(&b), "two environments must not share draws");
}

/// A change of the environment (PATCH) racing snapshot ingest: a snapshot is applied
/// against the lists as they are when it commits. Checked against a record read before a
/// committed PATCH, the store refuses it (nothing written) and the service checks it
/// again (422 for a retired item); under real concurrency every answer is 201 or 422,
/// and the models count exactly the accepted snapshots.
async fn patch_races_ingest(t: &TestApp) {
    let e = created(t, "race", &["Table", "Shelf"], &["Cup", "Plate"]).await;
    let stale = t.store.get_environment(e.id).await.unwrap();
    let r = patch(t, &e, Some(ADMIN), json!({"retire_items": ["Plate"]})).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let o = NewObservation {
        snapshot: NewSnapshot {
            surface: "Table".into(),
            observed_at: T0,
            items: vec!["Plate".into()],
            kind: OBSERVATION.into(),
            idempotency_key: None,
        },
        learn: true,
        fingerprint: None,
    };
    let model = Arc::new(BatchModel::new(
        stale.seed as u64,
        stale.id,
        Arc::new(PairMemo::default()),
    ));
    let before = t.counts().await.snapshots;
    let r = t
        .store
        .ingest_observations(
            &stale,
            std::slice::from_ref(&o),
            model.clone(),
            24 * 3600 * 1000,
        )
        .await
        .unwrap();
    assert!(
        r.lists_changed,
        "checked against lists a committed PATCH changed"
    );
    assert!(r.records.is_empty());
    assert_eq!(t.counts().await.snapshots, before, "nothing written");
    let r = post(
        t,
        &e,
        "snapshots",
        json!({"surface": "Table", "observed_at": T0, "items": ["Plate"]}),
    )
    .await;
    assert_problem(&r, 422);
    assert!(r.text.contains("retired"), "{}", r.text);

    // Real concurrency: robots post snapshots naming the Bowl while the admin adds and
    // retires it.
    let r = patch(t, &e, Some(ADMIN), json!({"add_items": ["Bowl"]})).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let app = std::sync::Arc::new(t.app.clone());
    let mut robots = Vec::new();
    for w in 0..3i64 {
        let (app, token, id) = (app.clone(), e.token.clone(), e.id);
        robots.push(tokio::spawn(async move {
            let mut answers = Vec::new();
            for k in 0..40i64 {
                let surface = if w % 2 == 0 { "Table" } else { "Shelf" };
                let body = json!({"surface": surface, "observed_at": T0 + M + (k * 3 + w) * 1000,
                    "items": ["Bowl", "Cup"]});
                let req = axum::http::Request::post(format!("/api/v1/environments/{id}/snapshots"))
                    .header("authorization", format!("Bearer {token}"))
                    .header("content-type", "application/json")
                    .body(axum::body::Body::from(body.to_string()))
                    .unwrap();
                let res = tower::ServiceExt::oneshot((*app).clone(), req)
                    .await
                    .unwrap();
                let status = res.status().as_u16();
                let bytes = axum::body::to_bytes(res.into_body(), usize::MAX)
                    .await
                    .unwrap();
                answers.push((status, String::from_utf8_lossy(&bytes).to_string()));
            }
            answers
        }));
    }
    let admin = {
        let (app, id) = (app.clone(), e.id);
        tokio::spawn(async move {
            let mut n = 0;
            for k in 0..10 {
                let body = if k % 2 == 0 {
                    json!({"retire_items": ["Bowl"]})
                } else {
                    json!({"add_items": ["Bowl"]})
                };
                let req = axum::http::Request::patch(format!("/api/v1/environments/{id}"))
                    .header("authorization", format!("Bearer {ADMIN}"))
                    .header("content-type", "application/json")
                    .body(axum::body::Body::from(body.to_string()))
                    .unwrap();
                let res = tower::ServiceExt::oneshot((*app).clone(), req)
                    .await
                    .unwrap();
                assert_eq!(res.status().as_u16(), 200);
                n += 1;
                tokio::time::sleep(std::time::Duration::from_millis(3)).await;
            }
            n
        })
    };
    let mut accepted = 0u64;
    let mut refused = 0u64;
    for r in robots {
        for (status, text) in r.await.unwrap() {
            match status {
                201 => accepted += 1,
                422 => {
                    assert!(text.contains("retired"), "{text}");
                    refused += 1;
                }
                _ => panic!("{status}: {text}"),
            }
        }
    }
    assert_eq!(admin.await.unwrap(), 10);
    assert_eq!(accepted + refused, 120);
    // Every accepted snapshot saw the Bowl and the Cup once, and nothing else counted.
    let ps = pairs(&state(t, &e).await);
    let seen = |item: &str| {
        ps.iter()
            .filter(|p| p.item == item)
            .map(|p| p.observations)
            .sum::<u64>()
    };
    assert_eq!(seen("Bowl"), accepted);
    assert_eq!(seen("Cup"), accepted);
    assert_eq!(seen("Plate"), 0);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn patch_races_ingest_sqlite() {
    let t = common::sqlite().await;
    patch_races_ingest(&t).await;
    t.finish().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn patch_races_ingest_postgres() {
    if let Some(t) = common::postgres().await {
        patch_races_ingest(&t).await;
        t.finish().await;
    }
}

both_backends!(
    late_data_equals_in_order,
    track_only_keeps_mu,
    living_environment,
    models_paged_and_search_limited,
    idempotent_writes,
    scoped_robot_token_posts,
    tp_random_per_environment,
);

/// Many robots posting at once. On a SQLite file the writer runs the snapshots that wait for
/// it as one group: one transaction, a savepoint each. Concurrent snapshots store the same
/// models as the same snapshots posted one at a time. A reused key is refused without
/// costing the others of its group their writes, and a replay stores nothing twice.
async fn concurrent_snapshots_equal_serial(t: &TestApp) {
    use futures::future::join_all;
    let surfaces = ["s0", "s1", "s2", "s3", "s4", "s5", "s6"];
    let items = ["a", "b", "c", "d"];
    let conc = seeded(t, "concurrent", &surfaces, &items, 11).await;
    let serial = seeded(t, "serial", &surfaces, &items, 11).await;
    let snapshot = |k: i64, j: usize| {
        let seen: Vec<&str> = items
            .iter()
            .copied()
            .filter(|_| (k as usize + j).is_multiple_of(3))
            .collect();
        json!({"surface": surfaces[j], "observed_at": T0 + k * 60_000 + j as i64 * 1_000, "items": seen})
    };
    let (conc_uri, serial_uri) = (
        format!("/api/v1/environments/{}/snapshots", conc.id),
        format!("/api/v1/environments/{}/snapshots", serial.id),
    );
    let rounds = 12;
    for k in 0..rounds {
        // One robot per surface, all at once; in some rounds also a key reused with
        // another body and a replay of an earlier snapshot.
        let mut posts: Vec<(String, Value, u16)> = (0..surfaces.len())
            .map(|j| (format!("k{k}-{j}"), snapshot(k, j), 201))
            .collect();
        if k == 5 {
            posts.insert(3, ("k0-0".into(), snapshot(5, 6), 422));
        }
        if k == 7 {
            posts.insert(2, ("k1-1".into(), snapshot(1, 1), 200));
        }
        let replies = join_all(
            posts
                .iter()
                .map(|(key, body, _)| keyed(t, &conc.token, &conc_uri, key, body.clone())),
        )
        .await;
        for ((key, _, want), r) in posts.iter().zip(&replies) {
            assert_eq!(r.status, *want, "round {k}, key {key}: {}", r.text);
        }
    }
    for k in 0..rounds {
        for j in 0..surfaces.len() {
            let r = keyed(
                t,
                &serial.token,
                &serial_uri,
                &format!("k{k}-{j}"),
                snapshot(k, j),
            )
            .await;
            assert_eq!(r.status, 201, "{}", r.text);
        }
    }
    let stored = |e: &Env| {
        let id = e.id;
        async move {
            t.get(&format!("/api/v1/environments/{id}/snapshots?limit=500"))
                .await
                .body["items"]
                .as_array()
                .map(Vec::len)
        }
    };
    assert_eq!(stored(&conc).await, Some(rounds as usize * surfaces.len()));
    assert_eq!(stored(&conc).await, stored(&serial).await);
    assert_same_models(&state(t, &conc).await, &state(t, &serial).await);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_snapshots_equal_serial_sqlite() {
    let t = common::sqlite().await;
    concurrent_snapshots_equal_serial(&t).await;
    t.finish().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_snapshots_equal_serial_postgres() {
    if let Some(t) = common::postgres().await {
        concurrent_snapshots_equal_serial(&t).await;
        t.finish().await;
    }
}
