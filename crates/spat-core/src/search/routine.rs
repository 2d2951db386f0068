//! Beyond the thesis: the *routine* model (strategy `routine`), offered beside TPM.
//!
//! TPM's pairs are independent (thesis §7.4.2's RA3 discussion) and say nothing about
//! where an item went (§8.3). The routine model keeps TPM's μ and adds what the stored
//! pair states already hold about the item's daily routine:
//!
//! 1. **Still there.** Let s_l be the surface of the item's most recent sighting (t_l).
//!    If s_l has been observed since without the item, P_stay = 0. Otherwise (μ = ∞ on
//!    s_l falls back to the item's longest finite μ, if it has one)
//!    P_stay = exp(−∫_{t_l}^{t} h(τ) dτ) with a time-of-day hazard
//!    h(τ) = m(bin(τ)) / μ_{i,s_l}: μ is TPM's (Alg. 5), and m is how much more (or less)
//!    often the item left s_l in that 15-minute bin than on average — learned removals
//!    per sighting in the bin ([`PairState::left_tod`] / [`PairState::tod`], smoothed over
//!    ±15 min and shrunk towards 1 with [`HAZARD_PRIOR`] pseudo-bins). With a flat profile
//!    this is exactly Eq. 7.3.
//! 2. **Where it is otherwise.** Q(s) = where the item is seen at this time of day: the
//!    smoothed sighting histogram of each surface at the query's bin, plus [`PRIOR_WEIGHT`]
//!    pseudo-sightings spread like the item's all-day sightings. A time of day without any
//!    sighting (e.g. the night, when the robot does not run) takes the latest earlier time
//!    of day that has one: items stay where they were last seen in the day.
//! 3. **Negative evidence.** A surface observed at t_o > t_l without the item is weighted
//!    by d = (t − t_o) / (t − t_l): the chance that the item, arriving uniformly in
//!    [t_l, t], arrived after that observation.
//!
//! P(s) ∝ P_stay·[s = s_l] + (1 − P_stay)·Q(s)·d(s), normalised to sum to 1. Unlike the
//! `context` model, Q includes s_l itself, so an old sighting on the item's usual place
//! is not ranked last. Cost per query: O(surfaces + 96).

use std::collections::HashMap;

use super::model::{Millis, PairState, TOD_BIN_MS, TOD_BINS, tod_bin};
use super::query::item_mean_mu;
use super::update::SurfaceClock;

/// Weight (in pseudo-sightings) of the all-day distribution in Q.
pub const PRIOR_WEIGHT: f64 = 2.0;
/// Pseudo-bins of the average removal rate in the time-of-day hazard.
pub const HAZARD_PRIOR: f64 = 2.0;
/// Add-α smoothing of the all-day distribution.
const ALPHA: f64 = 0.5;
/// Kernel over a bin and its two neighbours (±15 min); a sighting in the bin counts 1.
const KERNEL: [f64; 3] = [0.25, 1.0, 0.25];
/// Raw sightings collected when walking back from a time of day without any.
const FALLBACK_MASS: f64 = 4.0;
const DAY_MS: Millis = 86_400_000;

/// The newest applied snapshot of each surface (same order as `surfaces`); a surface
/// without a clock has none.
pub(crate) fn last_observations(
    surfaces: &[String],
    clocks: &[SurfaceClock],
) -> Vec<Option<Millis>> {
    if clocks.len() == surfaces.len() && clocks.iter().zip(surfaces).all(|(c, s)| &c.surface == s) {
        return clocks.iter().map(|c| c.last_snapshot).collect();
    }
    let by_name: HashMap<&str, Option<Millis>> = clocks
        .iter()
        .map(|c| (c.surface.as_str(), c.last_snapshot))
        .collect();
    surfaces
        .iter()
        .map(|s| by_name.get(s.as_str()).copied().flatten())
        .collect()
}

fn smoothed(hist: &[u32], b: usize) -> f64 {
    if hist.len() != TOD_BINS {
        return 0.0;
    }
    KERNEL
        .iter()
        .enumerate()
        .map(|(j, w)| {
            let bin = (b as isize + j as isize - 1).rem_euclid(TOD_BINS as isize) as usize;
            w * hist[bin] as f64
        })
        .sum()
}

/// The hazard multiplier m(b) per bin of one pair (all 1 without learned removals).
fn hazard_profile(p: &PairState, prior: f64) -> [f64; TOD_BINS] {
    let mut m = [1.0; TOD_BINS];
    let seen: u64 = p.tod.iter().map(|&x| u64::from(x)).sum();
    let left: u64 = p.left_tod.iter().map(|&x| u64::from(x)).sum();
    if seen == 0 || left == 0 || p.left_tod.len() != TOD_BINS {
        return m;
    }
    let r = left as f64 / seen as f64;
    let w: f64 = KERNEL.iter().sum();
    for (b, mb) in m.iter_mut().enumerate() {
        let l = smoothed(&p.left_tod, b) / w;
        let o = smoothed(&p.tod, b) / w;
        *mb = (l + prior * r) / (o + prior) / r;
    }
    m
}

