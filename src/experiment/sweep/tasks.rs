//! The task list (`sweep.json`): every cell x environment x seed, its plan hash, and the
//! sweep folder's files written before any run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{SWEEP_FILE, SWEEP_FORMAT};
use crate::error::{Error, Result};
use crate::experiment::config::{environment_toml, ExperimentConfig};
use crate::experiment::fsutil::{check_out_dir, write_atomic};
use crate::experiment::lock::RunLock;
use crate::sim::Environment;

/// Where a sweep's run folders go.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// `cells/<cell>/<env>/seed-<k>` (plans).
    Cells,
    /// `runs/<env>/seed-<k>` (the paper's one-cell plan, as `paper` always wrote it).
    Runs,
}

/// A value as it reads in a cell id and a CSV column: numbers as Rust prints them (15.0 ->
/// `15`), strings bare, arrays joined with `_`; characters that are awkward in a folder name
/// become `_`.
pub fn value_id(v: &toml::Value) -> String {
    let raw = match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Array(a) => a.iter().map(value_id).collect::<Vec<_>>().join("_"),
        other => other.to_string(),
    };
    raw.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-+".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One combination of the grid's values.
#[derive(Clone, Debug)]
pub struct Cell {
    /// Stable, readable id (`light_spread_deg=15,gait_noise_s=0.2`; `base` without a grid).
    pub id: String,
    /// The varied keys and this cell's values.
    pub values: Vec<(String, toml::Value)>,
    /// The resolved configuration (its runs set `seed`).
    pub config: ExperimentConfig,
}

/// One task: a run of a cell in an environment with a seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskEntry {
    /// Index (the Slurm array task id).
    pub index: usize,
    /// Cell id.
    pub cell: String,
    /// Environment name.
    pub env: String,
    /// Seed.
    pub seed: u64,
    /// Run folder, relative to the sweep folder.
    pub dir: String,
}

/// One cell in `sweep.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellEntry {
    /// Cell id.
    pub id: String,
    /// Varied key -> value as it reads in `runs.csv`.
    pub values: BTreeMap<String, String>,
}

/// `sweep.json`: the task list.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskList {
    /// File format version.
    pub format: u32,
    /// Sweep name.
    pub name: String,
    /// Hash of the resolved plan (cells' configurations, environments, seeds, layout).
    pub plan_hash: String,
    /// Run-folder layout.
    pub layout: Layout,
    /// The varied keys, in plan order.
    pub varied: Vec<String>,
    /// The cells.
    pub cells: Vec<CellEntry>,
    /// Environment names.
    pub environments: Vec<String>,
    /// The tasks, by index.
    pub tasks: Vec<TaskEntry>,
}

/// A resolved plan: everything a sweep folder holds before any run.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The plan's text.
    pub plan_text: String,
    /// The cells.
    pub cells: Vec<Cell>,
    /// The environments.
    pub envs: Vec<Environment>,
    /// The task list.
    pub list: TaskList,
}

/// FNV-1a, 64 bits: a stable hash with no dependency (identity, not security).
fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

