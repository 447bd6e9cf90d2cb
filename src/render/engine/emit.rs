//! Tessellation: a [`Scene`] mapped into a viewport and emitted as instances into a
//! [`FrameBuilder`] (floor, shapes, lights, paths, robots, labels, in layer order), through
//! [`FrameBuilder::add_scene`]. Imports run one way: `emit.rs` uses `frame.rs`, not back.

use glam::Vec2;

use super::frame::{FrameBuilder, PlacedLabel};
use super::instance::{linear_u16, SegmentInstance};
use super::scene::*;
use super::simplify::simplify_polyline;

/// Scene -> pixel mapping for one viewport.
pub struct SceneMapper<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The viewport it is mapped into.
    pub vp: &'a Viewport,
    /// Pixels per scene unit.
    pub scale: f32,
    origin: Vec2,
}

impl<'a> SceneMapper<'a> {
    /// The mapping of `scene` into `vp` through the scene's camera.
    pub fn new(scene: &'a Scene, vp: &'a Viewport) -> Self {
        let scale = scene.camera.scale(vp);
        let origin = vp.rect.center() - scene.camera.center * scale;
        SceneMapper {
            scene,
            vp,
            scale,
            origin,
        }
    }
    /// A colony point in target pixels.
    #[inline]
    pub fn px(&self, p: Vec2) -> Vec2 {
        self.origin + p * self.scale
    }
    /// A colony rectangle in target pixels.
    pub fn px_rect(&self, r: Rect) -> Rect {
        Rect {
            min: self.px(r.min),
            max: self.px(r.max),
        }
    }
    /// A width in pixels.
    pub fn w(&self, w: Width) -> f32 {
        match w {
            Width::Px(v) => v * self.vp.px_scale,
            Width::Units(u) => u * self.scale,
        }
    }
    fn pxs(&self, v: f32) -> f32 {
        v * self.vp.px_scale
    }

    /// Emits the whole scene into `f`, in layer order: background, floor, start area, blocks, shapes, lights, paths, robots, labels.
    pub fn emit(&self, f: &mut FrameBuilder) {
        let s = self.scene;
        let st = &s.style;
        if let Some(bg) = s.background {
            f.solid(self.vp.rect, bg);
        }
        if let Some(floor) = &s.floor {
            f.solid(self.px_rect(s.colony), floor.color);
            if floor.grid_spacing > 0.0 {
                let gw = self.w(floor.grid_width);
                let snap = |v: f32| {
                    // Odd pixel widths sit on pixel centres, even ones on pixel edges.
                    if (gw.round() as i32) % 2 == 1 {
                        v.floor() + 0.5
                    } else {
                        v.round()
                    }
                };
                let (p0, p1) = (self.px(s.colony.min), self.px(s.colony.max));
                let nx = (s.colony.width() / floor.grid_spacing).ceil() as i32;
                for k in 1..nx {
                    let x = snap(
                        self.px(s.colony.min + Vec2::X * (k as f32 * floor.grid_spacing))
                            .x,
                    );
                    f.line(
                        Vec2::new(x, p0.y),
                        Vec2::new(x, p1.y),
                        gw,
                        floor.grid_color,
                        false,
                    );
                }
                let ny = (s.colony.height() / floor.grid_spacing).ceil() as i32;
                for k in 1..ny {
                    let y = snap(
                        self.px(s.colony.min + Vec2::Y * (k as f32 * floor.grid_spacing))
                            .y,
                    );
                    f.line(
                        Vec2::new(p0.x, y),
                        Vec2::new(p1.x, y),
                        gw,
                        floor.grid_color,
                        false,
                    );
                }
            }
        }
        if let Some(sa) = s.start_area {
            f.rect(
                self.px(sa.center()),
                sa.size() * 0.5 * self.scale,
                Vec2::X,
                0.0,
                st.start_fill,
                st.start_stroke,
                self.pxs(1.0),
            );
        }
        for l in &s.lights {
            let col = match l.kind {
                LightKind::Ir => st.ir_glow,
                LightKind::Uv => st.uv_glow,
            };
            let clip = s.floor.as_ref().map(|_| {
                Rect::new(
                    self.px(s.colony.min).x,
                    self.px(s.colony.min).y,
                    self.px(s.colony.max).x,
                    self.px(s.colony.max).y,
                )
            });
            f.glow(self.px(l.pos), l.glow_radius * self.scale, col, clip);
        }
        for l in &s.lights {
            if let Some(r) = l.goal_radius {
                f.circle(
                    self.px(l.pos),
                    r * self.scale,
                    st.goal_stroke.with_alpha(0.08),
                    st.goal_stroke,
                    self.pxs(1.5),
                );
            }
        }
        for b in &s.blocks {
            let h = b.side * 0.5 * self.scale;
            f.rect(
                self.px(b.center),
                Vec2::splat(h),
                Vec2::X,
                self.pxs(1.0),
                st.block_fill,
                st.block_stroke,
                self.pxs(1.0),
            );
        }
        for l in &s.lights {
            let col = match l.kind {
                LightKind::Ir => st.ir_light,
                LightKind::Uv => st.uv_light,
            };
            f.circle(
                self.px(l.pos),
                (3.0 * self.scale).max(self.pxs(3.0)),
                col,
                crate::render::theme::INK,
                self.pxs(1.0),
            );
        }
        if let Some(floor) = &s.floor {
            // Walls as a frame around the colony (four bars, so no big empty quad), above
            // glows and blocks.
            if floor.wall_thickness > 0.0 {
                let t = floor.wall_thickness;
                let (c, o) = (s.colony, s.colony.expand(t));
                for r in [
                    Rect::new(o.min.x, o.min.y, o.max.x, c.min.y),
                    Rect::new(o.min.x, c.max.y, o.max.x, o.max.y),
                    Rect::new(o.min.x, c.min.y, c.min.x, c.max.y),
                    Rect::new(c.max.x, c.min.y, o.max.x, c.max.y),
                ] {
                    f.solid(self.px_rect(r), floor.wall_color);
                }
            }
        }
        for p in &s.paths {
            self.emit_path(f, p);
        }
        for r in &s.robots {
            self.emit_robot(f, r);
        }
        for sh in &s.shapes {
            match *sh {
                Shape::Rect {
                    rect,
                    fill,
                    stroke,
                    stroke_width,
                } => f.rect(
                    self.px(rect.center()),
                    rect.size() * 0.5 * self.scale,
                    Vec2::X,
                    0.0,
                    fill,
                    stroke,
                    self.w(stroke_width),
                ),
                Shape::Circle {
                    center,
                    radius,
                    fill,
                    stroke,
                    stroke_width,
                } => f.circle(
                    self.px(center),
                    radius * self.scale,
                    fill,
                    stroke,
                    self.w(stroke_width),
                ),
                Shape::Line { a, b, color, width } => {
                    f.line(self.px(a), self.px(b), self.w(width), color, true)
                }
            }
        }
        let clip = {
            let r = if self.vp.clip {
                self.vp.rect
            } else {
                Rect::new(
                    0.0,
                    0.0,
                    self.vp.target_size[0] as f32,
                    self.vp.target_size[1] as f32,
                )
            };
            [
                r.min.x.floor() as i32,
                r.min.y.floor() as i32,
                r.max.x.ceil() as i32,
                r.max.y.ceil() as i32,
            ]
        };
        for l in &s.labels {
            let pos = match l.space {
                Space::Colony => self.px(l.pos),
                Space::Pixels => self.vp.rect.min + l.pos * self.vp.px_scale,
            };
            f.labels.push(PlacedLabel {
                text: l.text.clone(),
                pos,
                anchor: l.anchor,
                size: l.size_px * self.vp.px_scale,
                color: l.color,
                clip,
            });
        }
    }

