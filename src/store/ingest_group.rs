//! Group commit of the SQLite ingest transaction (docs/design.md, "A snapshot").
//!
//! Requests that arrive while the writer connection is busy wait in a queue. The thread that
//! runs the writer takes every waiting request at once and runs them in one transaction,
//! each in a savepoint of its own (`WriteTx` nests), so a request that is refused or fails
//! rolls back only its own writes. One COMMIT, one fsync, then every request of the group
//! gets its answer. A lone request runs alone, in its own transaction, as before. No answer
//! is sent before the COMMIT that holds its writes has returned.

use super::events::Changing;
use super::sqlite_direct::{Connection, SqliteFailure, WriteTx};
use super::{
    EnvironmentRecord, NewObservation, ObservationModel, ObservationsIngested, StoreError,
};
use std::sync::{Arc, Mutex};
use tokio::sync::oneshot;

/// The file's writer connection and the requests waiting for it.
#[derive(Debug)]
pub struct Writer {
    conn: Mutex<Connection>,
    queue: Mutex<Queue>,
}

#[derive(Debug, Default)]
struct Queue {
    waiting: Vec<Request>,
    /// A thread is taking requests from the queue.
    draining: bool,
}

/// One waiting ingest request (here and in `super::ingest_group_pg`): its arguments, its
/// announcement to the read caches (over once its transaction committed or failed) and
/// where its answer goes.
pub(super) struct Request {
    pub env: EnvironmentRecord,
    pub batch: Vec<NewObservation>,
    pub model: Arc<dyn ObservationModel>,
    pub key_ttl_ms: i64,
    pub now: i64,
    pub announced: Changing,
    pub reply: oneshot::Sender<Result<ObservationsIngested, StoreError>>,
}

impl std::fmt::Debug for Request {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Request")
            .field("environment", &self.env.id)
            .field("observations", &self.batch.len())
            .finish()
    }
}

impl Request {
    /// The request's ingest transaction on `db` (a savepoint when `db` is in a group's).
    fn run_sqlite(
        &self,
        db: &mut super::sqlite_direct::Db<'_>,
    ) -> Result<ObservationsIngested, StoreError> {
        super::ingest_sqlite::ingest(
            db,
            &self.env,
            &self.batch,
            &*self.model,
            self.key_ttl_ms,
            self.now,
        )
    }
}

fn lost() -> StoreError {
    StoreError::Internal {
        what: "the ingest transaction's thread failed".into(),
        source: None,
    }
}

impl Writer {
    pub fn new(conn: Connection) -> Writer {
        Writer {
            conn: Mutex::new(conn),
            queue: Mutex::default(),
        }
    }

    /// Stores `batch` as `Store::ingest_observations` describes, in a group with whatever
    /// else is waiting; answers once the group's transaction committed. Once queued, a
    /// request runs to its end even if the caller stops waiting.
    pub async fn ingest(
        self: &Arc<Self>,
        env: &EnvironmentRecord,
        batch: &[NewObservation],
        model: Arc<dyn ObservationModel>,
        key_ttl_ms: i64,
        now: i64,
        announced: Changing,
    ) -> Result<ObservationsIngested, StoreError> {
        let (reply, answer) = oneshot::channel();
        let request = Request {
            env: env.clone(),
            batch: batch.to_vec(),
            model,
            key_ttl_ms,
            now,
            announced,
            reply,
        };
        let start = {
            let mut q = self.queue.lock().unwrap_or_else(|p| p.into_inner());
            q.waiting.push(request);
            !std::mem::replace(&mut q.draining, true)
        };
        if start {
            let writer = self.clone();
            tokio::task::spawn_blocking(move || writer.drain());
        }
        answer.await.unwrap_or_else(|_| Err(lost()))
    }

    /// Runs groups until no request waits.
    fn drain(&self) {
        loop {
            let group = {
                let mut q = self.queue.lock().unwrap_or_else(|p| p.into_inner());
                if q.waiting.is_empty() {
                    q.draining = false;
                    return;
                }
                std::mem::take(&mut q.waiting)
            };
            // A panic inside rolled its transaction back (`WriteTx`) and dropped the
            // group's reply senders, so its callers hear of a failure; the queue goes on.
            let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                // A poisoned lock still guards a connection in a clean state (as above).
                let mut conn = self.conn.lock().unwrap_or_else(|e| e.into_inner());
                run_group(&mut conn, group);
            }));
        }
    }
}

/// Runs `group` in one transaction (a lone request in its own) and answers every request.
fn run_group(conn: &mut Connection, group: Vec<Request>) {
    let mut db = conn.db();
    if group.len() == 1 {
        for r in group {
            let answer = r.run_sqlite(&mut db);
            r.answer(answer);
        }
        return;
    }
    let mut answers = Vec::with_capacity(group.len());
    let committed = match WriteTx::begin(&mut db) {
        Err(e) => Err(GroupFailed::Sqlite(e)),
        Ok(mut tx) => {
            let mut whole = true;
            for r in &group {
                answers.push(r.run_sqlite(tx.db()));
                // After some I/O errors SQLite rolls the whole transaction back: what the
                // group wrote so far is gone, and the rest would run outside it.
                if !tx.db().in_transaction() {
                    whole = false;
                    break;
                }
            }
            if whole {
                tx.commit().map_err(GroupFailed::Sqlite)
            } else {
                Err(GroupFailed::RolledBack)
            }
        }
    };
    answer_group(group, answers, &committed, GroupFailed::error);
}

