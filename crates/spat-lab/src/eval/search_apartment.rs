//! Apartment (§7.4.2, Table 7.2, Fig. 7.7)
//! Simulated, since the thesis's robot log is not available: 7 surfaces, 6 items on the
//! RA1/RA2/RA3/PC/S/R schedules of §7.4.2 (see [`crate::sim::Apartment`]). The
//! schedules run over a 16-hour household day from 07:00 ("for the remainder of the day");
//! at night items stay put. PC's pattern alternates by week: weeks 1 and 3 "kitchen table
//! 1 h then shelf", weeks 2 and 4 "TV stand 3 h then shelf". The cup moves to a uniform
//! surface after U[1, 20] min, all day. The robot's 5-hour window starts at a uniform time
//! between 07:00 and 18:00 each day. (This reading — schedules over the whole day, the
//! robot's window somewhere in it — is the one under which Table 7.2's own Most Frequent
//! numbers are consistent: with a 5-hour day the plate would be on the counter only 80 %
//! of the time and PC's shelf 60 %, not the 96 % and 91 % the thesis reports.)
//!
//! **Training**: the robot picks a surface uniformly, observes it, waits U[1, 20] min,
//! 5 hours a day, 6 days a week, for 2 weeks; each snapshot goes through Alg. 5. N is the
//! number of training observations of the item (the thesis's N).
//!
//! **Test**: 2 further weeks on the same schedules, N queries per item (at least one),
//! answered with every strategy and compared with the schedule's ground truth, under two
//! protocols reported side by side (`docs/thesis-map.md`):
//! * **A** — query times uniform over the whole 2 test weeks (day and night), no further
//!   observations;
//! * **C** — query times uniform within the test robot's operating windows, while that
//!   robot's snapshots (the same procedure, an independent visit sequence) are ingested
//!   track-only as they happen: last-seen times and presence move, μ and the counts do not
//!   (the thesis's test phase). A query at t is answered before a snapshot at t.
//!
//! TP Random is the mean over 10 μ draws per seed (Table 7.2's footnote). Accuracy per
//! condition = correct / queries; mean ± std over seeds `seed, seed+1, …`.
//!
//! Learning curve (Fig. 7.7): protocol C after only the first k training snapshots.

use super::{EvalOptions, METHODS, mean_std, seeds};
use crate::sim::{Apartment, Condition, DAY, SURFACES, robot_schedule, robot_visits};
use serde_json::json;
use spat_core::rng::SplitMix64;
use spat_core::search::{Environment, Millis, Snapshot, Strategy, UpdateMode};

/// Thesis Table 7.2 (percent), rows as [`METHODS`] (no thesis row beyond Random).
const THESIS_72: [[f64; 6]; 5] = [
    [96.360, 83.021, 57.362, 92.743, 100.0, 24.071],
    [93.187, 75.932, 52.861, 28.021, 17.970, 20.433],
    [96.044, 80.114, 50.460, 91.250, 100.0, 21.652],
    [96.097, 80.166, 49.539, 91.250, 100.0, 17.804],
    [18.4599, 19.678, 18.762, 20.895, 21.014, 19.445],
];
const THESIS_72_N: [u32; 6] = [89, 87, 79, 86, 78, 87];
const TP_RANDOM_DRAWS: u64 = 10;
const TRAIN_DAYS: i64 = 14;
const TEST_DAYS: i64 = 28;

/// The two test protocols.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Protocol {
    /// Uniform over the test weeks, no test observations.
    A,
    /// Within operating hours, test snapshots ingested track-only.
    C,
}

/// One apartment run.
#[derive(Debug, Clone)]
pub struct ApartmentRun {
    /// `a[method][condition]`: protocol A accuracy in percent, methods as [`METHODS`].
    pub a: Vec<[f64; 6]>,
    /// Protocol C, same layout.
    pub c: Vec<[f64; 6]>,
    /// Training observations per condition's item (= queries per item and protocol).
    pub n: [u64; 6],
    pub train_snapshots: usize,
    pub test_snapshots: usize,
}

