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
use crate::blocks::{self, PyramidCondition, TOWER_BLOCKS, WORLD};
use crate::demo;
use serde::Serialize;
use spat_core::learn::{
    LearnParams, Model, Plan, Plans, RefKind, Reference, TrainedTemplate, train,
};
use spat_core::model::Layout;
use std::collections::BTreeMap;
use std::fmt::Write;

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
            text,
        }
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

fn sref(n: &str) -> Reference {
    Reference::surface(n)
}
fn iref(n: &str) -> Reference {
    Reference::item(n)
}
fn pref(n: &str) -> Reference {
    Reference::poi(n)
}

// ---------------------------------------------------------------- tower (§6.3.1)

const TOWER_PI: [(&str, &str, f64, f64); 25] = [
    ("1", "2", 0.0273, 0.5124),
    ("2", "1", 0.0273, 0.0124),
    ("3", "1", 0.0502, 0.0228),
    ("1", "3", 0.0502, 0.5228),
    ("2", "3", 0.0230, 0.5104),
    ("3", "2", 0.0230, 0.0104),
    ("1", "4", 0.0749, 0.5340),
    ("2", "4", 0.0479, 0.5217),
    ("3", "4", 0.0258, 0.5117),
    ("1", "5", 0.0995, 0.5452),
    ("2", "5", 0.0725, 0.5329),
    ("3", "5", 0.0501, 0.5228),
    ("1", "w", 0.0478, 0.0217),
    ("2", "w", 0.0444, 0.0202),
    ("3", "w", 0.0492, 0.0223),
    ("4", "1", 0.0749, 0.0340),
    ("5", "1", 0.0995, 0.0452),
    ("4", "2", 0.0479, 0.0217),
    ("5", "2", 0.0725, 0.0329),
    ("4", "3", 0.0258, 0.0117),
    ("5", "3", 0.0501, 0.0228),
    ("4", "5", 0.0262, 0.5119),
    ("5", "4", 0.0262, 0.0228),
    ("4", "w", 0.0607, 0.0276),
    ("5", "w", 0.0860, 0.0391),
];

fn block(n: &str) -> &'static str {
    TOWER_BLOCKS[n.parse::<usize>().unwrap_or(1) - 1]
}

fn tower(seed: u64) -> anyhow::Result<Experiment> {
    let ps = blocks::tower(25, seed);
    let t = train(&ps, &blocks::world_layouts(), &params(seed))?;
    let rows = |phi: bool| -> Vec<Row> {
        TOWER_PI
            .iter()
            .map(|(a, b, pi, ph)| {
                (
                    block(a),
                    if *b == "w" {
                        sref(WORLD)
                    } else {
                        iref(block(b))
                    },
                    if phi { *ph } else { *pi },
                )
            })
            .collect()
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "== Tower (thesis §6.3.1): 5 blocks, 25 demonstrations, seed {seed} =="
    );
    table(
        &mut out,
        "Table 6.1: π-based models",
        &rows(false),
        &t,
        false,
        false,
    );
    let _ = writeln!(
        out,
        "Greedy (Alg. 3, by π) — thesis: block2|S_world → block3|block2 → block4|block3 → block5|block4 → block1|block2"
    );
    out.push_str(&fmt_plan(t.plans.greedy.as_ref()));
    table(
        &mut out,
        "Table 6.2: Φ-based models (α = 0.5; the thesis's Φ(b5|b4) = 0.0228 is a typo for 0.0119)",
        &rows(true),
        &t,
        true,
        false,
    );
    let _ = writeln!(
        out,
        "Optimal (Alg. 4, by Φ) — thesis: block1|S_world → block2|block1 → block3|block2 → block4|block3 → block5|block4"
    );
    out.push_str(&fmt_plan(t.plans.optimal.as_ref()));
    let chain: Vec<(String, Reference)> = (0..5)
        .map(|i| {
            (
                TOWER_BLOCKS[i].to_string(),
                if i == 0 {
                    sref(WORLD)
                } else {
                    iref(TOWER_BLOCKS[i - 1])
                },
            )
        })
        .collect();
    let expected = plan_steps(t.plans.optimal.as_ref()) == chain;
    Ok(Experiment {
        experiment: "tower".into(),
        seed,
        parts: vec![Part::new("tower".into(), ps.len(), expected, t, out)],
    })
}

