//! Run folders: the resolved config, the environment, `generations.csv`, the best design
//! and an atomic checkpoint, so any run can be resumed bit-identically.
//!
//! One writer at a time: whoever writes a folder holds its [`RunLock`] (the functions that
//! write take it as an argument, so no write can forget it). Readers take no lock, so a
//! reader may look at a folder while its writer appends to it; [`RunDir::read`] accepts only
//! what a single uninterrupted writer, stopped at some instant, could have left (rows
//! 0..n-1 in order, agreeing with the checkpoint), and names the file and line otherwise.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::config::{environment_toml, parse_environment, ExperimentConfig};
use super::design_file::design_json;
use super::fsutil::{check_out_dir, remove_stale_temps, write_atomic};
use super::history::{self, morphology_header, LINEAGE_FILE, LINEAGE_HEADER, MORPHOLOGY_FILE};
use super::lock::{RunLock, LOCK_FILE};
use crate::error::{Error, Result};
use crate::ga::evolution::Evaluation;
use crate::ga::{Chromosome, Generation, PartialGeneration, Problem, Summary};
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
    /// Creates the folder (absent or empty), takes its lock and writes `config.toml`,
    /// `environment.toml` and the CSV header. The lock is the caller's to keep while it
    /// evolves the run.
    pub fn create(
        path: &Path,
        config: &ExperimentConfig,
        env: &Environment,
    ) -> Result<(Self, RunLock)> {
        check_out_dir(path)?;
        std::fs::create_dir_all(path).map_err(|e| Error::io(path, e))?;
        let lock = RunLock::acquire(path)?;
        // Another process may have written here between the check and the lock.
        check_out_dir(path)?;
        let dir = Self::create_locked(&lock, config, env)?;
        Ok((dir, lock))
    }

    /// Writes a new run into the folder `lock` holds (empty but for the lock file).
    pub fn create_locked(
        lock: &RunLock,
        config: &ExperimentConfig,
        env: &Environment,
    ) -> Result<Self> {
        let dir = Self {
            path: lock.dir().to_path_buf(),
        };
        write_atomic(&dir.file("config.toml"), config.to_toml().as_bytes())?;
        write_atomic(
            &dir.file("environment.toml"),
            environment_toml(env).as_bytes(),
        )?;
        for (name, header) in appended_files() {
            write_atomic(&dir.file(name), format!("{header}\n").as_bytes())?;
        }
        Ok(dir)
    }

    /// Opens an existing run folder for reading, checking what it holds
    /// ([`RunDir::read`]): a damaged folder is an error naming the file and line.
    pub fn open(path: &Path) -> Result<Self> {
        if !path.join("config.toml").is_file() {
            return Err(Error::input(format!(
                "{}: not a run folder (no config.toml)",
                path.display()
            )));
        }
        let dir = Self {
            path: path.to_path_buf(),
        };
        dir.read()?;
        Ok(dir)
    }

    /// Takes the folder's writer lock ([`Error::Busy`] when another process writes it).
    pub fn lock(&self) -> Result<RunLock> {
        RunLock::acquire(&self.path)
    }

    /// Removes everything in the folder `lock` holds but the lock file (a run redone from
    /// scratch).
    pub fn clear(lock: &RunLock) -> Result<()> {
        let dir = lock.dir();
        let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
        for e in entries {
            let e = e.map_err(|e| Error::io(dir, e))?;
            if e.file_name() == LOCK_FILE {
                continue;
            }
            let p = e.path();
            let removed = if e.file_type().is_ok_and(|t| t.is_dir()) {
                std::fs::remove_dir_all(&p)
            } else {
                std::fs::remove_file(&p)
            };
            removed.map_err(|e| Error::io(&p, e))?;
        }
        Ok(())
    }

    /// A file inside the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    fn read_file(&self, name: &str) -> Result<String> {
        let p = self.file(name);
        std::fs::read_to_string(&p).map_err(|e| Error::input(format!("{}: {e}", p.display())))
    }

    /// The run's configuration and environment.
    pub fn inputs(&self) -> Result<RunInputs> {
        let cfg_path = self.file("config.toml");
        let config = ExperimentConfig::from_resolved(
            &self.read_file("config.toml")?,
            &cfg_path.display().to_string(),
        )?;
        let env_path = self.file("environment.toml");
        let env = parse_environment(
            &self.read_file("environment.toml")?,
            &env_path.display().to_string(),
            &config,
        )?;
        Ok(RunInputs { config, env })
    }

    /// Raises the run's generation count to `n`, rewriting `config.toml` atomically, so the
    /// resumed run equals one evolved to `n` at once. Never lowers it below what is done:
    /// that is an input error naming `what` (the flag or button that asked for `n`).
    ///
    /// A finished run's best files are removed first (the extended run writes its own at its
    /// end): a `best.txt` of the old last generation beside a config of `n` generations is
    /// not what an uninterrupted run of `n` ever leaves, so a kill between the extension's
    /// last checkpoint and its best files would otherwise look damaged to [`RunDir::read`].
    pub fn extend_to(&self, lock: &RunLock, n: u32, what: &str) -> Result<()> {
        debug_assert_eq!(lock.dir(), self.path, "the lock of another folder");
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
            // best.txt first: it is the file readers check.
            for name in ["best.txt", "best.json"] {
                let p = self.file(name);
                match std::fs::remove_file(&p) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        return Err(Error::io(&p, e))
                    }
                    _ => {}
                }
            }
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
        let text = self.read_file(CHECKPOINT)?;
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
        let text = self.read_file("best.txt")?;
        Chromosome::parse(&text).map_err(|e| Error::input(format!("{}: {e}", p.display())))
    }

    /// Keeps the rows of generations `0..=last` (drops any written after the checkpoint).
    ///
    /// `generations.csv` is appended one row per generation, not rewritten, so a kill can
    /// cut its last row short; such a row has no newline yet (and may even read as an
    /// earlier generation, "1" of "12,..."), so only newline-terminated rows are kept.
    pub fn truncate_csv(&self, lock: &RunLock, last: Option<u32>) -> Result<()> {
        self.truncate_rows(lock, "generations.csv", CSV_HEADER, last)
    }

    /// [`RunDir::truncate_csv`] for any of the files appended a row per generation
    /// (`name`, with its `header`), each row starting with its generation.
    fn truncate_rows(
        &self,
        lock: &RunLock,
        name: &str,
        header: &str,
        last: Option<u32>,
    ) -> Result<()> {
        debug_assert_eq!(lock.dir(), self.path, "the lock of another folder");
        let text = self.read_file(name)?;
        let mut out = String::from(header);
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
        write_atomic(&self.file(name), out.as_bytes())
    }

    /// Whether the folder keeps the run's history (`lineage.csv`, `morphology.csv`): every
    /// folder created since they exist; an older one is resumed without them.
    pub fn has_history(&self) -> bool {
        self.file(LINEAGE_FILE).exists() && self.file(MORPHOLOGY_FILE).exists()
    }

    /// Reads `generations.csv` back as rows of (generation, best, mean, min, successes),
    /// checked as [`RunDir::read`] checks it.
    pub fn curves(&self) -> Result<Vec<CurveRow>> {
        Ok(self.read()?.rows)
    }

    /// Reads the folder as a reader must, without its lock, while a writer may be
    /// appending to it, and checks that it holds what one uninterrupted writer, stopped at
    /// some instant, could have left:
    ///
    /// - `generations.csv` has the header, then rows of generations 0, 1, 2, ... in order;
    ///   a last line without its newline is a row still being written (or cut by a kill)
    ///   and is not read;
    /// - every checkpointed generation has its row, and the checkpointed generation's row
    ///   is exactly the summary of the checkpoint's population;
    /// - no row goes past the generation at which the next checkpoint was due (a run writes
    ///   a row, then that generation's checkpoint when due; generation 0 always has one);
    /// - a finished run's `best.txt` is its last generation's best.
    ///
    /// Anything else is an input error naming the file, the line and what was expected.
    /// The checkpoint is read before and after `generations.csv` (a writer only moves it
    /// forward, and only after the row), so a folder being written is never called damaged.
    pub fn read(&self) -> Result<RunReading> {
        let before = self.checkpoint()?;
        let csv_path = self.file("generations.csv");
        let origin = csv_path.display().to_string();
        let text = self.read_file("generations.csv")?;
        let after = self.checkpoint()?.map(|c| c.generation);
        // Read last: an extension rewrites config.toml before its first new row.
        let inputs = self.inputs()?;
        let (total, every) = (
            inputs.config.ga.generations,
            inputs.config.ga.checkpoint_every,
        );
        let ck_path = self.file(CHECKPOINT);
        let ck = ck_path.display();

        let complete = text.rfind('\n').map_or("", |i| &text[..=i]);
        let mut lines = complete.lines();
        if lines.next() != Some(CSV_HEADER) {
            return Err(Error::input(format!(
                "{origin}:1: expected the header `{CSV_HEADER}`"
            )));
        }
        let rows = parse_curves(complete, &origin)?;
        if let Some((i, r)) = rows
            .iter()
            .enumerate()
            .find(|(i, r)| r.generation != *i as u32)
        {
            return Err(Error::input(format!(
                "{origin}:{}: generation {}, expected generation {i} (rows are generations 0, 1, 2, ... in order, each once)",
                i + 2,
                r.generation
            )));
        }
        let n = rows.len() as u32;
        if let Some(c) = &before {
            let g = c.generation;
            if g >= total {
                return Err(Error::input(format!(
                    "{ck}: generation {g}, but config.toml has {total} generations (0..{})",
                    total.saturating_sub(1)
                )));
            }
            if c.population.len() != inputs.config.ga.population {
                return Err(Error::input(format!(
                    "{ck}: checkpoint has {} individuals, config.toml says {}",
                    c.population.len(),
                    inputs.config.ga.population
                )));
            }
            if n <= g {
                let has = match n {
                    0 => "has no rows".to_string(),
                    n => format!("ends after generation {}", n - 1),
                };
                return Err(Error::input(format!(
                    "{origin}:{}: {has}, expected rows up to generation {g} ({ck} is at generation {g}): generations.csv is truncated",
                    n + 2
                )));
            }
            let want = csv_row(&problem(&inputs)?.summarize(&c.generation()));
            let line = complete.lines().nth(g as usize + 1).unwrap_or_default();
            if line != want {
                return Err(Error::input(format!(
                    "{origin}:{}: the row of generation {g} does not match {ck} (expected `{want}`)",
                    g + 2
                )));
            }
        }
        let due = next_checkpoint(after, total, every);
        if n > due + 1 {
            let at = match after {
                Some(a) => format!("{ck} is at generation {a}"),
                None => format!("there is no {ck}"),
            };
            return Err(Error::input(format!(
                "{origin}:{}: a row of generation {}, but {at}: a run writes rows at most up to generation {due} before its next checkpoint",
                due + 3,
                due + 1
            )));
        }
        let best_path = self.file("best.txt");
        let best = if best_path.is_file() {
            Some(self.best()?)
        } else {
            None
        };
        let reading = RunReading {
            config: inputs.config,
            checkpoint: before.map(|c| c.generation),
            rows,
            best,
        };
        if let (Some(best), true) = (reading.best, reading.complete()) {
            let last = reading.rows.last().expect("a complete run has rows");
            if best != last.chromosome {
                return Err(Error::input(format!(
                    "{}: is not the best of the last generation ({}) in generations.csv",
                    best_path.display(),
                    last.generation
                )));
            }
        }
        Ok(reading)
    }

    /// The folder's state: the one reading of a run folder that `sweep status`, `sweep
    /// run` and `sweep collect` share.
    ///
    /// - not started: no folder, or no checkpoint and at most one row (generation 0's row
    ///   is written just before its checkpoint: a kill in between keeps nothing);
    /// - partial: [`RunDir::read`] accepts it, with generations left (or its best files
    ///   not yet written);
    /// - done: every generation, its row and checkpoint, and the last one's best in
    ///   `best.txt`;
    /// - damaged: anything [`RunDir::read`] refuses, with its line. A folder whose
    ///   checkpoint was deleted but that has rows of later generations is damaged (not
    ///   "not started"): it holds results that nothing vouches for.
    pub fn state(&self) -> FolderState {
        if !self.path.is_dir() {
            return FolderState::NotStarted;
        }
        if !self.file(CHECKPOINT).exists() {
            let rows = std::fs::read_to_string(self.file("generations.csv"))
                .map_or(0, |t| t.matches('\n').count().saturating_sub(1));
            if rows <= 1 {
                return FolderState::NotStarted;
            }
        }
        match self.read() {
            Err(e) => FolderState::Damaged(e.to_string()),
            Ok(r) if r.finished() => FolderState::Done(r),
            Ok(r) if r.checkpoint.is_none() => FolderState::NotStarted,
            Ok(r) => FolderState::Partial(r),
        }
    }
}

