//! Tessellation: what a [`Draw`] pushes to a [`Painter`] becomes instances in a
//! [`FrameBuilder`], mapped through the camera into the viewport, through
//! [`FrameBuilder::add_scene`]. Imports run one way: `emit.rs` uses `frame.rs`, not back.

use glam::Vec2;

use super::camera::{Camera, Viewport};
use super::color::Color;
use super::frame::{FrameBuilder, PlacedLabel};
use super::geom::{Rect, Width};
use super::instance::{linear_u16, SegmentInstance};
use super::scene::{Label, Path, Scene, Shape, Space};
use super::simplify::simplify_polyline;

/// Something the renderer can draw: a camera over its scene units, and the primitives it
/// pushes to a [`Painter`] in drawing order (the later on top; labels above all shapes).
pub trait Draw {
    /// The camera that maps its scene units into a viewport.
    fn camera(&self) -> Camera;
    /// Pushes what it draws to `p`.
    fn draw(&self, p: &mut Painter<'_>);
}

/// A boxed drawable draws what it holds.
impl<T: Draw + ?Sized> Draw for Box<T> {
    fn camera(&self) -> Camera {
        (**self).camera()
    }
    fn draw(&self, p: &mut Painter<'_>) {
        (**self).draw(p)
    }
}

/// A shared drawable draws what it holds.
impl<T: Draw + ?Sized> Draw for std::sync::Arc<T> {
    fn camera(&self) -> Camera {
        (**self).camera()
    }
    fn draw(&self, p: &mut Painter<'_>) {
        (**self).draw(p)
    }
}

impl Draw for Scene {
    fn camera(&self) -> Camera {
        self.camera
    }
    fn draw(&self, p: &mut Painter<'_>) {
        if let Some(bg) = self.background {
            p.fill_viewport(bg);
        }
        for s in &self.shapes {
            p.shape(s);
        }
        for l in &self.labels {
            p.label(l);
        }
    }
}

/// Scene units -> target pixels for one viewport.
#[derive(Clone, Copy, Debug)]
struct Mapping {
    vp: Viewport,
    scale: f32,
    origin: Vec2,
}

impl Mapping {
    #[inline]
    fn px(&self, p: Vec2) -> Vec2 {
        self.origin + p * self.scale
    }
    fn px_rect(&self, r: Rect) -> Rect {
        Rect {
            min: self.px(r.min),
            max: self.px(r.max),
        }
    }
    fn w(&self, w: Width) -> f32 {
        match w {
            Width::Px(v) => v * self.vp.px_scale,
            Width::Units(u) => u * self.scale,
            Width::AtLeast { units, px } => (units * self.scale).max(px * self.vp.px_scale),
        }
    }
}

/// Draws primitives given in scene units into a frame: what a [`Draw`] is handed.
pub struct Painter<'a> {
    f: &'a mut FrameBuilder,
    m: Mapping,
}

impl<'a> Painter<'a> {
    /// A painter into `f` through `camera` mapped into `vp`.
    pub fn new(f: &'a mut FrameBuilder, camera: &Camera, vp: &Viewport) -> Self {
        let scale = camera.scale(vp);
        let origin = vp.rect.center() - camera.center * scale;
        Painter {
            f,
            m: Mapping {
                vp: *vp,
                scale,
                origin,
            },
        }
    }
    /// A length in pixels.
    pub fn w(&self, w: Width) -> f32 {
        self.m.w(w)
    }

    /// Fills the whole viewport with `color`.
    pub fn fill_viewport(&mut self, color: Color) {
        self.f.solid(self.m.vp.rect, color);
    }

    /// Draws one shape.
    pub fn shape(&mut self, s: &Shape) {
        let m = self.m;
        let f = &mut *self.f;
        match *s {
            Shape::Fill { rect, color } => f.solid(m.px_rect(rect), color),
            Shape::Rect {
                rect,
                fill,
                stroke,
                stroke_width,
            } => f.rect(
                m.px(rect.center()),
                rect.size() * 0.5 * m.scale,
                Vec2::X,
                0.0,
                fill,
                stroke,
                m.w(stroke_width),
            ),
            Shape::OrientedRect {
                center,
                half,
                rot,
                corner,
                fill,
                stroke,
                stroke_width,
            } => f.rect(
                m.px(center),
                half * m.scale,
                rot,
                m.w(corner),
                fill,
                stroke,
                m.w(stroke_width),
            ),
            Shape::Circle {
                center,
                radius,
                fill,
                stroke,
                stroke_width,
            } => f.circle(m.px(center), m.w(radius), fill, stroke, m.w(stroke_width)),
            Shape::Line { a, b, color, width } => f.line(m.px(a), m.px(b), m.w(width), color, true),
            Shape::Wedge {
                apex,
                axis,
                radius,
                half_angle,
                fill,
                stroke,
                stroke_width,
            } => f.cone(
                m.px(apex),
                axis,
                radius * m.scale,
                half_angle,
                fill,
                stroke,
                m.w(stroke_width),
            ),
            Shape::Glow {
                center,
                radius,
                color,
                clip,
            } => f.glow(
                m.px(center),
                radius * m.scale,
                color,
                clip.map(|r| m.px_rect(r)),
            ),
            Shape::Grid {
                rect,
                spacing,
                color,
                width,
            } => self.grid(rect, spacing, color, width),
            Shape::Path(ref p) => self.path(p),
        }
    }

