//! Obstacle environments (docs/model.md, "Environments").

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::geom::{rect_rect_dist_sq, Block};
use super::params::{ColonyParams, RobotParams};
use super::rng::Stream;

/// Most blocks an environment may hold.
pub const MAX_BLOCKS: usize = 64;

/// An environment: a name, the nominal block centres and, optionally, its own places for
/// the lights and the start area (a world drawn in the studio's editor moves them; the
/// shipped environments keep the configuration's).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Short name (`central-mountain`, ...).
    pub name: String,
    /// Nominal block centres.
    #[serde(deserialize_with = "centres")]
    pub blocks: Vec<[f64; 2]>,
    /// The UV light (the goal), replacing the configuration's `colony.goal`.
    #[serde(
        default,
        deserialize_with = "point",
        skip_serializing_if = "Option::is_none"
    )]
    pub goal: Option<[f64; 2]>,
    /// The IR light, replacing the configuration's `colony.ir_light`.
    #[serde(
        default,
        deserialize_with = "point",
        skip_serializing_if = "Option::is_none"
    )]
    pub ir_light: Option<[f64; 2]>,
    /// The centre of the start area, replacing the configuration's `robot.start`.
    #[serde(
        default,
        deserialize_with = "point",
        skip_serializing_if = "Option::is_none"
    )]
    pub start: Option<[f64; 2]>,
}

/// A point `[x, y]`: exactly two numbers, for the same reason as [`centres`].
fn point<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    match v[..] {
        [x, y] => Ok(Some([x, y])),
        _ => Err(serde::de::Error::custom(format!(
            "{} number{}, expected exactly 2 (a point's x, y)",
            v.len(),
            if v.len() == 1 { "" } else { "s" }
        ))),
    }
}

/// Block centres, each exactly two numbers: a third number (a size, a typo) is an error
/// naming the block's index, not silently dropped (serde's fixed-size arrays accept longer
/// sequences from some formats, TOML among them).
fn centres<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    struct Centres;
    impl<'de> serde::de::Visitor<'de> for Centres {
        type Value = Vec<[f64; 2]>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an array of block centres [x, y]")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> Result<Self::Value, A::Error> {
            let mut out = Vec::new();
            while let Some(v) = seq.next_element::<Vec<f64>>()? {
                match v[..] {
                    [x, y] => out.push([x, y]),
                    _ => {
                        return Err(serde::de::Error::custom(format!(
                            "blocks[{}]: {} number{}, expected exactly 2 (the block centre's x, y)",
                            out.len(),
                            v.len(),
                            if v.len() == 1 { "" } else { "s" }
                        )))
                    }
                }
            }
            Ok(out)
        }
    }
    d.deserialize_seq(Centres)
}

/// Why an environment is not usable.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// More than [`MAX_BLOCKS`] blocks.
    #[error("blocks: {0} blocks, expected at most {MAX_BLOCKS}")]
    TooMany(usize),
    /// A centre that is not a finite number.
    #[error("blocks[{0}]: centre is not a finite number")]
    NotFinite(usize),
    /// A block reaching outside the colony.
    #[error("blocks[{index}] at ({x}, {y}): the block must lie inside the {size} x {size} colony")]
    Outside {
        /// Block index.
        index: usize,
        /// Centre x.
        x: f64,
        /// Centre y.
        y: f64,
        /// Colony size.
        size: f64,
    },
    /// A block that can overlap the footprint at some start position.
    #[error("blocks[{index}] at ({x}, {y}): jittered, it can overlap the robot at a start position; keep it clear of the start area")]
    BlocksStart {
        /// Block index.
        index: usize,
        /// Centre x.
        x: f64,
        /// Centre y.
        y: f64,
    },
    /// A light or the start area given outside the colony.
    #[error("{field} = [{x}, {y}]: expected a point inside the {size} x {size} colony")]
    PointOutside {
        /// `goal`, `ir_light` or `start`.
        field: &'static str,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
        /// Colony size.
        size: f64,
    },
    /// A block that can overlap the footprint centred on the goal.
    #[error("blocks[{index}] at ({x}, {y}): jittered, it can overlap the robot at the goal; keep it clear of the goal")]
    BlocksGoal {
        /// Block index.
        index: usize,
        /// Centre x.
        x: f64,
        /// Centre y.
        y: f64,
    },
}

impl Environment {
    /// An environment of blocks that keeps the configuration's lights and start area.
    pub fn new(name: &str, blocks: Vec<[f64; 2]>) -> Self {
        Self {
            name: name.to_string(),
            blocks,
            ..Self::default()
        }
    }

    /// Sets the lights and the start area this environment gives (if any) in the
    /// configuration's colony and robot: the one place its own places take effect.
    pub fn place_in(&self, colony: &mut ColonyParams, robot: &mut RobotParams) {
        if let Some(g) = self.goal {
            colony.goal = g;
        }
        if let Some(l) = self.ir_light {
            colony.ir_light = l;
        }
        if let Some(s) = self.start {
            robot.start = s;
        }
    }

