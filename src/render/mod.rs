#![allow(missing_docs)]
//! Headless-capable wgpu 2D renderer for colony scenes and multi-panel figures.
//!
//! * [`scene`]: plain data ([`Scene`], robots, sensors, paths, labels, [`Camera`],
//!   [`Viewport`]).
//! * [`Renderer`]: pipelines; `prepare` uploads a frame, `render` draws into an existing
//!   render pass (usable from an egui-wgpu paint callback).
//! * [`offscreen`]: render to an `image::RgbaImage` (MSAA resolve + padded readback),
//!   [`save_png_atomic`].
//! * [`figure`]: grids of panels with titles and a legend.
//! * [`gpu`]: [`GpuContext::headless`], preferring a real GPU, falling back to lavapipe.

pub mod anim_encode;
pub mod animation;
pub mod build;
pub mod compare;
pub mod demo;
pub mod figure;
pub mod figures;
pub mod geometry;
pub mod gpu;
pub mod offscreen;
pub mod renderer;
pub mod scene;
pub mod study_plots;
pub mod text;
pub mod theme;

pub use figure::{Figure, LegendEntry, Panel, Swatch};
pub use gpu::{AdapterSummary, GpuContext, TARGET_FORMAT};
pub use offscreen::{save_png_atomic, Offscreen, DEFAULT_SAMPLE_COUNT};
pub use renderer::{FrameStats, Layer, Renderer};
pub use scene::*;

/// Errors from the renderer. Display strings are single lines.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("no GPU adapter found: install Mesa's software Vulkan driver (Debian: apt-get install mesa-vulkan-drivers libvulkan1) or run on a machine with a GPU")]
    NoAdapter,
    #[error("could not create a GPU device on {adapter}: {message}")]
    RequestDevice { adapter: String, message: String },
    #[error("image size {width}x{height} is not supported (each side must be 1..={max} pixels on this GPU)")]
    BadSize { width: u32, height: u32, max: u32 },
    #[error("GPU readback failed: {0}")]
    Readback(String),
    #[error("text rendering failed: {0}")]
    Text(String),
    #[error("could not write {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("could not encode PNG {path}: {message}")]
    Png { path: String, message: String },
}
