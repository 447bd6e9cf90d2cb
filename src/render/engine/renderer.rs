//! Pipelines and per-frame upload/draw, in the shape of the wgpu examples:
//! `Renderer::new` once, `prepare` to upload a frame, `render` to draw into an existing
//! render pass (e.g. an egui-wgpu paint callback's `RenderPass<'static>`).

use std::mem::size_of;

use super::camera::Viewport;
use super::color::Color;
use super::emit::Draw;
use super::frame::{DrawCmd, FrameBuilder, Pipe};
use super::instance::{SegmentVertex, ShapeInstance, ShapeKind};
use super::text::TextLayer;
use crate::render::RenderError;

/// One scene placed into a viewport of the target.
#[derive(Clone, Copy)]
pub struct Layer<'a> {
    /// What is drawn (a plain [`Scene`](super::scene::Scene), or anything [`Draw`]able).
    pub scene: &'a dyn Draw,
    /// Where it is drawn.
    pub viewport: Viewport,
}

/// Counts of what the last `prepare` uploaded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Shape instances.
    pub shapes: usize,
    /// Path segments.
    pub segments: usize,
    /// Text labels.
    pub labels: usize,
    /// Draw calls.
    pub draw_calls: usize,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    target_size: [f32; 2],
    _pad: [f32; 2],
}

/// A vertex buffer that grows (doubling) as needed and is reused between frames.
struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: wgpu::Buffer,
    capacity: u64,
}

impl GrowBuffer {
    fn new(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
        capacity: u64,
    ) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        GrowBuffer {
            label,
            usage,
            buffer,
            capacity,
        }
    }
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        let need = bytes.len() as u64;
        if need > self.capacity {
            let mut cap = self.capacity.max(1024);
            while cap < need {
                cap *= 2;
            }
            *self = GrowBuffer::new(device, self.label, self.usage, cap);
        }
        queue.write_buffer(&self.buffer, 0, bytes);
    }
}

/// The wgpu pipelines and buffers that draw scenes: `prepare` uploads a frame, `render` draws it into a render pass.
pub struct Renderer {
    format: wgpu::TextureFormat,
    sample_count: u32,
    /// One pipeline per shape kind, indexed by [`ShapeKind::id`].
    shape_pipelines: Vec<wgpu::RenderPipeline>,
    segments_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,

    shape_buf: GrowBuffer,
    segment_buf: GrowBuffer,
    segment_index: GrowBuffer,
    segment_vertices: Vec<SegmentVertex>,
    /// Number of segments the index buffer covers.
    index_segments: usize,
    frame: FrameBuilder,
    cmds: Vec<DrawCmd>,
    stats: FrameStats,
    target_size: [u32; 2],
    text: TextLayer,
}

const SEGMENT_ATTRS: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x4, 2 => Unorm16x4
];
const SHAPE_ATTRS: [wgpu::VertexAttribute; 7] = wgpu::vertex_attr_array![
    0 => Uint32, 1 => Float32, 2 => Float32x2, 3 => Float32x2,
    4 => Float32x4, 5 => Float32x4, 6 => Float32x4
];

