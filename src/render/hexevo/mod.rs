//! The hexevo-specific drawing on top of [`crate::render::engine`]: the colony scene
//! builder ([`build`]), figure layout ([`figure`]), the paper's figures ([`figures`]), the
//! replication study's plots ([`study_plots`]) on one pixel backend ([`plot_backend`]), comparisons ([`compare`]), a run's history ([`history`]: the line of descent, the morphology over generations), animations
//! ([`animation`], encoded by [`anim_encode`]) and the demo scene of the goldens and
//! benches ([`demo`]).

pub mod anim_encode;
pub mod animation;
pub mod build;
pub mod compare;
pub mod demo;
pub mod figure;
pub mod figures;
pub mod history;
pub mod plot_backend;
pub mod study_plots;
