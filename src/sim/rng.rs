//! Counter-based randomness: every draw is a pure function of its key.
//!
//! A [`Stream`] is a 64-bit key built from the run seed, a named [`Purpose`] and any number
//! of indices (generation, individual, trial, slot, ...). Draw `n` of a stream is SplitMix64's
//! output for counter `n`, so nothing depends on the order in which threads ask for numbers,
//! and the generator's output cannot change between crate versions.

/// SplitMix64's increment (the golden ratio in 64-bit fixed point).
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's finaliser: a bijective 64-bit mixer.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `x as f64` for `x < 2^32`, exactly: `x` in the low mantissa bits of 2^52, minus 2^52.
/// An OR and a subtraction, so it vectorizes (the batch evaluator draws every lane's gait
/// noise at once), where a u64 conversion is one scalar instruction per lane before AVX-512.
#[inline(always)]
fn u32_to_f64(x: u64) -> f64 {
    debug_assert!(x < 1 << 32);
    const TWO_52: u64 = 0x4330_0000_0000_0000;
    f64::from_bits(TWO_52 | x) - f64::from_bits(TWO_52)
}

/// What a random draw is for. Each purpose gets its own independent family of streams.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Start position and heading of a trial.
    StartPose = 1,
    /// Per-trial obstacle jitter.
    Jitter = 2,
    /// Per-step gait noise.
    GaitNoise = 3,
    /// Per-trial sensor calibration (range factor, spread) in noisy profiles.
    SensorCalibration = 4,
    /// Per-step sensor noise (missed detections, tactile false readings).
    SensorNoise = 5,
    /// Roulette-wheel parent selection.
    Selection = 6,
    /// Crossover cut points.
    Crossover = 7,
    /// Bit-flip mutation.
    Mutation = 8,
    /// The random initial population.
    InitialPopulation = 9,
    /// `envs generate`.
    Environment = 10,
    /// Trials of a single `simulate` call or a report's fresh evaluation.
    Evaluation = 11,
    /// Resampling of runs in the replication study's bootstrap.
    Bootstrap = 12,
    /// Resampling of an environment's seeds for a claim probability's interval.
    Interval = 13,
    /// The replication study's draw of joint settings from its plan's grid.
    Search = 14,
}

/// A keyed stream of random numbers. Cheap to copy; deriving a child costs two mixes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stream {
    key: u64,
}

impl Stream {
    /// The root stream of `purpose` for a run seed.
    #[inline]
    pub fn new(seed: u64, purpose: Purpose) -> Self {
        Self {
            key: mix64(mix64(seed ^ GAMMA).wrapping_add((purpose as u64).wrapping_mul(GAMMA))),
        }
    }

    /// SplitMix64 seeded with `state` as a stream: draw `n` is the generator's output
    /// `n + 1` (its state advanced `n + 1` times by the increment, then mixed), so
    /// `Stream::splitmix(state).rng()` is the plain sequential SplitMix64. For draws keyed by
    /// a raw seed rather than a [`Purpose`] (the sweep's bootstrap intervals).
    #[inline]
    pub fn splitmix(state: u64) -> Self {
        Self { key: state }
    }

    /// The sub-stream for one more key index (generation, individual, trial, ...).
    #[inline]
    pub fn child(self, index: u64) -> Self {
        Self {
            key: mix64(self.key.rotate_left(23) ^ mix64(index.wrapping_add(GAMMA))),
        }
    }

    /// Draw `n` of this stream as 64 random bits.
    #[inline]
    pub fn bits(self, n: u64) -> u64 {
        mix64(self.key.wrapping_add(n.wrapping_add(1).wrapping_mul(GAMMA)))
    }

