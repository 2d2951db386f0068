//! `spat bench learn`: medians of template learning on this machine (targets in `bench/RESULTS-learn.md`).
//!
//! - one dataset of 1 000 / 10 000 / 100 000 points, K by 10-fold CV (Alg. 1) then EM on
//!   all points, with the held-out log-likelihood per point on 10 000 fresh points;
//! - a whole napkin-sized task (the demo crowd, 180 users, 900 placements, 5 items) from
//!   raw placements to both plans, on 1 and 2 threads;
//! - the exact optimal planner at 10, 15 and 20 items (and petgraph Dijkstra at 10, 15).
//!
//! The datasets come from [`bench_points`], a generator simple enough to be repeated
//! bit for bit in `bench/sklearn_compare.py` (SplitMix64 + Box–Muller), so scikit-learn
//! fits exactly the same points. It prints figures; it asserts nothing.

use crate::demo;
use crate::synthetic;
use serde::{Deserialize, Serialize};
use spat_core::learn::gmm::Point;
use spat_core::learn::{
    KMethod, LearnParams, PlanOptions, optimal_cost_dijkstra, optimal_plan, select_and_fit_threads,
    train_with_threads,
};
use spat_core::model::Layout;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::time::Instant;

/// The portable generator of `bench/sklearn_compare.py` (SplitMix64, 53-bit uniforms,
/// the cosine branch of Box–Muller): the shared one of [`spat_core::rng`].
pub use spat_core::rng::SplitMix64 as SplitMix;

/// (weight, mean, standard deviations) of the benchmark mixture; θ stays far from ±π, so
/// circular and linear θ coincide and scikit-learn fits the same model.
pub const BENCH_MIXTURE: [(f64, [f64; 3], [f64; 3]); 3] = [
    (0.5, [0.0, 0.0, 0.5], [0.05, 0.08, 0.1]),
    (0.3, [0.4, -0.2, -1.0], [0.1, 0.05, 0.2]),
    (0.2, [-0.3, 0.5, 1.8], [0.2, 0.2, 0.25]),
];

/// `n` points of [`BENCH_MIXTURE`] from `seed`.
pub fn bench_points(n: usize, seed: u64) -> Vec<Point> {
    bench_points_noisy(n, seed, 0.0)
}

/// [`bench_points`] where each point is, with probability `noise`, uniform noise on
/// [−1, 1]² × [−π, π) instead (one extra uniform draw per point when `noise > 0`; with
/// `noise = 0` the stream is exactly [`bench_points`]'s).
pub fn bench_points_noisy(n: usize, seed: u64, noise: f64) -> Vec<Point> {
    let mut g = SplitMix::new(seed);
    (0..n)
        .map(|_| {
            if noise > 0.0 && g.uniform() < noise {
                let x = g.range_f64(-1.0, 1.0);
                let y = g.range_f64(-1.0, 1.0);
                let t = g.range_f64(-std::f64::consts::PI, std::f64::consts::PI);
                return [x, y, t];
            }
            let u = g.uniform();
            let mut acc = 0.0;
            let mut c = &BENCH_MIXTURE[BENCH_MIXTURE.len() - 1];
            for m in &BENCH_MIXTURE {
                acc += m.0;
                if u < acc {
                    c = m;
                    break;
                }
            }
            let x = c.1[0] + c.2[0] * g.normal();
            let y = c.1[1] + c.2[1] * g.normal();
            let t = c.1[2] + c.2[2] * g.normal();
            [x, y, t]
        })
        .collect()
}

/// Figures of one dataset size.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DatasetFigure {
    pub n: usize,
    pub runs: usize,
    /// Median seconds for Alg. 1 (10-fold CV over K) plus the final EM on all points.
    pub median_s: f64,
    pub min_s: f64,
    pub k: usize,
    /// Mean held-out log-likelihood per point on 10 000 fresh points.
    pub heldout_mean_ll: f64,
    /// EM fits run (folds × K tried + 1).
    pub fits: usize,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// Trains one dataset of each size `runs` times (data seed 1, test seed 2) with Alg. 1.
pub fn dataset_figures(sizes: &[usize], runs: &[usize]) -> Vec<DatasetFigure> {
    dataset_figures_with(sizes, runs, 0.0, KMethod::ThesisCv, 1)
}

