//! Tests of the demo world generator.

use super::*;
use std::collections::HashSet;

fn signature(l: &Layout) -> Vec<(String, String, String, String)> {
    // (room, surface, poi name, poi type + footprints + poi pose), frame-independent parts only.
    let mut v = Vec::new();
    for r in &l.rooms {
        for s in &r.surface {
            v.push((
                r.name.clone(),
                s.name.clone(),
                String::new(),
                format!("{:?}", s.footprint),
            ));
            for p in &s.poi {
                v.push((
                    r.name.clone(),
                    s.name.clone(),
                    p.name.clone(),
                    format!("{} {:?} {:?}", p.poi_type, p.footprint, p.position),
                ));
            }
        }
    }
    v
}

#[test]
fn counts_in_every_configuration() {
    let w = household();
    assert_eq!(w.configurations.len(), 16);
    for l in &w.configurations {
        assert_eq!(l.rooms.len(), 4);
        assert_eq!(l.surfaces().count(), 13);
        assert_eq!(l.surfaces().map(|s| s.poi.len()).sum::<usize>(), 18);
        let names: Vec<&str> = l.rooms.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["Kitchen", "Dining Room", "Living Room", "Bedroom"]);
    }
}

#[test]
fn names_unique_and_same_across_configurations() {
    let w = household();
    let first = signature(&w.configurations[0]);
    for l in &w.configurations {
        let surfaces: HashSet<&str> = l.surfaces().map(|s| s.name.as_str()).collect();
        assert_eq!(surfaces.len(), 13);
        let pois: HashSet<&str> = l
            .surfaces()
            .flat_map(|s| s.poi.iter().map(|p| p.name.as_str()))
            .collect();
        assert_eq!(pois.len(), 18);
        assert_eq!(signature(l), first);
    }
    let items: HashSet<&str> = w.items.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(items.len(), w.items.len());
}

#[test]
fn configurations_pairwise_different() {
    let w = household();
    for i in 0..w.configurations.len() {
        for j in i + 1..w.configurations.len() {
            let (a, b) = (&w.configurations[i], &w.configurations[j]);
            assert_ne!(a, b, "configurations {i} and {j} are equal");
            let room_poses = |l: &Layout| l.rooms.iter().map(|r| r.position).collect::<Vec<_>>();
            let surface_poses = |l: &Layout| l.surfaces().map(|s| s.position).collect::<Vec<_>>();
            assert_ne!(room_poses(a), room_poses(b));
            assert_ne!(surface_poses(a), surface_poses(b));
        }
    }
}

#[test]
fn every_surface_moves_between_configurations() {
    let w = household();
    for s in w.configurations[0].surfaces() {
        let poses: Vec<Pose> = w
            .configurations
            .iter()
            .map(|l| l.surface(&s.name).unwrap().1.position)
            .collect();
        let distinct = poses
            .iter()
            .enumerate()
            .filter(|(i, p)| !poses[..*i].contains(p))
            .count();
        assert!(
            distinct >= 12,
            "{} has only {distinct} distinct poses",
            s.name
        );
    }
    for r in 0..4 {
        let cells: HashSet<(bool, bool)> = w
            .configurations
            .iter()
            .map(|l| (l.rooms[r].position.x > 0.0, l.rooms[r].position.y > 0.0))
            .collect();
        assert_eq!(cells.len(), 4, "room {r} does not visit every cell");
    }
}

#[test]
fn deterministic() {
    assert_eq!(household(), household());
}

#[test]
fn rooms_do_not_overlap_and_surfaces_fit() {
    let w = household();
    for (c, l) in w.configurations.iter().enumerate() {
        let quads: Vec<_> = l
            .rooms
            .iter()
            .map(|r| corners(&r.position, &r.footprint.unwrap(), 0.0))
            .collect();
        for i in 0..quads.len() {
            for j in i + 1..quads.len() {
                assert!(
                    !quads_overlap(&quads[i], &quads[j]),
                    "config {c}: rooms {i} and {j} overlap"
                );
            }
        }
        for r in &l.rooms {
            let rf = r.footprint.unwrap();
            let sq: Vec<_> = r
                .surface
                .iter()
                .map(|s| corners(&s.position, &s.footprint, 0.0))
                .collect();
            for (s, q) in r.surface.iter().zip(&sq) {
                assert!(inside(q, &rf), "config {c}: {} leaves {}", s.name, r.name);
            }
            for i in 0..sq.len() {
                for j in i + 1..sq.len() {
                    assert!(
                        !quads_overlap(&sq[i], &sq[j]),
                        "config {c}: surfaces overlap in {}",
                        r.name
                    );
                }
            }
        }
    }
}

#[test]
fn pois_on_their_surface() {
    let w = household();
    for s in w.configurations[0].surfaces() {
        for p in &s.poi {
            assert!(
                s.footprint.contains(p.position.x, p.position.y),
                "{} off {}",
                p.name,
                s.name
            );
        }
    }
    let (_, table) = w.configurations[0].surface("Dining Table").unwrap();
    assert_eq!(
        table.poi.iter().filter(|p| p.poi_type == "Chair").count(),
        4
    );
    let (_, sink) = w.configurations[0].surface("Sink Unit").unwrap();
    assert!(
        sink.poi
            .iter()
            .any(|p| p.name == "Sink Tub" && p.poi_type == "Sink")
    );
}

#[test]
fn overlap_test_detects_overlap() {
    let a = corners(&Pose::new(0.0, 0.0, 0.0), &fp(1.0, 1.0), 0.0);
    let b = corners(&Pose::new(0.9, 0.0, 0.7), &fp(1.0, 1.0), 0.0);
    let c = corners(&Pose::new(1.0, 0.0, 0.0), &fp(1.0, 1.0), 0.0);
    assert!(quads_overlap(&a, &b));
    assert!(!quads_overlap(&a, &c));
}

#[test]
fn tasks_reference_catalogue_items() {
    let w = household();
    let keys: Vec<&str> = w.tasks.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(keys, ["magazines", "dishes", "table", "napkin"]);
    for t in &w.tasks {
        for i in &t.items {
            assert!(w.item(&i.item).is_some(), "{} not in catalogue", i.item);
        }
    }
}