/// ∫_{from}^{to} m(bin(τ)) dτ in ms (to ≥ from).
fn integrate(m: &[f64; TOD_BINS], from: Millis, to: Millis) -> f64 {
    let span = to - from;
    let days = span / DAY_MS;
    let mut total = days as f64 * m.iter().sum::<f64>() * TOD_BIN_MS as f64;
    let mut t = from + days * DAY_MS;
    while t < to {
        let b = tod_bin(t);
        let bin_end = t - t.rem_euclid(TOD_BIN_MS) + TOD_BIN_MS;
        let end = bin_end.min(to);
        total += m[b] * (end - t) as f64;
        t = end;
    }
    total
}

/// Tunable constants of [`scores_with`]; [`RoutineParams::DEFAULT`] is what the
/// `routine` strategy serves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoutineParams {
    /// Weight (pseudo-sightings) of the all-day distribution in Q.
    pub prior_weight: f64,
    /// Pseudo-bins of the average removal rate in the time-of-day hazard.
    pub hazard_prior: f64,
    /// Learned dwell-time survival (semi-Markov "still there"): pseudo-runs of the
    /// exponential Eq. 7.2 prior mixed into the empirical survival of the pair's learned
    /// run durations; `None` = the exponential of Eq. 7.3 alone.
    pub dwell_prior: Option<f64>,
    /// Scale the dwell hazard by the time-of-day profile m.
    pub tod_hazard: bool,
    /// Prior μ of a pair without a learned removal: the item's longest (true) or mean
    /// (false) finite μ.
    pub prior_longest: bool,
    /// Add the current run's age t_l − t_s (time already seen staying) to that prior.
    pub exposure: bool,
    /// Lomax (gamma-mixed exponential) survival instead of the exponential for such pairs.
    pub lomax: bool,
    /// Factor on the prior μ for a pair seen only in track-only mode (no learned sighting).
    pub untrained_scale: f64,
}

impl RoutineParams {
    pub const DEFAULT: RoutineParams = RoutineParams {
        prior_weight: PRIOR_WEIGHT,
        hazard_prior: HAZARD_PRIOR,
        dwell_prior: None,
        tod_hazard: true,
        prior_longest: false,
        exposure: true,
        lomax: true,
        untrained_scale: 0.0,
    };
}

/// The run durations t_f (ms) folded into a pair's μ, oldest first, recovered exactly
/// (to the μ quantisation) from its μ history by inverting Alg. 5's weighted update:
/// with m earlier estimates μ̄_1..μ̄_m, μ_{m+1} = (Σ_j (j/m) μ̄_j + t_f) / ((m+1)/2 + 1).
pub fn run_durations(mu_history: &[f64]) -> impl Iterator<Item = f64> + '_ {
    let mut weighted = 0.0; // Σ_j j·μ̄_j over the earlier estimates
    mu_history.iter().enumerate().map(move |(m, &mu)| {
        let t_f = if m == 0 {
            mu
        } else {
            let m = m as f64;
            mu * ((m + 1.0) / 2.0 + 1.0) - weighted / m
        };
        weighted += (m + 1) as f64 * mu;
        t_f.max(0.0)
    })
}

/// Semi-Markov "still there": P(run lasts beyond `a1` | it lasted `a0`) with the
/// survival S(x) = (#{t_f > x} + w·exp(−x/μ)) / (n + w) of the pair's learned run
/// durations t_f ([`run_durations`]) shrunk towards Eq. 7.2's exponential with w
/// pseudo-runs. Ages are measured from the start of the presence run (Alg. 5's t_s).
fn dwell_survival(p: &PairState, mu: f64, w: f64, a0: f64, a1: f64) -> f64 {
    let (mut n0, mut n1) = (0.0, 0.0);
    for t_f in run_durations(&p.mu_history) {
        if t_f > a0 {
            n0 += 1.0;
        }
        if t_f > a1 {
            n1 += 1.0;
        }
    }
    let s0 = n0 + w * (-a0 / mu).exp();
    let s1 = n1 + w * (-a1 / mu).exp();
    if s0 <= 0.0 { 0.0 } else { (s1 / s0).clamp(0.0, 1.0) }
}

/// Probability per surface (same order as `surfaces`, summing to 1; all 0 if the item was
/// never seen). `slots[k]` is the item's state on `surfaces[k]`; `clocks` may be in any
/// order or empty (no negative evidence).
pub fn scores(
    at: Millis,
    surfaces: &[String],
    slots: &[Option<&PairState>],
    clocks: &[SurfaceClock],
) -> Vec<f64> {
    scores_with(&RoutineParams::DEFAULT, at, surfaces, slots, clocks)
}

