//! Plain-data description of what to draw. Everything is in colony units (cm), origin at
//! the top-left of the colony, x right, y DOWN. Headings are in degrees, 0 = +x, and growing
//! heading turns clockwise on screen (forward vector = (cos h, sin h)).
//!
//! This module depends on nothing else in the crate, so scenes can be built from
//! simulation data, test fixtures or by hand.

use glam::Vec2;

/// An sRGB colour with straight (non-premultiplied) alpha, each channel in 0..=1.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Color {
    /// Red, sRGB, 0..=1.
    pub r: f32,
    /// Green, sRGB, 0..=1.
    pub g: f32,
    /// Blue, sRGB, 0..=1.
    pub b: f32,
    /// Alpha (straight), 0..=1.
    pub a: f32,
}

impl Color {
    /// Opaque white.
    pub const WHITE: Color = Color::rgb(1.0, 1.0, 1.0);
    /// Opaque black.
    pub const BLACK: Color = Color::rgb(0.0, 0.0, 0.0);
    /// Fully transparent.
    pub const TRANSPARENT: Color = Color::rgba(0.0, 0.0, 0.0, 0.0);

    /// An opaque colour from sRGB channels in 0..=1.
    pub const fn rgb(r: f32, g: f32, b: f32) -> Color {
        Color { r, g, b, a: 1.0 }
    }
    /// A colour from sRGB channels and straight alpha in 0..=1.
    pub const fn rgba(r: f32, g: f32, b: f32, a: f32) -> Color {
        Color { r, g, b, a }
    }
    /// `0xRRGGBB`, opaque.
    pub const fn hex(rgb: u32) -> Color {
        Color {
            r: ((rgb >> 16) & 0xff) as f32 / 255.0,
            g: ((rgb >> 8) & 0xff) as f32 / 255.0,
            b: (rgb & 0xff) as f32 / 255.0,
            a: 1.0,
        }
    }
    /// The same colour with alpha `a`.
    pub const fn with_alpha(self, a: f32) -> Color {
        Color { a, ..self }
    }
    /// Multiply alpha by `f`.
    pub fn fade(self, f: f32) -> Color {
        Color {
            a: self.a * f,
            ..self
        }
    }
    /// Interpolate in sRGB space (t clamped to 0..=1).
    pub fn lerp(self, other: Color, t: f32) -> Color {
        let t = t.clamp(0.0, 1.0);
        Color {
            r: self.r + (other.r - self.r) * t,
            g: self.g + (other.g - self.g) * t,
            b: self.b + (other.b - self.b) * t,
            a: self.a + (other.a - self.a) * t,
        }
    }
    /// Mix towards white by `t`.
    pub fn lighten(self, t: f32) -> Color {
        self.lerp(Color::WHITE.with_alpha(self.a), t)
    }
    /// sRGB bytes with straight alpha.
    pub fn to_rgba8(self) -> [u8; 4] {
        let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        [q(self.r), q(self.g), q(self.b), q(self.a)]
    }
    /// Linear-light, premultiplied RGBA (what the shaders blend with).
    pub fn to_linear_premul(self) -> [f32; 4] {
        let a = self.a.clamp(0.0, 1.0);
        [
            srgb_to_linear(self.r) * a,
            srgb_to_linear(self.g) * a,
            srgb_to_linear(self.b) * a,
            a,
        ]
    }
}

/// sRGB transfer function, decode.
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

pub use crate::render::theme::{category_color, time_color};

/// Axis-aligned rectangle, `min` = top-left (smallest x and y).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rect {
    /// Smallest x and y (top-left).
    pub min: Vec2,
    /// Largest x and y (bottom-right).
    pub max: Vec2,
}

