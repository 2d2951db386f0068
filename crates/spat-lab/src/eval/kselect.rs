//! `spat eval kselect` (and `kselect-small`, `kselect-wide`, `kselect-full`): how well each K method of
//! [`spat_core::learn::KMethod`] finds the clusters that generated a dataset.
//!
//! A grid of placement-like datasets with known truth: K ∈ {1, 2, 3, 5} Gaussian clusters
//! of (x, y, θ) on a 1.2 m × 1.2 m surface, 0 / 10 / 30 % uniform noise (any pose on the
//! surface, any heading), N points, tight (≈1.5 cm, 3°) or loose (≈5 cm, 11°) clusters,
//! and clusters whose heading straddles ±π. Per method it prints how often the true K is
//! recovered, how often reruns with other seeds (other partitions, other EM starts)
//! choose the same K, the held-out log-likelihood per point on fresh points beside the
//! generating density's, and the time. The default grid (N = 100, 1 000, 10 000) runs in
//! a few minutes; `kselect-wide` adds N = 100 000, `kselect-full` also both θ placements
//! per dataset and four reruns.

use super::EvalOptions;
use serde::Serialize;
use spat_core::geometry::wrap_angle;
use spat_core::learn::gmm::Point;
use spat_core::learn::{KMethod, LearnParams, select_and_fit};
use spat_core::rng::{SplitMix64, derive_seed};
use std::f64::consts::PI;
use std::fmt::Write;
use std::time::Instant;

/// Half the side of the surface the noise covers, metres.
const HALF: f64 = 0.6;
/// Fresh points per dataset for the held-out log-likelihood.
const HELDOUT: usize = 5_000;
/// A loss of 1 % of likelihood per point, in nats: `−ln 0.99`.
const ONE_PERCENT: f64 = 0.010_050_335_853_501;

/// One dataset of the grid.
#[derive(Debug, Clone, Serialize)]
pub struct Case {
    pub k: usize,
    pub noise: f64,
    pub n: usize,
    pub loose: bool,
    /// The first cluster's heading is π − 0.02 (it straddles ±π).
    pub near_pi: bool,
    pub seed: u64,
}

/// The generating density of a case.
struct Truth {
    /// (weight, mean, Cholesky factor L of Σ (lower, row-major 3×3), log normaliser).
    comps: Vec<(f64, Point, [[f64; 3]; 3], f64)>,
    noise: f64,
}

impl Truth {
    fn new(case: &Case) -> Truth {
        let mut rng = SplitMix64::new(derive_seed(case.seed, "kselect-truth"));
        let (sxy, st) = if case.loose {
            (0.05, 0.2)
        } else {
            (0.015, 0.05)
        };
        let min_sep = 8.0 * sxy * 1.3;
        let mut means: Vec<Point> = Vec::new();
        let mut tries = 0;
        while means.len() < case.k {
            tries += 1;
            let c = [
                rng.range_f64(-0.45, 0.45),
                rng.range_f64(-0.45, 0.45),
                rng.range_f64(-PI, PI),
            ];
            let far = means
                .iter()
                .all(|m| ((m[0] - c[0]).powi(2) + (m[1] - c[1]).powi(2)).sqrt() >= min_sep);
            if far || tries > 10_000 {
                means.push(c);
            }
        }
        if case.near_pi {
            means[0][2] = PI - 0.02;
        }
        let raw: Vec<f64> = (0..case.k).map(|_| rng.range_f64(0.5, 1.5)).collect();
        let total: f64 = raw.iter().sum();
        let comps = means
            .into_iter()
            .zip(raw)
            .map(|(m, w)| {
                let sx = sxy * rng.range_f64(0.7, 1.3);
                let sy = sxy * rng.range_f64(0.7, 1.3);
                let s3 = st * rng.range_f64(0.7, 1.3);
                let rho = rng.range_f64(-0.5, 0.5);
                // Cholesky factor of [[sx², ρ sx sy, 0], [ρ sx sy, sy², 0], [0, 0, s3²]].
                let l = [
                    [sx, 0.0, 0.0],
                    [rho * sy, sy * (1.0 - rho * rho).sqrt(), 0.0],
                    [0.0, 0.0, s3],
                ];
                let logdet = 2.0 * (l[0][0] * l[1][1] * l[2][2]).ln();
                let log_norm = -0.5 * (3.0 * (2.0 * PI).ln() + logdet);
                (w / total, m, l, log_norm)
            })
            .collect();
        Truth {
            comps,
            noise: case.noise,
        }
    }