    /// One segment instance per consecutive pair of points (after simplification within
    /// `f.path_tolerance_px`).
    pub fn emit_path(&self, f: &mut FrameBuilder, p: &Path) {
        if p.points.len() < 2 {
            return;
        }
        let (w, fade) = {
            let w = self.w(p.width);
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
        px.extend(p.points.iter().map(|&q| self.px(q)));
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

    /// Emits one robot: its sensors under its body.
    pub fn emit_robot(&self, f: &mut FrameBuilder, r: &Robot) {
        let st = &self.scene.style;
        let a = r.alpha.clamp(0.0, 1.0);
        let pose = r.pose;
        let heading = pose.heading_deg.to_radians();
        for sensor in &r.sensors {
            let base = st.sensor_color(sensor.kind);
            match sensor.shape {
                SensorShape::Cone {
                    mount,
                    angle_deg,
                    range,
                    spread_deg,
                } => {
                    let apex = self.px(pose.to_world(mount));
                    let ang = heading + angle_deg.to_radians();
                    let axis = Vec2::new(ang.cos(), ang.sin());
                    let (fill_a, stroke_a, sw) = if sensor.detecting {
                        (0.30, 1.0, 1.6)
                    } else {
                        (0.09, 0.55, 1.0)
                    };
                    f.cone(
                        apex,
                        axis,
                        range * self.scale,
                        (spread_deg * 0.5).to_radians(),
                        base.fade(fill_a * a),
                        base.fade(stroke_a * a),
                        self.pxs(sw),
                    );
                }
                SensorShape::Feeler { start, end } => {
                    let (p0, p1) = (self.px(pose.to_world(start)), self.px(pose.to_world(end)));
                    let (col, w) = if sensor.detecting {
                        (base.lerp(crate::render::theme::FEELER_CONTACT, 0.5), 3.0)
                    } else {
                        (base.fade(0.8), 2.0)
                    };
                    f.line(p0, p1, self.pxs(w), col.fade(a), true);
                    if sensor.detecting {
                        f.circle(p1, self.pxs(3.0), col.fade(a), Color::TRANSPARENT, 0.0);
                    }
                }
            }
        }
        let c = self.px(pose.pos());
        let half = Vec2::splat(r.size * 0.5 * self.scale);
        let rot = Vec2::new(heading.cos(), heading.sin());
        let fill = match r.style {
            RobotStyle::Solid => r.color.unwrap_or(st.robot_fill).fade(a),
            RobotStyle::Outline => Color::TRANSPARENT,
        };
        let stroke = st.robot_stroke.fade(a);
        f.rect(c, half, rot, 2.0 * self.scale, fill, stroke, self.pxs(1.5));
        // Heading mark: a line from the centre to the front edge and a dot there.
        let front = self.px(pose.to_world(Vec2::new(r.size * 0.5, 0.0)));
        f.line(c, front, self.pxs(2.0), stroke, true);
        f.circle(
            front,
            (r.size * 0.08 * self.scale).max(self.pxs(2.0)),
            stroke,
            Color::TRANSPARENT,
            0.0,
        );
    }
}

impl FrameBuilder {
    /// Append a scene mapped into `vp`.
    pub fn add_scene(&mut self, scene: &Scene, vp: &Viewport) {
        self.scissored(vp, |f| SceneMapper::new(scene, vp).emit(f));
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

    fn bare_scene() -> Scene {
        let mut s = Scene::colony();
        s.background = None;
        s.floor = None;
        s.start_area = None;
        s.camera = Camera::fit(s.colony);
        s
    }

    #[test]
    fn path_with_n_points_makes_n_minus_1_segments() {
        let mut s = bare_scene();
        let pts: Vec<Vec2> = (0..10).map(|i| Vec2::new(i as f32 * 10.0, 5.0)).collect();
        s.paths
            .push(Path::colored_by_time(pts.clone(), Width::Px(2.0)));
        s.paths
            .push(Path::new(vec![Vec2::ZERO], Color::BLACK, Width::Px(1.0)));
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
    fn cone_instance_has_range_and_spread() {
        let mut s = bare_scene();
        let robot = Robot::new(Pose::new(150.0, 150.0, 90.0)).with_sensors(vec![Sensor::cone(
            SensorKind::Ir,
            Vec2::new(15.0, 0.0),
            30.0,
            100.0,
            40.0,
            true,
        )]);
        s.robots.push(robot);
        let v = vp(600, 600); // 2 px per unit
        let mut f = FrameBuilder::default();
        f.add_scene(&s, &v);
        let cones: Vec<_> = f
            .shapes
            .iter()
            .filter(|i| i.kind == ShapeKind::Cone.id())
            .collect();
        assert_eq!(cones.len(), 1);
        let c = cones[0];
        // Apex: 15 units ahead of (150,150) at heading 90 -> (150,165) -> px (300,330).
        assert!((Vec2::from(c.a) - Vec2::new(300.0, 330.0)).length() < 1e-3);
        // Axis at heading + 30 = 120 degrees.
        let axis = Vec2::new(c.params[0], c.params[1]);
        let want = Vec2::new(120f32.to_radians().cos(), 120f32.to_radians().sin());
        assert!((axis - want).length() < 1e-5);
        assert!((c.params[2] - 200.0).abs() < 1e-3, "range in px");
        assert!(
            (c.params[3] - 20f32.to_radians()).abs() < 1e-6,
            "half spread"
        );
        // The robot body is a rotated rect after the sensor.
        let body = f
            .shapes
            .iter()
            .find(|i| i.kind == ShapeKind::Rect.id())
            .unwrap();
        assert_eq!(body.b, [30.0, 30.0]);
    }

    #[test]
    fn feeler_segment_endpoints() {
        let s = Sensor::feeler(Vec2::new(15.0, -10.0), -45.0, FEELER_LENGTH, false);
        match s.shape {
            SensorShape::Feeler { start, end } => {
                assert_eq!(start, Vec2::new(15.0, -10.0));
                assert!(((end - start).length() - 25.0).abs() < 1e-4);
                assert!(end.y < start.y, "negative angle turns left (-y)");
            }
            _ => panic!(),
        }
    }

    #[test]
    fn full_scene_orders_layers() {
        let mut s = Scene::colony();
        s.blocks.push(Block::new(100.0, 100.0));
        s.paths.push(Path::new(
            vec![Vec2::ZERO, Vec2::ONE, Vec2::new(2.0, 0.0)],
            Color::BLACK,
            Width::Px(1.0),
        ));
        s.robots.push(Robot::new(Pose::default()));
        let mut f = FrameBuilder::default();
        f.add_scene(&s, &vp(512, 512));
        let pipes: Vec<Pipe> = f.cmds.iter().map(|c| c.pipe).collect();
        let seg = pipes.iter().position(|p| *p == Pipe::Segments).unwrap();
        assert!(pipes[..seg].iter().all(|p| matches!(p, Pipe::Shape(_))));
        assert!(pipes[seg + 1..].iter().all(|p| matches!(p, Pipe::Shape(_))));
        assert!(!pipes[seg + 1..].is_empty(), "robot drawn after paths");
        // 29 + 29 interior grid lines.
        let grid = f
            .shapes
            .iter()
            .filter(|i| i.kind == ShapeKind::Segment.id() && i.params[1] == 0.0)
            .count();
        assert_eq!(grid, 58);
    }
}
