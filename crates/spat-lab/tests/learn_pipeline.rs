//! Tests of the learning pipeline against the golden π vector of `docs/thesis-map.md` and the thesis's tables.

use proptest::prelude::*;
use spat_core::geometry::{Pose, wrap_angle};
use spat_core::learn::dataset::{DataPoint, Dataset, RefKind, Reference, dataset_key};
use spat_core::learn::gmm::Point;
use spat_core::learn::*;
use spat_lab::blocks::{self, TOWER_BLOCKS, WORLD};
use spat_lab::synthetic;
use std::collections::BTreeMap;
use std::f64::consts::PI;

fn golden() -> Vec<Point> {
    vec![
        [1.0, 1.0, PI],
        [0.5, 0.5, PI / 2.0],
        [0.5, 1.5, PI],
        [1.5, 0.5, PI / 2.0],
        [1.5, 1.5, PI],
        [-5.0, -5.0, PI],
        [-4.875, -4.875, PI / 2.0],
        [-4.875, -5.125, PI],
        [-5.125, -4.875, PI / 2.0],
        [-5.125, -5.125, PI],
    ]
}

fn dataset_of(points: &[Point], before: &[bool], reference: Reference) -> Dataset {
    Dataset {
        key: dataset_key("thing", &reference),
        item: "thing".into(),
        reference,
        points: points
            .iter()
            .zip(before)
            .enumerate()
            .map(|(i, (p, b))| DataPoint {
                pose: Pose::new(p[0], p[1], p[2]),
                before: *b,
                session: i as i64,
            })
            .collect(),
        kept: true,
        reason: None,
    }
}

#[test]
fn golden_vector() {
    let pts = golden();
    let ds = dataset_of(&pts, &[false; 10], Reference::surface("table"));
    // EM with K = 2 finds the two clusters of five points.
    let (m, f) = train_dataset_k(&ds, &LearnParams::default().check().unwrap(), Some(2)).unwrap();
    assert_eq!(
        f.labels[..5]
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        1
    );
    assert_eq!(
        f.labels[5..]
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        1
    );
    assert_ne!(f.labels[0], f.labels[5]);
    assert!((m.pi - 2.083259).abs() < 1e-6, "π = {}", m.pi);
    assert!(
        (m.mean.x + 5.0).abs() < 1e-6 && (m.mean.y + 5.0).abs() < 1e-6,
        "{:?}",
        m.mean
    );
    assert_eq!(m.cluster_size, 5);
    // The π_c of the cluster itself, independent of EM.
    let c = ranking::cluster_pi(&pts[5..], 10).unwrap();
    assert!((c - 2.083259).abs() < 1e-6);
    // Alg. 1 with full covariances prefers K = 1 here: with leave-one-out, a 4-point
    // training cluster in 3-D has a near-flat covariance that the held-out fifth point
    // falls far outside of. Then the one cluster is the whole dataset.
    let thesis = LearnParams {
        k_method: KMethod::ThesisCv,
        ..Default::default()
    };
    let (m1, f1) = train_dataset(&ds, &thesis.check().unwrap()).unwrap();
    assert_eq!(m1.k, 1, "{:?}", f1.selection);
    // The default (Gaussians + background, BIC) finds the two clusters and the golden π.
    let (m2, f2) = train_dataset(&ds, &LearnParams::default().check().unwrap()).unwrap();
    assert_eq!(m2.k, 2, "{:?}", f2.selection);
    assert!((m2.pi - 2.083259).abs() < 1e-6, "π = {}", m2.pi);
}

