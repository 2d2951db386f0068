//! Models and templates (thesis Eq. 5.1, 5.2, 6.1; `docs/thesis-map.md`).
//!
//! A template is the list of all models of a task, sorted by Φ then π; a model is valid
//! when π ≤ δ. The Eq. 5.1 query returns, for an item and the objects present, the valid
//! model with the smallest π whose reference is present, with the pose in the reference
//! frame and, given a world, in the world frame; [`sample_poses`] draws poses from the
//! chosen Gaussian for a robot that needs a collision-free spot. [`TrainedTemplate::reweighted`]
//! recomputes Φ, validity, order and plans for other α/δ without retraining.

use super::LearnError;
use super::dataset::{Dataset, RefKind, Reference};
use super::gmm::{Background, Component, FitReport, sample_gaussian};
use super::kfold::KSelection;
use super::params::LearnParams;
use super::plan::{Plan, PlanError, PlanOptions, greedy_plan, optimal_plan};
use super::ranking::phi;
use super::ties::tie_classes;
use crate::geometry::Pose;
use crate::model::Layout;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use utoipa::ToSchema;

/// One placement model λ: item i relative to reference o, from the GMM of D(i | o).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Model {
    /// Dataset key `item|kind:name`.
    pub key: String,
    pub item: String,
    pub reference: Reference,
    /// Eq. 5.2 (smaller is better).
    pub pi: f64,
    /// Likelihood-weighted share of points placed before the reference (thesis Eq. 6.3 as `docs/thesis-map.md` reads it).
    pub psi: f64,
    /// α·π/δ + (1 − α)·ψ.
    pub phi: f64,
    /// π ≤ δ.
    pub valid: bool,
    /// Points of the dataset.
    pub n: usize,
    /// Gaussian components, as chosen by the K method of the parameters.
    pub k: usize,
    /// Total log-likelihood of the dataset under the final mixture.
    pub log_likelihood: f64,
    pub iterations: usize,
    pub converged: bool,
    /// Component index of the chosen cluster, and its number of points.
    pub cluster: usize,
    pub cluster_size: usize,
    /// Placement: the chosen cluster's mean in the reference frame.
    pub mean: Pose,
    /// Covariance of (x, y, θ) of the chosen cluster.
    pub covariance: [[f64; 3]; 3],
}

impl Model {
    /// Recomputes Φ and validity for α and δ.
    pub fn reweigh(&mut self, alpha: f64, delta: f64) {
        self.phi = phi(self.pi, self.psi, alpha, delta);
        self.valid = self.pi <= delta;
    }
}

/// A trained dataset, for plotting: points, flags, hard labels and every component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct FittedDataset {
    pub dataset: Dataset,
    /// Hard cluster of each point (same order as `dataset.points`); `components.len()`
    /// for points the background explains best.
    pub labels: Vec<usize>,
    pub components: Vec<Component>,
    /// The uniform background component of a noise-aware K method.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub background: Option<Background>,
    /// π_c of each component (`null` below 2 points).
    pub cluster_pis: Vec<Option<f64>>,
    pub selection: KSelection,
    pub fit: FitReport,
}

/// A kept dataset that yielded no model, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct FailedDataset {
    pub key: String,
    pub item: String,
    pub reference: Reference,
    pub n: usize,
    pub reason: String,
}

/// Greedy and optimal plans of a template with default options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Plans {
    pub greedy: Option<Plan>,
    pub optimal: Option<Plan>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The result of training one task: stored as a JSON template version.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TrainedTemplate {
    /// Parameters the template was computed with (α/δ as last reweighted).
    pub params: LearnParams,
    /// Items of the task, sorted.
    pub items: Vec<String>,
    /// |D|.
    pub total_placements: usize,
    /// δ_prune·|D|.
    pub min_points: f64,
    /// Every model, sorted by Φ, then π, then key.
    pub models: Vec<Model>,
    /// Trained datasets, by key.
    pub datasets: Vec<FittedDataset>,
    /// Datasets pruned by Alg. 2 (with their points and the reason).
    pub pruned: Vec<Dataset>,
    /// Kept datasets without a model (degenerate data, no cluster of ≥ 2 points).
    pub failed: Vec<FailedDataset>,
    pub plans: Plans,
}

