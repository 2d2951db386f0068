//! Tests of the persistence models and queries (thesis §7.3, Alg. 5, Eq. 7.3). Hand-computed values are in
//! minutes; `M` converts to ms.

use super::*;
use proptest::prelude::{ProptestConfig, any, prop_assert, prop_assert_eq, proptest};

const M: i64 = 60_000;

fn snap(surface: &str, t_min: i64, items: &[&str]) -> Snapshot {
    Snapshot {
        surface: surface.into(),
        time: t_min * M,
        items: items.iter().map(|s| s.to_string()).collect(),
    }
}

fn env1(surfaces: &[&str]) -> Environment {
    Environment::new(1, surfaces, None).unwrap()
}

fn ingest_z(env: &mut Environment, s: &Snapshot, z: f64) -> SnapshotOutcome {
    env.ingest_with(s, &FixedSampler(z), UpdateMode::Learn)
        .unwrap()
}

#[test]
fn alg5_hand_timeline_t1_to_t5() {
    // Seen at t1..t4 = 0, 10, 20, 30 min, missing at t5 = 50 min: Δ = 20 min.
    for (z, t_f_min) in [(0.0, 40.0), (1.5, 50.0), (-2.0, 30.0), (0.75, 45.0)] {
        let mut env = env1(&["table"]);
        for t in [0, 10, 20, 30] {
            ingest_z(&mut env, &snap("table", t, &["cup"]), z);
        }
        let p = env.pair("cup", "table").unwrap();
        assert!(p.present);
        assert_eq!((p.first_seen, p.last_seen, p.observations), (0, 30 * M, 4));
        assert_eq!(p.mu, f64::INFINITY);
        let out = ingest_z(&mut env, &snap("table", 50, &[]), z);
        // z = 0: g = Δ/2 = 10 → t_f = (30 − 0) + 10 = 40; z = 1.5: g = 10 + 20 = 30 →
        // clipped to Δ = 20 → 50; z = −2: g < 0 → 0 → 30; z = .75: g = 10 + 5 → 45.
        assert_eq!(out.removals.len(), 1);
        assert_eq!(out.removals[0].t_f, Some(t_f_min * M as f64));
        let p = env.pair("cup", "table").unwrap();
        assert!(!p.present);
        assert_eq!(p.mu, t_f_min * M as f64);
        assert_eq!(p.mu_history, vec![t_f_min * M as f64]);
        assert_eq!((p.removals, p.last_seen), (1, 30 * M));
    }
    assert_eq!(removal_sample(0, 30 * M, 50 * M, 0.0), 40.0 * M as f64);
}

#[test]
fn weighted_mu_over_three_removals_by_hand() {
    // Runs: [0, 30] gone at 50 → t_f = 30 + 10 = 40; [100, 140] gone at 180 → 40 + 20 = 60;
    // [200, 210] gone at 230 → 10 + 10 = 20 (z = 0: g = Δ/2).
    // μ1 = 40; μ2 = (1·40 + 60)/(1 + 1) = 50; μ3 = (½·40 + 1·50 + 20)/(½ + 1 + 1) = 36.
    let mut env = env1(&["table"]);
    let timeline: &[(i64, &[&str])] = &[
        (0, &["cup"]),
        (10, &["cup"]),
        (20, &["cup"]),
        (30, &["cup"]),
        (50, &[]),
        (100, &["cup"]),
        (140, &["cup"]),
        (180, &[]),
        (200, &["cup"]),
        (210, &["cup"]),
        (230, &[]),
    ];
    for (t, items) in timeline {
        ingest_z(&mut env, &snap("table", *t, items), 0.0);
    }
    let p = env.pair("cup", "table").unwrap();
    let ms = |m: f64| m * M as f64;
    assert_eq!(p.mu_history, vec![ms(40.0), ms(50.0), ms(36.0)]);
    assert_eq!(p.mu, ms(36.0));
    assert_eq!((p.removals, p.observations), (3, 8));
    assert_eq!((p.first_seen, p.last_seen), (200 * M, 210 * M));
    // The same arithmetic directly.
    assert_eq!(weighted_mu(&[40.0, 50.0], 20.0), 36.0);
    assert_eq!(weighted_mu(&[], 7.0), 7.0);
}

#[test]
fn eq_7_3_values_and_infinite_mu() {
    let mut p = PairState::new("cup", "table", 0);
    assert_eq!(p.probability(1_000_000_000), 1.0, "μ = ∞ gives P = 1");
    p.mu = 60.0 * M as f64;
    assert!((p.probability(60 * M) - (-1.0f64).exp()).abs() < 1e-15);
    assert!((p.probability(30 * M) - 0.606_530_659_712_633_4).abs() < 1e-15);
    assert!((p.probability(120 * M) - 0.135_335_283_236_612_7).abs() < 1e-15);
    assert_eq!(p.probability(0), 1.0);
    assert_eq!(p.probability(-5), 1.0, "before the last sighting");
    assert_eq!(probability(0.0, 0, 1), 0.0);
}

