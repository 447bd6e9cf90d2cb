//! A study's plan file (`assets/studies/v1.toml`, `assets/studies/v2.toml`, or a user's).
//!
//! The plan is the study's pre-registration: it fixes the base world, the choices and the
//! values tried, the seeds of every stage, the evaluation and bootstrap seeds, the search and
//! its budget, and the selection and adoption rules, so nothing a result could suggest is
//! decided after a run. It is read here once, with every check, before anything is written;
//! its exact text is kept in the study folder (`plan.toml`) and identified by its SHA-256.
//!
//! Every key is checked: an unknown key, a value of another type, an unknown choice or a
//! value a choice does not take is one line naming the file, the table and the key.

use std::path::Path;

use sha2::{Digest, Sha256};

use super::choice::{choices, Choice, Value};
use crate::error::{Error, Result};
use crate::experiment::config::{is_file_arg, kind, toml_message, user_table, ExperimentConfig};
use crate::experiment::sweep::parse_seeds;

/// The plans shipped with hexevo (`hexevo study v2` reads `assets/studies/v2.toml` from any
/// folder).
pub const SHIPPED_PLANS: [(&str, &str); 2] = [
    ("v1", include_str!("../../../assets/studies/v1.toml")),
    ("v2", include_str!("../../../assets/studies/v2.toml")),
];

/// A plan as read from its file.
#[derive(Clone, Debug)]
pub struct PlanFile {
    /// Where it came from, for messages (`assets/studies/v2.toml`).
    pub origin: String,
    /// Its exact text (kept in the study folder).
    pub text: String,
    /// SHA-256 of `text`, lower-case hex.
    pub sha256: String,
    /// `name`.
    pub name: String,
    /// `base`: the base world (`shipped`, a shipped world such as `original`, or a file).
    pub base: String,
    /// The base world's keys (empty for `shipped`) and their origin.
    pub base_table: (toml::Table, Option<String>),
    /// The base world, resolved.
    pub base_config: ExperimentConfig,
    /// The design and its stages.
    pub design: Design,
}

/// What a study does, by `design`.
#[derive(Clone, Debug)]
pub enum Design {
    /// The first study's stages (`design = "v1"`).
    V1(V1Plan),
    /// A joint search, a selection and a confirmation (`design = "search"`).
    Search(SearchPlan),
}

/// `design = "v1"`: the first study (see [`super::v1`]).
#[derive(Clone, Debug)]
pub struct V1Plan {
    /// Seeds per environment of the defaults and the calibrated world (N; the screen and
    /// the grid use 1..N/2).
    pub seeds: u64,
    /// First seed of the confirmation (its seeds are `fresh_from..fresh_from + N - 1`).
    pub fresh_from: u64,
    /// Bootstrap experiments per probability.
    pub experiments: usize,
    /// Choices that span the grid.
    pub grid_choices: usize,
    /// Settings extended to N seeds before the calibrated world is chosen.
    pub candidates: usize,
    /// The choices screened, with their values (the default left out), in [`choices`] order.
    pub choices: Vec<Choice>,
}

/// A range of seeds with the evaluation and bootstrap seeds of the stage that uses it.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// First seed.
    pub from: u64,
    /// Last seed (included).
    pub to: u64,
    /// `evaluation.seed` of this stage's runs: their fresh trials (reports' success rates).
    pub evaluation_seed: u64,
    /// Keys this stage's bootstrap draws.
    pub bootstrap_seed: u64,
}

impl Stage {
    /// Its seeds.
    pub fn seeds(&self) -> std::ops::RangeInclusive<u64> {
        self.from..=self.to
    }
    /// How many.
    pub fn len(&self) -> u64 {
        self.to - self.from + 1
    }
    /// Never empty (a plan's ranges are checked); here for clippy's `len` rule.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// `"1..4"`.
    pub fn label(&self) -> String {
        format!("{}..{}", self.from, self.to)
    }
}

