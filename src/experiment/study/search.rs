//! The `design = "search"` study (`assets/studies/v2.toml`): a joint search, a selection and
//! a confirmation, each on its own seeds, with its own fresh evaluation trials and bootstrap
//! draws, so that no number a verdict rests on was also used to choose what is tested.
//!
//! 1. **Rung 0 and the screen** (search seeds of rung 0): the *origin* (every default,
//!    random-two by the plan's layout rule), each `[chosen]` value alone, and joint settings
//!    drawn from the grid up to the plan's `settings`; each `[paper]` value alone (screen only:
//!    never ranked, never adopted); the shipped default (random-two's shipped layout), whose
//!    runs the origin shares for the six other environments.
//! 2. **Successive halving**: rung k runs the settings kept by rung k-1 on its seeds; every
//!    setting is ranked on all its search seeds so far by the objective (claims reproduced,
//!    then the sum of the probabilities, then the id); the best `keep` go on.
//! 3. **Selection**: the last rung's settings on the selection seeds; the best there is the
//!    *winner* (its search scores do not count: a winner's curse is what the selection seeds
//!    are for).
//! 4. **Confirmation**: the shipped default, the origin and the winner on the confirmation
//!    seeds. The adoption rule reads only these.
//!
//! Every world's probabilities come with 95% intervals ([`super::intervals`]); ranking uses
//! the probabilities alone. A setting's runs in one stage's seeds live in one sweep folder
//! per rung range (`DIR/sweeps/<id>/s<a>-<b>/`), so every stage resumes, and a setting seen
//! by several rungs reuses its earlier rungs' runs.

use std::cmp::Ordering;
use std::path::Path;

use super::cache::{Cache, Worlds};
use super::choice::{deep_merge, sweep, Choice, Setting, Value};
use super::intervals::Intervals;
use super::plan::{PlanFile, Rung, SearchPlan, Stage};
use super::v1::WorldResult;
use super::{quick_overrides, run_stage, Execute, QUICK};
use crate::error::{Error, Result};
use crate::experiment::claims::{RANDOM_TWO, REPRODUCES};
use crate::experiment::config::ExperimentConfig;
use crate::experiment::sweep::Sweep;
use crate::sim::rng::{Purpose, Stream};

/// A search study ready to run: the plan with `--quick`'s sizes applied and random-two's
/// layout resolved.
#[derive(Clone, Debug)]
pub struct SearchStudy {
    /// The plan file.
    pub file: PlanFile,
    /// Its search design, sizes as run (`--quick`: smaller).
    pub plan: SearchPlan,
    /// `--quick`.
    pub quick: bool,
    /// random-two's layout (`envs generate --seed`) by the plan's rule.
    pub layout: u64,
    /// That layout's detour ratio (shortest footprint path / straight line).
    pub layout_detour: f64,
    fixed: Vec<(String, toml::Value)>,
}

/// One world judged in one stage.
#[derive(Clone, Debug)]
pub struct Judged {
    /// The stage's name (`screen`, `rung 0`, `selection`, `confirmation`).
    pub stage: String,
    /// The probabilities, curves and specialisation.
    pub world: WorldResult,
    /// Kept for the next stage (a rung), or the winner (the selection).
    pub kept: bool,
}

/// What a search study found.
#[derive(Clone, Debug)]
pub struct SearchResults {
    /// The study.
    pub study: SearchStudy,
    /// The shipped default, the origin and each value alone on the screen's seeds.
    pub screen: Vec<Judged>,
    /// Per rung, every setting it ranked (in rank order).
    pub rungs: Vec<Vec<Judged>>,
    /// The selection's settings (in rank order; the first is the winner).
    pub selection: Vec<Judged>,
    /// The winner.
    pub winner: Setting,
    /// The confirmation: the shipped default, the origin, the winner (once each).
    pub confirmation: Vec<Judged>,
    /// Whether the adoption rule says the winner replaces the default world.
    pub adopted: bool,
    /// The adoption rule's reasoning, one sentence.
    pub adoption: String,
    /// Runs read.
    pub runs: usize,
    /// Robot-steps simulated by those runs.
    pub robot_steps: u64,
    /// Wall time of the runs (per sweep folder, first start to last end), seconds.
    pub wall_s: f64,
}

