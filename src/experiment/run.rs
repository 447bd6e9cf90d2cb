//! Run folders: the resolved config, the environment, `generations.csv`, the best design
//! and an atomic checkpoint, so any run can be resumed bit-identically.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::config::{environment_toml, parse_environment, ExperimentConfig};
use super::design_file::design_json;
use super::fsutil::{check_out_dir, write_atomic};
use crate::error::{Error, Result};
use crate::ga::evolution::Evaluation;
use crate::ga::{Chromosome, Generation, Problem, Summary};
use crate::sim::Environment;

/// Header of `generations.csv`.
pub const CSV_HEADER: &str =
    "generation,best,mean,min,successes,mutation_rate_next,sensors_on,rules_used,chromosome";

/// Version of the checkpoint's layout.
pub const CHECKPOINT_FORMAT: u32 = 2;

/// Checkpoint file name.
pub const CHECKPOINT: &str = "checkpoint.json";

/// The serialised state after an evaluated generation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    /// File format version.
    pub format: u32,
    /// The last evaluated generation.
    pub generation: u32,
    /// Its population, as the chromosomes' 64-bit words (compact and fast to write, since
    /// the checkpoint is rewritten every generation).
    #[serde(with = "as_words")]
    pub population: Vec<Chromosome>,
    /// Fitness of each individual as IEEE-754 bits (exact round trip).
    pub fitness_bits: Vec<u64>,
    /// Successful trials of each individual.
    pub successes: Vec<u32>,
    /// Robot-steps of each individual.
    pub robot_steps: Vec<u64>,
    /// Robot-steps simulated in the whole run so far.
    pub total_robot_steps: u64,
}

impl Checkpoint {
    /// Captures an evaluated generation.
    pub fn of(g: &Generation, total_robot_steps: u64) -> Self {
        Self {
            format: CHECKPOINT_FORMAT,
            generation: g.index,
            population: g.population.clone(),
            fitness_bits: g.evaluations.iter().map(|e| e.fitness.to_bits()).collect(),
            successes: g.evaluations.iter().map(|e| e.successes).collect(),
            robot_steps: g.evaluations.iter().map(|e| e.robot_steps).collect(),
            total_robot_steps,
        }
    }

    /// Rebuilds the evaluated generation.
    pub fn generation(&self) -> Generation {
        Generation {
            index: self.generation,
            population: self.population.clone(),
            evaluations: (0..self.population.len())
                .map(|i| Evaluation {
                    fitness: f64::from_bits(self.fitness_bits[i]),
                    successes: self.successes[i],
                    robot_steps: self.robot_steps[i],
                })
                .collect(),
        }
    }
}

mod as_words {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::ga::Chromosome;

    pub fn serialize<S: Serializer>(pop: &[Chromosome], s: S) -> Result<S::Ok, S::Error> {
        let words: Vec<[u64; 4]> = pop.iter().map(|c| c.words()).collect();
        words.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Chromosome>, D::Error> {
        let words = Vec::<[u64; 4]>::deserialize(d)?;
        Ok(words.into_iter().map(Chromosome::from_words).collect())
    }
}

/// One CSV row of a summary.
pub fn csv_row(s: &Summary) -> String {
    format!(
        "{},{},{},{},{},{},{},{},{}",
        s.generation,
        s.best,
        s.mean,
        s.min,
        s.successes,
        s.mutation_rate_next,
        s.sensors_on,
        s.rules_used,
        s.best_chromosome
    )
}

/// A run folder on disk.
#[derive(Clone, Debug)]
pub struct RunDir {
    /// Its path.
    pub path: PathBuf,
}

/// What a run folder holds besides its checkpoint.
#[derive(Clone, Debug)]
pub struct RunInputs {
    /// Resolved configuration.
    pub config: ExperimentConfig,
    /// Environment.
    pub env: Environment,
}

impl RunDir {
    /// Creates the folder (absent or empty) and writes `config.toml`, `environment.toml`
    /// and the CSV header.
    pub fn create(path: &Path, config: &ExperimentConfig, env: &Environment) -> Result<Self> {
        check_out_dir(path)?;
        std::fs::create_dir_all(path).map_err(|e| Error::io(path, e))?;
        let dir = Self {
            path: path.to_path_buf(),
        };
        write_atomic(&dir.file("config.toml"), config.to_toml().as_bytes())?;
        write_atomic(
            &dir.file("environment.toml"),
            environment_toml(env).as_bytes(),
        )?;
        write_atomic(
            &dir.file("generations.csv"),
            format!("{CSV_HEADER}\n").as_bytes(),
        )?;
        Ok(dir)
    }