/// One rung of successive halving.
#[derive(Clone, Debug, PartialEq)]
pub struct Rung {
    /// The seeds this rung adds (a setting is ranked on all its search seeds so far).
    pub from: u64,
    /// Last seed added (included).
    pub to: u64,
    /// Settings kept for the next rung (after the last: for the selection).
    pub keep: usize,
}

/// random-two's layout by a rule fixed before any run.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutRule {
    /// The first `envs generate` seed, from `from` on, whose shortest footprint path from
    /// the start area to the goal is at least this many times the straight line.
    pub min_detour: f64,
    /// The first seed tried.
    pub from: u64,
}

/// `design = "search"`.
#[derive(Clone, Debug)]
pub struct SearchPlan {
    /// Bootstrap experiments per probability.
    pub experiments: usize,
    /// Resamples of each environment's seeds for a probability's interval.
    pub resamples: usize,
    /// Bootstrap experiments per resample.
    pub interval_experiments: usize,
    /// random-two's layout in every searched world.
    pub random_two: LayoutRule,
    /// Every choice of the plan with all its values (the default included), in [`choices`]
    /// order. `[paper]` choices are screened alone, never searched.
    pub choices: Vec<Choice>,
    /// The screen: each value of each choice alone, on these seeds.
    pub screen: Stage,
    /// Keys the draw of the random joint settings.
    pub search_seed: u64,
    /// Settings of the first rung (the origin, each `[chosen]` value alone, then random joint
    /// settings).
    pub settings: usize,
    /// Successive halving's rungs.
    pub rungs: Vec<Rung>,
    /// Evaluation and bootstrap seeds of the search (its seeds are the rungs').
    pub search: Stage,
    /// The selection: the last rung's settings on fresh seeds; the best is the winner.
    pub selection: Stage,
    /// The confirmation: the default, the origin and the winner on fresh seeds.
    pub confirmation: Stage,
}

/// Reads a plan: a file, or a shipped plan's name (`v1`, `v2`).
pub fn load(arg: &Path) -> Result<PlanFile> {
    let name = arg.to_string_lossy();
    let (text, origin) = if !arg.exists() && !is_file_arg(&name) {
        let (_, text) = SHIPPED_PLANS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| {
                Error::input(format!(
                    "{name}: no such plan file, and not a shipped plan (expected one of {}, or a .toml file)",
                    SHIPPED_PLANS.iter().map(|p| p.0).collect::<Vec<_>>().join(", ")
                ))
            })?;
        (text.to_string(), format!("assets/studies/{name}.toml"))
    } else {
        let text = std::fs::read_to_string(arg)
            .map_err(|e| Error::input(format!("{}: cannot read the plan: {e}", arg.display())))?;
        (text, arg.display().to_string())
    };
    parse(&text, &origin)
}

/// SHA-256 of a text, lower-case hex.
pub fn sha256(text: &str) -> String {
    let d = Sha256::digest(text.as_bytes());
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// A table's keys taken one by one, so that whatever is left is an unknown key.
struct Fields<'a> {
    origin: &'a str,
    table: String,
    t: toml::Table,
}

impl<'a> Fields<'a> {
    fn new(origin: &'a str, table: &str, t: toml::Table) -> Self {
        Self {
            origin,
            table: table.to_string(),
            t,
        }
    }

    fn place(&self, key: &str) -> String {
        if self.table.is_empty() {
            format!("{}: `{key}`", self.origin)
        } else {
            format!("{}: [{}] `{key}`", self.origin, self.table)
        }
    }

    fn err(&self, key: &str, what: impl std::fmt::Display) -> Error {
        Error::input(format!("{} {what}", self.place(key)))
    }

    fn take(&mut self, key: &str) -> Option<toml::Value> {
        self.t.remove(key)
    }

    fn need(&mut self, key: &str, expected: &str) -> Result<toml::Value> {
        self.take(key)
            .ok_or_else(|| self.err(key, format!("is missing: expected {expected}")))
    }

