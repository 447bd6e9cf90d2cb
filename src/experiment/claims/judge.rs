//! One experiment judged: the quantities behind the claims per environment
//! ([`EnvQuantities`]) and each claim's test ([`judge`]).

use serde::Serialize;

use super::{
    windows, RunMeasure, FEW_SENSORS, IR_USE_FRACTION, RANDOM_TWO, SINGLE_LEFT_RIDGE,
    SLOPE_RESAMPLES, SPECIALISED_ELSEWHERE,
};
#[cfg(doc)]
use super::{CLAIM_TESTS, SUPPLEMENTARY};
use crate::experiment::config::ExperimentConfig;
#[cfg(doc)]
use crate::experiment::stats::quantile;
use crate::sim::rng::Stream;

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

pub(super) fn mean(v: impl Iterator<Item = f64>) -> f64 {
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

/// The `p`-quantile (nearest rank, as [`quantile`]) of the means of `v`'s values resampled
/// with replacement `SLOPE_RESAMPLES` times (keyed by `s`). The order statistic is found by
/// selection, not a full sort: the same value, and the study's intervals judge 80,000
/// experiments a world, each with up to 14 of these.
pub(super) fn resampled_mean_quantile(v: &[f64], s: Stream, p: f64) -> f64 {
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
