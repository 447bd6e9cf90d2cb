//! Sweeps: many runs from one plan (seeds x environments x every combination of the
//! `[grid]` values), each an ordinary resumable run folder, executed on every local core or
//! as a Slurm job array, then summarised by `collect`.
//!
//! Layout of a sweep folder `DIR`:
//! - `plan.toml`: the plan as given;
//! - `sweep.json`: the task list (index -> cell, environment, seed, run folder) and the
//!   plan's hash, so that a folder of another plan is recognised;
//! - `cells/<cell>/config.toml`: each cell's resolved configuration (its runs differ only in
//!   `seed`);
//! - `environments/<env>.toml`: the environments as resolved when the plan was started;
//! - `cells/<cell>/<env>/seed-<k>/`: the run folders (`evolve --out` / `evolve --resume`);
//! - `failed/<index>.txt`: the last error of a task that failed (removed once it succeeds).
//!
//! A run depends only on its configuration, environment and seed: never on the executor,
//! the number of jobs or the order the tasks run in.
//!
//! Every task takes its run folder's lock ([`super::lock`]) before it reads the folder's
//! state or writes anything, so two executors on one sweep (two `sweep run`s, an array
//! submitted twice) never write one run together: the second skips a run the first holds
//! ("running elsewhere"). `status`, `run` and `collect` read a run folder the same way,
//! [`RunDir::state`]: done, partial, not started or damaged (a damaged run is redone from
//! scratch by `run`, never counted done or collected).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::config::{
    environment_toml, kind, load_environment, parse_environment, ExperimentConfig,
};
use super::fsutil::{check_out_dir, write_atomic};
use super::lock::RunLock;
use super::run::{run_evolution, CurveRow, FolderState, Progress, RunDir};
use crate::error::{Error, Result};
use crate::ga::{Chromosome, Summary};
use crate::sim::sensor::DEFAULT_RULE;
use crate::sim::{run_trial, Block, Environment, Pose, SensorKind, TrialKey, TrialOptions};

/// The task list's file name.
pub const SWEEP_FILE: &str = "sweep.json";
/// Version of `sweep.json`'s layout.
pub const SWEEP_FORMAT: u32 = 1;
/// A plan must have fewer tasks than this (a larger study is several sweeps).
pub const MAX_TASKS: usize = 100_000;

/// The top-level keys a plan may have, for messages.
const PLAN_KEYS: &str = "name, config, environments, seeds, generations, population, [grid]";

/// Where a sweep's run folders go.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// `cells/<cell>/<env>/seed-<k>` (plans).
    Cells,
    /// `runs/<env>/seed-<k>` (the paper's one-cell plan, as `paper` always wrote it).
    Runs,
}

/// One key of `[grid]` and the values it takes.
#[derive(Clone, Debug, PartialEq)]
pub struct GridKey {
    /// Dotted key of the experiment configuration (`sensors.light_spread_deg`).
    pub key: String,
    /// Its values, in plan order.
    pub values: Vec<toml::Value>,
}

/// A parsed (not yet resolved) sweep plan.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    /// Name of the sweep.
    pub name: String,
    /// Where the plan came from, for messages.
    pub origin: String,
    /// The plan's text (copied to `DIR/plan.toml`).
    pub text: String,
    /// Experiment config file merged over the shipped one (relative paths are taken from the
    /// plan's folder).
    pub config: Option<PathBuf>,
    /// Environments: shipped names or files (relative to the plan's folder).
    pub environments: Vec<String>,
    /// Seeds of the runs of every cell and environment.
    pub seeds: Vec<u64>,
    /// Overrides of every cell (`generations`, `population`), as dotted keys.
    pub fixed: Vec<(String, toml::Value)>,
    /// The varied keys; every combination of their values is a cell.
    pub grid: Vec<GridKey>,
}

/// Parses `seeds`: a list of integers or a range `"A..B"` (both ends included, as in
/// "seeds 1 to 20"; `"A..=B"` reads the same).
pub fn parse_seeds(v: &toml::Value, origin: &str) -> Result<Vec<u64>> {
    let bad = |what: String| Error::input(format!("{origin}: `seeds` {what}"));
    let seeds: Vec<u64> = match v {
        toml::Value::String(s) => {
            let (a, b) = s
                .split_once("..=")
                .or_else(|| s.split_once(".."))
                .ok_or_else(|| bad(format!("= {s:?}: expected a range \"A..B\" or a list")))?;
            let (a, b): (u64, u64) = match (a.trim().parse(), b.trim().parse()) {
                (Ok(a), Ok(b)) => (a, b),
                _ => {
                    return Err(bad(format!(
                        "= {s:?}: expected a range of two non-negative integers \"A..B\""
                    )))
                }
            };
            if a > b {
                return Err(bad(format!(
                    "= {s:?}: the range is empty (expected A <= B; both ends are included)"
                )));
            }
            if b - a >= MAX_TASKS as u64 {
                return Err(bad(format!(
                    "= {s:?}: {} seeds, expected fewer than {MAX_TASKS}",
                    (b - a).saturating_add(1)
                )));
            }
            (a..=b).collect()
        }
        toml::Value::Array(items) => {
            let mut out = Vec::new();
            for it in items {
                match it {
                    toml::Value::Integer(i) if *i >= 0 => out.push(*i as u64),
                    other => {
                        return Err(bad(format!(
                            "has {}: expected non-negative integers",
                            match other {
                                toml::Value::Integer(i) => format!("{i}"),
                                o => kind(o).to_string(),
                            }
                        )))
                    }
                }
            }
            if out.is_empty() {
                return Err(bad("is empty: expected at least one seed".into()));
            }
            let mut sorted = out.clone();
            sorted.sort_unstable();
            if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
                return Err(bad(format!("lists seed {} twice", w[0])));
            }
            out
        }
        other => {
            return Err(bad(format!(
                "is {}: expected a range \"A..B\" or a list of integers",
                kind(other)
            )))
        }
    };
    Ok(seeds)
}

