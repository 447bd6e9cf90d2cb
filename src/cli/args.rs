//! Arguments shared by several subcommands, and their parsing.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::error::{Error, Result};
use crate::experiment::config::{load_environment, ExperimentConfig};
use crate::experiment::design_file::read_design_file;
use crate::experiment::RunDir;
use crate::ga::Chromosome;
use crate::sim::{Environment, Pose};

/// `--threads N`.
#[derive(Debug, Clone, Args)]
pub struct ThreadArgs {
    /// Worker threads for evaluation (default: RAYON_NUM_THREADS, else all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

impl ThreadArgs {
    /// Checks the value before anything is written.
    pub fn check(&self) -> Result<()> {
        match self.threads {
            Some(n) if n == 0 || n > 1024 => {
                Err(Error::input(format!("--threads {n}: expected 1..=1024")))
            }
            _ => Ok(()),
        }
    }

    /// Runs `f` on a local rayon pool of the asked size.
    pub fn install<T: Send>(&self, f: impl FnOnce() -> T + Send) -> Result<T> {
        self.check()?;
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = self.threads {
            b = b.num_threads(n);
        }
        let pool = b
            .build()
            .map_err(|e| Error::input(format!("cannot start {:?} threads: {e}", self.threads)))?;
        Ok(pool.install(f))
    }
}

/// Parses `X,Y,THETA`.
pub fn parse_pose(flag: &str, text: &str) -> Result<Pose> {
    let v: Vec<&str> = text.split(',').map(str::trim).collect();
    let bad = || {
        Error::input(format!(
            "{flag} {text:?}: expected X,Y,THETA (three numbers)"
        ))
    };
    if v.len() != 3 {
        return Err(bad());
    }
    let mut n = [0.0; 3];
    for (i, s) in v.iter().enumerate() {
        n[i] = s.parse::<f64>().map_err(|_| bad())?;
        if !n[i].is_finite() {
            return Err(bad());
        }
    }
    Ok(Pose::new(n[0], n[1], n[2]))
}

/// Parses a chromosome argument, naming the flag in the message.
pub fn parse_chromosome(flag: &str, text: &str) -> Result<Chromosome> {
    Chromosome::parse(text).map_err(|e| Error::input(format!("{flag}: {e}")))
}

/// Loads `--config FILE` (or the shipped one).
pub fn load_config(path: Option<&Path>) -> Result<ExperimentConfig> {
    ExperimentConfig::load(path)
}

// `compare` and `render` spell the same four flags with their own help, constraints and
// order (compare: --run required unless --chromosome, --env requires --with; render:
// nothing required, --generation requires --run, --paper conflicts with both); flattening
// this block there would need every one of its attributes overridden with `mut_arg` to
// keep their --help and clap errors, so they keep their fields and share the resolvers
// below ([`resolve_design`], [`resolve_design_or_bits`]).
/// `(--chromosome BITS | --run DIR) [--env NAME|FILE] [--config FILE]`.
#[derive(Debug, Clone, Args)]
pub struct DesignArgs {
    /// The design as 212 characters of 0/1.
    #[arg(
        long,
        value_name = "BITS",
        required_unless_present = "run",
        conflicts_with = "run"
    )]
    pub chromosome: Option<String>,
    /// A run folder: its final best design, config and environment.
    #[arg(long, value_name = "DIR")]
    pub run: Option<PathBuf>,
    /// Environment: a shipped name or a .toml file (default with --run: the run's).
    #[arg(long, value_name = "NAME|FILE")]
    pub env: Option<String>,
    /// Experiment config file merged over the shipped one (default with --run: the run's).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// A design with the config and environment it is used in.
pub struct ResolvedDesign {
    /// The chromosome.
    pub chromosome: Chromosome,
    /// The configuration.
    pub config: ExperimentConfig,
    /// The environment.
    pub env: Environment,
    /// Where it came from, for figure captions (empty for `--chromosome`).
    pub caption: String,
}

