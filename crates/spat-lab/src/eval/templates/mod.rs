//! `spat eval tower|pyramid|household` (thesis §5.4, §6.3): generate demonstrations as the
//! thesis describes them, train, and print the thesis's tables with its numbers beside
//! ours, plus the greedy and optimal plans.
//!
//! - `tower` (§6.3.1, Tables 6.1, 6.2): 5 blocks, 25 demonstrations in the correct order.
//! - `pyramid` (§6.3.2, Appendix Tables 1–4): 6 blocks in 3 rows, 4 conditions × 25.
//! - `household` (§5.4, §6.3.3, Tables 5.1–5.3, Appendix Table 5): the demo world's crowd
//!   (25 % noisy users) for the magazine, dishes, table-setting and napkin tasks, with the
//!   thesis's numbers of placements.
//!
//! The thesis's pyramid tables name the world frame `P_chair`; it is our surface `world`.

use super::EvalOptions;
use serde::Serialize;
use spat_core::learn::{
    KMethod, LearnParams, Model, Plan, Plans, RefKind, Reference, TrainedTemplate, train,
};
use spat_core::model::{Layout, Placement};
use std::collections::BTreeMap;
use std::fmt::Write;

mod blocks;
mod household;
#[cfg(test)]
mod tests;

pub use household::napkin_ok;

use blocks::{pyramid, tower};
use household::household;