impl SweepPlan {
    /// Reads and parses a plan file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            Error::input(format!("{}: cannot read sweep plan: {e}", path.display()))
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, &path.display().to_string(), base)
    }

    /// Parses a plan's text; relative file names are taken from `base`.
    pub fn parse(text: &str, origin: &str, base: &Path) -> Result<Self> {
        let table: toml::Table = text
            .parse()
            .map_err(|e| Error::input(super::config::toml_message(origin, text, &e)))?;
        let mut plan = SweepPlan {
            name: String::new(),
            origin: origin.to_string(),
            text: text.to_string(),
            config: None,
            environments: Vec::new(),
            seeds: Vec::new(),
            fixed: Vec::new(),
            grid: Vec::new(),
        };
        let expect = |key: &str, v: &toml::Value, what: &str| {
            Error::input(format!("{origin}: `{key}` is {}, expected {what}", kind(v)))
        };
        let mut seen_seeds = false;
        for (k, v) in &table {
            match (k.as_str(), v) {
                ("name", toml::Value::String(s)) => plan.name = s.clone(),
                ("config", toml::Value::String(s)) => {
                    let p = Path::new(s);
                    plan.config = Some(if p.is_absolute() {
                        p.to_path_buf()
                    } else {
                        base.join(p)
                    });
                }
                ("environments", toml::Value::Array(items)) => {
                    for it in items {
                        let toml::Value::String(s) = it else {
                            return Err(expect("environments", it, "a list of names or files"));
                        };
                        plan.environments.push(if super::config::is_file_arg(s) {
                            let p = Path::new(s);
                            if p.is_absolute() {
                                s.clone()
                            } else {
                                base.join(p).display().to_string()
                            }
                        } else {
                            s.clone()
                        });
                    }
                }
                ("seeds", v) => {
                    plan.seeds = parse_seeds(v, origin)?;
                    seen_seeds = true;
                }
                ("generations", v @ toml::Value::Integer(_)) => {
                    plan.fixed.push(("ga.generations".into(), v.clone()))
                }
                ("population", v @ toml::Value::Integer(_)) => {
                    plan.fixed.push(("ga.population".into(), v.clone()))
                }
                ("grid", toml::Value::Table(g)) => {
                    if g.is_empty() {
                        return Err(Error::input(format!(
                            "{origin}: [grid] is empty: give at least one key to vary, or leave [grid] out for a single cell"
                        )));
                    }
                    for (key, values) in g {
                        let toml::Value::Array(values) = values else {
                            return Err(Error::input(format!(
                                "{origin}: [grid] `{key}` is {}, expected a list of values",
                                kind(values)
                            )));
                        };
                        if values.is_empty() {
                            return Err(Error::input(format!(
                                "{origin}: [grid] `{key}` = []: expected at least one value"
                            )));
                        }
                        // The plan's own keys set these for every cell; a grid over them
                        // would be silently overridden (seeds) or mix run lengths.
                        let own = match key.as_str() {
                            "seed" => Some("seeds"),
                            "ga.generations" | "generations" => Some("generations"),
                            "ga.population" | "population" => Some("population"),
                            _ => None,
                        };
                        if let Some(own) = own {
                            return Err(Error::input(format!(
                                "{origin}: [grid] `{key}`: not a grid key; the plan's own `{own}` sets it for every cell (a plan has {PLAN_KEYS})"
                            )));
                        }
                        plan.grid.push(GridKey {
                            key: key.clone(),
                            values: values.clone(),
                        });
                    }
                }
                ("name" | "config", v) => return Err(expect(k, v, "a string")),
                ("environments", v) => return Err(expect(k, v, "a list of names or files")),
                ("generations" | "population", v) => return Err(expect(k, v, "an integer")),
                ("grid", v) => return Err(expect(k, v, "a table [grid]")),
                _ => {
                    return Err(Error::input(format!(
                        "{origin}: unknown key `{k}`; a plan has {PLAN_KEYS}"
                    )))
                }
            }
        }
        if plan.environments.is_empty() {
            return Err(Error::input(format!(
                "{origin}: `environments` is missing or empty: expected at least one name or file"
            )));
        }
        if !seen_seeds {
            return Err(Error::input(format!(
                "{origin}: `seeds` is missing: expected a range \"A..B\" or a list"
            )));
        }
        if plan.name.is_empty() {
            plan.name = Path::new(origin)
                .file_stem()
                .map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
        }
        Ok(plan)
    }

    /// Cells x environments x seeds, or `None` when it overflows.
    pub fn task_count(&self) -> Option<usize> {
        let mut n = self.environments.len().checked_mul(self.seeds.len())?;
        for g in &self.grid {
            n = n.checked_mul(g.values.len())?;
        }
        Some(n)
    }

    /// Resolves every cell's configuration and every environment, with all checks, before
    /// anything is written.
    pub fn resolve(&self) -> Result<Sweep> {
        let origin = &self.origin;
        let n = self.task_count().unwrap_or(usize::MAX);
        if n >= MAX_TASKS {
            return Err(Error::input(format!(
                "{origin}: {} tasks ({} cells x {} environments x {} seeds), expected fewer than {MAX_TASKS}: split the study into several sweeps",
                if n == usize::MAX { "too many".to_string() } else { n.to_string() },
                self.grid.iter().map(|g| g.values.len()).product::<usize>(),
                self.environments.len(),
                self.seeds.len()
            )));
        }
        let base = ExperimentConfig::load(self.config.as_deref())?;
        let base = base.with_overrides(&self.fixed, origin)?;
        let grid_origin = format!("{origin} [grid]");
        // Every combination, the last key varying fastest.
        let mut combos: Vec<Vec<(String, toml::Value)>> = vec![Vec::new()];
        for g in &self.grid {
            let mut next = Vec::with_capacity(combos.len() * g.values.len());
            for c in &combos {
                for v in &g.values {
                    let mut c = c.clone();
                    c.push((g.key.clone(), v.clone()));
                    next.push(c);
                }
            }
            combos = next;
        }
        let short = short_names(&self.grid);
        let mut cells = Vec::with_capacity(combos.len());
        for values in combos {
            let config = base.with_overrides(&values, &grid_origin)?;
            let id = if values.is_empty() {
                "base".to_string()
            } else {
                values
                    .iter()
                    .zip(&short)
                    .map(|((_, v), s)| format!("{s}={}", value_id(v)))
                    .collect::<Vec<_>>()
                    .join(",")
            };
            cells.push(Cell { id, values, config });
        }
        let mut ids: Vec<&str> = cells.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
            return Err(Error::input(format!(
                "{grid_origin}: two cells have the same id `{}`: give values that differ in their text",
                w[0]
            )));
        }
        let mut envs = Vec::new();
        for arg in &self.environments {
            let env = load_environment(arg, &base)
                .map_err(|e| Error::input(format!("{origin}: `environments`: {e}")))?;
            if envs.iter().any(|e: &Environment| e.name == env.name) {
                return Err(Error::input(format!(
                    "{origin}: `environments` names {:?} twice",
                    env.name
                )));
            }
            for c in &cells {
                env.validate(&c.config.colony, &c.config.robot)
                    .map_err(|e| Error::input(format!("{arg} in cell {}: {e}", c.id)))?;
            }
            envs.push(env);
        }
        Ok(Sweep::new(
            self.name.clone(),
            self.text.clone(),
            Layout::Cells,
            self.grid.iter().map(|g| g.key.clone()).collect(),
            cells,
            envs,
            self.seeds.clone(),
        ))
    }
}

