//! A run's history drawn: the line of descent as a chain of designs (the robot glyph with
//! its sensor cones, each titled with what changed), a wgpu [`Figure`]; and the
//! population's morphology over generations (heat strips of each sensor's share, the angle
//! distribution of each sensor that was carried, the diversity curve), a plotters chart
//! drawn on the CPU like the learning curves. Both come in the light and the dark theme.

use std::path::Path;

use plotters::prelude::*;

use crate::experiment::history::MorphologyRow;
use crate::experiment::lineage::Lineage;
use crate::ga::lineage::slot_name;
use crate::ga::morphology::ANGLE_BINS;
use crate::render::build::{nominal_geometry, sensors_of};
use crate::render::figure::{Figure, LegendEntry, Panel, Swatch};
use crate::render::figures::rgb;
use crate::render::scene::{Camera, Pose, Rect, Robot, Scene};
use crate::render::theme;
use crate::render::RenderError;
use crate::sim::sensor::SLOT_COUNT;
use crate::sim::World;

/// Most designs a lineage figure shows.
pub const LINEAGE_PANELS: usize = 15;

/// The key steps of `l` a figure shows (indices into `l.key_steps`, in line order), at most
/// `max`: the first and the last; for each sensor slot, the last step of the line that
/// switched it (from there on the line has it as the final design has it: where the final
/// body's sensors were settled); then steps spread evenly over the rest of the line.
pub fn shown_steps(l: &Lineage, max: usize) -> Vec<usize> {
    use crate::ga::lineage::Change;
    let n = l.key_steps.len();
    if n <= max {
        return (0..n).collect();
    }
    let mut keep: Vec<usize> = vec![0, n - 1];
    for slot in 0..SLOT_COUNT {
        let last = (1..n).rev().find(|&k| {
            l.line[l.key_steps[k].at].changes.iter().any(|c| {
                matches!(c, Change::SensorOn { slot: s } | Change::SensorOff { slot: s } if *s == slot)
            })
        });
        keep.extend(last);
    }
    keep.sort_unstable();
    keep.dedup();
    if keep.len() > max {
        // Too many settled sensors: the latest ones, with the first step.
        let tail = keep.split_off(keep.len() - (max - 1));
        keep.truncate(1);
        keep.extend(tail);
    }
    let mut spread = 1;
    while keep.len() < max && spread < n {
        let free = max - keep.len();
        for i in 1..=free {
            let k = i * (n - 1) / (free + 1);
            if !keep.contains(&k) && keep.len() < max {
                keep.push(k);
            }
        }
        keep.sort_unstable();
        spread += 1;
    }
    keep.sort_unstable();
    keep
}

/// What changed, in at most `max` labels, sensors switched first, then angles, ranges and
/// gaits (`+uv#8, ir#5 angle 30->45 +2 more`); `unchanged` for none.
pub fn changes_text(changes: &[crate::ga::lineage::Change], max: usize) -> String {
    use crate::ga::lineage::Change;
    if changes.is_empty() {
        return "unchanged".into();
    }
    let rank = |c: &Change| match c {
        Change::SensorOn { .. } | Change::SensorOff { .. } => 0,
        Change::Angle { .. } => 1,
        Change::Range { .. } => 2,
        Change::Gait { .. } => 3,
    };
    let mut sorted: Vec<&Change> = changes.iter().collect();
    sorted.sort_by_key(|c| rank(c));
    let mut text: Vec<String> = sorted.iter().take(max).map(|c| c.label()).collect();
    if changes.len() > max {
        text.push(format!("+{} more", changes.len() - max));
    }
    text.join(", ")
}

/// The scene of one design on its own: the robot pointing up at the centre with its sensors
/// at their nominal ranges, the view cut at 1.6 body lengths (a long cone runs off it).
pub fn glyph_scene(world: &World, chromosome: &crate::ga::Chromosome, dark: bool) -> Scene {
    let design = chromosome.decode();
    let geometry = nominal_geometry(world, &design);
    let sensors = sensors_of(world, &design, &geometry, None)
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    let base = world.robot.base_size as f32;
    let r = base * 1.6;
    let view = Rect::new(-r, -r, r, r);
    let mut s = Scene::blank(view);
    s.camera = Camera::fit(view);
    s.style = theme::style_for(dark);
    s.background = Some(theme::surround(dark));
    let mut robot = Robot::new(Pose::new(0.0, 0.0, -90.0)).with_sensors(sensors);
    robot.size = base;
    s.robots.push(robot);
    s
}

