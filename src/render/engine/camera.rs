//! The camera (which part of the scene a viewport shows, pan and zoom) and the viewport
//! (where in the render target a scene goes, at what pixel scale).

use glam::Vec2;

use super::geom::Rect;

/// Maps a region of the scene onto a pixel viewport, preserving aspect ratio.
///
/// At `zoom == 1` the whole of `view` fits in the viewport, centred. `center` is the scene
/// point shown at the viewport centre (pan); `zoom > 1` magnifies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The area the camera fits into the viewport (scene units).
    pub view: Rect,
    /// The point at the viewport's centre (scene units).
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

#[cfg(test)]
mod camera_tests {
    use super::*;

    fn vp(w: u32, h: u32) -> Viewport {
        Viewport::full(w, h)
    }

    #[test]
    fn camera_maps_scene_to_pixels_y_down() {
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
}
