//! The colony view with pan (drag), zoom (scroll; double-click resets) and tooltips. It
//! fills the central panel's remaining space, and at the default camera the whole colony
//! with its walls fits in it, centred, at any size, scale factor and zoom.

use std::sync::Arc;

use egui::Ui;

use crate::app::action::Action;
use crate::app::editor::Editor;
use crate::app::view::{self, ColonyCallback, ViewCamera};
use crate::render::colony::{drawn_block, ColonyScene};
use crate::render::scene::Camera;
use crate::render::theme;
use crate::sim::trial::Frame;
use crate::sim::{Environment, World, SLOT_COUNT};

/// Where the colony view was drawn in the last frame (egui points), for tests and scripts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewGeometry {
    /// The view's rectangle.
    pub view: egui::Rect,
    /// The visible part of the window around it (the central panel's clip rectangle).
    pub clip: egui::Rect,
    /// The colony with its walls, on screen.
    pub arena: egui::Rect,
    /// The camera the view was drawn with.
    pub camera: Camera,
    /// The colony square (without walls) in window pixels (for the screenshot's JSON).
    pub colony_px: [f32; 4],
}

/// What the view's tooltips read.
pub struct Hover<'a> {
    /// The world drawn.
    pub world: &'a World,
    /// Its environment (the blocks' nominal places).
    pub env: &'a Environment,
    /// The replay's frame.
    pub frame: Option<&'a Frame>,
}

/// Draws the view. `camera` is its own state; `fitted` is the scene at the fitted camera
/// (the view applies `camera` to it). `area` is the central panel's rectangle: the view
/// takes its full width and the height below the replay rows. `edit` is the world editor
/// while it is open (read: its changes are pushed as actions): a drag that grabs an item
/// moves it instead of panning
/// ([`super::editor::view_input`]). Returns where the view was drawn and the robot's
/// position in colony units (if a robot is drawn).
#[allow(clippy::too_many_arguments)]
pub fn ui(
    ui: &mut Ui,
    gpu: Option<&egui_wgpu::RenderState>,
    area: egui::Rect,
    camera: &mut ViewCamera,
    fitted: ColonyScene,
    hover: &Hover,
    dark: bool,
    edit: Option<&Editor>,
    out: &mut Vec<Action>,
) -> (ViewGeometry, Option<[f32; 2]>) {
    let fitted_camera = fitted.camera;
    let mut scene = fitted;
    scene.camera = camera.apply(fitted_camera);
    let clip = ui.clip_rect();
    let top = ui.cursor().min.y;
    let mut rect = egui::Rect::from_min_max(egui::pos2(area.min.x, top), area.max).intersect(clip);
    if rect.width() < 20.0 || rect.height() < 20.0 {
        rect = egui::Rect::from_min_size(rect.min, rect.size().max(egui::vec2(20.0, 20.0)));
    }
    // Whole points, so the view does not shift by sub-pixel amounts between frames.
    let rect = egui::Rect::from_min_max(rect.min.round(), rect.max.round());
    let resp = ui.allocate_rect(rect, egui::Sense::click_and_drag());
    let cam = scene.camera;
    let grabbed = match edit {
        Some(ed) => super::editor::view_input(ui, &resp, rect, &cam, ed, out),
        None => false,
    };
    camera_input(ui, &resp, rect, &cam, camera, grabbed);
    let scene = Arc::new(
        if camera.center != Some(cam.center) || camera.zoom != cam.zoom {
            let mut moved = scene;
            moved.camera = camera.apply(fitted_camera);
            moved
        } else {
            scene
        },
    );
    // The surround is the colour the cones are clipped with at the walls.
    let clear = theme::surround(dark);
    let ppp = ui.ctx().pixels_per_point();
    match gpu {
        Some(_) => {
            let size_px = [
                (rect.width() * ppp).round().max(1.0) as u32,
                (rect.height() * ppp).round().max(1.0) as u32,
            ];
            ui.painter().add(egui_wgpu::Callback::new_paint_callback(
                rect,
                ColonyCallback {
                    scene: scene.clone(),
                    size_px,
                    px_scale: ppp,
                    clear,
                },
            ));
        }
        None => view::paint_fallback(ui.painter(), rect, &scene, clear),
    }
    // Overlay labels drawn by egui (crisp at any DPI).
    let painter = ui.painter_at(rect);
    let text = ui.visuals().text_color();
    let goal = view::to_screen(
        &scene.camera,
        rect,
        glam::Vec2::new(hover.world.goal.x as f32, hover.world.goal.y as f32),
    );
    painter.text(
        goal + egui::vec2(0.0, 20.0 * scene.camera.zoom.min(2.0)),
        egui::Align2::CENTER_TOP,
        "UV goal",
        // The body text's size, a little smaller: it grows with presenter mode's text.
        egui::FontId::proportional(egui::TextStyle::Body.resolve(ui.style()).size * 0.85),
        text,
    );
    let geometry = geometry_of(&scene, rect, clip, ppp);
    let robot = scene.robots.first().map(|r| r.pos().to_array());
    if let Some(p) = resp.hover_pos() {
        let q = view::to_scene(&scene.camera, rect, p);
        if let Some(tip) = hover_text(&scene, q, hover) {
            resp.on_hover_text_at_pointer(tip);
        }
    }
    (geometry, robot)
}

