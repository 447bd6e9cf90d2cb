//! The egui evolution studio: `hexevo studio` (and `hexevo` with no subcommand).
//!
//! * [`worker`]: the GA on a background thread with its own rayon pool, driving the same
//!   [`crate::experiment::run::Runner`] as `hexevo evolve`, talking to the UI over channels.
//! * [`studio`]: the studio's state, made of sub-states ([`settings::RunPlan`],
//!   [`live::LiveRun`], [`browse::Browsed`], [`replay`], [`view::ViewCamera`],
//!   [`frame_stats::FrameStats`], [`automation`], [`editor::Editor`]), and its frame:
//!   lay out the [`panels`], then apply the [`Action`]s they pushed.
//! * [`panels`]: one file per panel (top bar, status bar, experiment, run browser,
//!   export, legend, genome inspector, fitness plot, replay controls, colony view).
//! * [`lessons`], [`shortcuts`], [`remembered`]: the open lesson and presenter mode, the
//!   keyboard shortcuts, what is remembered between sessions.
//! * [`workbench`]: export an animation, compare designs, trace a generation's breeding:
//!   jobs on background threads, with the panels `export_animation`, `compare` and
//!   `generation`.
//! * [`history`]: the History window's state (a run's history and a lineage, read by a
//!   background job), with the panel `history`.
//! * [`platform`]: what differs between the desktop and the page (work on a thread or in
//!   a page's slices, the page's Web Worker, downloads and the file picker, clocks);
//!   [`launch`]: the one way the desktop window and the page start a studio.
//! * [`view`]: the colony view, drawn by the wgpu renderer through an egui-wgpu paint
//!   callback.
//!
//! Scenes are built from simulation data by [`crate::render::build`], the same builder
//! `hexevo render` uses.

pub mod action;
pub mod automation;
pub mod browse;
pub mod editor;
pub mod files;
pub mod frame_stats;
pub mod history;
pub mod lab;
pub mod launch;
pub mod lessons;
pub mod live;
pub mod page_worker;
pub mod panels;
pub mod platform;
pub mod remembered;
pub mod replay;
pub mod settings;
pub mod shortcuts;
pub mod studio;
pub mod view;
pub mod workbench;
pub mod worker;

// The desktop window and its command-line arguments; in a browser `crate::web` opens the
// same studio on the page's canvas.
#[cfg(not(target_arch = "wasm32"))]
mod desktop;

pub use action::Action;
#[cfg(not(target_arch = "wasm32"))]
pub use desktop::{has_display, run, studio_from_args, RuntimeDir, StudioArgs, NO_DISPLAY};
pub use studio::{Automation, Settings, Studio};

pub use launch::{StudioApp, DEFAULT_ENV};
