//! The generation view ("the GA, visible"): the population before as a grid coloured by
//! fitness, the roulette wheel with the two draws that picked a child's parents, the
//! child's crossover cut in each of the 34 fields on the parents' bit rows, its mutated
//! bits, and the elite carried over. Everything shown is the run's own breeding, traced
//! ([`crate::ga::Problem::breed_traced`]) on a background thread.

use egui::{Color32, Context, Pos2, Rect, Sense, Stroke, Ui};

use crate::app::action::Action;
use crate::app::view::color32_of;
use crate::app::workbench::{GenerationTrace, Workbench};
use crate::ga::chromosome::fields;
use crate::ga::{ChildTrace, Chromosome, BITS};
use crate::render::theme;

/// Draws the window while it is open: `shown_generation` is the generation of the shown
/// design (the one traced).
pub fn window(
    ctx: &Context,
    bench: &mut Workbench,
    shown_generation: Option<u32>,
    out: &mut Vec<Action>,
) {
    let mut open = bench.generation_open;
    egui::Window::new("Generation view")
        .open(&mut open)
        .default_size([720.0, 560.0])
        // The words, the grid, the wheel and the bit rows may not fit: they scroll.
        .max_height(ctx.content_rect().height() - 60.0)
        .vscroll(true)
        .default_pos([790.0, 40.0])
        .show(ctx, |ui| {
            let busy = bench.trace_job.is_some();
            ui.label(
                "How the generation on show was bred from the one before: which parents \
                 selection picked, which bits crossover took from each, which bits mutation \
                 flipped, from the run's own draws. Pick a generation with the fitness plot.",
            );
            ui.horizontal(|ui| {
                let g = shown_generation.filter(|&g| g > 0);
                let label = match g {
                    Some(g) => format!("Trace generation {g}"),
                    None => "Trace generation".to_string(),
                };
                if ui
                    .add_enabled(g.is_some() && !busy, egui::Button::new(label))
                    .on_hover_text(
                        "how the shown design's generation was bred from the one before: \
                         the run's own draws (evolved again from the nearest generation the \
                         run kept, on a background thread)",
                    )
                    .clicked()
                {
                    if let Some(g) = g {
                        out.push(Action::TraceGeneration(g));
                    }
                }
                if busy {
                    // No spinner: it repaints every frame, which a CPU renderer pays for
                    // with the trace's cores.
                    ui.label(
                        "tracing: the run is evolved again from the nearest generation it \
                         kept (every 16th; from generation 0 for a run opened from disk, once)",
                    );
                }
            });
            if let Some(t) = &bench.trace {
                let n = t.prev.population.len();
                ui.add(
                    egui::DragValue::new(&mut bench.child)
                        .range(1..=n.saturating_sub(1).max(1))
                        .prefix("child #"),
                )
                .on_hover_text("the child of the new generation shown (0 is the elite)");
                trace_ui(ui, t, bench.child);
            }
        });
    bench.generation_open = open;
}

/// The texts of the view for child `k`: what selection, crossover and mutation did, in
/// plain words (the numbers are the run's own: `hexevo trace` prints them raw).
pub fn trace_lines(t: &GenerationTrace, k: usize) -> Vec<String> {
    let tr = &t.trace;
    let n = t.prev.population.len();
    let fit = |i: usize| t.prev.evaluations[i].fitness;
    // An individual's slice of the wheel: its share of the total (negative fitness: none).
    let share = |i: usize| {
        if tr.wheel_total > 0.0 {
            100.0 * fit(i).max(0.0) / tr.wheel_total
        } else {
            100.0 / n.max(1) as f64
        }
    };
    let mut v = vec![format!(
        "Generation {} was bred from generation {} ({n} individuals). Its best, #{} \
         (fitness {:.1}), is copied unchanged as #0 (the elite); every other child is bred \
         from two parents as follows.",
        tr.generation,
        tr.generation - 1,
        tr.elite,
        fit(tr.elite),
    )];
    if let Some(c) = tr.children.iter().find(|c| c.child == k) {
        let [a, b] = c.parents;
        v.push(format!(
            "Selection: a roulette wheel on which each individual's slice is its share of the \
             generation's total fitness (the fitter, the larger) was spun twice. It stopped \
             {:.0}% and {:.0}% of the way round, on #{a} (fitness {:.1}, {:.2}% of the wheel) \
             and #{b} (fitness {:.1}, {:.2}%): the child's parents.",
            100.0 * c.draws[0],
            100.0 * c.draws[1],
            fit(a),
            share(a),
            fit(b),
            share(b),
        ));
        let from_a: usize = c.cuts.iter().sum();
        v.push(format!(
            "Crossover: in each of the 34 fields (a sensor's switch, angle and range, a \
             rule's gait) the child took #{a}'s bits before a cut and #{b}'s from it: \
             {from_a} of its {BITS} bits are #{a}'s, {} are #{b}'s.",
            BITS - from_a
        ));
        let flips: Vec<String> = c.mutated.iter().map(usize::to_string).collect();
        let rates = format!(
            "each bit then flips with a small chance ({} for a gait bit, {} for any other)",
            tr.gait_rate, tr.other_rate
        );
        v.push(if flips.is_empty() {
            format!("Mutation: {rates}; none flipped in this child.")
        } else {
            format!(
                "Mutation: {rates}; in this child bit{} {} flipped.",
                if flips.len() == 1 { "" } else { "s" },
                flips.join(", ")
            )
        });
    }
    v
}