/// Short column names of the varied keys: the last part of each dotted key, or the whole key
/// where two keys share it.
fn short_names(grid: &[GridKey]) -> Vec<String> {
    let last = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
    grid.iter()
        .map(|g| {
            let s = last(&g.key);
            if grid.iter().filter(|o| last(&o.key) == s).count() > 1 {
                g.key.clone()
            } else {
                s
            }
        })
        .collect()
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

/// A sweep folder on disk.
#[derive(Clone, Debug)]
pub struct SweepDir {
    /// Its path.
    pub path: PathBuf,
    /// Its task list.
    pub list: TaskList,
}

/// What a task's run folder should hold: its resolved configuration and environment.
#[derive(Clone, Debug)]
pub struct TaskInputs {
    /// The cell's configuration with the task's seed.
    pub config: ExperimentConfig,
    /// The environment.
    pub env: Environment,
}

/// The state of one task's run folder.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskState {
    /// Every generation evaluated and the best design written.
    Done,
    /// Some generations evaluated (resumable), or a run in progress.
    Partial,
    /// No generation evaluated yet.
    NotStarted,
    /// The run folder is not what a run writes (with the line saying what and where):
    /// `sweep run` redoes it from scratch.
    Damaged,
    /// The last attempt failed (with its error line).
    Failed,
}

/// One task's state for `status`.
#[derive(Clone, Debug, Serialize)]
pub struct TaskStatus {
    /// Task index.
    pub index: usize,
    /// Run folder, relative to the sweep folder.
    pub dir: String,
    /// State.
    pub state: TaskState,
    /// Generations evaluated.
    pub generations_done: u32,
    /// Generations configured.
    pub generations: u32,
    /// The last error line of a failed task, or what is wrong with a damaged run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// What running a task did.
#[derive(Clone, Debug)]
pub struct TaskOutcome {
    /// Whether the run was already finished (nothing was done).
    pub skipped: bool,
    /// The run folder was damaged (this says how) and was redone from scratch.
    pub redone: Option<String>,
    /// Whether it was stopped (Ctrl-C) before its end; its folder is resumable.
    pub interrupted: bool,
    /// Generations it has now.
    pub generations: u32,
    /// The last generation's summary, if this invocation evaluated one.
    pub last: Option<Summary>,
}

impl SweepDir {
    /// Opens a sweep folder.
    pub fn open(path: &Path) -> Result<Self> {
        Ok(Self {
            path: path.to_path_buf(),
            list: read_task_list(path)?,
        })
    }

    /// Number of tasks.
    pub fn len(&self) -> usize {
        self.list.tasks.len()
    }

    /// Whether the sweep has no task.
    pub fn is_empty(&self) -> bool {
        self.list.tasks.is_empty()
    }

    /// Task `index`, or an error naming the valid range.
    pub fn task(&self, index: usize) -> Result<&TaskEntry> {
        self.list.tasks.get(index).ok_or_else(|| {
            Error::input(format!(
                "--index {index}: {} has tasks 0..={}",
                self.path.display(),
                self.len().saturating_sub(1)
            ))
        })
    }

    /// A task's run folder.
    pub fn run_path(&self, t: &TaskEntry) -> PathBuf {
        self.path.join(&t.dir)
    }

    /// The resolved configuration of a cell.
    pub fn cell_config(&self, cell: &str) -> Result<ExperimentConfig> {
        let p = self.path.join("cells").join(cell).join("config.toml");
        let text = std::fs::read_to_string(&p)
            .map_err(|e| Error::input(format!("{}: {e}", p.display())))?;
        ExperimentConfig::from_resolved(&text, &p.display().to_string())
    }

