//! Execution order of a template (thesis §5.5.1, §6.2.3): greedy by π (thesis Alg. 3) and optimal by Φ
//! (Alg. 4 and the lowest-cost path of §6.2.3).
//!
//! Optimal: states are the sets S of items still to place; from S, placing item i with
//! model m costs Φ(m) and is allowed only when m's reference is a surface or POI (present
//! in the world), or an item not in S. The plan is the cheapest path from the full set to
//! ∅, computed by an exact dynamic programme over u32 bitmasks (`C(∅) = 0`,
//! `C(S) = min_{i∈S} Φ*(i, S) + C(S∖{i})`); [`optimal_cost_dijkstra`] runs Dijkstra on the
//! explicit petgraph graph of Alg. 4 and must agree. Valid models are used first; if they
//! cannot place every item, all models are used and the plan says so. Ties (values equal
//! up to a relative 1e-9, [`super::ties`]) are broken deterministically: surface < POI < item, then reference name, then item name.
//! A caller may pin one model per item; the plan then uses exactly that model.

use super::dataset::{RefKind, Reference};
use super::template::Model;
use super::ties::{less, tie_classes, ties};
use petgraph::algo::dijkstra;
use petgraph::graph::{DiGraph, NodeIndex};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use thiserror::Error;
use utoipa::ToSchema;

/// Largest item count of the exact optimal planner (2^24 states, about 200 MB).
pub const MAX_OPTIMAL_ITEMS: usize = 24;
/// Largest item count of the explicit Dijkstra graph.
pub const MAX_DIJKSTRA_ITEMS: usize = 16;

/// Planner errors.
#[derive(Debug, Clone, PartialEq, Error, Serialize, Deserialize, ToSchema)]
pub enum PlanError {
    #[error("{items} items exceed the exact planner's limit of {limit}")]
    TooManyItems { items: usize, limit: usize },
    #[error("pinned model {item} | {reference} does not exist")]
    UnknownPin { item: String, reference: Reference },
}

/// Which planner made a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlanKind {
    /// Alg. 3, by π.
    Greedy,
    /// Alg. 4 + lowest-cost path, by Φ.
    Optimal,
}

/// Caller preferences.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PlanOptions {
    /// Item → the reference of the model the plan must use for it (a preferred hypothesis).
    #[serde(default)]
    pub pins: BTreeMap<String, Reference>,
    /// Surfaces and POI types present in the world; `None` means all are.
    #[serde(default)]
    pub present: Option<BTreeSet<Reference>>,
}

/// One step: place `item` relative to `reference` with the model's mean.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PlanStep {
    pub item: String,
    pub reference: Reference,
    pub pi: f64,
    pub phi: f64,
    pub valid: bool,
    pub pinned: bool,
}

/// An execution order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Plan {
    pub kind: PlanKind,
    pub steps: Vec<PlanStep>,
    /// Σ of the ranking the planner minimises (π for greedy, Φ for optimal).
    pub cost: f64,
    pub total_pi: f64,
    pub total_phi: f64,
    /// Valid models could not place every item, so all models were used.
    pub used_all_models: bool,
    /// Every placeable item is placed.
    pub complete: bool,
    /// Items no model can place (no model at all, or references never available).
    pub unplaced: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

#[derive(Debug, Clone)]
struct Cand {
    item: usize,
    /// Index of the reference item, for item references.
    ref_item: Option<usize>,
    model: usize,
    rank: f64,
}

fn tie_key<'a>(models: &'a [Model], c: &Cand) -> (RefKind, &'a str, &'a str) {
    let m = &models[c.model];
    (m.reference.kind, m.reference.name.as_str(), m.item.as_str())
}

/// Candidates per item (sorted by rank then tie key), after pins, presence and validity.
fn candidates(
    models: &[Model],
    items: &[String],
    opts: &PlanOptions,
    valid_only: bool,
    by_phi: bool,
) -> Result<Vec<Vec<Cand>>, PlanError> {
    let index: BTreeMap<&str, usize> = items
        .iter()
        .enumerate()
        .map(|(i, s)| (s.as_str(), i))
        .collect();
    for (item, reference) in &opts.pins {
        if !models
            .iter()
            .any(|m| &m.item == item && &m.reference == reference)
        {
            return Err(PlanError::UnknownPin {
                item: item.clone(),
                reference: reference.clone(),
            });
        }
    }
    let mut out: Vec<Vec<Cand>> = vec![Vec::new(); items.len()];
    for (mi, m) in models.iter().enumerate() {
        let Some(&item) = index.get(m.item.as_str()) else {
            continue;
        };
        let pin = opts.pins.get(&m.item);
        if let Some(p) = pin {
            if p != &m.reference {
                continue;
            }
        } else if valid_only && !m.valid {
            continue;
        }
        let ref_item = match m.reference.kind {
            RefKind::Item => match index.get(m.reference.name.as_str()) {
                Some(&j) if j != item => Some(j),
                _ => continue,
            },
            _ => {
                if let Some(present) = &opts.present
                    && !present.contains(&m.reference)
                {
                    continue;
                }
                None
            }
        };
        out[item].push(Cand {
            item,
            ref_item,
            model: mi,
            rank: if by_phi { m.phi } else { m.pi },
        });
    }
    for cs in &mut out {
        let ranks: Vec<f64> = cs.iter().map(|c| c.rank).collect();
        let class = tie_classes(&ranks);
        let mut keyed: Vec<(usize, Cand)> = class.into_iter().zip(cs.drain(..)).collect();
        keyed.sort_by(|(ca, a), (cb, b)| {
            ca.cmp(cb)
                .then_with(|| tie_key(models, a).cmp(&tie_key(models, b)))
        });
        cs.extend(keyed.into_iter().map(|(_, c)| c));
    }
    Ok(out)
}

