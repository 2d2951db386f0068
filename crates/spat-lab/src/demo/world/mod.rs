//! The demo household world of thesis §5.4 / §6.3.3 (Fig. 5.1): 4 areas, 13 surfaces and
//! 18 POIs, laid out in 16 world configurations, with the item catalogue and the four
//! crowd tasks (magazines, dirty dishes, table setting, table setting with a napkin).
//!
//! Every configuration has the same rooms, surfaces and POIs (names, types, footprints and
//! POI poses in their surface frames); only the room poses in the world and the surface
//! poses in their rooms differ. The variation is drawn from a fixed seed, so
//! [`household`] always returns the same world.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use spat_core::geometry::{Pose, wrap_angle};
use spat_core::model::{Footprint, Layout, Poi, Room, Surface, TaskItem};
use std::f64::consts::{FRAC_PI_2, PI};

/// Number of world configurations of the demo world (thesis §5.4: 16).
pub const CONFIGURATIONS: usize = 16;

/// Fixed seed of the configuration variation, so the demo world never changes.
const LAYOUT_SEED: u64 = 0x5EED_2015;

/// A world with its configurations, item catalogue and tasks, ready to be loaded.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct DemoWorld {
    pub name: String,
    pub description: String,
    /// Exactly [`CONFIGURATIONS`] instances of the layout.
    pub configurations: Vec<Layout>,
    pub items: Vec<ItemDef>,
    pub tasks: Vec<TaskDef>,
}

/// An item type of the catalogue.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ItemDef {
    pub name: String,
    pub footprint: Footprint,
}

/// A crowd task: its key, the description shown to users, and the items to place.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TaskDef {
    /// Short key: `"magazines"`, `"dishes"`, `"table"` or `"napkin"`.
    pub name: String,
    pub description: String,
    pub items: Vec<TaskItem>,
}

impl DemoWorld {
    /// The task with this key.
    pub fn task(&self, name: &str) -> Option<&TaskDef> {
        self.tasks.iter().find(|t| t.name == name)
    }

    /// The catalogue entry of an item type.
    pub fn item(&self, name: &str) -> Option<&ItemDef> {
        self.items.iter().find(|i| i.name == name)
    }
}

// ---------------------------------------------------------------------------------------
// Base layout
// ---------------------------------------------------------------------------------------

struct SurfaceSpec {
    name: &'static str,
    /// Base pose in the room frame.
    base: Pose,
    footprint: Footprint,
    /// Extra room kept free around the surface (chairs around a table).
    clearance: f64,
    /// May be turned by a quarter turn in some configurations (free-standing furniture).
    free_standing: bool,
    poi: Vec<Poi>,
}

struct RoomSpec {
    name: &'static str,
    footprint: Footprint,
    surfaces: Vec<SurfaceSpec>,
}

fn fp(width: f64, depth: f64) -> Footprint {
    Footprint { width, depth }
}

fn poi(name: &str, poi_type: &str, x: f64, y: f64, theta: f64, footprint: Footprint) -> Poi {
    Poi {
        name: name.to_string(),
        poi_type: poi_type.to_string(),
        position: Pose::new(x, y, theta),
        footprint,
        footprint_defaulted: false,
    }
}

fn surface(
    name: &'static str,
    x: f64,
    y: f64,
    theta: f64,
    footprint: Footprint,
    poi: Vec<Poi>,
) -> SurfaceSpec {
    SurfaceSpec {
        name,
        base: Pose::new(x, y, theta),
        footprint,
        clearance: 0.05,
        free_standing: false,
        poi,
    }
}

fn chair(name: &str, x: f64, y: f64, theta: f64) -> Poi {
    // A chair's frame sits on the table edge; its +y axis points toward the table.
    poi(name, "Chair", x, y, theta, fp(0.45, 0.45))
}

