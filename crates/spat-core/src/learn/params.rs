//! Every tunable of template learning in one place (thesis Ch. 5–6), with the thesis
//! defaults except where `docs/thesis-map.md` documents a departure (the K method).
//! Every result carries the [`LearnParams`] it was computed with.
//!
//! Parameters are checked once ([`LearnParams::check`]) into a [`ValidParams`], which the
//! learning code takes, so nothing downstream re-validates or meets a bad value.

use super::kselect::KMethod;
use serde::{Deserialize, Serialize};
use std::ops::Deref;
use thiserror::Error;
use utoipa::ToSchema;

/// Parameters of dataset generation (Alg. 2), EM (§2.4), the choice of K (Alg. 1 or a
/// noise-aware method), ranking (Eq. 5.2, 6.1) and validity (π ≤ δ). Every field has a
/// default; JSON may give any subset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(default)]
pub struct LearnParams {
    /// δ_prune of Alg. 2 line 18: keep a dataset only with ≥ δ_prune·|D| points, in [0, 1].
    pub delta_prune: f64,
    /// Ridge added to every covariance diagonal, ≥ 0.
    pub reg_covar: f64,
    /// EM stops when the mean per-point log-likelihood changes by less than this, ≥ 0.
    pub tol: f64,
    /// EM iteration limit, 1 ..= 10 000.
    pub max_iter: usize,
    /// Folds n of the cross-validating K methods (leave-one-out below this many points),
    /// 2 ..= 100.
    pub folds: usize,
    /// Upper bound on K, 1 ..= 50.
    pub k_max: usize,
    /// How K is chosen: `noise_bic` (default; Gaussians plus a uniform background, BIC),
    /// `thesis_cv` (Alg. 1 as the thesis has it), `noise_cv`, `bic`, `cv_one_se`.
    pub k_method: KMethod,
    /// k-means++ starts per EM fit of the non-thesis K methods (the best likelihood wins),
    /// 1 ..= 10.
    pub em_inits: usize,
    /// Validity threshold δ: a model is valid when π ≤ δ; > 0.
    pub delta: f64,
    /// Weight α of π/δ against ψ in Φ (Eq. 6.1), in [0, 1].
    pub alpha: f64,
    /// Task seed; each dataset's seed derives from it and the dataset's size (not its
    /// name, so equivalent datasets get equal fits). At most 2^63 − 1, so every client's
    /// signed 64-bit integers hold it.
    #[schema(maximum = 9223372036854775807_u64)]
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
            k_method: KMethod::default(),
            em_inits: 3,
            delta: 1.1,
            alpha: 0.5,
            seed: 0,
        }
    }
}

/// A parameter out of its range: what is wrong, naming the field (`folds must be in
/// 2..=100`), and the member of [`LearnParams`] at fault (`folds`).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct ParamError(pub String, pub &'static str);

impl ParamError {
    /// The JSON member name of the parameter at fault.
    pub fn field(&self) -> &'static str {
        self.1
    }
}

/// [`LearnParams`] that passed [`LearnParams::check`]; reads like the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidParams(LearnParams);

impl Deref for ValidParams {
    type Target = LearnParams;
    fn deref(&self) -> &LearnParams {
        &self.0
    }
}

impl ValidParams {
    /// The checked parameters.
    pub fn params(&self) -> &LearnParams {
        &self.0
    }
    /// Back to plain parameters (to change a field and check again).
    pub fn into_inner(self) -> LearnParams {
        self.0
    }
}

impl LearnParams {
    /// Checks every range once; the first bad field is the error.
    pub fn check(self) -> Result<ValidParams, ParamError> {
        let bad = |field: &'static str, why: &str| Err(ParamError(format!("{field} {why}"), field));
        for (field, v) in [
            ("delta_prune", self.delta_prune),
            ("reg_covar", self.reg_covar),
            ("tol", self.tol),
            ("delta", self.delta),
            ("alpha", self.alpha),
        ] {
            if !v.is_finite() {
                return bad(field, "must be finite");
            }
        }
        if self.seed > i64::MAX as u64 {
            return bad("seed", "must be in 0..=9223372036854775807");
        }
        if !(0.0..=1.0).contains(&self.delta_prune) {
            return bad("delta_prune", "must be in [0, 1]");
        }
        if self.reg_covar < 0.0 {
            return bad("reg_covar", "must be ≥ 0");
        }
        if self.tol < 0.0 {
            return bad("tol", "must be ≥ 0");
        }
        if !(1..=10_000).contains(&self.max_iter) {
            return bad("max_iter", "must be in 1..=10000");
        }
        if !(2..=100).contains(&self.folds) {
            return bad("folds", "must be in 2..=100");
        }
        if !(1..=50).contains(&self.k_max) {
            return bad("k_max", "must be in 1..=50");
        }
        if !(1..=10).contains(&self.em_inits) {
            return bad("em_inits", "must be in 1..=10");
        }
        if self.delta <= 0.0 {
            return bad("delta", "must be > 0");
        }
        if !(0.0..=1.0).contains(&self.alpha) {
            return bad("alpha", "must be in [0, 1]");
        }
        Ok(ValidParams(self))
    }

    /// [`LearnParams::check`] by reference, with the reason as text.
    pub fn validate(&self) -> Result<(), String> {
        self.clone().check().map(|_| ()).map_err(|e| e.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_check_and_bad_values_do_not() {
        let v = LearnParams::default().check().unwrap();
        assert_eq!(v.k_method, KMethod::NoiseBic);
        for bad in [
            LearnParams {
                folds: 1,
                ..Default::default()
            },
            LearnParams {
                k_max: 0,
                ..Default::default()
            },
            LearnParams {
                k_max: 51,
                ..Default::default()
            },
            LearnParams {
                em_inits: 0,
                ..Default::default()
            },
            LearnParams {
                tol: f64::NAN,
                ..Default::default()
            },
            LearnParams {
                alpha: 1.5,
                ..Default::default()
            },
            LearnParams {
                max_iter: 0,
                ..Default::default()
            },
        ] {
            assert!(bad.clone().check().is_err(), "{bad:?}");
        }
        let e = LearnParams {
            folds: 1,
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert_eq!(
            (e.field(), e.0.as_str()),
            ("folds", "folds must be in 2..=100")
        );
        let p: LearnParams =
            serde_json::from_str(r#"{"k_method": "thesis_cv", "seed": 3}"#).unwrap();
        assert_eq!((p.k_method, p.seed, p.folds), (KMethod::ThesisCv, 3, 10));
        assert!(serde_json::from_str::<LearnParams>(r#"{"k_method": "magic"}"#).is_err());
    }
}
