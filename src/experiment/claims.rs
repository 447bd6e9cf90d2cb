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

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::config::ExperimentConfig;
use super::sweep::CollectedRun;
use crate::error::Result;
use crate::ga::{evaluate_fresh, Chromosome, FreshEvaluation};
use crate::sim::rng::{Purpose, Stream};
use crate::sim::{Design, Environment, NoiseProfile, SensorKind, TrialOptions, World};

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

/// What the claim tests need of one finished run: its curves, its final best design and
/// that design over fresh trials (never the training trials).
///
/// A study keeps these per sweep folder (`DIR/measures/`, [`super::study::cache`]), so its
/// report can be made again, and continued in another session, without the run folders:
/// every field round-trips through JSON exactly (serde_json writes the shortest `f64` that
/// reads back to the same bits).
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

/// Measures one finished run (read by [`super::sweep::SweepDir::read_run`]): fresh trials
/// of its final best in its own environment (with the IR-decided steps), in the transfer
/// profile, and in every other environment of `robot_envs`. The configuration is the run's
/// own (its cell's), so each world setting is judged in its own world.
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

/// The runs of one experiment, per environment (each list in the order drawn).
#[derive(Clone, Debug)]
pub struct Experiment<'a> {
    /// Environment name and its runs.
    pub envs: Vec<(&'a str, Vec<&'a RunMeasure>)>,
}

/// What one experiment shows in one environment: the quantities behind the claims.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct EnvQuantities {
    /// Runs whose final best converged (fresh success >= the converged rate).
    pub converged: f64,
    /// First generation at which `M` reached half its total gain (`None`: no gain).
    pub half_gain_generation: Option<f64>,
    /// Slope of `B` over the second half, fitness per generation (mean of the runs').
    pub best_slope: f64,
    /// Lower end of its 95% bootstrap interval over the runs.
    pub best_slope_lo: f64,
    /// Whether `M` reaches half its total gain by generation n/10 (claim 1's "rises quickly").
    pub rises_quickly: bool,
    /// Whether `M` rises quickly and `B` keeps improving (claim 1 in this environment).
    pub rises_and_improves: bool,
    /// Mean sensors on over the runs' final bests.
    pub mean_sensors_on: f64,
    /// The environment's design: sensors on.
    pub design_sensors_on: f64,
    /// The environment's design: IR sensors on.
    pub design_ir_on: f64,
    /// The environment's design: fraction of fresh-trial steps decided by an IR sensor.
    pub design_ir_fraction: f64,
    /// The environment's design: fresh success at home.
    pub design_success: f64,
    /// The environment's design: success in the transfer profile.
    pub design_transfer: f64,
    /// The environment's design: mean success in the other five robot environments
    /// (`None` for random-two).
    pub design_elsewhere: Option<f64>,
    /// Supplementary claim 1: the slope of the *true* learning curve (each run's rescored
    /// bests, [`RunMeasure::rescored`]) over the second half, fitness per generation (mean
    /// of the runs'; `NaN` when not judged).
    pub true_slope: f64,
    /// Lower end of its 95% bootstrap interval over the runs.
    pub true_slope_lo: f64,
    /// Supplementary claim 6: the design's mean success in the other five robot
    /// environments in the transfer profile (`None` for random-two).
    pub design_elsewhere_transfer: Option<f64>,
}

/// Names of [`EnvQuantities`]' fields as they read in CSVs, with their values.
impl EnvQuantities {
    /// `(name, value)` pairs in a fixed order (`NaN` for an absent value).
    pub fn named(&self) -> [(&'static str, f64); 14] {
        [
            ("converged_of_5", self.converged),
            (
                "half_gain_generation",
                self.half_gain_generation.unwrap_or(f64::NAN),
            ),
            ("best_slope", self.best_slope),
            ("best_slope_lo95", self.best_slope_lo),
            ("mean_sensors_on", self.mean_sensors_on),
            ("design_sensors_on", self.design_sensors_on),
            ("design_ir_on", self.design_ir_on),
            ("design_ir_step_fraction", self.design_ir_fraction),
            ("design_success", self.design_success),
            ("design_transfer_success", self.design_transfer),
            (
                "design_success_elsewhere",
                self.design_elsewhere.unwrap_or(f64::NAN),
            ),
            ("true_slope", self.true_slope),
            ("true_slope_lo95", self.true_slope_lo),
            (
                "design_transfer_elsewhere",
                self.design_elsewhere_transfer.unwrap_or(f64::NAN),
            ),
        ]
    }
}

/// One experiment judged: per claim whether it holds (`None`: an environment it names is
/// not in the plan), and per environment the quantities.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Claims 1..6.
    pub holds: [Option<bool>; 6],
    /// The supplementary readings ([`SUPPLEMENTARY`]), beside the verdicts; `None` where not
    /// judgeable or not asked for.
    pub supplementary: [Option<bool>; 3],
    /// Per environment, in the experiment's order.
    pub quantities: Vec<(String, EnvQuantities)>,
}

