//! The SQL behind [`Store`](super::Store), written once and expanded for both backends.
//!
//! The statements use `$n` placeholders, which SQLite and PostgreSQL both accept, and only
//! syntax the two share (`RETURNING`, `ON CONFLICT`). What differs — how a write transaction
//! starts — is the backend type's own `write_tx`.

use super::StoreError;

/// Maps a unique-constraint violation to a conflict naming `what`.
pub(super) fn conflict_on_unique(e: sqlx::Error, what: impl FnOnce() -> String) -> StoreError {
    match &e {
        sqlx::Error::Database(d) if d.is_unique_violation() => StoreError::Conflict(what()),
        sqlx::Error::Database(d) if d.is_foreign_key_violation() => {
            StoreError::Invalid("a referenced record does not exist".into())
        }
        _ => StoreError::Db(e),
    }
}

pub(super) fn not_found(what: &str, id: impl std::fmt::Display) -> StoreError {
    StoreError::NotFound(format!("{what} {id}"))
}

macro_rules! impl_store {
    ($ty:ty, $backend:literal, $conn:ty) => {
        impl $crate::store::Store for $ty {
            fn backend(&self) -> &'static str {
                $backend
            }

            fn ping(&self) -> BoxFut<'_, ()> {
                Box::pin(async move {
                    sqlx::query("SELECT 1").execute(&self.pool).await?;
                    Ok(())
                })
            }

            fn counts(&self) -> BoxFut<'_, Counts> {
                Box::pin(async move {
                    let row: (i64, i64, i64, i64, i64, i64) = sqlx::query_as(
                        "SELECT (SELECT COUNT(*) FROM worlds), (SELECT COUNT(*) FROM tasks), \
                         (SELECT COUNT(*) FROM crowd_sessions), (SELECT COUNT(*) FROM placements), \
                         (SELECT COUNT(*) FROM environments), (SELECT COUNT(*) FROM snapshots)",
                    )
                    .fetch_one(&self.pool)
                    .await?;
                    Ok(Counts {
                        worlds: row.0,
                        tasks: row.1,
                        sessions: row.2,
                        placements: row.3,
                        environments: row.4,
                        snapshots: row.5,
                    })
                })
            }

            fn get_setting<'a>(&'a self, key: &'a str) -> BoxFut<'a, Option<String>> {
                Box::pin(async move {
                    Ok(sqlx::query_scalar("SELECT value FROM settings WHERE key = $1")
                        .bind(key)
                        .fetch_optional(&self.pool)
                        .await?)
                })
            }

            fn init_setting<'a>(&'a self, key: &'a str, value: &'a str) -> BoxFut<'a, String> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    sqlx::query("INSERT INTO settings (key, value) VALUES ($1, $2) ON CONFLICT (key) DO NOTHING")
                        .bind(key)
                        .bind(value)
                        .execute(&mut *tx)
                        .await?;
                    let v: String = sqlx::query_scalar("SELECT value FROM settings WHERE key = $1")
                        .bind(key)
                        .fetch_one(&mut *tx)
                        .await?;
                    tx.commit().await?;
                    Ok(v)
                })
            }

            fn create_world<'a>(
                &'a self,
                name: &'a str,
                description: &'a str,
                configurations: &'a [(String, Layout)],
            ) -> BoxFut<'a, WorldRecord> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO worlds (name, description, created_at) VALUES ($1, $2, $3) RETURNING id",
                    )
                    .bind(name)
                    .bind(description)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || format!("a world named {name:?} exists")))?;
                    let mut summaries = Vec::with_capacity(configurations.len());
                    for (cname, layout) in configurations {
                        let cid: i64 = sqlx::query_scalar(
                            "INSERT INTO world_configurations (world_id, name, layout, created_at) \
                             VALUES ($1, $2, $3, $4) RETURNING id",
                        )
                        .bind(id)
                        .bind(cname)
                        .bind(serde_json::to_string(layout)?)
                        .bind(now)
                        .fetch_one(&mut *tx)
                        .await
                        .map_err(|e| {
                            conflict_on_unique(e, || format!("configuration name {cname:?} is used twice"))
                        })?;
                        summaries.push(ConfigurationSummary { id: cid, name: cname.clone() });
                    }
                    tx.commit().await?;
                    Ok(WorldRecord {
                        id,
                        name: name.to_string(),
                        description: description.to_string(),
                        created_at: now,
                        configurations: summaries,
                    })
                })
            }

            fn get_world(&self, id: i64) -> BoxFut<'_, WorldRecord> {
                Box::pin(async move {
                    let row: Option<(i64, String, String, i64)> = sqlx::query_as(
                        "SELECT id, name, description, created_at FROM worlds WHERE id = $1",
                    )
                    .bind(id)
                    .fetch_optional(&self.pool)
                    .await?;
                    let (id, name, description, created_at) = row.ok_or_else(|| not_found("world", id))?;
                    let configurations = self.configuration_summaries(id).await?;
                    Ok(WorldRecord { id, name, description, created_at, configurations })
                })
            }

            fn list_worlds(&self, page: Page) -> BoxFut<'_, (Vec<WorldRecord>, i64)> {
                Box::pin(async move {
                    let rows: Vec<(i64, String, String, i64)> = sqlx::query_as(
                        "SELECT id, name, description, created_at FROM worlds ORDER BY id LIMIT $1 OFFSET $2",
                    )
                    .bind(page.limit)
                    .bind(page.offset)
                    .fetch_all(&self.pool)
                    .await?;
                    let total: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM worlds")
                        .fetch_one(&self.pool)
                        .await?;
                    let mut out = Vec::with_capacity(rows.len());
                    for (id, name, description, created_at) in rows {
                        let configurations = self.configuration_summaries(id).await?;
                        out.push(WorldRecord { id, name, description, created_at, configurations });
                    }
                    Ok((out, total))
                })
            }

            fn delete_world(&self, id: i64) -> BoxFut<'_, ()> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    let n = sqlx::query("DELETE FROM worlds WHERE id = $1")
                        .bind(id)
                        .execute(&mut *tx)
                        .await?
                        .rows_affected();
                    tx.commit().await?;
                    if n == 0 {
                        return Err(not_found("world", id));
                    }
                    Ok(())
                })
            }

            fn add_configuration<'a>(
                &'a self,
                world_id: i64,
                name: &'a str,
                layout: &'a Layout,
            ) -> BoxFut<'a, ConfigurationRecord> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    let exists: Option<i64> = sqlx::query_scalar("SELECT id FROM worlds WHERE id = $1")
                        .bind(world_id)
                        .fetch_optional(&mut *tx)
                        .await?;
                    exists.ok_or_else(|| not_found("world", world_id))?;
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO world_configurations (world_id, name, layout, created_at) \
                         VALUES ($1, $2, $3, $4) RETURNING id",
                    )
                    .bind(world_id)
                    .bind(name)
                    .bind(serde_json::to_string(layout)?)
                    .bind(now_ms())
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || format!("configuration {name:?} exists in this world")))?;
                    tx.commit().await?;
                    Ok(ConfigurationRecord { id, world_id, name: name.to_string(), layout: layout.clone() })
                })
            }

            fn get_configuration(&self, id: i64) -> BoxFut<'_, ConfigurationRecord> {
                Box::pin(async move {
                    let row: Option<(i64, i64, String, String)> = sqlx::query_as(
                        "SELECT id, world_id, name, layout FROM world_configurations WHERE id = $1",
                    )
                    .bind(id)
                    .fetch_optional(&self.pool)
                    .await?;
                    let (id, world_id, name, layout) = row.ok_or_else(|| not_found("configuration", id))?;
                    Ok(ConfigurationRecord { id, world_id, name, layout: serde_json::from_str(&layout)? })
                })
            }

            fn list_configurations(&self, world_id: i64) -> BoxFut<'_, Vec<ConfigurationRecord>> {
                Box::pin(async move {
                    let rows: Vec<(i64, i64, String, String)> = sqlx::query_as(
                        "SELECT id, world_id, name, layout FROM world_configurations WHERE world_id = $1 ORDER BY id",
                    )
                    .bind(world_id)
                    .fetch_all(&self.pool)
                    .await?;
                    rows.into_iter()
                        .map(|(id, world_id, name, layout)| {
                            Ok(ConfigurationRecord { id, world_id, name, layout: serde_json::from_str(&layout)? })
                        })
                        .collect()
                })
            }

            fn create_item<'a>(&'a self, name: &'a str, footprint: Footprint) -> BoxFut<'a, ItemRecord> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO items (name, width, depth, created_at) VALUES ($1, $2, $3, $4) RETURNING id",
                    )
                    .bind(name)
                    .bind(footprint.width)
                    .bind(footprint.depth)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || format!("an item named {name:?} exists")))?;
                    tx.commit().await?;
                    Ok(ItemRecord { id, name: name.to_string(), footprint, created_at: now })
                })
            }

            fn list_items(&self, page: Page) -> BoxFut<'_, (Vec<ItemRecord>, i64)> {
                Box::pin(async move {
                    let rows: Vec<(i64, String, f64, f64, i64)> = sqlx::query_as(
                        "SELECT id, name, width, depth, created_at FROM items ORDER BY id LIMIT $1 OFFSET $2",
                    )
                    .bind(page.limit)
                    .bind(page.offset)
                    .fetch_all(&self.pool)
                    .await?;
                    let total: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM items").fetch_one(&self.pool).await?;
                    Ok((
                        rows.into_iter()
                            .map(|(id, name, width, depth, created_at)| ItemRecord {
                                id,
                                name,
                                footprint: Footprint { width, depth },
                                created_at,
                            })
                            .collect(),
                        total,
                    ))
                })
            }

            fn get_item<'a>(&'a self, name: &'a str) -> BoxFut<'a, ItemRecord> {
                Box::pin(async move {
                    let row: Option<(i64, String, f64, f64, i64)> = sqlx::query_as(
                        "SELECT id, name, width, depth, created_at FROM items WHERE name = $1",
                    )
                    .bind(name)
                    .fetch_optional(&self.pool)
                    .await?;
                    let (id, name, width, depth, created_at) = row.ok_or_else(|| not_found("item", name))?;
                    Ok(ItemRecord { id, name, footprint: Footprint { width, depth }, created_at })
                })
            }

            fn create_task<'a>(
                &'a self,
                name: &'a str,
                description: &'a str,
                world_id: i64,
                items: &'a [TaskItem],
            ) -> BoxFut<'a, TaskRecord> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    let exists: Option<i64> = sqlx::query_scalar("SELECT id FROM worlds WHERE id = $1")
                        .bind(world_id)
                        .fetch_optional(&mut *tx)
                        .await?;
                    exists.ok_or_else(|| not_found("world", world_id))?;
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO tasks (name, description, world_id, items, created_at) \
                         VALUES ($1, $2, $3, $4, $5) RETURNING id",
                    )
                    .bind(name)
                    .bind(description)
                    .bind(world_id)
                    .bind(serde_json::to_string(items)?)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || format!("a task named {name:?} exists")))?;
                    tx.commit().await?;
                    Ok(TaskRecord {
                        id,
                        name: name.to_string(),
                        description: description.to_string(),
                        world_id,
                        items: items.to_vec(),
                        created_at: now,
                    })
                })
            }

            fn get_task(&self, id: i64) -> BoxFut<'_, TaskRecord> {
                Box::pin(async move {
                    let row: Option<(i64, String, String, i64, String, i64)> = sqlx::query_as(
                        "SELECT id, name, description, world_id, items, created_at FROM tasks WHERE id = $1",
                    )
                    .bind(id)
                    .fetch_optional(&self.pool)
                    .await?;
                    let (id, name, description, world_id, items, created_at) =
                        row.ok_or_else(|| not_found("task", id))?;
                    Ok(TaskRecord { id, name, description, world_id, items: serde_json::from_str(&items)?, created_at })
                })
            }

            fn list_tasks(&self, page: Page) -> BoxFut<'_, (Vec<TaskRecord>, i64)> {
                Box::pin(async move {
                    let rows: Vec<(i64, String, String, i64, String, i64)> = sqlx::query_as(
                        "SELECT id, name, description, world_id, items, created_at FROM tasks ORDER BY id LIMIT $1 OFFSET $2",
                    )
                    .bind(page.limit)
                    .bind(page.offset)
                    .fetch_all(&self.pool)
                    .await?;
                    let total: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM tasks").fetch_one(&self.pool).await?;
                    let tasks = rows
                        .into_iter()
                        .map(|(id, name, description, world_id, items, created_at)| {
                            Ok(TaskRecord { id, name, description, world_id, items: serde_json::from_str(&items)?, created_at })
                        })
                        .collect::<Result<Vec<_>, StoreError>>()?;
                    Ok((tasks, total))
                })
            }

            fn delete_task(&self, id: i64) -> BoxFut<'_, ()> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    let n = sqlx::query("DELETE FROM tasks WHERE id = $1")
                        .bind(id)
                        .execute(&mut *tx)
                        .await?
                        .rows_affected();
                    tx.commit().await?;
                    if n == 0 {
                        return Err(not_found("task", id));
                    }
                    Ok(())
                })
            }

            fn task_counts(&self, task_id: i64) -> BoxFut<'_, (i64, i64, i64)> {
                Box::pin(async move {
                    Ok(sqlx::query_as(
                        "SELECT (SELECT COUNT(*) FROM crowd_sessions WHERE task_id = $1), \
                         (SELECT COUNT(*) FROM crowd_sessions WHERE task_id = $1 AND completed_at IS NOT NULL), \
                         (SELECT COUNT(*) FROM placements WHERE task_id = $1)",
                    )
                    .bind(task_id)
                    .fetch_one(&self.pool)
                    .await?)
                })
            }

            fn create_session<'a>(
                &'a self,
                task_id: i64,
                configuration_id: i64,
                token_hash: &'a str,
            ) -> BoxFut<'a, SessionRecord> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO crowd_sessions (task_id, configuration_id, token_hash, source, created_at) \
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
                })
            }

            fn get_session(&self, id: i64) -> BoxFut<'_, SessionRecord> {
                Box::pin(async move {
                    #[allow(clippy::type_complexity)]
                    let row: Option<(i64, i64, i64, String, String, Option<String>, i64, Option<i64>, Option<String>)> =
                        sqlx::query_as(
                            "SELECT id, task_id, configuration_id, token_hash, source, external_id, created_at, \
                             completed_at, completion_code FROM crowd_sessions WHERE id = $1",
                        )
                        .bind(id)
                        .fetch_optional(&self.pool)
                        .await?;
                    let r = row.ok_or_else(|| not_found("session", id))?;
                    Ok(SessionRecord {
                        id: r.0,
                        task_id: r.1,
                        configuration_id: r.2,
                        token_hash: r.3,
                        source: r.4,
                        external_id: r.5,
                        created_at: r.6,
                        completed_at: r.7,
                        completion_code: r.8,
                    })
                })
            }

            fn insert_placement<'a>(
                &'a self,
                session_id: i64,
                p: &'a NewPlacement,
                max_of_item: i64,
            ) -> BoxFut<'a, (PlacementRecord, bool)> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    let session: Option<(i64, Option<i64>)> =
                        sqlx::query_as("SELECT task_id, completed_at FROM crowd_sessions WHERE id = $1")
                            .bind(session_id)
                            .fetch_optional(&mut *tx)
                            .await?;
                    let (task_id, completed_at) = session.ok_or_else(|| not_found("session", session_id))?;
                    if let Some(existing) = Self::placement_by_seq(&mut *tx, session_id, p.seq).await? {
                        tx.commit().await?;
                        let same = existing.item == p.item
                            && existing.surface == p.surface
                            && existing.pose == p.pose;
                        if same {
                            return Ok((existing, false));
                        }
                        return Err(StoreError::Conflict(format!(
                            "sequence number {} of this session already holds a different placement",
                            p.seq
                        )));
                    }
                    if completed_at.is_some() {
                        return Err(StoreError::Conflict("the session is already complete".into()));
                    }
                    let placed: i64 = sqlx::query_scalar(
                        "SELECT COUNT(*) FROM placements WHERE session_id = $1 AND item = $2",
                    )
                    .bind(session_id)
                    .bind(&p.item)
                    .fetch_one(&mut *tx)
                    .await?;
                    if placed >= max_of_item {
                        return Err(StoreError::Conflict(format!(
                            "all {max_of_item} of item {:?} are already placed in this session",
                            p.item
                        )));
                    }
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO placements (session_id, task_id, item, surface, x, y, theta, seq, created_at) \
                         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9) RETURNING id",
                    )
                    .bind(session_id)
                    .bind(task_id)
                    .bind(&p.item)
                    .bind(&p.surface)
                    .bind(p.pose.x)
                    .bind(p.pose.y)
                    .bind(p.pose.theta)
                    .bind(p.seq)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || "sequence number already used".into()))?;
                    tx.commit().await?;
                    Ok((
                        PlacementRecord {
                            id,
                            session_id,
                            task_id,
                            item: p.item.clone(),
                            surface: p.surface.clone(),
                            pose: p.pose,
                            seq: p.seq,
                            created_at: now,
                        },
                        true,
                    ))
                })
            }

            fn session_placements(&self, session_id: i64) -> BoxFut<'_, Vec<PlacementRecord>> {
                Box::pin(async move {
                    let rows: Vec<PlacementRow> = sqlx::query_as(
                        "SELECT id, session_id, task_id, item, surface, x, y, theta, seq, created_at \
                         FROM placements WHERE session_id = $1 ORDER BY seq",
                    )
                    .bind(session_id)
                    .fetch_all(&self.pool)
                    .await?;
                    Ok(rows.into_iter().map(placement_from_row).collect())
                })
            }

            fn complete_session<'a>(&'a self, session_id: i64, code: &'a str) -> BoxFut<'a, SessionRecord> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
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
                    self.get_session(session_id).await
                })
            }

            fn task_placements(&self, task_id: i64) -> BoxFut<'_, Vec<(PlacementRecord, i64)>> {
                Box::pin(async move {
                    let rows: Vec<(i64, i64, i64, String, String, f64, f64, f64, i64, i64, i64)> = sqlx::query_as(
                        "SELECT p.id, p.session_id, p.task_id, p.item, p.surface, p.x, p.y, p.theta, p.seq, \
                         p.created_at, s.configuration_id FROM placements p \
                         JOIN crowd_sessions s ON s.id = p.session_id WHERE p.task_id = $1 ORDER BY p.id",
                    )
                    .bind(task_id)
                    .fetch_all(&self.pool)
                    .await?;
                    Ok(rows
                        .into_iter()
                        .map(|r| {
                            let cfg = r.10;
                            (placement_from_row((r.0, r.1, r.2, r.3, r.4, r.5, r.6, r.7, r.8, r.9)), cfg)
                        })
                        .collect())
                })
            }

            fn import<'a>(
                &'a self,
                task_id: i64,
                sessions: &'a [ImportSession],
                idempotency_key: Option<&'a str>,
            ) -> BoxFut<'a, ImportOutcome> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    if let Some(key) = idempotency_key {
                        let prior: Option<(i64, i64, i64)> = sqlx::query_as(
                            "SELECT task_id, sessions, placements FROM imports WHERE idempotency_key = $1",
                        )
                        .bind(key)
                        .fetch_optional(&mut *tx)
                        .await?;
                        if let Some((t, s, p)) = prior {
                            tx.commit().await?;
                            if t != task_id {
                                return Err(StoreError::Conflict(
                                    "this idempotency key was used for another task".into(),
                                ));
                            }
                            return Ok(ImportOutcome { task_id, sessions: s, placements: p, replayed: true });
                        }
                    }
                    let mut placements = 0i64;
                    for s in sessions {
                        let sid: i64 = sqlx::query_scalar(
                            "INSERT INTO crowd_sessions (task_id, configuration_id, token_hash, source, external_id, \
                             created_at, completed_at) VALUES ($1, $2, '', 'import', $3, $4, $4) RETURNING id",
                        )
                        .bind(task_id)
                        .bind(s.configuration_id)
                        .bind(&s.external_id)
                        .bind(now)
                        .fetch_one(&mut *tx)
                        .await
                        .map_err(|e| {
                            conflict_on_unique(e, || {
                                format!("session {:?} was already imported for this task", s.external_id)
                            })
                        })?;
                        for p in &s.placements {
                            sqlx::query(
                                "INSERT INTO placements (session_id, task_id, item, surface, x, y, theta, seq, created_at) \
                                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9)",
                            )
                            .bind(sid)
                            .bind(task_id)
                            .bind(&p.item)
                            .bind(&p.surface)
                            .bind(p.pose.x)
                            .bind(p.pose.y)
                            .bind(p.pose.theta)
                            .bind(p.seq)
                            .bind(now)
                            .execute(&mut *tx)
                            .await
                            .map_err(|e| conflict_on_unique(e, || format!("sequence number {} repeats in a session", p.seq)))?;
                            placements += 1;
                        }
                    }
                    if let Some(key) = idempotency_key {
                        sqlx::query(
                            "INSERT INTO imports (idempotency_key, task_id, sessions, placements, created_at) \
                             VALUES ($1, $2, $3, $4, $5)",
                        )
                        .bind(key)
                        .bind(task_id)
                        .bind(sessions.len() as i64)
                        .bind(placements)
                        .bind(now)
                        .execute(&mut *tx)
                        .await?;
                    }
                    tx.commit().await?;
                    Ok(ImportOutcome { task_id, sessions: sessions.len() as i64, placements, replayed: false })
                })
            }

            fn create_environment<'a>(
                &'a self,
                name: &'a str,
                surfaces: &'a [String],
                items: &'a [String],
                robot_token_hash: &'a str,
                seed: i64,
                stats: &'a str,
            ) -> BoxFut<'a, EnvironmentRecord> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO environments (name, surfaces, items, robot_token_hash, seed, stats, created_at) \
                         VALUES ($1, $2, $3, $4, $5, $6, $7) RETURNING id",
                    )
                    .bind(name)
                    .bind(serde_json::to_string(surfaces)?)
                    .bind(serde_json::to_string(items)?)
                    .bind(robot_token_hash)
                    .bind(seed)
                    .bind(stats)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || format!("an environment named {name:?} exists")))?;
                    tx.commit().await?;
                    Ok(EnvironmentRecord {
                        id,
                        name: name.to_string(),
                        surfaces: surfaces.to_vec(),
                        items: items.to_vec(),
                        robot_token_hash: robot_token_hash.to_string(),
                        seed,
                        created_at: now,
                    })
                })
            }

            fn get_environment(&self, id: i64) -> BoxFut<'_, EnvironmentRecord> {
                Box::pin(async move {
                    let row: Option<EnvRow> = sqlx::query_as(
                        "SELECT id, name, surfaces, items, robot_token_hash, seed, created_at FROM environments WHERE id = $1",
                    )
                    .bind(id)
                    .fetch_optional(&self.pool)
                    .await?;
                    env_from_row(row.ok_or_else(|| not_found("environment", id))?)
                })
            }

            fn list_environments(&self, page: Page) -> BoxFut<'_, (Vec<EnvironmentRecord>, i64)> {
                Box::pin(async move {
                    let rows: Vec<EnvRow> = sqlx::query_as(
                        "SELECT id, name, surfaces, items, robot_token_hash, seed, created_at FROM environments \
                         ORDER BY id LIMIT $1 OFFSET $2",
                    )
                    .bind(page.limit)
                    .bind(page.offset)
                    .fetch_all(&self.pool)
                    .await?;
                    let total: i64 =
                        sqlx::query_scalar("SELECT COUNT(*) FROM environments").fetch_one(&self.pool).await?;
                    Ok((rows.into_iter().map(env_from_row).collect::<Result<Vec<_>, _>>()?, total))
                })
            }

            fn ingest_snapshot<'a>(
                &'a self,
                environment_id: i64,
                s: &'a NewSnapshot,
                touched_surfaces: &'a [String],
                update: PersistenceUpdate,
            ) -> BoxFut<'a, (SnapshotRecord, bool)> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    // Lock the environment row: snapshots of one environment apply one at a time.
                    let stats: Option<String> = sqlx::query_scalar(self.lock_environment_sql())
                        .bind(environment_id)
                        .fetch_optional(&mut *tx)
                        .await?;
                    let stats = stats.ok_or_else(|| not_found("environment", environment_id))?;
                    if let Some(key) = &s.idempotency_key {
                        let prior: Option<SnapshotRow> = sqlx::query_as(
                            "SELECT id, environment_id, surface, observed_at, items, kind, out_of_order, created_at \
                             FROM snapshots WHERE environment_id = $1 AND idempotency_key = $2",
                        )
                        .bind(environment_id)
                        .bind(key)
                        .fetch_optional(&mut *tx)
                        .await?;
                        if let Some(row) = prior {
                            tx.commit().await?;
                            return Ok((snapshot_from_row(row)?, false));
                        }
                    }
                    let newest: Option<i64> = sqlx::query_scalar(
                        "SELECT MAX(observed_at) FROM snapshots WHERE environment_id = $1 AND surface = $2",
                    )
                    .bind(environment_id)
                    .bind(&s.surface)
                    .fetch_one(&mut *tx)
                    .await?;
                    let out_of_order = newest.is_some_and(|n| s.observed_at < n);
                    let mut pairs = Vec::new();
                    for surface in touched_surfaces {
                        let rows: Vec<(String, String, String)> = sqlx::query_as(
                            "SELECT item, surface, state FROM persistence_pairs WHERE environment_id = $1 AND surface = $2 ORDER BY item",
                        )
                        .bind(environment_id)
                        .bind(surface)
                        .fetch_all(&mut *tx)
                        .await?;
                        pairs.extend(rows);
                    }
                    let out = update(PersistenceInput { stats, pairs, out_of_order }).map_err(StoreError::Invalid)?;
                    let out_of_order = out.out_of_order;
                    for (item, surface, state) in &out.pairs {
                        sqlx::query(
                            "INSERT INTO persistence_pairs (environment_id, item, surface, state, updated_at) \
                             VALUES ($1, $2, $3, $4, $5) ON CONFLICT (environment_id, item, surface) \
                             DO UPDATE SET state = excluded.state, updated_at = excluded.updated_at",
                        )
                        .bind(environment_id)
                        .bind(item)
                        .bind(surface)
                        .bind(state)
                        .bind(now)
                        .execute(&mut *tx)
                        .await?;
                    }
                    sqlx::query("UPDATE environments SET stats = $2 WHERE id = $1")
                        .bind(environment_id)
                        .bind(&out.stats)
                        .execute(&mut *tx)
                        .await?;
                    let id: i64 = sqlx::query_scalar(
                        "INSERT INTO snapshots (environment_id, surface, observed_at, items, kind, out_of_order, \
                         idempotency_key, created_at) VALUES ($1, $2, $3, $4, $5, $6, $7, $8) RETURNING id",
                    )
                    .bind(environment_id)
                    .bind(&s.surface)
                    .bind(s.observed_at)
                    .bind(serde_json::to_string(&s.items)?)
                    .bind(&s.kind)
                    .bind(out_of_order as i64)
                    .bind(&s.idempotency_key)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || "idempotency key already used".into()))?;
                    tx.commit().await?;
                    Ok((
                        SnapshotRecord {
                            id,
                            environment_id,
                            surface: s.surface.clone(),
                            observed_at: s.observed_at,
                            items: s.items.clone(),
                            kind: s.kind.clone(),
                            out_of_order,
                            created_at: now,
                        },
                        true,
                    ))
                })
            }

            fn list_snapshots<'a>(
                &'a self,
                environment_id: i64,
                surface: Option<&'a str>,
                page: Page,
            ) -> BoxFut<'a, (Vec<SnapshotRecord>, i64)> {
                Box::pin(async move {
                    let (rows, total): (Vec<SnapshotRow>, i64) = match surface {
                        Some(surface) => (
                            sqlx::query_as(
                                "SELECT id, environment_id, surface, observed_at, items, kind, out_of_order, created_at \
                                 FROM snapshots WHERE environment_id = $1 AND surface = $2 \
                                 ORDER BY observed_at, id LIMIT $3 OFFSET $4",
                            )
                            .bind(environment_id)
                            .bind(surface)
                            .bind(page.limit)
                            .bind(page.offset)
                            .fetch_all(&self.pool)
                            .await?,
                            sqlx::query_scalar(
                                "SELECT COUNT(*) FROM snapshots WHERE environment_id = $1 AND surface = $2",
                            )
                            .bind(environment_id)
                            .bind(surface)
                            .fetch_one(&self.pool)
                            .await?,
                        ),
                        None => (
                            sqlx::query_as(
                                "SELECT id, environment_id, surface, observed_at, items, kind, out_of_order, created_at \
                                 FROM snapshots WHERE environment_id = $1 ORDER BY observed_at, id LIMIT $2 OFFSET $3",
                            )
                            .bind(environment_id)
                            .bind(page.limit)
                            .bind(page.offset)
                            .fetch_all(&self.pool)
                            .await?,
                            sqlx::query_scalar("SELECT COUNT(*) FROM snapshots WHERE environment_id = $1")
                                .bind(environment_id)
                                .fetch_one(&self.pool)
                                .await?,
                        ),
                    };
                    Ok((rows.into_iter().map(snapshot_from_row).collect::<Result<Vec<_>, _>>()?, total))
                })
            }

            fn persistence_state(&self, environment_id: i64) -> BoxFut<'_, (String, Vec<(String, String, String)>)> {
                Box::pin(async move {
                    let stats: Option<String> = sqlx::query_scalar("SELECT stats FROM environments WHERE id = $1")
                        .bind(environment_id)
                        .fetch_optional(&self.pool)
                        .await?;
                    let stats = stats.ok_or_else(|| not_found("environment", environment_id))?;
                    let pairs: Vec<(String, String, String)> = sqlx::query_as(
                        "SELECT item, surface, state FROM persistence_pairs WHERE environment_id = $1 ORDER BY item, surface",
                    )
                    .bind(environment_id)
                    .fetch_all(&self.pool)
                    .await?;
                    Ok((stats, pairs))
                })
            }
            fn item_persistence_state<'a>(
                &'a self,
                environment_id: i64,
                item: &'a str,
            ) -> BoxFut<'a, (String, Vec<(String, String, String)>)> {
                Box::pin(async move {
                    let stats: Option<String> = sqlx::query_scalar("SELECT stats FROM environments WHERE id = $1")
                        .bind(environment_id)
                        .fetch_optional(&self.pool)
                        .await?;
                    let stats = stats.ok_or_else(|| not_found("environment", environment_id))?;
                    let pairs: Vec<(String, String, String)> = sqlx::query_as(
                        "SELECT item, surface, state FROM persistence_pairs WHERE environment_id = $1 AND item = $2 ORDER BY surface",
                    )
                    .bind(environment_id)
                    .bind(item)
                    .fetch_all(&self.pool)
                    .await?;
                    Ok((stats, pairs))
                })
            }
            fn task_watermark(&self, task_id: i64) -> BoxFut<'_, (i64, i64)> {
                Box::pin(async move {
                    let (n, max): (i64, Option<i64>) =
                        sqlx::query_as("SELECT COUNT(*), MAX(id) FROM placements WHERE task_id = $1")
                            .bind(task_id)
                            .fetch_one(&self.pool)
                            .await?;
                    Ok((n, max.unwrap_or(0)))
                })
            }

            fn enqueue_job<'a>(
                &'a self,
                kind: &'a str,
                task_id: i64,
                run_at: i64,
                max_attempts: i64,
                dedupe: bool,
                max_delay_ms: i64,
            ) -> BoxFut<'a, JobRecord> {
                Box::pin(async move {
                    let now = now_ms();
                    let key = dedupe.then(|| format!("{kind}:{task_id}"));
                    let mut tx = self.write_tx().await?;
                    let row: Option<JobRow> = sqlx::query_as(
                        "INSERT INTO jobs (kind, task_id, state, attempts, max_attempts, run_at, dedupe_key, \
                         created_at, updated_at) VALUES ($1, $2, 'pending', 0, $3, $4, $5, $6, $6) \
                         ON CONFLICT (dedupe_key) DO UPDATE SET run_at = CASE \
                         WHEN jobs.run_at >= excluded.run_at THEN jobs.run_at \
                         WHEN excluded.run_at > jobs.created_at + $7 THEN \
                           CASE WHEN jobs.run_at > jobs.created_at + $7 THEN jobs.run_at ELSE jobs.created_at + $7 END \
                         ELSE excluded.run_at END, updated_at = excluded.updated_at RETURNING id, kind, task_id, state, attempts, \
                         max_attempts, run_at, locked_until, owner, last_error, progress, result, created_at, \
                         updated_at, finished_at",
                    )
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
                            sqlx::query_as(SELECT_JOB_BY_DEDUPE)
                                .bind(&key)
                                .fetch_one(&mut *tx)
                                .await?
                        }
                    };
                    tx.commit().await?;
                    job_from_row(row)
                })
            }

            fn claim_job<'a>(&'a self, owner: &'a str, now: i64, lease_ms: i64) -> BoxFut<'a, Option<JobRecord>> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    let cand: Option<(i64, i64)> = sqlx::query_as(Self::CLAIM_CANDIDATE_SQL)
                        .bind(now)
                        .fetch_optional(&mut *tx)
                        .await?;
                    let Some((job_id, task_id)) = cand else {
                        tx.commit().await?;
                        return Ok(None);
                    };
                    // Serialise claimers of one task, then make sure no other job of it runs.
                    sqlx::query(Self::LOCK_TASK_SQL).bind(task_id).fetch_optional(&mut *tx).await?;
                    let busy: i64 = sqlx::query_scalar(
                        "SELECT COUNT(*) FROM jobs WHERE task_id = $1 AND id <> $2 AND state = 'running' \
                         AND locked_until >= $3",
                    )
                    .bind(task_id)
                    .bind(job_id)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await?;
                    if busy > 0 {
                        tx.commit().await?;
                        return Ok(None);
                    }
                    let row: JobRow = sqlx::query_as(CLAIM_UPDATE_SQL)
                        .bind(job_id)
                        .bind(owner)
                        .bind(now + lease_ms)
                        .bind(now)
                        .fetch_one(&mut *tx)
                        .await?;
                    let job = job_from_row(row)?;
                    if job.attempts > job.max_attempts {
                        sqlx::query(
                            "UPDATE jobs SET state = 'failed', owner = NULL, locked_until = NULL, finished_at = $2, \
                             updated_at = $2, last_error = COALESCE(last_error, 'the worker lease expired too many times') \
                             WHERE id = $1",
                        )
                        .bind(job_id)
                        .bind(now)
                        .execute(&mut *tx)
                        .await?;
                        tx.commit().await?;
                        return Ok(None);
                    }
                    tx.commit().await?;
                    Ok(Some(job))
                })
            }

            fn renew_lease<'a>(&'a self, job_id: i64, owner: &'a str, until: i64, progress: &'a str) -> BoxFut<'a, bool> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    let n = sqlx::query(
                        "UPDATE jobs SET locked_until = $3, progress = $4, updated_at = $5 \
                         WHERE id = $1 AND owner = $2 AND state = 'running'",
                    )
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

            fn finish_job<'a>(&'a self, job_id: i64, owner: &'a str, outcome: JobOutcome) -> BoxFut<'a, bool> {
                Box::pin(async move {
                    let now = now_ms();
                    let mut tx = self.write_tx().await?;
                    let held: Option<(i64, i64)> = sqlx::query_as(
                        "SELECT task_id, attempts FROM jobs WHERE id = $1 AND owner = $2 AND state = 'running'",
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
                        JobOutcome::Succeeded { mut result, version, started_at } => {
                            if let Some(v) = version {
                                let next: i64 = sqlx::query_scalar(
                                    "SELECT COALESCE(MAX(version), 0) + 1 FROM template_versions WHERE task_id = $1",
                                )
                                .bind(v.task_id)
                                .fetch_one(&mut *tx)
                                .await?;
                                sqlx::query(
                                    "INSERT INTO template_versions (task_id, version, watermark, placements, code_version, \
                                     etag, template, datasets, job_id, duration_ms, trained_at) \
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
                                "INSERT INTO job_runs (job_id, task_id, owner, attempt, started_at, finished_at, outcome) \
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
                                "UPDATE jobs SET state = 'succeeded', result = $2, finished_at = $3, updated_at = $3, \
                                 locked_until = NULL WHERE id = $1",
                            )
                            .bind(job_id)
                            .bind(result.to_string())
                            .bind(now)
                            .execute(&mut *tx)
                            .await?;
                        }
                        JobOutcome::Failed { error, retry_at } => match retry_at {
                            Some(at) => {
                                sqlx::query(
                                    "UPDATE jobs SET state = 'pending', run_at = $2, owner = NULL, locked_until = NULL, \
                                     last_error = $3, updated_at = $4 WHERE id = $1",
                                )
                                .bind(job_id)
                                .bind(at)
                                .bind(&error)
                                .bind(now)
                                .execute(&mut *tx)
                                .await?;
                            }
                            None => {
                                sqlx::query(
                                    "UPDATE jobs SET state = 'failed', owner = NULL, locked_until = NULL, last_error = $2, \
                                     finished_at = $3, updated_at = $3 WHERE id = $1",
                                )
                                .bind(job_id)
                                .bind(&error)
                                .bind(now)
                                .execute(&mut *tx)
                                .await?;
                            }
                        },
                    }
                    tx.commit().await?;
                    Ok(true)
                })
            }

            fn get_job(&self, id: i64) -> BoxFut<'_, JobRecord> {
                Box::pin(async move {
                    let row: Option<JobRow> = sqlx::query_as(SELECT_JOB_BY_ID).bind(id).fetch_optional(&self.pool).await?;
                    job_from_row(row.ok_or_else(|| not_found("job", id))?)
                })
            }

            fn list_jobs(&self, task_id: i64, page: Page) -> BoxFut<'_, (Vec<JobRecord>, i64)> {
                Box::pin(async move {
                    let rows: Vec<JobRow> = sqlx::query_as(SELECT_JOBS_OF_TASK)
                        .bind(task_id)
                        .bind(page.limit)
                        .bind(page.offset)
                        .fetch_all(&self.pool)
                        .await?;
                    let total: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM jobs WHERE task_id = $1")
                        .bind(task_id)
                        .fetch_one(&self.pool)
                        .await?;
                    Ok((rows.into_iter().map(job_from_row).collect::<Result<Vec<_>, _>>()?, total))
                })
            }

            fn count_job_runs(&self, task_id: i64) -> BoxFut<'_, i64> {
                Box::pin(async move {
                    Ok(sqlx::query_scalar("SELECT COUNT(*) FROM job_runs WHERE task_id = $1")
                        .bind(task_id)
                        .fetch_one(&self.pool)
                        .await?)
                })
            }

            fn template_head(&self, task_id: i64) -> BoxFut<'_, Option<i64>> {
                Box::pin(async move {
                    Ok(sqlx::query_scalar("SELECT MAX(version) FROM template_versions WHERE task_id = $1")
                        .bind(task_id)
                        .fetch_one(&self.pool)
                        .await?)
                })
            }

            fn bring_forward(&self, job_id: i64, run_at: i64) -> BoxFut<'_, JobRecord> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    sqlx::query("UPDATE jobs SET run_at = $2 WHERE id = $1 AND state = 'pending' AND run_at > $2")
                        .bind(job_id)
                        .bind(run_at)
                        .execute(&mut *tx)
                        .await?;
                    tx.commit().await?;
                    self.get_job(job_id).await
                })
            }

            fn get_template(&self, task_id: i64, version: Option<i64>) -> BoxFut<'_, Option<TemplateVersionRecord>> {
                Box::pin(async move {
                    let row: Option<TemplateRow> = match version {
                        Some(v) => sqlx::query_as(
                            "SELECT id, task_id, version, watermark, placements, code_version, etag, template, job_id, \
                             duration_ms, trained_at FROM template_versions WHERE task_id = $1 AND version = $2",
                        )
                        .bind(task_id)
                        .bind(v)
                        .fetch_optional(&self.pool)
                        .await?,
                        None => sqlx::query_as(
                            "SELECT id, task_id, version, watermark, placements, code_version, etag, template, job_id, \
                             duration_ms, trained_at FROM template_versions WHERE task_id = $1 ORDER BY version DESC LIMIT 1",
                        )
                        .bind(task_id)
                        .fetch_optional(&self.pool)
                        .await?,
                    };
                    Ok(row.map(template_from_row))
                })
            }

            fn list_template_versions(&self, task_id: i64) -> BoxFut<'_, Vec<(i64, String, i64, i64, i64)>> {
                Box::pin(async move {
                    Ok(sqlx::query_as(
                        "SELECT version, etag, watermark, placements, trained_at FROM template_versions \
                         WHERE task_id = $1 ORDER BY version DESC",
                    )
                    .bind(task_id)
                    .fetch_all(&self.pool)
                    .await?)
                })
            }

            fn template_datasets(&self, task_id: i64, version: i64) -> BoxFut<'_, Option<String>> {
                Box::pin(async move {
                    Ok(sqlx::query_scalar("SELECT datasets FROM template_versions WHERE task_id = $1 AND version = $2")
                        .bind(task_id)
                        .bind(version)
                        .fetch_optional(&self.pool)
                        .await?)
                })
            }

            fn set_pin<'a>(&'a self, pin: &'a Pin) -> BoxFut<'a, Pin> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    sqlx::query(
                        "INSERT INTO template_pins (task_id, item, reference_kind, reference_name, created_at) \
                         VALUES ($1, $2, $3, $4, $5) ON CONFLICT (task_id, item) DO UPDATE SET \
                         reference_kind = excluded.reference_kind, reference_name = excluded.reference_name, \
                         created_at = excluded.created_at",
                    )
                    .bind(pin.task_id)
                    .bind(&pin.item)
                    .bind(&pin.reference_kind)
                    .bind(&pin.reference_name)
                    .bind(pin.created_at)
                    .execute(&mut *tx)
                    .await
                    .map_err(|e| conflict_on_unique(e, || "pin exists".into()))?;
                    tx.commit().await?;
                    Ok(pin.clone())
                })
            }

            fn delete_pin<'a>(&'a self, task_id: i64, item: &'a str) -> BoxFut<'a, ()> {
                Box::pin(async move {
                    let mut tx = self.write_tx().await?;
                    let n = sqlx::query("DELETE FROM template_pins WHERE task_id = $1 AND item = $2")
                        .bind(task_id)
                        .bind(item)
                        .execute(&mut *tx)
                        .await?
                        .rows_affected();
                    tx.commit().await?;
                    if n == 0 {
                        return Err(not_found("pin for item", item));
                    }
                    Ok(())
                })
            }

            fn list_pins(&self, task_id: i64) -> BoxFut<'_, Vec<Pin>> {
                Box::pin(async move {
                    let rows: Vec<(i64, String, String, String, i64)> = sqlx::query_as(
                        "SELECT task_id, item, reference_kind, reference_name, created_at FROM template_pins \
                         WHERE task_id = $1 ORDER BY item",
                    )
                    .bind(task_id)
                    .fetch_all(&self.pool)
                    .await?;
                    Ok(rows
                        .into_iter()
                        .map(|r| Pin { task_id: r.0, item: r.1, reference_kind: r.2, reference_name: r.3, created_at: r.4 })
                        .collect())
                })
            }
        }

        impl $ty {
            async fn placement_by_seq(
                conn: &mut $conn,
                session_id: i64,
                seq: i64,
            ) -> Result<Option<PlacementRecord>, StoreError> {
                let row: Option<PlacementRow> = sqlx::query_as(
                    "SELECT id, session_id, task_id, item, surface, x, y, theta, seq, created_at \
                     FROM placements WHERE session_id = $1 AND seq = $2",
                )
                .bind(session_id)
                .bind(seq)
                .fetch_optional(conn)
                .await?;
                Ok(row.map(placement_from_row))
            }

            async fn configuration_summaries(&self, world_id: i64) -> Result<Vec<ConfigurationSummary>, StoreError> {
                let rows: Vec<(i64, String)> =
                    sqlx::query_as("SELECT id, name FROM world_configurations WHERE world_id = $1 ORDER BY id")
                        .bind(world_id)
                        .fetch_all(&self.pool)
                        .await?;
                Ok(rows.into_iter().map(|(id, name)| ConfigurationSummary { id, name }).collect())
            }
        }
    };
}