impl Renderer {
    /// Create pipelines for colour targets of `format` with `sample_count` MSAA samples.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Renderer {
        let (globals, bgl, bind_group) = globals_binding(device);
        let (shape_pipelines, segments_pipeline) =
            create_pipelines(device, &bgl, format, sample_count);
        Renderer {
            format,
            sample_count,
            shape_pipelines,
            segments_pipeline,
            globals,
            bind_group,
            shape_buf: GrowBuffer::new(
                device,
                "hexevo shape instances",
                wgpu::BufferUsages::VERTEX,
                64 * 1024,
            ),
            segment_buf: GrowBuffer::new(
                device,
                "hexevo segment vertices",
                wgpu::BufferUsages::VERTEX,
                256 * 1024,
            ),
            segment_index: GrowBuffer::new(
                device,
                "hexevo segment indices",
                wgpu::BufferUsages::INDEX,
                64 * 1024,
            ),
            segment_vertices: Vec::new(),
            index_segments: 0,
            frame: FrameBuilder::default(),
            cmds: Vec::new(),
            stats: FrameStats::default(),
            target_size: [1, 1],
            text: TextLayer::new(device, queue, format, sample_count),
        }
    }

    /// The target's texture format.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }
    /// The MSAA sample count the pipelines were built for.
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }
    /// What the last prepared frame held.
    pub fn stats(&self) -> FrameStats {
        self.stats
    }

    /// Path simplification tolerance in pixels (default 0.2; 0 draws every segment).
    pub fn set_path_tolerance_px(&mut self, px: f32) {
        self.frame.path_tolerance_px = px.max(0.0);
    }

    /// Width and height in pixels of `text` at `size_px` with the bundled font.
    pub fn measure_text(&mut self, text: &str, size_px: f32) -> glam::Vec2 {
        self.text.measure(text, size_px)
    }

    /// Upload one scene drawn into `viewport`.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &dyn Draw,
        viewport: Viewport,
    ) -> Result<(), RenderError> {
        self.prepare_layers(
            device,
            queue,
            viewport.target_size,
            &[Layer { scene, viewport }],
        )
    }

    /// Upload several scenes (drawn in order) into one target of `target_size` pixels.
    pub fn prepare_layers(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_size: [u32; 2],
        layers: &[Layer<'_>],
    ) -> Result<(), RenderError> {
        let mut frame = std::mem::take(&mut self.frame);
        frame.clear();
        for l in layers {
            frame.add_scene(l.scene, &l.viewport);
        }
        let r = self.prepare_frame(device, queue, target_size, &frame);
        self.frame = frame;
        r
    }

    /// Upload instance data built by hand (advanced use; see [`FrameBuilder`]).
    pub fn prepare_frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_size: [u32; 2],
        frame: &FrameBuilder,
    ) -> Result<(), RenderError> {
        let g = Globals {
            target_size: [target_size[0].max(1) as f32, target_size[1].max(1) as f32],
            _pad: [0.0; 2],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));
        self.target_size = [target_size[0].max(1), target_size[1].max(1)];
        self.shape_buf
            .upload(device, queue, bytemuck::cast_slice(&frame.shapes));
        self.segment_vertices.clear();
        self.segment_vertices
            .extend(frame.segments.iter().flat_map(|s| s.corners()));
        self.segment_buf
            .upload(device, queue, bytemuck::cast_slice(&self.segment_vertices));
        let n = frame.segments.len();
        if n > self.index_segments {
            // Static quad pattern, grown to a power of two of segments.
            let cap = n.next_power_of_two().max(1024);
            let indices: Vec<u32> = (0..cap as u32)
                .flat_map(|i| {
                    let b = i * 4;
                    [b, b + 1, b + 2, b + 2, b + 1, b + 3]
                })
                .collect();
            self.segment_index
                .upload(device, queue, bytemuck::cast_slice(&indices));
            self.index_segments = cap;
        }
        self.cmds.clear();
        self.cmds.extend(
            frame
                .cmds
                .iter()
                .filter(|c| c.end > c.start && c.scissor.is_none_or(|s| s[2] > 0 && s[3] > 0)),
        );
        self.text
            .prepare(device, queue, target_size, &frame.labels)?;
        self.stats = FrameStats {
            shapes: frame.shapes.len(),
            segments: frame.segments.len(),
            labels: frame.labels.len(),
            draw_calls: self.cmds.len(),
        };
        Ok(())
    }

    /// Draw the prepared frame into an existing render pass whose colour target matches
    /// `format` / `sample_count`. Scissor rects of clipped viewports are set here and reset
    /// to the whole `target_size` afterwards only if any were used.
    pub fn render(&self, pass: &mut wgpu::RenderPass<'_>) -> Result<(), RenderError> {
        pass.set_bind_group(0, &self.bind_group, &[]);
        let mut scissored = false;
        let mut current: Option<Pipe> = None;
        for c in &self.cmds {
            if let Some([x, y, w, h]) = c.scissor {
                pass.set_scissor_rect(x, y, w, h);
                scissored = true;
            } else if scissored {
                pass.set_scissor_rect(0, 0, self.target_size[0], self.target_size[1]);
                scissored = false;
            }
            match c.pipe {
                Pipe::Shape(k) => {
                    if current != Some(c.pipe) {
                        let Some(p) = self.shape_pipelines.get(k.id() as usize) else {
                            continue;
                        };
                        pass.set_pipeline(p);
                        if !matches!(current, Some(Pipe::Shape(_))) {
                            pass.set_vertex_buffer(0, self.shape_buf.buffer.slice(..));
                        }
                        current = Some(c.pipe);
                    }
                    pass.draw(0..4, c.start..c.end);
                }
                Pipe::Segments => {
                    if current != Some(c.pipe) {
                        pass.set_pipeline(&self.segments_pipeline);
                        pass.set_vertex_buffer(0, self.segment_buf.buffer.slice(..));
                        pass.set_index_buffer(
                            self.segment_index.buffer.slice(..),
                            wgpu::IndexFormat::Uint32,
                        );
                        current = Some(c.pipe);
                    }
                    pass.draw_indexed(c.start * 6..c.end * 6, 0, 0..1);
                }
            }
        }
        if scissored {
            let [w, h] = self.target_size;
            pass.set_scissor_rect(0, 0, w, h);
        }
        self.text.render(pass)
    }

    /// Convenience: begin a render pass on `view` (resolving into `resolve_target` when
    /// multisampled), optionally clearing to `clear` (sRGB), and draw the prepared frame.
    pub fn render_to_view(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        resolve_target: Option<&wgpu::TextureView>,
        clear: Option<Color>,
    ) -> Result<(), RenderError> {
        let load = match clear {
            Some(c) => {
                let [r, g, b, a] = c.to_linear_premul();
                wgpu::LoadOp::Clear(wgpu::Color {
                    r: r as f64,
                    g: g as f64,
                    b: b as f64,
                    a: a as f64,
                })
            }
            None => wgpu::LoadOp::Load,
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("hexevo render pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load,
                    store: if resolve_target.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.render(&mut pass)
    }

    /// Release glyph atlas space not used by the last frame (call after submit).
    pub fn trim(&mut self) {
        self.text.trim();
    }
}

/// The uniform buffer of [`Globals`], its bind group layout and its bind group.
fn globals_binding(
    device: &wgpu::Device,
) -> (wgpu::Buffer, wgpu::BindGroupLayout, wgpu::BindGroup) {
    let globals = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("hexevo globals"),
        size: size_of::<Globals>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("hexevo globals layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(size_of::<Globals>() as u64),
            },
            count: None,
        }],
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("hexevo globals bind group"),
        layout: &bgl,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: globals.as_entire_binding(),
        }],
    });
    (globals, bgl, bind_group)
}

