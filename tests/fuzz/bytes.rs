//! Decoding fuzzer bytes into numbers: the same bytes give the same input under every engine
//! (bolero's random engine in `cargo test`, libFuzzer under `cargo bolero`), and an exhausted
//! input reads as zeros, so every byte string is a valid input.

/// A cursor over fuzzer bytes.
pub struct Bytes<'a> {
    data: &'a [u8],
}

/// Floats that break naive numerics.
const SPECIAL: [f64; 12] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN_POSITIVE,
    f64::EPSILON,
    5e-324,
    1e-300,
];

impl<'a> Bytes<'a> {
    /// A cursor at the start of `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data }
    }

    /// The next byte (0 once exhausted).
    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    /// The next 8 bytes as a little-endian integer.
    pub fn u64(&mut self) -> u64 {
        (0..8).fold(0, |acc, k| acc | u64::from(self.byte()) << (8 * k))
    }

    /// A value in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        usize::from(self.byte()) % n
    }

    /// A float uniform in [0, 1) from 4 bytes.
    pub fn unit(&mut self) -> f64 {
        let x = (0..4).fold(0u32, |acc, k| acc | u32::from(self.byte()) << (8 * k));
        f64::from(x) / 4_294_967_296.0
    }

    /// A float in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Usually `physical` (a value the caller draws in its physical range), sometimes a special
    /// float or an arbitrary bit pattern.
    pub fn float_or(&mut self, physical: impl FnOnce(&mut Self) -> f64) -> f64 {
        match self.byte() {
            0..=199 => physical(self),
            200..=229 => SPECIAL[self.below(SPECIAL.len())],
            230..=239 => -SPECIAL[self.below(SPECIAL.len())],
            _ => f64::from_bits(self.u64()),
        }
    }

    /// A float of any magnitude: sign, mantissa in [0, 1) and a decimal exponent in -40..40, or
    /// a special float or arbitrary bits.
    pub fn any_float(&mut self) -> f64 {
        self.float_or(|b| {
            let sign = if b.byte() & 1 == 0 { 1.0 } else { -1.0 };
            let exponent = b.below(81) as i32 - 40;
            sign * b.unit() * 10f64.powi(exponent)
        })
    }
}