    fn sample(&self, n: usize, rng: &mut SplitMix64) -> Vec<Point> {
        (0..n)
            .map(|_| {
                if rng.uniform() < self.noise {
                    return [
                        rng.range_f64(-HALF, HALF),
                        rng.range_f64(-HALF, HALF),
                        rng.range_f64(-PI, PI),
                    ];
                }
                let u = rng.uniform();
                let mut acc = 0.0;
                let mut c = &self.comps[self.comps.len() - 1];
                for comp in &self.comps {
                    acc += comp.0;
                    if u < acc {
                        c = comp;
                        break;
                    }
                }
                let z = [rng.normal(), rng.normal(), rng.normal()];
                let l = &c.2;
                [
                    c.1[0] + l[0][0] * z[0],
                    c.1[1] + l[1][0] * z[0] + l[1][1] * z[1],
                    wrap_angle(c.1[2] + l[2][2] * z[2]),
                ]
            })
            .collect()
    }

    fn log_density(&self, p: &Point) -> f64 {
        let mut dens = self.noise / (4.0 * HALF * HALF * 2.0 * PI);
        for (w, m, l, log_norm) in &self.comps {
            let d = [p[0] - m[0], p[1] - m[1], wrap_angle(p[2] - m[2])];
            let z0 = d[0] / l[0][0];
            let z1 = (d[1] - l[1][0] * z0) / l[1][1];
            let z2 = d[2] / l[2][2];
            dens += (1.0 - self.noise) * w * (log_norm - 0.5 * (z0 * z0 + z1 * z1 + z2 * z2)).exp();
        }
        dens.ln()
    }
}

/// A K method with its parameters, as the report names it.
#[derive(Debug, Clone, Serialize)]
pub struct Variant {
    pub name: String,
    pub params: LearnParams,
}

impl Variant {
    /// Every [`KMethod`] with otherwise default parameters.
    pub fn defaults() -> Vec<Variant> {
        KMethod::ALL
            .iter()
            .map(|&m| Variant {
                name: m.name().to_string(),
                params: LearnParams {
                    k_method: m,
                    ..LearnParams::default()
                },
            })
            .collect()
    }
}

/// What one method did on one case.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    pub method: String,
    pub k: usize,
    /// K of the reruns with other seeds.
    pub rerun_k: Vec<usize>,
    /// Held-out log-likelihood per point of the fitted mixture.
    pub heldout: f64,
    /// Seconds of the first run (K choice and final fit).
    pub seconds: f64,
}

/// One case with every method's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult {
    pub case: Case,
    /// Held-out log-likelihood per point of the generating density.
    pub truth_heldout: f64,
    pub outcomes: Vec<Outcome>,
}

/// Size of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridSize {
    /// N = 100, 1 000 (a quick look, one rerun).
    Small,
    /// N = 100, 1 000, 10 000, two reruns (`spat eval kselect`).
    Default,
    /// The default grid's datasets and two more sizes' worth: N = 100 … 100 000, two
    /// reruns (`spat eval kselect-wide`; its first 72 datasets are the default grid's).
    Wide,
    /// N up to 100 000, both θ placements, four reruns (`spat eval kselect-full`).
    Full,
}

