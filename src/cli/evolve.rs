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
    /// Start from this design: generation 0 holds it at index 0 beside random individuals
    /// (recorded in the run's config.toml as `ga.initial_design`). A chromosome file (212
    /// characters of 0/1, as best.txt), a design file (best.json, `decode --json`, the TOML
    /// of `encode`), or a run folder (its final best).
    #[arg(long, value_name = "FILE|DIR", conflicts_with = "resume")]
    pub from: Option<PathBuf>,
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
    population: usize,
}

/// The plain progress line of generation `s` of `total`. Generations are numbered
/// 0..total-1 (row k of `generations.csv` is generation k), so after generation k,
/// k + 1 of them are done.
pub fn progress_line(s: &Summary, total: u32, population: usize) -> String {
    format!(
        "generation {}: best {:.1} mean {:.1}, {} of {population} individuals reached the goal; {} of {total} generations done",
        s.generation,
        s.best,
        s.mean,
        s.successes,
        s.generation + 1,
    )
}

/// The progress bar's layout: `{pos} of {len}` counts generations done.
pub const BAR_TEMPLATE: &str = "{bar:40} {pos} of {len} generations done, {msg}, eta {eta}";

impl Progress for CliProgress {
    fn generation(&mut self, s: &Summary, total: u32) {
        match &self.bar {
            Some(bar) => {
                bar.set_length(total as u64);
                bar.set_position(s.generation as u64 + 1);
                bar.set_message(format!("generation {} best {:.1}", s.generation, s.best));
            }
            None => {
                if s.generation % self.every == 0 || s.generation + 1 == total {
                    errln!("{}", progress_line(s, total, self.population));
                }
            }
        }
    }
    fn should_stop(&self) -> bool {
        STOP.load(Ordering::Relaxed)
    }
}

/// What this invocation of `evolve` did, for its summary line.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionSummary {
    /// Generations the run had before (0 for a new run).
    pub before: u32,
    /// Generations it has now.
    pub after: u32,
    /// Generations configured.
    pub total: u32,
    /// Robot-steps simulated by this invocation.
    pub robot_steps: u64,
    /// Wall time of this invocation, seconds.
    pub wall_s: f64,
    /// Final best fitness (NaN when none).
    pub best: f64,
    /// The run folder.
    pub run_dir: String,
}

impl SessionSummary {
    /// Generations evaluated by this invocation.
    pub fn generations(&self) -> u32 {
        self.after - self.before
    }

    /// Robot-steps per second of this invocation; `None` when it did nothing.
    pub fn rate(&self) -> Option<f64> {
        (self.generations() > 0).then(|| self.robot_steps as f64 / self.wall_s.max(1e-9))
    }

    /// The summary line: only this invocation's work is counted, so resuming a finished
    /// run says there was nothing left to do.
    pub fn text(&self) -> String {
        match self.rate() {
            None => format!(
                "nothing left to do: the run already has all {} of {} generations (0..{}); final best fitness {}; run folder {}",
                self.after,
                self.total,
                self.after.saturating_sub(1),
                self.best,
                self.run_dir
            ),
            Some(rate) => {
                let range = if self.before == 0 {
                    String::new()
                } else {
                    format!(
                        " (generations {}..{}; the run now has {} of {})",
                        self.before,
                        self.after - 1,
                        self.after,
                        self.total
                    )
                };
                format!(
                    "{} generation{}{range} in {:.2} s: {} robot-steps ({:.3e}/s); final best fitness {}; run folder {}",
                    self.generations(),
                    if self.generations() == 1 { "" } else { "s" },
                    self.wall_s,
                    self.robot_steps,
                    rate,
                    self.best,
                    self.run_dir
                )
            }
        }
    }

    /// The `--json` summary: `generations`, `robot_steps`, `wall_s` and
    /// `robot_steps_per_s` count this invocation (the rate is null when it did nothing);
    /// `generations_before` and `generations_total` place it in the run.
    pub fn json(&self) -> serde_json::Value {
        json!({
            "run_dir": self.run_dir, "generations": self.generations(),
            "generations_before": self.before, "generations_total": self.after,
            "nothing_to_do": self.generations() == 0,
            "wall_s": self.wall_s, "robot_steps": self.robot_steps,
            "robot_steps_per_s": self.rate(), "best_fitness": self.best,
        })
    }
}

