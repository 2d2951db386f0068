//! `spat eval apartment|mobility` (thesis §7.4).
//!
//! # Apartment (§7.4.2, Table 7.2, Fig. 7.7)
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
//! **Protocol.** Training: the robot picks a surface uniformly, observes it, waits
//! U[1, 20] min, 5 hours a day, 6 days a week, for 2 weeks; each snapshot goes through
//! Alg. 5. Test: 2 further weeks on the same schedules and the same robot procedure (an
//! independent visit sequence). At each test visit, *before* its snapshot is applied,
//! every item is queried at that time with every strategy and the answer is compared with
//! the schedule's ground truth; then the snapshot is applied in track-only mode, i.e.
//! last-seen times (t_{i,s}, and the Last Seen baseline's location) are updated as test
//! observations are made, but μ and the observation counts are not (§7.4.1's note). TP
//! Random is the mean over 10 μ draws per seed (Table 7.2's footnote). Accuracy per
//! condition = correct / queries; mean ± std over seeds `seed, seed+1, …`. N is the number
//! of training observations of the item (the thesis's N).
//!
//! Learning curve (Fig. 7.7): the same test after only the first k training snapshots.
//!
//! # Mobility (§7.4.1, Table 7.1)
//! GeoLife cannot be downloaded here, so ten people are generated
//! ([`crate::sim::mobility_users`]): home, work, errand places, weekday/weekend
//! routines with jittered departure times, travel at 8 m/s, a GPS fix every 2–5 min with
//! 15 m noise, over 1–8 weeks. Each trajectory (fixed by `--seed`) is discretised on a
//! 10 × 10 grid over its bounding box; each visited cell is a surface (so Random picks
//! among the known locations, as in the thesis) and the person is the item.
//! Per trial (seeds `seed, seed+1, …`) 10 % of the fixes are drawn without replacement for
//! training and 10 % of the rest for testing. A fix is an observation of the whole grid:
//! the person is seen in its cell and not seen in the cell where it was marked present.
//! **Deviation**: the thesis trains on all training fixes and then queries the test fixes,
//! which interleave in time with them (the model would know the future); here training
//! and test fixes are merged in time order and each test fix is queried with the model of
//! the past only, then applied track-only.
use super::EvalOptions;
use crate::sim::{
    Apartment, Condition, SURFACES, discretise, mobility_users, robot_visits, trajectory,
};
use serde_json::json;
use spat_core::search::{Environment, Millis, Snapshot, Strategy, UpdateMode};

/// Runs one object-search experiment and returns the printed report.
pub fn run(name: &str, opts: &EvalOptions) -> anyhow::Result<String> {
    match name {
        "apartment" => Ok(apartment_report(opts)),
        "mobility" => Ok(mobility_report(opts)),
        other => anyhow::bail!("unknown search experiment `{other}` (apartment, mobility)"),
    }
}

/// Methods in Table 7.2's order, plus the context model.
pub const METHODS: [(Strategy, &str); 6] = [
    (Strategy::Tpm, "TPM"),
    (Strategy::TpRandom, "TP Random"),
    (Strategy::LastSeen, "Last Seen"),
    (Strategy::MostFrequent, "Most Frequent"),
    (Strategy::Random, "Random"),
    (Strategy::Context, "Context (ours, §8)"),
];

/// Thesis Table 7.2 (percent), rows as [`METHODS`] (no thesis row for the context model).
const THESIS_72: [[f64; 6]; 5] = [
    [96.360, 83.021, 57.362, 92.743, 100.0, 24.071],
    [93.187, 75.932, 52.861, 28.021, 17.970, 20.433],
    [96.044, 80.114, 50.460, 91.250, 100.0, 21.652],
    [96.097, 80.166, 49.539, 91.250, 100.0, 17.804],
    [18.4599, 19.678, 18.762, 20.895, 21.014, 19.445],
];
const THESIS_72_N: [u32; 6] = [89, 87, 79, 86, 78, 87];
const TP_RANDOM_DRAWS: u64 = 10;

/// One apartment run.
#[derive(Debug, Clone)]
pub struct ApartmentRun {
    /// `accuracy[method][condition]` in percent.
    pub accuracy: [[f64; 6]; 6],
    /// Training observations per condition's item.
    pub n: [u64; 6],
    pub train_snapshots: usize,
    pub test_queries: usize,
}

