//! The twelve sensor slots, their geometry and the reactive controller (docs/model.md, "Sensors" and "Controller").

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::geom::{rotate, Block};
use super::params::{NoiseProfile, SensorParams};
use super::rng::Stream;
use super::world::World;

/// Number of sensor slots (and of sensor rules).
pub const SLOT_COUNT: usize = 12;
/// Index of the default rule, which fires when no enabled sensor detects.
pub const DEFAULT_RULE: u8 = 12;

/// What a sensor senses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SensorKind {
    /// A 25-unit feeler: blocks and walls.
    Tactile,
    /// A cone that sees the IR light.
    Ir,
    /// A cone that sees the UV light (the goal).
    Uv,
}

impl SensorKind {
    /// The kind mounted in `slot`: 0..3 tactile, 4..7 IR, 8..11 UV.
    pub fn of_slot(slot: usize) -> Self {
        match slot {
            0..=3 => Self::Tactile,
            4..=7 => Self::Ir,
            _ => Self::Uv,
        }
    }

    /// Lower-case name used in text and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Tactile => "tactile",
            Self::Ir => "ir",
            Self::Uv => "uv",
        }
    }
}

/// A slot's short label, `kind#slot` (`tactile#0`, `uv#8`).
pub fn sensor_label(slot: usize) -> String {
    format!("{}#{slot}", SensorKind::of_slot(slot).name())
}

/// Name of a slot's mount on the base.
pub fn mount_name(slot: usize) -> &'static str {
    const NAMES: [&str; 8] = [
        "front-left corner",
        "front-right corner",
        "back-right corner",
        "back-left corner",
        "front side",
        "right side",
        "back side",
        "left side",
    ];
    NAMES[if slot < 4 { slot } else { 4 + (slot - 4) % 4 }]
}

/// A slot's mount point in the robot frame (+x forward, +y right) for a base of side `base`.
pub fn mount(slot: usize, base: f64) -> DVec2 {
    let h = base * 0.5;
    const CORNERS: [[f64; 2]; 4] = [[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]];
    const SIDES: [[f64; 2]; 4] = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];
    let m = if slot < 4 {
        CORNERS[slot]
    } else {
        SIDES[(slot - 4) % 4]
    };
    DVec2::from(m) * h
}

/// One sensor's genes, decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SensorGene {
    /// Whether the sensor is on (a disabled sensor reads false).
    pub enabled: bool,
    /// Mount angle relative to the heading, degrees, 0..359.
    pub angle_deg: u16,
    /// Range gene v (0..31) of a light sensor; 0 for tactile slots.
    pub range_code: u8,
    /// Gait (0..15) of this sensor's rule.
    pub gait: u8,
}

/// A robot design: the morphology and the 13 rules, as decoded from a chromosome.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Design {
    /// Slots 0..11.
    pub sensors: [SensorGene; SLOT_COUNT],
    /// Gait of rule 12, the default.
    pub default_gait: u8,
}

impl Design {
    /// Number of enabled sensors.
    pub fn sensors_on(&self) -> u32 {
        self.sensors.iter().filter(|s| s.enabled).count() as u32
    }

    /// The enabled sensors as `kind#slot` (`tactile#0`, `uv#8`), in slot order.
    pub fn sensors_on_names(&self) -> Vec<String> {
        (0..SLOT_COUNT)
            .filter(|&slot| self.sensors[slot].enabled)
            .map(sensor_label)
            .collect()
    }

    /// `12 - sensors_on`, the fitness's reward for simplicity.
    pub fn sensors_off(&self) -> u32 {
        SLOT_COUNT as u32 - self.sensors_on()
    }

    /// The paper's controller complexity: enabled sensors + the default rule.
    pub fn rules_used(&self) -> u32 {
        self.sensors_on() + 1
    }

    /// Nominal range of `slot` in units: the feeler length, or `range_step * v`.
    pub fn range(&self, slot: usize, params: &SensorParams) -> f64 {
        match SensorKind::of_slot(slot) {
            SensorKind::Tactile => params.tactile_length,
            _ => params.range_step * self.sensors[slot].range_code as f64,
        }
    }
}

