//! The design lab panel: the robot with a handle on every enabled sensor (drag a knob to
//! turn the sensor, drag a light cone's tip to set its range in 14 cm steps), the sensor
//! and rule table (switch sensors, angles, ranges, gaits), the 212 bits, the fresh trials'
//! success rate and mean fitness, Save / Load and "Evolve from this design".
//!
//! It edits its own state ([`Lab`]) only; the fresh trials are the lab worker's
//! ([`crate::app::lab`]), asked for by the studio after the layout.

use egui::{Color32, Pos2, RichText, Sense, Stroke, Ui, Vec2};

use super::genome::bits_ui;
use crate::app::action::Action;
use crate::app::lab::{angle_of, range_code_of, Handle, Lab, LabEdit, MAX_RANGE_CODE, MAX_TRIALS};
use crate::app::view::color32_of;
use crate::render::theme;
use crate::sim::sensor::{mount, sensor_label, SensorKind, DEFAULT_RULE, SLOT_COUNT};
use crate::sim::{Design, World};

/// What the lab panel reads.
pub struct LabInputs<'a> {
    /// The world the design is tried in (sensor hardware, gait names, base size).
    pub world: &'a World,
    /// Dark theme.
    pub dark: bool,
    /// Whether Save writes the file or downloads it (the page), and Load reads the named
    /// file or opens the file picker.
    pub files: crate::app::files::Mode,
}

/// The robot canvas's mapping: robot frame (+x forward, +y right, units) to screen.
/// The body and the feelers are drawn to one scale; light cones to the range rings' scale
/// (a cone's tip is `range` from its mount on that scale), so that a 434 cm cone and a
/// 30 cm body both fit and can be grabbed.
#[derive(Clone, Copy, Debug)]
pub struct RobotCanvas {
    /// Centre of the robot on screen.
    pub center: Pos2,
    /// Points per unit of the body and the feelers.
    pub body_scale: f32,
    /// Points per unit of light ranges.
    pub range_scale: f32,
}

impl RobotCanvas {
    /// The canvas of a square `rect` for a base of side `base` and ranges up to `max_range`.
    pub fn new(rect: egui::Rect, base: f64, max_range: f64) -> Self {
        let half = rect.width().min(rect.height()) * 0.5;
        let body_half = half * 0.16;
        Self {
            center: rect.center(),
            body_scale: body_half / (base as f32 * 0.5),
            range_scale: (half - body_half - 10.0) / max_range.max(1.0) as f32,
        }
    }

    /// A robot-frame point at body scale on screen.
    pub fn body(&self, p: glam::DVec2) -> Pos2 {
        self.center + Vec2::new(p.y as f32, -p.x as f32) * self.body_scale
    }

    /// The screen direction of a sensor angle (degrees clockwise from forward).
    pub fn dir(angle_deg: f64) -> Vec2 {
        let a = angle_deg.to_radians() as f32;
        Vec2::new(a.sin(), -a.cos())
    }

    /// The robot-frame direction (forward, right) of a screen vector.
    pub fn frame_of(v: Vec2) -> (f64, f64) {
        (-v.y as f64, v.x as f64)
    }
}

/// Where a sensor's handles are on the canvas.
#[derive(Clone, Copy, Debug)]
pub struct SensorHandles {
    /// The mount point.
    pub mount: Pos2,
    /// The angle knob (a feeler's tip).
    pub knob: Pos2,
    /// A light cone's tip (None for a feeler).
    pub tip: Option<Pos2>,
}

/// The handles of `slot` of `design` on canvas `cv`.
pub fn handles(cv: &RobotCanvas, world: &World, design: &Design, slot: usize) -> SensorHandles {
    let g = design.sensors[slot];
    let m = cv.body(mount(slot, world.robot.base_size));
    let d = RobotCanvas::dir(g.angle_deg as f64);
    match SensorKind::of_slot(slot) {
        SensorKind::Tactile => SensorHandles {
            mount: m,
            knob: m + d * (world.sensors.tactile_length as f32 * cv.body_scale),
            tip: None,
        },
        _ => SensorHandles {
            mount: m,
            knob: m + d * (world.robot.base_size as f32 * 0.5 * cv.body_scale),
            tip: Some(m + d * (design.range(slot, &world.sensors) as f32 * cv.range_scale)),
        },
    }
}

