//! The crowd: sessions, their placements, and bulk import of finished sessions (thesis
//! §5.3.1: the arrangements people make are the training data of Ch. 5–6).

use super::backend::Backend;
use super::error::{conflict_on_unique, not_found};
use super::{
    ImportOutcome, ImportSession, NewPlacement, PlacementRecord, SessionRecord, Store, StoreError,
    TaskPlacement, TaskWatermark, now_ms, with_pool,
};
use spat_core::geometry::Pose;

const SESSION_COLUMNS: &str = "id, task_id, configuration_id, token_hash, source, external_id, \
     created_at, completed_at, completion_code";
const PLACEMENT_COLUMNS: &str =
    "p.id, p.session_id, p.task_id, p.item, p.surface, p.x, p.y, p.theta, p.seq, p.created_at";
const INSERT_PLACEMENT: &str = "INSERT INTO placements \
     (session_id, task_id, item, surface, x, y, theta, seq, created_at) \
     VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9) RETURNING id";

/// Binds the parameters of [`INSERT_PLACEMENT`] to `query`.
macro_rules! bind_placement {
    ($query:expr, $session_id:expr, $task_id:expr, $placement:expr, $now:expr) => {
        $query
            .bind($session_id)
            .bind($task_id)
            .bind(&$placement.item)
            .bind(&$placement.surface)
            .bind($placement.pose.x)
            .bind($placement.pose.y)
            .bind($placement.pose.theta)
            .bind($placement.seq)
            .bind($now)
    };
}

#[derive(sqlx::FromRow)]
struct PlacementRow {
    id: i64,
    session_id: i64,
    task_id: i64,
    item: String,
    surface: String,
    x: f64,
    y: f64,
    theta: f64,
    seq: i64,
    created_at: i64,
}

impl From<PlacementRow> for PlacementRecord {
    fn from(r: PlacementRow) -> Self {
        PlacementRecord {
            id: r.id,
            session_id: r.session_id,
            task_id: r.task_id,
            item: r.item,
            surface: r.surface,
            pose: Pose {
                x: r.x,
                y: r.y,
                theta: r.theta,
            },
            seq: r.seq,
            created_at: r.created_at,
        }
    }
}

#[derive(sqlx::FromRow)]
struct TaskPlacementRow {
    #[sqlx(flatten)]
    placement: PlacementRow,
    configuration_id: i64,
}

