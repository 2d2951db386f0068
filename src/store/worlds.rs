//! Worlds and their configurations, the item catalogue, and tasks (thesis §4.2: the
//! layouts a crowd arranges items in).

use super::backend::Backend;
use super::error::{conflict_on_unique, not_found};
use super::query::decode_all;
use super::{
    ConfigurationRecord, ConfigurationSummary, ItemRecord, Page, Store, StoreError, TaskCounts,
    TaskRecord, WorldRecord, now_ms, with_pool,
};
use spat_core::model::{Footprint, Layout, TaskItem};

const WORLD_COLUMNS: &str = "id, name, description, created_at";
const CONFIGURATION_COLUMNS: &str = "id, world_id, name, layout";
const ITEM_COLUMNS: &str = "id, name, width, depth, created_at";
const TASK_COLUMNS: &str = "id, name, description, world_id, items, created_at";

#[derive(sqlx::FromRow)]
struct WorldRow {
    id: i64,
    name: String,
    description: String,
    created_at: i64,
}

#[derive(sqlx::FromRow)]
struct ConfigurationRow {
    id: i64,
    world_id: i64,
    name: String,
    layout: String,
}

impl TryFrom<ConfigurationRow> for ConfigurationRecord {
    type Error = StoreError;
    fn try_from(r: ConfigurationRow) -> Result<Self, StoreError> {
        Ok(ConfigurationRecord {
            id: r.id,
            world_id: r.world_id,
            name: r.name,
            layout: serde_json::from_str(&r.layout)?,
        })
    }
}

#[derive(sqlx::FromRow)]
struct ItemRow {
    id: i64,
    name: String,
    width: f64,
    depth: f64,
    created_at: i64,
}

impl From<ItemRow> for ItemRecord {
    fn from(r: ItemRow) -> Self {
        ItemRecord {
            id: r.id,
            name: r.name,
            footprint: Footprint {
                width: r.width,
                depth: r.depth,
            },
            created_at: r.created_at,
        }
    }
}

#[derive(sqlx::FromRow)]
struct TaskRow {
    id: i64,
    name: String,
    description: String,
    world_id: i64,
    items: String,
    created_at: i64,
}

impl TryFrom<TaskRow> for TaskRecord {
    type Error = StoreError;
    fn try_from(r: TaskRow) -> Result<Self, StoreError> {
        Ok(TaskRecord {
            id: r.id,
            name: r.name,
            description: r.description,
            world_id: r.world_id,
            items: serde_json::from_str(&r.items)?,
            created_at: r.created_at,
        })
    }
}

const INSERT_CONFIGURATION: &str = "INSERT INTO world_configurations \
     (world_id, name, layout, created_at) VALUES ($1, $2, $3, $4) RETURNING id";
const WORLD_EXISTS: &str = "SELECT id FROM worlds WHERE id = $1";

