//! CPU side: turn scenes into GPU instance data (pixel space) and draw commands.

use glam::Vec2;

use super::scene::*;

/// Shape kinds understood by `shaders/shapes.wgsl`.
pub mod kind {
    pub const RECT: u32 = 0;
    pub const CIRCLE: u32 = 1;
    pub const SEGMENT: u32 = 2;
    pub const CONE: u32 = 3;
    pub const GLOW: u32 = 4;
    /// Axis-aligned opaque-or-not fill snapped to whole pixels, no SDF (cheap, for big
    /// areas: background, floor, walls). a = min corner, b = max corner.
    pub const SOLID: u32 = 5;
}

/// One SDF shape (see `shaders/shapes.wgsl` for the meaning of `a`, `b`, `params`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShapeInstance {
    pub kind: u32,
    pub stroke_w: f32,
    pub a: [f32; 2],
    pub b: [f32; 2],
    pub params: [f32; 4],
    /// Linear premultiplied.
    pub fill: [f32; 4],
    /// Linear premultiplied.
    pub stroke: [f32; 4],
}

/// One path segment (capsule) with a colour at each end (linear premultiplied, unorm16).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SegmentInstance {
    pub a: [f32; 2],
    pub b: [f32; 2],
    pub ca: [u16; 4],
    pub cb: [u16; 4],
    pub half_width: f32,
}

/// One corner of a segment quad, as uploaded (see `shaders/paths.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SegmentVertex {
    pub pos: [f32; 2],
    pub uv_len_hw: [f32; 4],
    pub color: [u16; 4],
}

impl SegmentInstance {
    /// The quad's 4 corners: (-e, -e), (len+e, -e), (-e, e), (len+e, e) in segment
    /// coordinates with e = half width + 1 px of antialiasing margin. The colour runs from
    /// `ca` at u = -e to `cb` at u = len + e.
    pub fn corners(&self) -> [SegmentVertex; 4] {
        let a = Vec2::from(self.a);
        let ab = Vec2::from(self.b) - a;
        let len = ab.length();
        let dir = if len > 1e-6 { ab / len } else { Vec2::X };
        let n = Vec2::new(-dir.y, dir.x);
        let e = self.half_width + 1.0;
        let corner = |far: bool, side: f32| {
            let u = if far { len + e } else { -e };
            let v = side * e;
            SegmentVertex {
                pos: (a + dir * u + n * v).into(),
                uv_len_hw: [u, v, len, self.half_width],
                color: if far { self.cb } else { self.ca },
            }
        };
        [
            corner(false, -1.0),
            corner(true, -1.0),
            corner(false, 1.0),
            corner(true, 1.0),
        ]
    }
}

/// Linear premultiplied unorm16 colour, via a lookup table for the sRGB decode.
pub fn linear_u16(c: Color) -> [u16; 4] {
    use std::sync::OnceLock;
    static LUT: OnceLock<[f32; 256]> = OnceLock::new();
    let lut = LUT.get_or_init(|| std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0)));
    let [r, g, b, a] = c.to_rgba8();
    let a = a as f32 / 255.0;
    let q = |v: f32| (v * a * 65535.0 + 0.5) as u16;
    [
        q(lut[r as usize]),
        q(lut[g as usize]),
        q(lut[b as usize]),
        (a * 65535.0 + 0.5) as u16,
    ]
}