fn make_plan(kind: PlanKind, models: &[Model], chosen: &[Cand], opts: &PlanOptions) -> Plan {
    let steps: Vec<PlanStep> = chosen
        .iter()
        .map(|c| {
            let m = &models[c.model];
            PlanStep {
                item: m.item.clone(),
                reference: m.reference.clone(),
                pi: m.pi,
                phi: m.phi,
                valid: m.valid,
                pinned: opts.pins.contains_key(&m.item),
            }
        })
        .collect();
    let total_pi = steps.iter().map(|s| s.pi).sum();
    let total_phi = steps.iter().map(|s| s.phi).sum();
    Plan {
        kind,
        cost: if kind == PlanKind::Greedy {
            total_pi
        } else {
            total_phi
        },
        steps,
        total_pi,
        total_phi,
        used_all_models: false,
        complete: true,
        unplaced: vec![],
        note: None,
    }
}

/// Items with no candidate in the all-models set; they are left out and reported.
fn unplaceable(all: &[Vec<Cand>], items: &[String]) -> Vec<usize> {
    (0..items.len()).filter(|&i| all[i].is_empty()).collect()
}

/// Greedy Alg. 3 over the candidate lists; `None` when stuck.
fn greedy_run(models: &[Model], cands: &[Vec<Cand>], todo: &[usize]) -> Option<Vec<Cand>> {
    let mut remaining: BTreeSet<usize> = todo.iter().copied().collect();
    let mut out = Vec::new();
    while !remaining.is_empty() {
        let mut best: Option<&Cand> = None;
        for &i in &remaining {
            // Candidates are sorted: the first available one is the item's best.
            if let Some(c) = cands[i]
                .iter()
                .find(|c| c.ref_item.is_none_or(|j| !remaining.contains(&j)))
            {
                let better = match best {
                    None => true,
                    Some(b) => {
                        less(c.rank, b.rank)
                            || (ties(c.rank, b.rank) && tie_key(models, c) < tie_key(models, b))
                    }
                };
                if better {
                    best = Some(c);
                }
            }
        }
        let c = best?.clone();
        remaining.remove(&c.item);
        out.push(c);
    }
    Some(out)
}

/// Greedy template execution (Alg. 3): repeatedly the model with the smallest π whose item
/// is still to place and whose reference is in the world.
pub fn greedy_plan(
    models: &[Model],
    items: &[String],
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    plan_with(models, items, opts, PlanKind::Greedy)
}

/// Optimal execution order by Φ (Alg. 4, exact subset DP).
pub fn optimal_plan(
    models: &[Model],
    items: &[String],
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    plan_with(models, items, opts, PlanKind::Optimal)
}

fn plan_with(
    models: &[Model],
    items: &[String],
    opts: &PlanOptions,
    kind: PlanKind,
) -> Result<Plan, PlanError> {
    let by_phi = kind == PlanKind::Optimal;
    let all = candidates(models, items, opts, false, by_phi)?;
    let skip = unplaceable(&all, items);
    let todo: Vec<usize> = (0..items.len()).filter(|i| !skip.contains(i)).collect();
    if by_phi && todo.len() > MAX_OPTIMAL_ITEMS {
        return Err(PlanError::TooManyItems {
            items: todo.len(),
            limit: MAX_OPTIMAL_ITEMS,
        });
    }
    let run = |cands: &[Vec<Cand>]| {
        if by_phi {
            dp_run(models, cands, &todo)
        } else {
            greedy_run(models, cands, &todo)
        }
    };
    let valid = candidates(models, items, opts, true, by_phi)?;
    let (chosen, used_all) = match run(&valid) {
        Some(c) => (Some(c), false),
        None => (run(&all), true),
    };
    let mut plan = match chosen {
        Some(c) => make_plan(kind, models, &c, opts),
        None => {
            let mut p = make_plan(kind, models, &[], opts);
            p.complete = false;
            p.note = Some("no order places every item: item references form a cycle".into());
            p
        }
    };
    plan.used_all_models = used_all;
    plan.unplaced = skip.iter().map(|&i| items[i].clone()).collect();
    if used_all && plan.complete {
        plan.note =
            Some("valid models (π ≤ δ) cannot place every item: all models were used".into());
    }
    if !plan.unplaced.is_empty() {
        plan.complete = false;
        let n = format!("no model places {}", plan.unplaced.join(", "));
        plan.note = Some(match plan.note.take() {
            Some(o) => format!("{o}; {n}"),
            None => n,
        });
    }
    Ok(plan)
}