/// The rooms, surfaces and POIs shared by all configurations (base poses).
fn base_layout() -> Vec<RoomSpec> {
    let kitchen_table = SurfaceSpec {
        clearance: 0.45,
        free_standing: true,
        ..surface(
            "Kitchen Table",
            0.0,
            -0.7,
            0.0,
            fp(1.0, 0.7),
            vec![
                chair("Chair 5", -0.25, -0.35, 0.0),
                chair("Chair 6", 0.25, -0.35, 0.0),
                chair("Chair 7", 0.0, 0.35, PI),
            ],
        )
    };
    let dining_table = SurfaceSpec {
        clearance: 0.45,
        free_standing: true,
        ..surface(
            "Dining Table",
            0.0,
            -0.2,
            0.0,
            fp(1.6, 0.9),
            vec![
                chair("Chair 1", -0.4, -0.45, 0.0),
                chair("Chair 2", 0.4, -0.45, 0.0),
                chair("Chair 3", 0.4, 0.45, PI),
                chair("Chair 4", -0.4, 0.45, PI),
            ],
        )
    };
    let coffee_table = SurfaceSpec {
        clearance: 0.15,
        free_standing: true,
        ..surface("Coffee Table", 0.0, -0.45, 0.0, fp(1.1, 0.6), vec![])
    };
    vec![
        RoomSpec {
            name: "Kitchen",
            footprint: fp(4.5, 4.0),
            surfaces: vec![
                surface("Counter", -1.15, 1.55, PI, fp(1.8, 0.6), vec![]),
                surface(
                    "Sink Unit",
                    0.35,
                    1.55,
                    PI,
                    fp(1.0, 0.6),
                    vec![poi("Sink Tub", "Sink", 0.15, 0.0, 0.0, fp(0.5, 0.4))],
                ),
                surface(
                    "Stove",
                    1.45,
                    1.55,
                    PI,
                    fp(0.8, 0.6),
                    vec![
                        poi("Burner 1", "Burner", -0.2, -0.15, 0.0, fp(0.22, 0.22)),
                        poi("Burner 2", "Burner", 0.2, -0.15, 0.0, fp(0.22, 0.22)),
                        poi("Burner 3", "Burner", -0.2, 0.15, 0.0, fp(0.22, 0.22)),
                        poi("Burner 4", "Burner", 0.2, 0.15, 0.0, fp(0.22, 0.22)),
                    ],
                ),
                kitchen_table,
            ],
        },
        RoomSpec {
            name: "Dining Room",
            footprint: fp(4.0, 4.0),
            surfaces: vec![
                dining_table,
                surface("Sideboard", 0.0, 1.6, PI, fp(1.4, 0.45), vec![]),
            ],
        },
        RoomSpec {
            name: "Living Room",
            footprint: fp(5.0, 4.5),
            surfaces: vec![
                surface(
                    "Couch",
                    0.0,
                    -1.6,
                    0.0,
                    fp(2.0, 0.9),
                    vec![
                        poi("Cushion 1", "Cushion", -0.65, 0.0, 0.0, fp(0.6, 0.7)),
                        poi("Cushion 2", "Cushion", 0.0, 0.0, 0.0, fp(0.6, 0.7)),
                        poi("Cushion 3", "Cushion", 0.65, 0.0, 0.0, fp(0.6, 0.7)),
                    ],
                ),
                coffee_table,
                surface(
                    "TV Unit",
                    0.0,
                    1.85,
                    PI,
                    fp(1.6, 0.45),
                    vec![poi("TV", "TV", 0.0, 0.05, 0.0, fp(1.0, 0.2))],
                ),
                surface("Bookshelf", -2.1, 0.6, -FRAC_PI_2, fp(0.9, 0.35), vec![]),
            ],
        },
        RoomSpec {
            name: "Bedroom",
            footprint: fp(4.0, 4.0),
            surfaces: vec![
                surface(
                    "Bed",
                    0.0,
                    0.8,
                    PI,
                    fp(1.6, 2.0),
                    vec![
                        poi("Pillow 1", "Pillow", -0.35, 0.76, 0.0, fp(0.5, 0.3)),
                        poi("Pillow 2", "Pillow", 0.35, 0.76, 0.0, fp(0.5, 0.3)),
                    ],
                ),
                surface("Nightstand", 1.2, 1.6, PI, fp(0.5, 0.45), vec![]),
                surface("Dresser", -0.6, -1.6, 0.0, fp(1.2, 0.5), vec![]),
            ],
        },
    ]
}

