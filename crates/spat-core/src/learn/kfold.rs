//! K by n-fold cross-validation (thesis §2.4.3, Alg. 1; `docs/thesis-map.md`).
//!
//! n = `folds` (leave-one-out below `folds` points); a fresh random partition for each K;
//! the summed held-out log-likelihood L starts from −∞ (the listing's `L ← 0` is a typo);
//! K grows while L rises, capped at `k_max` and at the smallest training fold. A fold whose
//! EM fails (a singular covariance) scores −∞ for that K, which stops the search.

use super::gmm::{self, EmSettings, GmmError, Point};
use super::kselect::KMethod;
use super::params::LearnParams;
use crate::rng::sub_seed;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// The score of one K: held-out log-likelihood (cross-validating methods) or BIC.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct KScore {
    pub k: usize,
    /// Summed held-out log-likelihood over all folds (`null` when a fold failed or the
    /// method does not cross-validate).
    pub heldout_log_likelihood: Option<f64>,
    /// BIC of the fit on all points (BIC methods only; smaller is better).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bic: Option<f64>,
}

/// The K chosen for a dataset, by which method, and the scores that chose it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct KSelection {
    pub k: usize,
    /// Folds used (n, or the number of points for leave-one-out; 0 without CV).
    pub folds: usize,
    /// Largest K that could be tried (`k_max`, the smallest training fold).
    pub cap: usize,
    pub scores: Vec<KScore>,
    /// The method that chose K.
    #[serde(default)]
    pub method: KMethod,
}

/// EM settings of a parameter set.
pub fn em_settings(p: &LearnParams) -> EmSettings {
    EmSettings {
        reg_covar: p.reg_covar,
        tol: p.tol,
        max_iter: p.max_iter,
    }
}

/// Runs Alg. 1 on `points` with the dataset seed `seed`.
pub fn select_k(points: &[Point], params: &LearnParams, seed: u64) -> Result<KSelection, GmmError> {
    select_k_threads(points, params, seed, 1)
}

/// [`select_k`] with the folds of each K spread over `threads` scoped threads. The
/// result is identical for any thread count (fold scores are summed in fold order).
pub fn select_k_threads(
    points: &[Point],
    params: &LearnParams,
    seed: u64,
    threads: usize,
) -> Result<KSelection, GmmError> {
    gmm::check_points(points, 1)?;
    let n = points.len();
    if n < 2 {
        return Ok(KSelection {
            k: 1,
            folds: 0,
            cap: 1,
            scores: vec![],
            method: KMethod::ThesisCv,
        });
    }
    let folds = params.folds.min(n);
    let largest_val = n.div_ceil(folds);
    let cap = params.k_max.min(n - largest_val).max(1);
    let settings = em_settings(params);
    let mut best_l = f64::NEG_INFINITY;
    let mut best_k = 1;
    let mut scores = Vec::new();
    let mut idx: Vec<usize> = (0..n).collect();
    let fold_ids: Vec<usize> = (0..folds).collect();
    for k in 1..=cap {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(sub_seed(seed, k as u64, 0));
        idx.sort_unstable();
        idx.shuffle(&mut rng);
        let idx = &idx;
        // Fold f holds the positions p of the permutation with p ≡ f (mod folds).
        let fold_score = |&f: &usize| -> Option<f64> {
            let mut train: Vec<Point> = Vec::with_capacity(n);
            let mut val: Vec<Point> = Vec::with_capacity(largest_val);
            for (p, &i) in idx.iter().enumerate() {
                if p % folds == f {
                    val.push(points[i]);
                } else {
                    train.push(points[i]);
                }
            }
            let data = gmm::FitData::owned(train, false, 0);
            gmm::fit_prepared(
                &data,
                k,
                &settings,
                sub_seed(seed, k as u64, f as u64 + 1),
                None,
            )
            .ok()
            .map(|fit| fit.gmm.score(&val))
        };
        let per_fold: Vec<Option<f64>> = if threads <= 1 {
            // Stop at the first failed fold, as the sequential listing does.
            let mut v = Vec::with_capacity(folds);
            for f in &fold_ids {
                let s = fold_score(f);
                let failed = s.is_none();
                v.push(s);
                if failed {
                    break;
                }
            }
            v
        } else {
            super::run_parallel(&fold_ids, threads, fold_score)
        };
        let mut total = 0.0;
        let mut failed = false;
        for s in per_fold {
            match s {
                Some(s) => total += s,
                None => {
                    failed = true;
                    break;
                }
            }
        }
        let l = if failed || total.is_nan() {
            f64::NEG_INFINITY
        } else {
            total
        };
        scores.push(KScore {
            k,
            heldout_log_likelihood: if l.is_finite() { Some(l) } else { None },
            bic: None,
        });
        if l > best_l {
            best_l = l;
            best_k = k;
        } else {
            break;
        }
    }
    Ok(KSelection {
        k: best_k,
        folds,
        cap,
        scores,
        method: KMethod::ThesisCv,
    })
}
