//! Ranking of a fitted dataset: π (thesis Eq. 5.2), ψ (Eq. 6.3 as `docs/thesis-map.md` reads
//! it) and Φ (Eq. 6.1).
//!
//! - Hard clusters: each point goes to its most responsible component.
//! - `π_c = mean pairwise distance within c × |dataset| / |c|` for clusters with |c| ≥ 2,
//!   the distance being Euclidean over (x, y, θ) with the wrapped angular difference;
//!   `π = min_c π_c` (ties: lowest component index). Smaller is better.
//! - `ψ = Σ w_j·before_j / Σ w_j` over the chosen cluster, `w_j = N(p_j; μ_c, Σ_c)`.
//! - `Φ = α·π/δ + (1 − α)·ψ`.

use super::gmm::{Gmm, Point};

/// π_c of one cluster (Eq. 5.2); `None` below 2 points. Exact O(|c|²) over all pairs, on
/// structure-of-arrays data with four independent accumulators so the inner loop
/// vectorises; for wrapped angles |θ_a − θ_b| < 2π, so `|wrap(d)| = min(|d|, 2π − |d|)`.
pub fn cluster_pi(points: &[Point], dataset_size: usize) -> Option<f64> {
    let m = points.len();
    if m < 2 {
        return None;
    }
    let xs: Vec<f64> = points.iter().map(|p| p[0]).collect();
    let ys: Vec<f64> = points.iter().map(|p| p[1]).collect();
    let ts: Vec<f64> = points.iter().map(|p| p[2]).collect();
    let two_pi = 2.0 * std::f64::consts::PI;
    #[inline(always)]
    fn dist(xi: f64, yi: f64, ti: f64, x: f64, y: f64, t: f64, two_pi: f64) -> f64 {
        let dx = xi - x;
        let dy = yi - y;
        let a = (ti - t).abs();
        let dt = a.min(two_pi - a);
        (dx * dx + dy * dy + dt * dt).sqrt()
    }
    let mut sum = 0.0;
    for i in 0..m - 1 {
        let (xi, yi, ti) = (xs[i], ys[i], ts[i]);
        let (x, y, t) = (&xs[i + 1..], &ys[i + 1..], &ts[i + 1..]);
        let mut acc = [0.0f64; 4];
        let chunks = x.len() / 4;
        for c in 0..chunks {
            for (l, a) in acc.iter_mut().enumerate() {
                let j = 4 * c + l;
                *a += dist(xi, yi, ti, x[j], y[j], t[j], two_pi);
            }
        }
        let mut tail = 0.0;
        for j in 4 * chunks..x.len() {
            tail += dist(xi, yi, ti, x[j], y[j], t[j], two_pi);
        }
        sum += (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail;
    }
    let mean = 2.0 * sum / (m as f64 * (m as f64 - 1.0));
    Some(mean * dataset_size as f64 / m as f64)
}

/// The chosen cluster of a dataset.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranked {
    /// Component index of the chosen cluster.
    pub cluster: usize,
    pub cluster_size: usize,
    pub pi: f64,
    /// π_c of every component (`None` below 2 points).
    pub cluster_pis: Vec<Option<f64>>,
}

/// Chooses the cluster with the smallest π_c. `None` when no cluster has 2 points.
/// Labels ≥ `k` (points a background component explains) belong to no cluster, but
/// count in |dataset|.
pub fn rank(points: &[Point], labels: &[usize], k: usize) -> Option<Ranked> {
    let mut members: Vec<Vec<Point>> = vec![Vec::new(); k];
    for (p, &l) in points.iter().zip(labels) {
        if let Some(m) = members.get_mut(l) {
            m.push(*p);
        }
    }
    let cluster_pis: Vec<Option<f64>> = members
        .iter()
        .map(|c| cluster_pi(c, points.len()))
        .collect();
    let mut best: Option<(usize, f64)> = None;
    for (c, pi) in cluster_pis.iter().enumerate() {
        if let Some(pi) = pi
            && best.is_none_or(|(_, b)| *pi < b)
        {
            best = Some((c, *pi));
        }
    }
    best.map(|(cluster, pi)| Ranked {
        cluster,
        cluster_size: members[cluster].len(),
        pi,
        cluster_pis,
    })
}

/// ψ of cluster `cluster`: the likelihood-weighted mean of the `before` flags of its points.
pub fn psi(gmm: &Gmm, cluster: usize, points: &[Point], labels: &[usize], before: &[bool]) -> f64 {
    let logs: Vec<(f64, bool)> = points
        .iter()
        .zip(labels)
        .zip(before)
        .filter(|((_, l), _)| **l == cluster)
        .map(|((p, _), b)| (gmm.component_log_density(cluster, p), *b))
        .collect();
    let m = logs.iter().map(|x| x.0).fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return 0.0;
    }
    let (mut num, mut den) = (0.0, 0.0);
    for (l, b) in logs {
        let w = (l - m).exp();
        den += w;
        if b {
            num += w;
        }
    }
    if den > 0.0 { num / den } else { 0.0 }
}

/// Φ = α·π/δ + (1 − α)·ψ (Eq. 6.1 with π normalised by δ).
pub fn phi(pi: f64, psi: f64, alpha: f64, delta: f64) -> f64 {
    alpha * pi / delta + (1.0 - alpha) * psi
}