#[test]
fn robot_moved_uses_the_exact_time() {
    let mut env = env1(&["a", "b"]);
    ingest_z(&mut env, &snap("a", 0, &["cup"]), 0.0);
    ingest_z(&mut env, &snap("a", 10, &["cup"]), 0.0);
    let out = env.robot_moved("cup", "a", "b", 25 * M).unwrap();
    assert!(out.created);
    assert_eq!(out.removal.unwrap().t_f, Some(25.0 * M as f64));
    let a = env.pair("cup", "a").unwrap();
    assert_eq!(a.mu, 25.0 * M as f64);
    assert!(!a.present);
    assert_eq!(a.last_seen, 25 * M);
    let b = env.pair("cup", "b").unwrap();
    assert!(b.present);
    assert_eq!(
        (b.first_seen, b.last_seen, b.observations),
        (25 * M, 25 * M, 1)
    );
    // A second removal from `a` is weighted with the first, still without sampling.
    env.robot_moved("cup", "b", "a", 30 * M).unwrap();
    env.robot_moved("cup", "a", "b", 45 * M).unwrap(); // t_f = 15
    let a = env.pair("cup", "a").unwrap();
    assert_eq!(a.mu, ((25.0 + 15.0) / 2.0) * M as f64);
    // Errors leave everything unchanged.
    let before = env.pairs.clone();
    assert!(matches!(
        env.robot_moved("cup", "a", "a", 50 * M),
        Err(SearchError::SameSurface(_))
    ));
    assert!(matches!(
        env.robot_moved("cup", "a", "b", 40 * M),
        Err(SearchError::BeforeLastSeen { .. })
    ));
    assert!(matches!(
        env.robot_moved("cup", "a", "nowhere", 60 * M),
        Err(SearchError::UnknownSurface(_))
    ));
    assert_eq!(env.pairs, before);
}

#[test]
fn suggestions_rank_by_p_and_baselines_differ() {
    let mut env = env1(&["counter", "table", "shelf"]);
    // Cup: long stays on the counter, short ones on the table.
    let tl: &[(&str, i64, &[&str])] = &[
        ("counter", 0, &["cup"]),
        ("counter", 100, &["cup"]),
        ("counter", 200, &[]),
        ("table", 210, &["cup"]),
        ("table", 220, &[]),
        ("counter", 230, &["cup"]),
        ("counter", 300, &["cup"]),
        ("counter", 400, &[]),
        ("table", 410, &["cup"]),
    ];
    for (s, t, items) in tl {
        ingest_z(&mut env, &snap(s, *t, items), 0.0);
    }
    let counter = env.pair("cup", "counter").unwrap().mu;
    let table = env.pair("cup", "table").unwrap().mu;
    assert!(counter > table);
    // μ(counter) = (150 + 120)/2 = 135 min, μ(table) = 5 min. A minute after 410 the
    // table (seen last) wins; an hour later the counter.
    assert_eq!((counter, table), (135.0 * M as f64, 5.0 * M as f64));
    let s = env.suggest("cup", 411 * M, Strategy::Tpm, 0).unwrap();
    assert_eq!(s.suggestion.as_deref(), Some("table"));
    let s = env.suggest("cup", 470 * M, Strategy::Tpm, 0).unwrap();
    assert_eq!(s.suggestion.as_deref(), Some("counter"));
    assert_eq!(s.surfaces.len(), 3);
    assert_eq!(s.surfaces[2].surface, "shelf");
    assert_eq!(s.surfaces[2].probability, 0.0);
    assert_eq!(s.surfaces[2].last_seen, None);
    let p0 = &s.surfaces[0];
    let expect = (-((470 - 300) as f64 * M as f64) / counter).exp();
    assert!((p0.probability - expect).abs() < 1e-12);
    assert_eq!(p0.observations, 4);
    // Baselines.
    let ls = env.suggest("cup", 470 * M, Strategy::LastSeen, 0).unwrap();
    assert_eq!(ls.suggestion.as_deref(), Some("table"));
    let mf = env
        .suggest("cup", 470 * M, Strategy::MostFrequent, 0)
        .unwrap();
    assert_eq!(mf.suggestion.as_deref(), Some("counter"));
    // Random: deterministic for a seed, uniform over the three surfaces.
    let mut counts = [0usize; 3];
    for seed in 0..3000u64 {
        let r = env.suggest("cup", 470 * M, Strategy::Random, seed).unwrap();
        assert_eq!(
            r.suggestion,
            env.best("cup", 470 * M, Strategy::Random, seed)
        );
        let k = env.surface_id(r.suggestion.as_deref().unwrap()).unwrap();
        counts[k] += 1;
    }
    assert!(
        counts.iter().all(|&c| (850..1150).contains(&c)),
        "{counts:?}"
    );
    // TP Random: μ within the gap range, stable per seed.
    let (lo, hi) = (env.gaps.min_gap.unwrap(), env.gaps.max_gap.unwrap());
    assert_eq!((lo, hi), (10 * M, 100 * M));
    for seed in 0..50 {
        let mu = tp_random_mu(env.seed, seed, "cup", "table", &env.gaps);
        assert!(mu >= lo as f64 && mu <= hi as f64);
        assert_eq!(mu, tp_random_mu(env.seed, seed, "cup", "table", &env.gaps));
    }
    // The environment's seed is part of the draw: another environment draws differently.
    let differ = (0..20)
        .filter(|&s| {
            tp_random_mu(1, s, "cup", "table", &env.gaps)
                != tp_random_mu(2, s, "cup", "table", &env.gaps)
        })
        .count();
    assert_eq!(differ, 20);
    let tr = env.suggest("cup", 470 * M, Strategy::TpRandom, 3).unwrap();
    assert_eq!(tr.seed, Some(3));
    assert_eq!(tr.surfaces.len(), 3);
}

