//! Mobility (§7.4.1, Table 7.1)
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

use super::{EvalOptions, METHODS, mean_std, seeds};
use crate::sim::{discretise, mobility_users, trajectory};
use serde_json::json;
use spat_core::search::{Environment, Millis, Snapshot, UpdateMode};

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

/// One trial's sampling for one generated user: 10 % of the fixes for training, 10 % of
/// the rest for testing, merged in time order. Every fix is one observation of the whole
/// grid (seen in its cell, absent where it was marked present); a test fix is first
/// answered by `on_test(env, t, truth)` with the past only, then applied track-only.
/// Returns (training fixes, test fixes).
pub(crate) fn replay(
    cells: &[(Millis, usize)],
    trial_seed: u64,
    mut on_test: impl FnMut(&Environment, Millis, &str),
) -> (usize, usize) {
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
    let sampler = spat_core::search::SeededSampler { seed: trial_seed };
    let user = vec!["person".to_string()];
    for (i, is_train) in events {
        let (t, cell) = cells[i];
        let mode = if is_train {
            UpdateMode::Learn
        } else {
            on_test(&env, t, &names[cell]);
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
    (n_train, n_test)
}

/// One trial for one generated user: accuracy per method (percent), training size.
pub fn mobility_trial(cells: &[(Millis, usize)], trial_seed: u64) -> ([f64; METHODS.len()], usize) {
    let mut hits = [0u64; METHODS.len()];
    let (n_train, n_test) = replay(cells, trial_seed, |env, t, truth| {
        for (mi, (m, _)) in METHODS.iter().enumerate() {
            if env.best("person", t, *m, trial_seed).as_deref() == Some(truth) {
                hits[mi] += 1;
            }
        }
    });
    (
        hits.map(|h| 100.0 * h as f64 / n_test.max(1) as f64),
        n_train,
    )
}

/// The printed (or JSON) mobility report.
pub fn report(opts: &EvalOptions) -> String {
    let seeds = seeds(opts);
    let users = mobility_users();
    let mut rows = Vec::new(); // (user, n_train, per method (mean, std))
    for p in &users {
        let cells = discretise(&trajectory(p, opts.seed), 10);
        let trials: Vec<([f64; METHODS.len()], usize)> =
            seeds.iter().map(|&s| mobility_trial(&cells, s)).collect();
        let n = trials[0].1;
        let stats: Vec<(f64, f64)> = (0..METHODS.len())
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
}

/// Model exploration: mobility accuracy of `routine` variants beside Last Seen and TPM
/// (`SPAT_SEEDS` trials per user). Not part of the report.
#[cfg(test)]
pub(crate) mod explore {
    use super::*;
    use spat_core::search::routine::{RoutineParams, scores_with};
    use spat_core::search::{PairState, Strategy};

    pub(crate) fn argmax(
        env: &Environment,
        item: &str,
        at: Millis,
        prm: &RoutineParams,
    ) -> Option<String> {
        let pairs: Vec<&PairState> = env.item_pairs(item).collect();
        let slots: Vec<Option<&PairState>> = env
            .surfaces
            .iter()
            .map(|s| pairs.iter().find(|p| &p.surface == s).copied())
            .collect();
        let sc = scores_with(prm, at, &env.surfaces, &slots, &env.clocks);
        (0..sc.len())
            .max_by(|&a, &b| {
                sc[a]
                    .total_cmp(&sc[b])
                    .then_with(|| {
                        slots[a]
                            .map(|p| p.last_seen)
                            .cmp(&slots[b].map(|p| p.last_seen))
                    })
                    .then_with(|| env.surfaces[b].cmp(&env.surfaces[a]))
            })
            .map(|k| env.surfaces[k].clone())
    }

    fn trial(cells: &[(Millis, usize)], trial_seed: u64, variants: &[RoutineParams]) -> Vec<f64> {
        let mut hits = vec![0u64; 2 + variants.len()];
        let (_, n_test) = replay(cells, trial_seed, |env, t, truth| {
            for (mi, m) in [Strategy::LastSeen, Strategy::Tpm].iter().enumerate() {
                if env.best("person", t, *m, trial_seed).as_deref() == Some(truth) {
                    hits[mi] += 1;
                }
            }
            for (vi, v) in variants.iter().enumerate() {
                if argmax(env, "person", t, v).as_deref() == Some(truth) {
                    hits[2 + vi] += 1;
                }
            }
        });
        hits.iter()
            .map(|&h| 100.0 * h as f64 / n_test.max(1) as f64)
            .collect()
    }

    /// The served constants, then one change at a time (the ablation of
    /// `bench/RESULTS-search.md`; `SPAT_VARIANTS=1,3` keeps only those extra rows).
    pub(crate) fn variants() -> Vec<(String, RoutineParams)> {
        let d = RoutineParams::DEFAULT;
        let with = |label: &str, f: &dyn Fn(&mut RoutineParams)| {
            let mut p = d;
            f(&mut p);
            (label.to_string(), p)
        };
        let extra: Vec<(String, RoutineParams)> = vec![
            with("unlearned prior: mean mu (before)", &|p| {
                p.prior_quantile = -1.0;
            }),
            with("unlearned prior: lower quartile", &|p| {
                p.prior_quantile = 0.25
            }),
            with("unlearned prior: upper quartile", &|p| {
                p.prior_quantile = 0.75
            }),
            with("earlier reading (no posterior)", &|p| {
                p.posterior_unlearned = false;
            }),
            with("posterior also for learned pairs", &|p| {
                p.posterior_learned = true;
            }),
            with("flat hazard (hazard prior 1e9)", &|p| p.hazard_prior = 1e9),
            with("Q prior weight 0.5", &|p| p.prior_weight = 0.5),
            with("Q prior weight 8", &|p| p.prior_weight = 8.0),
            with("no leaving factor (alpha 0)", &|p| p.leave_exponent = 0.0),
            with("leaving factor alpha 1", &|p| p.leave_exponent = 1.0),
            with("leaving factor alpha 2", &|p| p.leave_exponent = 2.0),
            with("Weibull dwell shape 1.5", &|p| p.dwell_shape = 1.5),
            with("Weibull dwell shape 2", &|p| p.dwell_shape = 2.0),
            with("Weibull dwell shape 3", &|p| p.dwell_shape = 3.0),
            with("Weibull dwell shape 0.7", &|p| p.dwell_shape = 0.7),
            with("track-only pairs get the prior", &|p| {
                p.tracked_prior = true
            }),
            with("Q kernel: bin only", &|p| p.q_neighbour_weight = 0.0),
            with("Q kernel: neighbours 0.5", &|p| p.q_neighbour_weight = 0.5),
            with("Q kernel: neighbours 1", &|p| p.q_neighbour_weight = 1.0),
            with("Q adaptive width, mass 4", &|p| p.q_min_mass = 4.0),
            with("Q adaptive width, mass 8", &|p| p.q_min_mass = 8.0),
            with("Q adaptive width, mass 16", &|p| p.q_min_mass = 16.0),
            with("recency boost 1, tau 2 h", &|p| p.recency_boost = 1.0),
            with("recency boost 3, tau 2 h", &|p| p.recency_boost = 3.0),
            with("recency boost 1, tau 30 min", &|p| {
                p.recency_boost = 1.0;
                p.recency_tau_ms = 1_800_000.0;
            }),
            with("recency boost 3, tau 30 min", &|p| {
                p.recency_boost = 3.0;
                p.recency_tau_ms = 1_800_000.0;
            }),
            with("recency boost 1, tau 8 h", &|p| {
                p.recency_boost = 1.0;
                p.recency_tau_ms = 28_800_000.0;
            }),
        ];
        let only = std::env::var("SPAT_VARIANTS").unwrap_or_default();
        let mut v: Vec<(String, RoutineParams)> = vec![("routine (served)".into(), d)];
        v.extend(
            extra
                .into_iter()
                .enumerate()
                .filter(|(i, _)| {
                    only.is_empty() || only.split(',').any(|x| x.parse() == Ok(*i + 1))
                })
                .map(|(_, x)| x),
        );
        v
    }

    #[test]
    #[ignore]
    fn explore_routine_mobility() {
        let n: u64 = std::env::var("SPAT_SEEDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(5);
        let vs = variants();
        let prms: Vec<RoutineParams> = vs.iter().map(|v| v.1).collect();
        let mut labels = vec!["Last Seen".to_string(), "TPM".to_string()];
        labels.extend(vs.iter().map(|v| v.0.clone()));
        let mut means = vec![Vec::new(); labels.len()];
        for p in mobility_users() {
            let cells = discretise(&trajectory(&p, 1), 10);
            let runs: Vec<Vec<f64>> = (1..=n).map(|s| trial(&cells, s, &prms)).collect();
            print!("{:<8}", p.name);
            for (li, m) in means.iter_mut().enumerate() {
                let (mu, sd) = mean_std(&runs.iter().map(|r| r[li]).collect::<Vec<_>>());
                m.push(mu);
                print!(" {mu:6.2}±{sd:4.2}");
            }
            println!();
        }
        for (li, l) in labels.iter().enumerate() {
            let m = means[li].iter().sum::<f64>() / means[li].len() as f64;
            let worst = (0..means[li].len())
                .map(|u| means[li][u] - means[0][u].max(means[1][u]))
                .fold(f64::INFINITY, f64::min);
            println!("{l:<28} mean {m:6.2}  worst user vs max(LS,TPM) {worst:+.2}");
        }
    }

    /// Where the served routine loses against Last Seen (and wins): per user, test fixes
    /// split by whether the person stayed in the last-seen cell and by how often the true
    /// cell was seen while learning (`SPAT_SEEDS` trials, variant `SPAT_VARIANT` of
    /// [`variants`], default the served one).
    #[test]
    #[ignore]
    fn explore_mobility_errors() {
        let n: u64 = std::env::var("SPAT_SEEDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(3);
        let vi: usize = std::env::var("SPAT_VARIANT")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0);
        let prm = variants()[vi].1;
        println!("variant {}", variants()[vi].0);
        for p in mobility_users() {
            let cells = discretise(&trajectory(&p, 1), 10);
            let mut c = [0u64; 9];
            for trial_seed in 1..=n {
                replay(&cells, trial_seed, |env, t, truth| {
                    let ls = env.best("person", t, Strategy::LastSeen, trial_seed);
                    let r = argmax(env, "person", t, &prm);
                    let ls_ok = ls.as_deref() == Some(truth);
                    let r_ok = r.as_deref() == Some(truth);
                    let rare = env.pair("person", truth).map_or(0, |p| p.observations) < 5;
                    c[8] += 1;
                    match (r_ok, ls_ok) {
                        (false, true) => c[0] += 1,
                        (true, false) => {
                            c[2] += 1;
                            c[3] += rare as u64;
                        }
                        (false, false) => {
                            c[5] += 1;
                            c[6] += rare as u64;
                            c[7] += env.pair("person", truth).is_none() as u64;
                            if std::env::var("SPAT_DETAIL").is_ok() && !rare {
                                let obs = |s: Option<&str>| {
                                    s.and_then(|s| env.pair("person", s))
                                        .map_or(0, |p| p.observations)
                                };
                                let age = env
                                    .pair("person", ls.as_deref().unwrap_or(""))
                                    .map_or(0, |p| (p.last_seen - p.first_seen) / 60_000);
                                let since = env
                                    .pair("person", ls.as_deref().unwrap_or(""))
                                    .map_or(0, |p| (t - p.last_seen) / 60_000);
                                let lsp = env.pair("person", ls.as_deref().unwrap_or(""));
                                println!(
                                    "  detail {}: truth obs {} | LS obs {} age {age} min, {since} min ago mu {:?} rem {} | R {} obs {}",
                                    p.name,
                                    obs(Some(truth)),
                                    obs(ls.as_deref()),
                                    lsp.map(|p| (p.mu / 60_000.0).round()),
                                    lsp.map_or(0, |p| p.removals),
                                    if r == ls { "=LS" } else { "other" },
                                    obs(r.as_deref())
                                );
                            }
                            c[4] += env
                                .pair("person", truth)
                                .is_some_and(|p| p.observations == 0)
                                as u64;
                        }
                        _ => {}
                    }
                });
            }
            let f = |x: u64| x as f64 / n as f64;
            println!(
                "{:<8} | R-wrong LS-right {:6.1} | R-right LS-wrong {:6.1} ({:5.1} rare) | both wrong {:6.1} ({:5.1} rare, {:5.1} never seen, {:5.1} only tracked) | tests {:6.1}",
                p.name,
                f(c[0]),
                f(c[2]),
                f(c[3]),
                f(c[5]),
                f(c[6]),
                f(c[7]),
                f(c[4]),
                f(c[8])
            );
        }
    }
}

/// Paired comparison of the served routine model with Last Seen and TPM over every
/// user × trial pair, with deterministic bootstrap intervals, and the headroom of Last
/// Seen's errors by how often the true cell was seen while learning. Not part of the
/// report (`bench/RESULTS-search.md`, "Is routine 'clearly' better on mobility?").
#[cfg(test)]
pub(crate) mod paired {
    use super::*;
    use spat_core::search::Strategy;

    /// How often the true cell of a test fix was seen before it: no pair at all (never
    /// seen), seen only in track-only mode (0 learned sightings), 1–4 learned, ≥ 5 learned.
    pub(crate) const CLASSES: [&str; 4] =
        ["never seen", "only tracked", "1-4 learned", ">=5 learned"];

    /// Per trial: test fixes, hits of [Last Seen, TPM, routine], errors per method and
    /// class of the true cell ([`CLASSES`]), and fixes where routine alone is right /
    /// alone wrong against [Last Seen, TPM].
    #[derive(Debug, Default, Clone)]
    pub(crate) struct Trial {
        pub tests: u64,
        pub hits: [u64; 3],
        pub errors: [[u64; 4]; 3],
        pub only_r: [u64; 2],
        pub only_base: [u64; 2],
    }

    /// `routine`: `None` is the served strategy (`Environment::best`), `Some` a variant.
    pub(crate) fn trial(
        cells: &[(Millis, usize)],
        trial_seed: u64,
        routine: Option<&spat_core::search::routine::RoutineParams>,
    ) -> Trial {
        let mut r = Trial::default();
        replay(cells, trial_seed, |env, t, truth| {
            let class = match env.pair("person", truth) {
                None => 0,
                Some(p) if p.observations == 0 => 1,
                Some(p) if p.observations < 5 => 2,
                Some(_) => 3,
            };
            let ok = |s: Option<String>| s.as_deref() == Some(truth);
            let ls = ok(env.best("person", t, Strategy::LastSeen, trial_seed));
            let tpm = ok(env.best("person", t, Strategy::Tpm, trial_seed));
            let rt = ok(match routine {
                None => env.best("person", t, Strategy::Routine, trial_seed),
                Some(prm) => super::explore::argmax(env, "person", t, prm),
            });
            r.tests += 1;
            for (m, hit) in [ls, tpm, rt].into_iter().enumerate() {
                if hit {
                    r.hits[m] += 1;
                } else {
                    r.errors[m][class] += 1;
                }
            }
            for (b, base) in [ls, tpm].into_iter().enumerate() {
                r.only_r[b] += (rt && !base) as u64;
                r.only_base[b] += (!rt && base) as u64;
            }
        });
        r
    }

    /// 2.5 % and 97.5 % percentiles of the mean of `groups` (one vector per user, every
    /// element a paired difference) over `reps` bootstrap resamples drawn within each
    /// group (stratified; one group = an ordinary bootstrap), seed `seed`.
    pub(crate) fn bootstrap_ci(groups: &[Vec<f64>], reps: usize, seed: u64) -> (f64, f64) {
        let mut rng = spat_core::rng::SplitMix64::derive(seed, b"paired-bootstrap");
        let total: usize = groups.iter().map(Vec::len).sum();
        let mut means: Vec<f64> = (0..reps)
            .map(|_| {
                let mut s = 0.0;
                for g in groups {
                    for _ in 0..g.len() {
                        s += g[rng.below(g.len() as u64) as usize];
                    }
                }
                s / total as f64
            })
            .collect();
        means.sort_unstable_by(f64::total_cmp);
        let lo = ((reps as f64) * 0.025).floor() as usize;
        let hi = (((reps as f64) * 0.975).ceil() as usize).saturating_sub(1);
        (means[lo], means[hi.min(reps - 1)])
    }

    #[test]
    fn bootstrap_ci_brackets_the_mean_and_is_deterministic() {
        let g = vec![vec![1.0, 2.0, 3.0, 4.0], vec![0.0, 0.5, 1.0, 1.5]];
        let (lo, hi) = bootstrap_ci(&g, 2000, 7);
        assert!(lo < 1.625 && 1.625 < hi, "{lo} {hi}");
        assert_eq!(bootstrap_ci(&g, 2000, 7), (lo, hi));
        let c = vec![vec![2.0; 5]];
        assert_eq!(bootstrap_ci(&c, 100, 1), (2.0, 2.0));
    }

    /// `SPAT_SEEDS` trials per user (default 20), `SPAT_BOOT` resamples (default 10 000),
    /// `SPAT_VARIANT=k` compares variant k of `explore::variants` instead of the served
    /// strategy.
    #[test]
    #[ignore]
    fn explore_paired_mobility() {
        let var = |k: &str, d: u64| {
            std::env::var(k)
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(d)
        };
        let n = var("SPAT_SEEDS", 20);
        let reps = var("SPAT_BOOT", 10_000) as usize;
        let variant = std::env::var("SPAT_VARIANT")
            .ok()
            .and_then(|s| s.parse::<usize>().ok())
            .map(|k| super::explore::variants()[k].clone());
        println!(
            "routine: {}; {n} trials per user (sampling seeds 1..={n}), trajectory seed 1; \
             bootstrap {reps} resamples, seed 1",
            variant
                .as_ref()
                .map_or("served (Strategy::Routine)", |v| v.0.as_str())
        );
        let users = mobility_users();
        let mut per_user: Vec<Vec<Trial>> = Vec::new();
        for p in &users {
            let cells = discretise(&trajectory(p, 1), 10);
            per_user.push(
                (1..=n)
                    .map(|s| trial(&cells, s, variant.as_ref().map(|v| &v.1)))
                    .collect(),
            );
        }
        let acc = |t: &Trial, m: usize| 100.0 * t.hits[m] as f64 / t.tests.max(1) as f64;
        let pct = |x: u64, t: &Trial| 100.0 * x as f64 / t.tests.max(1) as f64;
        let mean_acc = |m: usize| {
            per_user
                .iter()
                .map(|ts| ts.iter().map(|t| acc(t, m)).sum::<f64>() / ts.len() as f64)
                .sum::<f64>()
                / per_user.len() as f64
        };
        println!(
            "mean accuracy over users: Last Seen {:.3}, TPM {:.3}, routine {:.3}",
            mean_acc(0),
            mean_acc(1),
            mean_acc(2)
        );
        for (b, base) in ["Last Seen", "TPM"].iter().enumerate() {
            let diffs: Vec<Vec<f64>> = per_user
                .iter()
                .map(|ts| ts.iter().map(|t| acc(t, 2) - acc(t, b)).collect())
                .collect();
            let all: Vec<f64> = diffs.iter().flatten().copied().collect();
            let mean = all.iter().sum::<f64>() / all.len() as f64;
            let (slo, shi) = bootstrap_ci(&diffs, reps, 1);
            let (plo, phi) = bootstrap_ci(std::slice::from_ref(&all), reps, 1);
            let cnt = |f: &dyn Fn(u64, u64) -> bool| {
                per_user
                    .iter()
                    .flatten()
                    .filter(|t| f(t.hits[2], t.hits[b]))
                    .count()
            };
            let (better, equal, worse) =
                (cnt(&|r, x| r > x), cnt(&|r, x| r == x), cnt(&|r, x| r < x));
            let only_r: u64 = per_user.iter().flatten().map(|t| t.only_r[b]).sum();
            let only_b: u64 = per_user.iter().flatten().map(|t| t.only_base[b]).sum();
            println!(
                "\nroutine − {base}: mean paired difference {mean:+.3} points over {} pairs; \
                 95 % CI (trials resampled within users) [{slo:+.3}, {shi:+.3}], \
                 (200 pairs resampled) [{plo:+.3}, {phi:+.3}]; trials better / equal / worse \
                 {better} / {equal} / {worse}; test fixes where only routine is right {only_r}, \
                 only {base} {only_b}",
                all.len()
            );
            for (ui, d) in diffs.iter().enumerate() {
                let m = d.iter().sum::<f64>() / d.len() as f64;
                let (lo, hi) = bootstrap_ci(std::slice::from_ref(d), reps, 1 + ui as u64);
                let bw = |f: &dyn Fn(u64, u64) -> bool| {
                    per_user[ui]
                        .iter()
                        .filter(|t| f(t.hits[2], t.hits[b]))
                        .count()
                };
                println!(
                    "  {:<8} {m:+6.3} [{lo:+6.3}, {hi:+6.3}]  better/equal/worse {:2}/{:2}/{:2}",
                    users[ui].name,
                    bw(&|r, x| r > x),
                    bw(&|r, x| r == x),
                    bw(&|r, x| r < x)
                );
            }
        }
        // Headroom: errors per method in points of accuracy (mean over users of the
        // per-user mean over trials), split by the class of the true cell.
        println!(
            "\nErrors in points (mean over users), by how often the true cell was seen before the fix:"
        );
        println!(
            "  {:<10} {:>7} {:>11} {:>13} {:>12} {:>12}",
            "method", "errors", CLASSES[0], CLASSES[1], CLASSES[2], CLASSES[3]
        );
        for (m, label) in ["Last Seen", "TPM", "routine"].iter().enumerate() {
            let u = per_user.len() as f64;
            let pts = |f: &dyn Fn(&Trial) -> u64| {
                per_user
                    .iter()
                    .map(|ts| ts.iter().map(|t| pct(f(t), t)).sum::<f64>() / ts.len() as f64)
                    .sum::<f64>()
                    / u
            };
            let tot = pts(&|t| t.errors[m].iter().sum());
            let c: Vec<f64> = (0..4).map(|k| pts(&|t| t.errors[m][k])).collect();
            println!(
                "  {label:<10} {tot:7.3} {:6.3} ({:4.1}%) {:6.3} ({:4.1}%) {:6.3} ({:4.1}%) {:6.3} ({:4.1}%)",
                c[0],
                100.0 * c[0] / tot,
                c[1],
                100.0 * c[1] / tot,
                c[2],
                100.0 * c[2] / tot,
                c[3],
                100.0 * c[3] / tot
            );
        }
        println!(
            "\nPer user, Last Seen's errors (points): total | never seen + only tracked | 1-4 learned | >=5 learned"
        );
        for (ui, ts) in per_user.iter().enumerate() {
            let pts = |k: &[usize]| {
                ts.iter()
                    .map(|t| pct(k.iter().map(|&k| t.errors[0][k]).sum(), t))
                    .sum::<f64>()
                    / ts.len() as f64
            };
            println!(
                "  {:<8} {:6.3} | {:6.3} | {:6.3} | {:6.3}",
                users[ui].name,
                pts(&[0, 1, 2, 3]),
                pts(&[0, 1]),
                pts(&[2]),
                pts(&[3])
            );
        }
    }
}

/// Where routine's remaining mobility errors are: stay-or-leave decision or destination.
#[cfg(test)]
mod decisions {
    use super::*;
    use spat_core::search::PairState;
    use spat_core::search::routine::{RoutineParams, scores_with};

    /// Per user (`SPAT_SEEDS` trials, served constants), in points of accuracy: test fixes
    /// where the person is still on the last-seen cell s_l ("stayed") or not ("moved"),
    /// and routine's errors among them: moved away although the person stayed, stayed
    /// although the person moved, moved to the wrong cell; and for the moved fixes the
    /// accuracy of routine's best cell other than s_l (a destination oracle that knows the
    /// person left).
    #[test]
    #[ignore]
    fn explore_mobility_decisions() {
        let n: u64 = std::env::var("SPAT_SEEDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(20);
        let prm = RoutineParams::DEFAULT;
        let mut tot = [0.0f64; 6];
        let mut totm = [0.0f64; 4];
        let users = mobility_users();
        println!(
            "points: stayed | moved | R left though stayed | R stayed though moved | R wrong destination | destination oracle right (of moved) | moved, by class of the true cell: never seen, only tracked, 1-4 learned, >=5 learned"
        );
        for p in &users {
            let cells = discretise(&trajectory(p, 1), 10);
            let mut u = [0.0f64; 6];
            let mut um = [0.0f64; 4];
            for s in 1..=n {
                let mut c = [0u64; 7];
                let mut mc = [0u64; 4];
                replay(&cells, s, |env, t, truth| {
                    // Every test fix counts; one before any sighting is an error of all.
                    c[6] += 1;
                    let pairs: Vec<&PairState> = env.item_pairs("person").collect();
                    let slots: Vec<Option<&PairState>> = env
                        .surfaces
                        .iter()
                        .map(|x| pairs.iter().find(|p| &p.surface == x).copied())
                        .collect();
                    let Some(kl) =
                        (0..slots.len())
                            .filter(|&k| slots[k].is_some())
                            .max_by(|&a, &b| {
                                slots[a]
                                    .map(|p| p.last_seen)
                                    .cmp(&slots[b].map(|p| p.last_seen))
                                    .then(b.cmp(&a))
                            })
                    else {
                        return;
                    };
                    let sc = scores_with(&prm, t, &env.surfaces, &slots, &env.clocks);
                    let r = super::explore::argmax(env, "person", t, &prm);
                    let stayed = env.surfaces[kl] == truth;
                    let r_stay = r.as_deref() == Some(env.surfaces[kl].as_str());
                    let r_ok = r.as_deref() == Some(truth);
                    let dest = (0..sc.len())
                        .filter(|&k| k != kl)
                        .max_by(|&a, &b| sc[a].total_cmp(&sc[b]).then(b.cmp(&a)));
                    if stayed {
                        c[0] += 1;
                        c[2] += !r_ok as u64;
                    } else {
                        c[1] += 1;
                        c[3] += r_stay as u64;
                        c[4] += (!r_ok && !r_stay) as u64;
                        c[5] += dest.is_some_and(|k| env.surfaces[k] == truth) as u64;
                        mc[match env.pair("person", truth) {
                            None => 0,
                            Some(p) if p.observations == 0 => 1,
                            Some(p) if p.observations < 5 => 2,
                            Some(_) => 3,
                        }] += 1;
                    }
                });
                for k in 0..6 {
                    u[k] += 100.0 * c[k] as f64 / c[6].max(1) as f64 / n as f64;
                }
                for k in 0..4 {
                    um[k] += 100.0 * mc[k] as f64 / c[6].max(1) as f64 / n as f64;
                }
            }
            println!(
                "{:<8} {:6.2} | {:6.2} | {:5.2} | {:5.2} | {:5.2} | {:5.2} | {:5.2} {:5.2} {:5.2} {:5.2}",
                p.name, u[0], u[1], u[2], u[3], u[4], u[5], um[0], um[1], um[2], um[3]
            );
            for k in 0..6 {
                tot[k] += u[k] / users.len() as f64;
            }
            for k in 0..4 {
                totm[k] += um[k] / users.len() as f64;
            }
        }
        println!(
            "mean     {:6.2} | {:6.2} | {:5.2} | {:5.2} | {:5.2} | {:5.2} | {:5.2} {:5.2} {:5.2} {:5.2}",
            tot[0], tot[1], tot[2], tot[3], tot[4], tot[5], totm[0], totm[1], totm[2], totm[3]
        );
    }

    /// Calibration of routine's probabilities (`SPAT_SEEDS` trials, all users pooled):
    /// per decile of P(s_l), the share of test fixes where the person is still on s_l;
    /// per decile of the best other cell's probability, the share where it is the truth.
    #[test]
    #[ignore]
    fn explore_mobility_calibration() {
        let n: u64 = std::env::var("SPAT_SEEDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(20);
        let prm = RoutineParams::DEFAULT;
        let mut stay = [[0.0f64; 3]; 10]; // fixes, sum p, stayed
        let mut other = [[0.0f64; 3]; 10];
        // (bin P(s_l), bin P(other)) -> [routine right, s_l right, other right]
        let mut grid: std::collections::BTreeMap<(usize, usize), [f64; 3]> = Default::default();
        for p in &mobility_users() {
            let cells = discretise(&trajectory(p, 1), 10);
            for s in 1..=n {
                replay(&cells, s, |env, t, truth| {
                    let pairs: Vec<&PairState> = env.item_pairs("person").collect();
                    let slots: Vec<Option<&PairState>> = env
                        .surfaces
                        .iter()
                        .map(|x| pairs.iter().find(|p| &p.surface == x).copied())
                        .collect();
                    let Some(kl) =
                        (0..slots.len())
                            .filter(|&k| slots[k].is_some())
                            .max_by(|&a, &b| {
                                slots[a]
                                    .map(|p| p.last_seen)
                                    .cmp(&slots[b].map(|p| p.last_seen))
                                    .then(b.cmp(&a))
                            })
                    else {
                        return;
                    };
                    let sc = scores_with(&prm, t, &env.surfaces, &slots, &env.clocks);
                    let b = ((sc[kl] * 10.0) as usize).min(9);
                    stay[b][0] += 1.0;
                    stay[b][1] += sc[kl];
                    stay[b][2] += (env.surfaces[kl] == truth) as u64 as f64;
                    let r = super::explore::argmax(env, "person", t, &prm);
                    if let Some(k) = (0..sc.len())
                        .filter(|&k| k != kl)
                        .max_by(|&a, &b| sc[a].total_cmp(&sc[b]).then(b.cmp(&a)))
                    {
                        let key = (
                            ((sc[kl] * 20.0) as usize).min(19),
                            ((sc[k] * 20.0) as usize).min(19),
                        );
                        let g = grid.entry(key).or_default();
                        g[0] += (r.as_deref() == Some(truth)) as u64 as f64;
                        g[1] += (env.surfaces[kl] == truth) as u64 as f64;
                        g[2] += (env.surfaces[k] == truth) as u64 as f64;
                        let b = ((sc[k] * 10.0) as usize).min(9);
                        other[b][0] += 1.0;
                        other[b][1] += sc[k];
                        other[b][2] += (env.surfaces[k] == truth) as u64 as f64;
                    }
                });
            }
        }
        // In-sample bound of any re-ranking of s_l against the best other cell by a
        // function of the two probabilities: per 20 × 20 cell of (P(s_l), P(best other)),
        // the better of the two choices against routine's.
        let total: f64 = stay.iter().map(|x| x[0]).sum();
        let (mut routine_hits, mut best_hits) = (0.0, 0.0);
        for c in grid.values() {
            routine_hits += c[0];
            best_hits += c[1].max(c[2]);
        }
        println!(
            "2-D rule bound: routine {:.3} %, best per cell {:.3} % ({:+.3} points, in-sample, all users pooled)",
            100.0 * routine_hits / total,
            100.0 * best_hits / total,
            100.0 * (best_hits - routine_hits) / total
        );
        println!(
            "decile | fixes  mean P(s_l)  stayed | fixes  mean P(best other)  it is the truth"
        );
        for d in 0..10 {
            let f = |x: &[f64; 3]| (x[0], x[1] / x[0].max(1.0), x[2] / x[0].max(1.0));
            let (a, b, c) = f(&stay[d]);
            let (e, g, h) = f(&other[d]);
            println!(
                "{:.1}-{:.1} | {a:7} {b:6.3} {c:6.3} | {e:7} {g:6.3} {h:6.3}",
                d as f64 / 10.0,
                (d + 1) as f64 / 10.0
            );
        }
    }
}