/// The environment's design: its run whose final best has the highest fresh success rate,
/// ties to the lowest seed.
pub fn design_of<'a>(runs: &[&'a RunMeasure]) -> &'a RunMeasure {
    let mut best = runs[0];
    for r in &runs[1..] {
        if r.own_success > best.own_success
            || (r.own_success == best.own_success && r.seed < best.seed)
        {
            best = r;
        }
    }
    best
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for x in v {
        s += x;
        n += 1;
    }
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

/// The p-quantile of sorted values (nearest rank, as the sweep's intervals).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((p * (sorted.len() - 1) as f64).round()) as usize]
}

/// The `p`-quantile (nearest rank, as [`quantile`]) of the means of `v`'s values resampled
/// with replacement `SLOPE_RESAMPLES` times (keyed by `s`). The order statistic is found by
/// selection, not a full sort: the same value, and the study's intervals judge 80,000
/// experiments a world, each with up to 14 of these.
fn resampled_mean_quantile(v: &[f64], s: Stream, p: f64) -> f64 {
    let k = v.len() as u64;
    let mut boot: Vec<f64> = (0..SLOPE_RESAMPLES as u64)
        .map(|b| {
            let s = s.child(b);
            mean((0..k).map(|j| v[s.below(j, k) as usize]))
        })
        .collect();
    let rank = ((p * (boot.len() - 1) as f64).round()) as usize;
    *boot.select_nth_unstable_by(rank, f64::total_cmp).1
}

/// The lower end of B's slope interval over runs whose slopes are `slopes`: the 2.5%
/// quantile of their resampled means.
fn slope_lo(slopes: &[f64], slope_stream: Stream) -> f64 {
    resampled_mean_quantile(slopes, slope_stream, 0.025)
}

/// Least-squares slope of the points `(x, y)` with `x >= from`; `NaN` for fewer than two.
pub fn slope_of_points(points: &[(u32, f64)], from: u32) -> f64 {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, _)| *x >= from)
        .map(|&(x, y)| (x as f64, y))
        .collect();
    if p.len() < 2 {
        return f64::NAN;
    }
    let n = p.len() as f64;
    let xm = p.iter().map(|q| q.0).sum::<f64>() / n;
    let ym = p.iter().map(|q| q.1).sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (x, y) in &p {
        sxy += (x - xm) * (y - ym);
        sxx += (x - xm) * (x - xm);
    }
    sxy / sxx
}

fn env_quantities(
    runs: &[&RunMeasure],
    converged_rate: f64,
    slope_stream: Stream,
    supplementary: bool,
) -> EnvQuantities {
    let g = runs.iter().map(|r| r.mean_curve.len()).min().unwrap_or(0);
    let m: Vec<f64> = (0..g)
        .map(|i| mean(runs.iter().map(|r| r.mean_curve[i])))
        .collect();
    let (by, _) = windows(g);
    let half_gain_generation = if g >= 2 && m[g - 1] > m[0] {
        let half = 0.5 * (m[g - 1] - m[0]);
        m.iter().position(|&v| v - m[0] >= half).map(|i| i as f64)
    } else {
        None
    };
    // The slope of the averaged B is the mean of the runs' slopes (least squares is linear
    // in y), so resampling runs resamples their slopes.
    let slopes: Vec<f64> = runs.iter().map(|r| r.best_slope).collect();
    let best_slope = mean(slopes.iter().copied());
    let rises = half_gain_generation.is_some_and(|h| h <= by as f64);
    // Verdicts only (`!supplementary`), the slope's interval is left to `judge_with`, which
    // draws it only where claim 1's verdict reads it.
    let best_slope_lo = if supplementary {
        slope_lo(&slopes, slope_stream)
    } else {
        f64::NAN
    };
    // The true curve's slope, resampled with its own stream (the fixed test's draws stay).
    let (true_slope, true_slope_lo) = if supplementary {
        let from = windows(g).1 as u32;
        let t: Vec<f64> = runs
            .iter()
            .map(|r| slope_of_points(&r.rescored, from))
            .collect();
        if t.iter().any(|x| x.is_nan()) {
            (f64::NAN, f64::NAN)
        } else {
            let lo = resampled_mean_quantile(&t, slope_stream.child(u64::MAX), 0.025);
            (mean(t.iter().copied()), lo)
        }
    } else {
        (f64::NAN, f64::NAN)
    };
    let d = design_of(runs);
    EnvQuantities {
        converged: runs
            .iter()
            .filter(|r| r.own_success >= converged_rate)
            .count() as f64,
        half_gain_generation,
        best_slope,
        best_slope_lo,
        rises_quickly: rises,
        rises_and_improves: rises && best_slope > 0.0 && best_slope_lo > 0.0,
        mean_sensors_on: mean(runs.iter().map(|r| r.sensors_on as f64)),
        design_sensors_on: d.sensors_on as f64,
        design_ir_on: d.ir_on as f64,
        design_ir_fraction: d.ir_step_fraction,
        design_success: d.own_success,
        design_transfer: d.transfer_success,
        design_elsewhere: (!d.elsewhere.is_empty()).then(|| mean(d.elsewhere.iter().map(|e| e.1))),
        true_slope,
        true_slope_lo,
        design_elsewhere_transfer: (!d.elsewhere_transfer.is_empty())
            .then(|| mean(d.elsewhere_transfer.iter().map(|e| e.1))),
    }
}

