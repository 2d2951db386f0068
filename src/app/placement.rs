//! Using a template in a world: the Eq. 5.1 placement answer and the execution plans of
//! Alg. 3/4, grounded in a configuration or the robot's own layout. The answers are what
//! `spat_core::learn::grounding` computes; this module resolves the inputs (version,
//! α/δ, world, pins) and runs the computation off the async runtime.

use super::templates::{Loaded, Weights, pin_reference, weigh};
use super::validate::{self, finite_pose};
use super::{App, AppError, AppResult};
use serde::{Deserialize, Serialize};
use spat_core::geometry::Pose;
use spat_core::learn::grounding::{self, GroundedStep};
use spat_core::learn::{
    Hypothesis, Model, Plan, PlanOptions, Reference, TrainedTemplate, World, sample_poses,
    sample_world_poses,
};
use spat_core::model::Layout;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use utoipa::{IntoParams, ToSchema};

/// The world a robot asks about: a stored configuration, or its own layout, plus the
/// world-frame poses of items already placed.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct WorldInput {
    /// A configuration of the task's world.
    #[serde(default)]
    pub configuration_id: Option<i64>,
    /// The robot's own rooms, surfaces and POIs (instead of a configuration).
    #[serde(default)]
    pub layout: Option<Layout>,
    /// World-frame poses of items present, by item type.
    #[serde(default)]
    pub items: BTreeMap<String, Vec<Pose>>,
}

/// Eq. 5.1: where to put `item` given what is present.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaceRequest {
    pub item: String,
    /// References present (surfaces, POI types, item types). Default: everything in the
    /// world given below, or every reference when no world is given.
    #[serde(default)]
    pub present: Option<Vec<Reference>>,
    #[serde(flatten)]
    pub world: WorldInput,
    /// Poses to sample from the chosen Gaussian (0–1000), for a collision-free spot.
    #[serde(default)]
    #[schema(maximum = 1000)]
    pub samples: usize,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub version: Option<i64>,
    #[serde(default)]
    pub alpha: Option<f64>,
    #[serde(default)]
    pub delta: Option<f64>,
}

/// The answer: the best valid model (or the pinned one), its pose in the reference and
/// world frames, its Gaussian, samples, and the other valid hypotheses.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PlaceResponse {
    pub task_id: i64,
    pub version: i64,
    pub hypothesis: Hypothesis,
    /// True when the task's pin for this item chose the model.
    pub pinned: bool,
    /// Samples in the reference frame.
    pub samples: Vec<Pose>,
    /// The same samples in the world frame of the first reference instance.
    pub samples_in_world: Vec<Pose>,
    /// Every other valid hypothesis whose reference is present, best first.
    pub alternatives: Vec<Model>,
}

/// Which planner orders the steps.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, ToSchema, PartialEq)]
#[serde(rename_all = "snake_case")]
#[schema(as = PlanStrategy)]
pub enum Strategy {
    /// Alg. 4: cheapest total Φ over the subset graph.
    #[default]
    Optimal,
    /// Alg. 3: by π.
    Greedy,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct PlanQuery {
    pub strategy: Option<Strategy>,
    pub alpha: Option<f64>,
    pub delta: Option<f64>,
    pub version: Option<i64>,
    /// Ground the plan's poses in this configuration of the task's world.
    pub configuration_id: Option<i64>,
}

/// A plan grounded in the robot's own world.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    #[serde(default)]
    pub strategy: Strategy,
    #[serde(default)]
    pub alpha: Option<f64>,
    #[serde(default)]
    pub delta: Option<f64>,
    #[serde(default)]
    pub version: Option<i64>,
    #[serde(flatten)]
    pub world: WorldInput,
}

