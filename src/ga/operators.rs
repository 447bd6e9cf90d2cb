//! Selection, crossover and mutation (docs/model.md, "Genetic algorithm"). Every draw is keyed, so a child is a
//! pure function of (seed, generation, child index) and the evaluated parents.

use super::chromosome::{fields, Chromosome, BITS, GAITS_FROM};
use crate::sim::rng::Stream;

/// A roulette wheel over clamped (`>= 0`) fitness values.
#[derive(Clone, Debug)]
pub struct Roulette {
    cumulative: Vec<f64>,
}

impl Roulette {
    /// Builds the running sums (sequentially, so the result never depends on threads).
    pub fn new(fitness: &[f64]) -> Self {
        let mut sum = 0.0;
        let cumulative = fitness
            .iter()
            .map(|&f| {
                sum += f.max(0.0);
                sum
            })
            .collect();
        Self { cumulative }
    }

    /// Sum of clamped fitness.
    pub fn total(&self) -> f64 {
        self.cumulative.last().copied().unwrap_or(0.0)
    }

    /// The first individual whose running sum exceeds `u * total`; uniform if total is 0.
    pub fn pick(&self, u: f64) -> usize {
        let n = self.cumulative.len();
        let total = self.total();
        if total <= 0.0 {
            return ((u * n as f64) as usize).min(n - 1);
        }
        let target = u * total;
        let i = self.cumulative.partition_point(|&c| c <= target);
        // u < 1 makes target < total, but guard against rounding at the top.
        i.min(n - 1)
    }
}

/// The crossover cut of each of the 34 fields: uniform in `1..len` (draw = field index).
/// The child takes a field's bits before its cut from the first parent, the rest from the
/// second.
pub fn crossover_cuts(stream: Stream) -> [usize; 34] {
    let mut cuts = [0; 34];
    for (i, f) in fields().iter().enumerate() {
        cuts[i] = 1 + stream.below(i as u64, (f.len() - 1) as u64) as usize;
    }
    cuts
}

/// The mask of bits a child takes from its first parent, from the fields' cuts.
pub fn mask_of_cuts(cuts: &[usize; 34]) -> Chromosome {
    let mut mask = Chromosome::default();
    for (f, &cut) in fields().iter().zip(cuts) {
        for p in f.from..f.from + cut {
            mask.set_bit(p, true);
        }
    }
    mask
}

/// The mask of bits a child takes from its first parent: in each of the 34 fields, the bits
/// before a cut `c` uniform in `1..len` (draw = field index).
pub fn crossover_mask(stream: Stream) -> Chromosome {
    mask_of_cuts(&crossover_cuts(stream))
}

/// Single-point crossover inside every field: `a` before each cut, `b` from it.
pub fn crossover(a: &Chromosome, b: &Chromosome, stream: Stream) -> Chromosome {
    Chromosome::splice(a, b, &crossover_mask(stream))
}

/// Bit-flip mutation: gait bits with `gait_rate`, the rest with `other_rate` (draw = bit).
pub fn mutate(c: &mut Chromosome, gait_rate: f64, other_rate: f64, stream: Stream) {
    mutate_traced(c, gait_rate, other_rate, stream, None);
}

/// [`mutate`], also pushing each flipped bit's position onto `flipped` when given: the one
/// mutation code, whether or not a generation view watches it.
pub fn mutate_traced(
    c: &mut Chromosome,
    gait_rate: f64,
    other_rate: f64,
    stream: Stream,
    mut flipped: Option<&mut Vec<usize>>,
) {
    for p in 0..BITS {
        let rate = if p >= GAITS_FROM {
            gait_rate
        } else {
            other_rate
        };
        if stream.unit(p as u64) < rate {
            c.flip(p);
            if let Some(v) = flipped.as_deref_mut() {
                v.push(p);
            }
        }
    }
}
