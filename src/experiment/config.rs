//! Experiment configuration: the shipped `assets/experiment.toml`, merged with a user's file.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::ga::{FitnessParams, GaParams};
use crate::sim::env::EnvError;
use crate::sim::gait::Gait;
use crate::sim::params::{ColonyParams, NoiseProfile, RobotParams, SensorParams};
use crate::sim::{Environment, GaitTable, World};

/// The shipped experiment configuration.
pub const DEFAULT_EXPERIMENT: &str = include_str!("../../assets/experiment.toml");
/// The shipped gait table.
pub const DEFAULT_GAITS: &str = include_str!("../../assets/gaits.toml");

/// The shipped environments, by name.
pub const SHIPPED_ENVIRONMENTS: [(&str, &str); 8] = [
    (
        "central-mountain",
        include_str!("../../assets/environments/central-mountain.toml"),
    ),
    (
        "single-left-ridge",
        include_str!("../../assets/environments/single-left-ridge.toml"),
    ),
    (
        "single-right-ridge",
        include_str!("../../assets/environments/single-right-ridge.toml"),
    ),
    (
        "double-ridge",
        include_str!("../../assets/environments/double-ridge.toml"),
    ),
    (
        "random-one",
        include_str!("../../assets/environments/random-one.toml"),
    ),
    (
        "random-two",
        include_str!("../../assets/environments/random-two.toml"),
    ),
    (
        "random-three",
        include_str!("../../assets/environments/random-three.toml"),
    ),
    ("open", include_str!("../../assets/environments/open.toml")),
];

/// The shipped worlds, by name (`--config NAME`): settings of the choices the paper does not
/// publish, merged over the shipped configuration like a user's file.
pub const SHIPPED_WORLDS: [(&str, &str); 2] = [
    (
        "calibrated",
        include_str!("../../assets/profiles/calibrated.toml"),
    ),
    (
        "original",
        include_str!("../../assets/profiles/original.toml"),
    ),
];

/// The table of a `--config FILE|NAME` (a file, or a shipped world's text) and its name
/// for messages, not yet merged.
pub fn user_table(p: &Path) -> Result<(toml::Table, String)> {
    if !p.exists() && !is_file_arg(&p.to_string_lossy()) {
        let name = p.to_string_lossy();
        let (_, text) = SHIPPED_WORLDS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| {
                Error::input(format!(
                    "--config {name}: no such file, and not a shipped world (expected one of {}, or a .toml file)",
                    SHIPPED_WORLDS.iter().map(|w| w.0).collect::<Vec<_>>().join(", ")
                ))
            })?;
        let origin = format!("assets/profiles/{name}.toml");
        return Ok((parse_table(text, &origin)?, origin));
    }
    let text = std::fs::read_to_string(p)
        .map_err(|e| Error::input(format!("{}: cannot read config file: {e}", p.display())))?;
    let origin = p.display().to_string();
    Ok((parse_table(&text, &origin)?, origin))
}

/// Trial settings of training.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialParams {
    /// Trials per individual.
    pub trials: u32,
    /// Blocks in an environment made by `envs generate`.
    pub environment_blocks: usize,
}

/// Fresh-trial evaluation for reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationParams {
    /// Seed of fresh trials.
    pub seed: u64,
    /// Fresh trials per design.
    pub trials: u32,
    /// Success rate at which a run counts as converged.
    pub converged_success_rate: f64,
    /// Success rate at which a design counts as working in the reality-gap world or in
    /// another environment.
    pub transfer_success_rate: f64,
}

/// The reduced `paper --quick` workload.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuickParams {
    /// Environments.
    pub environments: Vec<String>,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// Generations per run.
    pub generations: u32,
    /// Population.
    pub population: usize,
    /// Fresh trials per evaluation.
    pub trials: u32,
}

/// The paper's experiment plan (Section IV and V).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperParams {
    /// Environments, in report order.
    pub environments: Vec<String>,
    /// Seeds of the runs per environment.
    pub seeds: Vec<u64>,
    /// Profile of the Section V stand-in.
    pub transfer_profile: String,
    /// The `--quick` plan.
    pub quick: QuickParams,
}

