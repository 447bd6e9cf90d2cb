//! The genome inspector: the 12 sensors (and rules) as a table, the default gait and the
//! 212 bits coloured by field. Selecting a row highlights that sensor in the view.

use egui::{Color32, RichText, Ui};

use super::swatch_ui;
use crate::app::action::Action;
use crate::app::replay::Shown;
use crate::app::view;
use crate::ga::chromosome::{fields, FieldKind};
use crate::ga::{Chromosome, BITS};
use crate::render::theme;
use crate::sim::sensor::{mount_name, SensorKind, DEFAULT_RULE};
use crate::sim::trial::Frame;
use crate::sim::{World, SLOT_COUNT};

/// What the genome inspector draws from.
pub struct GenomeInputs<'a> {
    /// The design on show, if any.
    pub shown: Option<&'a Shown>,
    /// The replay's frame of it (the rule that fired is highlighted).
    pub frame: Option<&'a Frame>,
    /// The world on show (its gaits and sensor lengths).
    pub world: &'a World,
    /// Dark theme.
    pub dark: bool,
    /// The sensor slot selected (highlighted in the view).
    pub selected_slot: Option<usize>,
}

/// Draws the inspector (read-only; selecting a row asks for [`Action::SelectSlot`]).
pub fn ui(ui: &mut Ui, s: &GenomeInputs, out: &mut Vec<Action>) {
    ui.strong("Genome inspector");
    let Some(shown) = s.shown.cloned() else {
        ui.label("No design yet: start the evolution or open a run.");
        return;
    };
    ui.label(format!(
        "{}{}",
        shown.label,
        shown
            .fitness
            .map_or(String::new(), |f| format!(", fitness {f:.1}"))
    ));
    let frame = s.frame.cloned();
    let hl = view::color32_of(theme::highlight(s.dark));
    // Wider than the panel at a high zoom: scroll sideways. (Content wider than a right
    // panel would otherwise shrink the panel itself.)
    egui::ScrollArea::horizontal()
        .id_salt("genome-scroll")
        .show(ui, |ui| {
            genome_grid_ui(ui, s, &shown, frame.as_ref(), hl, out)
        });
    ui.label(format!(
        "{} sensors on, {} rules used",
        shown.design.sensors_on(),
        shown.design.rules_used()
    ));
    ui.horizontal_wrapped(|ui| {
        swatch_ui(ui, hl);
        ui.label(RichText::new(GENOME_LEGEND).small());
    });
    ui.add_space(6.0);
    ui.strong("Chromosome (212 bits)");
    egui::ScrollArea::horizontal()
        .id_salt("bits-scroll")
        .show(ui, |ui| bits_ui(ui, s.selected_slot, &shown.chromosome));
}

fn genome_grid_ui(
    ui: &mut Ui,
    s: &GenomeInputs,
    shown: &Shown,
    frame: Option<&Frame>,
    hl: Color32,
    out: &mut Vec<Action>,
) {
    let fired = frame.and_then(|f| f.rule);
    let world = s.world;
    let gaits = &world.gaits;
    // Sideways scrolling where the panel is narrower than the grid (a small screen).
    egui::ScrollArea::horizontal()
        .id_salt("genome-grid-scroll")
        .show(ui, |ui| {
            egui::Grid::new("genome-grid")
                .striped(true)
                .num_columns(7)
                .spacing([8.0, 3.0])
                .show(ui, |ui| {
                    for (h, tip) in GENOME_COLUMNS {
                        ui.strong(h).on_hover_text(tip);
                    }
                    ui.end_row();
                    for slot in 0..SLOT_COUNT {
                        let g = shown.design.sensors[slot];
                        let kind = SensorKind::of_slot(slot);
                        let selected = s.selected_slot == Some(slot);
                        let detecting = frame.is_some_and(|f| f.detections[slot]);
                        let is_fired = fired == Some(slot as u8);
                        let mut num = RichText::new(format!("{slot}"));
                        if detecting {
                            num = num.color(hl).strong();
                        }
                        if ui
                            .selectable_label(selected, num)
                            .on_hover_text("select: highlight this sensor in the view")
                            .clicked()
                        {
                            out.push(Action::SelectSlot(if selected { None } else { Some(slot) }));
                        }
                        ui.label(kind.name());
                        ui.label(mount_name(slot));
                        ui.label(if g.enabled { "on" } else { "off" });
                        ui.label(format!("{}°", g.angle_deg));
                        ui.label(match kind {
                            SensorKind::Tactile => format!("{:.0}", world.sensors.tactile_length),
                            _ => format!("{:.0}", shown.design.range(slot, &world.sensors)),
                        });
                        let mut gait = RichText::new(gaits.name(g.gait));
                        if is_fired {
                            gait = gait.color(hl).strong();
                        } else if !g.enabled {
                            gait = gait.weak();
                        }
                        ui.label(gait);
                        ui.end_row();
                    }
                    ui.label("12");
                    ui.label("default");
                    ui.label("-");
                    ui.label("-");
                    ui.label("-");
                    ui.label("-");
                    let mut gait = RichText::new(gaits.name(shown.design.default_gait));
                    if fired == Some(DEFAULT_RULE) {
                        gait = gait.color(hl).strong();
                    }
                    ui.label(gait);
                    ui.end_row();
                });
        });
}

