//! `combine: {sample: ...}`: `n` points in the box the parameters' ranges
//! span, the same on every machine for the same seed.
//!
//! Latin hypercube (`lhs`): each range is cut into `n` equal strata and
//! every stratum of every parameter holds exactly one sample; which
//! stratum goes with which sample is a seeded random permutation per
//! parameter, and the point inside the stratum is a seeded jitter.
//! `random` places each coordinate uniformly in its range.
//!
//! The generator is SplitMix64 (Steele, Lea and Flood, 2014): tiny,
//! fully specified, and good enough for placing samples; it is written
//! here so the values never change with a dependency's version.

/// The SplitMix64 sequence from a seed.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        mix(self.state)
    }

    /// Uniform in `0..bound` (`bound > 0`), by the high half of a 128-bit
    /// product: no division, and a bias below 2^-40 for any bound we use.
    pub fn below(&mut self, bound: u64) -> u64 {
        ((u128::from(self.next_u64()) * u128::from(bound)) >> 64) as u64
    }
}

/// SplitMix64's output function: a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform fraction in [0, 1) with 24 bits: coarse enough that
/// `stratum + fraction` never rounds up into the next stratum, even for a
/// million strata.
fn fraction24(bits: u64) -> f64 {
    (bits >> 40) as f64 / (1u64 << 24) as f64
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Lhs,
    Random,
}

impl Method {
    pub const SPELLINGS: &'static [&'static str] = &["lhs", "random"];

    pub fn as_str(self) -> &'static str {
        match self {
            Method::Lhs => "lhs",
            Method::Random => "random",
        }
    }
}

/// The samples of one sweep: coordinate `j` of sample `k` on demand.
#[derive(Debug, Clone)]
pub struct Sampler {
    method: Method,
    n: u64,
    seed: u64,
    /// `(from, to)` of each sampled parameter.
    ranges: Vec<(f64, f64)>,
    /// LHS: the stratum of sample `k` in parameter `j` is `strata[j][k]`.
    strata: Vec<Vec<u32>>,
}

impl Sampler {
    /// `n` must be at most `u32::MAX` (the caller's case limit is far below).
    pub fn new(method: Method, n: u64, seed: u64, ranges: Vec<(f64, f64)>) -> Self {
        let strata = match method {
            Method::Random => Vec::new(),
            Method::Lhs => {
                let mut rng = SplitMix64::new(seed);
                ranges.iter().map(|_| permutation(n as u32, &mut rng)).collect()
            }
        };
        Self { method, n, seed, ranges, strata }
    }

    pub fn len(&self) -> u64 {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Coordinate `j` of sample `k`.
    pub fn value(&self, j: usize, k: u64) -> f64 {
        let (from, to) = self.ranges[j];
        // Each coordinate's jitter is its own draw, found without walking
        // the sequence: sample k of a shard costs the same as sample 0.
        let bits = mix(self.seed ^ mix(((j as u64) << 40) ^ k ^ 0x5EED_0000_0000_0000));
        let t = match self.method {
            Method::Lhs => (f64::from(self.strata[j][k as usize]) + fraction24(bits)) / self.n as f64,
            Method::Random => (bits >> 11) as f64 / (1u64 << 53) as f64,
        };
        from + (to - from) * t
    }
}

/// A uniformly random permutation of `0..n` (Fisher–Yates).
fn permutation(n: u32, rng: &mut SplitMix64) -> Vec<u32> {
    let mut p: Vec<u32> = (0..n).collect();
    for i in (1..p.len()).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        p.swap(i, j);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_its_published_sequence() {
        // The first outputs for seed 0 (as in the reference implementation).
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn every_stratum_of_every_parameter_holds_one_sample() {
        for (n, seed) in [(1u64, 7u64), (10, 7), (97, 1), (1000, 123_456)] {
            let s = Sampler::new(Method::Lhs, n, seed, vec![(-10.0, 35.0), (60.0, 80.0), (0.0, 1.0)]);
            for (j, (from, to)) in [(-10.0, 35.0), (60.0, 80.0), (0.0, 1.0)].into_iter().enumerate() {
                let mut hits = vec![0u32; n as usize];
                for k in 0..n {
                    let x = s.value(j, k);
                    assert!((from..to).contains(&x), "{x} outside {from}..{to}");
                    hits[((x - from) / (to - from) * n as f64).floor() as usize] += 1;
                }
                assert!(hits.iter().all(|&h| h == 1), "n {n}, parameter {j}: {hits:?}");
            }
        }
    }

    #[test]
    fn the_strata_and_jitter_are_pinned_so_every_machine_draws_the_same() {
        // Computed by an independent implementation of the same algorithm
        // (SplitMix64, Fisher–Yates by multiply-high, 24-bit jitter).
        let s = Sampler::new(Method::Lhs, 8, 7, vec![(0.0, 8.0), (0.0, 8.0)]);
        assert_eq!(s.strata, [[7, 4, 6, 1, 2, 5, 0, 3], [4, 1, 5, 3, 6, 7, 0, 2]]);
        assert_eq!((0..3).map(|k| s.value(0, k)).collect::<Vec<_>>(), [7.344788432121277, 4.492161273956299, 6.505514919757843]);
    }

    #[test]
    fn samples_follow_the_seed_only() {
        let a = Sampler::new(Method::Lhs, 50, 7, vec![(0.0, 1.0)]);
        let b = Sampler::new(Method::Lhs, 50, 7, vec![(0.0, 1.0)]);
        let c = Sampler::new(Method::Lhs, 50, 8, vec![(0.0, 1.0)]);
        let col = |s: &Sampler| (0..50).map(|k| s.value(0, k)).collect::<Vec<_>>();
        assert_eq!(col(&a), col(&b));
        assert_ne!(col(&a), col(&c));
        let r = Sampler::new(Method::Random, 200, 3, vec![(5.0, 6.0)]);
        assert!((0..200).all(|k| (5.0..6.0).contains(&r.value(0, k))));
    }
}
