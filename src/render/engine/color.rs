//! Colours: sRGB with straight alpha as the scenes give them, and the linear premultiplied
//! form the shaders blend with. Which colour means what is the caller's business (the
//! hexevo drawing reads them from [`crate::render::theme`]).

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