/// The view's own pointer: a drag pans (unless the editor grabbed an item), the wheel
/// zooms about the pointer, a double click fits the whole colony again.
fn camera_input(
    ui: &Ui,
    resp: &egui::Response,
    rect: egui::Rect,
    cam: &Camera,
    camera: &mut ViewCamera,
    grabbed: bool,
) {
    let cam = *cam;
    if resp.dragged() && !grabbed {
        let d = resp.drag_delta();
        let mut c = cam;
        c.pan_pixels(
            glam::Vec2::new(d.x, d.y),
            &view::points_viewport(rect.size()),
        );
        camera.center = Some(c.center);
    }
    if resp.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            if let Some(p) = resp.hover_pos() {
                let mut c = cam;
                let px = p - rect.min;
                c.zoom_about(
                    (scroll / 200.0).exp(),
                    glam::Vec2::new(px.x, px.y),
                    &view::points_viewport(rect.size()),
                );
                camera.zoom = c.zoom.clamp(0.5, 20.0);
                camera.center = Some(c.center);
            }
        }
    }
    if resp.double_clicked() {
        *camera = ViewCamera::default();
    }
}

/// Where the view, the arena and the colony were drawn (for tests, tools and the
/// screenshot's JSON).
fn geometry_of(scene: &ColonyScene, rect: egui::Rect, clip: egui::Rect, ppp: f32) -> ViewGeometry {
    let wall = scene.wall_thickness();
    let a0 = view::to_screen(
        &scene.camera,
        rect,
        scene.colony.min - glam::Vec2::splat(wall),
    );
    let a1 = view::to_screen(
        &scene.camera,
        rect,
        scene.colony.max + glam::Vec2::splat(wall),
    );
    let c0 = view::to_screen(&scene.camera, rect, scene.colony.min);
    let c1 = view::to_screen(&scene.camera, rect, scene.colony.max);
    ViewGeometry {
        view: rect,
        clip,
        arena: egui::Rect::from_min_max(a0, a1),
        camera: scene.camera,
        colony_px: [c0.x * ppp, c0.y * ppp, c1.x * ppp, c1.y * ppp],
    }
}

/// The colony view's tooltip at scene point `q` (robot, block, goal or IR light).
pub fn hover_text(scene: &ColonyScene, q: glam::Vec2, hv: &Hover) -> Option<String> {
    if let Some(r) = scene.robots.first() {
        if (q - r.pos()).length() <= r.size * 0.75 {
            let f = hv.frame;
            let mut s = format!(
                "robot at ({:.1}, {:.1}) cm, heading {:.1}\u{b0} (0 = +x, clockwise)",
                r.pos().x,
                r.pos().y,
                r.heading_deg()
            );
            if let Some(f) = f {
                s.push_str(&format!("\nstep {}", f.t));
                if let (Some(rule), Some(g)) = (f.rule, f.gait) {
                    s.push_str(&format!(
                        ": rule {} fired -> gait {}",
                        rule,
                        hv.world.gaits.name(g)
                    ));
                }
                let det: Vec<String> = (0..SLOT_COUNT)
                    .filter(|&i| f.detections[i])
                    .map(|i| format!("{i}"))
                    .collect();
                if !det.is_empty() {
                    s.push_str(&format!("\ndetecting: sensors {}", det.join(", ")));
                }
            }
            return Some(s);
        }
    }
    for (i, b) in scene.blocks.iter().enumerate() {
        let (center, side) = drawn_block(b);
        let h = side * 0.5;
        let d = (q - center).abs();
        if d.x <= h && d.y <= h {
            let (cx, cy) = (center.x, center.y);
            let jitter = hv.world.colony.block_jitter;
            // Say which position is which: the one drawn (this trial's, jittered) and the
            // environment's own (nominal), or that they are the same.
            let s = match hv.env.blocks.get(i) {
                Some(&[x, y])
                    if (f64::from(cx) - x).abs() > 0.05 || (f64::from(cy) - y).abs() > 0.05 =>
                {
                    format!(
                        "block {i} in this trial: centre ({cx:.1}, {cy:.1}) cm, {side:.0} x \
                         {side:.0} cm\nthe environment places it at ({x:.1}, {y:.1}); each \
                         trial moves it by up to \u{b1}{jitter:.0} cm"
                    )
                }
                Some(_) => format!(
                    "block {i}: centre ({cx:.1}, {cy:.1}) cm, {side:.0} x {side:.0} cm, where \
                     the environment places it\n(each trial moves it by up to \u{b1}{jitter:.0} cm)"
                ),
                None => {
                    format!("block {i}: centre ({cx:.1}, {cy:.1}) cm, {side:.0} x {side:.0} cm")
                }
            };
            return Some(s);
        }
    }
    let l = |p: glam::DVec2| (q - glam::Vec2::new(p.x as f32, p.y as f32)).length();
    if l(hv.world.goal) <= hv.world.colony.goal_radius as f32 {
        return Some(format!(
            "UV light (the goal) at ({:.1}, {:.1}) cm",
            hv.world.goal.x, hv.world.goal.y
        ));
    }
    if l(hv.world.ir_light) <= 10.0 {
        return Some(format!(
            "IR light at ({:.1}, {:.1}) cm",
            hv.world.ir_light.x, hv.world.ir_light.y
        ));
    }
    None
}
