//! Reference-frame datasets D(item | reference) (thesis Alg. 2 and assumptions 1–5 of
//! §5.3.2; `docs/thesis-map.md`).
//!
//! For each placement d of item i_d on surface s_d in session u:
//! - D(i_d | surface s_d): the pose of i_d in the s_d frame;
//! - D(i_d | POI type t) for each POI type on s_d: the pose relative to the nearest instance
//!   of t by (x, y) distance in the surface frame;
//! - D(i_d | item type i) for each other item type that u placed on s_d: the pose relative
//!   to the nearest instance of i among u's placements on s_d (never other sessions), with
//!   the temporal flag `before = 1` when d's sequence number is lower than the reference's.
//!
//! A dataset is kept when it has at least δ_prune·|D| points, |D| being the task's number of
//! placements; pruned datasets are reported with their counts and the reason.

use super::LearnError;
use crate::geometry::Pose;
use crate::model::{Layout, Placement};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use utoipa::ToSchema;

/// Kind of a reference frame. The order (surface < POI < item) breaks plan ties.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum RefKind {
    Surface,
    Poi,
    Item,
}

/// A reference frame: a surface by name, a POI by type, or an item by type.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ToSchema)]
pub struct Reference {
    pub kind: RefKind,
    pub name: String,
}

impl Reference {
    pub fn surface(name: &str) -> Reference {
        Reference {
            kind: RefKind::Surface,
            name: name.to_string(),
        }
    }
    pub fn poi(poi_type: &str) -> Reference {
        Reference {
            kind: RefKind::Poi,
            name: poi_type.to_string(),
        }
    }
    pub fn item(item: &str) -> Reference {
        Reference {
            kind: RefKind::Item,
            name: item.to_string(),
        }
    }
}

impl fmt::Display for Reference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let k = match self.kind {
            RefKind::Surface => "surface",
            RefKind::Poi => "poi",
            RefKind::Item => "item",
        };
        write!(f, "{k}:{}", self.name)
    }
}

/// Stable key of a dataset, `item|kind:name`; also the input of its seed.
pub fn dataset_key(item: &str, reference: &Reference) -> String {
    format!("{item}|{reference}")
}

/// One point of a dataset: the item's pose in the reference frame, and where it came from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DataPoint {
    pub pose: Pose,
    /// The item was placed strictly before the reference instance (always false for
    /// surfaces and POIs).
    pub before: bool,
    pub session: i64,
}

/// A dataset D(item | reference), kept or pruned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Dataset {
    pub key: String,
    pub item: String,
    pub reference: Reference,
    pub points: Vec<DataPoint>,
    /// Kept for training (|points| ≥ δ_prune·|D|).
    pub kept: bool,
    /// Why the dataset was pruned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// All datasets of a task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DatasetSet {
    /// |D|: placements of the task (all items, all sessions).
    pub total_placements: usize,
    /// δ_prune·|D|.
    pub min_points: f64,
    /// Every dataset, kept and pruned, sorted by item, then reference (kind, name).
    pub datasets: Vec<Dataset>,
}

impl DatasetSet {
    pub fn kept(&self) -> impl Iterator<Item = &Dataset> {
        self.datasets.iter().filter(|d| d.kept)
    }
    pub fn pruned(&self) -> impl Iterator<Item = &Dataset> {
        self.datasets.iter().filter(|d| !d.kept)
    }
}

/// Canonical order of placements, so that results do not depend on input order.
pub fn canonical(placements: &[Placement]) -> Vec<Placement> {
    let mut v = placements.to_vec();
    v.sort_by(|a, b| {
        (a.session, a.seq, &a.item, &a.surface, a.configuration)
            .cmp(&(b.session, b.seq, &b.item, &b.surface, b.configuration))
            .then(a.pose.x.total_cmp(&b.pose.x))
            .then(a.pose.y.total_cmp(&b.pose.y))
            .then(a.pose.theta.total_cmp(&b.pose.theta))
    });
    v
}