/// A whole experiment configuration (see `assets/experiment.toml` for each value's tag).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentConfig {
    /// Run seed.
    pub seed: u64,
    /// Noise profile used for training.
    pub profile: String,
    /// Colony.
    pub colony: ColonyParams,
    /// Robot.
    pub robot: RobotParams,
    /// Sensors.
    pub sensors: SensorParams,
    /// Trials.
    pub trial: TrialParams,
    /// Fitness.
    pub fitness: FitnessParams,
    /// GA.
    pub ga: GaParams,
    /// Fresh-trial evaluation.
    pub evaluation: EvaluationParams,
    /// Noise profiles by name.
    pub profiles: BTreeMap<String, NoiseProfile>,
    /// The paper's experiment plan.
    pub paper_experiment: PaperParams,
    /// The gait table (from `assets/gaits.toml` unless the user's file gives one).
    pub gaits: Vec<Gait>,
}

fn parse_table(text: &str, origin: &str) -> Result<toml::Table> {
    text.parse::<toml::Table>()
        .map_err(|e| Error::input(toml_message(origin, text, &e)))
}

/// A one-line message for a TOML error: `FILE:LINE: what`.
///
/// The toml crate's own rendering spans five lines (a header, the line with a caret, the
/// message); this keeps its message and adds the column and the text it points at, so the
/// one line still says what is wrong where. Two numbers with no comma between them (which
/// the crate reports as "string values must be quoted") get that said plainly.
pub fn toml_message(origin: &str, text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim().replace('\n', " ");
    let Some(span) = e.span() else {
        return format!("{origin}: {msg}");
    };
    let start = span.start.min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line = text[..start].matches('\n').count() + 1;
    let col = text[line_start..start].chars().count() + 1;
    let at = text
        .get(start..span.end.min(text.len()))
        .unwrap_or_default()
        .trim();
    let words: Vec<&str> = at.split_whitespace().collect();
    let numbers = words.len() > 1
        && words.iter().all(|w| {
            w.trim_matches(|c| c == '[' || c == ']')
                .parse::<f64>()
                .is_ok()
        });
    let msg = if numbers {
        format!(
            "missing comma between `{}` and `{}` ({msg})",
            words[0], words[1]
        )
    } else if at.is_empty() || at.contains('\n') || at.chars().count() > 40 {
        msg
    } else {
        format!("{msg} (at `{at}`)")
    };
    format!("{origin}:{line}:{col}: {msg}")
}

