//! The pixel backend of every plotters chart: plotters' RGB bitmap, with text laid out and
//! drawn by hexevo itself.
//!
//! **Why not plotters' own text.** plotters 0.3.7 draws each glyph of a string at the start
//! of its advance, without the glyph's left side bearing (`ab_glyph.rs`: the outline's
//! pixels are offset by the pen position only, not by `px_bounds().min.x`). Digits in the
//! shipped font are tabular and a '1' is a narrow glyph centred in a digit-wide cell, so
//! "150" came out as "1 50" and "10" as "1 0" in every chart. [`PlotBackend::draw_text`]
//! places each glyph where the font says (pen position plus bearing, kerned, at sub-pixel
//! precision) and measures strings the same way, so layout and drawing agree.
//!
//! Everything else (lines, rectangles, polygons, circles, bitmaps) is the bitmap backend's
//! own; the vertical placement of a line of text is plotters' (the baseline half the text's
//! size below its top), so charts keep their layout.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters::backend::{BitMapBackend, DrawingBackend};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

/// hexevo's font, parsed once (the font of the studio and of every figure).
fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        FontRef::try_from_slice(crate::render::text::FONT_BYTES)
            .expect("the embedded font is a valid TrueType font")
    })
}

/// The width of `text` at `size` pixels (advances and kerning, as drawn) and its height
/// (plotters' convention: the size over 1.24).
fn text_box(text: &str, size: f64) -> (f32, f32) {
    let font = font().as_scaled(size as f32);
    let mut width = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            width += font.kern(p, id);
        }
        width += font.h_advance(id);
        prev = Some(id);
    }
    (width, (size / 1.24) as f32)
}

/// A plotters backend drawing into an RGB buffer (`width * height * 3` bytes), like
/// [`BitMapBackend::with_buffer`], whose text is placed glyph by glyph as the font says.
pub struct PlotBackend<'a> {
    inner: BitMapBackend<'a>,
}

impl<'a> PlotBackend<'a> {
    /// Draws into `buf`, an RGB buffer of `size` pixels (panics, as the bitmap backend
    /// does, if the buffer is smaller).
    pub fn with_buffer(buf: &'a mut [u8], size: (u32, u32)) -> Self {
        Self {
            inner: BitMapBackend::with_buffer(buf, size),
        }
    }
}

type Error<'a> = DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;

impl<'a> DrawingBackend for PlotBackend<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), Error<'a>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), Error<'a>> {
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Error<'a>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), Error<'a>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), Error<'a>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), Error<'a>> {
        let (w, h) = text_box(text, style.size());
        Ok((w as u32, h as u32))
    }

    /// Draws `text` anchored at `pos` as the style says (anchor, rotation, colour): each
    /// glyph at its pen position plus its bearing, with its coverage as alpha.
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), Error<'a>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let size = style.size();
        let (w, h) = text_box(text, size);
        let (w, h) = (w as i32, h as i32);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -w,
            HPos::Center => -w / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let trans = style.transform();
        let (bw, bh) = self.get_size();
        let font = font().as_scaled(size as f32);
        let mut pen = 0f32;
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                pen += font.kern(p, id);
            }
            prev = Some(id);
            let glyph = id.with_scale_and_position(font.scale(), ab_glyph::point(pen, 0.0));
            pen += font.h_advance(id);
            let Some(outline) = font.outline_glyph(glyph) else {
                continue; // a space
            };
            let r = outline.px_bounds();
            let (x0, y0) = (r.min.x as i32, (size as f32 / 2.0 + r.min.y) as i32);
            let mut pixels = Vec::new();
            outline.draw(|x, y, coverage| pixels.push((x as i32, y as i32, coverage)));
            for (x, y, coverage) in pixels {
                let (x, y) = trans.transform(x0 + x + dx, y0 + y + dy);
                let (x, y) = (pos.0 + x, pos.1 + y);
                if x >= 0 && x < bw as i32 && y >= 0 && y < bh as i32 {
                    let c = BackendColor {
                        alpha: color.alpha * f64::from(coverage),
                        rgb: color.rgb,
                    };
                    self.inner.draw_pixel((x, y), c)?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use plotters::prelude::*;

    use super::*;

    /// The columns of `buf` (RGB, `w` wide) holding any ink (a channel below 230: the
    /// light font's thin strokes are faint at label sizes).
    fn inked_columns(buf: &[u8], w: usize) -> Vec<bool> {
        let mut cols = vec![false; w];
        for (i, px) in buf.chunks(3).enumerate() {
            if px.iter().any(|&v| v < 230) {
                cols[i % w] = true;
            }
        }
        cols
    }

    /// The widest run of blank columns between the first and last inked ones.
    fn widest_gap(cols: &[bool]) -> usize {
        let first = cols.iter().position(|&c| c).unwrap();
        let last = cols.iter().rposition(|&c| c).unwrap();
        let (mut best, mut run) = (0, 0);
        for &c in &cols[first..=last] {
            run = if c { 0 } else { run + 1 };
            best = best.max(run);
        }
        best
    }

    fn draw(text: &str, size: f64) -> Vec<u8> {
        crate::render::charts::register_plot_font();
        let (w, h) = (200u32, 40u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = PlotBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.draw(&Text::new(text, (10, 10), ("sans-serif", size).into_font()))
                .unwrap();
            root.present().unwrap();
        }
        buf
    }

    #[test]
    fn a_one_sits_next_to_the_digit_after_it() {
        // "10" at a chart's label size: the gap between the '1' and the '0' is the font's
        // (a pixel or two), not the rest of the '1's digit cell (plotters' own drawing left
        // 4-5 blank columns there).
        let cols = inked_columns(&draw("10", 14.0), 200);
        assert!(
            widest_gap(&cols) <= 2,
            "gap {} px in \"10\"",
            widest_gap(&cols)
        );
        // And the drawn ink ends where the measured width says (within a pixel or two).
        let (w, _) = text_box("10", 14.0);
        let last = cols.iter().rposition(|&c| c).unwrap() as f32;
        assert!(
            (last - (10.0 + w)).abs() <= 2.5,
            "ink ends at {last}, width {w}"
        );
    }

    #[test]
    fn text_is_measured_as_it_is_drawn() {
        let font = font().as_scaled(20.0);
        let (w, h) = text_box("AV", 20.0);
        let plain = font.h_advance(font.glyph_id('A')) + font.h_advance(font.glyph_id('V'));
        assert!(w <= plain, "kerning narrows AV: {w} against {plain}");
        assert_eq!(h, (20.0f64 / 1.24) as f32);
    }
}
