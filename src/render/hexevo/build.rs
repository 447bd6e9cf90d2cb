//! Builds a [`ColonyScene`] from simulation data: the colony, the blocks as placed in a
//! trial, the lights, the best design's paths and the robot with its sensor cones and
//! feelers at one replay frame.
//!
//! One builder for the studio's colony view, `hexevo render` and the paper's figures.

use glam::{DVec2, Vec2};

use crate::render::engine::scene::{Color, Path, Rect, Shape, Width};
use crate::render::hexevo::colony::{
    time_path, ColonyScene, DrawnPose, Light, Robot, Sensor, SensorShape,
};
use crate::render::theme;
use crate::sim::sensor::{mount, SensorKind};
use crate::sim::trial::Frame;
use crate::sim::{Block, Design, Trajectory, World, SLOT_COUNT};

/// How the shown trial's path is coloured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PathColoring {
    /// Blue at the start to red at the end.
    #[default]
    Time,
    /// By the gait in use: straight, left turns, right turns, reverse.
    Gait,
}

pub use crate::render::theme::{floor_for, gait_color};

/// The gait colours as legend entries.
pub fn gait_legend() -> Vec<crate::render::figure::LegendEntry> {
    use crate::render::figure::{LegendEntry, Swatch};
    vec![
        LegendEntry::new(Swatch::Line(gait_color(0)), "straight"),
        LegendEntry::new(Swatch::Ramp(gait_color(1), gait_color(7)), "left-1..7"),
        LegendEntry::new(Swatch::Ramp(gait_color(8), gait_color(14)), "right-1..7"),
        LegendEntry::new(Swatch::Line(gait_color(15)), "reverse"),
    ]
}

/// What to draw in the colony view.
#[derive(Clone, Copy, Debug)]
pub struct SceneInput<'a> {
    /// The world (colony size, lights, sensor geometry).
    pub world: &'a World,
    /// Nominal block centres (drawn when there is no trajectory).
    pub nominal_blocks: &'a [[f64; 2]],
    /// The design's recorded trials (may be empty).
    pub trials: &'a [Trajectory],
    /// The trial shown in detail (its blocks, its robot).
    pub trial: usize,
    /// The replay frame of that trial (clamped).
    pub frame: usize,
    /// The design whose sensors are drawn on the robot.
    pub design: Option<&'a Design>,
    /// A sensor slot to emphasise (selected in the genome inspector).
    pub highlight_slot: Option<usize>,
    /// Faint paths of the whole population, if shown.
    pub population: Option<&'a [Vec<[f32; 2]>]>,
    /// Dark colours.
    pub dark: bool,
    /// How the shown trial's path is coloured.
    pub coloring: PathColoring,
    /// Whether the selected trial's path is split at `frame`: the part travelled drawn as
    /// usual, the part to come thin and faint (a replay animation's frames; a figure and
    /// the studio's view draw the whole path alike).
    pub split_at_frame: bool,
}

impl<'a> SceneInput<'a> {
    /// The colony of `world` with the blocks at `nominal_blocks` and nothing else: no
    /// trials (trial 0, frame 0), no design, no highlight, no population, light colours,
    /// the path coloured by time and not split. The methods below set the rest.
    pub fn new(world: &'a World, nominal_blocks: &'a [[f64; 2]]) -> Self {
        SceneInput {
            world,
            nominal_blocks,
            trials: &[],
            trial: 0,
            frame: 0,
            design: None,
            highlight_slot: None,
            population: None,
            dark: false,
            coloring: PathColoring::Time,
            split_at_frame: false,
        }
    }
    /// With the design's recorded `trials`.
    pub fn trials(mut self, trials: &'a [Trajectory]) -> Self {
        self.trials = trials;
        self
    }
    /// Showing trial `trial` at replay frame `frame`.
    pub fn at(mut self, trial: usize, frame: usize) -> Self {
        self.trial = trial;
        self.frame = frame;
        self
    }
    /// With `design`'s sensors drawn on the robot (`None`: no robot).
    pub fn design(mut self, design: Option<&'a Design>) -> Self {
        self.design = design;
        self
    }
    /// With sensor slot `slot` emphasised.
    pub fn highlight_slot(mut self, slot: Option<usize>) -> Self {
        self.highlight_slot = slot;
        self
    }
    /// With the population's faint paths.
    pub fn population(mut self, paths: Option<&'a [Vec<[f32; 2]>]>) -> Self {
        self.population = paths;
        self
    }
    /// In dark colours (`true`) or light ones.
    pub fn dark(mut self, dark: bool) -> Self {
        self.dark = dark;
        self
    }
    /// With the shown trial's path coloured by `coloring`.
    pub fn coloring(mut self, coloring: PathColoring) -> Self {
        self.coloring = coloring;
        self
    }
    /// With the shown trial's path split at the frame (see [`SceneInput::split_at_frame`]).
    pub fn split_at_frame(mut self, split: bool) -> Self {
        self.split_at_frame = split;
        self
    }
}

