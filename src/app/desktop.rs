//! The desktop studio window: `hexevo studio`'s arguments and eframe's native runner.

use std::path::PathBuf;

use clap::Args;

use super::automation::Automation;
use super::launch::{self, Launch, StudioApp};
use super::studio::Studio;
use crate::error::{Error, Result};

/// The message for a machine without a display.
pub const NO_DISPLAY: &str = "no display found (DISPLAY/WAYLAND_DISPLAY unset): the studio needs one; run it under `xvfb-run -a`, or use the headless commands `hexevo evolve`, `hexevo paper --quick`, `hexevo render`";

/// `hexevo studio` (also `hexevo` with no subcommand).
#[derive(Debug, Clone, Default, Args)]
pub struct StudioArgs {
    /// Environment: a shipped name or a .toml file.
    #[arg(long, value_name = "NAME|FILE")]
    pub env: Option<String>,
    /// Run seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Open this run folder: browse it read-only; its Continue / Extend button evolves it on.
    #[arg(long, value_name = "DIR")]
    pub run: Option<PathBuf>,
    /// Run folder for the new evolution (absent or empty).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Start evolving at once.
    #[arg(long)]
    pub autostart: bool,
    /// Exit after this many generations have been evaluated.
    #[arg(long, value_name = "N")]
    pub exit_after_generations: Option<u32>,
    /// Save a screenshot of the window to this PNG before exiting (after
    /// --exit-after-generations; without it, as soon as the window has settled).
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// Print frame-time statistics (p50/p99) to stderr on exit.
    #[arg(long)]
    pub stats: bool,
    /// Colour theme at start (the top bar's button switches it).
    #[arg(long, value_name = "dark|light", value_parser = ["dark", "light"])]
    pub theme: Option<String>,
    /// UI zoom at start, e.g. 1.5 on a projector (Ctrl + and Ctrl - change it).
    #[arg(long, value_name = "FACTOR")]
    pub zoom: Option<f32>,
    /// Open this lesson at start: a shipped name (`hexevo lessons` lists them) or a lesson
    /// .toml file.
    #[arg(long, value_name = "NAME|FILE", conflicts_with = "run")]
    pub lesson: Option<String>,
    /// Start in presenter mode (large text, slow-motion replay, side panels hidden; the P key).
    #[arg(long)]
    pub presenter: bool,
}

/// A private runtime directory made for the studio where `XDG_RUNTIME_DIR` is unset or
/// names no directory (a fresh root shell, ssh, a container): without one, libwayland's
/// `wl_display_connect`, which Mesa's Vulkan device-select layer and winit call even on
/// X11, prints "error: XDG_RUNTIME_DIR is invalid or not set in the environment." on every
/// start, though nothing is wrong. With an empty private directory (mode 0700, as the XDG
/// spec's fallback asks) the probe finds no Wayland socket and says nothing, and the layer
/// still picks the display's GPU. The directory is removed when this is dropped.
#[derive(Debug)]
pub struct RuntimeDir(PathBuf);

impl RuntimeDir {
    /// Makes and exports the directory if `XDG_RUNTIME_DIR` does not name one; `None` if
    /// it does (the user's is kept) or the directory cannot be made (then the message
    /// shows, as before).
    ///
    /// Call it before any thread starts: changing the environment is only sound while the
    /// process has a single thread.
    pub fn ensure() -> Option<Self> {
        let usable = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| {
            // libwayland wants an absolute path.
            let p = std::path::Path::new(&d);
            p.is_absolute() && p.is_dir()
        });
        if usable {
            return None;
        }
        let dir = std::env::temp_dir().join(format!("hexevo-runtime-{}", std::process::id()));
        let mut b = std::fs::DirBuilder::new();
        #[cfg(unix)]
        std::os::unix::fs::DirBuilderExt::mode(&mut b, 0o700);
        b.create(&dir).ok()?;
        std::env::set_var("XDG_RUNTIME_DIR", &dir);
        Some(Self(dir))
    }
}

