//! The number of components K: the thesis's Alg. 1 ([`KMethod::ThesisCv`], in
//! [`super::kfold`]) and noise-aware alternatives chosen by measurement
//! (`spat eval kselect`, `bench/RESULTS-kselect.md`; the departure is documented in
//! `docs/thesis-map.md`).
//!
//! Crowd datasets carry 10–30 % placements that belong to no cluster. Alg. 1 explains
//! them with extra Gaussians, because extra Gaussians do fit uniform noise better. The
//! noise-aware methods add a uniform *background* component to the mixture (constant
//! density over the dataset's region: the convex hull of (x, y) times the full circle of
//! θ), so the Gaussians only have to explain the clusters people made:
//! - [`KMethod::NoiseBic`]: EM with background for K = 1, 2, …; the K of smallest BIC
//!   (`−2·log L + p·ln n`, p = 10K − 1 + 1 free parameters); the search stops two K past
//!   the best. No cross-validation, so it is also about an order of magnitude faster.
//! - [`KMethod::NoiseCv`]: the same mixtures scored by n-fold cross-validation on one
//!   partition, with the paired one-standard-error rule (the smallest K whose held-out
//!   log-likelihood is within one standard error of the best K's).
//! - [`KMethod::Bic`] and [`KMethod::CvOneSe`]: the same two rules without background, for
//!   comparison.

use super::gmm::{self, EmSettings, FitData, GmmError, GmmFit, Point};
use super::kfold::{self, KScore, KSelection, em_settings};
use super::params::ValidParams;
use crate::rng::sub_seed;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// How K is chosen for a dataset.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Default,
    Serialize,
    Deserialize,
    ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum KMethod {
    /// Thesis Alg. 1: K grows while the 10-fold held-out log-likelihood rises (a fresh
    /// partition per K). Kept to reproduce the thesis.
    ThesisCv,
    /// Cross-validation on one partition, paired one-standard-error rule, no background.
    CvOneSe,
    /// Smallest BIC, no background.
    Bic,
    /// Gaussians plus a uniform background, smallest BIC (the default: see
    /// `bench/RESULTS-kselect.md`).
    #[default]
    NoiseBic,
    /// Gaussians plus a uniform background, cross-validation with the paired
    /// one-standard-error rule.
    NoiseCv,
}

impl KMethod {
    /// Every method, in the order reports list them.
    pub const ALL: [KMethod; 5] = [
        KMethod::ThesisCv,
        KMethod::CvOneSe,
        KMethod::Bic,
        KMethod::NoiseBic,
        KMethod::NoiseCv,
    ];

    /// The serde name (`thesis_cv`, `noise_bic`, …).
    pub fn name(self) -> &'static str {
        match self {
            KMethod::ThesisCv => "thesis_cv",
            KMethod::CvOneSe => "cv_one_se",
            KMethod::Bic => "bic",
            KMethod::NoiseBic => "noise_bic",
            KMethod::NoiseCv => "noise_cv",
        }
    }

    /// True for the methods whose mixtures have a uniform background component.
    pub fn has_background(self) -> bool {
        matches!(self, KMethod::NoiseBic | KMethod::NoiseCv)
    }
}

/// How many K past the best one the BIC and one-SE searches look before stopping.
const PATIENCE: usize = 2;

/// Fewest points for which a background component is fitted.
pub const MIN_BACKGROUND_POINTS: usize = 10;
/// Smallest hull area (m²) for which a background component is fitted.
pub const MIN_BACKGROUND_AREA: f64 = 1e-6;

/// log of the background density of a dataset: `−log(area · 2π)`, the area being that of
/// the convex hull of the (x, y) points. Invariant under rigid transforms of the points.
/// `None` (no background) below [`MIN_BACKGROUND_POINTS`] points or a hull area of
/// [`MIN_BACKGROUND_AREA`]: a region that small is no evidence of uniform noise.
pub fn background_log_density(points: &[Point]) -> Option<f64> {
    if points.len() < MIN_BACKGROUND_POINTS {
        return None;
    }
    let area = hull_area(points);
    (area >= MIN_BACKGROUND_AREA).then(|| -(area * std::f64::consts::TAU).ln())
}