/// Alg. 2: builds every dataset of a task and prunes the under-represented ones.
pub fn build_datasets(
    placements: &[Placement],
    layouts: &BTreeMap<i64, Layout>,
    delta_prune: f64,
) -> Result<DatasetSet, LearnError> {
    let placements = canonical(placements);
    for (i, p) in placements.iter().enumerate() {
        if !p.pose.is_finite() {
            return Err(LearnError::InvalidPlacement {
                index: i,
                reason: "pose is not finite".into(),
            });
        }
    }
    // Placements of each session on each surface.
    let mut by_session_surface: BTreeMap<(i64, &str), Vec<&Placement>> = BTreeMap::new();
    for p in &placements {
        by_session_surface
            .entry((p.session, p.surface.as_str()))
            .or_default()
            .push(p);
    }
    let mut sets: BTreeMap<(String, Reference), Vec<DataPoint>> = BTreeMap::new();
    let mut push = |item: &str, r: Reference, dp: DataPoint| {
        sets.entry((item.to_string(), r)).or_default().push(dp);
    };
    for d in &placements {
        let layout = layouts
            .get(&d.configuration)
            .ok_or(LearnError::UnknownConfiguration {
                configuration: d.configuration,
            })?;
        let (_, surface) =
            layout
                .surface(&d.surface)
                .ok_or_else(|| LearnError::UnknownSurface {
                    configuration: d.configuration,
                    surface: d.surface.clone(),
                })?;
        // Surface frame (Alg. 2 line 16).
        push(
            &d.item,
            Reference::surface(&d.surface),
            DataPoint {
                pose: d.pose,
                before: false,
                session: d.session,
            },
        );
        // Nearest POI of each type (lines 11–15, assumption 3).
        let mut nearest_poi: BTreeMap<&str, (f64, &str, Pose)> = BTreeMap::new();
        for poi in &surface.poi {
            let dist = poi.position.planar_distance(&d.pose);
            let e = nearest_poi.entry(poi.poi_type.as_str()).or_insert((
                f64::INFINITY,
                "",
                Pose::IDENTITY,
            ));
            if dist < e.0 || (dist == e.0 && poi.name.as_str() < e.1) {
                *e = (dist, poi.name.as_str(), poi.position);
            }
        }
        for (t, (_, _, frame)) in nearest_poi {
            push(
                &d.item,
                Reference::poi(t),
                DataPoint {
                    pose: frame.relative(&d.pose),
                    before: false,
                    session: d.session,
                },
            );
        }
        // Nearest instance of each other item type of the same session on the same surface
        // (lines 6–10, assumptions 1–2).
        let mut nearest_item: BTreeMap<&str, (f64, &Placement)> = BTreeMap::new();
        for o in &by_session_surface[&(d.session, d.surface.as_str())] {
            if o.item == d.item {
                continue;
            }
            let dist = o.pose.planar_distance(&d.pose);
            match nearest_item.get(o.item.as_str()) {
                Some((bd, _)) if *bd <= dist => {}
                _ => {
                    nearest_item.insert(o.item.as_str(), (dist, o));
                }
            }
        }
        for (t, (_, o)) in nearest_item {
            push(
                &d.item,
                Reference::item(t),
                DataPoint {
                    pose: o.pose.relative(&d.pose),
                    before: d.seq < o.seq,
                    session: d.session,
                },
            );
        }
    }
    let total = placements.len();
    let min_points = delta_prune * total as f64;
    let datasets = sets
        .into_iter()
        .map(|((item, reference), points)| {
            let kept = points.len() as f64 >= min_points;
            let reason = (!kept).then(|| {
                format!(
                    "{} points < δ_prune·|D| = {delta_prune}·{total} = {:.2}",
                    points.len(),
                    min_points
                )
            });
            Dataset {
                key: dataset_key(&item, &reference),
                item,
                reference,
                points,
                kept,
                reason,
            }
        })
        .collect();
    Ok(DatasetSet {
        total_placements: total,
        min_points,
        datasets,
    })
}
