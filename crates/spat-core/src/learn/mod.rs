//! Template learning (thesis Ch. 5–6; readings in `docs/thesis-map.md`): pure code, no I/O, deterministic for a
//! seed.
//!
//! [`train`] runs the whole pipeline: reference-frame datasets (Alg. 2, [`dataset`]), K by
//! the method of [`LearnParams::k_method`] ([`kselect`]: the noise-aware default, or the
//! thesis's cross-validation, Alg. 1, [`kfold`]), EM (§2.4, [`gmm`]), π/ψ/Φ ([`ranking`]),
//! the sorted template with validity ([`template`]) and both execution orders ([`plan`]).
//! Inputs are sorted canonically first, so the result does not depend on their order.
//! Values equal up to a relative 1e-9 tie and follow the documented tie order ([`ties`]).
//!
//! What the serving layer calls:
//! - [`train`]`(placements, layouts, params) -> TrainedTemplate` (JSON-serialisable: params,
//!   every model, trained datasets with points/flags/labels/components, pruned and failed
//!   datasets, both default plans); [`build_datasets`] alone for plotting raw datasets;
//! - [`TrainedTemplate::reweighted`]`(alpha, delta)`: Φ, validity, order and plans for other
//!   α/δ without retraining;
//! - [`TrainedTemplate::query`] / [`TrainedTemplate::query_in_world`] (Eq. 5.1) and
//!   [`TrainedTemplate::hypotheses`] (every valid model, best first);
//! - [`TrainedTemplate::greedy_plan`] / [`TrainedTemplate::optimal_plan`] with
//!   [`PlanOptions`] (pinned model per item, present surfaces/POI types);
//! - [`sample_poses`] / [`sample_world_poses`] from a model's Gaussian, seeded.

pub mod dataset;
pub mod gmm;
pub mod grounding;
pub mod kfold;
pub mod kselect;
pub mod params;
pub mod plan;
pub mod ranking;
pub mod template;
pub mod ties;

pub use dataset::{DataPoint, Dataset, DatasetSet, RefKind, Reference, build_datasets};
pub use gmm::{Component, FitReport, GmmError};
pub use kfold::KSelection;
pub use kselect::{KMethod, select_and_fit, select_and_fit_threads};
pub use params::{LearnParams, ParamError, ValidParams};
pub use plan::{
    Plan, PlanError, PlanKind, PlanOptions, PlanStep, greedy_plan, optimal_cost_dijkstra,
    optimal_plan,
};
pub use template::{
    FailedDataset, FittedDataset, Hypothesis, Model, Plans, TrainedTemplate, World, WorldPose,
    sample_poses, sample_world_poses,
};

use crate::geometry::Pose;
use crate::model::{Layout, Placement};
use crate::rng::{derive_seed, sub_seed};
use gmm::Point;
use kselect::background_log_density;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use thiserror::Error;
use utoipa::ToSchema;

/// Errors of [`train`] (bad inputs; per-dataset EM failures are reported in the result).
#[derive(Debug, Clone, PartialEq, Error, Serialize, Deserialize, ToSchema)]
pub enum LearnError {
    #[error("invalid parameters: {0}")]
    InvalidParams(String),
    #[error("placement {index} is invalid: {reason}")]
    InvalidPlacement { index: usize, reason: String },
    #[error("configuration {configuration} is not among the layouts")]
    UnknownConfiguration { configuration: i64 },
    #[error("surface {surface} is not in configuration {configuration}")]
    UnknownSurface { configuration: i64, surface: String },
    #[error("no placements")]
    NoPlacements,
}

/// Seed of a dataset's K choice and EM: from the task seed and the number of points only,
/// never the dataset's name, so datasets that hold the same points up to a rigid
/// transform (an item relative to a surface and to a POI at a fixed offset on it) get
/// the same partitions and starts, hence the same fit and π (`docs/thesis-map.md`).
pub fn dataset_seed(task_seed: u64, n: usize) -> u64 {
    sub_seed(derive_seed(task_seed, "dataset"), n as u64, 0)
}

/// Trains one dataset: K by [`LearnParams::k_method`], EM on all points, π/ψ/Φ of the
/// best cluster.
pub fn train_dataset(ds: &Dataset, params: &ValidParams) -> Result<(Model, FittedDataset), String> {
    train_dataset_k(ds, params, None)
}

