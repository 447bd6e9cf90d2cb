//! The paper's six claims as tests over an *experiment* (the 7 environments x 5 runs the
//! paper ran), fixed before any result was seen (docs/replication.md, "How each claim is
//! tested"), and their *probability*: the fraction of bootstrap experiments, each 5 seeds
//! drawn with replacement per environment from N >= 20 runs, in which a claim holds.
//!
//! Everything here is computed from [`RunMeasure`]s, which are read from finished run
//! folders: no number of a report is a constant. `paper` judges its seeds 1..5 with
//! [`judge`]; `study` adds [`bootstrap`].
//!
//! Randomness: the bootstrap draws with the keyed [`Stream`]s of the model (purpose
//! [`Purpose::Bootstrap`]), keyed by (experiment, environment, draw), so every world setting
//! is resampled with the *same* seed indices (common random numbers: differences between
//! settings are not resampling noise) and a result never depends on threads.

#[cfg(doc)]
use crate::sim::rng::{Purpose, Stream};

/// The environment the paper could not solve.
pub const RANDOM_TWO: &str = "random-two";
/// The environment the paper says needed the most sensors and failed on the robot.
pub const SINGLE_LEFT_RIDGE: &str = "single-left-ridge";
/// Runs per experiment, as in the paper.
pub const RUNS_PER_EXPERIMENT: usize = 5;
/// Resamples of the runs for the interval of `B`'s slope inside one experiment.
pub const SLOPE_RESAMPLES: usize = 1000;
/// Claim 3: a design "uses" the IR light when at least this fraction of its fresh-trial
/// steps are decided by an IR sensor.
pub const IR_USE_FRACTION: f64 = 0.01;
/// Claim 3: "few sensors" means a mean of at most this many on.
pub const FEW_SENSORS: f64 = 4.0;
/// Claim 6: the mean success elsewhere below which designs count as specialised.
pub const SPECIALISED_ELSEWHERE: f64 = 0.2;
/// A claim *reproduces* when its probability is at least this.
pub const REPRODUCES: f64 = 0.5;

/// The six claims' short names, in order (claim k is `CLAIMS[k - 1]`).
pub const CLAIMS: [&str; 6] = [
    "curves rise quickly and keep improving (6 of 7)",
    "random-two does not converge, the six do",
    "few sensors, no use of the IR light",
    "single-left-ridge needs the most sensors",
    "on the robot, only single-left-ridge fails",
    "designs are specialised",
];

/// How each claim is tested, fixed before any result was seen: per claim, `(what the paper
/// reports, when hexevo counts the claim as holding)`. [`judge`] implements exactly
/// these; every report's "How each claim is tested" and docs/model.md's claim table are these
/// rows word for word (tests/docs.rs).
pub const CLAIM_TESTS: [(&str, &str); 6] = [
    (
        "learning curves rise quickly and keep improving over 512 generations, in 6 of the 7 environments",
        "in at least 6 of the 7 environments: `M` reaches half its total gain `M(511) - M(0)` by generation 51 (rises quickly), and the least-squares slope of `B` over generations 256..511 is positive with its 95% bootstrap interval (resampling runs) above 0 (keeps improving)",
    ),
    (
        "Random Two did not converge",
        "random-two: at most 1 of its 5 runs converged; each of the six: at least 3 of 5 converged",
    ),
    (
        "solutions use few sensors; none used the IR light",
        "over the six environments' designs: mean sensors on <= 4, and no design uses the IR light: in 100 fresh trials the rule is decided by an IR sensor's detection (the lowest detecting slot is IR) at < 1% of its steps",
    ),
    (
        "Single Left Ridge needed the most: 4 sensors and 5 rules",
        "single-left-ridge has the highest mean sensors on over its 5 runs' final best designs among the six (strictly)",
    ),
    (
        "on the robot (200 steps, more noise) the designs succeeded in 5 environments and failed in Single Left Ridge",
        "in the `reality-gap` profile (100 fresh trials), single-left-ridge's design has the lowest success rate of the six and below 50%, and each of the other five has >= 50%",
    ),
    (
        "a design evolved for one environment fails in the others",
        "over the six designs, the mean success rate in the other five environments is < 20%, while each design succeeds >= 80% in its own",
    ),
];

/// Which run is an environment's *design* ([`design_of`]), as the reports and docs/model.md
/// say it.
pub const DESIGN_RULE: &str =
    "its run whose final best has the highest fresh success rate (ties: lowest seed)";

/// The supplementary readings, beside the fixed tests (which stay the verdicts): what each
/// measures, as the reports say it.
pub const SUPPLEMENTARY: [(&str, &str); 3] = [
    (
        "1 (true curve)",
        "claim 1 with `B` replaced by the true learning curve: every 16th generation's best (and the last) re-scored on 100 fresh trials, so the slope measures learning, not the luck of a best-of-256 3-trial mean; in at least 6 of the 7 environments `M` rises quickly (as claim 1) and the true curve's least-squares slope over the second half is positive with its 95% interval (resampling runs) above 0",
    ),
    (
        "4 (ties count)",
        "claim 4 with ties counted: single-left-ridge's mean sensors on is at least every other robot environment's",
    ),
    (
        "6 (reality-gap)",
        "claim 6 measured in the `reality-gap` profile: over the six designs, the mean success in the other five environments in `reality-gap` is < 20%, while each design succeeds >= 80% in its own (training profile, as claim 6)",
    ),
];

mod bootstrap;
mod judge;
mod measure;
#[cfg(test)]
mod tests;

pub use crate::experiment::stats::quantile;
pub use bootstrap::{
    bootstrap, draw_experiment, holds_fraction, plain, Pool, Probabilities, Spread,
};
pub use judge::{
    design_of, judge, judge_with, slope_of_points, EnvQuantities, Experiment, Verdict,
};
pub use measure::{fresh_in, measure, slope, windows, RunMeasure, RESCORE_EVERY};