#[test]
fn pi_invariant_under_rigid_motion() {
    let base = golden();
    let ds = dataset_of(&base, &[false; 10], Reference::surface("t"));
    let (m0, _) = train_dataset_k(&ds, &LearnParams::default().check().unwrap(), Some(2)).unwrap();
    for motion in [
        Pose::new(3.0, -2.0, 0.7),
        Pose::new(-10.0, 4.0, -2.9),
        Pose::new(0.0, 0.0, PI),
    ] {
        let moved: Vec<Point> = base
            .iter()
            .map(|p| {
                let q = motion.compose(&Pose::new(p[0], p[1], p[2]));
                [q.x, q.y, q.theta]
            })
            .collect();
        let ds = dataset_of(&moved, &[false; 10], Reference::surface("t"));
        let (m1, _) =
            train_dataset_k(&ds, &LearnParams::default().check().unwrap(), Some(2)).unwrap();
        assert!((m0.pi - m1.pi).abs() < 1e-6, "{} vs {}", m0.pi, m1.pi);
        let expect = motion.compose(&m0.mean);
        assert!(expect.distance(&m1.mean) < 1e-6);
    }
    // With K chosen by Alg. 1 on a three-cluster dataset as well.
    let pts = spat_lab::bench::learn::bench_points(300, 3);
    let flags: Vec<bool> = (0..300).map(|i| i % 3 == 0).collect();
    let (m0, f0) = train_dataset(
        &dataset_of(&pts, &flags, Reference::item("x")),
        &LearnParams::default().check().unwrap(),
    )
    .unwrap();
    let motion = Pose::new(-1.5, 0.25, 1.1);
    let moved: Vec<Point> = pts
        .iter()
        .map(|p| {
            let q = motion.compose(&Pose::new(p[0], p[1], p[2]));
            [q.x, q.y, q.theta]
        })
        .collect();
    let (m1, f1) = train_dataset(
        &dataset_of(&moved, &flags, Reference::item("x")),
        &LearnParams::default().check().unwrap(),
    )
    .unwrap();
    assert_eq!(f0.selection.k, f1.selection.k);
    assert!(
        (m0.pi - m1.pi).abs() < 1e-6 * m0.pi.max(1.0),
        "{} vs {}",
        m0.pi,
        m1.pi
    );
    assert!((m0.psi - m1.psi).abs() < 1e-6);
}

#[test]
fn psi_zero_for_surfaces_and_pois_and_phi_relation() {
    let ps = synthetic::napkin_task(60, 0.1, 1);
    let t = train(&ps, &synthetic::layouts(), &LearnParams::default()).unwrap();
    assert!(!t.models.is_empty());
    for m in &t.models {
        if m.reference.kind != RefKind::Item {
            assert_eq!(m.psi, 0.0, "{}", m.key);
        }
        assert!((m.phi - (0.5 * m.pi / 1.1 + 0.5 * m.psi)).abs() < 1e-12);
        assert!((0.0..=1.0).contains(&m.psi));
    }
    // ψ is a weighted mean of flags: all-before data gives 1.
    let pts = golden();
    let ds = dataset_of(&pts, &[true; 10], Reference::item("plate"));
    let (m, _) = train_dataset(&ds, &LearnParams::default().check().unwrap()).unwrap();
    assert!((m.psi - 1.0).abs() < 1e-12);
}

/// Table 6.1 (π) of the thesis.
const TABLE_6_1: [(&str, &str, f64); 25] = [
    ("1", "2", 0.0273),
    ("2", "1", 0.0273),
    ("3", "1", 0.0502),
    ("1", "3", 0.0502),
    ("2", "3", 0.0230),
    ("3", "2", 0.0230),
    ("1", "4", 0.0749),
    ("2", "4", 0.0479),
    ("3", "4", 0.0258),
    ("1", "5", 0.0995),
    ("2", "5", 0.0725),
    ("3", "5", 0.0501),
    ("1", "w", 0.0478),
    ("2", "w", 0.0444),
    ("3", "w", 0.0492),
    ("4", "1", 0.0749),
    ("5", "1", 0.0995),
    ("4", "2", 0.0479),
    ("5", "2", 0.0725),
    ("4", "3", 0.0258),
    ("5", "3", 0.0501),
    ("4", "5", 0.0262),
    ("5", "4", 0.0262),
    ("4", "w", 0.0607),
    ("5", "w", 0.0860),
];

/// Table 6.2 (Φ) of the thesis, same order as Table 6.1.
const TABLE_6_2: [f64; 25] = [
    0.5124, 0.0124, 0.0228, 0.5228, 0.5104, 0.0104, 0.5340, 0.5217, 0.5117, 0.5452, 0.5329, 0.5228,
    0.0217, 0.0202, 0.0223, 0.0340, 0.0452, 0.0217, 0.0329, 0.0117, 0.0228, 0.5119, 0.0228, 0.0276,
    0.0391,
];