#[test]
fn most_frequent_ties_go_to_the_most_recent() {
    let mut env = env1(&["a", "b"]);
    ingest_z(&mut env, &snap("a", 0, &["cup"]), 0.0);
    ingest_z(&mut env, &snap("b", 5, &["cup"]), 0.0);
    let s = env
        .suggest("cup", 10 * M, Strategy::MostFrequent, 0)
        .unwrap();
    assert_eq!(s.suggestion.as_deref(), Some("b"));
}

#[test]
fn out_of_order_snapshots_are_not_applied() {
    let mut env = env1(&["a", "b"]);
    ingest_z(&mut env, &snap("a", 0, &["cup"]), 0.0);
    ingest_z(&mut env, &snap("a", 60, &["cup"]), 0.0);
    let pairs = env.pairs.clone();
    let gaps = env.gaps.clone();
    let out = ingest_z(&mut env, &snap("a", 30, &[]), 0.0);
    assert!(!out.applied);
    assert_eq!(env.pairs, pairs);
    assert_eq!(env.gaps, gaps);
    assert_eq!(env.clocks[0].stale, 1);
    assert_eq!(env.clocks[0].last_snapshot, Some(60 * M));
    // Another surface's older snapshot is in order for that surface.
    let out = ingest_z(&mut env, &snap("b", 30, &["book"]), 0.0);
    assert!(out.applied);
    // Same millisecond as the newest: applied.
    assert!(ingest_z(&mut env, &snap("a", 60, &["cup", "fork"]), 0.0).applied);
}

#[test]
fn bad_input_changes_nothing() {
    let mut env = Environment::new(1, &["a", "b"], Some(&["cup", "book"])).unwrap();
    env.ingest(&snap("a", 0, &["cup"])).unwrap();
    let before = (env.pairs.clone(), env.clocks.clone(), env.gaps.clone());
    assert!(matches!(
        env.ingest(&snap("kitchen", 1, &["cup"])),
        Err(SearchError::UnknownSurface(_))
    ));
    assert!(matches!(
        env.ingest(&snap("a", 1, &["cup", "ghost"])),
        Err(SearchError::UnknownItem(_))
    ));
    assert!(matches!(
        env.suggest("ghost", 0, Strategy::Tpm, 0),
        Err(SearchError::UnknownItem(_))
    ));
    // A state of another surface handed to apply_snapshot.
    let mut clock = env.clocks[1].clone();
    let mut gaps = env.gaps.clone();
    let mut wrong = env.pairs[0].clone();
    let r = apply_snapshot(
        &mut clock,
        &mut gaps,
        &mut wrong,
        &snap("b", 2, &[]),
        &FixedSampler(0.0),
        UpdateMode::Learn,
    );
    assert!(matches!(r, Err(SearchError::WrongSurface { .. })));
    assert_eq!(wrong, env.pairs[0]);
    assert_eq!(gaps, env.gaps);
    assert_eq!(
        (env.pairs.clone(), env.clocks.clone(), env.gaps.clone()),
        before
    );
    assert!(millis_from_f64(f64::NAN).is_err());
    assert!(millis_from_f64(f64::INFINITY).is_err());
    assert_eq!(millis_from_f64(1.5e12), Ok(1_500_000_000_000));
    assert!("bogus".parse::<Strategy>().is_err());
    assert_eq!("tp_random".parse::<Strategy>(), Ok(Strategy::TpRandom));
    // A query handed a pair of a surface the environment does not have.
    let stray = PairState::new("cup", "attic", 0);
    let ctx = QueryContext {
        strategy: Strategy::Tpm,
        seed: 0,
        gaps: &env.gaps,
        clocks: &[],
    };
    assert!(matches!(
        suggest("cup", 0, &env.surfaces, [&stray], &ctx),
        Err(SearchError::UnknownSurface(_))
    ));
}