impl Rect {
    /// The rectangle from corner (x0, y0) to corner (x1, y1), in any order.
    pub fn new(x0: f32, y0: f32, x1: f32, y1: f32) -> Rect {
        Rect {
            min: Vec2::new(x0.min(x1), y0.min(y1)),
            max: Vec2::new(x0.max(x1), y0.max(y1)),
        }
    }
    /// The rectangle of `size` centred on `c`.
    pub fn from_center_size(c: Vec2, size: Vec2) -> Rect {
        Rect {
            min: c - size * 0.5,
            max: c + size * 0.5,
        }
    }
    /// Width (max.x - min.x).
    pub fn width(&self) -> f32 {
        self.max.x - self.min.x
    }
    /// Height (max.y - min.y).
    pub fn height(&self) -> f32 {
        self.max.y - self.min.y
    }
    /// Width and height.
    pub fn size(&self) -> Vec2 {
        self.max - self.min
    }
    /// The centre point.
    pub fn center(&self) -> Vec2 {
        (self.min + self.max) * 0.5
    }
    /// Grown by `by` on every side (shrunk if negative).
    pub fn expand(&self, by: f32) -> Rect {
        Rect {
            min: self.min - Vec2::splat(by),
            max: self.max + Vec2::splat(by),
        }
    }
    /// Whether `p` lies inside or on the edge.
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.y >= self.min.y && p.x <= self.max.x && p.y <= self.max.y
    }
}

/// A length either in output pixels (scaled by the viewport's `px_scale`) or colony units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Width {
    /// Pixels (multiplied by the viewport's pixel scale).
    Px(f32),
    /// Colony units (scaled with the camera).
    Units(f32),
}

/// Floor, light grid and walls of the colony.
#[derive(Clone, Debug, PartialEq)]
pub struct Floor {
    /// Floor colour.
    pub color: Color,
    /// Grid spacing in colony units; 0 disables the grid.
    pub grid_spacing: f32,
    /// Grid line colour.
    pub grid_color: Color,
    /// Grid line width.
    pub grid_width: Width,
    /// Wall thickness in colony units, drawn outside the colony rectangle.
    pub wall_thickness: f32,
    /// Wall colour.
    pub wall_color: Color,
}

impl Default for Floor {
    fn default() -> Self {
        crate::render::theme::light_floor()
    }
}

/// An axis-aligned square obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    /// Centre in colony units.
    pub center: Vec2,
    /// Side length in colony units.
    pub side: f32,
}

impl Block {
    /// A block of the standard side centred on (x, y).
    pub fn new(x: f32, y: f32) -> Block {
        Block {
            center: Vec2::new(x, y),
            side: 30.0,
        }
    }
}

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
    /// Goal radius circle (15 for the UV goal), drawn as an outline.
    pub goal_radius: Option<f32>,
}

impl Light {
    /// An IR light at (x, y).
    pub fn ir(x: f32, y: f32) -> Light {
        Light {
            kind: LightKind::Ir,
            pos: Vec2::new(x, y),
            glow_radius: 70.0,
            goal_radius: None,
        }
    }
    /// UV goal light with the default 15-unit goal circle.
    pub fn uv_goal(x: f32, y: f32) -> Light {
        Light {
            kind: LightKind::Uv,
            pos: Vec2::new(x, y),
            glow_radius: 70.0,
            goal_radius: Some(15.0),
        }
    }
}

/// Robot pose: position in colony units, heading in degrees (0 = +x, clockwise on screen).
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// x in colony units.
    pub x: f32,
    /// y in colony units (growing downward).
    pub y: f32,
    /// Heading in degrees: 0 = +x, growing clockwise.
    pub heading_deg: f32,
}

impl Pose {
    /// A pose at (x, y) facing `heading_deg`.
    pub fn new(x: f32, y: f32, heading_deg: f32) -> Pose {
        Pose { x, y, heading_deg }
    }
    /// The position as a vector.
    pub fn pos(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
    /// Unit forward vector (cos h, sin h).
    pub fn forward(&self) -> Vec2 {
        let h = self.heading_deg.to_radians();
        Vec2::new(h.cos(), h.sin())
    }
    /// Robot frame (+x forward, +y right) -> colony frame.
    pub fn to_world(&self, local: Vec2) -> Vec2 {
        let f = self.forward();
        let right = Vec2::new(-f.y, f.x);
        self.pos() + f * local.x + right * local.y
    }
}

/// The kind of a drawn sensor (picks its colour).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum SensorKind {
    /// A tactile feeler.
    Tactile,
    /// An IR light sensor.
    Ir,
    /// A UV light sensor.
    Uv,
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

/// A sensor drawn on a robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensor {
    /// What it senses.
    pub kind: SensorKind,
    /// Its shape in the robot frame.
    pub shape: SensorShape,
    /// Whether it detects something in this frame (drawn stronger).
    pub detecting: bool,
}