use spat_lab::synthetic::table_model;

fn tower_table(phis: Option<&[f64; 25]>) -> Vec<Model> {
    TABLE_6_1
        .iter()
        .enumerate()
        .map(|(i, (a, b, pi))| {
            let r = if *b == "w" {
                Reference::surface(WORLD)
            } else {
                Reference::item(&format!("block{b}"))
            };
            let phi = phis.map_or(*pi, |p| p[i]);
            table_model(&format!("block{a}"), r, *pi, phi)
        })
        .collect()
}

fn steps(p: &Plan) -> Vec<String> {
    p.steps
        .iter()
        .map(|s| format!("{}|{}", s.item, s.reference.name))
        .collect()
}

fn tower_items() -> Vec<String> {
    TOWER_BLOCKS.iter().map(|s| s.to_string()).collect()
}

#[test]
fn table_6_2_is_phi_of_table_6_1() {
    // Φ = 0.5·π/1.1 + 0.5·ψ with ψ = 1 exactly for the models whose item precedes its
    // reference in the tower (block_i | block_j, i < j), else 0. Only Φ(b5|b4) differs: a
    // typo in the thesis (0.0228 printed, 0.0119 computed).
    for (i, (a, b, pi)) in TABLE_6_1.iter().enumerate() {
        let psi = if *b != "w" && a < b { 1.0 } else { 0.0 };
        let phi = ranking::phi(*pi, psi, 0.5, 1.1);
        if (*a, *b) == ("5", "4") {
            assert!((phi - 0.0119).abs() < 1e-4 && (TABLE_6_2[i] - 0.0228).abs() < 1e-9);
        } else {
            assert!(
                (phi - TABLE_6_2[i]).abs() < 1.5e-4,
                "b{a}|b{b}: {phi} vs {}",
                TABLE_6_2[i]
            );
        }
    }
}

#[test]
fn greedy_on_table_6_1() {
    let models = tower_table(None);
    let p = greedy_plan(&models, &tower_items(), &PlanOptions::default()).unwrap();
    assert_eq!(
        steps(&p),
        [
            "block2|world",
            "block3|block2",
            "block4|block3",
            "block5|block4",
            "block1|block2"
        ]
    );
    assert!(!p.used_all_models && p.complete);
}

#[test]
fn optimal_on_table_6_2() {
    let chain = [
        "block1|world",
        "block2|block1",
        "block3|block2",
        "block4|block3",
        "block5|block4",
    ];
    // As printed: Φ(b5|b4) = Φ(b5|b3) = 0.0228 makes three plans tie at 0.0790.
    let models = tower_table(Some(&TABLE_6_2));
    let p = optimal_plan(&models, &tower_items(), &PlanOptions::default()).unwrap();
    assert!((p.cost - 0.0790).abs() < 1e-9, "{}", p.cost);
    let s = steps(&p);
    let ties: [[&str; 5]; 3] = [
        chain,
        [
            "block1|world",
            "block2|block1",
            "block3|block2",
            "block4|block3",
            "block5|block3",
        ],
        [
            "block1|world",
            "block2|block1",
            "block3|block2",
            "block5|block3",
            "block4|block3",
        ],
    ];
    assert!(ties.iter().any(|t| s == t), "{s:?}");
    // Deterministic tie-break: same answer every time, and the DP agrees with Dijkstra.
    assert_eq!(
        steps(&optimal_plan(&models, &tower_items(), &PlanOptions::default()).unwrap()),
        s
    );
    let d = optimal_cost_dijkstra(&models, &tower_items(), &PlanOptions::default())
        .unwrap()
        .unwrap();
    assert!((d - p.cost).abs() < 1e-9);
    // With Φ(b5|b4) computed from Table 6.1 the thesis's plan is the unique optimum.
    let mut fixed = TABLE_6_2;
    fixed[22] = ranking::phi(0.0262, 0.0, 0.5, 1.1);
    let models = tower_table(Some(&fixed));
    let p = optimal_plan(&models, &tower_items(), &PlanOptions::default()).unwrap();
    assert_eq!(steps(&p), chain);
}

