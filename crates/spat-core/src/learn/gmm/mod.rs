//! Gaussian mixture models by EM (thesis §2.4, Eqs. 2.4–2.9; EM details in `docs/thesis-map.md`).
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
use crate::rng::std_normal;
use nalgebra::{Matrix3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use thiserror::Error;
use utoipa::ToSchema;

mod em;
mod simd;
#[cfg(test)]
mod tests;

pub use em::{FitData, fit, fit_prepared, fit_with_background, kmeans_pp};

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

/// A uniform background component of a noise-aware mixture: weight and the log of its
/// constant density (`docs/thesis-map.md`, K methods).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Background {
    pub weight: f64,
    pub log_density: f64,
}

impl Background {
    /// `log w + log density`, the background's term of the mixture.
    #[inline(always)]
    fn log_term(&self) -> f64 {
        self.weight.ln() + self.log_density
    }
}

/// A fitted mixture, with the factors needed to evaluate it quickly. With a
/// [`Background`], the Gaussian weights and the background weight sum to 1.
#[derive(Debug, Clone)]
pub struct Gmm {
    pub components: Vec<Component>,
    pub background: Option<Background>,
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
            background: None,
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
        let bg = self.background.map(|b| b.log_term());
        if let Some(b) = bg {
            m = m.max(b);
        }
        if !m.is_finite() {
            return m;
        }
        let mut s = ls.iter().map(|l| (l - m).exp()).sum::<f64>();
        if let Some(b) = bg {
            s += (b - m).exp();
        }
        m + s.ln()
    }

    /// Summed log-likelihood of `points` (vectorised; equal to the sum of
    /// [`Gmm::log_density`] up to rounding, and deterministic).
    pub fn score(&self, points: &[Point]) -> f64 {
        self.score_soa(&simd::Soa::new(points))
    }

    fn score_soa(&self, soa: &simd::Soa) -> f64 {
        let lbg = self.background.map_or(f64::NEG_INFINITY, |b| b.log_term());
        simd::log_likelihood(soa, &self.compiled, lbg, &mut simd::Scratch::default())
    }

    /// `log N(x; μ_k, Σ_k)` of one component (without its weight).
    pub fn component_log_density(&self, k: usize, x: &Point) -> f64 {
        let c = &self.compiled[k];
        c.log_prob(x).0 - self.components[k].weight.ln()
    }

    /// Hard cluster of every point: the most responsible component (ties: lowest index);
    /// `k()` (one past the last Gaussian) for points the background explains best.
    pub fn labels(&self, points: &[Point]) -> Vec<usize> {
        let bg = self.background.map(|b| b.log_term());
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
                match bg {
                    Some(b) if b > bl => self.compiled.len(),
                    _ => best,
                }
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
