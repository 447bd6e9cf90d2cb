//! The replication study (`hexevo study`): how likely each of the paper's claims is in
//! hexevo's world, which unpublished choices decide them, and a calibrated world.
//!
//! It is a sequence of sweeps (`super::sweep`), each an ordinary resumable folder under
//! `DIR/sweeps/<setting>/s<a>-<b>/` (a world setting, seeds a..b), so a study interrupted at
//! any point continues where it stopped, on local cores or on Slurm:
//!
//! 1. **Defaults** on seeds 1..N (N = 20) and **the screen**: each unpublished choice at a
//!    few values around its default, one at a time, on seeds 1..N/2 (same seeds, so the
//!    default's first N/2 seeds are the comparison).
//! 2. **The grid**: every combination of the screened values of the two calibratable
//!    choices that moved the claims most.
//! 3. **Calibration**: the settings (screen, grid) that reproduce the most claims on seeds
//!    1..N/2 are extended to 1..N; the best there is the *calibrated world* (a [paper] value
//!    is never changed: choices tagged [paper] are screened, never calibrated).
//! 4. **Confirmation** on fresh seeds 101..100+N, for the defaults and the calibrated world.
//!
//! Which settings stages 2 and 3 run depends on the data of the stages before, never on a
//! clock or a thread, so the same folder always continues the same study.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::claims::{bootstrap, Pool, Probabilities, RunMeasure, CLAIMS, RANDOM_TWO, REPRODUCES};
use super::config::{load_environment, ExperimentConfig};
use super::fsutil::{check_out_dir, write_atomic};
use super::sweep::{mean_with_interval, Cell, Layout, Sweep, SweepDir, TaskState};
use crate::error::{Error, Result};
use crate::sim::rng::{Purpose, Stream};
use crate::sim::Environment;

/// A value of a choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A number.
    Num(f64),
    /// A named option.
    Word(&'static str),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Num(v) => write!(f, "{v}"),
            Value::Word(w) => f.write_str(w),
        }
    }
}

/// One unpublished choice of the model, with the values the study tries.
#[derive(Clone, Debug)]
pub struct Choice {
    /// Short key (`gait_step`), used in setting ids.
    pub key: &'static str,
    /// What it is, for reports.
    pub label: &'static str,
    /// `[chosen]` or `[paper]` (a [paper] value is screened but never calibrated).
    pub tag: &'static str,
    /// Today's default.
    pub default: Value,
    /// The values screened, in order of priority.
    pub values: Vec<Value>,
}

impl Choice {
    /// Whether the calibrated world may change it.
    pub fn calibratable(&self) -> bool {
        self.tag != "[paper]"
    }
}

/// The gait table's (straight step, turn increment) in `cfg`: straight's `s` and right-1's
/// heading change.
pub fn gait_parameters(cfg: &ExperimentConfig) -> (f64, f64) {
    let s = cfg
        .gaits
        .iter()
        .find(|g| g.name == "straight")
        .map_or(f64::NAN, |g| g.s);
    let turn = cfg
        .gaits
        .iter()
        .find(|g| g.name == "right-1")
        .map_or(f64::NAN, |g| g.dtheta);
    (s, turn)
}

/// The choices the study screens, with their defaults read from the base world `base`
/// (a value equal to its default is not screened). docs/replication.md says why each value.
pub fn choices(base: &ExperimentConfig) -> Vec<Choice> {
    use Value::{Num, Word};
    let (step, turn) = gait_parameters(base);
    let paper = base.profiles.get("paper");
    let c = |key, label, tag, default: Value, values: Vec<Value>| Choice {
        key,
        label,
        tag,
        default,
        values: values.into_iter().filter(|v| *v != default).collect(),
    };
    let elite = match base.ga.elite {
        crate::ga::ElitePolicy::Reevaluate => "reevaluate",
        crate::ga::ElitePolicy::Keep => "keep",
    };
    let combine = match base.fitness.combine {
        crate::ga::TrialCombine::Mean => "mean",
        crate::ga::TrialCombine::Min => "min",
    };
    vec![
        c(
            "gait_step",
            "straight step length s of the gait table (units; left-k, right-k: s (1 - k/8))",
            "[chosen]",
            Num(step),
            vec![Num(3.0), Num(7.0)],
        ),
        c(
            "gait_turn",
            "turn increment of the gait table (degrees; left-k, right-k: -/+ k x it)",
            "[chosen]",
            Num(turn),
            vec![Num(3.0), Num(9.0)],
        ),
        c(
            "gait_noise_s",
            "gait noise on s in training (+/- units)",
            "[paper]",
            Num(paper.map_or(f64::NAN, |p| p.gait_noise_s)),
            vec![Num(1.0), Num(0.0)],
        ),
        c(
            "light_spread",
            "full spread of the light sensors' cones (degrees)",
            "[chosen]",
            Num(base.sensors.light_spread_deg),
            vec![Num(15.0), Num(60.0)],
        ),
        c(
            "goal_radius",
            "goal radius (units)",
            "[chosen]",
            Num(base.colony.goal_radius),
            vec![Num(10.0), Num(25.0)],
        ),
        c(
            "gait_noise_deg",
            "gait noise on the turn in training (+/- degrees)",
            "[chosen]",
            Num(paper.map_or(f64::NAN, |p| p.gait_noise_deg)),
            vec![Num(2.0), Num(0.0)],
        ),
        c(
            "random_two_layout",
            "random-two's layout (`envs generate --seed`)",
            "[chosen]",
            Num(2.0),
            vec![Num(4.0), Num(5.0)],
        ),
        c(
            "start_spread",
            "start-area spread (+/- units in x and y)",
            "[paper]",
            Num(base.robot.start_spread),
            vec![Num(15.0), Num(0.0)],
        ),
        c(
            "ir_light_x",
            "IR light's position along the top wall (x, units)",
            "[chosen]",
            Num(base.colony.ir_light[0]),
            vec![Num(50.0), Num(250.0)],
        ),
        c(
            "elite",
            "the elite's fitness",
            "[chosen]",
            Word(elite),
            vec![Word("keep"), Word("reevaluate")],
        ),
        c(
            "fitness",
            "an individual's fitness from its 3 trials",
            "[chosen]",
            Word(combine),
            vec![Word("min"), Word("mean")],
        ),
    ]
}

