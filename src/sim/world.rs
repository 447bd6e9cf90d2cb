//! The static world a trial runs in, with derived quantities computed once.

use glam::DVec2;

use super::gait::GaitTable;
use super::geom::{rotate, sin_cos_deg, wrap_deg, Block};
use super::params::{ColonyParams, RobotParams, SensorParams};

/// A robot pose: position in colony units, heading in degrees in `[0, 360)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Centre of the body.
    pub pos: DVec2,
    /// Heading, degrees, 0 = +x, growing clockwise on screen.
    pub heading: f64,
}

impl Pose {
    /// A pose with its heading wrapped into `[0, 360)`.
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Self {
            pos: DVec2::new(x, y),
            heading: wrap_deg(heading),
        }
    }

    /// `(cos, sin)` of the heading: the forward vector.
    #[inline]
    pub fn forward(&self) -> DVec2 {
        let (s, c) = sin_cos_deg(self.heading);
        DVec2::new(c, s)
    }

    /// Maps a robot-frame point (+x forward, +y right) into the colony.
    pub fn arena_from_robot(&self, p: DVec2) -> DVec2 {
        self.pos + rotate(self.forward(), p)
    }
}

/// Colony, robot, sensors and gaits, plus what the hot loop derives from them.
#[derive(Clone, Debug)]
pub struct World {
    /// Colony parameters.
    pub colony: ColonyParams,
    /// Robot parameters.
    pub robot: RobotParams,
    /// Sensor parameters.
    pub sensors: SensorParams,
    /// The 16 gaits.
    pub gaits: GaitTable,
    /// UV light (goal) position.
    pub goal: DVec2,
    /// IR light position.
    pub ir_light: DVec2,
    /// Footprint radius r.
    pub footprint_r: f64,
    /// `goal_radius^2`.
    pub goal_radius_sq: f64,
    /// Farthest a block centre can be from a feeler's mount and still be touched.
    pub feeler_reach_sq: f64,
    /// Largest `|s|` of any gait.
    pub max_gait_step: f64,
}

impl World {
    /// Builds the world and its derived values.
    pub fn new(
        colony: ColonyParams,
        robot: RobotParams,
        sensors: SensorParams,
        gaits: GaitTable,
    ) -> Self {
        let reach = sensors.tactile_length + colony.block_size * std::f64::consts::FRAC_1_SQRT_2;
        Self {
            goal: DVec2::from(colony.goal),
            ir_light: DVec2::from(colony.ir_light),
            footprint_r: robot.footprint_radius_sq.sqrt(),
            goal_radius_sq: colony.goal_radius * colony.goal_radius,
            feeler_reach_sq: reach * reach * (1.0 + 1e-9),
            max_gait_step: gaits.gaits.iter().map(|g| g.s.abs()).fold(0.0, f64::max),
            colony,
            robot,
            sensors,
            gaits,
        }
    }

    /// The squared distance from the robot's centre beyond which a block can neither touch a
    /// feeler nor collide with this step's footprint (gait displacement noise up to
    /// `noise_s`), with a safety margin.
    pub fn near_radius_sq(&self, noise_s: f64) -> f64 {
        let half_diag = self.colony.block_size * std::f64::consts::FRAC_1_SQRT_2;
        let feeler =
            self.robot.base_size * std::f64::consts::FRAC_1_SQRT_2 + self.sensors.tactile_length;
        let footprint = self.footprint_r + self.max_gait_step + noise_s;
        let r = feeler.max(footprint) + half_diag + 1e-6;
        r * r * (1.0 + 1e-9)
    }

    /// Whether the footprint centred on `p` overlaps a block (positive area) or reaches
    /// strictly past a wall. Touching is free.
    #[inline]
    pub fn collides(&self, p: DVec2, blocks: &[Block]) -> bool {
        let r = self.footprint_r;
        let size = self.colony.size;
        if p.x < r || p.y < r || p.x > size - r || p.y > size - r {
            return true;
        }
        let r_sq = self.robot.footprint_radius_sq;
        blocks.iter().any(|b| b.dist_sq(p) < r_sq)
    }

    /// One step from `pose` with displacement `s` and turn `dtheta` (noise already added),
    /// resolving collisions by full step, slides, then turning in place (docs/model.md, "Collisions").
    pub fn step(&self, pose: Pose, s: f64, dtheta: f64, blocks: &[Block]) -> Pose {
        self.step_from(pose, s, dtheta, blocks).0
    }

    /// [`World::step`], also returning the new forward vector (the next step's sensing
    /// needs it).
    ///
    /// The new forward vector and the mid-step direction are two independent sin/cos
    /// evaluations, so the CPU overlaps them: the step's dependency chain (sense, decide,
    /// move, sense again) is what limits speed, not the instruction count.
    #[inline]
    pub fn step_from(&self, pose: Pose, s: f64, dtheta: f64, blocks: &[Block]) -> (Pose, DVec2) {
        let heading = wrap_deg(pose.heading + dtheta);
        let (sin, cos) = sin_cos_deg(heading);
        let new_forward = DVec2::new(cos, sin);
        let (sm, cm) = sin_cos_deg(pose.heading + dtheta * 0.5);
        let mid = DVec2::new(cm, sm);
        let (dx, dy) = (s * mid.x, s * mid.y);
        let p = pose.pos;
        let full = DVec2::new(p.x + dx, p.y + dy);
        let pos = if !self.collides(full, blocks) {
            full
        } else {
            let (first, second) = if dx.abs() >= dy.abs() {
                (DVec2::new(p.x + dx, p.y), DVec2::new(p.x, p.y + dy))
            } else {
                (DVec2::new(p.x, p.y + dy), DVec2::new(p.x + dx, p.y))
            };
            if !self.collides(first, blocks) {
                first
            } else if !self.collides(second, blocks) {
                second
            } else {
                p
            }
        };
        (Pose { pos, heading }, new_forward)
    }

    /// Whether a position is within the goal radius (`<=`).
    #[inline]
    pub fn at_goal(&self, p: DVec2) -> bool {
        (p - self.goal).length_squared() <= self.goal_radius_sq
    }
}
