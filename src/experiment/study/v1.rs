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
//!    1..N/2 are extended to 1..N; the best there is the *calibrated world* (a [paper] value
//!    is never changed: choices tagged [paper] are screened, never calibrated).
//! 4. **Confirmation** on fresh seeds 101..100+N, for the defaults and the calibrated world.
//!
//! Which settings stages 2 and 3 run depends on the data of the stages before, never on a
//! clock or a thread, so the same folder always continues the same study.

use std::fmt::Write as _;
use std::path::Path;

use super::cache::{Cache, Worlds};
use super::choice::{Choice, Setting};
use super::plan::{PlanFile, V1Plan};
use super::{run_stage, Execute};
use crate::error::Result;
use crate::experiment::claims::{Probabilities, CLAIMS, REPRODUCES};
use crate::experiment::config::ExperimentConfig;
use crate::experiment::fsutil::write_atomic;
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

/// Per generation: (generation, [mean, lo, hi] of the mean curve, the same of the best).
pub type BandedCurve = Vec<(u32, [f64; 3], [f64; 3])>;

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
    /// Per claim, the 95% interval of its probability (the search design; `None` in v1).
    pub intervals: Option<super::intervals::Intervals>,
    /// Supplementary claim 1, per environment: the true learning curve (every 16th
    /// generation's best re-scored on fresh trials, [`crate::experiment::claims::RunMeasure::rescored`]),
    /// `(generation, [mean, lo, hi])` over the seeds with a 95% bootstrap band, and its
    /// second-half slope `[mean, lo, hi]` over the seeds' slopes.
    pub true_curves: Vec<TrueCurve>,
}

/// One environment's true learning curve over a world's seeds (see [`WorldResult::true_curves`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TrueCurve {
    /// The environment.
    pub env: String,
    /// `(generation, [mean, lo95, hi95])` of the re-scored bests.
    pub points: Vec<(u32, [f64; 3])>,
    /// The runs' least-squares slopes over the second half: `[mean, lo95, hi95]`.
    pub slope: [f64; 3],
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
pub fn run_study(
    plan: &StudyPlan,
    out: &Path,
    exec: &mut Execute<'_>,
    progress: &mut dyn FnMut(&str),
) -> Result<StudyResults> {
    let mut cache = Cache::default();
    let (n, s) = (plan.seeds, plan.screen);
    let defaults = Setting::defaults();

    progress(&format!(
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
    run_stage(plan, out, &stage, &mut cache, exec)?;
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
    progress(&format!(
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

/// The CPU the report was written on (Linux's `/proc/cpuinfo`), for the compute line.
pub(super) fn machine() -> String {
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

pub(super) fn pct(p: Option<f64>) -> String {
    p.map_or("n/a".into(), |p| format!("{:.0}%", 100.0 * p))
}

fn mark(p: Option<f64>) -> String {
    match p {
        Some(v) if v >= REPRODUCES => format!("**{}**", pct(p)),
        _ => pct(p),
    }
}

pub(super) fn yes(h: Option<bool>) -> &'static str {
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
    md.push_str(&how_tested());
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
            crate::experiment::claims::windows(w.curves.first().map_or(0, |c| c.1.len())).0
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
/// The "How each claim is tested" section of a report: the definitions, the claim tests of
/// [`crate::experiment::claims::CLAIM_TESTS`] and how a probability is read.
pub(super) fn how_tested() -> String {
    use crate::experiment::claims::{CLAIM_TESTS, DESIGN_RULE};
    let mut md = format!("## How each claim is tested\n\n\
An *experiment* is what the paper ran: the 7 environments x 5 runs (seeds), 512 generations, then 100 fresh trials per evaluation. \
A run *converged* when its final best design succeeds in >= 80% of 100 fresh trials in its own environment. \
The *environment's design* is {DESIGN_RULE}. \
The *six* are the environments other than random-two (the paper's robot environments). \
`B(g)`, `M(g)`: best and mean fitness of generation g, averaged over the 5 runs.\n\n\
| # | the paper reports | the claim holds when |\n|---|---|---|\n");
    for (k, (reports, holds)) in CLAIM_TESTS.iter().enumerate() {
        let _ = writeln!(md, "| {} | {reports} | {holds} |", k + 1);
    }
    md.push_str("\n\
A claim's *probability*: from N seeds per environment, draw experiments of 5 seeds each (with replacement, per environment), judge each, and count the fraction in which the claim holds; \
the plain seeds-1..5 result is beside it. A claim *reproduces* when its probability is >= 50%. Every world setting is resampled with the same seed indices, so differences between settings are not resampling noise. \
For fewer than 512 generations (`--quick`) the windows scale: half the gain by generation n/10, the slope over n/2..n-1.\n\n");
    md
}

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
    use super::super::choice::{gait_parameters, Value};
    use super::super::plan::{self, Design};
    use super::*;
    use crate::experiment::claims::RANDOM_TWO;
    use crate::experiment::config::load_environment;

    /// The shipped v1 plan, its base replaced by `base`.
    fn v1_over(base: &str) -> StudyPlan {
        let text = plan::SHIPPED_PLANS
            .iter()
            .find(|(n, _)| *n == "v1")
            .expect("v1 is shipped")
            .1
            .replace("base = \"original\"", &format!("base = \"{base}\""));
        let file = plan::parse(&text, "v1.toml").unwrap();
        let Design::V1(v) = &file.design else {
            panic!("v1 is a v1 design")
        };
        StudyPlan::from_plan(&file, v, false).unwrap()
    }

    #[test]
    fn settings_resolve_to_the_same_configs_as_their_config_files() {
        let plan = v1_over("shipped");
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
        // Over the original world (`--config original`), v1's base: step 5, and its
        // gait_step=3 setting is today's default table.
        let op = v1_over("original");
        assert_eq!(gait_parameters(&op.base_config), (5.0, 6.0));
        let three = Setting {
            values: vec![("gait_step", Value::Num(3.0))],
        };
        assert_eq!(op.config(&three).unwrap().gaits, d.gaits);
        assert_eq!(
            op.choices[0].values,
            vec![Value::Num(3.0)],
            "v1 screened one value"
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
