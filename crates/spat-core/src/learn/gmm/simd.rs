//! The vectorised E-step of [`super::em`] (`docs/thesis-map.md`, "How EM is computed").
//!
//! Points are held as structure-of-arrays (`x`, `y`, `θ` columns padded to a multiple of
//! [`LANES`]) and processed [`LANES`] at a time: every component's log-density, the
//! log-sum-exp, the responsibilities and the sufficient statistics are computed lane by
//! lane, so the compiler turns each step into vector instructions. `exp` is evaluated by
//! a polynomial ([`exp_cut`]) instead of a libm call, and the per-point `ln Σ` of the
//! log-likelihood becomes one `ln` of a product per block of points.
//!
//! Determinism: every operation is an IEEE-754 add, multiply, divide, compare or integer
//! bit operation (no fused multiply-add, no reassociation), and every sum runs in a fixed
//! order (per lane, then lanes in order), so the result is the same bit for bit on the
//! generic, AVX2 and AVX-512 code paths, on any thread, for a given input.

use super::{Compiled, Point};
use std::f64::consts::{PI, TAU};

/// Points per block.
pub const LANES: usize = 8;

/// Relative weights below `e^CUT` (2.3e-16, below the resolution of a sum of
/// weights ≥ 1) are treated as 0.
pub const CUT: f64 = -36.0;

/// Blocks whose products of weight sums share one `ln`.
const PROD_BLOCKS: usize = 8;

/// Points as padded columns.
#[derive(Debug, Clone, Default)]
pub struct Soa {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub t: Vec<f64>,
    /// Points (without the padding).
    pub n: usize,
}

impl Soa {
    pub fn new(points: &[Point]) -> Soa {
        let n = points.len();
        let padded = n.div_ceil(LANES) * LANES;
        let mut s = Soa {
            x: Vec::with_capacity(padded),
            y: Vec::with_capacity(padded),
            t: Vec::with_capacity(padded),
            n,
        };
        for p in points {
            s.x.push(p[0]);
            s.y.push(p[1]);
            s.t.push(p[2]);
        }
        // Padding lanes hold finite values (0) and get weight 0.
        s.x.resize(padded, 0.0);
        s.y.resize(padded, 0.0);
        s.t.resize(padded, 0.0);
        s
    }

    fn blocks(&self) -> usize {
        self.x.len() / LANES
    }
}

/// `e^x` for `x > CUT` (and `x ≤ 0`), 0 at or below `CUT` (including `−∞`). Cody–Waite
/// reduction `x = k·ln 2 + r`, `|r| ≤ ½ ln 2`, a degree-12 Taylor polynomial of `e^r`
/// (truncation error < 2e-16 relative) and `2^k` built from its exponent bits.
#[inline(always)]
pub fn exp_cut(x: f64) -> f64 {
    const LOG2E: f64 = std::f64::consts::LOG2_E;
    // ln 2 split so that k·LN2_HI is exact for |k| < 2^20 (fdlibm's constants).
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    // 1.5·2^52: adding it rounds to an integer held in the low mantissa bits.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let keep = x > CUT;
    let xc = if keep { x } else { CUT };
    let y = xc * LOG2E + SHIFT;
    let kf = y - SHIFT;
    let r = (xc - kf * LN2_HI) - kf * LN2_LO;
    let mut p = 1.0 / 479_001_600.0;
    p = p * r + 1.0 / 39_916_800.0;
    p = p * r + 1.0 / 3_628_800.0;
    p = p * r + 1.0 / 362_880.0;
    p = p * r + 1.0 / 40_320.0;
    p = p * r + 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    let k = (y.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
    let scale = f64::from_bits((k.wrapping_add(1023) as u64) << 52);
    if keep { p * scale } else { 0.0 }
}

/// Wraps a difference of two wrapped angles to (−π, π] (`wrap_fast` of the scalar code:
/// the same result, written as selects of constants so that it vectorises).
#[inline(always)]
fn wrap_diff(d: f64) -> f64 {
    let down = if d > PI { TAU } else { 0.0 };
    let up = if d <= -PI { TAU } else { 0.0 };
    (d - down) + up
}

/// Per-lane sums of one component's statistics (see `em::Stats`).
#[derive(Debug, Clone, Copy)]
pub struct LaneStats {
    pub s0: [f64; LANES],
    pub s1: [[f64; LANES]; 3],
    /// xx, xy, xθ, yy, yθ, θθ
    pub s2: [[f64; LANES]; 6],
}

impl Default for LaneStats {
    fn default() -> Self {
        LaneStats {
            s0: [0.0; LANES],
            s1: [[0.0; LANES]; 3],
            s2: [[0.0; LANES]; 6],
        }
    }
}

/// `(s0, s1, s2)` summed over lanes in lane order.
impl LaneStats {
    pub fn reduce(&self) -> (f64, [f64; 3], [f64; 6]) {
        let sum = |a: &[f64; LANES]| a.iter().fold(0.0, |s, v| s + v);
        (
            sum(&self.s0),
            [sum(&self.s1[0]), sum(&self.s1[1]), sum(&self.s1[2])],
            [
                sum(&self.s2[0]),
                sum(&self.s2[1]),
                sum(&self.s2[2]),
                sum(&self.s2[3]),
                sum(&self.s2[4]),
                sum(&self.s2[5]),
            ],
        )
    }
}

/// Scratch space of [`pass`], reused across EM iterations.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    e: Vec<[f64; LANES]>,
    live: Vec<bool>,
    pub acc: Vec<LaneStats>,
}

