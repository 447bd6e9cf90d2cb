//! A run folder's files held in memory (a run in a browser page).

use std::collections::BTreeMap;

use super::inputs::RunInputs;
use crate::error::Result;
use crate::experiment::config::{parse_environment, ExperimentConfig};

/// A run folder's files held in memory, by file name: what a [`RunDir`](super::RunDir) of
/// the same run holds on disk, byte for byte (a run in a browser page, which has no file
/// system).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunFiles {
    pub(super) files: BTreeMap<String, String>,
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

    pub(super) fn put(&mut self, name: &str, text: String) {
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
            self.files
                .entry(name.to_string())
                .or_default()
                .push_str(row);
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
    /// `environment.toml` exactly as [`Runner::in_memory`](super::Runner::in_memory) reads
    /// them back (so a copy of the files, such as the page's, gives the run's own problem).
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