    /// Grid lines inside `rect` every `spacing` units (see [`Shape::Grid`]).
    fn grid(&mut self, rect: Rect, spacing: f32, color: Color, width: Width) {
        if spacing <= 0.0 {
            return;
        }
        let m = self.m;
        let gw = m.w(width);
        let snap = |v: f32| {
            // Odd pixel widths sit on pixel centres, even ones on pixel edges.
            if (gw.round() as i32) % 2 == 1 {
                v.floor() + 0.5
            } else {
                v.round()
            }
        };
        let (p0, p1) = (m.px(rect.min), m.px(rect.max));
        let nx = (rect.width() / spacing).ceil() as i32;
        for k in 1..nx {
            let x = snap(m.px(rect.min + Vec2::X * (k as f32 * spacing)).x);
            self.f
                .line(Vec2::new(x, p0.y), Vec2::new(x, p1.y), gw, color, false);
        }
        let ny = (rect.height() / spacing).ceil() as i32;
        for k in 1..ny {
            let y = snap(m.px(rect.min + Vec2::Y * (k as f32 * spacing)).y);
            self.f
                .line(Vec2::new(p0.x, y), Vec2::new(p1.x, y), gw, color, false);
        }
    }

    /// Places a label for the text layer (drawn above every shape), clipped to the viewport
    /// when it clips, else to the target.
    pub fn label(&mut self, l: &Label) {
        let vp = &self.m.vp;
        let r = if vp.clip {
            vp.rect
        } else {
            Rect::new(0.0, 0.0, vp.target_size[0] as f32, vp.target_size[1] as f32)
        };
        let clip = [
            r.min.x.floor() as i32,
            r.min.y.floor() as i32,
            r.max.x.ceil() as i32,
            r.max.y.ceil() as i32,
        ];
        let pos = match l.space {
            Space::Units => self.m.px(l.pos),
            Space::Pixels => vp.rect.min + l.pos * vp.px_scale,
        };
        self.f.labels.push(PlacedLabel {
            text: l.text.clone(),
            pos,
            anchor: l.anchor,
            size: l.size_px * vp.px_scale,
            color: l.color,
            clip,
        });
    }

    /// One segment instance per consecutive pair of points (after simplification within
    /// `f.path_tolerance_px`).
    pub fn path(&mut self, p: &Path) {
        if p.points.len() < 2 {
            return;
        }
        let m = self.m;
        let f = &mut *self.f;
        let (w, fade) = {
            let w = m.w(p.width);
            if w < 1.0 {
                (1.0, w.max(0.0))
            } else {
                (w, 1.0)
            }
        };
        let hw = w * 0.5;
        let col = |i: usize| {
            let c = p.color_at(i);
            linear_u16(if fade < 1.0 { c.fade(fade) } else { c })
        };
        let mut px = std::mem::take(&mut f.scratch_px);
        let mut keep = std::mem::take(&mut f.scratch_keep);
        px.clear();
        px.extend(p.points.iter().map(|&q| m.px(q)));
        simplify_polyline(&px, f.path_tolerance_px, &mut keep);
        let uniform = p.colors.len() <= 1;
        let c0 = col(0);
        let mut prev = px[keep[0]];
        let mut prev_c = c0;
        f.segments.reserve(keep.len().saturating_sub(1));
        for &i in &keep[1..] {
            let cur = px[i];
            let cur_c = if uniform { c0 } else { col(i) };
            f.push_segment(SegmentInstance {
                a: prev.into(),
                b: cur.into(),
                ca: prev_c,
                cb: cur_c,
                half_width: hw,
            });
            prev = cur;
            prev_c = cur_c;
        }
        f.scratch_px = px;
        f.scratch_keep = keep;
    }
}

