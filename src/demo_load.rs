//! Loads the demo into a store: the household world with its 16 configurations, the item
//! catalogue, the four thesis tasks with generated crowd demonstrations, and a robot
//! environment (`spat demo`, `spat serve --demo`).

use crate::store::{ImportSession, NewPlacement, Store, StoreError};
use spat_lab::demo::{self, DemoWorld};
use std::collections::BTreeMap;

/// What the demo loader created.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DemoSummary {
    pub world_id: i64,
    /// Task name → id.
    pub tasks: BTreeMap<String, i64>,
    pub placements: i64,
    /// False when the demo world already existed and nothing was written.
    pub created: bool,
    /// The robot environment of the full demo.
    pub environment: Option<DemoEnvironment>,
}

/// The demo world's name in the store.
pub const DEMO_WORLD: &str = "Household";

/// Writes the demo unless a world named [`DEMO_WORLD`] exists. `seed` fixes the crowd.
pub async fn load(store: &Store, seed: u64) -> anyhow::Result<DemoSummary> {
    load_with(store, seed, true).await
}

/// [`load`], optionally without the generated crowd placements (world, items, tasks only).
pub async fn load_with(store: &Store, seed: u64, with_crowd: bool) -> anyhow::Result<DemoSummary> {
    let (worlds, _) = store
        .list_worlds(crate::store::Page {
            offset: 0,
            limit: 500,
        })
        .await?;
    if let Some(w) = worlds.iter().find(|w| w.name == DEMO_WORLD) {
        let (tasks, _) = store
            .list_tasks(crate::store::Page {
                offset: 0,
                limit: 500,
            })
            .await?;
        let tasks = tasks
            .into_iter()
            .filter(|t| t.world_id == w.id)
            .map(|t| (t.name, t.id))
            .collect();
        return Ok(DemoSummary {
            world_id: w.id,
            tasks,
            placements: 0,
            created: false,
            environment: None,
        });
    }
    let world: DemoWorld = demo::household();
    for item in &world.items {
        match store.create_item(&item.name, item.footprint).await {
            Ok(_) | Err(StoreError::Conflict(_)) => {}
            Err(e) => return Err(e.into()),
        }
    }
    let configs: Vec<(String, spat_core::model::Layout)> = world
        .configurations
        .iter()
        .enumerate()
        .map(|(i, l)| (format!("Configuration {}", i + 1), l.clone()))
        .collect();
    let w = store
        .create_world(DEMO_WORLD, &world.description, &configs)
        .await?;
    let config_ids: Vec<i64> = w.configurations.iter().map(|c| c.id).collect();
    let mut tasks = BTreeMap::new();
    let mut placements = 0;
    for (task_name, demos) in demo::demo_dataset(&world, seed) {
        let def = world
            .task(&task_name)
            .ok_or_else(|| anyhow::anyhow!("demo task {task_name} missing"))?;
        let task = store
            .create_task(&def.name, &def.description, w.id, &def.items)
            .await?;
        // The demo's templates, plans and placement answers are public (docs/access.md).
        let params = serde_json::to_string(&spat_core::learn::LearnParams::default())?;
        store.put_task_settings(task.id, &params, true).await?;
        tasks.insert(task.name.clone(), task.id);
        if !with_crowd {
            continue;
        }
        let mut sessions: BTreeMap<i64, ImportSession> = BTreeMap::new();
        for p in demos {
            let s = sessions.entry(p.session).or_insert_with(|| ImportSession {
                configuration_id: config_ids[p.configuration as usize],
                external_id: Some(format!("demo-{}", p.session)),
                placements: Vec::new(),
            });
            s.placements.push(NewPlacement {
                item: p.item,
                surface: p.surface,
                pose: p.pose,
                seq: p.seq,
            });
        }
        let sessions: Vec<ImportSession> = sessions.into_values().collect();
        let outcome = store
            .import(task.id, &sessions, None, 0)
            .await?
            .ok_or_else(|| anyhow::anyhow!("demo import refused"))?;
        placements += outcome.placements;
    }
    Ok(DemoSummary {
        world_id: w.id,
        tasks,
        placements,
        created: true,
        environment: if with_crowd {
            Some(load_environment(store, seed).await?)
        } else {
            None
        },
    })
}

/// What [`load_environment`] created.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DemoEnvironment {
    pub environment_id: i64,
    /// The robot token (only when the environment was created now; tokens are not stored).
    pub robot_token: Option<String>,
    /// Snapshots ingested.
    pub snapshots: usize,
    /// False when an environment named [`DEMO_ENVIRONMENT`] existed and nothing was written.
    pub created: bool,
}

/// The demo robot environment's name in the store.
pub const DEMO_ENVIRONMENT: &str = "Apartment";

/// Creates the thesis's apartment (§7.4.2: 7 surfaces, 6 items on their schedules) unless an
/// environment named [`DEMO_ENVIRONMENT`] exists, and ingests two days of simulated robot
/// snapshots through the same model update as `POST …/snapshots`. `seed` fixes the
/// simulation and the environment's removal-time seed.
pub async fn load_environment(store: &Store, seed: u64) -> anyhow::Result<DemoEnvironment> {
    use spat_lab::sim::{Apartment, Condition, SURFACES, robot_visits};
    let (envs, _) = store
        .list_environments(crate::store::Page {
            offset: 0,
            limit: 500,
        })
        .await?;
    if let Some(e) = envs.iter().find(|e| e.name == DEMO_ENVIRONMENT) {
        return Ok(DemoEnvironment {
            environment_id: e.id,
            robot_token: None,
            snapshots: 0,
            created: false,
        });
    }
    let surfaces: Vec<String> = SURFACES.iter().map(|s| s.to_string()).collect();
    let items: Vec<String> = Condition::ALL
        .iter()
        .map(|c| c.item().to_string())
        .collect();
    let token = crate::app::auth::new_token();
    let env = store
        .create_environment(
            DEMO_ENVIRONMENT,
            &surfaces,
            &items,
            &crate::app::auth::hash_token(&token),
            (seed >> 1) as i64,
            &crate::app::persistence::initial_stats(),
        )
        .await?;
    let apartment = Apartment::new(seed, 2);
    let visits = robot_visits(seed, b"demo-robot", 0, 2);
    for &(t, s) in &visits {
        let obs = apartment.observe(s, t);
        let snap = crate::store::NewSnapshot {
            surface: obs.surface,
            observed_at: obs.time,
            items: obs.items,
            kind: crate::app::persistence::OBSERVATION.into(),
            idempotency_key: None,
        };
        let update = crate::app::persistence::snapshot_update(&env, &snap);
        store
            .ingest_snapshot(
                env.id,
                &snap,
                None,
                0,
                std::slice::from_ref(&snap.surface),
                update,
            )
            .await?;
    }
    Ok(DemoEnvironment {
        environment_id: env.id,
        robot_token: Some(token),
        snapshots: visits.len(),
        created: true,
    })
}