    /// Opens an existing run folder.
    pub fn open(path: &Path) -> Result<Self> {
        if !path.join("config.toml").is_file() {
            return Err(Error::input(format!(
                "{}: not a run folder (no config.toml)",
                path.display()
            )));
        }
        Ok(Self {
            path: path.to_path_buf(),
        })
    }

    /// A file inside the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    fn read(&self, name: &str) -> Result<String> {
        let p = self.file(name);
        std::fs::read_to_string(&p).map_err(|e| Error::input(format!("{}: {e}", p.display())))
    }

    /// The run's configuration and environment.
    pub fn inputs(&self) -> Result<RunInputs> {
        let cfg_path = self.file("config.toml");
        let config = ExperimentConfig::from_resolved(
            &self.read("config.toml")?,
            &cfg_path.display().to_string(),
        )?;
        let env_path = self.file("environment.toml");
        let env = parse_environment(
            &self.read("environment.toml")?,
            &env_path.display().to_string(),
            &config,
        )?;
        Ok(RunInputs { config, env })
    }

    /// Raises the run's generation count to `n`, rewriting `config.toml` atomically, so the
    /// resumed run equals one evolved to `n` at once. Never lowers it below what is done:
    /// that is an input error naming `what` (the flag or button that asked for `n`).
    pub fn extend_to(&self, n: u32, what: &str) -> Result<()> {
        let mut inputs = self.inputs()?;
        let done = self.checkpoint()?.map_or(0, |c| c.generation + 1);
        if n < done {
            return Err(Error::input(format!(
                "{what}: the run already has {done} generations done; a resume can only extend it"
            )));
        }
        if n != inputs.config.ga.generations {
            inputs.config.ga.generations = n;
            inputs
                .config
                .validate()
                .map_err(|m| Error::input(format!("{what}: {m}")))?;
            write_atomic(
                &self.file("config.toml"),
                inputs.config.to_toml().as_bytes(),
            )?;
        }
        Ok(())
    }

    /// The checkpoint, if one was written.
    pub fn checkpoint(&self) -> Result<Option<Checkpoint>> {
        let p = self.file(CHECKPOINT);
        if !p.exists() {
            return Ok(None);
        }
        let text = self.read(CHECKPOINT)?;
        let c: Checkpoint = serde_json::from_str(&text)
            .map_err(|e| Error::input(format!("{}: {e}", p.display())))?;
        if c.format != CHECKPOINT_FORMAT {
            return Err(Error::input(format!(
                "{}: checkpoint format {}, this hexevo reads format {CHECKPOINT_FORMAT}",
                p.display(),
                c.format
            )));
        }
        let n = c.population.len();
        if c.fitness_bits.len() != n || c.successes.len() != n || c.robot_steps.len() != n || n == 0
        {
            return Err(Error::input(format!(
                "{}: inconsistent checkpoint",
                p.display()
            )));
        }
        Ok(Some(c))
    }

    /// The final best design (`best.txt`), if the run wrote one.
    pub fn best(&self) -> Result<Chromosome> {
        let p = self.file("best.txt");
        let text = self.read("best.txt")?;
        Chromosome::parse(&text).map_err(|e| Error::input(format!("{}: {e}", p.display())))
    }

    /// Keeps the rows of generations `0..=last` (drops any written after the checkpoint).
    ///
    /// `generations.csv` is appended one row per generation, not rewritten, so a kill can
    /// cut its last row short; such a row has no newline yet (and may even read as an
    /// earlier generation, "1" of "12,..."), so only newline-terminated rows are kept.
    pub fn truncate_csv(&self, last: Option<u32>) -> Result<()> {
        let text = self.read("generations.csv")?;
        let mut out = String::from(CSV_HEADER);
        out.push('\n');
        if let Some(last) = last {
            for line in text.split_inclusive('\n').skip(1) {
                let Some(line) = line.strip_suffix('\n') else {
                    continue;
                };
                let g: Option<u32> = line.split(',').next().and_then(|v| v.parse().ok());
                if matches!(g, Some(g) if g <= last) {
                    out.push_str(line);
                    out.push('\n');
                }
            }
        }
        if out == text {
            return Ok(());
        }
        write_atomic(&self.file("generations.csv"), out.as_bytes())
    }

