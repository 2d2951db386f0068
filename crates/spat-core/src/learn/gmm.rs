//! Gaussian mixture models by EM (thesis §2.4, Eqs. 2.4–2.9; SPEC §3).
//!
//! Points are `(x, y, θ)`. Covariances are full 3×3 (nalgebra fixed-size matrices, Cholesky
//! factors of the covariance), responsibilities are computed in log space (log-sum-exp) and
//! a ridge `reg_covar` is added to every covariance diagonal. θ is circular: every
//! difference to a mean is `wrap(θ − μ_θ)`, and the M-step mean of θ is the intrinsic
//! (Fréchet) circular mean `μ_θ ← wrap(μ_θ + Σ τ·wrap(θ − μ_θ) / Σ τ)`, which maximises the
//! expected log-likelihood of the wrapped-difference Gaussian, keeps EM monotone, and equals
//! the thesis's linear mean for every cluster that does not straddle ±π.
//!
//! Initialisation is greedy k-means++ (as scikit-learn's `init_params="k-means++"`), then a
//! hard assignment to the nearest seed gives the first parameters. EM stops when the mean
//! per-point log-likelihood changes by less than `tol` or after `max_iter` iterations; not
//! converging is reported, not an error. E- and M-steps share one pass over the data.
//!
//! Degenerate inputs never produce NaN or a panic: they give a result (all points equal:
//! one tight component) or a typed [`GmmError`].

use crate::geometry::wrap_angle;
use nalgebra::{Matrix3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use thiserror::Error;
use utoipa::ToSchema;

/// One point `(x, y, θ)`.
pub type Point = [f64; 3];

/// Errors of EM on degenerate inputs.
#[derive(Debug, Clone, PartialEq, Error, Serialize, Deserialize, ToSchema)]
pub enum GmmError {
    #[error("no points to fit")]
    Empty,
    #[error("point {index} is not finite")]
    NonFinite { index: usize },
    #[error("K = {k} components cannot be fitted to {n} points")]
    TooFewPoints { n: usize, k: usize },
    #[error("K must be at least 1")]
    ZeroComponents,
    #[error("covariance of component {component} is not positive definite (raise reg_covar)")]
    SingularCovariance { component: usize },
}

/// EM settings (a subset of [`super::LearnParams`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmSettings {
    pub reg_covar: f64,
    pub tol: f64,
    pub max_iter: usize,
}

impl Default for EmSettings {
    fn default() -> Self {
        EmSettings {
            reg_covar: 1e-6,
            tol: 1e-3,
            max_iter: 100,
        }
    }
}

/// One Gaussian component: prior weight, mean `(x, y, θ)`, full covariance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Component {
    pub weight: f64,
    pub mean: [f64; 3],
    pub covariance: [[f64; 3]; 3],
}

/// Convergence report of one EM run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct FitReport {
    pub k: usize,
    pub n: usize,
    /// EM iterations run (each one E- and one M-step).
    pub iterations: usize,
    /// True when the change of the mean log-likelihood fell below `tol`.
    pub converged: bool,
    /// Total log-likelihood of the fitted points under the final parameters.
    pub log_likelihood: f64,
    /// Mean per-point log-likelihood before each M-step, then under the final parameters.
    pub history: Vec<f64>,
}

/// A fitted mixture, with the factors needed to evaluate it quickly.
#[derive(Debug, Clone)]
pub struct Gmm {
    pub components: Vec<Component>,
    compiled: Vec<Compiled>,
}

/// `log w − ½(3 log 2π + log|Σ|)`, mean, and the inverse Cholesky factor `L⁻¹`
/// (lower triangle, row-major: a00, a10, a11, a20, a21, a22).
#[derive(Debug, Clone, Copy)]
struct Compiled {
    log_norm: f64,
    mean: Point,
    linv: [f64; 6],
}

#[inline(always)]
fn diff(x: &Point, m: &Point) -> Point {
    [x[0] - m[0], x[1] - m[1], wrap_fast(x[2] - m[2])]
}

/// Wraps a difference of two wrapped angles (in (−2π, 2π)) to (−π, π].
#[inline(always)]
fn wrap_fast(d: f64) -> f64 {
    if d > PI {
        d - 2.0 * PI
    } else if d <= -PI {
        d + 2.0 * PI
    } else {
        d
    }
}