/// A world setting: some choices at non-default values (none: the defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// `(choice key, value)`, in [`choices`] order.
    pub values: Vec<(&'static str, Value)>,
}

/// The gait table of docs/model.md with straight step `s` and turn increment `turn`.
pub fn gait_table(s: f64, turn: f64) -> toml::Value {
    let gait = |name: String, s: f64, dtheta: f64| {
        let mut t = toml::Table::new();
        t.insert("name".into(), toml::Value::String(name));
        t.insert("s".into(), toml::Value::Float(s));
        t.insert("dtheta".into(), toml::Value::Float(dtheta));
        toml::Value::Table(t)
    };
    let mut v = vec![gait("straight".into(), s, 0.0)];
    for (side, sign) in [("left", -1.0), ("right", 1.0)] {
        for k in 1..=7 {
            v.push(gait(
                format!("{side}-{k}"),
                s * (1.0 - k as f64 / 8.0),
                sign * turn * k as f64,
            ));
        }
    }
    v.push(gait("reverse".into(), -s, 0.0));
    toml::Value::Array(v)
}

fn num(v: Value) -> f64 {
    match v {
        Value::Num(x) => x,
        Value::Word(_) => f64::NAN,
    }
}

impl Setting {
    /// The defaults.
    pub fn defaults() -> Self {
        Self { values: Vec::new() }
    }

    /// Folder name and id (`default`, `gait_step=3`, `gait_step=3+goal_radius=10`).
    pub fn id(&self) -> String {
        if self.values.is_empty() {
            return "default".into();
        }
        self.values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join("+")
    }

    fn get(&self, key: &str) -> Option<Value> {
        self.values.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
    }

    /// Whether it changes the configuration (not only random-two's layout).
    pub fn changes_config(&self) -> bool {
        self.values.iter().any(|(k, _)| *k != "random_two_layout")
    }

    /// Its keys as a configuration file would hold them (merged over the base world `base`,
    /// whose gait table gives the parameter the setting does not change).
    pub fn table(&self, base: &ExperimentConfig) -> toml::Table {
        let mut root = toml::Table::new();
        let mut set = |path: &[&str], v: toml::Value| {
            let mut t = &mut root;
            for p in &path[..path.len() - 1] {
                t = t
                    .entry(p.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
                    .as_table_mut()
                    .expect("a table");
            }
            t.insert(path[path.len() - 1].to_string(), v);
        };
        let f = toml::Value::Float;
        if self.get("gait_step").is_some() || self.get("gait_turn").is_some() {
            let (s0, t0) = gait_parameters(base);
            let s = self.get("gait_step").map_or(s0, num);
            let turn = self.get("gait_turn").map_or(t0, num);
            set(&["gaits"], gait_table(s, turn));
        }
        for (key, v) in &self.values {
            match (*key, *v) {
                ("gait_noise_s", v) => set(&["profiles", "paper", "gait_noise_s"], f(num(v))),
                ("gait_noise_deg", v) => set(&["profiles", "paper", "gait_noise_deg"], f(num(v))),
                ("light_spread", v) => {
                    let v = num(v);
                    set(&["sensors", "light_spread_deg"], f(v));
                    set(
                        &["profiles", "paper", "light_spread_deg"],
                        toml::Value::Array(vec![f(v), f(v)]),
                    );
                    // The robot-test world keeps its +/- 1/6 spread around the nominal one.
                    set(
                        &["profiles", "reality-gap", "light_spread_deg"],
                        toml::Value::Array(vec![f(v * 5.0 / 6.0), f(v * 7.0 / 6.0)]),
                    );
                }
                ("goal_radius", v) => set(&["colony", "goal_radius"], f(num(v))),
                ("ir_light_x", v) => set(
                    &["colony", "ir_light"],
                    toml::Value::Array(vec![f(num(v)), f(0.0)]),
                ),
                ("start_spread", v) => set(&["robot", "start_spread"], f(num(v))),
                ("elite", Value::Word(w)) => set(&["ga", "elite"], toml::Value::String(w.into())),
                ("fitness", Value::Word(w)) => {
                    set(&["fitness", "combine"], toml::Value::String(w.into()))
                }
                _ => {}
            }
        }
        root
    }

    /// random-two's layout seed, when the setting changes it.
    pub fn layout(&self) -> Option<u64> {
        self.get("random_two_layout").map(|v| num(v) as u64)
    }
}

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
    /// Keeps only the choices named (all when `keys` is empty); an unknown key is an error
    /// naming the known ones.
    pub fn only(mut self, keys: &[String]) -> Result<Self> {
        if keys.is_empty() {
            return Ok(self);
        }
        let known: Vec<&str> = self.choices.iter().map(|c| c.key).collect();
        for k in keys {
            if !known.contains(&k.as_str()) {
                return Err(Error::input(format!(
                    "--choices: unknown choice {k:?}; expected some of {}",
                    known.join(", ")
                )));
            }
        }
        self.choices.retain(|c| keys.iter().any(|k| k == c.key));
        Ok(self)
    }

