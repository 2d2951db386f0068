//! One retrain: load a task's placements and layouts, train (thesis Ch. 5–6, off the async
//! runtime), and hand the new version to the store with the job's outcome.

use crate::app::templates::etag_of;
use crate::store::{JobOutcome, JobRecord, NewTemplateVersion, Store, StoreError};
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
    let mut template =
        spat_core::learn::train(placements, layouts, params).map_err(|e| e.to_string())?;
    let datasets = std::mem::take(&mut template.datasets);
    let datasets_json = serde_json::to_string(&DatasetsDoc {
        datasets: &datasets,
        pruned: &template.pruned,
    })
    .map_err(|e| e.to_string())?;
    let template_json = serde_json::to_string(&template).map_err(|e| e.to_string())?;
    let etag = etag_of(&template_json);
    template.datasets = datasets;
    Ok(Trained {
        version: NewTemplateVersion {
            task_id,
            watermark,
            placements: placements.len() as i64,
            code_version: concat!("spat ", env!("CARGO_PKG_VERSION")).to_string(),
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

/// Retrains the task of a claimed job: nothing when the newest version saw the same
/// placements, otherwise a new version (trained on the blocking pool).
pub async fn retrain(
    store: &Store,
    job: &JobRecord,
    started_at: i64,
) -> Result<JobOutcome, String> {
    let (placements, layouts, watermark) = load_inputs(store, job.task_id)
        .await
        .map_err(|e| e.to_string())?;
    let versions = store
        .list_template_versions(job.task_id)
        .await
        .map_err(|e| e.to_string())?;
    if let Some(latest) = versions.first()
        && latest.watermark == watermark
        && latest.placements == placements.len() as i64
    {
        return Ok(JobOutcome::Succeeded {
            result: serde_json::json!({"up_to_date": true, "version": latest.version}),
            version: None,
            started_at,
        });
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
        train_task(
            task_id,
            &placements,
            &layouts,
            watermark,
            &LearnParams::default(),
        )
    })
    .await
    .map_err(|e| format!("training panicked: {e}"))??;
    let v = &trained.version;
    Ok(JobOutcome::Succeeded {
        result: serde_json::json!({
            "placements": v.placements,
            "watermark": v.watermark,
            "models": trained.template.models.len(),
            "duration_ms": v.duration_ms,
        }),
        version: Some(trained.version),
        started_at,
    })
}