/// The line of descent of `l` as a figure: one panel per shown step ([`shown_steps`]),
/// titled with its generation, index and training fitness, and what changed from the step
/// before (or its sensors, for the first).
pub fn lineage_figure(world: &World, l: &Lineage, dark: bool) -> Figure {
    let shown = shown_steps(l, LINEAGE_PANELS);
    let panels: Vec<Panel> = shown
        .iter()
        .map(|&k| {
            let key = &l.key_steps[k];
            let step = &l.line[key.at];
            let c = crate::ga::Chromosome::parse(&step.chromosome).expect("a chromosome");
            let what = if key.at == 0 {
                format!(
                    "random: {}",
                    if step.sensors.is_empty() {
                        "no sensors".to_string()
                    } else {
                        step.sensors.join(" ")
                    }
                )
            } else {
                changes_text(&step.changes, 3)
            };
            let title = format!(
                "g{} #{} fitness {:.0}: {what}",
                step.individual.generation, step.individual.index, key.fitness
            );
            Panel::new(title, glyph_scene(world, &c, dark))
        })
        .collect();
    let who = l.individual;
    let title = format!(
        "Line of descent of generation {} #{}: {} of {} generations changed the design{}",
        who.generation,
        who.index,
        l.key_steps.len().saturating_sub(2),
        l.line.len(),
        if shown.len() < l.key_steps.len() {
            format!(" ({} shown)", shown.len())
        } else {
            String::new()
        }
    );
    let style = theme::style_for(dark);
    let cols = shown.len().clamp(1, 5);
    let mut f = Figure::new(Some(title), panels, cols).with_legend(vec![
        LegendEntry::new(Swatch::Line(style.tactile), "tactile"),
        LegendEntry::new(Swatch::Fill(style.ir_sensor), "IR sensor"),
        LegendEntry::new(Swatch::Fill(style.uv_sensor), "UV sensor"),
    ]);
    f.background = theme::surround(dark);
    f.ink = theme::text(dark);
    f
}

/// The slots a morphology chart draws the angles of: those carried by at least a tenth of
/// the population in some generation, in slot order.
pub fn carried_slots(rows: &[MorphologyRow]) -> Vec<usize> {
    (0..SLOT_COUNT)
        .filter(|&s| rows.iter().any(|r| r.morphology.share_on(s) >= 0.1))
        .collect()
}