    /// Checks the layout rules of docs/model.md, "Environments": inside the colony, start
    /// area and goal always clear, with this environment's own lights and start area where
    /// it gives them (each inside the colony).
    pub fn validate(&self, colony: &ColonyParams, robot: &RobotParams) -> Result<(), EnvError> {
        if self.blocks.len() > MAX_BLOCKS {
            return Err(EnvError::TooMany(self.blocks.len()));
        }
        for (field, p) in [
            ("goal", self.goal),
            ("ir_light", self.ir_light),
            ("start", self.start),
        ] {
            if let Some([x, y]) = p {
                let inside = |v: f64| v.is_finite() && (0.0..=colony.size).contains(&v);
                if !(inside(x) && inside(y)) {
                    return Err(EnvError::PointOutside {
                        field,
                        x,
                        y,
                        size: colony.size,
                    });
                }
            }
        }
        let h = colony.block_size * 0.5;
        let r_sq = robot.footprint_radius_sq;
        let start = DVec2::from(self.start.unwrap_or(robot.start));
        let spread = DVec2::splat(robot.start_spread);
        let goal = DVec2::from(self.goal.unwrap_or(colony.goal));
        for (index, &[x, y]) in self.blocks.iter().enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                return Err(EnvError::NotFinite(index));
            }
            if x - h < 0.0 || y - h < 0.0 || x + h > colony.size || y + h > colony.size {
                return Err(EnvError::Outside {
                    index,
                    x,
                    y,
                    size: colony.size,
                });
            }
            // Every square the jittered, clamped block can cover lies in this box.
            let (lo, hi) = jitter_bounds(DVec2::new(x, y), colony);
            let (bmin, bmax) = (lo - DVec2::splat(h), hi + DVec2::splat(h));
            if rect_rect_dist_sq(start - spread, start + spread, bmin, bmax) < r_sq {
                return Err(EnvError::BlocksStart { index, x, y });
            }
            if rect_rect_dist_sq(goal, goal, bmin, bmax) < r_sq {
                return Err(EnvError::BlocksGoal { index, x, y });
            }
        }
        Ok(())
    }

    /// The blocks at their nominal centres.
    pub fn nominal_blocks(&self, colony: &ColonyParams) -> Vec<Block> {
        self.blocks
            .iter()
            .map(|&c| Block::new(DVec2::from(c), colony.block_size))
            .collect()
    }

    /// The blocks as placed in one trial: each centre jittered by `U[-j, j]` in x and y
    /// (draws `2i` and `2i + 1` of `jitter`), then clamped inside the colony.
    pub fn place_blocks(&self, colony: &ColonyParams, jitter: Stream, out: &mut Vec<Block>) {
        out.clear();
        let j = colony.block_jitter;
        let h = colony.block_size * 0.5;
        for (i, &[x, y]) in self.blocks.iter().enumerate() {
            let i = i as u64;
            let c = DVec2::new(
                (x + jitter.uniform(2 * i, -j, j)).clamp(h, colony.size - h),
                (y + jitter.uniform(2 * i + 1, -j, j)).clamp(h, colony.size - h),
            );
            out.push(Block::new(c, colony.block_size));
        }
    }

    /// Generates `count` non-overlapping blocks that pass [`Environment::validate`].
    pub fn generate(
        name: &str,
        count: usize,
        colony: &ColonyParams,
        robot: &RobotParams,
        stream: Stream,
    ) -> Result<Self, String> {
        let h = colony.block_size * 0.5;
        let mut rng = stream.rng();
        let mut env = Environment::new(name, Vec::with_capacity(count));
        let mut tries = 0u32;
        while env.blocks.len() < count {
            tries += 1;
            if tries > 1_000_000 {
                return Err(format!(
                    "could not place {count} blocks that keep the start and goal clear"
                ));
            }
            // Whole units keep the committed files readable.
            let c = [
                rng.uniform(h, colony.size - h).round(),
                rng.uniform(h, colony.size - h).round(),
            ];
            let overlaps = env.blocks.iter().any(|b| {
                (b[0] - c[0]).abs() < colony.block_size && (b[1] - c[1]).abs() < colony.block_size
            });
            if overlaps {
                continue;
            }
            env.blocks.push(c);
            if env.validate(colony, robot).is_err() {
                env.blocks.pop();
            }
        }
        Ok(env)
    }
}

/// The box of centres a block at `c` can take once jittered and clamped (the studio's
/// editor draws the squares it can cover: this box grown by half a block).
pub fn jitter_bounds(c: DVec2, colony: &ColonyParams) -> (DVec2, DVec2) {
    let h = colony.block_size * 0.5;
    let j = DVec2::splat(colony.block_jitter);
    let (lo, hi) = (DVec2::splat(h), DVec2::splat(colony.size - h));
    ((c - j).clamp(lo, hi), (c + j).clamp(lo, hi))
}