fn v2(p: glam::DVec2) -> Vec2 {
    Vec2::new(p.x as f32, p.y as f32)
}

/// The sensors of `design` as drawn on the robot at `frame` of `trial`: enabled slots
/// only, with the trial's effective ranges and spreads, detecting ones flagged.
pub fn sensors_of(
    world: &World,
    design: &Design,
    geometry: &[(f64, f64); SLOT_COUNT],
    frame: Option<&Frame>,
) -> Vec<(usize, Sensor)> {
    let base = world.robot.base_size;
    let mut out = Vec::new();
    for (slot, gene) in design.sensors.iter().enumerate() {
        if !gene.enabled {
            continue;
        }
        let m = v2(mount(slot, base));
        let angle = gene.angle_deg as f32;
        let detecting = frame.is_some_and(|f| f.detections[slot]);
        let (range, spread) = geometry[slot];
        let s = match SensorKind::of_slot(slot) {
            SensorKind::Tactile => {
                Sensor::feeler(m, angle, world.sensors.tactile_length as f32, detecting)
            }
            kind => {
                if range <= 0.0 {
                    continue;
                }
                Sensor::cone(kind, m, angle, range as f32, spread as f32, detecting)
            }
        };
        out.push((slot, s));
    }
    out
}

/// Nominal sensor geometry (range, spread) of `design`, for a design shown without a
/// recorded trial.
pub fn nominal_geometry(world: &World, design: &Design) -> [(f64, f64); SLOT_COUNT] {
    let mut g = [(0.0, 0.0); SLOT_COUNT];
    for (slot, e) in g.iter_mut().enumerate() {
        *e = (
            design.range(slot, &world.sensors),
            world.sensors.light_spread_deg,
        );
    }
    g
}