// ---------------------------------------------------------------- pyramid (§6.3.2)

/// Appendix Tables 1–4: per condition, Φ of (item, reference) with `c` the world frame.
const PYRAMID_TABLES: [[(&str, &str, f64); 36]; 4] = [
    [
        ("lb", "c", 0.3482),
        ("lb", "mb", 0.5063),
        ("lb", "db", 0.4542),
        ("lb", "lg", 0.5796),
        ("lb", "dg", 0.5209),
        ("lb", "r", 0.6390),
        ("mb", "c", 0.3480),
        ("mb", "lb", 0.0063),
        ("mb", "db", 0.5100),
        ("mb", "lg", 0.5516),
        ("mb", "dg", 0.5173),
        ("mb", "r", 0.6551),
        ("db", "c", 0.3499),
        ("db", "lb", 0.0992),
        ("db", "mb", 0.0636),
        ("db", "lg", 0.5125),
        ("db", "dg", 0.5533),
        ("db", "r", 0.6256),
        ("lg", "c", 0.9019),
        ("lg", "lb", 0.0795),
        ("lg", "mb", 0.1112),
        ("lg", "db", 1.0000),
        ("lg", "dg", 0.5338),
        ("lg", "r", 0.5733),
        ("dg", "c", 0.8976),
        ("dg", "lb", 0.0838),
        ("dg", "mb", 0.0689),
        ("dg", "db", 0.1144),
        ("dg", "lg", 0.0989),
        ("dg", "r", 0.5503),
        ("r", "c", 0.8971),
        ("r", "lb", 0.1750),
        ("r", "mb", 0.5000),
        ("r", "db", 0.1724),
        ("r", "lg", 0.0741),
        ("r", "dg", 0.1133),
    ],
    [
        ("lb", "c", 0.4414),
        ("lb", "mb", 0.2553),
        ("lb", "db", 0.2558),
        ("lb", "lg", 0.5072),
        ("lb", "dg", 0.5061),
        ("lb", "r", 0.6127),
        ("mb", "c", 0.4419),
        ("mb", "lb", 0.2553),
        ("mb", "db", 0.2520),
        ("mb", "lg", 0.5079),
        ("mb", "dg", 0.5069),
        ("mb", "r", 0.6124),
        ("db", "c", 0.3330),
        ("db", "lb", 0.2558),
        ("db", "mb", 0.2520),
        ("db", "lg", 0.5076),
        ("db", "dg", 0.5064),
        ("db", "r", 0.5940),
        ("lg", "c", 0.6946),
        ("lg", "lb", 0.0072),
        ("lg", "mb", 0.0079),
        ("lg", "db", 0.0076),
        ("lg", "dg", 0.2554),
        ("lg", "r", 0.5070),
        ("dg", "c", 0.8346),
        ("dg", "lb", 0.0061),
        ("dg", "mb", 0.0069),
        ("dg", "db", 0.0064),
        ("dg", "lg", 0.2554),
        ("dg", "r", 0.5045),
        ("r", "c", 0.8862),
        ("r", "lb", 0.1139),
        ("r", "mb", 0.1136),
        ("r", "db", 0.0586),
        ("r", "lg", 0.0070),
        ("r", "dg", 0.0090),
    ],
    [
        ("lb", "c", 0.4998),
        ("lb", "mb", 0.5893),
        ("lb", "db", 0.5859),
        ("lb", "lg", 0.5701),
        ("lb", "dg", 0.5687),
        ("lb", "r", 0.6189),
        ("mb", "c", 0.8284),
        ("mb", "lb", 0.0893),
        ("mb", "db", 0.5294),
        ("mb", "lg", 0.5481),
        ("mb", "dg", 0.5532),
        ("mb", "r", 0.6058),
        ("db", "c", 0.8268),
        ("db", "lb", 0.0859),
        ("db", "mb", 0.0294),
        ("db", "lg", 0.5471),
        ("db", "dg", 0.5495),
        ("db", "r", 0.5414),
        ("lg", "c", 0.8728),
        ("lg", "lb", 0.0701),
        ("lg", "mb", 0.0481),
        ("lg", "db", 0.0471),
        ("lg", "dg", 0.5647),
        ("lg", "r", 0.5415),
        ("dg", "c", 0.8766),
        ("dg", "lb", 0.0687),
        ("dg", "mb", 0.0532),
        ("dg", "db", 0.0495),
        ("dg", "lg", 0.0647),
        ("dg", "r", 0.5285),
        ("r", "c", 0.6869),
        ("r", "lb", 0.0578),
        ("r", "mb", 0.0425),
        ("r", "db", 0.0414),
        ("r", "lg", 0.0415),
        ("r", "dg", 0.0285),
    ],
    [
        ("lb", "c", 0.4137),
        ("lb", "mb", 0.3206),
        ("lb", "db", 0.4071),
        ("lb", "lg", 0.5509),
        ("lb", "dg", 0.5516),
        ("lb", "r", 0.6434),
        ("mb", "c", 0.8392),
        ("mb", "lb", 0.3206),
        ("mb", "db", 0.3323),
        ("mb", "lg", 0.5383),
        ("mb", "dg", 0.5712),
        ("mb", "r", 0.6423),
        ("db", "c", 0.7024),
        ("db", "lb", 0.2404),
        ("db", "mb", 0.3323),
        ("db", "lg", 0.5758),
        ("db", "dg", 0.5533),
        ("db", "r", 0.6521),
        ("lg", "c", 0.8779),
        ("lg", "lb", 0.0509),
        ("lg", "mb", 0.0383),
        ("lg", "db", 0.0758),
        ("lg", "dg", 0.3096),
        ("lg", "r", 0.5372),
        ("dg", "c", 0.8788),
        ("dg", "lb", 0.0516),
        ("dg", "mb", 0.0712),
        ("dg", "db", 0.0533),
        ("dg", "lg", 0.3096),
        ("dg", "r", 0.5321),
        ("r", "c", 0.8234),
        ("r", "lb", 0.1314),
        ("r", "mb", 0.0931),
        ("r", "db", 0.1317),
        ("r", "lg", 0.0372),
        ("r", "dg", 0.0321),
    ],
];

