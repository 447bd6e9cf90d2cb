//! A finished run measured for the claims ([`RunMeasure`]): its curves, its final best's
//! sensors and its fresh-trial successes at home, in the transfer profile and elsewhere.

use serde::{Deserialize, Serialize};

use super::RANDOM_TWO;
use crate::error::Result;
use crate::experiment::config::ExperimentConfig;
use crate::experiment::sweep::CollectedRun;
use crate::ga::{evaluate_fresh, Chromosome, FreshEvaluation};
use crate::sim::{Design, Environment, NoiseProfile, SensorKind, TrialOptions, World};

/// What the claim tests need of one finished run: its curves, its final best design and
/// that design over fresh trials (never the training trials).
///
/// A study keeps these per sweep folder (`DIR/measures/`,
/// [`crate::experiment::study::cache`]), so its report can be made again, and continued in
/// another session, without the run folders: every field round-trips through JSON exactly
/// (serde_json writes the shortest `f64` that reads back to the same bits).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunMeasure {
    /// Environment trained in.
    pub env: String,
    /// Seed.
    pub seed: u64,
    /// Mean fitness per generation.
    pub mean_curve: Vec<f64>,
    /// Best fitness per generation.
    pub best_curve: Vec<f64>,
    /// The final best design (its 0/1 text, as in `best.txt`).
    #[serde(with = "chromosome_text")]
    pub best: Chromosome,
    /// Its sensors on.
    pub sensors_on: u32,
    /// Its IR sensors on.
    pub ir_on: u32,
    /// Least-squares slope of `best_curve` over its second half (generations 256..511 of
    /// 512), fitness per generation.
    pub best_slope: f64,
    /// Fresh success rate in its own environment, training profile.
    pub own_success: f64,
    /// Fraction of those trials' steps decided by an IR sensor (the lowest detecting slot).
    pub ir_step_fraction: f64,
    /// Fresh success rate in its own environment in the transfer (`reality-gap`) profile.
    pub transfer_success: f64,
    /// Fresh success rate in each other robot environment (the six but its own), training
    /// profile, in the order of the study's environments. Empty for random-two's runs.
    pub elsewhere: Vec<(String, f64)>,
    /// The same in the transfer profile (supplementary claim 6 in `reality-gap`).
    pub elsewhere_transfer: Vec<(String, f64)>,
    /// The *true* learning curve (supplementary claim 1): `(generation, fitness)` of every
    /// [`RESCORE_EVERY`]th generation's best and of the last generation's, re-scored as the
    /// mean fitness over the configuration's fresh evaluation trials (never the 3 training
    /// trials that chose it), training profile.
    pub rescored: Vec<(u32, f64)>,
}

/// Supplementary claim 1 re-scores every this many generations' best on fresh trials.
pub const RESCORE_EVERY: usize = 16;

/// A chromosome as its 0/1 text in JSON.
mod chromosome_text {
    use crate::ga::Chromosome;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(c: &Chromosome, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(c)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Chromosome, D::Error> {
        let text = String::deserialize(d)?;
        Chromosome::parse(&text).map_err(serde::de::Error::custom)
    }
}

/// The generation by which the mean curve must reach half its gain (51 of 512) and the
/// first generation of the slope window (256 of 512), for a run of `n` generations.
pub fn windows(n: usize) -> (usize, usize) {
    (n / 10, n / 2)
}

/// Least-squares slope of `y` against its index over `from..y.len()`.
pub fn slope(y: &[f64], from: usize) -> f64 {
    let w = &y[from.min(y.len())..];
    let n = w.len() as f64;
    if w.len() < 2 {
        return 0.0;
    }
    let xm = (n - 1.0) / 2.0;
    let ym = w.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, y) in w.iter().enumerate() {
        let dx = i as f64 - xm;
        sxy += dx * (y - ym);
        sxx += dx * dx;
    }
    sxy / sxx
}

/// `design` over the configuration's fresh evaluation trials (`evaluation.seed`,
/// `evaluation.trials`) in `env` and `profile`: trial k is trial k of `hexevo evaluate`.
pub fn fresh_in(
    cfg: &ExperimentConfig,
    world: &World,
    env: &Environment,
    design: &Design,
    profile: &NoiseProfile,
) -> FreshEvaluation {
    evaluate_fresh(
        world,
        env,
        design,
        &cfg.fitness,
        &TrialOptions::training(profile),
        cfg.evaluation.seed,
        cfg.evaluation.trials,
    )
}

/// Measures one finished run (read by [`crate::experiment::sweep::SweepDir::read_run`]):
/// fresh trials of its final best in its own environment (with the IR-decided steps), in the
/// transfer profile, and in every other environment of `robot_envs`. The configuration is
/// the run's own (its cell's), so each world setting is judged in its own world.
pub fn measure(
    cfg: &ExperimentConfig,
    env: &Environment,
    robot_envs: &[Environment],
    run: &CollectedRun,
) -> Result<RunMeasure> {
    let transfer = cfg.noise_profile(&cfg.paper_experiment.transfer_profile)?;
    let training = cfg.noise_profile(&cfg.profile)?;
    let design = run.best.decode();
    // Each environment in its own world (its own lights and start area, if it gives any).
    let success_in = |env: &Environment, profile| {
        let world = cfg.in_environment(env).world();
        fresh_in(cfg, &world, env, &design, profile).success_rate
    };
    let (own_success, ir_step_fraction) = (run.fresh_success_rate, run.ir_step_fraction);
    let others = |profile| -> Vec<(String, f64)> {
        if env.name == RANDOM_TWO {
            return Vec::new();
        }
        robot_envs
            .iter()
            .filter(|e| e.name != env.name && e.name != RANDOM_TWO)
            .map(|e| (e.name.clone(), success_in(e, profile)))
            .collect()
    };
    let (elsewhere, elsewhere_transfer) = (others(training), others(transfer));
    let world = cfg.in_environment(env).world();
    let n = run.curve.len();
    let rescored = (0..n)
        .filter(|g| g % RESCORE_EVERY == 0 || g + 1 == n)
        .map(|g| {
            let d = run.curve[g].chromosome.decode();
            (
                g as u32,
                fresh_in(cfg, &world, env, &d, training).mean_fitness,
            )
        })
        .collect();
    let mean_curve: Vec<f64> = run.curve.iter().map(|r| r.mean).collect();
    let best_curve: Vec<f64> = run.curve.iter().map(|r| r.best).collect();
    let (_, from) = windows(best_curve.len());
    let mut ir_on = 0;
    for (slot, s) in design.sensors.iter().enumerate() {
        if s.enabled && SensorKind::of_slot(slot) == SensorKind::Ir {
            ir_on += 1;
        }
    }
    Ok(RunMeasure {
        env: env.name.clone(),
        seed: run.task.seed,
        best_slope: slope(&best_curve, from),
        mean_curve,
        best_curve,
        best: run.best,
        sensors_on: run.best.sensors_on(),
        ir_on,
        own_success,
        ir_step_fraction,
        transfer_success: success_in(env, transfer),
        elsewhere,
        elsewhere_transfer,
        rescored,
    })
}
