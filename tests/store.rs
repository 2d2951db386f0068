//! The storage layer on its own: readiness, error classification, and the idle job claim.

mod common;

use spat::store::{Store, StoreConfig, StoreErrorKind};
use spat_core::model::Footprint;
use sqlx::Connection;
use std::time::Duration;

/// A fresh SQLite file; the directory lives as long as the returned guard.
fn sqlite_file() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("spat.db").display().to_string();
    (dir, path)
}

/// A short lock wait, so a held write lock shows as an error instead of a long wait.
fn impatient() -> StoreConfig {
    StoreConfig {
        statement_timeout: Duration::from_millis(200),
        ..StoreConfig::default()
    }
}

async fn raw_sqlite(path: &str) -> sqlx::SqliteConnection {
    sqlx::SqliteConnection::connect(&format!("sqlite://{path}"))
        .await
        .unwrap()
}

#[tokio::test]
async fn sqlite_readiness_is_ready_when_writable() {
    let (_dir, path) = sqlite_file();
    let store = Store::connect(&path, StoreConfig::default()).await.unwrap();
    let r = store.readiness().await;
    assert!(r.ready, "{r:?}");
    assert_eq!(r.reason, None);
}

#[tokio::test]
async fn readiness_of_a_read_only_sqlite_file_is_not_ready() {
    let (_dir, path) = sqlite_file();
    drop(Store::connect(&path, StoreConfig::default()).await.unwrap());
    let ro = Store::connect(&format!("sqlite://{path}?mode=ro"), StoreConfig::default())
        .await
        .unwrap();
    // Reads still work …
    assert_eq!(ro.counts().await.unwrap().worlds, 0);
    // … but the store is not ready, and a write is classified as unavailable.
    let r = ro.readiness().await;
    assert!(!r.ready, "{r:?}");
    let reason = r.reason.unwrap();
    assert!(!reason.to_lowercase().contains("readonly"), "{reason}");
    let e = ro
        .create_item(
            "cup",
            Footprint {
                width: 0.1,
                depth: 0.1,
            },
        )
        .await
        .unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Unavailable, "{e}");
}

#[tokio::test]
async fn sqlite_busy_is_unavailable_and_the_client_message_names_no_driver() {
    let (_dir, path) = sqlite_file();
    let store = Store::connect(&path, impatient()).await.unwrap();
    let mut holder = raw_sqlite(&path).await;
    sqlx::query("BEGIN IMMEDIATE")
        .execute(&mut holder)
        .await
        .unwrap();
    let e = store
        .create_item(
            "cup",
            Footprint {
                width: 0.1,
                depth: 0.1,
            },
        )
        .await
        .unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Unavailable, "{e}");
    let msg = e.client_message().to_lowercase();
    assert!(!msg.contains("lock") && !msg.contains("sqlite"), "{msg}");
    assert!(!store.readiness().await.ready);
    sqlx::query("ROLLBACK").execute(&mut holder).await.unwrap();
    assert!(store.readiness().await.ready);
}

#[tokio::test]
async fn idle_sqlite_claim_takes_no_write_lock() {
    let (_dir, path) = sqlite_file();
    let store = Store::connect(&path, impatient()).await.unwrap();
    let world = store.create_world("w", "", &[]).await.unwrap();
    let task = store.create_task("t", "", world.id, &[]).await.unwrap();
    let now = spat::store::now_ms();
    // A job due only later: the queue is idle now.
    store
        .enqueue_job("retrain", task.id, now + 3_600_000, 3, true, 0)
        .await
        .unwrap();

    let mut holder = raw_sqlite(&path).await;
    sqlx::query("BEGIN IMMEDIATE")
        .execute(&mut holder)
        .await
        .unwrap();
    // Nothing due: the claim answers from a plain read despite the held write lock.
    assert_eq!(store.claim_job("w1", now, 1000).await.unwrap(), None);
    // A due job needs the write lock: with it held, the claim fails as unavailable, which
    // shows the lock really is held above.
    let e = store
        .claim_job("w1", now + 3_600_000, 1000)
        .await
        .unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Unavailable, "{e}");
    sqlx::query("ROLLBACK").execute(&mut holder).await.unwrap();
    let job = store.claim_job("w1", now + 3_600_000, 1000).await.unwrap();
    assert_eq!(job.map(|j| j.owner), Some(Some("w1".to_string())));
}

