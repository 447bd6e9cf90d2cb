//! The colony scene: the floor, the start area, the blocks, the lights (the UV one being the
//! goal), the paths and the robots with their sensors, in colony units (cm, origin at the
//! colony's top-left, y down, headings in degrees growing clockwise on screen).
//!
//! Built from the simulation's own types (`sim::Pose`, `sim::Block`, `sim::SensorKind`), so
//! a drawn pose or block is the simulated one; its sizes come from the world it shows (or
//! the shipped configuration's, [`shipped_world`], for a scene made by hand) and its
//! colours from [`crate::render::theme`]. [`ColonyScene`] is drawn by turning it into the
//! engine's primitives (the `draw` module), so the engine itself knows nothing of any of this.

mod draw;

use std::sync::OnceLock;

use glam::Vec2;

use crate::render::engine::scene::{Camera, Color, Label, Path, Rect, Shape, Width};
use crate::render::theme::{self, Floor, Style};
use crate::sim::{Block, Pose, SensorKind, World};

/// The world of the shipped configuration (`assets/experiment.toml`), parsed once: where a
/// scene made by hand ([`ColonyScene::colony`], [`Robot::new`], the demo) takes its sizes.
pub fn shipped_world() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| crate::experiment::ExperimentConfig::shipped().world())
}

/// Radius of a light's soft glow, in colony units: a look, not the sensors' range.
pub const GLOW_RADIUS: f32 = 70.0;

/// What a light is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum LightKind {
    /// Infra-red point light.
    Ir,
    /// Ultra-violet point light (the goal).
    Uv,
}

/// A light in the colony.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// IR or UV.
    pub kind: LightKind,
    /// Position in colony units.
    pub pos: Vec2,
    /// Radius of the soft glow in colony units.
    pub glow_radius: f32,
    /// The goal's radius, drawn as a circle around the light (the UV light's).
    pub goal_radius: Option<f32>,
}

impl Light {
    /// An IR light at (x, y).
    pub fn ir(x: f32, y: f32) -> Light {
        Light {
            kind: LightKind::Ir,
            pos: Vec2::new(x, y),
            glow_radius: GLOW_RADIUS,
            goal_radius: None,
        }
    }
    /// The UV light at (x, y), the goal, reached within `goal_radius` (the world's
    /// `colony.goal_radius`).
    pub fn uv_goal(x: f32, y: f32, goal_radius: f32) -> Light {
        Light {
            kind: LightKind::Uv,
            pos: Vec2::new(x, y),
            glow_radius: GLOW_RADIUS,
            goal_radius: Some(goal_radius),
        }
    }
}

/// Sensor geometry in the robot frame (+x forward, +y right, units = cm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SensorShape {
    /// A tactile feeler: straight segment from `start` to `end`.
    Feeler {
        /// Where it leaves the body.
        start: Vec2,
        /// Its tip.
        end: Vec2,
    },
    /// A light sensor's field of view: circular sector with apex at `mount`, axis at
    /// `angle_deg` relative to the heading, `range` units long, `spread_deg` full width.
    Cone {
        /// Apex on the body, robot frame.
        mount: Vec2,
        /// Direction in degrees, robot frame (0 = forward, clockwise).
        angle_deg: f32,
        /// Range in colony units.
        range: f32,
        /// Full opening angle in degrees.
        spread_deg: f32,
    },
}

/// One sensor as drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensor {
    /// Its kind (picks its colour).
    pub kind: SensorKind,
    /// Its geometry.
    pub shape: SensorShape,
    /// Whether it detects something now (drawn emphasised).
    pub detecting: bool,
}

impl Sensor {
    /// Feeler from `mount` at `angle_deg` relative to the heading, `length` long (the
    /// world's `sensors.tactile_length`).
    pub fn feeler(mount: Vec2, angle_deg: f32, length: f32, detecting: bool) -> Sensor {
        let a = angle_deg.to_radians();
        Sensor {
            kind: SensorKind::Tactile,
            shape: SensorShape::Feeler {
                start: mount,
                end: mount + Vec2::new(a.cos(), a.sin()) * length,
            },
            detecting,
        }
    }
    /// A light sensor's cone.
    pub fn cone(
        kind: SensorKind,
        mount: Vec2,
        angle_deg: f32,
        range: f32,
        spread_deg: f32,
        detecting: bool,
    ) -> Sensor {
        Sensor {
            kind,
            shape: SensorShape::Cone {
                mount,
                angle_deg,
                range,
                spread_deg,
            },
            detecting,
        }
    }
}

/// How a robot's body is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotStyle {
    /// Filled body with outline and heading mark.
    Solid,
    /// Outline and heading mark only (time-lapse ghosts).
    Outline,
}

/// The robot's square base at a pose, plus its sensors.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// Where it is (the simulation's pose).
    pub pose: Pose,
    /// Side of the base square (the world's `robot.base_size`).
    pub size: f32,
    /// How its body is drawn.
    pub style: RobotStyle,
    /// Overall opacity multiplier (time-lapse outlines use < 1).
    pub alpha: f32,
    /// Body fill; `None` = the style's.
    pub color: Option<Color>,
    /// Its sensors.
    pub sensors: Vec<Sensor>,
}