/// The pose of an item's model in the world frame, for one instance of its reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct WorldPose {
    /// Surface name, POI instance name, or `item#index`.
    pub reference_instance: String,
    /// The reference instance's pose in the world frame.
    pub frame: Pose,
    /// The model's mean in the world frame.
    pub pose: Pose,
}

/// Answer of the Eq. 5.1 query.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Hypothesis {
    pub model: Model,
    /// The model's mean in the reference frame.
    pub pose_in_reference: Pose,
    /// One world pose per instance of the reference (empty without a world).
    pub world: Vec<WorldPose>,
}

/// A world for queries: a configuration and the world-frame poses of items present.
#[derive(Debug, Clone, Copy)]
pub struct World<'a> {
    pub layout: &'a Layout,
    pub items: &'a BTreeMap<String, Vec<Pose>>,
}

impl World<'_> {
    /// References present: every surface, every POI type, every item with a pose.
    pub fn present(&self) -> BTreeSet<Reference> {
        let mut out = BTreeSet::new();
        for s in self.layout.surfaces() {
            out.insert(Reference::surface(&s.name));
            for p in &s.poi {
                out.insert(Reference::poi(&p.poi_type));
            }
        }
        for (i, poses) in self.items {
            if !poses.is_empty() {
                out.insert(Reference::item(i));
            }
        }
        out
    }

    /// World-frame poses of every instance of a reference.
    pub fn frames(&self, r: &Reference) -> Vec<(String, Pose)> {
        match r.kind {
            RefKind::Surface => self
                .layout
                .surface_in_world(&r.name)
                .map(|p| (r.name.clone(), p))
                .into_iter()
                .collect(),
            RefKind::Poi => {
                let mut v = Vec::new();
                for room in &self.layout.rooms {
                    for s in &room.surface {
                        for p in s.poi.iter().filter(|p| p.poi_type == r.name) {
                            v.push((
                                p.name.clone(),
                                room.position.compose(&s.position).compose(&p.position),
                            ));
                        }
                    }
                }
                v
            }
            RefKind::Item => self
                .items
                .get(&r.name)
                .map(|ps| {
                    ps.iter()
                        .enumerate()
                        .map(|(i, p)| (format!("{}#{i}", r.name), *p))
                        .collect()
                })
                .unwrap_or_default(),
        }
    }
}

impl TrainedTemplate {
    /// Valid models of `item`, best (smallest π) first, optionally only those whose
    /// reference is in `present` (multi-hypothesis answer).
    pub fn hypotheses(&self, item: &str, present: Option<&BTreeSet<Reference>>) -> Vec<&Model> {
        let v: Vec<&Model> = self
            .models
            .iter()
            .filter(|m| {
                m.item == item && m.valid && present.is_none_or(|p| p.contains(&m.reference))
            })
            .collect();
        let pis: Vec<f64> = v.iter().map(|m| m.pi).collect();
        let class = tie_classes(&pis);
        let mut ranked: Vec<(usize, &Model)> = class.into_iter().zip(v).collect();
        ranked.sort_by(|(ca, a), (cb, b)| ca.cmp(cb).then_with(|| a.reference.cmp(&b.reference)));
        ranked.into_iter().map(|(_, m)| m).collect()
    }

    /// Eq. 5.1: the valid model of `item` with the smallest π whose reference is present.
    pub fn query(&self, item: &str, present: &BTreeSet<Reference>) -> Option<Hypothesis> {
        self.hypotheses(item, Some(present))
            .first()
            .map(|m| Hypothesis {
                model: (*m).clone(),
                pose_in_reference: m.mean,
                world: vec![],
            })
    }