/// The button that opens or closes the design lab (a button that says what it does: a
/// toggle read as a heading); it asks for [`Action::OpenLab`].
pub fn open_button(ui: &mut Ui, open: bool, out: &mut Vec<Action>) {
    let label = if open {
        "Close the design lab"
    } else {
        "Open the design lab"
    };
    if ui
        .button(label)
        .on_hover_text(
            "edit a design by hand and see its paths in fresh trials; it \
                 opens on the design on show",
        )
        .clicked()
    {
        out.push(Action::OpenLab(!open));
    }
}

/// Draws the lab.
pub fn ui(ui: &mut Ui, lab: &mut Lab, inputs: &LabInputs, out: &mut Vec<Action>) {
    let world = inputs.world;
    // First, where it is seen: the design the view showed before the lab opened.
    let take = lab.outside.as_ref().map(|s| s.chromosome);
    if ui
        .add_enabled(take.is_some(), egui::Button::new("Take the shown design"))
        .on_hover_text(
            "edit the design the view showed before the lab opened (the lab opens on it)",
        )
        .clicked()
    {
        if let Some(c) = take {
            lab.chromosome = c;
        }
    }
    ui.label(status_text(lab));
    if let Some(e) = &lab.error {
        ui.colored_label(ui.visuals().error_fg_color, e);
    }
    robot_ui(ui, lab, inputs);
    ui.label(
        RichText::new(
            "drag a knob to turn a sensor, a cone's tip to set its range (14 cm steps); body \
             and feelers to one scale, cones to the rings' (every 70 cm)",
        )
        .small(),
    );
    egui::ScrollArea::horizontal()
        .id_salt("lab-table-scroll")
        .show(ui, |ui| table_ui(ui, lab, world));
    ui.add_space(4.0);
    ui.strong("Chromosome (212 bits)");
    egui::ScrollArea::horizontal()
        .id_salt("lab-bits-scroll")
        .show(ui, |ui| bits_ui(ui, lab.picked, &lab.chromosome));
    ui.horizontal(|ui| {
        let l = ui.label("Fresh trials");
        ui.add(egui::DragValue::new(&mut lab.trials).range(1..=MAX_TRIALS))
            .labelled_by(l.id)
            .on_hover_text(
                "how many fresh trials to run: trial k is trial k of `hexevo evaluate` \
                 (the configuration's evaluation seed)",
            );
    });
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Evolve from this design")
            .on_hover_text(
                "start a new run with the Experiment panel's settings whose generation 0 \
                 holds this design at index 0 beside random individuals (recorded in the \
                 run's config.toml as ga.initial_design)",
            )
            .clicked()
        {
            out.push(Action::EvolveFromDesign(lab.chromosome));
        }
    });
    ui.horizontal_wrapped(|ui| {
        let page = inputs.files == crate::app::files::Mode::Downloads;
        let l = ui.label(if page { "File name" } else { "File" });
        ui.add(egui::TextEdit::singleline(&mut lab.path_field).desired_width(150.0))
            .labelled_by(l.id)
            .on_hover_text(
                "a .json file is written as best.json is (the `decode --json` shape); any \
                 other name gets the 212 bits, as best.txt. Load reads either, or a TOML \
                 design file of `hexevo encode`",
            );
        let path = std::path::PathBuf::from(lab.path_field.trim());
        let named = !lab.path_field.trim().is_empty();
        let (save, load) = if page {
            ("Download design", "Load design…")
        } else {
            ("Save design", "Load design")
        };
        if ui
            .add_enabled(named, egui::Button::new(save))
            .on_hover_text(if page {
                "download the design under the file name (your browser's downloads)"
            } else {
                "write the design to the file"
            })
            .clicked()
        {
            out.push(Action::SaveDesign(path.clone()));
        }
        // In the page Load opens the file picker: no name needed.
        if ui
            .add_enabled(named || page, egui::Button::new(load))
            .on_hover_text(if page {
                "choose a design file on this computer"
            } else {
                "read the design from the file"
            })
            .clicked()
        {
            out.push(Action::LoadDesign(path));
        }
    });
}

/// `success N of M fresh trials (P%), mean fitness F`, with what is being computed.
pub fn status_text(lab: &Lab) -> String {
    match &lab.result {
        Some(r) => {
            let e = &r.evaluation;
            format!(
                "success {} of {} fresh trials ({:.0}%), mean fitness {:.1}{}",
                e.successes,
                e.trials,
                100.0 * e.success_rate,
                e.mean_fitness,
                if lab.is_current() { "" } else { " (updating)" }
            )
        }
        None => "running the fresh trials...".into(),
    }
}