#[test]
fn json_uses_null_for_infinite_mu() {
    let p = PairState::new("cup", "table", 5);
    let j = serde_json::to_value(&p).unwrap();
    assert!(j["mu"].is_null());
    let back: PairState = serde_json::from_value(j).unwrap();
    assert_eq!(back.mu, f64::INFINITY);
    assert_eq!(back, p);
}

#[test]
fn curve_points_follow_eq_7_3() {
    let mut p = PairState::new("cup", "table", 0);
    p.mu = 10.0 * M as f64;
    let c = persistence_curve(&p, -10 * M, 40 * M, 6).unwrap();
    let ts: Vec<i64> = c.points.iter().map(|q| q.t / M).collect();
    assert_eq!(ts, vec![-10, 0, 10, 20, 30, 40]);
    assert_eq!(c.points[0].p, 1.0);
    assert_eq!(c.points[1].p, 1.0);
    assert!((c.points[2].p - (-1.0f64).exp()).abs() < 1e-15);
    assert!(persistence_curve(&p, 5, 5, 10).is_err());
    assert!(persistence_curve(&p, 0, 5, 1).is_err());
    assert_eq!(default_window(&p), (0, 50 * M));
}

#[test]
fn seeded_sampler_is_stable() {
    let s = SeededSampler { seed: 42 };
    let z = s.standard_normal("cup", "table", 123);
    assert_eq!(z, s.standard_normal("cup", "table", 123));
    assert_ne!(z, s.standard_normal("cup", "table", 124));
    assert_ne!(
        z,
        SeededSampler { seed: 43 }.standard_normal("cup", "table", 123)
    );
    // Pinned: a change of the hash or the generator would break the replay of stored
    // models (z ≈ −0.0403).
    assert_eq!(z.to_bits(), 0xbfa4_a770_ea32_fd39);
}

