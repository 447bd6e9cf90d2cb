//! A run's history drawn: the line of descent as a chain of designs (the robot glyph with
//! its sensor cones, each titled with what changed), a wgpu [`Figure`]; and the
//! population's morphology over generations (heat strips of each sensor's share, the angle
//! distribution of each sensor that was carried, the diversity curve), a plotters chart
//! drawn on the CPU like the learning curves. Both come in the light and the dark theme.

use std::path::Path;

use crate::experiment::history::MorphologyRow;
use crate::experiment::lineage::Lineage;
use crate::render::build::{nominal_geometry, sensors_of};
use crate::render::charts::morphology::plot_morphology;
use crate::render::colony::{ColonyScene, Robot};
use crate::render::figure::{Figure, LegendEntry, Panel, Swatch};
use crate::render::scene::Rect;
use crate::render::theme;
use crate::sim::sensor::SLOT_COUNT;
use crate::sim::{Pose, World};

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
pub fn glyph_scene(world: &World, chromosome: &crate::ga::Chromosome, dark: bool) -> ColonyScene {
    let design = chromosome.decode();
    let geometry = nominal_geometry(world, &design);
    let sensors = sensors_of(world, &design, &geometry, None)
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    let base = world.robot.base_size as f32;
    let r = base * 1.6;
    let view = Rect::new(-r, -r, r, r);
    let mut s = ColonyScene::blank(view);
    s.style = theme::style_for(dark);
    s.background = Some(theme::surround(dark));
    // Facing up, the heading kept at -90 rather than wrapped to 270 by `Pose::new`: the
    // glyph's corners come from this exact angle, so the picture stays the same to the pixel.
    let up = Pose {
        pos: glam::DVec2::ZERO,
        heading: -90.0,
    };
    s.robots.push(Robot::new(up, base).with_sensors(sensors));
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
    let height = f.fitted_height_for(width);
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