pub fn run(a: EvolveArgs) -> Result<()> {
    a.threads.check()?;
    // The run folder's lock is held from before the first write to the end.
    let (dir, lock) = match &a.resume {
        Some(path) => {
            let dir = RunDir::open(path)?;
            let lock = dir.lock()?;
            if let Some(n) = a.generations {
                dir.extend_to(&lock, n, &format!("--generations {n}"))?;
            }
            (dir, lock)
        }
        None => {
            let mut cfg = load_config(a.config.as_deref())?;
            let env_arg = a.env.as_deref().unwrap_or_default();
            let env = load_environment(env_arg, &cfg)?;
            cfg = cfg.in_environment(&env);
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
            if let Some(p) = &a.from {
                cfg.ga.initial_design = Some(resolve_design_source(p, &cfg)?);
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
    let (before, steps_before) = dir
        .checkpoint()?
        .map_or((0, 0), |c| (c.generation + 1, c.total_robot_steps));
    let inputs = dir.inputs()?;
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(BAR_TEMPLATE).expect("progress template"),
        );
        bar
    });
    let mut progress = CliProgress {
        bar,
        every: 16,
        population: inputs.config.ga.population,
    };
    let t0 = Instant::now();
    let result = a
        .threads
        .install(|| run_evolution(&dir, lock, &mut progress))??;
    let wall = t0.elapsed().as_secs_f64();
    if let Some(bar) = &progress.bar {
        bar.finish_and_clear();
    }
    if result.interrupted {
        return Err(Error::Interrupted(format!(
            "interrupted with {} of {} generations done (this session: {}); continue with `hexevo evolve --resume {}`",
            result.generations,
            inputs.config.ga.generations,
            result.generations - before,
            dir.path.display()
        )));
    }
    let summary = SessionSummary {
        before,
        after: result.generations,
        total: inputs.config.ga.generations,
        robot_steps: result.robot_steps - steps_before,
        wall_s: wall,
        best: result.last.as_ref().map_or(f64::NAN, |s| s.best),
        run_dir: dir.path.display().to_string(),
    };
    if a.json {
        print_json(&summary.json());
    } else {
        outln!("{}", summary.text());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ga::Chromosome;

    fn summary(generation: u32) -> Summary {
        Summary {
            generation,
            best: 11266.7,
            mean: 5252.4,
            min: 0.0,
            successes: 178,
            mutation_rate_next: 0.01,
            best_index: 0,
            best_chromosome: Chromosome::default(),
            sensors_on: 0,
            rules_used: 1,
            robot_steps: 0,
        }
    }

    #[test]
    fn progress_reads_generation_k_and_k_plus_1_of_n_done() {
        assert_eq!(
            progress_line(&summary(0), 512, 256),
            "generation 0: best 11266.7 mean 5252.4, 178 of 256 individuals reached the goal; 1 of 512 generations done"
        );
        assert!(progress_line(&summary(511), 512, 256).ends_with("; 512 of 512 generations done"));
        // The bar shows generations done, never generation k+1 as if it were k's number.
        assert!(BAR_TEMPLATE.contains("{pos} of {len} generations done"));
        let bar = indicatif::ProgressBar::hidden();
        let mut p = CliProgress {
            bar: Some(bar.clone()),
            every: 16,
            population: 256,
        };
        p.generation(&summary(0), 512);
        assert_eq!((bar.position(), bar.length()), (1, Some(512)));
        assert_eq!(bar.message(), "generation 0 best 11266.7");
    }

    #[test]
    fn session_summary_counts_only_this_session() {
        let s = |before, after, steps| SessionSummary {
            before,
            after,
            total: 30,
            robot_steps: steps,
            wall_s: 0.5,
            best: 1.0,
            run_dir: "r".into(),
        };
        let t = s(20, 30, 1000).text();
        assert!(t.starts_with("10 generations (generations 20..29; the run now has 30 of 30) in 0.50 s: 1000 robot-steps (2.000e3/s)"), "{t}");
        let t = s(30, 30, 0).text();
        assert!(
            t.starts_with(
                "nothing left to do: the run already has all 30 of 30 generations (0..29)"
            ),
            "{t}"
        );
        assert!(s(30, 30, 0).json()["robot_steps_per_s"].is_null());
        assert_eq!(s(0, 30, 5).json()["generations"], 30);
    }
}
