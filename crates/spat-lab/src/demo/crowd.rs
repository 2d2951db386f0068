//! The crowd generator: simulated users demonstrating the household tasks (thesis §5.4,
//! §6.3.3) the way the thesis's crowd did, noise included.
//!
//! Each simulated user `u` is one session (`session = u`) in a world configuration drawn
//! uniformly at random, and places every item of the task once per count, in order
//! (`seq` = 0, 1, 2, ...). Poses are in the frame of the surface placed on and always lie
//! on its footprint (clamped onto it).
//!
//! **Noise is per user**: exactly `round(noise · users)` users, drawn at random, are noisy
//! (the thesis: 20–30 % noisy or malicious input). A noisy user is one of
//! - [`UserKind::Random`] (half of them): every item on a uniformly random surface at a
//!   uniformly random pose and heading, in random order — bogus or malicious input;
//! - [`UserKind::Shuffled`] (a quarter): an honest arrangement placed in random order;
//! - [`UserKind::Sloppy`] (a quarter): the honest surfaces and order, but uniformly random
//!   poses on those surfaces.
//!
//! Honest users realise the thesis's findings (SPEC §7, "Household"):
//! - `magazines`: half on the Nightstand, half on the Coffee Table, near the centre;
//! - `dishes`: everything into the Sink Tub of the Sink Unit, the spoon beside the fork;
//! - `table`: the user sits at one Dining Table chair; the plate in front of it, the fork
//!   left and the spoon right of the plate, the cup above right; aligned with the chair;
//!   plate first in 85 % of sessions, otherwise any order;
//! - `napkin`: as `table`, with the napkin left of the plate and fork and spoon on the
//!   napkin; order plate → napkin → fork/spoon (either), the cup any time after the plate.
//!
//! Each relation is drawn from its own reference (plate from chair, napkin from plate, fork
//! from napkin...) with about 1.5 cm and 3° of Gaussian noise, so relations to the direct
//! reference are tight and relations further down the chain are looser.

use super::world::DemoWorld;
use rand::rngs::StdRng;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use spat_core::geometry::{Pose, wrap_angle};
use spat_core::model::{Footprint, Layout, Placement};
use std::f64::consts::PI;

/// The task has no crowd behaviour in this generator (or is not a task of the world).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown task {0:?}: the crowd generator knows magazines, dishes, table and napkin")]
pub struct UnknownTask(pub String);

/// How a simulated user behaves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum UserKind {
    Honest,
    Random,
    Shuffled,
    Sloppy,
}

/// One simulated user's session with its ground truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrowdSession {
    pub session: i64,
    pub configuration: i64,
    pub kind: UserKind,
    /// In placement order; `seq` runs 0, 1, 2, ...
    pub placements: Vec<Placement>,
}

/// Position noise of one placement relative to its reference, metres.
const SIGMA_XY: f64 = 0.015;
/// Heading noise of one placement relative to its reference, radians (≈ 3°).
const SIGMA_THETA: f64 = 0.05;
/// Where a user puts the plate in front of "their" chair varies far more than how the
/// cutlery sits around the plate (the thesis's π(plate | chair) ≈ 0.56 is loose too):
/// about 5 cm and 15°.
const CHAIR_SIGMA_XY: f64 = 0.05;
const CHAIR_SIGMA_THETA: f64 = 0.25;
/// Share of honest table-setting users who place the plate first.
const PLATE_FIRST: f64 = 0.85;