/// Conflict, not-found, invalid and internal errors, on a store of either backend.
async fn classified_kinds(store: &Store, corrupt: impl AsyncFnOnce(i64)) {
    let world = store.create_world("w", "", &[]).await.unwrap();
    let e = store.create_world("w", "", &[]).await.unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Conflict);
    assert!(
        e.client_message().contains("\"w\""),
        "{}",
        e.client_message()
    );

    let e = store.get_task(424242).await.unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::NotFound);
    assert_eq!(e.client_message(), "task 424242 does not exist");

    // A session of a task that does not exist breaks a foreign key.
    let e = store.create_session(424242, 1, "h").await.unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Invalid, "{e}");

    let task = store.create_task("t", "", world.id, &[]).await.unwrap();
    corrupt(task.id).await;
    let e = store.get_task(task.id).await.unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Internal, "{e}");
    assert_eq!(e.client_message(), "the store could not read its data");
    assert!(std::error::Error::source(&e).is_some());
}

const CORRUPT_TASK: &str = "UPDATE tasks SET items = 'not json' WHERE id = $1";

#[tokio::test]
async fn sqlite_error_kinds() {
    let (_dir, path) = sqlite_file();
    let store = Store::connect(&path, StoreConfig::default()).await.unwrap();
    classified_kinds(&store, async |id| {
        let mut c = raw_sqlite(&path).await;
        sqlx::query(CORRUPT_TASK)
            .bind(id)
            .execute(&mut c)
            .await
            .unwrap();
    })
    .await;
}

#[tokio::test]
async fn postgres_error_kinds_and_readiness() {
    let Some(db) = common::fresh_pg().await else {
        return;
    };
    let store = Store::connect(&db.url, StoreConfig::default())
        .await
        .unwrap();
    assert!(store.readiness().await.ready);
    classified_kinds(&store, async |id| {
        let mut c = sqlx::PgConnection::connect(&db.url).await.unwrap();
        sqlx::query(CORRUPT_TASK)
            .bind(id)
            .execute(&mut c)
            .await
            .unwrap();
    })
    .await;
}

#[tokio::test]
async fn postgres_read_only_database_is_not_ready() {
    let Some(db) = common::fresh_pg().await else {
        return;
    };
    drop(
        Store::connect(&db.url, StoreConfig::default())
            .await
            .unwrap(),
    );
    let mut admin = sqlx::PgConnection::connect(&db.url).await.unwrap();
    let sql = format!(
        "ALTER DATABASE {} SET default_transaction_read_only = on",
        db.name
    );
    sqlx::query(sqlx::AssertSqlSafe(sql))
        .execute(&mut admin)
        .await
        .unwrap();
    // New connections are read-only, like those of a standby.
    let pool = sqlx::PgPool::connect(&db.url).await.unwrap();
    let store = Store::from_pool(spat::store::Pool::Postgres(pool), StoreConfig::default());
    let r = store.readiness().await;
    assert!(!r.ready, "{r:?}");
    let e = store.init_setting("k", "v").await.unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Unavailable, "{e}");
}

#[tokio::test]
async fn unreachable_postgres_is_not_ready_and_unavailable() {
    // Nothing listens on port 1: every connection attempt is refused.
    let opts: sqlx::postgres::PgConnectOptions =
        "postgres://postgres@127.0.0.1:1/postgres".parse().unwrap();
    let config = StoreConfig {
        acquire_timeout: Duration::from_millis(300),
        ..StoreConfig::default()
    };
    let pool = sqlx::postgres::PgPoolOptions::new()
        .acquire_timeout(config.acquire_timeout)
        .connect_lazy_with(opts);
    let store = Store::from_pool(spat::store::Pool::Postgres(pool), config);
    let started = std::time::Instant::now();
    let r = store.readiness().await;
    // A figure for the report, not an assertion.
    println!(
        "readiness on a refused port answered in {:?}",
        started.elapsed()
    );
    assert!(!r.ready, "{r:?}");
    let e = store.get_task(1).await.unwrap_err();
    assert_eq!(e.kind(), StoreErrorKind::Unavailable, "{e}");
    assert!(!e.client_message().contains("127.0.0.1"));
}

