//! Offscreen rendering: create a target texture (plus an MSAA texture), draw, resolve, copy to
//! a buffer with 256-byte row padding, map, and return an `image::RgbaImage`.

use std::io::Write;
use std::path::Path;

use image::RgbaImage;

use super::camera::Viewport;
use super::color::Color;
use super::emit::Draw;
use super::gpu::{GpuContext, TARGET_FORMAT};
use super::readback::{padded_bytes_per_row, unpad_rows};
use super::renderer::{Layer, Renderer};
use crate::experiment::fsutil::write_atomic_with;
use crate::render::RenderError;

/// Default MSAA sample count for offscreen images. Shapes are antialiased by their SDF
/// coverage, so MSAA adds little and costs 3-4x on software rasterisers (lavapipe); use
/// [`Offscreen::with_sample_count`] for 4x.
pub const DEFAULT_SAMPLE_COUNT: u32 = 1;

struct Target {
    width: u32,
    height: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    readback: wgpu::Buffer,
}

impl Target {
    fn new(device: &wgpu::Device, width: u32, height: u32, sample_count: u32) -> Target {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("hexevo offscreen colour"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: TARGET_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("hexevo offscreen colour view"),
            ..Default::default()
        });
        let msaa_view = (sample_count > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("hexevo offscreen msaa"),
                    size,
                    mip_level_count: 1,
                    sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format: TARGET_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor {
                    label: Some("hexevo offscreen msaa view"),
                    ..Default::default()
                })
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("hexevo readback"),
            size: padded_bytes_per_row(width) as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Target {
            width,
            height,
            texture,
            view,
            msaa_view,
            readback,
        }
    }
}

/// A [`Renderer`] plus a reusable offscreen target of the last requested size.
pub struct Offscreen {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: Renderer,
    target: Option<Target>,
    /// Colour the image is cleared to before drawing.
    pub clear: Color,
}

impl Offscreen {
    /// An offscreen renderer on `ctx` with the default MSAA sample count.
    pub fn new(ctx: &GpuContext) -> Offscreen {
        Self::with_sample_count(ctx, DEFAULT_SAMPLE_COUNT)
    }

    /// An offscreen renderer on `ctx` with `sample_count` MSAA samples.
    pub fn with_sample_count(ctx: &GpuContext, sample_count: u32) -> Offscreen {
        Offscreen {
            device: ctx.device.clone(),
            queue: ctx.queue.clone(),
            renderer: Renderer::new(&ctx.device, &ctx.queue, TARGET_FORMAT, sample_count),
            target: None,
            clear: Color::WHITE,
        }
    }

    /// Clones of the device and queue (cheap handles).
    pub fn device_queue(&self) -> (wgpu::Device, wgpu::Queue) {
        (self.device.clone(), self.queue.clone())
    }

    /// The renderer it draws with.
    pub fn renderer(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    /// Render one scene filling a `width` x `height` image.
    pub fn render_scene(
        &mut self,
        scene: &dyn Draw,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        let vp = Viewport::full(width, height);
        self.render_layers(
            width,
            height,
            &[Layer {
                scene,
                viewport: vp,
            }],
        )
    }

    /// Render several scenes, each in its own viewport, into one image.
    pub fn render_layers(
        &mut self,
        width: u32,
        height: u32,
        layers: &[Layer<'_>],
    ) -> Result<RgbaImage, RenderError> {
        self.check_size(width, height)?;
        self.renderer
            .prepare_layers(&self.device, &self.queue, [width, height], layers)?;
        self.draw_and_read(width, height)
    }

    fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::BadSize { width, height, max });
        }
        Ok(())
    }

    /// Draw whatever the renderer has prepared into a fresh image of this size.
    pub fn draw_and_read(&mut self, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
        self.draw_and_start_read(width, height)?.wait()
    }

    /// [`Offscreen::draw_and_read`] without waiting: draws, starts the readback and
    /// returns it in flight. A page cannot block on the GPU (its readback completes on the
    /// browser's event loop), so it asks [`PendingImage::try_take`] again each frame.
    pub fn draw_and_start_read(
        &mut self,
        width: u32,
        height: u32,
    ) -> Result<PendingImage, RenderError> {
        self.check_size(width, height)?;
        let sample_count = self.renderer.sample_count();
        if !matches!(&self.target, Some(t) if t.width == width && t.height == height) {
            self.target = Some(Target::new(&self.device, width, height, sample_count));
        }
        let t = self.target.as_ref().expect("target just created");
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("hexevo offscreen encoder"),
            });
        let (view, resolve) = match &t.msaa_view {
            Some(m) => (m, Some(&t.view)),
            None => (&t.view, None),
        };
        self.renderer
            .render_to_view(&mut encoder, view, resolve, Some(self.clear))?;
        let bpr = padded_bytes_per_row(width);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &t.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(bpr),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        self.renderer.trim();
        Ok(PendingImage {
            device: self.device.clone(),
            buffer: t.readback.clone(),
            width,
            height,
            mapped: None,
        })
    }
}

