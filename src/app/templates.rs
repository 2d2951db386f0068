//! Trained templates (thesis Ch. 5–6): the immutable stored versions, parsed once and
//! cached; their JSON views with content ETags and α/δ overrides; the datasets behind a
//! version; forced retrains and the job records; pinned hypotheses (thesis §8.3).

use super::learning::{DatasetSelection, StoredExtras, StoredParams, merge_params};
use super::{AdminGrant, App, AppError, AppResult, Paged};
use crate::store::{JobRecord, Page, Pin, now_ms};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use spat_core::learn::{FailedDataset, Model, RefKind, Reference, TrainedTemplate};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use utoipa::{IntoParams, ToSchema};

/// The job kind of a retrain (the queue in `src/jobs` runs it).
pub const RETRAIN: &str = "retrain";

/// The ETag of a JSON body: a hash of the content, so equal content has an equal tag.
pub fn etag_of(json: &str) -> String {
    let h = hex::encode(Sha256::digest(json.as_bytes()));
    format!("\"{}\"", &h[..20])
}

/// A JSON body with its ETag.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    pub json: String,
    pub etag: String,
}

fn render(body: &impl Serialize) -> AppResult<Rendered> {
    let json = serde_json::to_string(body).map_err(|e| AppError::internal(e.to_string()))?;
    let etag = etag_of(&json);
    Ok(Rendered { json, etag })
}

/// Parsed versions kept at most; beyond it only each task's newest stays (a service that
/// retrains for days would otherwise keep every version it ever served).
const MAX_PARSED_VERSIONS: usize = 64;

/// Parsed template versions, keyed by (task, version); versions are immutable.
#[derive(Default)]
pub struct TemplateCache {
    map: Mutex<HashMap<(i64, i64), Arc<Loaded>>>,
}

/// The default rendering of a version, for the pins it showed.
type DefaultView = (Arc<Vec<Pin>>, Arc<Rendered>);

/// Plans of a version without overrides or a world: strategy, the pins honoured, the plan.
type PlainPlans = Vec<(
    super::placement::Strategy,
    Arc<Vec<Pin>>,
    Arc<super::placement::PlanView>,
)>;

/// A stored version, parsed, with its default view cached (for the pins it showed).
pub struct Loaded {
    rendered: Mutex<Option<DefaultView>>,
    /// Plans without overrides or a world, by strategy, for the pins they honoured.
    pub(super) plans: Mutex<PlainPlans>,
    pub version: i64,
    pub etag: String,
    pub watermark: i64,
    pub placements: i64,
    pub code_version: String,
    pub trained_at: i64,
    pub duration_ms: i64,
    pub template: TrainedTemplate,
    /// The K choice of every trained dataset (empty for versions stored before it was
    /// recorded).
    pub k_selection: Vec<DatasetSelection>,
}

/// α and δ overrides: Φ and validity recomputed from the stored models (thesis Eq. 6.1).
#[derive(Debug, Deserialize, IntoParams, Default, Clone, Copy)]
#[into_params(parameter_in = Query)]
pub struct Weights {
    /// Weight of π in Φ = α·π/δ + (1 − α)·ψ, in [0, 1] (default: the template's, 0.5).
    pub alpha: Option<f64>,
    /// Validity threshold on π, > 0 (default: the template's, 1.1).
    pub delta: Option<f64>,
}

/// The template reweighted for `w`, or `None` when `w` overrides nothing.
pub(super) fn weigh(t: &TrainedTemplate, w: Weights) -> AppResult<Option<TrainedTemplate>> {
    use super::validate::finite;
    if w.alpha.is_none() && w.delta.is_none() {
        return Ok(None);
    }
    let alpha = finite("alpha", w.alpha.unwrap_or(t.params.alpha))?;
    let delta = finite("delta", w.delta.unwrap_or(t.params.delta))?;
    if !(0.0..=1.0).contains(&alpha) {
        return Err(AppError::invalid("alpha", "must be between 0 and 1"));
    }
    if delta <= 0.0 {
        return Err(AppError::invalid("delta", "must be greater than 0"));
    }
    t.reweighted(alpha, delta)
        .map(Some)
        .map_err(|e| AppError::invalid("alpha", e.to_string()))
}

