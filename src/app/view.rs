//! The colony view: helper renderer output drawn through an egui-wgpu paint callback.
//!
//! The render [`Renderer`] blends in linear light into an sRGB texture, while eframe's
//! swapchain is usually a non-sRGB (`Bgra8Unorm`) target that egui fills with gamma-space
//! colours. So the callback's `prepare` uploads the scene and draws it (with 4x MSAA) into
//! an sRGB texture the size of the view, and `paint` copies that texture into egui's render
//! pass with a small blit pipeline that encodes to the swapchain's colour space. Pipelines
//! are created once and kept in [`egui_wgpu::CallbackResources`].

use std::sync::Arc;

use egui_wgpu::wgpu;
use glam::Vec2;

use crate::render::colony::{drawn_block, ColonyScene};
use crate::render::scene::{Camera, Color, Viewport};
use crate::render::{Renderer, TARGET_FORMAT};

/// MSAA samples of the colony view's own texture.
const SAMPLES: u32 = 4;

const BLIT_WGSL: &str = r#"
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var smp: sampler;
struct VsOut { @builtin(position) pos: vec4f, @location(0) uv: vec2f };
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    var o: VsOut;
    o.pos = vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    o.uv = uv;
    return o;
}
fn encode(c: vec3f) -> vec3f {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3f(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3f(0.0031308));
}
@fragment fn fs_main(in: VsOut) -> @location(0) vec4f {
    let c = textureSample(src, smp, in.uv);
    return vec4f(ENCODE(c.rgb), 1.0);
}
"#;

struct Target {
    size: [u32; 2],
    msaa: Option<wgpu::TextureView>,
    resolve: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
}

/// GPU state of the colony view, stored once in egui-wgpu's callback resources.
pub struct ColonyGpu {
    renderer: Renderer,
    blit: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    target: Option<Target>,
    samples: u32,
    /// Set when the last prepare failed (the view then shows nothing new).
    pub last_error: Option<String>,
}