    fn string(&mut self, key: &str) -> Result<String> {
        match self.need(key, "a string")? {
            toml::Value::String(s) => Ok(s),
            v => Err(self.err(key, format!("is {}, expected a string", kind(&v)))),
        }
    }

    fn uint(&mut self, key: &str, min: u64, max: u64) -> Result<u64> {
        let what = format!("an integer in {min}..={max}");
        match self.need(key, &what)? {
            toml::Value::Integer(i) if i >= 0 && (min..=max).contains(&(i as u64)) => Ok(i as u64),
            toml::Value::Integer(i) => Err(self.err(key, format!("= {i}: expected {what}"))),
            v => Err(self.err(key, format!("is {}, expected {what}", kind(&v)))),
        }
    }

    fn number(&mut self, key: &str, min: f64, max: f64) -> Result<f64> {
        let what = format!("a number in [{min}, {max}]");
        let x = match self.need(key, &what)? {
            toml::Value::Integer(i) => i as f64,
            toml::Value::Float(f) => f,
            v => return Err(self.err(key, format!("is {}, expected {what}", kind(&v)))),
        };
        if (min..=max).contains(&x) {
            Ok(x)
        } else {
            Err(self.err(key, format!("= {x}: expected {what}")))
        }
    }

    fn table(&mut self, key: &str) -> Result<Fields<'a>> {
        match self.need(key, "a table")? {
            toml::Value::Table(t) => Ok(Fields::new(self.origin, key, t)),
            v => Err(self.err(key, format!("is {}, expected a table [{key}]", kind(&v)))),
        }
    }

    /// A seed range `"A..B"`.
    fn range(&mut self, key: &str) -> Result<(u64, u64)> {
        let v = self.need(key, "a range \"A..B\"")?;
        let origin = self.place(key);
        let s = match &v {
            toml::Value::String(_) => parse_seeds(&v, &origin)?,
            other => {
                return Err(self.err(
                    key,
                    format!("is {}, expected a range \"A..B\"", kind(other)),
                ))
            }
        };
        Ok((s[0], s[s.len() - 1]))
    }

    fn stage(&mut self, key: &str) -> Result<Stage> {
        let mut t = self.table(key)?;
        let (from, to) = t.range("seeds")?;
        let evaluation_seed = t.uint("evaluation_seed", 0, u64::MAX >> 1)?;
        let bootstrap_seed = t.uint("bootstrap_seed", 0, u64::MAX >> 1)?;
        t.done()?;
        Ok(Stage {
            from,
            to,
            evaluation_seed,
            bootstrap_seed,
        })
    }

    /// Fails on the first key not taken.
    fn done(self) -> Result<()> {
        match self.t.keys().next() {
            None => Ok(()),
            Some(k) => Err(self.err(k, "is not a key of a plan here; see assets/studies/v2.toml")),
        }
    }
}