/// Default feeler length (cm).
pub const FEELER_LENGTH: f32 = 25.0;

impl Sensor {
    /// Feeler from `mount` at `angle_deg` relative to the heading, `length` long.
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

/// The robot's 30 x 30 base square at a pose, plus its sensors.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// Where it is.
    pub pose: Pose,
    /// Side of the base square (30).
    pub size: f32,
    /// How its body is drawn.
    pub style: RobotStyle,
    /// Overall opacity multiplier (time-lapse outlines use < 1).
    pub alpha: f32,
    /// Body fill; `None` = default.
    pub color: Option<Color>,
    /// Its sensors.
    pub sensors: Vec<Sensor>,
}

impl Robot {
    /// A robot at `pose` with no sensors, in the default size and style.
    pub fn new(pose: Pose) -> Robot {
        Robot {
            pose,
            size: 30.0,
            style: RobotStyle::Solid,
            alpha: 1.0,
            color: None,
            sensors: Vec::new(),
        }
    }
    /// An outline-only ghost at `alpha`, for time-lapse strips.
    pub fn ghost(pose: Pose, alpha: f32) -> Robot {
        Robot {
            style: RobotStyle::Outline,
            alpha,
            ..Robot::new(pose)
        }
    }
    /// The robot with `sensors`.
    pub fn with_sensors(mut self, sensors: Vec<Sensor>) -> Robot {
        self.sensors = sensors;
        self
    }
}

/// A polyline with per-vertex colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// Points in colony units.
    pub points: Vec<Vec2>,
    /// One colour per point, or a single colour for the whole path.
    pub colors: Vec<Color>,
    /// Line width.
    pub width: Width,
}

impl Path {
    /// A path of one colour.
    pub fn new(points: Vec<Vec2>, color: Color, width: Width) -> Path {
        Path {
            points,
            colors: vec![color],
            width,
        }
    }
    /// Colour each vertex by its index along the path with [`time_color`] (blue -> red).
    pub fn colored_by_time(points: Vec<Vec2>, width: Width) -> Path {
        let n = points.len().max(2) - 1;
        let colors = (0..points.len())
            .map(|i| time_color(i as f32 / n as f32))
            .collect();
        Path {
            points,
            colors,
            width,
        }
    }
    /// The colour at point `i` (the last colour past the end; black if none).
    pub fn color_at(&self, i: usize) -> Color {
        match self.colors.len() {
            0 => Color::BLACK,
            1 => self.colors[0],
            n => self.colors[i.min(n - 1)],
        }
    }
    /// Number of segments this path draws (points - 1).
    pub fn segment_count(&self) -> usize {
        self.points.len().saturating_sub(1)
    }
}

/// A generic primitive drawn above robots (legend swatches, annotations, markers).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A rectangle.
    Rect {
        /// Where.
        rect: Rect,
        /// Fill.
        fill: Color,
        /// Outline.
        stroke: Color,
        /// Outline width.
        stroke_width: Width,
    },
    /// A circle.
    Circle {
        /// Centre.
        center: Vec2,
        /// Radius in colony units.
        radius: f32,
        /// Fill.
        fill: Color,
        /// Outline.
        stroke: Color,
        /// Outline width.
        stroke_width: Width,
    },
    /// A straight line.
    Line {
        /// Start.
        a: Vec2,
        /// End.
        b: Vec2,
        /// Colour.
        color: Color,
        /// Width.
        width: Width,
    },
}

/// Where a label's `pos` is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// Colony units, transformed by the camera.
    Colony,
    /// Pixels from the viewport's top-left corner (scaled by `px_scale`).
    Pixels,
}

