//! The object-search API on both backends: suggestions from snapshots posted over
//! HTTP, replay equals the stored models, robot moves, and every rejection (problem+json,
//! models unchanged).

mod common;

use axum::http::Method;
use common::{ADMIN, Reply, TestApp, assert_problem};
use serde_json::{Value, json};
use spat::app::persistence::{EnvStats, decode_move, decode_pairs};
use spat::store::Page;
use spat_core::search::{Environment, PairState, Snapshot};

const T0: i64 = 1_704_092_400_000;
const M: i64 = 60_000;

struct Env {
    id: i64,
    token: String,
    seed: i64,
}

async fn environment(t: &TestApp, name: &str, surfaces: &[&str], items: &[&str]) -> Env {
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
        seed: r.body["environment"]["seed"].as_i64().unwrap(),
    }
}

async fn snap(t: &TestApp, e: &Env, surface: &str, at: i64, items: &[&str]) -> Reply {
    let r = t
        .call(
            Method::POST,
            &format!("/api/v1/environments/{}/snapshots", e.id),
            Some(&e.token),
            Some(json!({"surface": surface, "observed_at": at, "items": items})),
        )
        .await;
    assert!(r.status == 201 || r.status == 200, "{}", r.text);
    r
}

async fn mv(t: &TestApp, e: &Env, item: &str, from: &str, to: &str, at: i64) -> Reply {
    t.call(
        Method::POST,
        &format!("/api/v1/environments/{}/moves", e.id),
        Some(&e.token),
        Some(json!({"item": item, "from": from, "to": to, "at": at})),
    )
    .await
}

async fn search(t: &TestApp, e: &Env, query: &str) -> Reply {
    t.get(&format!("/api/v1/environments/{}/search?{query}", e.id))
        .await
}

async fn state(t: &TestApp, e: &Env) -> spat::store::PersistenceState {
    t.store.persistence_state(e.id).await.unwrap()
}

fn pairs_of(state: &spat::store::PersistenceState) -> Vec<PairState> {
    decode_pairs(&state.pairs).unwrap()
}

fn surface<'a>(r: &'a Reply, name: &str) -> &'a Value {
    r.body["surfaces"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["surface"] == name)
        .unwrap_or_else(|| panic!("{name} missing: {}", r.text))
}

const KT: &str = "Kitchen Table";

async fn kitchen(t: &TestApp) -> Env {
    environment(
        t,
        "Flat",
        &[KT, "Counter", "Shelf"],
        &["Cup", "Book", "Plant"],
    )
    .await
}

