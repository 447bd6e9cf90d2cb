//! Plain-data description of what to draw: shapes, polylines and text in scene units, seen
//! through a [`Camera`]. Scene units are whatever the caller draws in (the colony's cm, a
//! figure's pixels); x grows right and y DOWN, angles grow clockwise on screen.
//!
//! Nothing here knows what a shape stands for: colours, sizes and the drawing order are
//! the caller's. Anything that can push primitives to a
//! [`Painter`](super::emit::Painter) is drawable ([`Draw`](super::emit::Draw)); a [`Scene`]
//! is the plain list of them.

use glam::Vec2;

pub use super::camera::{auto_px_scale, Camera, Viewport};
pub use super::color::{srgb_to_linear, Color};
pub use super::geom::{Rect, Width};

/// A polyline with per-vertex colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// Points in scene units.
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
    /// Colour each vertex by `color(t)`, `t` its index along the path scaled to 0..=1.
    pub fn colored_along(points: Vec<Vec2>, width: Width, color: impl Fn(f32) -> Color) -> Path {
        let n = points.len().max(2) - 1;
        let colors = (0..points.len())
            .map(|i| color(i as f32 / n as f32))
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

/// One drawing primitive, in scene units. Lengths given as [`Width`] may be pixels.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// An axis-aligned fill with its edges snapped to whole pixels (no outline, no
    /// antialiasing): cheap for large areas such as floors and walls.
    Fill {
        /// Where.
        rect: Rect,
        /// Fill.
        color: Color,
    },
    /// An axis-aligned rectangle with an outline.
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
    /// A rectangle turned by an angle, with rounded corners and an outline.
    OrientedRect {
        /// Centre.
        center: Vec2,
        /// Half the width and height, before turning.
        half: Vec2,
        /// The turn as (cos, sin) of its angle; `Vec2::X` is unturned.
        rot: Vec2,
        /// Corner radius (at most half the shorter side).
        corner: Width,
        /// Fill.
        fill: Color,
        /// Outline.
        stroke: Color,
        /// Outline width.
        stroke_width: Width,
    },
    /// A circle (a disc with an outline).
    Circle {
        /// Centre.
        center: Vec2,
        /// Radius.
        radius: Width,
        /// Fill.
        fill: Color,
        /// Outline.
        stroke: Color,
        /// Outline width.
        stroke_width: Width,
    },
    /// A straight line with round caps.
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
    /// A circular sector (a wedge or cone) with an outline.
    Wedge {
        /// Its apex.
        apex: Vec2,
        /// The unit direction of its axis.
        axis: Vec2,
        /// Radius in scene units.
        radius: f32,
        /// Half its opening angle, radians (clamped to 0..=pi).
        half_angle: f32,
        /// Fill.
        fill: Color,
        /// Outline.
        stroke: Color,
        /// Outline width.
        stroke_width: Width,
    },
    /// A soft radial glow, fading out at `radius`.
    Glow {
        /// Centre.
        center: Vec2,
        /// Radius in scene units.
        radius: f32,
        /// Colour at the centre.
        color: Color,
        /// Drawn only inside this rectangle (`None`: everywhere).
        clip: Option<Rect>,
    },
    /// Grid lines every `spacing` units inside `rect` (not on its edges), snapped to whole
    /// pixels so thin lines stay crisp. A spacing of 0 or less draws nothing.
    Grid {
        /// The area.
        rect: Rect,
        /// Distance between lines, scene units.
        spacing: f32,
        /// Line colour.
        color: Color,
        /// Line width.
        width: Width,
    },
    /// A polyline (drawn by the path pipeline, simplified within the frame's tolerance).
    Path(Path),
}

/// Where a label's `pos` is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// Scene units, transformed by the camera.
    Units,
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
    /// Whether `pos` is in scene units or pixels.
    pub space: Space,
    /// Which point of the text lies at `pos`.
    pub anchor: Anchor,
    /// Font size in pixels (scaled by the viewport's `px_scale`).
    pub size_px: f32,
    /// Text colour.
    pub color: Color,
}

impl Label {
    /// A label of `size_px` pixels in `color` at `pos`, anchored top-left.
    pub fn new(
        text: impl Into<String>,
        pos: Vec2,
        space: Space,
        size_px: f32,
        color: Color,
    ) -> Label {
        Label {
            text: text.into(),
            pos,
            space,
            anchor: Anchor::TopLeft,
            size_px,
            color,
        }
    }
    /// The label anchored at `anchor`.
    pub fn anchored(mut self, anchor: Anchor) -> Label {
        self.anchor = anchor;
        self
    }
}

/// A plain list of primitives: the background, then the shapes in order, then the labels.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// Fills the whole viewport first; `None` leaves what is there.
    pub background: Option<Color>,
    /// The shapes, drawn in order.
    pub shapes: Vec<Shape>,
    /// Text labels, drawn above the shapes.
    pub labels: Vec<Label>,
}

impl Scene {
    /// Nothing yet, over `rect` (the camera fits it; no background). With `rect` =
    /// (0,0)-(w,h) and a full viewport of w x h this is a pixel-space overlay.
    pub fn blank(rect: Rect) -> Scene {
        Scene {
            camera: Camera::fit(rect),
            background: None,
            shapes: Vec::new(),
            labels: Vec::new(),
        }
    }
}
