//! The one deterministic random-number module of SPAT: stable hashing (FNV-1a), the
//! SplitMix64 generator and mixer, seed derivation for datasets and sub-streams, and the
//! normal samplers. Written out so that draws never change with the Rust toolchain or a
//! crate upgrade (std's `DefaultHasher` and `rand`'s `StdRng` promise no stability across
//! versions).
//!
//! Three normal samplers exist because three streams are already relied on:
//! - [`box_muller`] (the cosine branch of Box–Muller from two uniforms) is the sampler of
//!   [`SplitMix64::normal`] and, over `rand`'s xoshiro256++, of [`std_normal`] (EM
//!   sampling, the block and synthetic generators);
//! - [`ziggurat_normal`] is `rand_distr`'s ziggurat `StandardNormal`, the stream of the
//!   demo crowd generator (its placements, and so the household experiment, depend on it).

/// FNV-1a (64 bit) over a sequence of byte chunks.
pub fn fnv1a64(chunks: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for chunk in chunks {
        for b in *chunk {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// FNV-1a (64 bit) of one string.
pub fn fnv1a64_str(s: &str) -> u64 {
    fnv1a64(&[s.as_bytes()])
}

/// One SplitMix64 step from state `x`: a well-mixed 64-bit hash of `x`
/// (`SplitMix64::new(x).next_u64()`).
#[inline]
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Stable seed for a keyed sub-problem (a dataset key, a task name) of a seed:
/// `splitmix64(seed ^ splitmix64(fnv1a64(key)))`. Independent of platform, Rust version
/// and the order sub-problems are run in.
pub fn derive_seed(seed: u64, key: &str) -> u64 {
    splitmix64(seed ^ splitmix64(fnv1a64_str(key)))
}

/// Seed of a sub-stream `(a, b)` (e.g. a K value and a fold) of a seed.
pub fn sub_seed(seed: u64, a: u64, b: u64) -> u64 {
    splitmix64(
        splitmix64(seed ^ a.wrapping_mul(0xA24B_AED4_963E_E407))
            ^ b.wrapping_mul(0x9FB2_1C65_1E98_DF25),
    )
}

/// A standard normal from two uniforms in [0, 1) by the cosine branch of Box–Muller
/// (`u1` is mapped to (0, 1] so the logarithm is finite).
#[inline]
pub fn box_muller(u1: f64, u2: f64) -> f64 {
    let u1 = 1.0 - u1;
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A standard normal from any `rand` generator by [`box_muller`] on two draws of
/// `random::<f64>()` (the stream EM sampling and the block/synthetic generators use).
pub fn std_normal<R: rand::Rng + ?Sized>(rng: &mut R) -> f64 {
    use rand::RngExt;
    let u1: f64 = rng.random();
    let u2: f64 = rng.random();
    box_muller(u1, u2)
}

/// A standard normal by `rand_distr`'s ziggurat (`StandardNormal`): the stream of the demo
/// crowd generator, kept so its placements stay what they were.
pub fn ziggurat_normal<R: rand::Rng + ?Sized>(rng: &mut R) -> f64 {
    use rand_distr::Distribution;
    rand_distr::StandardNormal.sample(rng)
}

/// SplitMix64 (Steele, Lea, Flood 2014).
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// A generator for a sub-stream keyed by `key` (e.g. a run index).
    pub fn derive(seed: u64, key: &[u8]) -> Self {
        SplitMix64::new(fnv1a64(&[&seed.to_le_bytes(), key]))
    }

    pub fn next_u64(&mut self) -> u64 {
        let out = splitmix64(self.state);
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        out
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn range_f64(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in [0, n) (n > 0), by rejection (no modulo bias).
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0);
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let x = self.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }

    /// Standard normal ([`box_muller`], cosine branch).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        box_muller(u1, u2)
    }

    pub fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            let j = self.below(i as u64 + 1) as usize;
            v.swap(i, j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_and_splitmix_are_stable() {
        // FNV-1a test vector ("a") and SplitMix64's reference first output for seed 0.
        assert_eq!(fnv1a64(&[b"a"]), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(SplitMix64::new(0).next_u64(), 0xe220_a839_7b1d_cdaf);
        // The portable generator of bench/sklearn_compare.py: first output for seed 1.
        assert_eq!(SplitMix64::new(1).next_u64(), 0x910A_2DEC_8902_5CC1);
        assert_eq!(splitmix64(0), 0xe220_a839_7b1d_cdaf);
    }

    #[test]
    fn samplers_are_the_documented_streams() {
        use rand::SeedableRng;
        use rand::rngs::Xoshiro256PlusPlus;
        let mut a = Xoshiro256PlusPlus::seed_from_u64(3);
        let mut b = a.clone();
        let z = std_normal(&mut a);
        let u1: f64 = rand::RngExt::random(&mut b);
        let u2: f64 = rand::RngExt::random(&mut b);
        assert_eq!(z.to_bits(), box_muller(u1, u2).to_bits());
        let mut c = Xoshiro256PlusPlus::seed_from_u64(4);
        let mut d = c.clone();
        let n = rand_distr::Normal::new(0.0, 1.0).unwrap();
        for _ in 0..100 {
            let x: f64 = rand_distr::Distribution::sample(&n, &mut d);
            assert_eq!(ziggurat_normal(&mut c), x);
        }
    }

    #[test]
    fn normal_has_unit_moments() {
        let mut r = SplitMix64::new(7);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.05, "{var}");
    }
}
