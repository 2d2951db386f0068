//! Grounding a trained template in a world: the Eq. 5.1 answer with world-frame poses
//! (thesis §5.3, Eq. 5.1) and the world-frame poses of an execution plan's steps
//! (thesis §5.4, Alg. 3/4). Pure functions of a template and a world; the service serves
//! exactly what [`place`] and [`ground_plan`] compute (see `docs/design.md`).
//!
//! Where a reference has several instances in the world (a POI type such as "Chair" with
//! one chair per seat around several tables), the instances are ordered by preference:
//! those on the surface where the crowd put the item most often (the item's surface model
//! with the most points) first, document order otherwise.

use super::dataset::{RefKind, Reference};
use super::plan::Plan;
use super::template::{Hypothesis, Model, TrainedTemplate, World, WorldPose};
use crate::geometry::Pose;
use crate::model::Layout;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use utoipa::ToSchema;

/// World frames of every instance of `reference`, the likeliest first (see the module
/// docs for the order of POI instances).
pub fn frames_by_preference(
    t: &TrainedTemplate,
    world: &World<'_>,
    item: &str,
    reference: &Reference,
) -> Vec<(String, Pose)> {
    let mut frames = world.frames(reference);
    if reference.kind != RefKind::Poi {
        return frames;
    }
    let favourite = t
        .models
        .iter()
        .filter(|m| m.item == item && m.reference.kind == RefKind::Surface)
        .max_by(|a, b| {
            a.n.cmp(&b.n)
                .then_with(|| b.reference.name.cmp(&a.reference.name))
        })
        .map(|m| m.reference.name.clone());
    if let Some(surface) = favourite
        && let Some((_, s)) = world.layout.surface(&surface)
    {
        let on_it: BTreeSet<&str> = s.poi.iter().map(|p| p.name.as_str()).collect();
        // A stable sort: instances on the favourite surface first, document order otherwise.
        frames.sort_by_key(|(name, _)| !on_it.contains(name.as_str()));
    }
    frames
}

/// The answer to "where should `item` go?" (Eq. 5.1).
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceAnswer {
    /// The chosen model, its mean in the reference frame and, given a world, in the world
    /// frame for every instance of its reference, the likeliest instance first.
    pub hypothesis: Hypothesis,
    /// True when the pinned reference chose the model.
    pub pinned: bool,
    /// Every other valid model of the item whose reference is present, best first.
    pub alternatives: Vec<Model>,
}

/// Eq. 5.1: the valid model of `item` with the smallest π whose reference is in `present`
/// — or, when `pin` names a present reference the template has a model for, that model
/// (thesis §8.3, preferred hypotheses) — grounded in `world` when one is given.
/// `None` when no valid model of the item has its reference present (and no pin applies).
pub fn place(
    t: &TrainedTemplate,
    item: &str,
    present: &BTreeSet<Reference>,
    world: Option<&World<'_>>,
    pin: Option<&Reference>,
) -> Option<PlaceAnswer> {
    let pinned = pin
        .filter(|rf| present.contains(rf))
        .and_then(|rf| t.model(item, rf));
    let model = match pinned {
        Some(m) => m.clone(),
        None => t.query(item, present)?.model,
    };
    let frames = world
        .map(|w| frames_by_preference(t, w, item, &model.reference))
        .unwrap_or_default();
    let hypothesis = Hypothesis {
        pose_in_reference: model.mean,
        world: frames
            .into_iter()
            .map(|(reference_instance, frame)| WorldPose {
                reference_instance,
                frame,
                pose: frame.compose(&model.mean),
            })
            .collect(),
        model,
    };
    let alternatives = t
        .hypotheses(item, Some(present))
        .into_iter()
        .filter(|m| m.key != hypothesis.model.key)
        .cloned()
        .collect();
    Some(PlaceAnswer {
        hypothesis,
        pinned: pinned.is_some(),
        alternatives,
    })
}

/// Eq. 5.1 in a world: [`place`] with everything the world holds present and no pin.
pub fn query_in_world(t: &TrainedTemplate, item: &str, world: &World<'_>) -> Option<Hypothesis> {
    place(t, item, &world.present(), Some(world), None).map(|a| a.hypothesis)
}