impl Sweep {
    /// Builds the task list of `cells` x `envs` x `seeds` (cell-major, then environment,
    /// then seed).
    pub fn new(
        name: String,
        plan_text: String,
        layout: Layout,
        varied: Vec<String>,
        cells: Vec<Cell>,
        envs: Vec<Environment>,
        seeds: Vec<u64>,
    ) -> Self {
        let mut tasks = Vec::new();
        for c in &cells {
            for e in &envs {
                for &seed in &seeds {
                    let dir = match layout {
                        Layout::Cells => format!("cells/{}/{}/seed-{seed}", c.id, e.name),
                        Layout::Runs => format!("runs/{}/seed-{seed}", e.name),
                    };
                    tasks.push(TaskEntry {
                        index: tasks.len(),
                        cell: c.id.clone(),
                        env: e.name.clone(),
                        seed,
                        dir,
                    });
                }
            }
        }
        let mut h = 0xcbf29ce484222325;
        h = fnv1a(format!("{layout:?}\n").as_bytes(), h);
        for c in &cells {
            h = fnv1a(c.id.as_bytes(), h);
            h = fnv1a(c.config.to_toml().as_bytes(), h);
        }
        for e in &envs {
            h = fnv1a(environment_toml(e).as_bytes(), h);
        }
        for t in &tasks {
            h = fnv1a(
                format!("{} {} {} {}\n", t.cell, t.env, t.seed, t.dir).as_bytes(),
                h,
            );
        }
        let list = TaskList {
            format: SWEEP_FORMAT,
            name,
            plan_hash: format!("{h:016x}"),
            layout,
            varied,
            cells: cells
                .iter()
                .map(|c| CellEntry {
                    id: c.id.clone(),
                    values: c
                        .values
                        .iter()
                        .map(|(k, v)| (k.clone(), value_id(v)))
                        .collect(),
                })
                .collect(),
            environments: envs.iter().map(|e| e.name.clone()).collect(),
            tasks,
        };
        Self {
            plan_text,
            cells,
            envs,
            list,
        }
    }

    /// Writes the sweep folder's plan, task list, cell configurations and environments, or
    /// checks that an existing folder holds this same plan (then it is resumed: only missing
    /// files are written). A folder of another plan, or a non-empty folder that is not a
    /// sweep, is an error and nothing is written.
    pub fn prepare(&self, dir: &Path) -> Result<()> {
        let list_path = dir.join(SWEEP_FILE);
        if !list_path.is_file() {
            check_out_dir(dir)?;
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        // Two `sweep run`s started at once on a new folder prepare it one after the other
        // (the second finds the first's task list); the lock is held only while preparing.
        let _preparing = RunLock::acquire_waiting(dir)?;
        if list_path.is_file() {
            let old = read_task_list(dir)?;
            if old.plan_hash != self.list.plan_hash {
                return Err(Error::input(format!(
                    "--out {}: holds sweep {:?} of another plan (hash {}, this plan {}); give a new --out folder",
                    dir.display(),
                    old.name,
                    old.plan_hash,
                    self.list.plan_hash
                )));
            }
        } else {
            check_out_dir(dir)?;
        }
        let mut files: Vec<(PathBuf, String)> =
            vec![(dir.join("plan.toml"), self.plan_text.clone())];
        for c in &self.cells {
            files.push((
                dir.join("cells").join(&c.id).join("config.toml"),
                c.config.to_toml(),
            ));
        }
        for e in &self.envs {
            files.push((
                dir.join("environments").join(format!("{}.toml", e.name)),
                environment_toml(e),
            ));
        }
        for (p, text) in files {
            if std::fs::read_to_string(&p).ok().as_deref() != Some(text.as_str()) {
                if let Some(parent) = p.parent() {
                    std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
                }
                write_atomic(&p, text.as_bytes())?;
            }
        }
        // The task list last: a folder with `sweep.json` has every file a task reads.
        if !list_path.is_file() {
            let json = serde_json::to_string_pretty(&self.list).expect("task list serialises");
            write_atomic(&list_path, format!("{json}\n").as_bytes())?;
        }
        Ok(())
    }
}

/// Reads `DIR/sweep.json`.
pub fn read_task_list(dir: &Path) -> Result<TaskList> {
    let p = dir.join(SWEEP_FILE);
    let text = std::fs::read_to_string(&p).map_err(|e| {
        Error::input(format!(
            "{}: not a sweep folder ({}: {e})",
            dir.display(),
            SWEEP_FILE
        ))
    })?;
    let list: TaskList =
        serde_json::from_str(&text).map_err(|e| Error::input(format!("{}: {e}", p.display())))?;
    if list.format != SWEEP_FORMAT {
        return Err(Error::input(format!(
            "{}: task list format {}, this hexevo reads format {SWEEP_FORMAT}",
            p.display(),
            list.format
        )));
    }
    Ok(list)
}
