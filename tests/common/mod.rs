//! Test harness: the app on a fresh SQLite file or a fresh PostgreSQL database, driven
//! through `tower::ServiceExt::oneshot` without a socket.
#![allow(dead_code)]

use axum::Router;
use axum::body::Body;
use axum::http::{HeaderMap, Method, Request, StatusCode};
use serde_json::Value;
use spat::api::support::hash_token;
use spat::api::{ApiConfig, AppState, app};
use spat::store::Store;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};
use tower::ServiceExt;

pub mod process;

pub const ADMIN: &str = "admin-token-for-tests-0123456789";

pub struct TestApp {
    pub app: Router,
    pub store: Arc<Store>,
    pub backend: &'static str,
    pub url: String,
    pg_db: Option<PgTestDatabase>,
    _dir: Option<tempfile::TempDir>,
}

/// A PostgreSQL test database, dropped (`WITH (FORCE)`) when the guard goes: also when the
/// test panics, so a failing test leaves no database behind.
pub struct PgTestDatabase {
    pub name: String,
    pub url: String,
}

impl PgTestDatabase {
    async fn drop_now(name: &str) {
        use sqlx::Connection;
        if let Ok(mut c) = sqlx::PgConnection::connect(&pg_admin_url()).await {
            let sql = format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)");
            let _ = sqlx::query(sqlx::AssertSqlSafe(sql)).execute(&mut c).await;
        }
    }
}

impl Drop for PgTestDatabase {
    fn drop(&mut self) {
        let name = std::mem::take(&mut self.name);
        if name.is_empty() {
            return;
        }
        // Drop may run inside a runtime (a test's own), so drop on a thread of our own.
        let _ = std::thread::spawn(move || {
            if let Ok(rt) = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
            {
                rt.block_on(PgTestDatabase::drop_now(&name));
            }
        })
        .join();
    }
}

/// The PostgreSQL server tests use (`SPAT_TEST_PG`, default the local trust-auth server).
pub fn pg_admin_url() -> String {
    std::env::var("SPAT_TEST_PG")
        .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/postgres".into())
}

pub fn config() -> ApiConfig {
    ApiConfig {
        placement_rate: 10_000.0,
        session_rate: 10_000.0,
        token_rate: 10_000.0,
        ..ApiConfig::default()
    }
}

pub async fn sqlite() -> TestApp {
    sqlite_with(config()).await
}

pub async fn sqlite_with(config: ApiConfig) -> TestApp {
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("spat.db").display());
    let store = spat::store::connect(&url).await.unwrap();
    build(store, "sqlite", url, None, Some(dir), config)
}

static COUNTER: AtomicU32 = AtomicU32::new(0);

/// A fresh PostgreSQL database, or None (with a loud message) when no server answers.
/// Under `CI` an unreachable server is a failure, not a skip.
pub async fn fresh_pg() -> Option<PgTestDatabase> {
    let (url, name) = fresh_pg_database().await?;
    Some(PgTestDatabase { name, url })
}

/// A fresh PostgreSQL database `(url, name)` that nothing drops (see [`fresh_pg`] for one
/// that is dropped), or None when no server answers.
pub async fn fresh_pg_database() -> Option<(String, String)> {
    use sqlx::Connection;
    let admin = pg_admin_url();
    let mut conn = match sqlx::PgConnection::connect(&admin).await {
        Ok(c) => c,
        Err(e) => {
            if std::env::var_os("CI").is_some() {
                panic!("CI is set but PostgreSQL at {admin} is unreachable: {e}");
            }
            eprintln!("\n!!! SKIPPING PostgreSQL test: {admin} unreachable ({e}) !!!\n");
            return None;
        }
    };
    let name = format!(
        "spat_t_{}_{}_{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::SeqCst),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .subsec_nanos()
    );
    sqlx::query(sqlx::AssertSqlSafe(format!("CREATE DATABASE {name}")))
        .execute(&mut conn)
        .await
        .unwrap();
    let base = admin.rsplit_once('/').map(|(b, _)| b.to_string()).unwrap();
    Some((format!("{base}/{name}"), name))
}

pub async fn postgres() -> Option<TestApp> {
    postgres_with(config()).await
}

pub async fn postgres_with(config: ApiConfig) -> Option<TestApp> {
    let db = fresh_pg().await?;
    let store = spat::store::connect(&db.url).await.unwrap();
    let url = db.url.clone();
    Some(build(store, "postgres", url, Some(db), None, config))
}

fn build(
    store: Arc<Store>,
    backend: &'static str,
    url: String,
    pg_db: Option<PgTestDatabase>,
    dir: Option<tempfile::TempDir>,
    config: ApiConfig,
) -> TestApp {
    let state = AppState::new(store.clone(), hash_token(ADMIN), config);
    TestApp {
        app: app(state),
        store,
        backend,
        url,
        pg_db,
        _dir: dir,
    }
}

pub struct Reply {
    pub status: StatusCode,
    pub headers: HeaderMap,
    pub body: Value,
    pub text: String,
}

