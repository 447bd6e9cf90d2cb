//! `decode`, `simulate`, `sense`, `evaluate` and `envs`.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use serde_json::json;

use super::args::*;
use crate::error::{Error, Result};
use crate::experiment::config::{
    environment_toml, load_environment, ExperimentConfig, SHIPPED_ENVIRONMENTS,
};
use crate::experiment::fsutil::write_atomic;
use crate::experiment::report::DesignReport;
use crate::ga::evaluate_fresh;
use crate::ga::fitness::trial_fitness;
use crate::sim::difficulty::{first_seed_with_detour, Difficulty, DEFAULT_DRAWS, MAX_DRAWS};
use crate::sim::rng::{Purpose, Stream};
use crate::sim::sensor::Rig;
use crate::sim::trial::place_blocks;
use crate::sim::{record_trial, Environment, NoiseProfile, Pose, TrialKey, TrialOptions};

/// `hexevo decode`.
#[derive(Debug, Args)]
pub struct DecodeArgs {
    /// The chromosome: 212 characters of 0/1.
    pub bits: String,
    /// Sensor ranges and gait names from this experiment config.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn decode(a: DecodeArgs) -> Result<()> {
    let c = parse_chromosome("BITS", &a.bits)?;
    let cfg = load_config(a.config.as_deref())?;
    let r = DesignReport::new(&c, &cfg);
    if a.json {
        print_json(&r);
    } else {
        out!("{}", r.text(&cfg));
    }
    Ok(())
}