/// Exact subset DP. Bit b of a state stands for `todo[b]`.
fn dp_run(models: &[Model], cands: &[Vec<Cand>], todo: &[usize]) -> Option<Vec<Cand>> {
    let n = todo.len();
    if n == 0 {
        return Some(vec![]);
    }
    // Re-index candidates to bit positions; references outside `todo` are never placeable.
    let bit_of: BTreeMap<usize, usize> = todo.iter().enumerate().map(|(b, &i)| (i, b)).collect();
    struct C {
        ref_mask: u32,
        rank: f64,
        src: usize,
    }
    let mut pool: Vec<Cand> = Vec::new();
    let per_bit: Vec<Vec<C>> = todo
        .iter()
        .map(|&i| {
            cands[i]
                .iter()
                .filter_map(|c| {
                    let ref_mask = match c.ref_item {
                        None => 0,
                        Some(j) => 1u32 << *bit_of.get(&j)?,
                    };
                    pool.push(c.clone());
                    Some(C {
                        ref_mask,
                        rank: c.rank,
                        src: pool.len() - 1,
                    })
                })
                .collect()
        })
        .collect();
    let full: u32 = if n == 32 { u32::MAX } else { (1u32 << n) - 1 };
    let size = full as usize + 1;
    let mut cost = vec![f64::INFINITY; size];
    let mut choice = vec![u32::MAX; size];
    cost[0] = 0.0;
    for s in 1..=full {
        let mut best = f64::INFINITY;
        let mut best_c = u32::MAX;
        let mut bits = s;
        while bits != 0 {
            let b = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let rest = s & !(1u32 << b);
            let cr = cost[rest as usize];
            if cr == f64::INFINITY {
                continue;
            }
            // The first candidate whose reference is not still to place.
            let Some(c) = per_bit[b].iter().find(|c| c.ref_mask & s == 0) else {
                continue;
            };
            let total = c.rank + cr;
            let better = if best_c == u32::MAX || less(total, best) {
                true
            } else if ties(total, best) {
                tie_key(models, &pool[c.src]) < tie_key(models, &pool[best_c as usize])
            } else {
                false
            };
            if better {
                best = total;
                best_c = c.src as u32;
            }
        }
        cost[s as usize] = best;
        choice[s as usize] = best_c;
    }
    if !cost[full as usize].is_finite() {
        return None;
    }
    let mut s = full;
    let mut out = Vec::with_capacity(n);
    while s != 0 {
        let c = pool[choice[s as usize] as usize].clone();
        s &= !(1u32 << bit_of[&c.item]);
        out.push(c);
    }
    Some(out)
}

/// The optimal cost by Dijkstra on the explicit subset graph of Alg. 4 (petgraph), with
/// the same candidate rules and fallback as [`optimal_plan`]; for checking the DP. `None`
/// when no order places every placeable item.
pub fn optimal_cost_dijkstra(
    models: &[Model],
    items: &[String],
    opts: &PlanOptions,
) -> Result<Option<f64>, PlanError> {
    let all = candidates(models, items, opts, false, true)?;
    let skip = unplaceable(&all, items);
    let todo: Vec<usize> = (0..items.len()).filter(|i| !skip.contains(i)).collect();
    if todo.len() > MAX_DIJKSTRA_ITEMS {
        return Err(PlanError::TooManyItems {
            items: todo.len(),
            limit: MAX_DIJKSTRA_ITEMS,
        });
    }
    let valid = candidates(models, items, opts, true, true)?;
    Ok(dijkstra_run(&valid, &todo).or_else(|| dijkstra_run(&all, &todo)))
}

fn dijkstra_run(cands: &[Vec<Cand>], todo: &[usize]) -> Option<f64> {
    let n = todo.len();
    let bit_of: BTreeMap<usize, usize> = todo.iter().enumerate().map(|(b, &i)| (i, b)).collect();
    let size = 1usize << n;
    let mut g: DiGraph<u32, f64> = DiGraph::with_capacity(size, 0);
    let nodes: Vec<NodeIndex> = (0..size).map(|s| g.add_node(s as u32)).collect();
    for s in 1..size {
        for (b, &i) in todo.iter().enumerate() {
            if s & (1 << b) == 0 {
                continue;
            }
            let u = s & !(1 << b);
            for c in &cands[i] {
                let ok = match c.ref_item {
                    None => true,
                    Some(j) => match bit_of.get(&j) {
                        Some(&jb) => s & (1 << jb) == 0,
                        None => false,
                    },
                };
                // Alg. 4 gives disallowed edges weight ∞; leaving them out is the same.
                if ok {
                    g.add_edge(nodes[s], nodes[u], c.rank);
                }
            }
        }
    }
    let dist = dijkstra(&g, nodes[size - 1], Some(nodes[0]), |e| *e.weight());
    dist.get(&nodes[0]).copied()
}