/// [`dataset_figures`] on data with a share `noise` of uniform noise (test points too),
/// K by `method` (with Alg. 1, exactly the thesis's selection and a final fit), the
/// independent EM runs on `threads` threads (the figures other than time do not change).
pub fn dataset_figures_with(
    sizes: &[usize],
    runs: &[usize],
    noise: f64,
    method: KMethod,
    threads: usize,
) -> Vec<DatasetFigure> {
    let params = LearnParams {
        k_method: method,
        ..LearnParams::default()
    }
    .check()
    .expect("default parameters are valid");
    let test = bench_points_noisy(10_000, 2, noise);
    sizes
        .iter()
        .zip(runs)
        .map(|(&n, &r)| {
            let pts = bench_points_noisy(n, 1, noise);
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..r.max(1) {
                let t0 = Instant::now();
                let (sel, fit) = select_and_fit_threads(&pts, &params, 7, threads)
                    .expect("bench data is finite");
                times.push(t0.elapsed().as_secs_f64());
                last = Some((sel, fit));
            }
            let (sel, fit) = last.expect("one run");
            let fits = match method {
                KMethod::ThesisCv => sel.scores.len() * sel.folds + 1,
                KMethod::Bic | KMethod::NoiseBic => sel.scores.len() * params.em_inits,
                KMethod::CvOneSe | KMethod::NoiseCv => {
                    sel.scores.len() * sel.folds + params.em_inits
                }
            };
            DatasetFigure {
                n,
                runs: times.len(),
                median_s: median(times.clone()),
                min_s: times.iter().copied().fold(f64::INFINITY, f64::min),
                k: sel.k,
                heldout_mean_ll: fit.gmm.score(&test) / test.len() as f64,
                fits,
            }
        })
        .collect()
}