    /// Eq. 5.1 in a world: the best valid model whose reference is present there, with the
    /// mean in the world frame for every instance of the reference. The same answer
    /// `POST /tasks/{id}/place` serves: see [`super::grounding::place`].
    pub fn query_in_world(&self, item: &str, world: &World<'_>) -> Option<Hypothesis> {
        super::grounding::query_in_world(self, item, world)
    }

    /// The model of `item` relative to `reference`, if any.
    pub fn model(&self, item: &str, reference: &Reference) -> Option<&Model> {
        self.models
            .iter()
            .find(|m| m.item == item && &m.reference == reference)
    }

    /// The same template with Φ, validity, order and plans recomputed for `alpha` and
    /// `delta` — no retraining.
    pub fn reweighted(&self, alpha: f64, delta: f64) -> Result<TrainedTemplate, LearnError> {
        let mut params = self.params.clone();
        params.alpha = alpha;
        params.delta = delta;
        params.validate().map_err(LearnError::InvalidParams)?;
        let mut t = self.clone();
        t.params = params;
        for m in &mut t.models {
            m.reweigh(alpha, delta);
        }
        sort_models(&mut t.models);
        t.plans = default_plans(&t.models, &t.items);
        Ok(t)
    }

    /// Greedy plan (Alg. 3) with caller options.
    pub fn greedy_plan(&self, opts: &PlanOptions) -> Result<Plan, PlanError> {
        greedy_plan(&self.models, &self.items, opts)
    }

    /// Optimal plan (Alg. 4) with caller options (pins, present references).
    pub fn optimal_plan(&self, opts: &PlanOptions) -> Result<Plan, PlanError> {
        optimal_plan(&self.models, &self.items, opts)
    }
}

/// Template order: Φ, then π (values equal up to a relative 1e-9 tie), then the tie
/// order: reference kind (surface < POI < item), reference name, item name.
pub fn sort_models(models: &mut [Model]) {
    let phis: Vec<f64> = models.iter().map(|m| m.phi).collect();
    let pis: Vec<f64> = models.iter().map(|m| m.pi).collect();
    let (phi_class, pi_class) = (tie_classes(&phis), tie_classes(&pis));
    let mut keyed: Vec<(usize, usize, Model)> = models
        .iter()
        .cloned()
        .enumerate()
        .map(|(i, m)| (phi_class[i], pi_class[i], m))
        .collect();
    keyed.sort_by(|a, b| {
        (a.0, a.1)
            .cmp(&(b.0, b.1))
            .then_with(|| a.2.reference.cmp(&b.2.reference))
            .then_with(|| a.2.item.cmp(&b.2.item))
    });
    for (slot, (_, _, m)) in models.iter_mut().zip(keyed) {
        *slot = m;
    }
}

/// Both plans with default options.
pub fn default_plans(models: &[Model], items: &[String]) -> Plans {
    let opts = PlanOptions::default();
    let greedy = greedy_plan(models, items, &opts);
    let optimal = optimal_plan(models, items, &opts);
    let error = optimal.as_ref().err().map(|e| e.to_string());
    Plans {
        greedy: greedy.ok(),
        optimal: optimal.ok(),
        error,
    }
}

/// Draws `n` poses (in the reference frame) from the model's Gaussian N(mean, Σ), θ
/// wrapped; deterministic for `seed`. Empty if the covariance is not positive definite.
pub fn sample_poses(model: &Model, n: usize, seed: u64) -> Vec<Pose> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mean = [model.mean.x, model.mean.y, model.mean.theta];
    (0..n)
        .map_while(|_| {
            sample_gaussian(&mean, &model.covariance, &mut rng).map(|p| Pose::new(p[0], p[1], p[2]))
        })
        .collect()
}

/// [`sample_poses`] expressed in the world frame of one reference instance (`frame`, e.g.
/// a [`WorldPose::frame`] of a [`Hypothesis`]).
pub fn sample_world_poses(model: &Model, frame: &Pose, n: usize, seed: u64) -> Vec<Pose> {
    sample_poses(model, n, seed)
        .iter()
        .map(|p| frame.compose(p))
        .collect()
}