    /// The full study (`seeds` = N, default 20; `values` screened per choice, default 1 of
    /// the 2 each choice lists) or the `--quick` one (one value per choice).
    pub fn new(
        quick: bool,
        seeds: Option<u64>,
        values: Option<usize>,
        base: Option<(toml::Table, String)>,
    ) -> Result<Self> {
        let (table, origin) = match base {
            Some((t, o)) => (t, Some(o)),
            None => (toml::Table::new(), None),
        };
        let base_config = ExperimentConfig::from_table(
            table.clone(),
            origin.as_deref().unwrap_or("assets/experiment.toml"),
        )?;
        let mut choices = choices(&base_config);
        let keep = if quick { 1 } else { values.unwrap_or(1) };
        for c in &mut choices {
            c.values.truncate(keep.max(1));
        }
        let (n, fixed, experiments) = if quick {
            (
                seeds.unwrap_or(6),
                vec![
                    ("ga.generations".to_string(), toml::Value::Integer(20)),
                    ("ga.population".to_string(), toml::Value::Integer(32)),
                    ("evaluation.trials".to_string(), toml::Value::Integer(20)),
                ],
                200,
            )
        } else {
            (seeds.unwrap_or(20), Vec::new(), 2000)
        };
        Ok(Self {
            quick,
            seeds: n,
            screen: (n / 2).max(1),
            fresh_from: 101,
            experiments,
            grid_choices: 2,
            candidates: 1,
            choices,
            fixed,
            base: (table, origin),
            base_config,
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
        deep_merge(&mut t, s.table(&self.base_config));
        let cfg = ExperimentConfig::from_table(t, &format!("study setting {}", s.id()))?;
        if self.fixed.is_empty() {
            Ok(cfg)
        } else {
            cfg.with_overrides(&self.fixed, "study --quick")
        }
    }

    /// The environments a setting's own sweep runs: all seven when it changes the
    /// configuration (random-two in its layout), else only random-two in its layout.
    pub fn environments(&self, s: &Setting, cfg: &ExperimentConfig) -> Result<Vec<Environment>> {
        let layout = |seed: u64| {
            Environment::generate(
                RANDOM_TWO,
                cfg.trial.environment_blocks,
                &cfg.colony,
                &cfg.robot,
                Stream::new(seed, Purpose::Environment),
            )
            .map_err(Error::input)
        };
        if !s.changes_config() {
            if let Some(seed) = s.layout() {
                return Ok(vec![layout(seed)?]);
            }
        }
        cfg.paper_experiment
            .environments
            .iter()
            .map(|n| match (n.as_str(), s.layout()) {
                (RANDOM_TWO, Some(seed)) => layout(seed),
                _ => load_environment(n, cfg),
            })
            .collect()
    }

    /// The sweep of setting `s` over seeds `a..=b`.
    pub fn sweep(&self, s: &Setting, a: u64, b: u64) -> Result<Sweep> {
        let cfg = self.config(s)?;
        let envs = self.environments(s, &cfg)?;
        let text = format!(
            "# A sweep of `hexevo study`: world setting {}, seeds {a}..{b}.\nname = {:?}\nseeds = \"{a}..{b}\"\n# configuration: cells/base/config.toml; environments: environments/\n",
            s.id(),
            s.id()
        );
        Ok(Sweep::new(
            s.id(),
            text,
            Layout::Cells,
            Vec::new(),
            vec![Cell {
                id: "base".into(),
                values: Vec::new(),
                config: cfg,
            }],
            envs,
            (a..=b).collect(),
        ))
    }
}

/// `over` merged into `into`, tables key by key, every other value replaced.
fn deep_merge(into: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (into.get_mut(&k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => deep_merge(a, b),
            (_, v) => {
                into.insert(k, v);
            }
        }
    }
}

/// Where a setting's seeds `a..=b` live.
pub fn sweep_path(out: &Path, s: &Setting, a: u64, b: u64) -> PathBuf {
    out.join("sweeps").join(s.id()).join(format!("s{a}-{b}"))
}

/// Per generation: (generation, [mean, lo, hi] of the mean curve, the same of the best).
pub type BandedCurve = Vec<(u32, [f64; 3], [f64; 3])>;

/// What reading one run gave: its measures, robot-steps and (start, end) times.
type ReadRun = std::result::Result<(RunMeasure, u64, [f64; 2]), String>;

/// A world setting judged on some seeds.
#[derive(Clone, Debug)]
pub struct WorldResult {
    /// The setting.
    pub setting: Setting,
    /// Seeds, for labels (`1..20`).
    pub seeds: String,
    /// The claims' probabilities and the quantities behind them.
    pub probs: Probabilities,
    /// Per environment: (generation, mean, best) averaged over the seeds, with 95%
    /// bootstrap intervals of both.
    pub curves: Vec<(String, BandedCurve)>,
    /// Specialisation: per robot environment, the mean success of its runs' final bests in
    /// each robot environment (same order).
    pub specialisation: Vec<(String, Vec<f64>)>,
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

/// Runs (or resumes) the whole study in `out`, calling `execute` once per stage with the
/// sweeps of that stage that are not finished (a Slurm executor submits them all, then
/// waits), then reads every run and returns what the report shows.
pub fn run_study(
    plan: &StudyPlan,
    out: &Path,
    execute: &mut dyn FnMut(&[SweepDir]) -> Result<()>,
    progress: &mut dyn FnMut(&str),
) -> Result<StudyResults> {
    let record = plan_record(plan);
    let record_path = out.join("study.toml");
    match std::fs::read_to_string(&record_path) {
        Ok(old) if old == record => {}
        Ok(_) => {
            return Err(Error::input(format!(
                "--out {}: holds a study of another plan (see its study.toml); give the same --quick and --seeds, or a new --out",
                out.display()
            )))
        }
        Err(_) => {
            check_out_dir(out)?;
            std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
            write_atomic(&record_path, record.as_bytes())?;
        }
    }
    let mut cache = Cache::default();
    let (n, s) = (plan.seeds, plan.screen);
    let defaults = Setting::defaults();

    progress(&format!(
        "stage 1 of 4: the defaults on seeds 1..{n} and the screen on seeds 1..{s}"
    ));
    let screen = plan.screen_settings();
    let mut stage = vec![(defaults.clone(), 1, n)];
    stage.extend(screen.iter().map(|x| (x.clone(), 1, s)));
    run_stage(plan, out, &stage, execute)?;
    let default_screen = cache.world(plan, out, &defaults, 1, s)?;
    let screened: Vec<WorldResult> = screen
        .iter()
        .map(|x| cache.world(plan, out, x, 1, s))
        .collect::<Result<_>>()?;

    // Stage 2: the grid over the calibratable choices that moved the claims most.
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
    progress(&format!(
        "stage 2 of 4: the grid over {} on seeds 1..{s} ({} settings)",
        top.join(" x "),
        grid_settings.len()
    ));
    let stage: Vec<(Setting, u64, u64)> = grid_settings.iter().map(|g| (g.clone(), 1, s)).collect();
    run_stage(plan, out, &stage, execute)?;
    let grid: Vec<WorldResult> = grid_settings
        .iter()
        .map(|x| cache.world(plan, out, x, 1, s))
        .collect::<Result<_>>()?;

    // Stage 3: the best settings (calibratable only) extended to N seeds; the best of
    // them and the defaults on 1..N is the calibrated world.
    let mut pool: Vec<&WorldResult> = screened
        .iter()
        .chain(&grid)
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
    let picked: Vec<Setting> = pool
        .iter()
        .take(plan.candidates)
        .map(|w| w.setting.clone())
        .collect();
    progress(&format!(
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
    run_stage(plan, out, &stage, execute)?;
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
    progress(&format!(
        "stage 4 of 4: the defaults and the calibrated world ({}) on fresh seeds {f0}..{f1}",
        calibrated.setting.id()
    ));
    let mut stage = vec![(defaults.clone(), f0, f1)];
    if calibrated.setting != defaults {
        stage.push((calibrated.setting.clone(), f0, f1));
    }
    run_stage(plan, out, &stage, execute)?;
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

fn plan_record(plan: &StudyPlan) -> String {
    let mut s = format!(
        "# `hexevo study{}`: the plan (a record; the study's stages decide the grid and the\n# candidates from the data).\nseeds = {}\nscreen_seeds = {}\nfresh_seeds = \"{}..{}\"\nbootstrap_experiments = {}\ngrid_choices = {}\ncandidates = {}\n",
        if plan.quick { " --quick" } else { "" },
        plan.seeds,
        plan.screen,
        plan.fresh_from,
        plan.fresh_from + plan.seeds - 1,
        plan.experiments,
        plan.grid_choices,
        plan.candidates
    );
    if let Some(o) = &plan.base.1 {
        let _ = writeln!(s, "base_world = {o:?}");
    }
    for (k, v) in &plan.fixed {
        let _ = writeln!(s, "# fixed: {k} = {v}");
    }
    s.push_str("\n[choices]\n");
    for c in &plan.choices {
        let vals: Vec<String> = c.values.iter().map(|v| format!("\"{v}\"")).collect();
        let _ = writeln!(
            s,
            "{} = [{}]  # {} {}, default {}",
            c.key,
            vals.join(", "),
            c.tag,
            c.label,
            c.default
        );
    }
    s
}

/// Prepares each `(setting, a, b)` sweep and executes those not finished.
fn run_stage(
    plan: &StudyPlan,
    out: &Path,
    stage: &[(Setting, u64, u64)],
    execute: &mut dyn FnMut(&[SweepDir]) -> Result<()>,
) -> Result<()> {
    let mut todo = Vec::new();
    for (s, a, b) in stage {
        let path = sweep_path(out, s, *a, *b);
        let sweep = plan.sweep(s, *a, *b)?;
        sweep.prepare(&path)?;
        let dir = SweepDir::open(&path)?;
        if dir.status().iter().any(|t| t.state != TaskState::Done) {
            todo.push(dir);
        }
    }
    if todo.is_empty() {
        Ok(())
    } else {
        execute(&todo)
    }
}

/// Measured runs per sweep folder, read once per study invocation.
#[derive(Default)]
struct Cache {
    runs: BTreeMap<PathBuf, Vec<RunMeasure>>,
    robot_steps: BTreeMap<PathBuf, u64>,
    wall: BTreeMap<PathBuf, f64>,
}

impl Cache {
    /// The measured runs of one sweep folder (every task must be finished).
    fn sweep(
        &mut self,
        plan: &StudyPlan,
        out: &Path,
        s: &Setting,
        a: u64,
        b: u64,
    ) -> Result<&[RunMeasure]> {
        let path = sweep_path(out, s, a, b);
        if !self.runs.contains_key(&path) {
            let sweep = plan.sweep(s, a, b)?;
            let dir = SweepDir::open(&path)?;
            if dir.list.plan_hash != sweep.list.plan_hash {
                return Err(Error::input(format!(
                    "{}: holds runs of another plan (hash {}, the study's {}); give the same --quick and --seeds, or a new --out",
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
                    let m = super::claims::measure(&cfg, env, &envs, &run)
                        .map_err(|e| e.to_string())?;
                    let rd = super::run::RunDir {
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
            self.runs.insert(path.clone(), runs);
            self.robot_steps.insert(path.clone(), steps);
            self.wall.insert(path.clone(), (t1 - t0).max(0.0));
        }
        Ok(&self.runs[&path])
    }

    /// The runs of setting `s` on seeds `a..=b` per environment (in the paper's order):
    /// its own sweeps' runs, and the defaults' for the environments it does not run.
    fn pool(
        &mut self,
        plan: &StudyPlan,
        out: &Path,
        s: &Setting,
        a: u64,
        b: u64,
    ) -> Result<Vec<RunMeasure>> {
        let mut runs: Vec<RunMeasure> = Vec::new();
        for (x, lo, hi) in sweeps_of(plan, s, a, b) {
            runs.extend(
                self.sweep(plan, out, &x, lo, hi)?
                    .iter()
                    .filter(|r| (a..=b).contains(&r.seed))
                    .cloned(),
            );
        }
        Ok(runs)
    }

    fn world(
        &mut self,
        plan: &StudyPlan,
        out: &Path,
        s: &Setting,
        a: u64,
        b: u64,
    ) -> Result<WorldResult> {
        let runs = self.pool(plan, out, s, a, b)?;
        let cfg = plan.config(s)?;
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
        let probs = bootstrap(&pool, &cfg, plan.experiments, cfg.evaluation.seed);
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
        Ok(WorldResult {
            setting: s.clone(),
            seeds: format!("{a}..{b}"),
            probs,
            curves,
            specialisation,
        })
    }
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

/// (start, end) of a run folder in seconds since the epoch: its config's write time and
/// its curve's last write.
fn times(run: &Path) -> [f64; 2] {
    let t = |p: &Path| {
        std::fs::metadata(p)
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
            .map_or(0.0, |d| d.as_secs_f64())
    };
    [t(&run.join("config.toml")), t(&run.join("generations.csv"))]
}

/// The CPU the report was written on (Linux's `/proc/cpuinfo`), for the compute line.
fn machine() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into())
}

fn pct(p: Option<f64>) -> String {
    p.map_or("n/a".into(), |p| format!("{:.0}%", 100.0 * p))
}

fn mark(p: Option<f64>) -> String {
    match p {
        Some(v) if v >= REPRODUCES => format!("**{}**", pct(p)),
        _ => pct(p),
    }
}

fn yes(h: Option<bool>) -> &'static str {
    match h {
        Some(true) => "holds",
        Some(false) => "fails",
        None => "n/a",
    }
}

fn value_label(plan: &StudyPlan, s: &Setting) -> String {
    if s.values.is_empty() {
        return "the defaults".into();
    }
    s.values
        .iter()
        .map(|(k, v)| format!("{k} = {v} (default {})", plan.choice(k).default))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The calibrated world as a configuration file (`assets/profiles/calibrated.toml`): its
/// values tagged [calibrated] with the study's reason for each.
pub fn calibrated_toml(r: &StudyResults) -> String {
    let c = &r.calibrated;
    let mut s = String::from(
        "# hexevo: the calibrated world, chosen by the replication study (`hexevo study`,\n\
         # docs/replication.md). Use it with `--config calibrated` (or this file).\n\
         # Tag [calibrated]: set by the study; it changes no [paper] value.\n",
    );
    let _ = writeln!(
        s,
        "# Chosen on seeds {} (claims reproduced: {} of 6; the defaults: {}), confirmed on fresh\n# seeds {} (calibrated {} of 6, defaults {} of 6).",
        c.seeds,
        c.probs.reproduced(),
        r.default.probs.reproduced(),
        r.calibrated_fresh.seeds,
        r.calibrated_fresh.probs.reproduced(),
        r.default_fresh.probs.reproduced()
    );
    if c.setting.values.is_empty() {
        s.push_str("# No setting tried reproduced more claims than the defaults: the calibrated world is the\n# default world.\n");
        return s;
    }
    for (k, v) in &c.setting.values {
        let screen = r.screen.iter().find(|w| w.setting.values == vec![(*k, *v)]);
        let why = screen.map_or(String::new(), |w| {
            let moved: Vec<String> = (0..6)
                .filter(|&i| {
                    (w.probs.probability[i].unwrap_or(0.0)
                        - r.default_screen.probs.probability[i].unwrap_or(0.0))
                    .abs()
                        >= 0.005
                })
                .map(|i| {
                    format!(
                        "claim {} {} -> {}",
                        i + 1,
                        pct(r.default_screen.probs.probability[i]),
                        pct(w.probs.probability[i])
                    )
                })
                .collect();
            format!(
                "alone on seeds {}: {}",
                w.seeds,
                if moved.is_empty() {
                    "no claim moved".into()
                } else {
                    moved.join(", ")
                }
            )
        });
        let _ = writeln!(
            s,
            "# {k} = {v} [calibrated] (default {}): {why}",
            r.plan.choice(k).default
        );
    }
    let body = toml::to_string(&c.setting.table(&r.plan.base_config)).expect("a table serialises");
    s.push_str(&body);
    s
}

/// Writes `report.md` and its CSVs into `out`; `figures` are the PNG files (relative to
/// `out`) the report embeds.
pub fn write_report(r: &StudyResults, out: &Path, figures: &StudyFigures) -> Result<()> {
    let p = &r.plan;
    let worlds: [(&str, &WorldResult); 4] = [
        ("defaults", &r.default),
        ("defaults, fresh seeds", &r.default_fresh),
        ("calibrated", &r.calibrated),
        ("calibrated, fresh seeds", &r.calibrated_fresh),
    ];
    // claims.csv: every world setting judged.
    let mut claims_csv = String::from("world,setting,seeds,claim,probability,plain_seeds_1_5\n");
    let mut all: Vec<(&str, &WorldResult)> = worlds.to_vec();
    all.push(("defaults, screen seeds", &r.default_screen));
    all.extend(r.screen.iter().map(|w| ("screen", w)));
    all.extend(r.grid.iter().map(|w| ("grid", w)));
    all.extend(r.candidates.iter().map(|w| ("candidate", w)));
    for (world, w) in &all {
        for k in 0..6 {
            let _ = writeln!(
                claims_csv,
                "{world},{},{},{},{},{}",
                w.setting.id(),
                w.seeds,
                k + 1,
                w.probs.probability[k].map_or(String::new(), |v| v.to_string()),
                yes(w.probs.plain[k])
            );
        }
    }
    write_atomic(&out.join("claims.csv"), claims_csv.as_bytes())?;

    let mut q_csv = String::from("world,setting,seeds,environment,quantity,plain,mean,lo95,hi95\n");
    for (world, w) in &all {
        for (env, qs) in &w.probs.quantities {
            for (name, s) in qs {
                let _ = writeln!(
                    q_csv,
                    "{world},{},{},{env},{name},{},{},{},{}",
                    w.setting.id(),
                    w.seeds,
                    s.plain,
                    s.mean,
                    s.lo,
                    s.hi
                );
            }
        }
    }
    write_atomic(&out.join("quantities.csv"), q_csv.as_bytes())?;

    let mut sens_csv = String::from("stage,choice,value,tag,setting,seeds,claim_1,claim_2,claim_3,claim_4,claim_5,claim_6,reproduced,influence\n");
    for (stage, w) in r
        .screen
        .iter()
        .map(|w| ("screen", w))
        .chain(r.grid.iter().map(|w| ("grid", w)))
        .chain(std::iter::once(("default", &r.default_screen)))
    {
        let (choice, value, tag) = match w.setting.values.as_slice() {
            [] => ("default".to_string(), "".to_string(), "".to_string()),
            [(k, v)] => (k.to_string(), v.to_string(), p.choice(k).tag.to_string()),
            many => (
                many.iter().map(|m| m.0).collect::<Vec<_>>().join("+"),
                many.iter()
                    .map(|m| m.1.to_string())
                    .collect::<Vec<_>>()
                    .join("+"),
                "".into(),
            ),
        };
        let probs: Vec<String> = w
            .probs
            .probability
            .iter()
            .map(|v| v.map_or(String::new(), |v| v.to_string()))
            .collect();
        let _ = writeln!(
            sens_csv,
            "{stage},{choice},{value},{tag},{},{},{},{},{}",
            w.setting.id(),
            w.seeds,
            probs.join(","),
            w.probs.reproduced(),
            influence(&w.probs, &r.default_screen.probs)
        );
    }
    write_atomic(&out.join("sensitivity.csv"), sens_csv.as_bytes())?;

    let mut md = String::new();
    let _ = writeln!(
        md,
        "# hexevo replication study{}\n\nWhich of the paper's six claims hold in hexevo's world, how likely, and which unpublished choices decide them. \
         A claim's *probability* is the fraction of {} bootstrap experiments (5 seeds per environment, drawn with replacement from the world's seeds) in which its test holds; \
         it *reproduces* at >= {:.0}% (bold). \"seeds 1..5\" is the plain experiment the paper ran. How each claim is tested: docs/replication.md, \"How each claim is tested\".\n",
        if p.quick { " (--quick: a structure check, not a result)" } else { "" },
        p.experiments,
        100.0 * REPRODUCES
    );
    let _ = writeln!(
        md,
        "Compute: {} runs ({} generations, population {}), {:.3e} robot-steps, {:.0} s of wall time in the runs' sweeps, on {} with {} threads (each run one thread, as many at once).\n",
        r.runs,
        r.default.curves.first().map_or(0, |c| c.1.len()),
        p.config(&Setting::defaults())?.ga.population,
        r.robot_steps as f64,
        r.wall_s,
        machine(),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    md.push_str(HOW_TESTED);
    md.push_str("## The claims in both worlds\n\n");
    let _ = writeln!(
        md,
        "The calibrated world: {}.{}\n",
        value_label(p, &r.calibrated.setting),
        if r.calibrated_wins() {
            " On the fresh seeds it reproduces strictly more claims than the defaults, so it should be the default world."
        } else {
            " On the fresh seeds it does not reproduce more claims than the defaults, so the defaults stay the default world."
        }
    );
    md.push_str("| # | claim |");
    for (name, w) in &worlds {
        let _ = write!(md, " {name} ({}) | seeds 1..5 |", w.seeds);
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---|---|".repeat(worlds.len()));
    md.push('\n');
    for (k, claim) in CLAIMS.iter().enumerate() {
        let _ = write!(md, "| {} | {claim} |", k + 1);
        for (_, w) in &worlds {
            let plain = if w.seeds.starts_with("1..") {
                yes(w.probs.plain[k])
            } else {
                "-"
            };
            let _ = write!(md, " {} | {} |", mark(w.probs.probability[k]), plain);
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "| | claims reproduced | {} | | {} | | {} | | {} | |\n",
        r.default.probs.reproduced(),
        r.default_fresh.probs.reproduced(),
        r.calibrated.probs.reproduced(),
        r.calibrated_fresh.probs.reproduced()
    );
    if let Some(f) = &figures.claims {
        let _ = writeln!(md, "![Claim probabilities in both worlds]({f})\n");
    }
    md.push_str(&findings(r));

    for (name, w) in [
        ("defaults", &r.default),
        ("calibrated world", &r.calibrated),
    ] {
        let _ = writeln!(
            md,
            "## The quantities behind the claims: {name}, seeds {}\n\nPer environment, the plain seeds-1..5 value and the 95% interval over the bootstrap experiments. \
             Converged: runs of 5 whose final best succeeds in >= 80% of fresh trials. Half gain: the generation at which the mean curve M reaches half its total gain (claim 1 asks <= {}). \
             B slope: fitness per generation over the second half, with the lower end of its interval over runs (claim 1 asks > 0). \
             Design: the environment's best run's final best (highest fresh success, ties to the lowest seed).\n",
            w.seeds,
            super::claims::windows(w.curves.first().map_or(0, |c| c.1.len())).0
        );
        md.push_str("| environment | converged | half gain (gen) | B slope | mean sensors on | design sensors (IR) | IR-decided steps | design success | on the robot | success elsewhere |\n|---|---|---|---|---|---|---|---|---|---|\n");
        for (env, qs) in &w.probs.quantities {
            let g = |n: &str| {
                qs.iter()
                    .find(|q| q.0 == n)
                    .map(|q| q.1)
                    .expect("a quantity")
            };
            let iv = |n: &str, f: &dyn Fn(f64) -> String| {
                let s = g(n);
                if s.plain.is_nan() && s.mean.is_nan() {
                    "-".to_string()
                } else {
                    format!("{} [{}, {}]", f(s.plain), f(s.lo), f(s.hi))
                }
            };
            let int = |v: f64| {
                if v.is_nan() {
                    "-".into()
                } else {
                    format!("{v:.0}")
                }
            };
            let one = |v: f64| {
                if v.is_nan() {
                    "-".into()
                } else {
                    format!("{v:.1}")
                }
            };
            let two = |v: f64| {
                if v.is_nan() {
                    "-".into()
                } else {
                    format!("{v:.2}")
                }
            };
            let per = |v: f64| {
                if v.is_nan() {
                    "-".into()
                } else {
                    format!("{:.0}%", 100.0 * v)
                }
            };
            let per1 = |v: f64| {
                if v.is_nan() {
                    "-".into()
                } else {
                    format!("{:.1}%", 100.0 * v)
                }
            };
            let _ = writeln!(
                md,
                "| {env} | {} | {} | {} | {} | {} ({}) | {} | {} | {} | {} |",
                iv("converged_of_5", &int),
                iv("half_gain_generation", &int),
                iv("best_slope", &two),
                iv("mean_sensors_on", &one),
                iv("design_sensors_on", &int),
                int(g("design_ir_on").plain),
                iv("design_ir_step_fraction", &per1),
                iv("design_success", &per),
                iv("design_transfer_success", &per),
                iv("design_success_elsewhere", &per),
            );
        }
        md.push('\n');
    }

    let _ = writeln!(
        md,
        "## Sensitivity: which unpublished choices decide the claims\n\nEach choice alone at values around its default, on seeds 1..{} (the defaults on the same seeds beside them). \
         Influence: the sum over claims of the change in probability. [paper] choices are screened, never calibrated.\n",
        p.screen
    );
    md.push_str("| choice | tag | value | claim 1 | claim 2 | claim 3 | claim 4 | claim 5 | claim 6 | reproduced | influence |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    let row = |md: &mut String, label: &str, tag: &str, value: &str, w: &WorldResult| {
        let _ = write!(md, "| {label} | {tag} | {value} |");
        for k in 0..6 {
            let _ = write!(md, " {} |", mark(w.probs.probability[k]));
        }
        let _ = writeln!(
            md,
            " {} | {:.2} |",
            w.probs.reproduced(),
            influence(&w.probs, &r.default_screen.probs)
        );
    };
    row(&mut md, "(defaults)", "", "", &r.default_screen);
    for c in &p.choices {
        for w in r.screen.iter().filter(|w| w.setting.values[0].0 == c.key) {
            row(
                &mut md,
                c.label,
                c.tag,
                &format!("{} (default {})", w.setting.values[0].1, c.default),
                w,
            );
        }
    }
    md.push('\n');
    for (k, f) in figures.sensitivity.iter().enumerate() {
        let _ = writeln!(
            md,
            "![Claim {}: {} — choices ranked by how far they move it]({f})\n",
            k + 1,
            CLAIMS[k]
        );
    }
    if !r.grid.is_empty() {
        let _ = writeln!(
            md,
            "### The grid over the choices that moved the claims most (seeds 1..{})\n",
            p.screen
        );
        md.push_str("| setting | | | claim 1 | claim 2 | claim 3 | claim 4 | claim 5 | claim 6 | reproduced | influence |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
        for w in &r.grid {
            row(&mut md, &w.setting.id(), "", "", w);
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "## Calibration\n\nThe calibratable settings that reproduce the most claims on seeds 1..{} (ties: the higher sum of probabilities), extended to seeds 1..{}:\n",
        p.screen, p.seeds
    );
    md.push_str(
        "| setting | seeds | claims reproduced | sum of probabilities |\n|---|---|---|---|\n",
    );
    for w in std::iter::once(&r.default).chain(&r.candidates) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} |",
            w.setting.id(),
            w.seeds,
            w.probs.reproduced(),
            w.probs.total()
        );
    }
    let _ = writeln!(
        md,
        "\nChosen: **{}**. Its file: `calibrated.toml` (shipped as `assets/profiles/calibrated.toml`).\n",
        r.calibrated.setting.id()
    );
    if let Some(f) = &figures.curves_default {
        let _ = writeln!(md, "## Learning curves\n\nMean and best fitness per generation averaged over seeds {}, with 95% bootstrap bands.\n\n![Learning curves, defaults]({f})\n", r.default.seeds);
    }
    if let Some(f) = &figures.curves_calibrated {
        let _ = writeln!(md, "![Learning curves, calibrated world]({f})\n");
    }
    if let Some(f) = &figures.specialisation {
        let _ = writeln!(md, "## Specialisation\n\nMean fresh success of each environment's runs' final bests (rows) in each robot environment (columns), seeds {}.\n\n![Specialisation heatmaps]({f})\n", r.default.seeds);
    }
    md.push_str("Data: `claims.csv` (every setting), `quantities.csv`, `sensitivity.csv`, `calibrated.toml`; run folders under `sweeps/<setting>/s<a>-<b>/`.\n");
    write_atomic(&out.join("report.md"), md.as_bytes())?;
    write_atomic(&out.join("calibrated.toml"), calibrated_toml(r).as_bytes())
}

/// What the numbers say, claim by claim: where it reproduces, and which choice moves it
/// most (all read from the results; nothing here is written by hand).
fn findings(r: &StudyResults) -> String {
    let mut all: Vec<&WorldResult> = vec![
        &r.default,
        &r.default_fresh,
        &r.calibrated,
        &r.calibrated_fresh,
        &r.default_screen,
    ];
    all.extend(&r.screen);
    all.extend(&r.grid);
    all.extend(&r.candidates);
    let mut md = String::from("### Findings\n\n");
    let mut never = Vec::new();
    for (k, claim) in CLAIMS.iter().enumerate() {
        let at = |w: &WorldResult| w.probs.probability[k].unwrap_or(0.0);
        let best = all
            .iter()
            .max_by(|a, b| at(a).total_cmp(&at(b)))
            .expect("at least the defaults");
        let mover = r.screen.iter().max_by(|a, b| {
            (at(a) - at(&r.default_screen))
                .abs()
                .total_cmp(&(at(b) - at(&r.default_screen)).abs())
        });
        let verdict = match (
            at(&r.default_fresh) >= REPRODUCES,
            at(&r.calibrated_fresh) >= REPRODUCES,
        ) {
            (true, true) => "reproduces in both worlds",
            (true, false) => "reproduces in the default world only",
            (false, true) => "reproduces in the calibrated world only",
            (false, false) if at(best) >= REPRODUCES => {
                "reproduces in neither world, but in a setting tried"
            }
            (false, false) => "reproduces in no world tried",
        };
        if at(best) < REPRODUCES {
            never.push(format!("{}", k + 1));
        }
        let _ = write!(
            md,
            "- **Claim {}** ({claim}): {verdict} (fresh seeds: defaults {}, calibrated {}). Highest in any setting: {} in {} (seeds {}).",
            k + 1,
            pct(Some(at(&r.default_fresh))),
            pct(Some(at(&r.calibrated_fresh))),
            pct(Some(at(best))),
            best.setting.id(),
            best.seeds
        );
        if let Some(m) = mover {
            let _ = write!(
                md,
                " The choice that moves it most alone: {} ({} -> {}).",
                m.setting.id(),
                pct(Some(at(&r.default_screen))),
                pct(Some(at(m)))
            );
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "\nClaims that reproduce in no world tried: {}.\n",
        if never.is_empty() {
            "none".to_string()
        } else {
            never.join(", ")
        }
    );
    md
}

/// The claim tests, as every report states them (fixed before any result was seen).
const HOW_TESTED: &str = "## How each claim is tested\n\n\
An *experiment* is what the paper ran: the 7 environments x 5 runs (seeds), 512 generations, then 100 fresh trials per evaluation. \
A run *converged* when its final best design succeeds in >= 80% of 100 fresh trials in its own environment. \
The *environment's design* is its run whose final best has the highest fresh success rate (ties: lowest seed). \
The *six* are the environments other than random-two (the paper's robot environments). \
`B(g)`, `M(g)`: best and mean fitness of generation g, averaged over the 5 runs.\n\n\
| # | the paper reports | the claim holds when |\n|---|---|---|\n\
| 1 | learning curves rise quickly and keep improving over 512 generations, in 6 of the 7 environments | in at least 6 of the 7 environments: `M` reaches half its total gain `M(511) - M(0)` by generation 51 (rises quickly), and the least-squares slope of `B` over generations 256..511 is positive with its 95% bootstrap interval (resampling runs) above 0 (keeps improving) |\n\
| 2 | Random Two did not converge | random-two: at most 1 of its 5 runs converged; each of the six: at least 3 of 5 converged |\n\
| 3 | solutions use few sensors; none used the IR light | over the six environments' designs: mean sensors on <= 4, and no design uses the IR light: in 100 fresh trials the rule is decided by an IR sensor's detection (the lowest detecting slot is IR) at < 1% of its steps |\n\
| 4 | Single Left Ridge needed the most: 4 sensors and 5 rules | single-left-ridge has the highest mean sensors on over its 5 runs' final best designs among the six (strictly) |\n\
| 5 | on the robot (200 steps, more noise) the designs succeeded in 5 environments and failed in Single Left Ridge | in the `reality-gap` profile (100 fresh trials), single-left-ridge's design has the lowest success rate of the six and below 50%, and each of the other five has >= 50% |\n\
| 6 | a design evolved for one environment fails in the others | over the six designs, the mean success rate in the other five environments is < 20%, while each design succeeds >= 80% in its own |\n\n\
A claim's *probability*: from N seeds per environment, draw experiments of 5 seeds each (with replacement, per environment), judge each, and count the fraction in which the claim holds; \
the plain seeds-1..5 result is beside it. A claim *reproduces* when its probability is >= 50%. Every world setting is resampled with the same seed indices, so differences between settings are not resampling noise. \
For fewer than 512 generations (`--quick`) the windows scale: half the gain by generation n/10, the slope over n/2..n-1.\n\n";

/// The figures a report embeds (paths relative to the study folder; `None`: not drawn).
#[derive(Clone, Debug, Default)]
pub struct StudyFigures {
    /// Claim probabilities in both worlds.
    pub claims: Option<String>,
    /// Per claim, the choices ranked by how far they move it.
    pub sensitivity: Vec<String>,
    /// Learning curves with bands, defaults.
    pub curves_default: Option<String>,
    /// Learning curves with bands, calibrated world.
    pub curves_calibrated: Option<String>,
    /// Specialisation heatmaps of both worlds.
    pub specialisation: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_resolve_to_the_same_configs_as_their_config_files() {
        let plan = StudyPlan::new(false, None, Some(2), None).unwrap();
        let d = plan.config(&Setting::defaults()).unwrap();
        assert_eq!(
            d.to_toml(),
            ExperimentConfig::shipped().to_toml(),
            "defaults are the shipped world"
        );
        let (s0, t0) = gait_parameters(&d);
        assert_eq!(
            (s0, t0),
            (3.0, 6.0),
            "the calibrated straight step is the default"
        );
        let s = Setting {
            values: vec![("gait_step", Value::Num(s0)), ("gait_turn", Value::Num(t0))],
        };
        assert_eq!(
            plan.config(&s).unwrap().gaits,
            d.gaits,
            "the formula gives the shipped gait table"
        );
        // Over the original world (`--config original`), the study's base: step 5, and its
        // gait_step=3 setting is today's default table.
        let original = crate::experiment::config::user_table(Path::new("original")).unwrap();
        let op = StudyPlan::new(false, None, Some(2), Some(original)).unwrap();
        assert_eq!(gait_parameters(&op.base_config), (5.0, 6.0));
        let three = Setting {
            values: vec![("gait_step", Value::Num(3.0))],
        };
        assert_eq!(op.config(&three).unwrap().gaits, d.gaits);
        assert_eq!(op.choices[0].values, vec![Value::Num(3.0), Value::Num(7.0)]);
        assert_eq!(
            plan.choices[0].values,
            vec![Value::Num(7.0)],
            "the default is not screened"
        );
        let s = Setting {
            values: vec![
                ("light_spread", Value::Num(15.0)),
                ("elite", Value::Word("keep")),
            ],
        };
        let c = plan.config(&s).unwrap();
        assert_eq!(c.sensors.light_spread_deg, 15.0);
        assert_eq!(c.profiles["paper"].light_spread_deg, [15.0, 15.0]);
        assert_eq!(c.profiles["reality-gap"].light_spread_deg, [12.5, 17.5]);
        assert_eq!(c.ga.elite, crate::ga::ElitePolicy::Keep);
        assert_eq!(s.id(), "light_spread=15+elite=keep");
        let l = Setting {
            values: vec![("random_two_layout", Value::Num(4.0))],
        };
        let envs = plan.environments(&l, &d).unwrap();
        assert_eq!(envs.len(), 1);
        assert_eq!(envs[0].name, RANDOM_TWO);
        assert_ne!(
            envs[0].blocks,
            load_environment(RANDOM_TWO, &d).unwrap().blocks
        );
        let two = Setting {
            values: vec![("random_two_layout", Value::Num(2.0))],
        };
        assert_eq!(
            plan.environments(&two, &d).unwrap()[0].blocks,
            load_environment(RANDOM_TWO, &d).unwrap().blocks,
            "the shipped random-two is `envs generate --seed 2`"
        );
    }
}
