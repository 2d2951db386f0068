//! EM for [`super::Gmm`] (thesis §2.4, Eqs. 2.5–2.9): k-means++ seeding, then fused
//! E/M passes until the mean per-point log-likelihood settles.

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
    let n = points.len();
    let trials = 2 + (k as f64).ln().floor() as usize;
    let first = rng.random_range(0..n);
    let mut centers = vec![first];
    let mut closest: Vec<f64> = points.iter().map(|p| dist2(p, &points[first])).collect();
    let mut pot: f64 = closest.iter().sum();
    let mut cand_d = vec![0.0; n];
    let mut best_d = vec![0.0; n];
    while centers.len() < k {
        let mut best: Option<(usize, f64)> = None;
        for _ in 0..trials {
            let c = if pot > 0.0 {
                let mut r = rng.random::<f64>() * pot;
                let mut idx = n - 1;
                for (i, d) in closest.iter().enumerate() {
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
            let mut p = 0.0;
            for (i, q) in points.iter().enumerate() {
                let d = dist2(q, &points[c]).min(closest[i]);
                cand_d[i] = d;
                p += d;
            }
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

/// One fused E/M pass: returns the total log-likelihood under `compiled` and the
/// statistics of the responsibilities about the current means.
fn pass(
    points: &[Point],
    compiled: &[Compiled],
    stats: &mut [Stats],
    ls: &mut [f64],
    ds: &mut [Point],
) -> f64 {
    for s in stats.iter_mut() {
        *s = Stats::default();
    }
    let mut total = 0.0;
    if compiled.len() == 1 {
        let c = &compiled[0];
        for p in points {
            let (l, d) = c.log_prob(p);
            total += l;
            stats[0].add(1.0, &d);
        }
        return total;
    }
    for p in points {
        let mut m = f64::NEG_INFINITY;
        for ((c, l), d) in compiled.iter().zip(ls.iter_mut()).zip(ds.iter_mut()) {
            let (lp, dd) = c.log_prob(p);
            *l = lp;
            *d = dd;
            if lp > m {
                m = lp;
            }
        }
        // Components more than 36 nats below the best have a relative weight under
        // 2.3e-16 (below f64 resolution of the sum): skip their exp and statistics.
        let mut s = 0.0;
        for l in ls.iter_mut() {
            let d = *l - m;
            *l = if d > -36.0 { d.exp() } else { 0.0 };
            s += *l;
        }
        total += m + s.ln();
        let inv = 1.0 / s;
        for ((st, l), d) in stats.iter_mut().zip(ls.iter()).zip(ds.iter()) {
            if *l > 0.0 {
                st.add(l * inv, d);
            }
        }
    }
    total
}

/// [`pass`] with a uniform background term `lbg = log w₀ + log density`: also returns the
/// background's summed responsibility.
fn pass_background(
    points: &[Point],
    compiled: &[Compiled],
    lbg: f64,
    stats: &mut [Stats],
    ls: &mut [f64],
    ds: &mut [Point],
) -> (f64, f64) {
    for s in stats.iter_mut() {
        *s = Stats::default();
    }
    let mut total = 0.0;
    let mut r0 = 0.0;
    for p in points {
        let mut m = lbg;
        for ((c, l), d) in compiled.iter().zip(ls.iter_mut()).zip(ds.iter_mut()) {
            let (lp, dd) = c.log_prob(p);
            *l = lp;
            *d = dd;
            if lp > m {
                m = lp;
            }
        }
        let b = if lbg - m > -36.0 {
            (lbg - m).exp()
        } else {
            0.0
        };
        let mut s = b;
        for l in ls.iter_mut() {
            let d = *l - m;
            *l = if d > -36.0 { d.exp() } else { 0.0 };
            s += *l;
        }
        total += m + s.ln();
        let inv = 1.0 / s;
        r0 += b * inv;
        for ((st, l), d) in stats.iter_mut().zip(ls.iter()).zip(ds.iter()) {
            if *l > 0.0 {
                st.add(l * inv, d);
            }
        }
    }
    (total, r0)
}

/// Points sampled as neighbours by [`dense_half`].
const DENSITY_SAMPLE: usize = 256;
/// Neighbour rank whose distance measures density in [`dense_half`].
const DENSITY_RANK: usize = 4;

/// Indices of the points whose distance to their `DENSITY_RANK`-th nearest neighbour
/// among a random sample is at most the median: the denser half (uniform noise is
/// sparse, clusters are dense). O(n · 256).
fn dense_half(points: &[Point], rng: &mut Xoshiro256PlusPlus) -> Vec<usize> {
    let n = points.len();
    if n <= 2 * DENSITY_RANK {
        return (0..n).collect();
    }
    let sample: Vec<Point> = (0..DENSITY_SAMPLE.min(n))
        .map(|_| points[rng.random_range(0..n)])
        .collect();
    let mut near = [f64::INFINITY; DENSITY_RANK + 1];
    let radius: Vec<f64> = points
        .iter()
        .map(|p| {
            near.fill(f64::INFINITY);
            for q in &sample {
                let d = dist2(p, q);
                if d < near[DENSITY_RANK] {
                    // Insertion into the sorted list of the smallest distances.
                    let mut j = DENSITY_RANK;
                    while j > 0 && near[j - 1] > d {
                        near[j] = near[j - 1];
                        j -= 1;
                    }
                    near[j] = d;
                }
            }
            // Rank 0 is usually the point itself (distance 0) when it was sampled.
            near[DENSITY_RANK]
        })
        .collect();
    let mut sorted = radius.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[n / 2];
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
    let n = points.len();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let centers: Vec<Point> = match background {
        None => kmeans_pp(points, k, &mut rng)
            .into_iter()
            .map(|i| points[i])
            .collect(),
        Some(_) => {
            // Seeds among the denser half of the points, so they do not land on noise.
            let dense = dense_half(points, &mut rng);
            let pool: Vec<Point> = if dense.len() >= k {
                dense.iter().map(|&i| points[i]).collect()
            } else {
                points.to_vec()
            };
            kmeans_pp(&pool, k, &mut rng)
                .into_iter()
                .map(|i| pool[i])
                .collect()
        }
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
    let mut ls = vec![0.0; k];
    let mut ds = vec![[0.0; 3]; k];
    let mut history = Vec::new();
    let mut converged = false;
    let mut iterations = 0;
    let mut prev = f64::NEG_INFINITY;
    for it in 1..=settings.max_iter {
        iterations = it;
        let ll = match background {
            None => pass(points, &compiled, &mut stats, &mut ls, &mut ds),
            Some(ld) => {
                let (total, r0) = pass_background(
                    points,
                    &compiled,
                    w0.ln() + ld,
                    &mut stats,
                    &mut ls,
                    &mut ds,
                );
                w0 = (r0 / n as f64).max(BACKGROUND_FLOOR);
                total
            }
        } / n as f64;
        history.push(ll);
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
    let log_likelihood = gmm.score(points);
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
