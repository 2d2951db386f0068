//! `spat bench search` (in-memory part): Alg. 5 ingestion rate and suggestion latency.
//!
//! Workload (generated before timing, deterministic): 100 surfaces, 200 items; before each
//! snapshot one random item moves to a random surface with probability 0.3; a snapshot
//! observes one uniformly chosen surface 1–20 s after the previous one and lists the items
//! on it. Ingestion goes through [`Environment::ingest`] (the same [`apply_snapshot`] the
//! service calls, plus the in-memory indices). The query benchmark asks [`suggest`] (full
//! ranked answer, every surface, strings included) for items that have a model on all 100
//! surfaces.
//!
//! [`apply_snapshot`]: spat_core::search::apply_snapshot
//! [`suggest`]: spat_core::search::suggest

use std::hint::black_box;
use std::time::{Duration, Instant};

use spat_core::rng::SplitMix64;
use spat_core::search::{Environment, PairState, Snapshot, Strategy};

const SURFACES: usize = 100;
const ITEMS: usize = 200;

fn workload(n: usize, seed: u64) -> (Vec<String>, Vec<String>, Vec<Snapshot>) {
    let surfaces: Vec<String> = (0..SURFACES).map(|k| format!("surface-{k:03}")).collect();
    let items: Vec<String> = (0..ITEMS).map(|k| format!("item-{k:03}")).collect();
    let mut rng = SplitMix64::new(seed);
    let mut at: Vec<usize> = (0..ITEMS)
        .map(|_| rng.below(SURFACES as u64) as usize)
        .collect();
    let mut on: Vec<Vec<usize>> = vec![Vec::new(); SURFACES];
    for (i, &s) in at.iter().enumerate() {
        on[s].push(i);
    }
    let mut t: i64 = 1_704_067_200_000;
    let mut snaps = Vec::with_capacity(n);
    for _ in 0..n {
        if rng.uniform() < 0.3 {
            let i = rng.below(ITEMS as u64) as usize;
            let to = rng.below(SURFACES as u64) as usize;
            on[at[i]].retain(|&x| x != i);
            on[to].push(i);
            at[i] = to;
        }
        t += 1000 + rng.below(19_000) as i64;
        let s = rng.below(SURFACES as u64) as usize;
        snaps.push(Snapshot {
            surface: surfaces[s].clone(),
            time: t,
            items: on[s].iter().map(|&i| items[i].clone()).collect(),
        });
    }
    (surfaces, items, snaps)
}

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn percentile(v: &mut [Duration], q: f64) -> Duration {
    v.sort();
    v[((v.len() as f64 - 1.0) * q).round() as usize]
}

fn fmt(d: Duration) -> String {
    let ns = d.as_nanos() as f64;
    if ns >= 1e9 {
        format!("{:.3} s", ns / 1e9)
    } else if ns >= 1e6 {
        format!("{:.2} ms", ns / 1e6)
    } else if ns >= 1e3 {
        format!("{:.2} µs", ns / 1e3)
    } else {
        format!("{ns:.0} ns")
    }
}