impl SearchResults {
    /// The confirmation's world of setting `s`.
    pub fn confirmed(&self, s: &Setting) -> Option<&WorldResult> {
        self.confirmation
            .iter()
            .find(|j| &j.world.setting == s)
            .map(|j| &j.world)
    }
}

/// `(claims reproduced, sum of probabilities)`: the objective, best first when sorted
/// descending; ties go to the lower id.
pub fn rank(a: &WorldResult, b: &WorldResult) -> Ordering {
    let key = |w: &WorldResult| (w.probs.reproduced(), w.probs.total());
    let (ka, kb) = (key(a), key(b));
    kb.0.cmp(&ka.0)
        .then(kb.1.total_cmp(&ka.1))
        .then_with(|| a.setting.id().cmp(&b.setting.id()))
}

/// `1 claim`, `2 claims`.
fn claims_text(n: usize) -> String {
    format!("{n} claim{}", if n == 1 { "" } else { "s" })
}

/// The adoption rule on the confirmation seeds: `(adopted, why)`.
pub fn adoption(default: &WorldResult, winner: &WorldResult) -> (bool, String) {
    if winner.setting == default.setting {
        return (false, "the winner is the default world".into());
    }
    let (dn, wn) = (default.probs.reproduced(), winner.probs.reproduced());
    if wn <= dn {
        return (
            false,
            format!(
                "the winner reproduces {} on the confirmation seeds, the default {dn}: not strictly more",
                claims_text(wn)
            ),
        );
    }
    let lo = |w: &WorldResult, k: usize| w.intervals.and_then(|i| i[k]).map(|i| i.0);
    for k in 0..6 {
        let (d, w) = (default.probs.probability[k], winner.probs.probability[k]);
        let added = w.is_some_and(|w| w >= REPRODUCES) && !d.is_some_and(|d| d >= REPRODUCES);
        if added {
            let (l, d) = (lo(winner, k).unwrap_or(f64::NAN), d.unwrap_or(0.0));
            // A missing interval (NaN) is not above anything.
            if l.is_nan() || l <= d {
                return (
                    false,
                    format!(
                        "claim {} is added, but the lower end of its interval ({:.0}%) is not above the default's probability ({:.0}%)",
                        k + 1,
                        100.0 * l,
                        100.0 * d
                    ),
                );
            }
        }
    }
    (
        true,
        format!("the winner reproduces {} on the confirmation seeds against the default's {dn}, and each claim it adds has its interval's lower end above the default's probability", claims_text(wn)),
    )
}

impl SearchStudy {
    /// The study of a `design = "search"` plan (`--quick`: [`QUICK`]'s sizes: each stage's
    /// first seeds, a few settings, 20 generations), with random-two's layout by the rule.
    pub fn new(file: &PlanFile, plan: &SearchPlan, quick: bool) -> Result<Self> {
        let mut plan = plan.clone();
        let fixed = if quick {
            let cut = |s: &mut Stage| s.to = s.to.min(s.from + QUICK.seeds - 1);
            cut(&mut plan.screen);
            cut(&mut plan.selection);
            cut(&mut plan.confirmation);
            let mut prev: Option<u64> = None;
            let mut keep = QUICK.settings;
            for r in &mut plan.rungs {
                if let Some(p) = prev {
                    let n = r.to - r.from;
                    r.from = p + 1;
                    r.to = r.from + n;
                }
                r.to = r.to.min(r.from + QUICK.seeds - 1);
                keep = r.keep.min(keep.div_ceil(2)).max(1);
                r.keep = keep;
                prev = Some(r.to);
            }
            plan.search.from = plan.rungs[0].from;
            plan.search.to = plan.rungs[plan.rungs.len() - 1].to;
            plan.screen.from = plan.rungs[0].from;
            plan.screen.to = plan.rungs[0].to;
            plan.settings = plan.settings.min(QUICK.settings);
            plan.experiments = QUICK.experiments;
            plan.resamples = QUICK.resamples;
            plan.interval_experiments = QUICK.interval_experiments;
            quick_overrides()
        } else {
            Vec::new()
        };
        let (layout, layout_detour) = resolve_layout(&plan, &file.base_config)?;
        let grid: usize = plan
            .choices
            .iter()
            .filter(|c| c.calibratable())
            .map(|c| c.values.len())
            .product();
        if grid < plan.settings {
            return Err(Error::input(format!(
                "{}: [search] settings = {}: the grid of the [chosen] choices has only {grid} settings",
                file.origin, plan.settings
            )));
        }
        Ok(Self {
            file: file.clone(),
            plan,
            quick,
            layout,
            layout_detour,
            fixed,
        })
    }