impl Robot {
    /// A solid robot at `pose` with no sensors, its body `size` colony units square (the
    /// world's `robot.base_size`).
    pub fn new(pose: Pose, size: f32) -> Robot {
        Robot {
            pose,
            size,
            style: RobotStyle::Solid,
            alpha: 1.0,
            color: None,
            sensors: Vec::new(),
        }
    }
    /// An outline-only ghost at `alpha`, for time-lapse strips.
    pub fn ghost(pose: Pose, size: f32, alpha: f32) -> Robot {
        Robot {
            style: RobotStyle::Outline,
            alpha,
            ..Robot::new(pose, size)
        }
    }
    /// The robot with `sensors`.
    pub fn with_sensors(mut self, sensors: Vec<Sensor>) -> Robot {
        self.sensors = sensors;
        self
    }
    /// Its centre in colony units, as drawn.
    pub fn pos(&self) -> Vec2 {
        DrawnPose::of(&self.pose).pos
    }
    /// Its heading in degrees, as drawn.
    pub fn heading_deg(&self) -> f32 {
        self.pose.heading as f32
    }
    /// A point of the robot frame (+x forward, +y right) in colony units, as drawn.
    pub fn to_world(&self, local: Vec2) -> Vec2 {
        DrawnPose::of(&self.pose).to_world(local)
    }
}

/// A pose in the renderer's precision: what every robot-frame point is mapped with.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DrawnPose {
    pub(crate) pos: Vec2,
    pub(crate) heading_deg: f32,
}

impl DrawnPose {
    pub(crate) fn of(p: &Pose) -> DrawnPose {
        DrawnPose {
            pos: Vec2::new(p.pos.x as f32, p.pos.y as f32),
            heading_deg: p.heading as f32,
        }
    }
    /// Unit forward vector (cos h, sin h).
    pub(crate) fn forward(self) -> Vec2 {
        let h = self.heading_deg.to_radians();
        Vec2::new(h.cos(), h.sin())
    }
    /// Robot frame (+x forward, +y right) -> colony frame.
    pub(crate) fn to_world(self, local: Vec2) -> Vec2 {
        let f = self.forward();
        let right = Vec2::new(-f.y, f.x);
        self.pos + f * local.x + right * local.y
    }
}

/// A block's centre and side in colony units, as drawn.
pub fn drawn_block(b: &Block) -> (Vec2, f32) {
    (
        Vec2::new(b.center.x as f32, b.center.y as f32),
        (b.max.x - b.min.x) as f32,
    )
}

/// A path coloured by time: each vertex by its index along the path with
/// [`theme::time_color`] (blue -> red).
pub fn time_path(points: Vec<Vec2>, width: Width) -> Path {
    Path::colored_along(points, width, theme::time_color)
}

/// Everything to draw for one colony view.
#[derive(Clone, Debug, PartialEq)]
pub struct ColonyScene {
    /// The colony rectangle, (0,0)-(size,size).
    pub colony: Rect,
    /// The camera.
    pub camera: Camera,
    /// Fills the whole viewport first; `None` leaves what is there.
    pub background: Option<Color>,
    /// The floor with its grid and walls, if drawn.
    pub floor: Option<Floor>,
    /// The start area, if drawn.
    pub start_area: Option<Rect>,
    /// Obstacles, as placed in the shown trial.
    pub blocks: Vec<Block>,
    /// Lights.
    pub lights: Vec<Light>,
    /// Paths (trajectories).
    pub paths: Vec<Path>,
    /// Robots.
    pub robots: Vec<Robot>,
    /// Extra primitives drawn above robots.
    pub shapes: Vec<Shape>,
    /// Text labels.
    pub labels: Vec<Label>,
    /// Colours of the colony's marks.
    pub style: Style,
}

impl Default for ColonyScene {
    fn default() -> Self {
        ColonyScene::colony()
    }
}

impl ColonyScene {
    /// An empty colony of the shipped world ([`ColonyScene::of_world`]).
    pub fn colony() -> ColonyScene {
        ColonyScene::of_world(shipped_world())
    }
    /// An empty colony of `world`'s size with the light floor (grid every
    /// `colony.grid`), walls, a white background and the start area (`robot.start` +/-
    /// `robot.start_spread`); the camera fits the colony plus walls.
    pub fn of_world(world: &World) -> ColonyScene {
        let size = world.colony.size as f32;
        let colony = Rect::new(0.0, 0.0, size, size);
        let floor = theme::floor_for(false, world.colony.grid as f32);
        let [sx, sy] = world.robot.start;
        let sp = world.robot.start_spread as f32;
        let mut s = ColonyScene {
            colony,
            camera: Camera::fit(colony),
            background: Some(Color::WHITE),
            floor: Some(floor),
            start_area: Some(Rect::new(
                sx as f32 - sp,
                sy as f32 - sp,
                sx as f32 + sp,
                sy as f32 + sp,
            )),
            blocks: Vec::new(),
            lights: Vec::new(),
            paths: Vec::new(),
            robots: Vec::new(),
            shapes: Vec::new(),
            labels: Vec::new(),
            style: Style::default(),
        };
        s.camera = s.fitted_camera();
        s
    }
    /// The walls' thickness in colony units (0 without a floor).
    pub fn wall_thickness(&self) -> f32 {
        self.floor.as_ref().map_or(0.0, |f| f.wall_thickness)
    }
    /// The camera every colony view starts with: the colony, its walls and 2 units around.
    pub fn fitted_camera(&self) -> Camera {
        Camera::fit(self.colony.expand(self.wall_thickness() + 2.0))
    }
    /// Nothing but a coordinate system over `rect` (no floor, background, start area).
    pub fn blank(rect: Rect) -> ColonyScene {
        ColonyScene {
            colony: rect,
            camera: Camera::fit(rect),
            background: None,
            floor: None,
            start_area: None,
            ..ColonyScene::colony()
        }
    }
}
