//! GPU instance data: the SDF shapes and path segments the renderer uploads, in target
//! pixels, and the shape kinds with the shader entry point each is drawn by.

use glam::Vec2;

use super::color::{srgb_to_linear, Color};

/// Shape kinds understood by `shaders/shapes.wgsl`: the value is what the shader's
/// `switch inst.kind` reads, and each kind is drawn by its own pipeline, whose fragment
/// entry point [`ShapeKind::entry_point`] names.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShapeKind {
    /// Rounded-or-not rectangle with a stroke. a = min corner, b = max corner.
    Rect = 0,
    /// Circle with a stroke. a = centre, params\[0\] = radius.
    Circle = 1,
    /// Capsule from a to b (a line with round or butt caps).
    Segment = 2,
    /// A circular sector (a wedge): apex a, direction, range and spread in params.
    Cone = 3,
    /// A soft radial glow.
    Glow = 4,
    /// Axis-aligned opaque-or-not fill snapped to whole pixels, no SDF (cheap, for big
    /// areas: background, floor, walls). a = min corner, b = max corner.
    Solid = 5,
}

impl ShapeKind {
    /// Every kind, in the order of their values (the renderer's pipeline index).
    pub const ALL: [ShapeKind; 6] = [
        ShapeKind::Rect,
        ShapeKind::Circle,
        ShapeKind::Segment,
        ShapeKind::Cone,
        ShapeKind::Glow,
        ShapeKind::Solid,
    ];

    /// The kind of value `id`, if any.
    pub fn of(id: u32) -> Option<Self> {
        Self::ALL.get(id as usize).copied()
    }

    /// The value stored in [`ShapeInstance::kind`] (and read by the shader).
    pub const fn id(self) -> u32 {
        self as u32
    }

    /// The fragment shader entry point in `shaders/shapes.wgsl` that draws this kind.
    pub const fn entry_point(self) -> &'static str {
        match self {
            ShapeKind::Rect => "fs_rect",
            ShapeKind::Circle => "fs_circle",
            ShapeKind::Segment => "fs_segment",
            ShapeKind::Cone => "fs_cone",
            ShapeKind::Glow => "fs_glow",
            ShapeKind::Solid => "fs_solid",
        }
    }

    /// The pipeline's debug label.
    pub const fn label(self) -> &'static str {
        match self {
            ShapeKind::Rect => "hexevo shapes: rect",
            ShapeKind::Circle => "hexevo shapes: circle",
            ShapeKind::Segment => "hexevo shapes: segment",
            ShapeKind::Cone => "hexevo shapes: cone",
            ShapeKind::Glow => "hexevo shapes: glow",
            ShapeKind::Solid => "hexevo shapes: solid",
        }
    }
}

/// One SDF shape (see `shaders/shapes.wgsl` for the meaning of `a`, `b`, `params`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShapeInstance {
    /// [`ShapeKind::id`] of the shape.
    pub kind: u32,
    /// Stroke width in pixels.
    pub stroke_w: f32,
    /// First point (pixels).
    pub a: [f32; 2],
    /// Second point (pixels).
    pub b: [f32; 2],
    /// Kind-specific parameters (radius, range, spread, ...).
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
    /// Start point (pixels).
    pub a: [f32; 2],
    /// End point (pixels).
    pub b: [f32; 2],
    /// Colour at the start.
    pub ca: [u16; 4],
    /// Colour at the end.
    pub cb: [u16; 4],
    /// Half the line width (pixels).
    pub half_width: f32,
}

/// One corner of a segment quad, as uploaded (see `shaders/paths.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SegmentVertex {
    /// Corner position (pixels).
    pub pos: [f32; 2],
    /// Segment coordinates u, v, the segment's length and half width.
    pub uv_len_hw: [f32; 4],
    /// Colour at this corner.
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_colour_packing() {
        assert_eq!(linear_u16(Color::WHITE), [65535; 4]);
        assert_eq!(linear_u16(Color::BLACK.with_alpha(0.0)), [0; 4]);
        let mid = linear_u16(Color::rgb(0.5, 0.5, 0.5));
        assert!((mid[0] as f32 / 65535.0 - 0.214).abs() < 0.002);
    }

    /// The pipeline index of a kind is its value, and every kind names its own entry point.
    #[test]
    fn shape_kinds_index_their_pipelines() {
        for (i, k) in ShapeKind::ALL.iter().enumerate() {
            assert_eq!(k.id() as usize, i);
        }
        let mut eps: Vec<_> = ShapeKind::ALL.iter().map(|k| k.entry_point()).collect();
        eps.sort();
        eps.dedup();
        assert_eq!(eps.len(), ShapeKind::ALL.len());
        let src = include_str!("../../../shaders/shapes.wgsl");
        for k in ShapeKind::ALL {
            assert!(src.contains(&format!("fn {}(", k.entry_point())), "{k:?}");
        }
    }
}