/// The generation whose checkpoint is due next after generation `after` was checkpointed
/// (`None`: none yet): rows never go past it.
fn next_checkpoint(after: Option<u32>, total: u32, every: u32) -> u32 {
    match after {
        None => 0,
        Some(c) if c + 1 >= total => c,
        Some(c) => ((c / every.max(1) + 1) * every.max(1)).min(total - 1),
    }
}

/// A run folder as [`RunDir::read`] found it.
#[derive(Clone, Debug)]
pub struct RunReading {
    /// Its configuration.
    pub config: ExperimentConfig,
    /// The last checkpointed generation, if any.
    pub checkpoint: Option<u32>,
    /// The complete rows of `generations.csv` (row k is generation k).
    pub rows: Vec<CurveRow>,
    /// `best.txt`, if written.
    pub best: Option<Chromosome>,
}

impl RunReading {
    /// Generations kept (resumable from the checkpoint).
    pub fn generations_done(&self) -> u32 {
        self.checkpoint.map_or(0, |c| c + 1)
    }

    /// Whether every configured generation is checkpointed and has its row.
    fn complete(&self) -> bool {
        let total = self.config.ga.generations;
        self.generations_done() >= total && self.rows.len() as u32 == total
    }

    /// Whether the run is finished: every generation, and the best files.
    pub fn finished(&self) -> bool {
        self.complete() && self.best.is_some()
    }
}

