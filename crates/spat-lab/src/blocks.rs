//! Block-world demonstration generators of thesis §6.3.1 (variable-size tower) and §6.3.2
//! (uniform-size coloured pyramid, 4 order/placement conditions).
//!
//! Both use one surface, `world` (the thesis's S_world), and no POIs. Demonstrations are
//! deterministic for a seed.

use rand::rngs::Xoshiro256PlusPlus;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use spat_core::geometry::Pose;
use spat_core::model::{Footprint, Layout, Placement, Room, Surface};
use spat_core::rng::std_normal;
use std::collections::BTreeMap;
use utoipa::ToSchema;

/// Name of the single surface of the block worlds.
pub const WORLD: &str = "world";

/// The tower's blocks, largest (bottom) first.
pub const TOWER_BLOCKS: [&str; 5] = ["block1", "block2", "block3", "block4", "block5"];

/// The pyramid's blocks: bottom row lb, mb, db; middle row lg, dg; top r.
pub const PYRAMID_BLOCKS: [&str; 6] = [
    "blocklb", "blockmb", "blockdb", "blocklg", "blockdg", "blockr",
];
/// Row of each pyramid block.
pub const PYRAMID_ROWS: [usize; 6] = [0, 0, 0, 1, 1, 2];

/// The block world: one room with one 4 m × 4 m surface `world`, as configuration 0.
pub fn world_layouts() -> BTreeMap<i64, Layout> {
    let layout = Layout {
        rooms: vec![Room {
            name: "lab".into(),
            position: Pose::IDENTITY,
            footprint: None,
            surface: vec![Surface {
                name: WORLD.into(),
                position: Pose::IDENTITY,
                footprint: Footprint {
                    width: 4.0,
                    depth: 4.0,
                },
                footprint_defaulted: false,
                poi: vec![],
            }],
        }],
    };
    BTreeMap::from([(0, layout)])
}

fn gauss(rng: &mut Xoshiro256PlusPlus, s: [f64; 3]) -> Pose {
    Pose::new(
        s[0] * std_normal(rng),
        s[1] * std_normal(rng),
        s[2] * std_normal(rng),
    )
}

/// §6.3.1: `demos` temporally noise-free demonstrations of the 5-block tower: each places
/// block1 … block5 in order. Per demonstration the tower's axis is perturbed in the world
/// and leans by a small random step per level; each block is placed about the axis with a
/// small error, larger for the big bottom block. So relative errors grow with the distance
/// in the stack and block2 is the tightest in the world frame, as in Table 6.1.
pub fn tower(demos: usize, seed: u64) -> Vec<Placement> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut out = Vec::new();
    for s in 0..demos {
        let axis = Pose::new(0.5, 0.5, 0.0).compose(&gauss(&mut rng, [0.018, 0.018, 0.018]));
        let lean = gauss(&mut rng, [0.006, 0.006, 0.006]);
        let mut level = axis;
        for (k, b) in TOWER_BLOCKS.iter().enumerate() {
            if k > 0 {
                level = level.compose(&lean);
            }
            let err = if k == 0 { 0.009 } else { 0.004 };
            out.push(Placement {
                session: s as i64,
                configuration: 0,
                item: b.to_string(),
                surface: WORLD.into(),
                pose: level.compose(&gauss(&mut rng, [err, err, err])),
                seq: k as i64,
            });
        }
    }
    out
}

/// The 4 conditions of §6.3.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PyramidCondition {
    /// Same order (lb, mb, db, lg, dg, r), same slots.
    ConsistentOrderConsistentPlacement,
    /// Random order within each row, same slots.
    RandomOrderConsistentPlacement,
    /// Same order, random slots within each row.
    ConsistentOrderRandomPlacement,
    /// Random order and random slots within each row.
    RandomOrderRandomPlacement,
}

impl PyramidCondition {
    pub const ALL: [PyramidCondition; 4] = [
        PyramidCondition::ConsistentOrderConsistentPlacement,
        PyramidCondition::RandomOrderConsistentPlacement,
        PyramidCondition::ConsistentOrderRandomPlacement,
        PyramidCondition::RandomOrderRandomPlacement,
    ];

    pub fn title(&self) -> &'static str {
        match self {
            PyramidCondition::ConsistentOrderConsistentPlacement => {
                "Consistent Order, Consistent Placement"
            }
            PyramidCondition::RandomOrderConsistentPlacement => {
                "Random Order, Consistent Placement"
            }
            PyramidCondition::ConsistentOrderRandomPlacement => {
                "Consistent Order, Random Placement"
            }
            PyramidCondition::RandomOrderRandomPlacement => "Random Order, Random Placement",
        }
    }

    fn random_order(&self) -> bool {
        matches!(
            self,
            PyramidCondition::RandomOrderConsistentPlacement
                | PyramidCondition::RandomOrderRandomPlacement
        )
    }

    fn random_placement(&self) -> bool {
        matches!(
            self,
            PyramidCondition::ConsistentOrderRandomPlacement
                | PyramidCondition::RandomOrderRandomPlacement
        )
    }
}

/// Slot of each pyramid position (block width 0.1 m): bottom row at y = 0, middle row on
/// the gaps at y = 0.1, top at y = 0.2.
const SLOTS: [(f64, f64); 6] = [
    (-0.1, 0.0),
    (0.0, 0.0),
    (0.1, 0.0),
    (-0.05, 0.1),
    (0.05, 0.1),
    (0.0, 0.2),
];

/// §6.3.2: `demos` demonstrations of the 6-block pyramid under `condition`. Rows are
/// always built bottom to top; the pyramid's position varies widely in the world, each
/// block is placed within a few millimetres of its slot.
pub fn pyramid(condition: PyramidCondition, demos: usize, seed: u64) -> Vec<Placement> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let rows: [Vec<usize>; 3] = [vec![0, 1, 2], vec![3, 4], vec![5]];
    let mut out = Vec::new();
    for s in 0..demos {
        let origin = Pose::new(
            1.0 * std_normal(&mut rng) * 0.4,
            std_normal(&mut rng) * 0.4,
            std_normal(&mut rng) * 0.1,
        );
        let mut seq = 0;
        for row in &rows {
            // slot_of[j]: the slot of the j-th block of the row.
            let mut slot_of = row.clone();
            if condition.random_placement() {
                slot_of.shuffle(&mut rng);
            }
            let mut order: Vec<usize> = (0..row.len()).collect();
            if condition.random_order() {
                order.shuffle(&mut rng);
            }
            for j in order {
                let (x, y) = SLOTS[slot_of[j]];
                let local = Pose::new(x, y, 0.0).compose(&gauss(&mut rng, [0.004, 0.004, 0.01]));
                out.push(Placement {
                    session: s as i64,
                    configuration: 0,
                    item: PYRAMID_BLOCKS[row[j]].to_string(),
                    surface: WORLD.into(),
                    pose: origin.compose(&local),
                    seq,
                });
                seq += 1;
            }
        }
        // Keep the generator's stream position independent of the condition.
        let _: u64 = rng.random();
    }
    out
}
