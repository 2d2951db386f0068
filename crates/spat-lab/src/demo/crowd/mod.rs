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
//! Honest users realise the thesis's findings (thesis §5.4, §6.3.3):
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
use serde::{Deserialize, Serialize};
use spat_core::geometry::{Pose, wrap_angle};
use spat_core::model::{Footprint, Layout, Placement};
use spat_core::rng::{fnv1a64_str, ziggurat_normal};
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
    fnv1a64_str(task)
}

struct Gen {
    rng: StdRng,
}

impl Gen {
    fn normal(&mut self, sigma: f64) -> f64 {
        sigma * ziggurat_normal(&mut self.rng)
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
mod tests;