/// Indices of the points kept when simplifying a pixel-space polyline: a run of points is
/// replaced by one segment while every skipped point lies within `tol` pixels of it (runs are
/// capped in length so per-vertex colour gradients stay accurate). `tol <= 0` keeps all.
pub fn simplify_polyline(pts: &[Vec2], tol: f32, keep: &mut Vec<usize>) {
    keep.clear();
    let n = pts.len();
    if n == 0 {
        return;
    }
    keep.push(0);
    if tol <= 0.0 || n <= 2 {
        keep.extend(1..n);
        return;
    }
    const MAX_RUN: usize = 24;
    const MAX_LEN: f32 = 48.0;
    let mut anchor = 0;
    let mut j = 1;
    while j < n {
        // Try to extend the run anchor..=j+1.
        let next = j + 1;
        let ok = next < n && next - anchor <= MAX_RUN && {
            let a = pts[anchor];
            let d = pts[next] - a;
            let len = d.length();
            len <= MAX_LEN
                && len > 1e-6
                && (anchor + 1..next).all(|k| {
                    let r = pts[k] - a;
                    let t = r.dot(d) / (len * len);
                    (0.0..=1.0).contains(&t) && (r.perp_dot(d) / len).abs() <= tol
                })
        };
        if ok {
            j = next;
        } else {
            keep.push(j);
            anchor = j;
            j += 1;
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pipe {
    /// Instanced SDF shapes of one kind (see [`kind`]).
    Shape(u32),
    /// Path segments.
    Segments,
}

/// A run of instances of one pipeline with one scissor rect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DrawCmd {
    pub pipe: Pipe,
    pub start: u32,
    pub end: u32,
    /// x, y, width, height in target pixels.
    pub scissor: Option<[u32; 4]>,
}

/// A label resolved to target pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedLabel {
    pub text: String,
    /// Anchor point in target pixels.
    pub pos: Vec2,
    pub anchor: Anchor,
    /// Final font size in pixels.
    pub size: f32,
    pub color: Color,
    /// Clip rect (left, top, right, bottom) in target pixels.
    pub clip: [i32; 4],
}

/// Accumulates everything for one frame.
#[derive(Debug)]
pub struct FrameBuilder {
    pub shapes: Vec<ShapeInstance>,
    pub segments: Vec<SegmentInstance>,
    pub cmds: Vec<DrawCmd>,
    pub labels: Vec<PlacedLabel>,
    /// Path simplification tolerance in pixels (0 = draw every segment).
    pub path_tolerance_px: f32,
    scissor: Option<[u32; 4]>,
    scratch_px: Vec<Vec2>,
    scratch_keep: Vec<usize>,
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
    pub fn clear(&mut self) {
        self.shapes.clear();
        self.segments.clear();
        self.cmds.clear();
        self.labels.clear();
        self.scissor = None;
    }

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

    pub fn push_shape(&mut self, s: ShapeInstance) {
        let i = self.shapes.len() as u32;
        self.shapes.push(s);
        self.extend_cmd(Pipe::Shape(s.kind), i);
    }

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
            kind: kind::RECT,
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
            kind: kind::SOLID,
            stroke_w: 0.0,
            a: [r.min.x.round(), r.min.y.round()],
            b: [r.max.x.round(), r.max.y.round()],
            params: [0.0; 4],
            fill: lin(fill),
            stroke: [0.0; 4],
        });
    }

    pub fn circle(&mut self, center: Vec2, r: f32, fill: Color, stroke: Color, stroke_w: f32) {
        self.push_shape(ShapeInstance {
            kind: kind::CIRCLE,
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
            kind: kind::SEGMENT,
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
            kind: kind::CONE,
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
            kind: kind::GLOW,
            stroke_w: 0.0,
            a: center.into(),
            b: clip.min.into(),
            params: [r, clip.max.x, clip.max.y, 0.0],
            fill: lin(color),
            stroke: [0.0; 4],
        });
    }

    /// Append a scene mapped into `vp`.
    pub fn add_scene(&mut self, scene: &Scene, vp: &Viewport) {
        let prev = self.scissor;
        if vp.clip {
            self.scissor = scissor_for(vp);
        }
        SceneMapper::new(scene, vp).emit(self);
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

/// Scene -> pixel mapping for one viewport.
pub struct SceneMapper<'a> {
    pub scene: &'a Scene,
    pub vp: &'a Viewport,
    /// Pixels per scene unit.
    pub scale: f32,
    origin: Vec2,
}