#[test]
fn plan_pins_and_fallback() {
    let models = tower_table(Some(&TABLE_6_2));
    let mut opts = PlanOptions::default();
    opts.pins.insert("block3".into(), Reference::surface(WORLD));
    let p = optimal_plan(&models, &tower_items(), &opts).unwrap();
    let b3 = p.steps.iter().find(|s| s.item == "block3").unwrap();
    assert_eq!(b3.reference, Reference::surface(WORLD));
    assert!(b3.pinned);
    opts.pins.insert("block3".into(), Reference::poi("nowhere"));
    assert!(matches!(
        optimal_plan(&models, &tower_items(), &opts),
        Err(PlanError::UnknownPin { .. })
    ));
    // Only invalid models for block5: fallback to all models, reported.
    let mut ms = models.clone();
    for m in ms.iter_mut().filter(|m| m.item == "block5") {
        m.valid = false;
    }
    let p = optimal_plan(&ms, &tower_items(), &PlanOptions::default()).unwrap();
    assert!(p.used_all_models && p.complete && p.note.is_some());
    // An item without any model is reported as unplaced.
    let mut items = tower_items();
    items.push("block6".into());
    let p = optimal_plan(&models, &items, &PlanOptions::default()).unwrap();
    assert_eq!(p.unplaced, ["block6"]);
    assert_eq!(p.steps.len(), 5);
}

#[test]
fn generated_towers_stack_in_order() {
    let chain = [
        "block1|world",
        "block2|block1",
        "block3|block2",
        "block4|block3",
        "block5|block4",
    ];
    let mut ok = 0;
    for seed in 0..20 {
        let ps = blocks::tower(25, seed);
        let t = train(
            &ps,
            &blocks::world_layouts(),
            &LearnParams {
                seed,
                ..Default::default()
            },
        )
        .unwrap();
        let p = t.plans.optimal.as_ref().unwrap();
        if steps(p) == chain {
            ok += 1;
        }
        // Greedy on π need not start with block1.
        assert!(t.plans.greedy.as_ref().unwrap().complete);
    }
    assert!(ok >= 19, "{ok}/20");
}

#[test]
fn pyramid_rows_bottom_to_top_in_consistent_order_conditions() {
    use blocks::{PYRAMID_BLOCKS, PYRAMID_ROWS, PyramidCondition};
    for cond in [
        PyramidCondition::ConsistentOrderConsistentPlacement,
        PyramidCondition::ConsistentOrderRandomPlacement,
    ] {
        let ps = blocks::pyramid(cond, 25, 3);
        let t = train(&ps, &blocks::world_layouts(), &LearnParams::default()).unwrap();
        let p = t.plans.optimal.as_ref().unwrap();
        let rows: Vec<usize> = p
            .steps
            .iter()
            .map(|s| PYRAMID_ROWS[PYRAMID_BLOCKS.iter().position(|b| *b == s.item).unwrap()])
            .collect();
        assert!(
            rows.windows(2).all(|w| w[0] <= w[1]),
            "{cond:?}: {:?}",
            steps(p)
        );
    }
}

#[test]
fn synthetic_napkin_plan() {
    let ps = synthetic::napkin_task(180, 0.25, 4);
    assert_eq!(ps.len(), 900);
    let t = train(&ps, &synthetic::layouts(), &LearnParams::default()).unwrap();
    let p = t.plans.optimal.as_ref().unwrap();
    let s = steps(p);
    assert_eq!(s[0], "Plate|Chair", "{s:?}");
    let pos = |i: &str| p.steps.iter().position(|x| x.item == i).unwrap();
    assert!(
        pos("Napkin") < pos("Fork") && pos("Napkin") < pos("Spoon"),
        "{s:?}"
    );
}

