//! Headless-capable wgpu 2D renderer for colony scenes and multi-panel figures, and the
//! plotters charts beside it.
//!
//! * [`engine`]: domain-free: shapes, polylines and labels in scene units
//!   ([`scene::Scene`], anything [`Draw`]able), [`Camera`], [`Viewport`], instances,
//!   tessellation, the [`Renderer`] (`prepare` uploads a frame, `render` draws into an
//!   existing render pass, usable from an egui-wgpu paint callback), text, [`Offscreen`]
//!   rendering with readback and [`save_png_atomic`], and [`GpuContext::headless`] (a real
//!   GPU, else lavapipe). It knows no robots, colonies or themes.
//! * [`hexevo`]: the colony scene ([`colony::ColonyScene`]: robot, sensors, lights, start
//!   area, from sim's own types) and its builder, figure layout, the paper's figures,
//!   comparison figures and animations (frames and their GIF/APNG encoders).
//! * [`charts`]: the charts drawn with plotters on the CPU (learning curves, the study's
//!   charts, the morphology chart), apart from the wgpu renderer.
//! * [`theme`]: every colour the renderer and the studio draw with, and the colony's
//!   palette ([`theme::Style`], [`theme::Floor`]).

pub mod charts;
pub mod engine;
pub mod hexevo;
pub mod theme;

// The modules under their short paths (`render::scene`, `render::build`, ...).
pub use engine::{
    camera, color, emit, frame, geom, gpu, instance, offscreen, readback, renderer, scene,
    simplify, text,
};
pub use hexevo::{
    anim_encode, animation, build, colony, compare, demo, figure, figures, history, text_fit,
};

// The few names used across the crate. Names that would collide with `sim`, `std` or
// `egui` (Scene, Style, Panel, Rect, Path) stay in their modules.
pub use colony::ColonyScene;
pub use emit::{Draw, Painter};
pub use figure::{Figure, LegendEntry, Swatch};
pub use gpu::{AdapterSummary, GpuContext, TARGET_FORMAT};
pub use offscreen::{save_png_atomic, Offscreen, PendingImage, DEFAULT_SAMPLE_COUNT};
pub use renderer::{FrameStats, Layer, Renderer};
pub use scene::{Camera, Color, Viewport};

/// Errors from the renderer. Display strings are single lines.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter, not even lavapipe.
    #[error("no GPU adapter found: install Mesa's software Vulkan driver (Debian: apt-get install mesa-vulkan-drivers libvulkan1) or run on a machine with a GPU")]
    NoAdapter,
    /// The adapter refused a device.
    #[error("could not create a GPU device on {adapter}: {message}")]
    RequestDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's reason.
        message: String,
    },
    /// An image size the GPU cannot draw (bad input).
    #[error("image size {width}x{height} is not supported (each side must be 1..={max} pixels on this GPU)")]
    BadSize {
        /// The asked width.
        width: u32,
        /// The asked height.
        height: u32,
        /// The GPU's largest texture side.
        max: u32,
    },
    /// Reading the rendered image back failed.
    #[error("GPU readback failed: {0}")]
    Readback(String),
    /// Laying out or drawing text failed.
    #[error("text rendering failed: {0}")]
    Text(String),
    /// Writing an output file failed.
    #[error("could not write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// Encoding a PNG failed.
    #[error("could not encode PNG {path}: {message}")]
    Png {
        /// The file.
        path: String,
        /// The encoder's reason.
        message: String,
    },
}

/// The same GPU failure ends the CLI and the studio the same way: an image size the GPU
/// cannot draw is bad input (exit 2), everything else a render error (exit 1).
impl From<RenderError> for crate::error::Error {
    fn from(e: RenderError) -> Self {
        match e {
            RenderError::BadSize { .. } => crate::error::Error::input(e.to_string()),
            e => crate::error::Error::Render(e.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RenderError;
    use crate::error::Error;

    /// A size the GPU cannot draw is bad input (exit 2); a missing adapter is a render
    /// failure (exit 1), in the CLI and the studio alike.
    #[test]
    fn render_errors_map_to_the_crates_exit_codes() {
        let bad = Error::from(RenderError::BadSize {
            width: 0,
            height: 5,
            max: 8192,
        });
        assert_eq!(bad.exit_code(), 2);
        assert!(bad.to_string().contains("0x5"), "{bad}");
        let none = Error::from(RenderError::NoAdapter);
        assert_eq!(none.exit_code(), 1);
        assert!(none.to_string().contains("no GPU adapter"), "{none}");
    }
}
