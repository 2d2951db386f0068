//! The rosbridge v2 transport with real clients no one here wrote: `roslibpy` (PyPI) and
//! `roslib` (roslibjs, npm). The interpreter is `SPAT_PYTHON` (default `python3`), node is
//! the machine's; a missing client skips the test loudly, and fails it when `CI` is set.

mod common;

use common::ADMIN;
use serde_json::{Value, json};
use spat::app::App;
use spat::jobs::{WorkerConfig, retrain_notifier, spawn_workers};
use spat::rosbridge::{BridgeConfig, routes};
use std::process::Command;
use std::time::{Duration, Instant};

fn fast_workers() -> WorkerConfig {
    WorkerConfig {
        owner: "transport".into(),
        lease: Duration::from_millis(1500),
        poll: Duration::from_millis(20),
        max_attempts: 5,
        debounce: Duration::from_millis(50),
    }
}

/// True when `program --version` runs; otherwise skips (or fails under CI).
fn have(program: &str, what: &str) -> bool {
    let ok = Command::new(program)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "{what}: {program} is not available and CI is set"
        );
        eprintln!("SKIPPED {what}: {program} is not available");
    }
    ok
}

async fn serve(router: axum::Router) -> u16 {
    let l = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let port = l.local_addr().unwrap().port();
    tokio::spawn(async move { axum::serve(l, router).await });
    port
}

struct World {
    _t: common::TestApp,
    _workers: spat::jobs::Workers,
    ws_port: u16,
    rest_port: u16,
    task: i64,
    env: i64,
    robot: String,
    import_file: tempfile::NamedTempFile,
}

/// A trained napkin task, an environment with three surfaces, the REST API and the
/// bridge on real sockets, and a second crowd batch ready to import.
async fn world() -> World {
    let t = common::sqlite().await;
    let cfg = fast_workers();
    let app = App::new(t.store.clone(), spat::api::support::hash_token(ADMIN))
        .with_notifier(retrain_notifier(t.store.clone(), cfg.clone()));
    let workers = spawn_workers(t.store.clone(), &cfg, 1);
    let state = spat::api::AppState::for_app(app.clone(), common::config());
    let rest_port = serve(spat::api::app(state)).await;
    let bridge = BridgeConfig {
        poll: Duration::from_millis(100),
        ..BridgeConfig::default()
    };
    let ws_port = serve(routes(app, bridge, "/")).await;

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
    let first = common::napkin_sessions(&ids, 40, 5, "a");
    let r = t
        .admin_post(&format!("/api/v1/tasks/{task}/import"), first)
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let r = t
        .admin_post(&format!("/api/v1/tasks/{task}/train"), json!({}))
        .await;
    assert!(r.status.is_success(), "{}", r.text);
    app_wait_version(&t, task, 1).await;
    let import_file = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(
        import_file.path(),
        common::napkin_sessions(&ids, 20, 6, "b").to_string(),
    )
    .unwrap();
    let r = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": "flat", "surfaces": ["table", "shelf", "counter"], "items": ["keys", "mug"]}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    World {
        task,
        env: r.body["environment"]["id"].as_i64().unwrap(),
        robot: r.body["robot_token"].as_str().unwrap().to_string(),
        _t: t,
        _workers: workers,
        ws_port,
        rest_port,
        import_file,
    }
}

