//! EM for [`super::Gmm`] (thesis §2.4, Eqs. 2.5–2.9): k-means++ seeding, then fused
//! E/M passes until the mean per-point log-likelihood settles.

use super::simd::{self, Soa};
use super::{
    Background, Compiled, Component, EmSettings, FitReport, Gmm, GmmError, GmmFit, Point,
    check_points, diff, dist2,
};
use crate::geometry::wrap_angle;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

/// Greedy k-means++ seeding (Arthur & Vassilvitskii; `2 + ⌊ln k⌋` local trials as in
/// scikit-learn) with the wrapped distance. Returns the indices of the seeds.
pub fn kmeans_pp(points: &[Point], k: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<usize> {
    kmeans_pp_soa(&Soa::new(points), k, rng)
}

/// [`kmeans_pp`] over points already in columns (the distances are vectorised; sums run
/// in point order, so the seeds are those of the scalar algorithm).
fn kmeans_pp_soa(soa: &Soa, k: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<usize> {
    let n = soa.n;
    let at = |i: usize| [soa.x[i], soa.y[i], soa.t[i]];
    let trials = 2 + (k as f64).ln().floor() as usize;
    let first = rng.random_range(0..n);
    let mut centers = vec![first];
    let mut closest = vec![0.0; soa.x.len()];
    simd::dist2_all(soa, &at(first), &mut closest);
    let mut pot: f64 = closest[..n].iter().sum();
    let mut cand_d = vec![0.0; soa.x.len()];
    let mut best_d = vec![0.0; soa.x.len()];
    while centers.len() < k {
        let mut best: Option<(usize, f64)> = None;
        for _ in 0..trials {
            let c = if pot > 0.0 {
                let mut r = rng.random::<f64>() * pot;
                let mut idx = n - 1;
                for (i, d) in closest[..n].iter().enumerate() {
                    r -= d;
                    if r < 0.0 {
                        idx = i;
                        break;
                    }
                }
                idx
            } else {
                rng.random_range(0..n)
            };
            let p = simd::min_dist2(soa, &at(c), &closest, &mut cand_d);
            if best.is_none_or(|(_, bp)| p < bp) {
                best = Some((c, p));
                std::mem::swap(&mut best_d, &mut cand_d);
            }
        }
        let (c, p) = best.expect("at least one trial");
        centers.push(c);
        closest.copy_from_slice(&best_d);
        pot = p;
    }
    centers
}

/// Sufficient statistics of one component about a reference point (its current mean).
#[derive(Debug, Clone, Copy, Default)]
struct Stats {
    s0: f64,
    s1: [f64; 3],
    /// xx, xy, xθ, yy, yθ, θθ
    s2: [f64; 6],
}

impl Stats {
    fn from_lanes(l: &simd::LaneStats) -> Stats {
        let (s0, s1, s2) = l.reduce();
        Stats { s0, s1, s2 }
    }

    #[inline(always)]
    fn add(&mut self, r: f64, d: &Point) {
        self.s0 += r;
        let rd0 = r * d[0];
        let rd1 = r * d[1];
        let rd2 = r * d[2];
        self.s1[0] += rd0;
        self.s1[1] += rd1;
        self.s1[2] += rd2;
        self.s2[0] += rd0 * d[0];
        self.s2[1] += rd0 * d[1];
        self.s2[2] += rd0 * d[2];
        self.s2[3] += rd1 * d[1];
        self.s2[4] += rd1 * d[2];
        self.s2[5] += rd2 * d[2];
    }
}

/// M-step (Eqs. 2.7–2.9) from statistics gathered about `reference` means.
fn m_step(stats: &[Stats], reference: &[Point], n: usize, reg: f64) -> Vec<Component> {
    let eps = 10.0 * f64::EPSILON;
    stats
        .iter()
        .zip(reference)
        .map(|(s, r)| {
            let nk = s.s0 + eps;
            let m = [s.s1[0] / nk, s.s1[1] / nk, s.s1[2] / nk];
            let c = |v: f64, a: usize, b: usize| v / nk - m[a] * m[b];
            let xx = c(s.s2[0], 0, 0).max(0.0) + reg;
            let xy = c(s.s2[1], 0, 1);
            let xt = c(s.s2[2], 0, 2);
            let yy = c(s.s2[3], 1, 1).max(0.0) + reg;
            let yt = c(s.s2[4], 1, 2);
            let tt = c(s.s2[5], 2, 2).max(0.0) + reg;
            Component {
                weight: nk / (n as f64 + eps * stats.len() as f64),
                mean: [r[0] + m[0], r[1] + m[1], wrap_angle(r[2] + m[2])],
                covariance: [[xx, xy, xt], [xy, yy, yt], [xt, yt, tt]],
            }
        })
        .collect()
}

/// Points sampled as neighbours by [`dense_half`].
const DENSITY_SAMPLE: usize = 256;

/// Indices of the points whose distance to their `DENSITY_RANK`-th nearest neighbour
/// among a random sample is at most the median: the denser half (uniform noise is
/// sparse, clusters are dense). O(n · 256), vectorised.
fn dense_half(points: &[Point], soa: &Soa, rng: &mut Xoshiro256PlusPlus) -> Vec<usize> {
    let n = points.len();
    if n <= 2 * simd::DENSITY_RANK {
        return (0..n).collect();
    }
    let sample: Vec<Point> = (0..DENSITY_SAMPLE.min(n))
        .map(|_| points[rng.random_range(0..n)])
        .collect();
    // Rank 0 is usually the point itself (distance 0) when it was sampled.
    let mut radius = vec![0.0; soa.x.len()];
    simd::rank_dist2(soa, &sample, &mut radius);
    radius.truncate(n);
    let mut sorted = radius.clone();
    let (_, median, _) = sorted.select_nth_unstable_by(n / 2, f64::total_cmp);
    let median = *median;
    (0..n).filter(|&i| radius[i] <= median).collect()
}

/// Background weight at the start of a noise-aware EM run.
const BACKGROUND_START: f64 = 0.1;
/// Smallest background weight (keeps its logarithm finite).
const BACKGROUND_FLOOR: f64 = 1e-12;

fn compile(components: &[Component]) -> Result<Vec<Compiled>, GmmError> {
    components
        .iter()
        .enumerate()
        .map(|(i, c)| Compiled::new(c, i))
        .collect()
}

/// Fits a `k`-component mixture by EM, seeded deterministically by `seed`.
pub fn fit(
    points: &[Point],
    k: usize,
    settings: &EmSettings,
    seed: u64,
) -> Result<GmmFit, GmmError> {
    fit_with_background(points, k, settings, seed, None)
}

/// [`fit`] with, when `background` is the log of a constant density, a uniform background
/// component beside the `k` Gaussians (its weight is learned, starting from 0.1). `None`
/// is exactly [`fit`].
pub fn fit_with_background(
    points: &[Point],
    k: usize,
    settings: &EmSettings,
    seed: u64,
    background: Option<f64>,
) -> Result<GmmFit, GmmError> {
    check_points(points, k)?;
    let data = FitData::new(points, background.is_some(), seed);
    fit_prepared(&data, k, settings, seed, background)
}

/// A dataset prepared once for many EM runs (every K and start of a K search): the points
/// in columns and, for noise-aware fits, the denser half of them in which k-means++
/// places its seeds.
#[derive(Debug, Clone)]
pub struct FitData {
    points: Vec<Point>,
    soa: Soa,
    /// The denser half (its points and their columns), when prepared for a background.
    dense: Option<(Vec<Point>, Soa)>,
}

impl FitData {
    /// Prepares `points`; with `for_background`, also their denser half (its random
    /// neighbour sample drawn from `seed`).
    pub fn new(points: &[Point], for_background: bool, seed: u64) -> FitData {
        FitData::owned(points.to_vec(), for_background, seed)
    }

    /// [`FitData::new`] taking the points by value.
    pub fn owned(points: Vec<Point>, for_background: bool, seed: u64) -> FitData {
        let soa = Soa::new(&points);
        let dense = for_background.then(|| {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            let pool: Vec<Point> = dense_half(&points, &soa, &mut rng)
                .into_iter()
                .map(|i| points[i])
                .collect();
            let cols = Soa::new(&pool);
            (pool, cols)
        });
        FitData { points, soa, dense }
    }

    pub fn points(&self) -> &[Point] {
        &self.points
    }
}

/// EM on prepared data (see [`fit_with_background`]); k-means++ is seeded by `seed`.
pub fn fit_prepared(
    data: &FitData,
    k: usize,
    settings: &EmSettings,
    seed: u64,
    background: Option<f64>,
) -> Result<GmmFit, GmmError> {
    let points = &data.points[..];
    check_points(points, k)?;
    let n = points.len();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    // With a background, seeds among the denser half of the points, so they do not land
    // on noise.
    let centers: Vec<Point> = match (&data.dense, background) {
        (Some((pool, cols)), Some(_)) if pool.len() >= k => kmeans_pp_soa(cols, k, &mut rng)
            .into_iter()
            .map(|i| pool[i])
            .collect(),
        _ => kmeans_pp_soa(&data.soa, k, &mut rng)
            .into_iter()
            .map(|i| points[i])
            .collect(),
    };
    // Hard assignment to the nearest seed gives the first parameters.
    let mut stats = vec![Stats::default(); k];
    for p in points {
        let mut best = 0;
        let mut bd = f64::INFINITY;
        for (j, c) in centers.iter().enumerate() {
            let d = dist2(p, c);
            if d < bd {
                bd = d;
                best = j;
            }
        }
        stats[best].add(1.0, &diff(p, &centers[best]));
    }
    let mut components = m_step(&stats, &centers, n, settings.reg_covar);
    let mut w0 = BACKGROUND_START;
    if background.is_some() {
        for c in &mut components {
            c.weight *= 1.0 - w0;
        }
    }
    let mut compiled = compile(&components)?;
    let mut scratch = simd::Scratch::default();
    let mut history = Vec::new();
    let mut converged = false;
    let mut iterations = 0;
    let mut prev = f64::NEG_INFINITY;
    for it in 1..=settings.max_iter {
        iterations = it;
        let lbg = match background {
            Some(ld) => w0.ln() + ld,
            None => f64::NEG_INFINITY,
        };
        let (total, r0) = simd::pass(&data.soa, &compiled, lbg, &mut scratch);
        if background.is_some() {
            w0 = (r0 / n as f64).max(BACKGROUND_FLOOR);
        }
        let ll = total / n as f64;
        history.push(ll);
        for (st, lanes) in stats.iter_mut().zip(&scratch.acc) {
            *st = Stats::from_lanes(lanes);
        }
        let means: Vec<Point> = components.iter().map(|c| c.mean).collect();
        components = m_step(&stats, &means, n, settings.reg_covar);
        compiled = compile(&components)?;
        if (ll - prev).abs() < settings.tol {
            converged = true;
            break;
        }
        prev = ll;
    }
    let gmm = Gmm {
        components,
        background: background.map(|log_density| Background {
            weight: w0,
            log_density,
        }),
        compiled,
    };
    let log_likelihood = gmm.score_soa(&data.soa);
    history.push(log_likelihood / n as f64);
    Ok(GmmFit {
        gmm,
        report: FitReport {
            k,
            n,
            iterations,
            converged,
            log_likelihood,
            history,
        },
    })
}
