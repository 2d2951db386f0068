//! The text a pair state is stored as (`persistence_pairs.state`).
//!
//! Written as a JSON array, the pair's fields in a fixed order without their names and
//! without the item and surface (the row's own columns), the two time-of-day histograms
//! with each run of two or more empty bins folded into one negative number:
//!
//! ```text
//! [2, first_seen, last_seen, present, observations, removals, mu_weighted_sum_us,
//!  mu, mu_history, tod, left_tod]
//! ```
//!
//! `mu` is `null` for ∞, `mu_weighted_sum_us` `null` when absent; a histogram `[-49,1,5,-45]`
//! is 49 zeros, 1, 5 and 45 zeros, and `[]` an empty one. Each snapshot rewrites the
//! states of its surface, so their size is what the commit writes (docs/design.md, "A
//! snapshot"). While most time-of-day bins are empty, as in the first days of a robot, a
//! state takes a third of the named JSON object; once every bin has counts, about 85 %.
//! A state stored as the named object, [`PairState`]'s serde form (before this form
//! existed), still decodes.

use serde::{Deserialize, Serialize};
use spat_core::search::{Millis, PairState, mu_serde};

/// The first element of the array: the version of this form.
const VERSION: u8 = 2;

#[derive(Serialize, Deserialize)]
struct Stored(
    u8,
    Millis,
    Millis,
    bool,
    u64,
    u64,
    Option<u128>,
    #[serde(with = "mu_serde")] f64,
    Vec<f64>,
    Vec<i64>,
    Vec<i64>,
);

/// Folds every run of two or more zeros into `-(run length)`.
fn fold(bins: &[u32]) -> Vec<i64> {
    let mut out = Vec::new();
    let mut zeros = 0i64;
    let flush = |out: &mut Vec<i64>, zeros: &mut i64| {
        match *zeros {
            0 => {}
            1 => out.push(0),
            z => out.push(-z),
        }
        *zeros = 0;
    };
    for &b in bins {
        if b == 0 {
            zeros += 1;
        } else {
            flush(&mut out, &mut zeros);
            out.push(i64::from(b));
        }
    }
    flush(&mut out, &mut zeros);
    out
}

/// The inverse of [`fold`]; refuses counts out of range and absurd lengths.
fn unfold(folded: &[i64]) -> Result<Vec<u32>, String> {
    const MAX_BINS: i64 = 1 << 16;
    let mut out = Vec::new();
    for &v in folded {
        if v < 0 {
            if v < -MAX_BINS || out.len() as i64 - v > MAX_BINS {
                return Err("a time-of-day histogram is too long".into());
            }
            out.resize(out.len() + (-v) as usize, 0);
        } else {
            out.push(u32::try_from(v).map_err(|_| "a time-of-day count is out of range")?);
        }
    }
    Ok(out)
}

/// The stored text of `p`.
pub fn encode(p: &PairState) -> Result<String, String> {
    let s = Stored(
        VERSION,
        p.first_seen,
        p.last_seen,
        p.present,
        p.observations,
        p.removals,
        p.mu_weighted_sum_us,
        p.mu,
        p.mu_history.clone(),
        fold(&p.tod),
        fold(&p.left_tod),
    );
    serde_json::to_string(&s).map_err(|e| e.to_string())
}