/// Builds the scene.
pub fn build_scene(input: &SceneInput<'_>) -> ColonyScene {
    let w = input.world;
    let mut s = ColonyScene::of_world(w);
    s.background = None;
    s.floor = Some(floor_for(input.dark, w.colony.grid as f32));
    s.camera = s.fitted_camera();
    s.style = theme::style_for(input.dark);
    let trial = input
        .trials
        .get(input.trial.min(input.trials.len().saturating_sub(1)));
    match trial {
        Some(t) => s.blocks.extend(t.blocks.iter().copied()),
        None => s.blocks.extend(
            input
                .nominal_blocks
                .iter()
                .map(|&c| Block::new(DVec2::from(c), w.colony.block_size)),
        ),
    }
    s.lights
        .push(Light::ir(w.ir_light.x as f32, w.ir_light.y as f32));
    s.lights.push(Light::uv_goal(
        w.goal.x as f32,
        w.goal.y as f32,
        w.colony.goal_radius as f32,
    ));

    if let Some(pop) = input.population {
        let c = theme::population(input.dark);
        for p in pop {
            if p.len() >= 2 {
                let pts = p.iter().map(|&[x, y]| Vec2::new(x, y)).collect();
                s.paths.push(Path::new(pts, c, Width::Px(1.0)));
            }
        }
    }
    // The other trials faint, the selected one coloured by time.
    for (i, t) in input.trials.iter().enumerate() {
        if Some(i) == Some(input.trial) {
            continue;
        }
        let c = theme::category_color(i + 2).with_alpha(0.45);
        s.paths
            .push(Path::new(t.path().map(v2).collect(), c, Width::Px(1.5)));
    }
    if let (Some(t), Some(design)) = (trial, input.design) {
        let points: Vec<Vec2> = t.path().map(v2).collect();
        let path = match input.coloring {
            PathColoring::Time => time_path(points, Width::Px(2.5)),
            PathColoring::Gait => {
                // Point k ends step k, walked with frame k's gait (the start takes step 1's).
                let gait = |k: usize| t.frames.get(k.max(1)).and_then(|f| f.gait).unwrap_or(0);
                let colors = (0..points.len()).map(|k| gait_color(gait(k))).collect();
                Path {
                    points,
                    colors,
                    width: Width::Px(2.5),
                }
            }
        };
        let k = input.frame.min(t.frames.len().saturating_sub(1));
        if input.split_at_frame && k + 1 < path.points.len() {
            // The part to come: the same colours, faint and thin, from the robot on.
            let colors: Vec<Color> = (k..path.points.len())
                .map(|i| path.color_at(i).with_alpha(0.3))
                .collect();
            s.paths.push(Path {
                points: path.points[k..].to_vec(),
                colors,
                width: Width::Px(1.0),
            });
            let colors = (0..=k).map(|i| path.color_at(i)).collect();
            s.paths.push(Path {
                points: path.points[..=k].to_vec(),
                colors,
                width: path.width,
            });
        } else {
            s.paths.push(path);
        }
        if let Some(f) = t.frames.get(k) {
            let sensors = sensors_of(w, design, &t.sensor_geometry, Some(f));
            let mut robot = Robot::new(f.pose, w.robot.base_size as f32);
            robot.sensors = sensors.iter().map(|(_, s)| *s).collect();
            if let Some(slot) = input.highlight_slot {
                if let Some((_, hs)) = sensors.iter().find(|(i, _)| *i == slot) {
                    s.shapes.extend(highlight_shapes(&robot, hs, input.dark));
                }
                let m = robot.to_world(v2(mount(slot, w.robot.base_size)));
                let (fill, stroke) = theme::mount_mark(input.dark);
                s.shapes.push(Shape::Circle {
                    center: m,
                    radius: Width::Units(3.0),
                    fill,
                    stroke,
                    stroke_width: Width::Px(1.0),
                });
            }
            s.robots.push(robot);
        }
    }
    clip_to_walls(&mut s, theme::surround(input.dark));
    s
}

/// What the world editor can select and drag in the colony view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EditItem {
    /// Block `i` of the environment.
    Block(usize),
    /// The UV light, the goal.
    Goal,
    /// The IR light.
    IrLight,
    /// The start area.
    Start,
}

/// What the world editor draws over a colony scene.
#[derive(Clone, Copy, Debug)]
pub struct EditMarks<'a> {
    /// The world edited (its colony, lights and start area).
    pub world: &'a World,
    /// The nominal block centres.
    pub blocks: &'a [[f64; 2]],
    /// The selected item, outlined in the theme's highlight.
    pub selected: Option<EditItem>,
    /// The item the editor's check fails on, outlined in the theme's invalid colour.
    pub invalid: Option<EditItem>,
    /// Dark colours.
    pub dark: bool,
}

/// Radius of the editor's handles on the lights and the start area, in colony units.
const HANDLE_RADIUS: f32 = 4.0;