/// The population's morphology over generations, to a PNG at `path`: per slot the share of
/// the population with the sensor on (one heat strip each), the angle distribution of each
/// carried slot ([`carried_slots`]) among its carriers, and the diversity curve.
pub fn plot_morphology(
    title: &str,
    rows: &[MorphologyRow],
    dark: bool,
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    let ink = rgb(theme::text(dark).to_rgba8()[..3].try_into().expect("rgb"));
    let page = rgb(theme::surround(dark).to_rgba8()[..3]
        .try_into()
        .expect("rgb"));
    super::study_plots::draw_png_on(width, height, path, page, |root, fs| {
        let e = |x: DrawingAreaErrorKind<_>| x.to_string();
        let font = |size: f64| ("sans-serif", size).into_font().color(&ink);
        let (head, body) = root.split_vertically(fs * 2.2);
        head.draw(&Text::new(
            title.to_string(),
            (fs as i32, (fs * 0.5) as i32),
            font(fs * 1.1),
        ))
        .map_err(e)?;
        let h = body.dim_in_pixel().1 as f64;
        let (strips, rest) = body.split_vertically(h * 0.36);
        let (angles, diversity) = rest.split_vertically(h * 0.44);
        let last = rows.last().map_or(1, |r| r.generation + 1).max(1);
        let heat = |t: f64| rgb(theme::history_heat_rgb(t, dark));

        // Heat strips: one row per slot, slot 0 on top.
        let mut chart = ChartBuilder::on(&strips)
            .caption("share of the population with each sensor on", font(fs))
            .margin(fs * 0.5)
            .x_label_area_size(fs * 2.0)
            .y_label_area_size(fs * 5.5)
            .build_cartesian_2d(0u32..last, 0.0f64..SLOT_COUNT as f64)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .y_labels(SLOT_COUNT * 2 + 1)
            .y_label_formatter(&|y| {
                let i = (y - 0.5).round();
                if (y - 0.5 - i).abs() < 1e-6 && (0.0..SLOT_COUNT as f64).contains(&i) {
                    slot_name(SLOT_COUNT - 1 - i as usize)
                } else {
                    String::new()
                }
            })
            .label_style(font(fs * 0.7))
            .axis_style(ink)
            .draw()
            .map_err(e)?;
        chart
            .draw_series(rows.iter().flat_map(|r| {
                (0..SLOT_COUNT).map(move |s| {
                    let y = (SLOT_COUNT - 1 - s) as f64;
                    Rectangle::new(
                        [(r.generation, y), (r.generation + 1, y + 1.0)],
                        heat(r.morphology.share_on(s)).filled(),
                    )
                })
            }))
            .map_err(e)?;

        // Angle heatmaps of the carried slots.
        let slots = carried_slots(rows);
        if slots.is_empty() {
            angles
                .draw(&Text::new(
                    "no sensor was carried by a tenth of the population".to_string(),
                    (fs as i32, fs as i32),
                    font(fs * 0.9),
                ))
                .map_err(e)?;
        } else {
            let cols = slots.len().min(6);
            let grid_rows = slots.len().div_ceil(cols);
            let cells = angles.split_evenly((grid_rows, cols));
            for (&slot, area) in slots.iter().zip(cells) {
                let mut c = ChartBuilder::on(&area)
                    .caption(format!("{} angle", slot_name(slot)), font(fs * 0.8))
                    .margin(fs * 0.3)
                    .x_label_area_size(fs * 1.6)
                    .y_label_area_size(fs * 2.6)
                    .build_cartesian_2d(0u32..last, 0.0f64..360.0)
                    .map_err(e)?;
                c.configure_mesh()
                    .disable_mesh()
                    .x_labels(3)
                    .y_labels(5)
                    .y_label_formatter(&|v| format!("{v:.0}"))
                    .label_style(font(fs * 0.6))
                    .axis_style(ink)
                    .draw()
                    .map_err(e)?;
                let bin = 360.0 / ANGLE_BINS as f64;
                c.draw_series(rows.iter().flat_map(|r| {
                    let carriers = f64::from(r.morphology.on[slot].max(1));
                    (0..ANGLE_BINS).map(move |b| {
                        let t = f64::from(r.morphology.angles[slot][b]) / carriers;
                        Rectangle::new(
                            [
                                (r.generation, b as f64 * bin),
                                (r.generation + 1, (b + 1) as f64 * bin),
                            ],
                            heat(t).filled(),
                        )
                    })
                }))
                .map_err(e)?;
            }
        }

        // Diversity.
        let top = rows
            .iter()
            .map(|r| r.morphology.diversity)
            .fold(1.0, f64::max)
            * 1.05;
        let mut d = ChartBuilder::on(&diversity)
            .caption("diversity: mean pairwise Hamming distance (bits)", font(fs))
            .margin(fs * 0.5)
            .x_label_area_size(fs * 2.2)
            .y_label_area_size(fs * 5.5)
            .build_cartesian_2d(0u32..last, 0.0..top)
            .map_err(e)?;
        d.configure_mesh()
            .x_desc("generation")
            .label_style(font(fs * 0.7))
            .axis_desc_style(font(fs * 0.8))
            .axis_style(ink)
            .light_line_style(rgb(theme::history_grid_rgb(dark)))
            .bold_line_style(rgb(theme::history_grid_rgb(dark)))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(e)?;
        d.draw_series(LineSeries::new(
            rows.iter().map(|r| (r.generation, r.morphology.diversity)),
            rgb(theme::CURVES_MEAN_RGB).stroke_width(2),
        ))
        .map_err(e)?;
        Ok(())
    })
}