    /// What task `t`'s run folder must hold.
    pub fn task_inputs(&self, t: &TaskEntry) -> Result<TaskInputs> {
        let mut config = self.cell_config(&t.cell)?;
        config.seed = t.seed;
        let p = self
            .path
            .join("environments")
            .join(format!("{}.toml", t.env));
        let text = std::fs::read_to_string(&p)
            .map_err(|e| Error::input(format!("{}: {e}", p.display())))?;
        let env = parse_environment(&text, &p.display().to_string(), &config)?;
        let config = config.in_environment(&env);
        Ok(TaskInputs { config, env })
    }

    fn failed_path(&self, index: usize) -> PathBuf {
        self.path.join("failed").join(format!("{index}.txt"))
    }

    /// Checks that an existing run folder holds exactly this task's configuration and
    /// environment (not a run of another plan); a file not written yet is no evidence.
    fn check_foreign(&self, run: &Path, inputs: &TaskInputs) -> Result<()> {
        for (name, want) in [
            ("config.toml", inputs.config.to_toml()),
            ("environment.toml", environment_toml(&inputs.env)),
        ] {
            let p = run.join(name);
            match std::fs::read_to_string(&p) {
                Ok(t) if t == want => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Ok(_) => {
                    return Err(Error::input(format!(
                    "{}: {name} is not this sweep's (a run of another plan); move the folder away",
                    run.display()
                )))
                }
                Err(e) => return Err(Error::input(format!("{}: {e}", p.display()))),
            }
        }
        Ok(())
    }

    /// Runs task `index` to its end on the current rayon pool, holding its run folder's
    /// lock from before it reads the folder: skipped when finished, resumed from its
    /// checkpoint when partial, started afresh when not started or damaged (everything in
    /// the folder but the lock file is removed first). A run another process holds is
    /// [`Error::Busy`] ("running elsewhere"), and nothing is written. A failure is recorded
    /// in `failed/<index>.txt` for `status`.
    pub fn run_task(&self, index: usize, progress: &mut dyn Progress) -> Result<TaskOutcome> {
        let t = self.task(index)?.clone();
        let result = self.run_task_inner(&t, progress);
        let fp = self.failed_path(index);
        match &result {
            Err(Error::Interrupted(_) | Error::Busy(_)) => {}
            Err(e) => {
                let _ = std::fs::create_dir_all(self.path.join("failed"));
                let _ = write_atomic(&fp, format!("{e}\n").as_bytes());
            }
            Ok(_) => {
                if fp.exists() {
                    let _ = std::fs::remove_file(&fp);
                }
            }
        }
        result
    }

    fn run_task_inner(&self, t: &TaskEntry, progress: &mut dyn Progress) -> Result<TaskOutcome> {
        let inputs = self.task_inputs(t)?;
        let run = self.run_path(t);
        std::fs::create_dir_all(&run).map_err(|e| Error::io(&run, e))?;
        let lock = RunLock::acquire(&run)?;
        let total = inputs.config.ga.generations;
        let (rd, redone) = match self.run_state(t, &inputs) {
            RunState::Foreign(e) => return Err(e),
            RunState::Folder(FolderState::Done(r)) => {
                return Ok(TaskOutcome {
                    skipped: true,
                    redone: None,
                    interrupted: false,
                    generations: r.generations_done(),
                    last: None,
                })
            }
            RunState::Folder(FolderState::Partial(_)) => (RunDir { path: run.clone() }, None),
            RunState::Folder(state) => {
                // Nothing to keep (not started), or nothing to trust (damaged).
                let redone = match state {
                    FolderState::Damaged(why) => Some(why),
                    _ => None,
                };
                RunDir::clear(&lock)?;
                let rd = RunDir::create_locked(&lock, &inputs.config, &inputs.env)?;
                (rd, redone)
            }
        };
        let r = run_evolution(&rd, lock, progress)?;
        if r.interrupted {
            return Err(Error::Interrupted(format!(
                "{}: interrupted with {} of {total} generations done",
                run.display(),
                r.generations
            )));
        }
        Ok(TaskOutcome {
            skipped: false,
            redone,
            interrupted: false,
            generations: r.generations,
            last: r.last,
        })
    }

    /// The state of task `t`'s run folder ([`RunDir::state`]), or why it is not this
    /// task's: the one reading that `status`, `run` and `collect` share.
    fn run_state(&self, t: &TaskEntry, inputs: &TaskInputs) -> RunState {
        let run = self.run_path(t);
        match self.check_foreign(&run, inputs) {
            Err(e) if run.join("config.toml").is_file() => RunState::Foreign(e),
            _ => RunState::Folder(RunDir { path: run }.state()),
        }
    }

