//! `hexevo encode`: a design in words (the JSON of `decode --json`, or a small TOML design
//! file written by hand) to its 212 bits; the inverse of `decode`.

use std::io::Read;
use std::path::PathBuf;

use clap::Args;
use serde::de::IgnoredAny;
use serde::Deserialize;

use super::args::load_config;
use crate::error::{Error, Result};
use crate::experiment::config::toml_message;
use crate::experiment::ExperimentConfig;
use crate::ga::Chromosome;
use crate::sim::sensor::{sensor_label, Design, SensorGene, SensorKind, SLOT_COUNT};

/// The design file format, shown by `hexevo encode --help`.
pub const FORMAT_HELP: &str = "\
DESIGN FILE (TOML; or the JSON that `hexevo decode BITS --json` prints):

  # A front UV sensor that walks straight to the goal; otherwise turn right.
  default_gait = \"right-7\"     # the default rule's gait (rule 12): a name or 0..15

  [[sensors]]                  # one table per sensor that is on; unlisted sensors are off
  slot = 8                     # 0-3 tactile corners (front-left, front-right, back-right,
                               # back-left), 4-7 IR and 8-11 UV sides (front, right, back, left)
  kind = \"uv\"                  # optional check: tactile, ir or uv, as the slot holds
  angle_deg = 0                # where it points: whole degrees 0..359, clockwise from the
                               # robot's forward direction (0 forward, 90 right, 270 left)
  range = 434                  # IR/UV only: cm, a multiple of 14 from 0 to 434 (0 never
                               # detects); a tactile feeler is always 25 cm long
  gait = \"straight\"            # the gait of this sensor's rule: a name or 0..15
  # enabled = false            # optional (default true): keep the genes, switch it off

Defaults for a listed sensor: angle_deg 0, range 0, gait 0. Keys `sensors_on`,
`rules_used`, `chromosome` and `fitness` (printed by `decode --json`) are accepted and not
used: the sensors and default_gait say it all. `angle_code` (0..511, printed by `decode
--json`) keeps the raw angle gene, so that `hexevo decode BITS --json | hexevo encode -`
gives back BITS exactly. Range steps and gait names come from the experiment config
(--config). Anything else is a one-line error naming the field, and exit status 2.";

/// `hexevo encode`.
#[derive(Debug, Args)]
#[command(after_help = FORMAT_HELP)]
pub struct EncodeArgs {
    /// A design file (TOML, or the JSON of `decode --json`); `-` reads standard input.
    #[arg(value_name = "FILE|-")]
    pub file: PathBuf,
    /// Sensor ranges and gait names from this experiment config.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// A gait by number or by name.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum GaitRef {
    Number(i64),
    Name(String),
}

impl Default for GaitRef {
    fn default() -> Self {
        GaitRef::Number(0)
    }
}

/// A number, integer or not, as TOML and JSON write it.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
enum Num {
    Int(i64),
    Float(f64),
}

impl Num {
    fn get(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(f) => f,
        }
    }
}