/// The thesis's printed orders (§6.3.2), per condition.
const PYRAMID_PLANS: [[(&str, &str); 6]; 4] = [
    [
        ("lb", "c"),
        ("mb", "lb"),
        ("db", "mb"),
        ("lg", "db"),
        ("dg", "lb"),
        ("r", "lg"),
    ],
    [
        ("db", "c"),
        ("mb", "db"),
        ("lb", "mb"),
        ("dg", "lb"),
        ("lg", "lb"),
        ("r", "lg"),
    ],
    [
        ("lb", "c"),
        ("mb", "lb"),
        ("db", "mb"),
        ("dg", "db"),
        ("r", "dg"),
        ("lg", "db"),
    ],
    [
        ("mb", "c"),
        ("lb", "mb"),
        ("dg", "lb"),
        ("r", "dg"),
        ("lg", "mb"),
        ("db", "lb"),
    ],
];

fn pblock(s: &str) -> &'static str {
    match s {
        "lb" => "blocklb",
        "mb" => "blockmb",
        "db" => "blockdb",
        "lg" => "blocklg",
        "dg" => "blockdg",
        _ => "blockr",
    }
}

fn pref_of(s: &str) -> Reference {
    if s == "c" {
        sref(WORLD)
    } else {
        iref(pblock(s))
    }
}

