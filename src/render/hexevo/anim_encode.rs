//! Animation encoders: animated GIF (the `image` crate's encoder: each frame quantised to
//! its own 256-colour palette with NeuQuant) and animated PNG (APNG, lossless, which every
//! current browser plays). The `image` crate cannot encode animated WebP, so APNG is the
//! browser format. Both loop forever, and the last frame is held for at least
//! [`HOLD_LAST_MS`] so that a viewer sees how it ends before the loop starts again.
//!
//! The whole file is encoded in memory (an animation meant for a README is a few MB at
//! most) and written with [`write_atomic`]: a reader never sees a half-written file, and a
//! failure part-way leaves nothing behind.

use std::path::Path;

use image::RgbaImage;

use crate::error::{Error, Result};
use crate::experiment::fsutil::write_atomic;

/// How long the last frame stays up before the animation loops, at least.
pub const HOLD_LAST_MS: u32 = 1000;

/// Frames per second allowed: a GIF's delay is counted in hundredths of a second, and
/// browsers slow down delays under 2 of them.
pub const FPS_RANGE: std::ops::RangeInclusive<u32> = 1..=50;

/// GIF colour quantisation speed, 1 (best, slowest) to 30: 10 is the `gif` crate's
/// suggested balance; at 1 a 90-frame 480 px replay takes minutes, at 10 seconds.
const GIF_SPEED: i32 = 10;

/// An animation file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnimFormat {
    /// Animated GIF (`.gif`).
    Gif,
    /// Animated PNG (`.png`, `.apng`).
    Apng,
}

impl AnimFormat {
    /// The format a file name asks for, by its extension.
    pub fn of_path(path: &Path) -> Option<AnimFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "gif" => Some(AnimFormat::Gif),
            "png" | "apng" => Some(AnimFormat::Apng),
            _ => None,
        }
    }
}

/// The bytes an encoder writes, kept where they can be taken back once it is done (the
/// encoders of `image` and `png` consume their writer and give it back to no one).
#[derive(Clone, Default)]
struct Bytes(std::sync::Arc<std::sync::Mutex<Vec<u8>>>);

impl std::io::Write for Bytes {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut v = self.0.lock().unwrap_or_else(|p| p.into_inner());
        v.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Bytes {
    fn take(&self) -> Vec<u8> {
        std::mem::take(&mut *self.0.lock().unwrap_or_else(|p| p.into_inner()))
    }
}

/// The format's encoder state.
enum Inner {
    Gif(Box<image::codecs::gif::GifEncoder<Bytes>>),
    Apng {
        writer: png::Writer<Bytes>,
        /// The frame before (APNG frames after the first store only the rectangle that
        /// changed, drawn over it).
        previous: Option<RgbaImage>,
    },
}

/// Encodes a known number of equally sized frames into an animation file in memory.
pub struct AnimEncoder {
    inner: Inner,
    out: Bytes,
    width: u32,
    height: u32,
    frames: u32,
    written: u32,
    fps: u32,
}

impl AnimEncoder {
    /// An encoder for `frames` frames of `width` x `height` at `fps` frames per second.
    pub fn new(
        format: AnimFormat,
        width: u32,
        height: u32,
        frames: u32,
        fps: u32,
    ) -> Result<AnimEncoder> {
        if frames == 0 || !FPS_RANGE.contains(&fps) || width == 0 || height == 0 {
            return Err(Error::input(format!(
                "an animation needs at least one frame, a size above 0 and {}..={} frames per second (got {frames} frames of {width}x{height} at {fps})",
                FPS_RANGE.start(),
                FPS_RANGE.end()
            )));
        }
        let enc = |e: String| Error::Render(format!("animation encoder: {e}"));
        let out = Bytes::default();
        let inner = match format {
            AnimFormat::Gif => {
                if width > u16::MAX as u32 || height > u16::MAX as u32 {
                    return Err(Error::input(format!(
                        "{width}x{height}: a GIF is at most {} pixels a side",
                        u16::MAX
                    )));
                }
                let mut g = image::codecs::gif::GifEncoder::new_with_speed(out.clone(), GIF_SPEED);
                g.set_repeat(image::codecs::gif::Repeat::Infinite)
                    .map_err(|e| enc(e.to_string()))?;
                Inner::Gif(Box::new(g))
            }
            AnimFormat::Apng => {
                let mut e = png::Encoder::new(out.clone(), width, height);
                e.set_color(png::ColorType::Rgb);
                e.set_depth(png::BitDepth::Eight);
                e.set_compression(png::Compression::Balanced);
                e.set_animated(frames, 0).map_err(|e| enc(e.to_string()))?;
                let writer = e.write_header().map_err(|e| enc(e.to_string()))?;
                Inner::Apng {
                    writer,
                    previous: None,
                }
            }
        };
        Ok(AnimEncoder {
            inner,
            out,
            width,
            height,
            frames,
            written: 0,
            fps,
        })
    }