/// A random arrival-ordered stream: mostly in order, some late.
fn stream() -> impl proptest::strategy::Strategy<Value = Vec<(usize, i64, Vec<bool>)>> {
    proptest::collection::vec(
        (
            0usize..3,
            -30i64..120,
            proptest::collection::vec(any::<bool>(), 4),
        ),
        1..80,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Incremental ingestion — in memory with the state written to JSON and read back
    /// between snapshots, and as a service would do it, row by row through the public
    /// `apply_snapshot` — equals a replay from scratch.
    #[test]
    fn replay_equals_incremental(steps in stream(), seed in any::<u64>()) {
        let surfaces = ["a", "b", "c"];
        let items = ["cup", "fork", "book", "plant"];
        let mut t = 0i64;
        let mut snaps = Vec::new();
        for (s, dt, seen) in &steps {
            t += dt * 1000; // negative steps create out-of-order snapshots
            let its: Vec<String> = items.iter().zip(seen).filter(|(_, b)| **b).map(|(i, _)| i.to_string()).collect();
            snaps.push(Snapshot { surface: surfaces[*s].into(), time: t * 7, items: its });
        }
        let mut inc = Environment::new(seed, &surfaces, None).unwrap();
        // What the service does: per surface, rows of JSON, read, updated by the public
        // apply_snapshot with full validation, written back.
        let mut rows: Vec<Vec<String>> = vec![Vec::new(); 3];
        let mut clock_rows: Vec<String> = surfaces
            .iter()
            .map(|s| serde_json::to_string(&SurfaceClock::new(s)).unwrap())
            .collect();
        let mut gap_row = serde_json::to_string(&GapStats::default()).unwrap();
        let sampler = SeededSampler { seed };
        for sn in &snaps {
            inc.ingest(sn).unwrap();
            let json = serde_json::to_string(&inc).unwrap();
            inc = serde_json::from_str(&json).unwrap();
            inc.reindex();
            let k = surfaces.iter().position(|s| *s == sn.surface).unwrap();
            let mut pairs: Vec<PairState> =
                rows[k].iter().map(|r| serde_json::from_str(r).unwrap()).collect();
            let mut clock: SurfaceClock = serde_json::from_str(&clock_rows[k]).unwrap();
            let mut gaps: GapStats = serde_json::from_str(&gap_row).unwrap();
            apply_snapshot(&mut clock, &mut gaps, &mut pairs, sn, &sampler, UpdateMode::Learn)
                .unwrap();
            rows[k] = pairs.iter().map(|p| serde_json::to_string(p).unwrap()).collect();
            clock_rows[k] = serde_json::to_string(&clock).unwrap();
            gap_row = serde_json::to_string(&gaps).unwrap();
        }
        let rep = Environment::replay(seed, &surfaces, None, &snaps).unwrap();
        prop_assert_eq!(&inc.pairs, &rep.pairs);
        prop_assert_eq!(&inc.clocks, &rep.clocks);
        prop_assert_eq!(&inc.gaps, &rep.gaps);
        for (k, ps) in rep.pairs.iter().enumerate() {
            let stored: Vec<PairState> =
                rows[k].iter().map(|r| serde_json::from_str(r).unwrap()).collect();
            prop_assert_eq!(&stored, ps);
            let clock: SurfaceClock = serde_json::from_str(&clock_rows[k]).unwrap();
            prop_assert_eq!(&clock, &rep.clocks[k]);
        }
        let gaps: GapStats = serde_json::from_str(&gap_row).unwrap();
        prop_assert_eq!(&gaps, &rep.gaps);
        for p in rep.pairs.iter().flatten() {
            prop_assert_eq!(p.mu_history.last().copied().unwrap_or(f64::INFINITY), p.mu);
        }
    }

    /// Late data: ingesting a shuffled history (late snapshots replayed per surface in
    /// time order) gives, bit for bit, the pair states, clocks' times and TP Random range
    /// of in-order ingestion — in both update modes.
    #[test]
    fn shuffled_history_equals_in_order(
        steps in proptest::collection::vec(
            (0usize..3, 1i64..90, proptest::collection::vec(any::<bool>(), 4), any::<bool>()),
            1..60,
        ),
        seed in any::<u64>(),
        shuffle in any::<u64>(),
    ) {
        let surfaces = ["a", "b", "c"];
        let items = ["cup", "fork", "book", "plant"];
        let mut t = 1_704_092_400_000i64;
        let mut snaps = Vec::new();
        for (s, dt, seen, track) in &steps {
            t += dt * 60_000;
            let its: Vec<String> = items.iter().zip(seen).filter(|(_, b)| **b).map(|(i, _)| i.to_string()).collect();
            let mode = if *track { UpdateMode::TrackOnly } else { UpdateMode::Learn };
            snaps.push((Snapshot { surface: surfaces[*s].into(), time: t, items: its }, mode));
        }
        let sampler = SeededSampler { seed };
        let mut ordered = Environment::new(seed, &surfaces, None).unwrap();
        for (sn, mode) in &snaps {
            ordered.ingest_with(sn, &sampler, *mode).unwrap();
        }
        let mut shuffled_snaps = snaps.clone();
        crate::rng::SplitMix64::new(shuffle).shuffle(&mut shuffled_snaps);
        let mut late = Environment::new(seed, &surfaces, None).unwrap();
        late.keep_history();
        for (sn, mode) in &shuffled_snaps {
            prop_assert!(late.ingest_with(sn, &sampler, *mode).unwrap().applied);
        }
        let sorted = |env: &Environment, k: usize| {
            let mut ps = env.pairs[k].clone();
            ps.sort_by(|a, b| a.item.cmp(&b.item));
            ps
        };
        for k in 0..3 {
            let (a, b) = (sorted(&ordered, k), sorted(&late, k));
            prop_assert_eq!(&a, &b);
            for (x, y) in a.iter().zip(&b) {
                prop_assert_eq!(x.mu.to_bits(), y.mu.to_bits());
                prop_assert_eq!(serde_json::to_string(x).unwrap(), serde_json::to_string(y).unwrap());
            }
            prop_assert_eq!(ordered.clocks[k].last_snapshot, late.clocks[k].last_snapshot);
            prop_assert_eq!(ordered.clocks[k].snapshots, late.clocks[k].snapshots);
        }
        prop_assert_eq!(&ordered.gaps, &late.gaps);
        // The query side sees the same models.
        for item in items {
            let at = t + 30 * 60_000;
            for st in Strategy::ALL {
                prop_assert_eq!(ordered.suggest(item, at, st, 1).unwrap(), late.suggest(item, at, st, 1).unwrap());
            }
        }
    }

    /// Quantised μ values survive serde_json's default float parser bit for bit.
    #[test]
    fn quantised_mu_round_trips(x in 0.0f64..1e12) {
        let mu = model::quantize_mu(x);
        let back: f64 = serde_json::from_str(&serde_json::to_string(&mu).unwrap()).unwrap();
        prop_assert_eq!(back.to_bits(), mu.to_bits());
    }
}

#[test]
fn track_only_updates_last_seen_but_not_mu() {
    let mut env = env1(&["a", "b"]);
    ingest_z(&mut env, &snap("a", 0, &["cup"]), 0.0);
    ingest_z(&mut env, &snap("a", 10, &[]), 0.0);
    let mu = env.pair("cup", "a").unwrap().mu;
    let track = |env: &mut Environment, s| {
        env.ingest_with(&s, &FixedSampler(0.0), UpdateMode::TrackOnly)
            .unwrap()
    };
    track(&mut env, snap("a", 20, &["cup"]));
    track(&mut env, snap("a", 30, &[]));
    track(&mut env, snap("b", 40, &["cup"]));
    let a = env.pair("cup", "a").unwrap();
    assert_eq!(
        (a.mu, a.removals, a.observations, a.last_seen),
        (mu, 1, 1, 20 * M)
    );
    // b is known only from tracking: Last Seen uses it, TPM has no model for it.
    let b = env.pair("cup", "b").unwrap();
    assert_eq!((b.observations, b.mu), (0, f64::INFINITY));
    let ls = env.suggest("cup", 41 * M, Strategy::LastSeen, 0).unwrap();
    assert_eq!(ls.suggestion.as_deref(), Some("b"));
    let tpm = env.suggest("cup", 41 * M, Strategy::Tpm, 0).unwrap();
    assert_eq!(tpm.suggestion.as_deref(), Some("a"));
    assert_eq!(tpm.surfaces[1].probability, 0.0);
    // A learned pair that is seen to leave only while tracking keeps μ = ∞ but loses P = 1:
    // it is ranked with the item's mean finite μ (here b's, 0.5 min).
    let mut env = env1(&["a", "b"]);
    ingest_z(&mut env, &snap("a", 0, &["cup"]), 0.0);
    ingest_z(&mut env, &snap("b", 5, &["cup"]), 0.0);
    ingest_z(&mut env, &snap("b", 6, &[]), 0.0);
    track(&mut env, snap("a", 10, &[]));
    let a = env.pair("cup", "a").unwrap();
    assert_eq!((a.present, a.mu), (false, f64::INFINITY));
    let tpm = env.suggest("cup", 11 * M, Strategy::Tpm, 0).unwrap();
    assert_eq!(tpm.suggestion.as_deref(), Some("b"));
    let mu_b = env.pair("cup", "b").unwrap().mu;
    assert_eq!(mu_b, 0.5 * M as f64);
    let pa = tpm.surfaces.iter().find(|r| r.surface == "a").unwrap();
    assert!((pa.probability - (-(11.0 * M as f64) / mu_b).exp()).abs() < 1e-12);
}

#[test]
fn context_resolves_the_thesis_ra3_failure_case() {
    // §7.4.2: μ = 1 h on both surfaces; seen on s1 2 h ago and on s2 1 h 59 min ago. TPM
    // picks s2; the item alternates hourly, and at this hour of day it has always been
    // on s1 — the context model says s1.
    let now: Millis = 1_704_099_600_000 + 10 * 3_600_000; // some day, 19:00 UTC
    let mut s1 = PairState::new("candle", "s1", now - 120 * M);
    let mut s2 = PairState::new("candle", "s2", now - 119 * M);
    for p in [&mut s1, &mut s2] {
        p.observations = 20;
        p.mu = 60.0 * M as f64;
        p.mu_history = vec![p.mu];
        p.tod = vec![0; model::TOD_BINS];
    }
    let b = model::tod_bin(now);
    s1.tod[b] = 6;
    s2.tod[(b + 4) % model::TOD_BINS] = 6; // an hour later
    let surfaces = vec!["s1".to_string(), "s2".to_string()];
    let gaps = GapStats::default();
    let ctx = |strategy| QueryContext {
        strategy,
        seed: 0,
        gaps: &gaps,
        clocks: &[],
    };
    let tpm = suggest("candle", now, &surfaces, [&s1, &s2], &ctx(Strategy::Tpm)).unwrap();
    assert_eq!(tpm.suggestion.as_deref(), Some("s2"));
    let c = suggest(
        "candle",
        now,
        &surfaces,
        [&s1, &s2],
        &ctx(Strategy::Context),
    )
    .unwrap();
    assert_eq!(c.suggestion.as_deref(), Some("s1"));
    let total: f64 = c.surfaces.iter().map(|r| r.score).sum();
    assert!((total - 1.0).abs() < 1e-12);
    // Negative evidence (with no time-of-day preference at this hour): s1 observed empty
    // a minute ago → s2.
    s1.tod[b] = 0;
    let mut clocks = vec![SurfaceClock::new("s1"), SurfaceClock::new("s2")];
    clocks[0].last_snapshot = Some(now - M);
    s1.present = false;
    let q = QueryContext {
        strategy: Strategy::Context,
        seed: 0,
        gaps: &gaps,
        clocks: &clocks,
    };
    let c = suggest("candle", now, &surfaces, [&s1, &s2], &q).unwrap();
    assert_eq!(c.suggestion.as_deref(), Some("s2"));
}

/// Routine model: an old sighting on the item's usual surface stays first (the failure
/// of `context` in protocol A), and the time of day moves the answer.
#[test]
fn routine_keeps_the_usual_place_and_follows_the_time_of_day() {
    let day = 24 * 60;
    let mut env = env1(&["counter", "table", "shelf"]);
    // Ten days: on the counter at 08:00 and 12:00, on the table at 10:00.
    for d in 0..10 {
        let t = d * day;
        ingest_z(&mut env, &snap("counter", t + 8 * 60, &["plate"]), 0.0);
        ingest_z(&mut env, &snap("counter", t + 10 * 60, &[]), 0.0);
        ingest_z(&mut env, &snap("table", t + 10 * 60 + 1, &["plate"]), 0.0);
        ingest_z(&mut env, &snap("table", t + 12 * 60, &[]), 0.0);
        ingest_z(&mut env, &snap("counter", t + 12 * 60 + 1, &["plate"]), 0.0);
    }
    let base = 30 * day * M;
    let at = |h: i64| base + h * 60 * M;
    let best = |h| env.best("plate", at(h), Strategy::Routine, 0).unwrap();
    // Twenty days later: the counter at noon, the table at 10:00.
    assert_eq!(best(12), "counter");
    assert_eq!(best(10), "table");
    let s = env.suggest("plate", at(12), Strategy::Routine, 0).unwrap();
    let total: f64 = s.surfaces.iter().map(|r| r.p.unwrap()).sum();
    assert!((total - 1.0).abs() < 1e-9, "{total}");
    // Context ranks the marked-present counter last once the sighting is old.
    let c = env.suggest("plate", at(12), Strategy::Context, 0).unwrap();
    assert_eq!(c.surfaces.last().unwrap().surface, "counter");
}

/// Negative evidence: a surface observed without the item since its last sighting loses
/// score; a sweep of every surface makes the answer say so.
#[test]
fn negative_evidence_and_not_seen_since() {
    let mut env = env1(&["a", "b", "c"]);
    ingest_z(&mut env, &snap("a", 0, &["key"]), 0.0);
    ingest_z(&mut env, &snap("a", 10, &[]), 0.0);
    ingest_z(&mut env, &snap("b", 20, &["key"]), 0.0);
    ingest_z(&mut env, &snap("b", 30, &[]), 0.0);
    ingest_z(&mut env, &snap("c", 40, &["key"]), 0.0);
    let before = env.suggest("key", 100 * M, Strategy::Routine, 0).unwrap();
    assert_eq!(before.not_seen_since, None);
    let p = |s: &Suggestion, name: &str| {
        s.surfaces
            .iter()
            .find(|r| r.surface == name)
            .unwrap()
            .p
            .unwrap()
    };
    let pa = p(&before, "a");
    // Observe `a` again without the key: its share drops.
    ingest_z(&mut env, &snap("a", 90, &[]), 0.0);
    let after = env.suggest("key", 100 * M, Strategy::Routine, 0).unwrap();
    assert!(p(&after, "a") < pa, "{} vs {pa}", p(&after, "a"));
    assert_eq!(after.not_seen_since, None); // still marked present on c
    // Sweep: c and b without it too.
    ingest_z(&mut env, &snap("c", 91, &[]), 0.0);
    ingest_z(&mut env, &snap("b", 92, &[]), 0.0);
    for st in Strategy::ALL {
        let s = env.suggest("key", 100 * M, st, 0).unwrap();
        assert_eq!(s.not_seen_since, Some(40 * M), "{st}");
    }
}

#[test]
fn limit_keeps_the_best_and_reports_alternatives() {
    let mut env = env1(&["a", "b", "c", "d"]);
    for (k, s) in ["a", "b", "c"].iter().enumerate() {
        ingest_z(&mut env, &snap(s, k as i64 * 10, &["cup"]), 0.0);
        ingest_z(&mut env, &snap(s, k as i64 * 10 + 5, &[]), 0.0);
    }
    ingest_z(&mut env, &snap("c", 40, &["cup"]), 0.0);
    let ctx = QueryContext {
        strategy: Strategy::Routine,
        seed: 0,
        gaps: &env.gaps,
        clocks: &env.clocks,
    };
    let all = suggest("cup", 50 * M, &env.surfaces, env.item_pairs("cup"), &ctx).unwrap();
    let opts = SearchOptions {
        env_seed: 1,
        limit: Some(2),
    };
    let top = suggest_with(
        "cup",
        50 * M,
        &env.surfaces,
        env.item_pairs("cup"),
        &ctx,
        &opts,
    )
    .unwrap();
    assert_eq!(top.surfaces.len(), 2);
    assert_eq!(top.ranked, 4);
    assert_eq!(top.surfaces[..], all.surfaces[..2]);
    assert_eq!(top.suggestion, all.suggestion);
    assert!(top.surfaces[1].p.unwrap() > 0.0);
    let ls = env.suggest("cup", 50 * M, Strategy::LastSeen, 0).unwrap();
    assert_eq!(ls.surfaces[0].p, None);
}

/// Duplicates in one snapshot are ignored (one sighting), not an error.
#[test]
fn duplicate_items_in_a_snapshot_count_once() {
    let mut a = env1(&["t"]);
    let mut b = env1(&["t"]);
    ingest_z(&mut a, &snap("t", 0, &["cup", "cup", "fork"]), 0.0);
    ingest_z(&mut b, &snap("t", 0, &["cup", "fork"]), 0.0);
    assert_eq!(a.pairs, b.pairs);
    assert_eq!(a.pair("cup", "t").unwrap().observations, 1);
}

/// The neighbours in `stored` of every time in `times` below `stored`'s newest, found by
/// looking at every stored time (what the store's two index seeks per time return).
fn neighbors_in(stored: &[Millis], times: &[Millis]) -> Vec<TimeNeighbors> {
    times
        .iter()
        .map(|&at| TimeNeighbors {
            at,
            before: stored.iter().copied().filter(|&s| s <= at).max(),
            after: stored.iter().copied().filter(|&s| s > at).min(),
        })
        .collect()
}

/// Adding times to a range by their neighbours gives the range of all times, and refuses
/// only where the split gap was the only one as long as the largest.
#[test]
fn gap_stats_with_times_by_hand() {
    let stored = [0, 10, 30, 31, 60];
    let g = GapStats::from_times(&stored);
    assert_eq!((g.min_gap, g.max_gap), (Some(1), Some(29)));
    // 20 splits 10..30 (20 long, not the largest) into 10 and 10.
    let with = g.with_times(&[20], &neighbors_in(&stored, &[20])).unwrap();
    assert_eq!(with, GapStats::from_times(&[0, 10, 20, 30, 31, 60]));
    // 45 splits 31..60, the only gap that long: the next largest needs every time.
    assert_eq!(g.with_times(&[45], &neighbors_in(&stored, &[45])), None);
    // A regular schedule: every gap is the largest, and splitting one leaves the others.
    let regular = [0, 60, 120, 180];
    let r = GapStats::from_times(&regular);
    assert_eq!((r.max_gap, r.max_gaps), (Some(60), Some(3)));
    let with = r
        .with_times(&[90, 30], &neighbors_in(&regular, &[90, 30]))
        .unwrap();
    assert_eq!(with, GapStats::from_times(&[0, 30, 60, 90, 120, 180]));
    assert_eq!(with.max_gaps, Some(1));
    // Splitting the last of them too leaves the largest unknown.
    let three = [90, 30, 150];
    assert_eq!(r.with_times(&three, &neighbors_in(&regular, &three)), None);
    // Statistics stored before the count was kept: unknown, so every time is needed.
    let old = GapStats {
        max_gaps: None,
        ..r.clone()
    };
    assert_eq!(old.with_times(&[90], &neighbors_in(&regular, &[90])), None);
    // A time already stored changes nothing but the count; one before all adds a gap.
    let with = g
        .with_times(&[30, -5], &neighbors_in(&stored, &[30, -5]))
        .unwrap();
    assert_eq!(with, GapStats::from_times(&[-5, 0, 10, 30, 30, 31, 60]));
    // Newer times need no neighbours; a time inside the span without them is refused.
    let with = g.with_times(&[70, 65], &[]).unwrap();
    assert_eq!(with, GapStats::from_times(&[0, 10, 30, 31, 60, 65, 70]));
    assert_eq!(g.with_times(&[5], &[]), None);
    // Nothing stored yet.
    let empty = GapStats::default();
    let with = empty.with_times(&[7, 3, 3, 12], &[]).unwrap();
    assert_eq!(with, GapStats::from_times(&[7, 3, 3, 12]));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// For any stored times and any added times (repeats, ties, before, inside and after
    /// the span), `with_times` is `from_times` of both, or `None` only when some added time
    /// splits the only gap as long as the largest one then.
    #[test]
    fn gap_stats_with_times_equals_from_times(
        stored in proptest::collection::vec(-50i64..50, 0..30),
        added in proptest::collection::vec(-60i64..60, 0..8),
    ) {
        let g = GapStats::from_times(&stored);
        let neighbors = neighbors_in(&stored, &added);
        let mut all = stored.clone();
        all.extend(&added);
        match g.with_times(&added, &neighbors) {
            Some(with) => prop_assert_eq!(with, GapStats::from_times(&all)),
            None => {
                // Replay by hand: some added time must split a gap as long as the largest.
                let mut so_far = stored.clone();
                let mut split_largest = false;
                for &t in &added {
                    let before = so_far.iter().copied().filter(|&s| s <= t).max();
                    let after = so_far.iter().copied().filter(|&s| s > t).min();
                    if let (Some(p), Some(s)) = (before, after)
                        && t > p
                        && GapStats::from_times(&so_far).max_gap == Some(s - p)
                        && GapStats::from_times(&so_far).max_gaps == Some(1)
                    {
                        split_largest = true;
                    }
                    so_far.push(t);
                }
                prop_assert!(split_largest, "refused without a split of the largest gap");
            }
        }
    }
}
