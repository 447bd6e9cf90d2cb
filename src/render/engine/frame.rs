//! One frame's draw data: shape and segment instances, draw commands with scissors, and
//! placed labels, accumulated by [`FrameBuilder`].

use glam::Vec2;

use super::camera::Viewport;
use super::color::Color;
use super::geom::Rect;
use super::instance::{SegmentInstance, ShapeInstance, ShapeKind};
use super::scene::Anchor;

/// The pipeline a draw command uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pipe {
    /// Instanced SDF shapes of one kind.
    Shape(ShapeKind),
    /// Path segments.
    Segments,
}

/// A run of instances of one pipeline with one scissor rect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DrawCmd {
    /// The pipeline.
    pub pipe: Pipe,
    /// First instance.
    pub start: u32,
    /// One past the last instance.
    pub end: u32,
    /// x, y, width, height in target pixels.
    pub scissor: Option<[u32; 4]>,
}

/// A label resolved to target pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedLabel {
    /// The text.
    pub text: String,
    /// Anchor point in target pixels.
    pub pos: Vec2,
    /// Which point of the text lies at `pos`.
    pub anchor: Anchor,
    /// Final font size in pixels.
    pub size: f32,
    /// Text colour.
    pub color: Color,
    /// Clip rect (left, top, right, bottom) in target pixels.
    pub clip: [i32; 4],
}

/// Accumulates everything for one frame.
#[derive(Debug)]
pub struct FrameBuilder {
    /// SDF shape instances.
    pub shapes: Vec<ShapeInstance>,
    /// Path segment instances.
    pub segments: Vec<SegmentInstance>,
    /// Draw commands in order.
    pub cmds: Vec<DrawCmd>,
    /// Labels for the text layer.
    pub labels: Vec<PlacedLabel>,
    /// Path simplification tolerance in pixels (0 = draw every segment).
    pub path_tolerance_px: f32,
    scissor: Option<[u32; 4]>,
    /// Reused buffers of path tessellation (`Painter::path`, in `emit.rs`).
    pub(super) scratch_px: Vec<Vec2>,
    pub(super) scratch_keep: Vec<usize>,
}

/// Default path simplification tolerance (pixels).
pub const DEFAULT_PATH_TOLERANCE_PX: f32 = 0.2;

impl Default for FrameBuilder {
    fn default() -> Self {
        FrameBuilder {
            shapes: Vec::new(),
            segments: Vec::new(),
            cmds: Vec::new(),
            labels: Vec::new(),
            path_tolerance_px: DEFAULT_PATH_TOLERANCE_PX,
            scissor: None,
            scratch_px: Vec::new(),
            scratch_keep: Vec::new(),
        }
    }
}

fn lin(c: Color) -> [f32; 4] {
    c.to_linear_premul()
}

impl FrameBuilder {
    /// Empties the frame (keeping its buffers).
    pub fn clear(&mut self) {
        self.shapes.clear();
        self.segments.clear();
        self.cmds.clear();
        self.labels.clear();
        self.scissor = None;
    }

    /// Sets the scissor of the instances pushed from now on.
    pub fn set_scissor(&mut self, s: Option<[u32; 4]>) {
        self.scissor = s;
    }

    fn extend_cmd(&mut self, pipe: Pipe, index: u32) {
        if let Some(last) = self.cmds.last_mut() {
            if last.pipe == pipe && last.scissor == self.scissor && last.end == index {
                last.end = index + 1;
                return;
            }
        }
        self.cmds.push(DrawCmd {
            pipe,
            start: index,
            end: index + 1,
            scissor: self.scissor,
        });
    }

    /// Appends a shape instance to the current draw command (a new one if its kind or scissor differs).
    pub fn push_shape(&mut self, s: ShapeInstance) {
        // An instance of no known kind would be drawn by no pipeline: it is left out.
        let Some(kind) = ShapeKind::of(s.kind) else {
            return;
        };
        let i = self.shapes.len() as u32;
        self.shapes.push(s);
        self.extend_cmd(Pipe::Shape(kind), i);
    }

    /// Appends a path segment to the current draw command (a new one if the scissor differs).
    pub fn push_segment(&mut self, s: SegmentInstance) {
        let i = self.segments.len() as u32;
        self.segments.push(s);
        self.extend_cmd(Pipe::Segments, i);
    }

    // ---- primitives in pixel space ----

    /// Rotated rounded rectangle. `rot` = (cos, sin).
    #[allow(clippy::too_many_arguments)]
    pub fn rect(
        &mut self,
        center: Vec2,
        half: Vec2,
        rot: Vec2,
        corner: f32,
        fill: Color,
        stroke: Color,
        stroke_w: f32,
    ) {
        self.push_shape(ShapeInstance {
            kind: ShapeKind::Rect.id(),
            stroke_w,
            a: center.into(),
            b: half.into(),
            params: [rot.x, rot.y, corner.min(half.x.min(half.y)), 0.0],
            fill: lin(fill),
            stroke: lin(stroke),
        });
    }

