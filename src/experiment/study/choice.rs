//! The world choices a study varies ([`Choice`], with [`choices`] naming every one the code
//! knows how to apply) and a world setting ([`Setting`]: some choices at non-default values,
//! turned into the configuration keys a `--config` file would hold). Shared by both study
//! designs (`v1`, `search`), so a setting id names the same world in either.

use crate::error::{Error, Result};
use crate::experiment::claims::RANDOM_TWO;
use crate::experiment::config::{load_environment, ExperimentConfig};
use crate::experiment::sweep::{Cell, Layout, Sweep};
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
    /// `[chosen]` or `[paper]` (a `[paper]` value is screened but never calibrated).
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

/// `over` merged into `into`, tables key by key, every other value replaced.
pub fn deep_merge(into: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (into.get_mut(&k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => deep_merge(a, b),
            (_, v) => {
                into.insert(k, v);
            }
        }
    }
}

/// random-two as `envs generate --seed seed` makes it in `cfg`'s colony.
pub fn random_two_layout(seed: u64, cfg: &ExperimentConfig) -> Result<Environment> {
    Environment::generate(
        RANDOM_TWO,
        cfg.trial.environment_blocks,
        &cfg.colony,
        &cfg.robot,
        Stream::new(seed, Purpose::Environment),
    )
    .map_err(Error::input)
}

/// The environments a setting's own sweep runs: all seven of the paper's experiment when it
/// changes the configuration (random-two in its layout), else only random-two in its layout
/// (the other six are the defaults' runs).
pub fn environments(s: &Setting, cfg: &ExperimentConfig) -> Result<Vec<Environment>> {
    if !s.changes_config() {
        if let Some(seed) = s.layout() {
            return Ok(vec![random_two_layout(seed, cfg)?]);
        }
    }
    cfg.paper_experiment
        .environments
        .iter()
        .map(|n| match (n.as_str(), s.layout()) {
            (RANDOM_TWO, Some(seed)) => random_two_layout(seed, cfg),
            _ => load_environment(n, cfg),
        })
        .collect()
}

/// The sweep folder of setting `s` in configuration `cfg` over seeds `a..=b`: one cell,
/// [`environments`], those seeds.
pub fn sweep(s: &Setting, cfg: ExperimentConfig, a: u64, b: u64) -> Result<Sweep> {
    let envs = environments(s, &cfg)?;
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
