//! The first study's design (`design = "v1"`, `assets/studies/v1.toml`): how likely each of
//! the paper's claims is in hexevo's world, which unpublished choices decide them, and a
//! calibrated world.
//!
//! It is a sequence of sweeps (`crate::experiment::sweep`), each an ordinary resumable folder under
//! `DIR/sweeps/<setting>/s<a>-<b>/` (a world setting, seeds a..b), so a study interrupted at
//! any point continues where it stopped, on local cores or on Slurm:
//!
//! 1. **Defaults** on seeds 1..N (N = 20) and **the screen**: each unpublished choice at a
//!    few values around its default, one at a time, on seeds 1..N/2 (same seeds, so the
//!    default's first N/2 seeds are the comparison).
//! 2. **The grid**: every combination of the screened values of the two calibratable
//!    choices that moved the claims most.
//! 3. **Calibration**: the settings (screen, grid) that reproduce the most claims on seeds
//!    1..N/2 are extended to 1..N; the best there is the *calibrated world* (a `[paper]` value
//!    is never changed: choices tagged `[paper]` are screened, never calibrated).
//! 4. **Confirmation** on fresh seeds 101..100+N, for the defaults and the calibrated world.
//!
//! Which settings stages 2 and 3 run depends on the data of the stages before, never on a
//! clock or a thread, so the same folder always continues the same study.

use std::path::Path;

use super::cache::{Cache, Worlds};
use super::choice::{Choice, Setting};
use super::plan::{PlanFile, V1Plan};
pub use super::results::{BandedCurve, TrueCurve, WorldResult};
use super::{run_stage, Execute};
use crate::error::Result;
use crate::experiment::claims::Probabilities;
use crate::experiment::config::ExperimentConfig;
use crate::experiment::sweep::Sweep;
use crate::sim::Environment;

/// The study's sizes.
#[derive(Clone, Debug)]
pub struct StudyPlan {
    /// `--quick`: few seeds, few generations, one value per choice, a 1 x 1 grid.
    pub quick: bool,
    /// Seeds per environment of the defaults and the calibrated world (N).
    pub seeds: u64,
    /// Seeds of the screen and the grid (1..=screen).
    pub screen: u64,
    /// First fresh seed of the confirmation (101).
    pub fresh_from: u64,
    /// Bootstrap experiments per setting.
    pub experiments: usize,
    /// Choices that span the grid.
    pub grid_choices: usize,
    /// Settings extended to N seeds before the calibrated world is chosen.
    pub candidates: usize,
    /// The choices and the values screened (the first `--values` of each).
    pub choices: Vec<Choice>,
    /// Overrides of every setting's configuration (`--quick`: generations, population,
    /// fresh trials).
    pub fixed: Vec<(String, toml::Value)>,
    /// The base world's keys (`--config`), merged over the shipped configuration under every
    /// setting, and where they came from (`None`: the shipped world).
    pub base: (toml::Table, Option<String>),
    /// The base world, resolved.
    pub base_config: ExperimentConfig,
}

impl StudyPlan {
    /// The study of a `design = "v1"` plan, or its `--quick` version (6 seeds, one value per
    /// choice, the sizes of [`super::QUICK`]).
    pub fn from_plan(file: &PlanFile, v: &V1Plan, quick: bool) -> Result<Self> {
        let mut choices = v.choices.clone();
        if quick {
            for c in &mut choices {
                c.values.truncate(1);
            }
        }
        let n = if quick { 6 } else { v.seeds };
        Ok(Self {
            quick,
            seeds: n,
            screen: (n / 2).max(1),
            fresh_from: v.fresh_from,
            experiments: if quick {
                super::QUICK.experiments
            } else {
                v.experiments
            },
            grid_choices: v.grid_choices,
            candidates: v.candidates,
            choices,
            fixed: if quick {
                super::quick_overrides()
            } else {
                Vec::new()
            },
            base: file.base_table.clone(),
            base_config: file.base_config.clone(),
        })
    }

