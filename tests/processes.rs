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
