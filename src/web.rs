//! The studio in a browser page (wasm32 only): the page's entry point. The desktop studio
//! ([`crate::app`]), started the one way both start ([`crate::app::launch`]), on eframe's
//! web runner; what differs in a page (the GA in a Web Worker or in slices between frames,
//! downloads, the file picker) is [`crate::app::platform`]'s. The run is held in memory and
//! downloaded from the Files window ([`crate::app::panels::files`]), whose actions the
//! studio queues and this page serves.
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

use wasm_bindgen::JsCast;

use crate::app::action::{EditorAction, LabAction};
use crate::app::files::{Pick, PngRequest};
use crate::app::launch::{self, Launch};
use crate::app::panels::files::FilesView;
use crate::app::platform::{download, pick_file, Picked};
use crate::app::{Action, StudioApp, DEFAULT_ENV};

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
        crate::app::worker::scope::run_worker_scope();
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
    // The page's run is held in memory: its folder name only labels it, kept as it is.
    let studio = launch::studio(&Launch {
        env: Some(params.env.clone()),
        seed: params.seed,
        generations: params.generations,
        out: None,
        fresh_folders: false,
        light: params.light.unwrap_or(false),
    })
    .map_err(|e| e.to_string())?;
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
                let gpu = cc
                    .wgpu_render_state
                    .as_ref()
                    .ok_or("no wgpu render state")?;
                set_body_data("backend", &format!("{:?}", gpu.adapter.get_info().backend));
                // The theme chosen last time in this browser (its local storage), unless
                // the address names one.
                let app = launch::start_app(studio, cc, params.light.is_none(), params.autostart)?;
                Ok(Box::new(PageApp {
                    app,
                    started,
                    first_frame: true,
                    published: None,
                    files_open: false,
                    files_view: None,
                    inbox: Picked::default(),
                    design_inbox: Picked::default(),
                    acted: 0,
                    figure: None,
                    figures_queued: std::collections::VecDeque::new(),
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

/// The page's app: the studio, plus what only a page has (the Files window, the hidden
/// CSV, the body's data attributes).
struct PageApp {
    app: StudioApp,
    started: f64,
    first_frame: bool,
    /// Length of the `generations.csv` last published to the page.
    published: Option<usize>,
    files_open: bool,
    /// What the Files window showed when last open (built only while it is open; kept
    /// for its fade-out once closed).
    files_view: Option<FilesView>,
    inbox: Picked,
    /// A design file picked for the design lab's Load.
    design_inbox: Picked,
    /// How many `data-act`s were done.
    acted: u64,
    /// A figure being drawn for a download ("Download view.png"): its name and the GPU's
    /// readback.
    figure: Option<(String, crate::render::PendingImage)>,
    /// Figures asked for while one was being drawn (a `data-act view-png`: the window's
    /// button waits), drawn in turn.
    figures_queued: std::collections::VecDeque<PngRequest>,
    /// The Files window's message.
    message: Option<String>,
    /// The studio's status line as the body's `data-message` last said it.
    status_line: String,
}

impl PageApp {
    /// Copies the live run's `generations.csv` into the page when it has grown.
    fn publish(&mut self) {
        let Some(w) = &self.app.studio.live().worker else {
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
            &self.app.studio.live().generations_done().to_string(),
        );
        set_body_data("frame-stats", &self.app.studio.frame_stats_line());
        set_body_data("ga", w.runs_in());
    }

    /// Starts drawing a figure the studio asked for (the desktop's Save PNG) on the page's
    /// GPU; [`PageApp::take_figure`] downloads it once the GPU hands it back.
    fn start_figure(&mut self, ctx: &egui::Context, r: PngRequest) {
        let Some(gpu) = &self.app.gpu else {
            return;
        };
        let gc = crate::app::panels::export::gpu_context(gpu);
        let name = r.name;
        match crate::render::Offscreen::new(&gc).start_render_figure(&r.figure, r.size, r.size) {
            Ok(p) => {
                ctx.request_repaint();
                self.message = Some(format!("drawing {name}…"));
                self.figure = Some((name, p));
            }
            Err(e) => self.message = Some(format!("{name}: {e}")),
        }
    }

    /// Downloads the figure once its readback is in (looked at every frame until then: a
    /// page cannot wait for the GPU).
    fn take_figure(&mut self, ctx: &egui::Context) {
        let Some((_, p)) = &mut self.figure else {
            return;
        };
        let Some(done) = p.try_take() else {
            ctx.request_repaint();
            return;
        };
        let Some((name, _)) = self.figure.take() else {
            return;
        };
        let mut png = Vec::new();
        let encoded = done.map_err(|e| e.to_string()).and_then(|img| {
            img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                .map_err(|e| e.to_string())
        });
        self.message = match encoded {
            Ok(()) => download(&name, &png, "image/png").err(),
            Err(e) => Some(format!("{name}: {e}")),
        };
    }

    /// Does what the body's `data-act` asks, as the studio's own buttons would (the browser
    /// test drives the page's saves this way; the canvas has no DOM buttons to click):
    /// `open-lab`, `save-design:NAME` (the lab's Download design under NAME),
    /// `edit-world`, `save-world:NAME` (the editor's Save to NAME), `view-png` (Files'
    /// Download view.png; asked while one is drawn, it is drawn next), `toggle-theme`, `open-lesson:NAME` (the Lessons menu; the body's
    /// `data-asking` says `discard` while the studio asks before leaving the run),
    /// `compare-everywhere` (Compare's Every environment) and `trace:G` (the generation
    /// view's Trace of generation G); the body's `data-message` is the status line. Each act
    /// done counts up the body's `data-acted`, so a caller sees the page go on after it.
    fn take_act(&mut self) {
        let Some(act) = take_body_act() else {
            return;
        };
        let (what, arg) = act.split_once(':').unwrap_or((act.as_str(), ""));
        let gpu = self.app.gpu.clone();
        let studio = &mut self.app.studio;
        let action = match what {
            "open-lab" => Action::OpenLab(true),
            "view-png" => Action::DownloadViewPng,
            "save-design" => {
                studio.apply(Action::Lab(LabAction::SetPath(arg.to_string())), None);
                Action::SaveDesign(arg.into())
            }
            "edit-world" => Action::EditWorld(true),
            "toggle-theme" => Action::ToggleTheme,
            "open-lesson" => Action::OpenLesson(arg.to_string()),
            "compare-everywhere" => Action::Compare(crate::app::workbench::CompareMode::Everywhere),
            "trace" => match arg.parse() {
                Ok(g) => Action::TraceGeneration(g),
                Err(_) => {
                    studio.say(format!("data-act {act:?}: expected trace:GENERATION"));
                    return;
                }
            },
            "save-world" => {
                studio.apply(Action::Editor(EditorAction::SetPath(arg.to_string())), None);
                Action::SaveWorld(arg.into())
            }
            _ => {
                studio.say(format!(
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

    /// Offers the downloads the studio has queued. A failure is said on the studio's status
    /// line, or, for the Files window's own downloads (`to_window`), as the window's
    /// message, which a download that succeeds clears.
    fn offer_downloads(&mut self, to_window: bool) {
        for d in self.app.studio.files_mut().take_downloads() {
            let offered = download(&d.name, &d.bytes, d.mime);
            if to_window {
                self.message = offered.err();
            } else if let Err(e) = offered {
                self.app.studio.say(e);
            }
        }
    }

    /// Offers the studio's saves as downloads, draws the PNGs it asked for (one at a time:
    /// one asked for while another is drawn waits for it) and opens the file picker its
    /// loads asked for ([`crate::app::files`]).
    fn serve_files(&mut self, ctx: &egui::Context) {
        self.offer_downloads(false);
        let files = self.app.studio.files_mut();
        let picks = files.take_picks();
        self.figures_queued.extend(files.take_png_requests());
        while self.figure.is_none() {
            let Some(r) = self.figures_queued.pop_front() else {
                break;
            };
            self.start_figure(ctx, r);
        }
        for p in picks {
            let inbox = match p {
                Pick::Design => self.design_inbox.clone(),
                Pick::Environment | Pick::Run => self.inbox.clone(),
            };
            pick_file(p.accept(), inbox);
        }
        if let Some((name, text)) = self.design_inbox.borrow_mut().take() {
            let studio = &mut self.app.studio;
            let said = match studio.load_design_text(&name, &text) {
                Ok(()) => format!("loaded the design from {name}"),
                Err(e) => e.to_string(),
            };
            studio.say(said);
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
        self.take_act();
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
        // The window's view (its buttons' hover texts) only while it is open.
        if self.files_open {
            self.files_view = Some(FilesView::of(
                self.app.studio.live(),
                self.app.studio.shown().is_some(),
                self.figure.is_some(),
                self.message.clone(),
            ));
        }
        let mut actions = Vec::new();
        if let Some(view) = &self.files_view {
            crate::app::panels::files::window(&ctx, &mut self.files_open, view, &mut actions);
        }
        if !actions.is_empty() {
            // The studio's saves queued before are offered first: what the window's
            // actions queue is then the window's own, its outcome the window's message.
            self.offer_downloads(false);
            let gpu = self.app.gpu.clone();
            for a in actions {
                self.app.studio.apply(a, gpu.as_ref());
            }
            self.offer_downloads(true);
        }
        self.serve_files(&ctx);
        self.publish();
        // The status line, for a test or a host page (the page's own is drawn on the canvas).
        let line = self.app.studio.message().unwrap_or_default().to_string();
        if line != self.status_line {
            set_body_data("message", &line);
            self.status_line = line;
        }
    }
}