// ---------------------------------------------------------------------------------------
// Geometry helpers for the layout checks
// ---------------------------------------------------------------------------------------

/// Corners of a footprint centred on `pose`, in the parent frame of `pose`.
pub(crate) fn corners(pose: &Pose, footprint: &Footprint, margin: f64) -> [(f64, f64); 4] {
    let (w, d) = (
        footprint.width / 2.0 + margin,
        footprint.depth / 2.0 + margin,
    );
    [
        pose.transform_point(-w, -d),
        pose.transform_point(w, -d),
        pose.transform_point(w, d),
        pose.transform_point(-w, d),
    ]
}

/// True when two convex quadrilaterals overlap with positive area (separating axis test).
pub(crate) fn quads_overlap(a: &[(f64, f64); 4], b: &[(f64, f64); 4]) -> bool {
    for quad in [a, b] {
        for i in 0..4 {
            let (x0, y0) = quad[i];
            let (x1, y1) = quad[(i + 1) % 4];
            let (nx, ny) = (y0 - y1, x1 - x0);
            let project = |q: &[(f64, f64); 4]| {
                q.iter()
                    .map(|&(x, y)| x * nx + y * ny)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            };
            let (alo, ahi) = project(a);
            let (blo, bhi) = project(b);
            if ahi <= blo + 1e-9 || bhi <= alo + 1e-9 {
                return false;
            }
        }
    }
    true
}

fn inside(points: &[(f64, f64); 4], footprint: &Footprint) -> bool {
    points.iter().all(|&(x, y)| footprint.contains(x, y))
}

// ---------------------------------------------------------------------------------------
// Configurations
// ---------------------------------------------------------------------------------------

/// Cell centres of the 2×2 grid rooms are placed on; 7 m apart, wider than any room even
/// after a quarter turn and the jitter below.
const CELLS: [(f64, f64); 4] = [(-3.5, 3.5), (3.5, 3.5), (-3.5, -3.5), (3.5, -3.5)];
const ROOM_JITTER: f64 = 0.4;
const SURFACE_JITTER: f64 = 0.25;
const SURFACE_TURN: f64 = 0.12;

/// Draws surface poses for one room: every surface (with its clearance) inside the room
/// and no two overlapping. Falls back to the base layout when no draw fits.
fn room_surfaces(spec: &RoomSpec, rng: &mut StdRng) -> Vec<Pose> {
    'attempt: for _ in 0..200 {
        let mut placed: Vec<(Pose, [(f64, f64); 4])> = Vec::new();
        for s in &spec.surfaces {
            let mut ok = None;
            for _ in 0..50 {
                let quarter = if s.free_standing && rng.random_bool(0.3) {
                    FRAC_PI_2
                } else {
                    0.0
                };
                let pose = Pose::new(
                    s.base.x + rng.random_range(-SURFACE_JITTER..=SURFACE_JITTER),
                    s.base.y + rng.random_range(-SURFACE_JITTER..=SURFACE_JITTER),
                    s.base.theta + quarter + rng.random_range(-SURFACE_TURN..=SURFACE_TURN),
                );
                let quad = corners(&pose, &s.footprint, s.clearance);
                if inside(&quad, &spec.footprint)
                    && placed.iter().all(|(_, q)| !quads_overlap(q, &quad))
                {
                    ok = Some((pose, quad));
                    break;
                }
            }
            match ok {
                Some(p) => placed.push(p),
                None => continue 'attempt,
            }
        }
        return placed.into_iter().map(|(p, _)| p).collect();
    }
    spec.surfaces.iter().map(|s| s.base).collect()
}