/// A pruned dataset, without its points.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PrunedDataset {
    pub key: String,
    pub item: String,
    pub reference: Reference,
    pub n: usize,
    pub reason: Option<String>,
}

/// A template version: every model sorted by Φ then π, both plans, the pins.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TemplateView {
    pub task_id: i64,
    pub version: i64,
    /// Largest placement id the training saw.
    pub watermark: i64,
    /// Placements the training saw.
    pub placements: i64,
    /// The code that trained the version: `spat <crate version>`, with the git commit when
    /// the build had one.
    pub code_version: String,
    pub trained_at: i64,
    pub duration_ms: i64,
    /// The parameters the version was trained with (a version stored before a parameter
    /// existed reads it as its default).
    pub params: spat_core::learn::LearnParams,
    /// How K was chosen for every trained dataset: method, K and the score of each K tried.
    pub k_selection: Vec<DatasetSelection>,
    pub items: Vec<String>,
    /// With `valid=true`, only the valid hypotheses, best first.
    pub models: Vec<Model>,
    pub plans: spat_core::learn::Plans,
    pub pruned: Vec<PrunedDataset>,
    pub failed: Vec<FailedDataset>,
    pub pins: Vec<Pin>,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct TemplateQuery {
    /// A stored version (default: the newest).
    pub version: Option<i64>,
    /// Only valid models (π ≤ δ): every hypothesis, best first.
    pub valid: Option<bool>,
    pub alpha: Option<f64>,
    pub delta: Option<f64>,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct VersionQuery {
    pub version: Option<i64>,
}

/// One stored version.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VersionSummary {
    pub version: i64,
    /// The content hash of the stored template: equal data and parameters give an equal
    /// tag.
    pub etag: String,
    pub watermark: i64,
    pub placements: i64,
    pub trained_at: i64,
    /// The code that trained it.
    pub code_version: String,
    /// The parameters it was trained with.
    pub params: spat_core::learn::LearnParams,
}

/// The optional body of `POST …/train`.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TrainRequest {
    /// Parameters for this one version (any subset of `LearnParams`, over the task's own).
    /// A version is trained when they differ from the newest version's, even without new
    /// placements.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<spat_core::learn::LearnParams>)]
    pub params: Option<serde_json::Value>,
}

/// A preferred hypothesis for an item (thesis §8.3).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PinInput {
    pub reference: Reference,
}

/// The reference a stored pin names.
pub(super) fn pin_reference(p: &Pin) -> Option<Reference> {
    let kind = match p.reference_kind.as_str() {
        "surface" => RefKind::Surface,
        "poi" => RefKind::Poi,
        "item" => RefKind::Item,
        _ => return None,
    };
    Some(Reference {
        kind,
        name: p.reference_name.clone(),
    })
}

fn template_view(
    id: i64,
    l: &Loaded,
    t: &TrainedTemplate,
    valid_only: bool,
    pins: Vec<Pin>,
) -> TemplateView {
    let mut models = t.models.clone();
    if valid_only {
        models.retain(|m| m.valid);
        models.sort_by(|a, b| a.pi.total_cmp(&b.pi).then_with(|| a.key.cmp(&b.key)));
    }
    TemplateView {
        task_id: id,
        version: l.version,
        watermark: l.watermark,
        placements: l.placements,
        code_version: l.code_version.clone(),
        trained_at: l.trained_at,
        duration_ms: l.duration_ms,
        params: t.params.clone(),
        k_selection: l.k_selection.clone(),
        items: t.items.clone(),
        models,
        plans: t.plans.clone(),
        pruned: t
            .pruned
            .iter()
            .map(|d| PrunedDataset {
                key: d.key.clone(),
                item: d.item.clone(),
                reference: d.reference.clone(),
                n: d.points.len(),
                reason: d.reason.clone(),
            })
            .collect(),
        failed: t.failed.clone(),
        pins,
    }
}

