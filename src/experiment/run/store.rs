//! Where a runner writes its run folder: on disk or in memory.

use std::io::Write;

use super::checkpoint::CHECKPOINT;
use super::dir::RunDir;
use super::files::RunFiles;
use crate::error::{Error, Result};
use crate::experiment::fsutil::{write_atomic, write_atomic_unsynced};
use crate::experiment::history::LINEAGE_FILE;
use crate::experiment::lock::RunLock;

/// Where a [`Runner`](super::Runner) writes its run folder.
pub(super) enum Store {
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
    /// Whether the run keeps its history (`lineage.csv`, `morphology.csv`): in memory
    /// always; on disk unless the folder is older than those files.
    pub(super) fn keeps_history(&self) -> bool {
        match self {
            Store::Dir { appended, .. } => appended.iter().any(|(n, _)| *n == LINEAGE_FILE),
            Store::Memory(_) => true,
        }
    }

    /// Appends one row to the appended file `name`; a folder without that file (an older
    /// one, without the history) is left as it is.
    pub(super) fn append_row(&mut self, name: &str, row: &str) -> Result<()> {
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
    pub(super) fn write(&mut self, name: &str, text: String) -> Result<()> {
        match self {
            // The checkpoint, rewritten every generation, is not flushed to disk each time
            // (`write_atomic_unsynced` says why); every other file is.
            Store::Dir { dir, .. } if name == CHECKPOINT => {
                write_atomic_unsynced(&dir.file(name), text.as_bytes())
            }
            Store::Dir { dir, .. } => write_atomic(&dir.file(name), text.as_bytes()),
            Store::Memory(files) => {
                files.put(name, text);
                Ok(())
            }
        }
    }
}
