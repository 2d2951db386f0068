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

/// A waiting request: its arguments, its announcement to the read caches (over once its
/// transaction committed or failed) and where its answer goes.
struct Request {
    env: EnvironmentRecord,
    batch: Vec<NewObservation>,
    model: Arc<dyn ObservationModel>,
    key_ttl_ms: i64,
    now: i64,
    announced: Changing,
    reply: oneshot::Sender<Result<ObservationsIngested, StoreError>>,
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
    async fn run(&self, conn: &mut sqlx::PgConnection) -> Result<ObservationsIngested, StoreError> {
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
        let answer = {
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
                    Err(answer)
                }
                None => {
                    running.insert(env.id, Vec::new());
                    Ok((model, announced))
                }
            }
        };
        let (model, announced) = match answer {
            Err(answer) => return answer.await.unwrap_or_else(|_| Err(lost())),
            Ok(own) => own,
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
                r.run(&mut conn).await
            }
            .await;
            answer_one(r, answer);
        }
        return;
    }
    let mut answers = Vec::with_capacity(group.len());
    let committed: Result<(), StoreError> = async {
        let mut tx = pool.begin().await?;
        for r in &group {
            answers.push(r.run(&mut tx).await);
        }
        tx.commit().await?;
        Ok(())
    }
    .await;
    let mut answers = answers.into_iter();
    for r in group {
        let answer = match (&committed, answers.next()) {
            (Ok(()), Some(a)) => a,
            // A request whose own part failed keeps its own error; the others lost their
            // writes with the group and get its error.
            (Err(_), Some(Err(e))) => Err(e),
            (Err(e), _) => Err(lost_with(e)),
            (Ok(()), None) => Err(lost()),
        };
        answer_one(r, answer);
    }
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

/// Ends the request's announcement, then answers it (the caches drop what it changed
/// before its caller can act on the answer).
fn answer_one(r: Request, answer: Result<ObservationsIngested, StoreError>) {
    let Request {
        announced, reply, ..
    } = r;
    drop(announced);
    // A caller that stopped waiting is no error.
    let _ = reply.send(answer);
}
