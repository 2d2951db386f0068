//! One retrain: load a task's placements and layouts, train (thesis Ch. 5–6, off the async
//! runtime), and hand the new version to the store with the job's outcome.

use crate::app::learning::{StoredParams, StoredTemplate};
use crate::app::templates::etag_of;
use crate::store::{
    JobOutcome, JobRecord, NewTemplateVersion, Store, StoreError, TrainOverrideRecord,
};
use spat_core::learn::{LearnParams, TrainedTemplate};
use spat_core::model::{Layout, Placement};
use std::collections::BTreeMap;

/// What one training produced, ready to store.
pub struct Trained {
    pub template: TrainedTemplate,
    pub version: NewTemplateVersion,
}

/// Trains a template from placements and layouts (pure; run it on a blocking thread).
pub fn train_task(
    task_id: i64,
    placements: &[Placement],
    layouts: &BTreeMap<i64, Layout>,
    watermark: i64,
    params: &LearnParams,
) -> Result<Trained, String> {
    let start = std::time::Instant::now();
    // Every core of the machine: measured on the idle 2-core machine, Alg. 1 on one
    // dataset took 0.50 s on two threads against 0.79 s on one (10 000 points;
    // bench/RESULTS-learn.md). The template is the same for any thread count.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut template = spat_core::learn::train_with_threads(placements, layouts, params, threads)
        .map_err(|e| e.to_string())?;
    let k_selection = crate::app::learning::selections(&template.datasets);
    let datasets = std::mem::take(&mut template.datasets);
    let datasets_json = serde_json::to_string(&DatasetsDoc {
        datasets: &datasets,
        pruned: &template.pruned,
    })
    .map_err(|e| e.to_string())?;
    let template_json = serde_json::to_string(&StoredTemplate {
        template: &template,
        k_selection,
    })
    .map_err(|e| e.to_string())?;
    let etag = etag_of(&template_json);
    template.datasets = datasets;
    Ok(Trained {
        version: NewTemplateVersion {
            task_id,
            watermark,
            placements: placements.len() as i64,
            code_version: crate::app::learning::code_version(),
            etag,
            template: template_json,
            datasets: datasets_json,
            duration_ms: start.elapsed().as_millis() as i64,
        },
        template,
    })
}

#[derive(serde::Serialize)]
struct DatasetsDoc<'a> {
    datasets: &'a [spat_core::learn::FittedDataset],
    pruned: &'a [spat_core::learn::Dataset],
}

/// Loads what a retrain of `task_id` needs: placements (with their configurations) and
/// the layouts of the task's world, and the watermark.
async fn load_inputs(
    store: &Store,
    task_id: i64,
) -> Result<(Vec<Placement>, BTreeMap<i64, Layout>, i64), StoreError> {
    let task = store.get_task(task_id).await?;
    let rows = store.task_placements(task_id).await?;
    let watermark = rows.iter().map(|r| r.placement.id).max().unwrap_or(0);
    let placements = rows
        .into_iter()
        .map(|r| (r.placement, r.configuration_id))
        .map(|(p, configuration)| Placement {
            session: p.session_id,
            configuration,
            item: p.item,
            surface: p.surface,
            pose: p.pose,
            seq: p.seq,
        })
        .collect();
    let layouts = store
        .list_configurations(task.world_id)
        .await?
        .into_iter()
        .map(|c| (c.id, c.layout))
        .collect();
    Ok((placements, layouts, watermark))
}

/// The parameters the next version of a task is trained with: a queued one-version
/// override (`POST …/train` with parameters), else the task's own (`app::learning`).
async fn next_params(
    store: &Store,
    task_id: i64,
) -> Result<(LearnParams, Option<TrainOverrideRecord>), String> {
    if let Some(o) = store
        .train_override(task_id)
        .await
        .map_err(|e| e.to_string())?
    {
        let p = serde_json::from_str(&o.params)
            .map_err(|e| format!("the queued parameters could not be read: {e}"))?;
        return Ok((p, Some(o)));
    }
    let params = match store
        .task_settings(task_id)
        .await
        .map_err(|e| e.to_string())?
    {
        Some(s) => serde_json::from_str(&s.params)
            .map_err(|e| format!("the task's parameters could not be read: {e}"))?,
        None => LearnParams::default(),
    };
    Ok((params, None))
}

/// Retrains the task of a claimed job: nothing when the newest version saw the same
/// placements with the same parameters, otherwise a new version (trained on the blocking
/// pool).
pub async fn retrain(
    store: &Store,
    job: &JobRecord,
    started_at: i64,
) -> Result<JobOutcome, String> {
    let (placements, layouts, watermark) = load_inputs(store, job.task_id)
        .await
        .map_err(|e| e.to_string())?;
    let (params, queued) = next_params(store, job.task_id).await?;
    let versions = store
        .list_template_versions(job.task_id)
        .await
        .map_err(|e| e.to_string())?;
    if let Some(latest) = versions.first()
        && latest.watermark == watermark
        && latest.placements == placements.len() as i64
    {
        let stored = store
            .get_template(job.task_id, Some(latest.version))
            .await
            .map_err(|e| e.to_string())?;
        // A version stored without parameters (or unreadable ones) was trained with the
        // defaults of its time; it counts as the defaults.
        let latest_params = stored
            .and_then(|r| serde_json::from_str::<StoredParams>(&r.template).ok())
            .map(|s| s.params)
            .unwrap_or_default();
        if latest_params == params {
            if let Some(q) = &queued {
                store
                    .consume_train_override(q)
                    .await
                    .map_err(|e| e.to_string())?;
            }
            return Ok(JobOutcome::Succeeded {
                result: serde_json::json!({"up_to_date": true, "version": latest.version}),
                version: None,
                started_at,
            });
        }
    }
    if placements.is_empty() {
        return Ok(JobOutcome::Succeeded {
            result: serde_json::json!({"skipped": "the task has no placements"}),
            version: None,
            started_at,
        });
    }
    let task_id = job.task_id;
    let trained = tokio::task::spawn_blocking(move || {
        train_task(task_id, &placements, &layouts, watermark, &params)
    })
    .await
    .map_err(|e| format!("training panicked: {e}"))??;
    if let Some(q) = &queued {
        store
            .consume_train_override(q)
            .await
            .map_err(|e| e.to_string())?;
    }
    let v = &trained.version;
    Ok(JobOutcome::Succeeded {
        result: serde_json::json!({
            "placements": v.placements,
            "watermark": v.watermark,
            "models": trained.template.models.len(),
            "duration_ms": v.duration_ms,
            "k_method": trained.template.params.k_method,
            "seed": trained.template.params.seed,
        }),
        version: Some(trained.version),
        started_at,
    })
}