/// Options of the world a trial runs in.
#[derive(Debug, Clone, Args)]
pub struct WorldArgs {
    /// Noise profile: `paper` (training world) or `reality-gap` (Section V stand-in).
    #[arg(long, value_name = "NAME", default_value = "paper")]
    pub profile: String,
    /// Step limit T (default: the profile's).
    #[arg(long, value_name = "N")]
    pub steps: Option<u32>,
    /// Seed of the trials (default: the config's evaluation seed).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

impl WorldArgs {
    fn profile(&self, cfg: &ExperimentConfig, no_noise: bool) -> Result<NoiseProfile> {
        let p = cfg.noise_profile(&self.profile)?;
        if let Some(n) = self.steps {
            if n == 0 || n > 100_000 {
                return Err(Error::input(format!("--steps {n}: expected 1..=100000")));
            }
        }
        Ok(if no_noise {
            p.noiseless(cfg.sensors.light_spread_deg)
        } else {
            p.clone()
        })
    }
}

/// `hexevo simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub design: DesignArgs,
    #[command(flatten)]
    pub world: WorldArgs,
    /// Start pose X,Y,THETA instead of the random one.
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    pub start: Option<String>,
    /// No gait or sensor noise.
    #[arg(long)]
    pub no_noise: bool,
    /// Blocks at their nominal centres.
    #[arg(long)]
    pub no_jitter: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

fn pose_json(p: &Pose) -> serde_json::Value {
    json!({"x": p.pos.x, "y": p.pos.y, "theta": p.heading})
}

/// Checks a hand-given pose against the blocks it would meet.
pub fn check_pose(
    flag: &str,
    pose: Pose,
    world: &crate::sim::World,
    blocks: &[crate::sim::Block],
) -> Result<()> {
    if world.collides(pose.pos, blocks) {
        return Err(Error::input(format!(
            "{flag} {},{},{}: the robot's footprint there overlaps a block or a wall",
            pose.pos.x, pose.pos.y, pose.heading
        )));
    }
    Ok(())
}

pub fn simulate(a: SimulateArgs) -> Result<()> {
    let d = a.design.resolve()?;
    let world = d.config.world();
    let profile = a.world.profile(&d.config, a.no_noise)?;
    let key = TrialKey::fresh(a.world.seed.unwrap_or(d.config.evaluation.seed), 0);
    let start = a
        .start
        .as_deref()
        .map(|s| parse_pose("--start", s))
        .transpose()?;
    if let Some(p) = start {
        let mut blocks = Vec::new();
        place_blocks(&world, &d.env, &key, !a.no_jitter, &mut blocks);
        check_pose("--start", p, &world, &blocks)?;
    }
    let opts = TrialOptions {
        jitter: !a.no_jitter,
        start,
        steps: a.world.steps,
        ..TrialOptions::training(&profile)
    };
    let design = d.chromosome.decode();
    let tr = record_trial(&world, &d.env, &design, &key, &opts);
    let fitness = trial_fitness(&d.config.fitness, design.sensors_off(), &tr.outcome);
    let o = &tr.outcome;
    if a.json {
        let traj: Vec<_> = tr
            .frames
            .iter()
            .map(|f| {
                json!({"t": f.t, "x": f.pose.pos.x, "y": f.pose.pos.y, "theta": f.pose.heading,
                       "gait": f.gait, "rule": f.rule, "detections": f.detections})
            })
            .collect();
        let blocks: Vec<[f64; 2]> = tr.blocks.iter().map(|b| [b.center.x, b.center.y]).collect();
        print_json(&json!({
            "reached": o.reached_at.is_some(), "steps": o.steps, "fitness": fitness,
            "start": pose_json(&tr.frames[0].pose), "final": pose_json(&o.end),
            "blocks": blocks, "trajectory": traj,
        }));
    } else {
        let s = tr.frames[0].pose;
        outln!(
            "start ({:.2}, {:.2}) heading {:.1}",
            s.pos.x,
            s.pos.y,
            s.heading
        );
        match o.reached_at {
            Some(t) => outln!("reached the goal at step {t}"),
            None => outln!(
                "did not reach the goal in {} steps ({:.1} units away)",
                o.limit,
                o.final_distance
            ),
        }
        outln!(
            "final ({:.2}, {:.2}) heading {:.1}; fitness {fitness}",
            o.end.pos.x,
            o.end.pos.y,
            o.end.heading
        );
        out!("{}", trajectory_table(&tr.frames, &d.config));
    }
    Ok(())
}

/// The trajectory as a table, one row per frame: step, pose after it (cm, heading in
/// degrees clockwise from +x), the gait walked, the rule that chose it and the sensors that
/// detected.
pub fn trajectory_table(frames: &[crate::sim::trial::Frame], cfg: &ExperimentConfig) -> String {
    use std::fmt::Write;
    let mut s = String::from(
        "trajectory (x, y in cm; theta in degrees, 0 = +x, growing clockwise as y points down; rule 12 = the default rule; detections: sensors that detected, - for none):\n",
    );
    let _ = writeln!(
        s,
        "{:>5}  {:>7}  {:>7}  {:>6}  {:<12}  {:>4}  detections",
        "t", "x", "y", "theta", "gait", "rule"
    );
    for f in frames {
        let gait = f
            .gait
            .map_or("-".to_string(), |g| cfg.gaits[g as usize].name.clone());
        let rule = f.rule.map_or("-".to_string(), |r| r.to_string());
        let det: Vec<String> = (0..f.detections.len())
            .filter(|&i| f.detections[i])
            .map(crate::sim::sensor::sensor_label)
            .collect();
        let _ = writeln!(
            s,
            "{:>5}  {:>7.2}  {:>7.2}  {:>6.1}  {:<12}  {:>4}  {}",
            f.t,
            f.pose.pos.x,
            f.pose.pos.y,
            f.pose.heading,
            gait,
            rule,
            if det.is_empty() {
                "-".to_string()
            } else {
                det.join(" ")
            }
        );
    }
    s
}

/// `hexevo sense`.
#[derive(Debug, Args)]
pub struct SenseArgs {
    /// The design as 212 characters of 0/1.
    #[arg(long, value_name = "BITS")]
    pub chromosome: String,
    /// Environment: a shipped name or a .toml file.
    #[arg(long, value_name = "NAME|FILE")]
    pub env: String,
    /// Robot pose X,Y,THETA (blocks at their nominal centres).
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    pub pose: String,
    /// Experiment config file merged over the shipped one.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn sense(a: SenseArgs) -> Result<()> {
    let c = parse_chromosome("--chromosome", &a.chromosome)?;
    let cfg = load_config(a.config.as_deref())?;
    let env = load_environment(&a.env, &cfg)?;
    let cfg = cfg.in_environment(&env);
    let pose = parse_pose("--pose", &a.pose)?;
    let world = cfg.world();
    let blocks = env.nominal_blocks(&cfg.colony);
    check_pose("--pose", pose, &world, &blocks)?;
    let profile = cfg
        .noise_profile(&cfg.profile)?
        .noiseless(cfg.sensors.light_spread_deg);
    let design = c.decode();
    let rig = Rig::new(
        &design,
        &world,
        &profile,
        Stream::new(0, Purpose::SensorCalibration),
    );
    let (det, rule, gait) = rig.sense_all(
        pose.pos,
        pose.forward(),
        &world,
        &blocks,
        Stream::new(0, Purpose::SensorNoise),
    );
    if a.json {
        print_json(&json!({"detections": det, "rule": rule, "gait": gait}));
    } else {
        outln!("key: DETECTS = on and detecting; - = on, not detecting; off = disabled by the design (reads nothing)");
        for (slot, d) in det.iter().enumerate() {
            let k = crate::sim::SensorKind::of_slot(slot).name();
            let on = design.sensors[slot].enabled;
            outln!(
                "sensor {slot:>2} {k:<7} {}",
                if !on {
                    "off"
                } else if *d {
                    "DETECTS"
                } else {
                    "-"
                }
            );
        }
        outln!("rule {rule} fires: gait {}", cfg.gaits[gait as usize].name);
    }
    Ok(())
}

/// `hexevo evaluate`.
#[derive(Debug, Args)]
pub struct EvaluateArgs {
    #[command(flatten)]
    pub design: DesignArgs,
    #[command(flatten)]
    pub world: WorldArgs,
    /// Fresh trials (default: the config's evaluation.trials).
    #[arg(long, value_name = "N")]
    pub trials: Option<u32>,
    #[command(flatten)]
    pub threads: ThreadArgs,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn evaluate(a: EvaluateArgs) -> Result<()> {
    let d = a.design.resolve()?;
    let world = d.config.world();
    let profile = a.world.profile(&d.config, false)?;
    let trials = a.trials.unwrap_or(d.config.evaluation.trials);
    if trials == 0 || trials > 10_000_000 {
        return Err(Error::input(format!(
            "--trials {trials}: expected 1..=10000000"
        )));
    }
    let seed = a.world.seed.unwrap_or(d.config.evaluation.seed);
    let opts = TrialOptions {
        steps: a.world.steps,
        ..TrialOptions::training(&profile)
    };
    let design = d.chromosome.decode();
    let r = a.threads.install(|| {
        evaluate_fresh(
            &world,
            &d.env,
            &design,
            &d.config.fitness,
            &opts,
            seed,
            trials,
        )
    })?;
    if a.json {
        print_json(&r);
    } else {
        outln!(
            "{} of {} trials reached the goal ({:.1}%); mean steps to goal {}; mean fitness {:.1}",
            r.successes,
            r.trials,
            100.0 * r.success_rate,
            r.mean_steps_to_goal
                .map_or("-".into(), |s| format!("{s:.1}")),
            r.mean_fitness
        );
    }
    Ok(())
}

/// `hexevo envs`.
#[derive(Debug, Args)]
pub struct EnvsArgs {
    #[command(subcommand)]
    pub command: EnvsCommand,
}

/// `envs` subcommands.
#[derive(Debug, Subcommand)]
pub enum EnvsCommand {
    /// List the shipped environments.
    List {
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Print an environment as TOML (or JSON).
    Show {
        /// A shipped name or a .toml file.
        name: String,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Generate a random environment that passes validation.
    Generate {
        /// Seed.
        #[arg(long)]
        seed: u64,
        /// Its name (default: random-<seed>).
        #[arg(long)]
        name: Option<String>,
        /// Blocks (default: the config's trial.environment_blocks).
        #[arg(long)]
        blocks: Option<usize>,
        /// Write the TOML to this file (atomically) instead of stdout.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Experiment config file merged over the shipped one.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Take the first seed from --seed on whose shortest footprint path from the start
        /// area to the goal is at least RATIO x the straight line (`envs difficulty`).
        #[arg(long, value_name = "RATIO")]
        min_detour: Option<f64>,
        /// With --min-detour: how many seeds to try (--seed, --seed + 1, ...).
        #[arg(
            long,
            value_name = "N",
            default_value_t = 1000,
            requires = "min_detour"
        )]
        tries: u64,
    },
    /// How hard an environment is to cross: the shortest path of the robot's footprint
    /// from the start area's centre to the goal, the straight line, the detour ratio, the
    /// narrowest clearance, and the path's spread over jittered blocks.
    Difficulty {
        /// A shipped name or a .toml file.
        name: String,
        /// Jittered draws of the blocks (draw k = the blocks of fresh trial k).
        #[arg(long, value_name = "N", default_value_t = crate::sim::difficulty::DEFAULT_DRAWS)]
        draws: u32,
        /// Seed of the draws (default: the config's evaluation seed).
        #[arg(long, value_name = "N")]
        seed: Option<u64>,
        /// Experiment config file merged over the shipped one.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// The difficulty of `env` with `draws` jittered draws keyed by `seed` (default: the
/// config's evaluation seed).
fn difficulty_of(
    env: &Environment,
    cfg: &ExperimentConfig,
    draws: u32,
    seed: Option<u64>,
) -> Result<Difficulty> {
    if draws > MAX_DRAWS {
        return Err(Error::input(format!(
            "--draws {draws}: expected 0..={MAX_DRAWS}"
        )));
    }
    Ok(Difficulty::of(
        env,
        &cfg.colony,
        &cfg.robot,
        draws,
        seed.unwrap_or(cfg.evaluation.seed),
    ))
}

pub fn envs(a: EnvsArgs) -> Result<()> {
    match a.command {
        EnvsCommand::List { json } => {
            let cfg = ExperimentConfig::shipped();
            let envs: Vec<Environment> = SHIPPED_ENVIRONMENTS
                .iter()
                .map(|(n, _)| load_environment(n, &cfg))
                .collect::<Result<_>>()?;
            if json {
                let v: Vec<_> = envs
                    .iter()
                    .map(|e| json!({"name": e.name, "blocks": e.blocks.len()}))
                    .collect();
                print_json(&v);
            } else {
                for e in envs {
                    outln!("{:<20} {} blocks", e.name, e.blocks.len());
                }
            }
        }
        EnvsCommand::Show { name, json } => {
            let cfg = ExperimentConfig::shipped();
            let e = load_environment(&name, &cfg)?;
            if json {
                print_json(&e);
            } else {
                // The difficulty as comment lines: the output stays an environment file.
                let d = difficulty_of(&e, &cfg, DEFAULT_DRAWS, None)?;
                out!(
                    "{}# difficulty (`hexevo envs difficulty`):\n{}",
                    environment_toml(&e),
                    d.table("# ")
                );
            }
        }
        EnvsCommand::Difficulty {
            name,
            draws,
            seed,
            config,
            json,
        } => {
            let cfg = load_config(config.as_deref())?;
            let e = load_environment(&name, &cfg)?;
            let d = difficulty_of(&e, &cfg, draws, seed)?;
            if json {
                print_json(&d);
            } else {
                out!("{}", d.table(""));
            }
        }
        EnvsCommand::Generate {
            seed,
            name,
            blocks,
            out,
            config,
            min_detour,
            tries,
        } => {
            let cfg = load_config(config.as_deref())?;
            let n = blocks.unwrap_or(cfg.trial.environment_blocks);
            if n > crate::sim::env::MAX_BLOCKS {
                return Err(Error::input(format!("--blocks {n}: expected at most 64")));
            }
            let text = match min_detour {
                None => {
                    let name = name.unwrap_or_else(|| format!("random-{seed}"));
                    let env = Environment::generate(
                        &name,
                        n,
                        &cfg.colony,
                        &cfg.robot,
                        Stream::new(seed, Purpose::Environment),
                    )
                    .map_err(Error::input)?;
                    format!(
                        "# generated by `hexevo envs generate --seed {seed}`\n{}",
                        environment_toml(&env)
                    )
                }
                Some(ratio) => {
                    if !(ratio.is_finite() && ratio >= 1.0) {
                        return Err(Error::input(format!(
                            "--min-detour {ratio}: expected a ratio >= 1 (path / straight line)"
                        )));
                    }
                    if tries == 0 || tries > 1_000_000 {
                        return Err(Error::input(format!(
                            "--tries {tries}: expected 1..=1000000"
                        )));
                    }
                    let found = first_seed_with_detour(
                        &cfg.colony,
                        &cfg.robot,
                        n,
                        name.as_deref(),
                        seed,
                        tries,
                        ratio,
                        0,
                        cfg.evaluation.seed,
                    )
                    .map_err(|e| Error::input(format!("--min-detour {ratio}: {e}")))?;
                    format!(
                        "# generated by `hexevo envs generate --seed {}`\n# the first seed from {seed} whose shortest footprint path is >= {ratio} x the straight line (`--min-detour {ratio}`): {:.3} x\n{}",
                        found.seed,
                        found.difficulty.detour.unwrap_or(0.0),
                        environment_toml(&found.env)
                    )
                }
            };
            match out {
                Some(p) => write_atomic(&p, text.as_bytes())?,
                None => out!("{text}"),
            }
        }
    }
    Ok(())
}