fn rows_bottom_to_top(p: Option<&Plan>) -> bool {
    let row = |item: &str| {
        blocks::PYRAMID_ROWS[blocks::PYRAMID_BLOCKS
            .iter()
            .position(|b| *b == item)
            .unwrap_or(0)]
    };
    let rows: Vec<usize> = p
        .map(|p| p.steps.iter().map(|s| row(&s.item)).collect())
        .unwrap_or_default();
    rows.len() == 6 && rows.windows(2).all(|w| w[0] <= w[1])
}

fn pyramid(seed: u64) -> anyhow::Result<Experiment> {
    let mut parts = Vec::new();
    for (ci, cond) in PyramidCondition::ALL.iter().enumerate() {
        let ps = blocks::pyramid(*cond, 25, seed.wrapping_mul(4).wrapping_add(ci as u64));
        let t = train(&ps, &blocks::world_layouts(), &params(seed))?;
        let rows: Vec<Row> = PYRAMID_TABLES[ci]
            .iter()
            .map(|(a, b, v)| (pblock(a), pref_of(b), *v))
            .collect();
        let mut out = String::new();
        let _ = writeln!(
            out,
            "== Pyramid (thesis §6.3.2), {}: 25 demonstrations, seed {seed} ==",
            cond.title()
        );
        table(
            &mut out,
            &format!(
                "Appendix Table {}: models (thesis P_chair = our S_world)",
                ci + 1
            ),
            &rows,
            &t,
            true,
            false,
        );
        let thesis: Vec<String> = PYRAMID_PLANS[ci]
            .iter()
            .map(|(a, b)| format!("{}|{}", pblock(a), fmt_ref(&pref_of(b))))
            .collect();
        let _ = writeln!(
            out,
            "Optimal (Alg. 4, by Φ) — thesis: {}",
            thesis.join(" → ")
        );
        out.push_str(&fmt_plan(t.plans.optimal.as_ref()));
        let _ = writeln!(out, "Greedy (Alg. 3, by π):");
        out.push_str(&fmt_plan(t.plans.greedy.as_ref()));
        // Consistent order: rows bottom to top. Random order: rows still bottom to top
        // (the order of the rows is consistent in every condition).
        let expected = rows_bottom_to_top(t.plans.optimal.as_ref());
        let _ = writeln!(
            out,
            "  rows placed bottom to top: {}",
            if expected { "yes" } else { "no" }
        );
        parts.push(Part::new(
            format!("pyramid: {}", cond.title()),
            ps.len(),
            expected,
            t,
            out,
        ));
    }
    Ok(Experiment {
        experiment: "pyramid".into(),
        seed,
        parts,
    })
}

// ---------------------------------------------------------------- household (§5.4, §6.3.3)