#[tokio::test]
async fn the_postgres_test_database_goes_with_its_guard() {
    let Some(db) = common::fresh_pg().await else {
        return;
    };
    let name = db.name.clone();
    let mut admin = sqlx::PgConnection::connect(&common::pg_admin_url())
        .await
        .unwrap();
    let exists = async |c: &mut sqlx::PgConnection| -> bool {
        sqlx::query_scalar("SELECT EXISTS (SELECT 1 FROM pg_database WHERE datname = $1)")
            .bind(&name)
            .fetch_one(c)
            .await
            .unwrap()
    };
    assert!(exists(&mut admin).await);
    drop(db);
    assert!(!exists(&mut admin).await);
}

#[tokio::test]
async fn the_sqlite_synchronous_setting_reaches_the_pool() {
    for (sync, level) in [
        (spat::store::SqliteSync::Full, 2i64),
        (spat::store::SqliteSync::Normal, 1),
    ] {
        let (_dir, path) = sqlite_file();
        let store = Store::connect(
            &path,
            StoreConfig {
                sqlite_synchronous: sync,
                ..StoreConfig::default()
            },
        )
        .await
        .unwrap();
        let spat::store::Pool::Sqlite(p) = store.pool() else {
            panic!("a SQLite store")
        };
        let got: i64 = sqlx::query_scalar("PRAGMA synchronous")
            .fetch_one(p)
            .await
            .unwrap();
        assert_eq!(got, level, "{sync:?}");
    }
}