/// Squared distance over (x, y, θ) with the wrapped angular difference.
#[inline(always)]
pub fn dist2(a: &Point, b: &Point) -> f64 {
    let d = diff(a, b);
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}

impl Compiled {
    fn new(c: &Component, index: usize) -> Result<Compiled, GmmError> {
        let m = Matrix3::from_fn(|i, j| c.covariance[i][j]);
        let chol = m
            .cholesky()
            .ok_or(GmmError::SingularCovariance { component: index })?;
        let l = chol.l();
        let inv = l
            .solve_lower_triangular(&Matrix3::identity())
            .ok_or(GmmError::SingularCovariance { component: index })?;
        let logdet = 2.0 * (l[(0, 0)].ln() + l[(1, 1)].ln() + l[(2, 2)].ln());
        let log_norm = c.weight.ln() - 0.5 * (3.0 * (2.0 * PI).ln() + logdet);
        if !log_norm.is_finite() || inv.iter().any(|v| !v.is_finite()) {
            return Err(GmmError::SingularCovariance { component: index });
        }
        Ok(Compiled {
            log_norm,
            mean: c.mean,
            linv: [
                inv[(0, 0)],
                inv[(1, 0)],
                inv[(1, 1)],
                inv[(2, 0)],
                inv[(2, 1)],
                inv[(2, 2)],
            ],
        })
    }

    /// `log w + log N(x; μ, Σ)`, and the wrapped difference `x − μ`.
    #[inline(always)]
    fn log_prob(&self, x: &Point) -> (f64, Point) {
        let d = diff(x, &self.mean);
        let a = &self.linv;
        let z0 = a[0] * d[0];
        let z1 = a[1] * d[0] + a[2] * d[1];
        let z2 = a[3] * d[0] + a[4] * d[1] + a[5] * d[2];
        (self.log_norm - 0.5 * (z0 * z0 + z1 * z1 + z2 * z2), d)
    }
}

impl Gmm {
    /// Builds a mixture from components (weights need not be normalised).
    pub fn new(components: Vec<Component>) -> Result<Gmm, GmmError> {
        if components.is_empty() {
            return Err(GmmError::ZeroComponents);
        }
        let total: f64 = components.iter().map(|c| c.weight).sum();
        let mut components = components;
        for c in &mut components {
            c.weight /= total;
        }
        let compiled = components
            .iter()
            .enumerate()
            .map(|(i, c)| Compiled::new(c, i))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Gmm {
            components,
            compiled,
        })
    }

    pub fn k(&self) -> usize {
        self.components.len()
    }

    /// `log P(x | Θ)` (Eq. 2.4), by log-sum-exp.
    pub fn log_density(&self, x: &Point) -> f64 {
        let mut m = f64::NEG_INFINITY;
        let mut ls = [0.0f64; 16];
        let k = self.compiled.len();
        let mut big = Vec::new();
        let ls: &mut [f64] = if k <= 16 {
            &mut ls[..k]
        } else {
            big.resize(k, 0.0);
            &mut big
        };
        for (c, l) in self.compiled.iter().zip(ls.iter_mut()) {
            *l = c.log_prob(x).0;
            m = m.max(*l);
        }
        if !m.is_finite() {
            return m;
        }
        m + ls.iter().map(|l| (l - m).exp()).sum::<f64>().ln()
    }

    /// Summed log-likelihood of `points`.
    pub fn score(&self, points: &[Point]) -> f64 {
        points.iter().map(|p| self.log_density(p)).sum()
    }

    /// `log N(x; μ_k, Σ_k)` of one component (without its weight).
    pub fn component_log_density(&self, k: usize, x: &Point) -> f64 {
        let c = &self.compiled[k];
        c.log_prob(x).0 - self.components[k].weight.ln()
    }

    /// Hard cluster of every point: the most responsible component (ties: lowest index).
    pub fn labels(&self, points: &[Point]) -> Vec<usize> {
        points
            .iter()
            .map(|p| {
                let mut best = 0;
                let mut bl = f64::NEG_INFINITY;
                for (k, c) in self.compiled.iter().enumerate() {
                    let l = c.log_prob(p).0;
                    if l > bl {
                        bl = l;
                        best = k;
                    }
                }
                best
            })
            .collect()
    }
}