pub(super) use impl_store;

pub(super) type PlacementRow = (i64, i64, i64, String, String, f64, f64, f64, i64, i64);
pub(super) type EnvRow = (i64, String, String, String, String, i64, i64);
pub(super) type SnapshotRow = (i64, i64, String, i64, String, String, i64, i64);

pub(super) fn placement_from_row(r: PlacementRow) -> super::PlacementRecord {
    super::PlacementRecord {
        id: r.0,
        session_id: r.1,
        task_id: r.2,
        item: r.3,
        surface: r.4,
        pose: spat_core::geometry::Pose {
            x: r.5,
            y: r.6,
            theta: r.7,
        },
        seq: r.8,
        created_at: r.9,
    }
}

pub(super) fn env_from_row(r: EnvRow) -> Result<super::EnvironmentRecord, StoreError> {
    Ok(super::EnvironmentRecord {
        id: r.0,
        name: r.1,
        surfaces: serde_json::from_str(&r.2)?,
        items: serde_json::from_str(&r.3)?,
        robot_token_hash: r.4,
        seed: r.5,
        created_at: r.6,
    })
}

pub(super) fn snapshot_from_row(r: SnapshotRow) -> Result<super::SnapshotRecord, StoreError> {
    Ok(super::SnapshotRecord {
        id: r.0,
        environment_id: r.1,
        surface: r.2,
        observed_at: r.3,
        items: serde_json::from_str(&r.4)?,
        kind: r.5,
        out_of_order: r.6 != 0,
        created_at: r.7,
    })
}

