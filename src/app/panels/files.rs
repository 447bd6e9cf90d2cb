//! The page's Files window: download the live run's files (`generations.csv`,
//! `best.json`) and the shown design's figure, open an environment file or a run's file.
//! It draws from a [`FilesView`] and pushes [`Action`]s; the studio queues the downloads
//! and picks in its [`crate::app::files::Files`], and the platform offers them.

use crate::app::action::Action;
use crate::app::files::Pick;
use crate::app::live::LiveRun;

/// The run's files the window offers, in its order.
pub const RUN_FILES: [&str; 2] = ["generations.csv", "best.json"];

/// One of the run's files as the window shows it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunFileView {
    /// Its name.
    pub name: &'static str,
    /// Whether it can be downloaded now (written, or the best so far).
    pub ready: bool,
    /// What its button says on hover.
    pub hover: String,
}

/// What the Files window shows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FilesView {
    /// The run's files ([`RUN_FILES`]).
    pub files: Vec<RunFileView>,
    /// Whether a design is shown (its figure can be downloaded).
    pub shown: bool,
    /// Whether a figure is being drawn (its button waits).
    pub drawing: bool,
    /// The window's last message (a download that failed, the figure being drawn).
    pub message: Option<String>,
}

impl FilesView {
    /// The view of the live run's files; `shown`, `drawing` and `message` as above.
    pub fn of(live: &LiveRun, shown: bool, drawing: bool, message: Option<String>) -> Self {
        Self {
            files: RUN_FILES
                .iter()
                .map(|&name| RunFileView {
                    name,
                    ready: run_file_ready(live, name),
                    hover: file_hover(live, name),
                })
                .collect(),
            shown,
            drawing,
            message,
        }
    }
}

/// Whether the live run's file `name` has been written (`None`: the run's files are not
/// here, as on the desktop, where they are in its folder).
fn written(live: &LiveRun, name: &str) -> Option<bool> {
    let w = live.worker.as_ref()?;
    w.with_files(|f| f.get(name).is_some())
}

/// The live run's file `name`; `best.json` before the run ends is the best design so far
/// (the latest generation's best, in best.json's form), so a class can keep it without
/// waiting for generation 511.
pub fn run_file_text(live: &LiveRun, name: &str) -> Option<String> {
    let w = live.worker.as_ref();
    let written = w.and_then(|w| w.with_files(|f| f.get(name).map(str::to_owned)).flatten());
    written.or_else(|| {
        let b = live
            .latest_best
            .as_deref()
            .filter(|_| name == "best.json")?;
        Some(crate::experiment::design_file::design_json(
            &b.chromosome,
            &live.config,
            Some(b.fitness),
        ))
    })
}

/// Whether the run file `name` can be downloaded now (written, or the best so far).
fn run_file_ready(live: &LiveRun, name: &str) -> bool {
    written(live, name) == Some(true) || (name == "best.json" && live.latest_best.is_some())
}

/// What the download button of run file `name` says on hover.
fn file_hover(live: &LiveRun, name: &str) -> String {
    match (name, written(live, name), live.latest_best.as_deref()) {
        ("best.json", Some(true), _) => "the run's final best design".into(),
        ("best.json", _, Some(b)) => format!(
            "the best design so far (generation {}'s best, fitness {:.1}); the final \
             best once the run ends",
            b.generation, b.fitness
        ),
        ("best.json", _, None) => "the run's best design".into(),
        _ => "one row per generation, as `hexevo evolve` writes it".into(),
    }
}

/// The Files window (while `open`; its close button clears it).
pub fn window(ctx: &egui::Context, open: &mut bool, view: &FilesView, out: &mut Vec<Action>) {
    egui::Window::new("Files")
        .open(open)
        // Over the colony view's top, clear of the Experiment panel.
        .default_pos(egui::pos2(330.0, 70.0))
        .resizable(false)
        .show(ctx, |ui| {
            ui.label("The run lives in this page: download its files to keep them.");
            ui.horizontal(|ui| {
                for f in &view.files {
                    // The file's text is fetched on a click only, not every frame.
                    let b = ui
                        .add_enabled(f.ready, egui::Button::new(format!("Download {}", f.name)))
                        .on_hover_ui(|ui| {
                            ui.label(f.hover.as_str());
                        })
                        .on_disabled_hover_text("nothing to download before the first generation");
                    if b.clicked() {
                        out.push(Action::DownloadRunFile(f.name.to_string()));
                    }
                }
                if ui
                    .add_enabled(
                        view.shown && !view.drawing,
                        egui::Button::new("Download view.png"),
                    )
                    .on_hover_text(
                        "the shown design's figure, as the desktop's Save PNG writes it \
                         (1024 px: its trials' paths in its world, with the legend)",
                    )
                    .on_disabled_hover_text("nothing is shown yet (or the figure is being drawn)")
                    .clicked()
                {
                    out.push(Action::DownloadViewPng);
                }
            });
            ui.separator();
            if ui
                .button("Open environment TOML…")
                .on_hover_text(
                    "an environment file, as `hexevo envs show FILE` reads it: a new run in it",
                )
                .clicked()
            {
                out.push(Action::PickFile(Pick::Environment));
            }
            if ui
                .button("Open generations.csv or best.json…")
                .on_hover_text(
                    "a run's files (from `hexevo evolve` or a download): browse its designs, \
                     read-only",
                )
                .clicked()
            {
                out.push(Action::PickFile(Pick::Run));
            }
            if let Some(m) = &view.message {
                ui.label(egui::RichText::new(m).weak());
            }
        });
}