fn build_configurations(specs: &[RoomSpec]) -> Vec<Layout> {
    let mut rng = StdRng::seed_from_u64(LAYOUT_SEED);
    (0..CONFIGURATIONS)
        .map(|c| {
            // Room r goes to cell (r + c) % 4, so every room visits every cell; the rest
            // (quarter turns, jitter) is drawn.
            let rooms = specs
                .iter()
                .enumerate()
                .map(|(r, spec)| {
                    let (cx, cy) = CELLS[(r + c) % 4];
                    let turn = f64::from(rng.random_range(0..4u8)) * FRAC_PI_2;
                    let position = Pose::new(
                        cx + rng.random_range(-ROOM_JITTER..=ROOM_JITTER),
                        cy + rng.random_range(-ROOM_JITTER..=ROOM_JITTER),
                        wrap_angle(turn),
                    );
                    let poses = room_surfaces(spec, &mut rng);
                    Room {
                        name: spec.name.to_string(),
                        position,
                        footprint: Some(spec.footprint),
                        surface: spec
                            .surfaces
                            .iter()
                            .zip(poses)
                            .map(|(s, position)| Surface {
                                name: s.name.to_string(),
                                position,
                                footprint: s.footprint,
                                footprint_defaulted: false,
                                poi: s.poi.clone(),
                            })
                            .collect(),
                    }
                })
                .collect();
            Layout { rooms }
        })
        .collect()
}

fn item(name: &str, width: f64, depth: f64) -> ItemDef {
    ItemDef {
        name: name.to_string(),
        footprint: fp(width, depth),
    }
}

fn task(name: &str, description: &str, items: &[&str]) -> TaskDef {
    TaskDef {
        name: name.to_string(),
        description: description.to_string(),
        items: items
            .iter()
            .map(|i| TaskItem {
                item: i.to_string(),
                count: 1,
            })
            .collect(),
    }
}

/// The demo household world (thesis §5.4, §6.3.3, Fig. 5.1).
pub fn household() -> DemoWorld {
    let specs = base_layout();
    DemoWorld {
        name: "Household".to_string(),
        description: "The simulated household of the SPAT crowd experiments (thesis §5.4, Fig. 5.1): a kitchen, a \
                      dining room, a living room and a bedroom with 13 surfaces and 18 points of interest, in 16 \
                      world configurations."
            .to_string(),
        configurations: build_configurations(&specs),
        items: vec![
            item("Magazines", 0.22, 0.30),
            item("Dirty Mug", 0.09, 0.09),
            item("Dirty Plate", 0.26, 0.26),
            item("Dirty Spoon", 0.04, 0.17),
            item("Dirty Fork", 0.03, 0.19),
            item("Cup", 0.08, 0.08),
            item("Plate", 0.26, 0.26),
            item("Spoon", 0.04, 0.17),
            item("Fork", 0.03, 0.19),
            item("Napkin", 0.20, 0.20),
            item("Knife", 0.025, 0.22),
            item("Bowl", 0.16, 0.16),
        ],
        tasks: vec![
            // §5.4.1: a stack of magazines, a single item.
            task("magazines", "Your job is to place the given object in an appropriate location in the house.", &[
                "Magazines",
            ]),
            // §5.4.2.
            task("dishes", "Your job is to place the dirty dishes in an appropriate location in the house.", &[
                "Dirty Mug",
                "Dirty Plate",
                "Dirty Spoon",
                "Dirty Fork",
            ]),
            // §5.4.3.
            task("table", "Your job is to set the table with the given objects.", &["Cup", "Plate", "Spoon", "Fork"]),
            // §6.3.3: the same description, with a napkin that belongs under the fork and spoon.
            task("napkin", "Your job is to set the table with the given objects.", &[
                "Cup", "Plate", "Spoon", "Fork", "Napkin",
            ]),
        ],
    }
}

#[cfg(test)]
mod tests;