/// Result of [`fit`].
#[derive(Debug, Clone)]
pub struct GmmFit {
    pub gmm: Gmm,
    pub report: FitReport,
}

/// Checks points for EM with `k` components.
pub fn check_points(points: &[Point], k: usize) -> Result<(), GmmError> {
    if k == 0 {
        return Err(GmmError::ZeroComponents);
    }
    if points.is_empty() {
        return Err(GmmError::Empty);
    }
    if let Some(index) = points.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
        return Err(GmmError::NonFinite { index });
    }
    if k > points.len() {
        return Err(GmmError::TooFewPoints { n: points.len(), k });
    }
    Ok(())
}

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
    check_points(points, k)?;
    let n = points.len();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let centers: Vec<Point> = kmeans_pp(points, k, &mut rng)
        .into_iter()
        .map(|i| points[i])
        .collect();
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
    let mut compiled = compile(&components)?;
    let mut ls = vec![0.0; k];
    let mut ds = vec![[0.0; 3]; k];
    let mut history = Vec::new();
    let mut converged = false;
    let mut iterations = 0;
    let mut prev = f64::NEG_INFINITY;
    for it in 1..=settings.max_iter {
        iterations = it;
        let ll = pass(points, &compiled, &mut stats, &mut ls, &mut ds) / n as f64;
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

/// Draws a pose-like point from `N(mean, Σ)` with θ wrapped.
pub fn sample_gaussian(
    mean: &[f64; 3],
    cov: &[[f64; 3]; 3],
    rng: &mut Xoshiro256PlusPlus,
) -> Option<Point> {
    let m = Matrix3::from_fn(|i, j| cov[i][j]);
    let l = m.cholesky()?.l();
    let z = Vector3::new(std_normal(rng), std_normal(rng), std_normal(rng));
    let v = l * z;
    Some([mean[0] + v[0], mean[1] + v[1], wrap_angle(mean[2] + v[2])])
}

/// A standard normal variate (Box–Muller; no extra dependency on distribution types).
pub fn std_normal(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_mixture(comps: &[(f64, Point, [f64; 3])], n: usize, seed: u64) -> Vec<Point> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let total: f64 = comps.iter().map(|c| c.0).sum();
        (0..n)
            .map(|_| {
                let mut r = rng.random::<f64>() * total;
                let mut c = &comps[0];
                for cc in comps {
                    r -= cc.0;
                    if r < 0.0 {
                        c = cc;
                        break;
                    }
                }
                [
                    c.1[0] + c.2[0] * std_normal(&mut rng),
                    c.1[1] + c.2[1] * std_normal(&mut rng),
                    wrap_angle(c.1[2] + c.2[2] * std_normal(&mut rng)),
                ]
            })
            .collect()
    }

    #[test]
    fn log_likelihood_never_decreases() {
        for seed in 0..5 {
            let pts = sample_mixture(
                &[
                    (1.0, [0.0, 0.0, 0.0], [0.3, 0.2, 0.1]),
                    (1.0, [2.0, 1.0, 1.0], [0.2, 0.4, 0.3]),
                    (0.5, [-1.0, 2.0, -2.0], [0.1, 0.1, 0.2]),
                ],
                600,
                seed,
            );
            for k in 1..=5 {
                let f = fit(
                    &pts,
                    k,
                    &EmSettings {
                        tol: 0.0,
                        max_iter: 60,
                        ..Default::default()
                    },
                    seed,
                )
                .unwrap();
                for w in f.report.history.windows(2) {
                    assert!(
                        w[1] >= w[0] - 1e-9,
                        "k={k} seed={seed}: {} then {}",
                        w[0],
                        w[1]
                    );
                }
            }
        }
    }

    #[test]
    fn recovers_known_mixture() {
        let pts = sample_mixture(
            &[
                (2.0, [0.0, 0.0, 0.5], [0.1, 0.2, 0.05]),
                (1.0, [3.0, -2.0, -1.0], [0.3, 0.1, 0.1]),
            ],
            3000,
            7,
        );
        let f = fit(&pts, 2, &EmSettings::default(), 1).unwrap();
        let mut cs = f.gmm.components.clone();
        cs.sort_by(|a, b| a.mean[0].total_cmp(&b.mean[0]));
        let a = &cs[0];
        let b = &cs[1];
        assert!((a.weight - 2.0 / 3.0).abs() < 0.03, "{a:?}");
        assert!(a.mean[0].abs() < 0.02 && a.mean[1].abs() < 0.03 && (a.mean[2] - 0.5).abs() < 0.01);
        assert!(
            (b.mean[0] - 3.0).abs() < 0.05
                && (b.mean[1] + 2.0).abs() < 0.02
                && (b.mean[2] + 1.0).abs() < 0.02
        );
        assert!(
            (a.covariance[0][0] - 0.01).abs() < 0.002 && (a.covariance[1][1] - 0.04).abs() < 0.006
        );
        assert!((a.covariance[2][2] - 0.0025).abs() < 0.0005 && a.covariance[0][1].abs() < 0.003);
        assert!(
            (b.covariance[0][0] - 0.09).abs() < 0.015 && (b.covariance[2][2] - 0.01).abs() < 0.002
        );
    }

    #[test]
    fn cluster_straddling_pi_is_one_cluster() {
        // θ around π: half the points are near +π, half near −π.
        let pts = sample_mixture(&[(1.0, [1.0, 1.0, PI], [0.05, 0.05, 0.1])], 400, 3);
        assert!(pts.iter().any(|p| p[2] < 0.0) && pts.iter().any(|p| p[2] > 0.0));
        let f = fit(&pts, 1, &EmSettings::default(), 0).unwrap();
        let c = &f.gmm.components[0];
        assert!(
            wrap_angle(c.mean[2] - PI).abs() < 0.02,
            "mean θ {}",
            c.mean[2]
        );
        assert!(
            (c.covariance[2][2] - 0.01).abs() < 0.003,
            "var θ {}",
            c.covariance[2][2]
        );
        // With K selection the straddling cluster is not split in two.
        let sel =
            crate::learn::kfold::select_k(&pts, &crate::learn::LearnParams::default(), 5).unwrap();
        assert_eq!(sel.k, 1, "{sel:?}");
    }

    #[test]
    fn degenerate_inputs() {
        let s = EmSettings::default();
        assert_eq!(fit(&[], 1, &s, 0).unwrap_err(), GmmError::Empty);
        assert_eq!(
            fit(&[[0.0, 0.0, 0.0]], 2, &s, 0).unwrap_err(),
            GmmError::TooFewPoints { n: 1, k: 2 }
        );
        assert_eq!(
            fit(&[[0.0, f64::NAN, 0.0]], 1, &s, 0).unwrap_err(),
            GmmError::NonFinite { index: 0 }
        );
        assert_eq!(
            fit(&[[0.0; 3]], 0, &s, 0).unwrap_err(),
            GmmError::ZeroComponents
        );
        // One point, two points, all equal, collinear: results, all finite.
        let one = fit(&[[1.0, 2.0, 3.0]], 1, &s, 0).unwrap();
        let two = fit(&[[1.0, 2.0, 3.0], [2.0, 2.0, 3.0]], 2, &s, 0).unwrap();
        let same = fit(&vec![[0.5, 0.5, 0.5]; 20], 3, &s, 0).unwrap();
        let line: Vec<Point> = (0..30)
            .map(|i| [i as f64 * 0.1, i as f64 * 0.2, 0.0])
            .collect();
        let col = fit(&line, 2, &s, 0).unwrap();
        for f in [&one, &two, &same, &col] {
            assert!(f.report.log_likelihood.is_finite());
            for c in &f.gmm.components {
                assert!(c.weight.is_finite() && c.mean.iter().all(|v| v.is_finite()));
                assert!(c.covariance.iter().flatten().all(|v| v.is_finite()));
            }
        }
        // Without a ridge, identical points have a singular covariance: a typed error.
        let no_ridge = EmSettings {
            reg_covar: 0.0,
            ..s
        };
        assert!(matches!(
            fit(&[[0.5, 0.5, 0.5]; 5], 1, &no_ridge, 0),
            Err(GmmError::SingularCovariance { .. })
        ));
    }

    #[test]
    fn deterministic_for_seed() {
        let pts = sample_mixture(&[(1.0, [0.0, 0.0, 0.0], [1.0, 1.0, 1.0])], 200, 1);
        let a = fit(&pts, 3, &EmSettings::default(), 9).unwrap();
        let b = fit(&pts, 3, &EmSettings::default(), 9).unwrap();
        assert_eq!(a.gmm.components, b.gmm.components);
    }
}
