//! The service as real processes on real sockets: an acknowledged write survives
//! `kill -9`, and two nodes share one PostgreSQL (the docker-compose topology).

mod common;

use common::ADMIN;
use common::process::Server;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

async fn durable_after_kill9(url: &str) {
    let store = spat::store::connect(url).await.unwrap();
    let demo = spat::demo_load::load_with(store.as_ref(), 7, false)
        .await
        .unwrap();
    drop(store);
    let task = demo.tasks["table"];
    let server = Server::start(url, &["--workers", "0"]).await;
    let (status, started) = server
        .call(
            "POST",
            &format!("/api/v1/tasks/{task}/sessions"),
            None,
            None,
        )
        .await;
    assert_eq!(status, 201, "{started}");
    let sid = started["session"]["id"].as_i64().unwrap();
    let token = started["token"].as_str().unwrap().to_string();
    let body = json!({"item": "Plate", "surface": "Dining Table", "pose": {"x": 0.1, "y": 0.2, "theta": 0.3}, "seq": 0});
    let (status, stored) = server
        .call(
            "POST",
            &format!("/api/v1/sessions/{sid}/placements"),
            Some(&token),
            Some(&body),
        )
        .await;
    assert_eq!(status, 201, "{stored}");
    server.kill9();
    let again = Server::start(url, &["--workers", "0"]).await;
    let (status, view) = again
        .call(
            "GET",
            &format!("/api/v1/sessions/{sid}"),
            Some(&token),
            None,
        )
        .await;
    assert_eq!(status, 200, "{view}");
    assert_eq!(view["placements"].as_array().unwrap().len(), 1);
    assert_eq!(view["placements"][0]["id"], stored["id"]);
    assert_eq!(view["placements"][0]["pose"]["theta"], 0.3);
    // The retry after the crash is recognised, not duplicated.
    let (status, _) = again
        .call(
            "POST",
            &format!("/api/v1/sessions/{sid}/placements"),
            Some(&token),
            Some(&body),
        )
        .await;
    assert_eq!(status, 200);
}

#[tokio::test]
async fn sqlite_write_survives_kill9() {
    let dir = tempfile::tempdir().unwrap();
    durable_after_kill9(&format!(
        "sqlite://{}",
        dir.path().join("spat.db").display()
    ))
    .await;
}

#[tokio::test]
async fn postgres_write_survives_kill9() {
    if let Some(db) = common::fresh_pg().await {
        durable_after_kill9(&db.url).await;
    }
}