fn apartment_env(seed: u64) -> Environment {
    let items: Vec<&str> = Condition::ALL.iter().map(|c| c.item()).collect();
    Environment::new(seed, &SURFACES, Some(&items)).expect("static surfaces")
}

/// Accuracy (percent) per method × condition of a trained environment on a test visit
/// sequence; applies the test snapshots track-only to a copy.
fn apartment_test(
    env: &Environment,
    apt: &Apartment,
    test: &[(Millis, usize)],
    seed: u64,
    methods: &[Strategy],
) -> Vec<[f64; 6]> {
    let mut env = env.clone();
    let mut hits = vec![[0u64; 6]; methods.len()];
    let sampler = spat_core::search::FixedSampler(0.0); // unused in track-only mode
    for &(t, s) in test {
        for (ci, c) in Condition::ALL.iter().enumerate() {
            let truth = SURFACES[apt.location(*c, t)];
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
        env.ingest_with(&apt.observe(s, t), &sampler, UpdateMode::TrackOnly)
            .expect("valid snapshot");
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
            h.map(|x| 100.0 * x as f64 / (test.len() as u64 * draws).max(1) as f64)
        })
        .collect()
}

/// Simulates, trains and tests one seed.
pub fn apartment_run(seed: u64) -> ApartmentRun {
    let apt = Apartment::new(seed, 28);
    let train = robot_visits(seed, b"train", 0, 14);
    let test = robot_visits(seed, b"test", 14, 28);
    let mut env = apartment_env(seed);
    for &(t, s) in &train {
        env.ingest(&apt.observe(s, t)).expect("valid snapshot");
    }
    let methods: Vec<Strategy> = METHODS.iter().map(|m| m.0).collect();
    let acc = apartment_test(&env, &apt, &test, seed, &methods);
    let mut n = [0u64; 6];
    for (ci, c) in Condition::ALL.iter().enumerate() {
        n[ci] = env.item_pairs(c.item()).map(|p| p.observations).sum();
    }
    ApartmentRun {
        accuracy: acc.try_into().expect("six methods"),
        n,
        train_snapshots: train.len(),
        test_queries: test.len(),
    }
}

/// Fig. 7.7: TPM (and Last Seen) accuracy per condition after the first k training
/// snapshots, for each k in `ks`.
pub fn learning_curve(seed: u64, ks: &[usize]) -> Vec<(usize, [f64; 6], [f64; 6])> {
    let apt = Apartment::new(seed, 28);
    let train = robot_visits(seed, b"train", 0, 14);
    let test = robot_visits(seed, b"test", 14, 28);
    let mut env = apartment_env(seed);
    let mut done = 0;
    let mut out = Vec::new();
    for &k in ks {
        let k = k.min(train.len());
        for &(t, s) in &train[done..k] {
            env.ingest(&apt.observe(s, t)).expect("valid snapshot");
        }
        done = k;
        let acc = apartment_test(
            &env,
            &apt,
            &test,
            seed,
            &[Strategy::Tpm, Strategy::LastSeen],
        );
        out.push((k, acc[0], acc[1]));
    }
    out
}

fn mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len().max(1) as f64;
    let m = xs.iter().sum::<f64>() / n;
    let v = if xs.len() > 1 {
        xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (m, v.sqrt())
}

fn seeds(opts: &EvalOptions) -> Vec<u64> {
    (0..opts.seeds.max(1) as u64)
        .map(|k| opts.seed.wrapping_add(k))
        .collect()
}

fn curve_ks() -> Vec<usize> {
    let mut ks: Vec<usize> = (1..=10).collect();
    ks.extend((15..=100).step_by(5));
    ks.extend((120..=400).step_by(20));
    ks
}

