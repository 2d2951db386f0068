//! Beyond the thesis: the *routine* model (strategy `routine`), offered beside TPM.
//!
//! TPM's pairs are independent (thesis §7.4.2's RA3 discussion) and say nothing about
//! where an item went (§8.3). The routine model keeps TPM's μ and adds what the stored
//! pair states already hold about the item's daily routine:
//!
//! 1. **Still there.** Let s_l be the surface of the item's most recent sighting (t_l),
//!    t_s the start of that presence run. If s_l has been observed since without the
//!    item, P_stay = 0. Otherwise the time since the sighting is hazard-weighted,
//!    g = ∫_{t_l}^{t} m(bin(τ)) dτ, where m is how much more (or less) often the item
//!    left s_l in that 15-minute bin than on average — learned removals per sighting in
//!    the bin ([`PairState::left_tod`] / [`PairState::tod`], smoothed over ±15 min and
//!    shrunk towards 1 with [`HAZARD_PRIOR`] pseudo-bins; m = 1 without learned
//!    removals). With a learned μ (Alg. 5), P_stay = exp(−g / μ)·(1 − k / (n + 1))^α, k
//!    the pair's removals and n its learned sightings, α = [`LEAVE_EXPONENT`]: with a
//!    flat profile Eq. 7.3 times the share of sightings *not* followed by a removal. A
//!    pair whose every sighting ended its run (a cell the person only passes through,
//!    seen far less often than it is crossed) has a μ stretched by Alg. 5's sampled
//!    removal time (half the gap to the next observation), and the factor says it is
//!    usually left before the next look. Without one (μ = ∞: never seen to leave while learning, or seen
//!    only in track-only mode) P_stay is the Bayesian predictive of [`stay_probability`]:
//!    the exponential dwell of Eq. 7.2 with an unknown rate, a gamma prior at the
//!    *median* of the item's finite μ ([`PRIOR_QUANTILE`]), updated by the current run's
//!    censored exposure t_l − t_s — an item seen staying for hours stays, a single
//!    track-only sighting carries no dwell at all, and a first sighting on a cell the
//!    person only passes through is not held there by a few long stays elsewhere (the
//!    mean μ the earlier reading used is dominated by them).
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
//!
//! The constants were chosen by measurement (ablation in `bench/RESULTS-search.md`,
//! [`RoutineParams`]).

use std::collections::HashMap;

use super::model::{Millis, PairState, TOD_BIN_MS, TOD_BINS, tod_bin};
use super::query::item_mean_mu;
use super::update::SurfaceClock;

/// Weight (in pseudo-sightings) of the all-day distribution in Q.
pub const PRIOR_WEIGHT: f64 = 2.0;
/// Pseudo-bins of the average removal rate in the time-of-day hazard.
pub const HAZARD_PRIOR: f64 = 2.0;
/// Quantile of the item's finite μ used as the dwell prior of a pair without a learned
/// removal (the median).
pub const PRIOR_QUANTILE: f64 = 0.5;
/// Exponent of the leaving factor on a learned pair's "still there".
pub const LEAVE_EXPONENT: f64 = 0.5;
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
/// `routine` strategy serves (the other values are kept for the measured ablation in
/// `bench/RESULTS-search.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoutineParams {
    /// Weight (pseudo-sightings) of the all-day distribution in Q.
    pub prior_weight: f64,
    /// Pseudo-bins of the average removal rate in the time-of-day hazard.
    pub hazard_prior: f64,
    /// "Still there" of a pair with learned removals: the gamma–exponential posterior
    /// with the current run's censored exposure ([`stay_probability`]) if true, Eq. 7.3's
    /// exponential with μ if false.
    pub posterior_learned: bool,
    /// "Still there" of a pair without a learned removal (μ = ∞, or seen only in
    /// track-only mode): the posterior if true; if false the exponential with the item's
    /// longest finite μ (the earlier reading).
    pub posterior_unlearned: bool,
    /// Prior μ (the gamma prior's scale β) of that posterior: the item's mean finite μ if
    /// negative (the earlier reading), else this quantile of the item's finite μ (0.5:
    /// the median).
    pub prior_quantile: f64,
    /// Exponent α of the leaving factor (1 − k / (n + 1))^α on the "still there" of a pair
    /// with learned removals (k removals, n learned sightings; 0: off).
    pub leave_exponent: f64,
    /// Shape κ of the dwell of a pair with learned removals: 1 is Eq. 7.3's exponential
    /// (memoryless); κ > 1 a Weibull dwell with mean μ whose hazard grows with the time
    /// already spent in the current run (t_l − t_s), conditioned on that run so far.
    pub dwell_shape: f64,
    /// Whether a pair seen only in track-only mode also gets the item's dwell prior
    /// (false: only its own exposure counts).
    pub tracked_prior: bool,
    /// Weight of the two neighbouring bins (±15 min) in Q's time-of-day histogram (the
    /// hazard keeps [`KERNEL`]).
    pub q_neighbour_weight: f64,
    /// Adaptive width of Q's histogram: while it holds fewer than this many (weighted)
    /// sightings at the query's bin, bins 2, 3, … away (up to ±2 h) are added with the
    /// neighbours' weight (0: off). A bin without any sighting keeps the walk back.
    pub q_min_mass: f64,
    /// Recency boost of Q: a surface other than s_l last seen with the item at t_s' gets
    /// Q(s)·(1 + β·exp(−(t_l − t_s') / τ)), renormalised (β = this, 0: off): the cells
    /// the item was on shortly before s_l (the way it came).
    pub recency_boost: f64,
    /// τ of [`RoutineParams::recency_boost`] in ms.
    pub recency_tau_ms: f64,
}

