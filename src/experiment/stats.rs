//! Resampling statistics shared by the sweeps and the claims: the nearest-rank quantile
//! both read their intervals with, and the sweep's percentile bootstrap of a mean.
//!
//! Two resampling schemes remain, on purpose: the sweep's curves draw their resamples from
//! one sequential SplitMix64 sequence per interval ([`mean_with_interval`]), the claims draw
//! each resample from its own keyed [`Stream`] (`claims`, so that every world setting is
//! resampled with the same seed indices). Each is pinned by the outputs it wrote, so neither
//! is rewritten in terms of the other.

use rand::RngCore;

use crate::sim::rng::Stream;

/// Resamples of the sweep's bootstrap.
pub const BOOTSTRAP_RESAMPLES: usize = 1000;

/// The p-quantile of sorted values (nearest rank, as the sweep's intervals).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((p * (sorted.len() - 1) as f64).round()) as usize]
}

/// Mean of `v` with a 95% percentile bootstrap interval of the mean. The resamples are drawn
/// from SplitMix64 seeded with `seed` ([`Stream::splitmix`]): the intervals depend only on
/// the data, not on a thread or a clock.
pub fn mean_with_interval(v: &[f64], seed: u64) -> [f64; 3] {
    let n = v.len();
    if n == 0 {
        return [f64::NAN; 3];
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return [mean, mean, mean];
    }
    let mut rng = Stream::splitmix(seed).rng();
    let mut means: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            (0..n)
                .map(|_| v[(rng.next_u64() % n as u64) as usize])
                .sum::<f64>()
                / n as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    [mean, quantile(&means, 0.025), quantile(&means, 0.975)]
}
