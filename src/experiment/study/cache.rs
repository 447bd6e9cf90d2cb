//! Reading a study's runs: each sweep folder's finished runs measured once per invocation
//! ([`crate::experiment::claims::measure`]: fresh trials of each final best at home, in the
//! transfer profile and elsewhere), and a world setting's runs on some seeds judged into a
//! [`WorldResult`] (claim probabilities, banded curves, specialisation). Shared by both study
//! designs through [`Worlds`], which says where a setting's runs live and how they are judged.
//!
//! **The measures ledger.** A sweep folder's measures, once all its runs are done, are kept in
//! `DIR/measures/<setting id>/s<a>-<b>.json` ([`Ledger`]: the sweep's plan hash, its
//! robot-steps and wall time, and every run's [`RunMeasure`]). The study reads a sweep from
//! its ledger when there is one, and never runs or re-measures it again; so the ledgers (about
//! 18 kB a run, against 180 kB for its run folder) are all a study needs to make
//! its report again or to continue in another session, and they are what the repository
//! keeps of a study (`studies/v2/`). A ledger is written atomically, after its sweep is
//! measured, and checked against the sweep the plan prepares (its plan hash) when read.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::choice::Setting;
use super::results::{TrueCurve, WorldResult};
use crate::error::{Error, Result};
use crate::experiment::claims::{bootstrap, Pool, RunMeasure, RANDOM_TWO};
use crate::experiment::config::ExperimentConfig;
use crate::experiment::fsutil::write_atomic;
use crate::experiment::sweep::{mean_with_interval, Sweep, SweepDir};

/// Where a setting's seeds `a..=b` live: `DIR/sweeps/<setting id>/s<a>-<b>/`.
pub fn sweep_path(out: &Path, s: &Setting, a: u64, b: u64) -> PathBuf {
    out.join("sweeps").join(s.id()).join(format!("s{a}-{b}"))
}

/// What a study design tells the reader of its runs.
pub trait Worlds {
    /// The sweep of setting `s` over seeds `a..=b`, exactly as the study prepares it (its plan
    /// hash must match the folder's).
    fn sweep(&self, s: &Setting, a: u64, b: u64) -> Result<Sweep>;
    /// The sweep folders `(setting, first seed, last seed)` that hold `s`'s seeds `a..=b`:
    /// its own, and the defaults' for the environments a layout-only setting does not run.
    fn sweeps_of(&self, s: &Setting, a: u64, b: u64) -> Vec<(Setting, u64, u64)>;
    /// The configuration `s`'s runs on seeds `a..=b` ran in (the claims' thresholds).
    fn config(&self, s: &Setting, a: u64, b: u64) -> Result<ExperimentConfig>;
    /// Bootstrap experiments of a probability and the seed keying their draws.
    fn bootstrap(&self, s: &Setting, a: u64, b: u64) -> Result<(usize, u64)>;
    /// `(resamples, experiments per resample, seed)` of the probabilities' intervals
    /// ([`super::intervals`]); `None`: none (the v1 design).
    fn intervals(&self, _s: &Setting, _a: u64, _b: u64) -> Option<(usize, usize, u64)> {
        None
    }
}

/// One finished sweep folder as the study keeps it (`DIR/measures/<id>/s<a>-<b>.json`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ledger {
    /// The sweep's plan hash (its `tasks.json`), which the study's sweep must match.
    pub plan_hash: String,
    /// Robot-steps its runs simulated.
    pub robot_steps: u64,
    /// Wall time from its first run's start to its last run's end, seconds.
    pub wall_s: f64,
    /// Every run's measures, in task order.
    pub runs: Vec<RunMeasure>,
}

/// Where the ledger of setting `s`'s sweep over seeds `a..=b` lives.
pub fn ledger_path(out: &Path, s: &Setting, a: u64, b: u64) -> PathBuf {
    out.join("measures")
        .join(s.id())
        .join(format!("s{a}-{b}.json"))
}

impl Ledger {
    /// The ledger at `path`, if there is one; a ledger of another plan is an error.
    pub fn read(path: &Path, plan_hash: &str) -> Result<Option<Self>> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(Error::io(path, e)),
        };
        let l: Ledger = serde_json::from_str(&text)
            .map_err(|e| Error::input(format!("{}: not a measures ledger: {e}", path.display())))?;
        if l.plan_hash != plan_hash {
            return Err(Error::input(format!(
                "{}: measures of another plan (hash {}, the study's {}); give the same plan and --quick, or a new --out",
                path.display(),
                l.plan_hash,
                plan_hash
            )));
        }
        Ok(Some(l))
    }

    /// Writes the ledger to `path` atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string(self).expect("a ledger serialises");
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        write_atomic(path, text.as_bytes())
    }
}