impl Drop for RuntimeDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Whether a display server is named in the environment.
pub fn has_display() -> bool {
    let set = |k: &str| std::env::var_os(k).is_some_and(|v| !v.is_empty());
    set("DISPLAY") || set("WAYLAND_DISPLAY")
}

/// Builds the studio's state from the command line (no window, no worker yet).
pub fn studio_from_args(args: &StudioArgs) -> Result<Studio> {
    let mut studio = launch::studio(&Launch {
        env: args.env.clone(),
        seed: args.seed,
        generations: None,
        out: args.out.clone(),
        fresh_folders: args.out.is_none(),
        light: args.theme.as_deref() == Some("light"),
    })?;
    studio.set_automation(Automation {
        exit_after: args.exit_after_generations,
        screenshot: args.screenshot.clone(),
    });
    if let Some(run) = &args.run {
        studio.open_run(run)?;
    }
    if let Some(l) = &args.lesson {
        studio.open_lesson(l)?;
    }
    studio.set_presenter(args.presenter);
    Ok(studio)
}

/// Opens the studio window and runs it until it is closed.
pub fn run(args: StudioArgs) -> Result<()> {
    if !has_display() {
        return Err(Error::input(NO_DISPLAY));
    }
    if let Some(n) = args.exit_after_generations {
        if n == 0 {
            return Err(Error::input(
                "--exit-after-generations: expected at least 1",
            ));
        }
    }
    if let Some(z) = args.zoom {
        if !(0.5..=3.0).contains(&z) {
            return Err(Error::input(format!("--zoom {z}: expected 0.5..=3")));
        }
    }
    let studio = studio_from_args(&args)?;
    let zoom = args.zoom;
    let stats = args.stats;
    let autostart = args.autostart && args.run.is_none();
    let result = std::rc::Rc::new(std::cell::RefCell::new(None::<String>));
    let result2 = result.clone();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("hexevo studio")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 560.0])
            .with_resizable(true),
        renderer: eframe::Renderer::Wgpu,
        multisampling: 0,
        // The window's size and position and egui's memory (panel widths, open sections)
        // are remembered by eframe's storage, beside [`super::remembered::Remembered`].
        persist_window: true,
        wgpu_options: wgpu_options(),
        ..Default::default()
    };
    let run = eframe::run_native(
        "hexevo studio",
        options,
        Box::new(move |cc| {
            if let Some(z) = zoom {
                cc.egui_ctx.set_zoom_factor(z);
            }
            // The theme is the command line's (dark unless --theme light), never the
            // remembered one.
            let app = launch::start_app(studio, cc, false, autostart)?;
            Ok(Box::new(StatsOnDrop {
                app,
                stats,
                out: result2,
            }))
        }),
    );
    if let Some(line) = result.borrow_mut().take() {
        eprintln!("{line}");
    }
    run.map_err(|e| {
        Error::Render(format!(
            "the studio window failed: {}",
            one_line(&e.to_string())
        ))
    })
}

/// eframe's wgpu settings; `HEXEVO_PRESENT_MODE=novsync` turns vsync off.
fn wgpu_options() -> egui_wgpu::WgpuConfiguration {
    let mut o = egui_wgpu::WgpuConfiguration::default();
    if std::env::var("HEXEVO_PRESENT_MODE").is_ok_and(|v| v == "novsync") {
        o.surface.present_mode = wgpu::PresentMode::AutoNoVsync;
    }
    o
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Prints the frame statistics when the app is dropped (eframe drops it on exit).
struct StatsOnDrop {
    app: StudioApp,
    stats: bool,
    out: std::rc::Rc<std::cell::RefCell<Option<String>>>,
}

impl eframe::App for StatsOnDrop {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.app.ui(ui, frame);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::App::save(&mut self.app, storage);
    }
}

impl Drop for StatsOnDrop {
    fn drop(&mut self) {
        if self.stats {
            *self.out.borrow_mut() = Some(self.app.studio.frame_stats_line());
        }
    }
}