impl RoutineParams {
    pub const DEFAULT: RoutineParams = RoutineParams {
        prior_weight: PRIOR_WEIGHT,
        hazard_prior: HAZARD_PRIOR,
        posterior_learned: false,
        posterior_unlearned: true,
        prior_quantile: PRIOR_QUANTILE,
        leave_exponent: LEAVE_EXPONENT,
        dwell_shape: 1.0,
        tracked_prior: false,
        q_neighbour_weight: 0.25,
        q_min_mass: 0.0,
        recency_boost: 0.0,
        recency_tau_ms: 7_200_000.0,
    };
}

/// Bayesian "still there" for an exponential dwell time with unknown rate λ (Eq. 7.2's
/// model with λ = 1/μ) under a Gamma(1, β) prior, β = `prior_mu` (the routine model
/// passes a quantile of the item's finite μ, see [`RoutineParams::prior_quantile`]; 0 if
/// it has none): after k learned runs of total length k·μ (Alg. 5's
/// μ is their weighted mean) and the current run's censored exposure E = t_l − t_s, the
/// posterior is Gamma(1 + k, β + k·μ + E), and the predictive probability of staying a
/// further `g` (the hazard-weighted time since t_l) is the Lomax survival
/// ((β + k·μ + E) / (β + k·μ + E + g))^(1 + k).
///
/// It keeps an item that has been seen staying for hours where it is, even on a surface
/// it was never seen to leave (where Eq. 7.3 gives no decay at all and the earlier
/// reading borrowed the item's longest μ), and gives a sighting without any learned
/// dwell (k = 0, E = 0, no prior) no weight. A pair seen only in track-only mode has
/// k = 0 and no prior of its own (β = 0): only its exposure counts.
pub fn stay_probability(k: u64, mu: f64, prior_mu: f64, exposure: f64, g: f64) -> f64 {
    let scale = prior_mu + if k > 0 { k as f64 * mu } else { 0.0 } + exposure;
    if g <= 0.0 {
        1.0
    } else if scale <= 0.0 || !scale.is_finite() {
        if scale.is_finite() { 0.0 } else { 1.0 }
    } else {
        (scale / (scale + g)).powf(1.0 + k as f64)
    }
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
        // Hazard-weighted time since the sighting (= span with a flat profile).
        let g = integrate(&hazard_profile(pl, prm.hazard_prior), t_l, at);
        let exposure = (t_l - pl.first_seen).max(0) as f64;
        let learned = pl.observations > 0 && pl.mu.is_finite();
        if learned && pl.mu <= 0.0 {
            0.0
        } else if learned && !prm.posterior_learned {
            let f = if prm.leave_exponent > 0.0 {
                let r = pl.removals as f64 / (pl.observations as f64 + 1.0);
                (1.0 - r).clamp(0.0, 1.0).powf(prm.leave_exponent)
            } else {
                1.0
            };
            if prm.dwell_shape != 1.0 && prm.dwell_shape > 0.0 {
                weibull_stay(pl.mu, prm.dwell_shape, exposure, g) * f
            } else {
                (-g / pl.mu).exp() * f
            }
        } else if learned {
            stay_probability(pl.removals, pl.mu, item_mu.unwrap_or(0.0), exposure, g)
        } else if prm.posterior_unlearned {
            // No learned removal here: an item never seen to move anywhere stays for
            // sure; a pair seen only in track-only mode has no prior of its own.
            let prior_mu = if prm.prior_quantile >= 0.0 {
                mu_quantile(slots, prm.prior_quantile)
            } else {
                item_mu
            };
            match prior_mu {
                None if pl.observations > 0 => 1.0,
                None => stay_probability(0, 0.0, 0.0, exposure, g),
                Some(m) => {
                    let prior = if pl.observations > 0 || prm.tracked_prior {
                        m
                    } else {
                        0.0
                    };
                    stay_probability(0, 0.0, prior, exposure, g)
                }
            }
        } else {
            // The earlier reading: the item's longest finite μ, if any.
            let longest = slots
                .iter()
                .flatten()
                .map(|p| p.mu)
                .filter(|m| m.is_finite())
                .fold(None, |a: Option<f64>, m| Some(a.map_or(m, |a| a.max(m))));
            match longest {
                None => 1.0,
                Some(mu) if mu <= 0.0 => 0.0,
                Some(mu) => (-g / mu).exp(),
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
    let raw = |p: &PairState, bin: isize| -> f64 {
        if p.tod.len() != TOD_BINS {
            return 0.0;
        }
        p.tod[bin.rem_euclid(TOD_BINS as isize) as usize] as f64
    };
    let nw = prm.q_neighbour_weight;
    let mut h: Vec<f64> = slots
        .iter()
        .map(|s| {
            s.map_or(0.0, |p| {
                if nw == KERNEL[0] {
                    smoothed(&p.tod, b)
                } else {
                    raw(p, b as isize) + nw * (raw(p, b as isize - 1) + raw(p, b as isize + 1))
                }
            })
        })
        .collect();
    if prm.q_min_mass > 0.0 && nw > 0.0 {
        let mut mass: f64 = h.iter().sum();
        let mut r: isize = 2;
        while mass > 0.0 && mass < prm.q_min_mass && r <= 8 {
            for (k, slot) in slots.iter().enumerate() {
                if let Some(p) = slot {
                    let add = nw * (raw(p, b as isize - r) + raw(p, b as isize + r));
                    h[k] += add;
                    mass += add;
                }
            }
            r += 1;
        }
    }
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
    let mut q: Vec<f64> = (0..n)
        .map(|k| (h[k] + pw * all[k] / all_total) / (h_total + pw))
        .collect();
    if prm.recency_boost > 0.0 {
        for (k, qk) in q.iter_mut().enumerate() {
            if let Some(s) = slots[k]
                && k != kl
            {
                let age = (t_l - s.last_seen).max(0) as f64;
                *qk *= 1.0 + prm.recency_boost * (-age / prm.recency_tau_ms).exp();
            }
        }
        let total: f64 = q.iter().sum();
        if total > 0.0 {
            q.iter_mut().for_each(|x| *x /= total);
        }
    }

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

/// P(a Weibull dwell of shape `shape` and mean `mu` lasts a further `g` | it has lasted
/// `exposure`), all in ms.
fn weibull_stay(mu: f64, shape: f64, exposure: f64, g: f64) -> f64 {
    let scale = mu / gamma(1.0 + 1.0 / shape);
    let h = |x: f64| (x.max(0.0) / scale).powf(shape);
    (-(h(exposure + g) - h(exposure))).exp()
}

/// Γ(x) for x > 0 (Lanczos, g = 7; relative error ~1e-13).
fn gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

/// The `q` quantile (the lower one at a tie) of the item's finite μ; `None` if it has
/// none. O(pairs log pairs).
fn mu_quantile(slots: &[Option<&PairState>], q: f64) -> Option<f64> {
    let mut mus: Vec<f64> = slots
        .iter()
        .flatten()
        .map(|p| p.mu)
        .filter(|m| m.is_finite())
        .collect();
    if mus.is_empty() {
        return None;
    }
    mus.sort_unstable_by(f64::total_cmp);
    let i = ((mus.len() - 1) as f64 * q.clamp(0.0, 1.0)).floor() as usize;
    Some(mus[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stay_probability_is_the_lomax_predictive() {
        let h = 3_600_000.0;
        // No learned dwell, no prior, no exposure: no reason to stay.
        assert_eq!(stay_probability(0, 0.0, 0.0, 0.0, h), 0.0);
        // Seen staying 8 h (no removal learned): staying 20 min more is likely.
        let p = stay_probability(0, 0.0, 0.0, 8.0 * h, h / 3.0);
        assert!((p - 24.0 / 25.0).abs() < 1e-12, "{p}");
        // More exposure, more staying; longer gaps, less.
        assert!(stay_probability(0, 0.0, h, 2.0 * h, h) > stay_probability(0, 0.0, h, 0.0, h));
        assert!(stay_probability(3, h, h, 0.0, 2.0 * h) < stay_probability(3, h, h, 0.0, h));
        // Many learned runs: the posterior concentrates at rate 1/μ (Eq. 7.3).
        let p = stay_probability(100_000, h, 0.0, 0.0, h);
        assert!((p - (-1.0f64).exp()).abs() < 1e-4, "{p}");
        // No time since the sighting: certainly still there.
        assert_eq!(stay_probability(0, 0.0, 0.0, 0.0, 0.0), 1.0);
    }

    /// A person at work for 5 h, never seen to leave work while learning, is not sent home
    /// by the time-of-day distribution (the earlier reading borrowed the item's longest μ).
    #[test]
    fn a_long_stay_on_a_never_left_surface_stays() {
        use super::super::model::FixedSampler;
        use super::super::update::{GapStats, Snapshot, UpdateMode, apply_snapshot};
        let h: Millis = 3_600_000;
        let day0: Millis = 1_704_067_200_000; // midnight UTC
        let surfaces = vec!["home".to_string(), "work".to_string()];
        let mut clocks = vec![SurfaceClock::new("home"), SurfaceClock::new("work")];
        let mut pairs: Vec<Vec<PairState>> = vec![vec![], vec![]];
        let mut gaps = GapStats::default();
        let mut snap = |s: usize, t: Millis, seen: bool, mode: UpdateMode| {
            let items = if seen { vec!["p".to_string()] } else { vec![] };
            let sn = Snapshot {
                surface: surfaces[s].clone(),
                time: t,
                items,
            };
            apply_snapshot(
                &mut clocks[s],
                &mut gaps,
                &mut pairs[s],
                &sn,
                &FixedSampler(0.0),
                mode,
            )
            .unwrap();
        };
        // Ten days at home around the clock, with short learned trips out at 08:00.
        for d in 0..10 {
            for hh in 0..24 {
                let t = day0 + d * 24 * h + hh * h;
                if hh == 8 {
                    snap(0, t, false, UpdateMode::Learn);
                } else {
                    snap(0, t, true, UpdateMode::Learn);
                }
            }
        }
        // Day 11: at work from 09:00 to 14:00 (sightings learned), gone from home.
        let d11 = day0 + 10 * 24 * h;
        snap(0, d11 + 9 * h, false, UpdateMode::Learn);
        for hh in 9..=14 {
            snap(1, d11 + hh * h, true, UpdateMode::Learn);
        }
        assert!(pairs[1][0].mu.is_infinite() && pairs[0][0].mu.is_finite());
        let slots: Vec<Option<&PairState>> = pairs.iter().map(|p| p.first()).collect();
        let at = d11 + 14 * h + 20 * 60_000;
        let p = scores(at, &surfaces, &slots, &clocks);
        assert!(p[1] > p[0], "work {} vs home {}", p[1], p[0]);
        let old = RoutineParams {
            posterior_unlearned: false,
            ..RoutineParams::DEFAULT
        };
        let q = scores_with(&old, at, &surfaces, &slots, &clocks);
        assert!(
            q[1] < p[1],
            "the earlier reading decays faster: {} vs {}",
            q[1],
            p[1]
        );
    }

    /// A first sighting on a cell the person only passes through (never seen to leave it
    /// while learning): the median μ of the item (short transit cells) lets it move on
    /// to where it usually is at this time; the mean μ (dominated by the long stays at home
    /// and at work) held it on the transit cell.
    #[test]
    fn a_first_sighting_in_transit_moves_on() {
        let min: Millis = 60_000;
        let t_l: Millis = 1_704_067_200_000 + 8 * 60 * min; // 08:00 UTC
        let names = ["home", "work", "c1", "c2", "c3", "c4", "c5"];
        let surfaces: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        let mut pairs: Vec<PairState> = names
            .iter()
            .map(|s| {
                let mut p = PairState::new("person", s, t_l - 600 * min);
                p.present = false;
                p.observations = 10;
                p.removals = 5;
                p.mu = 5.0 * min as f64;
                p.tod = vec![1; TOD_BINS];
                p
            })
            .collect();
        pairs[0].mu = 8.0 * 60.0 * min as f64;
        pairs[1].mu = 9.0 * 60.0 * min as f64;
        // At work around 08:15 on every learned day.
        for b in tod_bin(t_l)..tod_bin(t_l) + 3 {
            pairs[1].tod[b] = 40;
        }
        // Just seen on c5 for the first time (learned, never seen to leave it).
        let c5 = &mut pairs[6];
        (c5.first_seen, c5.last_seen, c5.present) = (t_l, t_l, true);
        (c5.observations, c5.removals, c5.mu) = (1, 0, f64::INFINITY);
        let slots: Vec<Option<&PairState>> = pairs.iter().map(Some).collect();
        let at = t_l + 15 * min;
        let best = |p: &[f64]| (0..p.len()).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
        let p = scores(at, &surfaces, &slots, &[]);
        assert_eq!(names[best(&p)], "work", "{p:?}");
        let mean = RoutineParams {
            prior_quantile: -1.0,
            ..RoutineParams::DEFAULT
        };
        let q = scores_with(&mean, at, &surfaces, &slots, &[]);
        assert_eq!(names[best(&q)], "c5", "{q:?}");
        assert_eq!(mu_quantile(&slots, 0.5), Some(5.0 * min as f64));
    }

    /// The leaving factor: a pair whose sightings are mostly followed by a removal keeps
    /// the item less than Eq. 7.3 alone says; one with many sightings per run barely moves.
    #[test]
    fn the_leaving_factor_discounts_pass_through_pairs() {
        let min: Millis = 60_000;
        let t_l: Millis = 1_704_067_200_000 + 8 * 60 * min;
        let surfaces = vec!["cell".to_string(), "home".to_string()];
        let mut cell = PairState::new("person", "cell", t_l);
        (cell.observations, cell.removals, cell.mu) = (4, 4, 6.0 * min as f64);
        cell.tod = vec![1; TOD_BINS];
        let mut home = PairState::new("person", "home", t_l - 600 * min);
        home.present = false;
        (home.observations, home.removals, home.mu) = (200, 4, 600.0 * min as f64);
        home.tod = vec![1; TOD_BINS];
        let at = t_l + 5 * min;
        let off = RoutineParams {
            leave_exponent: 0.0,
            ..RoutineParams::DEFAULT
        };
        let with = scores(at, &surfaces, &[Some(&cell), Some(&home)], &[]);
        let without = scores_with(&off, at, &surfaces, &[Some(&cell), Some(&home)], &[]);
        assert!(with[0] < without[0], "{with:?} vs {without:?}");
        // Home seen 200 times in 4 runs: the factor is (1 − 4/201)^0.5 ≈ 0.99.
        let (mut h2, mut c2) = (home.clone(), cell.clone());
        (h2.present, h2.last_seen, h2.first_seen) = (true, at - min, t_l - 600 * min);
        c2.last_seen = t_l - 700 * min;
        c2.present = false;
        let a = scores(at, &surfaces, &[Some(&c2), Some(&h2)], &[]);
        let b = scores_with(&off, at, &surfaces, &[Some(&c2), Some(&h2)], &[]);
        assert!((a[1] - b[1]).abs() < 0.01, "{a:?} vs {b:?}");
    }

    #[test]
    fn weibull_dwell_of_shape_one_is_eq_7_3() {
        assert!((gamma(1.0) - 1.0).abs() < 1e-12);
        assert!((gamma(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-12);
        assert!((gamma(5.0) - 24.0).abs() < 1e-9);
        let (mu, g) = (600_000.0, 250_000.0);
        // Shape 1: memoryless, the exposure does not matter.
        for e in [0.0, 1e6] {
            assert!((weibull_stay(mu, 1.0, e, g) - (-g / mu).exp()).abs() < 1e-12);
        }
        // Shape 2: the longer the run so far, the likelier it ends now.
        assert!(weibull_stay(mu, 2.0, 1e6, g) < weibull_stay(mu, 2.0, 0.0, g));
    }

    #[test]
    fn flat_profile_integrates_to_the_span() {
        let m = [1.0; TOD_BINS];
        let from = 1_704_092_400_000 + 123_456;
        for span in [1, 60_000, TOD_BIN_MS, 3 * DAY_MS + 7_777_777] {
            assert_eq!(integrate(&m, from, from + span), span as f64);
        }
    }
}