pub(super) const SELECT_JOB_BY_ID: &str = "SELECT id, kind, task_id, state, attempts, max_attempts, run_at, \
     locked_until, owner, last_error, progress, result, created_at, updated_at, finished_at FROM jobs WHERE id = $1";

pub(super) const SELECT_JOB_BY_DEDUPE: &str = "SELECT id, kind, task_id, state, attempts, max_attempts, run_at, \
     locked_until, owner, last_error, progress, result, created_at, updated_at, finished_at FROM jobs WHERE dedupe_key = $1";

pub(super) const SELECT_JOBS_OF_TASK: &str = "SELECT id, kind, task_id, state, attempts, max_attempts, run_at, \
     locked_until, owner, last_error, progress, result, created_at, updated_at, finished_at FROM jobs \
     WHERE task_id = $1 ORDER BY id DESC LIMIT $2 OFFSET $3";

pub(super) const CLAIM_UPDATE_SQL: &str = "UPDATE jobs SET state = 'running', owner = $2, locked_until = $3, \
     attempts = attempts + 1, dedupe_key = NULL, updated_at = $4 WHERE id = $1 RETURNING id, kind, task_id, state, \
     attempts, max_attempts, run_at, locked_until, owner, last_error, progress, result, created_at, updated_at, finished_at";

