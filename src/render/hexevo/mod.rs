//! The hexevo-specific drawing on top of [`crate::render::engine`]: the colony scene
//! ([`colony`]: robot, sensors, lights, start area, drawn as the engine's primitives) and
//! its builder from simulation data ([`build`]), figure layout ([`figure`], its text
//! fitting in [`text_fit`]), the paper's figures ([`figures`]), comparisons ([`compare`]),
//! a run's history ([`history`]: the line of descent), animations ([`animation`], encoded
//! by [`anim_encode`]) and the demo scene of the goldens and benches ([`demo`]). The
//! plotters charts are apart, in [`crate::render::charts`].

pub mod anim_encode;
pub mod animation;
pub mod build;
pub mod colony;
pub mod compare;
pub mod demo;
pub mod figure;
pub mod figures;
pub mod history;
pub mod text_fit;