/// A sensor ready for the hot loop of one trial: trig and squares precomputed.
/// The batch evaluator (`crate::sim::batch`) reads these into its lanes.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Active {
    pub(crate) slot: u8,
    /// 0 tactile, 1 light.
    light: bool,
    pub(crate) mount: DVec2,
    /// `(cos alpha, sin alpha)`: composed with the heading by a rotation, no trig per step.
    pub(crate) dir: DVec2,
    /// Feeler length.
    pub(crate) length: f64,
    /// Which light a light sensor sees: false IR, true UV.
    uv: bool,
    pub(crate) range_sq: f64,
    pub(crate) cos_half_sq: f64,
    pub(crate) gait: u8,
}

/// The pose of one step as every sensor needs it.
struct StepFrame {
    pos: DVec2,
    /// `(cos, sin)` of the heading.
    h: DVec2,
    /// The IR light in the robot frame.
    ir: DVec2,
    /// The UV light in the robot frame.
    uv: DVec2,
}

/// A design's enabled, able-to-detect sensors in slot order, calibrated for one trial.
#[derive(Clone, Debug)]
pub struct Rig {
    active: [Active; SLOT_COUNT],
    count: usize,
    default_gait: u8,
    has_light: bool,
    noisy: bool,
    light_miss: f64,
    tactile_hit: f64,
    tactile_false: f64,
    /// Per-slot effective range and full spread, for figures and reports.
    pub effective: [(f64, f64); SLOT_COUNT],
}

impl Rig {
    /// Prepares `design` for a trial in `profile`; `calibration` draws the per-trial range
    /// factor (draw `2 * slot`) and spread (draw `2 * slot + 1`) of noisy light sensors.
    pub fn new(
        design: &Design,
        world: &World,
        profile: &NoiseProfile,
        calibration: Stream,
    ) -> Self {
        let p = &world.sensors;
        let calibrate = profile.has_calibration_noise();
        let mut rig = Rig {
            active: [Active::default(); SLOT_COUNT],
            count: 0,
            default_gait: design.default_gait,
            has_light: false,
            noisy: profile.has_sensor_noise(),
            light_miss: profile.light_miss,
            tactile_hit: profile.tactile_hit,
            tactile_false: profile.tactile_false,
            effective: [(0.0, 0.0); SLOT_COUNT],
        };
        for (slot, gene) in design.sensors.iter().enumerate() {
            let kind = SensorKind::of_slot(slot);
            let (mut range, mut spread) = (design.range(slot, p), 0.0);
            if kind != SensorKind::Tactile {
                spread = p.light_spread_deg;
                if calibrate {
                    let s = slot as u64;
                    let [flo, fhi] = profile.light_range_factor;
                    let [slo, shi] = profile.light_spread_deg;
                    range *= calibration.uniform(2 * s, flo, fhi);
                    spread = calibration.uniform(2 * s + 1, slo, shi);
                }
            }
            rig.effective[slot] = (range, spread);
            if !gene.enabled || (kind != SensorKind::Tactile && gene.range_code == 0) {
                continue;
            }
            let (sin_a, cos_a) = super::geom::sin_cos_deg(gene.angle_deg as f64);
            let half = super::geom::sin_cos_deg(spread * 0.5).1;
            rig.active[rig.count] = Active {
                slot: slot as u8,
                light: kind != SensorKind::Tactile,
                mount: mount(slot, world.robot.base_size),
                dir: DVec2::new(cos_a, sin_a),
                length: p.tactile_length,
                uv: kind == SensorKind::Uv,
                range_sq: range * range,
                cos_half_sq: half * half,
                gait: gene.gait,
            };
            rig.has_light |= kind != SensorKind::Tactile;
            rig.count += 1;
        }
        rig
    }

    /// What every sensor of one step shares: the heading and the lights in the robot frame.
    #[inline(always)]
    fn frame(&self, pos: DVec2, h: DVec2, world: &World) -> StepFrame {
        let to_robot = |p: DVec2| {
            let d = p - pos;
            DVec2::new(h.x * d.x + h.y * d.y, h.x * d.y - h.y * d.x)
        };
        let (ir, uv) = if self.has_light {
            (to_robot(world.ir_light), to_robot(world.goal))
        } else {
            (DVec2::ZERO, DVec2::ZERO)
        };
        StepFrame { pos, h, ir, uv }
    }

