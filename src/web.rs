//! The studio in a browser page (wasm32 only): the desktop studio ([`crate::app`]) on
//! eframe's web runner, the GA evolved in slices on the page's own thread within each
//! frame's budget ([`crate::app::worker::FRAME_BUDGET`]), the run held in memory and
//! downloaded from the Files window.
//!
//! The page (`web/index.html`, built into `dist/` by `scripts/build-web.sh`) holds a
//! `<canvas id="hexevo-canvas">`. Its address may name a run to start at once:
//! `?env=central-mountain&seed=1&generations=5&autostart&theme=light` (a teacher can
//! share a link that starts the run to show). For tests and for people who
//! want the raw data, the page keeps the live `generations.csv` in the hidden
//! `<pre id="hexevo-generations-csv">`, and `<body>` carries `data-backend` (the wgpu
//! backend in use: `BrowserWebGpu` or `Gl`), `data-generations` (generations done),
//! `data-frame-stats` (the studio's frame-work percentiles), `data-first-frame-ms` (from
//! the module's start to the first frame) and `data-first-frame-since-load-ms` (from the
//! navigation to the first frame).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;

use crate::app::files::{Mode as FileMode, Pick};
use crate::app::settings::default_out;
use crate::app::worker::Command;
use crate::app::Action;
use crate::app::{view, Settings, Studio, StudioApp};
use crate::experiment::ExperimentConfig;

/// The environment a page starts in (the desktop studio's default too).
pub const DEFAULT_ENV: &str = "central-mountain";

/// The id of the page's canvas.
pub const CANVAS_ID: &str = "hexevo-canvas";
/// The id of the hidden element holding the live `generations.csv`.
pub const CSV_ID: &str = "hexevo-generations-csv";
/// The id of the paragraph shown instead of the studio when no GPU context can be had.
pub const NO_GPU_ID: &str = "hexevo-no-gpu";

/// What a page can be asked for in its address.
#[derive(Clone, Debug, PartialEq)]
pub struct PageParams {
    /// Environment (a shipped name).
    pub env: String,
    /// Run seed.
    pub seed: Option<u64>,
    /// Generations of the run.
    pub generations: Option<u32>,
    /// Start evolving as soon as the page is up.
    pub autostart: bool,
    /// The theme the address asks for (`theme=light` or `theme=dark`); without one, the
    /// theme last chosen in this browser, else dark, as on the desktop.
    pub light: Option<bool>,
}

impl PageParams {
    /// Reads the parameters from a query string (`?env=...&seed=...`); a value that does
    /// not parse is an error naming the parameter.
    pub fn parse(query: &str) -> Result<Self, String> {
        let q = web_sys::UrlSearchParams::new_with_str(query)
            .map_err(|_| format!("address {query:?}: not a query string"))?;
        let num = |k: &str| -> Result<Option<u64>, String> {
            q.get(k)
                .map(|v| {
                    v.parse()
                        .map_err(|_| format!("address parameter {k}={v}: expected a whole number"))
                })
                .transpose()
        };
        let generations = num("generations")?
            .map(|n| u32::try_from(n).map_err(|_| format!("generations={n}: too large")))
            .transpose()?;
        Ok(Self {
            env: q.get("env").unwrap_or_else(|| DEFAULT_ENV.to_string()),
            seed: num("seed")?,
            generations,
            autostart: q.has("autostart"),
            light: match q.get("theme").as_deref() {
                None => None,
                Some("dark") => Some(false),
                Some("light") => Some(true),
                Some(t) => {
                    return Err(format!(
                        "address parameter theme={t}: expected dark or light"
                    ))
                }
            },
        })
    }
}

fn document() -> web_sys::Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a page has a document")
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// Sets `data-<key>` on the page's body.
fn set_body_data(key: &str, value: &str) {
    if let Some(body) = document().body() {
        let _ = body.set_attribute(&format!("data-{key}"), value);
    }
}

/// Takes the body's `data-act` attribute (what a test or a host page asks the studio to
/// do, see [`PageApp::take_act`]), removing it.
fn take_body_act() -> Option<String> {
    let body = document().body()?;
    let act = body.get_attribute("data-act")?;
    let _ = body.remove_attribute("data-act");
    Some(act)
}

