//! A world setting's claims judged by the bootstrap: experiments drawn with replacement
//! from its runs, each judged, and the fraction in which each claim holds.

use rayon::prelude::*;
use serde::Serialize;

use super::judge::mean;
use super::{judge, judge_with, Experiment, RunMeasure, Verdict, REPRODUCES, RUNS_PER_EXPERIMENT};
#[cfg(doc)]
use super::{EnvQuantities, SUPPLEMENTARY};
use crate::experiment::config::ExperimentConfig;
use crate::experiment::stats::quantile;
use crate::sim::rng::{Purpose, Stream};

/// The runs available per environment (all seeds of a world setting), in seed order.
pub type Pool<'a> = Vec<(&'a str, Vec<&'a RunMeasure>)>;

/// The plain experiment: the first [`RUNS_PER_EXPERIMENT`] seeds of each environment.
pub fn plain<'a>(pool: &Pool<'a>) -> Experiment<'a> {
    Experiment {
        envs: pool
            .iter()
            .map(|(e, runs)| (*e, runs.iter().take(RUNS_PER_EXPERIMENT).copied().collect()))
            .collect(),
    }
}

/// A quantity over the bootstrap experiments: mean and 95% interval, beside the plain
/// seeds-1..5 value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// The plain experiment's value.
    pub plain: f64,
    /// Mean over bootstrap experiments.
    pub mean: f64,
    /// 2.5% quantile.
    pub lo: f64,
    /// 97.5% quantile.
    pub hi: f64,
}

/// A world setting's claims judged by the bootstrap.
#[derive(Clone, Debug)]
pub struct Probabilities {
    /// Seeds per environment the experiments were drawn from.
    pub seeds: usize,
    /// Experiments drawn.
    pub experiments: usize,
    /// Per claim: the fraction of experiments in which it holds (`None`: not judgeable).
    pub probability: [Option<f64>; 6],
    /// Per claim: whether it holds in the plain experiment.
    pub plain: [Option<bool>; 6],
    /// Per supplementary reading ([`SUPPLEMENTARY`]): the fraction of the same experiments
    /// in which it holds.
    pub supplementary: [Option<f64>; 3],
    /// Per environment and quantity (in [`EnvQuantities::named`] order).
    pub quantities: Vec<(String, Vec<(&'static str, Spread)>)>,
}

impl Probabilities {
    /// Claims whose probability is at least [`REPRODUCES`].
    pub fn reproduced(&self) -> usize {
        self.probability
            .iter()
            .filter(|p| p.is_some_and(|p| p >= REPRODUCES))
            .count()
    }
    /// Sum of the claim probabilities (ties of [`Probabilities::reproduced`] are broken by it).
    pub fn total(&self) -> f64 {
        self.probability.iter().map(|p| p.unwrap_or(0.0)).sum()
    }
}

/// Experiment `s` of a bootstrap: [`RUNS_PER_EXPERIMENT`] runs per environment drawn with
/// replacement from `pool`, draw `j` of environment `i` keyed by `s.child(i)` and `j`.
pub fn draw_experiment<'a>(pool: &Pool<'a>, s: Stream) -> Experiment<'a> {
    Experiment {
        envs: pool
            .iter()
            .enumerate()
            .map(|(i, (e, runs))| {
                let d = s.child(i as u64);
                let n = runs.len() as u64;
                (
                    *e,
                    (0..RUNS_PER_EXPERIMENT as u64)
                        .map(|j| runs[d.below(j, n) as usize])
                        .collect(),
                )
            })
            .collect(),
    }
}

/// Per claim, the fraction of `experiments` experiments drawn from `pool` (experiment `b`
/// keyed by `root.child(b)`, as [`bootstrap`] draws them) in which it holds; `None` where a
/// claim cannot be judged. The verdicts only: the quantities are not kept.
pub fn holds_fraction(
    pool: &Pool<'_>,
    cfg: &ExperimentConfig,
    experiments: usize,
    root: Stream,
) -> [Option<f64>; 6] {
    let holds: Vec<[Option<bool>; 6]> = (0..experiments as u64)
        .into_par_iter()
        .map(|b| {
            let s = root.child(b);
            judge_with(&draw_experiment(pool, s), cfg, s.child(u64::MAX), false).holds
        })
        .collect();
    let mut out = [None; 6];
    for (k, p) in out.iter_mut().enumerate() {
        if holds.first().is_some_and(|h| h[k].is_some()) {
            let n = holds.iter().filter(|h| h[k] == Some(true)).count();
            *p = Some(n as f64 / experiments.max(1) as f64);
        }
    }
    out
}

/// Draws `experiments` experiments of [`RUNS_PER_EXPERIMENT`] seeds per environment (with
/// replacement) from `pool` and judges each; `seed` keys every draw.
pub fn bootstrap(
    pool: &Pool<'_>,
    cfg: &ExperimentConfig,
    experiments: usize,
    seed: u64,
) -> Probabilities {
    let root = Stream::new(seed, Purpose::Bootstrap);
    let plain_v = judge(&plain(pool), cfg, root.child(u64::MAX));
    let verdicts: Vec<Verdict> = (0..experiments as u64)
        .into_par_iter()
        .map(|b| {
            let s = root.child(b);
            judge(&draw_experiment(pool, s), cfg, s.child(u64::MAX))
        })
        .collect();
    let mut probability = [None; 6];
    for (k, p) in probability.iter_mut().enumerate() {
        if plain_v.holds[k].is_some() {
            let n = verdicts.iter().filter(|v| v.holds[k] == Some(true)).count();
            *p = Some(n as f64 / experiments.max(1) as f64);
        }
    }
    let mut supplementary = [None; 3];
    for (k, p) in supplementary.iter_mut().enumerate() {
        if plain_v.supplementary[k].is_some() {
            let n = verdicts
                .iter()
                .filter(|v| v.supplementary[k] == Some(true))
                .count();
            *p = Some(n as f64 / experiments.max(1) as f64);
        }
    }
    let quantities = plain_v
        .quantities
        .iter()
        .enumerate()
        .map(|(i, (env, pq))| {
            // Each experiment's named quantities in this environment, built once.
            let drawn: Vec<[(&str, f64); 14]> =
                verdicts.iter().map(|x| x.quantities[i].1.named()).collect();
            let spreads = pq
                .named()
                .iter()
                .enumerate()
                .map(|(j, (name, plain))| {
                    let mut v: Vec<f64> = drawn
                        .iter()
                        .map(|q| q[j].1)
                        .filter(|v| !v.is_nan())
                        .collect();
                    v.sort_by(f64::total_cmp);
                    (
                        *name,
                        Spread {
                            plain: *plain,
                            mean: mean(v.iter().copied()),
                            lo: quantile(&v, 0.025),
                            hi: quantile(&v, 0.975),
                        },
                    )
                })
                .collect();
            (env.clone(), spreads)
        })
        .collect();
    Probabilities {
        seeds: pool.iter().map(|p| p.1.len()).min().unwrap_or(0),
        experiments,
        probability,
        plain: plain_v.holds,
        supplementary,
        quantities,
    }
}