    /// The state of every task, from the files alone (any executor, any machine).
    pub fn status(&self) -> Vec<TaskStatus> {
        self.list
            .tasks
            .par_iter()
            .map(|t| {
                let generations = self.cell_config(&t.cell).map_or(0, |c| c.ga.generations);
                let failed = std::fs::read_to_string(self.failed_path(t.index))
                    .ok()
                    .map(|e| e.lines().last().unwrap_or_default().to_string());
                let state = match self.task_inputs(t) {
                    Ok(inputs) => self.run_state(t, &inputs),
                    Err(e) => RunState::Foreign(e),
                };
                let done = match &state {
                    RunState::Folder(FolderState::Done(r) | FolderState::Partial(r)) => {
                        r.generations_done()
                    }
                    _ => 0,
                };
                let (state, error) = match state {
                    RunState::Folder(FolderState::Done(_)) => (TaskState::Done, None),
                    _ if failed.is_some() => (TaskState::Failed, failed),
                    RunState::Foreign(e) => (TaskState::Failed, Some(e.to_string())),
                    RunState::Folder(FolderState::Damaged(why)) => (TaskState::Damaged, Some(why)),
                    RunState::Folder(FolderState::Partial(_)) => (TaskState::Partial, None),
                    RunState::Folder(FolderState::NotStarted) => (TaskState::NotStarted, None),
                };
                TaskStatus {
                    index: t.index,
                    dir: t.dir.clone(),
                    state,
                    generations_done: done,
                    generations,
                    error,
                }
            })
            .collect()
    }
}

/// A task's run folder as `status`, `run` and `collect` read it.
// Not boxed: one lives per task while it is read, and every caller matches into it.
#[allow(clippy::large_enum_variant)]
enum RunState {
    /// Its state.
    Folder(FolderState),
    /// It holds another plan's run (or the sweep's own files are unreadable): never read,
    /// never overwritten.
    Foreign(Error),
}

/// What the local executor reports as tasks start and end.
#[derive(Clone, Debug)]
pub enum SweepEvent<'a> {
    /// A task started.
    Started(&'a TaskEntry),
    /// A task ended (or was already done).
    Finished(&'a TaskEntry, &'a TaskOutcome),
    /// Another process writes the task's run (the error's line names its pid): skipped.
    Held(&'a TaskEntry, &'a Error),
    /// A task failed.
    Failed(&'a TaskEntry, &'a Error),
}

struct StopFlag<'a>(&'a AtomicBool);
impl Progress for StopFlag<'_> {
    fn should_stop(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Counts of a local execution.
#[derive(Clone, Debug, Default)]
pub struct LocalSummary {
    /// Tasks finished by this execution.
    pub ran: usize,
    /// Tasks that were already done.
    pub skipped: usize,
    /// Tasks that failed.
    pub failed: usize,
    /// Tasks skipped because another process writes their run ("running elsewhere"), in
    /// index order.
    pub held: Vec<TaskEntry>,
    /// Whether it was stopped before every task ran.
    pub interrupted: bool,
}

/// Runs every task of the sweep on this machine: `jobs` whole runs at once, taken in index
/// order as workers free up, all on one shared rayon pool of `jobs x threads` threads. Each
/// run's evaluation is parallel over that pool, so when fewer runs than workers are left
/// (the tail of a sweep) the idle threads help the last runs instead of waiting: measured
/// on 5 runs with 2 jobs, 185-191% CPU against 169-170% with a pool of 1 per run. Neither
/// the pool nor the order changes any result. `stop` ends it after each running run's
/// current generation (checkpointed).
pub fn run_local(
    sweep: &SweepDir,
    jobs: usize,
    threads: usize,
    stop: &AtomicBool,
    on_event: &(dyn Fn(SweepEvent<'_>) + Sync),
) -> Result<LocalSummary> {
    let next = AtomicUsize::new(0);
    let ran = AtomicUsize::new(0);
    let skipped = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let held = std::sync::Mutex::new(Vec::new());
    let jobs = jobs.clamp(1, sweep.len().max(1));
    let n = jobs.saturating_mul(threads.max(1));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| Error::input(format!("cannot start {n} threads: {e}")))?;
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                if stop.load(Ordering::Relaxed) {
                    return;
                }
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(t) = sweep.list.tasks.get(i) else {
                    return;
                };
                on_event(SweepEvent::Started(t));
                match pool.install(|| sweep.run_task(i, &mut StopFlag(stop))) {
                    Ok(o) => {
                        if o.skipped {
                            skipped.fetch_add(1, Ordering::Relaxed);
                        } else {
                            ran.fetch_add(1, Ordering::Relaxed);
                        }
                        on_event(SweepEvent::Finished(t, &o));
                    }
                    Err(Error::Interrupted(_)) => return,
                    Err(e @ Error::Busy(_)) => {
                        held.lock().expect("held list").push(t.clone());
                        on_event(SweepEvent::Held(t, &e));
                    }
                    Err(e) => {
                        failed.fetch_add(1, Ordering::Relaxed);
                        on_event(SweepEvent::Failed(t, &e));
                    }
                }
            });
        }
    });
    let mut held = held.into_inner().expect("held list");
    held.sort_by_key(|t| t.index);
    Ok(LocalSummary {
        ran: ran.into_inner(),
        skipped: skipped.into_inner(),
        failed: failed.into_inner(),
        held,
        interrupted: stop.load(Ordering::Relaxed),
    })
}

// ---------------------------------------------------------------------------------------
// collect

/// Counts the steps whose rule came from an IR sensor.
struct IrSteps {
    ir: u64,
    all: u64,
}

impl crate::sim::trial::Observer for IrSteps {
    const DETECTIONS: bool = false;
    fn step(&mut self, _t: u32, _p: Pose, _g: u8, rule: u8, _d: &[bool; crate::sim::SLOT_COUNT]) {
        self.all += 1;
        if rule != DEFAULT_RULE && SensorKind::of_slot(rule as usize) == SensorKind::Ir {
            self.ir += 1;
        }
    }
}

/// A design over the configuration's fresh evaluation trials (`evaluation.seed`,
/// `evaluation.trials`, the training profile): its success rate and the fraction of steps
/// decided by an IR sensor's rule. Trial k is trial k of `hexevo evaluate`.
pub fn fresh_with_ir(
    cfg: &ExperimentConfig,
    env: &Environment,
    design: &Chromosome,
) -> Result<(f64, f64)> {
    let world = cfg.in_environment(env).world();
    let profile = cfg.noise_profile(&cfg.profile)?;
    let d = design.decode();
    let opts = TrialOptions::training(profile);
    let trials = cfg.evaluation.trials;
    let per: Vec<(bool, u64, u64)> = (0..trials)
        .into_par_iter()
        .map_init(Vec::<Block>::new, |scratch, k| {
            let key = TrialKey::fresh(cfg.evaluation.seed, k as u64);
            let mut obs = IrSteps { ir: 0, all: 0 };
            let o = run_trial(&world, env, &d, &key, &opts, scratch, &mut obs);
            (o.reached_at.is_some(), obs.ir, obs.all)
        })
        .collect();
    let ok = per.iter().filter(|p| p.0).count() as f64;
    let (ir, all) = per.iter().fold((0, 0), |a, p| (a.0 + p.1, a.1 + p.2));
    Ok((ok / trials.max(1) as f64, ir as f64 / all.max(1) as f64))
}

