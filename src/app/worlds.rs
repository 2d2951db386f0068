//! Worlds, world configurations and the item catalogue (thesis §4.2).

use super::validate::{self, footprint, name};
use super::{AdminGrant, App, AppError, AppResult, Paged};
use crate::store::{ConfigurationRecord, ItemRecord, Page, WorldRecord};
use serde::{Deserialize, Serialize};
use spat_core::geometry::Pose;
use spat_core::model::{Footprint, Layout, Poi, Room, Surface};
use std::collections::HashSet;
use utoipa::ToSchema;

/// Footprint of a surface posted without one (thesis §4.2.2 gives none): 1 m × 1 m. The
/// placement check of a crowd placement (it must lie on its surface) uses it and says so
/// when it refuses a placement; the surface is marked `footprint_defaulted`.
pub const DEFAULT_SURFACE_FOOTPRINT: Footprint = Footprint {
    width: 1.0,
    depth: 1.0,
};
/// Footprint of a POI posted without one: 0.1 m × 0.1 m (only drawn; no check uses it);
/// the POI is marked `footprint_defaulted`.
pub const DEFAULT_POI_FOOTPRINT: Footprint = Footprint {
    width: 0.1,
    depth: 0.1,
};
/// Type of a POI posted without one: its datasets are built per type (Alg. 2), so
/// untyped POIs share the one type `poi`.
pub const DEFAULT_POI_TYPE: &str = "poi";
/// Name of the configuration of a world posted as one bare thesis layout.
pub const DEFAULT_CONFIGURATION: &str = "default";

/// A point of interest as the thesis writes it (`name`, `position`); `type` and
/// `footprint` are optional.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PoiInput {
    pub name: String,
    /// The POI type datasets are built over (default `poi`).
    #[serde(rename = "type", default, skip_serializing_if = "Option::is_none")]
    pub poi_type: Option<String>,
    /// Pose in the surface frame.
    pub position: Pose,
    /// Default 0.1 m × 0.1 m (then marked `footprint_defaulted`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub footprint: Option<Footprint>,
    /// As `GET` returns it: true when the footprint is the default because the world gave
    /// none. Posted back with the default footprint (or none) it keeps that meaning; with
    /// any other footprint it is refused as a contradiction.
    #[serde(default)]
    pub footprint_defaulted: bool,
}

/// A surface as the thesis writes it; `footprint` optional.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct SurfaceInput {
    pub name: String,
    /// Pose in the room frame.
    pub position: Pose,
    /// Default 1 m × 1 m (then marked `footprint_defaulted`); crowd placements must lie
    /// on it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub footprint: Option<Footprint>,
    /// As `GET` returns it: true when the footprint is the default because the world gave
    /// none. Posted back with the default footprint (or none) it keeps that meaning; with
    /// any other footprint it is refused as a contradiction.
    #[serde(default)]
    pub footprint_defaulted: bool,
    #[serde(default)]
    pub poi: Vec<PoiInput>,
}

/// A room (area) as the thesis writes it.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct RoomInput {
    pub name: String,
    /// Pose in the world frame.
    pub position: Pose,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub footprint: Option<Footprint>,
    #[serde(default)]
    pub surface: Vec<SurfaceInput>,
}

/// The footprint to store and whether it is the default: none given (or the default given
/// back with `footprint_defaulted`) is the default; `footprint_defaulted` with another
/// footprint is refused at `at/footprint_defaulted`.
fn resolve_footprint(
    at: &str,
    given: Option<Footprint>,
    defaulted: bool,
    default: Footprint,
    what: &str,
) -> AppResult<(Footprint, bool)> {
    match given {
        None => Ok((default, true)),
        Some(f) if defaulted && f != default => Err(AppError::invalid(
            format!("{at}/footprint_defaulted"),
            format!(
                "is true but the footprint ({} × {} m) is not the {what} default ({} × {} m): \
                 leave `footprint_defaulted` out to give this footprint, or leave the \
                 footprint out to use the default",
                f.width, f.depth, default.width, default.depth
            ),
        )),
        Some(f) => Ok((f, defaulted)),
    }
}

