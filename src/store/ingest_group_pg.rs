//! Group commit of the PostgreSQL ingest transaction, per environment (docs/design.md,
//! "A snapshot").
//!
//! The ingest transactions of one environment take its row lock in turn, each with its
//! own COMMIT. Here, a request of an environment that one of this process's ingest
//! transactions is already running for waits in a queue instead of on the lock. When that
//! transaction is over, everything queued meanwhile runs as one transaction, each request
//! in a savepoint of its own (sqlx begins a savepoint inside a transaction), so a request
//! that is refused or fails rolls back only its own writes; one COMMIT, then every request
//! gets its answer. A lone request runs in its caller's task, in its own transaction, as
//! before. Environments do not wait for each other, and other nodes' transactions still
//! meet on the row lock.

use super::events::Changing;
use super::ingest_group::{Request, answer_group};
use super::sweeps::ingest_postgres;
use super::{
    EnvironmentRecord, NewObservation, ObservationModel, ObservationsIngested, StoreError,
};
use sqlx::PgPool;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, MutexGuard};
use tokio::sync::oneshot;

/// The environments this process runs an ingest transaction for, each with the requests
/// waiting behind it.
#[derive(Debug, Default)]
pub struct Groups {
    running: Mutex<HashMap<i64, Vec<Request>>>,
}

impl Request {
    /// The request's ingest transaction on `conn` (a savepoint when `conn` is in a
    /// group's transaction).
    async fn run_postgres(
        &self,
        conn: &mut sqlx::PgConnection,
    ) -> Result<ObservationsIngested, StoreError> {
        ingest_postgres(
            conn,
            &self.env,
            &self.batch,
            &*self.model,
            self.key_ttl_ms,
            self.now,
        )
        .await
    }
}

fn lost() -> StoreError {
    StoreError::Internal {
        what: "the ingest group's task ended before answering".into(),
        source: None,
    }
}

impl Groups {
    fn lock(&self) -> MutexGuard<'_, HashMap<i64, Vec<Request>>> {
        // The map stays consistent: every change of it is one call that cannot panic.
        self.running.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Stores `batch` as `Store::ingest_observations` describes: at once, in its own
    /// transaction, when no other request of this environment is running here; else in a
    /// group with the others that wait, answered once the group's transaction committed.
    #[allow(clippy::too_many_arguments)]
    pub async fn ingest(
        self: &Arc<Self>,
        pool: &PgPool,
        env: &EnvironmentRecord,
        batch: &[NewObservation],
        model: Arc<dyn ObservationModel>,
        key_ttl_ms: i64,
        now: i64,
        announced: Changing,
    ) -> Result<ObservationsIngested, StoreError> {
        let turn = {
            let mut running = self.lock();
            match running.get_mut(&env.id) {
                Some(queue) => {
                    let (reply, answer) = oneshot::channel();
                    queue.push(Request {
                        env: env.clone(),
                        batch: batch.to_vec(),
                        model,
                        key_ttl_ms,
                        now,
                        announced,
                        reply,
                    });
                    Turn::Wait(answer)
                }
                None => {
                    running.insert(env.id, Vec::new());
                    Turn::Lead(model, announced)
                }
            }
        };
        let (model, announced) = match turn {
            Turn::Wait(answer) => return answer.await.unwrap_or_else(|_| Err(lost())),
            Turn::Lead(model, announced) => (model, announced),
        };
        // Whoever queued while this runs is run after it, also if this caller stops
        // waiting: `Leading` hands the queue on when it is dropped.
        let leading = Leading {
            groups: self.clone(),
            pool: pool.clone(),
            environment_id: env.id,
        };
        let r = async {
            let mut conn = pool.acquire().await?;
            ingest_postgres(&mut conn, env, batch, &*model, key_ttl_ms, now).await
        }
        .await;
        drop(announced);
        drop(leading);
        r
    }
}

/// Whether a request waits for a group's answer or runs at once (and leads).
enum Turn {
    Wait(oneshot::Receiver<Result<ObservationsIngested, StoreError>>),
    Lead(Arc<dyn ObservationModel>, Changing),
}

/// The request running outside a group for an environment; dropped, it starts the group
/// of whatever waits behind it, or marks the environment idle.
struct Leading {
    groups: Arc<Groups>,
    pool: PgPool,
    environment_id: i64,
}

impl Drop for Leading {
    fn drop(&mut self) {
        let mut running = self.groups.lock();
        let idle = running
            .get(&self.environment_id)
            .is_none_or(|queue| queue.is_empty());
        if idle {
            running.remove(&self.environment_id);
            return;
        }
        drop(running);
        let draining = Draining {
            groups: self.groups.clone(),
            environment_id: self.environment_id,
        };
        match tokio::runtime::Handle::try_current() {
            Ok(runtime) => {
                runtime.spawn(draining.run(self.pool.clone()));
            }
            // No runtime to run them on (it is shutting down): the waiting requests are
            // dropped with `draining`, so their callers hear of a failure.
            Err(_) => drop(draining),
        }
    }
}