/// The state of `item` on `surface` stored as `text` (either form).
pub fn decode(item: &str, surface: &str, text: &str) -> Result<PairState, String> {
    let at = |e: String| format!("stored state of {item}@{surface}: {e}");
    if !text.trim_start().starts_with('[') {
        let p: PairState = serde_json::from_str(text).map_err(|e| at(e.to_string()))?;
        if p.item != item || p.surface != surface {
            return Err(at(format!("names {}@{}", p.item, p.surface)));
        }
        return Ok(p);
    }
    let Stored(
        version,
        first_seen,
        last_seen,
        present,
        observations,
        removals,
        sum,
        mu,
        hist,
        tod,
        left,
    ) = serde_json::from_str(text).map_err(|e| at(e.to_string()))?;
    if version != VERSION {
        return Err(at(format!("unknown stored form {version}")));
    }
    Ok(PairState {
        item: item.to_string(),
        surface: surface.to_string(),
        first_seen,
        last_seen,
        present,
        observations,
        removals,
        mu_history: hist,
        mu_weighted_sum_us: sum,
        mu,
        tod: unfold(&tod).map_err(at)?,
        left_tod: unfold(&left).map_err(at)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn bins() -> impl Strategy<Value = Vec<u32>> {
        prop_oneof![
            Just(Vec::new()),
            proptest::collection::vec(prop_oneof![3 => Just(0u32), 1 => 0u32..2000], 96),
            proptest::collection::vec(any::<u32>(), 0..200),
        ]
    }

    fn mu() -> impl Strategy<Value = f64> {
        // As the model keeps them: whole microseconds, or ∞.
        prop_oneof![
            Just(f64::INFINITY),
            (0u64..(1u64 << 50)).prop_map(|us| us as f64 / 1000.0)
        ]
    }

    fn state() -> impl Strategy<Value = PairState> {
        (
            (
                any::<i64>(),
                any::<i64>(),
                any::<bool>(),
                any::<u64>(),
                any::<u64>(),
            ),
            proptest::option::of(any::<u128>()),
            mu(),
            proptest::collection::vec(mu().prop_filter("finite", |m| m.is_finite()), 0..40),
            bins(),
            bins(),
        )
            .prop_map(|((fs, ls, present, obs, rem), sum, mu, hist, tod, left)| {
                PairState {
                    item: "cup".into(),
                    surface: "shelf".into(),
                    first_seen: fs,
                    last_seen: ls,
                    present,
                    observations: obs,
                    removals: rem,
                    mu_history: hist,
                    mu_weighted_sum_us: sum,
                    mu,
                    tod,
                    left_tod: left,
                }
            })
    }

    proptest! {
        /// Decoding gives back exactly the state encoded (the memo of `persistence` and
        /// the replay tests rely on it).
        #[test]
        fn a_state_survives_its_stored_form(p in state()) {
            let text = encode(&p).unwrap();
            prop_assert_eq!(decode("cup", "shelf", &text).unwrap(), p);
        }

        #[test]
        fn folding_is_never_longer_and_inverts(b in bins()) {
            let f = fold(&b);
            prop_assert!(f.len() <= b.len());
            prop_assert_eq!(unfold(&f).unwrap(), b);
        }
    }

    #[test]
    fn the_stored_form_is_exact_and_a_third_of_the_object() {
        let mut p = PairState::new("d", "s5", 1_600_002_820_000);
        p.present = false;
        p.observations = 16;
        p.removals = 2;
        p.mu = 31_491.487;
        p.mu_history = vec![24_762.386, 31_491.487];
        p.mu_weighted_sum_us = Some(87_745_360);
        p.tod = vec![0; 96];
        p.tod[49] = 1;
        p.tod[50] = 5;
        p.left_tod = vec![0; 96];
        p.left_tod[51] = 2;
        let text = encode(&p).unwrap();
        assert_eq!(
            text,
            "[2,1600002820000,1600002820000,false,16,2,87745360,31491.487,\
             [24762.386,31491.487],[-49,1,5,-45],[-51,2,-44]]"
        );
        let named = serde_json::to_string(&p).unwrap();
        assert!(
            text.len() * 3 < named.len(),
            "{} vs {}",
            text.len(),
            named.len()
        );
        // The named object (the form stored before) decodes to the same state.
        assert_eq!(decode("d", "s5", &named).unwrap(), p);
        // ∞ is null; an empty histogram stays empty, one of zeros stays zeros.
        let fresh = PairState::new("d", "s5", 7);
        let t = encode(&fresh).unwrap();
        assert_eq!(t, "[2,7,7,true,0,0,null,null,[],[],[]]");
        assert_eq!(decode("d", "s5", &t).unwrap(), fresh);
        assert_eq!(unfold(&fold(&[0; 96])).unwrap(), vec![0; 96]);
    }

    #[test]
    fn a_damaged_or_foreign_text_is_refused() {
        let named = serde_json::to_string(&PairState::new("cup", "shelf", 1)).unwrap();
        assert!(decode("book", "shelf", &named).is_err());
        for bad in [
            "[3,7,7,true,0,0,null,null,[],[],[]]",
            "[2,7,7,true,0,0,null,null,[],[-70000],[]]",
            "[2,7,7,true,0,0,null,null,[],[5000000000],[]]",
            "[2,7,7,true,0,0,null,null,[]]",
            "not json",
        ] {
            assert!(decode("cup", "shelf", bad).is_err(), "{bad}");
        }
    }
}
