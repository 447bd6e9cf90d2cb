//! The studio in a browser page (wasm32 only): eframe's web runner on the page's canvas,
//! the GA evolved in slices on the page's own thread within each frame's budget.
//!
//! The page (`web/index.html`, built into `dist/` by `scripts/build-web.sh`) holds a
//! `<canvas id="hexevo-canvas">`. Its address may name a run to start at once:
//! `?env=central-mountain&seed=1&generations=5&autostart`. For tests and for people who
//! want the raw data, the page keeps the live `generations.csv` in the hidden
//! `<pre id="hexevo-generations-csv">`, and `<body>` carries `data-backend` (the wgpu
//! backend in use: `BrowserWebGpu` or `Gl`), `data-generations` (generations done) and
//! `data-first-frame-ms` (time from the page's start to the first painted frame).

use wasm_bindgen::JsCast;

use crate::experiment::config::load_environment;
use crate::experiment::run::{Runner, SliceProgress};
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
    let canvas = document()
        .get_element_by_id(CANVAS_ID)
        .ok_or_else(|| format!("the page has no <canvas id=\"{CANVAS_ID}\">"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .map_err(|_| format!("#{CANVAS_ID} is not a canvas"))?;
    let options = eframe::WebOptions::default();
    let runner = eframe::WebRunner::new();
    runner
        .start(
            canvas,
            options,
            Box::new(move |cc| {
                let rs = cc
                    .wgpu_render_state
                    .as_ref()
                    .ok_or("no wgpu render state")?;
                set_body_data("backend", &format!("{:?}", rs.adapter.get_info().backend));
                Ok(Box::new(PageApp::new(params, started)?))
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

/// How long a frame may spend evolving, in milliseconds: a 60 Hz frame is 16.7 ms, and
/// the UI and the browser need the rest.
pub const FRAME_BUDGET_MS: f64 = 10.0;

/// Individuals evaluated between two looks at the clock.
const SLICE: usize = 4;

/// The page's app.
struct PageApp {
    runner: Runner,
    running: bool,
    started: f64,
    first_frame: bool,
    published: usize,
    /// (time in ms, generations done) at the start of the run, for generations/s.
    since: Option<(f64, u32)>,
    rate: f64,
}

impl PageApp {
    fn new(p: PageParams, started: f64) -> Result<Self, String> {
        let mut cfg = ExperimentConfig::shipped();
        let env = load_environment(&p.env, &cfg).map_err(|e| e.to_string())?;
        if let Some(s) = p.seed {
            cfg.seed = s;
        }
        if let Some(n) = p.generations {
            cfg.ga.generations = n;
        }
        cfg.validate()
            .map_err(|m| format!("invalid settings: {m}"))?;
        let runner = Runner::in_memory(&cfg, &env).map_err(|e| e.to_string())?;
        Ok(Self {
            runner,
            running: p.autostart,
            started,
            first_frame: true,
            published: 0,
            since: None,
            rate: 0.0,
        })
    }

    /// Evolves within the frame budget.
    fn evolve(&mut self) -> Result<(), String> {
        let t0 = now_ms();
        if self.since.is_none() {
            self.since = Some((t0, self.runner.generations_done()));
        }
        while now_ms() - t0 < FRAME_BUDGET_MS {
            match self.runner.step_slice(SLICE).map_err(|e| e.to_string())? {
                SliceProgress::Finished => {
                    self.running = false;
                    break;
                }
                SliceProgress::Generation(_) | SliceProgress::Partial { .. } => {}
            }
        }
        if let Some((t, g)) = self.since {
            let secs = (now_ms() - t) / 1000.0;
            if secs > 0.0 {
                self.rate = (self.runner.generations_done() - g) as f64 / secs;
            }
        }
        Ok(())
    }

    fn publish(&mut self) {
        let Some(csv) = self.runner.files().and_then(|f| f.get("generations.csv")) else {
            return;
        };
        if csv.len() == self.published {
            return;
        }
        self.published = csv.len();
        if let Some(pre) = document().get_element_by_id(CSV_ID) {
            pre.set_text_content(Some(csv));
        }
        set_body_data("generations", &self.runner.generations_done().to_string());
    }
}

impl eframe::App for PageApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        if self.first_frame {
            self.first_frame = false;
            set_body_data("first-frame-ms", &format!("{:.0}", now_ms() - self.started));
        }
        if self.running {
            if let Err(e) = self.evolve() {
                self.running = false;
                ui.label(e);
            }
            ui.ctx().request_repaint();
        }
        self.publish();
        ui.label(format!(
            "{} of {} generations, {:.1} generations/s",
            self.runner.generations_done(),
            self.runner.problem().ga.generations,
            self.rate
        ));
    }
}