async fn suggestions_rank_as_expected(t: &TestApp) {
    let e = kitchen(t).await;
    for k in 0..4 {
        snap(t, &e, KT, T0 + k * 10 * M, &["Cup"]).await;
    }
    snap(t, &e, "Shelf", T0 + 5 * M, &["Plant", "Book"]).await;
    snap(t, &e, "Counter", T0 + 15 * M, &[]).await;

    // While the cup is on the table (never seen to leave: μ = ∞, P = 1).
    let r = search(t, &e, &format!("item=Cup&at={}", T0 + 35 * M)).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["suggestion"], KT);
    assert_eq!(r.body["strategy"], "tpm");
    assert_eq!(r.body["surfaces"].as_array().unwrap().len(), 3);
    let kt = surface(&r, KT);
    assert_eq!(kt["rank"], 1);
    assert_eq!(kt["probability"], 1.0);
    assert!(kt["mu"].is_null(), "{}", r.text);
    assert_eq!(kt["last_seen"], T0 + 30 * M);
    assert_eq!(kt["observations"], 4);
    assert_eq!(kt["present"], true);
    assert_eq!(surface(&r, "Counter")["probability"], 0.0);
    assert!(surface(&r, "Counter")["last_seen"].is_null());

    // The robot looks again and the cup is gone: a sampled removal, μ in [30, 40] min.
    snap(t, &e, KT, T0 + 40 * M, &[]).await;
    let at = T0 + 45 * M;
    let r = search(t, &e, &format!("item=Cup&at={at}")).await;
    assert_eq!(r.body["suggestion"], KT, "{}", r.text);
    let kt = surface(&r, KT);
    let mu = kt["mu"].as_f64().unwrap();
    assert!((30.0 * M as f64..=40.0 * M as f64).contains(&mu), "{mu}");
    let p = kt["probability"].as_f64().unwrap();
    let expected = (-((at - (T0 + 30 * M)) as f64) / mu).exp();
    assert!((p - expected).abs() < 1e-12, "{p} vs {expected}");
    assert!(p > 0.0 && p < 1.0);
    assert_eq!(kt["present"], false);
    // The models endpoint shows the same μ.
    let m = t
        .get(&format!("/api/v1/environments/{}/models?item=Cup", e.id))
        .await;
    assert_eq!(m.status, 200, "{}", m.text);
    let pairs = m.body["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 1);
    assert_eq!(pairs[0]["mu"].as_f64(), Some(mu));
    assert_eq!(pairs[0]["mu_history"], json!([mu]));
    assert_eq!(pairs[0]["first_seen"], T0);
    assert_eq!(m.body["clocks"].as_array().unwrap().len(), 3);
    assert_eq!(m.body["clocks"][0]["surface"], KT);
    assert_eq!(m.body["clocks"][0]["snapshots"], 5);

    // Now it turns up on the counter.
    snap(t, &e, "Counter", T0 + 50 * M, &["Cup"]).await;
    let at = T0 + 55 * M;
    let r = search(t, &e, &format!("item=Cup&at={at}")).await;
    assert_eq!(r.body["suggestion"], "Counter");
    assert_eq!(surface(&r, KT)["rank"], 2);
    assert_eq!(surface(&r, "Shelf")["rank"], 3);
    let r = search(t, &e, &format!("item=Cup&at={at}&strategy=last_seen")).await;
    assert_eq!(r.body["suggestion"], "Counter", "{}", r.text);
    let r = search(t, &e, &format!("item=Cup&at={at}&strategy=most_frequent")).await;
    assert_eq!(r.body["suggestion"], KT, "{}", r.text);
    assert_eq!(surface(&r, KT)["score"], 4.0);
    for s in [
        "random",
        "tp_random",
        "context",
        "tpm",
        "last_seen",
        "most_frequent",
    ] {
        let q = format!("item=Cup&at={at}&strategy={s}&seed=42");
        let a = search(t, &e, &q).await;
        assert_eq!(a.status, 200, "{s}: {}", a.text);
        assert_eq!(a.body["strategy"], s);
        assert!(a.body["suggestion"].is_string(), "{s}: {}", a.text);
        assert_eq!(a.body["surfaces"].as_array().unwrap().len(), 3);
        // Deterministic for a seed.
        assert_eq!(search(t, &e, &q).await.body, a.body, "{s}");
        if s == "random" || s == "tp_random" {
            assert_eq!(a.body["seed"], 42);
        }
    }
    // The plant and the book are on the shelf; `at` defaults to now.
    let r = search(t, &e, "item=Plant").await;
    assert_eq!(r.body["suggestion"], "Shelf", "{}", r.text);
    assert!(r.body["at"].as_i64().unwrap() > T0);
    let r = search(t, &e, &format!("item=Book&at={}", T0 + 6 * M)).await;
    assert_eq!(r.body["suggestion"], "Shelf");

    // The curve of the table: starts at the last sighting with P = 1, decreasing.
    let c = t
        .get(&format!(
            "/api/v1/environments/{}/curve?item=Cup&surface={}&points=5",
            e.id, "Kitchen%20Table"
        ))
        .await;
    assert_eq!(c.status, 200, "{}", c.text);
    let pts = c.body["points"].as_array().unwrap();
    assert_eq!(pts.len(), 5);
    assert_eq!(pts[0]["t"], T0 + 30 * M);
    assert_eq!(pts[0]["p"], 1.0);
    let ps: Vec<f64> = pts.iter().map(|p| p["p"].as_f64().unwrap()).collect();
    assert!(ps.windows(2).all(|w| w[1] < w[0]), "{ps:?}");
    assert!((ps[4] - (-5.0f64).exp()).abs() < 1e-6, "{ps:?}");
    let c = t
        .get(&format!(
            "/api/v1/environments/{}/curve?item=Cup&surface=Counter&from={}&to={}&points=3",
            e.id,
            T0,
            T0 + 100 * M
        ))
        .await;
    assert_eq!(c.status, 200, "{}", c.text);
    assert!(c.body["mu"].is_null());
    assert_eq!(c.body["points"][2]["t"], T0 + 100 * M);
    assert_eq!(c.body["points"][2]["p"], 1.0);
}