/// Answers every request of a group after its transaction: with its own answer once the
/// group committed; else with its own error if its part failed, and with the group's
/// (`lost_with`) if it only lost its writes with the group.
pub(super) fn answer_group<E>(
    group: Vec<Request>,
    answers: Vec<Result<ObservationsIngested, StoreError>>,
    committed: &Result<(), E>,
    lost_with: impl Fn(&E) -> StoreError,
) {
    let mut answers = answers.into_iter();
    for r in group {
        let answer = match (committed, answers.next()) {
            (Ok(()), Some(a)) => a,
            (Err(_), Some(Err(e))) => Err(e),
            (Err(e), _) => Err(lost_with(e)),
            (Ok(()), None) => Err(StoreError::Internal {
                what: "a request of the ingest group was not run".into(),
                source: None,
            }),
        };
        r.answer(answer);
    }
}

/// Why a group's transaction did not commit.
enum GroupFailed {
    Sqlite(SqliteFailure),
    /// SQLite rolled the transaction back by itself.
    RolledBack,
}

impl GroupFailed {
    /// The error every request of the group that lost its writes is answered with.
    fn error(&self) -> StoreError {
        match self {
            GroupFailed::Sqlite(e) => e.clone().into_store_error(),
            GroupFailed::RolledBack => StoreError::Internal {
                what: "the ingest group's transaction was rolled back by SQLite".into(),
                source: None,
            },
        }
    }
}

impl Request {
    /// Ends the request's announcement, then answers it (the caches drop what it changed
    /// before its caller can act on the answer).
    pub(super) fn answer(self, answer: Result<ObservationsIngested, StoreError>) {
        let Request {
            announced, reply, ..
        } = self;
        drop(announced);
        // A caller that stopped waiting is no error.
        let _ = reply.send(answer);
    }
}

#[cfg(test)]
mod tests {
    use super::super::sweeps::OBSERVATION_KIND;
    use super::super::{NewSnapshot, Pool, Store, StoreConfig, StoredChange};
    use super::*;
    use crate::app::persistence::{BatchModel, PairMemo, initial_stats};
    use std::time::Duration;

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

    /// Waits until the queue holds `waiting` requests and a thread is draining it.
    async fn queued(writer: &Writer, waiting: usize) {
        for _ in 0..2_000 {
            {
                let q = writer.queue.lock().unwrap();
                if q.draining && q.waiting.len() == waiting {
                    return;
                }
            }
            tokio::time::sleep(Duration::from_millis(1)).await;
        }
        panic!("the queue never held {waiting} requests");
    }

    /// A group whose COMMIT fails keeps none of its members' writes and answers each of
    /// them with an error; the request before it (its own transaction) stays stored, and
    /// the connection is clean for the next one. The COMMIT is made to fail by a deferred
    /// foreign key that a trigger breaks when a snapshot of one surface is stored: SQLite
    /// checks it only at COMMIT, after every member's savepoint was released.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_group_whose_commit_fails_keeps_nothing_and_answers_every_member() {
        let dir = tempfile::tempdir().unwrap();
        let url = format!("sqlite://{}?mode=rwc", dir.path().join("g.db").display());
        let store = Store::connect(&url, StoreConfig::default()).await.unwrap();
        let writer = store.writer.clone().expect("a file has its own writer");
        let surfaces = ["Table", "Shelf", "Poison"].map(String::from);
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
        let Pool::Sqlite(pool) = &store.pool else {
            unreachable!()
        };
        sqlx::raw_sql(
            "CREATE TABLE poison (environment_id INTEGER \
                 REFERENCES environments(id) DEFERRABLE INITIALLY DEFERRED); \
             CREATE TRIGGER poison_after_snapshot AFTER INSERT ON snapshots \
                 WHEN NEW.surface = 'Poison' BEGIN INSERT INTO poison VALUES (-1); END;",
        )
        .execute(pool)
        .await
        .unwrap();
        let model = Arc::new(BatchModel::new(7, env.id, Arc::new(PairMemo::default())));
        let post = |surface: &'static str, at: i64| {
            let (writer, env, model) = (writer.clone(), env.clone(), model.clone());
            let announced = store.changing(StoredChange::Snapshots(env.id));
            tokio::spawn(async move {
                let batch = [observation(surface, at)];
                writer
                    .ingest(&env, &batch, model, 0, 1_000 + at, announced)
                    .await
            })
        };
        const T: i64 = 1_600_000_000_000;

        // Hold the connection: the first request is taken alone and waits for it, the next
        // three queue up behind it and then run as one group.
        let (locked_tx, locked_rx) = std::sync::mpsc::channel();
        let (release_tx, release_rx) = std::sync::mpsc::channel::<()>();
        let holder = {
            let writer = writer.clone();
            std::thread::spawn(move || {
                let _held = writer.conn.lock().unwrap();
                locked_tx.send(()).unwrap();
                let _ = release_rx.recv();
            })
        };
        locked_rx.recv().unwrap();
        let first = post("Table", T);
        queued(&writer, 0).await;
        let group = [
            post("Shelf", T + 1),
            post("Poison", T + 2),
            post("Table", T + 3),
        ];
        queued(&writer, 3).await;
        release_tx.send(()).unwrap();
        holder.join().unwrap();

        let first = first.await.unwrap();
        assert_eq!(first.unwrap().created, vec![true]);
        for member in group {
            // The group's error (a broken foreign key reads as invalid input), for the
            // member that broke it and for the two that only lost their writes with it.
            let e = member.await.unwrap().unwrap_err();
            assert!(matches!(e, StoreError::Invalid(_)), "{e:?}");
        }
        let counts = store.counts().await.unwrap();
        assert_eq!(
            counts.snapshots, 1,
            "only the lone request's snapshot is stored"
        );
        let after = post("Shelf", T + 4).await.unwrap().unwrap();
        assert_eq!(
            after.created,
            vec![true],
            "the connection is clean afterwards"
        );
        assert_eq!(store.counts().await.unwrap().snapshots, 2);
    }
}