impl<'a> SceneMapper<'a> {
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
    #[inline]
    pub fn px(&self, p: Vec2) -> Vec2 {
        self.origin + p * self.scale
    }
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
                Color::hex(0x202124),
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
                        (base.lerp(Color::hex(0x00e040), 0.5), 3.0)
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

/// Bytes per row of a readback buffer: `width * 4` rounded up to
/// `wgpu::COPY_BYTES_PER_ROW_ALIGNMENT` (256).
pub fn padded_bytes_per_row(width: u32) -> u32 {
    let unpadded = width * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    unpadded.div_ceil(align) * align
}

/// Copy `height` rows of `width * 4` bytes out of a padded buffer.
pub fn unpad_rows(padded: &[u8], width: u32, height: u32) -> Vec<u8> {
    let stride = padded_bytes_per_row(width) as usize;
    let row = width as usize * 4;
    let mut out = Vec::with_capacity(row * height as usize);
    for y in 0..height as usize {
        out.extend_from_slice(&padded[y * stride..y * stride + row]);
    }
    out
}

#[cfg(test)]
mod tests {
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
        let mut f = FrameBuilder {
            path_tolerance_px: 0.0,
            ..Default::default()
        };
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
        let cones: Vec<_> = f.shapes.iter().filter(|i| i.kind == kind::CONE).collect();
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
        let body = f.shapes.iter().find(|i| i.kind == kind::RECT).unwrap();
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
            .filter(|i| i.kind == kind::SEGMENT && i.params[1] == 0.0)
            .count();
        assert_eq!(grid, 58);
    }

    #[test]
    fn scissor_clamps_to_target() {
        let v = Viewport::sub(Rect::new(-10.0, 5.5, 120.2, 500.0), [100, 100], 1.0);
        assert_eq!(scissor_for(&v), Some([0, 5, 100, 95]));
    }

    #[test]
    fn row_padding() {
        assert_eq!(padded_bytes_per_row(64), 256);
        assert_eq!(padded_bytes_per_row(65), 512);
        assert_eq!(padded_bytes_per_row(1), 256);
        assert_eq!(padded_bytes_per_row(300), 1280);
        assert_eq!(padded_bytes_per_row(1024), 4096);
        let w = 3;
        let stride = padded_bytes_per_row(w) as usize;
        let mut buf = vec![0xEEu8; stride * 2];
        for y in 0..2 {
            for x in 0..(w as usize * 4) {
                buf[y * stride + x] = (y * 100 + x) as u8;
            }
        }
        let out = unpad_rows(&buf, w, 2);
        assert_eq!(out.len(), 24);
        assert_eq!(out[0], 0);
        assert_eq!(out[11], 11);
        assert_eq!(out[12], 100);
        assert!(!out.contains(&0xEE));
    }

    #[test]
    fn simplification_merges_straight_runs_only() {
        let mut keep = Vec::new();
        let line: Vec<Vec2> = (0..10).map(|i| Vec2::new(i as f32, 0.0)).collect();
        simplify_polyline(&line, 0.2, &mut keep);
        assert_eq!(keep, vec![0, 9]);
        simplify_polyline(&line, 0.0, &mut keep);
        assert_eq!(keep.len(), 10);
        // A right-angle corner is kept.
        let corner = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(5.0, 0.0),
            Vec2::new(10.0, 0.0),
            Vec2::new(10.0, 5.0),
            Vec2::new(10.0, 10.0),
        ];
        simplify_polyline(&corner, 0.2, &mut keep);
        assert_eq!(keep, vec![0, 2, 4]);
        // Back-tracking is not merged away.
        let back = vec![Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(5.0, 0.0)];
        simplify_polyline(&back, 0.2, &mut keep);
        assert_eq!(keep, vec![0, 1, 2]);
    }

    #[test]
    fn linear_colour_packing() {
        assert_eq!(linear_u16(Color::WHITE), [65535; 4]);
        assert_eq!(linear_u16(Color::BLACK.with_alpha(0.0)), [0; 4]);
        let mid = linear_u16(Color::rgb(0.5, 0.5, 0.5));
        assert!((mid[0] as f32 / 65535.0 - 0.214).abs() < 0.002);
    }

    #[test]
    fn thin_lines_fade() {
        let (w, c) = thin(0.25, Color::BLACK);
        assert_eq!(w, 1.0);
        assert!((c.a - 0.25).abs() < 1e-6);
    }
}
