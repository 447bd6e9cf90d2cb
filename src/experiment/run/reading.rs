//! Reading a run folder back, checked against what one uninterrupted writer could have
//! left ([`RunDir::read`]), and its state ([`RunDir::state`]); the rows of
//! `generations.csv` ([`parse_curves`]).

use super::checkpoint::{next_checkpoint, CHECKPOINT};
use super::csv::{csv_row, CSV_HEADER};
use super::dir::RunDir;
use super::inputs::problem;
use crate::error::{Error, Result};
use crate::experiment::config::ExperimentConfig;
use crate::ga::Chromosome;

impl RunDir {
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