impl ColonyGpu {
    /// Creates the pipelines for a swapchain of `target_format` and `samples` MSAA samples.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_format: wgpu::TextureFormat,
        samples: u32,
    ) -> Self {
        let view_samples = SAMPLES;
        let renderer = Renderer::new(device, queue, TARGET_FORMAT, view_samples);
        let encode = if target_format.is_srgb() {
            ""
        } else {
            "encode"
        };
        let source = BLIT_WGSL.replace("ENCODE", encode);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("hexevo studio blit"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("hexevo studio blit layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("hexevo studio blit pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let blit = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("hexevo studio blit"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState {
                count: samples.max(1),
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("hexevo studio blit sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            renderer,
            blit,
            layout,
            sampler,
            target: None,
            samples: view_samples,
            last_error: None,
        }
    }

    /// Installs the view's GPU state into an eframe wgpu render state (once, at start).
    pub fn install(rs: &egui_wgpu::RenderState) {
        let gpu = ColonyGpu::new(&rs.device, &rs.queue, rs.target_format, 1);
        rs.renderer.write().callback_resources.insert(gpu);
    }

    fn ensure_target(&mut self, device: &wgpu::Device, size: [u32; 2]) {
        if matches!(&self.target, Some(t) if t.size == size) {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let make = |samples: u32, usage: wgpu::TextureUsages| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("hexevo studio colony view"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: TARGET_FORMAT,
                    usage,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let msaa =
            (self.samples > 1).then(|| make(self.samples, wgpu::TextureUsages::RENDER_ATTACHMENT));
        let resolve = make(
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("hexevo studio blit bind group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&resolve),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        self.target = Some(Target {
            size,
            msaa,
            resolve,
            bind_group,
        });
    }
}

/// One frame of the colony view: the scene and its size in physical pixels.
pub struct ColonyCallback {
    /// What to draw.
    pub scene: Arc<ColonyScene>,
    /// View size in physical pixels.
    pub size_px: [u32; 2],
    /// Pixels per point (line widths and text scale with it).
    pub px_scale: f32,
    /// Colour around the colony.
    pub clear: Color,
}

impl egui_wgpu::CallbackTrait for ColonyCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(gpu) = resources.get_mut::<ColonyGpu>() else {
            return Vec::new();
        };
        let [w, h] = self.size_px;
        // A degenerate frame (e.g. the first one after a zoom change, laid out before the
        // window has its size) draws nothing rather than asking for an impossible texture.
        let max = device.limits().max_texture_dimension_2d;
        if w == 0 || h == 0 || w > max || h > max {
            return Vec::new();
        }
        gpu.ensure_target(device, self.size_px);
        let vp = Viewport::full(w, h).with_px_scale(self.px_scale);
        let result = gpu
            .renderer
            .prepare(device, queue, &self.scene, vp)
            .and_then(|()| match &gpu.target {
                Some(t) => match &t.msaa {
                    Some(m) => {
                        gpu.renderer
                            .render_to_view(encoder, m, Some(&t.resolve), Some(self.clear))
                    }
                    None => {
                        gpu.renderer
                            .render_to_view(encoder, &t.resolve, None, Some(self.clear))
                    }
                },
                None => Ok(()),
            });
        gpu.last_error = result.err().map(|e| e.to_string());
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(gpu) = resources.get::<ColonyGpu>() else {
            return;
        };
        if let Some(t) = &gpu.target {
            pass.set_pipeline(&gpu.blit);
            pass.set_bind_group(0, &t.bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

/// Pan and zoom of the colony view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewCamera {
    /// Zoom factor (1 = the whole colony fits).
    pub zoom: f32,
    /// Scene point at the view centre; `None` = the colony centre.
    pub center: Option<Vec2>,
}

impl Default for ViewCamera {
    fn default() -> Self {
        Self {
            zoom: 1.0,
            center: None,
        }
    }
}

impl ViewCamera {
    /// Applies this pan/zoom to a scene's fitted camera.
    pub fn apply(&self, fitted: Camera) -> Camera {
        Camera {
            zoom: self.zoom,
            center: self.center.unwrap_or(fitted.center),
            ..fitted
        }
    }
}

/// A viewport in points for `rect`'s size (for mapping between scene and view points).
pub fn points_viewport(size: egui::Vec2) -> Viewport {
    Viewport::full(size.x.max(1.0) as u32, size.y.max(1.0) as u32)
}

/// Scene point -> screen point in a view occupying `rect`.
pub fn to_screen(camera: &Camera, rect: egui::Rect, p: Vec2) -> egui::Pos2 {
    let vp = rect_viewport(rect);
    let q = camera.to_pixel(p, &vp);
    rect.min + egui::vec2(q.x, q.y)
}

/// Screen point -> scene point in a view occupying `rect`.
pub fn to_scene(camera: &Camera, rect: egui::Rect, p: egui::Pos2) -> Vec2 {
    let vp = rect_viewport(rect);
    let d = p - rect.min;
    camera.to_scene(Vec2::new(d.x, d.y), &vp)
}

fn rect_viewport(rect: egui::Rect) -> Viewport {
    let mut vp = points_viewport(rect.size());
    vp.rect = crate::render::scene::Rect::new(0.0, 0.0, rect.width(), rect.height());
    vp
}

/// Converts an egui colour into a render colour.
pub fn color_of(c: egui::Color32) -> Color {
    let [r, g, b, a] = c.to_srgba_unmultiplied();
    Color::rgba(
        r as f32 / 255.0,
        g as f32 / 255.0,
        b as f32 / 255.0,
        a as f32 / 255.0,
    )
}

/// Converts a render colour into an egui colour.
pub fn color32_of(c: Color) -> egui::Color32 {
    let [r, g, b, a] = c.to_rgba8();
    egui::Color32::from_rgba_unmultiplied(r, g, b, a)
}

/// Draws a scene with egui's painter (used where no wgpu render state exists, e.g. in
/// headless UI tests): floor, blocks, paths and the robot body.
pub fn paint_fallback(
    painter: &egui::Painter,
    rect: egui::Rect,
    scene: &ColonyScene,
    clear: Color,
) {
    painter.rect_filled(rect, 0.0, color32_of(clear));
    let cam = scene.camera;
    let sr = |min: Vec2, max: Vec2| {
        egui::Rect::from_two_pos(to_screen(&cam, rect, min), to_screen(&cam, rect, max))
    };
    if let Some(f) = &scene.floor {
        let t = f.wall_thickness;
        painter.rect_filled(
            sr(
                scene.colony.min - Vec2::splat(t),
                scene.colony.max + Vec2::splat(t),
            ),
            0.0,
            color32_of(f.wall_color),
        );
        painter.rect_filled(
            sr(scene.colony.min, scene.colony.max),
            0.0,
            color32_of(f.color),
        );
    }
    for b in &scene.blocks {
        let (center, side) = drawn_block(b);
        let h = Vec2::splat(side * 0.5);
        painter.rect_filled(
            sr(center - h, center + h),
            0.0,
            color32_of(scene.style.block_fill),
        );
    }
    for p in &scene.paths {
        let pts: Vec<egui::Pos2> = p.points.iter().map(|&q| to_screen(&cam, rect, q)).collect();
        painter.add(egui::Shape::line(
            pts,
            egui::Stroke::new(1.0, color32_of(p.color_at(0))),
        ));
    }
    for r in &scene.robots {
        let c = to_screen(&cam, rect, r.pos());
        let rad = (to_screen(&cam, rect, r.pos() + Vec2::new(r.size * 0.5, 0.0)) - c).x;
        painter.circle_filled(c, rad, color32_of(scene.style.robot_fill));
    }
}
