//! The README's curl examples run as written against `spat serve --demo`: every `sh`
//! block that talks to `$BASE` is extracted and run in order by bash, with `curl` wrapped
//! so each call's status and body are kept. The test then checks every call's status and
//! the fields the README's comments promise (the served napkin plan is the one the comment
//! spells out).
//!
//! Needs bash, curl and jq (the README's own tools); without them the test is skipped
//! loudly, except under `CI`, where it fails.

mod common;

use common::ADMIN;
use common::process::Server;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The README's admin token, replaced by the test server's.
const README_ADMIN: &str = "change-me-to-a-long-secret";
const README_BASE: &str = "http://127.0.0.1:8080";

fn have_tools() -> bool {
    let missing: Vec<_> = ["bash", "curl", "jq"]
        .into_iter()
        .filter(|t| {
            !Command::new(t)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .collect();
    if missing.is_empty() {
        return true;
    }
    let msg = format!("the README test needs {missing:?} on PATH");
    if std::env::var_os("CI").is_some() {
        panic!("{msg} (CI is set, so this is a failure)");
    }
    eprintln!(
        "\n==================== SKIPPED ====================\n{msg}\n=================================================\n"
    );
    false
}

/// The `sh` blocks of the README that call the service (they use `$BASE`), in order.
fn curl_blocks(readme: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in readme.lines() {
        match &mut current {
            None if line.trim_start().starts_with("```sh") => current = Some(String::new()),
            Some(b) if line.trim_start().starts_with("```") => {
                if b.contains("$BASE") {
                    blocks.push(std::mem::take(b));
                }
                current = None;
            }
            Some(b) => {
                b.push_str(line);
                b.push('\n');
            }
            None => {}
        }
    }
    blocks
}

/// One curl call of the run: status, method, URL and body.
#[derive(Debug)]
struct Call {
    status: u16,
    method: String,
    url: String,
    body: String,
}

impl Call {
    fn json(&self) -> Value {
        serde_json::from_str(&self.body).unwrap_or_else(|e| {
            panic!(
                "{} {}: not JSON ({e}): {}",
                self.method, self.url, self.body
            )
        })
    }
}

/// Runs `script` with curl wrapped; returns every call and bash's stdout.
fn run(script: &str, dir: &Path) -> (Vec<Call>, String) {
    let log = dir.join("calls.log");
    std::fs::write(&log, "").unwrap();
    // Each call's body goes to its own file (numbered by the log's length, so calls made
    // in command substitutions count too) and is then printed for the README's pipeline.
    let prelude = format!(
        r#"LOG={log:?}; DIR={dir:?}
curl() {{
  local i; i=$(wc -l < "$LOG")
  command curl -o "$DIR/body.$i" -w '%{{http_code}} %{{method}} %{{url_effective}}\n' "$@" >> "$LOG"
  cat "$DIR/body.$i"
}}
"#
    );
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!("{prelude}{script}"))
        .current_dir(dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.trim().is_empty(),
        "the README's commands wrote to stderr:\n{stderr}\nstdout:\n{stdout}"
    );
    let calls = std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .enumerate()
        .map(|(i, line)| {
            let mut parts = line.splitn(3, ' ');
            let status = parts.next().unwrap().parse().unwrap_or(0);
            let method = parts.next().unwrap_or("").to_string();
            let url = parts.next().unwrap_or("").to_string();
            let body = std::fs::read_to_string(dir.join(format!("body.{i}"))).unwrap_or_default();
            Call {
                status,
                method,
                url,
                body,
            }
        })
        .collect();
    (calls, stdout)
}

/// The execution order the README's comment promises (`# Plate|Chair → Cup|Plate …`).
fn promised_plan(readme: &str) -> Vec<(String, String)> {
    let line = readme
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with('#') && l.contains('→') && l.contains('|'))
        .expect("the README spells out the napkin plan");
    line.trim_start_matches('#')
        .split('→')
        .map(|step| {
            let (item, reference) = step.trim().split_once('|').expect("item|reference");
            (item.to_string(), reference.to_string())
        })
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn readme_curl_examples_do_what_they_say() {
    if !have_tools() {
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let blocks = curl_blocks(&readme);
    assert_eq!(
        blocks.len(),
        5,
        "crowd, templates, learning-parameter, CSV and robot blocks: {blocks:#?}"
    );
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("spat.db").display());
    let server = Server::start(&url, &["--demo"]).await;
    let base = format!("http://127.0.0.1:{}", server.port);
    // `serve --demo` trains the demo tasks as it starts; the README asks for the napkin
    // template right away, as a reader would after the service is up.
    wait_for_templates(&server).await;
    let script = blocks
        .join("\n")
        .replace(README_BASE, &base)
        .replace(README_ADMIN, ADMIN);
    let (calls, stdout) = run(&script, dir.path());
    eprintln!("{stdout}");

    // (method, path fragment, status) of every call, in README order.
    let expected: &[(&str, &str, u16)] = &[
        // Crowd flow.
        ("GET", "/api/v1/tasks", 200),
        ("POST", "/sessions", 201),
        ("POST", "/placements", 201),
        ("POST", "/placements", 201),
        ("POST", "/placements", 201),
        ("POST", "/placements", 201),
        ("POST", "/placements", 200),
        ("POST", "/complete", 200),
        ("POST", "/placements", 422),
        // Templates and plans.
        ("GET", "/api/v1/tasks", 200),
        ("GET", "/template?valid=true", 200),
        ("GET", "/plan?strategy=optimal", 200),
        ("POST", "/place", 200),
        ("POST", "/train", 202),
        ("GET", "/api/v1/jobs/", 200),
        // Learning parameters: one version with another seed and K method.
        ("POST", "/train", 202),
        ("GET", "/template/versions", 200),
        // A template as CSV.
        ("GET", "/template?format=csv", 200),
        // Robot flow.
        ("POST", "/api/v1/environments", 201),
        ("POST", "/snapshots", 201),
        ("POST", "/snapshots", 201),
        ("POST", "/snapshots", 201),
        ("POST", "/snapshots", 201),
        ("POST", "/snapshots", 201),
        ("GET", "/search?item=Cup&at=", 200),
        ("GET", "/search?item=Cup&strategy=routine", 200),
        ("POST", "/sweeps", 201),
        ("POST", "/snapshots", 201),
        ("POST", "/snapshots", 201),
        ("GET", "/search?item=Cup&limit=2", 200),
        ("GET", "/models?item=Cup&limit=2", 200),
        ("PATCH", "/api/v1/environments/", 200),
        ("GET", "/events", 200),
    ];
    let got: Vec<_> = calls
        .iter()
        .map(|c| format!("{} {} {}", c.status, c.method, c.url))
        .collect();
    assert_eq!(calls.len(), expected.len(), "calls made:\n{got:#?}");
    for (c, (method, path, status)) in calls.iter().zip(expected) {
        assert!(
            c.method == *method && c.url.contains(path) && c.status == *status,
            "expected {status} from {method} …{path}, got {} {} {}: {}",
            c.status,
            c.method,
            c.url,
            c.body
        );
    }

    // The session start names a configuration and the items to place.
    let start = calls[1].json();
    assert!(start["session"]["id"].is_i64(), "{start}");
    assert!(start["configuration"]["name"].is_string(), "{start}");
    assert!(start["token"].is_string(), "{start}");
    // A retry with the same seq is the stored placement, not a duplicate.
    let (first, retry) = (calls[2].json(), calls[6].json());
    assert_eq!(first["id"], retry["id"], "{first} / {retry}");
    assert_eq!(retry["seq"], 0);
    assert!(
        calls[7].json()["completed_at"].is_i64(),
        "{}",
        calls[7].body
    );
    // Bad input: a problem naming the field as a JSON pointer.
    let bad = calls[8].json();
    assert_eq!(bad["status"], 422, "{bad}");
    assert!(
        bad["field"]
            .as_str()
            .is_some_and(|f| f.starts_with("/pose")),
        "{bad}"
    );
    assert!(bad["detail"].is_string(), "{bad}");

    // Templates: the valid hypotheses best first, each with its π.
    let template = calls[10].json();
    assert!(
        template["version"].as_i64().is_some_and(|v| v >= 1),
        "{template}"
    );
    let models = template["models"].as_array().unwrap();
    assert!(!models.is_empty());
    assert!(
        models
            .iter()
            .all(|m| m["pi"].is_number() && m["valid"] == true)
    );
    // The napkin plan is the one the README's comment spells out.
    let plan: Vec<(String, String)> = calls[11].json()["plan"]["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["item"].as_str().unwrap().to_string(),
                s["reference"]
                    .as_str()
                    .or_else(|| s["reference"]["name"].as_str())
                    .unwrap_or_else(|| panic!("a step's reference: {s}"))
                    .to_string(),
            )
        })
        .collect();
    assert_eq!(plan, promised_plan(&readme), "the served plan");
    // Eq. 5.1 with three sampled poses.
    let place = calls[12].json();
    assert_eq!(
        place["samples"].as_array().map(Vec::len),
        Some(3),
        "{place}"
    );
    assert!(
        place["hypothesis"]["model"]["reference"].is_object(),
        "{place}"
    );
    let job = calls[14].json();
    assert!(
        job["state"].is_string() && job["attempts"].is_i64(),
        "{job}"
    );

    // Learning parameters: the job is queued; every version lists its parameters.
    let versions = calls[16].json();
    assert!(
        versions
            .as_array()
            .is_some_and(|v| !v.is_empty() && v.iter().all(|x| x["params"]["k_method"].is_string())),
        "{versions}"
    );
    // The CSV export: a header row naming the model columns.
    assert!(
        calls[17].body.starts_with("key,item,reference_kind,"),
        "{}",
        calls[17].body
    );
    // Robot flow: the environment and its token, then the snapshots in order.
    let env = calls[18].json();
    assert!(env["robot_token"].is_string(), "{env}");
    for c in &calls[19..24] {
        let s = c.json();
        assert_eq!(s["out_of_order"], false, "{s}");
    }
    // Where is the cup: surfaces ranked by P, best first; the cup was last seen on the
    // counter, so it leads.
    let search = calls[24].json();
    let ranked = search["surfaces"].as_array().unwrap();
    assert_eq!(ranked[0]["surface"], "Counter", "{search}");
    let ps: Vec<f64> = ranked
        .iter()
        .map(|s| s["probability"].as_f64().unwrap())
        .collect();
    assert!(ps.windows(2).all(|w| w[0] >= w[1]), "{search}");
    assert!(calls[25].json()["surfaces"][0]["surface"].is_string());
    let sweep = calls[26].json();
    assert_eq!(
        sweep["snapshots"].as_array().map(Vec::len),
        Some(2),
        "{sweep}"
    );
    // The event stream answers with events (at least the current state) until curl's
    // --max-time ends it.
    // Track-only and late snapshots are stored and applied; the search keeps the best two;
    // the models come one page at a time; the PATCH retires the shelf.
    assert!(calls[27].json()["id"].is_i64(), "{}", calls[27].body);
    assert_eq!(calls[28].json()["out_of_order"], true, "{}", calls[28].body);
    assert_eq!(
        calls[29].json()["surfaces"].as_array().map(Vec::len),
        Some(2),
        "{}",
        calls[29].body
    );
    assert!(
        calls[30].json()["total"].as_i64().is_some_and(|n| n >= 2),
        "{}",
        calls[30].body
    );
    assert!(
        calls[31].json()["retired_surfaces"]
            .as_array()
            .is_some_and(|r| r.iter().any(|s| s == "Shelf")),
        "{}",
        calls[31].body
    );
    assert!(
        calls[32].body.contains("event:") || calls[32].body.contains("data:"),
        "{}",
        calls[32].body
    );
}

/// Waits until every demo task has a trained template (`serve --demo` queues them).
async fn wait_for_templates(server: &Server) {
    let started = std::time::Instant::now();
    loop {
        let (_, tasks) = server.call("GET", "/api/v1/tasks", None, None).await;
        let ids: Vec<i64> = tasks["items"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|t| t["id"].as_i64())
            .collect();
        let mut ready = true;
        for id in ids {
            let (status, _) = server
                .call("GET", &format!("/api/v1/tasks/{id}/template"), None, None)
                .await;
            ready &= status == 200;
        }
        if ready {
            return;
        }
        assert!(
            started.elapsed().as_secs() < 300,
            "the demo templates were not trained in time"
        );
        tokio::time::sleep(std::time::Duration::from_millis(200)).await;
    }
}
