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

use super::{EvalOptions, METHODS, mean_std, seeds};
use crate::sim::{Apartment, Condition, SURFACES, robot_visits};
use serde_json::json;
use spat_core::search::{Environment, Millis, Strategy, UpdateMode};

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

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed apartment seed: the thesis's findings of §7.4.2 hold.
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

    /// The context model (beyond the thesis) beats TPM on RA3 and matches it elsewhere (mean over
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
}