fn sensor_color(slot: usize, dark: bool) -> Color32 {
    let st = theme::style_for(dark);
    color32_of(match SensorKind::of_slot(slot) {
        SensorKind::Tactile => st.tactile,
        SensorKind::Ir => st.ir_sensor,
        SensorKind::Uv => st.uv_sensor,
    })
}

/// The robot canvas with its handles.
fn robot_ui(ui: &mut Ui, lab: &mut Lab, inputs: &LabInputs) {
    let world = inputs.world;
    let side = ui.available_width().clamp(160.0, 340.0);
    let (rect, resp) = ui.allocate_exact_size(egui::vec2(side, side), Sense::click_and_drag());
    let max_range = world.sensors.range_step * MAX_RANGE_CODE as f64;
    let cv = RobotCanvas::new(rect, world.robot.base_size, max_range);

    // Input first, so the frame draws the edited design.
    lab.canvas_rect = Some(rect);
    let hover_handle = robot_input(ui, &resp, &cv, lab, world);
    if hover_handle.is_some() || lab.drag.is_some() {
        ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
    }

    let design = lab.chromosome.decode();
    let canvas = RobotPicture {
        cv: &cv,
        world,
        design: &design,
        picked: lab.picked,
        dark: inputs.dark,
        text: ui.visuals().weak_text_color(),
    };
    canvas.draw(&ui.painter_at(rect), rect);
    if let Some((slot, kind)) = lab.drag.or(hover_handle) {
        let g = design.sensors[slot];
        resp.on_hover_text(match kind {
            Handle::Angle => format!("{}: angle {}°", sensor_label(slot), g.angle_deg),
            Handle::Range => format!(
                "{}: range {:.0} cm (gene {})",
                sensor_label(slot),
                design.range(slot, &world.sensors),
                g.range_code
            ),
        });
    }
}

/// The handle of an enabled sensor of `design` within reach of `p` on the canvas (the
/// picked slot's are easier to grab), if any.
fn near_handle(
    cv: &RobotCanvas,
    world: &World,
    picked: Option<usize>,
    design: &Design,
    p: Pos2,
) -> Option<(usize, Handle)> {
    let mut best: Option<(f32, usize, Handle)> = None;
    for slot in 0..SLOT_COUNT {
        if !design.sensors[slot].enabled {
            continue;
        }
        let h = handles(cv, world, design, slot);
        let bonus = if picked == Some(slot) { 3.0 } else { 0.0 };
        for (q, kind) in [(Some(h.knob), Handle::Angle), (h.tip, Handle::Range)] {
            let Some(q) = q else { continue };
            let d = q.distance(p) - bonus;
            if d < 12.0 && best.is_none_or(|b| d < b.0) {
                best = Some((d, slot, kind));
            }
        }
    }
    best.map(|b| (b.1, b.2))
}

/// The robot canvas's pointer: a press grabs a handle (and picks its sensor), a drag turns
/// the sensor or sets its range, a click picks. Returns the handle under the pointer.
fn robot_input(
    ui: &Ui,
    resp: &egui::Response,
    cv: &RobotCanvas,
    lab: &mut Lab,
    world: &World,
) -> Option<(usize, Handle)> {
    let design = lab.chromosome.decode();
    if resp.drag_started() {
        // Where the press began: the drag is detected only after the pointer has moved.
        let origin = ui.input(|i| i.pointer.press_origin());
        if let Some(p) = origin.or(resp.interact_pointer_pos()) {
            lab.drag = near_handle(cv, world, lab.picked, &design, p);
            if let Some((slot, _)) = lab.drag {
                lab.picked = Some(slot);
            }
        }
    }
    if resp.clicked() {
        lab.picked = resp
            .interact_pointer_pos()
            .and_then(|p| near_handle(cv, world, lab.picked, &design, p))
            .map(|h| h.0);
    }
    if let (Some((slot, kind)), Some(p)) = (lab.drag, resp.interact_pointer_pos()) {
        if resp.dragged() {
            let m = cv.body(mount(slot, world.robot.base_size));
            let v = p - m;
            match kind {
                Handle::Angle if v.length() > 2.0 => {
                    let (f, r) = RobotCanvas::frame_of(v);
                    lab.edit(LabEdit::Angle(slot, angle_of(f, r)));
                }
                Handle::Range => {
                    // The distance along the sensor's own direction: the tip moves on its
                    // axis (the knob turns it).
                    let d = RobotCanvas::dir(design.sensors[slot].angle_deg as f64);
                    let along = v.dot(d).max(0.0) / cv.range_scale;
                    lab.edit(LabEdit::Range(
                        slot,
                        range_code_of(along as f64, world.sensors.range_step),
                    ));
                }
                _ => {}
            }
        }
    }
    if resp.drag_stopped() {
        lab.drag = None;
    }
    resp.hover_pos()
        .and_then(|p| near_handle(cv, world, lab.picked, &design, p))
}

