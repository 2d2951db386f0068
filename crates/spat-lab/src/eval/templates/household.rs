//! The household experiments on the demo world's crowd (thesis §5.4, §6.3.3, Tables
//! 5.1–5.3, Appendix Table 5): magazines, dishes, table setting, napkin.

use super::{
    Experiment, Part, Row, fmt_plan, fmt_ref, iref, plans_text, pref, sref, table, train_pair,
};
use crate::demo;
use spat_core::learn::{Plan, RefKind};
use spat_core::model::Layout;
use std::collections::BTreeMap;
use std::fmt::Write;

pub(super) fn household(seed: u64) -> anyhow::Result<Experiment> {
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
    let (t, alg1) = train_pair(&ps, &layouts, seed)?;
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
    parts.push(Part::new("household: magazines".into(), ps.len(), ok, t, out).beside(alg1));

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
    let (t, alg1) = train_pair(&ps, &layouts, seed)?;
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
    parts.push(Part::new("household: dishes".into(), ps.len(), ok, t, out).beside(alg1));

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
    let (t, alg1) = train_pair(&ps, &layouts, seed)?;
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
    parts.push(Part::new("household: table setting".into(), ps.len(), ok, t, out).beside(alg1));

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
    let (t, alg1) = train_pair(&ps, &layouts, seed)?;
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
    parts.push(Part::new("household: napkin".into(), ps.len(), ok, t, out).beside(alg1));

    Ok(Experiment {
        experiment: "household".into(),
        seed,
        parts,
    })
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
