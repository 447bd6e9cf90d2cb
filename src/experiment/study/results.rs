//! What judging a world on some seeds gives ([`WorldResult`]): the claims' probabilities,
//! the curves with their bands, the specialisation and the true learning curves. Shared by
//! the measuring cache and both study designs' reports, apart from them so each reads it
//! without reading the others.

use super::choice::Setting;
use super::intervals::Intervals;
use crate::experiment::claims::Probabilities;

/// Per generation: (generation, [mean, lo, hi] of the mean curve, the same of the best).
pub type BandedCurve = Vec<(u32, [f64; 3], [f64; 3])>;

/// A world setting judged on some seeds.
#[derive(Clone, Debug)]
pub struct WorldResult {
    /// The setting.
    pub setting: Setting,
    /// Seeds, for labels (`1..20`).
    pub seeds: String,
    /// The claims' probabilities and the quantities behind them.
    pub probs: Probabilities,
    /// Per environment: (generation, mean, best) averaged over the seeds, with 95%
    /// bootstrap intervals of both.
    pub curves: Vec<(String, BandedCurve)>,
    /// Specialisation: per robot environment, the mean success of its runs' final bests in
    /// each robot environment (same order).
    pub specialisation: Vec<(String, Vec<f64>)>,
    /// Per claim, the 95% interval of its probability (the search design; `None` in v1).
    pub intervals: Option<Intervals>,
    /// Supplementary claim 1, per environment: the true learning curve (every 16th
    /// generation's best re-scored on fresh trials, [`crate::experiment::claims::RunMeasure::rescored`]),
    /// `(generation, [mean, lo, hi])` over the seeds with a 95% bootstrap band, and its
    /// second-half slope `[mean, lo, hi]` over the seeds' slopes.
    pub true_curves: Vec<TrueCurve>,
}

/// One environment's true learning curve over a world's seeds (see [`WorldResult::true_curves`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TrueCurve {
    /// The environment.
    pub env: String,
    /// `(generation, [mean, lo95, hi95])` of the re-scored bests.
    pub points: Vec<(u32, [f64; 3])>,
    /// The runs' least-squares slopes over the second half: `[mean, lo95, hi95]`.
    pub slope: [f64; 3],
}