    /// The origin: every default, random-two by the rule.
    pub fn origin(&self) -> Setting {
        Setting {
            values: vec![("random_two_layout", Value::Num(self.layout as f64))],
        }
    }

    /// `base` with `key = v` added, in the choices' canonical order (ids are stable).
    fn with(&self, base: &Setting, key: &'static str, v: Value) -> Setting {
        let mut s = base.clone();
        s.values.retain(|(k, _)| *k != key);
        s.values.push((key, v));
        let order = super::choices(&self.file.base_config);
        let pos = |k: &str| order.iter().position(|c| c.key == k).unwrap_or(usize::MAX);
        s.values.sort_by_key(|(k, _)| pos(k));
        s
    }

    /// Each value of each choice alone over the origin: `(choice, setting)`.
    pub fn alone(&self) -> Vec<(&Choice, Setting)> {
        let origin = self.origin();
        self.plan
            .choices
            .iter()
            .flat_map(|c| {
                let origin = &origin;
                c.values
                    .iter()
                    .filter(move |v| **v != c.default)
                    .map(move |v| (c, self.with(origin, c.key, *v)))
            })
            .collect()
    }

    /// Rung 0's settings: the origin, each `[chosen]` value alone, then joint settings drawn
    /// uniformly from the grid (draw `i` picks each choice's value by `Stream(seed,
    /// Search).child(i)`, repeats skipped) up to the plan's `settings`.
    pub fn first_rung(&self) -> Vec<Setting> {
        let mut v = vec![self.origin()];
        // --quick keeps two of them, so that its few settings include random draws too.
        let alone = if self.quick { 2 } else { usize::MAX };
        for (c, s) in self
            .alone()
            .into_iter()
            .filter(|(c, _)| c.calibratable())
            .take(alone)
        {
            let _ = c;
            if v.len() < self.plan.settings {
                v.push(s);
            }
        }
        let searched: Vec<&Choice> = self
            .plan
            .choices
            .iter()
            .filter(|c| c.calibratable())
            .collect();
        let root = Stream::new(self.plan.search_seed, Purpose::Search);
        let mut i = 0u64;
        while v.len() < self.plan.settings {
            let d = root.child(i);
            i += 1;
            let mut s = self.origin();
            for (j, c) in searched.iter().enumerate() {
                let x = c.values[d.below(j as u64, c.values.len() as u64) as usize];
                if x != c.default {
                    s = self.with(&s, c.key, x);
                }
            }
            if !v.contains(&s) {
                v.push(s);
            }
        }
        v
    }

    /// The stage whose seeds hold `a`.
    fn stage_of(&self, a: u64) -> &Stage {
        let p = &self.plan;
        [&p.search, &p.selection, &p.confirmation]
            .into_iter()
            .find(|s| s.seeds().contains(&a))
            .unwrap_or(&p.search)
    }

    /// The seed ranges runs are kept in: each rung's, the selection's, the confirmation's.
    fn ranges(&self) -> Vec<(u64, u64)> {
        let p = &self.plan;
        let mut v: Vec<(u64, u64)> = p.rungs.iter().map(|r| (r.from, r.to)).collect();
        v.push((p.selection.from, p.selection.to));
        v.push((p.confirmation.from, p.confirmation.to));
        v
    }