/// One row of a thesis table: item, reference, printed value.
type Row = (&'static str, Reference, f64);

/// Runs one template-learning experiment and returns the printed report.
pub fn run(name: &str, opts: &EvalOptions) -> anyhow::Result<String> {
    let seeds: Vec<u64> = (0..opts.seeds.max(1) as u64)
        .map(|i| opts.seed + i)
        .collect();
    let runs: Vec<Experiment> = seeds
        .iter()
        .map(|&seed| match name {
            "tower" => tower(seed),
            "pyramid" => pyramid(seed),
            "household" => household(seed),
            other => anyhow::bail!("unknown experiment {other:?}: tower, pyramid or household"),
        })
        .collect::<anyhow::Result<_>>()?;
    if opts.json {
        return Ok(serde_json::to_string_pretty(&runs)?);
    }
    let mut out = String::new();
    let first = &runs[0];
    for part in &first.parts {
        out.push_str(&part.text);
        out.push('\n');
    }
    if runs.len() > 1 {
        writeln!(
            out,
            "== Over {} seeds ({}..={}) ==",
            runs.len(),
            seeds[0],
            seeds[seeds.len() - 1]
        )?;
        for (i, part) in first.parts.iter().enumerate() {
            let hits = runs.iter().filter(|r| r.parts[i].expected_plan).count();
            writeln!(
                out,
                "{:<48} thesis finding reproduced in {hits}/{} seeds",
                part.title,
                runs.len()
            )?;
        }
    }
    Ok(out)
}

/// One seed of an experiment.
#[derive(Debug, Serialize)]
pub struct Experiment {
    pub experiment: String,
    pub seed: u64,
    pub parts: Vec<Part>,
}

/// One trained task with its printed report.
#[derive(Debug, Serialize)]
pub struct Part {
    pub title: String,
    pub placements: usize,
    /// The thesis's finding is reproduced: its optimal plan (tower; napkin up to ties),
    /// rows bottom to top (pyramid), both magazine hypotheses valid, dishes into the sink,
    /// spoon and fork best relative to the plate (table setting).
    pub expected_plan: bool,
    /// Every model, sorted by Φ then π.
    pub models: Vec<Model>,
    pub plans: Plans,
    /// Every model and both plans with K by the thesis's Alg. 1, for comparison.
    pub alg1_models: Vec<Model>,
    pub alg1_plans: Option<Plans>,
    #[serde(skip)]
    pub template: TrainedTemplate,
    #[serde(skip)]
    pub text: String,
}

impl Part {
    fn new(
        title: String,
        placements: usize,
        expected_plan: bool,
        template: TrainedTemplate,
        text: String,
    ) -> Part {
        Part {
            title,
            placements,
            expected_plan,
            models: template.models.clone(),
            plans: template.plans.clone(),
            template,
            alg1_models: vec![],
            alg1_plans: None,
            text,
        }
    }

    /// Adds the same task trained with Alg. 1, and the side-by-side comparison.
    fn beside(mut self, alg1: TrainedTemplate) -> Part {
        side_by_side(&mut self.text, &self.template, &alg1);
        self.alg1_models = alg1.models;
        self.alg1_plans = Some(alg1.plans);
        self
    }
}

fn fmt_ref(r: &Reference) -> String {
    match r.kind {
        RefKind::Surface => format!("S_{}", r.name),
        RefKind::Poi => format!("P_{}", r.name),
        RefKind::Item => format!("I_{}", r.name),
    }
}

fn fmt_plan(p: Option<&Plan>) -> String {
    let Some(p) = p else {
        return "  (no plan)\n".into();
    };
    let mut s = String::new();
    for st in &p.steps {
        let _ = writeln!(
            s,
            "  {}-w.r.t.-{}  (π = {:.4}, Φ = {:.4}{})",
            st.item,
            fmt_ref(&st.reference),
            st.pi,
            st.phi,
            if st.valid { "" } else { ", invalid" }
        );
    }
    let _ = writeln!(
        s,
        "  cost {:.4} (Σπ {:.4}, ΣΦ {:.4}){}",
        p.cost,
        p.total_pi,
        p.total_phi,
        if p.used_all_models {
            "; all models used"
        } else {
            ""
        }
    );
    if let Some(n) = &p.note {
        let _ = writeln!(s, "  note: {n}");
    }
    s
}

fn plan_steps(p: Option<&Plan>) -> Vec<(String, Reference)> {
    p.map(|p| {
        p.steps
            .iter()
            .map(|s| (s.item.clone(), s.reference.clone()))
            .collect()
    })
    .unwrap_or_default()
}

/// Table with the thesis's value beside ours; `phi` picks Φ instead of π.
fn table(
    out: &mut String,
    title: &str,
    rows: &[Row],
    t: &TrainedTemplate,
    phi: bool,
    extra_valid: bool,
) {
    let what = if phi { "Φ" } else { "π" };
    let _ = writeln!(out, "{title}");
    let _ = writeln!(
        out,
        "  {:<14} {:<18} {:>9} {:>9} {:>8} {:>8} {:>8} {:>4} {:>5} valid",
        "λ^i",
        "λ^Θo",
        format!("{what} thesis"),
        format!("{what} ours"),
        "π",
        "ψ",
        "Φ",
        "K",
        "n"
    );
    let mut shown = Vec::new();
    for (item, r, v) in rows {
        let m = t.model(item, r);
        shown.push((item.to_string(), r.clone()));
        match m {
            Some(m) => {
                let _ = writeln!(
                    out,
                    "  {:<14} {:<18} {:>9.4} {:>9.4} {:>8.4} {:>8.4} {:>8.4} {:>4} {:>5} {}",
                    item,
                    fmt_ref(r),
                    v,
                    if phi { m.phi } else { m.pi },
                    m.pi,
                    m.psi,
                    m.phi,
                    m.k,
                    m.n,
                    if m.valid { "yes" } else { "no" }
                );
            }
            None => {
                let pruned = t
                    .pruned
                    .iter()
                    .find(|d| d.item == *item && &d.reference == r)
                    .map(|d| d.points.len());
                let why =
                    pruned.map_or("no dataset".to_string(), |n| format!("pruned ({n} points)"));
                let _ = writeln!(
                    out,
                    "  {:<14} {:<18} {:>9.4} {:>9} {why}",
                    item,
                    fmt_ref(r),
                    v,
                    "—"
                );
            }
        }
    }
    if extra_valid {
        let extra: Vec<_> = t
            .models
            .iter()
            .filter(|m| m.valid && !shown.contains(&(m.item.clone(), m.reference.clone())))
            .collect();
        if !extra.is_empty() {
            let _ = writeln!(out, "  ours only (valid, not in the thesis's table):");
            for m in extra {
                let _ = writeln!(
                    out,
                    "  {:<14} {:<18} {:>9} {:>9.4} {:>8.4} {:>8.4} {:>8.4} {:>4} {:>5} yes",
                    m.item,
                    fmt_ref(&m.reference),
                    "—",
                    if phi { m.phi } else { m.pi },
                    m.pi,
                    m.psi,
                    m.phi,
                    m.k,
                    m.n
                );
            }
        }
    }
    let valid = t.models.iter().filter(|m| m.valid).count();
    let _ = writeln!(
        out,
        "  models: {} ({} valid), datasets pruned: {}, failed: {}",
        t.models.len(),
        valid,
        t.pruned.len(),
        t.failed.len()
    );
}

fn params(seed: u64) -> LearnParams {
    LearnParams {
        seed,
        ..Default::default()
    }
}

/// Trains with the default parameters (K by the noise-aware default) and, for the side
/// by side comparison, with the thesis's Alg. 1.
fn train_pair(
    ps: &[Placement],
    layouts: &BTreeMap<i64, Layout>,
    seed: u64,
) -> anyhow::Result<(TrainedTemplate, TrainedTemplate)> {
    let t = train(ps, layouts, &params(seed))?;
    let alg1 = train(
        ps,
        layouts,
        &LearnParams {
            k_method: KMethod::ThesisCv,
            ..params(seed)
        },
    )?;
    Ok((t, alg1))
}

/// One line per plan: `item|reference` steps and the cost.
fn plan_line(p: Option<&Plan>) -> String {
    match p {
        None => "(no plan)".into(),
        Some(p) => format!(
            "{}  (cost {:.4}{})",
            p.steps
                .iter()
                .map(|s| format!("{}|{}", s.item, fmt_ref(&s.reference)))
                .collect::<Vec<_>>()
                .join(" → "),
            p.cost,
            if p.used_all_models {
                ", all models"
            } else {
                ""
            }
        ),
    }
}

/// Valid hypotheses per item and both plans of two templates, side by side.
fn side_by_side(out: &mut String, t: &TrainedTemplate, alg1: &TrainedTemplate) {
    let name = |t: &TrainedTemplate| t.params.k_method.name();
    let _ = writeln!(
        out,
        "Side by side — K by {} (default) | K by {} (thesis Alg. 1):",
        name(t),
        name(alg1)
    );
    for item in &t.items {
        let hyps = |t: &TrainedTemplate| {
            let v: Vec<String> = t
                .hypotheses(item, None)
                .iter()
                .map(|m| format!("{} π {:.3} K {}", fmt_ref(&m.reference), m.pi, m.k))
                .collect();
            if v.is_empty() {
                "none valid".to_string()
            } else {
                v.join(", ")
            }
        };
        let _ = writeln!(out, "  {item} valid hypotheses:");
        let _ = writeln!(out, "    {:<10} {}", name(t), hyps(t));
        let _ = writeln!(out, "    {:<10} {}", name(alg1), hyps(alg1));
    }
    for (what, a, b) in [
        (
            "greedy",
            t.plans.greedy.as_ref(),
            alg1.plans.greedy.as_ref(),
        ),
        (
            "optimal",
            t.plans.optimal.as_ref(),
            alg1.plans.optimal.as_ref(),
        ),
    ] {
        let _ = writeln!(out, "  {what} plan:");
        let _ = writeln!(out, "    {:<10} {}", name(t), plan_line(a));
        let _ = writeln!(out, "    {:<10} {}", name(alg1), plan_line(b));
    }
}

fn sref(n: &str) -> Reference {
    Reference::surface(n)
}
fn iref(n: &str) -> Reference {
    Reference::item(n)
}
fn pref(n: &str) -> Reference {
    Reference::poi(n)
}

fn plans_text(out: &mut String, t: &TrainedTemplate) {
    let _ = writeln!(out, "Greedy (Alg. 3, by π):");
    out.push_str(&fmt_plan(t.plans.greedy.as_ref()));
    let _ = writeln!(out, "Optimal (Alg. 4, by Φ):");
    out.push_str(&fmt_plan(t.plans.optimal.as_ref()));
}