/// Area of the convex hull of the (x, y) coordinates (Andrew's monotone chain).
pub fn hull_area(points: &[Point]) -> f64 {
    let mut p: Vec<(f64, f64)> = points.iter().map(|q| (q[0], q[1])).collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return 0.0;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    let mut a = 0.0;
    for i in 0..hull.len() {
        let (x0, y0) = hull[i];
        let (x1, y1) = hull[(i + 1) % hull.len()];
        a += x0 * y1 - x1 * y0;
    }
    0.5 * a.abs()
}

/// Free parameters of a mixture of `k` full-covariance 3-D Gaussians (and a background).
fn free_parameters(k: usize, background: bool) -> f64 {
    (9 * k + k - 1 + usize::from(background)) as f64
}

/// EM with `inits` k-means++ starts (the best log-likelihood wins; the first on equal
/// ones), the starts spread over `threads` scoped threads (same result for any count).
fn fit_best(
    data: &FitData,
    k: usize,
    settings: &EmSettings,
    seed: u64,
    background: Option<f64>,
    inits: usize,
    threads: usize,
) -> Result<GmmFit, GmmError> {
    let starts: Vec<usize> = (0..inits.max(1)).collect();
    let one = |&i: &usize| {
        let s = if i == 0 {
            seed
        } else {
            sub_seed(seed, 0xE, i as u64)
        };
        gmm::fit_prepared(data, k, settings, s, background)
    };
    let fits: Vec<Result<GmmFit, GmmError>> = if threads <= 1 {
        starts.iter().map(one).collect()
    } else {
        super::run_parallel(&starts, threads, one)
    };
    let mut best: Option<GmmFit> = None;
    let mut last_err = None;
    for f in fits {
        match f {
            Ok(f) => {
                if best
                    .as_ref()
                    .is_none_or(|b| f.report.log_likelihood > b.report.log_likelihood)
                {
                    best = Some(f);
                }
            }
            Err(e) => last_err = Some(e),
        }
    }
    best.ok_or_else(|| last_err.expect("at least one init"))
}

/// Seed of a dataset's dense-half sample (shared by all its EM runs).
fn dense_seed(seed: u64) -> u64 {
    sub_seed(seed, 0xD, 0)
}

/// Largest K tried by the BIC search: `k_max`, and at least 4 points per component.
fn bic_cap(n: usize, k_max: usize) -> usize {
    k_max.min(n / 4).max(1)
}

/// Chooses K (and fits the final mixture on all points) by `params.k_method`.
pub fn select_and_fit(
    points: &[Point],
    params: &ValidParams,
    seed: u64,
) -> Result<(KSelection, GmmFit), GmmError> {
    select_and_fit_threads(points, params, seed, 1)
}

/// [`select_and_fit`] with the independent EM runs (Alg. 1's folds, the EM starts of the
/// other methods) on `threads` scoped threads; the result is the same for any count.
pub fn select_and_fit_threads(
    points: &[Point],
    params: &ValidParams,
    seed: u64,
    threads: usize,
) -> Result<(KSelection, GmmFit), GmmError> {
    let method = params.k_method;
    let settings = em_settings(params);
    let background = if method.has_background() {
        background_log_density(points)
    } else {
        None
    };
    match method {
        KMethod::ThesisCv => {
            let sel = kfold::select_k_threads(points, params, seed, threads)?;
            let fit = gmm::fit(points, sel.k, &settings, sub_seed(seed, 0, 0))?;
            Ok((sel, fit))
        }
        KMethod::Bic | KMethod::NoiseBic => select_bic(points, params, seed, background, threads),
        KMethod::CvOneSe | KMethod::NoiseCv => {
            let sel = select_cv_one_se(points, params, seed, background)?;
            let data = FitData::new(points, background.is_some(), dense_seed(seed));
            let fit = fit_best(
                &data,
                sel.k,
                &settings,
                sub_seed(seed, 0, 0),
                background,
                params.em_inits,
                threads,
            )?;
            Ok((sel, fit))
        }
    }
}