/// One fused E/M pass over `soa`: the total log-likelihood under `compiled` (and the
/// background term `lbg = log w₀ + log density`, `−∞` for none), the summed background
/// responsibility, and in `scratch.acc` the per-lane statistics of every component about
/// its current mean.
pub fn pass(soa: &Soa, compiled: &[Compiled], lbg: f64, scratch: &mut Scratch) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked just above).
            return unsafe { pass_avx512::<true>(soa, compiled, lbg, scratch) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { pass_avx2::<true>(soa, compiled, lbg, scratch) };
        }
    }
    pass_generic::<true>(soa, compiled, lbg, scratch)
}

/// The log-likelihood of [`pass`] alone (no statistics), for scoring.
pub fn log_likelihood(soa: &Soa, compiled: &[Compiled], lbg: f64, scratch: &mut Scratch) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked just above).
            return unsafe { pass_avx512::<false>(soa, compiled, lbg, scratch).0 };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { pass_avx2::<false>(soa, compiled, lbg, scratch).0 };
        }
    }
    pass_generic::<false>(soa, compiled, lbg, scratch).0
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn pass_avx512<const STATS: bool>(
    soa: &Soa,
    compiled: &[Compiled],
    lbg: f64,
    scratch: &mut Scratch,
) -> (f64, f64) {
    pass_generic::<STATS>(soa, compiled, lbg, scratch)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn pass_avx2<const STATS: bool>(
    soa: &Soa,
    compiled: &[Compiled],
    lbg: f64,
    scratch: &mut Scratch,
) -> (f64, f64) {
    pass_generic::<STATS>(soa, compiled, lbg, scratch)
}

/// [`pass`] without a feature check (the portable code path; tests compare it with the
/// dispatched one); without `STATS`, only the log-likelihood.
///
/// A component whose relative weight is below `e^CUT` in every lane of a block
/// contributes exactly 0 there, so its `exp` and statistics are skipped (the result is
/// the same as without skipping).
#[inline(always)]
pub fn pass_generic<const STATS: bool>(
    soa: &Soa,
    compiled: &[Compiled],
    lbg: f64,
    scratch: &mut Scratch,
) -> (f64, f64) {
    let k = compiled.len();
    scratch.e.clear();
    scratch.e.resize(k, [0.0; LANES]);
    scratch.live.clear();
    scratch.live.resize(k, false);
    scratch.acc.clear();
    scratch.acc.resize(k, LaneStats::default());
    let e = &mut scratch.e[..];
    let live = &mut scratch.live[..];
    let acc = &mut scratch.acc[..];
    let mut tot = [0.0f64; LANES];
    let mut r0 = [0.0f64; LANES];
    let mut log_prod = 0.0;
    let mut run_prod = 1.0f64;
    let full = soa.n / LANES;
    for b in 0..soa.blocks() {
        let o = b * LANES;
        let xs: &[f64; LANES] = soa.x[o..o + LANES].try_into().expect("block");
        let ys: &[f64; LANES] = soa.y[o..o + LANES].try_into().expect("block");
        let ts: &[f64; LANES] = soa.t[o..o + LANES].try_into().expect("block");
        let mut w = [1.0f64; LANES];
        if b >= full {
            for (l, wl) in w.iter_mut().enumerate() {
                if o + l >= soa.n {
                    *wl = 0.0;
                }
            }
        }
        // Log-densities and their maximum.
        let mut m = [lbg; LANES];
        for (c, el) in compiled.iter().zip(e.iter_mut()) {
            log_prob_lanes(c, xs, ys, ts, el);
            for (ml, &lp) in m.iter_mut().zip(el.iter()) {
                *ml = if lp > *ml { lp } else { *ml };
            }
        }
        // Relative weights, their sum and the log-likelihood.
        let mut s = [0.0f64; LANES];
        let mut bg = [0.0f64; LANES];
        for l in 0..LANES {
            bg[l] = exp_cut(lbg - m[l]);
            s[l] = bg[l];
        }
        for (el, lv) in e.iter_mut().zip(live.iter_mut()) {
            let mut any = false;
            for l in 0..LANES {
                any |= el[l] - m[l] > CUT;
            }
            *lv = any;
            if !any {
                continue;
            }
            for l in 0..LANES {
                el[l] = exp_cut(el[l] - m[l]);
                s[l] += el[l];
            }
        }
        let mut inv = [0.0f64; LANES];
        let mut prod = 1.0;
        for l in 0..LANES {
            tot[l] += w[l] * m[l];
            inv[l] = w[l] / s[l];
            r0[l] += bg[l] * inv[l];
            prod *= if w[l] > 0.0 { s[l] } else { 1.0 };
        }
        // s ≤ K + 1 ≤ 52: a product of 64 of them (< 1e110) stays far from overflow.
        run_prod *= prod;
        if b % PROD_BLOCKS == PROD_BLOCKS - 1 {
            log_prod += run_prod.ln();
            run_prod = 1.0;
        }
        if !STATS {
            continue;
        }
        // Responsibilities into the statistics about each current mean.
        for (((c, el), st), _) in compiled
            .iter()
            .zip(e.iter())
            .zip(acc.iter_mut())
            .zip(live.iter())
            .filter(|x| *x.1)
        {
            let mut r = [0.0f64; LANES];
            let mut d0 = [0.0f64; LANES];
            let mut d1 = [0.0f64; LANES];
            let mut d2 = [0.0f64; LANES];
            for l in 0..LANES {
                r[l] = el[l] * inv[l];
                d0[l] = xs[l] - c.mean[0];
                d1[l] = ys[l] - c.mean[1];
                d2[l] = wrap_diff(ts[l] - c.mean[2]);
            }
            let mut rd = [[0.0f64; LANES]; 3];
            for l in 0..LANES {
                rd[0][l] = r[l] * d0[l];
                rd[1][l] = r[l] * d1[l];
                rd[2][l] = r[l] * d2[l];
            }
            add_lanes(&mut st.s0, &r);
            add_lanes(&mut st.s1[0], &rd[0]);
            add_lanes(&mut st.s1[1], &rd[1]);
            add_lanes(&mut st.s1[2], &rd[2]);
            add_prod(&mut st.s2[0], &rd[0], &d0);
            add_prod(&mut st.s2[1], &rd[0], &d1);
            add_prod(&mut st.s2[2], &rd[0], &d2);
            add_prod(&mut st.s2[3], &rd[1], &d1);
            add_prod(&mut st.s2[4], &rd[1], &d2);
            add_prod(&mut st.s2[5], &rd[2], &d2);
        }
    }
    let total = tot.iter().fold(0.0, |a, v| a + v) + (log_prod + run_prod.ln());
    (total, r0.iter().fold(0.0, |a, v| a + v))
}

/// `log w + log N(x; μ, Σ)` of one component for a block of points.
#[inline(always)]
fn log_prob_lanes(
    c: &Compiled,
    xs: &[f64; LANES],
    ys: &[f64; LANES],
    ts: &[f64; LANES],
    out: &mut [f64; LANES],
) {
    let a = &c.linv;
    let mut d0 = [0.0f64; LANES];
    let mut d1 = [0.0f64; LANES];
    let mut d2 = [0.0f64; LANES];
    for l in 0..LANES {
        d0[l] = xs[l] - c.mean[0];
    }
    for l in 0..LANES {
        d1[l] = ys[l] - c.mean[1];
    }
    for l in 0..LANES {
        d2[l] = wrap_diff(ts[l] - c.mean[2]);
    }
    for l in 0..LANES {
        let z0 = a[0] * d0[l];
        let z1 = a[1] * d0[l] + a[2] * d1[l];
        let z2 = a[3] * d0[l] + a[4] * d1[l] + a[5] * d2[l];
        out[l] = c.log_norm - 0.5 * (z0 * z0 + z1 * z1 + z2 * z2);
    }
}

#[inline(always)]
fn add_lanes(acc: &mut [f64; LANES], v: &[f64; LANES]) {
    for (a, b) in acc.iter_mut().zip(v) {
        *a += b;
    }
}

#[inline(always)]
fn add_prod(acc: &mut [f64; LANES], u: &[f64; LANES], v: &[f64; LANES]) {
    for ((a, b), c) in acc.iter_mut().zip(u).zip(v) {
        *a += b * c;
    }
}

/// Squared wrapped distance of every point of `soa` to `c`, into `out` (padded length).
#[inline(always)]
fn dist2_generic(soa: &Soa, c: &Point, out: &mut [f64]) {
    for (((o, x), y), t) in out.iter_mut().zip(&soa.x).zip(&soa.y).zip(&soa.t) {
        let d0 = x - c[0];
        let d1 = y - c[1];
        let d2 = wrap_diff(t - c[2]);
        *o = d0 * d0 + d1 * d1 + d2 * d2;
    }
}

/// `out[i] = min(out[i], dist2(point i, c))` and the sum of the new `out` over the first
/// `soa.n` entries (summed in point order).
#[inline(always)]
fn min_dist2_generic(soa: &Soa, c: &Point, closest: &[f64], out: &mut [f64]) -> f64 {
    dist2_generic(soa, c, out);
    for (o, &cl) in out.iter_mut().zip(closest) {
        *o = if *o < cl { *o } else { cl };
    }
    out[..soa.n].iter().fold(0.0, |a, v| a + v)
}

/// Distances of every point to `c` (see [`min_dist2`]), vectorised where the CPU allows.
pub fn dist2_all(soa: &Soa, c: &Point, out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { dist2_avx2(soa, c, out) };
        }
    }
    dist2_generic(soa, c, out)
}

