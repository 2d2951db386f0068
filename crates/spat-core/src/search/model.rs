//! Per-pair temporal persistence state (thesis §7.3): Eq. 7.3, the weighted μ update of
//! Alg. 5 and its removal-time draw. Snapshots and robot moves that drive these updates
//! are in [`super::update`].

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::rng::{SplitMix64, fnv1a64};

/// Epoch milliseconds.
pub type Millis = i64;

/// Number of time-of-day bins kept per pair (15 minutes each) for the context model.
pub const TOD_BINS: usize = 96;
/// Width of one time-of-day bin in milliseconds.
pub const TOD_BIN_MS: i64 = 86_400_000 / TOD_BINS as i64;

/// Time-of-day bin (UTC) of an epoch-millisecond time.
pub fn tod_bin(t: Millis) -> usize {
    (t.rem_euclid(86_400_000) / TOD_BIN_MS) as usize
}

/// serde helper: a μ in milliseconds where `f64::INFINITY` ("never seen to leave") is JSON
/// `null`. Use as `#[serde(with = "mu_serde")]`.
pub mod mu_serde {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(mu: &f64, s: S) -> Result<S::Ok, S::Error> {
        if mu.is_finite() {
            s.serialize_some(mu)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}

/// serde helper for an optional μ: `None` is omitted-or-null, `Some(∞)` is also `null`.
pub mod mu_opt_serde {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(mu: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match mu {
            Some(m) if m.is_finite() => s.serialize_some(m),
            _ => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<f64>::deserialize(d)
    }
}

/// Rounds a μ to whole microseconds. A value `k / 1000` (k < 2^53) survives a JSON round
/// trip bit for bit even with serde_json's default (not `float_roundtrip`) parser, so state
/// reloaded from storage continues exactly like state kept in memory.
pub fn quantize_mu(mu_ms: f64) -> f64 {
    (mu_ms * 1000.0).round() / 1000.0
}

/// The persistence model of one (item, surface) pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PairState {
    pub item: String,
    pub surface: String,
    /// Start of the current (or most recent) presence run: Alg. 5's t_s, the time the item
    /// was seen on the surface after not being marked present there.
    pub first_seen: Millis,
    /// Last time the item was seen on the surface: Alg. 5's t_l and Eq. 7.3's t_{i,s}.
    pub last_seen: Millis,
    /// Marked present (seen at the latest applied observation of the surface).
    pub present: bool,
    /// Number of observations in which the item was seen on the surface.
    pub observations: u64,
    /// Number of removals (sampled or exact) folded into μ.
    pub removals: u64,
    /// The most recent μ estimates, oldest first (ms), at most [`MU_HISTORY_KEPT`]; the
    /// last one is `mu`. (Alg. 5 weighs every earlier estimate; what it needs of them is
    /// kept in `mu_weighted_sum_us`.)
    pub mu_history: Vec<f64>,
    /// Σ_j j·μ̄_j over every estimate so far (j = 1 oldest; μ̄ in whole microseconds, as
    /// [`quantize_mu`] keeps them, so the sum is exact): the part of Alg. 5's weighted
    /// update that depends on the whole history ([`PairState::fold_removal`]), so the
    /// stored history can be capped and an update costs the same after any number of
    /// removals. Absent in state stored before the cap, whose `mu_history` is complete:
    /// then it is computed from that.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<u64>)]
    pub mu_weighted_sum_us: Option<u128>,
    /// Current μ in ms; `null` in JSON means ∞ (never seen to leave, P = 1).
    #[serde(with = "mu_serde")]
    #[schema(value_type = Option<f64>)]
    pub mu: f64,
    /// Sightings per 15-minute time-of-day bin (UTC), for the context model; empty until
    /// the first sighting.
    #[serde(default)]
    pub tod: Vec<u32>,
    /// Learned removals per 15-minute time-of-day bin (UTC) of the estimated removal
    /// instant t_l + g (Alg. 5's draw; the exact time for a robot move), for the routine
    /// model's time-of-day hazard ([`super::routine`]); empty until the first removal.
    #[serde(default)]
    pub left_tod: Vec<u32>,
}

impl PairState {
    /// A pair first seen at `t`.
    pub fn new(item: &str, surface: &str, t: Millis) -> Self {
        PairState {
            item: item.to_string(),
            surface: surface.to_string(),
            first_seen: t,
            last_seen: t,
            present: true,
            observations: 0,
            removals: 0,
            mu_history: Vec::new(),
            mu_weighted_sum_us: None,
            mu: f64::INFINITY,
            tod: Vec::new(),
            left_tod: Vec::new(),
        }
    }

