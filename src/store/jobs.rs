//! The job queue: retrains of a task's template, leased to workers.
//!
//! A job is `pending` until a worker claims it (`running`, with a lease `locked_until`);
//! a worker that dies lets its lease expire and another worker takes the job over. At most
//! one job of a task runs at a time.

use super::backend::{Backend, CLAIM_CANDIDATE_PEEK};
use super::error::conflict_on_unique;
use super::query::decode_all;
use super::{JobOutcome, JobRecord, Page, Store, StoreError, now_ms, with_pool};

const JOB_COLUMNS: &str = "id, kind, task_id, state, attempts, max_attempts, run_at, \
     locked_until, owner, last_error, progress, result, created_at, updated_at, finished_at";

#[derive(sqlx::FromRow)]
struct JobRow {
    id: i64,
    kind: String,
    task_id: i64,
    state: String,
    attempts: i64,
    max_attempts: i64,
    run_at: i64,
    locked_until: Option<i64>,
    owner: Option<String>,
    last_error: Option<String>,
    progress: Option<String>,
    result: Option<String>,
    created_at: i64,
    updated_at: i64,
    finished_at: Option<i64>,
}

impl TryFrom<JobRow> for JobRecord {
    type Error = StoreError;
    fn try_from(r: JobRow) -> Result<Self, StoreError> {
        Ok(JobRecord {
            id: r.id,
            kind: r.kind,
            task_id: r.task_id,
            state: r.state,
            attempts: r.attempts,
            max_attempts: r.max_attempts,
            run_at: r.run_at,
            locked_until: r.locked_until,
            owner: r.owner,
            last_error: r.last_error,
            progress: r.progress,
            result: r.result.map(|s| serde_json::from_str(&s)).transpose()?,
            created_at: r.created_at,
            updated_at: r.updated_at,
            finished_at: r.finished_at,
        })
    }
}

/// With `dedupe`, a pending job of the same kind and task absorbs the new one: its due time
/// moves to the new `run_at` (a trailing debounce), capped at `created_at + $7`.
fn enqueue_sql() -> String {
    format!(
        "INSERT INTO jobs (kind, task_id, state, attempts, max_attempts, run_at, dedupe_key, \
         created_at, updated_at) VALUES ($1, $2, 'pending', 0, $3, $4, $5, $6, $6) \
         ON CONFLICT (dedupe_key) DO UPDATE SET run_at = CASE \
         WHEN jobs.run_at >= excluded.run_at THEN jobs.run_at \
         WHEN excluded.run_at > jobs.created_at + $7 THEN \
         CASE WHEN jobs.run_at > jobs.created_at + $7 THEN jobs.run_at \
         ELSE jobs.created_at + $7 END \
         ELSE excluded.run_at END, updated_at = excluded.updated_at RETURNING {JOB_COLUMNS}"
    )
}

const GIVE_UP_EXPIRED: &str = "UPDATE jobs SET state = 'failed', owner = NULL, \
     locked_until = NULL, finished_at = $2, updated_at = $2, \
     last_error = COALESCE(last_error, 'the worker lease expired too many times') WHERE id = $1";
const TASK_BUSY: &str = "SELECT COUNT(*) FROM jobs WHERE task_id = $1 AND id <> $2 \
     AND state = 'running' AND locked_until >= $3";

