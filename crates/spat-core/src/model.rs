//! Domain types of thesis Ch. 4.2 in the JSON shapes of its examples, shared by the
//! algorithms, the storage layer and the API.
//!
//! A world configuration is one instance of a world's layout: rooms placed in the world
//! frame, surfaces in their room's frame, POIs in their surface's frame (thesis §4.2).

use crate::geometry::Pose;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Extent of a surface or POI, centred on its frame's origin: `width` along x, `depth` along y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Footprint {
    pub width: f64,
    pub depth: f64,
}

impl Footprint {
    /// True when the point `(x, y)` of the owner's frame lies on the footprint (edges included).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x.abs() <= self.width / 2.0 + 1e-9 && y.abs() <= self.depth / 2.0 + 1e-9
    }
}

/// A point of interest on a surface (a chair at a table, a burner on a stove).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Poi {
    /// Unique within the configuration, e.g. `"Chair 2"`.
    pub name: String,
    /// The POI type datasets are built over, e.g. `"Chair"` (thesis Alg. 2 lines 11–15).
    #[serde(rename = "type")]
    pub poi_type: String,
    /// Pose in the surface frame.
    pub position: Pose,
    pub footprint: Footprint,
    /// True when the world gave no footprint and `footprint` is the service's default
    /// (the thesis's world JSON, §4.2.2, has none); left out when false.
    #[serde(default, skip_serializing_if = "is_false")]
    pub footprint_defaulted: bool,
}

/// A placement location (a counter top, a table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Surface {
    /// Unique within the configuration, e.g. `"Dining Table"`.
    pub name: String,
    /// Pose in the room frame.
    pub position: Pose,
    pub footprint: Footprint,
    /// True when the world gave no footprint and `footprint` is the service's default
    /// (the thesis's world JSON, §4.2.2, has none); left out when false.
    #[serde(default, skip_serializing_if = "is_false")]
    pub footprint_defaulted: bool,
    #[serde(default)]
    pub poi: Vec<Poi>,
}

/// An area of the world (a room).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Room {
    pub name: String,
    /// Pose in the world frame.
    pub position: Pose,
    /// Room extent, for drawing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub footprint: Option<Footprint>,
    #[serde(default)]
    pub surface: Vec<Surface>,
}

/// One instance of a world's layout (thesis §4.2.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Layout {
    pub rooms: Vec<Room>,
}

impl Layout {
    /// Finds a surface by name, with the room that holds it.
    pub fn surface(&self, name: &str) -> Option<(&Room, &Surface)> {
        self.rooms
            .iter()
            .flat_map(|r| r.surface.iter().map(move |s| (r, s)))
            .find(|(_, s)| s.name == name)
    }

    /// Pose of a surface in the world frame.
    pub fn surface_in_world(&self, name: &str) -> Option<Pose> {
        self.surface(name)
            .map(|(r, s)| r.position.compose(&s.position))
    }

    /// All surfaces, in document order.
    pub fn surfaces(&self) -> impl Iterator<Item = &Surface> {
        self.rooms.iter().flat_map(|r| r.surface.iter())
    }
}

/// One demonstrated placement d (thesis §4.2.3): the pose of an item in the frame of the
/// surface it was placed on, and its order within the crowd session.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Placement {
    /// The crowd session (one user, one world instance).
    pub session: i64,
    /// The world configuration the session used.
    pub configuration: i64,
    /// Item type name, e.g. `"Cup"`.
    pub item: String,
    /// Surface name within the configuration.
    pub surface: String,
    /// Pose of the item in the surface frame.
    pub pose: Pose,
    /// Order within the session, starting at 0 or 1.
    pub seq: i64,
}

/// An item of a task with how many instances a demonstration places.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TaskItem {
    pub item: String,
    #[serde(default = "one")]
    pub count: u32,
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn one() -> u32 {
    1
}