/// Adds the world editor's marks to a colony scene: each block's jitter box (every square
/// the block can cover once jittered and clamped, the box validation checks), a handle on
/// each light and on the start area's centre, the selected item in the highlight colour and
/// the item that fails validation in the invalid colour. Drawn after [`clip_to_walls`], so
/// a handle on a wall stays whole.
pub fn add_edit_marks(scene: &mut ColonyScene, m: &EditMarks<'_>) {
    let colony = &m.world.colony;
    let h = colony.block_size * 0.5;
    let jitter = theme::edit_jitter(m.dark);
    let hl = theme::highlight(m.dark);
    let bad = theme::invalid(m.dark);
    let mark = |item: EditItem| {
        if m.invalid == Some(item) {
            Some(bad)
        } else if m.selected == Some(item) {
            Some(hl)
        } else {
            None
        }
    };
    let outline = |min: Vec2, max: Vec2, color: Color, width: f32| Shape::Rect {
        rect: Rect::new(min.x, min.y, max.x, max.y),
        fill: Color::TRANSPARENT,
        stroke: color,
        stroke_width: Width::Px(width),
    };
    for (i, &c) in m.blocks.iter().enumerate() {
        let (lo, hi) = crate::sim::env::jitter_bounds(DVec2::from(c), colony);
        let (lo, hi) = (
            v2(lo) - Vec2::splat(h as f32),
            v2(hi) + Vec2::splat(h as f32),
        );
        scene.shapes.push(outline(lo, hi, jitter, 1.0));
        if let Some(color) = mark(EditItem::Block(i)) {
            let c = Vec2::new(c[0] as f32, c[1] as f32);
            let half = Vec2::splat(h as f32);
            scene.shapes.push(outline(c - half, c + half, color, 2.5));
        }
    }
    let sp = m.world.robot.start_spread as f32;
    let start = Vec2::new(m.world.robot.start[0] as f32, m.world.robot.start[1] as f32);
    if let Some(color) = mark(EditItem::Start) {
        scene.shapes.push(outline(
            start - Vec2::splat(sp),
            start + Vec2::splat(sp),
            color,
            2.5,
        ));
    }
    let (fill, stroke) = theme::edit_handle(m.dark);
    for (item, p) in [
        (EditItem::Start, start),
        (EditItem::IrLight, v2(m.world.ir_light)),
        (EditItem::Goal, v2(m.world.goal)),
    ] {
        let marked = mark(item);
        scene.shapes.push(Shape::Circle {
            center: p,
            radius: Width::Units(HANDLE_RADIUS),
            fill: marked.unwrap_or(fill),
            stroke,
            stroke_width: Width::Px(1.5),
        });
    }
}

/// Clips what reaches past the colony walls (sensor cones, a highlighted cone's outline)
/// by covering everything outside the walls with `surround`, the colour drawn around the
/// colony. The covers are shapes, so they lie above the robots and below any text labels
/// (a figure's tick labels stay visible). Every colony scene, in the studio and in the
/// figures, is clipped here.
pub fn clip_to_walls(scene: &mut ColonyScene, surround: Color) {
    let inner = scene.colony.expand(scene.wall_thickness());
    // Far enough out to cover any cone from inside the colony (the longest light range is
    // 434 cm); beyond that the view shows its surround colour anyway. Not much further: a
    // much larger SDF rectangle loses precision on lavapipe and misses the wall's edge.
    let outer = scene
        .colony
        .expand(scene.colony.width().max(scene.colony.height()) * 1.6);
    for rect in inner.frame_to(outer) {
        scene.shapes.push(Shape::Rect {
            rect,
            fill: surround,
            stroke: Color::TRANSPARENT,
            stroke_width: Width::Px(0.0),
        });
    }
}

/// Outline shapes drawn over a selected sensor (in colony coordinates).
fn highlight_shapes(robot: &Robot, s: &Sensor, dark: bool) -> Vec<Shape> {
    let pose = DrawnPose::of(&robot.pose);
    let color = theme::highlight(dark);
    let width = Width::Px(2.5);
    match s.shape {
        SensorShape::Feeler { start, end } => vec![Shape::Line {
            a: pose.to_world(start),
            b: pose.to_world(end),
            color,
            width,
        }],
        SensorShape::Cone {
            mount,
            angle_deg,
            range,
            spread_deg,
        } => {
            let apex = pose.to_world(mount);
            let edge = |da: f32| {
                let a = (angle_deg + da).to_radians();
                pose.to_world(mount + Vec2::new(a.cos(), a.sin()) * range)
            };
            let half = spread_deg * 0.5;
            vec![
                Shape::Line {
                    a: apex,
                    b: edge(-half),
                    color,
                    width,
                },
                Shape::Line {
                    a: apex,
                    b: edge(half),
                    color,
                    width,
                },
            ]
        }
    }
}
