//! Unattended runs (`--exit-after-generations`, `--screenshot`): wait for the
//! generations, let the view settle, take the screenshot, close the window.

use std::path::{Path, PathBuf};
use std::sync::mpsc::Receiver;
use std::sync::Arc;
use std::time::Duration;

use crate::error::{Error, Result};

/// Options from the command line that drive the studio unattended.
#[derive(Clone, Debug, Default)]
pub struct Automation {
    /// Close after this many generations (after the screenshot, if any).
    pub exit_after: Option<u32>,
    /// Save a screenshot of the window here before closing.
    pub screenshot: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ExitPhase {
    Waiting,
    Settling(u32),
    Shooting,
    Closing,
}

/// What the automation reads of the studio each frame.
pub struct AutomationInputs {
    /// Generations evaluated by the live run.
    pub generations: u32,
    /// Whether the live run is paused or finished.
    pub at_rest: bool,
    /// Whether the live run stopped with a message (a failure).
    pub failed: bool,
    /// The colony square in window pixels, from the last frame.
    pub colony_px: Option<[f32; 4]>,
    /// The robot's position in colony units, from the last frame.
    pub robot: Option<[f32; 2]>,
}

/// What the automation asks of the studio in a frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AutomationStep {
    /// Nothing.
    None,
    /// The generations are done: hold the replay at its last step for the screenshot.
    HoldReplay,
    /// The screenshot could not be saved (this message for the status bar).
    Failed(String),
}

/// The unattended options and how far the automation has come.
pub struct AutomationState {
    /// The options.
    pub options: Automation,
    exit: ExitPhase,
    shot_rx: Option<Receiver<Arc<egui::ColorImage>>>,
}

impl AutomationState {
    /// The automation for `options` (nothing happens without `exit_after` or `screenshot`).
    pub fn new(options: Automation) -> Self {
        Self {
            options,
            exit: ExitPhase::Waiting,
            shot_rx: None,
        }
    }

    /// One frame's step.
    pub fn step(&mut self, ctx: &egui::Context, i: &AutomationInputs) -> AutomationStep {
        // A screenshot alone (`--screenshot` without `--exit-after-generations`) is of the
        // window as it first settles, whatever the run is doing (e.g. a `--lesson` opened).
        let (n, waits_for_rest) = match (self.options.exit_after, &self.options.screenshot) {
            (Some(n), _) => (n, true),
            (None, Some(_)) => (0, false),
            (None, None) => return AutomationStep::None,
        };
        let mut out = AutomationStep::None;
        match self.exit {
            ExitPhase::Waiting => {
                if i.generations >= n && (i.at_rest || !waits_for_rest) {
                    // Show the whole path of the last best design in the screenshot.
                    out = AutomationStep::HoldReplay;
                    self.exit = ExitPhase::Settling(3);
                } else if i.failed {
                    self.exit = ExitPhase::Closing;
                }
                // The worker's events wake the UI; this only makes sure the count is looked
                // at now and then (a repaint every frame would take the GA's cores where
                // the frames are drawn on the CPU, and slow the run it waits for).
                ctx.request_repaint_after(crate::app::frame_stats::THROTTLED_FRAME);
            }
            ExitPhase::Settling(k) => {
                self.exit = if k == 0 {
                    match &self.options.screenshot {
                        Some(_) => {
                            let (tx, rx) = std::sync::mpsc::channel();
                            let c2 = ctx.clone();
                            ctx.request_screenshot(move |img| {
                                let _ = tx.send(img);
                                c2.request_repaint();
                            });
                            self.shot_rx = Some(rx);
                            ExitPhase::Shooting
                        }
                        None => ExitPhase::Closing,
                    }
                } else {
                    ExitPhase::Settling(k - 1)
                };
                ctx.request_repaint();
            }
            ExitPhase::Shooting => {
                if let Some(img) = self.shot_rx.as_ref().and_then(|r| r.try_recv().ok()) {
                    if let Some(p) = self.options.screenshot.clone() {
                        if let Err(e) = save_screenshot(&img, &p, i.colony_px, i.robot) {
                            eprintln!("error: {e}");
                            out = AutomationStep::Failed(e.to_string());
                        }
                    }
                    self.exit = ExitPhase::Closing;
                }
                ctx.request_repaint_after(Duration::from_millis(20));
            }
            ExitPhase::Closing => {
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        out
    }
}

/// Saves an egui screenshot as PNG, and next to it `<file>.json` with the colony square's
/// pixel rectangle, the theme and the robot's position in colony units (so tests and
/// scripts can find the colony and the robot in the image).
pub fn save_screenshot(
    img: &egui::ColorImage,
    path: &Path,
    colony: Option<[f32; 4]>,
    robot: Option<[f32; 2]>,
) -> Result<()> {
    let [w, h] = img.size;
    let mut bytes = Vec::with_capacity(w * h * 4);
    for c in &img.pixels {
        bytes.extend_from_slice(&c.to_srgba_unmultiplied());
    }
    let rgba = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
        .ok_or_else(|| Error::Render("screenshot has the wrong size".into()))?;
    crate::render::save_png_atomic(&rgba, path)?;
    if let Some([x0, y0, x1, y1]) = colony {
        let json = serde_json::json!({
            "width": w, "height": h,
            "colony_px": [x0, y0, x1, y1],
            "colony_size": 300.0,
            "robot": robot,
        });
        let side = path.with_extension("json");
        std::fs::write(&side, format!("{json}\n")).map_err(|e| Error::io(&side, e))?;
    }
    Ok(())
}