    /// How long frame `i` stays up, in milliseconds (exactly `1000 / fps` for APNG; a GIF
    /// rounds it to hundredths of a second).
    fn delay_ms(&self, i: u32) -> f64 {
        let d = 1000.0 / self.fps as f64;
        if i + 1 == self.frames {
            d.max(HOLD_LAST_MS as f64)
        } else {
            d
        }
    }

    /// Adds the next frame.
    pub fn push(&mut self, img: &RgbaImage) -> Result<()> {
        if img.dimensions() != (self.width, self.height) || self.written >= self.frames {
            return Err(Error::Render(format!(
                "animation frame {} of {}: {}x{} given, {}x{} expected",
                self.written,
                self.frames,
                img.width(),
                img.height(),
                self.width,
                self.height
            )));
        }
        let enc = |e: String| Error::Render(format!("animation encoder: {e}"));
        let ms = self.delay_ms(self.written);
        match &mut self.inner {
            Inner::Gif(g) => {
                let cs = (ms / 10.0).round().max(2.0) as u32;
                let delay = image::Delay::from_numer_denom_ms(cs * 10, 1);
                g.encode_frame(image::Frame::from_parts(img.clone(), 0, 0, delay))
                    .map_err(|e| enc(e.to_string()))?;
            }
            Inner::Apng { writer, previous } => {
                // Delays as num/den seconds: 1/fps exactly, or the hold in milliseconds.
                let (num, den) = if self.written + 1 == self.frames && ms > 1000.0 / self.fps as f64
                {
                    (HOLD_LAST_MS as u16, 1000)
                } else {
                    (1, self.fps as u16)
                };
                let [x, y, w, h] = match previous {
                    None => [0, 0, self.width, self.height],
                    Some(p) => changed_rect(p, img),
                };
                let apng = |e: png::EncodingError| enc(e.to_string());
                writer.set_frame_delay(num, den).map_err(apng)?;
                // Position first at 0, so every size fits while it is set; then move.
                writer.reset_frame_position().map_err(apng)?;
                writer.set_frame_dimension(w, h).map_err(apng)?;
                writer.set_frame_position(x, y).map_err(apng)?;
                // The rectangle replaces what is there; the rest stays from the frame before.
                writer.set_blend_op(png::BlendOp::Source).map_err(apng)?;
                writer.set_dispose_op(png::DisposeOp::None).map_err(apng)?;
                writer
                    .write_image_data(&crop_rgb(img, [x, y, w, h]))
                    .map_err(apng)?;
                *previous = Some(img.clone());
            }
        }
        self.written += 1;
        Ok(())
    }