/// One finished run, read back by `collect`.
#[derive(Clone, Debug)]
pub struct CollectedRun {
    /// Its task.
    pub task: TaskEntry,
    /// Final best fitness.
    pub final_best: f64,
    /// Generations evaluated.
    pub generations: u32,
    /// The final best design.
    pub best: Chromosome,
    /// Fresh success rate of the best design.
    pub fresh_success_rate: f64,
    /// Whether that rate reaches `evaluation.converged_success_rate`.
    pub converged: bool,
    /// Fraction of its fresh-trial steps decided by an IR sensor.
    pub ir_step_fraction: f64,
    /// Its learning curve.
    pub curve: Vec<CurveRow>,
}

/// A run folder `collect` did not read, and why.
#[derive(Clone, Debug)]
pub struct Skipped {
    /// The run folder.
    pub dir: PathBuf,
    /// Why.
    pub reason: String,
}

/// The learning curve of one cell in one environment, averaged over its seeds.
#[derive(Clone, Debug)]
pub struct GroupCurve {
    /// Cell id.
    pub cell: String,
    /// Environment.
    pub env: String,
    /// Seeds averaged.
    pub runs: usize,
    /// Per generation: (generation, best mean, lo, hi, mean mean, lo, hi).
    pub rows: Vec<(u32, [f64; 6])>,
}

/// What `collect` read and wrote.
#[derive(Clone, Debug)]
pub struct Collected {
    /// Finished runs, in task order.
    pub runs: Vec<CollectedRun>,
    /// Run folders not read.
    pub skipped: Vec<Skipped>,
    /// Per cell x environment curves.
    pub curves: Vec<GroupCurve>,
}

/// A deterministic generator for the bootstrap (SplitMix64): the intervals depend only on
/// the data, not on a thread or a clock.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e3779b97f4a7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
        z ^ (z >> 31)
    }
}

/// Resamples of the bootstrap.
pub const BOOTSTRAP_RESAMPLES: usize = 1000;

/// Mean of `v` with a 95% percentile bootstrap interval of the mean.
pub fn mean_with_interval(v: &[f64], seed: u64) -> [f64; 3] {
    let n = v.len();
    if n == 0 {
        return [f64::NAN; 3];
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return [mean, mean, mean];
    }
    let mut rng = SplitMix(seed);
    let mut means: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            (0..n)
                .map(|_| v[(rng.next() % n as u64) as usize])
                .sum::<f64>()
                / n as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    let at = |q: f64| means[((q * (BOOTSTRAP_RESAMPLES - 1) as f64).round()) as usize];
    [mean, at(0.025), at(0.975)]
}

impl SweepDir {
    /// Reads one task's run folder for `collect`, as `status` and `run` read it: `Err`
    /// names why it is not data (missing, unfinished, damaged, of another plan).
    pub fn read_run(&self, t: &TaskEntry) -> std::result::Result<CollectedRun, String> {
        let path = self.run_path(t);
        let inputs = self.task_inputs(t).map_err(|e| e.to_string())?;
        let reading = match self.run_state(t, &inputs) {
            RunState::Foreign(e) => {
                return Err(e
                    .to_string()
                    .strip_prefix(&format!("{}: ", path.display()))
                    .unwrap_or_default()
                    .to_string())
            }
            RunState::Folder(FolderState::NotStarted) => return Err("missing (not run yet)".into()),
            RunState::Folder(FolderState::Partial(r)) => {
                return Err(format!(
                    "unfinished: {} of {} generations done",
                    r.generations_done(),
                    inputs.config.ga.generations
                ))
            }
            RunState::Folder(FolderState::Damaged(why)) => return Err(format!("damaged: {why}")),
            RunState::Folder(FolderState::Done(r)) => r,
        };
        let curve = reading.rows;
        let best = reading.best.expect("a finished run has best.txt");
        let last = curve.last().expect("a finished run has rows");
        let (rate, ir) =
            fresh_with_ir(&inputs.config, &inputs.env, &best).map_err(|e| e.to_string())?;
        Ok(CollectedRun {
            task: t.clone(),
            final_best: last.best,
            generations: curve.len() as u32,
            best,
            fresh_success_rate: rate,
            converged: rate >= inputs.config.evaluation.converged_success_rate,
            ir_step_fraction: ir,
            curve,
        })
    }