/// [`scores`] with explicit constants.
pub fn scores_with(
    prm: &RoutineParams,
    at: Millis,
    surfaces: &[String],
    slots: &[Option<&PairState>],
    clocks: &[SurfaceClock],
) -> Vec<f64> {
    let n = surfaces.len();
    let last = slots
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.map(|p| (k, p)))
        .max_by(|a, b| a.1.last_seen.cmp(&b.1.last_seen).then(b.0.cmp(&a.0)));
    let Some((kl, pl)) = last else {
        return vec![0.0; n];
    };
    let t_l = pl.last_seen;
    let mut p = vec![0.0; n];
    if at <= t_l {
        p[kl] = 1.0;
        return p;
    }
    let last_obs = last_observations(surfaces, clocks);

    // 1. Still there.
    let p_stay = if pl.present {
        let item_mu = item_mean_mu(slots.iter().flatten().copied());
        // A pair never seen to leave (μ = ∞) uses the item's longest finite μ when the
        // item is known to move elsewhere; only an item never seen to move stays for sure.
        let longest = slots
            .iter()
            .flatten()
            .map(|p| p.mu)
            .filter(|m| m.is_finite())
            .fold(None, |a: Option<f64>, m| Some(a.map_or(m, |a| a.max(m))));
        let span = (at - t_l) as f64;
        let m_int = |p: &PairState| {
            if prm.tod_hazard {
                integrate(&hazard_profile(p, prm.hazard_prior), t_l, at)
            } else {
                span
            }
        };
        if pl.observations > 0 && pl.mu.is_finite() {
            let mu = pl.mu;
            if mu <= 0.0 {
                0.0
            } else {
                let g = m_int(pl);
                match prm.dwell_prior {
                    Some(w) if !pl.mu_history.is_empty() => {
                        let a0 = (t_l - pl.first_seen).max(0) as f64;
                        let s = dwell_survival(pl, mu, w, a0, a0 + span);
                        if s <= 0.0 {
                            0.0
                        } else {
                            (s.ln() * (g / span)).exp()
                        }
                    }
                    _ => (-g / mu).exp(),
                }
            }
        } else {
            let prior = if prm.prior_longest { longest } else { item_mu };
            match prior {
                None => 1.0,
                Some(mu0) => {
                    let scale = if pl.observations == 0 {
                        prm.untrained_scale
                    } else {
                        1.0
                    };
                    let e = if prm.exposure {
                        (t_l - pl.first_seen).max(0) as f64
                    } else {
                        0.0
                    };
                    let mu = mu0 * scale + e;
                    let g = m_int(pl);
                    if mu <= 0.0 {
                        0.0
                    } else if prm.lomax {
                        mu / (mu + g)
                    } else {
                        (-g / mu).exp()
                    }
                }
            }
        }
    } else {
        0.0
    };

    // 2. Time-of-day distribution Q.
    let all: Vec<f64> = slots
        .iter()
        .map(|s| s.map_or(0, |p| p.observations) as f64 + ALPHA)
        .collect();
    let all_total: f64 = all.iter().sum();
    let b = tod_bin(at);
    let mut h: Vec<f64> = slots
        .iter()
        .map(|s| s.map_or(0.0, |p| smoothed(&p.tod, b)))
        .collect();
    if h.iter().sum::<f64>() == 0.0 {
        // No sighting near this time of day: walk back through the day, collecting raw
        // sightings until FALLBACK_MASS of them (the item is where it was last seen in the
        // day).
        let mut mass = 0.0;
        for back in 1..TOD_BINS {
            let bin = (b + TOD_BINS - back) % TOD_BINS;
            for (k, slot) in slots.iter().enumerate() {
                if let Some(p) = slot
                    && p.tod.len() == TOD_BINS
                {
                    h[k] += p.tod[bin] as f64;
                    mass += p.tod[bin] as f64;
                }
            }
            if mass >= FALLBACK_MASS {
                break;
            }
        }
    }
    let h_total: f64 = h.iter().sum();
    let pw = prm.prior_weight;
    let q: Vec<f64> = (0..n)
        .map(|k| (h[k] + pw * all[k] / all_total) / (h_total + pw))
        .collect();

    // 3. Negative evidence.
    let span = (at - t_l) as f64;
    for k in 0..n {
        let d = if k == kl && pl.present {
            1.0
        } else {
            match last_obs[k] {
                Some(t_o) if t_o > t_l && slots[k].is_none_or(|s| s.last_seen < t_o) => {
                    ((at - t_o) as f64 / span).clamp(0.0, 1.0)
                }
                _ => 1.0,
            }
        };
        p[k] = (1.0 - p_stay) * q[k] * d;
    }
    p[kl] += p_stay;
    let total: f64 = p.iter().sum();
    if total > 0.0 {
        p.iter_mut().for_each(|x| *x /= total);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_profile_integrates_to_the_span() {
        let m = [1.0; TOD_BINS];
        let from = 1_704_092_400_000 + 123_456;
        for span in [1, 60_000, TOD_BIN_MS, 3 * DAY_MS + 7_777_777] {
            assert_eq!(integrate(&m, from, from + span), span as f64);
        }
    }
}