    /// Draw `n` as a uniform `f64` in `[0, 1)` (53 random bits).
    #[inline]
    pub fn unit(self, n: u64) -> f64 {
        (self.bits(n) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Draw `n` as two uniform `f64`s in `[0, 1)` from its high and low 32 bits: half the
    /// cost of two draws where 32 bits of resolution are plenty (per-step gait noise).
    #[inline]
    pub fn unit_pair(self, n: u64) -> (f64, f64) {
        let b = self.bits(n);
        const SCALE: f64 = 1.0 / (1u64 << 32) as f64;
        (
            u32_to_f64(b >> 32) * SCALE,
            u32_to_f64(b & 0xFFFF_FFFF) * SCALE,
        )
    }

    /// Draw `n` as a uniform `f64` in `[lo, hi)`; `lo` when `lo == hi`.
    #[inline]
    pub fn uniform(self, n: u64, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit(n)
    }

    /// Draw `n` as a uniform integer in `0..len` (`len > 0`), by 128-bit multiply-shift.
    #[inline]
    pub fn below(self, n: u64, len: u64) -> u64 {
        ((self.bits(n) as u128 * len as u128) >> 64) as u64
    }

    /// A sequential generator over this stream, for code written against [`rand::RngCore`].
    pub fn rng(self) -> StreamRng {
        StreamRng {
            stream: self,
            counter: 0,
        }
    }
}

/// [`rand::RngCore`] over a [`Stream`]: draw 0, 1, 2, ... in order.
#[derive(Clone, Debug)]
pub struct StreamRng {
    stream: Stream,
    counter: u64,
}

impl StreamRng {
    /// The next uniform `f64` in `[lo, hi)`, with the same conversion as [`Stream::uniform`].
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let v = self.stream.uniform(self.counter, lo, hi);
        self.counter += 1;
        v
    }
}

impl rand::RngCore for StreamRng {
    fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }

    fn next_u64(&mut self) -> u64 {
        let v = self.stream.bits(self.counter);
        self.counter += 1;
        v
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        for chunk in dst.chunks_mut(8) {
            let v = self.next_u64().to_le_bytes();
            chunk.copy_from_slice(&v[..chunk.len()]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_pure_functions_of_the_key() {
        let a = Stream::new(7, Purpose::GaitNoise).child(3).child(11);
        let b = Stream::new(7, Purpose::GaitNoise).child(3).child(11);
        assert_eq!(a.bits(5), b.bits(5));
        assert_ne!(a.bits(5), a.bits(6));
        assert_ne!(a, Stream::new(7, Purpose::Jitter).child(3).child(11));
        assert_ne!(a, Stream::new(8, Purpose::GaitNoise).child(3).child(11));
        assert_ne!(
            Stream::new(1, Purpose::Mutation).child(1).child(2),
            Stream::new(1, Purpose::Mutation).child(2).child(1)
        );
    }

    #[test]
    fn splitmix_reference_values() {
        // SplitMix64 with state 0 (reference implementation by Vigna): first output.
        assert_eq!(mix64(GAMMA), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn splitmix_stream_is_sequential_splitmix64() {
        // The generator as the sweep's bootstrap had it before it used this stream.
        let reference = |seed: u64, k: usize| -> Vec<u64> {
            let mut state = seed;
            (0..k)
                .map(|_| {
                    state = state.wrapping_add(0x9e3779b97f4a7c15);
                    let mut z = state;
                    z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
                    z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
                    z ^ (z >> 31)
                })
                .collect()
        };
        for seed in [
            0,
            1,
            0x5eed,
            7 << 32 | 3,
            u64::MAX,
            u64::MAX - 0x9e3779b97f4a7c14,
        ] {
            let mut rng = Stream::splitmix(seed).rng();
            let got: Vec<u64> = (0..5000)
                .map(|_| rand::RngCore::next_u64(&mut rng))
                .collect();
            assert_eq!(got, reference(seed, 5000), "seed {seed}");
        }
        assert_eq!(Stream::splitmix(0).bits(0), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn u32_to_f64_is_the_conversion() {
        let s = Stream::new(2, Purpose::Evaluation);
        let edges = [
            0,
            1,
            2,
            (1 << 31) - 1,
            1 << 31,
            (1 << 32) - 2,
            (1 << 32) - 1,
        ];
        for x in (0..100_000).map(|i| s.bits(i) >> 32).chain(edges) {
            assert_eq!(u32_to_f64(x).to_bits(), (x as f64).to_bits(), "{x}");
        }
    }

    #[test]
    fn unit_is_in_range_and_roughly_uniform() {
        let s = Stream::new(1, Purpose::Evaluation);
        let n = 100_000;
        let mut sum = 0.0;
        for i in 0..n {
            let u = s.unit(i);
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        let mean = sum / n as f64;
        assert!((mean - 0.5).abs() < 0.005, "mean {mean}");
        for i in 0..1000 {
            assert!(s.below(i, 7) < 7);
        }
    }
}