async fn wait_version(node: &Server, task: i64, version: i64) -> Value {
    let start = Instant::now();
    loop {
        let (status, body) = node
            .call("GET", &format!("/api/v1/tasks/{task}/template"), None, None)
            .await;
        if status == 200 && body["version"].as_i64() >= Some(version) {
            return body;
        }
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "version {version} never served: {body}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// Two `spat serve` processes against one PostgreSQL: placements posted to one node train a
/// template the other serves, and every training runs exactly once.
#[tokio::test]
async fn two_nodes_share_one_postgres() {
    let Some(db) = common::fresh_pg().await else {
        return;
    };
    let url = db.url.clone();
    let store = spat::store::connect(&url).await.unwrap();
    let demo = spat::demo_load::load_with(store.as_ref(), 7, false)
        .await
        .unwrap();
    let task = demo.tasks["napkin"];
    let ids: Vec<i64> = store
        .list_configurations(demo.world_id)
        .await
        .unwrap()
        .iter()
        .map(|c| c.id)
        .collect();
    let flags = [
        "--workers",
        "2",
        "--debounce-ms",
        "300",
        "--lease-ms",
        "5000",
    ];
    let a = Server::start(&url, &flags).await;
    let b = Server::start(&url, &flags).await;
    let (status, r) = a
        .call(
            "POST",
            &format!("/api/v1/tasks/{task}/import"),
            Some(ADMIN),
            Some(&common::napkin_sessions(&ids, 100, 1, "a")),
        )
        .await;
    assert_eq!(status, 201, "{r}");
    let v1 = wait_version(&b, task, 1).await;
    assert_eq!(v1["placements"], 500);
    let (status, r) = b
        .call(
            "POST",
            &format!("/api/v1/tasks/{task}/import"),
            Some(ADMIN),
            Some(&common::napkin_sessions(&ids, 80, 2, "b")),
        )
        .await;
    assert_eq!(status, 201, "{r}");
    let v2 = wait_version(&a, task, 2).await;
    assert_eq!(v2["placements"], 900);
    // Both nodes serve the newest version.
    let (_, from_b) = b
        .call("GET", &format!("/api/v1/tasks/{task}/template"), None, None)
        .await;
    assert_eq!(from_b["version"], v2["version"]);
    // Force trainings from both nodes at once: nothing new, so no new version.
    a.call(
        "POST",
        &format!("/api/v1/tasks/{task}/train"),
        Some(ADMIN),
        None,
    )
    .await;
    b.call(
        "POST",
        &format!("/api/v1/tasks/{task}/train"),
        Some(ADMIN),
        None,
    )
    .await;
    let start = Instant::now();
    loop {
        let (jobs, _) = store
            .list_jobs(
                task,
                spat::store::Page {
                    offset: 0,
                    limit: 100,
                },
            )
            .await
            .unwrap();
        if jobs.iter().all(|j| j.state == "succeeded") {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "{jobs:?}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // From the jobs tables: each job ran once; each version came from its own job.
    let pool = sqlx::PgPool::connect(&url).await.unwrap();
    let twice: Vec<(i64, i64)> =
        sqlx::query_as("SELECT job_id, COUNT(*) FROM job_runs GROUP BY job_id HAVING COUNT(*) > 1")
            .fetch_all(&pool)
            .await
            .unwrap();
    assert!(twice.is_empty(), "jobs that ran twice: {twice:?}");
    let (versions, distinct_jobs, distinct_watermarks): (i64, i64, i64) =
        sqlx::query_as("SELECT COUNT(*), COUNT(DISTINCT job_id), COUNT(DISTINCT watermark) FROM template_versions WHERE task_id = $1")
            .bind(task)
            .fetch_one(&pool)
            .await
            .unwrap();
    assert_eq!(versions, 2);
    assert_eq!(distinct_jobs, 2);
    assert_eq!(distinct_watermarks, 2);
    let owners: Vec<String> = sqlx::query_scalar("SELECT DISTINCT owner FROM job_runs")
        .fetch_all(&pool)
        .await
        .unwrap();
    assert!(!owners.is_empty());
}

/// A fresh environment with three surfaces made through `node`: its id and robot token.
async fn new_environment(node: &Server, name: &str) -> (i64, String) {
    let (status, r) = node
        .call(
            "POST",
            "/api/v1/environments",
            Some(ADMIN),
            Some(&json!({"name": name, "surfaces": ["table", "shelf", "counter"], "items": ["keys", "mug"]})),
        )
        .await;
    assert_eq!(status, 201, "{r}");
    (
        r["environment"]["id"].as_i64().unwrap(),
        r["robot_token"].as_str().unwrap().to_string(),
    )
}

/// Every sample of a text exposition as the Prometheus Python client's parser reads it
/// (`tests/python/parse_metrics.py`), or `None` when that client is not installed (a loud
/// skip; a failure under `CI`).
fn parse_exposition(text: &str) -> Option<Vec<Value>> {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let python = std::env::var("SPAT_PYTHON").unwrap_or_else(|_| "python3".into());
    let importable = Command::new(&python)
        .args(["-c", "import prometheus_client"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !importable {
        let msg = format!(
            "{python} cannot import prometheus_client; install tests/python/requirements.txt into a venv and set SPAT_PYTHON"
        );
        assert!(std::env::var_os("CI").is_none(), "{msg}");
        eprintln!("\n==================== SKIPPED ====================\n{msg}\n");
        return None;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/parse_metrics.py");
    let mut child = Command::new(&python)
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "the exposition does not parse: {}\n{text}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect(),
    )
}

/// `GET /metrics` of a real server, parsed by an independent Prometheus text parser, has
/// the request, job, training, template-version, pool, ingest and build families after a
/// training and an ingest.
#[tokio::test]
async fn metrics_after_training_and_ingest() {
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("m.db").display());
    let store = spat::store::connect(&url).await.unwrap();
    let demo = spat::demo_load::load_with(store.as_ref(), 7, false)
        .await
        .unwrap();
    let task = demo.tasks["napkin"];
    let ids: Vec<i64> = store
        .list_configurations(demo.world_id)
        .await
        .unwrap()
        .iter()
        .map(|c| c.id)
        .collect();
    drop(store);
    let node = Server::start(&url, &["--workers", "1", "--debounce-ms", "100"]).await;
    let (status, r) = node
        .call(
            "POST",
            &format!("/api/v1/tasks/{task}/import"),
            Some(ADMIN),
            Some(&common::napkin_sessions(&ids, 30, 3, "m")),
        )
        .await;
    assert_eq!(status, 201, "{r}");
    wait_version(&node, task, 1).await;
    let (env, robot) = new_environment(&node, "metrics").await;
    for surface in ["table", "shelf", "counter"] {
        let (status, r) = node
            .call(
                "POST",
                &format!("/api/v1/environments/{env}/snapshots"),
                Some(&robot),
                Some(&json!({"surface": surface, "items": ["keys"]})),
            )
            .await;
        assert_eq!(status, 201, "{r}");
    }
    let (status, body) = node.call("GET", "/metrics", None, None).await;
    assert_eq!(status, 200);
    let text = body.as_str().expect("text exposition").to_string();
    let Some(samples) = parse_exposition(&text) else {
        return;
    };
    // The value of the sample `name` whose label `label` is `value`.
    let one = |name: &str, label: &str, value: &str| -> f64 {
        samples
            .iter()
            .find(|s| s["name"] == name && s["labels"][label] == value)
            .and_then(|s| s["value"].as_f64())
            .unwrap_or_else(|| panic!("no {name}{{{label}={value:?}}} in\n{text}"))
    };
    let kind = |family: &str| -> String {
        samples
            .iter()
            .find(|s| s["family"] == family)
            .and_then(|s| s["type"].as_str())
            .unwrap_or_else(|| panic!("no family {family} in\n{text}"))
            .to_string()
    };
    // Requests by route, and the latency histogram of the same route.
    let route = "/api/v1/environments/{id}/snapshots";
    let posts: f64 = samples
        .iter()
        .filter(|s| {
            s["name"] == "spat_http_requests_total"
                && s["labels"]["route"] == route
                && s["labels"]["status"] == "201"
        })
        .filter_map(|s| s["value"].as_f64())
        .sum();
    assert_eq!(posts, 3.0, "{text}");
    assert_eq!(kind("spat_http_requests"), "counter");
    assert_eq!(kind("spat_http_request_duration_seconds"), "histogram");
    assert_eq!(
        one("spat_http_request_duration_seconds_count", "route", route),
        3.0
    );
    // The queue: the training job succeeded, nothing is left pending or running.
    assert!(one("spat_jobs", "state", "succeeded") >= 1.0, "{text}");
    assert_eq!(one("spat_jobs", "state", "running"), 0.0, "{text}");
    // This node ran it, and trained the task once.
    assert!(
        one("spat_jobs_finished_total", "outcome", "succeeded") >= 1.0,
        "{text}"
    );
    assert!(
        one("spat_job_duration_seconds_count", "outcome", "succeeded") >= 1.0,
        "{text}"
    );
    assert_eq!(kind("spat_training_duration_seconds"), "histogram");
    assert_eq!(
        one(
            "spat_training_duration_seconds_count",
            "task_id",
            &task.to_string()
        ),
        1.0,
        "{text}"
    );
    assert_eq!(
        one("spat_template_version", "task_id", &task.to_string()),
        1.0,
        "{text}"
    );
    assert_eq!(one("spat_rows_stored", "table", "snapshots"), 3.0, "{text}");
    let in_use = one("spat_db_pool_connections", "state", "in_use");
    let idle = one("spat_db_pool_connections", "state", "idle");
    assert!(in_use + idle >= 1.0, "{text}");
    assert_eq!(kind("spat_jobs"), "gauge");
    assert_eq!(
        one("spat_build_info", "version", env!("CARGO_PKG_VERSION")),
        1.0,
        "{text}"
    );
    // The ingest counter is exposed per process, one child per way in; the three
    // snapshots above came one by one.
    assert_eq!(kind("spat_snapshots_ingested"), "counter");
    assert_eq!(
        one("spat_snapshots_ingested_total", "via", "single"),
        3.0,
        "{text}"
    );
    for via in ["sweep", "bulk"] {
        assert_eq!(
            one("spat_snapshots_ingested_total", "via", via),
            0.0,
            "{text}"
        );
    }
}

/// Reads an SSE stream on `port` and reports, on `seen`, the instant each `event: snapshot`
/// arrived.
async fn follow_snapshots(
    port: u16,
    path: String,
    seen: tokio::sync::mpsc::UnboundedSender<Instant>,
) {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let mut s = tokio::net::TcpStream::connect(("127.0.0.1", port))
        .await
        .unwrap();
    s.write_all(
        format!(
            "GET {path} HTTP/1.1\r\nHost: x\r\nAccept: text/event-stream\r\n\
             Authorization: Bearer {ADMIN}\r\n\r\n"
        )
        .as_bytes(),
    )
    .await
    .unwrap();
    let mut pending = String::new();
    let mut buf = [0u8; 8192];
    loop {
        let n = match s.read(&mut buf).await {
            Ok(n) if n > 0 => n,
            _ => return,
        };
        let now = Instant::now();
        pending.push_str(&String::from_utf8_lossy(&buf[..n]));
        while let Some(i) = pending.find("event: snapshot") {
            pending.drain(..i + "event: snapshot".len());
            if seen.send(now).is_err() {
                return;
            }
        }
    }
}

/// Two `spat serve` processes on one PostgreSQL: a snapshot stored through node 1 is
/// announced by the database (`NOTIFY` from the migration's trigger) and pushed at once by
/// node 2's SSE stream, which did not make it. Prints the latencies.
#[tokio::test]
async fn a_change_on_one_node_reaches_a_subscriber_on_the_other() {
    let Some(db) = common::fresh_pg().await else {
        return;
    };
    let url = db.url.clone();
    let one = Server::start(&url, &["--workers", "0"]).await;
    let two = Server::start(&url, &["--workers", "0"]).await;
    let (env, robot) = new_environment(&one, "feed").await;
    // The database announces the change itself, whichever node wrote it.
    let mut listener = sqlx::postgres::PgListener::connect(&url).await.unwrap();
    listener.listen(spat::store::CHANGES_CHANNEL).await.unwrap();
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
    let reader = tokio::spawn(follow_snapshots(
        two.port,
        format!("/api/v1/environments/{env}/events"),
        tx,
    ));
    // Let the stream open (it starts from "now") and node 2's listener connect.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let mut latencies = Vec::new();
    for i in 0..20 {
        let surface = ["table", "shelf", "counter"][i % 3];
        let (status, r) = one
            .call(
                "POST",
                &format!("/api/v1/environments/{env}/snapshots"),
                Some(&robot),
                Some(&json!({"surface": surface, "items": ["mug"]})),
            )
            .await;
        let acked = Instant::now();
        assert_eq!(status, 201, "{r}");
        if i == 0 {
            let n = tokio::time::timeout(Duration::from_secs(10), listener.recv())
                .await
                .expect("the database announced the snapshot")
                .unwrap();
            assert_eq!(n.payload(), format!("snapshots:{env}"));
        }
        let at = tokio::time::timeout(Duration::from_secs(30), rx.recv())
            .await
            .expect("node 2 pushed the snapshot")
            .expect("the stream stays open");
        latencies.push(at.saturating_duration_since(acked).as_secs_f64() * 1000.0);
    }
    reader.abort();
    latencies.sort_by(f64::total_cmp);
    println!(
        "node 1 write acknowledged → node 2 SSE event, 20 snapshots: median {:.1} ms, \
         max {:.1} ms (SQLite's poll would be up to {} ms)",
        latencies[latencies.len() / 2],
        latencies[latencies.len() - 1],
        spat::api::events::POLL.as_millis()
    );
}

/// SIGTERM with a dashboard's SSE stream open: the stream ends and the process exits 0
/// well within the grace period (an open stream does not hold the drain until it expires).
#[tokio::test]
async fn sigterm_ends_open_event_streams() {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("s.db").display());
    let mut node = Server::start(&url, &["--workers", "0", "--shutdown-grace-ms", "60000"]).await;
    let (env, _) = new_environment(&node, "term").await;
    let mut s = tokio::net::TcpStream::connect(("127.0.0.1", node.port))
        .await
        .unwrap();
    s.write_all(
        format!(
            "GET /api/v1/environments/{env}/events HTTP/1.1\r\nHost: x\r\n\
             Accept: text/event-stream\r\nAuthorization: Bearer {ADMIN}\r\n\r\n"
        )
        .as_bytes(),
    )
    .await
    .unwrap();
    let mut buf = [0u8; 4096];
    let n = s.read(&mut buf).await.unwrap();
    assert!(String::from_utf8_lossy(&buf[..n]).contains("200 OK"));
    let t = Instant::now();
    let ok = std::process::Command::new("kill")
        .args(["-TERM", &node.child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    // The stream ends (EOF) instead of staying open.
    let ended = tokio::time::timeout(Duration::from_secs(15), async {
        loop {
            match s.read(&mut buf).await {
                Ok(0) | Err(_) => return,
                Ok(_) => {}
            }
        }
    })
    .await;
    assert!(ended.is_ok(), "the event stream stayed open after SIGTERM");
    let status = loop {
        if let Some(st) = node.child.try_wait().unwrap() {
            break st;
        }
        assert!(
            t.elapsed() < Duration::from_secs(15),
            "spat serve still running 15 s after SIGTERM (grace 60 s): the stream held the drain"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert!(status.success(), "{status:?}");
    println!(
        "SIGTERM with an open SSE stream: exit 0 after {} ms",
        t.elapsed().as_millis()
    );
}
