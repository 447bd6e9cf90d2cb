//! Plain geometry of a scene: rectangles and the lengths that are either pixels or scene
//! units.

use glam::Vec2;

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
    /// The four rectangles that cover `outer` outside `self` (top and bottom full width, then
    /// left and right between them): a frame, e.g. walls around a room. `outer` should
    /// contain `self`.
    pub fn frame_to(&self, outer: Rect) -> [Rect; 4] {
        let (c, o) = (self, outer);
        [
            Rect::new(o.min.x, o.min.y, o.max.x, c.min.y),
            Rect::new(o.min.x, c.max.y, o.max.x, o.max.y),
            Rect::new(o.min.x, c.min.y, c.min.x, c.max.y),
            Rect::new(c.max.x, c.min.y, o.max.x, c.max.y),
        ]
    }
    /// Whether `p` lies inside or on the edge.
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.y >= self.min.y && p.x <= self.max.x && p.y <= self.max.y
    }
}

/// A length (a line's width, a radius, a corner) either in output pixels (scaled by the
/// viewport's `px_scale`) or in scene units (scaled with the camera).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Width {
    /// Pixels (multiplied by the viewport's pixel scale).
    Px(f32),
    /// Scene units (scaled with the camera).
    Units(f32),
    /// `units` scene units, but never less than `px` pixels (a mark that stays visible when
    /// the camera zooms out).
    AtLeast {
        /// Scene units.
        units: f32,
        /// The least it is drawn at, in pixels (multiplied by the pixel scale).
        px: f32,
    },
}
