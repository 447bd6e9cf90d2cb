//! The run folder on disk: creating it, its lock, its files, extending and truncating it.
//! Reading it back as a whole, checked, is in `reading.rs`.

use std::path::{Path, PathBuf};

use super::checkpoint::{Checkpoint, CHECKPOINT, CHECKPOINT_FORMAT};
use super::csv::{appended_files, CSV_HEADER};
use super::inputs::RunInputs;
use crate::error::{Error, Result};
use crate::experiment::config::{environment_toml, parse_environment, ExperimentConfig};
use crate::experiment::fsutil::{check_out_dir, write_atomic};
use crate::experiment::history::{LINEAGE_FILE, MORPHOLOGY_FILE};
use crate::experiment::lock::{RunLock, LOCK_FILE};
use crate::ga::Chromosome;
use crate::sim::Environment;

/// A run folder on disk.
#[derive(Clone, Debug)]
pub struct RunDir {
    /// Its path.
    pub path: PathBuf,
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

    pub(super) fn read_file(&self, name: &str) -> Result<String> {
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
    pub(super) fn truncate_rows(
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
}