/// Due jobs whose task has no other live running job, oldest first. Each backend appends
/// its own locking clause.
#[macro_export]
#[doc(hidden)]
macro_rules! claim_candidate_sql {
    ($suffix:literal) => {
        concat!(
            "SELECT j.id, j.task_id FROM jobs j WHERE ((j.state = 'pending' AND j.run_at <= $1) \
             OR (j.state = 'running' AND j.locked_until < $1)) AND NOT EXISTS (SELECT 1 FROM jobs r \
             WHERE r.task_id = j.task_id AND r.id <> j.id AND r.state = 'running' AND r.locked_until >= $1) \
             ORDER BY j.run_at, j.id LIMIT 1",
            $suffix
        )
    };
}

pub(super) type JobRow = (
    i64,
    String,
    i64,
    String,
    i64,
    i64,
    i64,
    Option<i64>,
    Option<String>,
    Option<String>,
    Option<String>,
    Option<String>,
    i64,
    i64,
    Option<i64>,
);

pub(super) fn job_from_row(r: JobRow) -> Result<super::JobRecord, StoreError> {
    Ok(super::JobRecord {
        id: r.0,
        kind: r.1,
        task_id: r.2,
        state: r.3,
        attempts: r.4,
        max_attempts: r.5,
        run_at: r.6,
        locked_until: r.7,
        owner: r.8,
        last_error: r.9,
        progress: r.10,
        result: r.11.map(|s| serde_json::from_str(&s)).transpose()?,
        created_at: r.12,
        updated_at: r.13,
        finished_at: r.14,
    })
}

pub(super) type TemplateRow = (
    i64,
    i64,
    i64,
    i64,
    i64,
    String,
    String,
    String,
    Option<i64>,
    i64,
    i64,
);

pub(super) fn template_from_row(r: TemplateRow) -> super::TemplateVersionRecord {
    super::TemplateVersionRecord {
        id: r.0,
        task_id: r.1,
        version: r.2,
        watermark: r.3,
        placements: r.4,
        code_version: r.5,
        etag: r.6,
        template: r.7,
        job_id: r.8,
        duration_ms: r.9,
        trained_at: r.10,
    }
}
