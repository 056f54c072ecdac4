//! Where a driver's decisions come from: a seeded PRNG in the test suite ([`Rng`]), the
//! fuzzer's input in a cargo-fuzz target ([`Bytes`]), and, to write seeds for those targets, a
//! PRNG whose decisions are recorded in the byte format ([`Recorder`]).
//!
//! The byte format, one decision after another (little-endian):
//! - `below(n)`: nothing for n <= 1, one byte mod n for n <= 256, else two bytes mod n;
//! - `chance(p)`: one byte b, true when b / 256 < p (so byte 0 is true, 255 false);
//! - `uniform(a, b)`: two bytes u, a + (b - a) * u / 65536;
//! - `raw_f64()`: eight bytes, the value's bits.
//!
//! An exhausted input answers 0, false, `a` and 0.0 and says so ([`Choices::exhausted`]); the
//! drivers end their run there.

use crate::rng::Rng;

pub trait Choices {
    fn below(&mut self, n: usize) -> usize;
    fn chance(&mut self, p: f64) -> bool;
    fn uniform(&mut self, a: f64, b: f64) -> f64;
    /// Any 64 bits as a value: mostly huge, tiny or NaN.
    fn raw_f64(&mut self) -> f64;
    /// True once a byte input ran out (never for a PRNG).
    fn exhausted(&self) -> bool {
        false
    }
    /// A value as an importer might pass it: mostly in [-1, 1], sometimes NaN, ±Inf, large,
    /// subnormal or any bits at all.
    fn value(&mut self) -> f64 {
        match self.below(24) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e7,
            4 => self.raw_f64(),
            5 => f64::MIN_POSITIVE / 4.0,
            _ => self.uniform(-1.0, 1.0),
        }
    }
}

impl Choices for Rng {
    fn below(&mut self, n: usize) -> usize {
        Rng::below(self, n)
    }
    fn chance(&mut self, p: f64) -> bool {
        Rng::chance(self, p)
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        Rng::uniform(self, a, b)
    }
    fn raw_f64(&mut self) -> f64 {
        f64::from_bits(self.next_u64())
    }
}

/// The decisions a fuzzer's input spells, in the format above.
pub struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
    exhausted: bool,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Bytes<'a> {
        Bytes { data, at: 0, exhausted: false }
    }

    fn take<const K: usize>(&mut self) -> Option<[u8; K]> {
        match self.data.get(self.at..self.at + K) {
            Some(bytes) => {
                self.at += K;
                Some(bytes.try_into().expect("K bytes"))
            }
            None => {
                self.exhausted = true;
                None
            }
        }
    }
}

impl Choices for Bytes<'_> {
    fn below(&mut self, n: usize) -> usize {
        match n {
            0 | 1 => 0,
            2..=256 => self.take::<1>().map_or(0, |[b]| b as usize % n),
            _ => self.take::<2>().map_or(0, |b| u16::from_le_bytes(b) as usize % n),
        }
    }
    fn chance(&mut self, p: f64) -> bool {
        self.take::<1>().is_some_and(|[b]| f64::from(b) / 256.0 < p)
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.take::<2>().map_or(a, |u| a + (b - a) * f64::from(u16::from_le_bytes(u)) / 65536.0)
    }
    fn raw_f64(&mut self) -> f64 {
        self.take::<8>().map_or(0.0, f64::from_le_bytes)
    }
    fn exhausted(&self) -> bool {
        self.exhausted
    }
}

/// A PRNG whose decisions are written down in the byte format: replayed through [`Bytes`] they
/// make the same run (up to the 16-bit resolution of `uniform`).
pub struct Recorder {
    pub rng: Rng,
    pub bytes: Vec<u8>,
}

impl Choices for Recorder {
    fn below(&mut self, n: usize) -> usize {
        let r = Rng::below(&mut self.rng, n);
        match n {
            0 | 1 => {}
            2..=256 => self.bytes.push(r as u8),
            _ => self.bytes.extend_from_slice(&(r as u16).to_le_bytes()),
        }
        r
    }
    fn chance(&mut self, p: f64) -> bool {
        let r = Rng::chance(&mut self.rng, p);
        self.bytes.push(if r { 0 } else { 255 });
        r
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        let x = Rng::uniform(&mut self.rng, a, b);
        let u = ((x - a) / (b - a) * 65536.0).floor().clamp(0.0, 65535.0) as u16;
        self.bytes.extend_from_slice(&u.to_le_bytes());
        a + (b - a) * f64::from(u) / 65536.0
    }
    fn raw_f64(&mut self) -> f64 {
        let x = f64::from_bits(self.rng.next_u64());
        self.bytes.extend_from_slice(&x.to_le_bytes());
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recorded_decisions_replay_the_same() {
        let mut rec = Recorder { rng: Rng(7), bytes: Vec::new() };
        let mut made = Vec::new();
        for k in 0..2000 {
            made.push(match k % 5 {
                0 => rec.below(k % 300) as f64,
                1 => f64::from(u8::from(rec.chance(0.3))),
                2 => rec.uniform(-2.0, 3.0),
                3 => rec.raw_f64(),
                _ => rec.value(),
            });
        }
        let mut bytes = Bytes::new(&rec.bytes);
        for (k, want) in made.iter().enumerate() {
            let got = match k % 5 {
                0 => bytes.below(k % 300) as f64,
                1 => f64::from(u8::from(bytes.chance(0.3))),
                2 => bytes.uniform(-2.0, 3.0),
                3 => bytes.raw_f64(),
                _ => bytes.value(),
            };
            assert_eq!(got.to_bits(), want.to_bits(), "decision {k}");
        }
        assert!(!bytes.exhausted());
        bytes.below(10);
        assert!(bytes.exhausted());
    }
}