/// Which point of the text box sits at `pos`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Anchor {
    /// The text's top-left corner.
    #[default]
    TopLeft,
    /// The middle of its top edge.
    TopCenter,
    /// Its top-right corner.
    TopRight,
    /// The middle of its left edge.
    CenterLeft,
    /// Its centre.
    Center,
    /// The middle of its right edge.
    CenterRight,
    /// Its bottom-left corner.
    BottomLeft,
    /// The middle of its bottom edge.
    BottomCenter,
    /// Its bottom-right corner.
    BottomRight,
}

impl Anchor {
    /// Fraction of the text box (width, height) to the left of / above `pos`.
    pub fn fraction(self) -> Vec2 {
        use Anchor::*;
        let fx = match self {
            TopLeft | CenterLeft | BottomLeft => 0.0,
            TopCenter | Center | BottomCenter => 0.5,
            _ => 1.0,
        };
        let fy = match self {
            TopLeft | TopCenter | TopRight => 0.0,
            CenterLeft | Center | CenterRight => 0.5,
            _ => 1.0,
        };
        Vec2::new(fx, fy)
    }
}

/// A text label.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// The text.
    pub text: String,
    /// Anchor position, in `space`.
    pub pos: Vec2,
    /// Whether `pos` is in colony units or pixels.
    pub space: Space,
    /// Which point of the text lies at `pos`.
    pub anchor: Anchor,
    /// Font size in pixels (scaled by the viewport's `px_scale`).
    pub size_px: f32,
    /// Text colour.
    pub color: Color,
}

impl Label {
    /// A label of `size_px` pixels at `pos`, anchored top-left, in the theme's ink.
    pub fn new(text: impl Into<String>, pos: Vec2, space: Space, size_px: f32) -> Label {
        Label {
            text: text.into(),
            pos,
            space,
            anchor: Anchor::TopLeft,
            size_px,
            color: crate::render::theme::INK,
        }
    }
    /// The label anchored at `anchor`.
    pub fn anchored(mut self, anchor: Anchor) -> Label {
        self.anchor = anchor;
        self
    }
    /// The label in `color`.
    pub fn colored(mut self, color: Color) -> Label {
        self.color = color;
        self
    }
}

/// Colours used for the fixed parts of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Block fill.
    pub block_fill: Color,
    /// Block outline.
    pub block_stroke: Color,
    /// Start area fill.
    pub start_fill: Color,
    /// Start area outline.
    pub start_stroke: Color,
    /// The IR light's glow.
    pub ir_glow: Color,
    /// The UV light's glow.
    pub uv_glow: Color,
    /// The IR light's dot.
    pub ir_light: Color,
    /// The UV light's (the goal's) dot.
    pub uv_light: Color,
    /// The goal circle's outline.
    pub goal_stroke: Color,
    /// Robot body fill.
    pub robot_fill: Color,
    /// Robot body outline.
    pub robot_stroke: Color,
    /// Tactile feelers.
    pub tactile: Color,
    /// IR sensors.
    pub ir_sensor: Color,
    /// UV sensors.
    pub uv_sensor: Color,
}

impl Default for Style {
    fn default() -> Self {
        crate::render::theme::light_style()
    }
}

impl Style {
    /// The colour of a sensor of `kind`.
    pub fn sensor_color(&self, kind: SensorKind) -> Color {
        match kind {
            SensorKind::Tactile => self.tactile,
            SensorKind::Ir => self.ir_sensor,
            SensorKind::Uv => self.uv_sensor,
        }
    }
}

/// Maps a region of the scene onto a pixel viewport, preserving aspect ratio.
///
/// At `zoom == 1` the whole of `view` fits in the viewport, centred. `center` is the scene
/// point shown at the viewport centre (pan); `zoom > 1` magnifies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The area the camera fits into the viewport (colony units).
    pub view: Rect,
    /// The point at the viewport's centre (colony units).
    pub center: Vec2,
    /// Magnification over the fitted view (1 = fit).
    pub zoom: f32,
}