/// Replaces the canvas with one paragraph saying why the studio cannot run here.
fn show_no_gpu(why: &str) {
    let doc = document();
    if let Some(c) = doc.get_element_by_id(CANVAS_ID) {
        c.remove();
    }
    let p = doc.create_element("p").expect("create <p>");
    p.set_id(NO_GPU_ID);
    p.set_text_content(Some(&format!(
        "The hexevo studio draws with your graphics card through WebGPU or WebGL2, and this \
         browser gave it neither ({why}). Try a current Chrome, Edge, Firefox or Safari with \
         hardware acceleration switched on in its settings, or run the same evolution without \
         a browser: `hexevo evolve --env central-mountain` on the command line gives the very \
         same results."
    )));
    if let Some(body) = doc.body() {
        let _ = body.append_child(&p);
    }
    set_body_data("backend", "none");
}

/// The page's entry point (the binary's `main` on wasm32): starts the studio on the
/// page's canvas, or explains why it cannot.
pub fn start() {
    // The same module runs the page's GA worker (`worker.js`): a worker has no window.
    if web_sys::window().is_none() {
        crate::app::page_worker::run_worker_scope();
        return;
    }
    let started = now_ms();
    wasm_bindgen_futures::spawn_local(async move {
        if let Err(e) = run(started).await {
            show_no_gpu(&e);
        }
    });
}