impl Store {
    /// Stores a world with its configurations.
    #[tracing::instrument(skip_all)]
    pub async fn create_world(
        &self,
        name: &str,
        description: &str,
        configurations: &[(String, Layout)],
    ) -> Result<WorldRecord, StoreError> {
        let now = now_ms();
        let summaries = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let id: i64 = sqlx::query_scalar(
                "INSERT INTO worlds (name, description, created_at) VALUES ($1, $2, $3) \
                 RETURNING id",
            )
            .bind(name)
            .bind(description)
            .bind(now)
            .fetch_one(&mut *tx)
            .await
            .map_err(|e| conflict_on_unique(e, || format!("a world named {name:?} exists")))?;
            let mut summaries = Vec::with_capacity(configurations.len());
            for (cname, layout) in configurations {
                let cid: i64 = sqlx::query_scalar(INSERT_CONFIGURATION)
                    .bind(id)
                    .bind(cname)
                    .bind(serde_json::to_string(layout)?)
                    .bind(now)
                    .fetch_one(&mut *tx)
                    .await
                    .map_err(|e| {
                        conflict_on_unique(e, || {
                            format!("configuration name {cname:?} is used twice")
                        })
                    })?;
                summaries.push(ConfigurationSummary {
                    id: cid,
                    name: cname.clone(),
                });
            }
            tx.commit().await?;
            Ok::<_, StoreError>((id, summaries))
        })?;
        Ok(WorldRecord {
            id: summaries.0,
            name: name.to_string(),
            description: description.to_string(),
            created_at: now,
            configurations: summaries.1,
        })
    }

    #[tracing::instrument(skip_all)]
    pub async fn get_world(&self, id: i64) -> Result<WorldRecord, StoreError> {
        let sql = format!("SELECT {WORLD_COLUMNS} FROM worlds WHERE id = $1");
        let row: Option<WorldRow> = self.fetch_by_id(sql, id).await?;
        self.world_record(row.ok_or_else(|| not_found("world", id))?)
            .await
    }

    /// A page of worlds in id order, and how many there are.
    #[tracing::instrument(skip_all)]
    pub async fn list_worlds(&self, page: Page) -> Result<(Vec<WorldRecord>, i64), StoreError> {
        let sql = format!("SELECT {WORLD_COLUMNS} FROM worlds ORDER BY id LIMIT $1 OFFSET $2");
        let (rows, total): (Vec<WorldRow>, i64) = self
            .fetch_page(sql, "SELECT COUNT(*) FROM worlds", page)
            .await?;
        let mut out = Vec::with_capacity(rows.len());
        for row in rows {
            out.push(self.world_record(row).await?);
        }
        Ok((out, total))
    }

    /// Deletes a world (and, by cascade, what refers to it).
    #[tracing::instrument(skip_all)]
    pub async fn delete_world(&self, id: i64) -> Result<(), StoreError> {
        let deleted = self
            .delete_by_id("DELETE FROM worlds WHERE id = $1", id)
            .await?;
        self.changed(super::StoredChange::Everything);
        deleted.then_some(()).ok_or_else(|| not_found("world", id))
    }

    #[tracing::instrument(skip_all)]
    pub async fn add_configuration(
        &self,
        world_id: i64,
        name: &str,
        layout: &Layout,
    ) -> Result<ConfigurationRecord, StoreError> {
        let id: i64 = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let exists: Option<i64> = sqlx::query_scalar(WORLD_EXISTS)
                .bind(world_id)
                .fetch_optional(&mut *tx)
                .await?;
            exists.ok_or_else(|| not_found("world", world_id))?;
            let id = sqlx::query_scalar(INSERT_CONFIGURATION)
                .bind(world_id)
                .bind(name)
                .bind(serde_json::to_string(layout)?)
                .bind(now_ms())
                .fetch_one(&mut *tx)
                .await
                .map_err(|e| {
                    conflict_on_unique(e, || format!("configuration {name:?} exists in this world"))
                })?;
            tx.commit().await?;
            id
        });
        Ok(ConfigurationRecord {
            id,
            world_id,
            name: name.to_string(),
            layout: layout.clone(),
        })
    }

    #[tracing::instrument(skip_all)]
    pub async fn get_configuration(&self, id: i64) -> Result<ConfigurationRecord, StoreError> {
        let sql = format!("SELECT {CONFIGURATION_COLUMNS} FROM world_configurations WHERE id = $1");
        self.fetch_record::<ConfigurationRow, _>(sql, id, "configuration")
            .await
    }

    /// The configurations of a world in id order.
    #[tracing::instrument(skip_all)]
    pub async fn list_configurations(
        &self,
        world_id: i64,
    ) -> Result<Vec<ConfigurationRecord>, StoreError> {
        let sql = format!(
            "SELECT {CONFIGURATION_COLUMNS} FROM world_configurations \
             WHERE world_id = $1 ORDER BY id"
        );
        let rows: Vec<ConfigurationRow> = with_pool!(&self.pool, |p| {
            sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(world_id)
                .fetch_all(p)
                .await?
        });
        decode_all(rows)
    }

    #[tracing::instrument(skip_all)]
    pub async fn create_item(
        &self,
        name: &str,
        footprint: Footprint,
    ) -> Result<ItemRecord, StoreError> {
        let now = now_ms();
        let id: i64 = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let id = sqlx::query_scalar(
                "INSERT INTO items (name, width, depth, created_at) VALUES ($1, $2, $3, $4) \
                 RETURNING id",
            )
            .bind(name)
            .bind(footprint.width)
            .bind(footprint.depth)
            .bind(now)
            .fetch_one(&mut *tx)
            .await
            .map_err(|e| conflict_on_unique(e, || format!("an item named {name:?} exists")))?;
            tx.commit().await?;
            id
        });
        Ok(ItemRecord {
            id,
            name: name.to_string(),
            footprint,
            created_at: now,
        })
    }

    /// A page of items in id order, and how many there are.
    #[tracing::instrument(skip_all)]
    pub async fn list_items(&self, page: Page) -> Result<(Vec<ItemRecord>, i64), StoreError> {
        let sql = format!("SELECT {ITEM_COLUMNS} FROM items ORDER BY id LIMIT $1 OFFSET $2");
        let (rows, total): (Vec<ItemRow>, i64) = self
            .fetch_page(sql, "SELECT COUNT(*) FROM items", page)
            .await?;
        Ok((rows.into_iter().map(ItemRecord::from).collect(), total))
    }

    #[tracing::instrument(skip_all)]
    pub async fn get_item(&self, name: &str) -> Result<ItemRecord, StoreError> {
        let sql = format!("SELECT {ITEM_COLUMNS} FROM items WHERE name = $1");
        let row: Option<ItemRow> = with_pool!(&self.pool, |p| {
            sqlx::query_as(sqlx::AssertSqlSafe(sql))
                .bind(name)
                .fetch_optional(p)
                .await?
        });
        Ok(row.ok_or_else(|| not_found("item", name))?.into())
    }

    #[tracing::instrument(skip_all)]
    pub async fn create_task(
        &self,
        name: &str,
        description: &str,
        world_id: i64,
        items: &[TaskItem],
    ) -> Result<TaskRecord, StoreError> {
        let now = now_ms();
        let id: i64 = with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let exists: Option<i64> = sqlx::query_scalar(WORLD_EXISTS)
                .bind(world_id)
                .fetch_optional(&mut *tx)
                .await?;
            exists.ok_or_else(|| not_found("world", world_id))?;
            let id = sqlx::query_scalar(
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
            id
        });
        Ok(TaskRecord {
            id,
            name: name.to_string(),
            description: description.to_string(),
            world_id,
            items: items.to_vec(),
            created_at: now,
        })
    }

    #[tracing::instrument(skip_all)]
    pub async fn get_task(&self, id: i64) -> Result<TaskRecord, StoreError> {
        let sql = format!("SELECT {TASK_COLUMNS} FROM tasks WHERE id = $1");
        self.fetch_record::<TaskRow, _>(sql, id, "task").await
    }

    /// A page of tasks in id order, and how many there are.
    #[tracing::instrument(skip_all)]
    pub async fn list_tasks(&self, page: Page) -> Result<(Vec<TaskRecord>, i64), StoreError> {
        let sql = format!("SELECT {TASK_COLUMNS} FROM tasks ORDER BY id LIMIT $1 OFFSET $2");
        let (rows, total): (Vec<TaskRow>, i64) = self
            .fetch_page(sql, "SELECT COUNT(*) FROM tasks", page)
            .await?;
        Ok((decode_all(rows)?, total))
    }

    /// Deletes a task (and, by cascade, its sessions, placements, jobs and templates).
    #[tracing::instrument(skip_all)]
    pub async fn delete_task(&self, id: i64) -> Result<(), StoreError> {
        let deleted = self
            .delete_by_id("DELETE FROM tasks WHERE id = $1", id)
            .await?;
        self.changed(super::StoredChange::Task(id));
        deleted.then_some(()).ok_or_else(|| not_found("task", id))
    }

    /// Sessions, completed sessions and placements of a task.
    #[tracing::instrument(skip_all)]
    pub async fn task_counts(&self, task_id: i64) -> Result<TaskCounts, StoreError> {
        const SQL: &str = "SELECT \
             (SELECT COUNT(*) FROM crowd_sessions WHERE task_id = $1) AS sessions, \
             (SELECT COUNT(*) FROM crowd_sessions WHERE task_id = $1 \
              AND completed_at IS NOT NULL) AS completed_sessions, \
             (SELECT COUNT(*) FROM placements WHERE task_id = $1) AS placements";
        with_pool!(&self.pool, |p| {
            Ok(sqlx::query_as(SQL).bind(task_id).fetch_one(p).await?)
        })
    }

    /// Runs a one-row `DELETE … WHERE id = $1` in a write transaction; true when a row
    /// went.
    async fn delete_by_id(&self, sql: &'static str, id: i64) -> Result<bool, StoreError> {
        with_pool!(&self.pool, |p| {
            let mut tx = p.begin_write().await?;
            let n = sqlx::query(sql)
                .bind(id)
                .execute(&mut *tx)
                .await?
                .rows_affected();
            tx.commit().await?;
            Ok(n > 0)
        })
    }

    /// A world row with its configuration summaries.
    async fn world_record(&self, w: WorldRow) -> Result<WorldRecord, StoreError> {
        const SQL: &str = "SELECT id, name FROM world_configurations WHERE world_id = $1 \
             ORDER BY id";
        let rows: Vec<(i64, String)> = with_pool!(&self.pool, |p| {
            sqlx::query_as(SQL).bind(w.id).fetch_all(p).await?
        });
        Ok(WorldRecord {
            id: w.id,
            name: w.name,
            description: w.description,
            created_at: w.created_at,
            configurations: rows
                .into_iter()
                .map(|(id, name)| ConfigurationSummary { id, name })
                .collect(),
        })
    }
}