/// One pipeline per shape kind (indexed by [`ShapeKind::id`]) and the path segments'
/// pipeline, for targets of `format` with `sample_count` samples.
fn create_pipelines(
    device: &wgpu::Device,
    bgl: &wgpu::BindGroupLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
) -> (Vec<wgpu::RenderPipeline>, wgpu::RenderPipeline) {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("hexevo shapes pipeline layout"),
        bind_group_layouts: &[Some(bgl)],
        immediate_size: 0,
    });
    let shapes_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("hexevo shapes.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!("../../../shaders/shapes.wgsl").into()),
    });
    let paths_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("hexevo paths.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!("../../../shaders/paths.wgsl").into()),
    });
    let target = PipelineTarget {
        device,
        layout: &layout,
        format,
        sample_count,
    };
    // ShapeKind::ALL is in the order of the kinds' ids: pipeline i draws kind i.
    let shapes = ShapeKind::ALL
        .iter()
        .map(|k| {
            target.pipeline(
                k.label(),
                &shapes_module,
                k.entry_point(),
                (size_of::<ShapeInstance>(), &SHAPE_ATTRS),
                true,
            )
        })
        .collect();
    let segments = target.pipeline(
        "hexevo path segments",
        &paths_module,
        "fs_main",
        (size_of::<SegmentVertex>(), &SEGMENT_ATTRS),
        false,
    );
    (shapes, segments)
}

/// What every pipeline shares: the device, the layout and the colour target.
struct PipelineTarget<'a> {
    device: &'a wgpu::Device,
    layout: &'a wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
}

impl PipelineTarget<'_> {
    /// A pipeline drawing with `module`'s `vs_main` and `fs_entry`, premultiplied alpha
    /// blending; `instanced` pipelines draw a 4-vertex strip per instance of `vertex`
    /// (stride, attributes), the others triangle lists.
    fn pipeline(
        &self,
        label: &str,
        module: &wgpu::ShaderModule,
        fs_entry: &str,
        vertex: (usize, &[wgpu::VertexAttribute]),
        instanced: bool,
    ) -> wgpu::RenderPipeline {
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: vertex.0 as u64,
            step_mode: if instanced {
                wgpu::VertexStepMode::Instance
            } else {
                wgpu::VertexStepMode::Vertex
            },
            attributes: vertex.1,
        })];
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(self.layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: buffers.as_slice(),
                },
                primitive: wgpu::PrimitiveState {
                    topology: if instanced {
                        wgpu::PrimitiveTopology::TriangleStrip
                    } else {
                        wgpu::PrimitiveTopology::TriangleList
                    },
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: None,
                multisample: wgpu::MultisampleState {
                    count: self.sample_count,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fs_entry),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: self.format,
                        blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
    }
}