#[test]
fn query_world_and_sampling() {
    let ps = synthetic::napkin_task(120, 0.2, 2);
    let layouts = synthetic::layouts();
    let t = train(&ps, &layouts, &LearnParams::default()).unwrap();
    let layout = &layouts[&3];
    let items = BTreeMap::new();
    let world = World {
        layout,
        items: &items,
    };
    // Nothing placed yet: the plate goes relative to a chair (a surface or POI anyway).
    let h = t.query_in_world("Plate", &world).unwrap();
    assert_ne!(h.model.reference.kind, RefKind::Item);
    assert!(h.model.valid);
    if h.model.reference.kind == RefKind::Poi {
        assert_eq!(h.world.len(), 4);
    }
    for w in &h.world {
        assert!(w.frame.compose(&h.pose_in_reference).distance(&w.pose) < 1e-9);
    }
    // With a plate present, the fork's best hypothesis may use it; world poses follow.
    let items = BTreeMap::from([("Plate".to_string(), vec![Pose::new(2.0, 1.0, 0.3)])]);
    let world = World {
        layout,
        items: &items,
    };
    let h = t.query_in_world("Napkin", &world).unwrap();
    assert!(!h.world.is_empty());
    let s = sample_poses(&h.model, 500, 7);
    assert_eq!(s.len(), 500);
    let mx = s.iter().map(|p| p.x).sum::<f64>() / 500.0;
    assert!(
        (mx - h.model.mean.x).abs() < 4.0 * h.model.covariance[0][0].sqrt() / 500f64.sqrt() + 1e-9
    );
    assert_eq!(sample_poses(&h.model, 10, 7), sample_poses(&h.model, 10, 7));
    let w = &h.world[0];
    let sw = sample_world_poses(&h.model, &w.frame, 10, 7);
    for (a, b) in sw.iter().zip(sample_poses(&h.model, 10, 7)) {
        assert!(a.distance(&w.frame.compose(&b)) < 1e-12);
    }
}

#[test]
fn reweight_without_retraining() {
    let ps = blocks::tower(25, 1);
    let t = train(&ps, &blocks::world_layouts(), &LearnParams::default()).unwrap();
    let r = t.reweighted(1.0, 0.03).unwrap();
    assert_eq!(r.params.alpha, 1.0);
    for m in &r.models {
        assert!((m.phi - m.pi / 0.03).abs() < 1e-12);
        assert_eq!(m.valid, m.pi <= 0.03);
    }
    assert!(r.models.windows(2).all(|w| w[0].phi <= w[1].phi));
    let back = r.reweighted(0.5, 1.1).unwrap();
    assert_eq!(back.models, t.models);
    assert_eq!(back.plans, t.plans);
    assert!(t.reweighted(2.0, 1.1).is_err());
    // Serialisable as a template version.
    let json = serde_json::to_string(&t).unwrap();
    let t2: TrainedTemplate = serde_json::from_str(&json).unwrap();
    assert_eq!(t2.models.len(), t.models.len());
}

#[test]
fn datasets_follow_alg_2() {
    let ps = synthetic::napkin_task(40, 0.0, 9);
    let set = build_datasets(&ps, &synthetic::layouts(), 0.05).unwrap();
    assert_eq!(set.total_placements, 200);
    let get = |item: &str, r: Reference| {
        set.datasets
            .iter()
            .find(|d| d.item == item && d.reference == r)
            .unwrap()
    };
    // Noise-free: every fork lies on the dining table, relative to plate and napkin.
    assert_eq!(
        get("Fork", Reference::surface("Dining Table")).points.len(),
        40
    );
    assert_eq!(get("Fork", Reference::poi("Chair")).points.len(), 40);
    let fn_ = get("Fork", Reference::item("Napkin"));
    assert_eq!(fn_.points.len(), 40);
    assert!(
        fn_.points
            .iter()
            .all(|p| p.pose.planar_distance(&Pose::IDENTITY) < 0.1)
    );
    // Surfaces and POIs are never "after".
    assert!(
        set.datasets
            .iter()
            .filter(|d| d.reference.kind != RefKind::Item)
            .all(|d| d.points.iter().all(|p| !p.before))
    );
    // The napkin precedes fork and spoon in about 90 % of sessions.
    let nf = get("Napkin", Reference::item("Fork"));
    let share = nf.points.iter().filter(|p| p.before).count() as f64 / nf.points.len() as f64;
    assert!(share > 0.8, "{share}");
    // Unknown configuration: typed error.
    let mut bad = ps.clone();
    bad[0].configuration = 99;
    assert!(matches!(
        build_datasets(&bad, &synthetic::layouts(), 0.05),
        Err(LearnError::UnknownConfiguration { configuration: 99 })
    ));
    // Pruning keeps counts and the reason.
    let noisy = synthetic::napkin_task(40, 0.3, 9);
    let set = build_datasets(&noisy, &synthetic::layouts(), 0.05).unwrap();
    for d in set.pruned() {
        assert!((d.points.len() as f64) < set.min_points && d.reason.is_some());
    }
}