    /// Reads `generations.csv` back as rows of (generation, best, mean, min, successes).
    pub fn curves(&self) -> Result<Vec<CurveRow>> {
        let p = self.file("generations.csv");
        let text = self.read("generations.csv")?;
        let mut rows = Vec::new();
        for (i, line) in text.lines().enumerate().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let bad = || Error::input(format!("{}:{}: malformed row", p.display(), i + 1));
            if f.len() != 9 {
                return Err(bad());
            }
            rows.push(CurveRow {
                generation: f[0].parse().map_err(|_| bad())?,
                best: f[1].parse().map_err(|_| bad())?,
                mean: f[2].parse().map_err(|_| bad())?,
                min: f[3].parse().map_err(|_| bad())?,
                successes: f[4].parse().map_err(|_| bad())?,
                chromosome: Chromosome::parse(f[8]).map_err(|_| bad())?,
            });
        }
        Ok(rows)
    }
}

/// One generation of a run's learning curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveRow {
    /// Generation.
    pub generation: u32,
    /// Best fitness.
    pub best: f64,
    /// Mean fitness.
    pub mean: f64,
    /// Lowest fitness.
    pub min: f64,
    /// Individuals with a success.
    pub successes: u32,
    /// That generation's best chromosome.
    pub chromosome: Chromosome,
}

/// How an evolution loop reports progress and is stopped.
pub trait Progress {
    /// After each generation.
    fn generation(&mut self, _s: &Summary, _total: u32) {}
    /// Whether to stop now (after the checkpoint of the current generation).
    fn should_stop(&self) -> bool {
        false
    }
}

/// Reports nothing.
pub struct Quiet;
impl Progress for Quiet {}

/// What a finished (or stopped) loop did.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Generations evaluated in total (the last is `generations - 1`).
    pub generations: u32,
    /// Robot-steps of the whole run.
    pub robot_steps: u64,
    /// The last generation's summary.
    pub last: Option<Summary>,
    /// Whether the loop was stopped before the configured end.
    pub interrupted: bool,
}

/// The problem a run folder's inputs define.
pub fn problem(inputs: &RunInputs) -> Result<Problem> {
    let cfg = &inputs.config;
    Ok(Problem {
        world: cfg.world(),
        env: inputs.env.clone(),
        profile: cfg.noise_profile(&cfg.profile)?.clone(),
        fitness: cfg.fitness.clone(),
        ga: cfg.ga.clone(),
        trials: cfg.trial.trials,
        seed: cfg.seed,
    })
}

/// A run being evolved one generation at a time, writing its folder as it goes. The CLI
/// drives it to the end; the studio's worker steps, pauses and stops it.
pub struct Runner {
    dir: RunDir,
    inputs: RunInputs,
    problem: Problem,
    csv: std::fs::File,
    current: Option<Generation>,
    robot_steps: u64,
    last: Option<Summary>,
}

impl Runner {
    /// Opens (or resumes) the run in `dir` from its checkpoint, dropping any CSV rows
    /// written after it.
    pub fn open(dir: &RunDir) -> Result<Self> {
        let inputs = dir.inputs()?;
        let p = problem(&inputs)?;
        let ck = dir.checkpoint()?;
        if let Some(c) = &ck {
            if c.population.len() != p.ga.population {
                return Err(Error::input(format!(
                    "{}: checkpoint has {} individuals, config.toml says {}",
                    dir.file(CHECKPOINT).display(),
                    c.population.len(),
                    p.ga.population
                )));
            }
        }
        dir.truncate_csv(ck.as_ref().map(|c| c.generation))?;
        let (current, robot_steps) = match ck {
            Some(c) => (Some(c.generation()), c.total_robot_steps),
            None => (None, 0),
        };
        let csv_path = dir.file("generations.csv");
        let csv = std::fs::OpenOptions::new()
            .append(true)
            .open(&csv_path)
            .map_err(|e| Error::io(&csv_path, e))?;
        let last = current.as_ref().map(|g| p.summarize(g));
        Ok(Self {
            dir: dir.clone(),
            inputs,
            problem: p,
            csv,
            current,
            robot_steps,
            last,
        })
    }