    /// Axis-aligned fill, edges snapped to whole pixels (no antialiasing needed).
    pub fn solid(&mut self, r: Rect, fill: Color) {
        self.push_shape(ShapeInstance {
            kind: ShapeKind::Solid.id(),
            stroke_w: 0.0,
            a: [r.min.x.round(), r.min.y.round()],
            b: [r.max.x.round(), r.max.y.round()],
            params: [0.0; 4],
            fill: lin(fill),
            stroke: [0.0; 4],
        });
    }

    /// A circle of radius `r` (pixels) with a stroke.
    pub fn circle(&mut self, center: Vec2, r: f32, fill: Color, stroke: Color, stroke_w: f32) {
        self.push_shape(ShapeInstance {
            kind: ShapeKind::Circle.id(),
            stroke_w,
            a: center.into(),
            b: [0.0; 2],
            params: [r, 0.0, 0.0, 0.0],
            fill: lin(fill),
            stroke: lin(stroke),
        });
    }

    /// A line in the shapes pipeline (for few, styled lines). Widths under 1 px are drawn
    /// 1 px wide with proportionally less alpha.
    pub fn line(&mut self, a: Vec2, b: Vec2, width: f32, color: Color, round: bool) {
        let (w, color) = thin(width, color);
        self.push_shape(ShapeInstance {
            kind: ShapeKind::Segment.id(),
            stroke_w: 0.0,
            a: a.into(),
            b: b.into(),
            params: [w * 0.5, if round { 1.0 } else { 0.0 }, 0.0, 0.0],
            fill: lin(color),
            stroke: [0.0; 4],
        });
    }

    /// Circular sector, apex `apex`, axis direction `axis` (unit), `range` px, half angle rad.
    #[allow(clippy::too_many_arguments)]
    pub fn cone(
        &mut self,
        apex: Vec2,
        axis: Vec2,
        range: f32,
        half_angle: f32,
        fill: Color,
        stroke: Color,
        stroke_w: f32,
    ) {
        self.push_shape(ShapeInstance {
            kind: ShapeKind::Cone.id(),
            stroke_w,
            a: apex.into(),
            b: [0.0; 2],
            params: [
                axis.x,
                axis.y,
                range,
                half_angle.clamp(0.0, std::f32::consts::PI),
            ],
            fill: lin(fill),
            stroke: lin(stroke),
        });
    }

    /// Soft radial glow, clipped to the pixel rectangle `clip` (`None` = unclipped).
    pub fn glow(&mut self, center: Vec2, r: f32, color: Color, clip: Option<Rect>) {
        let clip = clip.unwrap_or(Rect::new(-1e9, -1e9, 1e9, 1e9));
        self.push_shape(ShapeInstance {
            kind: ShapeKind::Glow.id(),
            stroke_w: 0.0,
            a: center.into(),
            b: clip.min.into(),
            params: [r, clip.max.x, clip.max.y, 0.0],
            fill: lin(color),
            stroke: [0.0; 4],
        });
    }

    /// Runs `draw` with the scissor of `vp` when it clips, then restores the one before
    /// (`FrameBuilder::add_scene`, in `emit.rs`).
    pub(super) fn scissored(&mut self, vp: &Viewport, draw: impl FnOnce(&mut Self)) {
        let prev = self.scissor;
        if vp.clip {
            self.scissor = scissor_for(vp);
        }
        draw(self);
        self.scissor = prev;
    }
}

/// Lines thinner than one pixel: draw one pixel wide, fade alpha by the width.
fn thin(width: f32, color: Color) -> (f32, Color) {
    if width < 1.0 {
        (1.0, color.fade(width.max(0.0)))
    } else {
        (width, color)
    }
}

/// Scissor rect for a viewport, clamped to the target; `None` if empty.
pub fn scissor_for(vp: &Viewport) -> Option<[u32; 4]> {
    let [tw, th] = vp.target_size;
    let x0 = vp.rect.min.x.floor().clamp(0.0, tw as f32) as u32;
    let y0 = vp.rect.min.y.floor().clamp(0.0, th as f32) as u32;
    let x1 = vp.rect.max.x.ceil().clamp(0.0, tw as f32) as u32;
    let y1 = vp.rect.max.y.ceil().clamp(0.0, th as f32) as u32;
    Some([x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scissor_clamps_to_target() {
        let v = Viewport::sub(Rect::new(-10.0, 5.5, 120.2, 500.0), [100, 100], 1.0);
        assert_eq!(scissor_for(&v), Some([0, 5, 100, 95]));
    }

    #[test]
    fn thin_lines_fade() {
        let (w, c) = thin(0.25, Color::BLACK);
        assert_eq!(w, 1.0);
        assert!((c.a - 0.25).abs() < 1e-6);
    }
}
