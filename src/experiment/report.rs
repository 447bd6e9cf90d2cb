//! Designs in words and JSON (`decode`, `best.json`).

use serde::Serialize;

use super::config::ExperimentConfig;
use crate::ga::Chromosome;
use crate::sim::sensor::{mount_name, sensor_label, SensorKind, SLOT_COUNT};

/// One sensor of a decoded design.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SensorReport {
    /// Slot 0..11.
    pub slot: usize,
    /// `tactile`, `ir` or `uv`.
    pub kind: SensorKind,
    /// Whether it is on.
    pub enabled: bool,
    /// Where the sensor points, degrees clockwise from the robot's forward direction
    /// (0..359).
    pub angle_deg: u16,
    /// The raw 9-bit angle gene (0..511; 360..511 point like 0..151), so that `encode`
    /// gives back the same bits.
    pub angle_code: u16,
    /// Range in cm (tactile: the feeler length).
    pub range: f64,
    /// Gait of its rule (0..15).
    pub gait: u8,
}

/// A decoded design (the `decode --json` shape; `best.json` adds `fitness`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesignReport {
    /// The 12 sensors.
    pub sensors: Vec<SensorReport>,
    /// Gait of the default rule.
    pub default_gait: u8,
    /// Enabled sensors.
    pub sensors_on: u32,
    /// Enabled sensors + 1.
    pub rules_used: u32,
    /// The chromosome's text form.
    pub chromosome: String,
    /// Training fitness, where known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitness: Option<f64>,
}

impl DesignReport {
    /// Decodes `c` with the configuration's sensor hardware.
    pub fn new(c: &Chromosome, cfg: &ExperimentConfig) -> Self {
        let d = c.decode();
        Self {
            sensors: (0..SLOT_COUNT)
                .map(|slot| SensorReport {
                    slot,
                    kind: SensorKind::of_slot(slot),
                    enabled: d.sensors[slot].enabled,
                    angle_deg: d.sensors[slot].angle_deg,
                    angle_code: c.angle_code(slot) as u16,
                    range: d.range(slot, &cfg.sensors),
                    gait: d.sensors[slot].gait,
                })
                .collect(),
            default_gait: d.default_gait,
            sensors_on: d.sensors_on(),
            rules_used: d.rules_used(),
            chromosome: c.to_string(),
            fitness: None,
        }
    }

    /// The design in words, one sensor a line.
    pub fn text(&self, cfg: &ExperimentConfig) -> String {
        let gait = |g: u8| cfg.gaits[g as usize].name.clone();
        let mut s = String::new();
        s.push_str("slot  kind     mount               on     angle     range  gait\n");
        for r in &self.sensors {
            s.push_str(&format!(
                "{:>4}  {:<7}  {:<18}  {:<3}  {:>4} deg  {:>5} cm  {}\n",
                r.slot,
                r.kind.name(),
                mount_name(r.slot),
                if r.enabled { "yes" } else { "no" },
                r.angle_deg,
                r.range,
                gait(r.gait)
            ));
        }
        s.push_str(&format!(
            "angle: where the sensor points, in the robot frame: degrees clockwise from the robot's forward direction (0 = forward, 90 = right, 180 = back, 270 = left)\n\
             range: in cm (tactile: the feeler's length, {} cm; IR/UV: {} cm x the range gene 0..31, 0 = never detects)\n",
            cfg.sensors.tactile_length, cfg.sensors.range_step
        ));
        s.push_str(&format!("default gait: {}\n", gait(self.default_gait)));
        let on: Vec<String> = self
            .sensors
            .iter()
            .filter(|r| r.enabled)
            .map(|r| sensor_label(r.slot))
            .collect();
        s.push_str(&format!(
            "sensors on: {} ({})\nrules used: {}\n",
            self.sensors_on,
            if on.is_empty() {
                "none".to_string()
            } else {
                on.join(", ")
            },
            self.rules_used
        ));
        if let Some(f) = self.fitness {
            s.push_str(&format!("fitness: {f}\n"));
        }
        s
    }
}