/// Rebuilds the models from the stored records (arrival order, unflagged only) with the
/// library's in-memory environment.
async fn replay(t: &TestApp, e: &Env, surfaces: &[&str], items: &[&str]) -> Environment {
    let (mut recs, total) = t
        .store
        .list_snapshots(
            e.id,
            None,
            Page {
                offset: 0,
                limit: 100_000,
            },
        )
        .await
        .unwrap();
    assert_eq!(recs.len() as i64, total);
    recs.sort_by_key(|r| r.id);
    let mut env = Environment::new(e.seed as u64, surfaces, Some(items)).unwrap();
    // Late observations are applied by replaying their surface (exact, seeded draws);
    // a late robot move is stored but not applied.
    env.keep_history();
    for r in &recs {
        match decode_move(r) {
            Some(_) if r.out_of_order => {}
            Some((item, from, to)) => {
                env.robot_moved(item, from, to, r.observed_at).unwrap();
            }
            None => {
                assert_eq!(r.kind, "observation");
                let out = env
                    .ingest(&Snapshot {
                        surface: r.surface.clone(),
                        time: r.observed_at,
                        items: r.items.clone(),
                    })
                    .unwrap();
                assert!(out.applied, "{r:?}");
            }
        }
    }
    env
}

fn assert_same(env: &Environment, stored: &spat::store::PersistenceState) {
    let pairs = pairs_of(stored);
    let n: usize = env.pairs.iter().map(Vec::len).sum();
    assert_eq!(n, pairs.len());
    for p in &pairs {
        let r = env
            .pair(&p.item, &p.surface)
            .unwrap_or_else(|| panic!("{}@{} missing in replay", p.item, p.surface));
        // μ bit for bit, and the rest of the state too.
        assert_eq!(r.mu.to_bits(), p.mu.to_bits(), "{}@{}", p.item, p.surface);
        assert_eq!(r.mu_history, p.mu_history, "{}@{}", p.item, p.surface);
        assert_eq!(r, p);
    }
    let stats = EnvStats::parse(&stored.stats).unwrap();
    assert_eq!(stats.gaps, env.gaps);
}

async fn replay_equals_stored(t: &TestApp) {
    use spat_lab::sim::{Apartment, Condition, SURFACES, robot_visits};
    let items: Vec<&str> = Condition::ALL.iter().map(|c| c.item()).collect();
    let e = environment(t, "Apartment", &SURFACES, &items).await;
    let apt = Apartment::new(3, 3);
    let visits = robot_visits(3, b"test", 0, 3);
    assert!(visits.len() > 60, "{}", visits.len());
    let mut removals = 0;
    for (k, &(time, s)) in visits.iter().enumerate() {
        let o = apt.observe(s, time);
        let items: Vec<&str> = o.items.iter().map(String::as_str).collect();
        let r = snap(t, &e, &o.surface, o.time, &items).await;
        assert_eq!(r.body["out_of_order"], false, "{}", r.text);
        if k == visits.len() / 2 {
            // A late snapshot: stored, flagged, and applied by replaying its surface (the
            // final comparison with the library checks the result).
            let before = pairs_of(&state(t, &e).await);
            let r = snap(t, &e, &o.surface, o.time - M, &["cup"]).await;
            assert_eq!(r.body["out_of_order"], true, "{}", r.text);
            assert_ne!(pairs_of(&state(t, &e).await), before);
        }
    }
    // Robot moves in between, then more observations.
    let last = visits.last().unwrap().0;
    let r = mv(t, &e, "plant", "shelf", "coffee table", last + M).await;
    assert_eq!(r.status, 201, "{}", r.text);
    let r = mv(t, &e, "book", "couch", "TV stand", last + 2 * M).await;
    assert_eq!(r.status, 201, "{}", r.text);
    snap(t, &e, "coffee table", last + 3 * M, &["plant"]).await;
    snap(t, &e, "shelf", last + 4 * M, &[]).await;
    snap(t, &e, "coffee table", last + 30 * M, &[]).await;
    let stored = state(t, &e).await;
    for p in pairs_of(&stored) {
        removals += p.removals;
    }
    assert!(removals > 10, "{removals}");
    let env = replay(t, &e, &SURFACES, &items).await;
    assert_same(&env, &stored);
    // And the suggestions agree with the replayed environment.
    for c in Condition::ALL {
        let at = last + 60 * M;
        let r = search(t, &e, &format!("item={}&at={at}", c.item())).await;
        let s = env
            .suggest(c.item(), at, spat_core::search::Strategy::Tpm, 0)
            .unwrap();
        assert_eq!(r.body["suggestion"], json!(s.suggestion), "{}", c.item());
        let got = r.body["surfaces"].as_array().unwrap();
        assert_eq!(got.len(), s.surfaces.len());
        for (g, w) in got.iter().zip(&s.surfaces) {
            assert_eq!(g["surface"], w.surface.as_str());
            assert_eq!(g["mu"].as_f64(), w.mu.filter(|m| m.is_finite()));
            assert_eq!(g["last_seen"].as_i64(), w.last_seen);
            let p = g["probability"].as_f64().unwrap();
            assert!((p - w.probability).abs() <= 1e-12 * w.probability.max(1e-300));
        }
    }
}