impl Store {
    /// Queues a job due at `run_at`. With `dedupe`, a pending job of the same kind and task
    /// absorbs this one (and is returned): its due time moves to `run_at` (a trailing
    /// debounce), but never beyond `max_delay_ms` after the pending job was created.
    #[tracing::instrument(skip_all)]
    pub async fn enqueue_job(
        &self,
        kind: &str,
        task_id: i64,
        run_at: i64,
        max_attempts: i64,
        dedupe: bool,
        max_delay_ms: i64,
    ) -> Result<JobRecord, StoreError> {
        let now = now_ms();
        let key = dedupe.then(|| format!("{kind}:{task_id}"));
        let by_key = format!("SELECT {JOB_COLUMNS} FROM jobs WHERE dedupe_key = $1");
        let row: JobRow = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let row: Option<JobRow> = sqlx::query_as(sqlx::AssertSqlSafe(enqueue_sql()))
                .bind(kind)
                .bind(task_id)
                .bind(max_attempts)
                .bind(run_at)
                .bind(&key)
                .bind(now)
                .bind(max_delay_ms)
                .fetch_optional(&mut *tx)
                .await
                .map_err(|e| conflict_on_unique(e, || format!("task {task_id} does not exist")))?;
            let row = match row {
                Some(r) => r,
                None => {
                    sqlx::query_as(sqlx::AssertSqlSafe(by_key))
                        .bind(&key)
                        .fetch_one(&mut *tx)
                        .await?
                }
            };
            tx.commit().await?;
            row
        });
        row.try_into()
    }

    /// Claims the oldest due job (pending, or running with an expired lease) whose task has
    /// no other live running job, leasing it to `owner` until `now + lease_ms`.
    ///
    /// A plain read looks for a due job first, so an idle worker never takes SQLite's write
    /// lock; only when one is due does the claim open a write transaction (`BEGIN
    /// IMMEDIATE`, or `FOR UPDATE SKIP LOCKED` on PostgreSQL) and check again there.
    #[tracing::instrument(skip_all)]
    pub async fn claim_job(
        &self,
        owner: &str,
        now: i64,
        lease_ms: i64,
    ) -> Result<Option<JobRecord>, StoreError> {
        let claim = format!(
            "UPDATE jobs SET state = 'running', owner = $2, locked_until = $3, \
             attempts = attempts + 1, dedupe_key = NULL, updated_at = $4 \
             WHERE id = $1 RETURNING {JOB_COLUMNS}"
        );
        let row: Option<JobRow> = with_pool!(&self.pool, |p| {
            let due: Option<(i64, i64)> = sqlx::query_as(CLAIM_CANDIDATE_PEEK)
                .bind(now)
                .fetch_optional(p)
                .await?;
            if due.is_none() {
                return Ok(None);
            }
            let mut tx = p.begin_write().await?;
            let candidate: Option<(i64, i64)> = sqlx::query_as(p.claim_candidate_sql())
                .bind(now)
                .fetch_optional(&mut *tx)
                .await?;
            let Some((job_id, task_id)) = candidate else {
                tx.commit().await?;
                return Ok(None);
            };
            // Serialise claimers of one task, then make sure no other job of it runs.
            sqlx::query(p.lock_task_sql())
                .bind(task_id)
                .fetch_optional(&mut *tx)
                .await?;
            let busy: i64 = sqlx::query_scalar(TASK_BUSY)
                .bind(task_id)
                .bind(job_id)
                .bind(now)
                .fetch_one(&mut *tx)
                .await?;
            if busy > 0 {
                tx.commit().await?;
                return Ok(None);
            }
            let row: JobRow = sqlx::query_as(sqlx::AssertSqlSafe(claim))
                .bind(job_id)
                .bind(owner)
                .bind(now + lease_ms)
                .bind(now)
                .fetch_one(&mut *tx)
                .await?;
            if row.attempts > row.max_attempts {
                sqlx::query(GIVE_UP_EXPIRED)
                    .bind(job_id)
                    .bind(now)
                    .execute(&mut *tx)
                    .await?;
                tx.commit().await?;
                return Ok(None);
            }
            tx.commit().await?;
            Some(row)
        });
        row.map(JobRecord::try_from).transpose()
    }

    /// Extends the lease; false when `owner` no longer holds the job.
    #[tracing::instrument(skip_all)]
    pub async fn renew_lease(
        &self,
        job_id: i64,
        owner: &str,
        until: i64,
        progress: &str,
    ) -> Result<bool, StoreError> {
        const SQL: &str = "UPDATE jobs SET locked_until = $3, progress = $4, updated_at = $5 \
             WHERE id = $1 AND owner = $2 AND state = 'running'";
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let n = sqlx::query(SQL)
                .bind(job_id)
                .bind(owner)
                .bind(until)
                .bind(progress)
                .bind(now_ms())
                .execute(&mut *tx)
                .await?
                .rows_affected();
            tx.commit().await?;
            Ok(n == 1)
        })
    }

    /// Ends a job `owner` holds, writing the template version (if any) in the same
    /// transaction. False when the lease was lost: nothing is written.
    #[tracing::instrument(skip_all)]
    pub async fn finish_job(
        &self,
        job_id: i64,
        owner: &str,
        outcome: JobOutcome,
    ) -> Result<bool, StoreError> {
        let now = now_ms();
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let held: Option<(i64, i64)> = sqlx::query_as(
                "SELECT task_id, attempts FROM jobs \
                 WHERE id = $1 AND owner = $2 AND state = 'running'",
            )
            .bind(job_id)
            .bind(owner)
            .fetch_optional(&mut *tx)
            .await?;
            let Some((task_id, attempt)) = held else {
                tx.commit().await?;
                return Ok(false);
            };
            match outcome {
                JobOutcome::Succeeded {
                    mut result,
                    version,
                    started_at,
                } => {
                    if let Some(v) = version {
                        let next: i64 = sqlx::query_scalar(
                            "SELECT COALESCE(MAX(version), 0) + 1 FROM template_versions \
                             WHERE task_id = $1",
                        )
                        .bind(v.task_id)
                        .fetch_one(&mut *tx)
                        .await?;
                        sqlx::query(
                            "INSERT INTO template_versions (task_id, version, watermark, \
                             placements, code_version, etag, template, datasets, job_id, \
                             duration_ms, trained_at) \
                             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11)",
                        )
                        .bind(v.task_id)
                        .bind(next)
                        .bind(v.watermark)
                        .bind(v.placements)
                        .bind(&v.code_version)
                        .bind(&v.etag)
                        .bind(&v.template)
                        .bind(&v.datasets)
                        .bind(job_id)
                        .bind(v.duration_ms)
                        .bind(now)
                        .execute(&mut *tx)
                        .await?;
                        if let Some(o) = result.as_object_mut() {
                            o.insert("version".into(), serde_json::json!(next));
                        }
                    }
                    sqlx::query(
                        "INSERT INTO job_runs \
                         (job_id, task_id, owner, attempt, started_at, finished_at, outcome) \
                         VALUES ($1, $2, $3, $4, $5, $6, $7)",
                    )
                    .bind(job_id)
                    .bind(task_id)
                    .bind(owner)
                    .bind(attempt)
                    .bind(started_at)
                    .bind(now)
                    .bind(result.to_string())
                    .execute(&mut *tx)
                    .await?;
                    sqlx::query(
                        "UPDATE jobs SET state = 'succeeded', result = $2, finished_at = $3, \
                         updated_at = $3, locked_until = NULL WHERE id = $1",
                    )
                    .bind(job_id)
                    .bind(result.to_string())
                    .bind(now)
                    .execute(&mut *tx)
                    .await?;
                }
                JobOutcome::Failed {
                    error,
                    retry_at: Some(at),
                } => {
                    sqlx::query(
                        "UPDATE jobs SET state = 'pending', run_at = $2, owner = NULL, \
                         locked_until = NULL, last_error = $3, updated_at = $4 WHERE id = $1",
                    )
                    .bind(job_id)
                    .bind(at)
                    .bind(&error)
                    .bind(now)
                    .execute(&mut *tx)
                    .await?;
                }
                JobOutcome::Failed {
                    error,
                    retry_at: None,
                } => {
                    sqlx::query(
                        "UPDATE jobs SET state = 'failed', owner = NULL, locked_until = NULL, \
                         last_error = $2, finished_at = $3, updated_at = $3 WHERE id = $1",
                    )
                    .bind(job_id)
                    .bind(&error)
                    .bind(now)
                    .execute(&mut *tx)
                    .await?;
                }
            }
            // A new version (or none): the task's newest version is read again. The job's
            // state commits with the version, and whoever polls the job may read the
            // template the moment it sees `succeeded`, so the change is announced before
            // the commit and over after it.
            let announced = self.changing(super::StoredChange::Template(task_id));
            tx.commit().await?;
            drop(announced);
            Ok(true)
        })
    }

    #[tracing::instrument(skip_all)]
    pub async fn get_job(&self, id: i64) -> Result<JobRecord, StoreError> {
        let sql = format!("SELECT {JOB_COLUMNS} FROM jobs WHERE id = $1");
        self.fetch_record::<JobRow, _>(sql, id, "job").await
    }

    /// A page of a task's jobs, newest first, and how many there are.
    #[tracing::instrument(skip_all)]
    pub async fn list_jobs(
        &self,
        task_id: i64,
        page: Page,
    ) -> Result<(Vec<JobRecord>, i64), StoreError> {
        let sql = format!(
            "SELECT {JOB_COLUMNS} FROM jobs WHERE task_id = $1 ORDER BY id DESC LIMIT $2 OFFSET $3"
        );
        let (rows, total): (Vec<JobRow>, i64) = with_pool!(&self.pool, |p| {
            let rows = sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(task_id)
                .bind(page.limit)
                .bind(page.offset)
                .fetch_all(p)
                .await?;
            let total = sqlx::query_scalar("SELECT COUNT(*) FROM jobs WHERE task_id = $1")
                .bind(task_id)
                .fetch_one(p)
                .await?;
            (rows, total)
        });
        Ok((decode_all(rows)?, total))
    }

    /// Number of accepted trainings of a task (rows of `job_runs`).
    #[tracing::instrument(skip_all)]
    pub async fn count_job_runs(&self, task_id: i64) -> Result<i64, StoreError> {
        const SQL: &str = "SELECT COUNT(*) FROM job_runs WHERE task_id = $1";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_scalar(SQL).bind(task_id).fetch_one(p).await?)
        })
    }

    /// Makes a pending job due at `run_at` (no later than it was).
    #[tracing::instrument(skip_all)]
    pub async fn bring_forward(&self, job_id: i64, run_at: i64) -> Result<JobRecord, StoreError> {
        const SQL: &str =
            "UPDATE jobs SET run_at = $2 WHERE id = $1 AND state = 'pending' AND run_at > $2";
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(SQL)
                .bind(job_id)
                .bind(run_at)
                .execute(&mut *tx)
                .await?;
            tx.commit().await?;
        });
        self.get_job(job_id).await
    }
}