    /// The encoded file, once every frame is pushed.
    pub fn finish(self) -> Result<Vec<u8>> {
        if self.written != self.frames {
            return Err(Error::Render(format!(
                "animation encoder: {} of {} frames given",
                self.written, self.frames
            )));
        }
        let enc = |e: String| Error::Render(format!("animation encoder: {e}"));
        match self.inner {
            // The `gif` encoder writes the trailer when it is dropped.
            Inner::Gif(g) => drop(g),
            Inner::Apng { writer, .. } => writer.finish().map_err(|e| enc(e.to_string()))?,
        }
        Ok(self.out.take())
    }
}

/// The smallest rectangle `[x, y, w, h]` outside which `a` and `b` are equal (1 x 1 at the
/// origin when they are equal everywhere: an APNG frame cannot be empty).
pub fn changed_rect(a: &RgbaImage, b: &RgbaImage) -> [u32; 4] {
    let (w, h) = b.dimensions();
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    let row = w as usize * 4;
    for (y, (ra, rb)) in a
        .as_raw()
        .chunks(row)
        .zip(b.as_raw().chunks(row))
        .enumerate()
    {
        if ra == rb {
            continue;
        }
        let first = ra.chunks(4).zip(rb.chunks(4)).position(|(p, q)| p != q);
        let last = ra.chunks(4).zip(rb.chunks(4)).rposition(|(p, q)| p != q);
        if let (Some(f), Some(l)) = (first, last) {
            x0 = x0.min(f as u32);
            x1 = x1.max(l as u32 + 1);
            y0 = y0.min(y as u32);
            y1 = y as u32 + 1;
        }
    }
    if x1 <= x0 {
        [0, 0, 1, 1]
    } else {
        [x0, y0, x1 - x0, y1 - y0]
    }
}

/// The RGB bytes of a rectangle of `img` (frames are opaque: alpha is left out).
fn crop_rgb(img: &RgbaImage, [x, y, w, h]: [u32; 4]) -> Vec<u8> {
    let mut out = Vec::with_capacity(w as usize * h as usize * 3);
    for r in y..y + h {
        for c in x..x + w {
            out.extend_from_slice(&img.get_pixel(c, r).0[..3]);
        }
    }
    out
}

/// Writes `bytes` to `path` atomically ([`write_atomic`], the one atomic writer), making
/// its folder if needed (as [`save_png_atomic`](crate::render::save_png_atomic) does for
/// images).
pub fn save_animation_atomic(bytes: &[u8], path: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    write_atomic(path, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{AnimationDecoder, Rgba};

    /// Frames of a square moving over a gradient.
    fn frames(n: u32) -> Vec<RgbaImage> {
        (0..n)
            .map(|i| {
                RgbaImage::from_fn(40, 30, |x, y| {
                    if (x / 8) == i && (8..16).contains(&y) {
                        Rgba([200, 30, 30, 255])
                    } else {
                        Rgba([(x * 6) as u8, (y * 8) as u8, 120, 255])
                    }
                })
            })
            .collect()
    }

    fn encode(format: AnimFormat, f: &[RgbaImage]) -> Vec<u8> {
        let mut e = AnimEncoder::new(format, 40, 30, f.len() as u32, 10).unwrap();
        for img in f {
            e.push(img).unwrap();
        }
        e.finish().unwrap()
    }

    /// APNG is lossless: the decoded frames (composited by `image`'s APNG decoder from the
    /// changed rectangles) are the frames given, pixel for pixel, with their delays.
    #[test]
    fn apng_frames_decode_to_the_frames_given() {
        let f = frames(5);
        let bytes = encode(AnimFormat::Apng, &f);
        let dec = image::codecs::png::PngDecoder::new(std::io::Cursor::new(bytes)).unwrap();
        let got = dec.apng().unwrap().into_frames().collect_frames().unwrap();
        assert_eq!(got.len(), f.len());
        for (i, (g, want)) in got.iter().zip(&f).enumerate() {
            assert!(g.buffer() == want, "frame {i} differs");
            let (num, den) = g.delay().numer_denom_ms();
            let ms = num as f64 / den as f64;
            let expect = if i == f.len() - 1 { 1000.0 } else { 100.0 };
            assert!((ms - expect).abs() < 1e-6, "frame {i}: {ms} ms");
        }
    }

    /// The changed rectangle is tight, and 1 x 1 for equal frames.
    #[test]
    fn changed_rect_is_the_bounding_box_of_the_difference() {
        let a = RgbaImage::from_pixel(20, 10, Rgba([1, 2, 3, 255]));
        assert_eq!(changed_rect(&a, &a), [0, 0, 1, 1]);
        let mut b = a.clone();
        b.put_pixel(3, 7, Rgba([0, 0, 0, 255]));
        b.put_pixel(12, 2, Rgba([0, 0, 0, 255]));
        assert_eq!(changed_rect(&a, &b), [3, 2, 10, 6]);
    }

    /// A GIF holds every frame at the size given, each close in colour to its own frame
    /// (quantised: nearer to it than to any other), with the delay rounded to hundredths
    /// and the last frame held.
    #[test]
    fn gif_frames_decode_close_to_the_frames_given() {
        let f = frames(4);
        let bytes = encode(AnimFormat::Gif, &f);
        let dec = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(bytes)).unwrap();
        let got = dec.into_frames().collect_frames().unwrap();
        assert_eq!(got.len(), 4);
        let err = |a: &RgbaImage, b: &RgbaImage| {
            a.as_raw()
                .iter()
                .zip(b.as_raw())
                .map(|(x, y)| (*x as f64 - *y as f64).abs())
                .sum::<f64>()
                / a.as_raw().len() as f64
        };
        for (i, g) in got.iter().enumerate() {
            assert_eq!(g.buffer().dimensions(), (40, 30));
            let own = err(g.buffer(), &f[i]);
            assert!(own < 10.0, "frame {i}: mean error {own}");
            for (j, other) in f.iter().enumerate().filter(|(j, _)| *j != i) {
                let e = err(g.buffer(), other);
                assert!(own < e, "frame {i} is nearer frame {j}: {own} >= {e}");
            }
            let (num, den) = g.delay().numer_denom_ms();
            let expect = if i == 3 { 1000 } else { 100 };
            assert_eq!(num / den, expect, "frame {i}");
        }
    }

    #[test]
    fn a_wrong_frame_count_or_size_is_an_error() {
        let f = frames(2);
        let mut e = AnimEncoder::new(AnimFormat::Apng, 40, 30, 3, 10).unwrap();
        e.push(&f[0]).unwrap();
        assert!(e.push(&RgbaImage::new(10, 10)).is_err());
        e.push(&f[1]).unwrap();
        assert!(e.finish().is_err());
        assert!(AnimEncoder::new(AnimFormat::Gif, 40, 30, 2, 0).is_err());
        assert!(AnimEncoder::new(AnimFormat::Gif, 40, 30, 0, 10).is_err());
    }
}