impl FrameBuilder {
    /// Append what `scene` draws, mapped into `vp` through its camera.
    pub fn add_scene(&mut self, scene: &dyn Draw, vp: &Viewport) {
        let camera = scene.camera();
        self.scissored(vp, |f| scene.draw(&mut Painter::new(f, &camera, vp)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::engine::frame::Pipe;
    use crate::render::engine::instance::ShapeKind;

    fn vp(w: u32, h: u32) -> Viewport {
        Viewport::full(w, h)
    }

    fn blank() -> Scene {
        Scene::blank(Rect::new(0.0, 0.0, 300.0, 300.0))
    }

    fn ramp(t: f32) -> Color {
        Color::rgb(t, 0.0, 1.0 - t)
    }

    #[test]
    fn path_with_n_points_makes_n_minus_1_segments() {
        let mut s = blank();
        let pts: Vec<Vec2> = (0..10).map(|i| Vec2::new(i as f32 * 10.0, 5.0)).collect();
        s.shapes.push(Shape::Path(Path::colored_along(
            pts.clone(),
            Width::Px(2.0),
            ramp,
        )));
        s.shapes.push(Shape::Path(Path::new(
            vec![Vec2::ZERO],
            Color::BLACK,
            Width::Px(1.0),
        )));
        let mut f = FrameBuilder::default();
        f.path_tolerance_px = 0.0;
        f.add_scene(&s, &vp(300, 300));
        assert_eq!(f.segments.len(), 9);
        assert!(f.shapes.is_empty());
        assert_eq!(f.cmds.len(), 1);
        assert_eq!(f.cmds[0].pipe, Pipe::Segments);
        assert_eq!((f.cmds[0].start, f.cmds[0].end), (0, 9));
        // Segments chain, colours run blue -> red.
        for w in f.segments.windows(2) {
            assert_eq!(w[0].b, w[1].a);
            assert_eq!(w[0].cb, w[1].ca);
        }
        let first = f.segments[0].ca;
        let last = f.segments[8].cb;
        assert_eq!(first[3], 65535);
        assert!(first[2] > first[0], "start is blue: {first:?}");
        assert!(last[0] > last[2], "end is red: {last:?}");
        assert_eq!(f.segments[0].half_width, 1.0);
    }

    #[test]
    fn wedge_instance_has_range_and_spread() {
        let mut s = blank();
        let a = 120f32.to_radians();
        s.shapes.push(Shape::Wedge {
            apex: Vec2::new(150.0, 165.0),
            axis: Vec2::new(a.cos(), a.sin()),
            radius: 100.0,
            half_angle: 20f32.to_radians(),
            fill: Color::BLACK,
            stroke: Color::BLACK,
            stroke_width: Width::Px(1.0),
        });
        let mut f = FrameBuilder::default();
        f.add_scene(&s, &vp(600, 600)); // 2 px per unit
        assert_eq!(f.shapes.len(), 1);
        let c = f.shapes[0];
        assert_eq!(c.kind, ShapeKind::Cone.id());
        assert!((Vec2::from(c.a) - Vec2::new(300.0, 330.0)).length() < 1e-3);
        assert!((c.params[2] - 200.0).abs() < 1e-3, "range in px");
        assert!((c.params[3] - 20f32.to_radians()).abs() < 1e-6);
    }

    #[test]
    fn widths_in_pixels_units_or_at_least() {
        let mut f = FrameBuilder::default();
        let cam = Camera::fit(Rect::new(0.0, 0.0, 300.0, 300.0));
        let p = Painter::new(&mut f, &cam, &vp(600, 600).with_px_scale(1.0));
        assert_eq!(p.w(Width::Px(3.0)), 3.0);
        assert_eq!(p.w(Width::Units(3.0)), 6.0);
        assert_eq!(
            p.w(Width::AtLeast {
                units: 1.0,
                px: 3.0
            }),
            3.0
        );
        assert_eq!(
            p.w(Width::AtLeast {
                units: 2.0,
                px: 3.0
            }),
            4.0
        );
    }

    #[test]
    fn grid_draws_interior_lines_in_order_of_the_shapes() {
        let mut s = blank();
        let r = Rect::new(0.0, 0.0, 300.0, 300.0);
        s.shapes.push(Shape::Fill {
            rect: r,
            color: Color::WHITE,
        });
        s.shapes.push(Shape::Grid {
            rect: r,
            spacing: 10.0,
            color: Color::BLACK,
            width: Width::Px(1.0),
        });
        s.shapes.push(Shape::Path(Path::new(
            vec![Vec2::ZERO, Vec2::ONE, Vec2::new(2.0, 0.0)],
            Color::BLACK,
            Width::Px(1.0),
        )));
        s.shapes.push(Shape::Circle {
            center: Vec2::ONE,
            radius: Width::Px(2.0),
            fill: Color::BLACK,
            stroke: Color::TRANSPARENT,
            stroke_width: Width::Px(0.0),
        });
        let mut f = FrameBuilder::default();
        f.add_scene(&s, &vp(512, 512));
        let pipes: Vec<Pipe> = f.cmds.iter().map(|c| c.pipe).collect();
        let seg = pipes.iter().position(|p| *p == Pipe::Segments).unwrap();
        assert!(pipes[..seg].iter().all(|p| matches!(p, Pipe::Shape(_))));
        assert_eq!(pipes[seg + 1..], [Pipe::Shape(ShapeKind::Circle)]);
        // 29 + 29 interior grid lines.
        let grid = f
            .shapes
            .iter()
            .filter(|i| i.kind == ShapeKind::Segment.id() && i.params[1] == 0.0)
            .count();
        assert_eq!(grid, 58);
    }
}
