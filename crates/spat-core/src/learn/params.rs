//! Every tunable of template learning in one place (thesis Ch. 5–6), with the thesis defaults.
//! Every result carries the [`LearnParams`] it was computed with.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Parameters of dataset generation (Alg. 2), EM (§2.4), K selection (Alg. 1), ranking
/// (Eq. 5.2, 6.1) and validity (π ≤ δ).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(default)]
pub struct LearnParams {
    /// δ_prune of Alg. 2 line 18: keep a dataset only with ≥ δ_prune·|D| points.
    pub delta_prune: f64,
    /// Ridge added to every covariance diagonal.
    pub reg_covar: f64,
    /// EM stops when the mean per-point log-likelihood changes by less than this.
    pub tol: f64,
    /// EM iteration limit.
    pub max_iter: usize,
    /// Folds n of Alg. 1 (leave-one-out below this many points).
    pub folds: usize,
    /// Upper bound on K.
    pub k_max: usize,
    /// Validity threshold δ: a model is valid when π ≤ δ.
    pub delta: f64,
    /// Weight α of π/δ against ψ in Φ (Eq. 6.1).
    pub alpha: f64,
    /// Task seed; each dataset's seed derives from it and the dataset key.
    pub seed: u64,
}

impl Default for LearnParams {
    fn default() -> Self {
        LearnParams {
            delta_prune: 0.05,
            reg_covar: 1e-6,
            tol: 1e-3,
            max_iter: 100,
            folds: 10,
            k_max: 10,
            delta: 1.1,
            alpha: 0.5,
            seed: 0,
        }
    }
}

impl LearnParams {
    /// Checks ranges; returns a human-readable reason for the first bad field.
    pub fn validate(&self) -> Result<(), String> {
        let finite = [
            self.delta_prune,
            self.reg_covar,
            self.tol,
            self.delta,
            self.alpha,
        ];
        if finite.iter().any(|v| !v.is_finite()) {
            return Err("parameters must be finite".into());
        }
        if !(0.0..=1.0).contains(&self.delta_prune) {
            return Err("delta_prune must be in [0, 1]".into());
        }
        if self.reg_covar < 0.0 {
            return Err("reg_covar must be ≥ 0".into());
        }
        if self.tol < 0.0 {
            return Err("tol must be ≥ 0".into());
        }
        if self.max_iter == 0 {
            return Err("max_iter must be ≥ 1".into());
        }
        if self.folds < 2 {
            return Err("folds must be ≥ 2".into());
        }
        if self.k_max == 0 {
            return Err("k_max must be ≥ 1".into());
        }
        if self.delta <= 0.0 {
            return Err("delta must be > 0".into());
        }
        if !(0.0..=1.0).contains(&self.alpha) {
            return Err("alpha must be in [0, 1]".into());
        }
        Ok(())
    }
}
