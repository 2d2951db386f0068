//! A small synthetic napkin table-setting task (thesis §6.3.3 in miniature) for benchmarks
//! and tests that must not depend on the demo world: a dining table with four chairs, a
//! counter and a coffee table in 16 configurations; each crowd session sets one place
//! (plate in front of a chair, napkin left of the plate, fork and spoon on the napkin, cup
//! above right of the plate) mostly plate first and the napkin before fork and spoon, and
//! a share of the placements is noise (a random pose on a random surface).

use rand::rngs::Xoshiro256PlusPlus;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use spat_core::geometry::Pose;
use spat_core::model::{Footprint, Layout, Placement, Poi, Room, Surface};
use spat_core::rng::std_normal;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Items of the napkin task.
pub const NAPKIN_ITEMS: [&str; 5] = ["Cup", "Fork", "Napkin", "Plate", "Spoon"];

/// 16 configurations of the miniature world.
pub fn layouts() -> BTreeMap<i64, Layout> {
    (0..16)
        .map(|c| {
            let shift = Pose::new(
                (c % 4) as f64 * 0.7,
                (c / 4) as f64 * 0.5,
                (c % 3) as f64 * 0.3,
            );
            let chair = |i: usize, x: f64, y: f64, t: f64| Poi {
                name: format!("Chair {i}"),
                poi_type: "Chair".into(),
                position: Pose::new(x, y, t),
                footprint: Footprint {
                    width: 0.45,
                    depth: 0.45,
                },
                footprint_defaulted: false,
            };
            let table = Surface {
                name: "Dining Table".into(),
                position: Pose::new(2.0, 1.5, 0.0),
                footprint: Footprint {
                    width: 1.6,
                    depth: 1.0,
                },
                footprint_defaulted: false,
                // Chair frames: x points into the table.
                poi: vec![
                    chair(1, -0.4, -0.5, PI / 2.0),
                    chair(2, 0.4, -0.5, PI / 2.0),
                    chair(3, -0.4, 0.5, -PI / 2.0),
                    chair(4, 0.4, 0.5, -PI / 2.0),
                ],
            };
            let counter = Surface {
                name: "Counter".into(),
                position: Pose::new(0.5, 3.0, PI),
                footprint: Footprint {
                    width: 2.0,
                    depth: 0.6,
                },
                footprint_defaulted: false,
                poi: vec![],
            };
            let coffee = Surface {
                name: "Coffee Table".into(),
                position: Pose::new(4.0, 0.5, 0.0),
                footprint: Footprint {
                    width: 1.0,
                    depth: 0.6,
                },
                footprint_defaulted: false,
                poi: vec![],
            };
            let room = Room {
                name: "Dining Room".into(),
                position: shift,
                footprint: None,
                surface: vec![table, counter, coffee],
            };
            (c as i64, Layout { rooms: vec![room] })
        })
        .collect()
}

/// `sessions` sessions of the napkin task (5 placements each), `noise` the share of
/// placements that are random.
pub fn napkin_task(sessions: usize, noise: f64, seed: u64) -> Vec<Placement> {
    let layouts = layouts();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut out = Vec::new();
    for s in 0..sessions {
        let config = (s % 16) as i64;
        let table = &layouts[&config].rooms[0].surface[0];
        let chair = table.poi[rng.random_range(0..table.poi.len())].position;
        let j = |rng: &mut Xoshiro256PlusPlus, sxy: f64, st: f64| {
            Pose::new(
                sxy * std_normal(rng),
                sxy * std_normal(rng),
                st * std_normal(rng),
            )
        };
        let plate = chair
            .compose(&Pose::new(0.35, 0.0, -PI / 2.0))
            .compose(&j(&mut rng, 0.05, 0.25));
        let napkin = plate
            .compose(&Pose::new(-0.2, 0.0, 0.0))
            .compose(&j(&mut rng, 0.03, 0.15));
        let fork = napkin
            .compose(&Pose::new(-0.02, 0.0, 0.0))
            .compose(&j(&mut rng, 0.008, 0.05));
        let spoon = napkin
            .compose(&Pose::new(0.02, 0.0, 0.0))
            .compose(&j(&mut rng, 0.008, 0.05));
        let cup = plate
            .compose(&Pose::new(0.15, 0.15, 0.0))
            .compose(&j(&mut rng, 0.015, 0.2));
        let poses = [
            ("Cup", cup),
            ("Fork", fork),
            ("Napkin", napkin),
            ("Plate", plate),
            ("Spoon", spoon),
        ];
        // Most users set the plate first, then the napkin under fork and spoon; the cup
        // goes anywhere. The others place the items in a random order.
        let mut order: Vec<usize> = (0..5).collect();
        order.shuffle(&mut rng);
        if rng.random::<f64>() < 0.8 {
            let mut cutlery = [1usize, 4];
            cutlery.shuffle(&mut rng);
            let mut o = vec![3, 2, cutlery[0], cutlery[1]];
            o.insert(rng.random_range(1..=4), 0);
            order = o;
        }
        for (seq, &i) in order.iter().enumerate() {
            let (item, pose) = poses[i];
            let (surface, pose) = if rng.random::<f64>() < noise {
                let surfaces = &layouts[&config].rooms[0].surface;
                let su = &surfaces[rng.random_range(0..surfaces.len())];
                let x = (rng.random::<f64>() - 0.5) * su.footprint.width;
                let y = (rng.random::<f64>() - 0.5) * su.footprint.depth;
                (
                    su.name.clone(),
                    Pose::new(x, y, (rng.random::<f64>() - 0.5) * 2.0 * PI),
                )
            } else {
                (table.name.clone(), pose)
            };
            out.push(Placement {
                session: s as i64,
                configuration: config,
                item: item.into(),
                surface,
                pose,
                seq: seq as i64,
            });
        }
    }
    out
}

/// A model with only the fields the planners read (the thesis's printed tables give no
/// more): π, Φ, validity π ≤ 1.1.
pub fn table_model(
    item: &str,
    reference: spat_core::learn::Reference,
    pi: f64,
    phi: f64,
) -> spat_core::learn::Model {
    spat_core::learn::Model {
        key: spat_core::learn::dataset::dataset_key(item, &reference),
        item: item.into(),
        reference,
        pi,
        psi: 0.0,
        phi,
        valid: pi <= 1.1,
        n: 25,
        k: 1,
        log_likelihood: 0.0,
        iterations: 0,
        converged: true,
        cluster: 0,
        cluster_size: 25,
        mean: Pose::IDENTITY,
        covariance: [[0.0; 3]; 3],
    }
}

/// A random template of `n_items` items for planner tests and benchmarks: each item has a
/// surface model with probability 0.8 and a model relative to each other item with
/// probability 0.4, with random π ∈ [0, 1.5) and Φ ∈ [0, 1).
pub fn random_models(n_items: usize, seed: u64) -> (Vec<spat_core::learn::Model>, Vec<String>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let items: Vec<String> = (0..n_items).map(|i| format!("i{i:02}")).collect();
    let mut models = Vec::new();
    for a in &items {
        if rng.random::<f64>() < 0.8 {
            let pi = rng.random::<f64>() * 1.5;
            models.push(table_model(
                a,
                spat_core::learn::Reference::surface("s"),
                pi,
                rng.random::<f64>(),
            ));
        }
        for b in &items {
            if a != b && rng.random::<f64>() < 0.4 {
                let pi = rng.random::<f64>() * 1.5;
                models.push(table_model(
                    a,
                    spat_core::learn::Reference::item(b),
                    pi,
                    rng.random::<f64>(),
                ));
            }
        }
    }
    (models, items)
}