impl DesignArgs {
    /// Resolves the design (a run's final best), config and environment.
    pub fn resolve(&self) -> Result<ResolvedDesign> {
        resolve_design(
            self.chromosome.as_deref(),
            self.run.as_deref(),
            None,
            self.env.as_deref(),
            self.config.as_deref(),
        )
    }
}

/// Resolves `--chromosome BITS` or `--run DIR` (the best of `generation`, or of the last
/// generation evaluated: the final best once the run is finished), with `--env` and
/// `--config` overriding the run's own.
pub fn resolve_design(
    chromosome: Option<&str>,
    run: Option<&Path>,
    generation: Option<u32>,
    env: Option<&str>,
    config: Option<&Path>,
) -> Result<ResolvedDesign> {
    let (chromosome, caption, run_inputs) = match (chromosome, run) {
        (Some(bits), _) => (parse_chromosome("--chromosome", bits)?, String::new(), None),
        (None, Some(dir)) => {
            let rd = RunDir::open(dir)?;
            let rows = rd.curves()?;
            let row = match generation {
                Some(g) => rows.iter().find(|r| r.generation == g).ok_or_else(|| {
                    Error::input(match rows.len() {
                        0 => format!("--generation {g}: the run has no generation done yet"),
                        n => format!(
                            "--generation {g}: the run has generations 0 to {} ({n} done)",
                            n - 1
                        ),
                    })
                })?,
                None => rows.last().ok_or_else(|| {
                    Error::input(format!("{}: the run has no best design yet", dir.display()))
                })?,
            };
            let caption = format!(
                "generation {}, training fitness {:.1}",
                row.generation, row.best
            );
            (row.chromosome, caption, Some(rd.inputs()?))
        }
        (None, None) => return Err(Error::input("give --chromosome BITS or --run DIR")),
    };
    let config = match (config, &run_inputs) {
        (Some(p), _) => load_config(Some(p))?,
        (None, Some(r)) => r.config.clone(),
        (None, None) => load_config(None)?,
    };
    let env = match (env, &run_inputs) {
        (Some(e), _) => load_environment(e, &config)?,
        (None, Some(r)) => r.env.clone(),
        (None, None) => {
            return Err(Error::input(
                "--env NAME|FILE is required with --chromosome",
            ))
        }
    };
    // The environment's own lights and start area, if it gives any, are the world's.
    let config = config.in_environment(&env);
    Ok(ResolvedDesign {
        chromosome,
        config,
        env,
        caption,
    })
}

/// [`resolve_design`] for a command that can draw a design without an environment of its
/// own (`compare` in every environment): `--chromosome BITS` with neither `--run` nor
/// `--env` is the design in `--config`'s configuration (default: the shipped one) and no
/// environment; anything else resolves as [`resolve_design`] does.
pub fn resolve_design_or_bits(
    chromosome: Option<&str>,
    run: Option<&Path>,
    env: Option<&str>,
    config: Option<&Path>,
) -> Result<(Chromosome, ExperimentConfig, Option<Environment>)> {
    match (chromosome, run, env) {
        (Some(bits), None, None) => Ok((
            parse_chromosome("--chromosome", bits)?,
            load_config(config)?,
            None,
        )),
        _ => {
            let d = resolve_design(chromosome, run, None, env, config)?;
            Ok((d.chromosome, d.config, Some(d.env)))
        }
    }
}

/// Resolves a design given as a path (`evolve --from FILE|DIR`): a run folder's final
/// best through [`resolve_design`], else a chromosome or design file
/// ([`read_design_file`]) read with `cfg`'s sensor hardware and gait names.
pub fn resolve_design_source(path: &Path, cfg: &ExperimentConfig) -> Result<Chromosome> {
    if path.is_dir() {
        Ok(resolve_design(None, Some(path), None, None, None)?.chromosome)
    } else {
        read_design_file(path, cfg)
    }
}

/// Prints JSON to stdout.
pub fn print_json<T: serde::Serialize>(v: &T) {
    outln!("{}", serde_json::to_string(v).expect("JSON serialises"));
}