fn apartment_report(opts: &EvalOptions) -> String {
    let seeds = seeds(opts);
    let runs: Vec<ApartmentRun> = seeds.iter().map(|&s| apartment_run(s)).collect();
    let ks = curve_ks();
    let curves: Vec<_> = seeds.iter().map(|&s| learning_curve(s, &ks)).collect();
    let stat = |mi: usize, ci: usize| {
        let xs: Vec<f64> = runs.iter().map(|r| r.accuracy[mi][ci]).collect();
        mean_std(&xs)
    };
    let n_mean = |ci: usize| runs.iter().map(|r| r.n[ci] as f64).sum::<f64>() / runs.len() as f64;
    let snaps = runs.iter().map(|r| r.train_snapshots).sum::<usize>() / runs.len();
    let queries = runs.iter().map(|r| r.test_queries).sum::<usize>() / runs.len();
    // Curve rows: k → (TPM mean per condition, LS mean per condition).
    let curve_rows: Vec<(usize, [f64; 6], [f64; 6])> = (0..ks.len())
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
        .collect::<Vec<_>>();
    let mut dedup = curve_rows;
    dedup.dedup_by_key(|r| r.0);

    if opts.json {
        let table: Vec<_> = METHODS
            .iter()
            .enumerate()
            .map(|(mi, (m, label))| {
                let conds: Vec<_> = Condition::ALL
                    .iter()
                    .enumerate()
                    .map(|(ci, c)| {
                        let (mean, std) = stat(mi, ci);
                        json!({"condition": c.label(), "item": c.item(), "mean": mean, "std": std,
                               "thesis": THESIS_72.get(mi).map(|r| r[ci])})
                    })
                    .collect();
                json!({"method": label, "strategy": m.as_str(), "conditions": conds})
            })
            .collect();
        let curve: Vec<_> = dedup
            .iter()
            .map(|(k, t, l)| json!({"snapshots": k, "tpm": t, "last_seen": l}))
            .collect();
        return serde_json::to_string_pretty(&json!({
            "experiment": "apartment",
            "seeds": seeds,
            "train_snapshots_mean": snaps,
            "test_queries_per_item_mean": queries,
            "n": (0..6).map(n_mean).collect::<Vec<_>>(),
            "conditions": Condition::ALL.iter().map(|c| c.label()).collect::<Vec<_>>(),
            "table_7_2": table,
            "learning_curve": curve,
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
        "Training: 2 weeks, ~{snaps} snapshots; test: 2 further weeks, {queries} queries per item \
         (every item queried at each test visit, before that snapshot is applied; last-seen times \
         updated track-only, μ frozen). Accuracy %: ours mean ± std [thesis].\n\n"
    );
    o += &format!("{:<20}", "");
    for (ci, c) in Condition::ALL.iter().enumerate() {
        o += &format!(
            "{:>24}",
            format!("{} (N={:.0}) [{}]", c.label(), n_mean(ci), THESIS_72_N[ci])
        );
    }
    o += "\n";
    for (mi, (_, label)) in METHODS.iter().enumerate() {
        o += &format!("{label:<20}");
        for ci in 0..6 {
            let (m, s) = stat(mi, ci);
            let th = THESIS_72
                .get(mi)
                .map_or("   —  ".to_string(), |r| format!("{:6.1}", r[ci]));
            o += &format!("{:>24}", format!("{m:5.1} ± {s:4.1} [{th}]"));
        }
        o += "\n";
    }
    o += "\nTP Random: mean of 10 μ draws per seed. Context: time of day + other surfaces \
          (beyond the thesis, SPEC §8).\n";
    o += "\nLearning curve (Fig. 7.7): TPM accuracy % after k training snapshots (Last Seen in ()).\n";
    o += &format!("{:>5}", "k");
    for c in Condition::ALL {
        o += &format!("{:>15}", c.label());
    }
    o += "\n";
    for (k, t, l) in &dedup {
        o += &format!("{k:>5}");
        for ci in 0..6 {
            o += &format!("{:>15}", format!("{:5.1} ({:5.1})", t[ci], l[ci]));
        }
        o += "\n";
    }
    o
}

// ---------------------------------------------------------------------------------------
// Mobility

/// Thesis Table 7.1 means (percent) per experiment 1..10: TPM, TP Random, LS, MF, Random.
const THESIS_71: [[f64; 10]; 5] = [
    [
        99.358, 89.192, 98.660, 82.944, 99.404, 93.210, 96.200, 80.955, 95.088, 97.124,
    ],
    [
        29.811, 5.698, 42.118, 46.235, 55.962, 11.841, 43.516, 58.763, 40.481, 62.014,
    ],
    [
        96.819, 64.600, 97.051, 78.922, 99.395, 89.050, 86.399, 70.243, 82.835, 88.574,
    ],
    [
        88.903, 39.465, 97.051, 50.477, 98.779, 70.208, 52.478, 42.457, 16.785, 59.367,
    ],
    [
        32.348, 3.784, 10.838, 2.940, 40.896, 5.263, 2.857, 8.558, 4.964, 40.133,
    ],
];
const THESIS_71_N: [u32; 10] = [17387, 8748, 29118, 2477, 883, 4556, 17570, 1551, 79, 958];

/// One trial for one generated user: accuracy per method (percent), training size.
pub fn mobility_trial(cells: &[(Millis, usize)], trial_seed: u64) -> ([f64; 6], usize) {
    let mut rng = spat_core::rng::SplitMix64::derive(trial_seed, b"mobility-sample");
    let mut idx: Vec<usize> = (0..cells.len()).collect();
    rng.shuffle(&mut idx);
    let n_train = cells.len() / 10;
    let n_test = (cells.len() - n_train) / 10;
    let mut events: Vec<(usize, bool)> = idx[..n_train]
        .iter()
        .map(|&i| (i, true))
        .chain(idx[n_train..n_train + n_test].iter().map(|&i| (i, false)))
        .collect();
    events.sort_unstable();
    // The environment's surfaces are the cells the person ever visits (the thesis's
    // Random picks "from among the known locations"); the others can never be the answer.
    let names: Vec<String> = (0..100).map(|c| format!("cell {c:02}")).collect();
    let mut visited: Vec<usize> = cells.iter().map(|c| c.1).collect();
    visited.sort_unstable();
    visited.dedup();
    let refs: Vec<&str> = visited.iter().map(|&c| names[c].as_str()).collect();
    let mut env = Environment::new(trial_seed, &refs, Some(&["person"])).expect("grid");
    let mut hits = [0u64; 6];
    let sampler = spat_core::search::SeededSampler { seed: trial_seed };
    let user = vec!["person".to_string()];
    for (i, is_train) in events {
        let (t, cell) = cells[i];
        let mode = if is_train {
            UpdateMode::Learn
        } else {
            for (mi, (m, _)) in METHODS.iter().enumerate() {
                if env.best("person", t, *m, trial_seed).as_deref() == Some(&names[cell]) {
                    hits[mi] += 1;
                }
            }
            UpdateMode::TrackOnly
        };
        // The whole grid is observed: seen in `cell`, absent where it was marked present.
        let gone: Vec<String> = env
            .item_pairs("person")
            .filter(|p| p.present && p.surface != names[cell])
            .map(|p| p.surface.clone())
            .collect();
        let seen = Snapshot {
            surface: names[cell].clone(),
            time: t,
            items: user.clone(),
        };
        env.ingest_with(&seen, &sampler, mode).expect("valid");
        for g in gone {
            let empty = Snapshot {
                surface: g,
                time: t,
                items: vec![],
            };
            env.ingest_with(&empty, &sampler, mode).expect("valid");
        }
    }
    (
        hits.map(|h| 100.0 * h as f64 / n_test.max(1) as f64),
        n_train,
    )
}

fn mobility_report(opts: &EvalOptions) -> String {
    let seeds = seeds(opts);
    let users = mobility_users();
    let mut rows = Vec::new(); // (user, n_train, per method (mean, std))
    for p in &users {
        let cells = discretise(&trajectory(p, opts.seed), 10);
        let trials: Vec<([f64; 6], usize)> =
            seeds.iter().map(|&s| mobility_trial(&cells, s)).collect();
        let n = trials[0].1;
        let stats: Vec<(f64, f64)> = (0..6)
            .map(|mi| mean_std(&trials.iter().map(|t| t.0[mi]).collect::<Vec<_>>()))
            .collect();
        rows.push((p.name.clone(), n, cells.len(), stats));
    }
    if opts.json {
        let users: Vec<_> = rows
            .iter()
            .enumerate()
            .map(|(ui, (name, n, total, stats))| {
                let methods: Vec<_> = METHODS
                    .iter()
                    .enumerate()
                    .map(|(mi, (m, label))| {
                        json!({"method": label, "strategy": m.as_str(), "mean": stats[mi].0,
                               "std": stats[mi].1,
                               "thesis_experiment": THESIS_71.get(mi).map(|r| r[ui])})
                    })
                    .collect();
                json!({"user": name, "n_train": n, "fixes": total, "thesis_n": THESIS_71_N[ui],
                       "methods": methods})
            })
            .collect();
        return serde_json::to_string_pretty(&json!({
            "experiment": "mobility", "trajectory_seed": opts.seed, "trial_seeds": seeds,
            "grid": "10x10", "table_7_1": users
        }))
        .expect("json");
    }
    let mut o = String::new();
    o += &format!(
        "Mobility (thesis §7.4.1, Table 7.1 layout) — 10 generated users (trajectory seed {}), \
         {} trial(s) per user (sampling seeds {}..={}).\n\
         10×10 grid; 10 % training fixes, 10 % of the rest for testing, merged in time order \
         (each test fix is queried with the past only). Accuracy %: ours μ ± σ over trials \
         [thesis, GeoLife experiment with the same index — a different person].\n\n",
        opts.seed,
        seeds.len(),
        seeds[0],
        seeds[seeds.len() - 1]
    );
    for (ui, (name, n, total, stats)) in rows.iter().enumerate() {
        o += &format!(
            "Experiment {} — {name} (N = {n} of {total} fixes) [thesis N = {}]\n",
            ui + 1,
            THESIS_71_N[ui]
        );
        for (mi, (_, label)) in METHODS.iter().enumerate() {
            let th = THESIS_71
                .get(mi)
                .map_or("   —  ".to_string(), |r| format!("{:6.2}", r[ui]));
            let d = stats[mi].0 - stats[0].0;
            o += &format!(
                "  {label:<20} {:7.2} ± {:5.2}   [{th}]   Δ vs TPM {d:+6.2}\n",
                stats[mi].0, stats[mi].1
            );
        }
    }
    let avg = |mi: usize| rows.iter().map(|r| r.3[mi].0).sum::<f64>() / rows.len() as f64;
    o += "\nMean over users:";
    for (mi, (_, label)) in METHODS.iter().enumerate() {
        let th = THESIS_71.get(mi).map_or(String::new(), |r| {
            format!(" [{:.1}]", r.iter().sum::<f64>() / 10.0)
        });
        o += &format!("  {label} {:.1}{th};", avg(mi));
    }
    o += "\n";
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed apartment seed: the thesis's findings (issue 4's required experiment tests).
    #[test]
    fn apartment_search_findings_on_a_fixed_seed() {
        let r = apartment_run(7);
        let (tpm, ls, rnd) = (0, 2, 4);
        let acc = |m: usize, c: Condition| r.accuracy[m][c as usize];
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
        assert!(r.train_snapshots > 250 && r.test_queries > 250);
    }

    /// SPEC §8: the context model beats TPM on RA3 and matches it elsewhere (mean over
    /// three seeds that were not used to choose its kernel: 101..=103).
    #[test]
    fn context_beats_tpm_on_ra3_and_matches_elsewhere() {
        let runs: Vec<ApartmentRun> = (101..=103).map(apartment_run).collect();
        let mean = |m: usize, c: usize| runs.iter().map(|r| r.accuracy[m][c]).sum::<f64>() / 3.0;
        let (tpm, ctx) = (0, 5);
        assert!(
            mean(ctx, Condition::Ra3 as usize) > mean(tpm, Condition::Ra3 as usize) + 5.0,
            "RA3: context {} vs TPM {}",
            mean(ctx, 2),
            mean(tpm, 2)
        );
        for c in Condition::ALL {
            let c = c as usize;
            assert!(
                mean(ctx, c) >= mean(tpm, c) - 4.0,
                "{}: context {} vs TPM {}",
                Condition::ALL[c].label(),
                mean(ctx, c),
                mean(tpm, c)
            );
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

    #[test]
    fn mobility_trial_smoke() {
        let users = mobility_users();
        let cells = discretise(&trajectory(&users[4], 1), 10);
        let (acc, n) = mobility_trial(&cells, 3);
        assert!(n > 100);
        assert!(
            acc[0] > acc[4] + 20.0,
            "TPM {} vs Random {}",
            acc[0],
            acc[4]
        );
    }

    /// `cargo test --lib print_search_reports -- --ignored --nocapture` prints both reports
    /// (seeds from `SPAT_SEEDS`, default 3) while the CLI is not wired.
    #[test]
    #[ignore]
    fn print_search_reports() {
        let seeds = std::env::var("SPAT_SEEDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(3);
        let which = std::env::var("SPAT_EVAL").unwrap_or_else(|_| "apartment,mobility".into());
        for name in which.split(',') {
            let seed = std::env::var("SPAT_SEED")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(1);
            let o = EvalOptions {
                seed,
                seeds,
                json: std::env::var("SPAT_JSON").is_ok(),
            };
            println!("{}", run(name, &o).unwrap());
        }
    }

    #[test]
    fn unknown_experiment_is_an_error() {
        let o = EvalOptions {
            seed: 1,
            seeds: 1,
            json: false,
        };
        assert!(run("tower", &o).is_err());
    }
}