fn yes() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SensorEntry {
    slot: i64,
    kind: Option<String>,
    #[serde(default = "yes")]
    enabled: bool,
    angle_deg: Option<Num>,
    angle_code: Option<i64>,
    range: Option<Num>,
    #[serde(default)]
    gait: GaitRef,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignFile {
    #[serde(default)]
    sensors: Vec<SensorEntry>,
    default_gait: GaitRef,
    // Printed by `decode --json`; derived from the rest, so read and not used.
    #[allow(dead_code)]
    #[serde(default)]
    sensors_on: Option<IgnoredAny>,
    #[allow(dead_code)]
    #[serde(default)]
    rules_used: Option<IgnoredAny>,
    #[allow(dead_code)]
    #[serde(default)]
    chromosome: Option<IgnoredAny>,
    #[allow(dead_code)]
    #[serde(default)]
    fitness: Option<IgnoredAny>,
}

fn gait_index(g: &GaitRef, cfg: &ExperimentConfig, what: &str) -> Result<u8> {
    let n = cfg.gaits.len();
    match g {
        GaitRef::Number(i) if (0..n as i64).contains(i) => Ok(*i as u8),
        GaitRef::Name(name) => cfg
            .gaits
            .iter()
            .position(|gait| gait.name == *name)
            .map(|i| i as u8)
            .ok_or_else(|| {
                let names: Vec<&str> = cfg.gaits.iter().map(|g| g.name.as_str()).collect();
                Error::input(format!(
                    "{what}: unknown gait {name:?}: expected 0..{} or one of {}",
                    n - 1,
                    names.join(", ")
                ))
            }),
        GaitRef::Number(i) => Err(Error::input(format!(
            "{what}: gait {i}: expected 0..{} or a gait name",
            n - 1
        ))),
    }
}

/// Encodes a design file's text (`origin` names it in messages) with `cfg`'s sensor
/// hardware and gait names.
pub fn encode_text(text: &str, origin: &str, cfg: &ExperimentConfig) -> Result<Chromosome> {
    let file: DesignFile = if text.trim_start().starts_with('{') {
        serde_json::from_str(text).map_err(|e| {
            let msg = e.to_string();
            let msg = msg.rfind(" at line ").map_or(&msg[..], |i| &msg[..i]);
            Error::input(format!("{origin}:{}:{}: {msg}", e.line(), e.column()))
        })?
    } else {
        toml::from_str(text).map_err(|e| Error::input(toml_message(origin, text, &e)))?
    };
    let bad = |msg: String| Error::input(format!("{origin}: {msg}"));
    let off = SensorGene {
        enabled: false,
        angle_deg: 0,
        range_code: 0,
        gait: 0,
    };
    let mut design = Design {
        sensors: [off; SLOT_COUNT],
        default_gait: gait_index(&file.default_gait, cfg, "default_gait")
            .map_err(|e| bad(e.to_string()))?,
    };
    let mut codes: [Option<u32>; SLOT_COUNT] = [None; SLOT_COUNT];
    let mut seen = [false; SLOT_COUNT];
    let step = cfg.sensors.range_step;
    for (i, s) in file.sensors.iter().enumerate() {
        if !(0..SLOT_COUNT as i64).contains(&s.slot) {
            return Err(bad(format!(
                "sensors[{i}]: slot {}: expected 0..{}",
                s.slot,
                SLOT_COUNT - 1
            )));
        }
        let slot = s.slot as usize;
        let at = format!("sensors[{i}] ({})", sensor_label(slot));
        if std::mem::replace(&mut seen[slot], true) {
            return Err(bad(format!("{at}: slot {slot} is given twice")));
        }
        let kind = SensorKind::of_slot(slot);
        if let Some(k) = &s.kind {
            if k != kind.name() {
                return Err(bad(format!(
                    "{at}: kind {k:?} does not fit slot {slot}, which holds a {} sensor (slots 0-3 tactile, 4-7 ir, 8-11 uv)",
                    kind.name()
                )));
            }
        }
        let angle = s.angle_deg.map_or(0.0, Num::get);
        if !(angle.fract() == 0.0 && (0.0..360.0).contains(&angle)) {
            let hint = if angle.fract() == 0.0 && (-359.0..0.0).contains(&angle) {
                format!("; {angle} is written {}", angle + 360.0)
            } else {
                String::new()
            };
            return Err(bad(format!(
                "{at}: angle_deg {angle} is not representable: expected whole degrees 0..359 (clockwise from forward){hint}"
            )));
        }
        let angle = angle as u16;
        if let Some(c) = s.angle_code {
            let fits = (0..512).contains(&c) && (c % 360) as u16 == angle;
            if !fits {
                return Err(bad(format!(
                    "{at}: angle_code {c} does not match angle_deg {angle}: expected {angle}{}",
                    if angle < 152 {
                        format!(" or {}", angle + 360)
                    } else {
                        String::new()
                    }
                )));
            }
            codes[slot] = Some(c as u32);
        }
        let range_code = match (kind, s.range.map(Num::get)) {
            (SensorKind::Tactile, None) => 0,
            (SensorKind::Tactile, Some(r)) if r == cfg.sensors.tactile_length => 0,
            (SensorKind::Tactile, Some(r)) => {
                return Err(bad(format!(
                    "{at}: range {r} cm cannot be set: a tactile feeler is always {} cm long",
                    cfg.sensors.tactile_length
                )))
            }
            (_, None) => 0,
            (_, Some(r)) => {
                let max = 31.0 * step;
                if !(0.0..=max).contains(&r) {
                    return Err(bad(format!(
                        "{at}: range {r} cm is out of range: expected 0..{max} cm in steps of {step}"
                    )));
                }
                let v = (r / step).round();
                if (v * step - r).abs() > 1e-9 * max.max(1.0) {
                    let lo = (r / step).floor() * step;
                    return Err(bad(format!(
                        "{at}: range {r} cm is not representable: expected a multiple of {step} cm (such as {lo} or {})",
                        lo + step
                    )));
                }
                v as u8
            }
        };
        let gait =
            gait_index(&s.gait, cfg, &format!("{at}: gait")).map_err(|e| bad(e.to_string()))?;
        design.sensors[slot] = SensorGene {
            enabled: s.enabled,
            angle_deg: angle,
            range_code,
            gait,
        };
    }
    let mut c = Chromosome::encode(&design);
    for (slot, code) in codes.iter().enumerate() {
        if let Some(code) = code {
            c.set_angle_code(slot, *code);
        }
    }
    Ok(c)
}

/// Runs `hexevo encode`.
pub fn run(a: EncodeArgs) -> Result<()> {
    let cfg = load_config(a.config.as_deref())?;
    let (text, origin) = if a.file.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| Error::input(format!("standard input: {e}")))?;
        (s, "<stdin>".to_string())
    } else {
        let s = std::fs::read_to_string(&a.file).map_err(|e| {
            Error::input(format!(
                "{}: cannot read design file: {e}",
                a.file.display()
            ))
        })?;
        (s, a.file.display().to_string())
    };
    let c = encode_text(&text, &origin, &cfg)?;
    outln!("{c}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::report::DesignReport;

    #[test]
    fn decode_json_encodes_back_to_the_same_bits() {
        let cfg = ExperimentConfig::shipped();
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        for _ in 0..500 {
            let c = Chromosome::from_words(rng.random());
            let json = serde_json::to_string(&DesignReport::new(&c, &cfg)).unwrap();
            assert_eq!(encode_text(&json, "x", &cfg).unwrap(), c, "{json}");
        }
    }
}