/// What a TOML value is, for messages ("expected a number, found a string").
pub(crate) fn kind(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// Keys the shipped configuration leaves out because their default is "absent" (written
/// only when set, so run folders without them keep their config): a user's file or a run's
/// `config.toml` may add them.
const OPTIONAL_KEYS: &[&str] = &["ga.initial_design"];

/// Merges `user` over `base`, rejecting keys the base does not have (except new profiles)
/// and values of another type, with the dotted key path in the message.
fn merge(base: &mut toml::Table, user: toml::Table, path: &str, origin: &str) -> Result<()> {
    for (k, v) in user {
        let key = if path.is_empty() {
            k.clone()
        } else {
            format!("{path}.{k}")
        };
        match base.get_mut(&k) {
            None if path == "profiles" || OPTIONAL_KEYS.contains(&key.as_str()) => {
                base.insert(k, v);
            }
            None => return Err(Error::input(format!("{origin}: unknown key `{key}`"))),
            Some(toml::Value::Table(b)) => match v {
                toml::Value::Table(u) => merge(b, u, &key, origin)?,
                other => {
                    return Err(Error::input(format!(
                        "{origin}: `{key}` is {}, expected a table",
                        kind(&other)
                    )))
                }
            },
            Some(slot) => {
                let v = match (&*slot, v) {
                    (toml::Value::Float(_), toml::Value::Integer(i)) => {
                        toml::Value::Float(i as f64)
                    }
                    (_, v) => v,
                };
                if std::mem::discriminant(&*slot) != std::mem::discriminant(&v) {
                    return Err(Error::input(format!(
                        "{origin}: `{key}` is {}, expected {}",
                        kind(&v),
                        kind(slot)
                    )));
                }
                *slot = v;
            }
        }
    }
    Ok(())
}

impl ExperimentConfig {
    /// The shipped configuration.
    pub fn shipped() -> Self {
        Self::from_user_text(None).expect("the shipped assets/experiment.toml is valid")
    }

    /// Loads the shipped configuration with a user's file merged over it. A name that is not
    /// a file (no `/`, no `.toml`, nothing of that name here) is a shipped world of
    /// [`SHIPPED_WORLDS`] (`--config calibrated`).
    pub fn load(path: Option<&Path>) -> Result<Self> {
        match path {
            None => Self::from_user_text(None),
            Some(p) => {
                let (table, origin) = user_table(p)?;
                Self::from_table(table, &origin)
            }
        }
    }

    /// Parses a complete configuration (a run folder's `config.toml`).
    pub fn from_resolved(text: &str, origin: &str) -> Result<Self> {
        Self::from_user_text(Some((text, origin)))
    }

    fn from_user_text(user: Option<(&str, &str)>) -> Result<Self> {
        match user {
            None => Self::from_table(toml::Table::new(), "assets/experiment.toml"),
            Some((text, origin)) => Self::from_table(parse_table(text, origin)?, origin),
        }
    }

    /// The shipped configuration with `user` merged over it, exactly as a `--config` file
    /// with these keys would be (the study builds its world settings this way).
    pub fn from_table(user: toml::Table, origin: &str) -> Result<Self> {
        let mut base = parse_table(DEFAULT_EXPERIMENT, "assets/experiment.toml")?;
        let gaits = parse_table(DEFAULT_GAITS, "assets/gaits.toml")?;
        base.extend(gaits);
        merge(&mut base, user, "", origin)?;
        Self::from_merged(base, origin)
    }

    /// The merged table as a configuration: deserialised and range-checked, errors naming
    /// `origin` (shared by `--config` files and sweep overrides, so both say the same).
    fn from_merged(base: toml::Table, origin: &str) -> Result<Self> {
        let cfg: ExperimentConfig =
            toml::Value::Table(base)
                .try_into()
                .map_err(|e: toml::de::Error| {
                    Error::input(format!("{origin}: {}", e.message().replace('\n', " ")))
                })?;
        cfg.validate()
            .map_err(|m| Error::input(format!("{origin}: {m}")))?;
        Ok(cfg)
    }

    /// This configuration with dotted-key overrides (`"sensors.light_spread_deg" = 15.0`)
    /// applied by the same merge and checks as a `--config` file: an unknown key, a value of
    /// another type or out of range is one line naming `origin` and the key.
    pub fn with_overrides(
        &self,
        overrides: &[(String, toml::Value)],
        origin: &str,
    ) -> Result<Self> {
        // Every key the configuration takes: the shipped file's (the one list of keys, which
        // also holds those a run's config.toml leaves out at their defaults, such as
        // `ga.elite`), then this configuration's values over it, then the overrides.
        let mut base = parse_table(DEFAULT_EXPERIMENT, "assets/experiment.toml")?;
        base.extend(parse_table(DEFAULT_GAITS, "assets/gaits.toml")?);
        let own = toml::Table::try_from(self).expect("configuration serialises");
        merge(&mut base, own, "", origin)?;
        let mut user = toml::Table::new();
        for (key, value) in overrides {
            let parts: Vec<&str> = key.split('.').collect();
            if parts.iter().any(|p| p.is_empty()) {
                return Err(Error::input(format!(
                    "{origin}: `{key}`: expected a dotted key such as `sensors.light_spread_deg`"
                )));
            }
            let mut t = &mut user;
            for p in &parts[..parts.len() - 1] {
                let slot = t
                    .entry(p.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                t = match slot {
                    toml::Value::Table(inner) => inner,
                    _ => {
                        return Err(Error::input(format!(
                            "{origin}: `{key}` overlaps another key"
                        )))
                    }
                };
            }
            t.insert(parts[parts.len() - 1].to_string(), value.clone());
        }
        merge(&mut base, user, "", origin)?;
        Self::from_merged(base, origin)
    }

    /// Range checks of every value, one message naming the field.
    pub fn validate(&self) -> std::result::Result<(), String> {
        self.ga.validate()?;
        let c = &self.colony;
        let pos = |name: &str, v: f64| -> std::result::Result<(), String> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {v}: expected a finite value > 0"))
            }
        };
        pos("colony.size", c.size)?;
        if c.size > 100_000.0 {
            return Err(format!("colony.size = {}: expected at most 100000", c.size));
        }
        pos("colony.goal_radius", c.goal_radius)?;
        pos("colony.block_size", c.block_size)?;
        pos("colony.grid", c.grid)?;
        if !(c.block_jitter.is_finite() && c.block_jitter >= 0.0) {
            return Err(format!(
                "colony.block_jitter = {}: expected a finite value >= 0",
                c.block_jitter
            ));
        }
        for (name, p) in [
            ("colony.goal", c.goal),
            ("colony.ir_light", c.ir_light),
            ("robot.start", self.robot.start),
        ] {
            if !(p
                .iter()
                .all(|v| v.is_finite() && (0.0..=c.size).contains(v)))
            {
                return Err(format!(
                    "{name} = [{}, {}]: expected a point inside the colony",
                    p[0], p[1]
                ));
            }
        }
        pos("robot.base_size", self.robot.base_size)?;
        pos("robot.footprint_radius_sq", self.robot.footprint_radius_sq)?;
        if !(self.robot.start_spread.is_finite() && self.robot.start_spread >= 0.0) {
            return Err(format!(
                "robot.start_spread = {}: expected a finite value >= 0",
                self.robot.start_spread
            ));
        }
        pos("sensors.tactile_length", self.sensors.tactile_length)?;
        pos("sensors.range_step", self.sensors.range_step)?;
        if !(self.sensors.light_spread_deg > 0.0 && self.sensors.light_spread_deg < 180.0) {
            return Err(format!(
                "sensors.light_spread_deg = {}: expected 0 < spread < 180",
                self.sensors.light_spread_deg
            ));
        }
        if self.trial.trials == 0 || self.trial.trials > 10_000 {
            return Err(format!(
                "trial.trials = {}: expected 1..=10000",
                self.trial.trials
            ));
        }
        if self.trial.environment_blocks > crate::sim::env::MAX_BLOCKS {
            return Err(format!(
                "trial.environment_blocks = {}: expected at most 64",
                self.trial.environment_blocks
            ));
        }
        if self.evaluation.trials == 0 || self.evaluation.trials > 1_000_000 {
            return Err(format!(
                "evaluation.trials = {}: expected 1..=1000000",
                self.evaluation.trials
            ));
        }
        for (name, p) in &self.profiles {
            p.validate().map_err(|m| format!("profiles.{name}.{m}"))?;
        }
        if !self.profiles.contains_key(&self.profile) {
            return Err(format!(
                "profile = {:?}: expected one of {}",
                self.profile,
                self.profile_names()
            ));
        }
        GaitTable {
            gaits: self.gaits.clone(),
        }
        .validate()?;
        Ok(())
    }

    /// The profile names, for messages.
    pub fn profile_names(&self) -> String {
        self.profiles.keys().cloned().collect::<Vec<_>>().join(", ")
    }

    /// A named noise profile.
    pub fn noise_profile(&self, name: &str) -> Result<&NoiseProfile> {
        self.profiles.get(name).ok_or_else(|| {
            Error::input(format!(
                "unknown profile {name:?}: expected one of {}",
                self.profile_names()
            ))
        })
    }

    /// The world this configuration describes.
    pub fn world(&self) -> World {
        World::new(
            self.colony.clone(),
            self.robot.clone(),
            self.sensors.clone(),
            GaitTable {
                gaits: self.gaits.clone(),
            },
        )
    }

    /// This configuration with `env`'s own lights and start area, where it gives them
    /// (an environment drawn in the studio's editor): every command that takes an `--env`
    /// runs in this, and a run folder's `config.toml` records it.
    pub fn in_environment(&self, env: &Environment) -> Self {
        let mut c = self.clone();
        env.place_in(&mut c.colony, &mut c.robot);
        c
    }

    /// The resolved configuration as TOML (what a run folder's `config.toml` holds).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("configuration serialises")
    }
}