/// The robot seen from above, its sensors and their handles, as the lab draws it.
struct RobotPicture<'a> {
    cv: &'a RobotCanvas,
    world: &'a World,
    design: &'a Design,
    picked: Option<usize>,
    dark: bool,
    /// The range rings' labels' colour.
    text: Color32,
}

impl RobotPicture<'_> {
    fn draw(&self, painter: &egui::Painter, rect: egui::Rect) {
        let (cv, world, dark) = (self.cv, self.world, self.dark);
        let st = theme::style_for(dark);
        let floor = theme::floor_for(dark, 10.0);
        painter.rect_filled(rect, 4.0, color32_of(floor.color));
        let ring = color32_of(floor.grid_color);
        let body_half = world.robot.base_size as f32 * 0.5 * cv.body_scale;
        let step = world.sensors.range_step as f32;
        for k in 1..=6 {
            let r = body_half + (5 * k) as f32 * step * cv.range_scale;
            painter.circle_stroke(cv.center, r, Stroke::new(1.0, ring));
            if k % 2 == 0 {
                painter.text(
                    cv.center + Vec2::new(3.0, -r - 1.0),
                    egui::Align2::LEFT_BOTTOM,
                    format!("{:.0} cm", 5.0 * k as f32 * step),
                    egui::FontId::proportional(10.0),
                    self.text,
                );
            }
        }
        // Light cones first (under the body), then the body, then feelers and knobs.
        self.draw_cones(painter);
        let body = egui::Rect::from_center_size(cv.center, Vec2::splat(2.0 * body_half));
        painter.rect_filled(body, 2.0, color32_of(st.robot_fill));
        painter.rect_stroke(
            body,
            2.0,
            Stroke::new(1.5, color32_of(st.robot_stroke)),
            egui::StrokeKind::Middle,
        );
        // Forward is up: a notch at the front edge.
        painter.line_segment(
            [
                cv.center + Vec2::new(0.0, -body_half * 0.4),
                cv.center + Vec2::new(0.0, -body_half),
            ],
            Stroke::new(2.0, color32_of(st.robot_stroke)),
        );
        self.draw_handles(painter);
    }

    /// The light sensors' cones.
    fn draw_cones(&self, painter: &egui::Painter) {
        let (cv, world, design) = (self.cv, self.world, self.design);
        for slot in 4..SLOT_COUNT {
            let g = design.sensors[slot];
            if !g.enabled {
                continue;
            }
            let h = handles(cv, world, design, slot);
            let c = sensor_color(slot, self.dark);
            let len = design.range(slot, &world.sensors) as f32 * cv.range_scale;
            let half = (world.sensors.light_spread_deg * 0.5) as f32;
            let a = g.angle_deg as f32;
            let mut pts = vec![h.mount];
            for i in 0..=16 {
                let t = a - half + 2.0 * half * i as f32 / 16.0;
                pts.push(h.mount + RobotCanvas::dir(t as f64) * len);
            }
            painter.add(egui::Shape::convex_polygon(
                pts,
                c.gamma_multiply(0.22),
                Stroke::new(1.0, c.gamma_multiply(0.8)),
            ));
        }
    }

    /// Each sensor's mount, and an enabled one's feeler or axis with its knob and tip.
    fn draw_handles(&self, painter: &egui::Painter) {
        let (cv, world, design, dark) = (self.cv, self.world, self.design, self.dark);
        let st = theme::style_for(dark);
        let hl = color32_of(theme::highlight(dark));
        for slot in 0..SLOT_COUNT {
            let g = design.sensors[slot];
            let h = handles(cv, world, design, slot);
            let c = sensor_color(slot, dark);
            if !g.enabled {
                painter.circle_stroke(h.mount, 2.5, Stroke::new(1.0, c.gamma_multiply(0.6)));
                continue;
            }
            let picked = self.picked == Some(slot);
            let w = if picked { 3.0 } else { 2.0 };
            painter.line_segment([h.mount, h.knob], Stroke::new(w, c));
            let ring_c = if picked {
                hl
            } else {
                color32_of(st.robot_stroke)
            };
            painter.circle(h.knob, 5.0, c, Stroke::new(1.5, ring_c));
            if let Some(t) = h.tip {
                painter.circle(t, 4.5, c.gamma_multiply(0.9), Stroke::new(1.5, ring_c));
            }
        }
    }
}