fn apartment_env(seed: u64) -> Environment {
    let items: Vec<&str> = Condition::ALL.iter().map(|c| c.item()).collect();
    Environment::new(seed, &SURFACES, Some(&items)).expect("static surfaces")
}

/// Query times (time, condition index), sorted, `n[ci]` per condition.
fn query_times(
    seed: u64,
    protocol: Protocol,
    n: &[u64; 6],
    windows: &[(Millis, Millis)],
) -> Vec<(Millis, usize)> {
    let tag: &[u8] = match protocol {
        Protocol::A => b"queries-a",
        Protocol::C => b"queries-c",
    };
    let mut rng = SplitMix64::derive(seed, tag);
    let (t0, t1) = (
        crate::sim::APARTMENT_START + TRAIN_DAYS * DAY,
        crate::sim::APARTMENT_START + TEST_DAYS * DAY,
    );
    let mut out = Vec::new();
    for (ci, &k) in n.iter().enumerate() {
        for _ in 0..k.max(1) {
            let t = match protocol {
                Protocol::A => t0 + rng.below((t1 - t0) as u64) as Millis,
                Protocol::C => {
                    let (w0, w1) = windows[rng.below(windows.len() as u64) as usize];
                    w0 + rng.below((w1 - w0) as u64) as Millis
                }
            };
            out.push((t, ci));
        }
    }
    out.sort_unstable();
    out
}

/// Accuracy (percent) per method × condition: `queries` answered in time order, each
/// after every snapshot of `test` older than it has been applied track-only (to a copy).
fn score(
    env: &Environment,
    apt: &Apartment,
    queries: &[(Millis, usize)],
    test: &[Snapshot],
    seed: u64,
    methods: &[Strategy],
) -> Vec<[f64; 6]> {
    let mut env = env.clone();
    let mut hits = vec![[0u64; 6]; methods.len()];
    let mut asked = [0u64; 6];
    let sampler = spat_core::search::FixedSampler(0.0); // unused in track-only mode
    let mut next = 0;
    for &(t, ci) in queries {
        while next < test.len() && test[next].time < t {
            env.ingest_with(&test[next], &sampler, UpdateMode::TrackOnly)
                .expect("valid snapshot");
            next += 1;
        }
        let c = Condition::ALL[ci];
        let truth = SURFACES[apt.location(c, t)];
        asked[ci] += 1;
        for (mi, &m) in methods.iter().enumerate() {
            let draws = if m == Strategy::TpRandom {
                TP_RANDOM_DRAWS
            } else {
                1
            };
            for d in 0..draws {
                let qseed = seed.wrapping_mul(1000).wrapping_add(d);
                if env.best(c.item(), t, m, qseed).as_deref() == Some(truth) {
                    hits[mi][ci] += 1;
                }
            }
        }
    }
    methods
        .iter()
        .zip(hits)
        .map(|(&m, h)| {
            let draws = if m == Strategy::TpRandom {
                TP_RANDOM_DRAWS
            } else {
                1
            };
            let mut out = [0.0; 6];
            for ci in 0..6 {
                out[ci] = 100.0 * h[ci] as f64 / (asked[ci] * draws).max(1) as f64;
            }
            out
        })
        .collect()
}

struct Setup {
    apt: Apartment,
    train: Vec<Snapshot>,
    test: Vec<Snapshot>,
    windows: Vec<(Millis, Millis)>,
}

fn setup(seed: u64) -> Setup {
    let apt = Apartment::new(seed, TEST_DAYS);
    let train = robot_visits(seed, b"train", 0, TRAIN_DAYS)
        .into_iter()
        .map(|(t, s)| apt.observe(s, t))
        .collect();
    let (visits, windows) = robot_schedule(seed, b"test", TRAIN_DAYS, TEST_DAYS);
    let test = visits.into_iter().map(|(t, s)| apt.observe(s, t)).collect();
    Setup {
        apt,
        train,
        test,
        windows,
    }
}

