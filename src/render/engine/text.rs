//! Text labels through glyphon (cosmic-text) with a bundled font, so output never depends
//! on the fonts installed on the machine.

use std::collections::HashMap;

use glam::Vec2;
use glyphon::{
    fontdb, Attrs, Buffer, Cache, Family, FontSystem, Metrics, Resolution, Shaping, SwashCache,
    TextArea, TextAtlas, TextBounds, TextRenderer, Viewport,
};

use super::frame::PlacedLabel;
use crate::render::RenderError;

/// Ubuntu Light (Ubuntu Font Licence 1.0, see `assets/fonts/UFL.txt`).
pub static FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/Ubuntu-Light.ttf");
/// Family name of the bundled font.
pub const FONT_FAMILY: &str = "Ubuntu";

/// A `FontSystem` that knows only the bundled font (no system font scan).
pub fn bundled_font_system() -> FontSystem {
    let mut db = fontdb::Database::new();
    db.load_font_data(FONT_BYTES.to_vec());
    db.set_sans_serif_family(FONT_FAMILY);
    db.set_serif_family(FONT_FAMILY);
    db.set_monospace_family(FONT_FAMILY);
    FontSystem::new_with_locale_and_db("en-US".to_string(), db)
}

/// Shapes `text` at `size` px with the bundled font: the buffer and its extent (widest
/// line, total height). The one place text is shaped, so what layout measures is what the
/// GPU draws.
fn shape(fs: &mut FontSystem, text: &str, size: f32) -> (Buffer, Vec2) {
    let size = size.max(1.0);
    let mut buffer = Buffer::new(fs, Metrics::new(size, size * LINE_HEIGHT));
    buffer.set_size(None, None);
    buffer.set_text(
        text,
        &Attrs::new().family(Family::SansSerif),
        Shaping::Advanced,
        None,
    );
    buffer.shape_until_scroll(fs, false);
    let mut w: f32 = 0.0;
    let mut h: f32 = 0.0;
    for run in buffer.layout_runs() {
        w = w.max(run.line_w);
        h = h.max(run.line_top + run.line_height);
    }
    (buffer, Vec2::new(w, h))
}

/// Text measurement without a GPU (the same shaping as [`TextLayer`]), for laying figures
/// out and for testing that layout.
pub struct TextMeasure {
    font_system: FontSystem,
    cache: HashMap<(String, u32), Vec2>,
}

impl Default for TextMeasure {
    fn default() -> Self {
        TextMeasure {
            font_system: bundled_font_system(),
            cache: HashMap::new(),
        }
    }
}

impl TextMeasure {
    /// Width and height in pixels of `text` at font size `size` px.
    pub fn measure(&mut self, text: &str, size: f32) -> Vec2 {
        let fs = &mut self.font_system;
        *self
            .cache
            .entry(key(text, size))
            .or_insert_with(|| shape(fs, text, size).1)
    }
}

struct CachedBuffer {
    buffer: Buffer,
    size: Vec2,
    used: bool,
}

/// Line height as a multiple of the font size.
pub const LINE_HEIGHT: f32 = 1.2;

/// glyphon state: font system, glyph atlas, text renderer, and shaped buffers cached by
/// (text, size) across frames.
pub struct TextLayer {
    font_system: FontSystem,
    swash: SwashCache,
    atlas: TextAtlas,
    viewport: Viewport,
    renderer: TextRenderer,
    buffers: HashMap<(String, u32), CachedBuffer>,
    /// (buffer key, left, top, colour, clip) for the frame being drawn.
    placed: Vec<Placed>,
}

/// A text buffer placed for the frame: (buffer key, left, top, colour, clip).
type Placed = ((String, u32), f32, f32, glyphon::Color, [i32; 4]);

fn key(text: &str, size: f32) -> (String, u32) {
    (text.to_string(), size.max(1.0).to_bits())
}

impl TextLayer {
    /// A text layer for targets of `format` with `sample_count` samples.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let cache = Cache::new(device);
        let viewport = Viewport::new(device, &cache);
        let mut atlas = TextAtlas::new(device, queue, &cache, format);
        let renderer = TextRenderer::new(
            &mut atlas,
            device,
            wgpu::MultisampleState {
                count: sample_count,
                ..Default::default()
            },
            None,
        );
        TextLayer {
            font_system: bundled_font_system(),
            swash: SwashCache::new(),
            atlas,
            viewport,
            renderer,
            buffers: HashMap::new(),
            placed: Vec::new(),
        }
    }

    fn ensure(&mut self, text: &str, size: f32) -> (String, u32) {
        let k = key(text, size);
        let fs = &mut self.font_system;
        let entry = self.buffers.entry(k.clone()).or_insert_with(|| {
            let (buffer, size) = shape(fs, text, size);
            CachedBuffer {
                buffer,
                size,
                used: false,
            }
        });
        entry.used = true;
        k
    }

    /// Width and height in pixels of `text` at font size `size` px.
    pub fn measure(&mut self, text: &str, size: f32) -> Vec2 {
        let k = self.ensure(text, size);
        self.buffers[&k].size
    }

    /// Shape and upload the labels of one frame.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_size: [u32; 2],
        labels: &[PlacedLabel],
    ) -> Result<(), RenderError> {
        for b in self.buffers.values_mut() {
            b.used = false;
        }
        self.placed.clear();
        for l in labels {
            if l.text.is_empty() {
                continue;
            }
            let k = self.ensure(&l.text, l.size);
            let size = self.buffers[&k].size;
            let top_left = l.pos - l.anchor.fraction() * size;
            let [r, g, b, a] = l.color.to_rgba8();
            self.placed.push((
                k,
                top_left.x.round(),
                top_left.y.round(),
                glyphon::Color::rgba(r, g, b, a),
                l.clip,
            ));
        }
        self.buffers.retain(|_, b| b.used);

        self.viewport.update(
            queue,
            Resolution {
                width: target_size[0],
                height: target_size[1],
            },
        );
        let buffers = &self.buffers;
        let areas = self
            .placed
            .iter()
            .map(|(k, left, top, color, clip)| TextArea {
                buffer: &buffers[k].buffer,
                left: *left,
                top: *top,
                scale: 1.0,
                bounds: TextBounds {
                    left: clip[0],
                    top: clip[1],
                    right: clip[2],
                    bottom: clip[3],
                },
                default_color: *color,
                custom_glyphs: &[],
            });
        self.renderer
            .prepare(
                device,
                queue,
                &mut self.font_system,
                &mut self.atlas,
                &self.viewport,
                areas,
                &mut self.swash,
            )
            .map_err(|e| RenderError::Text(e.to_string()))?;
        Ok(())
    }

    /// Draw what `prepare` uploaded into an existing render pass.
    pub fn render(&self, pass: &mut wgpu::RenderPass<'_>) -> Result<(), RenderError> {
        self.renderer
            .render(&self.atlas, &self.viewport, pass)
            .map_err(|e| RenderError::Text(e.to_string()))
    }

    /// Free atlas space of glyphs not used in the last frame (call after submitting).
    pub fn trim(&mut self) {
        self.atlas.trim();
    }
}