impl App {
    /// The version a request names (or the newest), parsed once and cached.
    pub(super) async fn load_template(
        &self,
        task_id: i64,
        version: Option<i64>,
    ) -> AppResult<Arc<Loaded>> {
        // A task that does not exist has no versions either: the first query answers both.
        let v = match version {
            Some(v) if v < 1 => return Err(AppError::invalid("version", "must be 1 or more")),
            Some(v) => v,
            None => match self.cache.task_head(&self.store, task_id).await?.version {
                Some(v) => v,
                None => {
                    self.store.get_task(task_id).await?;
                    return Err(AppError::not_found(format!(
                        "task {task_id} has no trained template yet (it trains when placements arrive, or POST …/train)"
                    )));
                }
            },
        };
        let cache = &self.templates.map;
        if let Some(hit) = cache
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&(task_id, v))
        {
            return Ok(hit.clone());
        }
        let rec = self
            .store
            .get_template(task_id, Some(v))
            .await?
            .ok_or_else(|| {
                AppError::not_found(format!("task {task_id} has no template version {v}"))
            })?;
        // Parsing a large template is CPU work: off the async runtime.
        let json = rec.template;
        let (template, extras) = tokio::task::spawn_blocking(move || {
            let t: TrainedTemplate = serde_json::from_str(&json)?;
            let x: StoredExtras = serde_json::from_str(&json)?;
            Ok::<_, serde_json::Error>((t, x))
        })
        .await
        .map_err(|e| AppError::internal(format!("template parsing panicked: {e}")))?
        .map_err(|e| AppError::internal(format!("template version {v} could not be read: {e}")))?;
        let loaded = Arc::new(Loaded {
            rendered: Mutex::new(None),
            plans: Mutex::new(Vec::new()),
            version: rec.version,
            etag: rec.etag,
            watermark: rec.watermark,
            placements: rec.placements,
            code_version: rec.code_version,
            trained_at: rec.trained_at,
            duration_ms: rec.duration_ms,
            template,
            k_selection: extras.k_selection,
        });
        let mut map = cache.lock().unwrap_or_else(|p| p.into_inner());
        if map.len() >= MAX_PARSED_VERSIONS {
            // Keep the newest version of each task (what default reads ask for); older
            // ones are parsed again when asked for.
            let mut newest: HashMap<i64, i64> = HashMap::new();
            for &(t, v) in map.keys() {
                let n = newest.entry(t).or_insert(v);
                *n = (*n).max(v);
            }
            map.retain(|(t, v), _| newest.get(t) == Some(v));
            if map.len() >= MAX_PARSED_VERSIONS {
                map.clear();
            }
        }
        map.insert((task_id, v), loaded.clone());
        Ok(loaded)
    }

    /// A template version as JSON with its ETag. The default view (no overrides) is
    /// rendered once per version and set of pins.
    pub async fn template(&self, id: i64, q: TemplateQuery) -> AppResult<Arc<Rendered>> {
        let l = self.load_template(id, q.version).await?;
        let pins = self.cache.task_head(&self.store, id).await?.pins.clone();
        if q.alpha.is_none() && q.delta.is_none() && q.valid != Some(true) {
            let cached = l.rendered.lock().unwrap_or_else(|p| p.into_inner()).clone();
            return Ok(match cached {
                Some((p, r)) if Arc::ptr_eq(&p, &pins) || p == pins => r,
                _ => {
                    let r = Arc::new(render(&template_view(
                        id,
                        &l,
                        &l.template,
                        false,
                        pins.to_vec(),
                    ))?);
                    *l.rendered.lock().unwrap_or_else(|p| p.into_inner()) = Some((pins, r.clone()));
                    r
                }
            });
        }
        let w = Weights {
            alpha: q.alpha,
            delta: q.delta,
        };
        let reweighed = weigh(&l.template, w)?;
        let t = reweighed.as_ref().unwrap_or(&l.template);
        Ok(Arc::new(render(&template_view(
            id,
            &l,
            t,
            q.valid == Some(true),
            pins.to_vec(),
        ))?))
    }

    /// Every template version of a task, newest first.
    pub async fn template_versions(&self, id: i64) -> AppResult<Vec<VersionSummary>> {
        self.store.get_task(id).await?;
        let rows = self.store.list_template_versions(id).await?;
        let docs = self.store.template_documents(id).await?;
        // Reading only the parameters still scans each document: off the async runtime.
        let recorded: HashMap<i64, (String, spat_core::learn::LearnParams)> =
            tokio::task::spawn_blocking(move || {
                docs.into_iter()
                    .map(|(v, code, json)| {
                        let p = serde_json::from_str::<StoredParams>(&json)
                            .map(|s| s.params)
                            .unwrap_or_default();
                        (v, (code, p))
                    })
                    .collect()
            })
            .await
            .map_err(|e| AppError::internal(format!("reading versions panicked: {e}")))?;
        Ok(rows
            .into_iter()
            .map(|v| {
                let (code_version, params) = recorded.get(&v.version).cloned().unwrap_or_default();
                VersionSummary {
                    version: v.version,
                    etag: v.etag,
                    watermark: v.watermark,
                    placements: v.placements,
                    trained_at: v.trained_at,
                    code_version,
                    params,
                }
            })
            .collect())
    }

    /// The datasets of Alg. 2 behind a version (stored JSON) with their ETag.
    pub async fn template_datasets(&self, id: i64, q: VersionQuery) -> AppResult<Rendered> {
        let l = self.load_template(id, q.version).await?;
        let json = self
            .store
            .template_datasets(id, l.version)
            .await?
            .ok_or_else(|| AppError::not_found("no datasets for this version"))?;
        Ok(Rendered {
            json,
            etag: format!("\"{}-d\"", l.etag.trim_matches('"')),
        })
    }

    /// Queues a retrain now; a pending retrain of the task is brought forward. With
    /// parameters, the next version is trained with them (over the task's own) instead of
    /// the task's; the retrain makes a new version whenever its parameters differ from the
    /// newest version's.
    pub async fn train(
        &self,
        _: &AdminGrant,
        id: i64,
        req: Option<TrainRequest>,
    ) -> AppResult<JobRecord> {
        self.store.get_task(id).await?;
        if let Some(v) = req.and_then(|r| r.params) {
            let base = self.task_settings(id).await?.params;
            let params = merge_params("/params", &base, &v)?;
            let json = serde_json::to_string(params.params())
                .map_err(|e| AppError::internal(e.to_string()))?;
            self.store.put_train_override(id, &json).await?;
        }
        let job = self
            .store
            .enqueue_job(RETRAIN, id, now_ms(), 5, true, 0)
            .await?;
        Ok(if job.run_at > now_ms() {
            self.store.bring_forward(job.id, now_ms()).await?
        } else {
            job
        })
    }

    pub async fn get_job(&self, id: i64) -> AppResult<JobRecord> {
        Ok(self.store.get_job(id).await?)
    }

    /// Jobs of a task, newest first.
    pub async fn list_jobs(&self, id: i64, page: Page) -> AppResult<Paged<JobRecord>> {
        self.store.get_task(id).await?;
        let (items, total) = self.store.list_jobs(id, page).await?;
        Ok(Paged::new(items, total, page))
    }

    /// Pins the hypothesis plans and placement answers use for an item.
    pub async fn put_pin(
        &self,
        _: &AdminGrant,
        id: i64,
        item: String,
        p: PinInput,
    ) -> AppResult<Pin> {
        let l = self.load_template(id, None).await?;
        if l.template.model(&item, &p.reference).is_none() {
            return Err(AppError::invalid(
                "reference",
                format!(
                    "the template has no model of {item:?} relative to {}",
                    p.reference
                ),
            ));
        }
        let kind = match p.reference.kind {
            RefKind::Surface => "surface",
            RefKind::Poi => "poi",
            RefKind::Item => "item",
        };
        let pin = Pin {
            task_id: id,
            item,
            reference_kind: kind.into(),
            reference_name: p.reference.name,
            created_at: now_ms(),
        };
        Ok(self.store.set_pin(&pin).await?)
    }

    pub async fn delete_pin(&self, _: &AdminGrant, id: i64, item: &str) -> AppResult<()> {
        self.store.get_task(id).await?;
        Ok(self.store.delete_pin(id, item).await?)
    }

    pub async fn list_pins(&self, id: i64) -> AppResult<Vec<Pin>> {
        self.store.get_task(id).await?;
        Ok(self.cache.task_head(&self.store, id).await?.pins.to_vec())
    }
}

impl App {
    /// Whether an admin marked task `id` public (false for a task that does not exist),
    /// from the read cache.
    pub async fn task_is_public(&self, id: i64) -> AppResult<bool> {
        Ok(self.cache.task_head(&self.store, id).await?.public)
    }
}
