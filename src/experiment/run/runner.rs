//! The runner: a run evolved one generation (or a slice of one) at a time, writing its
//! folder as it goes, and the loop that drives it to the end.

use super::best::best_files;
use super::checkpoint::{Checkpoint, CHECKPOINT};
use super::csv::{appended_files, csv_row};
use super::dir::RunDir;
use super::files::RunFiles;
use super::inputs::{problem, RunInputs};
use super::store::Store;
use crate::error::{Error, Result};
use crate::experiment::config::{environment_toml, ExperimentConfig};
use crate::experiment::fsutil::{remove_stale_temps, write_atomic, write_atomic_unsynced};
use crate::experiment::history::{self, LINEAGE_FILE, MORPHOLOGY_FILE};
use crate::experiment::lock::RunLock;
use crate::ga::{Generation, PartialGeneration, Problem, Summary};
use crate::sim::Environment;

/// How an evolution loop reports progress and is stopped.
pub trait Progress {
    /// After each generation.
    fn generation(&mut self, _s: &Summary, _total: u32) {}
    /// Whether to stop now (after the checkpoint of the current generation).
    fn should_stop(&self) -> bool {
        false
    }
}

/// Reports nothing, and is never stopped; as the pipelines'
/// [`ExecHooks`](crate::experiment::pipeline::ExecHooks), runs without progress and says
/// nothing.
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
        // An older folder without the history files gets none: nothing to summarise.
        if self.store.keeps_history() {
            let [lineage, morphology] = history::rows_of(p, &g, s.best_index, parents);
            self.store.append_row(LINEAGE_FILE, &lineage)?;
            self.store.append_row(MORPHOLOGY_FILE, &morphology)?;
        }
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
                write_atomic_unsynced(&dir.file(CHECKPOINT), self.checkpoint_json(g).as_bytes())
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