/// FNV-1a, to give every task its own random stream for the same seed.
fn task_hash(task: &str) -> u64 {
    task.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

struct Gen {
    rng: StdRng,
    unit: Normal<f64>,
}

impl Gen {
    fn normal(&mut self, sigma: f64) -> f64 {
        sigma * self.unit.sample(&mut self.rng)
    }

    /// `base` perturbed in its own frame.
    fn jitter(&mut self, base: &Pose, sxy: f64, st: f64) -> Pose {
        let d = Pose::new(self.normal(sxy), self.normal(sxy), self.normal(st));
        base.compose(&d)
    }

    /// The plate in front of a chair, with the looser chair noise.
    fn before_chair(&mut self, chair: &Pose) -> Pose {
        self.jitter(
            &chair.compose(&Pose::new(0.0, 0.22, 0.0)),
            CHAIR_SIGMA_XY,
            CHAIR_SIGMA_THETA,
        )
    }

    /// `reference · offset`, perturbed by the standard placement noise.
    fn near(&mut self, reference: &Pose, offset: Pose) -> Pose {
        self.jitter(&reference.compose(&offset), SIGMA_XY, SIGMA_THETA)
    }

    fn uniform_on(&mut self, footprint: &Footprint) -> Pose {
        let (w, d) = (footprint.width / 2.0, footprint.depth / 2.0);
        Pose::new(
            self.rng.random_range(-w..=w),
            self.rng.random_range(-d..=d),
            self.rng.random_range(-PI..PI),
        )
    }
}

fn clamp_to(footprint: &Footprint, p: Pose) -> Pose {
    let (w, d) = (footprint.width / 2.0, footprint.depth / 2.0);
    Pose {
        x: p.x.clamp(-w, w),
        y: p.y.clamp(-d, d),
        theta: wrap_angle(p.theta),
    }
}

/// One planned placement: item, surface, pose in the surface frame.
type Step = (String, String, Pose);

fn step(item: &str, surface: &str, pose: Pose) -> Step {
    (item.to_string(), surface.to_string(), pose)
}

fn poi_pose(layout: &Layout, surface: &str, poi: &str) -> Pose {
    layout
        .surface(surface)
        .and_then(|(_, s)| s.poi.iter().find(|p| p.name == poi))
        .map_or(Pose::IDENTITY, |p| p.position)
}

/// The chair an honest table-setting user sits at, uniformly among the Dining Table's chairs.
fn pick_chair(g: &mut Gen, layout: &Layout) -> Pose {
    let chairs: Vec<Pose> = layout
        .surface("Dining Table")
        .map(|(_, s)| {
            s.poi
                .iter()
                .filter(|p| p.poi_type == "Chair")
                .map(|p| p.position)
                .collect()
        })
        .unwrap_or_default();
    if chairs.is_empty() {
        return Pose::new(0.0, -0.3, 0.0);
    }
    chairs[g.rng.random_range(0..chairs.len())]
}

/// The honest arrangement of a task, in the honest user's order.
fn honest(g: &mut Gen, task: &str, layout: &Layout) -> Option<Vec<Step>> {
    let steps = match task {
        "magazines" => {
            let surface = if g.rng.random_bool(0.5) {
                "Nightstand"
            } else {
                "Coffee Table"
            };
            vec![step(
                "Magazines",
                surface,
                g.jitter(&Pose::IDENTITY, 0.03, 0.1),
            )]
        }
        "dishes" => {
            let tub = poi_pose(layout, "Sink Unit", "Sink Tub");
            let mug = g.jitter(&tub, 0.05, 0.3);
            let plate = g.jitter(&tub, 0.04, 0.3);
            let fork = g.jitter(&tub, 0.05, 0.2);
            let spoon = g.near(&fork, Pose::new(0.04, 0.0, 0.0));
            let mut s = vec![
                step("Dirty Mug", "Sink Unit", mug),
                step("Dirty Plate", "Sink Unit", plate),
                step("Dirty Fork", "Sink Unit", fork),
                step("Dirty Spoon", "Sink Unit", spoon),
            ];
            s.shuffle(&mut g.rng);
            s
        }
        "table" => {
            let chair = pick_chair(g, layout);
            let plate = g.before_chair(&chair);
            let fork = g.near(&plate, Pose::new(-0.18, 0.0, 0.0));
            let spoon = g.near(&plate, Pose::new(0.18, 0.0, 0.0));
            let cup = g.near(&plate, Pose::new(0.16, 0.19, 0.0));
            let t = "Dining Table";
            let mut rest = vec![
                step("Fork", t, fork),
                step("Spoon", t, spoon),
                step("Cup", t, cup),
            ];
            if g.rng.random_bool(PLATE_FIRST) {
                rest.shuffle(&mut g.rng);
                let mut s = vec![step("Plate", t, plate)];
                s.extend(rest);
                s
            } else {
                rest.push(step("Plate", t, plate));
                rest.shuffle(&mut g.rng);
                rest
            }
        }
        "napkin" => {
            let chair = pick_chair(g, layout);
            let plate = g.before_chair(&chair);
            // The napkin lies loosely beside the plate; fork and spoon are laid neatly on it,
            // so they follow the napkin more closely than the plate.
            let napkin = g.jitter(&plate.compose(&Pose::new(-0.24, 0.0, 0.0)), 0.025, 0.08);
            let fork = g.jitter(&napkin.compose(&Pose::new(-0.035, 0.0, 0.0)), 0.01, 0.03);
            let spoon = g.jitter(&napkin.compose(&Pose::new(0.035, 0.0, 0.0)), 0.01, 0.03);
            let cup = g.near(&plate, Pose::new(0.17, 0.19, 0.0));
            let t = "Dining Table";
            let mut s = vec![step("Plate", t, plate), step("Napkin", t, napkin)];
            let mut cutlery = [step("Fork", t, fork), step("Spoon", t, spoon)];
            cutlery.shuffle(&mut g.rng);
            s.extend(cutlery);
            let at = g.rng.random_range(1..=s.len());
            s.insert(at, step("Cup", t, cup));
            s
        }
        _ => return None,
    };
    Some(steps)
}

/// Simulates `users` crowd users demonstrating `task`, with ground truth per session.
///
/// `noise` is the fraction of noisy users (clamped to [0, 1]; see the module docs).
/// Deterministic for `(world, task, users, noise, seed)`.
pub fn generate_sessions(
    world: &DemoWorld,
    task: &str,
    users: usize,
    noise: f64,
    seed: u64,
) -> Result<Vec<CrowdSession>, UnknownTask> {
    let def = world
        .task(task)
        .ok_or_else(|| UnknownTask(task.to_string()))?;
    if !matches!(task, "magazines" | "dishes" | "table" | "napkin")
        || world.configurations.is_empty()
    {
        return Err(UnknownTask(task.to_string()));
    }
    let mut g = Gen {
        rng: StdRng::seed_from_u64(seed ^ task_hash(task)),
        unit: Normal::new(0.0, 1.0).expect("unit normal"),
    };
    let noise = if noise.is_finite() {
        noise.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let noisy_count = ((noise * users as f64).round() as usize).min(users);
    let mut noisy = vec![false; users];
    noisy[..noisy_count].iter_mut().for_each(|n| *n = true);
    noisy.shuffle(&mut g.rng);

    let mut sessions = Vec::with_capacity(users);
    for (u, &is_noisy) in noisy.iter().enumerate() {
        let configuration = g.rng.random_range(0..world.configurations.len());
        let layout = &world.configurations[configuration];
        let kind = if !is_noisy {
            UserKind::Honest
        } else {
            match g.rng.random_range(0..4u8) {
                0 | 1 => UserKind::Random,
                2 => UserKind::Shuffled,
                _ => UserKind::Sloppy,
            }
        };
        let mut steps: Vec<Step> = Vec::new();
        // Honest arrangement, once per count (a second instance gets its own draw).
        let max_count = def.items.iter().map(|i| i.count).max().unwrap_or(1);
        for round in 0..max_count.max(1) {
            let arrangement =
                honest(&mut g, task, layout).ok_or_else(|| UnknownTask(task.to_string()))?;
            steps.extend(arrangement.into_iter().filter(|(item, _, _)| {
                def.items
                    .iter()
                    .any(|ti| ti.item == *item && ti.count > round)
            }));
        }
        match kind {
            UserKind::Honest => {}
            UserKind::Shuffled => steps.shuffle(&mut g.rng),
            UserKind::Sloppy => {
                for s in &mut steps {
                    if let Some((_, surface)) = layout.surface(&s.1) {
                        s.2 = g.uniform_on(&surface.footprint);
                    }
                }
            }
            UserKind::Random => {
                let surfaces: Vec<_> = layout.surfaces().collect();
                for s in &mut steps {
                    let surface = surfaces[g.rng.random_range(0..surfaces.len())];
                    s.1 = surface.name.clone();
                    s.2 = g.uniform_on(&surface.footprint);
                }
                steps.shuffle(&mut g.rng);
            }
        }
        let placements = steps
            .into_iter()
            .enumerate()
            .map(|(seq, (item, surface, pose))| {
                let footprint = layout.surface(&surface).map(|(_, s)| s.footprint);
                let pose = footprint.map_or(pose, |f| clamp_to(&f, pose));
                Placement {
                    session: u as i64,
                    configuration: configuration as i64,
                    item,
                    surface,
                    pose,
                    seq: seq as i64,
                }
            })
            .collect();
        sessions.push(CrowdSession {
            session: u as i64,
            configuration: configuration as i64,
            kind,
            placements,
        });
    }
    Ok(sessions)
}

/// Simulated crowd placements for `task`: [`generate_sessions`] flattened, session by
/// session, each in placement order.
pub fn generate(
    world: &DemoWorld,
    task: &str,
    users: usize,
    noise: f64,
    seed: u64,
) -> Result<Vec<Placement>, UnknownTask> {
    Ok(generate_sessions(world, task, users, noise, seed)?
        .into_iter()
        .flat_map(|s| s.placements)
        .collect())
}

/// Users per task and the noise of the `spat demo` data.
pub const DEMO_USERS: [(&str, usize); 4] = [
    ("magazines", 60),
    ("dishes", 50),
    ("table", 50),
    ("napkin", 60),
];
/// Fraction of noisy users in the `spat demo` data.
pub const DEMO_NOISE: f64 = 0.25;

/// A realistic crowd data set for every task of the demo world (`spat demo`): 50–60 users
/// per task, 25 % of them noisy.
pub fn demo_dataset(world: &DemoWorld, seed: u64) -> Vec<(String, Vec<Placement>)> {
    world
        .tasks
        .iter()
        .filter_map(|t| {
            let users = DEMO_USERS.iter().find(|(k, _)| *k == t.name)?.1;
            let placements = generate(world, &t.name, users, DEMO_NOISE, seed).ok()?;
            Some((t.name.clone(), placements))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo::world::household;
    use std::collections::HashMap;

    const TASKS: [&str; 4] = ["magazines", "dishes", "table", "napkin"];

    #[test]
    fn placements_on_footprint_finite_and_contiguous() {
        let w = household();
        for task in TASKS {
            let sessions = generate_sessions(&w, task, 120, 0.3, 7).unwrap();
            assert_eq!(sessions.len(), 120);
            let def = w.task(task).unwrap();
            for s in &sessions {
                let layout = &w.configurations[s.configuration as usize];
                for (i, p) in s.placements.iter().enumerate() {
                    assert_eq!(p.seq, i as i64);
                    assert_eq!(p.session, s.session);
                    assert_eq!(p.configuration, s.configuration);
                    assert!(p.pose.is_finite());
                    let (_, surface) = layout.surface(&p.surface).expect("known surface");
                    assert!(
                        surface.footprint.contains(p.pose.x, p.pose.y),
                        "{p:?} off {}",
                        surface.name
                    );
                    assert!(
                        def.items.iter().any(|i| i.item == p.item),
                        "{} not in {task}",
                        p.item
                    );
                }
                // Every user, noisy or not, places exactly the task's items.
                let mut counts: HashMap<&str, u32> = HashMap::new();
                for p in &s.placements {
                    *counts.entry(p.item.as_str()).or_default() += 1;
                }
                for i in &def.items {
                    assert_eq!(
                        counts.get(i.item.as_str()).copied(),
                        Some(i.count),
                        "{task} {:?}",
                        s.kind
                    );
                }
                assert_eq!(counts.len(), def.items.len());
            }
            let noisy = sessions
                .iter()
                .filter(|s| s.kind != UserKind::Honest)
                .count();
            assert_eq!(noisy, 36);
        }
    }

    #[test]
    fn configurations_are_drawn_widely() {
        let w = household();
        let sessions = generate_sessions(&w, "table", 400, 0.25, 3).unwrap();
        let mut seen = [0usize; 16];
        for s in &sessions {
            seen[s.configuration as usize] += 1;
        }
        assert!(seen.iter().all(|&n| n >= 10), "{seen:?}");
    }

    #[test]
    fn deterministic_for_a_seed() {
        let w = household();
        for task in TASKS {
            let a = generate(&w, task, 40, 0.25, 11).unwrap();
            let b = generate(&w, task, 40, 0.25, 11).unwrap();
            let c = generate(&w, task, 40, 0.25, 12).unwrap();
            assert_eq!(a, b);
            assert_ne!(a, c);
        }
    }

    #[test]
    fn unknown_task_is_an_error() {
        let w = household();
        assert_eq!(
            generate(&w, "laundry", 3, 0.2, 1),
            Err(UnknownTask("laundry".to_string()))
        );
    }

    #[test]
    fn noise_is_clamped() {
        let w = household();
        let all = generate_sessions(&w, "magazines", 10, 5.0, 1).unwrap();
        assert!(all.iter().all(|s| s.kind != UserKind::Honest));
        let none = generate_sessions(&w, "magazines", 10, f64::NAN, 1).unwrap();
        assert!(none.iter().all(|s| s.kind == UserKind::Honest));
        assert!(generate(&w, "napkin", 0, 0.3, 1).unwrap().is_empty());
    }

    fn seq_of(s: &CrowdSession, item: &str) -> i64 {
        s.placements.iter().find(|p| p.item == item).unwrap().seq
    }

    fn pose_of(s: &CrowdSession, item: &str) -> Pose {
        s.placements.iter().find(|p| p.item == item).unwrap().pose
    }

    #[test]
    fn napkin_order_for_honest_users() {
        let w = household();
        let sessions = generate_sessions(&w, "napkin", 200, 0.25, 5).unwrap();
        let honest: Vec<_> = sessions
            .iter()
            .filter(|s| s.kind == UserKind::Honest)
            .collect();
        assert_eq!(honest.len(), 150);
        for s in honest {
            let (plate, napkin) = (seq_of(s, "Plate"), seq_of(s, "Napkin"));
            assert!(plate < napkin);
            assert!(napkin < seq_of(s, "Fork") && napkin < seq_of(s, "Spoon"));
            assert!(plate < seq_of(s, "Cup"));
            assert!(s.placements.iter().all(|p| p.surface == "Dining Table"));
        }
    }

    #[test]
    fn table_plate_mostly_first() {
        let w = household();
        let sessions = generate_sessions(&w, "table", 200, 0.25, 5).unwrap();
        let honest: Vec<_> = sessions
            .iter()
            .filter(|s| s.kind == UserKind::Honest)
            .collect();
        let first = honest.iter().filter(|s| seq_of(s, "Plate") == 0).count();
        let share = first as f64 / honest.len() as f64;
        assert!(share > 0.75 && share < 0.97, "plate first in {share}");
    }

    /// Mean distance to the centroid over (x, y).
    fn spread(poses: &[Pose]) -> f64 {
        let n = poses.len() as f64;
        let (mx, my) = (
            poses.iter().map(|p| p.x).sum::<f64>() / n,
            poses.iter().map(|p| p.y).sum::<f64>() / n,
        );
        poses
            .iter()
            .map(|p| (p.x - mx).hypot(p.y - my))
            .sum::<f64>()
            / n
    }

    #[test]
    fn fork_tight_relative_to_napkin_loose_relative_to_table() {
        let w = household();
        let sessions = generate_sessions(&w, "napkin", 200, 0.25, 9).unwrap();
        let honest: Vec<_> = sessions
            .iter()
            .filter(|s| s.kind == UserKind::Honest)
            .collect();
        let to_napkin: Vec<Pose> = honest
            .iter()
            .map(|s| pose_of(s, "Napkin").relative(&pose_of(s, "Fork")))
            .collect();
        let to_table: Vec<Pose> = honest.iter().map(|s| pose_of(s, "Fork")).collect();
        let (tight, loose) = (spread(&to_napkin), spread(&to_table));
        assert!(tight < 0.04, "fork|napkin spread {tight}");
        assert!(
            loose > 5.0 * tight,
            "fork|table {loose} vs fork|napkin {tight}"
        );
        // The mean offset is where the generator puts it: on the napkin.
        let mx = to_napkin.iter().map(|p| p.x).sum::<f64>() / to_napkin.len() as f64;
        assert!((mx + 0.035).abs() < 0.01, "{mx}");
        // Relative to the plate the fork is looser than relative to the napkin.
        let to_plate: Vec<Pose> = honest
            .iter()
            .map(|s| pose_of(s, "Plate").relative(&pose_of(s, "Fork")))
            .collect();
        assert!(spread(&to_plate) > tight);
    }

    #[test]
    fn table_plate_in_front_of_a_chair() {
        let w = household();
        let sessions = generate_sessions(&w, "table", 100, 0.0, 2).unwrap();
        for s in &sessions {
            let layout = &w.configurations[s.configuration as usize];
            let (_, table) = layout.surface("Dining Table").unwrap();
            let plate = pose_of(s, "Plate");
            let nearest = table
                .poi
                .iter()
                .map(|c| c.position.relative(&plate))
                .min_by(|a, b| a.x.hypot(a.y).total_cmp(&b.x.hypot(b.y)))
                .unwrap();
            // Within 4 σ of the chair noise (5 cm, 0.25 rad).
            assert!(
                nearest.x.abs() < 0.2 && (nearest.y - 0.22).abs() < 0.2,
                "{nearest:?}"
            );
            assert!(wrap_angle(nearest.theta).abs() < 1.0);
            let spoon = plate.relative(&pose_of(s, "Spoon"));
            assert!((spoon.x - 0.18).abs() < 0.08 && spoon.y.abs() < 0.08);
        }
    }

    #[test]
    fn magazines_split_between_nightstand_and_coffee_table() {
        let w = household();
        let sessions = generate_sessions(&w, "magazines", 300, 0.2, 4).unwrap();
        let honest: Vec<_> = sessions
            .iter()
            .filter(|s| s.kind == UserKind::Honest)
            .collect();
        let night = honest
            .iter()
            .filter(|s| s.placements[0].surface == "Nightstand")
            .count();
        let coffee = honest
            .iter()
            .filter(|s| s.placements[0].surface == "Coffee Table")
            .count();
        assert_eq!(night + coffee, honest.len());
        assert!(night > 90 && coffee > 90, "{night} / {coffee}");
    }

    #[test]
    fn dishes_go_to_the_sink_tub() {
        let w = household();
        let sessions = generate_sessions(&w, "dishes", 100, 0.25, 8).unwrap();
        for s in sessions.iter().filter(|s| s.kind == UserKind::Honest) {
            let layout = &w.configurations[s.configuration as usize];
            let (_, sink) = layout.surface("Sink Unit").unwrap();
            let tub = sink.poi.iter().find(|p| p.name == "Sink Tub").unwrap();
            for p in &s.placements {
                assert_eq!(p.surface, "Sink Unit");
                let r = tub.position.relative(&p.pose);
                assert!(tub.footprint.contains(r.x * 0.5, r.y * 0.5), "{p:?}");
            }
        }
    }

    #[test]
    fn demo_dataset_covers_every_task() {
        let w = household();
        let data = demo_dataset(&w, 1);
        let names: Vec<&str> = data.iter().map(|(t, _)| t.as_str()).collect();
        assert_eq!(names, TASKS);
        for (task, placements) in &data {
            let users = placements.iter().map(|p| p.session).max().unwrap() + 1;
            assert!((30..=60).contains(&users), "{task}: {users}");
        }
        assert_eq!(demo_dataset(&w, 1), data);
    }
}