/// [`train_dataset`] with K fixed instead of chosen (`None`: chosen by the K method; a
/// fixed K still uses the method's mixture, with or without background).
pub fn train_dataset_k(
    ds: &Dataset,
    params: &ValidParams,
    k: Option<usize>,
) -> Result<(Model, FittedDataset), String> {
    let points: Vec<Point> = ds
        .points
        .iter()
        .map(|p| [p.pose.x, p.pose.y, p.pose.theta])
        .collect();
    let before: Vec<bool> = ds.points.iter().map(|p| p.before).collect();
    let seed = dataset_seed(params.seed, points.len());
    let (selection, fit) = match k {
        None => kselect::select_and_fit(&points, params, seed).map_err(|e| e.to_string())?,
        Some(k) => {
            let background = if params.k_method.has_background() {
                background_log_density(&points)
            } else {
                None
            };
            let fit = gmm::fit_with_background(
                &points,
                k,
                &kfold::em_settings(params),
                sub_seed(seed, 0, 0),
                background,
            )
            .map_err(|e| e.to_string())?;
            let selection = KSelection {
                k,
                folds: 0,
                cap: k,
                scores: vec![],
                method: params.k_method,
            };
            (selection, fit)
        }
    };
    let mut labels = fit.gmm.labels(&points);
    let mut ranked = ranking::rank(&points, &labels, selection.k);
    if ranked.is_none() && fit.gmm.background.is_some() {
        // The background explains all but single points: rank the Gaussians' own
        // clusters instead, as a mixture without background would.
        let mut gaussians = fit.gmm.clone();
        gaussians.background = None;
        labels = gaussians.labels(&points);
        ranked = ranking::rank(&points, &labels, selection.k);
    }
    let ranked = ranked.ok_or_else(|| "no cluster has 2 or more points".to_string())?;
    let psi = ranking::psi(&fit.gmm, ranked.cluster, &points, &labels, &before);
    let c = &fit.gmm.components[ranked.cluster];
    let mut model = Model {
        key: ds.key.clone(),
        item: ds.item.clone(),
        reference: ds.reference.clone(),
        pi: ranked.pi,
        psi,
        phi: 0.0,
        valid: false,
        n: points.len(),
        k: selection.k,
        log_likelihood: fit.report.log_likelihood,
        iterations: fit.report.iterations,
        converged: fit.report.converged,
        cluster: ranked.cluster,
        cluster_size: ranked.cluster_size,
        mean: Pose::new(c.mean[0], c.mean[1], c.mean[2]),
        covariance: c.covariance,
    };
    model.reweigh(params.alpha, params.delta);
    let fitted = FittedDataset {
        dataset: ds.clone(),
        labels,
        components: fit.gmm.components.clone(),
        background: fit.gmm.background,
        cluster_pis: ranked.cluster_pis,
        selection,
        fit: fit.report,
    };
    Ok((model, fitted))
}

/// Trains the template of a task from its placements and the world configurations they
/// were made in (configuration id → layout), on the calling thread (a job worker runs
/// several jobs at once; [`train_with_threads`] spreads one task's datasets over threads).
/// The result is identical for any thread count and any input order.
pub fn train(
    placements: &[Placement],
    layouts: &BTreeMap<i64, Layout>,
    params: &LearnParams,
) -> Result<TrainedTemplate, LearnError> {
    train_with_threads(placements, layouts, params, 1)
}

/// [`train`] with an explicit number of worker threads (1 = on the calling thread).
pub fn train_with_threads(
    placements: &[Placement],
    layouts: &BTreeMap<i64, Layout>,
    params: &LearnParams,
    threads: usize,
) -> Result<TrainedTemplate, LearnError> {
    let params = params
        .clone()
        .check()
        .map_err(|e| LearnError::InvalidParams(e.0))?;
    let params = &params;
    if placements.is_empty() {
        return Err(LearnError::NoPlacements);
    }
    let set = build_datasets(placements, layouts, params.delta_prune)?;
    let mut items: Vec<String> = placements.iter().map(|p| p.item.clone()).collect();
    items.sort();
    items.dedup();
    let kept: Vec<&Dataset> = set.kept().collect();
    let results = run_parallel(&kept, threads.max(1), |ds| train_dataset(ds, params));
    let mut models = Vec::new();
    let mut datasets = Vec::new();
    let mut failed = Vec::new();
    for (ds, r) in kept.iter().zip(results) {
        match r {
            Ok((m, f)) => {
                models.push(m);
                datasets.push(f);
            }
            Err(reason) => failed.push(FailedDataset {
                key: ds.key.clone(),
                item: ds.item.clone(),
                reference: ds.reference.clone(),
                n: ds.points.len(),
                reason,
            }),
        }
    }
    template::sort_models(&mut models);
    let plans = template::default_plans(&models, &items);
    Ok(TrainedTemplate {
        params: params.params().clone(),
        items,
        total_placements: set.total_placements,
        min_points: set.min_points,
        models,
        datasets,
        pruned: set.pruned().cloned().collect(),
        failed,
        plans,
    })
}

/// Maps `f` over `inputs` on `threads` scoped threads (work shared by an atomic counter),
/// returning results in input order.
pub(crate) fn run_parallel<T: Sync, R: Send>(
    inputs: &[T],
    threads: usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    if threads <= 1 || inputs.len() <= 1 {
        return inputs.iter().map(f).collect();
    }
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..inputs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..threads.min(inputs.len()) {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= inputs.len() {
                        break;
                    }
                    let r = f(&inputs[i]);
                    out.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(r);
                }
            });
        }
    });
    out.into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.expect("every input is mapped"))
        .collect()
}