impl Camera {
    /// A camera showing all of `view`, centred.
    pub fn fit(view: Rect) -> Camera {
        Camera {
            view,
            center: view.center(),
            zoom: 1.0,
        }
    }
    /// Pixels per scene unit in `vp`.
    pub fn scale(&self, vp: &Viewport) -> f32 {
        let sx = vp.rect.width() / self.view.width().max(1e-6);
        let sy = vp.rect.height() / self.view.height().max(1e-6);
        sx.min(sy) * self.zoom
    }
    /// Scene point -> target pixel (y down both ways).
    pub fn to_pixel(&self, p: Vec2, vp: &Viewport) -> Vec2 {
        vp.rect.center() + (p - self.center) * self.scale(vp)
    }
    /// Target pixel -> scene point.
    pub fn to_scene(&self, px: Vec2, vp: &Viewport) -> Vec2 {
        self.center + (px - vp.rect.center()) / self.scale(vp)
    }
    /// Pan by a drag of `delta_px` pixels (content follows the pointer).
    pub fn pan_pixels(&mut self, delta_px: Vec2, vp: &Viewport) {
        self.center -= delta_px / self.scale(vp);
    }
    /// Zoom by `factor` keeping the scene point under `px` fixed.
    pub fn zoom_about(&mut self, factor: f32, px: Vec2, vp: &Viewport) {
        let anchor = self.to_scene(px, vp);
        self.zoom = (self.zoom * factor).clamp(1e-3, 1e4);
        let moved = self.to_scene(px, vp);
        self.center += anchor - moved;
    }
}

/// Where in the render target a scene goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    /// Pixel rectangle inside the target (pixels, y down).
    pub rect: Rect,
    /// Size in pixels of the whole target (or of the render pass viewport, e.g. an egui
    /// callback rect).
    pub target_size: [u32; 2],
    /// Multiplier for all pixel widths and font sizes (DPI / figure resolution scale).
    pub px_scale: f32,
    /// Clip drawing to `rect` with a scissor rect. Leave false inside an egui callback
    /// (egui already clips, and scissor coordinates there are framebuffer-relative).
    pub clip: bool,
}

impl Viewport {
    /// The whole target. `px_scale` is 1 up to 512 px and grows with the smaller side above
    /// that, so a 4096 px image looks like a 512 px one, only sharper.
    pub fn full(width: u32, height: u32) -> Viewport {
        Viewport {
            rect: Rect::new(0.0, 0.0, width as f32, height as f32),
            target_size: [width, height],
            px_scale: auto_px_scale(width, height),
            clip: false,
        }
    }
    /// A viewport of `rect` inside a target of `target_size` pixels, at `px_scale`.
    pub fn sub(rect: Rect, target_size: [u32; 2], px_scale: f32) -> Viewport {
        Viewport {
            rect,
            target_size,
            px_scale,
            clip: true,
        }
    }
    /// The viewport with pixel scale `s` (line widths and text sizes in pixels are multiplied by it).
    pub fn with_px_scale(mut self, s: f32) -> Viewport {
        self.px_scale = s;
        self
    }
}

/// Default pixel scale for an image of the given size (see [`Viewport::full`]).
pub fn auto_px_scale(width: u32, height: u32) -> f32 {
    (width.min(height) as f32 / 512.0).max(1.0)
}

/// Everything to draw for one colony view.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The colony rectangle (0,0)-(300,300).
    pub colony: Rect,
    /// The camera.
    pub camera: Camera,
    /// Fills the whole viewport first; `None` leaves what is there.
    pub background: Option<Color>,
    /// The floor with its grid and walls, if drawn.
    pub floor: Option<Floor>,
    /// The start area, if drawn.
    pub start_area: Option<Rect>,
    /// Obstacles.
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

/// Colony side (cm).
pub const COLONY_SIZE: f32 = 300.0;

impl Default for Scene {
    fn default() -> Self {
        Scene::colony()
    }
}