    fn choice(&self, key: &str) -> &Choice {
        self.choices
            .iter()
            .find(|c| c.key == key)
            .expect("a known choice")
    }

    /// The screen: each choice at each of its values, alone.
    pub fn screen_settings(&self) -> Vec<Setting> {
        self.choices
            .iter()
            .flat_map(|c| {
                c.values.iter().map(|v| Setting {
                    values: vec![(c.key, *v)],
                })
            })
            .collect()
    }

    /// A setting's resolved configuration.
    pub fn config(&self, s: &Setting) -> Result<ExperimentConfig> {
        let mut t = self.base.0.clone();
        super::choice::deep_merge(&mut t, s.table(&self.base_config));
        let cfg = ExperimentConfig::from_table(t, &format!("study setting {}", s.id()))?;
        if self.fixed.is_empty() {
            Ok(cfg)
        } else {
            cfg.with_overrides(&self.fixed, "study --quick")
        }
    }

    /// The environments a setting's own sweep runs ([`super::choice::environments`]).
    pub fn environments(&self, s: &Setting, cfg: &ExperimentConfig) -> Result<Vec<Environment>> {
        super::choice::environments(s, cfg)
    }

    /// The sweep of setting `s` over seeds `a..=b`.
    pub fn sweep(&self, s: &Setting, a: u64, b: u64) -> Result<Sweep> {
        let cfg = self.config(s)?;
        super::choice::sweep(s, cfg, a, b)
    }
}

/// Everything the report shows.
#[derive(Clone, Debug)]
pub struct StudyResults {
    /// The plan.
    pub plan: StudyPlan,
    /// Defaults on seeds 1..N.
    pub default: WorldResult,
    /// Defaults on the screen's seeds (the comparison of the screen and the grid).
    pub default_screen: WorldResult,
    /// Each screened setting on the screen's seeds.
    pub screen: Vec<WorldResult>,
    /// The grid's settings on the screen's seeds.
    pub grid: Vec<WorldResult>,
    /// The candidates on seeds 1..N.
    pub candidates: Vec<WorldResult>,
    /// The calibrated world on seeds 1..N.
    pub calibrated: WorldResult,
    /// Defaults on the fresh seeds.
    pub default_fresh: WorldResult,
    /// The calibrated world on the fresh seeds.
    pub calibrated_fresh: WorldResult,
    /// Runs read.
    pub runs: usize,
    /// Robot-steps simulated by those runs.
    pub robot_steps: u64,
    /// Wall time of the runs: per sweep folder from its first run's start to its last
    /// run's end (the sweeps ran one after another), seconds.
    pub wall_s: f64,
}

impl StudyResults {
    /// Whether the calibrated world reproduces strictly more claims than the defaults on
    /// the fresh seeds (then it should become the default world).
    pub fn calibrated_wins(&self) -> bool {
        self.calibrated_fresh.probs.reproduced() > self.default_fresh.probs.reproduced()
    }
}

/// How far a setting moves the claims from the defaults on the same seeds: the sum over
/// claims of the absolute change in probability.
pub fn influence(s: &Probabilities, d: &Probabilities) -> f64 {
    s.probability
        .iter()
        .zip(&d.probability)
        .map(|(a, b)| (a.unwrap_or(0.0) - b.unwrap_or(0.0)).abs())
        .sum()
}

fn rank_key(p: &Probabilities) -> (usize, f64) {
    (p.reproduced(), p.total())
}