impl RoomInput {
    /// The stored room; `at` is the JSON pointer of this room in the request.
    fn into_room(self, at: &str) -> AppResult<Room> {
        let mut surfaces = Vec::with_capacity(self.surface.len());
        for (si, s) in self.surface.into_iter().enumerate() {
            let sat = format!("{at}/surface/{si}");
            let (footprint, footprint_defaulted) = resolve_footprint(
                &sat,
                s.footprint,
                s.footprint_defaulted,
                DEFAULT_SURFACE_FOOTPRINT,
                "surface",
            )?;
            let mut poi = Vec::with_capacity(s.poi.len());
            for (pi, p) in s.poi.into_iter().enumerate() {
                let (footprint, footprint_defaulted) = resolve_footprint(
                    &format!("{sat}/poi/{pi}"),
                    p.footprint,
                    p.footprint_defaulted,
                    DEFAULT_POI_FOOTPRINT,
                    "POI",
                )?;
                poi.push(Poi {
                    name: p.name,
                    poi_type: p.poi_type.unwrap_or_else(|| DEFAULT_POI_TYPE.into()),
                    position: p.position,
                    footprint,
                    footprint_defaulted,
                });
            }
            surfaces.push(Surface {
                name: s.name,
                position: s.position,
                footprint,
                footprint_defaulted,
                poi,
            });
        }
        Ok(Room {
            name: self.name,
            position: self.position,
            footprint: self.footprint,
            surface: surfaces,
        })
    }
}

/// A world configuration to create: a name and the thesis's layout JSON (`rooms` →
/// `surface` → `poi`). An `id` (as `GET` returns it) is ignored.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct NewConfiguration {
    pub name: String,
    pub rooms: Vec<RoomInput>,
}

impl NewConfiguration {
    /// The name and the stored layout; `at` is the JSON pointer of this configuration in
    /// the request (`""` when its `rooms` are the body's).
    fn layout(self, at: &str) -> AppResult<(String, Layout)> {
        let rooms = self
            .rooms
            .into_iter()
            .enumerate()
            .map(|(ri, r)| r.into_room(&format!("{at}/rooms/{ri}")))
            .collect::<AppResult<_>>()?;
        Ok((self.name, Layout { rooms }))
    }
}

/// A world to create: a name and its configurations, or the thesis's world JSON (one
/// configuration's `rooms`, optionally with a `name`). What `GET /api/v1/worlds/{id}`
/// returns can be posted back as is (`id`, `created_at` and the configurations' ids are
/// ignored).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct NewWorld {
    /// Required with `configurations`; for a bare thesis layout the default is
    /// `World <first 8 hex digits of the layout's SHA-256>`, so posting the same layout
    /// twice is a conflict.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default)]
    pub description: String,
    /// One or more configurations (the thesis's crowd study has 16).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub configurations: Option<Vec<NewConfiguration>>,
    /// The thesis's world JSON: one configuration, named `default`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rooms: Option<Vec<RoomInput>>,
}

/// A world as `GET /api/v1/worlds/{id}` returns it: every configuration with its layout,
/// in the shape `POST /api/v1/worlds` takes.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct WorldView {
    pub id: i64,
    pub name: String,
    pub description: String,
    /// Epoch milliseconds.
    pub created_at: i64,
    pub configurations: Vec<ConfigurationView>,
}

/// One configuration of a [`WorldView`]: its id, name and the thesis layout.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct ConfigurationView {
    pub id: i64,
    pub name: String,
    pub rooms: Vec<Room>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewItem {
    pub name: String,
    pub footprint: Footprint,
}