/// Peak resident memory of this process (Linux `VmHWM`), in MB.
fn peak_rss_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Runs the learning benchmark and returns its report.
pub fn run(quick: bool) -> anyhow::Result<String> {
    let mut out = String::new();
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    writeln!(
        out,
        "spat bench learn ({}; {threads} hardware threads; medians)",
        if quick { "quick" } else { "full" }
    )?;

    // Datasets.
    let (sizes, runs): (Vec<usize>, Vec<usize>) = if quick {
        (vec![1_000, 10_000], vec![5, 3])
    } else {
        (vec![1_000, 10_000, 100_000], vec![9, 5, 3])
    };
    writeln!(
        out,
        "\nOne dataset, K by 10-fold CV (Alg. 1) + EM on all points, 1 thread:"
    )?;
    writeln!(
        out,
        "  {:>8} {:>5} {:>10} {:>10} {:>3} {:>6} {:>14}",
        "points", "runs", "median", "min", "K", "fits", "held-out LL/pt"
    )?;
    for f in dataset_figures(&sizes, &runs) {
        writeln!(
            out,
            "  {:>8} {:>5} {:>9.1}ms {:>9.1}ms {:>3} {:>6} {:>14.4}",
            f.n,
            f.runs,
            f.median_s * 1e3,
            f.min_s * 1e3,
            f.k,
            f.fits,
            f.heldout_mean_ll
        )?;
    }

    // Noisy datasets: Alg. 1 against the noise-aware default.
    let (nsizes, nruns): (Vec<usize>, Vec<usize>) = if quick {
        (vec![10_000], vec![3])
    } else {
        (vec![10_000, 100_000], vec![5, 3])
    };
    writeln!(
        out,
        "\nOne dataset with 30 % uniform noise (held-out points noisy too); EM runs on 1 or 2 threads:"
    )?;
    writeln!(
        out,
        "  {:>8} {:>10} {:>7} {:>5} {:>10} {:>10} {:>3} {:>6} {:>14}",
        "points", "K method", "threads", "runs", "median", "min", "K", "fits", "held-out LL/pt"
    )?;
    for (method, threads) in [
        (KMethod::ThesisCv, 1),
        (KMethod::ThesisCv, 2),
        (KMethod::NoiseBic, 1),
        (KMethod::NoiseBic, 2),
    ] {
        for f in dataset_figures_with(&nsizes, &nruns, 0.3, method, threads) {
            writeln!(
                out,
                "  {:>8} {:>10} {:>7} {:>5} {:>9.1}ms {:>9.1}ms {:>3} {:>6} {:>14.4}",
                f.n,
                method.name(),
                format!("{threads} thr"),
                f.runs,
                f.median_s * 1e3,
                f.min_s * 1e3,
                f.k,
                f.fits,
                f.heldout_mean_ll
            )?;
        }
    }

    // π of one cluster (exact, all pairs).
    for n in if quick {
        vec![1_000usize, 10_000]
    } else {
        vec![1_000, 10_000, 30_000]
    } {
        let pts = bench_points(n, 3);
        let t0 = Instant::now();
        let pi = spat_core::learn::ranking::cluster_pi(&pts, n).unwrap_or(f64::NAN);
        writeln!(
            out,
            "  π of one {n}-point cluster (all {} pairs): {:.1} ms (π = {pi:.4})",
            n * (n - 1) / 2,
            t0.elapsed().as_secs_f64() * 1e3
        )?;
    }

    // The napkin task end to end.
    let world = demo::household();
    let layouts: BTreeMap<i64, Layout> = world
        .configurations
        .iter()
        .cloned()
        .enumerate()
        .map(|(i, l)| (i as i64, l))
        .collect();
    let ps = demo::generate(&world, "napkin", 180, 0.25, 1)?;
    writeln!(
        out,
        "\nNapkin task, {} placements → datasets → K/EM/π/ψ/Φ → greedy + optimal plans:",
        ps.len()
    )?;
    let reps = if quick { 5 } else { 15 };
    for th in [1usize, 2] {
        let mut times = Vec::new();
        let mut models = 0;
        for _ in 0..reps {
            let t0 = Instant::now();
            let t = train_with_threads(&ps, &layouts, &LearnParams::default(), th)?;
            times.push(t0.elapsed().as_secs_f64());
            models = t.models.len();
        }
        writeln!(
            out,
            "  {th} thread(s): median {:.1} ms over {reps} runs ({models} models)",
            median(times) * 1e3
        )?;
    }

    // Planners.
    writeln!(
        out,
        "\nOptimal planner (exact subset DP; Dijkstra on the petgraph subset graph ≤ 16 items):"
    )?;
    for n in [10usize, 15, 20] {
        let (models, items) = synthetic::random_models(n, n as u64);
        let reps = if n == 20 { 3 } else { 5 };
        let mut times = Vec::new();
        let mut cost = 0.0;
        for _ in 0..reps {
            let t0 = Instant::now();
            let p = optimal_plan(&models, &items, &PlanOptions::default())?;
            times.push(t0.elapsed().as_secs_f64());
            cost = p.cost;
        }
        let dp_mb = ((1usize << n) * (8 + 4)) as f64 / 1e6;
        let mut line = format!(
            "  {n:>2} items, {:>3} models: DP median {:>8.2} ms (cost {cost:.4}; state tables {dp_mb:.1} MB)",
            models.len(),
            median(times) * 1e3
        );
        if n <= 15 {
            let t0 = Instant::now();
            let d = optimal_cost_dijkstra(&models, &items, &PlanOptions::default())?;
            write!(
                line,
                "; Dijkstra {:.1} ms (cost {:.4})",
                t0.elapsed().as_secs_f64() * 1e3,
                d.unwrap_or(f64::NAN)
            )?;
        }
        writeln!(out, "{line}")?;
    }
    if let Some(mb) = peak_rss_mb() {
        writeln!(
            out,
            "  peak resident memory of the whole benchmark process: {mb:.0} MB"
        )?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_is_the_documented_one() {
        // First values of SplitMix64 from seed 1, as bench/sklearn_compare.py computes them.
        let mut g = SplitMix::new(1);
        assert_eq!(g.next_u64(), 0x910A_2DEC_8902_5CC1);
        let p = bench_points(3, 1);
        assert!(p.iter().flatten().all(|v| v.is_finite()));
    }

    /// Prints `SPAT_JSON <figures>` for `bench/sklearn_compare.py`; sizes from
    /// `SPAT_BENCH_SIZES` (comma-separated) and runs from `SPAT_BENCH_RUNS`.
    #[test]
    #[ignore = "benchmark; run with --release --ignored --nocapture"]
    fn json_figures() {
        let sizes: Vec<usize> = std::env::var("SPAT_BENCH_SIZES")
            .unwrap_or_else(|_| "1000,10000".into())
            .split(',')
            .filter_map(|s| s.trim().parse().ok())
            .collect();
        let runs: usize = std::env::var("SPAT_BENCH_RUNS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(3);
        let noise: f64 = std::env::var("SPAT_BENCH_NOISE")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.0);
        let method: KMethod = std::env::var("SPAT_BENCH_METHOD")
            .ok()
            .and_then(|s| serde_json::from_value(serde_json::Value::String(s)).ok())
            .unwrap_or(KMethod::ThesisCv);
        let threads: usize = std::env::var("SPAT_BENCH_THREADS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1);
        let figs = dataset_figures_with(&sizes, &vec![runs; sizes.len()], noise, method, threads);
        println!("SPAT_JSON {}", serde_json::to_string(&figs).unwrap());
    }

    #[test]
    #[ignore = "benchmark; run with --release --ignored --nocapture"]
    fn print_bench() {
        let quick = std::env::var("SPAT_BENCH_FULL").is_err();
        println!("{}", run(quick).unwrap());
    }
}