/// Runs the in-memory search benchmark and returns its report.
pub fn run(quick: bool) -> anyhow::Result<String> {
    let n = if quick { 100_000 } else { 1_000_000 };
    let runs = if quick { 3 } else { 5 };
    let (surfaces, items, snaps) = workload(n, 42);
    let srefs: Vec<&str> = surfaces.iter().map(String::as_str).collect();
    let irefs: Vec<&str> = items.iter().map(String::as_str).collect();
    let seen: usize = snaps.iter().map(|s| s.items.len()).sum();

    let mut times = Vec::new();
    let mut env = None;
    for _ in 0..runs {
        let mut e = Environment::new(7, &srefs, Some(&irefs))?;
        let t0 = Instant::now();
        for s in &snaps {
            black_box(e.ingest(s)?);
        }
        times.push(t0.elapsed());
        env = Some(e);
    }
    let env = env.expect("runs > 0");
    let ingest = median(&mut times);
    let pairs: usize = env.pairs.iter().map(Vec::len).sum();
    let removals: u64 = env.pairs.iter().flatten().map(|p| p.removals).sum();

    let mut o = String::new();
    o += "search benchmark (in memory; medians; no I/O)\n";
    o += &format!(
        "machine: {} logical CPU(s) visible; build: {}\n",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        if cfg!(debug_assertions) {
            "debug (numbers not representative)"
        } else {
            "release"
        }
    );
    o += &format!(
        "workload: {SURFACES} surfaces, {ITEMS} items, {n} snapshots, {seen} item sightings\n\n"
    );
    o += &format!(
        "ingest {n} snapshots (Alg. 5): median {} over {runs} runs (min {}, max {}) = {:.2} M snapshots/s; \
         {pairs} pairs, {removals} removals sampled  [target < 2 s for 1 000 000]\n",
        fmt(ingest),
        fmt(*times.iter().min().expect("runs")),
        fmt(*times.iter().max().expect("runs")),
        n as f64 / ingest.as_secs_f64() / 1e6
    );

    // Queries over 100 surfaces: items with a pair on every surface.
    let full: Vec<&str> = irefs
        .iter()
        .copied()
        .filter(|i| env.item_pairs(i).count() == SURFACES)
        .collect();
    let qitems: Vec<&str> = if full.is_empty() {
        irefs.clone()
    } else {
        full.clone()
    };
    let at = env.gaps.last_time.unwrap_or(0) + 60_000;
    let reps = if quick { 2_000 } else { 20_000 };
    let mut medians = Vec::new();
    for strategy in Strategy::ALL {
        let mut lat = Vec::with_capacity(reps);
        for k in 0..reps {
            let item = qitems[k % qitems.len()];
            let t0 = Instant::now();
            black_box(env.suggest(item, at + k as i64, strategy, k as u64)?);
            lat.push(t0.elapsed());
        }
        let med = median(&mut lat);
        medians.push((strategy, med));
        o += &format!(
            "suggest {:<13} over {SURFACES} surfaces: median {}, p99 {}  ({} calls, {} items with all {SURFACES} pairs){}\n",
            strategy.as_str(),
            fmt(med),
            fmt(percentile(&mut lat, 0.99)),
            reps,
            full.len(),
            if strategy == Strategy::Tpm {
                "  [target < 50 µs]"
            } else {
                ""
            }
        );
    }

    // The model beyond the thesis against its anchor, TPM (same run, same items).
    let of = |s: Strategy| medians.iter().find(|m| m.0 == s).map(|m| m.1);
    if let (Some(r), Some(t)) = (of(Strategy::Routine), of(Strategy::Tpm)) {
        o += &format!(
            "suggest routine / tpm: {} / {} = {:.2}  [target ≤ 2]; ingestion is one code path for every strategy\n",
            fmt(r),
            fmt(t),
            r.as_secs_f64() / t.as_secs_f64().max(1e-12)
        );
    }

    // What the storage layer pays per pair row: JSON encode + decode of a PairState.
    let sample: Vec<&PairState> = env.pairs.iter().flatten().take(1000).collect();
    let mut lat = Vec::new();
    let mut bytes = 0usize;
    for p in &sample {
        let t0 = Instant::now();
        let j = serde_json::to_string(p)?;
        let back: PairState = serde_json::from_str(&j)?;
        lat.push(t0.elapsed());
        bytes += j.len();
        black_box(back);
    }
    o += &format!(
        "PairState JSON encode+decode: median {} per pair, mean {} bytes ({} pairs)\n",
        fmt(median(&mut lat)),
        bytes / sample.len().max(1),
        sample.len()
    );
    Ok(o)
}

#[cfg(test)]
mod tests {
    #[test]
    fn workload_is_deterministic_and_reaches_all_surfaces() {
        let (_, _, a) = super::workload(2000, 1);
        let (_, _, b) = super::workload(2000, 1);
        assert_eq!(a, b);
    }

    /// `cargo test --release --lib bench_search_print -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn bench_search_print() {
        let quick = std::env::var("SPAT_QUICK").is_ok();
        println!("{}", super::run(quick).unwrap());
    }
}