impl App {
    /// Creates a world with its configurations (or from one bare thesis layout).
    pub async fn create_world(&self, _: &AdminGrant, w: NewWorld) -> AppResult<WorldRecord> {
        validate::description(&w.description)?;
        // Paths of layout errors follow the body: `/rooms/…` for a bare thesis layout.
        let bare = w.rooms.is_some();
        let (world_name, configurations) = match (w.configurations, w.rooms) {
            (Some(_), Some(_)) => {
                return Err(AppError::invalid(
                    "/rooms",
                    "give either `configurations` or one layout's `rooms`, not both",
                ));
            }
            (None, None) => {
                return Err(AppError::invalid(
                    "/configurations",
                    "a world needs `configurations` (or the thesis's `rooms`)",
                ));
            }
            (Some(c), None) => {
                let name = w
                    .name
                    .ok_or_else(|| AppError::invalid("/name", "a world needs a name"))?;
                let c = c
                    .into_iter()
                    .enumerate()
                    .map(|(i, c)| c.layout(&format!("/configurations/{i}")))
                    .collect::<AppResult<_>>()?;
                (name, c)
            }
            (None, Some(rooms)) => {
                let (_, layout) = NewConfiguration {
                    name: DEFAULT_CONFIGURATION.into(),
                    rooms,
                }
                .layout("")?;
                let name = match w.name {
                    Some(n) => n,
                    None => default_world_name(&layout)?,
                };
                (name, vec![(DEFAULT_CONFIGURATION.to_string(), layout)])
            }
        };
        name("/name", &world_name)?;
        if configurations.is_empty() || configurations.len() > 1000 {
            return Err(AppError::invalid(
                "/configurations",
                "a world needs 1 to 1000 configurations",
            ));
        }
        let mut seen = HashSet::new();
        for (i, (cname, layout)) in configurations.iter().enumerate() {
            name(&format!("configurations[{i}].name"), cname)?;
            if !seen.insert(cname.clone()) {
                return Err(AppError::invalid(
                    format!("configurations[{i}].name"),
                    "is used twice",
                ));
            }
            let at = if bare {
                String::new()
            } else {
                format!("configurations[{i}]")
            };
            validate::layout(&at, layout)?;
        }
        Ok(self
            .store
            .create_world(&world_name, &w.description, &configurations)
            .await?)
    }

    pub async fn list_worlds(&self, page: Page) -> AppResult<Paged<WorldRecord>> {
        let (items, total) = self.store.list_worlds(page).await?;
        Ok(Paged::new(items, total, page))
    }

    /// A world with every configuration's layout (see [`WorldView`]).
    pub async fn get_world(&self, id: i64) -> AppResult<WorldView> {
        let world = self.store.get_world(id).await?;
        let configurations = self
            .store
            .list_configurations(id)
            .await?
            .into_iter()
            .map(|c| ConfigurationView {
                id: c.id,
                name: c.name,
                rooms: c.layout.rooms,
            })
            .collect();
        Ok(WorldView {
            id: world.id,
            name: world.name,
            description: world.description,
            created_at: world.created_at,
            configurations,
        })
    }

    /// Deletes a world, its configurations, tasks and their placements.
    pub async fn delete_world(&self, _: &AdminGrant, id: i64) -> AppResult<()> {
        Ok(self.store.delete_world(id).await?)
    }

    pub async fn add_configuration(
        &self,
        _: &AdminGrant,
        world_id: i64,
        c: NewConfiguration,
    ) -> AppResult<ConfigurationRecord> {
        let (cname, layout) = c.layout("")?;
        name("name", &cname)?;
        validate::layout("", &layout)?;
        Ok(self
            .store
            .add_configuration(world_id, &cname, &layout)
            .await?)
    }

    pub async fn list_configurations(&self, world_id: i64) -> AppResult<Vec<ConfigurationRecord>> {
        self.store.get_world(world_id).await?;
        Ok(self.store.list_configurations(world_id).await?)
    }

    pub async fn get_configuration(&self, id: i64) -> AppResult<ConfigurationRecord> {
        Ok(self.store.get_configuration(id).await?)
    }

    /// Adds an item type to the catalogue.
    pub async fn create_item(&self, _: &AdminGrant, i: NewItem) -> AppResult<ItemRecord> {
        name("name", &i.name)?;
        footprint("footprint", &i.footprint)?;
        Ok(self.store.create_item(&i.name, i.footprint).await?)
    }

    pub async fn list_items(&self, page: Page) -> AppResult<Paged<ItemRecord>> {
        let (items, total) = self.store.list_items(page).await?;
        Ok(Paged::new(items, total, page))
    }
}

/// `World <8 hex digits>`: the start of the SHA-256 of the layout's JSON.
fn default_world_name(layout: &Layout) -> AppResult<String> {
    use sha2::{Digest, Sha256};
    let json = serde_json::to_vec(layout)
        .map_err(|e| AppError::internal(format!("a layout did not serialise: {e}")))?;
    let digest = Sha256::digest(&json);
    Ok(format!("World {}", hex::encode(&digest[..4])))
}
