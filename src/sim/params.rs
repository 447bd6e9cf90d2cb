//! The numbers of the simulated world, read from `assets/experiment.toml` (never literals).

use serde::{Deserialize, Serialize};

/// The colony: its size, stimuli and obstacles (docs/model.md, "Colony and coordinates", "Environments").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColonyParams {
    /// Side of the square colony, units.
    pub size: f64,
    /// The UV light, which is also the goal.
    pub goal: [f64; 2],
    /// The IR light.
    pub ir_light: [f64; 2],
    /// The goal is reached when the robot's centre is within this distance (`<=`).
    pub goal_radius: f64,
    /// Side of every (square) block.
    pub block_size: f64,
    /// Per-trial block jitter, uniform in `[-j, j]` in x and in y.
    pub block_jitter: f64,
    /// Floor grid spacing in figures.
    pub grid: f64,
}

/// The robot's body and start area (docs/model.md, "Robot and gaits").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotParams {
    /// Side of the square sensor base.
    pub base_size: f64,
    /// Squared radius of the collision footprint disk.
    pub footprint_radius_sq: f64,
    /// Nominal start position.
    pub start: [f64; 2],
    /// Start positions are drawn within `+/- start_spread` of `start` in x and y.
    pub start_spread: f64,
}

/// Sensor hardware (docs/model.md, "Sensors").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorParams {
    /// Length of a tactile feeler.
    pub tactile_length: f64,
    /// Nominal full spread of a light sensor's cone, degrees.
    pub light_spread_deg: f64,
    /// Range of a light sensor per unit of its 5-bit range gene.
    pub range_step: f64,
}

/// A noise profile: the world a trial runs in (docs/model.md, "Trials and noise").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseProfile {
    /// Step limit T of a trial in this world.
    pub steps: u32,
    /// Gait displacement noise, uniform in `[-n, n]` units.
    pub gait_noise_s: f64,
    /// Gait turn noise, uniform in `[-n, n]` degrees.
    pub gait_noise_deg: f64,
    /// Per light sensor and trial, its range is multiplied by a factor uniform in this range.
    pub light_range_factor: [f64; 2],
    /// Per light sensor and trial, its full spread is drawn uniformly in this range (degrees).
    pub light_spread_deg: [f64; 2],
    /// Per step, a light sensor that would detect misses with this probability.
    pub light_miss: f64,
    /// Per step, a feeler in contact reads true with this probability.
    pub tactile_hit: f64,
    /// Per step, a feeler not in contact reads true with this probability.
    pub tactile_false: f64,
}

impl NoiseProfile {
    /// The same world with every noise switched off (`--no-noise`).
    pub fn noiseless(&self, nominal_spread_deg: f64) -> Self {
        Self {
            steps: self.steps,
            gait_noise_s: 0.0,
            gait_noise_deg: 0.0,
            light_range_factor: [1.0, 1.0],
            light_spread_deg: [nominal_spread_deg, nominal_spread_deg],
            light_miss: 0.0,
            tactile_hit: 1.0,
            tactile_false: 0.0,
        }
    }

    /// Whether sensors are noisy at all (per-step or per-trial); lets the ideal world use
    /// the fast path that stops at the first detection without drawing numbers.
    pub fn has_sensor_noise(&self) -> bool {
        self.light_miss != 0.0 || self.tactile_hit != 1.0 || self.tactile_false != 0.0
    }

    /// Whether light sensors are calibrated per trial (range factor or spread not fixed).
    pub fn has_calibration_noise(&self) -> bool {
        self.light_range_factor[0] != self.light_range_factor[1]
            || self.light_spread_deg[0] != self.light_spread_deg[1]
    }

    /// Checks that every probability is a probability and every range is ordered.
    pub fn validate(&self) -> Result<(), String> {
        for (name, p) in [
            ("light_miss", self.light_miss),
            ("tactile_hit", self.tactile_hit),
            ("tactile_false", self.tactile_false),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(format!("{name} = {p}: expected a probability in [0, 1]"));
            }
        }
        for (name, v) in [
            ("gait_noise_s", self.gait_noise_s),
            ("gait_noise_deg", self.gait_noise_deg),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v}: expected a finite value >= 0"));
            }
        }
        for (name, r, lo_min) in [
            ("light_range_factor", self.light_range_factor, 0.0),
            ("light_spread_deg", self.light_spread_deg, 0.0),
        ] {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] >= lo_min && r[0] <= r[1]) {
                return Err(format!(
                    "{name} = [{}, {}]: expected [lo, hi] with 0 <= lo <= hi",
                    r[0], r[1]
                ));
            }
        }
        if self.light_spread_deg[1] >= 180.0 {
            return Err(format!(
                "light_spread_deg = [{}, {}]: expected a full spread below 180 degrees",
                self.light_spread_deg[0], self.light_spread_deg[1]
            ));
        }
        if self.steps == 0 || self.steps > 100_000 {
            return Err(format!("steps = {}: expected 1..=100000", self.steps));
        }
        Ok(())
    }
}