fn trace_ui(ui: &mut Ui, t: &GenerationTrace, k: usize) {
    for line in trace_lines(t, k) {
        ui.label(line);
    }
    let Some(c) = t.trace.children.iter().find(|c| c.child == k) else {
        return;
    };
    ui.horizontal(|ui| {
        ui.vertical(|ui| {
            ui.label(format!("generation {}, by fitness", t.trace.generation - 1));
            population_grid(ui, t, c);
            colour_scale(ui, max_fitness(t));
        });
        ui.vertical(|ui| {
            ui.label("the wheel: each slice one individual's share");
            wheel(ui, t, c);
        });
    });
    bit_rows(ui, t, c);
    ui.horizontal_wrapped(|ui| {
        for (c, what) in [
            (theme::PARENT_A, "first parent (before each cut)"),
            (theme::PARENT_B, "second parent (from each cut)"),
            (theme::MUTATED, "mutated bit"),
            (theme::ELITE, "elite"),
        ] {
            super::swatch_ui(ui, color32_of(c));
            ui.label(what);
        }
    });
}

/// The grid's colour scale: fitness 0 to the generation's best.
fn colour_scale(ui: &mut Ui, max: f64) {
    ui.horizontal(|ui| {
        ui.label("0");
        let (rect, _) = ui.allocate_exact_size(egui::vec2(120.0, 10.0), Sense::hover());
        let p = ui.painter_at(rect);
        let steps = 24;
        for s in 0..steps {
            let x0 = rect.min.x + rect.width() * s as f32 / steps as f32;
            let x1 = rect.min.x + rect.width() * (s + 1) as f32 / steps as f32;
            p.rect_filled(
                Rect::from_min_max(Pos2::new(x0, rect.min.y), Pos2::new(x1, rect.max.y)),
                0.0,
                heat((s as f64 + 0.5) / steps as f64),
            );
        }
        ui.label(format!("{max:.0} fitness"));
    });
}

fn heat(t: f64) -> Color32 {
    let [r, g, b] = theme::study_heat_rgb(t.clamp(0.0, 1.0));
    Color32::from_rgb(r, g, b)
}

fn max_fitness(t: &GenerationTrace) -> f64 {
    t.prev
        .evaluations
        .iter()
        .map(|e| e.fitness)
        .fold(0.0, f64::max)
        .max(1e-9)
}

/// The previous population, one cell per individual coloured by fitness; the elite and
/// the child's parents outlined.
fn population_grid(ui: &mut Ui, t: &GenerationTrace, c: &ChildTrace) {
    let n = t.prev.population.len();
    let cols = (n as f64).sqrt().ceil() as usize;
    let cell = 14.0;
    let size = egui::vec2(cols as f32 * cell, n.div_ceil(cols) as f32 * cell);
    let (rect, resp) = ui.allocate_exact_size(size, Sense::hover());
    let p = ui.painter_at(rect);
    let max = max_fitness(t);
    let at = |i: usize| {
        let min = rect.min + egui::vec2((i % cols) as f32 * cell, (i / cols) as f32 * cell);
        Rect::from_min_size(min, egui::vec2(cell - 2.0, cell - 2.0))
    };
    for (i, e) in t.prev.evaluations.iter().enumerate() {
        p.rect_filled(at(i), 2.0, heat(e.fitness / max));
    }
    for (i, col) in [
        (t.trace.elite, theme::ELITE),
        (c.parents[0], theme::PARENT_A),
        (c.parents[1], theme::PARENT_B),
    ] {
        p.rect_stroke(
            at(i).expand(if col == theme::ELITE { 3.0 } else { 1.0 }),
            2.0,
            Stroke::new(2.0, color32_of(col)),
            egui::StrokeKind::Outside,
        );
    }
    resp.on_hover_text(format!(
        "the {n} individuals of generation {}, coloured by fitness (max {max:.1})",
        t.trace.generation - 1
    ));
}