fn observations(env: &Environment) -> [u64; 6] {
    let mut n = [0u64; 6];
    for (ci, c) in Condition::ALL.iter().enumerate() {
        n[ci] = env.item_pairs(c.item()).map(|p| p.observations).sum();
    }
    n
}

/// Simulates, trains and tests one seed under both protocols.
pub fn apartment_run(seed: u64) -> ApartmentRun {
    let su = setup(seed);
    let mut env = apartment_env(seed);
    for s in &su.train {
        env.ingest(s).expect("valid snapshot");
    }
    let n = observations(&env);
    let methods: Vec<Strategy> = METHODS.iter().map(|m| m.0).collect();
    let qa = query_times(seed, Protocol::A, &n, &su.windows);
    let qc = query_times(seed, Protocol::C, &n, &su.windows);
    ApartmentRun {
        a: score(&env, &su.apt, &qa, &[], seed, &methods),
        c: score(&env, &su.apt, &qc, &su.test, seed, &methods),
        n,
        train_snapshots: su.train.len(),
        test_snapshots: su.test.len(),
    }
}

/// Fig. 7.7: TPM (and Last Seen) protocol-C accuracy per condition after the first k
/// training snapshots, for each k in `ks` (queries: N of the full training per item).
pub fn learning_curve(seed: u64, ks: &[usize]) -> Vec<(usize, [f64; 6], [f64; 6])> {
    let su = setup(seed);
    let mut full = apartment_env(seed);
    for s in &su.train {
        full.ingest(s).expect("valid snapshot");
    }
    let qc = query_times(seed, Protocol::C, &observations(&full), &su.windows);
    let mut env = apartment_env(seed);
    let mut done = 0;
    let mut out = Vec::new();
    for &k in ks {
        let k = k.min(su.train.len());
        for s in &su.train[done..k] {
            env.ingest(s).expect("valid snapshot");
        }
        done = k;
        let acc = score(
            &env,
            &su.apt,
            &qc,
            &su.test,
            seed,
            &[Strategy::Tpm, Strategy::LastSeen],
        );
        out.push((k, acc[0], acc[1]));
    }
    out
}

fn curve_ks() -> Vec<usize> {
    let mut ks: Vec<usize> = (1..=10).collect();
    ks.extend((15..=100).step_by(5));
    ks.extend((120..=400).step_by(20));
    ks
}