    /// Reads every run folder and writes `runs.csv`, `curves.csv` and `summary.md` (the
    /// summary links `figures/<cell>.png`, which the CLI draws with the plot code). A folder
    /// that is not data is listed in `skipped`, never read.
    pub fn collect(&self) -> Result<Collected> {
        let results: Vec<std::result::Result<CollectedRun, String>> = self
            .list
            .tasks
            .par_iter()
            .map(|t| self.read_run(t))
            .collect();
        let mut runs = Vec::new();
        let mut skipped = Vec::new();
        for (t, r) in self.list.tasks.iter().zip(results) {
            match r {
                Ok(r) => runs.push(r),
                Err(reason) => skipped.push(Skipped {
                    dir: self.run_path(t),
                    reason,
                }),
            }
        }
        let varied = &self.list.varied;
        let cell_values: BTreeMap<&str, &BTreeMap<String, String>> = self
            .list
            .cells
            .iter()
            .map(|c| (c.id.as_str(), &c.values))
            .collect();
        let mut csv = String::from("cell");
        for k in varied {
            let _ = write!(csv, ",{}", csv_field(k));
        }
        csv.push_str(",env,seed,final_best,generations,converged,fresh_success_rate,sensors_on,rules_used,ir_step_fraction,run_dir\n");
        for r in &runs {
            let _ = write!(csv, "{}", csv_field(&r.task.cell));
            for k in varied {
                let v = cell_values
                    .get(r.task.cell.as_str())
                    .and_then(|m| m.get(k))
                    .cloned()
                    .unwrap_or_default();
                let _ = write!(csv, ",{}", csv_field(&v));
            }
            let d = r.best.decode();
            let _ = writeln!(
                csv,
                ",{},{},{},{},{},{},{},{},{},{}",
                csv_field(&r.task.env),
                r.task.seed,
                r.final_best,
                r.generations,
                r.converged,
                r.fresh_success_rate,
                d.sensors_on(),
                d.rules_used(),
                r.ir_step_fraction,
                csv_field(&r.task.dir)
            );
        }
        write_atomic(&self.path.join("runs.csv"), csv.as_bytes())?;

        let mut curves = Vec::new();
        for c in &self.list.cells {
            for e in &self.list.environments {
                let group: Vec<&CollectedRun> = runs
                    .iter()
                    .filter(|r| r.task.cell == c.id && &r.task.env == e)
                    .collect();
                if group.is_empty() {
                    continue;
                }
                let n = group.iter().map(|r| r.curve.len()).min().unwrap_or(0);
                let rows = (0..n)
                    .map(|g| {
                        let best: Vec<f64> = group.iter().map(|r| r.curve[g].best).collect();
                        let mean: Vec<f64> = group.iter().map(|r| r.curve[g].mean).collect();
                        let seed = (curves.len() as u64) << 32 | g as u64;
                        let b = mean_with_interval(&best, seed);
                        let m = mean_with_interval(&mean, seed ^ 0x5eed);
                        (g as u32, [b[0], b[1], b[2], m[0], m[1], m[2]])
                    })
                    .collect();
                curves.push(GroupCurve {
                    cell: c.id.clone(),
                    env: e.clone(),
                    runs: group.len(),
                    rows,
                });
            }
        }
        let mut ccsv = String::from(
            "cell,env,generation,runs,best_mean,best_lo,best_hi,mean_mean,mean_lo,mean_hi\n",
        );
        for g in &curves {
            for (gen, v) in &g.rows {
                let _ = writeln!(
                    ccsv,
                    "{},{},{gen},{},{},{},{},{},{},{}",
                    csv_field(&g.cell),
                    csv_field(&g.env),
                    g.runs,
                    v[0],
                    v[1],
                    v[2],
                    v[3],
                    v[4],
                    v[5]
                );
            }
        }
        write_atomic(&self.path.join("curves.csv"), ccsv.as_bytes())?;

        let mut md = format!(
            "# Sweep {}\n\n{} runs: {} collected, {} not collected. Data: `runs.csv` (one row per run), `curves.csv` (per cell, environment and generation: best and mean fitness averaged over seeds, with 95% bootstrap intervals).\n\n",
            self.list.name,
            self.len(),
            runs.len(),
            skipped.len()
        );
        md.push_str("| cell | environment | runs | final best (mean) | converged | fresh success (mean) | IR-decided steps (mean) |\n|---|---|---|---|---|---|---|\n");
        for c in &self.list.cells {
            for e in &self.list.environments {
                let g: Vec<&CollectedRun> = runs
                    .iter()
                    .filter(|r| r.task.cell == c.id && &r.task.env == e)
                    .collect();
                if g.is_empty() {
                    continue;
                }
                let k = g.len() as f64;
                let _ = writeln!(
                    md,
                    "| {} | {e} | {} | {:.1} | {}/{} | {:.0}% | {:.1}% |",
                    c.id,
                    g.len(),
                    g.iter().map(|r| r.final_best).sum::<f64>() / k,
                    g.iter().filter(|r| r.converged).count(),
                    g.len(),
                    100.0 * g.iter().map(|r| r.fresh_success_rate).sum::<f64>() / k,
                    100.0 * g.iter().map(|r| r.ir_step_fraction).sum::<f64>() / k,
                );
            }
        }
        if !skipped.is_empty() {
            md.push_str("\n## Not collected\n\n");
            for s in &skipped {
                let rel = s.dir.strip_prefix(&self.path).unwrap_or(&s.dir);
                let _ = writeln!(md, "- `{}`: {}", rel.display(), s.reason);
            }
        }
        md.push_str("\n## Learning curves\n\nPer cell, one panel per environment: best and mean fitness per generation, averaged over the seeds, each with its 95% bootstrap band; the panels share their y range.\n\n");
        let drawn = self
            .list
            .cells
            .iter()
            .filter(|c| curves.iter().any(|g| g.cell == c.id))
            .count();
        if drawn > 1 {
            md.push_str("Every cell's best curve in one figure, a panel per environment:\n\n![every cell](figures/cells.png)\n\n");
        }
        for c in &self.list.cells {
            if curves.iter().any(|g| g.cell == c.id) {
                let _ = writeln!(
                    md,
                    "### {}\n\n![{}](figures/{}.png)\n",
                    c.id,
                    c.id,
                    figure_name(&c.id)
                );
            }
        }
        write_atomic(&self.path.join("summary.md"), md.as_bytes())?;
        Ok(Collected {
            runs,
            skipped,
            curves,
        })
    }
}

