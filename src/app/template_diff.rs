//! What changed between two template versions of a task (thesis Ch. 5–6): the
//! parameters, hypotheses added and removed, hypotheses whose rank among the item's
//! models (by Φ, Eq. 6.1), π (Eq. 5.2), Φ, K or validity changed, and both default plans
//! (Alg. 3/4) step by step.

use super::{App, AppError, AppResult};
use serde::{Deserialize, Serialize};
use spat_core::learn::{LearnParams, Model, Plan, Reference, TrainedTemplate};
use std::collections::BTreeMap;
use utoipa::{IntoParams, ToSchema};

/// Values closer than this (relative) count as equal, as ties do in `spat_core::learn`.
const EQUAL_REL: f64 = 1e-9;

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DiffQuery {
    /// The older version (default: the one before `to`).
    pub from: Option<i64>,
    /// The newer version (default: the newest).
    pub to: Option<i64>,
}

/// One hypothesis, briefly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct HypothesisBrief {
    /// `item|reference`.
    pub key: String,
    pub item: String,
    pub reference: Reference,
    /// Position among the item's models by Φ, 1 = best.
    pub rank: usize,
    pub pi: f64,
    pub phi: f64,
    pub k: usize,
    pub valid: bool,
}

/// A hypothesis in both versions whose rank, π, Φ, K or validity changed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct HypothesisChange {
    pub key: String,
    pub from: HypothesisBrief,
    pub to: HypothesisBrief,
    pub rank_changed: bool,
    /// π(to) − π(from).
    pub pi_delta: f64,
    /// Φ(to) − Φ(from).
    pub phi_delta: f64,
}

/// A parameter whose value differs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ParamChange {
    pub name: String,
    #[schema(value_type = Object)]
    pub from: serde_json::Value,
    #[schema(value_type = Object)]
    pub to: serde_json::Value,
}

/// One plan in both versions, as `item|reference` steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PlanDiff {
    pub from: Vec<String>,
    pub to: Vec<String>,
    /// Same steps in the same order.
    pub same: bool,
    /// Index of the first step that differs (absent when the plans are the same).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_difference: Option<usize>,
}

/// The difference between two versions of a task's template.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TemplateDiff {
    pub task_id: i64,
    pub from: i64,
    pub to: i64,
    pub params: Vec<ParamChange>,
    /// Hypotheses only `to` has.
    pub added: Vec<HypothesisBrief>,
    /// Hypotheses only `from` has.
    pub removed: Vec<HypothesisBrief>,
    /// Hypotheses in both whose rank, π, Φ, K or validity changed, by key.
    pub changed: Vec<HypothesisChange>,
    pub greedy_plan: PlanDiff,
    pub optimal_plan: PlanDiff,
}

fn briefs(t: &TrainedTemplate) -> BTreeMap<String, HypothesisBrief> {
    // `models` is sorted by Φ (then π, then key), so the order within an item is its rank.
    let mut rank: BTreeMap<&str, usize> = BTreeMap::new();
    t.models
        .iter()
        .map(|m: &Model| {
            let r = rank.entry(m.item.as_str()).or_default();
            *r += 1;
            (
                m.key.clone(),
                HypothesisBrief {
                    key: m.key.clone(),
                    item: m.item.clone(),
                    reference: m.reference.clone(),
                    rank: *r,
                    pi: m.pi,
                    phi: m.phi,
                    k: m.k,
                    valid: m.valid,
                },
            )
        })
        .collect()
}

fn differs(a: f64, b: f64) -> bool {
    (a - b).abs() > EQUAL_REL * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

fn steps(p: &Option<Plan>) -> Vec<String> {
    p.as_ref()
        .map(|p| {
            p.steps
                .iter()
                .map(|s| format!("{}|{}", s.item, s.reference.name))
                .collect()
        })
        .unwrap_or_default()
}

fn plan_diff(a: &Option<Plan>, b: &Option<Plan>) -> PlanDiff {
    let (from, to) = (steps(a), steps(b));
    let first_difference = (0..from.len().max(to.len())).find(|&i| from.get(i) != to.get(i));
    PlanDiff {
        same: first_difference.is_none(),
        first_difference,
        from,
        to,
    }
}

fn param_changes(a: &LearnParams, b: &LearnParams) -> Vec<ParamChange> {
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) =
        (serde_json::to_value(a), serde_json::to_value(b))
    else {
        return Vec::new();
    };
    a.iter()
        .filter(|(k, v)| b.get(*k) != Some(*v))
        .map(|(k, v)| ParamChange {
            name: k.clone(),
            from: v.clone(),
            to: b.get(k).cloned().unwrap_or_default(),
        })
        .collect()
}

/// The difference from template `a` (version `from`) to `b` (version `to`).
pub fn diff(
    task_id: i64,
    from: i64,
    a: &TrainedTemplate,
    to: i64,
    b: &TrainedTemplate,
) -> TemplateDiff {
    let (old, new) = (briefs(a), briefs(b));
    let added = new
        .iter()
        .filter(|(k, _)| !old.contains_key(*k))
        .map(|(_, v)| v.clone())
        .collect();
    let removed = old
        .iter()
        .filter(|(k, _)| !new.contains_key(*k))
        .map(|(_, v)| v.clone())
        .collect();
    let changed = old
        .iter()
        .filter_map(|(k, o)| {
            let n = new.get(k)?;
            let moved = o.rank != n.rank;
            let any = moved
                || o.k != n.k
                || o.valid != n.valid
                || differs(o.pi, n.pi)
                || differs(o.phi, n.phi);
            any.then(|| HypothesisChange {
                key: k.clone(),
                from: o.clone(),
                to: n.clone(),
                rank_changed: moved,
                pi_delta: n.pi - o.pi,
                phi_delta: n.phi - o.phi,
            })
        })
        .collect();
    TemplateDiff {
        task_id,
        from,
        to,
        params: param_changes(&a.params, &b.params),
        added,
        removed,
        changed,
        greedy_plan: plan_diff(&a.plans.greedy, &b.plans.greedy),
        optimal_plan: plan_diff(&a.plans.optimal, &b.plans.optimal),
    }
}

impl App {
    /// What changed between two versions of task `id`'s template.
    pub async fn template_diff(&self, id: i64, q: DiffQuery) -> AppResult<TemplateDiff> {
        for (field, v) in [("from", q.from), ("to", q.to)] {
            if v.is_some_and(|v| v < 1) {
                return Err(AppError::invalid(field, "must be 1 or more"));
            }
        }
        let to = self.load_template(id, q.to).await?;
        let from_v = match q.from {
            Some(v) => v,
            None if to.version > 1 => to.version - 1,
            None => {
                return Err(AppError::invalid(
                    "from",
                    "the task has one version only; name two versions",
                ));
            }
        };
        let from = self.load_template(id, Some(from_v)).await?;
        Ok(diff(
            id,
            from.version,
            &from.template,
            to.version,
            &to.template,
        ))
    }
}