/// A database that the migrations before `0011_lean_snapshot_rows` made, with an
/// environment, snapshots (one of them keyed) and one pair state in the named-object form
/// stored before `app::stored_pair` existed; then opened by the store, which applies the
/// rest. Everything stored reads back the same, the key still replays and still refuses
/// another body, new ids follow the old ones, and the lean schema is in place.
async fn upgrades_from_the_previous_schema(url: &str, backend: &str) {
    use serde_json::json;
    use spat::app::App;
    use spat::app::auth::hash_token;
    use spat::store::Pool;
    const ADMIN: &str = "upgrade-admin-token";

    // The migrations up to 0010 only, from a copy of the directory.
    let older = tempfile::tempdir().unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("migrations")
        .join(backend);
    for e in std::fs::read_dir(&dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().into_string().unwrap();
        if name.as_str() < "0011" {
            std::fs::copy(e.path(), older.path().join(&name)).unwrap();
        }
    }
    let migrator = sqlx::migrate::Migrator::new(older.path()).await.unwrap();
    let pool = if backend == "sqlite" {
        let p = sqlx::SqlitePool::connect(&format!("{url}?mode=rwc"))
            .await
            .unwrap();
        migrator.run(&p).await.unwrap();
        Pool::Sqlite(p)
    } else {
        let p = sqlx::PgPool::connect(url).await.unwrap();
        migrator.run(&p).await.unwrap();
        Pool::Postgres(p)
    };
    let old = App::new(
        std::sync::Arc::new(Store::from_pool(pool, StoreConfig::default())),
        hash_token(ADMIN),
    );
    let admin = old.admin(Some(ADMIN)).unwrap();
    let created = old
        .create_environment(
            &admin,
            serde_json::from_value(json!({"name": "flat", "surfaces": ["table", "shelf"],
                "items": ["cup", "book"]}))
            .unwrap(),
        )
        .await
        .unwrap();
    let (id, robot) = (created.environment.id, created.robot_token.clone());
    let snap = |surface: &str, t: i64, items: &[&str]| -> spat::app::environments::SnapshotInput {
        serde_json::from_value(json!({"surface": surface, "observed_at": t, "items": items}))
            .unwrap()
    };
    let t0 = 1_700_000_000_000i64;
    for (k, (s, items)) in [
        ("table", vec!["cup"]),
        ("shelf", vec!["book"]),
        ("table", vec![]),
    ]
    .into_iter()
    .enumerate()
    {
        let key = (k == 1).then_some(b"shelf-1".as_slice());
        old.ingest_snapshot(
            Some(&robot),
            id,
            key,
            snap(s, t0 + k as i64 * 60_000, &items),
        )
        .await
        .unwrap();
    }
    // One state back in the named form it had before.
    let rows = old.store.persistence_state(id).await.unwrap().pairs;
    let first = &rows[0];
    let named = serde_json::to_string(
        &spat::app::stored_pair::decode(&first.item, &first.surface, &first.state).unwrap(),
    )
    .unwrap();
    let sql = "UPDATE persistence_pairs SET state = $1 WHERE environment_id = $2 AND item = $3 \
               AND surface = $4";
    match old.store.pool() {
        Pool::Sqlite(p) => {
            let q = sqlx::query(sql)
                .bind(&named)
                .bind(id)
                .bind(&first.item)
                .bind(&first.surface);
            assert_eq!(q.execute(p).await.unwrap().rows_affected(), 1);
        }
        Pool::Postgres(p) => {
            let q = sqlx::query(sql)
                .bind(&named)
                .bind(id)
                .bind(&first.item)
                .bind(&first.surface);
            assert_eq!(q.execute(p).await.unwrap().rows_affected(), 1);
        }
    }
    let list = |app: App| async move {
        let q = serde_json::from_value(json!({})).unwrap();
        serde_json::to_value(app.list_snapshots(id, q).await.unwrap().items).unwrap()
    };
    let models = |app: App| async move {
        serde_json::to_value(app.models(id, Default::default()).await.unwrap()).unwrap()
    };
    let (snapshots_before, models_before) = (list(old.clone()).await, models(old.clone()).await);
    match old.store.pool() {
        Pool::Sqlite(p) => p.close().await,
        Pool::Postgres(p) => p.close().await,
    }

    let new = App::new(spat::store::connect(url).await.unwrap(), hash_token(ADMIN));
    assert_eq!(list(new.clone()).await, snapshots_before);
    assert_eq!(models(new.clone()).await, models_before);
    let keyed = &snapshots_before.as_array().unwrap()[1];
    let again = new
        .ingest_snapshot(
            Some(&robot),
            id,
            Some(b"shelf-1"),
            snap("shelf", t0 + 60_000, &["book"]),
        )
        .await
        .unwrap();
    assert!(!again.created, "the stored key replays");
    assert_eq!(again.snapshot.id, keyed["id"].as_i64().unwrap());
    assert!(
        new.ingest_snapshot(Some(&robot), id, Some(b"shelf-1"), snap("shelf", t0, &[]))
            .await
            .is_err(),
        "the same key with another snapshot is refused"
    );
    let next = new
        .ingest_snapshot(Some(&robot), id, None, snap("shelf", t0 + 600_000, &[]))
        .await
        .unwrap();
    let newest_old = snapshots_before
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["id"].as_i64().unwrap())
        .max()
        .unwrap();
    assert!(next.snapshot.id > newest_old);
    if let Pool::Sqlite(p) = new.store.pool() {
        let schema: Vec<(String,)> = sqlx::query_as(
            "SELECT sql FROM sqlite_master WHERE tbl_name = 'snapshots' AND sql IS NOT NULL",
        )
        .fetch_all(p)
        .await
        .unwrap();
        let schema: Vec<&str> = schema.iter().map(|s| s.0.as_str()).collect();
        assert!(!schema[0].contains("AUTOINCREMENT"), "{schema:?}");
        assert!(
            schema
                .iter()
                .any(|s| s.contains("snapshots_env_key") && s.contains("IS NOT NULL"))
        );
        assert!(
            schema
                .iter()
                .any(|s| s.contains("snapshots_env_kind_surface_time")),
            "{schema:?}"
        );
        assert_eq!(
            schema.len(),
            4,
            "the table and its three indexes: {schema:?}"
        );
    }
    if let Pool::Postgres(p) = new.store.pool() {
        let mut names: Vec<(String,)> =
            sqlx::query_as("SELECT indexname FROM pg_indexes WHERE tablename = 'snapshots'")
                .fetch_all(p)
                .await
                .unwrap();
        names.sort();
        let names: Vec<&str> = names.iter().map(|n| n.0.as_str()).collect();
        assert_eq!(
            names,
            [
                "snapshots_env_key",
                "snapshots_env_kind_surface_time",
                "snapshots_env_time",
                "snapshots_pkey"
            ],
            "the key, kind and time indexes and the primary key"
        );
    }
}

#[tokio::test]
async fn a_sqlite_file_of_the_previous_schema_upgrades() {
    let (_dir, path) = sqlite_file();
    upgrades_from_the_previous_schema(&format!("sqlite://{path}"), "sqlite").await;
}

#[tokio::test]
async fn a_postgres_database_of_the_previous_schema_upgrades() {
    let Some(db) = common::fresh_pg().await else {
        return;
    };
    upgrades_from_the_previous_schema(&db.url, "postgres").await;
}