/// What a run folder holds ([`RunDir::state`]).
#[derive(Clone, Debug)]
pub enum FolderState {
    /// Nothing evaluated is kept.
    NotStarted,
    /// Resumable, with generations (or its best files) left.
    Partial(RunReading),
    /// Finished.
    Done(RunReading),
    /// Not what a run writes; the line says what and where.
    Damaged(String),
}

/// Parses the text of a `generations.csv` (from `origin`, named in errors) into rows of
/// (generation, best, mean, min, successes).
pub fn parse_curves(text: &str, origin: &str) -> Result<Vec<CurveRow>> {
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let bad = || Error::input(format!("{origin}:{}: malformed row", i + 1));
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

/// A run folder's files held in memory, by file name: what a [`RunDir`] of the same run
/// holds on disk, byte for byte (a run in a browser page, which has no file system).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunFiles {
    files: BTreeMap<String, String>,
}

impl RunFiles {
    /// The contents of file `name` (`generations.csv`, `best.json`, ...), if written.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.files.get(name).map(String::as_str)
    }

    /// The names of the files written so far, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.files.keys().map(String::as_str)
    }

    fn put(&mut self, name: &str, text: String) {
        self.files.insert(name.to_string(), text);
    }

    /// These files but `name` (the page's copy leaves out the checkpoint, which only the
    /// runner reads).
    pub fn without(&self, name: &str) -> RunFiles {
        let mut files = self.files.clone();
        files.remove(name);
        RunFiles { files }
    }

    /// These files but those `names`.
    pub fn without_all(&self, names: &[&str]) -> RunFiles {
        let files = self
            .files
            .iter()
            .filter(|(k, _)| !names.contains(&k.as_str()))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        RunFiles { files }
    }

    /// The row of generation `g` of the appended file `name` (with its newline), looked for
    /// from the end.
    pub fn row_of(&self, name: &str, g: u32) -> Option<String> {
        let text = self.files.get(name)?;
        let prefix = format!("{g},");
        text.lines()
            .rev()
            .find(|l| l.starts_with(&prefix))
            .map(|l| format!("{l}\n"))
    }

    /// The generation of the last row of the appended file `name`; `None` for a header
    /// alone (or no such file).
    pub fn last_generation(&self, name: &str) -> Option<u32> {
        let text = self.files.get(name)?;
        text.lines().skip(1).last()?.split(',').next()?.parse().ok()
    }

    /// Appends `row` (with its newline), generation `g`'s, to the file `name` if it is the
    /// next row (a page's copy of a run growing a row at a time; a row it has is skipped).
    pub fn append_row_of(&mut self, name: &str, g: u32, row: &str) {
        let next = self.last_generation(name).map_or(0, |l| l + 1);
        if g == next {
            self.files.entry(name.to_string()).or_default().push_str(row);
        }
    }

    /// Takes the files `names` from `from` where these files lack them (a page's copy keeps
    /// the history it was sent whole and has been appending to).
    pub fn keep_from(&mut self, from: RunFiles, names: &[&str]) {
        for (k, v) in from.files {
            if names.contains(&k.as_str()) && !self.files.contains_key(&k) {
                self.files.insert(k, v);
            }
        }
    }

    /// The run's configuration and environment, read from its `config.toml` and
    /// `environment.toml` exactly as [`Runner::in_memory`] reads them back (so a copy of the
    /// files, such as the page's, gives the run's own problem).
    pub fn inputs(&self) -> Result<RunInputs> {
        let text = |name: &str| {
            self.files.get(name).ok_or_else(|| {
                crate::error::Error::input(format!("{name}: not among the run's files"))
            })
        };
        let config = ExperimentConfig::from_resolved(text("config.toml")?, "config.toml")?;
        let env = parse_environment(text("environment.toml")?, "environment.toml", &config)?;
        Ok(RunInputs { config, env })
    }
}

