//! The hexevo-specific drawing on top of [`crate::render::engine`]: the colony scene
//! builder ([`build`]), figure layout ([`figure`]), the paper's figures ([`figures`]), the
//! replication study's plots ([`study_plots`]) and the demo scene of the goldens and
//! benches ([`demo`]).

pub mod build;
pub mod demo;
pub mod figure;
pub mod figures;
pub mod study_plots;