impl From<PlanQuery> for PlanRequest {
    fn from(q: PlanQuery) -> PlanRequest {
        PlanRequest {
            strategy: q.strategy.unwrap_or_default(),
            alpha: q.alpha,
            delta: q.delta,
            version: q.version,
            world: WorldInput {
                configuration_id: q.configuration_id,
                ..WorldInput::default()
            },
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PlanView {
    pub task_id: i64,
    pub version: i64,
    pub strategy: Strategy,
    pub plan: Plan,
    /// The steps in the world frame, when a configuration or layout was given.
    pub grounded: Option<Vec<GroundedStep>>,
}

/// At most this many samples, without a world or reweighting, a placement answer is
/// computed on the request's own task.
const SMALL_SAMPLES: usize = 100;

/// Runs CPU work (reweighting re-plans, Alg. 4 search, sampling) on the blocking pool.
async fn off_runtime<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> AppResult<T> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(|e| AppError::internal(format!("the computation panicked: {e}")))
}

/// The loaded version reweighted for `w` (`None`: use it as stored), off the runtime.
async fn reweigh(l: &Arc<Loaded>, w: Weights) -> AppResult<Option<TrainedTemplate>> {
    if w.alpha.is_none() && w.delta.is_none() {
        return Ok(None);
    }
    let l = l.clone();
    off_runtime(move || weigh(&l.template, w)).await?
}

impl App {
    /// The layout a request names: a configuration of the task's world, or the robot's
    /// own (validated), or none. Item poses must be finite.
    async fn world_layout(&self, task_id: i64, w: &WorldInput) -> AppResult<Option<Layout>> {
        for (item, poses) in &w.items {
            for (i, p) in poses.iter().enumerate() {
                finite_pose(&format!("items.{item}[{i}]"), p)?;
            }
        }
        match (&w.configuration_id, &w.layout) {
            (Some(_), Some(_)) => Err(AppError::invalid(
                "layout",
                "give a configuration_id or a layout, not both",
            )),
            (Some(c), None) => {
                let task = self.store.get_task(task_id).await?;
                let cfg = self.store.get_configuration(*c).await.map_err(|_| {
                    AppError::invalid(
                        "configuration_id",
                        format!("configuration {c} does not exist"),
                    )
                })?;
                if cfg.world_id != task.world_id {
                    return Err(AppError::invalid(
                        "configuration_id",
                        "is not a configuration of the task's world",
                    ));
                }
                Ok(Some(cfg.layout))
            }
            (None, Some(l)) => {
                validate::layout("layout", l)?;
                Ok(Some(l.clone()))
            }
            (None, None) => Ok(None),
        }
    }

    /// Where should the robot put this item? (Eq. 5.1, `grounding::place`.)
    pub async fn place(&self, id: i64, r: PlaceRequest) -> AppResult<PlaceResponse> {
        if r.samples > 1000 {
            return Err(AppError::invalid("samples", "must be at most 1000"));
        }
        let l = self.load_template(id, r.version).await?;
        let w = Weights {
            alpha: r.alpha,
            delta: r.delta,
        };
        let reweighed = reweigh(&l, w).await?;
        if !l.template.items.contains(&r.item) {
            return Err(AppError::invalid(
                "item",
                format!("{:?} is not an item of this template", r.item),
            ));
        }
        let layout = self.world_layout(id, &r.world).await?;
        let r_small = r.samples <= SMALL_SAMPLES && layout.is_none() && reweighed.is_none();
        let pin = self
            .cache
            .task_head(&self.store, id)
            .await?
            .pins
            .iter()
            .find(|p| p.item == r.item)
            .and_then(pin_reference);
        let answer = move || {
            let t = reweighed.as_ref().unwrap_or(&l.template);
            let world = layout.as_ref().map(|layout| World {
                layout,
                items: &r.world.items,
            });
            let present: BTreeSet<Reference> = match (&r.present, &world) {
                (Some(p), _) => p.iter().cloned().collect(),
                (None, Some(w)) => w.present(),
                (None, None) => t.models.iter().map(|m| m.reference.clone()).collect(),
            };
            let a = grounding::place(t, &r.item, &present, world.as_ref(), pin.as_ref())
                .ok_or_else(|| {
                    AppError::invalid(
                        "item",
                        format!(
                            "no valid model of {:?} has its reference present (δ = {})",
                            r.item, t.params.delta
                        ),
                    )
                })?;
            let model = &a.hypothesis.model;
            let samples = sample_poses(model, r.samples, r.seed);
            let samples_in_world = a
                .hypothesis
                .world
                .first()
                .map(|w| sample_world_poses(model, &w.frame, r.samples, r.seed))
                .unwrap_or_default();
            Ok(PlaceResponse {
                task_id: id,
                version: l.version,
                pinned: a.pinned,
                hypothesis: a.hypothesis,
                samples,
                samples_in_world,
                alternatives: a.alternatives,
            })
        };
        // Eq. 5.1 over one item's models with a few samples takes microseconds: answered
        // in place, where a hop to the blocking pool would cost more than the work.
        if r_small {
            answer()
        } else {
            off_runtime(answer).await?
        }
    }

    /// The execution order (Alg. 3 greedy or Alg. 4 optimal), honouring pins and, given a
    /// world, only its surfaces and POI types, with the steps grounded in that world.
    pub async fn plan(&self, id: i64, r: PlanRequest) -> AppResult<PlanView> {
        let l = self.load_template(id, r.version).await?;
        let head_pins = self.cache.task_head(&self.store, id).await?.pins.clone();
        // Without overrides or a world the plan depends only on the (immutable) version,
        // the strategy and the pins: computed once per version, strategy and pins.
        let plain = r.alpha.is_none()
            && r.delta.is_none()
            && r.world.configuration_id.is_none()
            && r.world.layout.is_none();
        if plain {
            let plans = l.plans.lock().unwrap_or_else(|p| p.into_inner());
            if let Some((_, _, v)) = plans.iter().find(|(s, p, _)| {
                *s == r.strategy && (Arc::ptr_eq(p, &head_pins) || *p == head_pins)
            }) {
                return Ok(PlanView::clone(v));
            }
        }
        let w = Weights {
            alpha: r.alpha,
            delta: r.delta,
        };
        let reweighed = reweigh(&l, w).await?;
        let layout = self.world_layout(id, &r.world).await?;
        let pins = head_pins
            .iter()
            .filter_map(|p| pin_reference(p).map(|rf| (p.item.clone(), rf)))
            .collect();
        let loaded = l.clone();
        let view = off_runtime(move || {
            let t = reweighed.as_ref().unwrap_or(&l.template);
            let opts = PlanOptions {
                pins,
                present: layout.as_ref().map(grounding::plan_references),
            };
            let plan = match r.strategy {
                Strategy::Optimal => t.optimal_plan(&opts),
                Strategy::Greedy => t.greedy_plan(&opts),
            }
            .map_err(|e| AppError::Unprocessable {
                kind: "no-plan",
                detail: e.to_string(),
            })?;
            let grounded = layout
                .as_ref()
                .map(|lay| grounding::ground_plan(&plan, t, lay, &r.world.items));
            Ok::<_, AppError>(PlanView {
                task_id: id,
                version: l.version,
                strategy: r.strategy,
                plan,
                grounded,
            })
        })
        .await??;
        if plain {
            let mut plans = loaded.plans.lock().unwrap_or_else(|p| p.into_inner());
            plans.retain(|(s, _, _)| *s != view.strategy);
            plans.push((view.strategy, head_pins, Arc::new(view.clone())));
        }
        Ok(view)
    }
}