/// Parses a plan's text (`origin` names it in messages).
pub fn parse(text: &str, origin: &str) -> Result<PlanFile> {
    let table: toml::Table = text
        .parse()
        .map_err(|e| Error::input(toml_message(origin, text, &e)))?;
    let mut f = Fields::new(origin, "", table);
    let name = f.string("name")?;
    let design = f.string("design")?;
    let base = f.string("base")?;
    let base_table = if base == "shipped" {
        (toml::Table::new(), None)
    } else {
        let (t, o) =
            user_table(Path::new(&base)).map_err(|e| f.err("base", format!("= {base:?}: {e}")))?;
        (t, Some(o))
    };
    let base_config = ExperimentConfig::from_table(
        base_table.0.clone(),
        base_table.1.as_deref().unwrap_or("assets/experiment.toml"),
    )?;
    let known = choices(&base_config);
    let mut ct = f.table("choices")?;
    let mut picked: Vec<Choice> = Vec::new();
    for c in &known {
        let Some(v) = ct.take(c.key) else { continue };
        let toml::Value::Array(items) = v else {
            return Err(ct.err(c.key, format!("is {}, expected a list of values", kind(&v))));
        };
        if items.is_empty() {
            return Err(ct.err(c.key, "= []: expected at least one value"));
        }
        let mut values = Vec::new();
        for it in &items {
            let v = choice_value(c, it).map_err(|why| ct.err(c.key, why))?;
            if values.contains(&v) {
                return Err(ct.err(c.key, format!("lists {v} twice")));
            }
            values.push(v);
        }
        picked.push(Choice {
            values,
            ..c.clone()
        });
    }
    if let Some(k) = ct.t.keys().next() {
        return Err(ct.err(
            k,
            format!(
                "is not a choice hexevo knows; expected some of {}",
                known.iter().map(|c| c.key).collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    let design = match design.as_str() {
        "v1" => {
            let seeds = f.uint("seeds", 5, 1000)?;
            let fresh_from = f.uint("fresh_from", 1, u64::MAX >> 2)?;
            let experiments = f.uint("experiments", 1, 1_000_000)? as usize;
            let grid_choices = f.uint("grid_choices", 1, 4)? as usize;
            let candidates = f.uint("candidates", 1, 100)? as usize;
            for c in &mut picked {
                c.values.retain(|v| *v != c.default);
            }
            Design::V1(V1Plan {
                seeds,
                fresh_from,
                experiments,
                grid_choices,
                candidates,
                choices: picked,
            })
        }
        "search" => Design::Search(search_plan(&mut f, picked)?),
        other => {
            return Err(f.err(
                "design",
                format!("= {other:?}: expected \"search\" or \"v1\""),
            ))
        }
    };
    f.done()?;
    Ok(PlanFile {
        origin: origin.to_string(),
        sha256: sha256(text),
        text: text.to_string(),
        name,
        base,
        base_table,
        base_config,
        design,
    })
}

/// A value of choice `c` from the plan.
fn choice_value(c: &Choice, v: &toml::Value) -> std::result::Result<Value, String> {
    match (c.default, v) {
        (Value::Num(_), toml::Value::Integer(i)) => Ok(Value::Num(*i as f64)),
        (Value::Num(_), toml::Value::Float(x)) if x.is_finite() => Ok(Value::Num(*x)),
        (Value::Word(_), toml::Value::String(s)) => {
            let words: &[&'static str] = match c.key {
                "elite" => &["reevaluate", "keep"],
                "fitness" => &["mean", "min"],
                _ => &[],
            };
            words
                .iter()
                .find(|w| **w == s.as_str())
                .map(|w| Value::Word(w))
                .ok_or_else(|| format!("has {s:?}: expected one of {}", words.join(", ")))
        }
        (Value::Num(_), other) => Err(format!("has {}, expected numbers", kind(other))),
        (Value::Word(_), other) => Err(format!("has {}, expected words", kind(other))),
    }
}

/// The `search` design's plan: its keys, tables and stages, each checked in the file's
/// order, so the first bad key is the one a message names.
fn search_plan(f: &mut Fields<'_>, picked: Vec<Choice>) -> Result<SearchPlan> {
    let experiments = f.uint("experiments", 1, 1_000_000)? as usize;
    let resamples = f.uint("resamples", 1, 100_000)? as usize;
    let interval_experiments = f.uint("interval_experiments", 1, 1_000_000)? as usize;
    let random_two = random_two_rule(f)?;
    check_choices(f, &picked)?;
    let screen = f.stage("screen")?;
    let (search_seed, settings, rungs, search) = search_table(f)?;
    if (screen.from, screen.to) != (rungs[0].from, rungs[0].to)
        || screen.evaluation_seed != search.evaluation_seed
    {
        return Err(f.err(
            "screen",
            "must have the first rung's seeds and the search's evaluation_seed (its [chosen] settings are the first rung's)",
        ));
    }
    let selection = f.stage("selection")?;
    let confirmation = f.stage("confirmation")?;
    check_stages(f, &search, &selection, &confirmation)?;
    check_rules(f)?;
    Ok(SearchPlan {
        experiments,
        resamples,
        interval_experiments,
        random_two,
        choices: picked,
        screen,
        search_seed,
        settings,
        rungs,
        search,
        selection,
        confirmation,
    })
}

/// `[random_two]`: the rule that picks random-two's layout.
fn random_two_rule(f: &mut Fields<'_>) -> Result<LayoutRule> {
    let mut r2 = f.table("random_two")?;
    let rule = LayoutRule {
        min_detour: r2.number("min_detour", 1.0, 10.0)?,
        from: r2.uint("from", 0, u64::MAX >> 2)?,
    };
    r2.done()?;
    Ok(rule)
}

/// A search's choices: no random-two layout, every default in, at least one [chosen].
fn check_choices(f: &Fields<'_>, picked: &[Choice]) -> Result<()> {
    for c in picked {
        if c.key == "random_two_layout" {
            return Err(f.err(
                "choices",
                "lists random_two_layout: in a search, [random_two] sets random-two's layout by its rule",
            ));
        }
        if !c.values.contains(&c.default) {
            return Err(f.err(
                "choices",
                format!(
                    "`{}` leaves out its default {}: a search's grid holds every default (the origin)",
                    c.key, c.default
                ),
            ));
        }
        if c.values.len() < 2 {
            return Err(f.err(
                "choices",
                format!(
                    "`{}` has only its default: expected at least one other value",
                    c.key
                ),
            ));
        }
    }
    if !picked.iter().any(Choice::calibratable) {
        return Err(f.err("choices", "has no [chosen] choice: nothing to search"));
    }
    Ok(())
}

/// `[search]`: its method, seed, settings, rungs, and the search's own stage.
fn search_table(f: &mut Fields<'_>) -> Result<(u64, usize, Vec<Rung>, Stage)> {
    let mut s = f.table("search")?;
    let method = s.string("method")?;
    if method != "successive-halving" {
        return Err(s.err(
            "method",
            format!("= {method:?}: expected \"successive-halving\""),
        ));
    }
    let search_seed = s.uint("seed", 0, u64::MAX >> 1)?;
    let settings = s.uint("settings", 2, 10_000)? as usize;
    let rungs_v = s.need("rungs", "a list of { seeds = \"A..B\", keep = K }")?;
    let toml::Value::Array(items) = rungs_v else {
        return Err(s.err("rungs", "expected a list of { seeds = \"A..B\", keep = K }"));
    };
    let rungs = rungs(&mut s, items, settings)?;
    if rungs.is_empty() {
        return Err(s.err("rungs", "= []: expected at least one rung"));
    }
    let search = Stage {
        from: rungs[0].from,
        to: rungs[rungs.len() - 1].to,
        evaluation_seed: s.uint("evaluation_seed", 0, u64::MAX >> 1)?,
        bootstrap_seed: s.uint("bootstrap_seed", 0, u64::MAX >> 1)?,
    };
    s.done()?;
    Ok((search_seed, settings, rungs, search))
}

/// `search.rungs`: each rung adds the next seeds and keeps at most what it ranks.
fn rungs(s: &mut Fields<'_>, items: Vec<toml::Value>, settings: usize) -> Result<Vec<Rung>> {
    let mut rungs = Vec::new();
    let mut last_keep = settings;
    for (i, it) in items.into_iter().enumerate() {
        let toml::Value::Table(t) = it else {
            return Err(s.err(
                "rungs",
                format!("entry {i} is not a table {{ seeds, keep }}"),
            ));
        };
        let mut r = Fields::new(s.origin, &format!("search.rungs[{i}]"), t);
        let (from, to) = r.range("seeds")?;
        let keep = r.uint("keep", 1, 10_000)? as usize;
        r.done()?;
        if keep > last_keep {
            return Err(s.err(
                "rungs",
                format!("entry {i} keeps {keep}, more than the {last_keep} settings it ranks"),
            ));
        }
        if let Some(prev) = rungs.last() {
            let prev: &Rung = prev;
            if from != prev.to + 1 {
                return Err(s.err(
                    "rungs",
                    format!("entry {i}'s seeds start at {from}: expected {} (each rung adds the next seeds)", prev.to + 1),
                ));
            }
        }
        last_keep = keep;
        rungs.push(Rung { from, to, keep });
    }
    Ok(rungs)
}

/// The stages' seeds are disjoint, and each stage has its own evaluation and bootstrap seeds.
fn check_stages(
    f: &Fields<'_>,
    search: &Stage,
    selection: &Stage,
    confirmation: &Stage,
) -> Result<()> {
    // Disjoint seeds: no later stage sees a seed an earlier stage chose on.
    let ranges = [
        ("search", search),
        ("selection", selection),
        ("confirmation", confirmation),
    ];
    for (i, (a, x)) in ranges.iter().enumerate() {
        for (b, y) in &ranges[i + 1..] {
            if x.from <= y.to && y.from <= x.to {
                return Err(f.err(
                    b,
                    format!(
                        "seeds {} overlap the {a}'s {}: expected disjoint seed ranges",
                        y.label(),
                        x.label()
                    ),
                ));
            }
        }
    }
    if selection.evaluation_seed == search.evaluation_seed
        || confirmation.evaluation_seed == search.evaluation_seed
        || confirmation.evaluation_seed == selection.evaluation_seed
    {
        return Err(f.err("confirmation", "evaluation_seed: expected a different evaluation seed in each of search, selection and confirmation"));
    }
    if confirmation.bootstrap_seed == selection.bootstrap_seed
        || confirmation.bootstrap_seed == search.bootstrap_seed
    {
        return Err(f.err(
            "confirmation",
            "bootstrap_seed: expected fresh bootstrap draws (a seed no other stage uses)",
        ));
    }
    Ok(())
}

/// `[adoption]`'s rule and the objective: the only ones hexevo knows.
fn check_rules(f: &mut Fields<'_>) -> Result<()> {
    let mut ad = f.table("adoption")?;
    let rule = ad.string("rule")?;
    if rule != "more-claims-above-default" {
        return Err(ad.err(
            "rule",
            format!("= {rule:?}: expected \"more-claims-above-default\""),
        ));
    }
    ad.done()?;
    let mut ob = f.string("objective")?;
    if ob != "claims-then-sum" {
        ob = format!("= {ob:?}: expected \"claims-then-sum\"");
        return Err(f.err("objective", ob));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_plans_parse() {
        for (name, _) in SHIPPED_PLANS {
            let p = load(Path::new(name)).unwrap();
            assert_eq!(p.name, name);
            assert_eq!(p.sha256.len(), 64);
        }
        let Design::Search(s) = load(Path::new("v2")).unwrap().design else {
            panic!("v2 is a search")
        };
        assert!(s.settings >= 40, "the issue asks for >= 40 settings");
        assert!(
            s.confirmation.len() >= 40,
            ">= 40 fresh seeds per environment"
        );
    }

    #[test]
    fn a_bad_plan_is_one_line_naming_the_key() {
        let v2 = SHIPPED_PLANS[1].1;
        let err = |text: &str| parse(text, "p.toml").unwrap_err().to_string();
        let e = err(&v2.replace("experiments = 2000", "experiments = 2000\ncolour = 1"));
        assert!(e.contains("p.toml: `colour` is not a key"), "{e}");
        let e = err(&v2.replace(
            "elite = [\"reevaluate\", \"keep\"]",
            "elite = [\"reevaluate\", \"best\"]",
        ));
        assert!(e.contains("[choices] `elite` has \"best\""), "{e}");
        let e = err(&v2.replace("[choices]", "[choices]\nbogus = [1]"));
        assert!(e.contains("`bogus` is not a choice hexevo knows"), "{e}");
        let e = err(&v2.replace("seeds = \"301..340\"", "seeds = \"201..240\""));
        assert!(e.contains("overlap"), "{e}");
        assert!(!e.contains('\n'));
    }

    #[test]
    fn the_hash_is_sha256() {
        assert_eq!(
            sha256("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