/// The roulette wheel over the previous population's fitness, with the two draws.
fn wheel(ui: &mut Ui, t: &GenerationTrace, c: &ChildTrace) {
    let r = 80.0;
    let (rect, resp) =
        ui.allocate_exact_size(egui::vec2(2.0 * r + 20.0, 2.0 * r + 20.0), Sense::hover());
    let p = ui.painter_at(rect);
    let o = rect.center();
    let fit: Vec<f64> = t
        .prev
        .evaluations
        .iter()
        .map(|e| e.fitness.max(0.0))
        .collect();
    let total: f64 = fit.iter().sum();
    let n = fit.len();
    let share = |i: usize| {
        if total > 0.0 {
            fit[i] / total
        } else {
            1.0 / n as f64
        }
    };
    let point = |u: f64, rad: f32| {
        let a = (u * std::f64::consts::TAU) as f32 - std::f32::consts::FRAC_PI_2;
        o + egui::vec2(a.cos(), a.sin()) * rad
    };
    let max = max_fitness(t);
    let mut start = 0.0;
    for (i, &f) in fit.iter().enumerate() {
        let end = start + share(i);
        let steps = ((end - start) * 120.0).ceil().max(1.0) as usize;
        let mut pts: Vec<Pos2> = vec![o];
        pts.extend((0..=steps).map(|s| point(start + (end - start) * s as f64 / steps as f64, r)));
        let col = if i == c.parents[0] {
            color32_of(theme::PARENT_A)
        } else if i == c.parents[1] {
            color32_of(theme::PARENT_B)
        } else {
            heat(f / max)
        };
        p.add(egui::Shape::convex_polygon(
            pts,
            col,
            Stroke::new(0.5, Color32::from_gray(60)),
        ));
        start = end;
    }
    for (d, col) in [(c.draws[0], theme::PARENT_A), (c.draws[1], theme::PARENT_B)] {
        p.line_segment([o, point(d, r + 8.0)], Stroke::new(2.5, color32_of(col)));
    }
    resp.on_hover_text(
        "the roulette wheel: each individual's slice is its share of the total fitness; \
         the two lines are the child's draws, which picked its parents",
    );
}

/// The two parents' bits and the child's, 53 a line: the parents' bits the child took in
/// their colour (the first parent's before each field's cut, the second's from it), the
/// others faint; the child's mutated bits in the mutation colour.
fn bit_rows(ui: &mut Ui, t: &GenerationTrace, c: &ChildTrace) {
    let [a, b] = c.parents.map(|i| t.prev.population[i]);
    let mut from_a = [false; BITS];
    for (f, &cut) in fields().iter().zip(&c.cuts) {
        for bit in from_a.iter_mut().skip(f.from).take(cut) {
            *bit = true;
        }
    }
    let field_start: Vec<usize> = fields().iter().map(|f| f.from).collect();
    let per_line = 53;
    // Readable type (9-point digits were too small to read).
    let (w, h) = (10.0, 14.0);
    let rows: [(&str, &Chromosome); 3] = [("A", &a), ("B", &b), ("child", &c.result)];
    let line_h = rows.len() as f32 * h + 6.0;
    let lines = BITS.div_ceil(per_line);
    let size = egui::vec2(44.0 + per_line as f32 * w, lines as f32 * line_h);
    let (rect, resp) = ui.allocate_exact_size(size, Sense::hover());
    let p = ui.painter_at(rect);
    let faint = Color32::from_gray(110);
    let font = egui::FontId::monospace(12.0);
    for (bit, &first) in from_a.iter().enumerate() {
        let (line, col) = (bit / per_line, bit % per_line);
        let x = rect.min.x + 44.0 + col as f32 * w;
        let y0 = rect.min.y + line as f32 * line_h;
        if field_start.contains(&bit) {
            p.line_segment(
                [
                    Pos2::new(x - 0.5, y0),
                    Pos2::new(x - 0.5, y0 + rows.len() as f32 * h),
                ],
                Stroke::new(1.0, faint),
            );
        }
        for (r, (name, ch)) in rows.iter().enumerate() {
            let y = y0 + r as f32 * h;
            if col == 0 {
                p.text(
                    Pos2::new(rect.min.x, y),
                    egui::Align2::LEFT_TOP,
                    *name,
                    font.clone(),
                    faint,
                );
            }
            let taken = match r {
                0 => first,
                1 => !first,
                _ => true,
            };
            let color = match r {
                2 if c.mutated.contains(&bit) => color32_of(theme::MUTATED),
                2 | 0 if first => color32_of(theme::PARENT_A),
                2 | 1 if !first => color32_of(theme::PARENT_B),
                _ => faint,
            };
            let color = if taken {
                color
            } else {
                color.gamma_multiply(0.5)
            };
            let txt = if ch.bit(bit) { "1" } else { "0" };
            p.text(
                Pos2::new(x + 1.0, y),
                egui::Align2::LEFT_TOP,
                txt,
                font.clone(),
                color,
            );
        }
    }
    resp.on_hover_text(format!(
        "bits 0..{BITS} in rows of {per_line}; ticks mark the 34 fields; cuts per field: {:?}",
        c.cuts
    ));
}