fn household(seed: u64) -> anyhow::Result<Experiment> {
    let world = demo::household();
    let layouts: BTreeMap<i64, Layout> = world
        .configurations
        .iter()
        .cloned()
        .enumerate()
        .map(|(i, l)| (i as i64, l))
        .collect();
    let noise = 0.25;
    let mut parts = Vec::new();

    // §5.4.1: 516 placements of one item.
    let table_5_1: Vec<Row> = vec![
        ("Magazines", sref("Nightstand"), 0.2373),
        ("Magazines", sref("Coffee Table"), 0.6669),
        ("Magazines", sref("Dining Table"), 1.3198),
        ("Magazines", pref("Chair"), 2.7769),
    ];
    let ps = demo::generate(&world, "magazines", 516, noise, seed)?;
    let t = train(&ps, &layouts, &params(seed))?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "== Household, magazine task (thesis §5.4.1): {} placements, 25 % noisy users, seed {seed} ==",
        ps.len()
    );
    table(
        &mut out,
        "Table 5.1: models (valid: π ≤ 1.1)",
        &table_5_1,
        &t,
        false,
        true,
    );
    let hyps: Vec<String> = t
        .hypotheses("Magazines", None)
        .iter()
        .map(|m| format!("{} (π {:.4})", fmt_ref(&m.reference), m.pi))
        .collect();
    let _ = writeln!(out, "Hypotheses, best first: {}", hyps.join(", "));
    let ok = ["Nightstand", "Coffee Table"]
        .iter()
        .all(|s| t.model("Magazines", &sref(s)).is_some_and(|m| m.valid));
    parts.push(Part::new(
        "household: magazines".into(),
        ps.len(),
        ok,
        t,
        out,
    ));

    // §5.4.2: 1744 placements, 4 items.
    let table_5_2: Vec<Row> = vec![
        ("Dirty Mug", pref("Sink"), 0.3934),
        ("Dirty Mug", sref("Sink Unit"), 0.3934),
        ("Dirty Spoon", sref("Sink Unit"), 0.4468),
        ("Dirty Spoon", pref("Sink"), 0.4468),
        ("Dirty Fork", iref("Dirty Spoon"), 0.7651),
        ("Dirty Spoon", iref("Dirty Fork"), 0.8975),
        ("Dirty Plate", iref("Dirty Mug"), 1.0096),
        ("Dirty Mug", iref("Dirty Fork"), 1.0329),
    ];
    let ps = demo::generate(&world, "dishes", 436, noise, seed)?;
    let t = train(&ps, &layouts, &params(seed))?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "== Household, dishes task (thesis §5.4.2): {} placements, seed {seed} ==",
        ps.len()
    );
    table(
        &mut out,
        "Table 5.2: valid hypotheses (thesis P_SinkTub = our POI type Sink)",
        &table_5_2,
        &t,
        false,
        true,
    );
    plans_text(&mut out, &t);
    let ok = t.plans.optimal.as_ref().is_some_and(|p| {
        p.steps.iter().all(|s| {
            s.reference.name == "Sink Unit"
                || s.reference.name == "Sink"
                || s.reference.kind == RefKind::Item
        })
    });
    parts.push(Part::new("household: dishes".into(), ps.len(), ok, t, out));

    // §5.4.3: 678 placements, 4 items.
    let table_5_3: Vec<Row> = vec![
        ("Spoon", iref("Plate"), 0.2077),
        ("Fork", iref("Plate"), 0.2470),
        ("Spoon", iref("Fork"), 0.4045),
        ("Spoon", iref("Cup"), 0.4183),
        ("Fork", iref("Spoon"), 0.4548),
        ("Plate", iref("Fork"), 0.4992),
        ("Fork", iref("Cup"), 0.5530),
        ("Cup", iref("Plate"), 0.7585),
        ("Plate", iref("Spoon"), 0.7745),
        ("Cup", iref("Spoon"), 0.7769),
        ("Plate", iref("Cup"), 0.7777),
        ("Cup", iref("Fork"), 0.9169),
        ("Fork", pref("Chair"), 0.9736),
        ("Plate", pref("Chair"), 1.0084),
    ];
    let ps = demo::generate(&world, "table", 170, noise, seed)?;
    let t = train(&ps, &layouts, &params(seed))?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "== Household, table-setting task (thesis §5.4.3): {} placements, seed {seed} ==",
        ps.len()
    );
    table(
        &mut out,
        "Table 5.3: valid hypotheses",
        &table_5_3,
        &t,
        false,
        true,
    );
    plans_text(&mut out, &t);
    let best = |i: &str| t.hypotheses(i, None).first().map(|m| m.reference.clone());
    let ok = best("Spoon") == Some(iref("Plate")) && best("Fork") == Some(iref("Plate"));
    let _ = writeln!(
        out,
        "  spoon and fork best relative to the plate: {}",
        if ok { "yes" } else { "no" }
    );
    let plate_fixed = t
        .hypotheses("Plate", None)
        .into_iter()
        .find(|m| m.reference.kind != RefKind::Item)
        .map(|m| fmt_ref(&m.reference));
    let _ = writeln!(
        out,
        "  plate's best surface/POI reference: {}",
        plate_fixed.unwrap_or_else(|| "none".into())
    );
    parts.push(Part::new(
        "household: table setting".into(),
        ps.len(),
        ok,
        t,
        out,
    ));

    // §6.3.3: 900 placements, 5 items.
    let table_a5: Vec<Row> = vec![
        ("Napkin", sref("Dining Table"), 0.8530),
        ("Napkin", pref("Chair"), 0.7309),
        ("Napkin", iref("Plate"), 0.5713),
        ("Napkin", iref("Cup"), 6.0543),
        ("Napkin", iref("Spoon"), 0.7523),
        ("Napkin", iref("Fork"), 0.6529),
        ("Plate", pref("Chair"), 0.2533),
        ("Plate", sref("Dining Table"), 0.6967),
        ("Plate", iref("Napkin"), 0.4612),
        ("Plate", iref("Cup"), 0.4966),
        ("Plate", iref("Spoon"), 0.4588),
        ("Plate", iref("Fork"), 4.4767),
        ("Cup", sref("Dining Table"), 0.8186),
        ("Cup", pref("Chair"), 0.7122),
        ("Cup", iref("Napkin"), 0.4066),
        ("Cup", iref("Plate"), 0.2852),
        ("Cup", iref("Spoon"), 4.4341),
        ("Cup", iref("Fork"), 2.7027),
        ("Spoon", sref("Dining Table"), 0.8657),
        ("Spoon", pref("Chair"), 0.7288),
        ("Spoon", iref("Napkin"), 7.9870),
        ("Spoon", iref("Plate"), 0.2067),
        ("Spoon", iref("Cup"), 5.9390),
        ("Spoon", iref("Fork"), 0.7693),
        ("Fork", sref("Dining Table"), 0.7776),
        ("Fork", pref("Chair"), 0.7264),
        ("Fork", iref("Napkin"), 7.1259),
        ("Fork", iref("Plate"), 0.2744),
        ("Fork", iref("Cup"), 0.2980),
        ("Fork", iref("Spoon"), 0.3721),
    ];
    let ps = demo::generate(&world, "napkin", 180, noise, seed)?;
    let t = train(&ps, &layouts, &params(seed))?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "== Household, napkin task (thesis §6.3.3): {} placements, seed {seed} ==",
        ps.len()
    );
    table(
        &mut out,
        "Appendix Table 5: models (Φ; the thesis's table disagrees with its own plan, e.g. Φ(fork|napkin) 7.1259 vs 0.0942)",
        &table_a5,
        &t,
        true,
        true,
    );
    let _ = writeln!(
        out,
        "Optimal (Alg. 4) — thesis: Plate|P_Chair (0.2533) → Napkin|I_Plate (0.3001) → Fork|I_Napkin (0.0942) → Spoon|I_Napkin (0.1223) → Cup|I_Plate (0.2852)"
    );
    out.push_str(&fmt_plan(t.plans.optimal.as_ref()));
    let _ = writeln!(out, "Greedy (Alg. 3, by π):");
    out.push_str(&fmt_plan(t.plans.greedy.as_ref()));
    let ok = napkin_ok(t.plans.optimal.as_ref());
    let _ = writeln!(
        out,
        "  plate|chair first, napkin before fork and spoon: {}",
        if ok { "yes" } else { "no" }
    );
    parts.push(Part::new("household: napkin".into(), ps.len(), ok, t, out));

    Ok(Experiment {
        experiment: "household".into(),
        seed,
        parts,
    })
}