    /// Runs `stage` (settings on seeds `a..=b` each), then judges each on `from..=b`.
    fn stage(
        &self,
        out: &Path,
        runs: &[(Setting, u64, u64)],
        cache: &mut Cache,
        exec: &mut Execute<'_>,
    ) -> Result<()> {
        // Layout-only settings share the default's runs of the other six environments.
        let mut all: Vec<(Setting, u64, u64)> = Vec::new();
        for (s, a, b) in runs {
            for x in self.sweeps_of(s, *a, *b) {
                if !all.contains(&x) {
                    all.push(x);
                }
            }
        }
        run_stage(self, out, &all, cache, exec)
    }
}

/// random-two's layout by the plan's rule: the first `envs generate` seed from `from` whose
/// shortest footprint path is at least `min_detour` x the straight line.
fn resolve_layout(plan: &SearchPlan, cfg: &ExperimentConfig) -> Result<(u64, f64)> {
    let r = &plan.random_two;
    let found = crate::sim::difficulty::first_seed_with_detour(
        &cfg.colony,
        &cfg.robot,
        cfg.trial.environment_blocks,
        Some(RANDOM_TWO),
        r.from,
        LAYOUT_TRIES,
        r.min_detour,
        0,
        0,
    )
    .map_err(|why| Error::input(format!("[random_two]: {why}")))?;
    Ok((found.seed, found.difficulty.detour.unwrap_or(f64::NAN)))
}

/// Seeds the layout rule tries before it gives up.
const LAYOUT_TRIES: u64 = 10_000;

impl Worlds for SearchStudy {
    fn sweep(&self, s: &Setting, a: u64, b: u64) -> Result<Sweep> {
        sweep(s, self.config(s, a, b)?, a, b)
    }

    fn sweeps_of(&self, s: &Setting, a: u64, b: u64) -> Vec<(Setting, u64, u64)> {
        let mut v = Vec::new();
        let mut add = |x: &Setting| {
            for (lo, hi) in self.ranges() {
                if lo <= b && hi >= a {
                    v.push((x.clone(), lo, hi));
                }
            }
        };
        add(s);
        if !s.changes_config() && !s.values.is_empty() {
            add(&Setting::defaults());
        }
        v
    }

    fn config(&self, s: &Setting, a: u64, _b: u64) -> Result<ExperimentConfig> {
        let mut t = self.file.base_table.0.clone();
        deep_merge(&mut t, s.table(&self.file.base_config));
        let cfg = ExperimentConfig::from_table(t, &format!("study setting {}", s.id()))?;
        let mut fixed = self.fixed.clone();
        fixed.push((
            "evaluation.seed".to_string(),
            toml::Value::Integer(self.stage_of(a).evaluation_seed as i64),
        ));
        cfg.with_overrides(&fixed, "the study's stage")
    }

    fn bootstrap(&self, _s: &Setting, a: u64, _b: u64) -> Result<(usize, u64)> {
        Ok((self.plan.experiments, self.stage_of(a).bootstrap_seed))
    }

    fn intervals(&self, _s: &Setting, a: u64, _b: u64) -> Option<(usize, usize, u64)> {
        Some((
            self.plan.resamples,
            self.plan.interval_experiments,
            self.stage_of(a).bootstrap_seed,
        ))
    }
}