impl Store {
    /// Opens a crowd session of a task shown `configuration_id`.
    #[tracing::instrument(skip_all)]
    pub async fn create_session(
        &self,
        task_id: i64,
        configuration_id: i64,
        token_hash: &str,
    ) -> Result<SessionRecord, StoreError> {
        let now = now_ms();
        let id: i64 = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let id = sqlx::query_scalar(
                "INSERT INTO crowd_sessions \
                 (task_id, configuration_id, token_hash, source, created_at) \
                 VALUES ($1, $2, $3, 'crowd', $4) RETURNING id",
            )
            .bind(task_id)
            .bind(configuration_id)
            .bind(token_hash)
            .bind(now)
            .fetch_one(&mut *tx)
            .await
            .map_err(|e| conflict_on_unique(e, || "session exists".into()))?;
            tx.commit().await?;
            id
        });
        Ok(SessionRecord {
            id,
            task_id,
            configuration_id,
            token_hash: token_hash.to_string(),
            source: "crowd".into(),
            external_id: None,
            created_at: now,
            completed_at: None,
            completion_code: None,
        })
    }

    #[tracing::instrument(skip_all)]
    pub async fn get_session(&self, id: i64) -> Result<SessionRecord, StoreError> {
        let sql = format!("SELECT {SESSION_COLUMNS} FROM crowd_sessions WHERE id = $1");
        let row: Option<SessionRecord> = self.fetch_by_id(sql, id).await?;
        row.ok_or_else(|| not_found("session", id))
    }

    /// Stores a placement, idempotent on (session, seq): a retry with the same content
    /// returns the stored row and `false`; different content under a used seq is a conflict.
    /// `max_of_item` caps how many placements of this item the session may hold.
    #[tracing::instrument(skip_all)]
    pub async fn insert_placement(
        &self,
        session_id: i64,
        placement: &NewPlacement,
        max_of_item: i64,
    ) -> Result<(PlacementRecord, bool), StoreError> {
        let new = placement;
        let now = now_ms();
        let by_seq = format!(
            "SELECT {PLACEMENT_COLUMNS} FROM placements p WHERE p.session_id = $1 AND p.seq = $2"
        );
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let session: Option<(i64, Option<i64>)> =
                sqlx::query_as("SELECT task_id, completed_at FROM crowd_sessions WHERE id = $1")
                    .bind(session_id)
                    .fetch_optional(&mut *tx)
                    .await?;
            let (task_id, completed_at) =
                session.ok_or_else(|| not_found("session", session_id))?;
            let existing: Option<PlacementRow> = sqlx::query_as(sqlx::AssertSqlSafe(by_seq))
                .bind(session_id)
                .bind(new.seq)
                .fetch_optional(&mut *tx)
                .await?;
            if let Some(existing) = existing {
                tx.commit().await?;
                let existing = PlacementRecord::from(existing);
                let same = existing.item == new.item
                    && existing.surface == new.surface
                    && existing.pose == new.pose;
                if same {
                    return Ok((existing, false));
                }
                return Err(StoreError::Conflict(format!(
                    "sequence number {} of this session already holds a different placement",
                    new.seq
                )));
            }
            if completed_at.is_some() {
                return Err(StoreError::Conflict(
                    "the session is already complete".into(),
                ));
            }
            let placed: i64 = sqlx::query_scalar(
                "SELECT COUNT(*) FROM placements WHERE session_id = $1 AND item = $2",
            )
            .bind(session_id)
            .bind(&new.item)
            .fetch_one(&mut *tx)
            .await?;
            if placed >= max_of_item {
                return Err(StoreError::Conflict(format!(
                    "all {max_of_item} of item {:?} are already placed in this session",
                    new.item
                )));
            }
            let insert = sqlx::query_scalar(INSERT_PLACEMENT);
            let id: i64 = bind_placement!(insert, session_id, task_id, new, now)
                .fetch_one(&mut *tx)
                .await
                .map_err(|e| conflict_on_unique(e, || "sequence number already used".into()))?;
            tx.commit().await?;
            let record = PlacementRecord {
                id,
                session_id,
                task_id,
                item: new.item.clone(),
                surface: new.surface.clone(),
                pose: new.pose,
                seq: new.seq,
                created_at: now,
            };
            Ok((record, true))
        })
    }

    /// A session's placements in sequence order.
    #[tracing::instrument(skip_all)]
    pub async fn session_placements(
        &self,
        session_id: i64,
    ) -> Result<Vec<PlacementRecord>, StoreError> {
        let sql = format!(
            "SELECT {PLACEMENT_COLUMNS} FROM placements p WHERE p.session_id = $1 ORDER BY p.seq"
        );
        let rows: Vec<PlacementRow> = with_pool!(&self.pool, |p| {
            sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(session_id)
                .fetch_all(p)
                .await?
        });
        Ok(rows.into_iter().map(PlacementRecord::from).collect())
    }

    /// Marks a session complete with `code`; completing twice returns the first code.
    #[tracing::instrument(skip_all)]
    pub async fn complete_session(
        &self,
        session_id: i64,
        code: &str,
    ) -> Result<SessionRecord, StoreError> {
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            sqlx::query(
                "UPDATE crowd_sessions SET completed_at = $2, completion_code = $3 \
                 WHERE id = $1 AND completed_at IS NULL",
            )
            .bind(session_id)
            .bind(now_ms())
            .bind(code)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
        });
        self.get_session(session_id).await
    }

    /// Every placement of a task with its session's configuration id, in id order.
    #[tracing::instrument(skip_all)]
    pub async fn task_placements(&self, task_id: i64) -> Result<Vec<TaskPlacement>, StoreError> {
        let sql = format!(
            "SELECT {PLACEMENT_COLUMNS}, s.configuration_id FROM placements p \
             JOIN crowd_sessions s ON s.id = p.session_id WHERE p.task_id = $1 ORDER BY p.id"
        );
        let rows: Vec<TaskPlacementRow> = with_pool!(&self.pool, |p| {
            sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(task_id)
                .fetch_all(p)
                .await?
        });
        Ok(rows
            .into_iter()
            .map(|r| TaskPlacement {
                placement: r.placement.into(),
                configuration_id: r.configuration_id,
            })
            .collect())
    }

    /// How many placements a task has and the largest id: the watermark a training
    /// records.
    #[tracing::instrument(skip_all)]
    pub async fn task_watermark(&self, task_id: i64) -> Result<TaskWatermark, StoreError> {
        const SQL: &str = "SELECT COUNT(*), MAX(id) FROM placements WHERE task_id = $1";
        let (placements, max): (i64, Option<i64>) = with_pool!(&self.pool, |p| {
            sqlx::query_as(SQL).bind(task_id).fetch_one(p).await?
        });
        Ok(TaskWatermark {
            placements,
            max_placement_id: max.unwrap_or(0),
        })
    }

    /// Stores all sessions and placements or none. With an idempotency key (the stored,
    /// caller-scoped key and the request's fingerprint), a key remembered from an import
    /// at or after `forget_before` (epoch ms) returns that import's outcome (`replayed`)
    /// when the fingerprints match, and `None` (the key names another request) when they
    /// do not; an older one is forgotten and the import proceeds as new. Key and
    /// fingerprint are written in the import's transaction.
    #[tracing::instrument(skip_all)]
    pub async fn import(
        &self,
        task_id: i64,
        sessions: &[ImportSession],
        idempotency: Option<(&str, &str)>,
        forget_before: i64,
    ) -> Result<Option<ImportOutcome>, StoreError> {
        let now = now_ms();
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            if let Some((key, fingerprint)) = idempotency {
                let prior: Option<(i64, i64, i64, i64, Option<String>)> = sqlx::query_as(
                    "SELECT task_id, sessions, placements, created_at, fingerprint FROM imports \
                     WHERE idempotency_key = $1",
                )
                .bind(key)
                .fetch_optional(&mut *tx)
                .await?;
                match prior {
                    Some((_, _, _, created_at, _)) if created_at < forget_before => {
                        sqlx::query("DELETE FROM imports WHERE idempotency_key = $1")
                            .bind(key)
                            .execute(&mut *tx)
                            .await?;
                    }
                    Some((prior_task, sessions, placements, _, prior_fp)) => {
                        tx.commit().await?;
                        if prior_task != task_id || prior_fp.as_deref() != Some(fingerprint) {
                            return Ok(None);
                        }
                        return Ok(Some(ImportOutcome {
                            task_id,
                            sessions,
                            placements,
                            replayed: true,
                        }));
                    }
                    None => {}
                }
            }
            let mut placements = 0i64;
            for s in sessions {
                let sid: i64 = sqlx::query_scalar(
                    "INSERT INTO crowd_sessions (task_id, configuration_id, token_hash, source, \
                     external_id, created_at, completed_at) \
                     VALUES ($1, $2, '', 'import', $3, $4, $4) RETURNING id",
                )
                .bind(task_id)
                .bind(s.configuration_id)
                .bind(&s.external_id)
                .bind(now)
                .fetch_one(&mut *tx)
                .await
                .map_err(|e| {
                    conflict_on_unique(e, || {
                        format!(
                            "session {:?} was already imported for this task",
                            s.external_id
                        )
                    })
                })?;
                for pl in &s.placements {
                    let insert = sqlx::query_scalar(INSERT_PLACEMENT);
                    let _: i64 = bind_placement!(insert, sid, task_id, pl, now)
                        .fetch_one(&mut *tx)
                        .await
                        .map_err(|e| {
                            conflict_on_unique(e, || {
                                format!("sequence number {} repeats in a session", pl.seq)
                            })
                        })?;
                    placements += 1;
                }
            }
            if let Some((key, fingerprint)) = idempotency {
                sqlx::query(
                    "INSERT INTO imports \
                     (idempotency_key, task_id, sessions, placements, created_at, fingerprint) \
                     VALUES ($1, $2, $3, $4, $5, $6)",
                )
                .bind(key)
                .bind(task_id)
                .bind(sessions.len() as i64)
                .bind(placements)
                .bind(now)
                .bind(fingerprint)
                .execute(&mut *tx)
                .await
                .map_err(|e| {
                    conflict_on_unique(e, || {
                        "an import with this Idempotency-Key is in progress; retry".into()
                    })
                })?;
            }
            tx.commit().await?;
            Ok(Some(ImportOutcome {
                task_id,
                sessions: sessions.len() as i64,
                placements,
                replayed: false,
            }))
        })
    }
}