#[test]
fn degenerate_datasets_are_reported() {
    // All placements identical: one tight cluster, finite π = 0.
    let ds = dataset_of(
        &[[0.1, 0.2, 0.3]; 12],
        &[false; 12],
        Reference::surface("s"),
    );
    let (m, _) = train_dataset(&ds, &LearnParams::default().check().unwrap()).unwrap();
    assert!(m.pi.abs() < 1e-12 && m.log_likelihood.is_finite());
    // One point: no cluster of 2 points, an error string, not a panic.
    let ds = dataset_of(&[[0.1, 0.2, 0.3]], &[false], Reference::surface("s"));
    assert!(train_dataset(&ds, &LearnParams::default().check().unwrap()).is_err());
    // Two points, collinear points: finite results.
    let ds = dataset_of(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
        &[false; 2],
        Reference::surface("s"),
    );
    let (m, _) = train_dataset(&ds, &LearnParams::default().check().unwrap()).unwrap();
    assert!(m.pi.is_finite());
    let line: Vec<Point> = (0..20)
        .map(|i| [i as f64 * 0.1, 2.0 * i as f64 * 0.1, 0.5])
        .collect();
    let ds = dataset_of(&line, &[false; 20], Reference::surface("s"));
    let (m, _) = train_dataset(&ds, &LearnParams::default().check().unwrap()).unwrap();
    assert!(m.pi.is_finite() && m.mean.is_finite());
    assert!(matches!(
        train(&[], &BTreeMap::new(), &LearnParams::default()),
        Err(LearnError::NoPlacements)
    ));
    let bad = LearnParams {
        folds: 1,
        ..Default::default()
    };
    assert!(matches!(
        train(&blocks::tower(2, 0), &blocks::world_layouts(), &bad),
        Err(LearnError::InvalidParams(_))
    ));
}

#[test]
fn threads_do_not_change_results() {
    let ps = synthetic::napkin_task(60, 0.2, 5);
    let a = train_with_threads(&ps, &synthetic::layouts(), &LearnParams::default(), 1).unwrap();
    let b = train_with_threads(&ps, &synthetic::layouts(), &LearnParams::default(), 2).unwrap();
    assert_eq!(a, b);
}

use spat_lab::synthetic::random_models;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn dp_and_dijkstra_agree(n in 1usize..8, seed in any::<u64>()) {
        let (models, items) = random_models(n, seed);
        let opts = PlanOptions::default();
        let p = optimal_plan(&models, &items, &opts).unwrap();
        let d = optimal_cost_dijkstra(&models, &items, &opts).unwrap();
        match d {
            Some(c) => {
                prop_assert!(p.complete || !p.unplaced.is_empty());
                prop_assert!((c - p.cost).abs() < 1e-9, "dp {} dijkstra {}", p.cost, c);
            }
            None => prop_assert!(!p.complete && p.steps.is_empty()),
        }
        // Every step's reference item is placed before it.
        for (k, s) in p.steps.iter().enumerate() {
            if s.reference.kind == RefKind::Item {
                prop_assert!(p.steps[..k].iter().any(|q| q.item == s.reference.name));
            }
        }
    }

    #[test]
    fn dp_and_dijkstra_agree_with_a_pin(n in 2usize..7, seed in any::<u64>(), pick in any::<usize>()) {
        let (models, items) = random_models(n, seed);
        prop_assume!(!models.is_empty());
        let m = &models[pick % models.len()];
        let mut opts = PlanOptions::default();
        opts.pins.insert(m.item.clone(), m.reference.clone());
        let p = optimal_plan(&models, &items, &opts).unwrap();
        let d = optimal_cost_dijkstra(&models, &items, &opts).unwrap();
        if let Some(c) = d {
            prop_assert!((c - p.cost).abs() < 1e-9, "dp {} dijkstra {}", p.cost, c);
            if let Some(s) = p.steps.iter().find(|s| s.item == m.item) {
                prop_assert_eq!(&s.reference, &m.reference);
                prop_assert!(s.pinned);
            }
        }
    }

    #[test]
    fn placement_order_does_not_change_results(seed in 0u64..1000, shuffle_seed in any::<u64>()) {
        use rand::rngs::Xoshiro256PlusPlus;
        use rand::seq::SliceRandom;
        use rand::SeedableRng;
        let ps = synthetic::napkin_task(24, 0.2, seed);
        let mut shuffled = ps.clone();
        shuffled.shuffle(&mut Xoshiro256PlusPlus::seed_from_u64(shuffle_seed));
        let layouts = synthetic::layouts();
        let a = train_with_threads(&ps, &layouts, &LearnParams::default(), 1).unwrap();
        let b = train_with_threads(&shuffled, &layouts, &LearnParams::default(), 1).unwrap();
        prop_assert_eq!(a, b);
    }
}