/// What reading one run gave: its measures, robot-steps and (start, end) times.
type ReadRun = std::result::Result<(RunMeasure, u64, [f64; 2]), String>;

/// Measured runs per sweep folder, read once per study invocation.
#[derive(Default)]
pub struct Cache {
    /// Per sweep folder, its measured runs.
    pub runs: BTreeMap<PathBuf, Vec<RunMeasure>>,
    /// Per sweep folder, robot-steps simulated.
    pub robot_steps: BTreeMap<PathBuf, u64>,
    /// Per sweep folder, wall time from its first run's start to its last run's end.
    pub wall: BTreeMap<PathBuf, f64>,
    /// Worlds judged, by (setting id, first seed, last seed).
    worlds: BTreeMap<(String, u64, u64), WorldResult>,
}

impl Cache {
    /// The measured runs of one sweep folder (every task must be finished).
    pub fn sweep(
        &mut self,
        w: &dyn Worlds,
        out: &Path,
        s: &Setting,
        a: u64,
        b: u64,
    ) -> Result<&[RunMeasure]> {
        let path = sweep_path(out, s, a, b);
        if !self.runs.contains_key(&path) {
            let sweep = w.sweep(s, a, b)?;
            let at = ledger_path(out, s, a, b);
            let ledger = match Ledger::read(&at, &sweep.list.plan_hash)? {
                Some(l) => l,
                None => {
                    let l = measure_sweep(&sweep, &path)?;
                    l.write(&at)?;
                    l
                }
            };
            self.robot_steps.insert(path.clone(), ledger.robot_steps);
            self.wall.insert(path.clone(), ledger.wall_s);
            self.runs.insert(path.clone(), ledger.runs);
        }
        Ok(&self.runs[&path])
    }

    /// The runs of setting `s` on seeds `a..=b` per environment (in the paper's order):
    /// its own sweeps' runs, and the defaults' for the environments it does not run.
    pub fn pool(
        &mut self,
        w: &dyn Worlds,
        out: &Path,
        s: &Setting,
        a: u64,
        b: u64,
    ) -> Result<Vec<RunMeasure>> {
        let mut runs: Vec<RunMeasure> = Vec::new();
        for (x, lo, hi) in w.sweeps_of(s, a, b) {
            runs.extend(
                self.sweep(w, out, &x, lo, hi)?
                    .iter()
                    .filter(|r| (a..=b).contains(&r.seed))
                    .cloned(),
            );
        }
        Ok(runs)
    }

