//! The fitness plot: best, mean and min per generation, and beside it, on its own axis,
//! the successes (a count of individuals, not a fitness); click a generation to show its
//! best design.

use egui::Ui;

use super::swatch_ui;
use crate::app::action::Action;
use crate::app::live::RunView;
use crate::app::view;
use crate::render::theme;

/// Draws the plots of the run on show, `shown_gen` (the generation of the design on show)
/// marked; returns their axis ranges `[x min, x max, y min, y max]`: the fitness plot's,
/// then the successes chart's.
pub fn ui(
    ui: &mut Ui,
    s: &RunView,
    shown_gen: Option<u32>,
    out: &mut Vec<Action>,
) -> ([f64; 4], [f64; 4]) {
    use egui_plot::{Line, Plot, PlotPoints, VLine};
    let rows = s.curves();
    let (best_c, mean_c, min_c, succ_c) = (
        view::color32_of(theme::PLOT_BEST),
        view::color32_of(theme::PLOT_MEAN),
        view::color32_of(theme::PLOT_MIN),
        view::color32_of(theme::PLOT_SUCCESS),
    );
    legend_ui(ui, s, [best_c, mean_c, min_c, succ_c], out);
    let (total, fmax) = s.plot_axes();
    let pts = |f: fn(&(u32, f64, f64, f64, u32)) -> f64| -> PlotPoints<'static> {
        rows.iter().map(|r| [r.0 as f64, f(r)]).collect()
    };
    let pop = s.population();
    // Two charts side by side over the same generations (their x axes linked): fitness,
    // and the successes count on its own axis (drawn on the fitness axis it read as a
    // fitness: 200 successes at "11000"). Side by side, each keeps the panel's height.
    let link = egui::Id::unique("hexevo-plot-generations");
    let avail = ui.available_size();
    let gap = ui.spacing().item_spacing.x;
    let count_w = (avail.x * 0.32).clamp(120.0, 360.0);
    let fitness_w = (avail.x - count_w - gap).max(100.0);
    let h = avail.y.max(50.0);
    // A fixed frame: generations 0..N-1 across, fitness 0..the maximum up (the data may
    // reach below 0: a failure's fitness can be negative far from the goal).
    let (resp, count) = ui
        .horizontal(|ui| {
            let resp = Plot::new("fitness-plot")
                .width(fitness_w)
                .height(h)
                .link_axis(link, [true, false])
                .link_cursor(link, [true, false])
                .allow_scroll(false)
                .x_axis_label("generation")
                .y_axis_label("fitness")
                .include_x(0.0)
                .include_x(total.saturating_sub(1) as f64)
                .include_y(0.0)
                .include_y(fmax)
                .show(ui, |pu| {
                    pu.line(Line::new("best", pts(|r| r.1)).color(best_c));
                    pu.line(Line::new("mean", pts(|r| r.2)).color(mean_c));
                    pu.line(Line::new("min", pts(|r| r.3)).color(min_c));
                    if let Some(g) = shown_gen {
                        pu.vline(
                            VLine::new("shown", g as f64)
                                .color(view::color32_of(theme::PLOT_SHOWN)),
                        );
                    }
                    pu.pointer_coordinate()
                });
            let count = Plot::new("successes-plot")
                .width(count_w)
                .height(h)
                .link_axis(link, [true, false])
                .link_cursor(link, [true, false])
                .allow_scroll(false)
                .allow_zoom([true, false])
                .allow_drag([true, false])
                .x_axis_label("generation")
                .y_axis_label("successes")
                .include_x(0.0)
                .include_x(total.saturating_sub(1) as f64)
                .include_y(0.0)
                .include_y(pop.max(1) as f64)
                .show(ui, |pu| {
                    pu.line(
                        Line::new(
                            "individuals with a success",
                            rows.iter()
                                .map(|r| [r.0 as f64, r.4 as f64])
                                .collect::<PlotPoints>(),
                        )
                        .color(succ_c),
                    );
                    if let Some(g) = shown_gen {
                        pu.vline(
                            VLine::new("shown", g as f64)
                                .color(view::color32_of(theme::PLOT_SHOWN)),
                        );
                    }
                    pu.pointer_coordinate()
                });
            (resp, count)
        })
        .inner;
    let count_clicked = count
        .response
        .on_hover_text(format!(
            "individuals of each generation (of {pop}) that reached the goal in at least one trial; click a generation to show its best design"
        ))
        .clicked();
    if count_clicked {
        if let Some(p) = count.inner {
            out.push(Action::ShowGeneration(p.x.round().max(0.0) as u32));
        }
    }
    let b = resp.transform.bounds();
    let clicked = resp
        .response
        .on_hover_text("click a generation to show its best design")
        .clicked();
    if clicked {
        if let Some(p) = resp.inner {
            out.push(Action::ShowGeneration(p.x.round().max(0.0) as u32));
        }
    }
    let c = count.transform.bounds();
    (
        [b.min()[0], b.max()[0], b.min()[1], b.max()[1]],
        [c.min()[0], c.max()[0], c.min()[1], c.max()[1]],
    )
}

/// The row above the plots: the follow checkbox (live runs) and the lines' legend.
fn legend_ui(ui: &mut Ui, s: &RunView, colors: [egui::Color32; 4], out: &mut Vec<Action>) {
    // One row, so the plot keeps its height; on a narrow screen it scrolls sideways rather
    // than cutting the legend off.
    egui::ScrollArea::horizontal()
        .id_salt("fitness-legend-scroll")
        .show(ui, |ui| ui.horizontal(|ui| {
        let mut follow = s.live.follow_live;
        if s.browsed.is_none()
            && ui
                .checkbox(&mut follow, "follow the latest best")
                .on_hover_text("show each new generation's best as it is evaluated")
                .changed()
        {
            out.push(Action::FollowLive(follow));
        }
        ui.strong("Fitness");
        for (name, c) in [
            ("best", colors[0]),
            ("mean", colors[1]),
            ("min", colors[2]),
            ("successes", colors[3]),
        ] {
            swatch_ui(ui, c);
            ui.label(name).on_hover_text(match name {
                "best" | "mean" | "min" => "fitness of the generation's individuals",
                _ => "individuals that reached the goal in at least one trial: the right chart, a count from 0 to the population",
            });
        }
    }));
}
