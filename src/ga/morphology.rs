//! What a population's bodies look like, summed up per generation: how many individuals
//! carry each sensor, where the carried sensors point and how far the light sensors reach,
//! which gait each rule mostly uses, and how diverse the chromosomes still are. A run
//! folder keeps one such summary per generation (`morphology.csv`), so the morphology's
//! course over a run is drawn without breeding anything again.
//!
//! Why these numbers: the paper's questions are which sensors evolution keeps and where it
//! points them (its Fig. 6 and 7 show the final bodies); the per-slot share answers the
//! first over time, the angle histograms the second, the range histograms what the light
//! sensors' reach does, and the diversity how much choice selection still has.

use super::chromosome::Chromosome;
use crate::sim::sensor::{SensorKind, SLOT_COUNT};

/// Bins of an angle histogram: 16 of 22.5 degrees each, bin 0 = `[0, 22.5)` (0 = straight
/// ahead, clockwise).
pub const ANGLE_BINS: usize = 16;
/// Bins of a range histogram: 8 of 4 range genes each (gene 0..31), bin 0 = genes 0..3.
pub const RANGE_BINS: usize = 8;
/// The light-sensor slots (IR 4..7, UV 8..11), the ones with a range gene.
pub const LIGHT_SLOTS: std::ops::Range<usize> = 4..12;
/// Rules: one per sensor slot, then the default rule (12).
pub const RULES: usize = SLOT_COUNT + 1;

/// One generation's morphology summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Morphology {
    /// Individuals in the population.
    pub population: u32,
    /// Per slot, the individuals with the sensor on.
    pub on: [u32; SLOT_COUNT],
    /// Per slot, the angles of the individuals with the sensor on, in [`ANGLE_BINS`] bins.
    pub angles: [[u32; ANGLE_BINS]; SLOT_COUNT],
    /// Per light slot (index `slot - 4`), the range genes of the individuals with the
    /// sensor on, in [`RANGE_BINS`] bins.
    pub ranges: [[u32; RANGE_BINS]; 8],
    /// Per rule, the gait most of the individuals whose rule can fire use (rule `s < 12`
    /// fires only with sensor `s` on; the default rule always can) and how many use it;
    /// the lowest gait on a tie, `(0, 0)` when no individual can fire the rule.
    pub gaits: [(u8, u32); RULES],
    /// Mean Hamming distance between two chromosomes of the population, in bits (0..212),
    /// over every pair (exact: ~33,000 pairs of four 64-bit words for 256 individuals,
    /// tens of microseconds, so no sample is needed); 0 for one individual.
    pub diversity: f64,
}

impl Morphology {
    /// The summary of `population`.
    pub fn of(population: &[Chromosome]) -> Morphology {
        let mut m = Morphology {
            population: population.len() as u32,
            on: [0; SLOT_COUNT],
            angles: [[0; ANGLE_BINS]; SLOT_COUNT],
            ranges: [[0; RANGE_BINS]; 8],
            gaits: [(0, 0); RULES],
            diversity: diversity(population),
        };
        let mut gait_counts = [[0u32; 16]; RULES];
        for c in population {
            let d = c.decode();
            for (slot, s) in d.sensors.iter().enumerate() {
                if !s.enabled {
                    continue;
                }
                m.on[slot] += 1;
                m.angles[slot][angle_bin(s.angle_deg)] += 1;
                if SensorKind::of_slot(slot) != SensorKind::Tactile {
                    m.ranges[slot - LIGHT_SLOTS.start][usize::from(s.range_code) / 4] += 1;
                }
                gait_counts[slot][usize::from(s.gait & 15)] += 1;
            }
            gait_counts[SLOT_COUNT][usize::from(d.default_gait & 15)] += 1;
        }
        for (rule, counts) in gait_counts.iter().enumerate() {
            let mut best = 0;
            for (g, &n) in counts.iter().enumerate() {
                if n > counts[best] {
                    best = g;
                }
            }
            m.gaits[rule] = (best as u8, counts[best]);
        }
        m
    }

    /// The share of the population with sensor `slot` on (0..1).
    pub fn share_on(&self, slot: usize) -> f64 {
        f64::from(self.on[slot]) / f64::from(self.population.max(1))
    }
}

/// The bin of an angle 0..359 in [`ANGLE_BINS`] bins.
pub fn angle_bin(angle_deg: u16) -> usize {
    (usize::from(angle_deg % 360) * ANGLE_BINS) / 360
}

/// The mean Hamming distance over every pair of `population`, in bits; the sum is an
/// integer, so the mean does not depend on the order pairs are visited in.
pub fn diversity(population: &[Chromosome]) -> f64 {
    let n = population.len();
    if n < 2 {
        return 0.0;
    }
    let words: Vec<[u64; 4]> = population.iter().map(Chromosome::words).collect();
    let mut sum = 0u64;
    for (i, a) in words.iter().enumerate() {
        for b in &words[i + 1..] {
            sum += a
                .iter()
                .zip(b)
                .map(|(x, y)| u64::from((x ^ y).count_ones()))
                .sum::<u64>();
        }
    }
    let pairs = (n * (n - 1) / 2) as f64;
    sum as f64 / pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::sensor::{Design, SensorGene};

    fn design(on: &[(usize, u16, u8, u8)], default_gait: u8) -> Chromosome {
        let mut d = Design {
            sensors: [SensorGene {
                enabled: false,
                angle_deg: 0,
                range_code: 0,
                gait: 0,
            }; SLOT_COUNT],
            default_gait,
        };
        for &(slot, angle, range, gait) in on {
            d.sensors[slot] = SensorGene {
                enabled: true,
                angle_deg: angle,
                range_code: range,
                gait,
            };
        }
        Chromosome::encode(&d)
    }

    #[test]
    fn counts_only_the_sensors_that_are_on_and_bins_them() {
        let pop = [
            design(&[(0, 0, 0, 3), (8, 359, 31, 5)], 2),
            design(&[(0, 22, 0, 3), (8, 23, 4, 7)], 2),
            design(&[], 9),
        ];
        let m = Morphology::of(&pop);
        assert_eq!(m.on[0], 2);
        assert_eq!(m.on[8], 2);
        assert_eq!(m.on.iter().sum::<u32>(), 4);
        assert_eq!(m.angles[0][0], 2, "0 and 22 degrees are both in [0, 22.5)");
        assert_eq!(m.angles[8][15], 1);
        assert_eq!(m.angles[8][1], 1);
        assert_eq!(m.ranges[4][7], 1, "range gene 31 is in the last bin");
        assert_eq!(m.ranges[4][1], 1);
        assert_eq!(m.gaits[0], (3, 2));
        assert_eq!(m.gaits[8], (5, 1), "a tie goes to the lower gait");
        assert_eq!(m.gaits[1], (0, 0), "nobody carries slot 1");
        assert_eq!(m.gaits[12], (2, 2));
        assert!((m.share_on(0) - 2.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn diversity_is_the_mean_pairwise_hamming_distance() {
        let a = Chromosome::default();
        let mut b = a;
        b.flip(0);
        b.flip(211);
        let mut c = a;
        c.flip(100);
        // pairs: a-b 2, a-c 1, b-c 3
        assert_eq!(diversity(&[a, b, c]), 2.0);
        assert_eq!(diversity(&[a]), 0.0);
        assert_eq!(diversity(&[b, b, b]), 0.0);
    }
}