    /// The run's problem (world, environment, GA settings).
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// The run's configuration and environment.
    pub fn inputs(&self) -> &RunInputs {
        &self.inputs
    }

    /// The last evaluated generation.
    pub fn current(&self) -> Option<&Generation> {
        self.current.as_ref()
    }

    /// The last generation's summary.
    pub fn last(&self) -> Option<&Summary> {
        self.last.as_ref()
    }

    /// Generations evaluated so far.
    pub fn generations_done(&self) -> u32 {
        self.current.as_ref().map_or(0, |g| g.index + 1)
    }

    /// Robot-steps simulated in the whole run.
    pub fn robot_steps(&self) -> u64 {
        self.robot_steps
    }

    /// Whether every configured generation has been evaluated.
    pub fn finished(&self) -> bool {
        self.generations_done() >= self.problem.ga.generations
    }

    /// Evaluates the next generation (on the current rayon pool), appends its CSV row and
    /// writes the checkpoint; after the last one, `best.txt` and `best.json`. `None` when
    /// the run is finished.
    pub fn step(&mut self) -> Result<Option<&Summary>> {
        if self.finished() {
            return Ok(None);
        }
        let p = &self.problem;
        let g = match &self.current {
            None => p.first_generation(),
            Some(prev) => p.next_generation(prev),
        };
        let s = p.summarize(&g);
        self.robot_steps += s.robot_steps;
        let csv_path = self.dir.file("generations.csv");
        writeln!(self.csv, "{}", csv_row(&s)).map_err(|e| Error::io(&csv_path, e))?;
        self.csv.flush().map_err(|e| Error::io(&csv_path, e))?;
        let is_last = g.index + 1 >= p.ga.generations;
        if is_last || g.index % p.ga.checkpoint_every == 0 {
            self.write_checkpoint(&g)?;
        }
        if is_last {
            write_best(&self.dir, &self.inputs, &s)?;
        }
        self.current = Some(g);
        self.last = Some(s);
        Ok(self.last.as_ref())
    }

    /// Writes the checkpoint of the current generation now (before stopping early).
    pub fn checkpoint_now(&self) -> Result<()> {
        match &self.current {
            Some(g) => self.write_checkpoint(g),
            None => Ok(()),
        }
    }

    fn write_checkpoint(&self, g: &Generation) -> Result<()> {
        let json = serde_json::to_string(&Checkpoint::of(g, self.robot_steps))
            .expect("checkpoint serialises");
        write_atomic(&self.dir.file(CHECKPOINT), json.as_bytes())
    }
}

/// Runs (or resumes) the run in `dir` up to its configured generation count.
pub fn run_evolution(dir: &RunDir, progress: &mut dyn Progress) -> Result<RunResult> {
    let mut runner = Runner::open(dir)?;
    let total = runner.problem().ga.generations;
    let mut interrupted = false;
    while !runner.finished() {
        if progress.should_stop() {
            runner.checkpoint_now()?;
            interrupted = true;
            break;
        }
        if let Some(s) = runner.step()? {
            progress.generation(s, total);
        }
    }
    Ok(RunResult {
        generations: runner.generations_done(),
        robot_steps: runner.robot_steps(),
        last: runner.last().cloned(),
        interrupted,
    })
}

/// Writes `best.txt` and `best.json` for the last generation's best.
pub fn write_best(dir: &RunDir, inputs: &RunInputs, s: &Summary) -> Result<()> {
    write_atomic(
        &dir.file("best.txt"),
        format!("{}\n", s.best_chromosome).as_bytes(),
    )?;
    let json = design_json(&s.best_chromosome, &inputs.config, Some(s.best));
    write_atomic(&dir.file("best.json"), json.as_bytes())
}