    /// Setting `s` on seeds `a..=b` judged (memoised): its runs pooled per environment, the
    /// claim probabilities, their intervals where the design has them, the banded curves and
    /// the specialisation table.
    pub fn world(
        &mut self,
        w: &dyn Worlds,
        out: &Path,
        s: &Setting,
        a: u64,
        b: u64,
    ) -> Result<WorldResult> {
        let key = (s.id(), a, b);
        if let Some(r) = self.worlds.get(&key) {
            return Ok(r.clone());
        }
        let runs = self.pool(w, out, s, a, b)?;
        let cfg = w.config(s, a, b)?;
        let names = &cfg.paper_experiment.environments;
        let mut pool: Pool<'_> = Vec::new();
        for n in names {
            let mut v: Vec<&RunMeasure> = runs.iter().filter(|r| &r.env == n).collect();
            v.sort_by_key(|r| r.seed);
            v.dedup_by_key(|r| r.seed);
            if v.is_empty() {
                return Err(Error::input(format!(
                    "{}: no runs of {n} on seeds {a}..{b}",
                    out.display()
                )));
            }
            pool.push((n.as_str(), v));
        }
        let (experiments, seed) = w.bootstrap(s, a, b)?;
        let probs = bootstrap(&pool, &cfg, experiments, seed);
        let intervals = w
            .intervals(s, a, b)
            .map(|(r, e, seed)| super::intervals::intervals(&pool, &cfg, r, e, seed));
        let curves = pool
            .iter()
            .enumerate()
            .map(|(i, (e, rs))| {
                let g = rs.iter().map(|r| r.mean_curve.len()).min().unwrap_or(0);
                let rows = (0..g)
                    .map(|k| {
                        let m: Vec<f64> = rs.iter().map(|r| r.mean_curve[k]).collect();
                        let b: Vec<f64> = rs.iter().map(|r| r.best_curve[k]).collect();
                        let key = (i as u64) << 32 | k as u64;
                        (
                            k as u32,
                            mean_with_interval(&m, key),
                            mean_with_interval(&b, key ^ 1 << 63),
                        )
                    })
                    .collect();
                (e.to_string(), rows)
            })
            .collect();
        let robot: Vec<&str> = names
            .iter()
            .map(String::as_str)
            .filter(|n| *n != RANDOM_TWO)
            .collect();
        let specialisation = pool
            .iter()
            .filter(|(e, _)| *e != RANDOM_TWO)
            .map(|(e, rs)| {
                let row = robot
                    .iter()
                    .map(|t| {
                        let v: Vec<f64> = rs
                            .iter()
                            .map(|r| {
                                if t == e {
                                    r.own_success
                                } else {
                                    r.elsewhere
                                        .iter()
                                        .find(|x| x.0 == *t)
                                        .map_or(f64::NAN, |x| x.1)
                                }
                            })
                            .collect();
                        v.iter().sum::<f64>() / v.len() as f64
                    })
                    .collect();
                (e.to_string(), row)
            })
            .collect();
        let true_curves = pool
            .iter()
            .enumerate()
            .map(|(i, (e, rs))| {
                let n = rs.iter().map(|r| r.rescored.len()).min().unwrap_or(0);
                let key = |j: u64| (i as u64) << 32 | j | 1 << 62;
                let points = (0..n)
                    .map(|k| {
                        let v: Vec<f64> = rs.iter().map(|r| r.rescored[k].1).collect();
                        (rs[0].rescored[k].0, mean_with_interval(&v, key(k as u64)))
                    })
                    .collect();
                let g = rs.iter().map(|r| r.mean_curve.len()).min().unwrap_or(0);
                let from = crate::experiment::claims::windows(g).1 as u32;
                let slopes: Vec<f64> = rs
                    .iter()
                    .map(|r| crate::experiment::claims::slope_of_points(&r.rescored, from))
                    .collect();
                TrueCurve {
                    env: e.to_string(),
                    points,
                    slope: mean_with_interval(&slopes, key(u32::MAX as u64)),
                }
            })
            .collect();
        let world = WorldResult {
            true_curves,
            setting: s.clone(),
            seeds: format!("{a}..{b}"),
            probs,
            curves,
            specialisation,
            intervals,
        };
        self.worlds.insert(key, world.clone());
        Ok(world)
    }
}

/// Measures every run of the finished sweep folder `path` (which `sweep` prepared).
fn measure_sweep(sweep: &Sweep, path: &Path) -> Result<Ledger> {
    let dir = SweepDir::open(path)?;
    if dir.list.plan_hash != sweep.list.plan_hash {
        return Err(Error::input(format!(
            "{}: holds runs of another plan (hash {}, the study's {}); give the same plan and --quick, or a new --out",
            path.display(),
            dir.list.plan_hash,
            sweep.list.plan_hash
        )));
    }
    let cfg = dir.cell_config("base")?;
    let envs = sweep.envs.clone();
    let read: Vec<ReadRun> = dir
        .list
        .tasks
        .par_iter()
        .map(|t| {
            let run = dir.read_run(t)?;
            let env = envs
                .iter()
                .find(|e| e.name == t.env)
                .expect("a sweep environment");
            let m = crate::experiment::claims::measure(&cfg, env, &envs, &run)
                .map_err(|e| e.to_string())?;
            let rd = crate::experiment::run::RunDir {
                path: dir.run_path(t),
            };
            let steps = rd
                .checkpoint()
                .ok()
                .flatten()
                .map_or(0, |c| c.total_robot_steps);
            Ok((m, steps, times(&dir.run_path(t))))
        })
        .collect();
    let mut runs = Vec::new();
    let (mut steps, mut t0, mut t1) = (0u64, f64::INFINITY, 0.0f64);
    for (t, r) in dir.list.tasks.iter().zip(read) {
        let (m, s, [a, b]) =
            r.map_err(|why| Error::input(format!("{}: {why}", dir.run_path(t).display())))?;
        runs.push(m);
        steps += s;
        t0 = t0.min(a);
        t1 = t1.max(b);
    }
    Ok(Ledger {
        plan_hash: sweep.list.plan_hash.clone(),
        robot_steps: steps,
        wall_s: (t1 - t0).max(0.0),
        runs,
    })
}

/// (start, end) of a run folder in seconds since the epoch: its config's write time and
/// its curve's last write.
pub fn times(run: &Path) -> [f64; 2] {
    let t = |p: &Path| {
        std::fs::metadata(p)
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
            .map_or(0.0, |d| d.as_secs_f64())
    };
    [t(&run.join("config.toml")), t(&run.join("generations.csv"))]
}