impl Scene {
    /// An empty 300 x 300 colony with floor, grid, walls and the default start area
    /// [30,50] x [140,160]; camera fits the colony plus walls.
    pub fn colony() -> Scene {
        let colony = Rect::new(0.0, 0.0, COLONY_SIZE, COLONY_SIZE);
        let floor = Floor::default();
        Scene {
            colony,
            camera: Camera::fit(colony.expand(floor.wall_thickness + 2.0)),
            background: Some(Color::WHITE),
            floor: Some(floor),
            start_area: Some(Rect::new(30.0, 140.0, 50.0, 160.0)),
            blocks: Vec::new(),
            lights: Vec::new(),
            paths: Vec::new(),
            robots: Vec::new(),
            shapes: Vec::new(),
            labels: Vec::new(),
            style: Style::default(),
        }
    }
    /// Nothing but a coordinate system over `rect` (no floor, background, start area). With
    /// `rect` = (0,0)-(w,h) and a full viewport of w x h this is a pixel-space overlay.
    pub fn blank(rect: Rect) -> Scene {
        Scene {
            colony: rect,
            camera: Camera::fit(rect),
            background: None,
            floor: None,
            start_area: None,
            ..Scene::colony()
        }
    }
    /// Total path segments (for sizing / stats).
    pub fn segment_count(&self) -> usize {
        self.paths.iter().map(Path::segment_count).sum()
    }
}

#[cfg(test)]
mod camera_tests {
    use super::*;

    fn vp(w: u32, h: u32) -> Viewport {
        Viewport::full(w, h)
    }

    #[test]
    fn camera_maps_colony_to_pixels_y_down() {
        let cam = Camera::fit(Rect::new(0.0, 0.0, 300.0, 300.0));
        let v = vp(600, 600);
        assert_eq!(cam.scale(&v), 2.0);
        assert_eq!(cam.to_pixel(Vec2::new(0.0, 0.0), &v), Vec2::new(0.0, 0.0));
        assert_eq!(
            cam.to_pixel(Vec2::new(300.0, 0.0), &v),
            Vec2::new(600.0, 0.0)
        );
        // y grows downward on screen too.
        assert_eq!(
            cam.to_pixel(Vec2::new(0.0, 300.0), &v),
            Vec2::new(0.0, 600.0)
        );
        assert_eq!(
            cam.to_pixel(Vec2::new(150.0, 75.0), &v),
            Vec2::new(300.0, 150.0)
        );
        let back = cam.to_scene(Vec2::new(300.0, 150.0), &v);
        assert!((back - Vec2::new(150.0, 75.0)).length() < 1e-4);
    }

    #[test]
    fn camera_preserves_aspect_and_centres() {
        let cam = Camera::fit(Rect::new(0.0, 0.0, 300.0, 300.0));
        let v = vp(800, 400);
        assert_eq!(cam.scale(&v), 400.0 / 300.0);
        // Colony centred horizontally: 200 px bars left and right.
        assert_eq!(cam.to_pixel(Vec2::new(0.0, 0.0), &v), Vec2::new(200.0, 0.0));
        assert_eq!(
            cam.to_pixel(Vec2::new(300.0, 300.0), &v),
            Vec2::new(600.0, 400.0)
        );
        // Sub-viewport offset.
        let sub = Viewport::sub(Rect::new(100.0, 50.0, 400.0, 350.0), [800, 400], 1.0);
        assert_eq!(cam.to_pixel(Vec2::ZERO, &sub), Vec2::new(100.0, 50.0));
    }

    #[test]
    fn camera_pan_and_zoom() {
        let mut cam = Camera::fit(Rect::new(0.0, 0.0, 300.0, 300.0));
        let v = vp(300, 300);
        cam.pan_pixels(Vec2::new(10.0, -20.0), &v);
        assert!(
            (cam.to_pixel(Vec2::new(150.0, 150.0), &v) - Vec2::new(160.0, 130.0)).length() < 1e-4
        );
        let cursor = Vec2::new(50.0, 70.0);
        let under = cam.to_scene(cursor, &v);
        cam.zoom_about(2.0, cursor, &v);
        assert_eq!(cam.scale(&v), 2.0);
        assert!((cam.to_pixel(under, &v) - cursor).length() < 1e-3);
    }

    #[test]
    fn pose_frame_heading_clockwise() {
        let p = Pose::new(100.0, 100.0, 90.0);
        // Heading 90 points down the screen (+y); robot's right (+y local) is then -x.
        let f = p.to_world(Vec2::new(10.0, 0.0));
        assert!((f - Vec2::new(100.0, 110.0)).length() < 1e-4);
        let r = p.to_world(Vec2::new(0.0, 10.0));
        assert!((r - Vec2::new(90.0, 100.0)).length() < 1e-4);
    }
}
