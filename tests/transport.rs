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
        assert!(start.elapsed() < Duration::from_secs(90), "no template: {}", r.text);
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
    let line = stdout.lines().rev().find(|l| l.starts_with('{')).unwrap_or_else(|| {
        panic!("no JSON from the client:\n{stdout}\n{stderr}")
    });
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
        assert!(std::env::var_os("CI").is_none(), "roslibpy is not installed for {python}");
        eprintln!("SKIPPED roslibpy: not importable by {python} (set SPAT_PYTHON)");
        return;
    }
    let w = world().await;
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/rosbridge/roslibpy_client.py");
    let out = run_client(python, vec![script.into()], client_env(&w)).await;
    eprintln!("{out}");
    assert_eq!(out["template_version"], 1, "{out}");
    for k in ["items", "version", "etag"] {
        assert!(out["template_keys"].as_array().unwrap().iter().any(|x| x == k), "{out}");
    }
    assert!(out["plan_keys"].as_array().unwrap().iter().any(|x| x == "plan"), "{out}");
    assert!(out["placement_keys"].as_array().unwrap().len() > 2, "{out}");
    assert!(out["missing_task"].as_str().unwrap().contains("not-found"), "{out}");
    assert!(out["unknown_service"].as_str().unwrap().contains("not-found"), "{out}");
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