async fn app_wait_version(t: &common::TestApp, task: i64, version: i64) {
    let start = Instant::now();
    loop {
        let r = t.get(&format!("/api/v1/tasks/{task}/template")).await;
        if r.status == 200 && r.body["version"].as_i64() >= Some(version) {
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "no template: {}",
            r.text
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

fn client_env(w: &World) -> Vec<(&'static str, String)> {
    vec![
        ("SPAT_WS_PORT", w.ws_port.to_string()),
        ("SPAT_REST_PORT", w.rest_port.to_string()),
        ("SPAT_TASK", w.task.to_string()),
        ("SPAT_ENV", w.env.to_string()),
        ("SPAT_ROBOT_TOKEN", w.robot.clone()),
        ("SPAT_ADMIN_TOKEN", ADMIN.to_string()),
        (
            "SPAT_IMPORT_FILE",
            w.import_file.path().display().to_string(),
        ),
        ("SPAT_ITEM", "Napkin".to_string()),
        ("SPAT_SEARCH_ITEM", "keys".to_string()),
    ]
}

/// Runs a client script to completion (off the runtime, so the servers keep serving) and
/// returns the JSON line it printed.
async fn run_client(program: String, args: Vec<String>, env: Vec<(&'static str, String)>) -> Value {
    let out = tokio::task::spawn_blocking(move || {
        Command::new(&program)
            .args(&args)
            .envs(env)
            .output()
            .expect("run client")
    })
    .await
    .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "client failed:\n{stdout}\n{stderr}");
    let line = stdout
        .lines()
        .rev()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("no JSON from the client:\n{stdout}\n{stderr}"));
    serde_json::from_str(line).unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn roslibpy_reads_templates_posts_sweeps_and_follows_suggestions() {
    let python = std::env::var("SPAT_PYTHON").unwrap_or_else(|_| "python3".into());
    let has_roslibpy = have(&python, "roslibpy")
        && Command::new(&python)
            .args(["-c", "import roslibpy"])
            .output()
            .is_ok_and(|o| o.status.success());
    if !has_roslibpy {
        assert!(
            std::env::var_os("CI").is_none(),
            "roslibpy is not installed for {python}"
        );
        eprintln!("SKIPPED roslibpy: not importable by {python} (set SPAT_PYTHON)");
        return;
    }
    let w = world().await;
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/rosbridge/roslibpy_client.py"
    );
    let out = run_client(python, vec![script.into()], client_env(&w)).await;
    eprintln!("{out}");
    assert_eq!(out["template_version"], 1, "{out}");
    for k in ["items", "version", "plans", "models"] {
        assert!(
            out["template_keys"]
                .as_array()
                .unwrap()
                .iter()
                .any(|x| x == k),
            "{out}"
        );
    }
    assert!(
        out["plan_keys"]
            .as_array()
            .unwrap()
            .iter()
            .any(|x| x == "plan"),
        "{out}"
    );
    assert!(out["placement_keys"].as_array().unwrap().len() > 2, "{out}");
    assert!(
        // As on REST: a token that does not reach a task cannot tell a private task from
        // a missing one.
        out["missing_task"]
            .as_str()
            .unwrap()
            .contains("unauthorized"),
        "{out}"
    );
    assert!(
        out["unknown_service"]
            .as_str()
            .unwrap()
            .contains("not-found"),
        "{out}"
    );
    let seen: Vec<&str> = out["suggestions_seen"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    let table = seen.iter().position(|s| *s == "table");
    let shelf = seen.iter().rposition(|s| *s == "shelf");
    assert!(table.is_some() && shelf > table, "suggestions {seen:?}");
    assert_eq!(out["search_after"], "shelf", "{out}");
    let statuses: Vec<&str> = out["statuses"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    for kind in ["invalid-field", "bad-request"] {
        assert!(
            statuses.iter().any(|s| s.ends_with(kind)),
            "no {kind} status in {statuses:?}"
        );
    }
    assert!(out["fragments"].as_u64().unwrap() > 1, "{out}");
    assert_eq!(out["fragmented_equals_whole"], true, "{out}");
    assert_eq!(out["import_status"], 201, "{out}");
    let updates = out["png_updates"].as_array().unwrap();
    assert!(
        updates
            .iter()
            .any(|u| u["task_id"] == w.task && u["version"].as_i64() >= Some(2)),
        "{out}"
    );
}

/// Sets an environment's removal-time seed, so two environments draw alike.
async fn set_seed(url: &str, env: i64, seed: i64) {
    const SQL: &str = "UPDATE environments SET seed = $1 WHERE id = $2";
    if url.starts_with("sqlite") {
        let p = sqlx::SqlitePool::connect(url).await.unwrap();
        sqlx::query(SQL)
            .bind(seed)
            .bind(env)
            .execute(&p)
            .await
            .unwrap();
        p.close().await;
    } else {
        let p = sqlx::PgPool::connect(url).await.unwrap();
        sqlx::query(SQL)
            .bind(seed)
            .bind(env)
            .execute(&p)
            .await
            .unwrap();
        p.close().await;
    }
}

const SURFACES: [&str; 4] = ["table", "shelf", "counter", "sofa"];
const ITEMS: [&str; 3] = ["keys", "mug", "remote"];

/// A deterministic robot history: `n` sweeps a minute apart, each item on one surface
/// or away, some surfaces seen empty.
/// One sweep: its time and (surface, items seen) for every surface.
type Sweep = (i64, Vec<(String, Vec<String>)>);

fn history(n: usize) -> Vec<Sweep> {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let t0 = 1_700_000_000_000i64;
    (0..n)
        .map(|k| {
            let mut on: Vec<(String, Vec<String>)> = SURFACES
                .iter()
                .map(|s| (s.to_string(), Vec::new()))
                .collect();
            for it in ITEMS {
                let r = (next() % 6) as usize;
                if r < SURFACES.len() {
                    on[r].1.push(it.to_string());
                }
            }
            (t0 + 60_000 * k as i64, on)
        })
        .collect()
}

async fn new_env(t: &common::TestApp, name: &str) -> (i64, String) {
    let r = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": name, "surfaces": SURFACES, "items": ITEMS}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    let id = r.body["environment"]["id"].as_i64().unwrap();
    set_seed(&t.url, id, 4242).await;
    (id, r.body["robot_token"].as_str().unwrap().to_string())
}

async fn answers(t: &common::TestApp, env: i64, at: i64) -> Vec<Value> {
    let mut out = Vec::new();
    for it in ITEMS {
        for strategy in ["tpm", "last_seen", "most_frequent", "context"] {
            let r = t
                .get(&format!(
                    "/api/v1/environments/{env}/search?item={it}&at={at}&strategy={strategy}"
                ))
                .await;
            assert_eq!(r.status, 200, "{}", r.text);
            out.push(r.body);
        }
    }
    let mut m = t
        .get(&format!("/api/v1/environments/{env}/models"))
        .await
        .body;
    m["environment_id"] = json!(null);
    out.push(m);
    out
}

/// Sweeps and the NDJSON bulk upload give the same search answers and models as the same
/// snapshots posted one by one; a retried sweep stores nothing twice.
async fn sweeps_replay_single_snapshots(t: &common::TestApp) {
    use axum::http::Method;
    let h = history(40);
    let (single, tok1) = new_env(t, "single").await;
    let (swept, tok2) = new_env(t, "swept").await;
    let (bulk, tok3) = new_env(t, "bulk").await;
    for (at, on) in &h {
        for (s, items) in on {
            let r = t
                .call(
                    Method::POST,
                    &format!("/api/v1/environments/{single}/snapshots"),
                    Some(&tok1),
                    Some(json!({"surface": s, "observed_at": at, "items": items})),
                )
                .await;
            assert_eq!(r.status, 201, "{}", r.text);
        }
    }
    for (k, (at, on)) in h.iter().enumerate() {
        let surfaces: Vec<Value> = on
            .iter()
            .map(|(s, items)| json!({"surface": s, "items": items}))
            .collect();
        let body = json!({"observed_at": at, "surfaces": surfaces});
        let req = |key: String| {
            axum::http::Request::builder()
                .method(Method::POST)
                .uri(format!("/api/v1/environments/{swept}/sweeps"))
                .header("authorization", format!("Bearer {tok2}"))
                .header("content-type", "application/json")
                .header("idempotency-key", key)
                .body(axum::body::Body::from(body.to_string()))
                .unwrap()
        };
        let r = t.raw(req(format!("sweep-{k}"))).await;
        assert_eq!(r.status, 201, "{}", r.text);
        assert_eq!(
            r.body["snapshots"].as_array().unwrap().len(),
            SURFACES.len()
        );
        if k % 10 == 0 {
            let again = t.raw(req(format!("sweep-{k}"))).await;
            assert_eq!(again.status, 200, "{}", again.text);
            assert_eq!(again.body["snapshots"], r.body["snapshots"]);
        }
    }
    let mut ndjson = String::new();
    for (at, on) in &h {
        for (s, items) in on {
            ndjson.push_str(&json!({"surface": s, "observed_at": at, "items": items}).to_string());
            ndjson.push('\n');
        }
    }
    let req = axum::http::Request::builder()
        .method(Method::POST)
        .uri(format!("/api/v1/environments/{bulk}/snapshots/bulk"))
        .header("authorization", format!("Bearer {tok3}"))
        .header("content-type", "application/x-ndjson")
        .body(axum::body::Body::from(ndjson))
        .unwrap();
    let r = t.raw(req).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.body["stored"], h.len() * SURFACES.len(), "{}", r.text);

    let at = h.last().unwrap().0 + 3_600_000;
    let a = answers(t, single, at).await;
    assert_eq!(
        a,
        answers(t, swept, at).await,
        "sweeps differ from single snapshots"
    );
    assert_eq!(
        a,
        answers(t, bulk, at).await,
        "bulk differs from single snapshots"
    );
    for env in [single, swept, bulk] {
        let r = t.get(&format!("/api/v1/environments/{env}")).await;
        assert_eq!(r.body["snapshots"], h.len() * SURFACES.len(), "{}", r.text);
    }

    // Bad input: nothing stored, problem+json with the field.
    let bad = t
        .call(
            Method::POST,
            &format!("/api/v1/environments/{swept}/sweeps"),
            Some(&tok2),
            Some(json!({"surfaces": [{"surface": "table", "items": []}, {"surface": "roof", "items": []}]})),
        )
        .await;
    common::assert_problem(&bad, 422);
    assert_eq!(bad.body["field"], "/surfaces/1/surface", "{}", bad.text);
    let wrong = t
        .call(
            Method::POST,
            &format!("/api/v1/environments/{swept}/sweeps"),
            Some(&tok1),
            Some(json!({"surfaces": [{"surface": "table", "items": []}]})),
        )
        .await;
    assert_eq!(wrong.status.as_u16(), 401, "{}", wrong.text);
    let r = t.get(&format!("/api/v1/environments/{swept}")).await;
    assert_eq!(r.body["snapshots"], h.len() * SURFACES.len());
}

#[tokio::test]
async fn sweeps_replay_single_snapshots_sqlite() {
    let t = common::sqlite().await;
    sweeps_replay_single_snapshots(&t).await;
}

#[tokio::test]
async fn sweeps_replay_single_snapshots_postgres() {
    let Some(t) = common::postgres().await else {
        return;
    };
    sweeps_replay_single_snapshots(&t).await;
    t.finish().await;
}

/// Reads an SSE response from `port` until `needle` has appeared `times` times (or fails
/// after `within`); returns the text read.
async fn read_sse(
    port: u16,
    path: &str,
    last_id: Option<i64>,
    needle: &str,
    times: usize,
) -> String {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let mut s = tokio::net::TcpStream::connect(("127.0.0.1", port))
        .await
        .unwrap();
    let resume = last_id.map_or(String::new(), |i| format!("Last-Event-ID: {i}\r\n"));
    s.write_all(
        // An environment's events are private: the admin token reads every environment.
        format!(
            "GET {path} HTTP/1.1\r\nHost: x\r\nAccept: text/event-stream\r\n\
             Authorization: Bearer {ADMIN}\r\n{resume}\r\n"
        )
        .as_bytes(),
    )
    .await
    .unwrap();
    let mut text = String::new();
    let mut buf = [0u8; 8192];
    let deadline = Instant::now() + Duration::from_secs(30);
    while text.matches(needle).count() < times {
        let left = deadline.saturating_duration_since(Instant::now());
        match tokio::time::timeout(left, s.read(&mut buf)).await {
            Ok(Ok(n)) if n > 0 => text.push_str(&String::from_utf8_lossy(&buf[..n])),
            _ => panic!("{needle:?} ×{times} not seen on {path}:\n{text}"),
        }
    }
    text
}

/// Two app instances on one PostgreSQL database: snapshots and a template version made
/// through one are pushed by the other's SSE streams, and `Last-Event-ID` resumes.
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn sse_streams_are_correct_across_nodes() {
    use axum::http::Method;
    let Some(a) = common::postgres().await else {
        return;
    };
    let store_b = spat::store::connect(&a.url).await.unwrap();
    let state_b = spat::api::AppState::new(
        store_b.clone(),
        spat::api::support::hash_token(ADMIN),
        common::config(),
    );
    let port_b = serve(spat::api::app(state_b)).await;
    let (env, tok) = new_env(&a, "sse").await;
    let path = format!("/api/v1/environments/{env}/events");
    let reader = tokio::spawn({
        let path = path.clone();
        async move { read_sse(port_b, &path, None, "event: snapshot", 2).await }
    });
    tokio::time::sleep(Duration::from_millis(700)).await;
    for (s, items) in [("table", vec!["keys"]), ("shelf", vec![])] {
        let r = a
            .call(
                Method::POST,
                &format!("/api/v1/environments/{env}/snapshots"),
                Some(&tok),
                Some(json!({"surface": s, "items": items})),
            )
            .await;
        assert_eq!(r.status, 201, "{}", r.text);
    }
    let text = reader.await.unwrap();
    assert!(text.contains("text/event-stream"), "{text}");
    assert!(text.contains("event: suggestion"), "{text}");
    let lines: Vec<&str> = text.lines().collect();
    let ids: Vec<i64> = lines
        .windows(2)
        .filter(|w| w[0] == "event: snapshot")
        .filter_map(|w| w[1].strip_prefix("id: ")?.trim().parse().ok())
        .collect();
    assert_eq!(ids.len(), 2, "{text}");
    let first = *ids.first().unwrap();
    // Resuming after the first snapshot replays the second one from the database.
    let again = read_sse(port_b, &path, Some(first), "event: snapshot", 1).await;
    assert!(
        again.contains("\"surface\":\"shelf\",\"observed_at\""),
        "{again}"
    );
    assert!(
        !again.contains("\"surface\":\"table\",\"observed_at\""),
        "{again}"
    );
    // A malformed Last-Event-ID is a problem, not a stream.
    let r = a
        .raw(
            axum::http::Request::builder()
                .uri(&path)
                .header("authorization", format!("Bearer {ADMIN}"))
                .header("last-event-id", "yesterday")
                .body(axum::body::Body::empty())
                .unwrap(),
        )
        .await;
    common::assert_problem(&r, 422);
    drop(store_b);
    a.finish().await;
}

// ---------------------------------------------------------------------------------------
// Measurements for bench/RESULTS-transport.md (printed, never asserted on timing):
// `cargo test --test transport -- --ignored --nocapture bench_transport`

fn median_ms(mut f: impl FnMut(), reps: usize) -> f64 {
    let mut v: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1000.0
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// CPU seconds (user + system) this process has used, from /proc.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

async fn body_of(t: &common::TestApp, uri: &str, encoding: Option<&str>) -> Vec<u8> {
    // The admin reads everything (private task data included; docs/access.md).
    let mut b = axum::http::Request::builder()
        .uri(uri)
        .header("authorization", format!("Bearer {}", common::ADMIN));
    if let Some(e) = encoding {
        b = b.header("accept-encoding", e);
    }
    use tower::ServiceExt;
    let res = t
        .app
        .clone()
        .oneshot(b.body(axum::body::Body::empty()).unwrap())
        .await
        .unwrap();
    assert!(res.status().is_success(), "{uri}: {}", res.status());
    axum::body::to_bytes(res.into_body(), usize::MAX)
        .await
        .unwrap()
        .to_vec()
}

fn compress_table(rows: &[(&str, Vec<u8>)], wire: &[(usize, usize, usize)]) -> String {
    use std::io::Write;
    let mut out = String::from(
        "| message | original KB | gzip KB (ms) | brotli KB (ms) | zstd KB (ms) | png KB (ms) | best % |\n|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for ((name, raw), (gz_wire, br_wire, zs_wire)) in rows.iter().zip(wire) {
        let kb = |n: usize| n as f64 / 1024.0;
        let gz_ms = median_ms(
            || {
                let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(6));
                e.write_all(raw).unwrap();
                e.finish().unwrap();
            },
            15,
        );
        let br_ms = median_ms(
            || {
                let mut o = Vec::new();
                let mut w = brotli::CompressorWriter::new(&mut o, 4096, 4, 22);
                w.write_all(raw).unwrap();
                drop(w);
            },
            15,
        );
        let zs_ms = median_ms(|| drop(zstd::encode_all(&raw[..], 3).unwrap()), 15);
        let text = String::from_utf8_lossy(raw).to_string();
        let png = spat::rosbridge::protocol::png_pack(text.as_bytes());
        let png_ms = median_ms(
            || drop(spat::rosbridge::protocol::png_pack(text.as_bytes())),
            15,
        );
        let best = [*gz_wire, *br_wire, *zs_wire].into_iter().min().unwrap();
        out.push_str(&format!(
            "| {name} | {:.1} | {:.1} ({gz_ms:.2}) | {:.1} ({br_ms:.2}) | {:.1} ({zs_ms:.2}) | {:.1} ({png_ms:.2}) | {:.1} |\n",
            kb(raw.len()),
            kb(*gz_wire),
            kb(*br_wire),
            kb(*zs_wire),
            kb(png.len()),
            100.0 * best as f64 / raw.len() as f64,
        ));
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "benchmark: prints the transport figures"]
async fn bench_transport() {
    use axum::http::Method;
    let t = common::sqlite().await;
    // Messages: the napkin template trained on 180 users, its datasets, placements,
    // a page of 500 snapshots, the OpenAPI document.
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
    let r = t
        .admin_post(
            &format!("/api/v1/tasks/{task}/import"),
            common::napkin_sessions(&ids, 180, 3, "u"),
        )
        .await;
    assert_eq!(r.status, 201);
    let cfg = fast_workers();
    let _w = spawn_workers(t.store.clone(), &cfg, 1);
    let r = t
        .admin_post(&format!("/api/v1/tasks/{task}/train"), json!({}))
        .await;
    assert!(r.status.is_success(), "{}", r.text);
    app_wait_version(&t, task, 1).await;
    let (env, tok) = new_env(&t, "bench").await;
    let h = history(125);
    let mut nd = String::new();
    for (at, on) in &h {
        for (s, items) in on {
            nd.push_str(&json!({"surface": s, "observed_at": at, "items": items}).to_string());
            nd.push('\n');
        }
    }
    let req = axum::http::Request::builder()
        .method(Method::POST)
        .uri(format!("/api/v1/environments/{env}/snapshots/bulk"))
        .header("authorization", format!("Bearer {tok}"))
        .body(axum::body::Body::from(nd))
        .unwrap();
    assert_eq!(t.raw(req).await.status, 200);
    let uris = [
        (
            "template (all hypotheses)",
            format!("/api/v1/tasks/{task}/template"),
        ),
        (
            "datasets",
            format!("/api/v1/tasks/{task}/template/datasets"),
        ),
        ("placements", format!("/api/v1/tasks/{task}/placements")),
        (
            "500 snapshots",
            format!("/api/v1/environments/{env}/snapshots?limit=500"),
        ),
        ("/openapi.json", "/openapi.json".to_string()),
    ];
    let mut rows = Vec::new();
    let mut wire = Vec::new();
    for (name, uri) in &uris {
        let raw = body_of(&t, uri, None).await;
        let gz = body_of(&t, uri, Some("gzip")).await.len();
        let br = body_of(&t, uri, Some("br")).await.len();
        let zs = body_of(&t, uri, Some("zstd")).await.len();
        rows.push((*name, raw));
        wire.push((gz, br, zs));
    }
    println!("\n### Large messages (sizes as the compression layer sends them)\n");
    println!("{}", compress_table(&rows, &wire));

    // Ingest: single snapshots, sweeps of 7 surfaces, NDJSON bulk; wall and CPU time.
    let surfaces7 = ["s1", "s2", "s3", "s4", "s5", "s6", "s7"];
    let mk =
        |name: &str| json!({"name": name, "surfaces": surfaces7, "items": ["a", "b", "c", "d"]});
    let mut report = String::from(
        "| path | snapshots | wall s | snapshots/s | CPU ms per snapshot |\n|---|---:|---:|---:|---:|\n",
    );
    let t0 = 1_600_000_000_000i64;
    for mode in ["single", "sweep", "bulk"] {
        let r = t.admin_post("/api/v1/environments", mk(mode)).await;
        let id = r.body["environment"]["id"].as_i64().unwrap();
        let tok = r.body["robot_token"].as_str().unwrap().to_string();
        let n_sweeps = match mode {
            "bulk" => 3_000,
            _ => 300,
        };
        let (w0, c0) = (Instant::now(), cpu_seconds());
        match mode {
            "single" => {
                for k in 0..n_sweeps {
                    for (j, s) in surfaces7.iter().enumerate() {
                        let items: Vec<&str> = ["a", "b", "c", "d"]
                            .into_iter()
                            .filter(|_| (k + j) % 3 == 0)
                            .collect();
                        let r = t.call(Method::POST, &format!("/api/v1/environments/{id}/snapshots"), Some(&tok),
                    Some(json!({"surface": s, "observed_at": t0 + k as i64 * 60_000, "items": items}))).await;
                        assert_eq!(r.status, 201);
                    }
                }
            }
            "sweep" => {
                for k in 0..n_sweeps {
                    let sf: Vec<Value> = surfaces7
                        .iter()
                        .enumerate()
                        .map(|(j, s)| {
                            let items: Vec<&str> = ["a", "b", "c", "d"]
                                .into_iter()
                                .filter(|_| (k + j) % 3 == 0)
                                .collect();
                            json!({"surface": s, "items": items})
                        })
                        .collect();
                    let r = t
                        .call(
                            Method::POST,
                            &format!("/api/v1/environments/{id}/sweeps"),
                            Some(&tok),
                            Some(json!({"observed_at": t0 + k as i64 * 60_000, "surfaces": sf})),
                        )
                        .await;
                    assert_eq!(r.status, 201, "{}", r.text);
                }
            }
            _ => {
                let mut nd = String::new();
                for k in 0..n_sweeps {
                    for (j, s) in surfaces7.iter().enumerate() {
                        let items: Vec<&str> = ["a", "b", "c", "d"]
                            .into_iter()
                            .filter(|_| (k + j) % 3 == 0)
                            .collect();
                        nd.push_str(&json!({"surface": s, "observed_at": t0 + k as i64 * 60_000, "items": items}).to_string());
                        nd.push('\n');
                    }
                }
                let req = axum::http::Request::builder()
                    .method(Method::POST)
                    .uri(format!("/api/v1/environments/{id}/snapshots/bulk"))
                    .header("authorization", format!("Bearer {tok}"))
                    .body(axum::body::Body::from(nd))
                    .unwrap();
                let r = t.raw(req).await;
                assert_eq!(r.status, 200, "{}", r.text);
            }
        }
        let n = n_sweeps * 7;
        let (wall, cpu) = (w0.elapsed().as_secs_f64(), cpu_seconds() - c0);
        report.push_str(&format!(
            "| {mode} | {n} | {wall:.2} | {:.0} | {:.3} |\n",
            n as f64 / wall,
            cpu * 1000.0 / n as f64
        ));
    }
    println!(
        "\n### Ingest ({} backend, in-process, this build's profile)\n\n{report}",
        t.backend
    );

    // Dashboard bandwidth for one hour of the apartment robot (spat-lab's §7.4.2 visit
    // schedule): polling GET …/search for each item every second vs the SSE stream.
    let visits: Vec<_> = spat_lab::sim::robot_visits(7, b"bench", 0, 1)
        .into_iter()
        .take_while(|v| v.0 - spat_lab::sim::robot_visits(7, b"bench", 0, 1)[0].0 < 3_600_000)
        .collect();
    let poll_body = body_of(
        &t,
        &format!("/api/v1/environments/{env}/search?item=keys"),
        None,
    )
    .await
    .len();
    let poll_bytes_per_s = ITEMS.len() * (poll_body + 200 + 120); // response + ~headers + request
    let sse_per_snapshot = {
        let snap = body_of(
            &t,
            &format!("/api/v1/environments/{env}/snapshots?limit=1"),
            None,
        )
        .await
        .len();
        let sugg = poll_body;
        // one snapshot event, and at most one suggestion event per item
        snap + 40 + ITEMS.len() * (sugg + 40)
    };
    let sse = visits.len() * sse_per_snapshot + (3600 / 15) * 3 + 300;
    let polling = 3600 * poll_bytes_per_s;
    println!(
        "\n### Dashboard following one environment for an hour\n\nrobot visits in the hour: {}\npolling every 1 s: {:.1} KB\nSSE (worst case, every item's suggestion resent per snapshot): {:.1} KB\nsaving: {:.1} %\n",
        visits.len(),
        polling as f64 / 1024.0,
        sse as f64 / 1024.0,
        100.0 * (1.0 - sse as f64 / polling as f64)
    );
}

/// roslibjs (npm `roslib` 2.x) as a browser dashboard: `authenticate()` with the robot
/// token in `mac`, every service, a sweep seen on a CBOR subscription, a template update
/// decoded from PNG. Needs `npm ci` in tests/rosbridge (CI does it).
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn roslibjs_follows_suggestions_as_cbor_and_templates_as_png() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/rosbridge");
    if !have("node", "roslibjs") {
        return;
    }
    if !std::path::Path::new(dir)
        .join("node_modules/roslib")
        .exists()
    {
        assert!(
            std::env::var_os("CI").is_none(),
            "tests/rosbridge/node_modules is missing: run npm ci there"
        );
        eprintln!("SKIPPED roslibjs: run `npm ci` in tests/rosbridge");
        return;
    }
    let w = world().await;
    // The browser path: the bridge on the main port at /rosbridge (api::app mounts it).
    let state = spat::api::AppState::for_app(
        App::new(w._t.store.clone(), spat::api::support::hash_token(ADMIN)),
        common::config(),
    );
    let main_port = serve(spat::api::app(state)).await;
    let second = tempfile::NamedTempFile::new().unwrap();
    let world_id = w._t.store.list_configurations(1).await.unwrap();
    let ids: Vec<i64> = world_id.iter().map(|c| c.id).collect();
    std::fs::write(
        second.path(),
        common::napkin_sessions(&ids, 20, 8, "c").to_string(),
    )
    .unwrap();
    let mut env = client_env(&w);
    env.retain(|(k, _)| *k != "SPAT_WS_PORT");
    env.push(("SPAT_WS_PORT", main_port.to_string()));
    env.push(("SPAT_IMPORT_FILE2", second.path().display().to_string()));
    let script = format!("{dir}/roslibjs_client.mjs");
    let out = run_client("node".into(), vec![script], env).await;
    eprintln!("{out}");
    assert_eq!(out["template_version"], 1, "{out}");
    assert_eq!(out["plan_version"], 1, "{out}");
    assert!(
        out["bad_args"].as_str().unwrap().ends_with("invalid-field"),
        "{out}"
    );
    let seen = out["cbor_suggestions"].as_array().unwrap();
    assert_eq!(seen.last().unwrap(), "counter", "{out}");
    assert_eq!(out["import_status"], 201, "{out}");
    assert!(
        out["png_updates"]
            .as_array()
            .unwrap()
            .iter()
            .any(|u| u["task_id"] == w.task && u["version"].as_i64() >= Some(2)),
        "{out}"
    );
}

/// Bytes one reader receives on a socket until `stop` turns true.
async fn count_stream(
    port: u16,
    request: String,
    stop: tokio::sync::watch::Receiver<bool>,
) -> usize {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let mut s = tokio::net::TcpStream::connect(("127.0.0.1", port))
        .await
        .unwrap();
    s.write_all(request.as_bytes()).await.unwrap();
    let mut total = request.len();
    let mut buf = [0u8; 16384];
    let mut stop = stop;
    loop {
        tokio::select! {
            r = s.read(&mut buf) => match r {
                Ok(n) if n > 0 => total += n,
                _ => return total,
            },
            _ = stop.changed() => return total,
        }
    }
}

/// One keep-alive HTTP/1.1 GET on `s`: bytes sent plus bytes received.
async fn get_bytes(s: &mut tokio::net::TcpStream, path: &str) -> usize {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let req = format!(
        "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: application/json\r\n\
         Authorization: Bearer {ADMIN}\r\n\r\n"
    );
    s.write_all(req.as_bytes()).await.unwrap();
    let mut got = Vec::new();
    let mut buf = [0u8; 16384];
    loop {
        let n = s.read(&mut buf).await.unwrap();
        assert!(n > 0, "connection closed");
        got.extend_from_slice(&buf[..n]);
        let text = String::from_utf8_lossy(&got);
        if let Some((head, body)) = text.split_once("\r\n\r\n") {
            let len: usize = head
                .lines()
                .find_map(|l| {
                    l.to_ascii_lowercase()
                        .strip_prefix("content-length:")
                        .map(|v| v.trim().parse().unwrap())
                })
                .expect("a sized answer");
            if body.len() >= len {
                return req.len() + got.len();
            }
        }
    }
}

/// Measured bandwidth of pushed changes, for bench/RESULTS-transport.md (printed):
/// `cargo test --test transport -- --ignored --nocapture bench_live_bandwidth`.
///
/// One hour of the apartment robot (spat-lab's §7.4.2 visit schedule, seed 7) is replayed
/// into one environment with its real observation times (the hour before now), one visit
/// every `GAP` of wall time. Over that window, on real sockets: a dashboard's SSE stream
/// (`GET …/events`), a dashboard polling `GET …/search` for every item each second, and two
/// rosbridge `/spat/suggestions` subscriptions (the bridge's own task, frames counted as
/// sent): delta 0.05 (the default) and delta 0 (every change republished).
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
#[ignore = "benchmark: prints the live-update bandwidth"]
async fn bench_live_bandwidth() {
    use spat::rosbridge::protocol::{Compression, Frame};
    use spat::rosbridge::topics::{Delivery, Source, SuggestionFilter, run};
    const GAP: Duration = Duration::from_secs(2);
    let t = common::sqlite().await;
    let (env, tok) = new_env(&t, "live").await;
    let state = spat::api::AppState::new(
        t.store.clone(),
        spat::api::support::hash_token(ADMIN),
        common::config(),
    );
    let port = serve(spat::api::app(state)).await;
    let app = App::new(t.store.clone(), spat::api::support::hash_token(ADMIN));
    let day = spat_lab::sim::robot_visits(7, b"bench", 0, 1);
    let first = day[0].0;
    let visits: Vec<_> = day
        .into_iter()
        .take_while(|v| v.0 - first < 3_600_000)
        .collect();
    let now = spat::store::now_ms();
    let (stop_tx, stop_rx) = tokio::sync::watch::channel(false);
    // The SSE dashboard.
    let sse = tokio::spawn(count_stream(
        port,
        format!(
            "GET /api/v1/environments/{env}/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\
             Accept: text/event-stream\r\nAuthorization: Bearer {ADMIN}\r\n\r\n"
        ),
        stop_rx.clone(),
    ));
    // The polling dashboard: every item's search, once a second, on one keep-alive socket.
    let poller = tokio::spawn({
        let stop = stop_rx.clone();
        async move {
            let mut s = tokio::net::TcpStream::connect(("127.0.0.1", port))
                .await
                .unwrap();
            let (mut bytes, mut rounds) = (0usize, 0usize);
            let mut tick = tokio::time::interval(Duration::from_secs(1));
            while !*stop.borrow() {
                tick.tick().await;
                for it in ITEMS {
                    bytes += get_bytes(
                        &mut s,
                        &format!("/api/v1/environments/{env}/search?item={it}"),
                    )
                    .await;
                }
                rounds += 1;
            }
            (bytes, rounds)
        }
    });
    // Two rosbridge subscriptions, as the bridge runs them (default poll).
    let poll = BridgeConfig::default().poll;
    let mut subs = Vec::new();
    for delta in [0.05, 0.0] {
        let (tx, mut rx) = tokio::sync::mpsc::channel::<Frame>(1024);
        let filter = SuggestionFilter {
            environment_id: env,
            items: ITEMS.iter().map(|s| s.to_string()).collect(),
            delta,
            strategy: None,
        };
        let d = Delivery {
            id: None,
            topic: "/spat/suggestions".into(),
            compression: Compression::None,
            fragment_size: None,
            throttle: Duration::ZERO,
            queue_length: 100,
        };
        let task = tokio::spawn(run(
            app.clone(),
            Source::Suggestions {
                filter,
                last: Default::default(),
            },
            d,
            poll,
            tx,
        ));
        let counter = tokio::spawn(async move {
            let (mut bytes, mut msgs) = (0usize, 0usize);
            while let Some(f) = rx.recv().await {
                bytes += match f {
                    Frame::Text(s) => s.len(),
                    Frame::Binary(b) => b.len(),
                };
                msgs += 1;
            }
            (bytes, msgs)
        });
        subs.push((delta, task, counter));
    }
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let start = Instant::now();
    for (i, (at, surface)) in visits.iter().enumerate() {
        let observed_at = now - 3_600_000 + (at - first);
        let items: Vec<&str> = ITEMS
            .iter()
            .enumerate()
            .filter(|(k, _)| (i + k) % 3 != 0)
            .map(|(_, s)| *s)
            .collect();
        let r = t
            .call(
                axum::http::Method::POST,
                &format!("/api/v1/environments/{env}/snapshots"),
                Some(&tok),
                Some(json!({"surface": SURFACES[surface % SURFACES.len()], "observed_at": observed_at, "items": items})),
            )
            .await;
        assert_eq!(r.status, 201, "{}", r.text);
        tokio::time::sleep(GAP).await;
    }
    let window = start.elapsed().as_secs_f64();
    let _ = stop_tx.send(true);
    let sse_bytes = sse.await.unwrap();
    let (poll_bytes, rounds) = poller.await.unwrap();
    let mut ros = Vec::new();
    for (delta, task, counter) in subs {
        task.abort();
        let _ = task.await;
        ros.push((delta, counter.await.unwrap()));
    }
    // Over a real hour the same events arrive; what grows with time is polling (one round
    // a second), the keep-alive comments of SSE (":\n\n" every 15 s), and the delta-0
    // subscription's republishing as P decays between visits.
    let sse_hour = sse_bytes as f64 + (3600.0 / 15.0) * 3.0;
    let poll_hour = poll_bytes as f64 / rounds.max(1) as f64 * 3600.0;
    println!("\n### Live updates: measured bandwidth (one hour of robot activity)\n");
    println!(
        "{} visits of the first hour, replayed one per {:.0} s of wall time ({window:.1} s window); {} polling rounds of {} searches.\n",
        visits.len(),
        GAP.as_secs_f64(),
        rounds,
        ITEMS.len()
    );
    println!("| follower | bytes in the window | per hour (KB) |\n|---|---:|---:|");
    println!(
        "| dashboard, polling every 1 s | {poll_bytes} | {:.1} |",
        poll_hour / 1024.0
    );
    println!(
        "| dashboard, SSE stream | {sse_bytes} | {:.1} |",
        sse_hour / 1024.0
    );
    for (delta, (bytes, msgs)) in &ros {
        println!("| rosbridge /spat/suggestions, delta {delta} ({msgs} messages) | {bytes} | — |");
    }
    let (d05, d0) = (ros[0].1.0 as f64, ros[1].1.0 as f64);
    println!(
        "\nSSE vs polling: {:.1} % less per hour. rosbridge delta 0.05 vs delta 0: {:.1} % less in the window.",
        100.0 * (1.0 - sse_hour / poll_hour),
        100.0 * (1.0 - d05 / d0.max(1.0))
    );
}