impl TestApp {
    pub async fn raw(&self, req: Request<Body>) -> Reply {
        let res = self.app.clone().oneshot(req).await.unwrap();
        let status = res.status();
        let headers = res.headers().clone();
        // An event stream (SSE) never ends: its status and headers are the answer.
        let streaming = headers
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .is_some_and(|v| v.starts_with("text/event-stream"));
        let bytes = if streaming {
            axum::body::Bytes::new()
        } else {
            axum::body::to_bytes(res.into_body(), usize::MAX)
                .await
                .unwrap()
        };
        let text = String::from_utf8_lossy(&bytes).to_string();
        let body = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
        Reply {
            status,
            headers,
            body,
            text,
        }
    }

    pub async fn call(
        &self,
        method: Method,
        uri: &str,
        token: Option<&str>,
        body: Option<Value>,
    ) -> Reply {
        let mut b = Request::builder().method(method).uri(uri);
        if let Some(t) = token {
            b = b.header("authorization", format!("Bearer {t}"));
        }
        let req = match body {
            Some(v) => b
                .header("content-type", "application/json")
                .body(Body::from(v.to_string()))
                .unwrap(),
            None => b.body(Body::empty()).unwrap(),
        };
        self.raw(req).await
    }

    /// Sends a raw string body as JSON.
    pub async fn send_text(
        &self,
        method: Method,
        uri: &str,
        token: Option<&str>,
        body: &str,
    ) -> Reply {
        let mut b = Request::builder()
            .method(method)
            .uri(uri)
            .header("content-type", "application/json");
        if let Some(t) = token {
            b = b.header("authorization", format!("Bearer {t}"));
        }
        self.raw(b.body(Body::from(body.to_string())).unwrap())
            .await
    }

    /// A GET with the admin token, which may read everything (docs/access.md); use
    /// [`TestApp::anon_get`] for what a stranger sees.
    pub async fn get(&self, uri: &str) -> Reply {
        self.call(Method::GET, uri, Some(ADMIN), None).await
    }

    /// A GET without any token.
    pub async fn anon_get(&self, uri: &str) -> Reply {
        self.call(Method::GET, uri, None, None).await
    }

    pub async fn admin_post(&self, uri: &str, body: Value) -> Reply {
        self.call(Method::POST, uri, Some(ADMIN), Some(body)).await
    }

    /// Loads the demo world and tasks; returns the summary.
    pub async fn demo(&self) -> spat::demo_load::DemoSummary {
        spat::demo_load::load(self.store.as_ref(), 7).await.unwrap()
    }

    pub async fn counts(&self) -> spat::store::Counts {
        self.store.counts().await.unwrap()
    }

    /// Drops the PostgreSQL database of this test.
    pub async fn finish(self) {
        let TestApp {
            app, store, pg_db, ..
        } = self;
        drop(app);
        drop(store);
        if let Some(mut db) = pg_db {
            PgTestDatabase::drop_now(&std::mem::take(&mut db.name)).await;
        }
    }
}

/// The demo napkin crowd (`users` users, 25 % noisy) as import sessions for the stored
/// configuration ids, external ids `<prefix><session>`.
pub fn napkin_sessions(config_ids: &[i64], users: usize, seed: u64, prefix: &str) -> Value {
    let w = spat_lab::demo::household();
    let mut sessions: std::collections::BTreeMap<i64, Value> = Default::default();
    for p in spat_lab::demo::generate(&w, "napkin", users, 0.25, seed).unwrap() {
        let e = sessions.entry(p.session).or_insert_with(|| {
            serde_json::json!({"external_id": format!("{prefix}{}", p.session),
                "configuration_id": config_ids[p.configuration as usize], "placements": []})
        });
        e["placements"].as_array_mut().unwrap().push(
            serde_json::json!({"item": p.item, "surface": p.surface, "pose": p.pose, "seq": p.seq}),
        );
    }
    Value::Array(sessions.into_values().collect())
}

/// Asserts a problem+json error with the given status.
pub fn assert_problem(r: &Reply, status: u16) {
    assert_eq!(
        r.status.as_u16(),
        status,
        "expected {status}, got {}: {}",
        r.status,
        r.text
    );
    let ct = r
        .headers
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    assert!(
        ct.starts_with("application/problem+json"),
        "content-type {ct:?} for {}",
        r.text
    );
    assert_eq!(r.body["status"].as_u64(), Some(status as u64), "{}", r.text);
    assert!(
        r.body["detail"].as_str().is_some_and(|d| !d.is_empty()),
        "{}",
        r.text
    );
    assert!(r.body["type"].as_str().is_some(), "{}", r.text);
}

/// Runs an async test body on SQLite and on PostgreSQL.
#[macro_export]
macro_rules! both_backends {
    ($($name:ident),* $(,)?) => {
        $(
            mod $name {
                #[tokio::test]
                async fn sqlite() {
                    let t = $crate::common::sqlite().await;
                    super::$name(&t).await;
                    t.finish().await;
                }
                #[tokio::test]
                async fn postgres() {
                    if let Some(t) = $crate::common::postgres().await {
                        super::$name(&t).await;
                        t.finish().await;
                    }
                }
            }
        )*
    };
}
