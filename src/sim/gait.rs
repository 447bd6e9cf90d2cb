//! The 16 stored gaits (docs/model.md, "Robot and gaits"): one measured step result each.

use serde::{Deserialize, Serialize};

/// Number of gaits; a 4-bit gene picks one.
pub const GAIT_COUNT: usize = 16;

/// One gait: what a full step cycle does to the robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gait {
    /// Display name (`straight`, `left-1`, ..., `reverse`).
    pub name: String,
    /// Displacement along the mid-step heading, units (negative walks backwards).
    pub s: f64,
    /// Heading change, degrees (negative = left).
    pub dtheta: f64,
}

/// The gait table, indexed by the 4-bit gait gene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitTable {
    /// Exactly [`GAIT_COUNT`] gaits.
    pub gaits: Vec<Gait>,
}

impl GaitTable {
    /// Checks the table has 16 finite gaits with distinct names.
    pub fn validate(&self) -> Result<(), String> {
        if self.gaits.len() != GAIT_COUNT {
            return Err(format!(
                "gaits: found {} entries, expected {GAIT_COUNT}",
                self.gaits.len()
            ));
        }
        for (i, g) in self.gaits.iter().enumerate() {
            if !(g.s.is_finite() && g.dtheta.is_finite()) || g.s.abs() > 100.0 {
                return Err(format!(
                    "gaits[{i}] ({}): expected finite s with |s| <= 100 and finite dtheta",
                    g.name
                ));
            }
            if self.gaits[..i].iter().any(|o| o.name == g.name) {
                return Err(format!("gaits[{i}]: duplicate name {:?}", g.name));
            }
        }
        Ok(())
    }

    /// The name of gait `index` (0..15).
    pub fn name(&self, index: u8) -> &str {
        &self.gaits[index as usize].name
    }

    /// `(s, dtheta)` of gait `index`.
    #[inline]
    pub fn step(&self, index: u8) -> (f64, f64) {
        let g = &self.gaits[index as usize];
        (g.s, g.dtheta)
    }
}