/// The files a run appends one row to per generation, with their headers, in the order
/// a generation's rows are appended: the history first, `generations.csv` last, so a
/// reader that sees a generation's row in `generations.csv` finds its history rows too.
fn appended_files() -> [(&'static str, String); 3] {
    [
        (LINEAGE_FILE, LINEAGE_HEADER.to_string()),
        (MORPHOLOGY_FILE, morphology_header()),
        ("generations.csv", CSV_HEADER.to_string()),
    ]
}

/// Where a [`Runner`] writes its run folder.
enum Store {
    /// On disk, with the appended files open for appending (`lineage.csv`,
    /// `morphology.csv`, `generations.csv`; an older folder without the history has only
    /// the last), under the folder's lock.
    Dir {
        dir: RunDir,
        appended: Vec<(&'static str, std::fs::File)>,
        _lock: RunLock,
    },
    /// In memory.
    Memory(RunFiles),
}

impl Store {
    /// Appends one row to the appended file `name`; a folder without that file (an older
    /// one, without the history) is left as it is.
    fn append_row(&mut self, name: &str, row: &str) -> Result<()> {
        match self {
            Store::Dir { dir, appended, .. } => {
                let Some((_, file)) = appended.iter_mut().find(|(n, _)| *n == name) else {
                    return Ok(());
                };
                // One write of the whole row and its newline (never the row, then the
                // newline): a reader sees the row whole or not at all.
                let path = dir.file(name);
                file.write_all(format!("{row}\n").as_bytes())
                    .map_err(|e| Error::io(&path, e))?;
                file.flush().map_err(|e| Error::io(&path, e))
            }
            Store::Memory(files) => {
                let csv = files.files.entry(name.into()).or_default();
                csv.push_str(row);
                csv.push('\n');
                Ok(())
            }
        }
    }

    /// Writes (replaces) a whole file, atomically on disk.
    fn write(&mut self, name: &str, text: String) -> Result<()> {
        match self {
            Store::Dir { dir, .. } => write_atomic(&dir.file(name), text.as_bytes()),
            Store::Memory(files) => {
                files.put(name, text);
                Ok(())
            }
        }
    }
}

/// A run being evolved one generation at a time, writing its folder as it goes. The CLI
/// drives it to the end; the studio's worker steps, pauses and stops it; a browser page,
/// which has neither threads nor files, evolves it in memory ([`Runner::in_memory`]) a
/// slice of a generation per frame ([`Runner::step_slice`]).
pub struct Runner {
    store: Store,
    inputs: RunInputs,
    problem: Problem,
    current: Option<Generation>,
    /// The next generation while it is evaluated in slices.
    partial: Option<PartialGeneration>,
    robot_steps: u64,
    last: Option<Summary>,
}

/// How far [`Runner::step_slice`] got.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SliceProgress {
    /// The generation being evaluated has `evaluated` of `population` individuals done.
    Partial {
        /// Generation number.
        generation: u32,
        /// Individuals evaluated so far.
        evaluated: usize,
        /// Population size.
        population: usize,
    },
    /// The slice completed generation `.0`: its row and files are written
    /// ([`Runner::last`] is its summary).
    Generation(u32),
    /// The run has all its configured generations; nothing was done.
    Finished,
}

impl Runner {
    /// Opens (or resumes) the run in `dir`, whose lock the runner keeps until it is
    /// dropped, from its checkpoint: a folder [`RunDir::read`] refuses is an error, rows
    /// written after the checkpoint are dropped, and a finished run whose best files a kill
    /// left unwritten gets them.
    pub fn open(dir: &RunDir, lock: RunLock) -> Result<Self> {
        debug_assert_eq!(lock.dir(), dir.path, "the lock of another folder");
        // A writer killed between an atomic write's temporary file and its rename leaves
        // the file behind; holding the lock, every such file is a dead writer's.
        remove_stale_temps(&dir.path)?;
        dir.read()?;
        let inputs = dir.inputs()?;
        let p = problem(&inputs)?;
        let ck = dir.checkpoint()?;
        let last_kept = ck.as_ref().map(|c| c.generation);
        let history = dir.has_history();
        let mut appended = Vec::new();
        for (name, header) in appended_files() {
            if !history && name != "generations.csv" {
                continue;
            }
            dir.truncate_rows(&lock, name, &header, last_kept)?;
            let path = dir.file(name);
            let file = std::fs::OpenOptions::new()
                .append(true)
                .open(&path)
                .map_err(|e| Error::io(&path, e))?;
            appended.push((name, file));
        }
        let (current, robot_steps) = match ck {
            Some(c) => (Some(c.generation()), c.total_robot_steps),
            None => (None, 0),
        };
        let last = current.as_ref().map(|g| p.summarize(g));
        if let Some(s) = last
            .as_ref()
            .filter(|s| s.generation + 1 >= p.ga.generations)
        {
            for (name, text) in best_files(&inputs, s) {
                if std::fs::read_to_string(dir.file(name)).ok().as_deref() != Some(&text) {
                    write_atomic(&dir.file(name), text.as_bytes())?;
                }
            }
        }
        Ok(Self {
            store: Store::Dir {
                dir: dir.clone(),
                appended,
                _lock: lock,
            },
            inputs,
            problem: p,
            current,
            partial: None,
            robot_steps,
            last,
        })
    }

    /// A new run of `config` in `env` held in memory: the files [`RunDir::create`] would
    /// write, read back as [`Runner::open`] reads them, so the run is the one `hexevo
    /// evolve` makes of the same settings, bit for bit.
    pub fn in_memory(config: &ExperimentConfig, env: &Environment) -> Result<Self> {
        let mut files = RunFiles::default();
        files.put("config.toml", config.to_toml());
        files.put("environment.toml", environment_toml(env));
        for (name, header) in appended_files() {
            files.put(name, format!("{header}\n"));
        }
        let inputs = files.inputs()?;
        let problem = problem(&inputs)?;
        Ok(Self {
            store: Store::Memory(files),
            inputs,
            problem,
            current: None,
            partial: None,
            robot_steps: 0,
            last: None,
        })
    }

    /// The run folder's files, for a run held in memory; `None` for one on disk.
    pub fn files(&self) -> Option<&RunFiles> {
        match &self.store {
            Store::Memory(files) => Some(files),
            Store::Dir { .. } => None,
        }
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
        // A generation half evaluated in slices is finished in slices: its bred population
        // is the same either way.
        if self.partial.is_some() {
            self.step_slice(usize::MAX)?;
            return Ok(self.last.as_ref());
        }
        let p = &self.problem;
        let (g, parents) = match &self.current {
            None => (p.first_generation(), Vec::new()),
            Some(prev) => p.next_generation_bred(prev),
        };
        self.record(g, &parents)?;
        Ok(self.last.as_ref())
    }

    /// Evaluates up to `individuals` more individuals of the next generation on the calling
    /// thread (no thread pool), breeding it first if it is not begun; when that completes
    /// the generation, writes its row and files exactly as [`Runner::step`] does. A page
    /// calls it with a few individuals at a time until its frame budget is spent; the run
    /// equals the CLI's bit for bit however it is sliced.
    pub fn step_slice(&mut self, individuals: usize) -> Result<SliceProgress> {
        if self.finished() {
            return Ok(SliceProgress::Finished);
        }
        let p = &self.problem;
        let mut partial = match self.partial.take() {
            Some(g) => g,
            None => p.begin_generation(self.current.as_ref()),
        };
        p.evaluate_slice(&mut partial, individuals);
        match partial.into_bred() {
            Ok((g, parents)) => {
                let index = g.index;
                self.record(g, &parents)?;
                Ok(SliceProgress::Generation(index))
            }
            Err(partial) => {
                let progress = SliceProgress::Partial {
                    generation: partial.index(),
                    evaluated: partial.evaluated(),
                    population: partial.population_size(),
                };
                self.partial = Some(partial);
                Ok(progress)
            }
        }
    }

    /// Records an evaluated generation bred with `parents`: its history rows and CSV row,
    /// the checkpoint when due, and after the last one `best.txt` and `best.json`.
    fn record(&mut self, g: Generation, parents: &[[u32; 2]]) -> Result<()> {
        let p = &self.problem;
        let s = p.summarize(&g);
        self.robot_steps += s.robot_steps;
        let [lineage, morphology] = history::rows_of(p, &g, s.best_index, parents);
        self.store.append_row(LINEAGE_FILE, &lineage)?;
        self.store.append_row(MORPHOLOGY_FILE, &morphology)?;
        self.store.append_row("generations.csv", &csv_row(&s))?;
        let is_last = g.index + 1 >= p.ga.generations;
        if is_last || g.index % p.ga.checkpoint_every == 0 {
            self.write_checkpoint(&g)?;
        }
        if is_last {
            for (name, text) in best_files(&self.inputs, &s) {
                self.store.write(name, text)?;
            }
        }
        self.current = Some(g);
        self.last = Some(s);
        Ok(())
    }

    /// Writes the checkpoint of the current generation now (before stopping early), so
    /// the folder resumes from it. A run in memory is never resumed from its files (they
    /// go with the page), so for it this does nothing.
    pub fn checkpoint_now(&self) -> Result<()> {
        match (&self.store, &self.current) {
            (Store::Dir { dir, .. }, Some(g)) => {
                write_atomic(&dir.file(CHECKPOINT), self.checkpoint_json(g).as_bytes())
            }
            _ => Ok(()),
        }
    }

    fn write_checkpoint(&mut self, g: &Generation) -> Result<()> {
        let json = self.checkpoint_json(g);
        self.store.write(CHECKPOINT, json)
    }

    fn checkpoint_json(&self, g: &Generation) -> String {
        serde_json::to_string(&Checkpoint::of(g, self.robot_steps)).expect("checkpoint serialises")
    }
}

/// Runs (or resumes) the run in `dir`, under its `lock`, up to its configured generation
/// count.
pub fn run_evolution(
    dir: &RunDir,
    lock: RunLock,
    progress: &mut dyn Progress,
) -> Result<RunResult> {
    let mut runner = Runner::open(dir, lock)?;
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
    for (name, text) in best_files(inputs, s) {
        write_atomic(&dir.file(name), text.as_bytes())?;
    }
    Ok(())
}

/// The names and contents of `best.txt` and `best.json` for the last generation's best.
pub fn best_files(inputs: &RunInputs, s: &Summary) -> [(&'static str, String); 2] {
    [
        ("best.txt", format!("{}\n", s.best_chromosome)),
        (
            "best.json",
            design_json(&s.best_chromosome, &inputs.config, Some(s.best)),
        ),
    ]
}

#[cfg(test)]
mod tests;