/// The 212 bits of `c` coloured by field (the fields of slot `sel` outlined), with a
/// tooltip naming the hovered bit's field.
pub fn bits_ui(ui: &mut Ui, sel: Option<usize>, c: &Chromosome) {
    let cols = 32usize;
    let cell = (ui.available_width() / cols as f32).clamp(4.0, 12.0);
    let rows = BITS.div_ceil(cols);
    let (rect, resp) = ui.allocate_exact_size(
        egui::vec2(cell * cols as f32, cell * rows as f32),
        egui::Sense::hover(),
    );
    let painter = ui.painter_at(rect);
    let field_color = |k: FieldKind| {
        view::color32_of(match k {
            FieldKind::Enable => theme::BITS_ENABLE,
            FieldKind::Angle(_) => theme::BITS_ANGLE,
            FieldKind::Range(_) => theme::BITS_RANGE,
            FieldKind::Gait(_) => theme::BITS_GAIT,
        })
    };
    let mut hovered = None;
    for f in fields() {
        let base = field_color(f.kind);
        let in_sel = match (f.kind, sel) {
            (FieldKind::Angle(s) | FieldKind::Range(s) | FieldKind::Gait(s), Some(x)) => s == x,
            _ => false,
        };
        for p in f.from..f.to {
            let (r, col) = (p / cols, p % cols);
            let cr = egui::Rect::from_min_size(
                rect.min + egui::vec2(col as f32 * cell, r as f32 * cell),
                egui::vec2(cell - 1.0, cell - 1.0),
            );
            let on = c.bit(p);
            let fill = if on { base } else { base.gamma_multiply(0.28) };
            painter.rect_filled(cr, 1.0, fill);
            if in_sel || (f.kind == FieldKind::Enable && sel == Some(p)) {
                painter.rect_stroke(
                    cr,
                    1.0,
                    egui::Stroke::new(1.5, ui.visuals().strong_text_color()),
                    egui::StrokeKind::Inside,
                );
            }
            if resp.hovered() && resp.hover_pos().is_some_and(|h| cr.contains(h)) {
                hovered = Some((p, *f, on));
            }
        }
    }
    if let Some((p, f, on)) = hovered {
        resp.on_hover_text(format!(
            "bit {p} = {}: {} [{}, {})",
            on as u8,
            match f.kind {
                FieldKind::Enable => "enable bits".to_string(),
                FieldKind::Angle(s) => format!("angle of sensor {s}"),
                FieldKind::Range(s) => format!("range of sensor {s}"),
                FieldKind::Gait(r) => format!("gait of rule {r}"),
            },
            f.from,
            f.to
        ));
    }
    ui.horizontal_wrapped(|ui| {
        for (name, k) in [
            ("enable", FieldKind::Enable),
            ("angle", FieldKind::Angle(0)),
            ("range", FieldKind::Range(0)),
            ("gait", FieldKind::Gait(0)),
        ] {
            swatch_ui(ui, field_color(k));
            ui.label(name);
        }
    });
}
/// The genome inspector's columns and what each means.
pub const GENOME_COLUMNS: [(&str, &str); 7] = [
    (
        "#",
        "sensor slot (= its rule number); highlighted while that sensor detects",
    ),
    ("kind", "tactile feeler, IR or UV light sensor"),
    ("mount", "where on the body the sensor sits"),
    ("on", "whether the sensor is enabled"),
    (
        "angle (\u{b0})",
        "mount angle in the robot frame, degrees: 0 = forward, growing clockwise (90 = to \
     the robot's right, 270 = to its left)",
    ),
    (
        "range (cm)",
        "feeler length, or a light sensor's range gene x 14 cm (before trial noise)",
    ),
    (
        "gait (rule)",
        "the gait this sensor's rule walks when it fires; highlighted: the rule that fired \
     at the replay step",
    ),
];

/// The genome inspector's legend for its highlights and units.
pub const GENOME_LEGEND: &str = "highlighted # = that sensor detects at the replay step; \
highlighted gait = the rule that fired (row 12: the default rule). Angles: robot frame, \
degrees, 0 = forward, clockwise (90 = right). Ranges in cm.";
