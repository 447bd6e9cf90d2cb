//! The domain-free 2D engine: colours ([`color`]), geometry ([`geom`]), the camera and
//! viewport ([`camera`]), plain scene data of shapes, polylines and labels ([`scene`]),
//! GPU instance types ([`instance`]), polyline simplification ([`simplify`]), a frame's
//! draw data ([`frame`]), tessellation of what a [`emit::Draw`] paints into it ([`emit`]),
//! the wgpu [`renderer`], text ([`text`]), offscreen rendering with readback
//! ([`offscreen`], [`readback`]) and the headless GPU context ([`gpu`]).
//!
//! Nothing here knows what it draws: no robots, colonies, lights or themes. Every colour,
//! size and drawing order is passed in; the colony scene is built in
//! [`crate::render::hexevo`] on top of these primitives.

pub mod camera;
pub mod color;
pub mod emit;
pub mod frame;
pub mod geom;
pub mod gpu;
pub mod instance;
pub mod offscreen;
pub mod readback;
pub mod renderer;
pub mod scene;
pub mod simplify;
pub mod text;