    /// The enabled, able-to-detect sensors in slot order (for the batch evaluator).
    pub(crate) fn active(&self) -> &[Active] {
        &self.active[..self.count]
    }

    /// The gait of the default rule.
    pub(crate) fn default_gait(&self) -> u8 {
        self.default_gait
    }

    /// Whether any reading is noisy (so each step needs its own noise stream).
    #[inline]
    pub fn noisy(&self) -> bool {
        self.noisy
    }

    /// Whether light sensor `s` sees its light: within range and within half the spread of
    /// its axis. In the robot frame the mount and axis are constants of the trial.
    #[inline(always)]
    fn light_detects(&self, s: &Active, f: &StepFrame) -> bool {
        let v = if s.uv { f.uv } else { f.ir } - s.mount;
        let dsq = v.length_squared();
        if dsq > s.range_sq {
            return false;
        }
        let dot = v.dot(s.dir);
        dot >= 0.0 && dot * dot >= dsq * s.cos_half_sq
    }

    /// Whether the exact geometry of sensor `s` detects in this step's frame.
    #[inline(always)]
    fn geometric(&self, s: &Active, f: &StepFrame, world: &World, blocks: &[Block]) -> bool {
        if s.light {
            self.light_detects(s, f)
        } else {
            let a = f.pos + rotate(f.h, s.mount);
            let d = rotate(f.h, s.dir) * s.length;
            let b = a + d;
            let size = world.colony.size;
            if a.x.min(b.x) <= 0.0
                || a.y.min(b.y) <= 0.0
                || a.x.max(b.x) >= size
                || a.y.max(b.y) >= size
            {
                return true;
            }
            // A cheap centre-distance check first: the feeler cannot reach a farther block.
            blocks.iter().any(|blk| {
                (blk.center - a).length_squared() <= world.feeler_reach_sq
                    && blk.touches_segment(a, d)
            })
        }
    }

    /// What the controller does at `pos`: the rule that fires (0..11, or 12) and its gait.
    /// Stops at the first detection, since the lowest slot wins. `noise` is this step's
    /// sensor-noise stream; draw `slot` decides that slot's reading.
    #[inline]
    pub fn decide(
        &self,
        pos: DVec2,
        h: DVec2,
        world: &World,
        blocks: &[Block],
        noise: Stream,
    ) -> (u8, u8) {
        let f = self.frame(pos, h, world);
        for s in &self.active[..self.count] {
            if self.read(s, &f, world, blocks, noise) {
                return (s.slot, s.gait);
            }
        }
        (DEFAULT_RULE, self.default_gait)
    }

    /// Every slot's reading at `pos` (disabled slots read false), and the decision.
    pub fn sense_all(
        &self,
        pos: DVec2,
        h: DVec2,
        world: &World,
        blocks: &[Block],
        noise: Stream,
    ) -> ([bool; SLOT_COUNT], u8, u8) {
        let mut out = [false; SLOT_COUNT];
        let mut decision = (DEFAULT_RULE, self.default_gait);
        let f = self.frame(pos, h, world);
        for s in &self.active[..self.count] {
            let r = self.read(s, &f, world, blocks, noise);
            out[s.slot as usize] = r;
            if r && decision.0 == DEFAULT_RULE {
                decision = (s.slot, s.gait);
            }
        }
        (out, decision.0, decision.1)
    }

    #[inline(always)]
    fn read(
        &self,
        s: &Active,
        f: &StepFrame,
        world: &World,
        blocks: &[Block],
        noise: Stream,
    ) -> bool {
        let g = self.geometric(s, f, world, blocks);
        if !self.noisy {
            return g;
        }
        let u = noise.unit(s.slot as u64);
        match (s.light, g) {
            (true, true) => u >= self.light_miss,
            (true, false) => false,
            (false, true) => u < self.tactile_hit,
            (false, false) => u < self.tactile_false,
        }
    }
}