async fn run(started: f64) -> Result<(), String> {
    let query = web_sys::window()
        .map(|w| w.location().search().unwrap_or_default())
        .unwrap_or_default();
    let params = PageParams::parse(&query)?;
    let mut studio = studio_for(&params).map_err(|e| e.to_string())?;
    let canvas = document()
        .get_element_by_id(CANVAS_ID)
        .ok_or_else(|| format!("the page has no <canvas id=\"{CANVAS_ID}\">"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .map_err(|_| format!("#{CANVAS_ID} is not a canvas"))?;
    // eframe's wgpu painter asks for WebGPU and falls back to WebGL2 when the browser has
    // no WebGPU adapter (wgpu::util::new_instance_with_webgpu_detection).
    let options = eframe::WebOptions::default();
    let runner = eframe::WebRunner::new();
    runner
        .start(
            canvas,
            options,
            Box::new(move |cc| {
                let gpu = cc.wgpu_render_state.clone().ok_or("no wgpu render state")?;
                set_body_data("backend", &format!("{:?}", gpu.adapter.get_info().backend));
                view::ColonyGpu::install(&gpu);
                // The theme chosen last time in this browser (its local storage), unless
                // the address names one.
                if let Some(r) = cc.storage.and_then(crate::app::remembered::load) {
                    if params.light.is_none() {
                        if let Some(dark) = r.dark {
                            studio.dark = dark;
                        }
                    }
                    studio.restore(r);
                }
                let ctx = cc.egui_ctx.clone();
                studio.connect(move || ctx.request_repaint())?;
                if params.autostart {
                    studio.command(Command::Start);
                }
                Ok(Box::new(PageApp {
                    app: StudioApp {
                        studio,
                        gpu: Some(gpu),
                    },
                    started,
                    first_frame: true,
                    published: None,
                    files_open: false,
                    inbox: Rc::default(),
                    design_inbox: Rc::default(),
                    acted: 0,
                    figure: None,
                    message: None,
                    status_line: String::new(),
                }))
            }),
        )
        .await
        .map_err(|e| {
            e.as_string()
                .unwrap_or_else(|| format!("{e:?}"))
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
        })
}

/// The studio for the page's parameters: the shipped configuration, as `hexevo studio`
/// starts from.
fn studio_for(p: &PageParams) -> crate::error::Result<Studio> {
    let base = ExperimentConfig::shipped();
    let mut settings = Settings::of(&base, &p.env);
    if let Some(s) = p.seed {
        settings.seed = s;
    }
    if let Some(n) = p.generations {
        settings.generations = n;
    }
    let (_, env) = settings.resolve(&base)?;
    // The run is held in memory; the folder name only labels it.
    let out = default_out(&env.name, settings.seed);
    let mut studio = Studio::new(base, settings, out)?;
    studio.dark = !p.light.unwrap_or(false);
    // A page has no file system: saves are downloads, loads the file picker.
    studio.set_file_mode(FileMode::Downloads);
    Ok(studio)
}

/// A file the user picked, read into text: (file name, contents).
type Picked = Rc<RefCell<Option<(String, String)>>>;

/// The page's app: the studio, plus what only a page has (the Files window, the hidden
/// CSV, the body's data attributes).
struct PageApp {
    app: StudioApp,
    started: f64,
    first_frame: bool,
    /// Length of the `generations.csv` last published to the page.
    published: Option<usize>,
    files_open: bool,
    inbox: Picked,
    /// A design file picked for the design lab's Load.
    design_inbox: Picked,
    /// How many `data-act`s were done.
    acted: u64,
    /// The shown design's figure being drawn for "Download view.png".
    figure: Option<crate::render::PendingImage>,
    message: Option<String>,
    /// The studio's status line as the body's `data-message` last said it.
    status_line: String,
}

impl PageApp {
    /// Copies the live run's `generations.csv` into the page when it has grown.
    fn publish(&mut self) {
        let Some(w) = &self.app.studio.live.worker else {
            return;
        };
        let len = w
            .with_files(|f| f.get("generations.csv").map(str::len))
            .flatten();
        if len == self.published {
            return;
        }
        self.published = len;
        let csv = w
            .with_files(|f| f.get("generations.csv").map(str::to_owned))
            .flatten()
            .unwrap_or_default();
        if let Some(pre) = document().get_element_by_id(CSV_ID) {
            pre.set_text_content(Some(&csv));
        }
        set_body_data(
            "generations",
            &self.app.studio.live.generations_done().to_string(),
        );
        set_body_data("frame-stats", &self.app.studio.frame_stats_line());
        set_body_data("ga", w.runs_in());
    }

    /// A file of the live run, if it has been written.
    fn run_file(&self, name: &str) -> Option<String> {
        let w = self.app.studio.live.worker.as_ref()?;
        w.with_files(|f| f.get(name).map(str::to_owned)).flatten()
    }

    /// The run's file `name`; `best.json` before the run ends is the best design so far
    /// (the latest generation's best, in best.json's form), so a class can keep it without
    /// waiting for generation 511.
    fn run_file_text(&self, name: &str) -> Option<String> {
        self.run_file(name).or_else(|| self.best_so_far(name))
    }

    /// `best.json`'s form of the best design so far, while the run has not written its own.
    fn best_so_far(&self, name: &str) -> Option<String> {
        let live = &self.app.studio.live;
        let b = live
            .latest_best
            .as_deref()
            .filter(|_| name == "best.json")?;
        Some(crate::experiment::design_file::design_json(
            &b.chromosome,
            &live.config,
            Some(b.fitness),
        ))
    }

    /// Whether the run file `name` can be downloaded now (written, or the best so far).
    fn run_file_ready(&self, name: &str) -> bool {
        let written = self
            .app
            .studio
            .live
            .worker
            .as_ref()
            .and_then(|w| w.with_files(|f| f.get(name).is_some()));
        written == Some(true) || (name == "best.json" && self.app.studio.live.latest_best.is_some())
    }

    /// What the download button of run file `name` says on hover.
    fn file_hover(&self, name: &str) -> String {
        let written = self
            .app
            .studio
            .live
            .worker
            .as_ref()
            .and_then(|w| w.with_files(|f| f.get(name).is_some()));
        match (name, written, self.app.studio.live.latest_best.as_deref()) {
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

    fn files_ui(&mut self, ctx: &egui::Context) {
        let mut open = self.files_open;
        egui::Window::new("Files")
            .open(&mut open)
            // Over the colony view's top, clear of the Experiment panel.
            .default_pos(egui::pos2(330.0, 70.0))
            .resizable(false)
            .show(ctx, |ui| {
                ui.label("The run lives in this page: download its files to keep them.");
                ui.horizontal(|ui| {
                    for name in ["generations.csv", "best.json"] {
                        // The file's text is fetched on a click only, not every frame.
                        let b = ui
                            .add_enabled(self.run_file_ready(name), egui::Button::new(format!("Download {name}")))
                            .on_hover_ui(|ui| {
                                ui.label(self.file_hover(name));
                            })
                            .on_disabled_hover_text("nothing to download before the first generation");
                        if b.clicked() {
                            if let Some(text) = self.run_file_text(name) {
                                self.message = download(name, text.as_bytes(), "text/plain").err();
                            }
                        }
                    }
                    let shown = self.app.studio.shown.is_some();
                    if ui
                        .add_enabled(shown && self.figure.is_none(), egui::Button::new("Download view.png"))
                        .on_hover_text(
                            "the shown design's figure, as the desktop's Save PNG writes it \
                             (1024 px: its trials' paths in its world, with the legend)",
                        )
                        .on_disabled_hover_text("nothing is shown yet (or the figure is being drawn)")
                        .clicked()
                    {
                        self.start_figure(&ctx);
                    }
                });
                ui.separator();
                if ui
                    .button("Open environment TOML…")
                    .on_hover_text("an environment file, as `hexevo envs show FILE` reads it: a new run in it")
                    .clicked()
                {
                    pick_file(".toml", self.inbox.clone());
                }
                if ui
                    .button("Open generations.csv or best.json…")
                    .on_hover_text("a run's files (from `hexevo evolve` or a download): browse its designs, read-only")
                    .clicked()
                {
                    pick_file(".csv,.json", self.inbox.clone());
                }
                if let Some(m) = &self.message {
                    ui.label(egui::RichText::new(m).weak());
                }
            });
        self.files_open = open;
    }

    /// Starts drawing the shown design's figure (the desktop's Save PNG) on the page's GPU;
    /// [`PageApp::take_figure`] downloads it once the GPU hands it back.
    fn start_figure(&mut self, ctx: &egui::Context) {
        let (Some(gpu), Some(fig)) = (&self.app.gpu, self.app.studio.export_figure()) else {
            return;
        };
        let gc = crate::app::panels::export::gpu_context(gpu);
        self.message =
            match crate::render::Offscreen::new(&gc).start_render_figure(&fig, 1024, 1024) {
                Ok(p) => {
                    self.figure = Some(p);
                    ctx.request_repaint();
                    Some("drawing view.png…".into())
                }
                Err(e) => Some(format!("view.png: {e}")),
            };
    }

    /// Downloads the figure as `view.png` once its readback is in (looked at every frame
    /// until then: a page cannot wait for the GPU).
    fn take_figure(&mut self, ctx: &egui::Context) {
        let Some(p) = &mut self.figure else { return };
        let Some(done) = p.try_take() else {
            ctx.request_repaint();
            return;
        };
        self.figure = None;
        let mut png = Vec::new();
        let encoded = done.map_err(|e| e.to_string()).and_then(|img| {
            img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                .map_err(|e| e.to_string())
        });
        self.message = match encoded {
            Ok(()) => download("view.png", &png, "image/png").err(),
            Err(e) => Some(format!("view.png: {e}")),
        };
    }

    /// Does what the body's `data-act` asks, as the studio's own buttons would (the browser
    /// test drives the page's saves this way; the canvas has no DOM buttons to click):
    /// `open-lab`, `save-design:NAME` (the lab's Download design under NAME),
    /// `edit-world`, `save-world:NAME` (the editor's Save to NAME), `view-png` (Files'
    /// Download view.png), `toggle-theme`, `open-lesson:NAME` (the Lessons menu; the body's
    /// `data-asking` says `discard` while the studio asks before leaving the run),
    /// `compare-everywhere` (Compare's Every environment) and `trace:G` (the generation
    /// view's Trace of generation G); the body's `data-message` is the status line. Each act
    /// done counts up the body's `data-acted`, so a caller sees the page go on after it.
    fn take_act(&mut self, ctx: &egui::Context) {
        let Some(act) = take_body_act() else {
            return;
        };
        let (what, arg) = act.split_once(':').unwrap_or((act.as_str(), ""));
        if what == "view-png" {
            self.start_figure(ctx);
            self.acted += 1;
            set_body_data("acted", &self.acted.to_string());
            return;
        }
        let gpu = self.app.gpu.clone();
        let studio = &mut self.app.studio;
        let action = match what {
            "open-lab" => Action::OpenLab(true),
            "save-design" => {
                studio.lab.path_field = arg.to_string();
                Action::SaveDesign(arg.into())
            }
            "edit-world" => Action::EditWorld(true),
            "toggle-theme" => Action::ToggleTheme,
            "open-lesson" => Action::OpenLesson(arg.to_string()),
            "compare-everywhere" => Action::Compare(crate::app::workbench::CompareMode::Everywhere),
            "trace" => match arg.parse() {
                Ok(g) => Action::TraceGeneration(g),
                Err(_) => {
                    studio.message = Some(format!("data-act {act:?}: expected trace:GENERATION"));
                    return;
                }
            },
            "save-world" => {
                studio.editor.path = arg.to_string();
                Action::SaveWorld(arg.into())
            }
            _ => {
                studio.message = Some(format!(
                    "data-act {act:?}: expected open-lab, save-design:NAME, edit-world, save-world:NAME, view-png, toggle-theme, open-lesson:NAME, compare-everywhere or trace:GENERATION"
                ));
                return;
            }
        };
        studio.apply(action, gpu.as_ref());
        let asking = if studio.pending_discard().is_some() {
            "discard"
        } else {
            ""
        };
        set_body_data("asking", asking);
        self.acted += 1;
        set_body_data("acted", &self.acted.to_string());
    }

    /// Offers the studio's saves as downloads and opens the file picker its loads asked
    /// for ([`crate::app::files`]).
    fn serve_files(&mut self) {
        let files = self.app.studio.files_mut();
        let (downloads, picks) = (files.take_downloads(), files.take_picks());
        for d in downloads {
            if let Err(e) = download(&d.name, &d.bytes, d.mime) {
                self.app.studio.message = Some(e);
            }
        }
        for p in picks {
            match p {
                Pick::Design => pick_file(".json,.txt,.toml", self.design_inbox.clone()),
            }
        }
        if let Some((name, text)) = self.design_inbox.borrow_mut().take() {
            let studio = &mut self.app.studio;
            studio.message = Some(match studio.load_design_text(&name, &text) {
                Ok(()) => format!("loaded the design from {name}"),
                Err(e) => e.to_string(),
            });
        }
    }

    /// Applies a picked environment file: a new run in it.
    fn take_picked(&mut self) {
        let Some((name, text)) = self.inbox.borrow_mut().take() else {
            return;
        };
        // Through the studio's actions, so it asks before the live run is left behind.
        let action = if name.ends_with(".toml") {
            Action::OpenEnvironmentText { name, text }
        } else {
            Action::OpenRunText { name, text }
        };
        let gpu = self.app.gpu.clone();
        self.app.studio.apply(action, gpu.as_ref());
    }
}

impl eframe::App for PageApp {
    /// What the studio remembers (the theme among it) goes to the browser's local storage.
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::App::save(&mut self.app, storage);
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if self.first_frame {
            self.first_frame = false;
            // performance.now() counts from the navigation: the page's time to its first
            // frame, download and compilation of the module included.
            let now = now_ms();
            set_body_data("first-frame-ms", &format!("{:.0}", now - self.started));
            set_body_data("first-frame-since-load-ms", &format!("{now:.0}"));
        }
        self.take_figure(&ctx);
        self.take_picked();
        self.take_act(&ctx);
        egui::Panel::top("hexevo-page").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.toggle_value(&mut self.files_open, "Files")
                    .on_hover_text(
                        "download the run (generations.csv, best.json, a PNG), open an environment",
                    );
                ui.label(
                    egui::RichText::new(
                        "hexevo in your browser: the same GA as the command line, bit for bit",
                    )
                    .weak(),
                );
            });
        });
        self.app.ui(ui, frame);
        self.files_ui(&ctx);
        self.serve_files();
        self.publish();
        // The status line, for a test or a host page (the page's own is drawn on the canvas).
        let line = self.app.studio.message.clone().unwrap_or_default();
        if line != self.status_line {
            set_body_data("message", &line);
            self.status_line = line;
        }
    }
}