/// The grid: (cases, reruns).
fn grid(size: GridSize, seed: u64, seeds: usize) -> (Vec<Case>, usize) {
    let full = size == GridSize::Full;
    let sizes: &[usize] = match size {
        GridSize::Small => &[100, 1_000],
        GridSize::Default => &[100, 1_000, 10_000],
        GridSize::Wide => &[100, 1_000, 10_000, 100_000],
        GridSize::Full => &[100, 1_000, 10_000, 100_000],
    };
    let mut cases = Vec::new();
    let mut i = 0u64;
    for rep in 0..seeds.max(1) as u64 {
        for &n in sizes {
            for k in [1, 2, 3, 5] {
                for noise in [0.0, 0.1, 0.3] {
                    for loose in [false, true] {
                        let pis: &[bool] = if full {
                            &[false, true]
                        } else {
                            &[(i / 2) % 2 == 1]
                        };
                        for &near_pi in pis {
                            cases.push(Case {
                                k,
                                noise,
                                n,
                                loose,
                                near_pi,
                                seed: seed
                                    .wrapping_add(rep * 1_000_003)
                                    .wrapping_add(i.wrapping_mul(7919)),
                            });
                            i += 1;
                        }
                    }
                }
            }
        }
    }
    let reruns = match size {
        GridSize::Small => 1,
        GridSize::Default | GridSize::Wide => 2,
        GridSize::Full => 4,
    };
    (cases, reruns)
}

fn run_case(case: &Case, methods: &[Variant], reruns: usize) -> CaseResult {
    let truth = Truth::new(case);
    let mut rng = SplitMix64::new(derive_seed(case.seed, "kselect-data"));
    let points = truth.sample(case.n, &mut rng);
    let heldout = truth.sample(HELDOUT, &mut rng);
    let truth_heldout = heldout.iter().map(|p| truth.log_density(p)).sum::<f64>() / HELDOUT as f64;
    let outcomes = methods
        .iter()
        .map(|variant| {
            let params = |s: u64| {
                LearnParams {
                    seed: s,
                    ..variant.params.clone()
                }
                .check()
                .expect("grid parameters are valid")
            };
            let t = Instant::now();
            let (sel, fit) = select_and_fit(&points, &params(case.seed), case.seed)
                .expect("grid data is finite");
            let seconds = t.elapsed().as_secs_f64();
            let rerun_k = (1..=reruns as u64)
                .map(|r| {
                    // Within 0..=2^63 − 1, the range a task seed may take.
                    let s = (case.seed ^ r.wrapping_mul(0x9E37_79B9_7F4A_7C15)) & (i64::MAX as u64);
                    select_and_fit(&points, &params(s), s)
                        .map(|(sel, _)| sel.k)
                        .unwrap_or(0)
                })
                .collect();
            Outcome {
                method: variant.name.clone(),
                k: sel.k,
                rerun_k,
                heldout: fit.gmm.score(&heldout) / HELDOUT as f64,
                seconds,
            }
        })
        .collect();
    CaseResult {
        case: case.clone(),
        truth_heldout,
        outcomes,
    }
}

/// Runs every case on `threads` scoped threads, results in grid order.
fn run_all(cases: &[Case], methods: &[Variant], reruns: usize, threads: usize) -> Vec<CaseResult> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    // One line per finished dataset on stderr with `SPAT_KSELECT_PROGRESS` set (long runs).
    let progress = std::env::var_os("SPAT_KSELECT_PROGRESS").is_some();
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<CaseResult>>> = Mutex::new(vec![None; cases.len()]);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= cases.len() {
                        break;
                    }
                    let r = run_case(&cases[i], methods, reruns);
                    if progress {
                        let ks: Vec<String> = r
                            .outcomes
                            .iter()
                            .map(|o| {
                                format!(
                                    "{} K={} reruns={:?} {:.2}s",
                                    o.method, o.k, o.rerun_k, o.seconds
                                )
                            })
                            .collect();
                        eprintln!(
                            "case {i}: true K={} noise={} n={} loose={} near_pi={}: {}",
                            r.case.k,
                            r.case.noise,
                            r.case.n,
                            r.case.loose,
                            r.case.near_pi,
                            ks.join("; ")
                        );
                    }
                    out.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(r);
                }
            });
        }
    });
    out.into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.expect("every case ran"))
        .collect()
}

/// Summary of one method over a set of cases.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub method: String,
    pub cases: usize,
    pub recovered: f64,
    pub stable: f64,
    /// Mean of (truth − fit) held-out log-likelihood per point, nats.
    pub mean_gap: f64,
    /// Share of cases whose held-out likelihood per point is within 1 % of Alg. 1's or
    /// better.
    pub within_1pct_of_thesis: f64,
    pub seconds: f64,
}

