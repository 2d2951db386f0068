//! The block-world experiments: tower (thesis §6.3.1, Tables 6.1–6.2) and pyramid
//! (§6.3.2, Appendix Tables 1–4).

use super::{Experiment, Part, Row, fmt_plan, fmt_ref, iref, plan_steps, sref, table, train_pair};
use crate::blocks::{self, PyramidCondition, TOWER_BLOCKS, WORLD};
use spat_core::learn::{Plan, Reference};
use std::fmt::Write;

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

pub(super) fn tower(seed: u64) -> anyhow::Result<Experiment> {
    let ps = blocks::tower(25, seed);
    let (t, alg1) = train_pair(&ps, &blocks::world_layouts(), seed)?;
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
        parts: vec![Part::new("tower".into(), ps.len(), expected, t, out).beside(alg1)],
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

pub(super) fn pyramid(seed: u64) -> anyhow::Result<Experiment> {
    let mut parts = Vec::new();
    for (ci, cond) in PyramidCondition::ALL.iter().enumerate() {
        let ps = blocks::pyramid(*cond, 25, seed.wrapping_mul(4).wrapping_add(ci as u64));
        let (t, alg1) = train_pair(&ps, &blocks::world_layouts(), seed)?;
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
        parts.push(
            Part::new(
                format!("pyramid: {}", cond.title()),
                ps.len(),
                expected,
                t,
                out,
            )
            .beside(alg1),
        );
    }
    Ok(Experiment {
        experiment: "pyramid".into(),
        seed,
        parts,
    })
}
