//! The domain-free 2D engine: plain scene data and its camera ([`scene`]), GPU instance
//! types ([`instance`]), polyline simplification ([`simplify`]), a frame's draw data
//! ([`frame`]), tessellation of a scene into it ([`emit`]), the wgpu [`renderer`], text
//! ([`text`]), offscreen rendering with readback ([`offscreen`], [`readback`]) and the
//! headless GPU context ([`gpu`]). Nothing here knows about robots' genomes, runs or the
//! paper; colours come from [`crate::render::theme`].

pub mod emit;
pub mod frame;
pub mod gpu;
pub mod instance;
pub mod offscreen;
pub mod readback;
pub mod renderer;
pub mod scene;
pub mod simplify;
pub mod text;