/// `min(closest, dist2(·, c))` into `out`, and its sum over the real points.
pub fn min_dist2(soa: &Soa, c: &Point, closest: &[f64], out: &mut [f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { min_dist2_avx2(soa, c, closest, out) };
        }
    }
    min_dist2_generic(soa, c, closest, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn dist2_avx2(soa: &Soa, c: &Point, out: &mut [f64]) {
    dist2_generic(soa, c, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn min_dist2_avx2(soa: &Soa, c: &Point, closest: &[f64], out: &mut [f64]) -> f64 {
    min_dist2_generic(soa, c, closest, out)
}

/// Neighbour rank whose distance measures density (see `em::dense_half`).
pub const DENSITY_RANK: usize = 4;

/// For every point of `soa`, the squared distance to its `DENSITY_RANK`-th nearest
/// neighbour among `sample` (rank 0 the nearest), into `out` (padded length).
pub fn rank_dist2(soa: &Soa, sample: &[Point], out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked just above).
            return unsafe { rank_dist2_avx512(soa, sample, out) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { rank_dist2_avx2(soa, sample, out) };
        }
    }
    rank_dist2_generic(soa, sample, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn rank_dist2_avx512(soa: &Soa, sample: &[Point], out: &mut [f64]) {
    rank_dist2_generic(soa, sample, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn rank_dist2_avx2(soa: &Soa, sample: &[Point], out: &mut [f64]) {
    rank_dist2_generic(soa, sample, out)
}

/// [`rank_dist2`] without a feature check. Keeps the `DENSITY_RANK + 1` smallest
/// distances of each lane sorted by a branch-free insertion (a min/max per rank).
#[inline(always)]
pub fn rank_dist2_generic(soa: &Soa, sample: &[Point], out: &mut [f64]) {
    for b in 0..soa.blocks() {
        let o = b * LANES;
        let xs: &[f64; LANES] = soa.x[o..o + LANES].try_into().expect("block");
        let ys: &[f64; LANES] = soa.y[o..o + LANES].try_into().expect("block");
        let ts: &[f64; LANES] = soa.t[o..o + LANES].try_into().expect("block");
        let mut near = [[f64::INFINITY; LANES]; DENSITY_RANK + 1];
        for q in sample {
            for l in 0..LANES {
                let d0 = xs[l] - q[0];
                let d1 = ys[l] - q[1];
                let d2 = wrap_diff(ts[l] - q[2]);
                let mut d = d0 * d0 + d1 * d1 + d2 * d2;
                for nr in near.iter_mut() {
                    let lo = if d < nr[l] { d } else { nr[l] };
                    d = if d < nr[l] { nr[l] } else { d };
                    nr[l] = lo;
                }
            }
        }
        out[o..o + LANES].copy_from_slice(&near[DENSITY_RANK]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::gmm::Component;
    use crate::rng::SplitMix64;

    fn cloud(n: usize, seed: u64) -> Vec<Point> {
        let mut g = SplitMix64::new(seed);
        (0..n)
            .map(|_| {
                [
                    g.range_f64(-1.0, 1.0),
                    g.range_f64(-1.0, 1.0),
                    g.range_f64(-PI, PI),
                ]
            })
            .collect()
    }

    fn mixture() -> Vec<Compiled> {
        let comps = [
            ([0.2, -0.1, 3.0], 0.3),
            ([-0.5, 0.4, -3.1], 0.5),
            ([0.0, 0.0, 0.0], 0.2),
        ];
        comps
            .iter()
            .enumerate()
            .map(|(i, (m, w))| {
                let c = Component {
                    weight: *w,
                    mean: *m,
                    covariance: [[0.04, 0.01, 0.0], [0.01, 0.09, 0.02], [0.0, 0.02, 0.5]],
                };
                Compiled::new(&c, i).unwrap()
            })
            .collect()
    }

    /// The dispatched (vector) pass and the portable one agree bit for bit, with and
    /// without a background, on a length that is not a multiple of the block.
    #[test]
    fn vector_and_portable_paths_agree() {
        let pts = cloud(1003, 4);
        let soa = Soa::new(&pts);
        let comp = mixture();
        for lbg in [f64::NEG_INFINITY, -2.5] {
            let mut a = Scratch::default();
            let mut b = Scratch::default();
            let ra = pass(&soa, &comp, lbg, &mut a);
            let rb = pass_generic::<true>(&soa, &comp, lbg, &mut b);
            assert_eq!(ra.0.to_bits(), rb.0.to_bits());
            assert_eq!(ra.1.to_bits(), rb.1.to_bits());
            for (x, y) in a.acc.iter().zip(&b.acc) {
                assert_eq!(format!("{:?}", x.reduce()), format!("{:?}", y.reduce()));
            }
            // The total is the sum of the per-point log-densities (log-sum-exp by libm).
            let direct: f64 = pts
                .iter()
                .map(|p| {
                    let mut ls: Vec<f64> = comp.iter().map(|c| c.log_prob(p).0).collect();
                    ls.push(lbg);
                    let m = ls.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                    m + ls.iter().map(|l| (l - m).exp()).sum::<f64>().ln()
                })
                .sum();
            assert!(
                (ra.0 - direct).abs() < 1e-9 * direct.abs(),
                "{} vs {direct}",
                ra.0
            );
            // The statistics are those of the scalar responsibilities.
            for (j, lanes) in a.acc.iter().enumerate() {
                let (mut s0, mut s1, mut s2) = (0.0, [0.0; 3], [0.0; 6]);
                for p in &pts {
                    let mut ls: Vec<f64> = comp.iter().map(|c| c.log_prob(p).0).collect();
                    ls.push(lbg);
                    let m = ls.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                    let tot: f64 = ls.iter().map(|l| (l - m).exp()).sum();
                    let r = (ls[j] - m).exp() / tot;
                    let d = super::super::diff(p, &comp[j].mean);
                    s0 += r;
                    for q in 0..3 {
                        s1[q] += r * d[q];
                    }
                    let pairs = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
                    for (q, (u, v)) in pairs.iter().enumerate() {
                        s2[q] += r * d[*u] * d[*v];
                    }
                }
                let (v0, v1, v2) = lanes.reduce();
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
                assert!(close(v0, s0), "s0 {v0} vs {s0}");
                assert!(
                    v1.iter().zip(&s1).all(|(a, b)| close(*a, *b)),
                    "{v1:?} vs {s1:?}"
                );
                assert!(
                    v2.iter().zip(&s2).all(|(a, b)| close(*a, *b)),
                    "{v2:?} vs {s2:?}"
                );
            }
        }
        let sample = cloud(256, 5);
        let mut r1 = vec![0.0; soa.x.len()];
        let mut r2 = vec![0.0; soa.x.len()];
        rank_dist2(&soa, &sample, &mut r1);
        rank_dist2_generic(&soa, &sample, &mut r2);
        assert_eq!(r1, r2);
        // The rank distance is the fifth smallest distance to the sample.
        let mut d: Vec<f64> = sample
            .iter()
            .map(|q| super::super::dist2(&pts[7], q))
            .collect();
        d.sort_by(f64::total_cmp);
        assert_eq!(r1[7], d[DENSITY_RANK]);
    }

    #[test]
    fn exp_cut_matches_libm() {
        let mut worst: f64 = 0.0;
        let mut x = 0.0;
        while x > CUT {
            let a = exp_cut(x);
            let b = x.exp();
            worst = worst.max(((a - b) / b).abs());
            x -= 0.000_731;
        }
        assert!(worst < 4e-16, "worst relative error {worst}");
        assert_eq!(exp_cut(0.0), 1.0);
        assert_eq!(exp_cut(CUT), 0.0);
        assert_eq!(exp_cut(-1e300), 0.0);
        assert_eq!(exp_cut(f64::NEG_INFINITY), 0.0);
    }
}