/// K of smallest BIC; the fit at that K is the final mixture.
fn select_bic(
    points: &[Point],
    params: &ValidParams,
    seed: u64,
    background: Option<f64>,
    threads: usize,
) -> Result<(KSelection, GmmFit), GmmError> {
    gmm::check_points(points, 1)?;
    let n = points.len();
    let cap = bic_cap(n, params.k_max);
    let settings = em_settings(params);
    let ln_n = (n as f64).ln();
    // One preparation (columns, the dense half for the seeds) for every K and start.
    let data = FitData::new(points, background.is_some(), dense_seed(seed));
    let mut best: Option<(f64, GmmFit)> = None;
    let mut best_k = 1;
    let mut scores = Vec::new();
    for k in 1..=cap {
        let fit = match fit_best(
            &data,
            k,
            &settings,
            sub_seed(seed, k as u64, 0),
            background,
            params.em_inits,
            threads,
        ) {
            Ok(f) => f,
            Err(e) if k == 1 => return Err(e),
            Err(_) => break,
        };
        let bic =
            -2.0 * fit.report.log_likelihood + free_parameters(k, background.is_some()) * ln_n;
        scores.push(KScore {
            k,
            heldout_log_likelihood: None,
            bic: bic.is_finite().then_some(bic),
        });
        if bic.is_finite() && best.as_ref().is_none_or(|(b, _)| bic < *b) {
            best = Some((bic, fit));
            best_k = k;
        }
        if k >= best_k + PATIENCE {
            break;
        }
    }
    let (_, fit) = best.ok_or(GmmError::SingularCovariance { component: 0 })?;
    Ok((
        KSelection {
            k: best_k,
            folds: 0,
            cap,
            scores,
            method: params.k_method,
        },
        fit,
    ))
}

/// Held-out log-likelihood of each fold for `k` components on one partition
/// (`None` when a fold's EM fails); `folds` holds each fold's prepared training points
/// and its validation points.
fn fold_scores(
    folds: &[(FitData, Vec<Point>)],
    k: usize,
    settings: &EmSettings,
    seed: u64,
    background: Option<f64>,
) -> Option<Vec<f64>> {
    let mut out = Vec::with_capacity(folds.len());
    for (f, (train, val)) in folds.iter().enumerate() {
        let fit = gmm::fit_prepared(
            train,
            k,
            settings,
            sub_seed(seed, k as u64, f as u64 + 1),
            background,
        )
        .ok()?;
        let s = fit.gmm.score(val);
        if !s.is_finite() {
            return None;
        }
        out.push(s);
    }
    Some(out)
}

/// Splits `points` into the `folds` training and validation sets of one partition:
/// fold f validates on the positions p of `order` with p ≡ f (mod folds).
fn partition(points: &[Point], order: &[usize], folds: usize) -> Vec<(Vec<Point>, Vec<Point>)> {
    (0..folds)
        .map(|f| {
            let mut train = Vec::with_capacity(points.len());
            let mut val = Vec::with_capacity(points.len() / folds + 1);
            for (p, &i) in order.iter().enumerate() {
                if p % folds == f {
                    val.push(points[i]);
                } else {
                    train.push(points[i]);
                }
            }
            (train, val)
        })
        .collect()
}

