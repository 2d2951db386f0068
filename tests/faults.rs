//! Operator faults against a real `spat serve` process: SIGTERM with requests in flight and
//! a training running (every acknowledged write is stored, no job is left leased, exit 0),
//! and `spat healthcheck` against a live and a dead port.

mod common;

use common::process::Server;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn sigterm(pid: u32) {
    let ok = std::process::Command::new("kill")
        .args(["-TERM", &pid.to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill -TERM failed");
}

async fn running_jobs(store: &spat::store::Store, tasks: &[i64]) -> Vec<i64> {
    let mut out = Vec::new();
    for &t in tasks {
        let page = spat::store::Page {
            offset: 0,
            limit: 500,
        };
        let (jobs, _) = store.list_jobs(t, page).await.unwrap();
        out.extend(jobs.iter().filter(|j| j.state == "running").map(|j| j.id));
    }
    out
}

#[tokio::test]
async fn sigterm_drains_requests_and_leaves_no_job_leased() {
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("spat.db").display());
    let store = spat::store::connect(&url).await.unwrap();
    // With the demo crowd, so a retrain has placements to train on.
    let demo = spat::demo_load::load(store.as_ref(), 7).await.unwrap();
    let tasks: Vec<i64> = demo.tasks.values().copied().collect();
    let server = Arc::new(
        Server::start(
            &url,
            &[
                "--workers",
                "1",
                "--debounce-ms",
                "0",
                "--shutdown-grace-ms",
                "60000",
                "--session-rate",
                "100000",
            ],
        )
        .await,
    );
    // A training in hand: queue one retrain per task and wait until one is claimed.
    for &t in &tasks {
        let (s, b) = server
            .call(
                "POST",
                &format!("/api/v1/tasks/{t}/train"),
                Some(common::ADMIN),
                None,
            )
            .await;
        assert_eq!(s, 202, "{b}");
    }
    let start = Instant::now();
    let mut training = Vec::new();
    while training.is_empty() && start.elapsed() < Duration::from_secs(20) {
        training = running_jobs(&store, &tasks).await;
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    assert!(!training.is_empty(), "no retrain started");

    // Writers keep starting crowd sessions until the server stops accepting.
    let stop = Arc::new(AtomicBool::new(false));
    let mut writers = Vec::new();
    for w in 0..8 {
        let server = server.clone();
        let stop = stop.clone();
        let task = tasks[w % tasks.len()];
        writers.push(tokio::spawn(async move {
            let mut acknowledged = Vec::new();
            let mut refused = 0;
            while !stop.load(Ordering::Relaxed) {
                match server
                    .try_call(
                        "POST",
                        &format!("/api/v1/tasks/{task}/sessions"),
                        None,
                        None,
                    )
                    .await
                {
                    Ok((201, b)) => acknowledged.push(b["session"]["id"].as_i64().unwrap()),
                    // Connection closed before a reply (refused after the listener stopped).
                    Ok((0, _)) => {
                        refused += 1;
                        if refused > 3 {
                            break;
                        }
                    }
                    Ok((status, b)) => panic!("a request in flight got {status}: {b}"),
                    // Connection refused or reset before a reply: not acknowledged.
                    Err(_) => {
                        refused += 1;
                        if refused > 3 {
                            break;
                        }
                        tokio::time::sleep(Duration::from_millis(5)).await;
                    }
                }
            }
            acknowledged
        }));
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let signalled = Instant::now();
    sigterm(server.child.id());
    let mut acknowledged = Vec::new();
    for w in writers {
        acknowledged.extend(w.await.unwrap());
    }
    stop.store(true, Ordering::Relaxed);
    let mut server = Arc::try_unwrap(server)
        .ok()
        .expect("writers hold no server");
    // The process exits by itself, with 0.
    let status = loop {
        if let Some(status) = server.child.try_wait().unwrap() {
            break status;
        }
        assert!(
            signalled.elapsed() < Duration::from_secs(60),
            "spat serve did not exit after SIGTERM"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    let took = signalled.elapsed();
    assert!(status.success(), "exit status {status:?}");
    assert!(!acknowledged.is_empty(), "no write was acknowledged");
    for id in &acknowledged {
        store
            .get_session(*id)
            .await
            .unwrap_or_else(|e| panic!("acknowledged session {id} is missing after shutdown: {e}"));
    }
    let leased = running_jobs(&store, &tasks).await;
    assert!(leased.is_empty(), "jobs left leased: {leased:?}");
    eprintln!(
        "SIGTERM: {} acknowledged writes all stored; exit 0 after {} ms; {} job(s) were training",
        acknowledged.len(),
        took.as_millis(),
        training.len()
    );
}

#[tokio::test]
async fn healthcheck_answers_for_a_live_and_a_dead_port() {
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("spat.db").display());
    let server = Server::start(&url, &["--workers", "0"]).await;
    let check = |port: u16| {
        std::process::Command::new(env!("CARGO_BIN_EXE_spat"))
            .args(["healthcheck", "--timeout-ms", "1000"])
            .env("SPAT_BIND", format!("0.0.0.0:{port}"))
            .status()
            .unwrap()
    };
    assert_eq!(check(server.port).code(), Some(0));
    let port = server.port;
    server.kill9();
    assert_eq!(check(port).code(), Some(1));
}

/// A read-only SQLite file: `/readyz` says not ready, writes answer 503 with
/// `Retry-After`, and no driver or SQL text reaches the client.
#[tokio::test]
async fn read_only_sqlite_is_not_ready_and_says_so_plainly() {
    use tower::ServiceExt;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("spat.db");
    let store = spat::store::connect(&format!("sqlite://{}", path.display()))
        .await
        .unwrap();
    let demo = spat::demo_load::load_with(store.as_ref(), 7, false)
        .await
        .unwrap();
    drop(store);
    let url = format!("sqlite://{}?mode=ro", path.display());
    let store = spat::store::connect(&url).await.unwrap();
    let state = spat::api::AppState::new(
        store,
        spat::api::support::hash_token(common::ADMIN),
        common::config(),
    );
    let app = spat::api::app(state);
    let call = |method: &str, uri: String| {
        axum::http::Request::builder()
            .method(method)
            .uri(uri)
            .body(axum::body::Body::empty())
            .unwrap()
    };
    let task = demo.tasks.values().next().copied().unwrap();
    for (method, uri) in [
        ("GET", "/readyz".to_string()),
        ("POST", format!("/api/v1/tasks/{task}/sessions")),
    ] {
        let started = std::time::Instant::now();
        let res = app
            .clone()
            .oneshot(call(method, uri.clone()))
            .await
            .unwrap();
        assert_eq!(res.status(), 503, "{method} {uri}");
        assert_eq!(res.headers()["retry-after"], "1");
        let body = axum::body::to_bytes(res.into_body(), usize::MAX)
            .await
            .unwrap();
        let text = String::from_utf8_lossy(&body).to_lowercase();
        for leak in [
            "readonly",
            "code:",
            "sqlite",
            "sqlx",
            "insert",
            "select",
            "attempt to",
        ] {
            assert!(
                !text.contains(leak),
                "{method} {uri} leaks {leak:?}: {text}"
            );
        }
        eprintln!(
            "{method} {uri}: 503 in {} ms: {text}",
            started.elapsed().as_millis()
        );
    }
}

/// `docker compose config`, as far as it can be checked without a Docker engine: the file
/// parses as YAML (anchors resolved, by PyYAML), every service has an image or a build,
/// every `depends_on` names a service (and `service_healthy` one that has a healthcheck),
/// the SPAT replicas check themselves with `spat healthcheck`, named volumes are declared,
/// and `${…}` interpolations are well-formed.
#[test]
fn docker_compose_file_is_a_valid_deployment() {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/docker-compose.yml")).unwrap();
    let out = std::process::Command::new("python3")
        .args([
            "-c",
            "import json, sys, yaml; print(json.dumps(yaml.safe_load(open(sys.argv[1]))))",
            &format!("{root}/docker-compose.yml"),
        ])
        .output()
        .expect("python3 with PyYAML parses the compose file");
    assert!(
        out.status.success(),
        "docker-compose.yml does not parse: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let services = doc["services"].as_object().expect("services");
    let volumes = doc["volumes"].as_object().cloned().unwrap_or_default();
    for (name, s) in services {
        assert!(
            s.get("image").is_some() || s.get("build").is_some(),
            "{name}: no image or build"
        );
        if let Some(deps) = s.get("depends_on").and_then(|d| d.as_object()) {
            for (dep, cond) in deps {
                let target = services
                    .get(dep)
                    .unwrap_or_else(|| panic!("{name} depends on unknown {dep}"));
                let c = cond["condition"].as_str().unwrap_or("service_started");
                assert!(
                    [
                        "service_started",
                        "service_healthy",
                        "service_completed_successfully"
                    ]
                    .contains(&c),
                    "{name}: condition {c}"
                );
                if c == "service_healthy" {
                    assert!(
                        target.get("healthcheck").is_some(),
                        "{dep} has no healthcheck"
                    );
                }
            }
        }
        for v in s["volumes"].as_array().into_iter().flatten() {
            let source = v.as_str().unwrap().split(':').next().unwrap();
            if !source.starts_with('.') && !source.starts_with('/') {
                assert!(
                    volumes.contains_key(source),
                    "{name}: volume {source} not declared"
                );
            }
        }
    }
    for replica in ["spat-a", "spat-b"] {
        let s = &services[replica];
        assert_eq!(
            s["healthcheck"]["test"],
            serde_json::json!(["CMD", "spat", "healthcheck"])
        );
        assert!(
            s["environment"]["DATABASE_URL"]
                .as_str()
                .unwrap()
                .starts_with("postgres://")
        );
    }
    for (i, _) in text.match_indices("${") {
        let rest = &text[i + 2..];
        let end = rest.find('}').expect("unclosed ${");
        let var = rest[..end].split([':', '-', '?']).next().unwrap();
        assert!(
            !var.is_empty() && var.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'),
            "bad interpolation ${{{}}}",
            &rest[..end]
        );
    }
    // The proxy's upstream names the replicas.
    let nginx = std::fs::read_to_string(format!("{root}/deploy/nginx.conf")).unwrap();
    assert!(nginx.contains("spat-a") && nginx.contains("spat-b"));
}

/// `kill -9` while 8 writers post: 4 crowd placements (through the pool), 4 observation
/// snapshots (the ingest transaction; on a SQLite file, its own writer connection). Every
/// acknowledged (2xx) write is stored after a restart. `extra`: more server arguments.
async fn kill9_under_writers(url: &str, extra: &[&str]) {
    let store = spat::store::connect(url).await.unwrap();
    let demo = spat::demo_load::load_with(store.as_ref(), 7, false)
        .await
        .unwrap();
    drop(store);
    let task = demo.tasks["table"];
    let mut args = vec![
        "--workers",
        "0",
        "--session-rate",
        "100000",
        "--placement-rate",
        "100000",
        "--token-rate",
        "100000",
    ];
    args.extend_from_slice(extra);
    let server = Arc::new(Server::start(url, &args).await);
    let (s, env) = server
        .call(
            "POST",
            "/api/v1/environments",
            Some(common::ADMIN),
            Some(
                &serde_json::json!({"name": "kill -9", "surfaces": ["shelf", "table"],
                "items": ["cup", "book"]}),
            ),
        )
        .await;
    assert_eq!(s, 201, "{env}");
    let env_id = env["environment"]["id"].as_i64().unwrap();
    let robot = env["robot_token"].as_str().unwrap().to_string();
    let stop = Arc::new(AtomicBool::new(false));
    let mut writers = Vec::new();
    for _ in 0..4 {
        let server = server.clone();
        let stop = stop.clone();
        writers.push(tokio::spawn(async move {
            // Each write: a crowd session, then its one placement; both acknowledged or not.
            let mut acked = Vec::new();
            while !stop.load(Ordering::Relaxed) {
                let started = match server
                    .try_call(
                        "POST",
                        &format!("/api/v1/tasks/{task}/sessions"),
                        None,
                        None,
                    )
                    .await
                {
                    Ok((201, b)) => b,
                    // No reply: the process died mid-request; not acknowledged.
                    Ok((0, _)) => break,
                    Ok((status, b)) => panic!("session start got {status}: {b}"),
                    Err(_) => break,
                };
                let sid = started["session"]["id"].as_i64().unwrap();
                let token = started["token"].as_str().unwrap().to_string();
                acked.push((sid, token.clone(), None));
                let body = serde_json::json!({"item": "Plate", "surface": "Dining Table",
                    "pose": {"x": 0.1, "y": 0.2, "theta": 0.3}, "seq": 0});
                match server
                    .try_call(
                        "POST",
                        &format!("/api/v1/sessions/{sid}/placements"),
                        Some(&token),
                        Some(&body),
                    )
                    .await
                {
                    Ok((201 | 200, b)) => acked.last_mut().unwrap().2 = b["id"].as_i64(),
                    Ok((0, _)) => break,
                    Ok((status, b)) => panic!("placement got {status}: {b}"),
                    Err(_) => break,
                }
            }
            acked
        }));
    }
    let mut robots = Vec::new();
    for w in 0..4i64 {
        let server = server.clone();
        let stop = stop.clone();
        let robot = robot.clone();
        robots.push(tokio::spawn(async move {
            let mut acked = Vec::new();
            let mut k = 0i64;
            while !stop.load(Ordering::Relaxed) {
                let items = if k % 2 == 0 { vec!["cup"] } else { vec![] };
                let body = serde_json::json!({"surface": if w % 2 == 0 { "shelf" } else { "table" },
                    "observed_at": 1_700_000_000_000i64 + w * 1_000_000_000 + k * 60_000,
                    "items": items});
                match server
                    .try_call(
                        "POST",
                        &format!("/api/v1/environments/{env_id}/snapshots"),
                        Some(&robot),
                        Some(&body),
                    )
                    .await
                {
                    Ok((201, b)) => acked.push(b["id"].as_i64().unwrap()),
                    Ok((0, _)) => break,
                    Ok((status, b)) => panic!("snapshot got {status}: {b}"),
                    Err(_) => break,
                }
                k += 1;
            }
            acked
        }));
    }
    tokio::time::sleep(Duration::from_millis(700)).await;
    let pid = server.child.id();
    assert!(
        std::process::Command::new("kill")
            .args(["-KILL", &pid.to_string()])
            .status()
            .unwrap()
            .success()
    );
    let mut results = Vec::new();
    for w in writers {
        results.push(w.await.unwrap());
    }
    let mut snapshots = Vec::new();
    for r in robots {
        snapshots.extend(r.await.unwrap());
    }
    stop.store(true, Ordering::Relaxed);
    drop(
        Arc::try_unwrap(server)
            .ok()
            .expect("writers hold no server"),
    );
    let again = Server::start(url, &["--workers", "0"]).await;
    let mut total = 0;
    for (sid, token, placement) in results.into_iter().flatten() {
        let (s, view) = again
            .call(
                "GET",
                &format!("/api/v1/sessions/{sid}"),
                Some(&token),
                None,
            )
            .await;
        assert_eq!(
            s, 200,
            "acknowledged session {sid} lost after kill -9: {view}"
        );
        total += 1;
        if let Some(id) = placement {
            let stored: Vec<i64> = view["placements"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p["id"].as_i64().unwrap())
                .collect();
            assert!(
                stored.contains(&id),
                "acknowledged placement {id} lost after kill -9"
            );
            total += 1;
        }
    }
    let mut stored = std::collections::HashSet::new();
    loop {
        let (s, page) = again
            .call(
                "GET",
                &format!(
                    "/api/v1/environments/{env_id}/snapshots?limit=500&offset={}",
                    stored.len()
                ),
                Some(common::ADMIN),
                None,
            )
            .await;
        assert_eq!(s, 200, "{page}");
        let items = page["items"].as_array().unwrap();
        stored.extend(items.iter().map(|r| r["id"].as_i64().unwrap()));
        if items.is_empty() || stored.len() as i64 >= page["total"].as_i64().unwrap() {
            break;
        }
    }
    assert!(
        !snapshots.is_empty(),
        "no snapshot was acknowledged before the kill"
    );
    for id in &snapshots {
        assert!(
            stored.contains(id),
            "acknowledged snapshot {id} lost after kill -9"
        );
    }
    // The models were written in the snapshots' transactions: the pair the acknowledged
    // sightings of the cup created is there.
    let (s, models) = again
        .call(
            "GET",
            &format!("/api/v1/environments/{env_id}/models"),
            Some(common::ADMIN),
            None,
        )
        .await;
    assert_eq!(s, 200, "{models}");
    assert!(models.to_string().contains("cup"), "{models}");
    total += snapshots.len();
    assert!(total > 0, "nothing was acknowledged before the kill");
    eprintln!(
        "kill -9 under 8 writers ({url} {extra:?}): {total} acknowledged writes (sessions, placements, {} snapshots) all stored",
        snapshots.len()
    );
}

#[tokio::test]
async fn kill9_under_8_writers_sqlite() {
    let dir = tempfile::tempdir().unwrap();
    kill9_under_writers(
        &format!("sqlite://{}", dir.path().join("spat.db").display()),
        &[],
    )
    .await;
}

/// `synchronous = NORMAL` keeps every acknowledged write across `kill -9` too (the WAL is
/// in the operating system's hands; only a power loss could roll its newest commits back).
#[tokio::test]
async fn kill9_under_8_writers_sqlite_synchronous_normal() {
    let dir = tempfile::tempdir().unwrap();
    kill9_under_writers(
        &format!("sqlite://{}", dir.path().join("spat.db").display()),
        &["--sqlite-synchronous", "normal"],
    )
    .await;
}

#[tokio::test]
async fn kill9_under_8_writers_postgres() {
    if let Some(db) = common::fresh_pg().await {
        kill9_under_writers(&db.url, &[]).await;
    }
}

/// A throwaway PostgreSQL cluster of this test's own (`initdb` + `pg_ctl` in a temp dir, on
/// a free port), so an outage never touches the shared server. Stopped when dropped.
struct Cluster {
    dir: tempfile::TempDir,
    port: u16,
}

const PG_BIN: &str = "/usr/lib/postgresql/15/bin";

/// Runs a PostgreSQL tool, as the `postgres` user when we are root (PostgreSQL refuses root).
fn pg_tool(tool: &str, args: &[&str]) -> std::process::Output {
    let bin = format!("{PG_BIN}/{tool}");
    let root = std::process::Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
        .unwrap_or(false);
    let mut cmd = if root {
        let mut c = std::process::Command::new("runuser");
        c.args(["-u", "postgres", "--", &bin]);
        c
    } else {
        std::process::Command::new(&bin)
    };
    cmd.args(args).output().expect("run a PostgreSQL tool")
}

impl Cluster {
    fn start() -> Option<Cluster> {
        if !std::path::Path::new(PG_BIN).join("initdb").exists() {
            assert!(std::env::var_os("CI").is_none(), "CI needs {PG_BIN}/initdb");
            eprintln!("!!! SKIPPING the outage test: no {PG_BIN}/initdb !!!");
            return None;
        }
        let dir = tempfile::tempdir().unwrap();
        let _ = std::process::Command::new("chown")
            .args(["-R", "postgres", dir.path().to_str().unwrap()])
            .status();
        let data = dir.path().join("data");
        let out = pg_tool(
            "initdb",
            &[
                "-D",
                data.to_str().unwrap(),
                "-A",
                "trust",
                "-U",
                "postgres",
            ],
        );
        assert!(
            out.status.success(),
            "initdb: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let c = Cluster { dir, port };
        c.up();
        Some(c)
    }

    fn up(&self) {
        let data = self.dir.path().join("data");
        let opts = format!(
            "-p {} -k {} -c listen_addresses=127.0.0.1 -c fsync=on",
            self.port,
            self.dir.path().display()
        );
        let log = self.dir.path().join("log");
        let out = pg_tool(
            "pg_ctl",
            &[
                "-D",
                data.to_str().unwrap(),
                "-o",
                &opts,
                "-l",
                log.to_str().unwrap(),
                "-w",
                "start",
            ],
        );
        assert!(
            out.status.success(),
            "pg_ctl start: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }

    fn down(&self) {
        let data = self.dir.path().join("data");
        let _ = pg_tool(
            "pg_ctl",
            &[
                "-D",
                data.to_str().unwrap(),
                "-m",
                "immediate",
                "-w",
                "stop",
            ],
        );
    }

    fn url(&self, db: &str) -> String {
        format!("postgres://postgres@127.0.0.1:{}/{db}", self.port)
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        self.down();
    }
}

/// PostgreSQL goes away under a running service: requests answer 503 quickly and
/// `/readyz` says not ready; when it returns the service is ready again by itself and
/// nothing acknowledged before the outage is lost.
#[tokio::test]
async fn postgres_outage_answers_503_fast_and_recovers() {
    let Some(cluster) = Cluster::start() else {
        return;
    };
    {
        use sqlx::Connection;
        let mut c = sqlx::PgConnection::connect(&cluster.url("postgres"))
            .await
            .unwrap();
        sqlx::query("CREATE DATABASE spat")
            .execute(&mut c)
            .await
            .unwrap();
    }
    let url = cluster.url("spat");
    let store = spat::store::connect(&url).await.unwrap();
    let demo = spat::demo_load::load_with(store.as_ref(), 7, false)
        .await
        .unwrap();
    drop(store);
    let task = demo.tasks["table"];
    let server = Server::start(
        &url,
        &[
            "--workers",
            "1",
            "--db-acquire-timeout-ms",
            "500",
            "--db-statement-timeout-ms",
            "1000",
            "--session-rate",
            "1000",
        ],
    )
    .await;
    let start_session = format!("/api/v1/tasks/{task}/sessions");
    let (s, before) = server.call("POST", &start_session, None, None).await;
    assert_eq!(s, 201, "{before}");

    cluster.down();
    for (method, path) in [
        ("GET", "/readyz"),
        ("POST", start_session.as_str()),
        ("GET", "/readyz"),
    ] {
        let t = Instant::now();
        let (s, body) = server.call(method, path, None, None).await;
        let took = t.elapsed();
        assert_eq!(s, 503, "{method} {path} during the outage: {body}");
        assert!(
            took < Duration::from_secs(3),
            "{method} {path} took {took:?}"
        );
        let text = body.to_string().to_lowercase();
        assert!(
            !text.contains("connection refused") && !text.contains("sqlx"),
            "{text}"
        );
        eprintln!("outage: {method} {path} -> 503 in {} ms", took.as_millis());
    }

    cluster.up();
    let t = Instant::now();
    loop {
        if let Ok((200, _)) = server.try_call("GET", "/readyz", None, None).await {
            break;
        }
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "not ready again after the database returned"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    eprintln!(
        "ready again {} ms after the database returned",
        t.elapsed().as_millis()
    );
    let (s, after) = server.call("POST", &start_session, None, None).await;
    assert_eq!(s, 201, "{after}");
    let token = before["token"].as_str().unwrap();
    let sid = before["session"]["id"].as_i64().unwrap();
    let (s, view) = server
        .call("GET", &format!("/api/v1/sessions/{sid}"), Some(token), None)
        .await;
    assert_eq!(s, 200, "the session acknowledged before the outage: {view}");
    drop(server);
}