#[test]
fn wrapped_theta_in_datasets() {
    let p = Pose::new(0.0, 0.0, PI - 0.01);
    let q = Pose::new(0.0, 0.0, -PI + 0.01);
    assert!((wrap_angle(p.theta - q.theta)).abs() < 0.03);
}

/// Placement-like points: two clusters and 20 % noise on a 1 m table.
fn crowd_points(n: usize, seed: u64) -> Vec<Point> {
    let mut g = spat_core::rng::SplitMix64::new(seed);
    (0..n)
        .map(|i| match i % 5 {
            0 => [
                g.range_f64(-0.5, 0.5),
                g.range_f64(-0.5, 0.5),
                g.range_f64(-PI, PI),
            ],
            1 | 2 => [
                0.2 + 0.02 * g.normal(),
                -0.1 + 0.02 * g.normal(),
                wrap_angle(3.1 + 0.05 * g.normal()),
            ],
            _ => [
                -0.25 + 0.03 * g.normal(),
                0.2 + 0.01 * g.normal(),
                0.4 + 0.1 * g.normal(),
            ],
        })
        .collect()
}

fn moved(points: &[Point], motion: &Pose) -> Vec<Point> {
    points
        .iter()
        .map(|p| {
            let q = motion.compose(&Pose::new(p[0], p[1], p[2]));
            [q.x, q.y, q.theta]
        })
        .collect()
}

/// Equal up to a relative 1e-9 (a tie).
fn rel_close(a: f64, b: f64) -> bool {
    spat_core::learn::ties::ties(a, b)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Datasets that differ only by a rigid transform and by name (an item relative to a
    /// surface and to a POI at a fixed offset on it) get the same K, π and ψ, for every
    /// K method.
    #[test]
    fn equivalent_datasets_get_equal_answers(
        n in 30usize..150,
        seed in 0..=i64::MAX as u64,
        x in -3.0f64..3.0,
        y in -3.0f64..3.0,
        t in -PI..PI,
        method in 0usize..KMethod::ALL.len(),
    ) {
        let pts = crowd_points(n, seed);
        let flags: Vec<bool> = (0..n).map(|i| i % 3 == 0).collect();
        let params = LearnParams { k_method: KMethod::ALL[method], seed, ..Default::default() }
            .check()
            .unwrap();
        let a = dataset_of(&pts, &flags, Reference::surface("Sink Unit"));
        let b = dataset_of(&moved(&pts, &Pose::new(x, y, t)), &flags, Reference::poi("Sink"));
        let (ma, fa) = train_dataset(&a, &params).unwrap();
        let (mb, fb) = train_dataset(&b, &params).unwrap();
        // The transform changes the rounding, and with K far above the clusters there are
        // (up to 10 components for 30 points) EM can grow that into another local optimum
        // at some K (seen: BIC −281.2 against −216.4 at K = 9, equal to 1e-12 at every other
        // K). The answers must be equal wherever the fits of every K tried are the same.
        prop_assume!(same_scores(&fa.selection.scores, &fb.selection.scores));
        prop_assert_eq!(fa.selection.k, fb.selection.k);
        prop_assert!(rel_close(ma.pi, mb.pi), "π {} vs {}", ma.pi, mb.pi);
        prop_assert!((ma.psi - mb.psi).abs() < 1e-9, "ψ {} vs {}", ma.psi, mb.psi);
        // The same partition; which component is numbered first may differ (the order of
        // components is not a property of the fit).
        prop_assert!(same_partition(&fa.labels, &fb.labels), "labels {:?} vs {:?}", fa.labels, fb.labels);
    }
}

/// Whether two K selections scored every K alike, up to a relative 1e-6.
fn same_scores(
    a: &[spat_core::learn::kfold::KScore],
    b: &[spat_core::learn::kfold::KScore],
) -> bool {
    let close = |p: Option<f64>, q: Option<f64>| match (p, q) {
        (Some(p), Some(q)) => (p - q).abs() <= 1e-6 * p.abs().max(q.abs()).max(1.0),
        (p, q) => p.is_none() && q.is_none(),
    };
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            p.k == q.k
                && close(p.bic, q.bic)
                && close(p.heldout_log_likelihood, q.heldout_log_likelihood)
        })
}