async fn bad_input_changes_nothing(t: &TestApp) {
    let e = kitchen(t).await;
    let other = environment(t, "Garage", &["Workbench"], &["Sock"]).await;
    snap(t, &e, KT, T0, &["Cup"]).await;
    snap(t, &e, KT, T0 + 10 * M, &[]).await;
    snap(t, &e, "Counter", T0 + 12 * M, &["Cup", "Book"]).await;
    let before = state(t, &e).await;
    let before_other = state(t, &other).await;
    let count = t.counts().await.snapshots;
    let id = e.id;

    for q in [
        "item=Sock".to_string(),
        "item=".to_string(),
        "at=5".to_string(),
        "item=Cup&at=abc".into(),
        "item=Cup&at=NaN".into(),
        "item=Cup&at=inf".into(),
        "item=Cup&at=1e400".into(),
        "item=Cup&at=-5".into(),
        "item=Cup&at=1e20".into(),
        "item=Cup&strategy=oracle".into(),
        "item=Cup&strategy=random&seed=-1".into(),
    ] {
        let r = search(t, &e, &q).await;
        assert_problem(&r, 422);
        assert!(r.body["field"].is_string(), "{q}: {}", r.text);
    }
    assert_problem(
        &t.get("/api/v1/environments/999/search?item=Cup").await,
        404,
    );
    assert_problem(
        &t.get(&format!("/api/v1/environments/{id}/models?item=Sock"))
            .await,
        422,
    );
    assert_problem(&t.get("/api/v1/environments/999/models").await, 404);
    for q in [
        "item=Cup&surface=Workbench",
        "item=Sock&surface=Counter",
        "item=Cup",
        "item=Cup&surface=Counter&points=1",
        "item=Cup&surface=Counter&points=x",
        "item=Cup&surface=Counter&from=1704092400000&to=1704092300000",
        "item=Cup&surface=Counter&from=NaN",
    ] {
        assert_problem(
            &t.get(&format!("/api/v1/environments/{id}/curve?{q}")).await,
            422,
        );
    }
    // Never seen there: no model.
    assert_problem(
        &t.get(&format!(
            "/api/v1/environments/{id}/curve?item=Plant&surface=Shelf"
        ))
        .await,
        404,
    );

    // Snapshots naming another environment's surface or item; wrong tokens.
    let url = format!("/api/v1/environments/{id}/snapshots");
    let body =
        |s: &str, items: Value| json!({"surface": s, "observed_at": T0 + 20 * M, "items": items});
    for (token, b, status) in [
        (e.token.as_str(), body("Workbench", json!([])), 422),
        (e.token.as_str(), body(KT, json!(["Sock"])), 422),
        (other.token.as_str(), body(KT, json!(["Cup"])), 401),
        (ADMIN, body(KT, json!(["Cup"])), 401),
    ] {
        assert_problem(
            &t.call(Method::POST, &url, Some(token), Some(b)).await,
            status,
        );
    }
    // Moves: the same, plus same surface, bad times, unknown fields, no token.
    let url = format!("/api/v1/environments/{id}/moves");
    let m = |item: &str, from: &str, to: &str| json!({"item": item, "from": from, "to": to, "at": T0 + 20 * M});
    for (token, b, status) in [
        (Some(e.token.as_str()), m("Sock", KT, "Counter"), 422),
        (
            Some(e.token.as_str()),
            m("Cup", "Workbench", "Counter"),
            422,
        ),
        (
            Some(e.token.as_str()),
            m("Cup", "Counter", "Workbench"),
            422,
        ),
        (Some(e.token.as_str()), m("Cup", "Counter", "Counter"), 422),
        (
            Some(e.token.as_str()),
            json!({"item": "Cup", "from": "Counter", "to": KT, "at": -1}),
            422,
        ),
        (
            Some(e.token.as_str()),
            json!({"item": "Cup", "from": "Counter", "to": KT, "at": 1.5}),
            422,
        ),
        (
            Some(e.token.as_str()),
            json!({"item": "Cup", "from": "Counter", "to": KT, "when": 5}),
            422,
        ),
        (Some(other.token.as_str()), m("Cup", "Counter", KT), 401),
        (Some(ADMIN), m("Cup", "Counter", KT), 401),
        (None, m("Cup", "Counter", KT), 401),
    ] {
        assert_problem(&t.call(Method::POST, &url, token, Some(b)).await, status);
    }
    assert_problem(
        &t.send_text(
            Method::POST,
            &url,
            Some(&e.token),
            r#"{"item": "Cup", "from": "Counter", "to": "Shelf", "at": 1e400}"#,
        )
        .await,
        400,
    );
    assert_problem(
        &t.call(
            Method::POST,
            "/api/v1/environments/999/moves",
            Some(&e.token),
            Some(m("Cup", "Counter", KT)),
        )
        .await,
        // Another environment's token learns nothing about 999 (docs/access.md).
        401,
    );
    assert_eq!(state(t, &e).await, before);
    assert_eq!(state(t, &other).await, before_other);
    assert_eq!(t.counts().await.snapshots, count);
}