/// Runs the groups of an environment until none waits. Dropped before that (a panic, the
/// runtime shutting down), it drops the waiting requests, whose callers then hear of a
/// failure, and marks the environment idle.
struct Draining {
    groups: Arc<Groups>,
    environment_id: i64,
}

impl Draining {
    async fn run(self, pool: PgPool) {
        loop {
            let group = {
                let mut running = self.groups.lock();
                match running.get_mut(&self.environment_id) {
                    Some(queue) if !queue.is_empty() => std::mem::take(queue),
                    _ => return, // `self` dropped: idle
                }
            };
            run_group(&pool, group).await;
        }
    }
}

impl Drop for Draining {
    fn drop(&mut self) {
        let waiting = self.groups.lock().remove(&self.environment_id);
        drop(waiting);
    }
}

/// Runs `group` in one transaction (a lone request in its own) and answers every request.
async fn run_group(pool: &PgPool, group: Vec<Request>) {
    if group.len() == 1 {
        for r in group {
            let answer = async {
                let mut conn = pool.acquire().await?;
                r.run_postgres(&mut conn).await
            }
            .await;
            r.answer(answer);
        }
        return;
    }
    let mut answers = Vec::with_capacity(group.len());
    let committed: Result<(), StoreError> = async {
        let mut tx = pool.begin().await?;
        for r in &group {
            answers.push(r.run_postgres(&mut tx).await);
        }
        tx.commit().await?;
        Ok(())
    }
    .await;
    answer_group(group, answers, &committed, lost_with);
}