fn summarise(results: &[&CaseResult], m: usize, thesis: usize) -> Summary {
    let n = results.len().max(1) as f64;
    let o = |r: &&CaseResult| r.outcomes[m].clone();
    let recovered = results.iter().filter(|r| o(r).k == r.case.k).count() as f64 / n;
    let (same, total) = results.iter().fold((0usize, 0usize), |(s, t), r| {
        let out = o(r);
        (
            s + out.rerun_k.iter().filter(|&&k| k == out.k).count(),
            t + out.rerun_k.len(),
        )
    });
    Summary {
        method: results
            .first()
            .map_or(String::new(), |r| r.outcomes[m].method.clone()),
        cases: results.len(),
        recovered,
        stable: same as f64 / total.max(1) as f64,
        mean_gap: results
            .iter()
            .map(|r| r.truth_heldout - o(r).heldout)
            .sum::<f64>()
            / n,
        within_1pct_of_thesis: results
            .iter()
            .filter(|r| r.outcomes[thesis].heldout - o(r).heldout <= ONE_PERCENT)
            .count() as f64
            / n,
        seconds: results.iter().map(|r| o(r).seconds).sum(),
    }
}

/// Report of `spat eval kselect` on a grid of `size`, every K method.
pub fn run(size: GridSize, opts: &EvalOptions) -> anyhow::Result<String> {
    run_variants(size, opts, &Variant::defaults())
}