/// Whether an `--env`/`--config` value names a file rather than a shipped name.
pub fn is_file_arg(arg: &str) -> bool {
    arg.contains('/') || arg.ends_with(".toml")
}

/// Shipped environment names, comma-separated, for messages.
pub fn shipped_names() -> String {
    SHIPPED_ENVIRONMENTS
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Parses an environment file's text and validates it against the configuration.
pub fn parse_environment(text: &str, origin: &str, cfg: &ExperimentConfig) -> Result<Environment> {
    let env: Environment =
        toml::from_str(text).map_err(|e| Error::input(toml_message(origin, text, &e)))?;
    env.validate(&cfg.colony, &cfg.robot)
        .map_err(|e: EnvError| Error::input(format!("{origin}: {e}")))?;
    Ok(env)
}

/// Resolves `--env NAME|FILE`.
pub fn load_environment(arg: &str, cfg: &ExperimentConfig) -> Result<Environment> {
    if is_file_arg(arg) {
        let p = Path::new(arg);
        let text = std::fs::read_to_string(p)
            .map_err(|e| Error::input(format!("{arg}: cannot read environment file: {e}")))?;
        parse_environment(&text, arg, cfg)
    } else {
        let (_, text) = SHIPPED_ENVIRONMENTS
            .iter()
            .find(|(n, _)| *n == arg)
            .ok_or_else(|| {
                Error::input(format!(
                    "unknown environment {arg:?}: expected one of {}, or a .toml file",
                    shipped_names()
                ))
            })?;
        parse_environment(text, &format!("assets/environments/{arg}.toml"), cfg)
    }
}

/// Serialises an environment as the TOML file format (its own lights and start area only
/// where it gives them, so the shipped files' form is unchanged).
pub fn environment_toml(env: &Environment) -> String {
    let mut s = format!("name = {:?}\n", env.name);
    for (key, p) in [
        ("goal", env.goal),
        ("ir_light", env.ir_light),
        ("start", env.start),
    ] {
        if let Some([x, y]) = p {
            s.push_str(&format!("{key} = [{x:?}, {y:?}]\n"));
        }
    }
    s.push_str("blocks = [\n");
    for b in &env.blocks {
        s.push_str(&format!("  [{:?}, {:?}],\n", b[0], b[1]));
    }
    s.push_str("]\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An environment's own lights and start area: written only when given, read back
    /// exactly, applied to the world, checked by the validator (inside the colony, and the
    /// blocks clear of the moved goal and start area), and a point of three numbers is an
    /// error naming the field.
    #[test]
    fn an_environment_may_give_its_lights_and_start_area() {
        let cfg = ExperimentConfig::shipped();
        let shipped = load_environment("central-mountain", &cfg).unwrap();
        assert!(!environment_toml(&shipped).contains("goal"));
        let env = Environment {
            goal: Some([200.5, 60.0]),
            ir_light: Some([0.0, 150.0]),
            start: Some([260.0, 260.0]),
            ..shipped.clone()
        };
        let text = environment_toml(&env);
        assert!(text.contains("goal = [200.5, 60.0]\n"), "{text}");
        assert_eq!(parse_environment(&text, "e.toml", &cfg).unwrap(), env);
        let c = cfg.in_environment(&env);
        assert_eq!(c.colony.goal, [200.5, 60.0]);
        assert_eq!(c.colony.ir_light, [0.0, 150.0]);
        assert_eq!(c.robot.start, [260.0, 260.0]);
        assert_eq!(c.world().goal, glam::DVec2::new(200.5, 60.0));
        assert_eq!(
            cfg.in_environment(&shipped),
            cfg,
            "nothing given, nothing changed"
        );

        // A block clear of the configuration's goal but not of the environment's.
        let near_goal = Environment {
            goal: Some([150.0, 60.0]),
            ..shipped.clone()
        };
        let e = parse_environment(&environment_toml(&near_goal), "e.toml", &cfg).unwrap_err();
        assert_eq!(
            e.to_string(),
            "e.toml: blocks[0] at (150, 105): jittered, it can overlap the robot at the goal; keep it clear of the goal"
        );
        let outside = Environment {
            start: Some([40.0, 300.5]),
            ..shipped.clone()
        };
        let e = parse_environment(&environment_toml(&outside), "e.toml", &cfg).unwrap_err();
        assert_eq!(
            e.to_string(),
            "e.toml: start = [40, 300.5]: expected a point inside the 300 x 300 colony"
        );
        let e = parse_environment(
            "name = \"x\"\nir_light = [1.0, 2.0, 3.0]\nblocks = []\n",
            "e.toml",
            &cfg,
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("3 numbers, expected exactly 2"),
            "{e}"
        );
    }
}
