//! The one way a studio starts, for the desktop window (`hexevo studio`, its command line)
//! and for the page (its address): the same configuration (the shipped one, loaded the
//! same way), the same default environment, the same Start; each entry adds only what is
//! its own (the desktop's automation and lessons, the page's data attributes).

use std::path::PathBuf;

use super::files::Mode as FileMode;
use super::settings::{default_out, Settings};
use super::studio::Studio;
use super::worker::Command;
use super::{remembered, view};
use crate::error::Result;
use crate::experiment::ExperimentConfig;

/// The environment a studio starts in (the desktop's and the page's).
pub const DEFAULT_ENV: &str = "central-mountain";

/// What a studio is started with: the desktop's command line or the page's address.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Launch {
    /// Environment (a shipped name or, on the desktop, a .toml file); default
    /// [`DEFAULT_ENV`].
    pub env: Option<String>,
    /// Run seed (default: the configuration's).
    pub seed: Option<u64>,
    /// Generations of the run (default: the configuration's).
    pub generations: Option<u32>,
    /// The new run's folder (default: a fresh `runs/ENV-seed-N` name; in a page it only
    /// labels the run, which is held in memory).
    pub out: Option<PathBuf>,
    /// Whether a new run's folder is chosen afresh (the default name) when settings are
    /// applied, rather than kept: the desktop's without `--out`; a page keeps its label.
    pub fresh_folders: bool,
    /// Start in the light theme (default dark).
    pub light: bool,
}

/// The studio's state for `l` (no window, no worker yet): the shipped configuration, the
/// platform's files (disk on the desktop, downloads in a page).
pub fn studio(l: &Launch) -> Result<Studio> {
    let base = ExperimentConfig::load(None)?;
    let env = l.env.clone().unwrap_or_else(|| DEFAULT_ENV.to_string());
    let mut settings = Settings::of(&base, &env);
    if let Some(s) = l.seed {
        settings.seed = s;
    }
    if let Some(n) = l.generations {
        settings.generations = n;
    }
    let out = match &l.out {
        Some(o) => o.clone(),
        None => {
            let (_, e) = settings.resolve(&base)?;
            default_out(&e.name, settings.seed)
        }
    };
    let mut studio = Studio::new(base, settings, out)?;
    studio.set_out_is_default(l.fresh_folders);
    studio.apply(super::Action::SetDark(!l.light), None);
    studio.set_file_mode(FileMode::of_platform());
    Ok(studio)
}

/// The studio as eframe's app, once eframe has made its window or canvas: the colony
/// view's GPU installed, what was remembered restored (the theme too where
/// `theme_remembered`: a page whose address names none), the worker connected, and
/// started at once with `autostart`.
pub fn start_app(
    mut studio: Studio,
    cc: &eframe::CreationContext<'_>,
    theme_remembered: bool,
    autostart: bool,
) -> Result<StudioApp> {
    let gpu = cc.wgpu_render_state.clone();
    if let Some(rs) = &gpu {
        view::ColonyGpu::install(rs);
    }
    if let Some(r) = cc.storage.and_then(remembered::load) {
        if let (true, Some(dark)) = (theme_remembered, r.dark) {
            studio.apply(super::Action::SetDark(dark), None);
        }
        studio.restore(r);
    }
    let ctx = cc.egui_ctx.clone();
    studio.connect(move || ctx.request_repaint())?;
    if autostart {
        studio.command(Command::Start);
    }
    Ok(StudioApp { studio, gpu })
}

/// The studio as an eframe app (the desktop window's and the page's).
pub struct StudioApp {
    /// The studio.
    pub studio: Studio,
    /// The GPU eframe draws with (the colony view's renderer lives in its callback
    /// resources).
    pub gpu: Option<egui_wgpu::RenderState>,
}

impl eframe::App for StudioApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if let Some(t) = frame.info().cpu_usage {
            self.studio.record_frame_time(t);
        }
        self.studio.ui(ui, self.gpu.as_ref());
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        remembered::save(storage, self.studio.remembered());
    }
}
