//! `hexevo evolve`: a run folder, a progress bar, Ctrl-C leaves it resumable.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use clap::Args;
use serde_json::json;

use super::args::*;
use crate::error::{Error, Result};
use crate::experiment::config::load_environment;
use crate::experiment::fsutil::write_atomic;
use crate::experiment::run::{run_evolution, Progress, RunDir};
use crate::ga::Summary;

/// `hexevo evolve`.
#[derive(Debug, Args)]
pub struct EvolveArgs {
    /// Environment: a shipped name or a .toml file.
    #[arg(long, value_name = "NAME|FILE", required_unless_present = "resume")]
    pub env: Option<String>,
    /// Run seed (default: the config's).
    #[arg(long, conflicts_with = "resume")]
    pub seed: Option<u64>,
    /// Generations to evaluate (with --resume: extend the run to this many).
    #[arg(long, value_name = "N")]
    pub generations: Option<u32>,
    /// Experiment config file merged over the shipped one.
    #[arg(long, value_name = "FILE", conflicts_with = "resume")]
    pub config: Option<PathBuf>,
    /// Noise profile to train in (default: the config's, `paper`).
    #[arg(long, value_name = "NAME", conflicts_with = "resume")]
    pub profile: Option<String>,
    /// Run folder to create (absent or empty; default runs/<env>-seed-<seed>).
    #[arg(long, value_name = "DIR", conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    /// Continue the run in this folder.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    #[command(flatten)]
    pub threads: ThreadArgs,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

static STOP: AtomicBool = AtomicBool::new(false);

struct CliProgress {
    bar: Option<indicatif::ProgressBar>,
    every: u32,
}

impl Progress for CliProgress {
    fn generation(&mut self, s: &Summary, total: u32) {
        match &self.bar {
            Some(bar) => {
                bar.set_length(total as u64);
                bar.set_position(s.generation as u64 + 1);
                bar.set_message(format!("best {:.1}", s.best));
            }
            None => {
                if s.generation % self.every == 0 || s.generation + 1 == total {
                    errln!(
                        "generation {}/{}: best {:.1} mean {:.1} successes {}",
                        s.generation + 1,
                        total,
                        s.best,
                        s.mean,
                        s.successes
                    );
                }
            }
        }
    }
    fn should_stop(&self) -> bool {
        STOP.load(Ordering::Relaxed)
    }
}

pub fn run(a: EvolveArgs) -> Result<()> {
    a.threads.check()?;
    let dir = match &a.resume {
        Some(path) => {
            let dir = RunDir::open(path)?;
            let mut inputs = dir.inputs()?;
            if let Some(n) = a.generations {
                let done = dir.checkpoint()?.map_or(0, |c| c.generation + 1);
                if n < done {
                    return Err(Error::input(format!(
                        "--generations {n}: the run already has {done} generations; a resume can only extend it"
                    )));
                }
                if n != inputs.config.ga.generations {
                    inputs.config.ga.generations = n;
                    inputs
                        .config
                        .validate()
                        .map_err(|m| Error::input(format!("--generations: {m}")))?;
                    write_atomic(&dir.file("config.toml"), inputs.config.to_toml().as_bytes())?;
                }
            }
            dir
        }
        None => {
            let mut cfg = load_config(a.config.as_deref())?;
            let env_arg = a.env.as_deref().unwrap_or_default();
            let env = load_environment(env_arg, &cfg)?;
            if let Some(s) = a.seed {
                cfg.seed = s;
            }
            if let Some(n) = a.generations {
                cfg.ga.generations = n;
            }
            if let Some(p) = &a.profile {
                cfg.noise_profile(p)?;
                cfg.profile = p.clone();
            }
            cfg.validate()
                .map_err(|m| Error::input(format!("invalid settings: {m}")))?;
            let out = a
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from(format!("runs/{}-seed-{}", env.name, cfg.seed)));
            RunDir::create(&out, &cfg, &env)?
        }
    };
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::Relaxed));
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} gen {pos}/{len} {msg} eta {eta}")
                .expect("progress template"),
        );
        bar
    });
    let mut progress = CliProgress { bar, every: 16 };
    let t0 = Instant::now();
    let result = a.threads.install(|| run_evolution(&dir, &mut progress))??;
    let wall = t0.elapsed().as_secs_f64();
    if let Some(bar) = &progress.bar {
        bar.finish_and_clear();
    }
    if result.interrupted {
        return Err(Error::Interrupted(format!(
            "interrupted after {} generations; continue with `hexevo evolve --resume {}`",
            result.generations,
            dir.path.display()
        )));
    }
    let best = result.last.as_ref().map_or(f64::NAN, |s| s.best);
    let rate = result.robot_steps as f64 / wall.max(1e-9);
    if a.json {
        print_json(&json!({
            "run_dir": dir.path.display().to_string(), "generations": result.generations,
            "wall_s": wall, "robot_steps": result.robot_steps, "robot_steps_per_s": rate,
            "best_fitness": best,
        }));
    } else {
        outln!(
            "{} generations in {:.2} s: {} robot-steps ({:.3e}/s); final best fitness {}; run folder {}",
            result.generations,
            wall,
            result.robot_steps,
            rate,
            best,
            dir.path.display()
        );
    }
    Ok(())
}