/// Judges one experiment ([`CLAIM_TESTS`]) and its supplementary readings. `slope_stream`
/// keys the resampling of runs for `B`'s slope interval.
pub fn judge(x: &Experiment<'_>, cfg: &ExperimentConfig, slope_stream: Stream) -> Verdict {
    judge_with(x, cfg, slope_stream, true)
}

/// [`judge`], the supplementary readings only when `supplementary` (they double the cost:
/// the intervals, which judge 80,000 experiments a world, leave them out). Without them the
/// verdicts are [`judge`]'s, but a quantity no verdict reads may be left NaN: claim 1's
/// slope interval is drawn (1,000 resampled means an environment, most of a world's judging
/// time) only in the environments where the curve rises quickly and B's slope is positive,
/// and only when at least 6 of the 7 are such, so that the interval decides the verdict.
pub fn judge_with(
    x: &Experiment<'_>,
    cfg: &ExperimentConfig,
    slope_stream: Stream,
    supplementary: bool,
) -> Verdict {
    let conv = cfg.evaluation.converged_success_rate;
    let works = cfg.evaluation.transfer_success_rate;
    let mut q: Vec<(String, EnvQuantities)> = x
        .envs
        .iter()
        .enumerate()
        .map(|(i, (name, runs))| {
            (
                name.to_string(),
                env_quantities(runs, conv, slope_stream.child(i as u64), supplementary),
            )
        })
        .collect();
    if !supplementary {
        let candidate = |v: &EnvQuantities| v.rises_quickly && v.best_slope > 0.0;
        if q.len() == 7 && q.iter().filter(|(_, v)| candidate(v)).count() >= 6 {
            for (i, (_, v)) in q.iter_mut().enumerate() {
                if candidate(v) {
                    let slopes: Vec<f64> = x.envs[i].1.iter().map(|r| r.best_slope).collect();
                    v.best_slope_lo = slope_lo(&slopes, slope_stream.child(i as u64));
                    v.rises_and_improves = v.best_slope_lo > 0.0;
                }
            }
        }
    }
    let get = |n: &str| q.iter().find(|(e, _)| e == n).map(|(_, v)| v);
    let six: Vec<&EnvQuantities> = q
        .iter()
        .filter(|(e, _)| e != RANDOM_TWO)
        .map(|(_, v)| v)
        .collect();
    let have_r2 = get(RANDOM_TWO);
    let have_slr = get(SINGLE_LEFT_RIDGE);
    let all = |f: &dyn Fn(&EnvQuantities) -> bool| six.iter().all(|v| f(v));

    let c1 = (q.len() == 7).then(|| q.iter().filter(|(_, v)| v.rises_and_improves).count() >= 6);
    let c2 = have_r2.map(|r2| r2.converged <= 1.0 && all(&|v| v.converged >= 3.0));
    let c3 = (!six.is_empty()).then(|| {
        mean(six.iter().map(|v| v.design_sensors_on)) <= FEW_SENSORS
            && all(&|v| v.design_ir_fraction < IR_USE_FRACTION)
    });
    let others = |slr: &EnvQuantities| -> Vec<&EnvQuantities> {
        six.iter()
            .copied()
            .filter(|v| !std::ptr::eq(*v, slr))
            .collect()
    };
    let c4 = have_slr.map(|slr| {
        others(slr)
            .iter()
            .all(|v| slr.mean_sensors_on > v.mean_sensors_on)
    });
    let c5 = have_slr.map(|slr| {
        let o = others(slr);
        slr.design_transfer < works
            && o.iter()
                .all(|v| v.design_transfer >= works && slr.design_transfer < v.design_transfer)
    });
    let c6 = (!six.is_empty()).then(|| {
        mean(six.iter().map(|v| v.design_elsewhere.unwrap_or(f64::NAN))) < SPECIALISED_ELSEWHERE
            && all(&|v| v.design_success >= conv)
    });
    let s1 = (supplementary && q.len() == 7).then(|| {
        q.iter()
            .filter(|(_, v)| v.rises_quickly && v.true_slope > 0.0 && v.true_slope_lo > 0.0)
            .count()
            >= 6
    });
    let s4 = have_slr.filter(|_| supplementary).map(|slr| {
        others(slr)
            .iter()
            .all(|v| slr.mean_sensors_on >= v.mean_sensors_on)
    });
    let s6 = (supplementary && !six.is_empty()).then(|| {
        mean(
            six.iter()
                .map(|v| v.design_elsewhere_transfer.unwrap_or(f64::NAN)),
        ) < SPECIALISED_ELSEWHERE
            && all(&|v| v.design_success >= conv)
    });
    Verdict {
        holds: [c1, c2, c3, c4, c5, c6],
        supplementary: [s1, s4, s6],
        quantities: q,
    }
}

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

#[cfg(test)]
mod tests;