/// The sensor and rule table: on, angle, range and gait of every slot, and the default
/// rule's gait.
fn table_ui(ui: &mut Ui, lab: &mut Lab, world: &World) {
    let design = lab.chromosome.decode();
    let step = world.sensors.range_step;
    let mut edits = Vec::new();
    egui::Grid::new("lab-grid")
        .striped(true)
        .num_columns(4)
        .spacing([8.0, 3.0])
        .show(ui, |ui| {
            ui.strong("sensor")
                .on_hover_text("switch a sensor on or off");
            ui.strong("angle (°)")
                .on_hover_text("degrees clockwise from forward (90 = right)");
            ui.strong("range (cm)")
                .on_hover_text("a light sensor's range: 14 cm x the gene 0..31 (0 never detects)");
            ui.strong("gait (rule)")
                .on_hover_text("the gait this sensor's rule walks when it fires");
            ui.end_row();
            for slot in 0..SLOT_COUNT {
                let g = design.sensors[slot];
                let mut on = g.enabled;
                let mut text = RichText::new(sensor_label(slot));
                if lab.picked == Some(slot) {
                    text = text.strong();
                }
                if ui
                    .checkbox(&mut on, text)
                    .on_hover_text("switch this sensor on or off (its enable bit)")
                    .changed()
                {
                    edits.push(LabEdit::Enable(slot, on));
                }
                let mut a = g.angle_deg;
                if ui
                    .add(
                        egui::DragValue::new(&mut a)
                            .range(0..=359)
                            .speed(1.0)
                            .suffix("°"),
                    )
                    .on_hover_text(format!("{}: angle", sensor_label(slot)))
                    .changed()
                {
                    edits.push(LabEdit::Angle(slot, a));
                }
                if SensorKind::of_slot(slot) == SensorKind::Tactile {
                    ui.label(format!("{:.0}", world.sensors.tactile_length))
                        .on_hover_text("a feeler's length is fixed");
                } else {
                    let mut v = g.range_code;
                    if ui
                        .add(
                            egui::DragValue::new(&mut v)
                                .range(0..=MAX_RANGE_CODE)
                                .speed(0.1)
                                .custom_formatter(move |v, _| format!("{:.0}", v * step))
                                .custom_parser(move |s| {
                                    let cm: f64 =
                                        s.trim().trim_end_matches("cm").trim().parse().ok()?;
                                    Some(range_code_of(cm, step) as f64)
                                }),
                        )
                        .on_hover_text(format!(
                            "{}: range, in steps of {step:.0} cm",
                            sensor_label(slot)
                        ))
                        .changed()
                    {
                        edits.push(LabEdit::Range(slot, v));
                    }
                }
                gait_combo(ui, world, slot, g.gait, &mut edits);
                ui.end_row();
            }
            ui.label("default rule");
            ui.label("-");
            ui.label("-");
            gait_combo(
                ui,
                world,
                DEFAULT_RULE as usize,
                design.default_gait,
                &mut edits,
            );
            ui.end_row();
        });
    for e in edits {
        lab.edit(e);
    }
}

fn gait_combo(ui: &mut Ui, world: &World, rule: usize, current: u8, edits: &mut Vec<LabEdit>) {
    egui::ComboBox::from_id_salt(("lab-gait", rule))
        .selected_text(world.gaits.name(current))
        .width(110.0)
        .show_ui(ui, |ui| {
            for g in 0..world.gaits.gaits.len() as u8 {
                if ui
                    .selectable_label(g == current, world.gaits.name(g))
                    .clicked()
                    && g != current
                {
                    edits.push(LabEdit::Gait(rule, g));
                }
            }
        })
        .response
        .on_hover_text(if rule == DEFAULT_RULE as usize {
            "the default rule's gait: walked when no enabled sensor detects".to_string()
        } else {
            format!("the gait of rule {rule} ({})", sensor_label(rule))
        });
}