/// Runs (or resumes) a search study in `out`: each stage's unfinished sweeps are given to
/// `exec` (a Slurm executor submits them all, then waits), then judged; returns what the
/// report shows.
pub fn run_search(
    study: &SearchStudy,
    out: &Path,
    exec: &mut Execute<'_>,
) -> Result<SearchResults> {
    let p = &study.plan;
    let mut cache = Cache::default();
    let origin = study.origin();
    let default = Setting::defaults();
    let stages = p.rungs.len() + 2;
    let r0 = &p.rungs[0];
    let first = study.first_rung();
    let paper_alone: Vec<Setting> = study
        .alone()
        .into_iter()
        .filter(|(c, _)| !c.calibratable())
        .map(|(_, s)| s)
        .collect();
    check_layout(study, out)?;
    exec.progress(&format!(
        "random-two: `envs generate --seed {}` (detour {:.2}x, the first from seed {} at >= {}x)",
        study.layout, study.layout_detour, p.random_two.from, p.random_two.min_detour
    ));
    exec.progress(&format!(
        "stage 1 of {stages}: rung 0 ({} settings) and the screen ({} [paper] values alone) on seeds {}..{}",
        first.len(),
        paper_alone.len(),
        r0.from,
        r0.to
    ));
    let mut runs: Vec<(Setting, u64, u64)> = vec![(default.clone(), r0.from, r0.to)];
    runs.extend(
        first
            .iter()
            .chain(&paper_alone)
            .map(|s| (s.clone(), r0.from, r0.to)),
    );
    study.stage(out, &runs, &mut cache, exec)?;

    let judge = |cache: &mut Cache, s: &Setting, a: u64, b: u64| cache.world(study, out, s, a, b);
    let mut screen = Vec::new();
    // Each value alone that rung 0 ran (every one but in `--quick`), then the [paper] ones.
    let alone: Vec<Setting> = study
        .alone()
        .into_iter()
        .map(|x| x.1)
        .filter(|s| first.contains(s) || paper_alone.contains(s))
        .collect();
    for s in [&default, &origin].into_iter().chain(&alone) {
        screen.push(Judged {
            stage: "screen".into(),
            world: judge(&mut cache, s, r0.from, r0.to)?,
            kept: false,
        });
    }

    let (alive, rungs) = halving(study, out, exec, &mut cache, first, stages)?;

    let sel = &p.selection;
    exec.progress(&format!(
        "stage {} of {stages}: selection: {} settings on seeds {}",
        stages - 1,
        alive.len(),
        sel.label()
    ));
    let runs: Vec<(Setting, u64, u64)> = alive
        .iter()
        .map(|s| (s.clone(), sel.from, sel.to))
        .collect();
    study.stage(out, &runs, &mut cache, exec)?;
    let mut selected: Vec<WorldResult> = alive
        .iter()
        .map(|s| judge(&mut cache, s, sel.from, sel.to))
        .collect::<Result<_>>()?;
    selected.sort_by(rank);
    let winner = selected[0].setting.clone();

    let conf = &p.confirmation;
    let mut confirm = vec![default.clone(), origin.clone()];
    if !confirm.contains(&winner) {
        confirm.push(winner.clone());
    }
    exec.progress(&format!(
        "stage {stages} of {stages}: confirmation: the default, the origin and the winner ({}) on seeds {}",
        winner.id(),
        conf.label()
    ));
    let confirmation = run_confirmation(study, out, exec, &mut cache, &confirm, &winner)?;
    let w = |s: &Setting| {
        confirmation
            .iter()
            .find(|j| &j.world.setting == s)
            .map(|j| &j.world)
            .expect("confirmed")
    };
    let (adopted, why) = adoption(w(&default), w(&winner));
    Ok(SearchResults {
        study: study.clone(),
        screen,
        rungs,
        selection: selected
            .into_iter()
            .enumerate()
            .map(|(i, w)| Judged {
                stage: "selection".into(),
                world: w,
                kept: i == 0,
            })
            .collect(),
        winner,
        confirmation,
        adopted,
        adoption: why,
        runs: cache.runs.values().map(Vec::len).sum(),
        robot_steps: cache.robot_steps.values().sum(),
        wall_s: cache.wall.values().sum(),
    })
}

