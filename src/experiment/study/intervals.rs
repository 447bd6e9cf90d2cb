//! 95% intervals of the claim probabilities.
//!
//! A claim's probability is itself an estimate from N seeds per environment: another N seeds
//! would give another value. Its interval is a bootstrap of that estimate: each
//! environment's N runs are resampled with replacement (`resamples` times), and the
//! probability is recomputed on each resample from `interval_experiments` experiments of 5
//! runs, exactly as the point probability is computed ([`holds_fraction`]); the interval is
//! the 2.5% and 97.5% quantiles (nearest rank) of those probabilities.
//!
//! Cost: `resamples x interval_experiments` judged experiments per world (200 x 400 = 80,000
//! in v2, a few seconds on two cores; each judgement resamples the runs 1,000 times for
//! claim 1's slope). Draws are keyed streams of [`Purpose::Interval`]: resample `r` of
//! environment `i` is keyed by `(seed, r, i)`, so the same seeds give the same interval for
//! any thread count, and every world of a stage is resampled with the same seed indices.

use rayon::prelude::*;

use crate::experiment::claims::{holds_fraction, quantile, Pool, RunMeasure};
use crate::experiment::config::ExperimentConfig;
use crate::sim::rng::{Purpose, Stream};

/// Per claim, the 95% interval `(lo, hi)` of its probability (`None`: not judgeable).
pub type Intervals = [Option<(f64, f64)>; 6];

/// The intervals of `pool`'s claim probabilities (see the module's text).
pub fn intervals(
    pool: &Pool<'_>,
    cfg: &ExperimentConfig,
    resamples: usize,
    experiments: usize,
    seed: u64,
) -> Intervals {
    let root = Stream::new(seed, Purpose::Interval);
    let probs: Vec<[Option<f64>; 6]> = (0..resamples as u64)
        .into_par_iter()
        .map(|r| {
            let s = root.child(r);
            let resampled: Pool<'_> = pool
                .iter()
                .enumerate()
                .map(|(i, (e, runs))| {
                    let d = s.child(i as u64);
                    let n = runs.len() as u64;
                    let v: Vec<&RunMeasure> =
                        (0..n).map(|j| runs[d.below(j, n) as usize]).collect();
                    (*e, v)
                })
                .collect();
            holds_fraction(&resampled, cfg, experiments, s.child(u64::MAX))
        })
        .collect();
    let mut out = [None; 6];
    for (k, slot) in out.iter_mut().enumerate() {
        let mut v: Vec<f64> = probs.iter().filter_map(|p| p[k]).collect();
        if v.is_empty() {
            continue;
        }
        v.sort_by(f64::total_cmp);
        *slot = Some((quantile(&v, 0.025), quantile(&v, 0.975)));
    }
    out
}