async fn robot_move_uses_exact_time(t: &TestApp) {
    let e = kitchen(t).await;
    snap(t, &e, KT, T0, &["Cup"]).await;
    snap(t, &e, KT, T0 + 10 * M, &["Cup"]).await;
    snap(t, &e, "Counter", T0 + 5 * M, &["Book"]).await;
    let at = T0 + 17 * M + 123;
    let r = mv(t, &e, "Cup", KT, "Counter", at).await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(r.body["applied"], true);
    assert_eq!(r.body["snapshot"]["kind"], "robot_move");
    assert_eq!(r.body["snapshot"]["surface"], KT);
    assert_eq!(r.body["snapshot"]["items"], json!(["Cup", "Counter"]));
    assert_eq!(r.body["snapshot"]["out_of_order"], false);
    // The exact duration on the table: t_f = at − t_s, no sampling; μ = t_f (first removal).
    let t_f = (at - T0) as f64;
    assert_eq!(r.body["removal"]["t_f"].as_f64(), Some(t_f), "{}", r.text);
    assert_eq!(r.body["removal"]["mu"].as_f64(), Some(t_f));
    let pairs = pairs_of(&state(t, &e).await);
    let cup_kt = pairs
        .iter()
        .find(|p| p.item == "Cup" && p.surface == KT)
        .unwrap();
    assert_eq!(cup_kt.mu, t_f);
    assert_eq!(cup_kt.mu_history, vec![t_f]);
    assert!(!cup_kt.present);
    assert_eq!(cup_kt.last_seen, at);
    assert_eq!(cup_kt.removals, 1);
    let cup_c = pairs
        .iter()
        .find(|p| p.item == "Cup" && p.surface == "Counter")
        .unwrap();
    assert!(cup_c.present);
    assert_eq!((cup_c.first_seen, cup_c.last_seen), (at, at));
    assert_eq!(cup_c.observations, 1);
    assert_eq!(r.body["pairs"].as_array().unwrap().len(), 2);
    let r = search(t, &e, &format!("item=Cup&at={}", at + M)).await;
    assert_eq!(r.body["suggestion"], "Counter", "{}", r.text);
    let p = surface(&r, KT)["probability"].as_f64().unwrap();
    assert!((p - (-(M as f64) / t_f).exp()).abs() < 1e-12);

    // Late records: an observation of the destination older than the move is flagged and
    // applied by replaying the surface in time order (the book's sighting moves to
    // at − M; the cup, put there at `at`, stays present); a move older than the table's
    // newest record is stored, flagged and not applied.
    let r = snap(t, &e, "Counter", at - M, &["Book"]).await;
    assert_eq!(r.body["out_of_order"], true, "{}", r.text);
    let pairs = pairs_of(&state(t, &e).await);
    let book = pairs.iter().find(|p| p.item == "Book").unwrap();
    assert_eq!((book.last_seen, book.observations), (at - M, 2));
    let cup_c2 = pairs
        .iter()
        .find(|p| p.item == "Cup" && p.surface == "Counter")
        .unwrap();
    assert!(cup_c2.present);
    assert_eq!((cup_c2.first_seen, cup_c2.last_seen), (at, at));
    let before = pairs_of(&state(t, &e).await);
    let r = mv(t, &e, "Cup", "Counter", KT, T0 + 12 * M).await;
    assert_eq!(r.status, 201, "{}", r.text);
    assert_eq!(r.body["applied"], false);
    assert_eq!(r.body["snapshot"]["out_of_order"], true);
    assert!(r.body["removal"].is_null());
    assert_eq!(pairs_of(&state(t, &e).await), before);

    // A retry with the same key does not move the cup twice.
    let keyed = |key: &str| {
        axum::http::Request::post(format!("/api/v1/environments/{}/moves", e.id))
            .header("authorization", format!("Bearer {}", e.token))
            .header("content-type", "application/json")
            .header("idempotency-key", key)
            .body(axum::body::Body::from(
                json!({"item": "Cup", "from": "Counter", "to": "Shelf", "at": at + 5 * M})
                    .to_string(),
            ))
            .unwrap()
    };
    let a = t.raw(keyed("m1")).await;
    assert_eq!(a.status, 201, "{}", a.text);
    let after = state(t, &e).await;
    let b = t.raw(keyed("m1")).await;
    assert_eq!(b.status, 200, "{}", b.text);
    assert_eq!(a.body["snapshot"]["id"], b.body["snapshot"]["id"]);
    assert_eq!(state(t, &e).await, after);
    let cup_c = pairs_of(&after)
        .into_iter()
        .find(|p| p.item == "Cup" && p.surface == "Counter")
        .unwrap();
    assert_eq!(cup_c.mu, (5 * M) as f64);

    // Replay over the moves and flagged records agrees too.
    let env = replay(t, &e, &[KT, "Counter", "Shelf"], &["Cup", "Book", "Plant"]).await;
    assert_same(&env, &after);
}

async fn demo_environment_loads_once(t: &TestApp) {
    let d = spat::demo_load::load_environment(t.store.as_ref(), 11)
        .await
        .unwrap();
    assert!(d.created);
    assert!(d.snapshots > 30, "{}", d.snapshots);
    assert!(d.robot_token.is_some());
    let r = t
        .get(&format!(
            "/api/v1/environments/{}/search?item=plant&at={}",
            d.environment_id,
            spat_lab::sim::APARTMENT_START + 3 * spat_lab::sim::DAY
        ))
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["suggestion"], "shelf", "{}", r.text);
    let again = spat::demo_load::load_environment(t.store.as_ref(), 11)
        .await
        .unwrap();
    assert!(!again.created);
    assert_eq!(again.environment_id, d.environment_id);
    assert_eq!(t.counts().await.snapshots as usize, d.snapshots);
}

both_backends!(
    suggestions_rank_as_expected,
    replay_equals_stored,
    bad_input_changes_nothing,
    robot_move_uses_exact_time,
    demo_environment_loads_once,
);