/// n-fold CV on one partition for K = 1, 2, … (two past the best), then the smallest K
/// whose summed held-out log-likelihood is within one standard error (of the paired
/// per-fold differences) of the best K's.
fn select_cv_one_se(
    points: &[Point],
    params: &ValidParams,
    seed: u64,
    background: Option<f64>,
) -> Result<KSelection, GmmError> {
    gmm::check_points(points, 1)?;
    let n = points.len();
    if n < 2 {
        return Ok(KSelection {
            k: 1,
            folds: 0,
            cap: 1,
            scores: vec![],
            method: params.k_method,
        });
    }
    let folds = params.folds.min(n);
    let cap = params.k_max.min(n - n.div_ceil(folds)).max(1);
    let settings = em_settings(params);
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(&mut Xoshiro256PlusPlus::seed_from_u64(sub_seed(
        seed, 0, 0xF,
    )));
    // The partition is the same for every K: prepare each training fold once.
    let sets = partition(points, &order, folds);
    let prepared: Vec<(FitData, Vec<Point>)> = sets
        .iter()
        .enumerate()
        .map(|(f, (train, val))| {
            (
                FitData::new(
                    train,
                    background.is_some(),
                    dense_seed(sub_seed(seed, 0, f as u64 + 1)),
                ),
                val.clone(),
            )
        })
        .collect();
    let mut curves: Vec<Vec<f64>> = Vec::new();
    let mut scores = Vec::new();
    let mut best_k = 0;
    let mut best_total = f64::NEG_INFINITY;
    for k in 1..=cap {
        let Some(s) = fold_scores(&prepared, k, &settings, seed, background) else {
            scores.push(KScore {
                k,
                heldout_log_likelihood: None,
                bic: None,
            });
            break;
        };
        let total: f64 = s.iter().sum();
        scores.push(KScore {
            k,
            heldout_log_likelihood: Some(total),
            bic: None,
        });
        curves.push(s);
        if total > best_total {
            best_total = total;
            best_k = k;
        }
        if k >= best_k + PATIENCE {
            break;
        }
    }
    if best_k == 0 {
        return Err(GmmError::SingularCovariance { component: 0 });
    }
    let best = &curves[best_k - 1];
    let mut chosen = best_k;
    for k in 1..best_k {
        let d: Vec<f64> = best
            .iter()
            .zip(&curves[k - 1])
            .map(|(b, c)| b - c)
            .collect();
        let f = d.len() as f64;
        let mean = d.iter().sum::<f64>() / f;
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (f - 1.0).max(1.0);
        // Summed difference and its standard error.
        if mean * f <= (var * f).sqrt() {
            chosen = k;
            break;
        }
    }
    Ok(KSelection {
        k: chosen,
        folds,
        cap,
        scores,
        method: params.k_method,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::LearnParams;
    use crate::rng::SplitMix64;

    fn noisy(n: usize, seed: u64) -> Vec<Point> {
        let mut g = SplitMix64::new(seed);
        (0..n)
            .map(|i| {
                if i % 4 == 0 {
                    [
                        g.range_f64(-1.0, 1.0),
                        g.range_f64(-1.0, 1.0),
                        g.range_f64(-3.1, 3.1),
                    ]
                } else if i % 2 == 0 {
                    [
                        0.3 + 0.02 * g.normal(),
                        0.1 + 0.02 * g.normal(),
                        0.05 * g.normal(),
                    ]
                } else {
                    [
                        -0.4 + 0.03 * g.normal(),
                        -0.2 + 0.02 * g.normal(),
                        1.0 + 0.1 * g.normal(),
                    ]
                }
            })
            .collect()
    }

    #[test]
    fn hull_area_and_background() {
        let sq = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 2.0, 0.0],
            [0.0, 2.0, 0.0],
            [0.5, 1.0, 0.0],
        ];
        assert!((hull_area(&sq) - 2.0).abs() < 1e-12);
        assert_eq!(hull_area(&sq[..2]), 0.0);
        assert_eq!(background_log_density(&sq), None, "too few points");
        let pts = noisy(200, 1);
        let ld = background_log_density(&pts).unwrap();
        let c = (0.7f64).cos();
        let s = (0.7f64).sin();
        let rotated: Vec<Point> = pts
            .iter()
            .map(|p| [c * p[0] - s * p[1] + 3.0, s * p[0] + c * p[1], p[2]])
            .collect();
        let lr = background_log_density(&rotated).unwrap();
        assert!((ld - lr).abs() < 1e-9, "{ld} vs {lr}");
        assert_eq!(background_log_density(&vec![[0.1, 0.2, 0.3]; 20]), None);
    }

    #[test]
    fn threads_do_not_change_the_choice() {
        let pts = noisy(600, 2);
        for method in [KMethod::ThesisCv, KMethod::NoiseBic, KMethod::NoiseCv] {
            let p = LearnParams {
                k_method: method,
                ..Default::default()
            }
            .check()
            .unwrap();
            let (a, fa) = select_and_fit_threads(&pts, &p, 9, 1).unwrap();
            let (b, fb) = select_and_fit_threads(&pts, &p, 9, 2).unwrap();
            assert_eq!(a, b, "{method:?}");
            assert_eq!(
                fa.report.log_likelihood.to_bits(),
                fb.report.log_likelihood.to_bits()
            );
        }
        // The noise-aware default finds the two clusters under 25 % noise.
        let p = LearnParams::default().check().unwrap();
        let (sel, fit) = select_and_fit(&pts, &p, 9).unwrap();
        assert_eq!(sel.k, 2, "{sel:?}");
        let w0 = fit.gmm.background.unwrap().weight;
        assert!((w0 - 0.25).abs() < 0.06, "background weight {w0}");
    }
}
