//! Tests of the crowd generator.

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
