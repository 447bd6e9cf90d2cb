//! Sweep plans: `plan.toml` parsed, checked and resolved into cells and environments.

use std::path::{Path, PathBuf};

use super::tasks::{value_id, Cell, Layout, Sweep};
use super::MAX_TASKS;
use crate::error::{Error, Result};
use crate::experiment::config::{self, kind, load_environment, ExperimentConfig};
use crate::sim::Environment;

/// The top-level keys a plan may have, for messages.
const PLAN_KEYS: &str = "name, config, environments, seeds, generations, population, [grid]";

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
            .map_err(|e| Error::input(config::toml_message(origin, text, &e)))?;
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
                        plan.environments.push(if config::is_file_arg(s) {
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
                ("grid", toml::Value::Table(g)) => plan.grid = parse_grid(g, origin)?,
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

/// Parses `[grid]`: each key's list of values, in plan order, refusing the plan's own keys.
fn parse_grid(g: &toml::Table, origin: &str) -> Result<Vec<GridKey>> {
    let mut grid = Vec::new();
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
        grid.push(GridKey {
            key: key.clone(),
            values: values.clone(),
        });
    }
    Ok(grid)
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
