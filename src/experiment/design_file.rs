//! Design files: a design in words (the JSON of `decode --json` and of a run's
//! `best.json`, or a small TOML file written by hand; the format is
//! what `hexevo encode --help` prints) and chromosome files (212 characters of 0/1, as a
//! run's `best.txt`). `hexevo encode`, `hexevo evolve --from` and the studio's design lab
//! read them through [`read_design_file`] and [`encode_text`].

use std::path::Path;

use serde::de::IgnoredAny;
use serde::Deserialize;

use super::config::toml_message;
use super::report::DesignReport;
use super::ExperimentConfig;
use crate::error::{Error, Result};
use crate::ga::Chromosome;
use crate::sim::sensor::{sensor_label, Design, SensorGene, SensorKind, SLOT_COUNT};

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
    let file = parse_design_file(text, origin)?;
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
    for (i, s) in file.sensors.iter().enumerate() {
        let (slot, gene, code) = sensor_entry(i, s, &mut seen, cfg, &bad)?;
        codes[slot] = code;
        design.sensors[slot] = gene;
    }
    let mut c = Chromosome::encode(&design);
    for (slot, code) in codes.iter().enumerate() {
        if let Some(code) = code {
            c.set_angle_code(slot, *code);
        }
    }
    Ok(c)
}

/// The file's text as JSON (it starts with `{`) or TOML; errors name `origin`, line and
/// column.
fn parse_design_file(text: &str, origin: &str) -> Result<DesignFile> {
    if text.trim_start().starts_with('{') {
        serde_json::from_str(text).map_err(|e| {
            let msg = e.to_string();
            let msg = msg.rfind(" at line ").map_or(&msg[..], |i| &msg[..i]);
            Error::input(format!("{origin}:{}:{}: {msg}", e.line(), e.column()))
        })
    } else {
        toml::from_str(text).map_err(|e| Error::input(toml_message(origin, text, &e)))
    }
}

/// The `i`th entry of `sensors`: its slot (marked in `seen`), its gene and its explicit
/// angle code, if it gives one. `bad` makes an error of a message.
fn sensor_entry(
    i: usize,
    s: &SensorEntry,
    seen: &mut [bool; SLOT_COUNT],
    cfg: &ExperimentConfig,
    bad: &impl Fn(String) -> Error,
) -> Result<(usize, SensorGene, Option<u32>)> {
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
    let (angle, code) = entry_angle(&at, s).map_err(bad)?;
    let range_code = entry_range_code(&at, kind, s.range.map(Num::get), cfg).map_err(bad)?;
    let gait = gait_index(&s.gait, cfg, &format!("{at}: gait")).map_err(|e| bad(e.to_string()))?;
    let gene = SensorGene {
        enabled: s.enabled,
        angle_deg: angle,
        range_code,
        gait,
    };
    Ok((slot, gene, code))
}

/// The entry's angle in whole degrees and its explicit angle code (which must match the
/// angle), or the message saying why not (`at` names the entry).
fn entry_angle(at: &str, s: &SensorEntry) -> std::result::Result<(u16, Option<u32>), String> {
    let angle = s.angle_deg.map_or(0.0, Num::get);
    if !(angle.fract() == 0.0 && (0.0..360.0).contains(&angle)) {
        let hint = if angle.fract() == 0.0 && (-359.0..0.0).contains(&angle) {
            format!("; {angle} is written {}", angle + 360.0)
        } else {
            String::new()
        };
        return Err(format!(
            "{at}: angle_deg {angle} is not representable: expected whole degrees 0..359 (clockwise from forward){hint}"
        ));
    }
    let angle = angle as u16;
    let Some(c) = s.angle_code else {
        return Ok((angle, None));
    };
    let fits = (0..512).contains(&c) && (c % 360) as u16 == angle;
    if !fits {
        return Err(format!(
            "{at}: angle_code {c} does not match angle_deg {angle}: expected {angle}{}",
            if angle < 152 {
                format!(" or {}", angle + 360)
            } else {
                String::new()
            }
        ));
    }
    Ok((angle, Some(c as u32)))
}

/// The range code of an entry of `kind` with range `range` (cm; none: 0), or the message
/// saying why it cannot be set (`at` names the entry).
fn entry_range_code(
    at: &str,
    kind: SensorKind,
    range: Option<f64>,
    cfg: &ExperimentConfig,
) -> std::result::Result<u8, String> {
    let step = cfg.sensors.range_step;
    Ok(match (kind, range) {
        (SensorKind::Tactile, None) => 0,
        (SensorKind::Tactile, Some(r)) if r == cfg.sensors.tactile_length => 0,
        (SensorKind::Tactile, Some(r)) => {
            return Err(format!(
                "{at}: range {r} cm cannot be set: a tactile feeler is always {} cm long",
                cfg.sensors.tactile_length
            ))
        }
        (_, None) => 0,
        (_, Some(r)) => {
            let max = 31.0 * step;
            if !(0.0..=max).contains(&r) {
                return Err(format!(
                    "{at}: range {r} cm is out of range: expected 0..{max} cm in steps of {step}"
                ));
            }
            let v = (r / step).round();
            if (v * step - r).abs() > 1e-9 * max.max(1.0) {
                let lo = (r / step).floor() * step;
                return Err(format!(
                    "{at}: range {r} cm is not representable: expected a multiple of {step} cm (such as {lo} or {})",
                    lo + step
                ));
            }
            v as u8
        }
    })
}

/// Reads a design from `path`: a chromosome file (212 characters of 0/1 and optional
/// white space, as `best.txt`) or a design file ([`encode_text`]: `best.json`, the JSON of
/// `decode --json`, or TOML). Errors name the file.
pub fn read_design_file(path: &Path, cfg: &ExperimentConfig) -> Result<Chromosome> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::input(format!("{}: cannot read design file: {e}", path.display())))?;
    design_from_text(&text, &path.display().to_string(), cfg)
}

/// [`read_design_file`] of text already read (`origin` names it in messages).
pub fn design_from_text(text: &str, origin: &str, cfg: &ExperimentConfig) -> Result<Chromosome> {
    let t = text.trim();
    if !t.is_empty() && t.chars().all(|c| c.is_ascii_digit() || c.is_whitespace()) {
        // Only digits: a chromosome file (a design file starts with `{` or a TOML key).
        return Chromosome::parse(t)
            .map_err(|e| Error::input(format!("{origin}: not a chromosome file: {e}")));
    }
    encode_text(text, origin, cfg)
}

/// The `best.json` form of `c` (the `decode --json` shape, with `fitness` when known), as
/// a run folder writes it: [`read_design_file`] reads it back to the same bits.
pub fn design_json(c: &Chromosome, cfg: &ExperimentConfig, fitness: Option<f64>) -> String {
    let mut report = DesignReport::new(c, cfg);
    report.fitness = fitness;
    let json = serde_json::to_string_pretty(&report).expect("design serialises");
    format!("{json}\n")
}

#[cfg(test)]
mod tests {
    use super::*;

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