/// Offers `bytes` to the user as a download named `name`.
fn download(name: &str, bytes: &[u8], mime: &str) -> Result<(), String> {
    let fail = |e: wasm_bindgen::JsValue| format!("{name}: download failed ({e:?})");
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts).map_err(fail)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(fail)?;
    let a = document()
        .create_element("a")
        .map_err(fail)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| format!("{name}: no <a>"))?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(fail)
}

/// Opens the browser's file picker for `accept` (e.g. ".toml") and puts the picked file's
/// name and text into `inbox` once read.
fn pick_file(accept: &str, inbox: Picked) {
    let Ok(input) = document()
        .create_element("input")
        .map(|e| e.unchecked_into::<web_sys::HtmlInputElement>())
    else {
        return;
    };
    input.set_type("file");
    input.set_accept(accept);
    let picked = input.clone();
    let on_change = wasm_bindgen::closure::Closure::once_into_js(move || {
        let Some(file) = picked.files().and_then(|l| l.get(0)) else {
            return;
        };
        let name = file.name();
        wasm_bindgen_futures::spawn_local(async move {
            let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
            if let Some(text) = text.ok().and_then(|t| t.as_string()) {
                *inbox.borrow_mut() = Some((name, text));
            }
        });
    });
    input.set_onchange(Some(on_change.unchecked_ref()));
    input.click();
}