/// [`run`] for any list of variants (the first `thesis_cv` one is the reference of the
/// likelihood column).
pub fn run_variants(
    size: GridSize,
    opts: &EvalOptions,
    methods: &[Variant],
) -> anyhow::Result<String> {
    let (cases, reruns) = grid(size, opts.seed, opts.seeds);
    let thesis = methods
        .iter()
        .position(|v| v.params.k_method == KMethod::ThesisCv)
        .unwrap_or(0);
    let t = Instant::now();
    let results = run_all(&cases, methods, reruns, 2);
    let wall = t.elapsed().as_secs_f64();
    let all: Vec<&CaseResult> = results.iter().collect();
    let summaries: Vec<Summary> = (0..methods.len())
        .map(|m| summarise(&all, m, thesis))
        .collect();
    if opts.json {
        #[derive(Serialize)]
        struct Report<'a> {
            summaries: &'a [Summary],
            cases: &'a [CaseResult],
            wall_seconds: f64,
        }
        return Ok(serde_json::to_string_pretty(&Report {
            summaries: &summaries,
            cases: &results,
            wall_seconds: wall,
        })?);
    }
    let mut out = String::new();
    writeln!(
        out,
        "== K selection on {} datasets with known K ({} reruns each, seed {}, {:.1} s on 2 threads) ==",
        cases.len(),
        reruns,
        opts.seed,
        wall
    )?;
    writeln!(
        out,
        "  {:<10} {:>9} {:>8} {:>12} {:>12} {:>9}",
        "method", "true K", "same K", "gap nats/pt", "≤1% of Alg1", "time s"
    )?;
    for s in &summaries {
        writeln!(
            out,
            "  {:<10} {:>8.1}% {:>7.1}% {:>12.4} {:>11.1}% {:>9.2}",
            s.method,
            100.0 * s.recovered,
            100.0 * s.stable,
            s.mean_gap,
            100.0 * s.within_1pct_of_thesis,
            s.seconds
        )?;
    }
    type Filter = Box<dyn Fn(&Case) -> bool>;
    let slices: Vec<(String, Filter)> = vec![
        ("noise 0 %".into(), Box::new(|c: &Case| c.noise == 0.0)),
        ("noise 10 %".into(), Box::new(|c: &Case| c.noise == 0.1)),
        ("noise 30 %".into(), Box::new(|c: &Case| c.noise == 0.3)),
        ("N = 100".into(), Box::new(|c: &Case| c.n == 100)),
        ("N = 1 000".into(), Box::new(|c: &Case| c.n == 1_000)),
        ("N = 10 000".into(), Box::new(|c: &Case| c.n == 10_000)),
        ("N = 100 000".into(), Box::new(|c: &Case| c.n == 100_000)),
        ("tight".into(), Box::new(|c: &Case| !c.loose)),
        ("loose".into(), Box::new(|c: &Case| c.loose)),
        ("θ near ±π".into(), Box::new(|c: &Case| c.near_pi)),
        ("K = 1".into(), Box::new(|c: &Case| c.k == 1)),
        ("K = 5".into(), Box::new(|c: &Case| c.k == 5)),
    ];
    writeln!(out, "True K recovered, by slice:")?;
    write!(out, "  {:<12}", "slice")?;
    for m in methods {
        write!(out, " {:>10}", m.name)?;
    }
    writeln!(out)?;
    for (name, f) in &slices {
        let sel: Vec<&CaseResult> = results.iter().filter(|r| f(&r.case)).collect();
        if sel.is_empty() {
            continue;
        }
        write!(out, "  {:<12}", format!("{name} ({})", sel.len()))?;
        for m in 0..methods.len() {
            write!(
                out,
                " {:>9.1}%",
                100.0 * summarise(&sel, m, thesis).recovered
            )?;
        }
        writeln!(out)?;
    }
    writeln!(out, "Mean K chosen at 30 % noise, by true K:")?;
    for k in [1, 2, 3, 5] {
        write!(out, "  K = {k:<8}")?;
        let sel: Vec<&CaseResult> = results
            .iter()
            .filter(|r| r.case.k == k && r.case.noise == 0.3)
            .collect();
        for m in 0..methods.len() {
            let mean =
                sel.iter().map(|r| r.outcomes[m].k as f64).sum::<f64>() / sel.len().max(1) as f64;
            write!(out, " {mean:>10.2}")?;
        }
        writeln!(out)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truth_density_integrates_to_about_one() {
        // Monte Carlo over the noise box: mean density × volume ≈ 1 (clusters inside it).
        let case = Case {
            k: 3,
            noise: 0.3,
            n: 0,
            loose: true,
            near_pi: true,
            seed: 5,
        };
        let t = Truth::new(&case);
        let mut rng = SplitMix64::new(9);
        let m = 200_000;
        let mut acc = 0.0;
        for _ in 0..m {
            let p = [
                rng.range_f64(-HALF, HALF),
                rng.range_f64(-HALF, HALF),
                rng.range_f64(-PI, PI),
            ];
            acc += t.log_density(&p).exp();
        }
        let integral = acc / m as f64 * 4.0 * HALF * HALF * 2.0 * PI;
        assert!((integral - 1.0).abs() < 0.05, "{integral}");
    }

    /// Variants from `SPAT_KSELECT_VARIANTS` (`name=json-params;…`), on the grid of
    /// `SPAT_KSELECT_GRID` (small, default, wide, full): for trying K methods by hand.
    #[test]
    #[ignore = "exploration"]
    fn print_variants() {
        let Ok(spec) = std::env::var("SPAT_KSELECT_VARIANTS") else {
            return;
        };
        let variants: Vec<Variant> = spec
            .split(';')
            .filter(|s| !s.trim().is_empty())
            .map(|v| {
                let (name, json) = v.split_once('=').expect("name=json");
                Variant {
                    name: name.trim().to_string(),
                    params: serde_json::from_str(json).expect("params"),
                }
            })
            .collect();
        let size = match std::env::var("SPAT_KSELECT_GRID").as_deref() {
            Ok("full") => GridSize::Full,
            Ok("default") => GridSize::Default,
            Ok("wide") => GridSize::Wide,
            _ => GridSize::Small,
        };
        let opts = EvalOptions {
            seed: 1,
            seeds: 1,
            json: std::env::var("SPAT_KSELECT_JSON").is_ok(),
        };
        println!("{}", run_variants(size, &opts, &variants).unwrap());
    }

    /// `cargo test --release -p spat-lab --lib eval::kselect -- --ignored --nocapture`
    #[test]
    #[ignore = "prints the small K-selection grid"]
    fn print_small_grid() {
        let opts = EvalOptions {
            seed: 1,
            seeds: 1,
            json: false,
        };
        println!("{}", run(GridSize::Small, &opts).unwrap());
    }
}
