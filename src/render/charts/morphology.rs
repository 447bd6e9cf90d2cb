//! A run's morphology over generations: per slot the share of the population with the
//! sensor on, the angle distribution of each carried slot, and the diversity curve.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::backend::PlotBackend;
use super::{draw_png_on, rgb};
use crate::experiment::history::MorphologyRow;
use crate::ga::lineage::slot_name;
use crate::ga::morphology::ANGLE_BINS;
use crate::render::theme;
use crate::render::RenderError;
use crate::sim::sensor::SLOT_COUNT;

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
    draw_png_on(width, height, path, page, |root, fs| {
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
        let look = Look {
            fs,
            ink,
            dark,
            last: rows.last().map_or(1, |r| r.generation + 1).max(1),
        };
        draw_strips(&strips, rows, &look)?;
        draw_angles(&angles, rows, &look)?;
        draw_diversity(&diversity, rows, &look)?;
        Ok(())
    })
}

/// A chart area of the morphology figure.
type Area<'a> = DrawingArea<PlotBackend<'a>, Shift>;

/// What every part of the morphology chart is drawn with.
struct Look {
    /// Font size.
    fs: f64,
    /// Text and axes.
    ink: RGBColor,
    /// Dark theme.
    dark: bool,
    /// One past the last generation.
    last: u32,
}

/// Heat strips: one row per slot, slot 0 on top.
fn draw_strips(strips: &Area<'_>, rows: &[MorphologyRow], look: &Look) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<_>| x.to_string();
    let (fs, ink, dark, last) = (look.fs, look.ink, look.dark, look.last);
    let font = |size: f64| ("sans-serif", size).into_font().color(&ink);
    let heat = |t: f64| rgb(theme::history_heat_rgb(t, dark));
    // Heat strips: one row per slot, slot 0 on top.
    let mut chart = ChartBuilder::on(strips)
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
    Ok(())
}

/// Angle heatmaps of the carried slots ([`carried_slots`]).
fn draw_angles(angles: &Area<'_>, rows: &[MorphologyRow], look: &Look) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<_>| x.to_string();
    let (fs, ink, dark, last) = (look.fs, look.ink, look.dark, look.last);
    let font = |size: f64| ("sans-serif", size).into_font().color(&ink);
    let heat = |t: f64| rgb(theme::history_heat_rgb(t, dark));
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
    Ok(())
}

/// The diversity curve.
fn draw_diversity(diversity: &Area<'_>, rows: &[MorphologyRow], look: &Look) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<_>| x.to_string();
    let (fs, ink, dark, last) = (look.fs, look.ink, look.dark, look.last);
    let font = |size: f64| ("sans-serif", size).into_font().color(&ink);
    // Diversity.
    let top = rows
        .iter()
        .map(|r| r.morphology.diversity)
        .fold(1.0, f64::max)
        * 1.05;
    let mut d = ChartBuilder::on(diversity)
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
}