/// Where a buffer map's outcome lands when wgpu calls back (shared with the callback).
type MapSlot = std::sync::Arc<std::sync::Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>;

/// An image drawn on the GPU whose readback may not have completed yet
/// ([`Offscreen::draw_and_start_read`]). It holds the readback buffer, so the
/// [`Offscreen`] that drew it may be dropped meanwhile.
pub struct PendingImage {
    device: wgpu::Device,
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    /// The map's outcome once asked for ([`PendingImage::try_take`]).
    mapped: Option<MapSlot>,
}

impl PendingImage {
    /// The image, waiting for the GPU (native only: a page cannot block).
    pub fn wait(self) -> Result<RgbaImage, RenderError> {
        let pixels = read_buffer(&self.device, &self.buffer, self.width, self.height)?;
        RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| RenderError::Readback("pixel buffer has the wrong size".into()))
    }

    /// The image once the GPU has handed it back, else `None` (ask again later; the first
    /// call starts the map). Never blocks.
    pub fn try_take(&mut self) -> Option<Result<RgbaImage, RenderError>> {
        let slot = self.mapped.get_or_insert_with(|| {
            let slot = std::sync::Arc::new(std::sync::Mutex::new(None));
            let s = slot.clone();
            self.buffer
                .slice(..)
                .map_async(wgpu::MapMode::Read, move |r| {
                    *s.lock().expect("readback slot") = Some(r);
                });
            slot
        });
        let slot = slot.clone();
        let _ = self.device.poll(wgpu::PollType::Poll);
        let done = slot.lock().expect("readback slot").take()?;
        Some(match done {
            Err(e) => Err(RenderError::Readback(e.to_string())),
            Ok(()) => {
                let pixels = {
                    let slice = self.buffer.slice(..);
                    match slice.get_mapped_range() {
                        Ok(data) => Ok(unpad_rows(&data, self.width, self.height)),
                        Err(e) => Err(RenderError::Readback(e.to_string())),
                    }
                };
                self.buffer.unmap();
                pixels.and_then(|p| {
                    RgbaImage::from_raw(self.width, self.height, p).ok_or_else(|| {
                        RenderError::Readback("pixel buffer has the wrong size".into())
                    })
                })
            }
        })
    }
}

/// Map a padded readback buffer, wait for the GPU, and return tightly packed RGBA rows.
pub fn read_buffer(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, RenderError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let out = {
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        unpad_rows(&data, width, height)
    };
    buffer.unmap();
    Ok(out)
}

/// Encode `img` as PNG into a temporary file next to `path`, then rename it into place, so
/// readers never see a half-written file (the one atomic writer,
/// [`write_atomic_with`]); makes the folder if needed.
pub fn save_png_atomic(img: &RgbaImage, path: impl AsRef<Path>) -> Result<(), RenderError> {
    let path = path.as_ref();
    let io = |source: std::io::Error| RenderError::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io)?;
    write_atomic_with(path, io, |file| {
        let mut w = std::io::BufWriter::new(file);
        img.write_to(&mut w, image::ImageFormat::Png)
            .map_err(|e| RenderError::Png {
                path: path.display().to_string(),
                message: e.to_string(),
            })?;
        w.flush().map_err(io)
    })
}