/// The printed (or JSON) apartment report.
pub fn report(opts: &EvalOptions) -> String {
    let seeds = seeds(opts);
    let runs: Vec<ApartmentRun> = seeds.iter().map(|&s| apartment_run(s)).collect();
    let ks = curve_ks();
    let curves: Vec<_> = seeds.iter().map(|&s| learning_curve(s, &ks)).collect();
    let stat = |p: Protocol, mi: usize, ci: usize| {
        let xs: Vec<f64> = runs
            .iter()
            .map(|r| match p {
                Protocol::A => r.a[mi][ci],
                Protocol::C => r.c[mi][ci],
            })
            .collect();
        mean_std(&xs)
    };
    let n_mean = |ci: usize| runs.iter().map(|r| r.n[ci] as f64).sum::<f64>() / runs.len() as f64;
    let snaps = runs.iter().map(|r| r.train_snapshots).sum::<usize>() / runs.len();
    let test_snaps = runs.iter().map(|r| r.test_snapshots).sum::<usize>() / runs.len();
    let mut curve_rows: Vec<(usize, [f64; 6], [f64; 6])> = (0..ks.len())
        .filter(|&i| curves[0].get(i).is_some())
        .map(|i| {
            let mut t = [0.0; 6];
            let mut l = [0.0; 6];
            for c in &curves {
                for ci in 0..6 {
                    t[ci] += c[i].1[ci] / curves.len() as f64;
                    l[ci] += c[i].2[ci] / curves.len() as f64;
                }
            }
            (curves[0][i].0, t, l)
        })
        .collect();
    curve_rows.dedup_by_key(|r| r.0);

    if opts.json {
        let table: Vec<_> = METHODS
            .iter()
            .enumerate()
            .map(|(mi, (m, label))| {
                let conds: Vec<_> = Condition::ALL
                    .iter()
                    .enumerate()
                    .map(|(ci, c)| {
                        let (a, sa) = stat(Protocol::A, mi, ci);
                        let (cm, sc) = stat(Protocol::C, mi, ci);
                        json!({"condition": c.label(), "item": c.item(),
                               "a": {"mean": a, "std": sa}, "c": {"mean": cm, "std": sc},
                               "thesis": THESIS_72.get(mi).map(|r| r[ci])})
                    })
                    .collect();
                json!({"method": label, "strategy": m.as_str(), "conditions": conds})
            })
            .collect();
        let curve: Vec<_> = curve_rows
            .iter()
            .map(|(k, t, l)| json!({"snapshots": k, "tpm": t, "last_seen": l}))
            .collect();
        return serde_json::to_string_pretty(&json!({
            "experiment": "apartment",
            "seeds": seeds,
            "train_snapshots_mean": snaps,
            "test_snapshots_mean": test_snaps,
            "n": (0..6).map(n_mean).collect::<Vec<_>>(),
            "conditions": Condition::ALL.iter().map(|c| c.label()).collect::<Vec<_>>(),
            "table_7_2": table,
            "learning_curve_protocol_c": curve,
        }))
        .expect("json");
    }

    let mut o = String::new();
    o += &format!(
        "Apartment (thesis §7.4.2, Table 7.2) — seeds {}..={} ({} runs)\n",
        seeds[0],
        seeds[seeds.len() - 1],
        seeds.len()
    );
    o += &format!(
        "Training: 2 weeks, ~{snaps} snapshots. Test: 2 further weeks, N queries per item \
         (N = its training observations). Protocol A: query times uniform over the test \
         weeks, no test observations. Protocol C: query times within the test robot's \
         operating hours, its ~{test_snaps} snapshots ingested track-only (μ frozen) as they \
         happen. Accuracy %: A ± std | C ± std [thesis].\n\n"
    );
    o += &format!("{:<16}", "");
    for (ci, c) in Condition::ALL.iter().enumerate() {
        o += &format!(
            "{:>31}",
            format!("{} (N={:.0}) [{}]", c.label(), n_mean(ci), THESIS_72_N[ci])
        );
    }
    o += "\n";
    for (mi, (_, label)) in METHODS.iter().enumerate() {
        o += &format!("{label:<16}");
        for ci in 0..6 {
            let (a, sa) = stat(Protocol::A, mi, ci);
            let (c, sc) = stat(Protocol::C, mi, ci);
            let th = THESIS_72
                .get(mi)
                .map_or("  —  ".to_string(), |r| format!("{:5.1}", r[ci]));
            o += &format!(
                "{:>31}",
                format!("{a:5.1}±{sa:4.1} | {c:5.1}±{sc:4.1} [{th}]")
            );
        }
        o += "\n";
    }
    o += "\nTP Random: mean of 10 μ draws per seed. Context and Routine are beyond the thesis \
          (time of day, other surfaces, negative evidence; Routine in \
          spat_core::search::routine).\n";
    o += "\nLearning curve (Fig. 7.7), protocol C: TPM accuracy % after k training snapshots \
          (Last Seen in ()).\n";
    o += &format!("{:>5}", "k");
    for c in Condition::ALL {
        o += &format!("{:>15}", c.label());
    }
    o += "\n";
    for (k, t, l) in &curve_rows {
        o += &format!("{k:>5}");
        for ci in 0..6 {
            o += &format!("{:>15}", format!("{:5.1} ({:5.1})", t[ci], l[ci]));
        }
        o += "\n";
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed apartment seed: the thesis's findings of §7.4.2 hold.
    #[test]
    fn apartment_search_findings_on_a_fixed_seed() {
        let r = apartment_run(7);
        let (tpm, ls, rnd) = (0, 2, 4);
        let acc = |m: usize, c: Condition| r.c[m][c as usize];
        assert_eq!(
            acc(tpm, Condition::S),
            100.0,
            "stationary plant always found"
        );
        for c in Condition::ALL {
            if c != Condition::R {
                assert!(
                    acc(tpm, c) > acc(rnd, c) + 25.0,
                    "{}: TPM {} vs Random {}",
                    c.label(),
                    acc(tpm, c),
                    acc(rnd, c)
                );
            }
        }
        for c in [Condition::Ra1, Condition::Ra2, Condition::Pc, Condition::S] {
            assert!(
                acc(tpm, c) >= acc(ls, c) - 5.0,
                "{}: TPM {} vs Last Seen {}",
                c.label(),
                acc(tpm, c),
                acc(ls, c)
            );
        }
        assert!(r.train_snapshots > 250 && r.test_snapshots > 250);
    }

    /// The routine model (beyond the thesis) beats TPM on RA3 by more than 10 points and
    /// is not worse elsewhere, under both protocols (mean over held-out seeds 101..=103;
    /// its constants were chosen on seeds 1..=20 and checked on 101..=120).
    #[test]
    fn routine_beats_tpm_on_ra3_and_matches_elsewhere() {
        let runs: Vec<ApartmentRun> = (101..=103).map(apartment_run).collect();
        let (tpm, routine) = (0, 6);
        assert_eq!(METHODS[routine].0, Strategy::Routine);
        for (name, pick) in [("A", 0), ("C", 1)] {
            let mean = |m: usize, c: usize| {
                runs.iter()
                    .map(|r| if pick == 0 { r.a[m][c] } else { r.c[m][c] })
                    .sum::<f64>()
                    / 3.0
            };
            let ra3 = Condition::Ra3 as usize;
            assert!(
                mean(routine, ra3) > mean(tpm, ra3) + 10.0,
                "{name} RA3: routine {} vs TPM {}",
                mean(routine, ra3),
                mean(tpm, ra3)
            );
            for c in 0..6 {
                // The cup moves uniformly at random: without test observations every method
                // is at chance (1/7), and with them the standard error of 150 queries is
                // ~3 points, so only a gross loss on R is a failure here (the 20-seed
                // tables in bench/RESULTS-search.md compare them).
                let slack = if c == Condition::R as usize { 6.0 } else { 2.0 };
                if pick == 0 && c == Condition::R as usize {
                    // At chance every method answers with one fixed-looking guess, so 3
                    // seeds give a spread of ±8 points: only check it is not far below 1/7.
                    assert!(
                        mean(routine, c) > 100.0 / 7.0 - 7.0,
                        "A R: {}",
                        mean(routine, c)
                    );
                    continue;
                }
                assert!(
                    mean(routine, c) >= mean(tpm, c) - slack,
                    "{name} {}: routine {} vs TPM {}",
                    Condition::ALL[c].label(),
                    mean(routine, c),
                    mean(tpm, c)
                );
            }
        }
    }

    #[test]
    fn apartment_schedules_match_the_thesis() {
        use crate::sim::{APARTMENT_START as S0, HOUR, MINUTE};
        let apt = Apartment::new(1, 28);
        let at = |c, h: f64| SURFACES[apt.location(c, S0 + (h * HOUR as f64) as i64)];
        assert_eq!(at(Condition::Ra1, 0.5), "kitchen counter");
        assert_eq!(at(Condition::Ra1, 3.5), "kitchen table");
        assert_eq!(at(Condition::Ra1, 4.5), "kitchen counter");
        assert_eq!(at(Condition::Ra2, 2.25), "coffee table");
        assert_eq!(at(Condition::Ra2, 3.0), "kitchen counter");
        assert_eq!(at(Condition::Ra3, 1.5), "kitchen table");
        assert_eq!(at(Condition::Ra3, 2.5), "coffee table");
        assert_eq!(at(Condition::Pc, 0.5), "kitchen table");
        assert_eq!(at(Condition::Pc, 7.0 * 24.0 + 2.0), "TV stand");
        assert_eq!(at(Condition::Pc, 7.0 * 24.0 + 3.5), "shelf");
        assert_eq!(at(Condition::S, 100.0), "shelf");
        let _ = MINUTE;
    }
}

/// Model exploration: apartment accuracy of `routine` variants (protocols A and C) beside
/// TPM. Not part of the report.
#[cfg(test)]
mod explore {
    use super::*;
    use crate::eval::search_eval::mobility::explore::{argmax, variants};

    fn score_v(
        env: &Environment,
        apt: &Apartment,
        queries: &[(Millis, usize)],
        test: &[Snapshot],
        prms: &[spat_core::search::routine::RoutineParams],
    ) -> Vec<[f64; 6]> {
        let mut env = env.clone();
        let mut hits = vec![[0u64; 6]; prms.len() + 1];
        let mut asked = [0u64; 6];
        let sampler = spat_core::search::FixedSampler(0.0);
        let mut next = 0;
        for &(t, ci) in queries {
            while next < test.len() && test[next].time < t {
                env.ingest_with(&test[next], &sampler, UpdateMode::TrackOnly)
                    .expect("valid snapshot");
                next += 1;
            }
            let c = Condition::ALL[ci];
            let truth = SURFACES[apt.location(c, t)];
            asked[ci] += 1;
            if env.best(c.item(), t, Strategy::Tpm, 0).as_deref() == Some(truth) {
                hits[0][ci] += 1;
            }
            for (vi, v) in prms.iter().enumerate() {
                if argmax(&env, c.item(), t, v).as_deref() == Some(truth) {
                    hits[vi + 1][ci] += 1;
                }
            }
        }
        hits.iter()
            .map(|h| {
                let mut o = [0.0; 6];
                for ci in 0..6 {
                    o[ci] = 100.0 * h[ci] as f64 / asked[ci].max(1) as f64;
                }
                o
            })
            .collect()
    }

    #[test]
    #[ignore]
    fn explore_routine_apartment() {
        let n: u64 = std::env::var("SPAT_SEEDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(5);
        let first: u64 = std::env::var("SPAT_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1);
        let vs = variants();
        let prms: Vec<_> = vs.iter().map(|v| v.1).collect();
        let mut sum_a = vec![[0.0; 6]; prms.len() + 1];
        let mut sum_c = vec![[0.0; 6]; prms.len() + 1];
        for seed in first..first + n {
            let su = setup(seed);
            let mut env = apartment_env(seed);
            for s in &su.train {
                env.ingest(s).expect("valid snapshot");
            }
            let nobs = observations(&env);
            let qa = query_times(seed, Protocol::A, &nobs, &su.windows);
            let qc = query_times(seed, Protocol::C, &nobs, &su.windows);
            let a = score_v(&env, &su.apt, &qa, &[], &prms);
            let c = score_v(&env, &su.apt, &qc, &su.test, &prms);
            for k in 0..a.len() {
                for ci in 0..6 {
                    sum_a[k][ci] += a[k][ci] / n as f64;
                    sum_c[k][ci] += c[k][ci] / n as f64;
                }
            }
        }
        let mut labels = vec!["TPM".to_string()];
        labels.extend(vs.iter().map(|v| v.0.clone()));
        for (k, l) in labels.iter().enumerate() {
            let worst = |s: &Vec<[f64; 6]>| {
                (0..6)
                    .map(|ci| s[k][ci] - s[0][ci])
                    .fold(f64::INFINITY, f64::min)
            };
            println!(
                "{l:<28} A {:?} | C {:?}  RA3 A{:+.1} C{:+.1} worst A{:+.1} C{:+.1}",
                sum_a[k].map(|x| (x * 10.0).round() / 10.0),
                sum_c[k].map(|x| (x * 10.0).round() / 10.0),
                sum_a[k][2] - sum_a[0][2],
                sum_c[k][2] - sum_c[0][2],
                worst(&sum_a),
                worst(&sum_c)
            );
        }
    }
}