/// The frames of "play the line of descent": one per key step of `l` (evenly subsampled to
/// at most `cap`; the first and last kept), the design on its own as in the lineage figure,
/// captioned with its generation, index, fitness and what changed.
pub fn descent_frames(
    world: &World,
    l: &Lineage,
    dark: bool,
    cap: usize,
) -> Vec<crate::render::animation::FrameSpec> {
    crate::render::animation::even_indices(l.key_steps.len(), cap)
        .into_iter()
        .map(|k| {
            let key = &l.key_steps[k];
            let step = &l.line[key.at];
            let c = crate::ga::Chromosome::parse(&step.chromosome).expect("a chromosome");
            let what = if key.at == 0 {
                "random".to_string()
            } else {
                changes_text(&step.changes, 2)
            };
            crate::render::animation::FrameSpec {
                scene: glyph_scene(world, &c, dark),
                caption: format!(
                    "g{} #{} fitness {:.0}: {what}",
                    step.individual.generation, step.individual.index, key.fitness
                ),
            }
        })
        .collect()
}

/// Encodes the line of descent of `l` as an animation (GIF or APNG by `format`) in
/// `style` (its size and theme; paths are not drawn) at `fps` frames per second, at most
/// `cap` frames, on `ctx`.
pub fn descent_animation(
    ctx: &crate::render::GpuContext,
    world: &World,
    l: &Lineage,
    style: &crate::render::animation::AnimationStyle,
    format: crate::render::anim_encode::AnimFormat,
    fps: u32,
    cap: usize,
) -> crate::error::Result<Vec<u8>> {
    use crate::render::animation::render_frame;
    let frames = descent_frames(world, l, style.dark, cap);
    let mut off = crate::render::Offscreen::new(ctx);
    let mut enc = crate::render::anim_encode::AnimEncoder::new(
        format,
        style.size,
        style.size,
        frames.len() as u32,
        fps,
    )?;
    for f in &frames {
        enc.push(&render_frame(&mut off, f, style)?)?;
    }
    enc.finish()
}

/// How `hexevo lineage --animate` and the studio's export play the line of descent: 400
/// pixels a side in the theme asked for.
pub fn descent_style(dark: bool) -> crate::render::animation::AnimationStyle {
    crate::render::animation::AnimationStyle {
        size: 400,
        dark,
        coloring: crate::render::build::PathColoring::Time,
    }
}

/// Writes a run's history pictures into the folder `dir`: `lineage.png` (the line of
/// descent of `l`, 1400 px wide), `morphology.png` (1200 x 800) and `descent.gif` (the line
/// played, 400 px, 4 frames a second, at most 60 frames); returns the paths written. The
/// studio's History window exports with it; `hexevo lineage --out/--animate` and `hexevo
/// plot --morphology` make each alone.
pub fn export_history(
    ctx: &crate::render::GpuContext,
    world: &World,
    title: &str,
    rows: &[MorphologyRow],
    l: &Lineage,
    dark: bool,
    dir: &Path,
) -> crate::error::Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|e| crate::error::Error::io(dir, e))?;
    let tree = dir.join("lineage.png");
    let f = lineage_figure(world, l, dark);
    let mut off = crate::render::Offscreen::new(ctx);
    let width = 1400;
    let height = {
        let mut m = crate::render::text::TextMeasure::default();
        f.fitted_height(width, &mut |t, size| m.measure(t, size).x)
    };
    let img = off.render_figure(&f, width, height)?;
    crate::render::save_png_atomic(&img, &tree)?;
    let chart = dir.join("morphology.png");
    plot_morphology(title, rows, dark, 1200, 800, &chart)?;
    let gif = dir.join("descent.gif");
    let bytes = descent_animation(
        ctx,
        world,
        l,
        &descent_style(dark),
        crate::render::anim_encode::AnimFormat::Gif,
        4,
        60,
    )?;
    crate::render::anim_encode::save_animation_atomic(&bytes, &gif)?;
    Ok(vec![tree, chart, gif])
}

/// The title `hexevo plot --morphology` and the studio's export give the morphology chart
/// of `p`'s run over `generations` generations.
pub fn morphology_title(p: &crate::ga::Problem, generations: usize) -> String {
    format!(
        "{} seed {}: morphology over {generations} generations of {} individuals",
        p.env.name, p.seed, p.ga.population
    )
}