/// The figure file stem of a cell (its id; `,` and `=` are safe in file names but not in
/// every Markdown renderer's link, so they become `_` and `-`).
pub fn figure_name(cell: &str) -> String {
    cell.replace(',', "_").replace('=', "-")
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(text: &str) -> Result<SweepPlan> {
        SweepPlan::parse(text, "p.toml", Path::new("."))
    }

    #[test]
    fn seeds_ranges_and_lists() {
        let v = |s: &str| -> toml::Value {
            format!("x = {s}").parse::<toml::Table>().unwrap()["x"].clone()
        };
        assert_eq!(parse_seeds(&v("\"1..3\""), "p").unwrap(), vec![1, 2, 3]);
        assert_eq!(parse_seeds(&v("\"4..=4\""), "p").unwrap(), vec![4]);
        assert_eq!(parse_seeds(&v("[5, 2]"), "p").unwrap(), vec![5, 2]);
        for bad in [
            "\"3..1\"",
            "\"a..b\"",
            "[]",
            "[1, 1]",
            "[-1]",
            "\"0..100000\"",
            "2",
        ] {
            let e = parse_seeds(&v(bad), "p").unwrap_err().to_string();
            assert!(
                e.starts_with("p: `seeds`") && !e.contains('\n'),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn cells_are_every_combination_with_readable_ids() {
        let p = plan(
            "environments = [\"open\"]\nseeds = [1]\ngenerations = 3\n[grid]\n\"sensors.light_spread_deg\" = [15.0, 30]\n\"profiles.paper.gait_noise_s\" = [0.2]\n",
        )
        .unwrap();
        let s = p.resolve().unwrap();
        let ids: Vec<&str> = s.cells.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(
            ids,
            [
                "gait_noise_s=0.2,light_spread_deg=15",
                "gait_noise_s=0.2,light_spread_deg=30"
            ]
        );
        assert_eq!(s.cells[1].config.sensors.light_spread_deg, 30.0);
        assert_eq!(s.cells[0].config.ga.generations, 3);
        assert_eq!(s.list.tasks.len(), 2);
        assert_eq!(
            s.list.tasks[1].dir,
            "cells/gait_noise_s=0.2,light_spread_deg=30/open/seed-1"
        );
        // The hash identifies the resolved plan.
        let again = p.resolve().unwrap();
        assert_eq!(again.list.plan_hash, s.list.plan_hash);
        let other = plan("environments = [\"open\"]\nseeds = [2]\ngenerations = 3\n")
            .unwrap()
            .resolve()
            .unwrap();
        assert_ne!(other.list.plan_hash, s.list.plan_hash);
        assert_eq!(other.cells[0].id, "base");
    }

    #[test]
    fn bad_grid_keys_use_the_configs_own_errors() {
        let err = |t: &str| plan(t).and_then(|p| p.resolve()).unwrap_err().to_string();
        let head = "environments = [\"open\"]\nseeds = [1]\n";
        assert_eq!(
            err(&format!("{head}[grid]\n\"sensors.bogus\" = [1.0]\n")),
            "p.toml [grid]: unknown key `sensors.bogus`"
        );
        assert_eq!(
            err(&format!(
                "{head}[grid]\n\"sensors.light_spread_deg\" = [\"wide\"]\n"
            )),
            "p.toml [grid]: `sensors.light_spread_deg` is a string, expected a number"
        );
        assert!(err(&format!("{head}[grid]\n")).contains("[grid] is empty"));
        assert!(err(&format!("{head}[grid]\n\"ga.population\" = []\n"))
            .contains("expected at least one value"));
        assert!(err(&format!("{head}colour = 1\n")).contains("unknown key `colour`"));
        assert!(err("seeds = [1]\n").contains("`environments`"));
        let many =
            format!(
            "environments = [\"open\"]\nseeds = \"1..1000\"\n[grid]\n\"sensors.light_spread_deg\" = [{}]\n",
            (1..=100).map(|i| i.to_string()).collect::<Vec<_>>().join(",")
        );
        assert!(err(&many).contains("100000 tasks"), "{}", err(&many));
    }

    #[test]
    fn a_grid_takes_every_config_key_and_refuses_the_plans_own() {
        // Keys a run's config.toml leaves at their defaults are grid keys like any other.
        let p = plan(
            "environments = [\"open\"]\nseeds = [1]\n[grid]\n\"ga.elite\" = [\"keep\", \"reevaluate\"]\n\"fitness.combine\" = [\"min\"]\n",
        )
        .unwrap();
        let s = p.resolve().unwrap();
        assert_eq!(s.cells.len(), 2);
        let elites: Vec<String> = s
            .cells
            .iter()
            .map(|c| {
                toml::Value::try_from(c.config.ga.elite)
                    .unwrap()
                    .to_string()
            })
            .collect();
        assert_eq!(elites, ["\"keep\"", "\"reevaluate\""]);
        assert!(s
            .cells
            .iter()
            .all(|c| c.config.to_toml().contains("combine = \"min\"")));
        // A plan's own keys are refused in [grid], with one line naming the plan's key.
        let err = |t: &str| plan(t).and_then(|p| p.resolve()).unwrap_err().to_string();
        for (key, own) in [
            ("seed", "seeds"),
            ("generations", "generations"),
            ("ga.generations", "generations"),
            ("population", "population"),
            ("ga.population", "population"),
        ] {
            let e = err(&format!(
                "environments = [\"open\"]\nseeds = [1]\n[grid]\n\"{key}\" = [4]\n"
            ));
            assert!(
                e.starts_with(&format!(
                    "p.toml: [grid] `{key}`: not a grid key; the plan's own `{own}`"
                )) && !e.contains('\n'),
                "{key}: {e}"
            );
        }
    }

    #[test]
    fn bootstrap_interval_brackets_the_mean() {
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        let [m, lo, hi] = mean_with_interval(&v, 7);
        assert_eq!(m, 4.0);
        assert!(lo < m && m < hi && lo >= 1.0 && hi <= 10.0, "{lo} {hi}");
        assert_eq!(mean_with_interval(&v, 7), [m, lo, hi]);
        assert_eq!(mean_with_interval(&[3.0], 1), [3.0; 3]);
    }
}