/// The references a plan may use in a layout: its surfaces and POI types (items become
/// present only as the plan places them).
pub fn plan_references(layout: &Layout) -> BTreeSet<Reference> {
    World {
        layout,
        items: &BTreeMap::new(),
    }
    .present()
    .into_iter()
    .filter(|r| r.kind != RefKind::Item)
    .collect()
}

/// A plan step's pose in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct GroundedStep {
    pub item: String,
    pub reference: Reference,
    /// The reference instance used (surface, POI instance, or `item#k`).
    pub reference_instance: Option<String>,
    /// The model's mean in the world frame; None when the reference is not in the world.
    pub pose: Option<Pose>,
}

/// The steps of `plan` in the world frame of `layout`, starting from the items already
/// placed (`items`, world-frame poses by item type). Each step uses the likeliest
/// instance of its reference; an item a step places becomes a reference instance for
/// the steps after it.
pub fn ground_plan(
    plan: &Plan,
    t: &TrainedTemplate,
    layout: &Layout,
    items: &BTreeMap<String, Vec<Pose>>,
) -> Vec<GroundedStep> {
    let mut placed = items.clone();
    plan.steps
        .iter()
        .map(|s| {
            let world = World {
                layout,
                items: &placed,
            };
            let frame = frames_by_preference(t, &world, &s.item, &s.reference)
                .into_iter()
                .next();
            let mean = t.model(&s.item, &s.reference).map(|m| m.mean);
            let (instance, pose) = match (frame, mean) {
                (Some((name, f)), Some(m)) => (Some(name), Some(f.compose(&m))),
                _ => (None, None),
            };
            if let Some(p) = pose {
                placed.entry(s.item.clone()).or_default().push(p);
            }
            GroundedStep {
                item: s.item.clone(),
                reference: s.reference.clone(),
                reference_instance: instance,
                pose,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::params::LearnParams;
    use crate::learn::plan::PlanOptions;
    use crate::learn::template::{Plans, sort_models};
    use crate::model::{Footprint, Poi, Room, Surface};

    fn model(item: &str, reference: Reference, pi: f64, n: usize, mean: Pose) -> Model {
        let mut m = Model {
            key: crate::learn::dataset::dataset_key(item, &reference),
            item: item.into(),
            reference,
            pi,
            psi: 0.0,
            phi: 0.0,
            valid: false,
            n,
            k: 1,
            log_likelihood: 0.0,
            iterations: 1,
            converged: true,
            cluster: 0,
            cluster_size: n,
            mean,
            covariance: [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]],
        };
        m.reweigh(0.5, 1.1);
        m
    }

    fn template(models: Vec<Model>) -> TrainedTemplate {
        let mut models = models;
        sort_models(&mut models);
        let mut items: Vec<String> = models.iter().map(|m| m.item.clone()).collect();
        items.sort();
        items.dedup();
        TrainedTemplate {
            params: LearnParams::default(),
            items,
            total_placements: 0,
            min_points: 0.0,
            models,
            datasets: vec![],
            pruned: vec![],
            failed: vec![],
            plans: Plans {
                greedy: None,
                optimal: None,
                error: None,
            },
        }
    }

    fn chair(name: &str, x: f64) -> Poi {
        Poi {
            name: name.into(),
            poi_type: "Chair".into(),
            position: Pose::new(x, -0.5, 0.0),
            footprint: Footprint {
                width: 0.4,
                depth: 0.4,
            },
            footprint_defaulted: false,
        }
    }

    /// Two tables, each with one chair; the coffee table comes first in the document.
    fn layout() -> Layout {
        let table = |name: &str, x: f64, poi: Vec<Poi>| Surface {
            name: name.into(),
            position: Pose::new(x, 0.0, 0.0),
            footprint: Footprint {
                width: 1.0,
                depth: 1.0,
            },
            footprint_defaulted: false,
            poi,
        };
        Layout {
            rooms: vec![Room {
                name: "Room".into(),
                position: Pose::new(10.0, 0.0, 0.0),
                footprint: None,
                surface: vec![
                    table("Coffee Table", 0.0, vec![chair("Chair 1", 0.1)]),
                    table("Dining Table", 5.0, vec![chair("Chair 2", -0.1)]),
                ],
            }],
        }
    }

    fn cup_template() -> TrainedTemplate {
        template(vec![
            model(
                "Cup",
                Reference::poi("Chair"),
                0.2,
                30,
                Pose::new(0.0, 0.3, 0.0),
            ),
            model(
                "Cup",
                Reference::surface("Dining Table"),
                0.5,
                25,
                Pose::new(0.1, 0.0, 0.0),
            ),
            model(
                "Cup",
                Reference::surface("Coffee Table"),
                0.9,
                5,
                Pose::new(0.0, 0.0, 0.0),
            ),
            model(
                "Cup",
                Reference::item("Plate"),
                3.0,
                20,
                Pose::new(0.0, 0.0, 0.0),
            ),
        ])
    }

    #[test]
    fn answer_is_the_smallest_valid_pi_and_poi_instances_follow_the_crowd() {
        let t = cup_template();
        let layout = layout();
        let items = BTreeMap::new();
        let world = World {
            layout: &layout,
            items: &items,
        };
        let a = place(&t, "Cup", &world.present(), Some(&world), None).unwrap();
        assert_eq!(a.hypothesis.model.reference, Reference::poi("Chair"));
        assert!(!a.pinned);
        // The Dining Table holds the Cup's biggest surface model, so its chair comes first
        // although the Coffee Table's chair is first in the document.
        let names: Vec<&str> = a
            .hypothesis
            .world
            .iter()
            .map(|w| w.reference_instance.as_str())
            .collect();
        assert_eq!(names, ["Chair 2", "Chair 1"]);
        let w0 = &a.hypothesis.world[0];
        let expected = Pose::new(10.0 + 5.0 - 0.1, -0.5 + 0.3, 0.0);
        assert!(w0.pose.distance(&expected) < 1e-9, "{:?}", w0.pose);
        // The invalid item model (π > δ) is no alternative; both valid surface models are.
        let alt: Vec<&str> = a.alternatives.iter().map(|m| m.key.as_str()).collect();
        assert_eq!(alt.len(), 2, "{alt:?}");
        assert!(a.alternatives[0].pi <= a.alternatives[1].pi);
        assert_eq!(query_in_world(&t, "Cup", &world), Some(a.hypothesis));
    }

    #[test]
    fn a_present_pin_wins_an_absent_one_does_not() {
        let t = cup_template();
        let present: BTreeSet<Reference> =
            [Reference::poi("Chair"), Reference::surface("Coffee Table")].into();
        let pin = Reference::surface("Coffee Table");
        let a = place(&t, "Cup", &present, None, Some(&pin)).unwrap();
        assert!(a.pinned);
        assert_eq!(a.hypothesis.model.reference, pin);
        assert!(a.hypothesis.world.is_empty());
        let absent = Reference::surface("Dining Table");
        let b = place(&t, "Cup", &present, None, Some(&absent)).unwrap();
        assert!(!b.pinned);
        assert_eq!(b.hypothesis.model.reference, Reference::poi("Chair"));
        let nothing = BTreeSet::from([Reference::item("Plate")]);
        assert_eq!(place(&t, "Cup", &nothing, None, None), None);
    }

    #[test]
    fn a_grounded_plan_makes_placed_items_references_for_later_steps() {
        let t = template(vec![
            model(
                "Plate",
                Reference::surface("Dining Table"),
                0.1,
                30,
                Pose::new(0.2, 0.0, 0.0),
            ),
            model(
                "Fork",
                Reference::item("Plate"),
                0.1,
                30,
                Pose::new(0.0, 0.2, 0.0),
            ),
        ]);
        let layout = layout();
        let opts = PlanOptions {
            pins: Default::default(),
            present: Some(plan_references(&layout)),
        };
        let plan = t.greedy_plan(&opts).unwrap();
        let steps = ground_plan(&plan, &t, &layout, &BTreeMap::new());
        assert_eq!(steps.len(), 2);
        assert_eq!(steps[0].item, "Plate");
        let plate = steps[0].pose.unwrap();
        assert!(plate.distance(&Pose::new(15.2, 0.0, 0.0)) < 1e-9);
        assert_eq!(steps[1].reference_instance.as_deref(), Some("Plate#0"));
        assert!(steps[1].pose.unwrap().distance(&Pose::new(15.2, 0.2, 0.0)) < 1e-9);
        assert!(!plan_references(&layout).contains(&Reference::item("Plate")));
    }
}
