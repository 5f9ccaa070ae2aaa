//! A counter-based random generator: every draw is a pure function of (seed, run, stream, counter),
//! so run k of a Monte Carlo is the same whoever computes it, in any order, with no shared state.
//!
//! The stream key hashes its words with the SplitMix64 finaliser (Steele, Lea and Flood, "Fast
//! splittable pseudorandom number generators", OOPSLA 2014; the constants of Vigna's
//! `splitmix64.c`); the draws then follow the SplitMix64 sequence from that key. Normals come
//! from the Box-Muller transform (Box and Muller, Ann. Math. Statist. 29, 1958).

use core::f64::consts::TAU;

use crate::math::{cos, ln, sin, sqrt};

/// The golden-ratio increment of SplitMix64.
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// The SplitMix64 finaliser (a bijection of u64 with full avalanche).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// One independent stream of draws, keyed by a list of words (seed, run, what, ...).
#[derive(Debug, Clone)]
pub struct Stream {
    state: u64,
}

impl Stream {
    /// The stream of `key`: different keys give independent streams.
    pub fn new(key: &[u64]) -> Self {
        let state = key
            .iter()
            .fold(GOLDEN, |h, &w| mix(h ^ mix(w.wrapping_add(GOLDEN))));
        Self { state }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix(self.state)
    }

    /// A uniform draw in (0, 1] (53 random bits; never 0, so its logarithm is finite).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A pair of independent standard normal draws (Box-Muller).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let radius = sqrt(-2.0 * ln(self.uniform()));
        let angle = TAU * self.uniform();
        (radius * cos(angle), radius * sin(angle))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_pure_functions_of_their_key() {
        let mut a = Stream::new(&[42, 7, 1]);
        let mut b = Stream::new(&[42, 7, 1]);
        let mut c = Stream::new(&[42, 7, 2]);
        let x: [u64; 4] = core::array::from_fn(|_| a.next_u64());
        let y: [u64; 4] = core::array::from_fn(|_| b.next_u64());
        let z: [u64; 4] = core::array::from_fn(|_| c.next_u64());
        assert_eq!(x, y);
        assert_ne!(x, z);
    }

    #[test]
    fn normals_have_unit_variance() {
        let mut s = Stream::new(&[1, 2, 3]);
        let n = 20_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let (u, v) = s.normal_pair();
            sum += u + v;
            sum2 += u * u + v * v;
        }
        let mean = sum / (2 * n) as f64;
        let var = sum2 / (2 * n) as f64 - mean * mean;
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((var - 1.0).abs() < 0.03, "variance {var}");
    }
}