/// Whether two labelings name the same partition of the points (equal up to renaming).
fn same_partition(a: &[usize], b: &[usize]) -> bool {
    use std::collections::HashMap;
    let (mut ab, mut ba) = (HashMap::new(), HashMap::new());
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| *ab.entry(*x).or_insert(*y) == *y && *ba.entry(*y).or_insert(*x) == *x)
}

/// A world whose one surface carries one POI at a fixed offset: D(item | surface) and
/// D(item | POI) hold the same points up to a rigid transform, so their models tie, and
/// the tie order (surface < POI < item) decides in the template, in the query and in
/// both plans.
#[test]
fn ties_follow_the_documented_order() {
    use spat_core::model::{Footprint, Layout, Placement, Poi, Room, Surface};
    let fp = Footprint {
        width: 2.0,
        depth: 2.0,
    };
    let layout = Layout {
        rooms: vec![Room {
            name: "Kitchen".into(),
            position: Pose::new(0.0, 0.0, 0.0),
            footprint: None,
            surface: vec![Surface {
                name: "Sink Unit".into(),
                position: Pose::new(1.0, 2.0, 0.3),
                footprint: fp,
                footprint_defaulted: false,
                poi: vec![Poi {
                    name: "Sink Tub".into(),
                    poi_type: "Sink".into(),
                    position: Pose::new(0.3, -0.2, 1.2),
                    footprint: Footprint {
                        width: 0.4,
                        depth: 0.4,
                    },
                    footprint_defaulted: false,
                }],
            }],
        }],
    };
    let layouts: BTreeMap<i64, Layout> = [(0, layout)].into_iter().collect();
    for seed in 0..4u64 {
        let pts = crowd_points(120, seed);
        let placements: Vec<Placement> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| Placement {
                session: i as i64,
                configuration: 0,
                item: "Dirty Plate".into(),
                surface: "Sink Unit".into(),
                pose: Pose::new(p[0] * 1.5, p[1] * 1.5, p[2]),
                seq: 0,
            })
            .collect();
        for method in KMethod::ALL {
            let params = LearnParams {
                k_method: method,
                seed,
                ..Default::default()
            };
            let t = train(&placements, &layouts, &params).unwrap();
            let s = t
                .model("Dirty Plate", &Reference::surface("Sink Unit"))
                .unwrap();
            let p = t.model("Dirty Plate", &Reference::poi("Sink")).unwrap();
            assert!(
                rel_close(s.pi, p.pi),
                "{method:?} seed {seed}: π {} vs {}",
                s.pi,
                p.pi
            );
            assert_eq!(s.k, p.k);
            let order: Vec<RefKind> = t.models.iter().map(|m| m.reference.kind).collect();
            assert_eq!(order, vec![RefKind::Surface, RefKind::Poi], "{method:?}");
            let hyps = t.hypotheses("Dirty Plate", None);
            if s.valid {
                assert_eq!(hyps[0].reference.kind, RefKind::Surface);
            }
            for plan in [t.plans.greedy.as_ref(), t.plans.optimal.as_ref()] {
                let plan = plan.expect("a plan");
                assert_eq!(plan.steps[0].reference, Reference::surface("Sink Unit"));
            }
        }
    }
}