/// The error a request that lost its writes with the group's transaction is answered with:
/// unavailable (retry) when the database was, internal otherwise.
fn lost_with(e: &StoreError) -> StoreError {
    match e {
        StoreError::Unavailable(_) => {
            StoreError::Unavailable(sqlx::Error::Io(std::io::Error::other(e.to_string())))
        }
        _ => StoreError::Internal {
            what: format!("the ingest group's transaction failed: {e}"),
            source: None,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::super::sweeps::OBSERVATION_KIND;
    use super::super::{NewSnapshot, Pool, Store, StoreConfig, StoredChange};
    use super::*;
    use crate::app::persistence::{BatchModel, PairMemo, initial_stats};
    use sqlx::Connection as _;
    use std::time::Duration;

    fn admin_url() -> String {
        std::env::var("SPAT_TEST_PG")
            .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/postgres".into())
    }

    /// A database of its own on the test server, dropped with this value.
    struct TestDatabase {
        url: String,
        name: String,
    }

    impl TestDatabase {
        /// None (said aloud) when no server answers, unless under `CI`.
        async fn new() -> Option<TestDatabase> {
            let admin = admin_url();
            let mut conn = match sqlx::PgConnection::connect(&admin).await {
                Ok(c) => c,
                Err(e) if std::env::var_os("CI").is_none() => {
                    eprintln!("\n!!! SKIPPING PostgreSQL test: {admin} unreachable ({e}) !!!\n");
                    return None;
                }
                Err(e) => panic!("CI is set but PostgreSQL at {admin} is unreachable: {e}"),
            };
            let name = format!("spat_u_{}_{}", std::process::id(), crate::store::now_ms());
            sqlx::query(sqlx::AssertSqlSafe(format!("CREATE DATABASE {name}")))
                .execute(&mut conn)
                .await
                .unwrap();
            let base = admin.rsplit_once('/').unwrap().0;
            Some(TestDatabase {
                url: format!("{base}/{name}"),
                name,
            })
        }
    }

    impl Drop for TestDatabase {
        fn drop(&mut self) {
            let name = std::mem::take(&mut self.name);
            // Drop runs inside the test's runtime, so it drops on a thread of its own.
            let _ = std::thread::spawn(move || {
                let rt = tokio::runtime::Builder::new_current_thread()
                    .enable_all()
                    .build()
                    .unwrap();
                rt.block_on(async {
                    if let Ok(mut c) = sqlx::PgConnection::connect(&admin_url()).await {
                        let sql = format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)");
                        let _ = sqlx::query(sqlx::AssertSqlSafe(sql)).execute(&mut c).await;
                    }
                });
            })
            .join();
        }
    }

    fn observation(surface: &str, at: i64) -> NewObservation {
        NewObservation {
            snapshot: NewSnapshot {
                surface: surface.into(),
                observed_at: at,
                items: vec!["Cup".into()],
                kind: OBSERVATION_KIND.into(),
                idempotency_key: None,
            },
            learn: true,
            fingerprint: None,
        }
    }

    /// Waits until `waiting` requests of the environment are queued.
    async fn queued(groups: &Groups, environment_id: i64, waiting: usize) {
        for _ in 0..2_000 {
            if groups.lock().get(&environment_id).map(Vec::len) == Some(waiting) {
                return;
            }
            tokio::time::sleep(Duration::from_millis(1)).await;
        }
        panic!("the queue never held {waiting} requests");
    }

    /// In a group, a member whose statement fails (a foreign key a trigger breaks at once)
    /// rolls back only its own savepoint and the others are stored; when the COMMIT fails
    /// (a deferred key, checked only then), no member's writes are kept and each is answered
    /// with an error. Afterwards the environment is idle and a lone request is stored.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_group_keeps_its_members_apart_and_fails_whole_with_its_commit() {
        let Some(db) = TestDatabase::new().await else {
            return;
        };
        let store = Store::connect(&db.url, StoreConfig::default())
            .await
            .unwrap();
        let Pool::Postgres(pool) = &store.pool else {
            unreachable!()
        };
        let surfaces = ["Table", "Shelf", "Broken", "Poison"].map(String::from);
        let env = store
            .create_environment(
                "group",
                &surfaces,
                &["Cup".into()],
                "h",
                7,
                &initial_stats(),
            )
            .await
            .unwrap();
        sqlx::raw_sql(
            "CREATE TABLE broken (environment_id BIGINT REFERENCES environments(id)); \
             CREATE TABLE poison (environment_id BIGINT \
                 REFERENCES environments(id) DEFERRABLE INITIALLY DEFERRED); \
             CREATE FUNCTION spat_test_break() RETURNS trigger LANGUAGE plpgsql AS $$ \
             BEGIN \
                 IF NEW.surface = 'Broken' THEN INSERT INTO broken VALUES (-1); END IF; \
                 IF NEW.surface = 'Poison' THEN INSERT INTO poison VALUES (-1); END IF; \
                 RETURN NEW; \
             END $$; \
             CREATE TRIGGER spat_test_break AFTER INSERT ON snapshots \
                 FOR EACH ROW EXECUTE FUNCTION spat_test_break();",
        )
        .execute(pool)
        .await
        .unwrap();
        let groups = store.pg_groups.clone();
        let model = Arc::new(BatchModel::new(7, env.id, Arc::new(PairMemo::default())));
        let post = |surface: &'static str, at: i64| {
            let (groups, pool, env, model) =
                (groups.clone(), pool.clone(), env.clone(), model.clone());
            let announced = store.changing(StoredChange::Snapshots(env.id));
            tokio::spawn(async move {
                let batch = [observation(surface, at)];
                groups
                    .ingest(&pool, &env, &batch, model, 0, 1_000 + at, announced)
                    .await
            })
        };
        // While a request of the environment runs here, the next ones wait; its end (the
        // `Leading` guard dropped) starts their group.
        let group_of = |surfaces: [&'static str; 3], from: i64| {
            groups.lock().insert(env.id, Vec::new());
            surfaces
                .iter()
                .enumerate()
                .map(|(k, s)| post(s, from + k as i64))
                .collect::<Vec<_>>()
        };
        let lead_ends = || {
            drop(Leading {
                groups: groups.clone(),
                pool: pool.clone(),
                environment_id: env.id,
            })
        };
        const T: i64 = 1_600_000_000_000;

        let members = group_of(["Shelf", "Broken", "Table"], T);
        queued(&groups, env.id, 3).await;
        lead_ends();
        let mut answers = Vec::new();
        for m in members {
            answers.push(m.await.unwrap());
        }
        assert_eq!(answers[0].as_ref().unwrap().created, vec![true]);
        assert!(answers[1].is_err(), "{:?}", answers[1]);
        assert_eq!(answers[2].as_ref().unwrap().created, vec![true]);
        assert_eq!(store.counts().await.unwrap().snapshots, 2);

        let members = group_of(["Shelf", "Poison", "Table"], T + 10);
        queued(&groups, env.id, 3).await;
        lead_ends();
        for m in members {
            let e = m.await.unwrap().unwrap_err();
            assert!(matches!(e, StoreError::Internal { .. }), "{e:?}");
        }
        assert_eq!(
            store.counts().await.unwrap().snapshots,
            2,
            "the group kept nothing"
        );

        for _ in 0..2_000 {
            if groups.lock().is_empty() {
                break;
            }
            tokio::time::sleep(Duration::from_millis(1)).await;
        }
        assert!(groups.lock().is_empty(), "the environment is idle again");
        let lone = post("Shelf", T + 20).await.unwrap().unwrap();
        assert_eq!(lone.created, vec![true]);
        assert_eq!(store.counts().await.unwrap().snapshots, 3);
        assert!(groups.lock().is_empty());
    }
}