fn plans_text(out: &mut String, t: &TrainedTemplate) {
    let _ = writeln!(out, "Greedy (Alg. 3, by π):");
    out.push_str(&fmt_plan(t.plans.greedy.as_ref()));
    let _ = writeln!(out, "Optimal (Alg. 4, by Φ):");
    out.push_str(&fmt_plan(t.plans.optimal.as_ref()));
}

/// The napkin plan of §6.3.3, or one of equal structure: plate relative to a chair first,
/// the napkin before fork and spoon.
pub fn napkin_ok(p: Option<&Plan>) -> bool {
    let Some(p) = p else { return false };
    let pos = |i: &str| p.steps.iter().position(|s| s.item == i);
    let first = p
        .steps
        .first()
        .map(|s| (s.item.as_str(), s.reference.clone()));
    first == Some(("Plate", pref("Chair")))
        && matches!((pos("Napkin"), pos("Fork"), pos("Spoon")), (Some(n), Some(f), Some(s)) if n < f && n < s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(seed: u64) -> EvalOptions {
        EvalOptions {
            seed,
            seeds: 1,
            json: false,
        }
    }

    #[test]
    fn household_magazines_and_napkin_hypotheses_across_seeds() {
        for seed in 0..3 {
            let e = household(seed).unwrap();
            let mag = &e.parts[0];
            assert!(mag.expected_plan, "seed {seed}: magazines\n{}", mag.text);
            // Table setting: spoon and fork relative to the plate depends on K from Alg. 1,
            // which noise can hold at 1 (SPEC §9); it is printed, not asserted.
            let napkin = &e.parts[3].template;
            for (item, r) in [
                ("Plate", pref("Chair")),
                ("Napkin", iref("Plate")),
                ("Fork", iref("Napkin")),
                ("Spoon", iref("Napkin")),
                ("Cup", iref("Plate")),
            ] {
                assert!(
                    napkin.model(item, &r).is_some_and(|m| m.valid),
                    "seed {seed}: {item}|{r} not valid"
                );
            }
        }
    }

    /// SPEC §7's napkin plan across generator seeds: plate|chair first, the napkin before
    /// fork and spoon (the thesis's order or one of equal standing).
    #[test]
    fn household_napkin_plan_across_seeds() {
        let ok = (0..8)
            .filter(|&seed| {
                napkin_ok(
                    household(seed).unwrap().parts[3]
                        .template
                        .plans
                        .optimal
                        .as_ref(),
                )
            })
            .count();
        assert!(ok >= 8, "napkin plan in {ok}/8 seeds");
    }

    #[test]
    fn reports_print() {
        for name in ["tower", "pyramid"] {
            let s = run(name, &opts(1)).unwrap();
            assert!(s.contains("thesis") && s.contains("Optimal"), "{s}");
        }
        let j = run(
            "tower",
            &EvalOptions {
                seed: 0,
                seeds: 2,
                json: true,
            },
        )
        .unwrap();
        let v: serde_json::Value = serde_json::from_str(&j).unwrap();
        assert_eq!(v.as_array().unwrap().len(), 2);
        assert!(run("nope", &opts(0)).is_err());
        let s = run(
            "tower",
            &EvalOptions {
                seed: 0,
                seeds: 3,
                json: false,
            },
        )
        .unwrap();
        assert!(s.contains("thesis finding reproduced in 3/3 seeds"), "{s}");
    }
}

#[cfg(test)]
mod print {
    /// `cargo test --release --no-default-features --lib eval::templates::print -- --ignored --nocapture`
    /// prints every report without the CLI.
    #[test]
    #[ignore = "prints the reports"]
    fn print_reports() {
        let opts = super::EvalOptions {
            seed: 0,
            seeds: 1,
            json: false,
        };
        for name in ["tower", "pyramid", "household"] {
            println!("{}", super::run(name, &opts).unwrap());
        }
    }
}