    /// Eq. 7.3: P(item on surface at t) = exp(−(t − t_{i,s}) / μ). μ = ∞ gives 1; a time
    /// before the last sighting gives 1 (Eq. 7.2's cdf is 0 for negative times).
    pub fn probability(&self, t: Millis) -> f64 {
        probability(self.mu, self.last_seen, t)
    }

    pub(crate) fn record_sighting(&mut self, t: Millis, count: bool) {
        if !self.present {
            self.first_seen = t;
            self.present = true;
        }
        self.last_seen = self.last_seen.max(t);
        if count {
            self.observations += 1;
            if self.tod.len() != TOD_BINS {
                self.tod = vec![0; TOD_BINS];
            }
            self.tod[tod_bin(t)] += 1;
        }
    }

    /// The robot took the (present) item off at `time`: the exact removal (§7.4.2), no
    /// draw. Returns t_f.
    pub(crate) fn move_off(&mut self, time: Millis) -> f64 {
        let t_f = (time - self.first_seen) as f64;
        self.last_seen = time;
        self.present = false;
        self.fold_removal(t_f);
        t_f
    }

    /// The weighted update of Alg. 5 with a removal duration `t_f` (ms):
    /// μ = (Σ_{j=1..n} (j/n) μ̄_j + t_f) / (Σ_{j=1..n} (j/n) + 1), μ̄ oldest first.
    pub fn fold_removal(&mut self, t_f: f64) {
        let (n, sum_us) = self.weighted_sum();
        self.mu = weighted_mu_of_sum(n, sum_us, t_f);
        self.mu_weighted_sum_us = Some(sum_us + u128::from(n + 1) * micros(self.mu));
        self.mu_history.push(self.mu);
        if self.mu_history.len() > MU_HISTORY_KEPT {
            let extra = self.mu_history.len() - MU_HISTORY_KEPT;
            self.mu_history.drain(..extra);
        }
        self.removals = n + 1;
        // The removal instant: t_s + t_f (= t_l + g for a sampled removal).
        let instant = self.first_seen.saturating_add(t_f.round() as Millis);
        if self.left_tod.len() != TOD_BINS {
            self.left_tod = vec![0; TOD_BINS];
        }
        self.left_tod[tod_bin(instant)] += 1;
    }
}

impl PairState {
    /// The number of μ estimates so far and Σ_j j·μ̄_j (µs) of Alg. 5's weighted update.
    fn weighted_sum(&self) -> (u64, u128) {
        match self.mu_weighted_sum_us {
            Some(s) => (self.removals, s),
            // Stored before the cap: the history is complete.
            None => {
                let s = self
                    .mu_history
                    .iter()
                    .enumerate()
                    .map(|(j, &mu)| (j as u128 + 1) * micros(mu))
                    .sum();
                (self.mu_history.len() as u64, s)
            }
        }
    }
}

/// μ estimates kept in [`PairState::mu_history`] (for display).
pub const MU_HISTORY_KEPT: usize = 32;

/// A μ (ms, whole microseconds by [`quantize_mu`]) in microseconds.
fn micros(mu_ms: f64) -> u128 {
    let us = (mu_ms * 1000.0).round();
    if us.is_finite() && us > 0.0 {
        us as u128
    } else {
        0
    }
}

/// [`weighted_mu`] from the number `n` of previous estimates and `sum_us` = Σ_j j·μ̄_j
/// (µs): Σ_j (j/n)·μ̄_j = sum/n and Σ_j j/n = (n + 1)/2, so
/// μ = (sum/n + t_f) / ((n + 1)/2 + 1).
pub fn weighted_mu_of_sum(n: u64, sum_us: u128, t_f: f64) -> f64 {
    if n == 0 {
        return quantize_mu(t_f);
    }
    let n = n as f64;
    let num = t_f + (sum_us as f64 / 1000.0) / n;
    let den = 1.0 + (n + 1.0) / 2.0;
    quantize_mu(num / den)
}

/// Eq. 7.3 on its own.
pub fn probability(mu: f64, last_seen: Millis, t: Millis) -> f64 {
    let dt = (t - last_seen) as f64;
    if dt <= 0.0 || mu == f64::INFINITY {
        1.0
    } else if mu <= 0.0 {
        0.0
    } else {
        (-dt / mu).exp()
    }
}

/// ln of Eq. 7.3 (−∞ when P = 0); ranks without underflow.
pub fn log_probability(mu: f64, last_seen: Millis, t: Millis) -> f64 {
    let dt = (t - last_seen) as f64;
    if dt <= 0.0 || mu == f64::INFINITY {
        0.0
    } else if mu <= 0.0 {
        f64::NEG_INFINITY
    } else {
        -dt / mu
    }
}

/// The Alg. 5 weighted average of the previous estimates `history` (oldest first) and a
/// new removal duration `t_f`, rounded to whole microseconds (see [`quantize_mu`]). The
/// definition; the model updates with [`weighted_mu_of_sum`], the same average from a
/// running sum.
pub fn weighted_mu(history: &[f64], t_f: f64) -> f64 {
    let n = history.len() as f64;
    let mut num = t_f;
    let mut den = 1.0;
    for (j, mu) in history.iter().enumerate() {
        let w = (j + 1) as f64 / n;
        num += w * mu;
        den += w;
    }
    quantize_mu(num / den)
}

/// Source of the Gaussian draw of Alg. 5. Implementations must be deterministic functions of
/// their arguments, so that replaying the snapshots reproduces every μ.
pub trait RemovalSampler {
    /// A standard-normal draw for the removal of `item` from `surface` detected by the
    /// snapshot at `t_c`.
    fn standard_normal(&self, item: &str, surface: &str, t_c: Millis) -> f64;
}

/// The default sampler: the draw is a stable hash (FNV-1a + SplitMix64 + Box–Muller) of
/// (environment seed, item, surface, t_c), independent of the Rust or crate version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub struct SeededSampler {
    pub seed: u64,
}

impl RemovalSampler for SeededSampler {
    fn standard_normal(&self, item: &str, surface: &str, t_c: Millis) -> f64 {
        let h = fnv1a64(&[
            &self.seed.to_le_bytes(),
            item.as_bytes(),
            &[0xff],
            surface.as_bytes(),
            &[0xff],
            &t_c.to_le_bytes(),
        ]);
        SplitMix64::new(h).normal()
    }
}

/// A sampler returning one fixed z for every draw (tests; z = 0 gives g = Δ/2).
#[derive(Debug, Clone, Copy)]
pub struct FixedSampler(pub f64);

impl RemovalSampler for FixedSampler {
    fn standard_normal(&self, _: &str, _: &str, _: Millis) -> f64 {
        self.0
    }
}

/// Alg. 5's removal duration: t_f = (t_l − t_s) + g, g = Δ/2 + z·Δ/3 clipped to [0, Δ],
/// Δ = t_c − t_l.
pub fn removal_sample(t_s: Millis, t_l: Millis, t_c: Millis, z: f64) -> f64 {
    let delta = (t_c - t_l).max(0) as f64;
    let g = (delta / 2.0 + z * delta / 3.0).clamp(0.0, delta);
    (t_l - t_s) as f64 + g
}

#[cfg(test)]
mod running_sum_tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Alg. 5 from the running sum is the weighted average over the whole history
        /// (the definition), to the microsecond it is rounded to, however long the history.
        #[test]
        fn running_sum_update_is_the_weighted_average(
            t_fs in prop::collection::vec(1.0f64..1e9, 1..200),
        ) {
            let mut p = PairState::new("i", "s", 0);
            let mut full: Vec<f64> = Vec::new();
            for &t in &t_fs {
                let reference = weighted_mu(&full, t);
                p.fold_removal(t);
                prop_assert!((p.mu - reference).abs() <= 1e-3 + 1e-12 * reference,
                    "{} vs {}", p.mu, reference);
                // Continue the reference from the model's own estimate, as the model does.
                full.push(p.mu);
            }
            prop_assert_eq!(p.removals as usize, t_fs.len());
            prop_assert_eq!(p.mu_history.len(), t_fs.len().min(MU_HISTORY_KEPT));
            prop_assert_eq!(&p.mu_history[..], &full[full.len() - p.mu_history.len()..]);
        }

        /// State stored before the cap (complete history, no sum) continues exactly like
        /// state that kept the sum, and both survive a JSON round trip bit for bit.
        #[test]
        fn old_state_continues_like_new(
            t_fs in prop::collection::vec(1.0f64..1e9, 2..60),
        ) {
            let (head, tail) = t_fs.split_at(t_fs.len() / 2);
            let mut new = PairState::new("i", "s", 0);
            for &t in head { new.fold_removal(t); }
            let mut old = new.clone();
            old.mu_weighted_sum_us = None;
            // The old writer kept every estimate.
            let mut hist = Vec::new();
            let mut probe = PairState::new("i", "s", 0);
            for &t in head { probe.fold_removal(t); hist.push(probe.mu); }
            old.mu_history = hist;
            for &t in tail {
                new.fold_removal(t);
                old.fold_removal(t);
                let json = serde_json::to_string(&new).unwrap();
                let back: PairState = serde_json::from_str(&json).unwrap();
                prop_assert_eq!(&back, &new);
            }
            prop_assert_eq!(new.mu.to_bits(), old.mu.to_bits());
            prop_assert_eq!(new.mu_weighted_sum_us, old.mu_weighted_sum_us);
        }
    }
}