/// Successive halving: rung k (k > 0: its seeds run first) ranks the settings `first`
/// rung 0 started with, as the rungs before kept them, on all their search seeds so far, and
/// keeps the best (`keep`); returns the settings the last rung kept, and every rung judged.
fn halving(
    study: &SearchStudy,
    out: &Path,
    exec: &mut Execute<'_>,
    cache: &mut Cache,
    first: Vec<Setting>,
    stages: usize,
) -> Result<(Vec<Setting>, Vec<Vec<Judged>>)> {
    let p = &study.plan;
    let mut alive = first;
    let mut rungs: Vec<Vec<Judged>> = Vec::new();
    for (k, rung) in p.rungs.iter().enumerate() {
        if k > 0 {
            exec.progress(&format!(
                "stage {} of {stages}: rung {k}: {} settings on seeds {}..{}",
                k + 1,
                alive.len(),
                rung.from,
                rung.to
            ));
            let runs: Vec<(Setting, u64, u64)> = alive
                .iter()
                .map(|s| (s.clone(), rung.from, rung.to))
                .collect();
            study.stage(out, &runs, cache, exec)?;
        }
        let mut judged: Vec<WorldResult> = alive
            .iter()
            .map(|s| cache.world(study, out, s, p.search.from, rung.to))
            .collect::<Result<_>>()?;
        judged.sort_by(rank);
        let keep = rung_keep(rung, judged.len());
        alive = judged
            .iter()
            .take(keep)
            .map(|w| w.setting.clone())
            .collect();
        rungs.push(
            judged
                .into_iter()
                .enumerate()
                .map(|(i, w)| Judged {
                    stage: format!("rung {k}"),
                    world: w,
                    kept: i < keep,
                })
                .collect(),
        );
    }
    Ok((alive, rungs))
}
/// The confirmation: the settings `confirm` (the default, the origin, the winner) run and
/// judged on the confirmation seeds; the winner's is marked kept.
fn run_confirmation(
    study: &SearchStudy,
    out: &Path,
    exec: &mut Execute<'_>,
    cache: &mut Cache,
    confirm: &[Setting],
    winner: &Setting,
) -> Result<Vec<Judged>> {
    let conf = &study.plan.confirmation;
    let runs: Vec<(Setting, u64, u64)> = confirm
        .iter()
        .map(|s| (s.clone(), conf.from, conf.to))
        .collect();
    study.stage(out, &runs, cache, exec)?;
    confirm
        .iter()
        .map(|s| {
            Ok(Judged {
                stage: "confirmation".into(),
                world: cache.world(study, out, s, conf.from, conf.to)?,
                kept: s == winner,
            })
        })
        .collect()
}

/// The layout the plan's rule picked is kept in `DIR/layout.toml`; a binary whose shortest
/// path search picks another (its geometry changed) would continue a different study in the
/// same folder, so it is refused with one line.
fn check_layout(study: &SearchStudy, out: &Path) -> Result<()> {
    let path = out.join("layout.toml");
    let text = format!(
        "# random-two's layout by the plan's rule, as resolved when this study started.\nrandom_two_layout = {}\n",
        study.layout
    );
    match std::fs::read_to_string(&path) {
        Ok(old) => {
            let seed = old
                .parse::<toml::Table>()
                .ok()
                .and_then(|t| t.get("random_two_layout").and_then(toml::Value::as_integer));
            if seed != Some(study.layout as i64) {
                return Err(Error::input(format!(
                    "{}: this study's random-two is `envs generate --seed {}`, but this binary's layout rule picks seed {}; continue it with the binary that started it",
                    path.display(),
                    seed.map_or("?".to_string(), |s| s.to_string()),
                    study.layout
                )));
            }
            Ok(())
        }
        Err(_) => crate::experiment::fsutil::write_atomic(&path, text.as_bytes()),
    }
}

/// Settings a rung keeps of `n` ranked.
fn rung_keep(r: &Rung, n: usize) -> usize {
    r.keep.min(n).max(1)
}

/// What an [`Intervals`] says of claim `k`, for reports: `"[12%, 40%]"`.
pub fn interval_label(i: &Option<Intervals>, k: usize) -> String {
    match i.and_then(|i| i[k]) {
        Some((lo, hi)) => format!("[{:.0}%, {:.0}%]", 100.0 * lo, 100.0 * hi),
        None => "-".into(),
    }
}

#[cfg(test)]
mod tests;