/// Runs (or resumes) the whole study in `out`, calling `exec` once per stage with the
/// sweeps of that stage that are not finished (a Slurm executor submits them all, then
/// waits), then reads every run and returns what the report shows.
pub fn run_study(plan: &StudyPlan, out: &Path, exec: &mut Execute<'_>) -> Result<StudyResults> {
    let mut cache = Cache::default();
    let (n, s) = (plan.seeds, plan.screen);
    let defaults = Setting::defaults();

    exec.progress(&format!(
        "stage 1 of 4: the defaults on seeds 1..{n} and the screen on seeds 1..{s}"
    ));
    let screen = plan.screen_settings();
    let mut stage = vec![(defaults.clone(), 1, n)];
    stage.extend(screen.iter().map(|x| (x.clone(), 1, s)));
    run_stage(plan, out, &stage, &mut cache, exec)?;
    let default_screen = cache.world(plan, out, &defaults, 1, s)?;
    let screened: Vec<WorldResult> = screen
        .iter()
        .map(|x| cache.world(plan, out, x, 1, s))
        .collect::<Result<_>>()?;

    // Stage 2: the grid over the calibratable choices that moved the claims most.
    let (top, grid_settings) = grid_settings(plan, &screened, &default_screen);
    exec.progress(&format!(
        "stage 2 of 4: the grid over {} on seeds 1..{s} ({} settings)",
        top.join(" x "),
        grid_settings.len()
    ));
    let stage: Vec<(Setting, u64, u64)> = grid_settings.iter().map(|g| (g.clone(), 1, s)).collect();
    run_stage(plan, out, &stage, &mut cache, exec)?;
    let grid: Vec<WorldResult> = grid_settings
        .iter()
        .map(|x| cache.world(plan, out, x, 1, s))
        .collect::<Result<_>>()?;

    // Stage 3: the best settings (calibratable only) extended to N seeds; the best of
    // them and the defaults on 1..N is the calibrated world.
    let picked = pick_candidates(plan, &screened, &grid);
    exec.progress(&format!(
        "stage 3 of 4: candidates {} extended to seeds 1..{n}",
        picked
            .iter()
            .map(Setting::id)
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let stage: Vec<(Setting, u64, u64)> = if n > s {
        picked.iter().map(|p| (p.clone(), s + 1, n)).collect()
    } else {
        Vec::new()
    };
    run_stage(plan, out, &stage, &mut cache, exec)?;
    let default = cache.world(plan, out, &defaults, 1, n)?;
    let candidates: Vec<WorldResult> = picked
        .iter()
        .map(|x| cache.world(plan, out, x, 1, n))
        .collect::<Result<_>>()?;
    let mut calibrated = default.clone();
    for c in &candidates {
        if rank_key(&c.probs) > rank_key(&calibrated.probs) {
            calibrated = c.clone();
        }
    }

    let (f0, f1) = (plan.fresh_from, plan.fresh_from + n - 1);
    exec.progress(&format!(
        "stage 4 of 4: the defaults and the calibrated world ({}) on fresh seeds {f0}..{f1}",
        calibrated.setting.id()
    ));
    let mut stage = vec![(defaults.clone(), f0, f1)];
    if calibrated.setting != defaults {
        stage.push((calibrated.setting.clone(), f0, f1));
    }
    run_stage(plan, out, &stage, &mut cache, exec)?;
    let default_fresh = cache.world(plan, out, &defaults, f0, f1)?;
    let calibrated_fresh = cache.world(plan, out, &calibrated.setting, f0, f1)?;
    Ok(StudyResults {
        plan: plan.clone(),
        default,
        default_screen,
        screen: screened,
        grid,
        candidates,
        calibrated,
        default_fresh,
        calibrated_fresh,
        runs: cache.runs.values().map(Vec::len).sum(),
        robot_steps: cache.robot_steps.values().sum(),
        wall_s: cache.wall.values().sum(),
    })
}

/// Stage 2's grid: the `grid_choices` calibratable choices whose screened values moved the
/// claims most from the defaults (most first), and every combination of their values (in
/// choices order, so that ids are stable).
fn grid_settings(
    plan: &StudyPlan,
    screened: &[WorldResult],
    default_screen: &WorldResult,
) -> (Vec<&'static str>, Vec<Setting>) {
    let mut moved: Vec<(&'static str, f64)> = Vec::new();
    for c in plan.choices.iter().filter(|c| c.calibratable()) {
        let m = screened
            .iter()
            .filter(|w| w.setting.values[0].0 == c.key)
            .map(|w| influence(&w.probs, &default_screen.probs))
            .fold(0.0, f64::max);
        moved.push((c.key, m));
    }
    moved.sort_by(|a, b| b.1.total_cmp(&a.1));
    let top: Vec<&'static str> = moved.iter().take(plan.grid_choices).map(|m| m.0).collect();
    let mut grid_settings: Vec<Setting> = vec![Setting::defaults()];
    for key in &top {
        let c = plan.choice(key);
        grid_settings = grid_settings
            .iter()
            .flat_map(|g| {
                c.values.iter().map(move |v| {
                    let mut g = g.clone();
                    g.values.push((c.key, *v));
                    g
                })
            })
            .collect();
    }
    // In choices order, so that ids are stable.
    let order = |k: &str| plan.choices.iter().position(|c| c.key == k).unwrap_or(0);
    for g in &mut grid_settings {
        g.values.sort_by_key(|(k, _)| order(k));
    }
    grid_settings.retain(|g| g.values.len() >= 2);
    (top, grid_settings)
}

/// Stage 3's candidates: the `candidates` calibratable settings of the screen and the grid
/// that reproduce the most claims (ties: the higher sum of probabilities).
fn pick_candidates(
    plan: &StudyPlan,
    screened: &[WorldResult],
    grid: &[WorldResult],
) -> Vec<Setting> {
    let mut pool: Vec<&WorldResult> = screened
        .iter()
        .chain(grid)
        .filter(|w| {
            w.setting
                .values
                .iter()
                .all(|(k, _)| plan.choice(k).calibratable())
        })
        .collect();
    pool.sort_by(|a, b| {
        rank_key(&b.probs)
            .partial_cmp(&rank_key(&a.probs))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    pool.iter()
        .take(plan.candidates)
        .map(|w| w.setting.clone())
        .collect()
}

/// The sweep folders that hold setting `s`'s seeds `a..=b`: its own (all seeds it was run
/// on) and, for a setting that only changes random-two's layout, the defaults'.
fn sweeps_of(plan: &StudyPlan, s: &Setting, a: u64, b: u64) -> Vec<(Setting, u64, u64)> {
    let ranges = |x: &Setting| -> Vec<(u64, u64)> {
        let (n, sc, f0) = (plan.seeds, plan.screen, plan.fresh_from);
        let fresh = (f0, f0 + n - 1);
        let all = if x.values.is_empty() {
            vec![(1, n), fresh]
        } else {
            vec![(1, sc), (sc + 1, n), fresh]
        };
        all.into_iter()
            .filter(|(lo, hi)| lo <= hi && *lo <= b && *hi >= a)
            .collect()
    };
    let mut v: Vec<(Setting, u64, u64)> = ranges(s)
        .into_iter()
        .map(|(lo, hi)| (s.clone(), lo, hi))
        .collect();
    if !s.changes_config() && !s.values.is_empty() {
        let d = Setting::defaults();
        v.extend(ranges(&d).into_iter().map(|(lo, hi)| (d.clone(), lo, hi)));
    }
    v
}

impl Worlds for StudyPlan {
    fn sweep(&self, s: &Setting, a: u64, b: u64) -> Result<Sweep> {
        StudyPlan::sweep(self, s, a, b)
    }

    fn sweeps_of(&self, s: &Setting, a: u64, b: u64) -> Vec<(Setting, u64, u64)> {
        sweeps_of(self, s, a, b)
    }

    fn config(&self, s: &Setting, _a: u64, _b: u64) -> Result<ExperimentConfig> {
        StudyPlan::config(self, s)
    }

    /// v1 keyed its bootstrap by the world's evaluation seed.
    fn bootstrap(&self, s: &Setting, _a: u64, _b: u64) -> Result<(usize, u64)> {
        Ok((
            self.experiments,
            StudyPlan::config(self, s)?.evaluation.seed,
        ))
    }
}

mod report;
#[cfg(test)]
mod tests;

pub use report::{calibrated_toml, write_report, StudyFigures};
pub(super) use report::{how_tested, machine, pct};
