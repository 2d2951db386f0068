//! Beyond the thesis (its §7.4.2 failure case and §8.3 future work): a persistence model that knows the other surfaces and the
//! time of day — strategy `context`, offered beside TPM, never in its place.
//!
//! The thesis's failure case (§7.4.2, RA3): independent per-surface models cannot tell
//! that an item seen on s₁ two hours ago and on s₂ 1 h 59 min ago has most likely switched
//! again, and nothing in TPM says *where* an item went (§8.3). This model combines three
//! pieces of evidence the stored state already holds, at query cost O(surfaces):
//!
//! 1. **Recency** R(s): the item's most recent sighting anywhere (s_l at t_l). It is still
//!    there with the Eq. 7.3 probability P_stay = exp(−(t − t_l)/μ_{i,s_l}) (0 if s_l has
//!    since been observed without it); with 1 − P_stay it moved, to a uniformly chosen
//!    other surface s, weighted by the chance d_s that this agrees with what the robot saw
//!    since — 1 for a surface not observed since t_l, and
//!    (t − t_o)/(t − t_l) for one observed *without* the item at t_o > t_l (if the move
//!    happened uniformly in [t_l, t], that is the chance it happened after t_o): the
//!    other surfaces' negative evidence.
//! 2. **Time of day** H(s): where the item was seen at this time of day, from the per-pair
//!    15-minute histograms ([`PairState::tod`], learning-mode sightings only), smoothed
//!    with weights 1, 4, 1 over the neighbouring bins and a pseudo-count α = [`ALPHA`] per surface.
//! 3. The score is H(s) · R(s), normalised to sum to 1.
//!
//! With a flat time-of-day profile (a random or stationary item) the ranking is the
//! recency ranking (Last Seen corrected by negative evidence); with a daily routine the
//! histogram says where the item goes.

use std::collections::HashMap;

use super::SearchError;
use super::model::{Millis, PairState, TOD_BINS, tod_bin};
use super::query::{effective_mu, item_mean_mu};
use super::update::SurfaceClock;

/// Pseudo-count per surface of the time-of-day histogram.
pub const ALPHA: f64 = 0.25;
/// Kernel over the query's bin and its two neighbours (±15 min).
const KERNEL: [f64; 3] = [1.0, 4.0, 1.0];

/// Scores of every surface (same order as `surfaces`) for `item` at `at`. `slots[k]` is
/// the item's state on `surfaces[k]`; `clocks` may be in any order (missing clocks mean
/// "no negative evidence").
pub fn scores(
    _item: &str,
    at: Millis,
    surfaces: &[String],
    slots: &[Option<&PairState>],
    clocks: &[SurfaceClock],
) -> Result<Vec<f64>, SearchError> {
    let n = surfaces.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    // Last snapshot per surface.
    let last_obs: Vec<Option<Millis>> =
        if clocks.len() == n && clocks.iter().zip(surfaces).all(|(c, s)| &c.surface == s) {
            clocks.iter().map(|c| c.last_snapshot).collect()
        } else {
            let by_name: HashMap<&str, Option<Millis>> = clocks
                .iter()
                .map(|c| (c.surface.as_str(), c.last_snapshot))
                .collect();
            surfaces
                .iter()
                .map(|s| by_name.get(s.as_str()).copied().flatten())
                .collect()
        };

    // Most recent sighting anywhere (ties: surface order).
    let last = slots
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.map(|p| (k, p)))
        .max_by(|a, b| a.1.last_seen.cmp(&b.1.last_seen).then(b.0.cmp(&a.0)));
    let Some((kl, pl)) = last else {
        return Ok(vec![0.0; n]);
    };
    let t_l = pl.last_seen;

    // Recency R.
    let mut r = vec![0.0; n];
    if at <= t_l {
        r[kl] = 1.0;
    } else {
        let p_stay = if pl.present {
            let item_mu = item_mean_mu(slots.iter().flatten().copied());
            let mu = effective_mu(pl, item_mu)
                .or(item_mu)
                .unwrap_or(f64::INFINITY);
            super::model::probability(mu, t_l, at)
        } else {
            0.0
        };
        r[kl] = p_stay;
        let span = (at - t_l) as f64;
        let d: Vec<f64> = (0..n)
            .map(|k| {
                if k == kl && pl.present {
                    0.0
                } else {
                    match last_obs[k] {
                        Some(t_o) if t_o > t_l && slots[k].is_none_or(|p| p.last_seen < t_o) => {
                            ((at - t_o) as f64 / span).clamp(0.0, 1.0)
                        }
                        _ => 1.0,
                    }
                }
            })
            .collect();
        // The destination is uniform over the candidates; d_k is the chance the evidence
        // since t_l is consistent with it (no renormalisation: an item that must have
        // arrived within the last minute is unlikely).
        let m = if pl.present { n - 1 } else { n };
        if m > 0 {
            for k in 0..n {
                r[k] += (1.0 - p_stay) * d[k] / m as f64;
            }
        }
    }

    // Time of day H.
    let b = tod_bin(at) as isize;
    let mut h = vec![ALPHA; n];
    for (k, slot) in slots.iter().enumerate() {
        if let Some(p) = slot
            && p.tod.len() == TOD_BINS
        {
            for (j, w) in KERNEL.iter().enumerate() {
                let bin = (b + j as isize - 1).rem_euclid(TOD_BINS as isize) as usize;
                h[k] += w * p.tod[bin] as f64;
            }
        }
    }

    let mut s: Vec<f64> = h.iter().zip(&r).map(|(h, r)| h * r).collect();
    let total: f64 = s.iter().sum();
    if total > 0.0 {
        for x in &mut s {
            *x /= total;
        }
    }
    Ok(s)
}
